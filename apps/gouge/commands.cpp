#include "commands.hpp"

#include <omp.h>

#include <fmt/format.h>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/case_config.hpp"
#include "gouge/io/config.hpp"
#include "gouge/io/hdf5_file.hpp"
#include "gouge/solver/time_step.hpp"
#include "progress.hpp"

namespace gouge {

namespace {

namespace fs = std::filesystem;

Config load_config(const RunOptions& o) {
  Config config = Config::from_file(o.config_path);
  for (const std::string& s : o.overrides) config.apply_override(s);
  return config;
}

void set_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

std::size_t model_bytes(const Model& m) {
  const std::size_t n = m.mesh.node_count();
  // Reference, current, velocity, force, mass arrays (doubles) and element kernel data.
  return n * 12 * sizeof(double) + m.cst.size() * (3 * sizeof(Index) + 5 * sizeof(double)) +
         m.composite.size() * (6 * sizeof(Index) + 21 * sizeof(double)) +
         m.mesh.triangles.size() * (4 * sizeof(Index)) + m.mesh.boundary_edges.size() * sizeof(BoundaryEdge);
}

void print_summary(const Case& c) {
  const Model& m = c.model;
  fmt::print("{}: {}\n", c.name(), c.description());
  fmt::print("{:<16} {:<6} {:>9} {:>9} {:>9} {:>9}  {}\n", "body", "kind", "nodes", "3-node", "6-node",
             "edges", "material");
  for (const Body& b : m.mesh.bodies) {
    fmt::print("{:<16} {:<6} {:>9} {:>9} {:>9} {:>9}  {}\n", b.name, body_kind_name(b.kind), b.node_count(),
               b.tri3_end - b.tri3_begin, b.tri6_end - b.tri6_begin, b.edge_end - b.edge_begin,
               m.materials[b.material].name);
  }
  fmt::print(
      "total: {} bodies, {} nodes, {} 3-node and {} 6-node elements ({} linear triangles), {} boundary "
      "edges, mass {:.6g} kg, thickness {} m\n",
      m.mesh.bodies.size(), m.mesh.node_count(), m.mesh.tri3.size(), m.mesh.tri6.size(),
      m.mesh.triangles.size(), m.mesh.boundary_edges.size(), m.total_mass(), m.thickness);
  for (const Material& mat : m.materials) {
    fmt::print("material {}: rho {} kg/m^3, E {:.4g} Pa, nu {}, {}, law {}, eta {} Pa*s, c_d {:.4g} m/s\n",
               mat.name, mat.density, mat.youngs_modulus, mat.poisson_ratio, plane_mode_name(mat.plane_mode),
               stress_law_name(mat.law), mat.viscosity, dilatational_wave_speed(mat));
  }
  const StableStep st = element_stable_time_step(m);
  fmt::print("stable time step {:.4g} s, limited by {}\n", st.dt, st.limited_by);
  fmt::print("time step {:.4g} s ({:.3f} of stable), {} steps = {:.6g} s simulated, record every {} steps\n",
             c.dt, c.dt / st.dt, c.total_steps, c.dt * static_cast<double>(c.total_steps), c.record_every);
  fmt::print("memory (model and state) about {:.1f} MB\n", static_cast<double>(model_bytes(m)) / 1e6);
}

}  // namespace

int command_info(const RunOptions& o) {
  set_threads(o.threads);
  Config config = load_config(o);
  std::unique_ptr<Case> c = build_case(config);
  print_summary(*c);
  // Estimated run time from a short timing on a scratch state.
  State state = State::at_rest(c->model);
  Stepper stepper(c->model, state, c->dt);
  c->start(stepper, state);
  auto clock_start = std::chrono::steady_clock::now();
  const std::uint64_t warm = std::min<std::uint64_t>(20, c->total_steps);
  const std::uint64_t n = std::min<std::uint64_t>(200, c->total_steps - warm);
  for (std::uint64_t i = 0; i < warm + n; ++i) {
    if (i == warm) clock_start = std::chrono::steady_clock::now();
    c->before_step(stepper, state);
    stepper.step(false);
  }
  const double per_step =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count() /
      static_cast<double>(std::max<std::uint64_t>(n, 1));
  fmt::print("timing: {:.3g} ms per step on {} threads; estimated run time {}\n", per_step * 1e3,
             omp_get_max_threads(), format_duration(per_step * static_cast<double>(c->total_steps)));
  return 0;
}

namespace {

const std::vector<std::pair<const char*, const char*>> standard_scalars = {
    {"time", "s"},
    {"kinetic_energy", "J"},
    {"strain_energy", "J"},
    {"contact_energy", "J"},
    {"external_work", "J"},
    {"constraint_work", "J"},
    {"damping_dissipation", "J"},
    {"viscous_dissipation", "J"},
    {"contact_dissipation", "J"},
    {"energy_residual", "J"},
};

void write_summary_json(const fs::path& path, const Case& c, const std::vector<CheckResult>& checks,
                        double wall_s, std::uint64_t steps) {
  std::ofstream out(path);
  out << "{\n";
  out << fmt::format("  \"gouge_version\": \"{}\",\n  \"case\": \"{}\",\n", version_string, c.name());
  out << fmt::format("  \"steps\": {},\n  \"dt_s\": {:.17g},\n  \"wall_time_s\": {:.6g},\n", steps, c.dt,
                     wall_s);
  out << "  \"checks\": [";
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const CheckResult& r = checks[i];
    out << fmt::format(
        "{}\n    {{\"quantity\": \"{}\", \"unit\": \"{}\", \"measured\": {:.17g}, \"expected\": {:.17g}, "
        "\"relative_tolerance\": {}, \"passed\": {}}}",
        i ? "," : "", r.quantity, r.unit, r.measured, r.expected, r.tolerance, r.passed() ? "true" : "false");
  }
  out << "\n  ]\n}\n";
}

}  // namespace

int command_run(const RunOptions& o) {
  set_threads(o.threads);
  Config config = load_config(o);
  const fs::path dir(o.output_dir);
  if (fs::exists(dir) && !fs::is_empty(dir) && !o.overwrite) {
    fail("run directory '{}' exists and is not empty: choose a new directory or pass --overwrite",
         dir.string());
  }
  std::unique_ptr<Case> c = build_case(config);
  if (o.overwrite && fs::exists(dir)) {
    if (!fs::exists(dir / "config.toml") && !fs::is_empty(dir)) {
      fail("--overwrite: '{}' does not look like a gouge run directory (no config.toml); not removing it",
           dir.string());
    }
    fs::remove_all(dir);
  }
  fs::create_directories(dir);
  if (!log_to_file((dir / "log.txt").string())) fail("cannot write '{}'", (dir / "log.txt").string());
  {
    std::ofstream cfg(dir / "config.toml");
    cfg << "# resolved configuration written by gouge " << version_string << " from " << o.config_path
        << "\n";
    cfg << config.resolved_toml();
    if (!cfg) fail("cannot write '{}'", (dir / "config.toml").string());
  }
  Model& model = c->model;
  const StableStep st = element_stable_time_step(model);
  logger()->info("gouge {} running case '{}': {}", version_string, c->name(), c->description());
  logger()->info(
      "{} nodes, {} 3-node and {} 6-node elements; dt = {:.4g} s ({:.3f} of the stable {:.4g} s); {} steps; "
      "{} threads",
      model.mesh.node_count(), model.mesh.tri3.size(), model.mesh.tri6.size(), c->dt, c->dt / st.dt, st.dt,
      c->total_steps, omp_get_max_threads());

  State state = State::at_rest(model);
  Stepper stepper(model, state, c->dt);
  c->start(stepper, state);

  TimeSeriesWriter ts = TimeSeriesWriter::create((dir / "timeseries.h5").string());
  {
    H5File& file = ts.file();
    file.set_string_attribute("gouge_version", version_string);
    file.set_int_attribute("file_format_version", file_format_version);
    file.set_string_attribute("case", c->name());
    file.set_string_attribute("config", config.resolved_toml());
    file.set_double_attribute("dt", c->dt);
    file.set_int_attribute("record_every", static_cast<std::int64_t>(c->record_every));
    file.set_double_attribute("thickness", model.thickness);
  }
  ts.add_int("step", "", "time step index");
  for (const auto& [name, unit] : standard_scalars) ts.add_scalar(name, unit, "");
  const std::vector<SeriesSpec> extra = c->extra_series();
  for (const SeriesSpec& s : extra) {
    if (s.width > 0) {
      ts.add_vector(s.name, static_cast<std::size_t>(s.width), s.unit, s.description);
    } else {
      ts.add_scalar(s.name, s.unit, s.description);
    }
  }
  std::vector<std::vector<double>> values(extra.size());

  auto record = [&](const EnergySample& e) {
    ts.set_int("step", static_cast<std::int64_t>(e.step));
    ts.set_scalar("time", e.time);
    ts.set_scalar("kinetic_energy", e.kinetic);
    ts.set_scalar("strain_energy", e.strain);
    ts.set_scalar("contact_energy", e.contact_potential);
    ts.set_scalar("external_work", e.ledger.external_work);
    ts.set_scalar("constraint_work", e.ledger.constraint_work);
    ts.set_scalar("damping_dissipation", e.ledger.damping_dissipation);
    ts.set_scalar("viscous_dissipation", e.ledger.viscous_dissipation);
    ts.set_scalar("contact_dissipation", e.ledger.contact_dissipation);
    ts.set_scalar("energy_residual", e.balance_residual);
    c->record_extra(state, stepper, values);
    for (std::size_t k = 0; k < extra.size(); ++k) {
      if (extra[k].width > 0) {
        ts.set_vector(extra[k].name, values[k]);
      } else {
        ts.set_scalar(extra[k].name, values[k].at(0));
      }
    }
    ts.commit_row();
    ts.flush();
  };

  Progress progress(c->total_steps, c->dt);
  double max_total = 0.0;
  try {
    for (std::uint64_t i = 0; i < c->total_steps; ++i) {
      c->before_step(stepper, state);
      const bool sample = state.step % c->record_every == 0;
      stepper.step(sample);
      if (sample) {
        record(stepper.last_sample());
        max_total = std::max(max_total, std::abs(stepper.last_sample().total()));
      }
      if (state.step % 1000 == 0 || sample) stepper.check_health();
      progress.update(state.step, state.time, c->phase(state));
    }
  } catch (const Error& e) {
    ts.flush();
    logger()->error("{}", e.what());
    logger()->error("the records up to step {} are in {}", state.step, (dir / "timeseries.h5").string());
    close_log_files();
    throw;
  }
  progress.finish(state.step, state.time);
  const EnergySample& last = stepper.last_sample();
  logger()->info(
      "energy: kinetic {:.6e} J, strain {:.6e} J, work in {:.6e} J, dissipated {:.6e} J, balance residual "
      "{:.3e} J ({:.2e} of the largest total energy)",
      last.kinetic, last.strain, last.ledger.external_work + last.ledger.constraint_work,
      last.ledger.damping_dissipation + last.ledger.viscous_dissipation + last.ledger.contact_dissipation,
      last.balance_residual, max_total > 0.0 ? last.balance_residual / max_total : 0.0);
  const std::vector<CheckResult> checks = c->finish(state);
  bool ok = true;
  for (const CheckResult& r : checks) {
    const double rel = (r.measured - r.expected) / r.expected;
    logger()->info(
        "check: {} = {:.6g} {} (expected {:.6g} {}, difference {:+.3f}%{}){}", r.quantity, r.measured, r.unit,
        r.expected, r.unit, 100.0 * rel,
        r.tolerance > 0.0 ? fmt::format(", tolerance {:.1f}%", 100.0 * r.tolerance) : std::string(),
        r.passed() ? "" : "  FAILED");
    ok = ok && r.passed();
  }
  write_summary_json(dir / "summary.json", *c, checks, progress.elapsed_s(), state.step);
  logger()->info("results: {}/timeseries.h5 (time series), {}/summary.json, {}/config.toml, {}/log.txt",
                 dir.string(), dir.string(), dir.string(), dir.string());
  close_log_files();
  return ok ? 0 : 3;
}

}  // namespace gouge
