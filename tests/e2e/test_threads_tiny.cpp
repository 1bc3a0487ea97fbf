// The tiny fault-gouge preset (examples/tiny.toml) run on one and on two OpenMP threads records
// the same time series (issue 6): element forces are summed at each node in a fixed order
// whatever the thread count and contact forces are scattered in target order, so positions,
// velocities and forces agree bit for bit; only the sums over nodes or elements (energies, works)
// are reductions whose order depends on the thread count, and agree to rounding.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "gouge/io/hdf5_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gouge;

int run(const std::string& args) {
  const std::string cmd = std::string(GOUGE_BINARY) + " " + args + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Runs `preset` with `sets` on 1 and on 2 threads and compares their time series. `status`: the
// runs' exit status (0: every check of the run passed; 3: some failed, as a protocol shortened
// far below the preset's own does).
void expect_same_time_series(const std::string& preset, const std::string& sets, int status = 0) {
  const std::string config = std::string(GOUGE_SOURCE_DIR) + "/examples/" + preset + ".toml";
  fs::path dir[2];
  for (int t = 0; t < 2; ++t) {
    dir[t] = fs::temp_directory_path() /
             ("gouge_threads_" + preset + "_" + std::to_string(t + 1) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir[t]);
    ASSERT_EQ(
        run("run " + config + " -o " + dir[t].string() + " --threads " + std::to_string(t + 1) + " " + sets),
        status);
  }
  const H5File a = H5File::open_read((dir[0] / "timeseries.h5").string());
  const H5File b = H5File::open_read((dir[1] / "timeseries.h5").string());
  const std::vector<std::string> names = a.dataset_names();
  ASSERT_EQ(names, b.dataset_names());
  const auto step_a = read_int64s(a, "step"), step_b = read_int64s(b, "step");
  ASSERT_GT(step_a.size(), 100u);
  EXPECT_EQ(step_a, step_b);
  EXPECT_EQ(read_int64s(a, "phase"), read_int64s(b, "phase"));
  // Sums over the model: their order of summation follows the thread count.
  const auto is_sum = [](const std::string& n) {
    return n.find("energy") != std::string::npos || n.find("work") != std::string::npos ||
           n.find("dissipation") != std::string::npos;
  };
  int identical = 0, rounding = 0;
  for (const std::string& name : names) {
    if (name == "step" || name == "phase" || name.front() == '_') continue;
    const auto x = read_doubles(a, name), y = read_doubles(b, name);
    ASSERT_EQ(x.size(), y.size()) << name;
    double scale = 0.0, diff = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      scale = std::max(scale, std::abs(x[i]));
      diff = std::max(diff, std::abs(x[i] - y[i]));
    }
    if (is_sum(name)) {
      // energy_residual is a difference of large sums: compare with the largest energy.
      EXPECT_LE(diff, 1e-9 * std::max(scale, 1e-12)) << name;
      ++rounding;
    } else {
      EXPECT_EQ(x, y) << name << ": max |difference| " << diff << " of max |value| " << scale;
      ++identical;
    }
    std::printf("%-24s max |1 thread - 2 threads| %.3e of max |value| %.3e\n", name.c_str(), diff, scale);
  }
  std::printf("%d datasets identical, %d sums within 1e-9 of their largest value\n", identical, rounding);
  for (const fs::path& d : dir) fs::remove_all(d);
}

TEST(ThreadsTinyOnTwoCores, TimeSeriesAgreeBetweenOneAndTwoThreads) {
  // A shortened protocol (faster consolidation, shorter shear) keeps every phase and the run's
  // own checks passing (exit status 0), while the 2-thread run, slow on a loaded 2-core CI
  // machine, stays short.
  expect_same_time_series("tiny",
                          "--set protocol.consolidation_velocity=0.4 --set protocol.shear_duration=2e-3");
}

// The mini preset (17,688 nodes) with its grains numbered column by column is above the Stepper's size
// threshold for several threads: every loop of its step is split by slabs of x, the contact's
// parts follow its targets' slabs (element/thread_split.hpp). Still the same positions, velocities
// and forces, bit for bit.
TEST(ThreadsMiniOnTwoCores, TimeSeriesAgreeBetweenOneAndTwoThreadsWithTheSlabSplit) {
  // Consolidation at 1 m/s and 2 ms of relaxation (the runs' load checks fail: status 3), so that
  // the 1-thread run takes seconds.
  expect_same_time_series(
      "mini",
      "--set protocol.consolidation_velocity=1 --set protocol.load_ramp_time=5e-4 "
      "--set protocol.relax_max_time=2e-3 --set protocol.shear_duration=1e-3 --set output.record_every=100 "
                          "--set model.node_order=columns",
      3);
}

}  // namespace
