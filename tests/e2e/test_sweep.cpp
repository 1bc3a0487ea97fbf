// End-to-end tests of `gouge sweep` (docs/sweep.md): a two-load sweep of the tiny fault-gouge preset
// runs its cases concurrently, each equal bit for bit to a direct `gouge run` with the same --set,
// and `gouge analyze` takes the sweep directory; an interrupted sweep resumes and runs only what
// is left; bad values are refused before any case starts; --slurm writes a job array whose tasks
// run their cases; a failing case is reported without stopping the others; a directory of another
// sweep is refused. The tiny runs are shortened with --set (faster consolidation, short shear);
// the tests of the sweep's bookkeeping use the sub-second wave_bar verification case.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gouge/io/hdf5_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gouge;

const std::string tiny = std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml";
const std::string wave_bar = std::string(GOUGE_SOURCE_DIR) + "/examples/verification/wave_bar.toml";
// The tiny preset in about 70,000 steps: consolidation at 0.4 m/s, a short load ramp and shear.
const std::vector<std::string> tiny_short = {"protocol.consolidation_velocity=0.4",
                                             "protocol.load_ramp_time=2e-4", "protocol.shear_duration=5e-4"};

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

Result gouge_cmd(const std::string& args) {
  const std::string cmd = std::string(GOUGE_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string sets(const std::vector<std::string>& assignments) {
  std::string out;
  for (const std::string& a : assignments) out += " --set " + a;
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A run directory's config.toml without its header comment (the resolved configuration).
std::vector<std::string> resolved_config(const fs::path& run_dir) {
  std::vector<std::string> lines = lines_of(read_file(run_dir / "config.toml"));
  if (!lines.empty() && lines.front().rfind('#', 0) == 0) lines.erase(lines.begin());
  return lines;
}

// The lines where two resolved configurations differ (both must have the same number of lines).
std::vector<std::string> differing_lines(const std::vector<std::string>& a,
                                         const std::vector<std::string>& b) {
  EXPECT_EQ(a.size(), b.size());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) out.push_back(a[i] + " | " + b[i]);
  }
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("gouge_e2e_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// Whether a finished run's checks all passed (the sweep exits non-zero when one did not).
bool checks_passed(const fs::path& run_dir) {
  const std::string s = read_file(run_dir / "run_summary.json");
  return !s.empty() && s.find("\"passed\": false") == std::string::npos;
}

// Every dataset of two time-series files, compared bit for bit; returns how many were compared.
std::size_t compare_bitwise(const fs::path& a_path, const fs::path& b_path) {
  const H5File a = H5File::open_read(a_path.string());
  const H5File b = H5File::open_read(b_path.string());
  std::size_t compared = 0;
  for (const std::string& name : a.dataset_names()) {
    if (name.front() == '_') continue;
    const auto x = read_double_array(a, name);
    const auto y = read_double_array(b, name);
    EXPECT_EQ(x.dims, y.dims) << name;
    if (x.data.size() != y.data.size()) continue;
    EXPECT_EQ(std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)), 0)
        << name << " differs between " << a_path << " and " << b_path;
    ++compared;
  }
  return compared;
}

TEST(SweepOnTwoCores, TwoLoadsRunConcurrentlyAndEqualDirectRuns) {
  const fs::path dir = scratch("two");
  const std::string common = sets(tiny_short);
  // --fixed-threads: the last case is compared bit for bit with a 1-thread run below, energy sums
  // included (a case given more threads adds those in another order).
  const Result r = gouge_cmd("sweep " + tiny + " --set protocol.normal_load=20e3,28e3" + common +
                             " --jobs 2 --threads-per-job 1 --fixed-threads -o " + dir.string());
  std::printf("%s", r.output.c_str());
  const fs::path a = dir / "normal_load=20e3";
  const fs::path b = dir / "normal_load=28e3";
  ASSERT_TRUE(fs::is_regular_file(a / "run_summary.json")) << r.output;
  ASSERT_TRUE(fs::is_regular_file(b / "run_summary.json")) << r.output;
  EXPECT_EQ(r.status, checks_passed(a) && checks_passed(b) ? 0 : 1) << r.output;
  // Both ran at once, each with its own log.
  EXPECT_NE(r.output.find("2 running: normal_load=20e3; normal_load=28e3"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "logs" / "normal_load=20e3.log"));
  EXPECT_TRUE(fs::is_regular_file(dir / "logs" / "normal_load=28e3.log"));
  EXPECT_NE(read_file(dir / "sweep.log").find("sweep: case normal_load=28e3 finished"), std::string::npos);

  // The manifest: the cases with their overrides, seeds and status, and the command line.
  const std::string manifest = read_file(dir / "sweep.json");
  std::printf("%s", manifest.c_str());
  EXPECT_NE(manifest.find("\"kind\": \"gouge sweep manifest\""), std::string::npos);
  EXPECT_NE(manifest.find("--set protocol.normal_load=20e3,28e3"), std::string::npos);
  EXPECT_NE(
      manifest.find("\"overrides\": [\"protocol.normal_load=28e3\", \"protocol.consolidation_velocity=0.4\""),
      std::string::npos)
      << manifest;
  EXPECT_EQ(count(manifest, "\"seed\": 1,"), 2u) << manifest;
  EXPECT_EQ(count(manifest, "\"status\": \"finished\""), checks_passed(a) && checks_passed(b) ? 2u : 1u);

  // The resolved configurations differ in the swept key only.
  const std::vector<std::string> diff = differing_lines(resolved_config(a), resolved_config(b));
  ASSERT_EQ(diff.size(), 1u);
  EXPECT_EQ(diff[0], "normal_load = 20000.0 | normal_load = 28000.0");

  // A case equals a direct `gouge run` with the same --set, bit for bit.
  const fs::path direct = scratch("direct");
  ASSERT_EQ(gouge_cmd("run " + tiny + " -o " + direct.string() +
                      " --threads 1 --set protocol.normal_load=28e3" + common)
                .status,
            checks_passed(b) ? 0 : 3);
  const std::size_t compared = compare_bitwise(b / "timeseries.h5", direct / "timeseries.h5");
  std::printf("sweep case normal_load=28e3 against a direct run: %zu datasets equal bit for bit\n", compared);
  EXPECT_GT(compared, 20u);

  // `gouge analyze` takes the sweep directory: every case, and the table against normal load.
  const Result an = gouge_cmd("analyze " + dir.string() + " --from 0");
  std::printf("%s", an.output.c_str());
  ASSERT_EQ(an.status, 0) << an.output;
  EXPECT_TRUE(fs::is_regular_file(a / "summary.json"));
  EXPECT_TRUE(fs::is_regular_file(b / "analysis.h5"));
  const std::string table = read_file(dir / "sweep_summary.json");
  EXPECT_NE(table.find("\"kind\": \"gouge sweep\""), std::string::npos);
  EXPECT_NE(table.find("20000"), std::string::npos) << table;
  EXPECT_NE(table.find("28000"), std::string::npos) << table;
  EXPECT_EQ(lines_of(read_file(dir / "sweep_summary.csv")).size(), 3u);  // header and two runs
  fs::remove_all(direct);
  fs::remove_all(dir);
}

TEST(SweepOnTwoCores, TheLastCaseGetsTheIdleCores) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs 2 cores";
  // A short and a long case, 1 thread each: when the short one is done, the long one writes a
  // checkpoint and goes on with 2 threads (once it has logged its progress, here every second; the
  // long case takes about 10 s on one thread, the short one 2 s).
  const fs::path dir = scratch("widen");
  const std::string common = sets({"protocol.consolidation_velocity=0.4", "protocol.load_ramp_time=2e-4"});
  const Result r = gouge_cmd("sweep " + tiny + " --set protocol.shear_duration=5e-4,0.02" + common +
                             " --jobs 2 --threads-per-job 1 --progress-every 1 -o " + dir.string());
  std::printf("%s", r.output.c_str());
  const fs::path long_case = dir / "shear_duration=0.02";
  ASSERT_TRUE(fs::is_regular_file(long_case / "run_summary.json")) << r.output;
  EXPECT_EQ(r.status, checks_passed(dir / "shear_duration=5e-4") && checks_passed(long_case) ? 0 : 1);
  EXPECT_NE(r.output.find("1 of 2 cores idle: case shear_duration=0.02"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("case shear_duration=0.02 resumes from its checkpoint with 2 threads"),
            std::string::npos)
      << r.output;
  const std::string log = read_file(dir / "logs" / "shear_duration=0.02.log");
  EXPECT_EQ(count(log, "# gouge sweep: "), 2u);
  EXPECT_NE(log.find("run --resume " + long_case.string() + " --threads 2"), std::string::npos) << log;
  EXPECT_NE(read_file(dir / "sweep.json").find("\"threads\": 2"), std::string::npos);

  // Against a direct 1-thread run: the positions, forces and friction bit for bit; the sums over the
  // model (energies, works) were added in another order on 2 threads, within 1e-9 of their largest.
  const fs::path direct = scratch("widen_direct");
  ASSERT_EQ(gouge_cmd("run " + tiny + " -o " + direct.string() +
                      " --threads 1 --set protocol.shear_duration=0.02" + common)
                .status,
            checks_passed(long_case) ? 0 : 3);
  const H5File a = H5File::open_read((long_case / "timeseries.h5").string());
  const H5File b = H5File::open_read((direct / "timeseries.h5").string());
  std::size_t identical = 0, sums = 0;
  for (const std::string& name : a.dataset_names()) {
    if (name.front() == '_') continue;
    const auto x = read_double_array(a, name);
    const auto y = read_double_array(b, name);
    ASSERT_EQ(x.dims, y.dims) << name;
    if (name.find("energy") != std::string::npos || name.find("work") != std::string::npos ||
        name.find("dissipation") != std::string::npos) {
      double scale = 0.0, diff = 0.0;
      for (std::size_t i = 0; i < x.data.size(); ++i) {
        scale = std::max(scale, std::abs(x.data[i]));
        diff = std::max(diff, std::abs(x.data[i] - y.data[i]));
      }
      EXPECT_LE(diff, 1e-9 * std::max(scale, 1e-12)) << name;
      ++sums;
    } else {
      EXPECT_EQ(std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)), 0) << name;
      ++identical;
    }
  }
  std::printf("widened case against a direct 1-thread run: %zu datasets identical, %zu sums within 1e-9\n",
              identical, sums);
  EXPECT_GT(identical, 20u);
  fs::remove_all(direct);
  fs::remove_all(dir);
}

// Starts `gouge sweep ARGS` with its output in `log`; returns its process id.
pid_t start_sweep(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(GOUGE_BINARY));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(GOUGE_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

TEST(Sweep, InterruptedSweepResumesOnlyTheRest) {
  const fs::path dir = scratch("interrupted");
  std::vector<std::string> args = {"sweep", tiny, "--set", "protocol.normal_load=20e3,28e3"};
  for (const std::string& s : tiny_short) {
    args.push_back("--set");
    args.push_back(s);
  }
  args.insert(args.end(), {"--jobs", "1", "-o", dir.string()});
  const std::size_t plain = args.size();  // the command without the option below
  args.insert(args.end(), {"--progress-every", "3"});
  const fs::path first_log = dir.string() + ".first.log";
  const pid_t pid = start_sweep(args, first_log);
  ASSERT_GT(pid, 0);
  // Stop the sweep with SIGTERM once the first case has finished and the second is relaxing.
  const fs::path first = dir / "normal_load=20e3";
  const fs::path second = dir / "normal_load=28e3";
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  bool stopped = false;
  while (!stopped) {
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (fs::exists(first / "run_summary.json") &&
        read_file(dir / "logs" / "normal_load=28e3.log").find("phase 'relax' begins") != std::string::npos) {
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      stopped = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(10));
  }
  const std::string out1 = read_file(first_log);
  std::printf("%s", out1.c_str());
  ASSERT_TRUE(stopped) << "the sweep finished before it could be interrupted";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_NE(out1.find("SIGTERM received: passing it to 1 running case"), std::string::npos);
  // The running case wrote a checkpoint on the forwarded signal and stopped unfinished.
  EXPECT_TRUE(fs::is_regular_file(second / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(second / "run_summary.json"));
  const std::string manifest = read_file(dir / "sweep.json");
  EXPECT_NE(manifest.find("\"status\": \"interrupted\""), std::string::npos) << manifest;
  const auto first_done = fs::last_write_time(first / "run_summary.json");

  // The same command again (without --progress-every, which the manifest recorded): the finished
  // case is skipped, the other resumes from its checkpoint.
  std::string again;
  for (std::size_t i = 1; i < plain; ++i) again += " " + args[i];
  const Result r = gouge_cmd("sweep" + again);
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.status, checks_passed(first) && checks_passed(second) ? 0 : 1) << r.output;
  EXPECT_NE(r.output.find("1 finished, 1 to resume, 0 to start"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("case normal_load=28e3 resumes from its checkpoint"), std::string::npos);
  EXPECT_EQ(r.output.find("case normal_load=20e3 starts"), std::string::npos);
  EXPECT_EQ(fs::last_write_time(first / "run_summary.json"), first_done);
  EXPECT_EQ(count(read_file(dir / "logs" / "normal_load=20e3.log"), "# gouge sweep: "), 1u);
  const std::string second_log = read_file(dir / "logs" / "normal_load=28e3.log");
  EXPECT_EQ(count(second_log, "# gouge sweep: "), 2u);
  EXPECT_NE(second_log.find("run --resume " + second.string() + " --threads 1 --progress-every 3"),
            std::string::npos)
      << second_log;
  EXPECT_NE(read_file(second / "log.txt").find("resumed from step"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(second / "run_summary.json"));

  // And once more: nothing left to run.
  const Result r3 = gouge_cmd("sweep --resume " + dir.string());
  EXPECT_NE(r3.output.find("2 finished, 0 to resume, 0 to start"), std::string::npos) << r3.output;
  fs::remove_all(dir);
  fs::remove(first_log);
}

// `gouge sweep --resume DIR --set protocol.shear_duration=T`: every case goes on to the longer shear
// (a finished one from the checkpoint at its end) and equals a sweep run with T from the start, bit
// for bit; the manifest records the new and the previous settings, and a sweep interrupted while it
// goes on finishes the cases that had not yet taken the new setting.
TEST(Sweep, ResumedWithALongerShearEqualsTheLongerSweep) {
  const fs::path dir = scratch("extend");
  const fs::path longer = scratch("longer");
  const std::string common = sets({"protocol.consolidation_velocity=0.4", "protocol.load_ramp_time=2e-4",
                                   "output.checkpoint_every=20000"});
  const std::string loads = " --set protocol.normal_load=20e3,28e3";
  // --fixed-threads throughout: a case widened to 2 threads adds its energy sums in another order.
  // The sweep's exit status: 1 when a case's closing checks failed (the shortened consolidation
  // overshoots its stress at some loads), which is not what is tested here.
  auto expected_status = [](const fs::path& sweep) {
    return checks_passed(sweep / "normal_load=20e3") && checks_passed(sweep / "normal_load=28e3") ? 0 : 1;
  };
  Result r = gouge_cmd("sweep " + tiny + loads + common +
                       " --set protocol.shear_duration=5e-4 --jobs 2 --fixed-threads -o " + dir.string());
  ASSERT_EQ(r.status, expected_status(dir)) << r.output;
  const std::size_t short_rows =
      read_double_array(H5File::open_read((dir / "normal_load=28e3" / "timeseries.h5").string()), "time")
          .data.size();

  // Not continuable: refused before anything changes.
  r = gouge_cmd("sweep --resume " + dir.string() + " --set protocol.normal_load=36e3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("only protocol.shear_duration may change"), std::string::npos) << r.output;
  r = gouge_cmd("sweep --resume " + dir.string() + " --set protocol.shear_duration=1e-3,2e-3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("takes one value of protocol.shear_duration, not a list"), std::string::npos)
      << r.output;

  const fs::path before = scratch("extend_before");
  fs::copy(dir / "normal_load=20e3", before, fs::copy_options::recursive);
  r = gouge_cmd("sweep --resume " + dir.string() +
                " --set protocol.shear_duration=1.5e-3 --jobs 2 --fixed-threads");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.status, expected_status(dir)) << r.output;
  EXPECT_EQ(count(r.output, "goes on with --set protocol.shear_duration=1.5e-3"), 2u) << r.output;
  // One case taken back to where it was before it went on (as a sweep stopped before that case had
  // started would leave it): the sweep resumed without --set takes it on to the new setting.
  fs::remove_all(dir / "normal_load=20e3");
  fs::copy(before, dir / "normal_load=20e3", fs::copy_options::recursive);
  fs::remove_all(before);
  r = gouge_cmd("sweep --resume " + dir.string() + " --fixed-threads");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.status, expected_status(dir)) << r.output;
  EXPECT_EQ(count(r.output, "goes on with --set protocol.shear_duration=1.5e-3"), 1u) << r.output;
  EXPECT_NE(r.output.find("1 finished, 1 to resume, 0 to start"), std::string::npos) << r.output;
  const std::string manifest = read_file(dir / "sweep.json");
  EXPECT_NE(manifest.find("\"overrides\": [\"protocol.normal_load=20e3,28e3\", "
                          "\"protocol.consolidation_velocity=0.4\", \"protocol.load_ramp_time=2e-4\", "
                          "\"output.checkpoint_every=20000\", \"protocol.shear_duration=1.5e-3\"]"),
            std::string::npos)
      << manifest;
  EXPECT_NE(manifest.find("\"previous_overrides\": [\"protocol.normal_load=20e3,28e3\""), std::string::npos)
      << manifest;
  EXPECT_EQ(count(manifest, "\"status\": \"finished\"") + count(manifest, "\"status\": \"checks_failed\""),
            2u)
      << manifest;

  // Against the sweep with 1.5e-3 s of shear from the start.
  r = gouge_cmd("sweep " + tiny + loads + common +
                " --set protocol.shear_duration=1.5e-3 --jobs 2 --fixed-threads -o " + longer.string());
  ASSERT_EQ(r.status, expected_status(longer)) << r.output;
  for (const char* c : {"normal_load=20e3", "normal_load=28e3"}) {
    const std::size_t compared = compare_bitwise(dir / c / "timeseries.h5", longer / c / "timeseries.h5");
    std::printf("%s extended against the longer sweep: %zu datasets equal bit for bit\n", c, compared);
    EXPECT_GT(compared, 20u);
    EXPECT_EQ(resolved_config(dir / c), resolved_config(longer / c)) << c;
  }
  const std::size_t rows =
      read_double_array(H5File::open_read((dir / "normal_load=28e3" / "timeseries.h5").string()), "time")
          .data.size();
  EXPECT_GT(rows, short_rows + 10);

  // Resumed again with nothing to do; with the same setting again, also nothing.
  r = gouge_cmd("sweep --resume " + dir.string() + " --fixed-threads");
  EXPECT_EQ(r.status, expected_status(dir)) << r.output;
  EXPECT_NE(r.output.find("2 finished, 0 to resume, 0 to start"), std::string::npos) << r.output;
  r = gouge_cmd("sweep --resume " + dir.string() + " --set protocol.shear_duration=1.5e-3");
  EXPECT_EQ(r.status, expected_status(dir)) << r.output;
  EXPECT_NE(r.output.find("is already the sweep's setting"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 finished, 0 to resume, 0 to start"), std::string::npos) << r.output;
  // The wall times survive the sweep processes: each case's total holds its first run and the
  // extension, more than its last attempt.
  const std::string last = read_file(dir / "sweep.json");
  for (const char* c : {"normal_load=20e3", "normal_load=28e3"}) {
    const auto at = last.find(std::string("\"name\": \"") + c + "\"");
    ASSERT_NE(at, std::string::npos) << last;
    const auto w = last.find("\"wall_time_s\": ", at);
    const auto t = last.find("\"wall_time_total_s\": ", at);
    ASSERT_NE(w, std::string::npos) << last;
    ASSERT_NE(t, std::string::npos) << last;
    const double wall = std::stod(last.substr(w + 15));
    const double total = std::stod(last.substr(t + 21));
    EXPECT_GT(wall, 0.0) << c;
    EXPECT_GT(total, wall) << c << ": " << last;
  }
  fs::remove_all(dir);
  fs::remove_all(longer);
}

TEST(Sweep, BadValueIsRefusedBeforeAnyCaseStarts) {
  const fs::path dir = scratch("bad");
  const Result r = gouge_cmd("sweep " + wave_bar + " --set pulse.velocity=0.01,-0.02 -o " + dir.string());
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("case velocity=-0.02"), std::string::npos);
  EXPECT_NE(r.output.find("pulse.velocity = -0.02"), std::string::npos);
  EXPECT_NE(r.output.find("must be > 0"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir)) << "nothing is written when a case is refused";

  const Result unknown =
      gouge_cmd("sweep " + wave_bar + " --set pulse.velocityy=0.01,0.02 -o " + dir.string());
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.output.find("pulse.velocityy"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("did you mean pulse.velocity?"), std::string::npos) << unknown.output;

  const Result empty = gouge_cmd("sweep " + wave_bar + " --set pulse.velocity=0.01,,0.02 -o " + dir.string());
  EXPECT_EQ(empty.status, 1);
  EXPECT_NE(empty.output.find("--set pulse.velocity=0.01,,0.02: an empty value in the list"),
            std::string::npos)
      << empty.output;

  const Result twice = gouge_cmd("sweep " + wave_bar + " --set pulse.velocity=0.01,0.01 -o " + dir.string());
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.output.find("the value 0.01 is listed twice"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Sweep, SlurmWritesAJobArrayOfTheCartesianProduct) {
  const fs::path dir = scratch("slurm");
  const Result r = gouge_cmd("sweep " + wave_bar +
                             " --set pulse.velocity=0.01,0.02 --set model.nx=100,150,200 --set model.ny=4"
                             " --threads-per-job 2 --slurm -o " +
                             dir.string());
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sbatch " + (dir / "sweep.slurm").string()), std::string::npos);
  const std::string script = read_file(dir / "sweep.slurm");
  std::printf("%s", script.c_str());
  EXPECT_NE(script.find("#SBATCH --array=0-5\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_EQ(std::system(("bash -n " + (dir / "sweep.slurm").string()).c_str()), 0);
  // Six cases, the first axis varying slowest, each with its resolved configuration, and nothing run.
  const std::vector<std::string> names = {"velocity=0.01,nx=100", "velocity=0.01,nx=150",
                                          "velocity=0.01,nx=200", "velocity=0.02,nx=100",
                                          "velocity=0.02,nx=150", "velocity=0.02,nx=200"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_NE(script.find("  " + names[i] + "  # " + std::to_string(i) + "\n"), std::string::npos)
        << names[i];
    EXPECT_TRUE(fs::is_regular_file(dir / names[i] / "config.toml")) << names[i];
    EXPECT_FALSE(fs::exists(dir / names[i] / "timeseries.h5"));
  }
  const std::vector<std::string> diff =
      differing_lines(resolved_config(dir / names[0]), resolved_config(dir / names[5]));
  ASSERT_EQ(diff.size(), 2u);
  EXPECT_EQ(diff[0], "nx = 100 | nx = 200");
  EXPECT_EQ(diff[1], "velocity = 0.01 | velocity = 0.02");

  // An array task runs its case (here outside Slurm), and again does nothing.
  const std::string task = "SLURM_ARRAY_TASK_ID=4 bash " + (dir / "sweep.slurm").string() + " > " +
                           (dir / "task4.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(task.c_str()), 0) << read_file(dir / "task4.txt");
  EXPECT_TRUE(checks_passed(dir / names[4]));
  EXPECT_EQ(std::system(task.c_str()), 0);
  EXPECT_NE(read_file(dir / "task4.txt").find("has finished"), std::string::npos);

  // The sweep can be finished locally: the case done by the array task is skipped.
  const Result local = gouge_cmd("sweep --resume " + dir.string() + " --jobs 2");
  std::printf("%s", local.output.c_str());
  EXPECT_EQ(local.status, 0) << local.output;
  EXPECT_NE(local.output.find("1 finished, 0 to resume, 5 to start; 2 at once, 2 threads each"),
            std::string::npos);
  for (const std::string& n : names) EXPECT_TRUE(checks_passed(dir / n)) << n;
  EXPECT_FALSE(fs::exists(dir / "logs" / (names[4] + ".log")));
  fs::remove_all(dir);
}

TEST(Sweep, FailingCaseIsReportedAndTheOthersFinish) {
  const fs::path dir = scratch("failing");
  const std::string cmd =
      "sweep " + wave_bar + " --set pulse.velocity=0.01,0.02,0.03 --set model.nx=100 -o " + dir.string();
  ASSERT_EQ(gouge_cmd(cmd + " --slurm").status, 0);
  // A case that cannot resume: its checkpoint is not an HDF5 file.
  std::ofstream(dir / "velocity=0.01" / "checkpoint.h5") << "not a checkpoint\n";
  const Result r = gouge_cmd(cmd + " --jobs 2");
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.status, 1);
  const std::string log = (dir / "logs" / "velocity=0.01.log").string();
  EXPECT_NE(r.output.find("case velocity=0.01 failed (exit status 1: gouge: error: cannot open HDF5 file"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("log " + log), std::string::npos);
  EXPECT_NE(r.output.find("1 of 3 cases did not finish cleanly"), std::string::npos);
  EXPECT_TRUE(checks_passed(dir / "velocity=0.02"));
  EXPECT_TRUE(checks_passed(dir / "velocity=0.03"));
  const std::string manifest = read_file(dir / "sweep.json");
  EXPECT_EQ(count(manifest, "\"status\": \"finished\""), 2u);
  EXPECT_EQ(count(manifest, "\"status\": \"failed\""), 1u);
  EXPECT_NE(manifest.find("\"exit_status\": 1,"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Sweep, RefusesADirectoryOfAnotherSweep) {
  const fs::path dir = scratch("other");
  fs::create_directories(dir);
  const fs::path config = dir.string() + ".toml";
  fs::copy_file(wave_bar, config, fs::copy_options::overwrite_existing);
  const std::string base = "sweep " + config.string() + " --slurm -o " + dir.string();
  // Not empty and no manifest: not a sweep directory.
  std::ofstream(dir / "notes.txt") << "mine\n";
  Result r = gouge_cmd(base + " --set pulse.velocity=0.01,0.02");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("is not a sweep directory"), std::string::npos) << r.output;
  fs::remove(dir / "notes.txt");

  ASSERT_EQ(gouge_cmd(base + " --set pulse.velocity=0.01,0.02").status, 0);
  EXPECT_EQ(gouge_cmd(base + " --set pulse.velocity=0.01,0.02").status, 0) << "the same sweep again is fine";
  r = gouge_cmd(base + " --set pulse.velocity=0.01,0.03");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("records another sweep: --set pulse.velocity=0.01,0.02 there, --set "
                          "pulse.velocity=0.01,0.03 now"),
            std::string::npos)
      << r.output;
  r = gouge_cmd("sweep --resume " + dir.string() + " --set model.nx=100");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(
      r.output.find("--set model.nx=100 is not allowed with it (only protocol.shear_duration may change"),
      std::string::npos)
      << r.output;
  // The configuration file edited since: a change to the swept key does not matter, any other does.
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string text = read_file(config);
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
    std::ofstream(config) << text;
  };
  edit("velocity = 0.01", "velocity = 0.05");
  r = gouge_cmd(base + " --set pulse.velocity=0.01,0.02");
  EXPECT_EQ(r.status, 0) << r.output;
  edit("nx = 500", "nx = 400");
  r = gouge_cmd(base + " --set pulse.velocity=0.01,0.02");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("case velocity=0.01: its resolved configuration differs from the one in " +
                          (dir / "sweep.json").string()),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
  fs::remove(config);
}

}  // namespace
