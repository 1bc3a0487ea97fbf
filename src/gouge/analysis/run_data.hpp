// The part of a fault-gouge run directory that the analysis reads (DESIGN.md section 6): the
// attributes of timeseries.h5 and the records of the shear phase from `from` seconds of shear on.
//
// A directory that is missing, lacks config.toml or timeseries.h5, holds a file of another file
// format version, lacks a dataset or attribute the analysis needs, or has no record in the window
// is refused with a gouge::Error that says which. A run still being written is read up to its last
// flushed record (datasets of unequal length are cut to the shortest, with a warning).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gouge/analysis/statistics.hpp"

namespace gouge::analysis {

// Which friction coefficient the slip analysis uses.
enum class FrictionSource { top, bottom, mean };
FrictionSource friction_source_from_name(const std::string& name);  // "top", "bottom", "mean"
const char* friction_source_name(FrictionSource f);

struct RunData {
  std::string dir;
  std::string timeseries_path;
  std::string gouge_version;  // of the gouge that wrote the run
  std::int64_t file_format_version = 0;
  std::vector<std::string> warnings;  // things that did not stop the reading

  // File attributes (SI). Optional ones are NaN when absent.
  double dt = nan;                   // s
  std::int64_t record_every = 0;     // steps
  double thickness = nan;            // m
  double shear_velocity = nan;       // m/s
  double normal_load = nan;          // Pa
  double mean_grain_diameter = nan;  // m
  double model_height = nan;         // m
  double grain_density = nan;        // kg/m^3
  double sensor_spacing = nan;       // m
  std::size_t sensors_per_row = 0;

  // Records.
  std::size_t rows_in_file = 0;  // records read (the shortest dataset)
  std::vector<std::string> phase_names;
  std::size_t shear_rows = 0;     // records in the shear phase
  double shear_start_time = nan;  // time of the first shear record, minus its phase_time if recorded (s)
  double last_time = nan;         // time of the last record read (s)

  // The analysed window: shear records with from <= time - shear_start_time <= until (rows
  // first_row ..).
  double from = nan;                                       // s of shear
  double until = std::numeric_limits<double>::infinity();  // s of shear (infinite: to the last one)
  std::size_t first_row = 0;
  std::vector<std::int64_t> step;
  std::vector<double> time;             // s, as recorded (since the start of the run)
  std::vector<double> friction;         // as chosen by FrictionSource, sign made positive (1)
  double friction_sign = 1.0;           // -1 if the recorded friction was negative and was flipped
  std::vector<double> friction_top;     // (1)
  std::vector<double> friction_bottom;  // (1)
  std::vector<double> kinetic_energy;   // J
  std::vector<double> gouge_thickness;  // m
  std::vector<double> sensor_top_x;     // window rows x sensors_per_row, m

  std::size_t rows() const { return time.size(); }
  double record_interval() const { return dt * static_cast<double>(record_every); }  // Dt_s (s)
};

// Reads `dir`; `from` is the start of the window in seconds of shear (>= 0), `until` its end (> from;
// infinite: the last shear record).
RunData read_run(const std::string& dir, double from, FrictionSource friction = FrictionSource::top,
                 double until = std::numeric_limits<double>::infinity());

// True if `dir` holds a timeseries.h5 (so that a sweep directory can be told from a run directory).
bool is_run_directory(const std::string& dir);

}  // namespace gouge::analysis
