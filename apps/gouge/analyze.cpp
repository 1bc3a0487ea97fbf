#include "analyze.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gouge/analysis/run_analysis.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/io/config.hpp"

namespace gouge {

namespace {

namespace fs = std::filesystem;
using namespace gouge::analysis;

// The run directories named by one argument: itself, or the run directories directly inside it.
std::vector<std::string> expand(const std::string& arg) {
  if (is_run_directory(arg)) return {arg};
  const fs::path p(arg);
  if (!fs::exists(p)) fail("run directory '{}' does not exist", arg);
  if (!fs::is_directory(p)) fail("'{}' is not a directory (expected a run directory)", arg);
  std::vector<std::string> runs;
  for (const fs::directory_entry& e : fs::directory_iterator(p)) {
    if (e.is_directory() && is_run_directory(e.path().string())) runs.push_back(e.path().string());
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) {
    // Let the run reader say what is missing.
    read_run(arg, 0.0);
  }
  return runs;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// summary.json is the analysis' file (DESIGN.md section 6). One that `gouge run` wrote (its step
// count and checks) is moved aside to run_summary.json; anything else is not replaced.
void make_room_for_summary(const fs::path& path) {
  if (!fs::exists(path)) return;
  const std::string text = read_text(path);
  if (text.find("\"kind\": \"gouge analysis\"") != std::string::npos) return;
  if (text.find("\"checks\":") != std::string::npos && text.find("\"gouge_version\":") != std::string::npos) {
    const fs::path aside = path.parent_path() / "run_summary.json";
    fs::rename(path, aside);
    logger()->warn("{} was written by `gouge run`: moved to {}", path.string(), aside.string());
    return;
  }
  fail("{} exists and was not written by `gouge analyze`; move it away to analyse this run", path.string());
}

std::string format_number(double v, const char* unit) {
  if (!std::isfinite(v)) return "n/a";
  return *unit ? fmt::format("{:.4g} {}", v, unit) : fmt::format("{:.4g}", v);
}

Json analyse_one(const std::string& dir, const AnalyzeOptions& o) {
  Config config = Config::from_file((fs::path(dir) / "config.toml").string());
  for (const std::string& s : o.overrides) {
    if (s.rfind("analysis.", 0) != 0) {
      fail("--set {}: gouge analyze takes analysis parameters only (--set analysis.KEY=VALUE)", s);
    }
    config.apply_override(s);
  }
  if (o.from) config.apply_override(fmt::format("analysis.from={:.17g}", *o.from));
  if (o.until) config.apply_override(fmt::format("analysis.until={:.17g}", *o.until));
  const AnalysisParams params = read_analysis_params(config);
  const RunData run = read_run(dir, params.from, params.friction, params.until);
  for (const std::string& w : run.warnings) logger()->warn("{}: {}", dir, w);
  const RunAnalysis r = analyse_run(run, params);

  const fs::path h5 = fs::path(dir) / "analysis.h5";
  const fs::path json = fs::path(dir) / "summary.json";
  make_room_for_summary(json);
  write_analysis_h5(h5.string(), run, params, r);
  Json summary = summary_json(run, params, r);
  write_text_file(json.string(), summary.dump());

  const double shear0 = run.time.front() - run.shear_start_time;
  const double shear1 = run.time.back() - run.shear_start_time;
  logger()->info(
      "{}: P = {}, shear {:.4g}-{:.4g} s ({} records, dt_s = {:.4g} s), delta = {:.4g} m", dir,
      (std::isfinite(run.normal_load) ? fmt::format("{:.6g} Pa", run.normal_load) : std::string("n/a")),
      shear0, shear1, run.rows(), r.record_interval, r.noise_threshold);
  logger()->info(
      "  moment: {} events ({} NC, {} C); power law p(M) ~ M^-alpha, alpha = {:.3f} +- {:.3f} for M >= {}",
      r.events_all, r.events_nc, r.events_c, r.power_law_all.exponent, r.power_law_all.standard_error,
      format_number(r.power_law_all.x_min, "m"));
  logger()->info("  friction median {:.4g}, kinetic energy median {}, thickness median {}",
                 r.box_friction.median, format_number(r.box_kinetic_energy.median, "J"),
                 format_number(r.box_thickness.median, "m"));
  logger()->info(
      "  slip rule on {} samples every {:.4g} s ({} records each, {}); {} slip samples, {} merged "
      "events ({} large); mean recurrence time {} ({} values)",
      r.slip_series.size(), r.slip_series.sample_interval, r.slip_series.records_per_sample,
      sampling_method_name(r.slip_series.method), r.slips.slips.time.size(), r.slips.events.count(),
      std::count(r.slips.events.large.begin(), r.slips.events.large.end(), std::uint8_t{1}),
      format_number(r.ccdf_recurrence.mean, "s"), r.ccdf_recurrence.count);
  logger()->info("  inertial number {}; wrote {} and {}", format_number(r.inertial_number, ""), h5.string(),
                 json.string());
  return summary;
}

// The deepest directory that holds all of `dirs`.
fs::path common_parent(const std::vector<std::string>& dirs) {
  fs::path common;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const fs::path p = fs::weakly_canonical(fs::absolute(dirs[k])).parent_path();
    if (k == 0) {
      common = p;
      continue;
    }
    fs::path shared;
    auto a = common.begin();
    auto b = p.begin();
    for (; a != common.end() && b != p.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

}  // namespace

int command_analyze(const AnalyzeOptions& o) {
  // A run still being written holds a lock on its timeseries.h5; reading it needs no lock (the
  // writer flushes every record, and only whole records are read).
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 0);
  std::vector<std::string> runs;
  bool sweep_dir_given = false;
  for (const std::string& arg : o.run_dirs) {
    const std::vector<std::string> found = expand(arg);
    sweep_dir_given = sweep_dir_given || !is_run_directory(arg);
    runs.insert(runs.end(), found.begin(), found.end());
  }
  std::vector<Json> summaries;
  std::vector<std::string> analysed;
  int failures = 0;
  for (const std::string& dir : runs) {
    try {
      summaries.push_back(analyse_one(dir, o));
      analysed.push_back(dir);
    } catch (const Error& e) {
      if (runs.size() == 1) throw;
      logger()->error("{}", e.what());
      ++failures;
    }
  }
  if (summaries.size() >= 2) {
    fs::path out;
    if (!o.output_dir.empty()) {
      out = o.output_dir;
    } else if (o.run_dirs.size() == 1 && sweep_dir_given) {
      out = o.run_dirs.front();
    } else {
      out = common_parent(analysed);
    }
    fs::create_directories(out);
    const SweepTable table = sweep_table(summaries);
    write_text_file((out / "sweep_summary.json").string(), table.json.dump());
    write_text_file((out / "sweep_summary.csv").string(), table.csv);
    logger()->info("sweep of {} runs: wrote {} and {}", summaries.size(),
                   (out / "sweep_summary.json").string(), (out / "sweep_summary.csv").string());
  }
  if (failures > 0) {
    logger()->error("{} of {} runs could not be analysed", failures, runs.size());
    return 1;
  }
  return 0;
}

}  // namespace gouge
