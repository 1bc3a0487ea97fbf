#include "gouge/analysis/run_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "gouge/analysis/inertial_number.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/config.hpp"

namespace gouge::analysis {

namespace {

const char* pdf_normalisation_name(PdfNormalisation n) {
  return n == PdfNormalisation::all ? "all" : "class";
}
const char* correlation_selection_name(CorrelationSelection s) {
  return s == CorrelationSelection::all ? "all" : "pair";
}

}  // namespace

AnalysisParams read_analysis_params(Config& config) {
  Config a = config.sub("analysis");
  AnalysisParams p;
  p.from = a.get_double("from", p.from, Range::non_negative(), "s");
  if (a.has("until")) {
    p.until = a.get_double("until", p.until, Range::greater_than(p.from), "s");
  }
  p.friction = friction_source_from_name(a.get_string("friction", "top", {"top", "bottom", "mean"}));
  p.noise_factor = a.get_double("noise_factor", p.noise_factor, Range::positive());
  p.noise_threshold = a.get_double("noise_threshold", p.noise_threshold, Range::non_negative(), "m");
  p.coherence = coherence_from_name(a.get_string("coherence", "spacing", {"spacing", "literal"}));
  p.coherence_max = a.get_double("coherence_max", p.coherence_max, Range::positive());
  p.coherent_min_mean_slip =
      a.get_double("coherent_min_mean_slip", p.coherent_min_mean_slip, Range::non_negative(), "m");
  p.pdf_bins_per_decade = a.get_int("pdf_bins_per_decade", p.pdf_bins_per_decade, Range::between(1, 100));
  p.pdf_normalisation = a.get_string("pdf_normalisation", "all", {"all", "class"}) == "all"
                            ? PdfNormalisation::all
                            : PdfNormalisation::per_class;
  p.power_law_x_min = a.get_double("power_law_x_min", p.power_law_x_min, Range::non_negative(), "m");
  p.power_law_min_tail = a.get_int("power_law_min_tail", p.power_law_min_tail, Range::at_least(2));
  p.interval = a.get_double("interval", p.interval, Range::non_negative(), "s");
  p.interval_method = sampling_method_from_name(a.get_string("interval_method", "mean", {"mean", "sample"}));
  SlipParams& s = p.slips;
  s.friction_drop_min = a.get_double("friction_drop_min", s.friction_drop_min, Range::non_negative());
  s.kinetic_energy_release_min =
      a.get_double("kinetic_energy_release_min", s.kinetic_energy_release_min, Range::non_negative(), "J");
  s.merge_gap = a.get_int("merge_gap", s.merge_gap, Range::between(0, 1000000));
  s.magnitude = event_magnitude_from_name(a.get_string("event_magnitude", "sum", {"sum", "peak_to_trough"}));
  s.time = event_time_from_name(a.get_string("event_time", "onset", {"onset", "peak_kinetic_energy"}));
  s.large = large_event_from_name(
      a.get_string("large_event", "friction_drop", {"friction_drop", "top_half_kinetic_energy"}));
  s.large_friction_drop_min =
      a.get_double("large_friction_drop_min", s.large_friction_drop_min, Range::non_negative());
  s.drop_first = a.get_bool("recurrence_drop_first", s.drop_first);
  s.drop_cut = a.get_bool("recurrence_drop_cut", s.drop_cut);
  std::vector<double> gaps_default(p.sensitivity_merge_gaps.begin(), p.sensitivity_merge_gaps.end());
  const std::vector<double> gaps =
      a.get_double_array("sensitivity_merge_gaps", gaps_default, Range::between(0, 1000000));
  p.sensitivity_merge_gaps.clear();
  for (double g : gaps) {
    if (g != std::floor(g))
      a.fail_at("sensitivity_merge_gaps", "every gap must be a whole number of intervals");
    p.sensitivity_merge_gaps.push_back(static_cast<std::int64_t>(g));
  }
  p.sensitivity_large_friction_drops = a.get_double_array(
      "sensitivity_large_friction_drops", p.sensitivity_large_friction_drops, Range::non_negative());
  p.correlation_selection = a.get_string("correlation_selection", "all", {"all", "pair"}) == "all"
                                ? CorrelationSelection::all
                                : CorrelationSelection::pair;
  a.check_no_unknown_keys();
  return p;
}

Json params_json(const AnalysisParams& p) {
  Json j = Json::object();
  j["from"] = Json::quantity(p.from, "s");
  j["until"] = Json::quantity(p.until, "s");  // null: to the last record
  j["friction"] = friction_source_name(p.friction);
  j["noise_factor"] = Json::quantity(p.noise_factor, "1");
  j["noise_threshold"] = Json::quantity(p.noise_threshold, "m");
  j["coherence"] = coherence_name(p.coherence);
  j["coherence_max"] = Json::quantity(p.coherence_max, "1");
  j["coherent_min_mean_slip"] = Json::quantity(p.coherent_min_mean_slip, "m");
  j["pdf_bins_per_decade"] = Json::quantity(static_cast<double>(p.pdf_bins_per_decade), "");
  j["pdf_normalisation"] = pdf_normalisation_name(p.pdf_normalisation);
  j["power_law_x_min"] = Json::quantity(p.power_law_x_min, "m");
  j["power_law_min_tail"] = Json::quantity(static_cast<double>(p.power_law_min_tail), "");
  j["interval"] = Json::quantity(p.interval, "s");
  j["interval_method"] = sampling_method_name(p.interval_method);
  j["friction_drop_min"] = Json::quantity(p.slips.friction_drop_min, "1");
  j["kinetic_energy_release_min"] = Json::quantity(p.slips.kinetic_energy_release_min, "J");
  j["merge_gap"] = Json::quantity(static_cast<double>(p.slips.merge_gap), "");
  j["event_magnitude"] = event_magnitude_name(p.slips.magnitude);
  j["event_time"] = event_time_name(p.slips.time);
  j["large_event"] = large_event_name(p.slips.large);
  j["large_friction_drop_min"] = Json::quantity(p.slips.large_friction_drop_min, "1");
  j["recurrence_drop_first"] = p.slips.drop_first;
  j["recurrence_drop_cut"] = p.slips.drop_cut;
  std::vector<double> gaps(p.sensitivity_merge_gaps.begin(), p.sensitivity_merge_gaps.end());
  j["sensitivity_merge_gaps"] = Json::numbers(gaps);
  j["sensitivity_large_friction_drops"] = Json::numbers(p.sensitivity_large_friction_drops);
  j["correlation_selection"] = correlation_selection_name(p.correlation_selection);
  return j;
}

CcdfSummary positive_ccdf(const std::vector<double>& values) {
  std::vector<double> pos;
  for (double v : values) {
    if (v > 0.0 && std::isfinite(v)) pos.push_back(v);
  }
  CcdfSummary c;
  c.ccdf = ccdf(pos);
  c.mean = mean(pos);
  c.mean_all = mean(values);
  c.count = pos.size();
  c.excluded = values.size() - pos.size();
  return c;
}

std::vector<LogCorrelation> log_correlations(const std::vector<double>& dmu, const std::vector<double>& dk,
                                             const std::vector<double>& dh, CorrelationSelection sel) {
  const std::vector<const std::vector<double>*> series = {&dmu, &dk, &dh};
  const char* names[] = {"friction_drop", "kinetic_energy_release", "thickness_drop"};
  const std::size_t n = std::min({dmu.size(), dk.size(), dh.size()});
  std::vector<LogCorrelation> out;
  const std::pair<int, int> pairs[] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& [a, b] : pairs) {
    std::vector<double> x, y, log_x, log_y;
    for (std::size_t i = 0; i < n; ++i) {
      const double va = (*series[static_cast<std::size_t>(a)])[i];
      const double vb = (*series[static_cast<std::size_t>(b)])[i];
      const bool ok = sel == CorrelationSelection::all ? (dmu[i] > 0.0 && dk[i] > 0.0 && dh[i] > 0.0)
                                                       : (va > 0.0 && vb > 0.0);
      if (!ok) continue;
      x.push_back(va);
      y.push_back(vb);
      log_x.push_back(std::log10(va));
      log_y.push_back(std::log10(vb));
    }
    LogCorrelation c;
    c.x = names[a];
    c.y = names[b];
    c.count = x.size();
    c.pearson = pearson(log_x, log_y);
    // Ranks do not change under log10; ranking the values themselves keeps exact ties exact.
    c.spearman = spearman(x, y);
    out.push_back(c);
  }
  return out;
}

RunAnalysis analyse_run(const RunData& run, const AnalysisParams& p) {
  RunAnalysis r;
  const std::size_t rows = run.rows();
  const std::size_t ns = run.sensors_per_row;
  r.record_interval = run.record_interval();
  r.noise_threshold = p.noise_threshold > 0.0
                          ? p.noise_threshold
                          : p.noise_factor * std::abs(run.shear_velocity) * r.record_interval;

  // Seismic moment.
  MomentParams mp;
  mp.noise_threshold = r.noise_threshold;
  mp.drive_direction = run.shear_velocity >= 0.0 ? 1.0 : -1.0;
  mp.sensor_spacing = run.sensor_spacing;
  mp.coherence = p.coherence;
  mp.coherence_max = p.coherence_max;
  mp.coherent_min_mean_slip = p.coherent_min_mean_slip;
  r.moments = seismic_moments(run.sensor_top_x, rows, ns, mp);
  r.moment_time.assign(run.time.begin() + 1, run.time.end());
  std::vector<double> m_all, m_nc, m_c;
  for (std::size_t k = 0; k < r.moments.moment.size(); ++k) {
    const MomentClass c = r.moments.event_class[k];
    if (c == MomentClass::none) continue;
    m_all.push_back(r.moments.moment[k]);
    (c == MomentClass::coherent ? m_c : m_nc).push_back(r.moments.moment[k]);
  }
  r.events_all = m_all.size();
  r.events_nc = m_nc.size();
  r.events_c = m_c.size();
  std::vector<double> edges;
  if (!m_all.empty()) {
    const auto [lo, hi] = std::minmax_element(m_all.begin(), m_all.end());
    edges = log_bin_edges(*lo, *hi, static_cast<int>(p.pdf_bins_per_decade));
  }
  const bool by_all = p.pdf_normalisation == PdfNormalisation::all;
  r.pdf_all = binned_pdf(m_all, edges, static_cast<double>(m_all.size()));
  r.pdf_nc = binned_pdf(m_nc, edges, static_cast<double>(by_all ? m_all.size() : m_nc.size()));
  r.pdf_c = binned_pdf(m_c, edges, static_cast<double>(by_all ? m_all.size() : m_c.size()));
  PowerLawOptions po;
  po.x_min = p.power_law_x_min;
  po.min_tail = static_cast<std::size_t>(p.power_law_min_tail);
  r.power_law_all = fit_power_law(m_all, po);
  r.power_law_nc = fit_power_law(m_nc, po);
  r.log_normal_c = fit_log_normal(m_c);

  // Macroscopic time series.
  r.box_friction = boxplot(run.friction);
  r.box_kinetic_energy = boxplot(run.kinetic_energy);
  r.box_thickness = boxplot(run.gouge_thickness);

  // Slips, events, recurrence: on the records, or on their block means (or every n-th record) at
  // analysis.interval. The seismic moment above keeps the records (delta = noise_factor V Dt_s).
  r.slip_series =
      slip_series(run.time, run.friction, run.kinetic_energy, run.gouge_thickness,
                  records_per_sample(p.interval, r.record_interval), r.record_interval, p.interval_method);
  const SlipSeries& ss = r.slip_series;
  SlipParams sp = p.slips;
  sp.take_spread_drop = ss.method == SamplingMethod::mean && ss.records_per_sample > 1;
  r.slips = analyse_slips(ss.time, ss.friction, ss.kinetic_energy, ss.thickness, sp);
  const Slips& s = r.slips.slips;
  const SlipEvents& e = r.slips.events;
  r.ccdf_friction_drop = positive_ccdf(s.friction_drop);
  r.ccdf_kinetic_energy_release = positive_ccdf(s.kinetic_energy_release);
  r.ccdf_thickness_drop = positive_ccdf(s.thickness_drop);
  r.ccdf_event_friction_drop = positive_ccdf(e.friction_drop);
  r.ccdf_event_kinetic_energy_release = positive_ccdf(e.kinetic_energy_release);
  r.ccdf_event_thickness_drop = positive_ccdf(e.thickness_drop);
  r.ccdf_recurrence = positive_ccdf(r.slips.recurrence_time);
  r.correlations =
      log_correlations(s.friction_drop, s.kinetic_energy_release, s.thickness_drop, p.correlation_selection);
  r.event_correlations =
      log_correlations(e.friction_drop, e.kinetic_energy_release, e.thickness_drop, p.correlation_selection);
  for (std::int64_t gap : p.sensitivity_merge_gaps) {
    for (double drop : p.sensitivity_large_friction_drops) {
      SlipParams q = sp;
      q.merge_gap = gap;
      q.large = LargeEvent::friction_drop;
      q.large_friction_drop_min = drop;
      const SlipAnalysis a = analyse_slips(ss.time, ss.friction, ss.kinetic_energy, ss.thickness, q);
      r.sensitivity_mean.push_back(mean(a.recurrence_time));
      r.sensitivity_count.push_back(static_cast<std::int64_t>(a.recurrence_time.size()));
    }
  }

  // Inertial number.
  const InertialNumberInputs in{run.shear_velocity, run.model_height, run.mean_grain_diameter,
                                run.normal_load, run.grain_density};
  if (std::isfinite(in.model_height) && in.model_height > 0.0) r.shear_rate = shear_rate(in);
  if (std::isfinite(inertial_number(in))) r.inertial_number = inertial_number(in);
  return r;
}

// ---- summary.json ----

namespace {

Json box_json(const BoxplotStats& b, const char* unit) {
  Json j = Json::object();
  j["count"] = Json::count(b.count);
  j["q1"] = Json::quantity(b.q1, unit);
  j["median"] = Json::quantity(b.median, unit);
  j["q3"] = Json::quantity(b.q3, unit);
  j["iqr"] = Json::quantity(b.iqr, unit);
  j["whisker_low"] = Json::quantity(b.whisker_low, unit);
  j["whisker_high"] = Json::quantity(b.whisker_high, unit);
  j["data_low"] = Json::quantity(b.data_low, unit);
  j["data_high"] = Json::quantity(b.data_high, unit);
  j["outliers"] = Json::count(b.outliers);
  j["min"] = Json::quantity(b.min, unit);
  j["max"] = Json::quantity(b.max, unit);
  j["mean"] = Json::quantity(b.mean, unit);
  return j;
}

Json power_law_json(const PowerLawFit& f) {
  Json j = Json::object();
  j["exponent"] = Json::quantity(f.exponent, "1");
  j["standard_error"] = Json::quantity(f.standard_error, "1");
  j["x_min"] = Json::quantity(f.x_min, "m");
  j["x_min_automatic"] = f.x_min_automatic;
  j["n_tail"] = Json::count(f.n_tail);
  j["n_total"] = Json::count(f.n_total);
  j["ks_distance"] = Json::quantity(f.ks_distance, "1");
  return j;
}

Json ccdf_json(const CcdfSummary& c, const char* unit) {
  Json j = Json::object();
  j["mean"] = Json::quantity(c.mean, unit);
  j["mean_all"] = Json::quantity(c.mean_all, unit);
  j["median"] = Json::quantity(quantile(c.ccdf.value, 0.5), unit);
  j["max"] = Json::quantity(c.ccdf.value.empty() ? nan : c.ccdf.value.back(), unit);
  j["count"] = Json::count(c.count);
  j["excluded"] = Json::count(c.excluded);
  return j;
}

Json correlations_json(const std::vector<LogCorrelation>& cs) {
  Json j = Json::object();
  for (const LogCorrelation& c : cs) {
    Json& o = j[fmt::format("{}-{}", c.x, c.y)];
    o["pearson"] = Json::quantity(c.pearson, "1");
    o["spearman"] = Json::quantity(c.spearman, "1");
    o["count"] = Json::count(c.count);
  }
  return j;
}

std::size_t count_flags(const std::vector<std::uint8_t>& v) {
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), std::uint8_t{1}));
}

}  // namespace

Json summary_json(const RunData& run, const AnalysisParams& p, const RunAnalysis& r) {
  Json j = Json::object();
  j["kind"] = "gouge analysis";
  j["gouge_version"] = version_string;
  j["file_format_version"] = Json(static_cast<std::int64_t>(file_format_version));

  Json& rj = j["run"];
  rj["dir"] = run.dir;
  rj["timeseries"] = run.timeseries_path;
  rj["gouge_version"] = run.gouge_version;
  rj["normal_load"] = Json::quantity(run.normal_load, "Pa");
  rj["shear_velocity"] = Json::quantity(run.shear_velocity, "m/s");
  rj["dt"] = Json::quantity(run.dt, "s");
  rj["record_every"] = Json::count(static_cast<std::size_t>(run.record_every));
  rj["record_interval"] = Json::quantity(r.record_interval, "s");
  rj["thickness"] = Json::quantity(run.thickness, "m");
  rj["sensors_per_row"] = Json::count(run.sensors_per_row);
  rj["sensor_spacing"] = Json::quantity(run.sensor_spacing, "m");
  rj["rows_in_file"] = Json::count(run.rows_in_file);
  rj["shear_rows"] = Json::count(run.shear_rows);
  rj["shear_start_time"] = Json::quantity(run.shear_start_time, "s");
  rj["last_time"] = Json::quantity(run.last_time, "s");
  Json warnings = Json::array();
  for (const std::string& w : run.warnings) warnings.push_back(w);
  rj["warnings"] = warnings;

  j["parameters"] = params_json(p);

  Json& w = j["window"];
  w["from"] = Json::quantity(run.from, "s");
  w["until"] = Json::quantity(run.until, "s");
  w["start_time"] = Json::quantity(run.time.front(), "s");
  w["end_time"] = Json::quantity(run.time.back(), "s");
  w["duration"] = Json::quantity(run.time.back() - run.time.front(), "s");
  w["records"] = Json::count(run.rows());
  w["friction"] = friction_source_name(p.friction);
  w["friction_sign"] = Json::quantity(run.friction_sign, "1");

  Json& m = j["seismic_moment"];
  m["noise_threshold"] = Json::quantity(r.noise_threshold, "m");
  m["sample_interval"] = Json::quantity(r.record_interval, "s");
  m["samples"] = Json::count(r.moments.moment.size());
  m["events_all"] = Json::count(r.events_all);
  m["events_nc"] = Json::count(r.events_nc);
  m["events_c"] = Json::count(r.events_c);
  {
    double mmax = nan, msum = 0.0;
    for (std::size_t k = 0; k < r.moments.moment.size(); ++k) {
      if (r.moments.event_class[k] == MomentClass::none) continue;
      mmax = std::isnan(mmax) ? r.moments.moment[k] : std::max(mmax, r.moments.moment[k]);
      msum += r.moments.moment[k];
    }
    m["moment_max"] = Json::quantity(mmax, "m");
    m["moment_mean"] = Json::quantity(r.events_all ? msum / static_cast<double>(r.events_all) : nan, "m");
  }
  m["power_law_all"] = power_law_json(r.power_law_all);
  m["power_law_nc"] = power_law_json(r.power_law_nc);
  Json& ln = m["log_normal_c"];
  ln["mu"] = Json::quantity(r.log_normal_c.mu, "ln(m)");
  ln["sigma"] = Json::quantity(r.log_normal_c.sigma, "1");
  ln["median"] = Json::quantity(r.log_normal_c.median, "m");
  ln["count"] = Json::count(r.log_normal_c.n);

  Json& b = j["boxplot"];
  b["friction"] = box_json(r.box_friction, "1");
  b["kinetic_energy"] = box_json(r.box_kinetic_energy, "J");
  b["gouge_thickness"] = box_json(r.box_thickness, "m");

  const double duration = run.time.back() - run.time.front();
  Json& s = j["slips"];
  s["sample_interval"] = Json::quantity(r.slip_series.sample_interval, "s");
  s["records_per_sample"] = Json::count(r.slip_series.records_per_sample);
  s["method"] = sampling_method_name(r.slip_series.method);
  s["samples"] = Json::count(r.slip_series.size());
  s["records_left_out"] = Json::count(r.slip_series.records_left_out);
  s["count"] = Json::count(r.slips.slips.time.size());
  s["rate"] =
      Json::quantity(duration > 0 ? static_cast<double>(r.slips.slips.time.size()) / duration : nan, "1/s");
  s["friction_drop"] = ccdf_json(r.ccdf_friction_drop, "1");
  s["kinetic_energy_release"] = ccdf_json(r.ccdf_kinetic_energy_release, "J");
  s["thickness_drop"] = ccdf_json(r.ccdf_thickness_drop, "m");

  Json& e = j["events"];
  e["count"] = Json::count(r.slips.events.count());
  e["large"] = Json::count(count_flags(r.slips.events.large));
  e["cut"] = Json::count(count_flags(r.slips.events.cut));
  e["spread"] = Json::count(count_flags(r.slips.events.spread));
  e["large_kinetic_energy_cut"] = Json::quantity(r.slips.large_kinetic_energy_cut, "J");
  e["friction_drop"] = ccdf_json(r.ccdf_event_friction_drop, "1");
  e["kinetic_energy_release"] = ccdf_json(r.ccdf_event_kinetic_energy_release, "J");
  e["thickness_drop"] = ccdf_json(r.ccdf_event_thickness_drop, "m");

  Json& t = j["recurrence_time"];
  t["mean"] = Json::quantity(r.ccdf_recurrence.mean, "s");
  t["median"] = Json::quantity(quantile(r.ccdf_recurrence.ccdf.value, 0.5), "s");
  t["count"] = Json::count(r.ccdf_recurrence.count);
  Json& sens = t["sensitivity"];
  std::vector<double> gaps(p.sensitivity_merge_gaps.begin(), p.sensitivity_merge_gaps.end());
  sens["merge_gap"] = Json::numbers(gaps);
  sens["large_friction_drop"] = Json::numbers(p.sensitivity_large_friction_drops);
  sens["unit"] = "s";
  Json means = Json::array(), counts = Json::array();
  const std::size_t nd = p.sensitivity_large_friction_drops.size();
  for (std::size_t g = 0; g < gaps.size(); ++g) {
    Json row_m = Json::array(), row_c = Json::array();
    for (std::size_t d = 0; d < nd; ++d) {
      row_m.push_back(r.sensitivity_mean[g * nd + d]);
      row_c.push_back(r.sensitivity_count[g * nd + d]);
    }
    means.push_back(row_m);
    counts.push_back(row_c);
  }
  sens["mean"] = means;
  sens["count"] = counts;

  j["correlations"] = correlations_json(r.correlations);
  j["event_correlations"] = correlations_json(r.event_correlations);

  Json& in = j["inertial_number"];
  in["value"] = r.inertial_number;
  in["unit"] = "1";
  Json& inputs = in["inputs"];
  inputs["shear_velocity"] = Json::quantity(run.shear_velocity, "m/s");
  inputs["model_height"] = Json::quantity(run.model_height, "m");
  inputs["shear_rate"] = Json::quantity(r.shear_rate, "1/s");
  inputs["mean_grain_diameter"] = Json::quantity(run.mean_grain_diameter, "m");
  inputs["normal_load"] = Json::quantity(run.normal_load, "Pa");
  inputs["grain_density"] = Json::quantity(run.grain_density, "kg/m^3");
  return j;
}

// ---- sweep ----

namespace {

// Every {"value": number, "unit": text} below `j`, with its dotted path.
void flatten(const Json& j, const std::string& path,
             std::vector<std::tuple<std::string, std::string, double>>& out) {
  if (!j.is_object()) return;
  const Json* value = j.find("value");
  const Json* unit = j.find("unit");
  if (value && unit && !value->is_object() && !value->is_array()) {
    double v = nan;
    try {
      v = value->as_double();
    } catch (const Error&) {
      return;
    }
    out.emplace_back(path, unit->as_string(), v);
  }
  for (const auto& [k, v] : j.items()) {
    if (k == "value" || k == "unit" || k == "parameters") continue;
    flatten(v, path.empty() ? k : fmt::format("{}.{}", path, k), out);
  }
}

std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string();
}

}  // namespace

SweepTable sweep_table(const std::vector<Json>& summaries) {
  struct Row {
    double load;
    std::string dir;
    std::map<std::string, std::pair<std::string, double>> values;
  };
  std::vector<Row> rows;
  std::vector<std::string> order;  // quantity paths in first-seen order
  std::map<std::string, std::string> units;
  for (const Json& s : summaries) {
    std::vector<std::tuple<std::string, std::string, double>> flat;
    flatten(s, "", flat);
    Row row;
    row.load = nan;
    if (const Json* run = s.find("run")) {
      if (const Json* dir = run->find("dir")) row.dir = dir->as_string();
      if (const Json* load = run->find("normal_load")) row.load = load->find("value")->as_double();
    }
    for (const auto& [path, unit, v] : flat) {
      if (!units.count(path)) {
        units[path] = unit;
        order.push_back(path);
      }
      row.values[path] = {unit, v};
    }
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    if (std::isnan(a.load)) return false;
    if (std::isnan(b.load)) return true;
    return a.load < b.load;
  });
  SweepTable t;
  t.json = Json::object();
  t.json["kind"] = "gouge sweep";
  Json runs = Json::array();
  std::vector<double> loads;
  for (const Row& r : rows) {
    runs.push_back(r.dir);
    loads.push_back(r.load);
  }
  t.json["runs"] = runs;
  Json& nl = t.json["normal_load"];
  nl["unit"] = "Pa";
  nl["values"] = Json::numbers(loads);
  Json& q = t.json["quantities"];
  t.csv = "run";
  for (const std::string& path : order) t.csv += fmt::format(",{} [{}]", path, units[path]);
  t.csv += "\n";
  for (const std::string& path : order) {
    std::vector<double> v;
    for (const Row& r : rows) {
      auto it = r.values.find(path);
      v.push_back(it == r.values.end() ? nan : it->second.second);
    }
    Json& o = q[path];
    o["unit"] = units[path];
    o["values"] = Json::numbers(v);
  }
  for (const Row& r : rows) {
    t.csv += fmt::format("\"{}\"", r.dir);
    for (const std::string& path : order) {
      auto it = r.values.find(path);
      t.csv += fmt::format(",{}", it == r.values.end() ? std::string() : csv_number(it->second.second));
    }
    t.csv += "\n";
  }
  return t;
}

}  // namespace gouge::analysis
