// A synthetic fault-gouge run directory for the analysis tests: config.toml, log.txt and a
// timeseries.h5 with the layout the fault-gouge case writes (docs/analysis.md), filled with a
// stick-slip sawtooth whose slips, drops and recurrence time are known.
//
// Pre-shear records (phases consolidate, load, relax) come first, then `shear_rows` shear records.
// Every `period` shear intervals there is one slip interval: the friction drops by 0.02, the kinetic
// energy rises by 5e-6 J (and falls back in the next interval), the thickness drops by 2 um and every
// top sensor moves 20 um (a coherent moment event); in between, the friction rises by 4e-4 per
// interval, the thickness grows by 0.1 um and the sensors creep by 0.5 V dt_s (below the noise
// threshold), except for one interval per cycle where sensors 1 and 2 jump 2.5 um (a non-coherent event).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gouge/io/hdf5_file.hpp"

namespace gouge::test {

struct SyntheticRun {
  std::size_t pre_rows = 5;
  std::size_t shear_rows = 401;
  std::size_t period = 40;  // shear intervals per cycle
  std::size_t sensors = 12;
  double dt = 1e-7;
  std::int64_t record_every = 20000;
  double shear_velocity = 5e-4;    // m/s
  double sensor_spacing = 2.4e-3;  // m
  double normal_load = 28e3;       // Pa
  std::int64_t file_format_version = 1;
  bool with_shear_velocity = true;
  std::string config_text = "[model]\npreset = \"synthetic\"\n";

  double record_interval() const { return dt * static_cast<double>(record_every); }

  // Writes the run into `dir` (created). Returns the number of rows written.
  std::size_t write(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "config.toml") << config_text;
    std::ofstream(dir / "log.txt") << "synthetic run\n";
    TimeSeriesWriter ts = TimeSeriesWriter::create((dir / "timeseries.h5").string());
    fill(ts);
    return ts.rows();
  }

  void declare(TimeSeriesWriter& ts) const {
    H5File& f = ts.file();
    f.set_int_attribute("file_format_version", file_format_version);
    f.set_string_attribute("config", config_text);
    f.set_double_attribute("dt", dt);
    f.set_int_attribute("record_every", record_every);
    f.set_double_attribute("thickness", 1e-3);
    if (with_shear_velocity) f.set_double_attribute("shear_velocity", shear_velocity);
    f.set_double_attribute("normal_load", normal_load);
    f.set_double_attribute("mean_grain_diameter", 1.4e-3);
    f.set_double_attribute("model_height", 0.52);
    f.set_double_attribute("grain_density", 1150.0);
    f.set_double_attribute("sensor_spacing", sensor_spacing);
    f.set_int_attribute("sensors_per_row", static_cast<std::int64_t>(sensors));
    ts.add_int("step", "", "time step index");
    ts.add_scalar("time", "s", "simulated time");
    ts.add_int("phase", "", "phase code");
    for (const char* n : {"friction_top", "friction_bottom"}) ts.add_scalar(n, "1", "friction coefficient");
    ts.add_scalar("kinetic_energy", "J", "kinetic energy");
    ts.add_scalar("gouge_thickness", "m", "gouge thickness");
    ts.add_vector("sensor_top_x", sensors, "m", "top sensors x");
    ts.add_vector("sensor_top_y", sensors, "m", "top sensors y");
    ts.add_vector("sensor_bottom_x", sensors, "m", "bottom sensors x");
    ts.add_vector("sensor_bottom_y", sensors, "m", "bottom sensors y");
  }

  // Record `j` (0-based over the whole run).
  struct Row {
    std::int64_t phase;
    double time, mu, ek, h;
    std::vector<double> x;
  };

  std::vector<Row> rows() const {
    std::vector<Row> out;
    const double dts = record_interval();
    const double delta = 1.8 * shear_velocity * dts;
    double mu = 0.35, ek = 1e-6, h = 0.0117;
    std::vector<double> x(sensors);
    for (std::size_t i = 0; i < sensors; ++i) x[i] = static_cast<double>(i) * sensor_spacing;
    for (std::size_t j = 0; j < pre_rows; ++j) {
      out.push_back({static_cast<std::int64_t>(std::min<std::size_t>(j, 2)), static_cast<double>(j) * dts,
                     0.1, 1e-5, 0.012, x});
    }
    for (std::size_t k = 0; k < shear_rows; ++k) {
      if (k > 0) {
        const std::size_t c = (k - 1) % period;  // interval k-1 within its cycle
        ek = 1e-6;
        if (c == period - 1) {  // slip
          mu -= 0.02;
          ek = 6e-6;
          h -= 2e-6;
          for (double& v : x) v += 20e-6;
        } else {
          mu += 4e-4;
          h += 1e-7;
          for (double& v : x) v += 0.5 * shear_velocity * dts;
          if (c == period / 2) x[1] += 2.5e-6 + delta, x[sensors - 2] += 2.5e-6 + delta;
        }
      }
      out.push_back({3, static_cast<double>(pre_rows + k) * dts, mu, ek, h, x});
    }
    return out;
  }

  // The datasets exist once the first row is committed; then the phase names can be attached.
  static void name_phases(TimeSeriesWriter& ts) {
    const H5Dataset phase = ts.file().open_dataset("phase");
    if (!phase.has_attribute("phase_names"))
      phase.set_string_attribute("phase_names", "consolidate,load,relax,shear");
  }

  void fill(TimeSeriesWriter& ts) const {
    declare(ts);
    std::int64_t step = 0;
    for (const Row& r : rows()) {
      ts.set_int("step", step);
      step += record_every;
      ts.set_scalar("time", r.time);
      ts.set_int("phase", r.phase);
      ts.set_scalar("friction_top", r.mu);
      ts.set_scalar("friction_bottom", r.mu * 0.98);
      ts.set_scalar("kinetic_energy", r.ek);
      ts.set_scalar("gouge_thickness", r.h);
      ts.set_vector("sensor_top_x", r.x);
      std::vector<double> y(sensors, r.h), zero(sensors, 0.0);
      ts.set_vector("sensor_top_y", y);
      ts.set_vector("sensor_bottom_x", r.x);
      ts.set_vector("sensor_bottom_y", zero);
      ts.commit_row();
      name_phases(ts);
    }
  }
};

}  // namespace gouge::test
