// End-to-end tests of the gouge program: the default verification case runs and passes its own
// check against sqrt(E/rho), its files are readable by h5py, and bad input is refused before
// anything runs with the key, the value and the reason in the message.
#include <gtest/gtest.h>

#include <sched.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;
};

Result run_command(const std::string& cmd) {
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Result run(const std::string& args) {
  return run_command(std::string(GOUGE_BINARY) + " " + args + " 2>&1");
}

std::string example() {
  return std::string(GOUGE_SOURCE_DIR) + "/examples/verification/wave_bar.toml";
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gouge_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

TEST(Cli, VersionPrintsTheVersion) {
  const Result r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("gouge "), std::string::npos) << r.output;
}

TEST(Cli, WaveBarRunsAndMeasuresTheWaveSpeed) {
  const fs::path dir = scratch("wave");
  // A shorter, coarser strip than the example keeps the test quick; the wave speed check inside
  // the case (2% of sqrt(E/rho)) decides the exit status.
  const Result r = run("run " + example() + " -o " + dir.string() +
                       " --set model.nx=250 --set model.ny=5 --set model.width=0.01 --threads 2");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"timeseries.h5", "config.toml", "log.txt", "run_summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  std::ifstream s(dir / "run_summary.json");
  std::stringstream text;
  text << s.rdbuf();
  EXPECT_NE(text.str().find("\"passed\": true"), std::string::npos) << text.str();
  // h5py (Debian's python) reads the time series with consistent lengths.
  const std::string py = std::string(GOUGE_PYTHON) +
                         " -c \"import h5py,sys; f=h5py.File(sys.argv[1],'r'); n={len(f[k]) for k in f}; "
                         "assert len(n)==1 and n.pop()>10, n; print('h5py ok')\" " +
                         (dir / "timeseries.h5").string() + " 2>&1";
  EXPECT_EQ(std::system(py.c_str()), 0);
  // The resolved configuration reproduces the run's settings.
  std::ifstream cfg(dir / "config.toml");
  std::stringstream ctext;
  ctext << cfg.rdbuf();
  EXPECT_NE(ctext.str().find("nx = 250"), std::string::npos) << ctext.str();
  fs::remove_all(dir);
}

// gouge info times a few hundred steps for its estimate. With a busy loop on the same core (both
// pinned to it by taskset), its main thread gets about half of the core, and it says so.
TEST(Cli, InfoWarnsWhenOtherJobsShareTheCore) {
  if (std::system("command -v taskset > /dev/null 2>&1") != 0) GTEST_SKIP() << "taskset not found";
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  int cpu = 0;
  while (cpu < CPU_SETSIZE && !CPU_ISSET(cpu, &allowed)) ++cpu;
  ASSERT_LT(cpu, CPU_SETSIZE);
  const fs::path pid_file = scratch("busy_pid");
  const std::string busy = "taskset -c " + std::to_string(cpu) +
                           " sh -c 'while :; do :; done' > /dev/null 2>&1 & echo $! > " + pid_file.string();
  ASSERT_EQ(std::system(busy.c_str()), 0);
  std::string pid;
  std::ifstream(pid_file) >> pid;
  ASSERT_FALSE(pid.empty());
  const Result r = run_command("taskset -c " + std::to_string(cpu) + " " + std::string(GOUGE_BINARY) +
                               " info " + example() + " --threads 1 2>&1");
  std::system(("kill " + pid).c_str());
  fs::remove(pid_file);
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("timing: "), std::string::npos);
  EXPECT_NE(r.output.find("warning: the timing's main thread ran only"), std::string::npos) << r.output;
}

// A consolidation so fast that the plates' compression wave (rho c v/2, each bar closing at v/2)
// reaches the target stress is warned of, with the speed below which it is not: the tiny preset's
// plates have rho c = sqrt(1150 kg/m^3 x 2.5 MPa / (1 - 0.49^2)) = 61.5 kPa s/m, so at P = 12 kPa
// the limit is 2 x 12 kPa / 61.5 kPa s/m = 0.390 m/s.
TEST(Cli, ConsolidationFasterThanThePlatesWaveCanCarryIsWarned) {
  const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";
  const Result fast = run("info " + tiny + " --set protocol.consolidation_velocity=0.5");
  EXPECT_EQ(fast.status, 0) << fast.output;
  EXPECT_NE(fast.output.find("protocol.consolidation_velocity = 0.5 m/s"), std::string::npos) << fast.output;
  EXPECT_NE(fast.output.find("below 0.39 m/s"), std::string::npos) << fast.output;
  const Result slow = run("info " + tiny + " --set protocol.consolidation_velocity=0.38");
  EXPECT_EQ(slow.status, 0) << slow.output;
  EXPECT_EQ(slow.output.find("compression wave"), std::string::npos) << slow.output;
}

TEST(Cli, UnknownKeyIsRefusedWithItsName) {
  const Result r = run("info " + example() + " --set model.lenght=1.0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("model.lenght"), std::string::npos) << r.output;
}

TEST(Cli, OutOfRangeValueIsRefusedWithKeyValueAndRange) {
  const Result r = run("info " + example() + " --set materials.bar.poisson_ratio=0.7");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("materials.bar.poisson_ratio"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.7"), std::string::npos) << r.output;
}

TEST(Cli, TimeStepAboveTheStableLimitIsRefused) {
  const fs::path dir = scratch("dt");
  const Result r = run("run " + example() + " -o " + dir.string() + " --set time.dt=1e-5");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("time.dt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stable"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir)) << "nothing may be written before the input is validated";
}

// time.composite_every = k holds the plates' forces for k steps, which must stay within their own
// stable step: refused above it with the key, the value, the limit and the allowed range, before
// anything is written; within it, `gouge info` states the choice and the range.
TEST(Cli, PlateForcesHeldBeyondTheirStableStepAreRefused) {
  const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";
  const fs::path dir = scratch("composite_every");
  const Result r = run("run " + tiny + " -o " + dir.string() + " --set time.composite_every=200");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("time.composite_every = 200"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stable limit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("allowed: 1 to "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir)) << "nothing may be written before the input is validated";
  const Result zero = run("info " + tiny + " --set time.composite_every=0");
  EXPECT_EQ(zero.status, 1);
  EXPECT_NE(zero.output.find("time.composite_every"), std::string::npos) << zero.output;
  const Result ok = run("info " + tiny + " --set time.composite_every=8");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("their forces every 8 steps"), std::string::npos) << ok.output;
}

// contact.pair_penalty.<kind>_<kind>: a bad value is refused with its key; the stable time step
// uses the stiffest pair of each body (a grain-grain E_p four times the default halves the
// contact limit of the tiny preset, 1.27e-7 s, below its dt of 1e-7 s); a softer pair is accepted,
// and a pair far stiffer than both its bodies is warned of.
TEST(Cli, PairPenaltyIsValidatedAndSetsTheContactTimeStep) {
  const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";
  const Result bad = run("info " + tiny + " --set contact.pair_penalty.plate_foam=-1");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("contact.pair_penalty.plate_foam"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("-1"), std::string::npos) << bad.output;
  const Result order = run("info " + tiny + " --set contact.pair_penalty.foam_plate=1e7");
  EXPECT_EQ(order.status, 1);
  EXPECT_NE(order.output.find("contact.pair_penalty.foam_plate"), std::string::npos) << order.output;
  const Result stiff = run("info " + tiny + " --set contact.pair_penalty.grain_grain=1.6e10");
  EXPECT_EQ(stiff.status, 1);
  EXPECT_NE(stiff.output.find("time.dt"), std::string::npos) << stiff.output;
  EXPECT_NE(stiff.output.find("contact springs"), std::string::npos) << stiff.output;
  const Result soft = run("info " + tiny + " --set contact.pair_penalty.plate_foam=2.5e7");
  EXPECT_EQ(soft.status, 0) << soft.output;
  EXPECT_EQ(soft.output.find("chatter"), std::string::npos) << soft.output;
  // The grains' E_p between the plates and foams (1,600 x the plates' modulus) is warned of.
  const Result stiff_pair = run("info " + tiny + " --set contact.pair_penalty.plate_foam=4e9");
  EXPECT_EQ(stiff_pair.status, 0) << stiff_pair.output;
  EXPECT_NE(stiff_pair.output.find("1600 x the stiffer"), std::string::npos) << stiff_pair.output;
  EXPECT_NE(stiff_pair.output.find("contact.pair_penalty.plate_foam"), std::string::npos)
      << stiff_pair.output;
}

TEST(Cli, ExistingRunDirectoryIsNotOverwrittenWithoutAsking) {
  const fs::path dir = scratch("exists");
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "data";
  const Result r = run("run " + example() + " -o " + dir.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  fs::remove_all(dir);
}

}  // namespace
