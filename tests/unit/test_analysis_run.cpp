// Tests of the analysis of a whole run: reading a run directory (window selection and refusals with
// their messages), the [analysis] parameters, the results on a synthetic run whose events are known,
// the two output files, and the sweep table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/errors.hpp"
#include "gouge/analysis/json.hpp"
#include "gouge/analysis/run_analysis.hpp"
#include "gouge/core/error.hpp"
#include "gouge/io/config.hpp"
#include "gouge/io/hdf5_file.hpp"
#include "test_analysis_synthetic_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gouge::analysis;
using gouge::test::SyntheticRun;

using gouge::test::error_of;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gouge_test_analysis_" + name);
  fs::remove_all(p);
  return p;
}

TEST(AnalysisRun, ReadsTheShearWindow) {
  const fs::path dir = scratch("window");
  SyntheticRun s;
  s.write(dir);
  const double dts = s.record_interval();
  RunData r = read_run(dir.string(), 0.0);
  EXPECT_EQ(r.rows_in_file, s.pre_rows + s.shear_rows);
  EXPECT_EQ(r.shear_rows, s.shear_rows);
  EXPECT_EQ(r.rows(), s.shear_rows);
  EXPECT_EQ(r.first_row, s.pre_rows);
  EXPECT_NEAR(r.shear_start_time, static_cast<double>(s.pre_rows) * dts, 1e-12);
  EXPECT_EQ(r.sensors_per_row, s.sensors);
  EXPECT_EQ(r.sensor_top_x.size(), s.shear_rows * s.sensors);
  EXPECT_DOUBLE_EQ(r.normal_load, 28e3);
  EXPECT_EQ(r.phase_names.back(), "shear");
  // From 0.1 s of shear: 50 records later.
  r = read_run(dir.string(), 0.1);
  EXPECT_EQ(r.first_row, s.pre_rows + 50);
  EXPECT_EQ(r.rows(), s.shear_rows - 50);
  EXPECT_NEAR(r.time.front() - r.shear_start_time, 0.1, 1e-12);
  // Up to 0.3 s of shear: records 50 to 150 of the shear phase, both ends included.
  r = read_run(dir.string(), 0.1, FrictionSource::top, 0.3);
  EXPECT_EQ(r.first_row, s.pre_rows + 50);
  EXPECT_EQ(r.rows(), 101u);
  EXPECT_NEAR(r.time.back() - r.shear_start_time, 0.3, 1e-12);
  EXPECT_EQ(r.sensor_top_x.size(), 101u * s.sensors);
  EXPECT_TRUE(r.warnings.empty());
  // An end beyond the last record: the window ends there, with a warning.
  r = read_run(dir.string(), 0.1, FrictionSource::top, 10.0);
  EXPECT_EQ(r.rows(), s.shear_rows - 50);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_CONTAINS(r.warnings[0], "before the window's end 'until' = 10 s");
  // An end at or before the start, or a window of one record, is refused.
  EXPECT_CONTAINS(error_of([&] { read_run(dir.string(), 0.2, FrictionSource::top, 0.2); }), "'until'");
  EXPECT_CONTAINS(error_of([&] { read_run(dir.string(), 0.1, FrictionSource::top, 0.101); }),
                  "analysis.until");
}

TEST(AnalysisRun, RefusesWhatItCannotAnalyse) {
  EXPECT_CONTAINS(error_of([] { read_run("/nonexistent/run", 0.0); }), "does not exist");
  const fs::path empty = scratch("empty");
  fs::create_directories(empty);
  EXPECT_CONTAINS(error_of([&] { read_run(empty.string(), 0.0); }), "has no timeseries.h5");

  const fs::path noconfig = scratch("noconfig");
  SyntheticRun().write(noconfig);
  fs::remove(noconfig / "config.toml");
  EXPECT_CONTAINS(error_of([&] { read_run(noconfig.string(), 0.0); }), "has no config.toml");

  const fs::path version = scratch("version");
  SyntheticRun v;
  v.file_format_version = 2;
  v.write(version);
  const std::string msg = error_of([&] { read_run(version.string(), 0.0); });
  EXPECT_CONTAINS(msg, "file format version 2");
  EXPECT_CONTAINS(msg, "reads file format version 1");

  const fs::path nov = scratch("nov");
  SyntheticRun n;
  n.with_shear_velocity = false;
  n.write(nov);
  EXPECT_CONTAINS(error_of([&] { read_run(nov.string(), 0.0); }), "missing file attribute(s) shear_velocity");

  const fs::path noshear = scratch("noshear");
  SyntheticRun p;
  p.shear_rows = 0;
  p.write(noshear);
  EXPECT_CONTAINS(error_of([&] { read_run(noshear.string(), 0.0); }),
                  "has not reached the shear phase (phases recorded: consolidate, load, relax");

  const fs::path shortrun = scratch("short");
  SyntheticRun q;
  q.write(shortrun);
  const std::string m2 = error_of([&] { read_run(shortrun.string(), 3.0); });
  EXPECT_CONTAINS(m2, "the analysis window starts at 3 s of shear");
  EXPECT_CONTAINS(m2, "nothing to analyse");
}

TEST(AnalysisRun, RefusesAMissingDataset) {
  const fs::path dir = scratch("nodataset");
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << "";
  {
    gouge::TimeSeriesWriter ts = gouge::TimeSeriesWriter::create((dir / "timeseries.h5").string());
    for (const char* a : {"dt", "shear_velocity", "sensor_spacing"}) ts.file().set_double_attribute(a, 1.0);
    ts.file().set_int_attribute("record_every", 1);
    ts.add_scalar("time", "s", "");
    ts.set_scalar("time", 0.0);
    ts.commit_row();
  }
  const std::string msg = error_of([&] { read_run(dir.string(), 0.0); });
  EXPECT_CONTAINS(msg, "missing dataset(s) step, phase, friction_top");
}

TEST(AnalysisRun, ReadsARunInProgressUpToItsLastRecord) {
  const fs::path dir = scratch("progress");
  SyntheticRun s;
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << s.config_text;
  gouge::TimeSeriesWriter ts = gouge::TimeSeriesWriter::create((dir / "timeseries.h5").string());
  s.declare(ts);
  // Write only the first 60 rows, keep the writer open, and read.
  std::size_t written = 0;
  for (const SyntheticRun::Row& r : s.rows()) {
    if (written == 60) break;
    ts.set_int("step", static_cast<std::int64_t>(written));
    ts.set_scalar("time", r.time);
    ts.set_int("phase", r.phase);
    ts.set_scalar("friction_top", r.mu);
    ts.set_scalar("friction_bottom", r.mu);
    ts.set_scalar("kinetic_energy", r.ek);
    ts.set_scalar("gouge_thickness", r.h);
    ts.set_vector("sensor_top_x", r.x);
    ts.set_vector("sensor_top_y", r.x);
    ts.set_vector("sensor_bottom_x", r.x);
    ts.set_vector("sensor_bottom_y", r.x);
    ts.commit_row();
    SyntheticRun::name_phases(ts);
    ++written;
  }
  const RunData r = read_run(dir.string(), 0.0);
  EXPECT_EQ(r.rows_in_file, 60u);
  EXPECT_EQ(r.rows(), 60u - s.pre_rows);
}

TEST(AnalysisRun, ParametersFromTheAnalysisTable) {
  gouge::Config c =
      gouge::Config::from_string("[analysis]\nmerge_gap = 2\ncoherence = \"literal\"\n", "run.toml");
  c.apply_override("analysis.kinetic_energy_release_min=1e-9");
  const AnalysisParams p = read_analysis_params(c);
  EXPECT_EQ(p.slips.merge_gap, 2);
  EXPECT_EQ(p.coherence, Coherence::literal);
  EXPECT_DOUBLE_EQ(p.slips.kinetic_energy_release_min, 1e-9);
  EXPECT_DOUBLE_EQ(p.from, 3.0);
  EXPECT_DOUBLE_EQ(p.coherent_min_mean_slip, 3e-6);

  gouge::Config bad = gouge::Config::from_string("[analysis]\nmerge_gapp = 2\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(bad); }), "merge_gapp");
  gouge::Config neg = gouge::Config::from_string("[analysis]\nfrom = -1.0\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(neg); }), "analysis.from");
  EXPECT_TRUE(std::isinf(p.until));
  gouge::Config until = gouge::Config::from_string("[analysis]\nfrom = 0.1\nuntil = 0.4\n", "run.toml");
  EXPECT_DOUBLE_EQ(read_analysis_params(until).until, 0.4);
  gouge::Config early = gouge::Config::from_string("[analysis]\nfrom = 0.1\nuntil = 0.1\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(early); }), "analysis.until");
  gouge::Config choice = gouge::Config::from_string("[analysis]\nevent_time = \"peak\"\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(choice); }), "peak_kinetic_energy");
  // Other tables of the run's configuration are not the analysis' business.
  gouge::Config other = gouge::Config::from_string("[model]\nrows = 9\n", "run.toml");
  EXPECT_NO_THROW(read_analysis_params(other));
}

TEST(AnalysisRun, SyntheticRunHasTheKnownEvents) {
  const fs::path dir = scratch("known");
  SyntheticRun s;
  s.write(dir);
  AnalysisParams p;
  p.from = 0.0;
  const RunData run = read_run(dir.string(), p.from);
  const RunAnalysis r = analyse_run(run, p);
  const double dts = s.record_interval();
  EXPECT_NEAR(r.noise_threshold, 1.8 * s.shear_velocity * dts, 1e-18);
  // 400 intervals, 10 cycles of 40: 10 coherent slips of all 12 sensors and 10 non-coherent jumps.
  EXPECT_EQ(r.events_all, 20u);
  EXPECT_EQ(r.events_c, 10u);
  EXPECT_EQ(r.events_nc, 10u);
  const std::size_t first_slip = s.period - 1;
  EXPECT_NEAR(r.moments.moment[first_slip], 12 * 20e-6, 1e-15);
  EXPECT_EQ(r.moments.active[first_slip], 12);
  EXPECT_NEAR(r.moments.coherence[first_slip], std::sqrt(1.0 - 1.0 / 144.0), 1e-9);
  EXPECT_NEAR(r.moments.coherence[s.period / 2], std::sqrt(12.0) * 4.5 / 2.0, 1e-6);
  // Slips: the ten slip intervals; the last one ends the window, so it is cut; recurrence 40 records.
  EXPECT_EQ(r.slips.slips.time.size(), 10u);
  EXPECT_NEAR(r.ccdf_friction_drop.mean, 0.02, 1e-12);
  EXPECT_NEAR(r.ccdf_kinetic_energy_release.mean, 5e-6, 1e-18);
  EXPECT_NEAR(r.ccdf_thickness_drop.mean, 2e-6, 1e-15);
  EXPECT_EQ(r.slips.events.cut.back(), 1);
  ASSERT_EQ(r.slips.recurrence_time.size(), 7u);
  EXPECT_NEAR(r.ccdf_recurrence.mean, 40 * dts, 1e-12);
  std::printf(
      "synthetic run: %zu events (20: 10 C, 10 NC), %zu slips (10), mean recurrence %.6g s (%.6g s)\n",
      r.events_all, r.slips.slips.time.size(), r.ccdf_recurrence.mean, 40 * dts);
  // The drops are all equal: the correlations are undefined (NaN), with the count of the events.
  EXPECT_EQ(r.correlations[0].count, 10u);
  EXPECT_TRUE(std::isnan(r.correlations[0].pearson));
  // Inertial number I = (V/H) d / sqrt(P/rho).
  EXPECT_NEAR(r.inertial_number, (5e-4 / 0.52) * 1.4e-3 / std::sqrt(28e3 / 1150.0), 1e-15);
  // The sensitivity table: 4 gaps x 3 drops, all 0.08 s here.
  ASSERT_EQ(r.sensitivity_mean.size(), 12u);
  for (double m : r.sensitivity_mean) EXPECT_NEAR(m, 40 * dts, 1e-12);
}

TEST(AnalysisRun, AWindowEndingEarlyHoldsItsCyclesOnly) {
  // Records 0 to 200 of the shear phase: the slip intervals 39, 79, ..., 199, the last one at the
  // window's end (so it is cut), and one non-coherent jump per cycle.
  const fs::path dir = scratch("until");
  SyntheticRun s;
  s.write(dir);
  AnalysisParams p;
  p.from = 0.0;
  p.until = 200 * s.record_interval();
  const RunData run = read_run(dir.string(), p.from, p.friction, p.until);
  ASSERT_EQ(run.rows(), 201u);
  const RunAnalysis r = analyse_run(run, p);
  EXPECT_EQ(r.events_c, 5u);
  EXPECT_EQ(r.events_nc, 5u);
  EXPECT_EQ(r.slips.slips.time.size(), 5u);
  EXPECT_EQ(r.slips.events.cut.back(), 1);
  EXPECT_NEAR(r.ccdf_friction_drop.mean, 0.02, 1e-12);
  const Json summary = summary_json(run, p, r);
  EXPECT_NEAR(summary.find("window")->find("until")->find("value")->as_double(), p.until, 1e-15);
}

TEST(AnalysisRun, WritesBothFiles) {
  const fs::path dir = scratch("files");
  SyntheticRun().write(dir);
  AnalysisParams p;
  p.from = 0.0;
  const RunData run = read_run(dir.string(), p.from);
  const RunAnalysis r = analyse_run(run, p);
  write_analysis_h5((dir / "analysis.h5").string(), run, p, r);
  const Json summary = summary_json(run, p, r);
  write_text_file((dir / "summary.json").string(), summary.dump());

  const gouge::H5File f = gouge::H5File::open_read((dir / "analysis.h5").string());
  EXPECT_EQ(f.string_attribute("kind"), "gouge analysis");
  const gouge::H5Group m = f.open_group("moment");
  EXPECT_EQ(gouge::read_doubles(m, "moment").size(), 400u);
  EXPECT_EQ(m.open_dataset("moment").string_attribute("unit"), "m");
  EXPECT_EQ(gouge::read_doubles(f.open_group("events"), "recurrence_time").size(), 7u);
  const gouge::H5Array<double> sens =
      gouge::read_double_array(f.open_group("recurrence_sensitivity"), "mean");
  EXPECT_EQ(sens.dims, (std::vector<std::size_t>{4, 3}));

  std::ifstream in(dir / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_CONTAINS(text.str(), "\"kind\": \"gouge analysis\"");
  EXPECT_CONTAINS(text.str(), "\"events_c\": {\"value\": 10.0, \"unit\": \"\"}");
  EXPECT_CONTAINS(text.str(), "\"merge_gap\": {\"value\": 1.0, \"unit\": \"\"}");
  EXPECT_NEAR(summary.find("recurrence_time")->find("mean")->find("value")->as_double(), 0.08, 1e-12);
}

TEST(AnalysisRun, SlipIntervalIsRecordedAndChecked) {
  const fs::path dir = scratch("interval");
  SyntheticRun s;  // records every 2 ms, 401 shear records, a slip every 40 intervals
  s.write(dir);
  gouge::Config c = gouge::Config::from_string("[analysis]\nfrom = 0.0\ninterval = 4e-3\n", "run.toml");
  const AnalysisParams p = read_analysis_params(c);
  EXPECT_DOUBLE_EQ(p.interval, 4e-3);
  EXPECT_EQ(p.interval_method, SamplingMethod::mean);
  const RunData run = read_run(dir.string(), p.from);
  const RunAnalysis r = analyse_run(run, p);
  // 401 records in blocks of 2: 200 samples, 1 record left out. The moment keeps the records.
  EXPECT_EQ(r.slip_series.records_per_sample, 2u);
  EXPECT_EQ(r.slip_series.size(), 200u);
  EXPECT_EQ(r.slip_series.records_left_out, 1u);
  EXPECT_EQ(r.moments.moment.size(), 400u);
  EXPECT_NEAR(r.noise_threshold, 1.8 * s.shear_velocity * s.record_interval(), 1e-18);
  // Block k holds records 2k, 2k+1; the slips are records 40c+39 -> 40c+40 (c = 0..9), between blocks
  // 20c+19 and 20c+20, so each is one slip sample, its drop by hand: mean(mu, mu + 4e-4) -
  // mean(mu + 4e-4 - 0.02, mu + 8e-4 - 0.02) = 0.02 - 4e-4, with a kinetic-energy release of
  // (6e-6 + 1e-6)/2 - 1e-6 J. The tenth slip (record 400) is the record left out: 9 slips, the first
  // dropped, 7 recurrence times of 40 records between the other 8.
  ASSERT_EQ(r.slips.slips.time.size(), 9u);
  EXPECT_NEAR(r.slips.slips.friction_drop[0], 0.02 - 4e-4, 1e-12);
  EXPECT_NEAR(r.slips.slips.kinetic_energy_release[0], 2.5e-6, 1e-18);
  ASSERT_EQ(r.slips.recurrence_time.size(), 7u);
  EXPECT_NEAR(r.ccdf_recurrence.mean, 40 * s.record_interval(), 1e-12);

  write_analysis_h5((dir / "analysis.h5").string(), run, p, r);
  const Json summary = summary_json(run, p, r);
  EXPECT_DOUBLE_EQ(summary.find("parameters")->find("interval")->find("value")->as_double(), 4e-3);
  EXPECT_EQ(summary.find("parameters")->find("interval_method")->as_string(), "mean");
  EXPECT_DOUBLE_EQ(summary.find("slips")->find("sample_interval")->find("value")->as_double(), 4e-3);
  EXPECT_DOUBLE_EQ(summary.find("slips")->find("samples")->find("value")->as_double(), 200.0);
  EXPECT_DOUBLE_EQ(summary.find("seismic_moment")->find("sample_interval")->find("value")->as_double(),
                   s.record_interval());
  const gouge::H5File f = gouge::H5File::open_read((dir / "analysis.h5").string());
  EXPECT_DOUBLE_EQ(f.double_attribute("slip_sample_interval"), 4e-3);
  EXPECT_EQ(f.string_attribute("slip_sampling"), "mean");
  EXPECT_EQ(gouge::read_doubles(f.open_group("slip_series"), "friction").size(), 200u);
  EXPECT_EQ(gouge::read_doubles(f.open_group("intervals"), "friction_drop").size(), 199u);

  // Refusals, naming the key, the value and what is allowed.
  AnalysisParams q = p;
  q.interval = 3e-3;
  EXPECT_CONTAINS(error_of([&] { analyse_run(run, q); }),
                  "analysis.interval = 0.003 s is not a whole multiple");
  q.interval = 1e-3;
  EXPECT_CONTAINS(error_of([&] { analyse_run(run, q); }), "shorter than the record interval 0.002 s");
  q.interval = 2.0;  // 1000 records per sample for a window of 401
  EXPECT_CONTAINS(error_of([&] { analyse_run(run, q); }), "needs at least 2");
  gouge::Config neg = gouge::Config::from_string("[analysis]\ninterval = -2e-3\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(neg); }), "analysis.interval");
  gouge::Config method = gouge::Config::from_string("[analysis]\ninterval_method = \"avg\"\n", "run.toml");
  EXPECT_CONTAINS(error_of([&] { read_analysis_params(method); }), "mean");
}

TEST(AnalysisJson, DumpsNumbersStringsAndNulls) {
  Json j = Json::object();
  j["a"] = Json::quantity(0.1, "m");
  j["b"]["c"] = std::nan("");
  j["s"] = "quote \" and \\ and \n";
  j["n"] = Json::numbers({1.0, 2.5});
  j["t"] = true;
  const std::string text = j.dump();
  EXPECT_CONTAINS(text, "\"a\": {\"value\": 0.10000000000000001, \"unit\": \"m\"}");
  EXPECT_CONTAINS(text, "\"c\": null");
  EXPECT_CONTAINS(text, "\"s\": \"quote \\\" and \\\\ and \\n\"");
  EXPECT_CONTAINS(text, "\"n\": [1.0, 2.5]");
  EXPECT_CONTAINS(text, "\"t\": true");
}

TEST(AnalysisSweep, TabulatesAgainstNormalLoad) {
  auto summary = [](const char* dir, double load, double mean) {
    Json s = Json::object();
    s["run"]["dir"] = dir;
    s["run"]["normal_load"] = Json::quantity(load, "Pa");
    s["recurrence_time"]["mean"] = Json::quantity(mean, "s");
    s["parameters"]["from"] = Json::quantity(3.0, "s");
    return s;
  };
  const SweepTable t = sweep_table({summary("p44", 44e3, 0.9), summary("p12", 12e3, 0.3)});
  const Json* q = t.json.find("quantities")->find("recurrence_time.mean");
  ASSERT_NE(q, nullptr);
  EXPECT_CONTAINS(q->dump(), "\"values\": [0.29999999999999999, 0.90000000000000002]");
  EXPECT_EQ(t.json.find("quantities")->find("parameters.from"), nullptr);
  EXPECT_CONTAINS(
      t.csv, "run,run.normal_load [Pa],recurrence_time.mean [s]\n\"p12\",12000,0.3\n\"p44\",44000,0.9\n");
}

}  // namespace
