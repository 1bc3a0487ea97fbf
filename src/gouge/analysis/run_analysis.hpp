// The whole analysis of one run (the `gouge analyze` subcommand): its parameters, read from the
// [analysis] table of a configuration, the computation from a RunData, and the two output files,
// analysis.h5 (every array) and summary.json (every scalar with its unit, and every parameter).
// The file layouts are in docs/analysis.md.
//
//   gouge::Config config = gouge::Config::from_file(run_dir + "/config.toml");
//   config.apply_override("analysis.merge_gap=2");
//   AnalysisParams params = read_analysis_params(config);
//   RunData run = read_run(run_dir, params.from, params.friction, params.until);
//   RunAnalysis result = analyse_run(run, params);
//   write_analysis_h5(run_dir + "/analysis.h5", run, params, result);
//   write_text_file(run_dir + "/summary.json", summary_json(run, params, result).dump());
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gouge/analysis/distribution_fit.hpp"
#include "gouge/analysis/json.hpp"
#include "gouge/analysis/run_data.hpp"
#include "gouge/analysis/seismic_moment.hpp"
#include "gouge/analysis/slip_events.hpp"
#include "gouge/analysis/slip_sampling.hpp"
#include "gouge/analysis/statistics.hpp"

namespace gouge {
class Config;
}

namespace gouge::analysis {

// How the moment PDFs are normalised: by the number of all events ("all": the NC and C densities
// add up to the density of all events) or by the number of events in each class ("class": each
// integrates to 1).
enum class PdfNormalisation { all, per_class };

// Which slip events enter the log-space correlations: those with all three changes > 0 ("all",
// PHYSICS.md section 6.7), or, for each pair, those with both of its changes > 0 ("pair").
enum class CorrelationSelection { all, pair };

struct AnalysisParams {
  double from = 3.0;                                       // s of shear: start of the analysed window
  double until = std::numeric_limits<double>::infinity();  // s of shear: its end (infinite: the last record)
  FrictionSource friction = FrictionSource::top;
  // Seismic moment (section 6.2).
  double noise_factor = 1.8;     // delta = noise_factor V Dt_s
  double noise_threshold = 0.0;  // m; > 0 replaces noise_factor V Dt_s
  Coherence coherence = Coherence::spacing;
  double coherence_max = 2.0;
  double coherent_min_mean_slip = 3e-6;  // m (0.003 mm)
  std::int64_t pdf_bins_per_decade = 10;
  PdfNormalisation pdf_normalisation = PdfNormalisation::all;
  double power_law_x_min = 0.0;  // m; 0: chosen by minimum KS distance
  std::int64_t power_law_min_tail = 50;
  // Slips and recurrence (sections 6.4, 6.6).
  double interval = 0.0;  // s between the samples of the slip rule; 0: every record (the paper's rule)
  SamplingMethod interval_method = SamplingMethod::mean;  // block averages or decimation
  SlipParams slips;
  std::vector<std::int64_t> sensitivity_merge_gaps = {0, 1, 2, 5};
  std::vector<double> sensitivity_large_friction_drops = {1e-4, 3e-4, 1e-3};
  // Correlations (section 6.7).
  CorrelationSelection correlation_selection = CorrelationSelection::all;
};

// Reads the [analysis] table of `config` (every key optional, defaults above), checking types and
// ranges; a key in [analysis] that is not a parameter is an error naming it.
AnalysisParams read_analysis_params(Config& config);
// The parameters with their units, for summary.json (and, as text, for analysis.h5).
Json params_json(const AnalysisParams& p);

// A CCDF with the mean and count of the values behind it.
struct CcdfSummary {
  Ccdf ccdf;
  double mean = nan;         // of the values in the CCDF (the positive ones)
  double mean_all = nan;     // of all values, the excluded ones included
  std::size_t count = 0;     // values in the CCDF
  std::size_t excluded = 0;  // values left out (<= 0, for the logarithmic axis)
};

// Pearson and Spearman correlation of log10 of two changes.
struct LogCorrelation {
  std::string x, y;  // names of the changes
  double pearson = nan;
  double spearman = nan;
  std::size_t count = 0;
};

struct RunAnalysis {
  double noise_threshold = nan;  // delta used (m)
  double record_interval = nan;  // Dt_s (s), also the sample interval of the seismic moment
  // Seismic moment.
  MomentSeries moments;
  std::vector<double> moment_time;  // time of each sample (end of its interval), s
  std::size_t events_all = 0, events_nc = 0, events_c = 0;
  BinnedPdf pdf_all, pdf_nc, pdf_c;
  PowerLawFit power_law_all, power_law_nc;
  LogNormalFit log_normal_c;
  // Macroscopic time series.
  BoxplotStats box_friction, box_kinetic_energy, box_thickness;
  // Slips: the series the slip rule used (records, block means or every n-th record), and its results.
  SlipSeries slip_series;
  SlipAnalysis slips;
  CcdfSummary ccdf_friction_drop, ccdf_kinetic_energy_release, ccdf_thickness_drop;
  CcdfSummary ccdf_event_friction_drop, ccdf_event_kinetic_energy_release, ccdf_event_thickness_drop;
  CcdfSummary ccdf_recurrence;
  std::vector<LogCorrelation> correlations;        // of slip intervals
  std::vector<LogCorrelation> event_correlations;  // of merged events
  // Sensitivity of the mean recurrence time: [gap][large drop], with the number of recurrence times.
  std::vector<double> sensitivity_mean;  // s, gaps x drops, row-major
  std::vector<std::int64_t> sensitivity_count;
  // Inertial number (NaN if an input is missing).
  double shear_rate = nan;  // 1/s
  double inertial_number = nan;
};

RunAnalysis analyse_run(const RunData& run, const AnalysisParams& params);

// CCDF of the positive values among `values` (the others are counted as excluded).
CcdfSummary positive_ccdf(const std::vector<double>& values);
// The three pairwise log-space correlations of (friction drop, kinetic-energy release, thickness drop).
std::vector<LogCorrelation> log_correlations(const std::vector<double>& friction_drop,
                                             const std::vector<double>& kinetic_energy_release,
                                             const std::vector<double>& thickness_drop,
                                             CorrelationSelection sel);

void write_analysis_h5(const std::string& path, const RunData& run, const AnalysisParams& params,
                       const RunAnalysis& result);
Json summary_json(const RunData& run, const AnalysisParams& params, const RunAnalysis& result);

// A sweep: the scalars of several summaries tabulated against normal load. `summaries` are the
// summary_json() of the runs (any order); the table lists the runs by increasing normal load.
struct SweepTable {
  Json json;        // {"runs": [...], "normal_load": {...}, "quantities": {"path": {"unit", "values"}}}
  std::string csv;  // one row per run, one column per quantity (header: path [unit])
};
SweepTable sweep_table(const std::vector<Json>& summaries);

}  // namespace gouge::analysis
