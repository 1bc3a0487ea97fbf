// Cost of the whole time step of the fault-gouge model (issue 6) for the paper preset
// (examples/paper.toml: 2,817 grains, two composite-element plates, foams, bars) and the mini
// preset (examples/mini.toml), at 1 and 2 OpenMP threads. Prints, per preset and thread count:
//   ms per step (the run loop: protocol controls + Stepper::step, as `gouge run` does),
//   element-steps/s (3-node + 6-node elements per second of whole steps), contact-steps/s (contact
//   evaluations of the whole model per second) and active-point-steps/s,
//   the time split by phase of the step (Stepper::set_timing): 3-node elements, composite
//   elements, contact (skin check, narrow phase and any rebuild), loads and rigid groups,
//   integration and constraints; the broad-phase rebuild cost and how often it happened; the
//   recording cost per step (sample step, recorded quantities and the health check, amortised
//   over output.record_every and 1,000 steps), and peak memory (getrusage maxrss).
//
// The state: the preset's protocol, shortened so that the set-up costs a minute or so, not days:
// the bars close at 1 m/s (ramped over 0.2 ms, mass damping 2,000 1/s) until the top bar feels
// the normal load, the load is ramped over 0.5 ms, relaxed for at most 2 ms (damping 4,000 1/s),
// then sheared at the preset's V for 2,000 steps. This is a compacted, loaded gouge in shear:
// every grain in contact, the pair lists and friction histories of a shear state; it is not the
// dense steady state of a long shear run (fewer contacts per grain, see `points` in the table).
// The state is cached as a checkpoint (step_cache/<preset>.h5 next to this program; --cache=DIR,
// --fresh to rebuild it) so that later runs start timing at once.
//
// Run: build/release/bench/step [--presets=paper,mini] [--steps=N] [--cache=DIR] [--fresh]
//      [--set=KEY=VALUE ...] (configuration overrides after the shortened protocol's, e.g.
//      --set=contact.skin=1.5e-5; a state prepared with overrides is not written to the cache)
//      [--from-gmsh-order] plus Google Benchmark flags (--benchmark_repetitions=3 ...).
// A preset may carry overrides of its own, "PRESET@KEY=VALUE@KEY=VALUE":
// --presets=paper,paper@model.plate_order=gmsh
// --benchmark_repetitions=8 --benchmark_enable_random_interleaving=true times two variants in one
// process, their repetitions interleaved, so that a shared host's slow and fast phases fall on both.
// --rounds=N [--threads=1,2] does that without Google Benchmark: in each of N rounds every preset
// runs 3 x --steps steps at each thread count, in an order that rotates from round to round; each
// run's time is divided by the first preset's in the same round and thread count, and the medians of
// those ratios are printed (the host's phase, which changes within seconds here, cancels in them).
// --from-gmsh-order: the cached checkpoint was written by the same configuration with
// model.plate_order = gmsh (the plates' numbering before 2026-12-18, e.g. the dense states of
// docs/performance.md); its positions, velocities, constraint state and protocol phase are carried
// over to this model's numbering by the nodes' bodies and reference positions, and the contact pairs
// and friction history start empty (rebuilt at the first step). Compare the two numberings with
// --from-gmsh-order on both (--set=model.plate_order=gmsh, or a preset entry with it, for the old one),
// so that both start from the same carried state.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "gouge/contact/contact_model.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/io/case_config.hpp"
#include "gouge/io/checkpoint.hpp"
#include "gouge/io/config.hpp"
#include "gouge/scenario/case.hpp"
#include "gouge/solver/stepper.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gouge;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

double max_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

double current_rss_mb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0);
}

// The protocol overrides of the short preparation (see the header comment).
const std::vector<std::string> fast_protocol = {
    "protocol.consolidation_velocity=1.0", "protocol.consolidation_ramp_time=2e-4",
    "protocol.consolidation_damping=2000", "protocol.load_ramp_time=5e-4",
    "protocol.relax_damping=4000",         "protocol.relax_max_time=2e-3"};
constexpr std::uint64_t shear_warm_steps = 2000;
constexpr std::uint64_t max_prepare_steps = 400000;

struct Prepared {
  std::string preset;
  std::unique_ptr<Case> c;
  State state;
  std::unique_ptr<Stepper> stepper;
  ContactModel* contact = nullptr;
  double prepare_s = 0.0;
  std::uint64_t prepare_steps = 0;
  bool from_cache = false;
  double rss_after_prepare_mb = 0.0, max_rss_after_prepare_mb = 0.0;
  std::size_t elements() const { return c->model.cst.size() + c->model.composite.size(); }
};

// The checkpoint `cp` of `from` (same bodies, another storage order) as one of `to`: nodes matched by
// their reference positions; the contact pairs and friction history are dropped.
void carry_checkpoint(Checkpoint& cp, const Model& from, const Model& to) {
  const Mesh &a = from.mesh, &b = to.mesh;
  if (a.node_count() != b.node_count() || a.bodies.size() != b.bodies.size())
    fail("--from-gmsh-order: the models differ ({} and {} nodes)", a.node_count(), b.node_count());
  // Nodes are matched by (body, x, y): bodies by name, since the bars share their faces' positions
  // with the plates.
  std::vector<Index> body_of(b.bodies.size());  // body of `from` with the name of body k of `to`
  for (std::size_t k = 0; k < b.bodies.size(); ++k) body_of[k] = a.body_index(b.bodies[k].name);
  auto key_a = [&](Index u) { return std::tuple(a.node_body[u], a.x0[u], a.y0[u]); };
  auto key_b = [&](Index w) { return std::tuple(body_of[b.node_body[w]], b.x0[w], b.y0[w]); };
  std::vector<Index> by_position(a.node_count());
  for (Index v = 0; v < a.node_count(); ++v) by_position[v] = v;
  std::sort(by_position.begin(), by_position.end(), [&](Index u, Index v) { return key_a(u) < key_a(v); });
  std::vector<Index> old_of(b.node_count());  // node of `from` at node v's place in `to`
  std::vector<char> taken(a.node_count(), 0);
  for (Index v = 0; v < b.node_count(); ++v) {
    const auto it = std::lower_bound(by_position.begin(), by_position.end(), v,
                                     [&](Index u, Index w) { return key_a(u) < key_b(w); });
    if (it == by_position.end() || key_a(*it) != key_b(v) || taken[*it])
      fail("--from-gmsh-order: node {} at ({}, {}) has no node of its own in the checkpoint's model", v,
           b.x0[v], b.y0[v]);
    taken[*it] = 1;
    old_of[v] = *it;
  }
  auto permute = [&](std::vector<double>& values, const char* what) {
    if (values.size() != old_of.size())
      fail("--from-gmsh-order: '{}' has {} values, not one per node ({})", what, values.size(),
           old_of.size());
    std::vector<double> out(values.size());
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = values[old_of[v]];
    values = std::move(out);
  };
  permute(cp.state.x, "x");
  permute(cp.state.y, "y");
  permute(cp.state.vx, "vx");
  permute(cp.state.vy, "vy");
  for (const char* name : {"stepper_vx_set", "stepper_vy_set", "stepper_rx", "stepper_ry",
                           "stepper_composite_held_fx", "stepper_composite_held_fy"}) {
    const auto it = cp.stepper.doubles.find(name);
    if (it != cp.stepper.doubles.end()) permute(it->second, name);
  }
  cp.case_state.ints["contact_built"] = {0};
  cp.case_state.ints["contact_pairs"].clear();
  for (const char* name : {"contact_history_point", "contact_history_body", "contact_history_edge"})
    cp.case_state.ints[name].clear();
  cp.case_state.doubles["contact_history_slip"].clear();
  cp.case_state.doubles.erase("contact_pending_dissipation");
}

std::unique_ptr<Prepared> prepare(const std::string& preset, const fs::path& cache_dir, bool fresh,
                                  const std::vector<std::string>& overrides, bool from_gmsh_order) {
  auto p = std::make_unique<Prepared>();
  p->preset = preset;
  const auto t0 = clock_type::now();
  Config config = Config::from_file(std::string(GOUGE_SOURCE_DIR) + "/examples/" + preset + ".toml");
  for (const std::string& s : fast_protocol) config.apply_override(s);
  for (const std::string& s : overrides) config.apply_override(s);
  p->c = build_case(config);
  Case& c = *p->c;
  p->state = State::at_rest(c.model);
  p->stepper = std::make_unique<Stepper>(c.model, p->state, c.dt);
  p->stepper->set_composite_every(c.composite_every);
  const fs::path cache = cache_dir / (preset + ".h5");
  const std::string hash = model_hash(c.model);
  bool keep_cache = false;
  if (from_gmsh_order) {
    if (!fs::exists(cache)) fail("--from-gmsh-order: no checkpoint at '{}'", cache.string());
    Config gmsh_config = config;
    gmsh_config.apply_override("model.plate_order=gmsh");
    const std::unique_ptr<Case> gmsh_case = build_case(gmsh_config);
    Checkpoint cp = read_checkpoint(cache.string());
    if (cp.model_hash != model_hash(gmsh_case->model))
      fail("--from-gmsh-order: '{}' was not written by this configuration with model.plate_order = gmsh",
           cache.string());
    carry_checkpoint(cp, gmsh_case->model, c.model);
    p->state = std::move(cp.state);
    p->stepper->restore(cp.stepper);
    c.restore(cp.case_state);
    p->from_cache = true;
  } else if (!fresh && fs::exists(cache)) {
    Checkpoint cp = read_checkpoint(cache.string());
    if (cp.model_hash == hash) {
      p->state = std::move(cp.state);
      p->stepper->restore(cp.stepper);
      c.restore(cp.case_state);
      p->from_cache = true;
    } else {
      // A state of another model (a dense state in Gmsh's numbering, say) is kept: it may have
      // taken hours to make. --fresh replaces it.
      keep_cache = true;
      std::fprintf(stderr,
                   "%s: '%s' holds a state of another model (one written with model.plate_order = gmsh "
                   "needs --from-gmsh-order, one with model.node_order = rows while the preset has "
                   "columns needs --presets=PRESET@model.node_order=rows); timing a freshly prepared "
                   "state, which is not written over it (--fresh replaces it)\n",
                   preset.c_str(), cache.string().c_str());
    }
  }
  c.start(*p->stepper, p->state);
  if (!p->from_cache) {
    std::uint64_t shear_steps = 0;
    while (!c.finished(p->state) && shear_steps < shear_warm_steps && p->prepare_steps < max_prepare_steps) {
      c.before_step(*p->stepper, p->state);
      p->stepper->step(p->state.step % c.record_every == 0);
      if (p->state.step % 1000 == 0) p->stepper->check_health();
      if (c.phase(p->state) == "shear") ++shear_steps;
      ++p->prepare_steps;
    }
    if (overrides.empty() && !keep_cache) {
      fs::create_directories(cache_dir);
      Checkpoint cp;
      cp.state = p->state;
      p->stepper->save(cp.stepper);
      c.save(cp.case_state);
      cp.model_hash = hash;
      write_checkpoint(cache.string(), cp);
    }
  }
  for (ForceContributor* f : p->stepper->contributors()) {
    if (auto* cm = dynamic_cast<ContactModel*>(f)) p->contact = cm;
  }
  p->prepare_s = seconds_since(t0);
  p->rss_after_prepare_mb = current_rss_mb();
  p->max_rss_after_prepare_mb = max_rss_mb();
  return p;
}

struct Result {
  std::string preset;
  int threads = 0;
  double ms_per_step = 0.0;
  std::uint64_t steps = 0;
  StepTimings timings;
  std::uint64_t rebuilds = 0;
  std::uint64_t skin_checks = 0;  // evaluations whose skin check read the contact nodes
  std::uint64_t visits = 0;       // targets visited by the narrow phase (the others were asleep)
  double rebuild_ms = 0.0;        // one rebuild of the candidate pairs
  double recording_ms = 0.0;      // per step, amortised
  double elements = 0.0, points = 0.0, pairs = 0.0, candidates = 0.0;
};
std::vector<Result> results;

// One rebuild of the candidate pairs at the current positions: the first evaluation of a fresh
// ContactModel with the same skin (it always builds) minus its second (no build).
double rebuild_ms(Prepared& p) {
  const Model& m = p.c->model;
  ContactParams params = p.contact->params();
  params.skin = p.contact->skin();
  std::vector<double> fx(p.state.x.size()), fy(p.state.x.size());
  const NodeView view{p.state.x.data(),  p.state.y.data(), p.state.vx.data(),
                      p.state.vy.data(), fx.data(),        fy.data()};
  std::vector<double> samples;
  for (int r = 0; r < 3; ++r) {
    ContactModel fresh(m.mesh, m.thickness, params);
    auto t0 = clock_type::now();
    fresh.evaluate(view, p.c->dt);
    const double first = seconds_since(t0);
    t0 = clock_type::now();
    fresh.evaluate(view, p.c->dt);
    samples.push_back(1e3 * (first - seconds_since(t0)));
  }
  std::sort(samples.begin(), samples.end());
  return samples[1];
}

// Recording cost per step: a sample step's extra cost over a plain step and the recorded
// quantities, every record_every steps, and the health check every 1,000 steps (as `gouge run`).
double recording_ms(Prepared& p) {
  Case& c = *p.c;
  Stepper& s = *p.stepper;
  std::vector<std::vector<double>> values(c.extra_series().size());
  auto time_of = [&](auto&& f) {
    std::vector<double> t;
    for (int r = 0; r < 5; ++r) {
      const auto t0 = clock_type::now();
      f();
      t.push_back(seconds_since(t0));
    }
    std::sort(t.begin(), t.end());
    return t[2];
  };
  const double plain = time_of([&] {
    c.before_step(s, p.state);
    s.step(false);
  });
  const double sampled = time_of([&] {
    c.before_step(s, p.state);
    s.step(true);
    c.record_extra(p.state, s, values);
  });
  const double health = time_of([&] { s.check_health(); });
  return 1e3 * (std::max(0.0, sampled - plain) / static_cast<double>(c.record_every) + health / 1000.0);
}

std::map<std::string, std::unique_ptr<Prepared>> prepared;

// Times `steps` steps once per call of the function that `loop` is given (after a warm-up), and
// returns the result with the phase split. `loop` calls it as often as its driver wants.
template <typename Loop>
Result timed(Prepared* p, int threads, std::uint64_t steps, Loop&& loop) {
  omp_set_num_threads(threads);
  Case& c = *p->c;
  Stepper& s = *p->stepper;
  // Warm-up: thread pool, caches, a rebuild after the thread count changed.
  for (int i = 0; i < 20; ++i) {
    c.before_step(s, p->state);
    s.step(false);
  }
  s.reset_timings();
  s.set_timing(true);
  const std::uint64_t rebuilds0 = p->contact->rebuilds();
  const std::uint64_t checks0 = p->contact->skin_checks();
  const std::uint64_t visits0 = p->contact->target_visits();
  std::uint64_t done = 0;
  double elapsed = 0.0;
  loop([&] {
    const auto t0 = clock_type::now();
    for (std::uint64_t i = 0; i < steps; ++i) {
      c.before_step(s, p->state);
      s.step(false);
    }
    const double t = seconds_since(t0);
    elapsed += t;
    done += steps;
    return t;
  });
  s.set_timing(false);
  Result r;
  r.preset = p->preset;
  r.threads = threads;
  r.steps = done;
  r.ms_per_step = 1e3 * elapsed / static_cast<double>(done);
  r.timings = s.timings();
  r.rebuilds = p->contact->rebuilds() - rebuilds0;
  r.skin_checks = p->contact->skin_checks() - checks0;
  r.visits = p->contact->target_visits() - visits0;
  r.rebuild_ms = rebuild_ms(*p);
  r.recording_ms = recording_ms(*p);
  r.elements = static_cast<double>(p->elements());
  r.points = static_cast<double>(p->contact->active_point_count());
  r.pairs = static_cast<double>(p->contact->pair_count());
  r.candidates = static_cast<double>(p->contact->candidate_count());
  return r;
}

void bm_step(benchmark::State& bs, Prepared* p, int threads, std::uint64_t steps) {
  const Result r = timed(p, threads, steps, [&](auto&& one) {
    for (auto _ : bs) bs.SetIterationTime(one());
  });
  results.push_back(r);
  const double per_s = 1e3 / r.ms_per_step;
  bs.counters["ms_per_step"] = r.ms_per_step;
  bs.counters["element_steps_per_s"] = r.elements * per_s;
  bs.counters["contact_steps_per_s"] = per_s;
  bs.counters["points"] = r.points;
  bs.counters["rebuilds_per_1000"] = 1e3 * static_cast<double>(r.rebuilds) / static_cast<double>(r.steps);
}

// --rounds=N: every preset (and variant) at each thread count once per round, in an order that
// rotates from round to round; then each run's time divided by that of the first preset's run in the
// same round at the same thread count (the host's phase cancels in that ratio), with the medians.
void run_rounds(const std::vector<std::string>& presets, const std::vector<int>& threads_list, int rounds,
                const std::map<std::string, std::uint64_t>& steps_of) {
  std::map<std::pair<std::string, int>, std::vector<double>> ms, ratio;
  for (int round = 0; round < rounds; ++round) {
    for (int threads : threads_list) {
      std::map<std::string, double> this_round;
      for (std::size_t q = 0; q < presets.size(); ++q) {
        const std::string& name = presets[(q + static_cast<std::size_t>(round)) % presets.size()];
        results.push_back(timed(prepared[name].get(), threads, steps_of.at(name), [](auto&& one) {
          for (int i = 0; i < 3; ++i) one();
        }));
        this_round[name] = results.back().ms_per_step;
        std::printf("round %d: %s, %d threads: %.3f ms/step\n", round + 1, name.c_str(), threads,
                    results.back().ms_per_step);
        std::fflush(stdout);
      }
      for (const auto& [name, t] : this_round) {
        ms[{name, threads}].push_back(t);
        ratio[{name, threads}].push_back(t / this_round.at(presets.front()));
      }
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf("\n%d rounds, medians; ratio: to %s in the same round\n", rounds, presets.front().c_str());
  for (int threads : threads_list) {
    for (const std::string& name : presets) {
      const auto& r = ratio[{name, threads}];
      std::printf("%-40s %d threads: %.3f ms/step (%.3f to %.3f), ratio %.3f (%.3f to %.3f)\n", name.c_str(),
                  threads, median(ms[{name, threads}]),
                  *std::min_element(ms[{name, threads}].begin(), ms[{name, threads}].end()),
                  *std::max_element(ms[{name, threads}].begin(), ms[{name, threads}].end()), median(r),
                  *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()));
    }
  }
}

void print_tables() {
  std::printf("\n");
  for (const auto& [name, p] : prepared) {
    const Model& m = p->c->model;
    std::printf(
        "%s: %u nodes, %zu 3-node + %zu 6-node elements, %u contact triangles; state at step %llu (t = %.4g "
        "s, phase %s) %s in %.1f s; skin %.3g m\n",
        name.c_str(), m.mesh.node_count(), m.cst.size(), m.composite.size(), p->contact->triangles().size(),
        static_cast<unsigned long long>(p->state.step), p->state.time, p->c->phase(p->state).c_str(),
        p->from_cache ? "read from the cache" : fmt::format("prepared ({} steps)", p->prepare_steps).c_str(),
        p->prepare_s, p->contact->skin());
    std::printf("%s: memory after set-up: resident %.1f MiB, peak (maxrss) %.1f MiB\n", name.c_str(),
                p->rss_after_prepare_mb, p->max_rss_after_prepare_mb);
  }
  std::printf("\n%-6s %3s %9s %12s %12s %12s %8s %9s %10s %8s %9s\n", "preset", "thr", "ms/step", "elem-st/s",
              "contact-st/s", "point-st/s", "points", "pairs", "candidates", "speedup", "visited");
  for (const Result& r : results) {
    double base = 0.0;
    for (const Result& q : results) {
      if (q.preset == r.preset && q.threads == 1) base = q.ms_per_step;
    }
    const double per_s = 1e3 / r.ms_per_step;
    std::printf("%-6s %3d %9.3f %12.3e %12.1f %12.3e %8.0f %9.0f %10.0f %8.2f %9.0f\n", r.preset.c_str(),
                r.threads, r.ms_per_step, r.elements * per_s, per_s, r.points * per_s, r.points, r.pairs,
                r.candidates, base > 0.0 ? base / r.ms_per_step : 0.0,
                static_cast<double>(r.visits) / static_cast<double>(std::max<std::uint64_t>(r.steps, 1)));
  }
  std::printf("\nphase breakdown, ms per step (share of the step)\n%-6s %3s", "preset", "thr");
  const char* extra[] = {"rebuild(1x)", "rebuilds/1k", "checks/1k", "recording"};
  for (int k = 0; k < StepTimings::count; ++k) std::printf(" %19s", StepTimings::name(k));
  for (const char* e : extra) std::printf(" %12s", e);
  std::printf("\n");
  for (const Result& r : results) {
    const double steps = static_cast<double>(r.timings.steps);
    const double total = r.timings.total();
    std::printf("%-6s %3d", r.preset.c_str(), r.threads);
    for (int k = 0; k < StepTimings::count; ++k) {
      const double ms = 1e3 * r.timings.seconds[static_cast<std::size_t>(k)] / steps;
      std::printf(" %10.4f (%5.1f%%)", ms, 100.0 * r.timings.seconds[static_cast<std::size_t>(k)] / total);
    }
    std::printf(" %12.3f %12.2f %12.1f %12.5f\n", r.rebuild_ms, 1e3 * static_cast<double>(r.rebuilds) / steps,
                1e3 * static_cast<double>(r.skin_checks) / steps, r.recording_ms);
  }
  std::printf(
      "\ncontact = skin check + narrow phase + scatter + the rebuilds that happened (rebuilds/1k per 1,000 "
      "steps at rebuild(1x) ms each; checks/1k: steps per 1,000 whose skin check read the contact nodes, the "
      "others skipped it by the bound on the nodes' moves); recording = sample step, recorded quantities and "
      "health check, "
      "amortised per step; peak memory of the whole process so far: %.1f MiB\n",
      max_rss_mb());
}

}  // namespace

// The non-empty items of a comma-separated list.
std::vector<std::string> comma_list(const std::string& list) {
  std::vector<std::string> items;
  for (std::size_t pos = 0; pos <= list.size();) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    if (comma > pos) items.push_back(list.substr(pos, comma - pos));
    pos = comma + 1;
  }
  return items;
}

// A count given on the command line: a whole number >= 1, else an error naming the option.
int whole_number(const std::string& text, const char* option) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 1) fail("{}: '{}' is not a whole number >= 1", option, text);
  return v;
}

int main(int argc, char** argv) {
  std::vector<std::string> presets = {"paper", "mini"};
  fs::path cache = fs::path(argv[0]).parent_path() / "step_cache";
  bool fresh = false, from_gmsh_order = false;
  int rounds = 0;
  std::vector<int> threads_list = {1, 2};
  std::uint64_t paper_steps = 200, mini_steps = 1000, steps_override = 0;
  std::vector<std::string> overrides;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--presets=", 0) == 0) {
      presets = comma_list(a.substr(10));
    } else if (a.rfind("--cache=", 0) == 0) {
      cache = a.substr(8);
    } else if (a.rfind("--set=", 0) == 0) {
      overrides.push_back(a.substr(6));
    } else if (a == "--fresh") {
      fresh = true;
    } else if (a == "--from-gmsh-order") {
      from_gmsh_order = true;
    } else if (a.rfind("--rounds=", 0) == 0) {
      rounds = whole_number(a.substr(9), "--rounds");
    } else if (a.rfind("--threads=", 0) == 0) {
      threads_list.clear();
      for (const std::string& t : comma_list(a.substr(10)))
        threads_list.push_back(whole_number(t, "--threads"));
      if (threads_list.empty()) fail("--threads='{}': give a list such as 1,2", a.substr(10));
    } else if (a.rfind("--steps=", 0) == 0) {
      steps_override = std::stoull(a.substr(8));
    } else {
      rest.push_back(argv[i]);
    }
  }
  set_log_level("warn");
  for (const std::string& preset : presets) {
    std::printf("preparing %s ...\n", preset.c_str());
    std::fflush(stdout);
    omp_set_num_threads(1);  // the machine may be shared: one thread cannot be held up by another's
    // "paper@model.plate_order=gmsh@...": the preset with overrides of its own, named by the whole entry.
    std::vector<std::string> own = overrides;
    const std::size_t at = preset.find('@');
    for (std::size_t pos = at; pos != std::string::npos && pos < preset.size();) {
      const std::size_t next = preset.find('@', pos + 1);
      own.push_back(preset.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1));
      pos = next;
    }
    prepared[preset] = prepare(preset.substr(0, at), cache, fresh, own, from_gmsh_order);
    prepared[preset]->preset = preset;
  }
  std::map<std::string, std::uint64_t> steps_of;
  for (const std::string& preset : presets) {
    steps_of[preset] = steps_override                                  ? steps_override
                       : preset.substr(0, preset.find('@')) == "paper" ? paper_steps
                                                                       : mini_steps;
  }
  if (rounds > 0) {
    run_rounds(presets, threads_list, rounds, steps_of);
    print_tables();
    return 0;
  }
  for (const std::string& preset : presets) {
    Prepared* p = prepared[preset].get();
    const std::uint64_t steps = steps_of[preset];
    for (int threads : threads_list) {
      benchmark::RegisterBenchmark(
          fmt::format("step/{}/threads:{}", preset, threads).c_str(),
          [p, threads, steps](benchmark::State& bs) { bm_step(bs, p, threads, steps); })
          ->UseManualTime()
          ->Iterations(3)
          ->Unit(benchmark::kMillisecond);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_tables();
  return 0;
}
