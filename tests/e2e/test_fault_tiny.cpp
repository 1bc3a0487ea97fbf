// End-to-end runs of the tiny fault-gouge preset (examples/tiny.toml): the loading protocol does
// what it promises (consolidation stops at the target stress, the bottom bar's load balances
// P x length x thickness after relaxation, the top bar shears at V exactly, the bottom bar keeps
// P), every recorded dataset is present with one length and readable by h5py, a snapshot is
// readable by meshio, and a run killed after a checkpoint and resumed gives the same time series,
// bit for bit, as an uninterrupted run (and, resumed once more after it finished, steps nothing).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "gouge/io/hdf5_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gouge;

const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gouge_tiny_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

int run(const std::string& args) {
  const std::string cmd = std::string(GOUGE_BINARY) + " " + args + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// One uninterrupted tiny run shared by the tests of this file.
const fs::path& reference_run() {
  static const fs::path dir = [] {
    const fs::path d = scratch("reference");
    EXPECT_EQ(run("run " + tiny + " -o " + d.string() + " --threads 1 --set output.snapshot_every=20000"), 0);
    return d;
  }();
  return dir;
}

// Every dataset of two runs' time series, bit for bit (the first difference fails the test);
// `compared`: how many datasets.
void compare_bitwise(const fs::path& run_a, const fs::path& run_b, std::size_t& compared) {
  const H5File a = H5File::open_read((run_a / "timeseries.h5").string());
  const H5File b = H5File::open_read((run_b / "timeseries.h5").string());
  compared = 0;
  for (const std::string& name : a.dataset_names()) {
    if (name.front() == '_') continue;
    const auto x = read_double_array(a, name);
    const auto y = read_double_array(b, name);
    ASSERT_EQ(x.dims, y.dims) << name;
    for (std::size_t i = 0; i < x.data.size(); ++i)
      ASSERT_EQ(x.data[i], y.data[i]) << name << " element " << i;
    ++compared;
  }
}

// One run (about 110,000 steps) checked for the protocol, the files and the snapshots.
TEST(FaultTiny, ProtocolHoldsTheLoadsAndFilesAreReadable) {
  const H5File f = H5File::open_read((reference_run() / "timeseries.h5").string());
  const double p = f.double_attribute("normal_load");
  const double length = f.double_attribute("bar_length");
  const double t = f.double_attribute("thickness");
  const double v = f.double_attribute("shear_velocity");
  const auto phase = read_int64s(f, "phase");
  const auto load = read_doubles(f, "bottom_bar_load");
  const auto x = read_doubles(f, "top_bar_x");
  const auto time = read_doubles(f, "time");
  ASSERT_GT(phase.size(), 10u);
  std::size_t first_shear = 0;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    if (phase[i] == 3 && first_shear == 0) first_shear = i;
  }
  ASSERT_GT(first_shear, 0u);
  // The run's own closing checks (run_summary.json): consolidation stopped within 1% of the target
  // stress, and the relaxed plate pushes on the bottom bar with P x length x thickness within 1%.
  std::ifstream js(reference_run() / "run_summary.json");
  std::stringstream text;
  text << js.rdbuf();
  std::printf("%s\n", text.str().c_str());
  EXPECT_NE(text.str().find("consolidation ended"), std::string::npos);
  EXPECT_EQ(text.str().find("\"passed\": false"), std::string::npos) << text.str();
  const double force = p * length * t;
  std::printf("bottom bar load at the start of shear: measured %.6g N, expected %.6g N\n", -load[first_shear],
              force);
  EXPECT_NEAR(-load[first_shear], force, 0.01 * force);
  // Shear: the top bar moves at V exactly; the bottom bar keeps P on average.
  double mean = 0.0;
  std::size_t n = 0;
  for (std::size_t i = first_shear + 1; i < phase.size(); ++i) {
    const double speed = (x[i] - x[i - 1]) / (time[i] - time[i - 1]);
    EXPECT_NEAR(speed, v, 1e-9 * v) << "record " << i;
    mean += -load[i];
    ++n;
  }
  mean /= static_cast<double>(n);
  std::printf("top bar speed in shear: expected %.6g m/s; mean bottom bar load %.6g N, expected %.6g N\n", v,
              mean, force);
  EXPECT_NEAR(mean, force, 0.01 * force);
  // The gouge carries the load, not the foams: the grains push on the top plate with the bar's
  // force (mean over the shear records; the foams stay clear of the teeth, fault_model.md).
  const auto grains_on_top = read_doubles(f, "normal_force_top");
  double carried = 0.0;
  for (std::size_t i = first_shear + 1; i < phase.size(); ++i) carried += grains_on_top[i];
  carried /= static_cast<double>(n);
  std::printf("grain push on the top plate in shear: measured %.6g N, expected %.6g N\n", carried, force);
  EXPECT_NEAR(carried, force, 0.05 * force);

  // Every recorded dataset is present with one length and readable by h5py; the snapshots by meshio.
  const fs::path& d = reference_run();
  const std::string h5 =
      std::string(GOUGE_PYTHON) +
      " -c \"import h5py,sys; f=h5py.File(sys.argv[1],'r'); "
      "need=['time','step','phase','friction_top','friction_bottom','shear_force_top',"
      "'normal_force_top','shear_force_bottom','normal_force_bottom','kinetic_energy',"
      "'kinetic_energy_grain','kinetic_energy_plate','kinetic_energy_foam','kinetic_energy_bar',"
      "'strain_energy','energy_residual','gouge_thickness','sensor_top_x','sensor_top_y',"
      "'sensor_bottom_x','sensor_bottom_y']; missing=[k for k in need if k not in f]; "
      "assert not missing, missing; n={f[k].shape[0] for k in f if not k.startswith('_')}; "
      "assert len(n)==1, n; assert f['sensor_top_x'].shape[1]==int(f.attrs['sensors_per_row']); "
      "print('h5py ok', n)\" " +
      (d / "timeseries.h5").string();
  EXPECT_EQ(std::system(h5.c_str()), 0);
  const std::string mesh =
      std::string(GOUGE_PYTHON) +
      " -c \"import meshio,sys,glob; fs=sorted(glob.glob(sys.argv[1]+'/snapshots/*.vtu')); "
      "assert len(fs)>=2, fs; m=meshio.read(fs[-1]); s=m.cell_data['sigma_1'][0]; "
      "assert s.max()>0; print('meshio ok', len(fs), len(m.points), s.max())\" " +
      d.string();
  EXPECT_EQ(std::system(mesh.c_str()), 0);
}

TEST(FaultTiny, KilledAndResumedRunIsBitIdentical) {
  const fs::path d = scratch("resumed");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = d.string();
    execl(GOUGE_BINARY, GOUGE_BINARY, "run", tiny.c_str(), "-o", out.c_str(), "--threads", "1", "--set",
          "output.checkpoint_every=30000", "--set", "output.snapshot_every=20000",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it hard once the second checkpoint is written (so that it has recorded beyond the first).
  const auto start = std::chrono::steady_clock::now();
  bool killed = false;
  while (!killed) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) break;  // finished before we could kill it
    if (fs::exists(d / "checkpoint.h5")) {
      const H5File cp = H5File::open_read((d / "checkpoint.h5").string());
      if (cp.int_attribute("step") >= 60000) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        killed = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(10));
  }
  ASSERT_TRUE(killed) << "the run finished before it could be interrupted";
  ASSERT_EQ(run("run --resume " + d.string() + " --threads 1"), 0);
  std::size_t rows = 0;
  {
    std::size_t compared = 0;
    compare_bitwise(reference_run(), d, compared);
    if (HasFatalFailure()) return;
    std::printf("compared %zu datasets of %zu rows bit for bit\n", compared,
                read_double_array(H5File::open_read((reference_run() / "timeseries.h5").string()), "time")
                    .data.size());
    EXPECT_GT(compared, 20u);
    rows = read_double_array(H5File::open_read((d / "timeseries.h5").string()), "time").data.size();
  }

  // Resumed again, from the checkpoint written at its end: nothing is stepped, and the log says
  // why (and how to shear for longer).
  ASSERT_EQ(run("run --resume " + d.string() + " --threads 1"), 0);
  std::ifstream log(d / "log.txt");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("had already finished"), std::string::npos);
  EXPECT_EQ(read_double_array(H5File::open_read((d / "timeseries.h5").string()), "time").data.size(), rows);
  fs::remove_all(d);
}

// A finished run resumed with a longer protocol.shear_duration goes on shearing and ends as the run
// with that duration from the start: the same time series and checks, bit for bit. Keys that
// change the model are refused with a resume.
TEST(FaultTiny, FinishedRunExtendedByALongerShearIsBitIdentical) {
  const fs::path d = scratch("extended");
  ASSERT_EQ(run("run " + tiny + " -o " + d.string() +
                " --threads 1 --set output.checkpoint_every=30000 --set protocol.shear_duration=0.001"),
            0);
  EXPECT_NE(run("run --resume " + d.string() + " --threads 1 --set model.rows=4"), 0);
  EXPECT_TRUE(fs::is_regular_file(d / "run_summary.json")) << "a refused resume changes nothing";
  ASSERT_EQ(run("run --resume " + d.string() + " --threads 1 --set protocol.shear_duration=0.002"), 0);
  std::size_t compared = 0;
  compare_bitwise(reference_run(), d, compared);
  if (HasFatalFailure()) return;
  EXPECT_GT(compared, 20u);
  // The closing checks (the means over the shear steps) as the uninterrupted run's; the wall time aside.
  auto checks = [](const fs::path& dir) {
    std::ifstream in(dir / "run_summary.json");
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.find("wall") == std::string::npos) out += line + "\n";
    }
    return out;
  };
  EXPECT_EQ(checks(d), checks(reference_run()));
  std::ifstream log(d / "log.txt");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("the shear phase goes on"), std::string::npos);
  std::ifstream config(d / "config.toml");
  std::stringstream toml;
  toml << config.rdbuf();
  EXPECT_NE(toml.str().find("shear_duration = 0.002"), std::string::npos) << toml.str();
  fs::remove_all(d);
}

// A fork starts a new run directory from another run's checkpoint. Without changes it goes on as
// the source would have: its rows are the uninterrupted run's from the fork on, bit for bit. With
// half the time step (and records at the same 20 us) the energy balance still closes across the
// change: the residual grows by less than 1e-4 of the work done in the fork's window. Model keys
// and a fork into its own source are refused. A source without contact.potential goes on with
// "edge"; one whose checkpoint predates the shear start takes no other dt.
TEST(FaultTiny, ForkGoesOnAsItsSourceOrWithAnotherTimeStep) {
  const fs::path src = scratch("fork_source");
  ASSERT_EQ(run("run " + tiny + " -o " + src.string() +
                " --threads 1 --set output.checkpoint_every=30000 --set protocol.shear_duration=0.001"),
            0);
  const fs::path same = scratch("fork_same"), half = scratch("fork_half"), refused = scratch("fork_refused");
  EXPECT_NE(run("run --fork " + src.string() + " -o " + refused.string() + " --set model.rows=4"), 0);
  EXPECT_FALSE(fs::exists(refused)) << "a refused fork writes nothing";
  EXPECT_NE(run("run --fork " + src.string() + " -o " + src.string()), 0);
  EXPECT_TRUE(fs::is_regular_file(src / "run_summary.json")) << "a refused fork changes nothing";

  ASSERT_EQ(run("run --fork " + src.string() + " -o " + same.string() +
                " --threads 1 --set protocol.shear_duration=0.002"),
            0);
  const H5File ref = H5File::open_read((reference_run() / "timeseries.h5").string());
  const H5File fork = H5File::open_read((same / "timeseries.h5").string());
  const std::int64_t fork_step = fork.int_attribute("fork_step");
  const auto ref_steps = read_double_array(ref, "step").data;
  std::size_t first = 0;
  while (first < ref_steps.size() && ref_steps[first] < static_cast<double>(fork_step)) ++first;
  std::size_t compared = 0;
  for (const std::string& name : fork.dataset_names()) {
    if (name.front() == '_') continue;
    const auto x = read_double_array(ref, name);
    const auto y = read_double_array(fork, name);
    const std::size_t width = x.dims.size() > 1 ? x.dims[1] : 1;
    ASSERT_EQ(y.data.size(), x.data.size() - first * width) << name;
    for (std::size_t i = 0; i < y.data.size(); ++i)
      ASSERT_EQ(y.data[i], x.data[first * width + i]) << name << " element " << i;
    ++compared;
  }
  EXPECT_GT(compared, 20u);

  ASSERT_EQ(run("run --fork " + src.string() + " -o " + half.string() +
                " --threads 1 --set protocol.shear_duration=0.002 --set time.dt=5e-8 --set "
                "output.record_every=400"),
            0);
  const H5File h = H5File::open_read((half / "timeseries.h5").string());
  EXPECT_EQ(h.double_attribute("dt"), 5e-8);
  EXPECT_EQ(h.double_attribute("fork_source_dt"), 1e-7);
  const auto residual = read_double_array(h, "energy_residual").data;
  const auto work = read_double_array(h, "external_work").data;
  const auto constraint = read_double_array(h, "constraint_work").data;
  ASSERT_GT(residual.size(), 10u);
  const double window_work = work.back() + constraint.back() - work.front() - constraint.front();
  std::printf("fork at dt/2: residual growth %.3e J over work %.3e J\n", residual.back() - residual.front(),
              window_work);
  EXPECT_GT(window_work, 0.0);
  EXPECT_LT(std::abs(residual.back() - residual.front()), 1e-4 * window_work);
  const auto times = read_double_array(h, "time").data;
  EXPECT_NEAR(times[1] - times[0], 400 * 5e-8, 1e-12);

  // A source begun before contact.potential existed (no such key in its config.toml) goes on with
  // G18's "edge", the law it was run with.
  const fs::path legacy = scratch("fork_legacy"), from_legacy = scratch("fork_from_legacy");
  fs::create_directories(legacy);
  fs::copy_file(src / "checkpoint.h5", legacy / "checkpoint.h5");
  {
    std::ifstream in(src / "config.toml");
    std::ofstream out(legacy / "config.toml");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("potential =", 0) != 0) out << line << "\n";
    }
  }
  ASSERT_EQ(run("run --fork " + legacy.string() + " -o " + from_legacy.string() +
                " --threads 1 --set protocol.shear_duration=0.0011"),
            0);
  std::ifstream log(from_legacy / "log.txt");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("has no contact.potential"), std::string::npos) << text.str();
  std::ifstream config(from_legacy / "config.toml");
  std::stringstream toml;
  toml << config.rdbuf();
  EXPECT_NE(toml.str().find("potential = \"edge\""), std::string::npos);
  // A checkpoint from before 2026-12-20 (no shear start) takes no other dt: refused, nothing written.
  const std::string strip =
      std::string(GOUGE_PYTHON) +
      " -c \"import h5py,sys; f=h5py.File(sys.argv[1],'a'); del f['case/protocol_shear_start']\" " +
      (legacy / "checkpoint.h5").string();
  ASSERT_EQ(std::system(strip.c_str()), 0);
  const fs::path old_dt = scratch("fork_old_dt");
  EXPECT_NE(run("run --fork " + legacy.string() + " -o " + old_dt.string() + " --set time.dt=5e-8"), 0);
  EXPECT_FALSE(fs::exists(old_dt));
  for (const fs::path& d : {src, same, half, legacy, from_legacy, old_dt}) fs::remove_all(d);
}

}  // namespace
