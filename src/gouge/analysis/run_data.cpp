#include "gouge/analysis/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gouge/core/error.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/hdf5_file.hpp"

namespace gouge::analysis {

namespace fs = std::filesystem;

FrictionSource friction_source_from_name(const std::string& name) {
  if (name == "top") return FrictionSource::top;
  if (name == "bottom") return FrictionSource::bottom;
  if (name == "mean") return FrictionSource::mean;
  fail("unknown friction source '{}': expected \"top\", \"bottom\" or \"mean\"", name);
}

const char* friction_source_name(FrictionSource f) {
  switch (f) {
    case FrictionSource::top:
      return "top";
    case FrictionSource::bottom:
      return "bottom";
    case FrictionSource::mean:
      return "mean";
  }
  return "top";
}

bool is_run_directory(const std::string& dir) {
  return fs::is_regular_file(fs::path(dir) / "timeseries.h5");
}

namespace {

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::string cur;
  for (char ch : text) {
    if (ch == ',') {
      names.push_back(cur);
      cur.clear();
    } else if (ch != ' ') {
      cur += ch;
    }
  }
  names.push_back(cur);
  return names;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

RunData read_run(const std::string& dir, double from, FrictionSource friction, double until) {
  RunData r;
  r.dir = dir;
  r.from = from;
  r.until = until;
  const fs::path d(dir);
  if (!fs::exists(d)) fail("run directory '{}' does not exist", dir);
  if (!fs::is_directory(d)) fail("'{}' is not a directory (expected a run directory)", dir);
  const fs::path ts = d / "timeseries.h5";
  if (!fs::exists(ts)) {
    fail(
        "'{}' is not a complete run directory: it has no timeseries.h5 (a run directory holds config.toml, "
        "log.txt and timeseries.h5, written by `gouge run`)",
        dir);
  }
  if (!fs::exists(d / "config.toml")) {
    fail(
        "'{}' is not a complete run directory: it has no config.toml (the resolved configuration that "
        "`gouge run` writes)",
        dir);
  }
  if (!(from >= 0.0) || !std::isfinite(from)) fail("the analysis start 'from' must be >= 0 s (got {})", from);
  if (!(until > from)) {
    fail("the analysis end 'until' must be later than its start 'from' = {} s of shear (got {} s)", from,
         until);
  }
  r.timeseries_path = ts.string();
  const H5File file = H5File::open_read(r.timeseries_path);
  const std::string where = r.timeseries_path;

  if (!file.has_attribute("file_format_version")) {
    fail("{}: no file_format_version attribute: not written by gouge, or by a version older than 0.1", where);
  }
  r.file_format_version = file.int_attribute("file_format_version");
  r.gouge_version = file.has_attribute("gouge_version") ? file.string_attribute("gouge_version") : "unknown";
  if (r.file_format_version != file_format_version) {
    fail(
        "{}: written by gouge {} in file format version {}; this gouge ({}) reads file format version {} "
        "only: analyse it with the gouge that wrote it",
        where, r.gouge_version, r.file_format_version, version_string, file_format_version);
  }

  // Attributes.
  std::vector<std::string> missing;
  auto required_double = [&](const char* name) {
    if (!file.has_attribute(name)) {
      missing.emplace_back(name);
      return nan;
    }
    return file.double_attribute(name);
  };
  auto optional_double = [&](const char* name) {
    return file.has_attribute(name) ? file.double_attribute(name) : nan;
  };
  r.dt = required_double("dt");
  r.shear_velocity = required_double("shear_velocity");
  r.sensor_spacing = required_double("sensor_spacing");
  // Counts are read as numbers: a writer may store them as int64 or as float64.
  if (file.has_attribute("record_every")) {
    r.record_every = std::llround(file.double_attribute("record_every"));
  } else {
    missing.emplace_back("record_every");
  }
  r.thickness = optional_double("thickness");
  r.normal_load = optional_double("normal_load");
  r.mean_grain_diameter = optional_double("mean_grain_diameter");
  r.model_height = optional_double("model_height");
  r.grain_density = optional_double("grain_density");
  if (file.has_attribute("sensors_per_row")) {
    r.sensors_per_row =
        static_cast<std::size_t>(std::max(0LL, std::llround(file.double_attribute("sensors_per_row"))));
  }
  if (!missing.empty()) {
    fail(
        "{}: missing file attribute(s) {}: not a fault-gouge run (the analysis needs the attributes that the "
        "fault-gouge case writes){}",
        where, join(missing),
        file.has_attribute("case") ? fmt::format("; this run is of case '{}'", file.string_attribute("case"))
                                   : std::string());
  }
  if (!(r.dt > 0.0) || r.record_every < 1) {
    fail("{}: dt = {} s and record_every = {} must be positive", where, r.dt, r.record_every);
  }
  if (!(r.shear_velocity != 0.0) || !std::isfinite(r.shear_velocity)) {
    fail("{}: shear_velocity = {} m/s: the analysis needs a non-zero shear velocity", where,
         r.shear_velocity);
  }

  // Datasets.
  const std::vector<std::string> needed = {
      "step",        "time", "phase", "friction_top", "friction_bottom", "kinetic_energy", "gouge_thickness",
      "sensor_top_x"};
  for (const std::string& name : needed) {
    if (!file.contains(name)) missing.push_back(name);
  }
  if (!missing.empty()) fail("{}: missing dataset(s) {}", where, join(missing));
  const H5Dataset phase_ds = file.open_dataset("phase");
  if (!phase_ds.has_attribute("phase_names"))
    fail("{}: the dataset 'phase' has no attribute phase_names", where);
  r.phase_names = split_names(phase_ds.string_attribute("phase_names"));
  const auto shear_it = std::find(r.phase_names.begin(), r.phase_names.end(), "shear");
  if (shear_it == r.phase_names.end()) {
    fail("{}: the phases of this run ({}) include no 'shear' phase", where, join(r.phase_names));
  }
  const auto shear_code = static_cast<std::int64_t>(shear_it - r.phase_names.begin());

  const std::vector<std::int64_t> step = read_int64s(file, "step");
  const std::vector<double> time = read_doubles(file, "time");
  const std::vector<std::int64_t> phase = read_int64s(file, "phase");
  const std::vector<double> mu_top = read_doubles(file, "friction_top");
  const std::vector<double> mu_bottom = read_doubles(file, "friction_bottom");
  const std::vector<double> ek = read_doubles(file, "kinetic_energy");
  const std::vector<double> h = read_doubles(file, "gouge_thickness");
  const H5Array<double> sx = read_double_array(file, "sensor_top_x");
  if (sx.dims.size() != 2)
    fail("{}: sensor_top_x has {} dimensions, expected 2 (records x sensors)", where, sx.dims.size());
  const std::size_t ns = sx.dims[1];
  if (ns == 0) fail("{}: sensor_top_x has no sensors", where);
  if (r.sensors_per_row != 0 && r.sensors_per_row != ns) {
    r.warnings.push_back(fmt::format("sensors_per_row = {} but sensor_top_x has {} columns; using {}",
                                     r.sensors_per_row, ns, ns));
  }
  r.sensors_per_row = ns;

  const std::size_t rows = std::min({step.size(), time.size(), phase.size(), mu_top.size(), mu_bottom.size(),
                                     ek.size(), h.size(), sx.dims[0]});
  const std::size_t most = std::max({step.size(), time.size(), phase.size(), mu_top.size(), mu_bottom.size(),
                                     ek.size(), h.size(), sx.dims[0]});
  if (rows != most) {
    r.warnings.push_back(fmt::format(
        "the datasets have between {} and {} records (a run being written or cut short): using the first {}",
        rows, most, rows));
  }
  r.rows_in_file = rows;
  if (rows == 0) fail("{}: no records yet", where);
  r.last_time = time[rows - 1];

  std::size_t first_shear = rows;
  for (std::size_t j = 0; j < rows; ++j) {
    if (phase[j] == shear_code) {
      if (first_shear == rows) first_shear = j;
      ++r.shear_rows;
    }
  }
  if (first_shear == rows) {
    std::vector<std::string> seen;
    for (std::size_t j = 0; j < rows; ++j) {
      const std::string name = phase[j] >= 0 && static_cast<std::size_t>(phase[j]) < r.phase_names.size()
                                   ? r.phase_names[static_cast<std::size_t>(phase[j])]
                                   : fmt::format("code {}", phase[j]);
      if (std::find(seen.begin(), seen.end(), name) == seen.end()) seen.push_back(name);
    }
    fail("{}: the run has not reached the shear phase (phases recorded: {}; last record at {} s)", where,
         join(seen), r.last_time);
  }
  // The shear phase began at the first shear record, or earlier by the record's phase_time when the
  // run records it (the time since the current phase began).
  r.shear_start_time = time[first_shear];
  if (file.contains("phase_time")) {
    const std::vector<double> phase_time = read_doubles(file, "phase_time");
    if (first_shear < phase_time.size() && std::isfinite(phase_time[first_shear]) &&
        phase_time[first_shear] >= 0.0) {
      r.shear_start_time -= phase_time[first_shear];
    }
  }
  // A small tolerance so that a record exactly at `from` (up to rounding of the time) is included.
  const double tol = 1e-9 * std::max(1.0, std::abs(r.shear_start_time + from));
  std::size_t first = rows;
  for (std::size_t j = first_shear; j < rows; ++j) {
    if (phase[j] == shear_code && time[j] - r.shear_start_time >= from - tol) {
      first = j;
      break;
    }
  }
  std::size_t last = first;  // one past the last shear record of the window
  while (last < rows && phase[last] == shear_code && time[last] - r.shear_start_time <= until + tol) ++last;
  if (last < rows && phase[last] != shear_code) {
    r.warnings.push_back(
        fmt::format("records after the shear phase (from {} s) are not analysed", time[last]));
  }
  if (std::isfinite(until) && last > first && (last == rows || phase[last] != shear_code) &&
      time[last - 1] - r.shear_start_time < until - tol) {
    r.warnings.push_back(
        fmt::format("the shear records end at {:.6g} s of shear, before the window's end 'until' = {} s: the "
                    "window ends there",
                    time[last - 1] - r.shear_start_time, until));
  }
  if (first == rows || last - first < 2) {
    fail(
        "{}: the run has {:.6g} s of shear ({} records) up to {} s; the analysis window starts at {} s of "
        "shear (--from / analysis.from){} and needs at least 2 records: nothing to analyse",
        where, time[rows - 1] - r.shear_start_time, r.shear_rows, r.last_time, from,
        std::isfinite(until) ? fmt::format(", ends at {} s (--until / analysis.until)", until)
                             : std::string());
  }
  r.first_row = first;
  const auto b = static_cast<std::ptrdiff_t>(first);
  const auto e = static_cast<std::ptrdiff_t>(last);
  r.step.assign(step.begin() + b, step.begin() + e);
  r.time.assign(time.begin() + b, time.begin() + e);
  r.friction_top.assign(mu_top.begin() + b, mu_top.begin() + e);
  r.friction_bottom.assign(mu_bottom.begin() + b, mu_bottom.begin() + e);
  r.kinetic_energy.assign(ek.begin() + b, ek.begin() + e);
  r.gouge_thickness.assign(h.begin() + b, h.begin() + e);
  r.sensor_top_x.assign(sx.data.begin() + b * static_cast<std::ptrdiff_t>(ns),
                        sx.data.begin() + e * static_cast<std::ptrdiff_t>(ns));
  switch (friction) {
    case FrictionSource::top:
      r.friction = r.friction_top;
      break;
    case FrictionSource::bottom:
      r.friction = r.friction_bottom;
      break;
    case FrictionSource::mean:
      r.friction.resize(r.friction_top.size());
      for (std::size_t j = 0; j < r.friction.size(); ++j) {
        r.friction[j] = 0.5 * (r.friction_top[j] + r.friction_bottom[j]);
      }
      break;
  }
  if (quantile(r.friction, 0.5) < 0.0) {
    r.friction_sign = -1.0;
    for (double& m : r.friction) m = -m;
    r.warnings.push_back(
        fmt::format("the recorded {} friction coefficient is negative (opposite to the drive); "
                    "its magnitude is analysed",
                    friction_source_name(friction)));
  }
  for (double x : r.kinetic_energy) {
    if (!std::isfinite(x)) fail("{}: kinetic_energy holds a non-finite value in the window", where);
  }
  return r;
}

}  // namespace gouge::analysis
