// End-to-end tests of `gouge analyze`: the program on synthetic run directories (one run, a sweep
// directory, a run still being written by this process) and its refusals, with their exit status
// and messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../unit/test_analysis_synthetic_run.hpp"

namespace {

namespace fs = std::filesystem;
using gouge::test::SyntheticRun;

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

Result gouge_cmd(const std::string& args) {
  const std::string cmd = std::string(GOUGE_BINARY) + " " + args + " 2>&1";
  Result r{0, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gouge_e2e_analyze_" + name);
  fs::remove_all(p);
  return p;
}

TEST(Analyze, OneRun) {
  const fs::path dir = scratch("one");
  SyntheticRun().write(dir);
  const Result r = gouge_cmd("analyze " + dir.string() + " --from 0");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "analysis.h5"));
  const std::string summary = read_file(dir / "summary.json");
  EXPECT_NE(summary.find("\"events_c\": {\"value\": 10.0"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"from\": {\"value\": 0.0, \"unit\": \"s\"}"), std::string::npos);
  EXPECT_NE(r.output.find("20 events (10 NC, 10 C)"), std::string::npos) << r.output;
  // Analysing again replaces the files (summary.json is ours).
  EXPECT_EQ(gouge_cmd("analyze " + dir.string() + " --from 0 --set analysis.merge_gap=0").status, 0);
  EXPECT_NE(read_file(dir / "summary.json").find("\"merge_gap\": {\"value\": 0.0"), std::string::npos);
}

TEST(Analyze, SweepDirectory) {
  const fs::path root = scratch("sweep");
  SyntheticRun a, b;
  a.normal_load = 44e3;
  b.normal_load = 12e3;
  a.write(root / "p44");
  b.write(root / "p12");
  const Result r = gouge_cmd("analyze " + root.string() + " --from 0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string table = read_file(root / "sweep_summary.json");
  EXPECT_NE(table.find("\"values\": [12000.0, 44000.0]"), std::string::npos) << table;
  const std::string csv = read_file(root / "sweep_summary.csv");
  EXPECT_NE(csv.find("p12\""), std::string::npos);
  EXPECT_LT(csv.find("p12"), csv.find("p44"));
}

TEST(Analyze, RefusalsSayWhatIsWrong) {
  Result r = gouge_cmd("analyze /nonexistent/run");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;

  const fs::path empty = scratch("empty");
  fs::create_directories(empty);
  r = gouge_cmd("analyze " + empty.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("has no timeseries.h5"), std::string::npos) << r.output;

  const fs::path shortrun = scratch("short");
  SyntheticRun().write(shortrun);
  r = gouge_cmd("analyze " + shortrun.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("starts at 3 s of shear"), std::string::npos) << r.output;
  r = gouge_cmd("analyze " + shortrun.string() + " --from 0 --set model.rows=2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("analysis parameters only"), std::string::npos) << r.output;
  r = gouge_cmd("analyze " + shortrun.string() + " --from 0 --set analysis.coherence=paper");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("analysis.coherence"), std::string::npos) << r.output;

  // A summary.json that is neither the analysis' nor the run's own is not overwritten.
  std::ofstream(shortrun / "summary.json") << "{\"case\": \"wave_bar\"}\n";
  r = gouge_cmd("analyze " + shortrun.string() + " --from 0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("was not written by `gouge analyze`"), std::string::npos) << r.output;
  // The one `gouge run` writes (steps, checks) is moved aside.
  std::ofstream(shortrun / "summary.json") << "{\n  \"gouge_version\": \"0.1.0\",\n  \"checks\": [\n  ]\n}\n";
  r = gouge_cmd("analyze " + shortrun.string() + " --from 0");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_file(shortrun / "run_summary.json").find("\"checks\""), std::string::npos);
  EXPECT_NE(read_file(shortrun / "summary.json").find("gouge analysis"), std::string::npos);
}

TEST(Analyze, RunStillBeingWritten) {
  const fs::path dir = scratch("progress");
  SyntheticRun s;
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << s.config_text;
  // This process keeps the time series open for writing (as a running `gouge run` does) while the
  // program reads it.
  gouge::TimeSeriesWriter ts = gouge::TimeSeriesWriter::create((dir / "timeseries.h5").string());
  s.declare(ts);
  std::size_t written = 0;
  for (const SyntheticRun::Row& row : s.rows()) {
    if (written == 120) break;
    ts.set_int("step", static_cast<std::int64_t>(written));
    ts.set_scalar("time", row.time);
    ts.set_int("phase", row.phase);
    ts.set_scalar("friction_top", row.mu);
    ts.set_scalar("friction_bottom", row.mu);
    ts.set_scalar("kinetic_energy", row.ek);
    ts.set_scalar("gouge_thickness", row.h);
    for (const char* n : {"sensor_top_x", "sensor_top_y", "sensor_bottom_x", "sensor_bottom_y"}) {
      ts.set_vector(n, row.x);
    }
    ts.commit_row();
    SyntheticRun::name_phases(ts);
    ++written;
  }
  const Result r = gouge_cmd("analyze " + dir.string() + " --from 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_file(dir / "summary.json").find("\"rows_in_file\": {\"value\": 120.0"), std::string::npos);
}

}  // namespace
