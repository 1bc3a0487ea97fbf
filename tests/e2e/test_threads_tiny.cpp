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

TEST(ThreadsTinyOnTwoCores, TimeSeriesAgreeBetweenOneAndTwoThreads) {
  const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";
  fs::path dir[2];
  for (int t = 0; t < 2; ++t) {
    dir[t] = fs::temp_directory_path() /
             ("gouge_threads_" + std::to_string(t + 1) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir[t]);
    // A shortened protocol (faster consolidation, shorter shear) keeps every phase and the run's
    // own checks passing (exit status 0), while the 2-thread run, slow on a loaded 2-core CI
    // machine, stays short.
    ASSERT_EQ(run("run " + tiny + " -o " + dir[t].string() + " --threads " + std::to_string(t + 1) +
                  " --set protocol.consolidation_velocity=0.4 --set protocol.shear_duration=2e-3"),
              0);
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

}  // namespace
