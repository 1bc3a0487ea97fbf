// analysis.h5: every array of a RunAnalysis, each with "unit" and "description" attributes
// (layout in docs/analysis.md).
#include <cmath>

#include "gouge/analysis/run_analysis.hpp"
#include "gouge/io/hdf5_file.hpp"

namespace gouge::analysis {

namespace {

template <typename T>
void put(const H5Group& g, const char* name, const std::vector<T>& data, const char* unit,
         const char* description, const std::vector<std::size_t>& dims = {}) {
  H5Dataset d = write_array(g, name, std::span<const T>(data), dims);
  d.set_string_attribute("unit", unit);
  d.set_string_attribute("description", description);
}

void put_ccdf(const H5Group& g, const std::string& name, const CcdfSummary& c, const char* unit) {
  H5Group cg = g.create_group(name);
  put(cg, "value", c.ccdf.value, unit, "event magnitudes, ascending (only values > 0)");
  put(cg, "probability", c.ccdf.probability, "1", "fraction of events >= value: (n - k + 1)/n");
  cg.set_double_attribute("mean", c.mean);
  cg.set_double_attribute("mean_all", c.mean_all);
  cg.set_int_attribute("count", static_cast<std::int64_t>(c.count));
  cg.set_int_attribute("excluded", static_cast<std::int64_t>(c.excluded));
  cg.set_string_attribute("unit", unit);
}

void put_pdf(const H5Group& g, const char* cls, const BinnedPdf& p) {
  std::vector<std::int64_t> count(p.count.begin(), p.count.end());
  const std::string c = std::string(cls) + "_count";
  const std::string d = std::string(cls) + "_density";
  put(g, c.c_str(), count, "", "events per bin");
  put(g, d.c_str(), p.density, "1/m", "probability density of M: count / (normaliser * bin width)");
}

void fit_attributes(const H5Group& g, const std::string& prefix, const PowerLawFit& f) {
  g.set_double_attribute(prefix + "_exponent", f.exponent);
  g.set_double_attribute(prefix + "_standard_error", f.standard_error);
  g.set_double_attribute(prefix + "_x_min", f.x_min);
  g.set_int_attribute(prefix + "_n_tail", static_cast<std::int64_t>(f.n_tail));
  g.set_double_attribute(prefix + "_ks_distance", f.ks_distance);
}

}  // namespace

void write_analysis_h5(const std::string& path, const RunData& run, const AnalysisParams& params,
                       const RunAnalysis& r) {
  const H5File file = H5File::create(path);
  file.set_string_attribute("kind", "gouge analysis");
  file.set_string_attribute("source_run", run.dir);
  file.set_string_attribute("source_gouge_version", run.gouge_version);
  file.set_string_attribute("parameters", params_json(params).dump());
  file.set_double_attribute("normal_load", run.normal_load);
  file.set_double_attribute("shear_velocity", run.shear_velocity);
  file.set_double_attribute("from", run.from);
  file.set_double_attribute("until", run.until);  // inf: to the last shear record
  file.set_double_attribute("shear_start_time", run.shear_start_time);
  file.set_double_attribute("window_start_time", run.time.front());
  file.set_double_attribute("window_end_time", run.time.back());
  file.set_double_attribute("record_interval", r.record_interval);
  file.set_double_attribute("noise_threshold", r.noise_threshold);
  file.set_double_attribute("slip_sample_interval", r.slip_series.sample_interval);
  file.set_int_attribute("slip_records_per_sample",
                         static_cast<std::int64_t>(r.slip_series.records_per_sample));
  file.set_string_attribute("slip_sampling", sampling_method_name(r.slip_series.method));
  file.set_double_attribute("sensor_spacing", run.sensor_spacing);

  // The analysed records.
  {
    const H5Group g = file.create_group("window");
    std::vector<double> shear_time(run.time.size());
    for (std::size_t j = 0; j < run.time.size(); ++j) shear_time[j] = run.time[j] - run.shear_start_time;
    put(g, "step", run.step, "", "time step index of the record");
    put(g, "time", run.time, "s", "simulated time of the record (since the start of the run)");
    put(g, "shear_time", shear_time, "s", "time since the first record of the shear phase");
    put(g, "friction", run.friction, "1", "friction coefficient analysed (source and sign in summary.json)");
    put(g, "friction_top", run.friction_top, "1", "friction coefficient of the top plate, as recorded");
    put(g, "friction_bottom", run.friction_bottom, "1",
        "friction coefficient of the bottom plate, as recorded");
    put(g, "kinetic_energy", run.kinetic_energy, "J", "kinetic energy of the whole system");
    put(g, "gouge_thickness", run.gouge_thickness, "m", "gouge thickness from the sensor rows");
  }

  // The series the slip rule used.
  {
    const H5Group g = file.create_group("slip_series");
    const SlipSeries& ss = r.slip_series;
    std::vector<double> shear_time(ss.time.size());
    for (std::size_t j = 0; j < ss.time.size(); ++j) shear_time[j] = ss.time[j] - run.shear_start_time;
    const bool mean = ss.method == SamplingMethod::mean && ss.records_per_sample > 1;
    put(g, "time", ss.time, "s",
        mean ? "mean time of the records of each block" : "time of the record (since the start of the run)");
    put(g, "shear_time", shear_time, "s", "time since the first record of the shear phase");
    put(g, "friction", ss.friction, "1",
        mean ? "block mean of the friction coefficient analysed" : "friction coefficient analysed");
    put(g, "kinetic_energy", ss.kinetic_energy, "J",
        mean ? "block mean of the kinetic energy" : "kinetic energy of the whole system");
    put(g, "gouge_thickness", ss.thickness, "m",
        mean ? "block mean of the gouge thickness" : "gouge thickness from the sensor rows");
    g.set_double_attribute("sample_interval", ss.sample_interval);
    g.set_int_attribute("records_per_sample", static_cast<std::int64_t>(ss.records_per_sample));
    g.set_int_attribute("records_left_out", static_cast<std::int64_t>(ss.records_left_out));
    g.set_string_attribute("method", sampling_method_name(ss.method));
  }

  // Seismic moment of every sample.
  {
    const H5Group g = file.create_group("moment");
    const MomentSeries& m = r.moments;
    std::vector<std::int64_t> cls;
    for (MomentClass c : m.event_class) cls.push_back(static_cast<std::int64_t>(c));
    put(g, "time", r.moment_time, "s", "time of sample j (end of the interval from record j-1 to j)");
    put(g, "moment", m.moment, "m", "M^j = sum_i s_i^j (eq. 10)");
    put(g, "active", m.active, "", "N^j, sensors with s_i^j >= delta (eq. 9)");
    put(g, "centroid", m.centroid, "m", "X^j (eq. 11); NaN where N^j = 0");
    put(g, "gyration", m.gyration, "m", "R^j (eq. 12); NaN where N^j = 0");
    put(g, "coherence", m.coherence, "1",
        "C^j (eq. 13, reading in the coherence attribute); NaN where N^j = 0");
    put(g, "mean_slip", m.mean_slip, "m", "M^j / N^j; NaN where N^j = 0");
    put(g, "class", cls, "", "0: no event (N = 0), 1: non-coherent (NC), 2: coherent (C)");
    put(g, "reference_x", m.reference, "m", "x_i^0, top-row sensor positions at the start of the window");
    g.set_string_attribute("coherence", coherence_name(params.coherence));
    g.set_int_attribute("events_all", static_cast<std::int64_t>(r.events_all));
    g.set_int_attribute("events_nc", static_cast<std::int64_t>(r.events_nc));
    g.set_int_attribute("events_c", static_cast<std::int64_t>(r.events_c));
    fit_attributes(g, "power_law_all", r.power_law_all);
    fit_attributes(g, "power_law_nc", r.power_law_nc);
    g.set_double_attribute("log_normal_c_mu", r.log_normal_c.mu);
    g.set_double_attribute("log_normal_c_sigma", r.log_normal_c.sigma);
    g.set_int_attribute("log_normal_c_count", static_cast<std::int64_t>(r.log_normal_c.n));

    const H5Group pg = g.create_group("pdf");
    put(pg, "edges", r.pdf_all.edges, "m", "logarithmic bin edges of M");
    put(pg, "centres", r.pdf_all.centres, "m", "geometric bin centres");
    put_pdf(pg, "all", r.pdf_all);
    put_pdf(pg, "nc", r.pdf_nc);
    put_pdf(pg, "c", r.pdf_c);
    pg.set_string_attribute("normalisation",
                            params.pdf_normalisation == PdfNormalisation::all ? "all" : "class");
  }

  // Per-interval changes and slips.
  {
    const H5Group g = file.create_group("intervals");
    const IntervalChanges& c = r.slips.changes;
    put(g, "friction_drop", c.friction_drop, "1", "mu_{j-1} - mu_j for every sample j of slip_series");
    put(g, "kinetic_energy_release", c.kinetic_energy_release, "J",
        "E_k,j - E_k,j-1 for every sample of slip_series");
    put(g, "thickness_drop", c.thickness_drop, "m", "h_{j-1} - h_j for every sample of slip_series");
  }
  {
    const H5Group g = file.create_group("slips");
    const Slips& s = r.slips.slips;
    put(g, "interval", s.interval, "",
        "index of the slip sample (0: from the first to the second entry of slip_series)");
    put(g, "time", s.time, "s", "time at the end of the slip interval");
    put(g, "friction_drop", s.friction_drop, "1", "friction drop of the slip interval");
    put(g, "kinetic_energy_release", s.kinetic_energy_release, "J",
        "kinetic-energy release of the slip interval");
    put(g, "thickness_drop", s.thickness_drop, "m", "thickness drop of the slip interval (may be <= 0)");
    const H5Group cg = g.create_group("ccdf");
    put_ccdf(cg, "friction_drop", r.ccdf_friction_drop, "1");
    put_ccdf(cg, "kinetic_energy_release", r.ccdf_kinetic_energy_release, "J");
    put_ccdf(cg, "thickness_drop", r.ccdf_thickness_drop, "m");
  }
  {
    const H5Group g = file.create_group("events");
    const SlipEvents& e = r.slips.events;
    put(g, "first_interval", e.first_interval, "", "first slip interval of the merged event");
    put(g, "last_interval", e.last_interval, "", "last slip interval of the merged event");
    put(g, "slip_intervals", e.slip_intervals, "", "number of slip intervals merged");
    put(g, "onset_time", e.onset_time, "s", "start of the first slip interval");
    put(g, "end_time", e.end_time, "s", "end of the last slip interval");
    put(g, "peak_time", e.peak_time, "s", "record of the largest kinetic energy in the event");
    put(g, "time", e.time, "s", "event time used for the recurrence (onset or peak, see parameters)");
    put(g, "friction_drop", e.friction_drop, "1", "friction drop of the event (sum or peak to trough)");
    put(g, "kinetic_energy_release", e.kinetic_energy_release, "J", "kinetic-energy release of the event");
    put(g, "thickness_drop", e.thickness_drop, "m", "thickness drop of the event");
    put(g, "large", e.large, "", "1 for a large event (enters the recurrence times)");
    put(g, "cut", e.cut, "", "1 for an event that may go on past the end of the window");
    put(g, "spread", e.spread, "",
        "1 for an event that took in the sample after its last slip sample (block means: the rest of a "
        "drop spread over the next block)");
    put(g, "recurrence_time", r.slips.recurrence_time, "s", "time between consecutive large events");
    const H5Group cg = g.create_group("ccdf");
    put_ccdf(cg, "friction_drop", r.ccdf_event_friction_drop, "1");
    put_ccdf(cg, "kinetic_energy_release", r.ccdf_event_kinetic_energy_release, "J");
    put_ccdf(cg, "thickness_drop", r.ccdf_event_thickness_drop, "m");
    put_ccdf(cg, "recurrence_time", r.ccdf_recurrence, "s");

    const H5Group sg = file.create_group("recurrence_sensitivity");
    const std::vector<std::size_t> dims = {params.sensitivity_merge_gaps.size(),
                                           params.sensitivity_large_friction_drops.size()};
    put(sg, "merge_gap", params.sensitivity_merge_gaps, "", "merge gap g (intervals), rows");
    put(sg, "large_friction_drop", params.sensitivity_large_friction_drops, "1",
        "large-event friction drop threshold, columns");
    put(sg, "mean", r.sensitivity_mean, "s", "mean recurrence time", dims);
    put(sg, "count", r.sensitivity_count, "", "number of recurrence times", dims);
  }
}

}  // namespace gouge::analysis
