#include "commands.hpp"

#include <omp.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string_view>

#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/case_config.hpp"
#include "gouge/io/checkpoint.hpp"
#include "gouge/io/config.hpp"
#include "gouge/io/hdf5_file.hpp"
#include "gouge/io/snapshot.hpp"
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
  for (const std::string& line : c->info_lines()) fmt::print("{}\n", line);
  // Estimated run time from a short timing on a scratch state: at least 200 steps and 0.5 s (or
  // the whole run, if shorter), after 20 steps of warm-up.
  State state = State::at_rest(c->model);
  Stepper stepper(c->model, state, c->dt);
  stepper.set_composite_every(c->composite_every);
  c->start(stepper, state);
  const std::uint64_t warm = std::min<std::uint64_t>(20, c->total_steps);
  for (std::uint64_t i = 0; i < warm; ++i) {
    c->before_step(stepper, state);
    stepper.step(false);
  }
  auto thread_cpu_seconds = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const auto clock_start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  };
  std::uint64_t n = 0;
  while (warm + n < c->total_steps && (n < 200 || wall() < 0.5)) {
    c->before_step(stepper, state);
    stepper.step(false);
    ++n;
  }
  const double wall_s = wall();
  const double per_step = wall_s / static_cast<double>(std::max<std::uint64_t>(n, 1));
  fmt::print("timing: {:.3g} ms per step on {} threads ({} steps); estimated run time {}\n", per_step * 1e3,
             omp_get_max_threads(), n, format_duration(per_step * static_cast<double>(c->total_steps)));
  // The main thread computes (or spins at the barriers) throughout: less CPU time than wall time
  // means that other jobs took its core.
  const double share = wall_s > 0.0 ? (thread_cpu_seconds() - cpu_start) / wall_s : 1.0;
  if (n > 0 && share < 0.8) {
    fmt::print(
        "warning: the timing's main thread ran only {:.0f} % of its wall time: other jobs share the "
        "machine, and a run with the cores free would take less than this estimate\n",
        100.0 * share);
  }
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

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void on_stop_signal(int) {
  stop_requested = 1;
}

struct SignalGuard {
  SignalGuard() {
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) fail("cannot write '{}'", path.string());
}

// Whether `key=value` sets one of `keys` (the key with its blanks trimmed).
bool sets_one_of(const std::vector<std::string>& keys, const std::string& assignment) {
  std::string key = assignment.substr(0, assignment.find('='));
  key.erase(0, key.find_first_not_of(" \t"));
  key.erase(key.find_last_not_of(" \t") + 1);
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Applies the --set assignments of a resume or a fork, each of which must set one of `keys`:
// "<lead>: --set k=v is not allowed with it (only <keys> may change<tail>)" otherwise.
void apply_restricted(Config& config, const std::vector<std::string>& overrides,
                      const std::vector<std::string>& keys, std::string_view lead, std::string_view tail) {
  for (const std::string& s : overrides) {
    if (!sets_one_of(keys, s))
      fail("{}: --set {} is not allowed with it (only {} may change{})", lead, s, fmt::join(keys, ", "),
           tail);
    config.apply_override(s);
  }
}

}  // namespace

bool is_continuable(const std::string& assignment) {
  return sets_one_of(continuable_keys, assignment);
}

int command_run(const RunOptions& o) {
  set_threads(o.threads);
  const bool resume = !o.resume_dir.empty();
  // A fork is a new run that starts from another run's checkpoint, with other numerics or output
  // from there on (a finer dt or denser records through one slip, say); the source is not touched.
  const bool forked = !o.fork_dir.empty();
  const fs::path source(forked ? o.fork_dir : o.resume_dir);
  const fs::path dir(resume ? o.resume_dir : o.output_dir);
  if (forked && !fs::exists(source / "config.toml")) {
    fail("--fork {}: no config.toml there (give a gouge run directory)", source.string());
  }
  if (forked && fs::exists(dir) && fs::equivalent(dir, source)) {
    fail("--fork {} -o {}: the fork needs a directory of its own (to go on in place: --resume)",
         source.string(), dir.string());
  }
  Config config = resume || forked ? Config::from_file((source / "config.toml").string()) : load_config(o);
  // A run begun before contact.potential existed (2026-12-20) goes on with the law it was run with.
  const bool predates_potential =
      (resume || forked) && config.has("contact") && !config.has("contact.potential");
  if (predates_potential) config.apply_override("contact.potential=edge");
  if (forked && !fs::exists(source / "checkpoint.h5")) {
    fail(
        "--fork {}: no checkpoint.h5 there to start from (a run writes one every output.checkpoint_every "
        "steps, at its end when that is > 0, and when interrupted)",
        source.string());
  }
  if (forked) {
    apply_restricted(config, o.overrides, forkable_keys, "--fork starts from the source run's state",
                     ": the numerics and the output, not the model or its loads");
  }
  // A resumed run may change only what does not touch the model or the steps already done: a
  // longer (or shorter) shear extends (or ends) it as if it had been configured so from the start.
  std::string extended;
  if (resume && !o.overrides.empty()) {
    apply_restricted(config, o.overrides, continuable_keys, "--resume continues a run as configured",
                     " when a run goes on");
    extended = fmt::format("{}", fmt::join(o.overrides, " --set "));
  }
  if (!resume && fs::exists(dir) && !fs::is_empty(dir) && !o.overwrite) {
    fail("run directory '{}' exists and is not empty: choose a new directory or pass --overwrite",
         dir.string());
  }
  std::unique_ptr<Case> c = build_case(config);
  const std::string hash = model_hash(c->model);
  // A fork's checkpoint is read and checked before anything is written.
  const fs::path from = source / "checkpoint.h5";  // a fork's source checkpoint
  std::optional<Checkpoint> fork_checkpoint;
  double forked_dt = 0.0;  // the source's dt (a fork)
  if (forked) {
    fork_checkpoint = read_checkpoint(from.string());
    const Checkpoint& cp = *fork_checkpoint;
    if (cp.model_hash != hash) {
      fail(
          "checkpoint '{}' belongs to another model (hash {} != {}): the source's config.toml or gouge "
          "changed",
          from.string(), cp.model_hash, hash);
    }
    forked_dt = cp.stepper.get_double("stepper_dt");
    // A fault-model checkpoint from before 2026-12-20 has no shear start; a finished run's is then
    // derived from its shear steps times dt, which must be the dt it was run with.
    if (forked_dt != c->dt && cp.case_state.ints.count("protocol_phase") != 0 &&
        cp.case_state.doubles.count("protocol_shear_start") == 0) {
      fail(
          "--fork {} --set time.dt: its checkpoint was written before 2026-12-20 and holds no shear start; "
          "fork it with its own dt ({} s), or resume it once first (gouge run --resume {}), which writes a "
          "checkpoint that has it",
          source.string(), forked_dt, source.string());
    }
  }
  if (!resume) {
    if (o.overwrite && fs::exists(dir)) {
      if (!fs::exists(dir / "config.toml") && !fs::is_empty(dir)) {
        fail("--overwrite: '{}' does not look like a gouge run directory (no config.toml); not removing it",
             dir.string());
      }
      fs::remove_all(dir);
    }
    fs::create_directories(dir);
    const std::string origin =
        forked ? fmt::format("(gouge run --fork {}{}{})", source.string(),
                             o.overrides.empty() ? "" : " --set ", fmt::join(o.overrides, " --set "))
               : fmt::format("from {}", o.config_path);
    write_text(dir / "config.toml", fmt::format("# resolved configuration written by gouge {} {}\n{}",
                                                version_string, origin, config.resolved_toml()));
  }
  if (!log_to_file((dir / "log.txt").string(), resume)) fail("cannot write '{}'", (dir / "log.txt").string());
  Model& model = c->model;
  const StableStep st = element_stable_time_step(model);
  logger()->info("gouge {} {} case '{}': {}", version_string,
                 resume ? "resuming" : (forked ? "forking" : "running"), c->name(), c->description());
  logger()->info(
      "{} nodes, {} 3-node and {} 6-node elements; dt = {:.4g} s (element limit {:.4g} s); {} threads",
      model.mesh.node_count(), model.mesh.tri3.size(), model.mesh.tri6.size(), c->dt, st.dt,
      omp_get_max_threads());
  for (const std::string& line : c->info_lines()) logger()->info("{}", line);
  if (predates_potential) {
    logger()->info(
        "{}/config.toml has no contact.potential (the run was begun before it existed): it goes on with "
        "\"edge\", the penalty energy it was run with{}",
        source.string(), forked ? " (--set contact.potential=triangle to change it from the fork on)" : "");
  }

  State state = State::at_rest(model);
  Stepper stepper(model, state, c->dt);
  stepper.set_composite_every(c->composite_every);
  const fs::path checkpoint_path = dir / "checkpoint.h5";
  const fs::path series_path = dir / "timeseries.h5";
  std::uint64_t rows = 0, snapshots = 0;
  if (forked) {
    Checkpoint& cp = *fork_checkpoint;
    state = std::move(cp.state);
    stepper.restore(cp.stepper, true);
    c->restore(cp.case_state);
    logger()->info(
        "forked from {} at step {} (t = {:.6g} s, phase '{}'){}", from.string(), state.step, state.time,
        c->phase(state),
        o.overrides.empty() ? "" : fmt::format(" with --set {}", fmt::join(o.overrides, " --set ")));
    if (forked_dt != c->dt) {
      logger()->info(
          "dt {:.4g} s -> {:.4g} s: the half-step velocities go on as they are, so their time shifts once by "
          "{:.3g} s (a perturbation of a (dt_old - dt)/2 in the velocity)",
          forked_dt, c->dt, 0.5 * (forked_dt - c->dt));
    }
    if (c->finished(state)) {
      logger()->warn(
          "the source run had finished (phase '{}' at t = {:.6g} s): nothing is left to step unless the fork "
          "sets a longer protocol.shear_duration",
          c->phase(state), state.time);
    }
  }
  if (resume) {
    if (!fs::exists(checkpoint_path)) {
      fail(
          "no checkpoint at '{}' to go on from: a run writes one every output.checkpoint_every steps, at its "
          "end when that is > 0, and when interrupted (SIGINT, SIGTERM){}",
          checkpoint_path.string(),
          extended.empty()
              ? ""
              : "; to shear a finished run for longer, run it with output.checkpoint_every > 0 (the "
                "mini and paper presets have it; the tiny preset's is 0)");
    }
    Checkpoint cp = read_checkpoint(checkpoint_path.string());
    if (cp.model_hash != hash) {
      fail(
          "checkpoint '{}' belongs to another model (hash {} != {}): the configuration or gouge changed (a "
          "fault_gouge run begun before 2026-12-18 numbers its plates as Gmsh does: add plate_order = "
          "\"gmsh\" to [model] in its config.toml)",
          checkpoint_path.string(), cp.model_hash, hash);
    }
    state = std::move(cp.state);
    stepper.restore(cp.stepper);
    c->restore(cp.case_state);
    rows = cp.rows;
    snapshots = cp.snapshots;
    logger()->info("resumed from step {} (t = {:.6g} s, {} records)", state.step, state.time, rows);
    if (!extended.empty()) {
      // The run is no longer finished (a sweep reads run_summary.json as "finished"), and a later
      // resume goes on with the new settings.
      fs::remove(dir / "run_summary.json");
      write_text(dir / "config.toml",
                 fmt::format("# resolved configuration written by gouge {} (gouge run --resume --set {})\n{}",
                             version_string, extended, config.resolved_toml()));
      logger()->info("continuing with --set {} (written into config.toml)", extended);
    }
    if (c->finished(state)) {
      logger()->warn(
          "the run in '{}' had already finished (phase '{}' at t = {:.6g} s): nothing is left to step. To "
          "shear for longer: gouge run --resume {} --set protocol.shear_duration=T (T in seconds of shear, "
          "more than the run's)",
          dir.string(), c->phase(state), state.time, dir.string());
    }
  }
  c->start(stepper, state);

  TimeSeriesWriter ts = resume ? TimeSeriesWriter::resume(series_path.string(), rows)
                               : TimeSeriesWriter::create(series_path.string());
  if (!extended.empty()) ts.file().set_string_attribute("config", config.resolved_toml());
  if (!resume) {
    H5File& file = ts.file();
    if (forked) {
      file.set_string_attribute("forked_from", fs::absolute(source).string());
      file.set_int_attribute("fork_step", static_cast<std::int64_t>(state.step));
      file.set_double_attribute("fork_time", state.time);
      file.set_double_attribute("fork_source_dt", forked_dt);
    }
    file.set_string_attribute("case", c->name());
    file.set_string_attribute("config", config.resolved_toml());
    file.set_double_attribute("dt", c->dt);
    file.set_int_attribute("record_every", static_cast<std::int64_t>(c->record_every));
    file.set_double_attribute("thickness", model.thickness);
    file.set_string_attribute("model_hash", hash);
    for (const auto& [name, value] : c->file_attributes()) file.set_double_attribute(name, value);
  }
  const std::vector<std::string> phases = c->phase_names();
  auto phase_code = [&](const std::string& name) {
    for (std::size_t i = 0; i < phases.size(); ++i) {
      if (phases[i] == name) return static_cast<std::int64_t>(i);
    }
    return static_cast<std::int64_t>(-1);
  };
  const auto step_col = ts.add_int("step", "", "time step index");
  const auto phase_col = ts.add_int("phase", "", "phase code: index into the attribute phase_names");
  {
    std::string csv;
    for (const std::string& ph : phases) csv += (csv.empty() ? "" : ",") + ph;
    ts.set_column_attribute(phase_col, "phase_names", csv);
  }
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
  SnapshotWriter snaps(dir.string());
  if (resume) snaps.resume(state.time);

  auto record = [&](const EnergySample& e) {
    ts.set_int(step_col, static_cast<std::int64_t>(e.step));
    ts.set_int(phase_col, phase_code(c->phase(state)));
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
  };
  auto checkpoint = [&]() {
    Checkpoint cp;
    cp.state = state;
    stepper.save(cp.stepper);
    c->save(cp.case_state);
    cp.rows = ts.rows();
    cp.snapshots = snaps.count();
    cp.model_hash = hash;
    write_checkpoint(checkpoint_path.string(), cp);
  };
  auto snapshot = [&](const std::string& label) {
    const std::string path = snaps.write(model, state, label);
    logger()->info("snapshot '{}' at t = {:.6g} s: {}", label, state.time, path);
  };

  SignalGuard signals;
  Progress progress(c->total_steps, c->dt, o.progress_every);
  double max_total = 0.0;
  std::string last_phase = c->phase(state);
  if (!resume && c->snapshot_every > 0) snapshot(forked ? "fork" : "initial");
  (void)snapshots;
  try {
    while (!c->finished(state)) {
      c->before_step(stepper, state);
      const std::string ph = c->phase(state);
      if (ph != last_phase) {
        if (c->snapshot_every > 0) snapshot("end of " + last_phase);
        last_phase = ph;
      }
      if (c->finished(state)) break;
      const bool sample = state.step % c->record_every == 0;
      stepper.step(sample);
      if (sample) {
        record(stepper.last_sample());
        max_total = std::max(max_total, std::abs(stepper.last_sample().total()));
        stepper.check_health();
      } else if (state.step % 1000 == 0) {
        stepper.check_health();
      }
      if (c->snapshot_every > 0 && state.step % c->snapshot_every == 0)
        snapshot(fmt::format("step {}", state.step));
      if (c->checkpoint_every > 0 && state.step % c->checkpoint_every == 0) checkpoint();
      progress.update(state.step, state.time, ph, [&] { return c->remaining_steps(state); });
      if (stop_requested) {
        checkpoint();
        progress.finish(state.step, state.time);
        logger()->warn(
            "interrupted at step {} (t = {:.6g} s): checkpoint written; continue with: gouge run --resume {}",
            state.step, state.time, dir.string());
        close_log_files();
        return 130;
      }
    }
  } catch (const Error& e) {
    ts.flush();
    logger()->error("{}", e.what());
    logger()->error("the records up to step {} are in {}", state.step, series_path.string());
    close_log_files();
    throw;
  }
  progress.finish(state.step, state.time);
  if (c->snapshot_every > 0) snapshot("final");
  if (c->checkpoint_every > 0) checkpoint();
  const EnergySample& last = stepper.last_sample();
  // In a sheared model the work flows through into dissipation: the residual against what was
  // dissipated says more than against the energy held at any one time.
  const double dissipated =
      last.ledger.damping_dissipation + last.ledger.viscous_dissipation + last.ledger.contact_dissipation;
  logger()->info(
      "energy: kinetic {:.6e} J, strain {:.6e} J, contact {:.6e} J, work in {:.6e} J, dissipated {:.6e} J, "
      "balance residual {:.3e} J ({:.2e} of the largest total energy, {:.2e} of the energy dissipated)",
      last.kinetic, last.strain, last.contact_potential,
      last.ledger.external_work + last.ledger.constraint_work, dissipated, last.balance_residual,
      max_total > 0.0 ? last.balance_residual / max_total : 0.0,
      dissipated > 0.0 ? last.balance_residual / dissipated : 0.0);
  const std::vector<CheckResult> checks = c->finish(state);
  bool ok = true;
  for (const CheckResult& r : checks) {
    const double rel = (r.measured - r.expected) / r.expected;
    logger()->info(
        "check: {} = {:.6g} {} (expected {:.6g} {}, difference {:+.3f}%{}){}", r.quantity, r.measured, r.unit,
        r.expected, r.unit, 100.0 * rel,
        r.tolerance > 0.0 ? fmt::format(", tolerance {:.3g}%", 100.0 * r.tolerance) : std::string(),
        r.passed() ? "" : "  FAILED");
    ok = ok && r.passed();
  }
  write_summary_json(dir / "run_summary.json", *c, checks, progress.elapsed_s(), state.step);
  logger()->info(
      "results in {}/: timeseries.h5 (time series), run_summary.json (checks), config.toml, log.txt{}",
      dir.string(), c->snapshot_every > 0 ? ", fields.pvd (snapshots for ParaView)" : "");
  close_log_files();
  return ok ? 0 : 3;
}

}  // namespace gouge
