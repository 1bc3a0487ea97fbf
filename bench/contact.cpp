// Cost of contact (PHYSICS.md 4.2 and 5.2) on a relaxed, confined packing of 2,817 grains of the
// paper's kind (12-sided, 24 triangles, diameters 1.2 and 1.6 mm in equal numbers, E = 0.4 GPa,
// nu = 0.4, rho = 1150 kg/m^3, E_p = 4 GPa, mu = 0.15, dt = 1e-7 s) in 9 rows between a fixed
// floor and a rigid ceiling under 20 kPa, with fixed end walls. Prints:
//   BM_whole_step      ms per whole step (element forces + contact + update) at 1 and 2 threads,
//                      contact_steps_per_s (contact evaluations of the whole packing per second
//                      in these steps), active points, pair rebuilds per 1,000 steps;
//   BM_contact_only    one contact evaluation (skin check, narrow phase, scatter);
//   BM_broad_phase/N   one rebuild of the candidate pairs for N = 1,000, 4,000 and 16,000 grains,
//                      with time_per_grain (constant for a linear cost).
// The packing: soft disks compacted under a pressure on the ceiling (an overdamped relaxation with
// a cell list), the grains placed at the disks' centres with random orientations, then 3,000
// damped FDEM steps under the 20 kPa load (printed: kinetic energy, contacts, rebuilds).
// Run: build/release/bench/contact [--benchmark_filter=whole]
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "gouge/contact/broad_phase.hpp"
#include "gouge/contact/contact_model.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/stepper.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using namespace gouge;

struct Disk {
  double x, y, r;
};

// N disks (radii 1.04 x 0.6 and 0.8 mm in equal numbers, shuffled) at random in the box
// [0, width] x [0, ceiling] (width = 1.6 mm per column of `rows` rows, ceiling for an area
// fraction of 0.78), grown from 0.6 of their radii to full size while an overdamped relaxation
// pushes overlapping disks and walls apart (a cell list, 4,000 iterations): a dense random
// packing whose remaining overlaps (a few um) are smaller than the 4 % margin, so that the grains
// placed at the centres do not overlap. The FDEM relaxation under load then closes the gaps.
std::vector<Disk> disk_packing(int count, int rows, std::uint64_t seed, double& width, double& ceiling) {
  Rng rng(seed);
  const double inflate = 1.06;  // the disks are 6 % larger than the grains' circumscribed circles
  std::vector<double> radii(static_cast<std::size_t>(count));
  double area = 0.0;
  for (int i = 0; i < count; ++i) {
    radii[static_cast<std::size_t>(i)] = (i % 2 ? 0.6e-3 : 0.8e-3) * inflate;
    area += std::numbers::pi * std::pow(radii[static_cast<std::size_t>(i)], 2);
  }
  for (int i = count - 1; i > 0; --i) {
    std::swap(radii[static_cast<std::size_t>(i)], radii[rng.below(static_cast<std::uint64_t>(i) + 1)]);
  }
  const int columns = (count + rows - 1) / rows;
  width = columns * 1.6e-3;
  ceiling = area / (0.78 * width);
  std::vector<Disk> d(static_cast<std::size_t>(count));
  for (auto& p : d) p = {rng.uniform(0.0, width), rng.uniform(0.0, ceiling), 0.0};
  const double cell = 1.6e-3 * inflate;
  const int nx = static_cast<int>(width / cell) + 1, ny = static_cast<int>(ceiling / cell) + 1;
  std::vector<int> head, next(static_cast<std::size_t>(count));
  std::vector<double> mx(static_cast<std::size_t>(count)), my(static_cast<std::size_t>(count));
  for (int it = 0; it < 4000; ++it) {
    const double grow = std::min(1.0, 0.6 + 0.4 * it / 3000.0);
    for (int i = 0; i < count; ++i)
      d[static_cast<std::size_t>(i)].r = grow * radii[static_cast<std::size_t>(i)];
    head.assign(static_cast<std::size_t>(nx * ny), -1);
    auto cell_of = [&](const Disk& p) {
      return std::pair{std::clamp(static_cast<int>(p.x / cell), 0, nx - 1),
                       std::clamp(static_cast<int>(p.y / cell), 0, ny - 1)};
    };
    for (int i = 0; i < count; ++i) {
      const auto [cx, cy] = cell_of(d[static_cast<std::size_t>(i)]);
      next[static_cast<std::size_t>(i)] = head[static_cast<std::size_t>(cy * nx + cx)];
      head[static_cast<std::size_t>(cy * nx + cx)] = i;
    }
    std::fill(mx.begin(), mx.end(), 0.0);
    std::fill(my.begin(), my.end(), 0.0);
    for (int i = 0; i < count; ++i) {
      const Disk& p = d[static_cast<std::size_t>(i)];
      const auto [cx, cy] = cell_of(p);
      for (int gy = std::max(cy - 1, 0); gy <= std::min(cy + 1, ny - 1); ++gy) {
        for (int gx = std::max(cx - 1, 0); gx <= std::min(cx + 1, nx - 1); ++gx) {
          for (int j = head[static_cast<std::size_t>(gy * nx + gx)]; j >= 0;
               j = next[static_cast<std::size_t>(j)]) {
            if (j <= i) continue;
            const Disk& q = d[static_cast<std::size_t>(j)];
            const double ex = q.x - p.x, ey = q.y - p.y, dist = std::sqrt(ex * ex + ey * ey);
            const double overlap = p.r + q.r - dist;
            if (overlap <= 0.0 || dist == 0.0) continue;
            const double ux = ex / dist, uy = ey / dist;
            mx[static_cast<std::size_t>(i)] -= 0.5 * overlap * ux;
            my[static_cast<std::size_t>(i)] -= 0.5 * overlap * uy;
            mx[static_cast<std::size_t>(j)] += 0.5 * overlap * ux;
            my[static_cast<std::size_t>(j)] += 0.5 * overlap * uy;
          }
        }
      }
      mx[static_cast<std::size_t>(i)] += std::max(0.0, p.r - p.x) - std::max(0.0, p.x + p.r - width);
      my[static_cast<std::size_t>(i)] += std::max(0.0, p.r - p.y) - std::max(0.0, p.y + p.r - ceiling);
    }
    for (int i = 0; i < count; ++i) {
      d[static_cast<std::size_t>(i)].x += 0.5 * mx[static_cast<std::size_t>(i)];
      d[static_cast<std::size_t>(i)].y += 0.5 * my[static_cast<std::size_t>(i)];
    }
  }
  // Column order, as a gouge builder places grains (neighbours close in memory).
  std::sort(d.begin(), d.end(), [](const Disk& a, const Disk& b) { return a.x < b.x; });
  return d;
}

BodyMesh rotated(BodyMesh m, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Vec2& p : m.nodes) p = {c * p.x - s * p.y, s * p.x + c * p.y};
  return m;
}

Material grain_material() {
  Material m;
  m.name = "grain";
  m.density = 1150.0;
  m.youngs_modulus = 0.4e9;
  m.poisson_ratio = 0.4;
  return m;
}

// The grains of a disk packing, as a mesh (for the broad-phase benchmark).
Mesh grain_mesh(const std::vector<Disk>& disks, std::uint64_t seed) {
  Rng rng(seed);
  Mesh mesh;
  const BodyMesh small = grain_12gon(1.2e-3), large = grain_12gon(1.6e-3);
  for (std::size_t i = 0; i < disks.size(); ++i) {
    mesh.add_body(fmt::format("g{}", i), BodyKind::grain, 0,
                  rotated(disks[i].r < 0.7e-3 ? small : large, rng.uniform(0.0, 2.0 * std::numbers::pi)),
                  {disks[i].x, disks[i].y});
  }
  mesh.finalize();
  return mesh;
}

constexpr double dt = 1e-7;
constexpr int consolidation_steps = 6000, relaxation_steps = 4000;

struct Packing {
  Model model;
  State state;
  std::unique_ptr<ContactModel> contact;
  std::unique_ptr<Stepper> stepper;
  std::uint64_t relax_rebuilds = 0;

  Packing() {
    double width = 0.0, ceiling = 0.0;
    const std::vector<Disk> disks = disk_packing(2817, 9, 2018, width, ceiling);
    model.materials.push_back(grain_material());
    Rng rng(7);
    const BodyMesh small = grain_12gon(1.2e-3), large = grain_12gon(1.6e-3);
    for (std::size_t i = 0; i < disks.size(); ++i) {
      model.mesh.add_body(
          fmt::format("g{}", i), BodyKind::grain, 0,
          rotated(disks[i].r < 0.7e-3 ? small : large, rng.uniform(0.0, 2.0 * std::numbers::pi)),
          {disks[i].x, disks[i].y});
    }
    // Walls 1 mm thick on cells of 0.5 mm: a fixed floor and end walls, and a ceiling that moves
    // as one rigid body in y (a rigid group) under 20 kPa and is held in x.
    const int cells = static_cast<int>(std::lround(width / 0.5e-3));
    model.mesh.add_body("floor", BodyKind::plate, 0, rectangle_tri3(width + 2e-3, 1e-3, cells + 4, 2),
                        {-1e-3, -1e-3});
    model.mesh.add_body("ceiling", BodyKind::plate, 0, rectangle_tri3(width - 0.1e-3, 1e-3, cells, 2),
                        {0.05e-3, ceiling});
    const double tall = ceiling + 2e-3;
    const int rows_wall = static_cast<int>(std::lround(tall / 0.5e-3));
    model.mesh.add_body("left", BodyKind::block, 0, rectangle_tri3(1e-3, tall, 2, rows_wall), {-1e-3, 0.0});
    model.mesh.add_body("right", BodyKind::block, 0, rectangle_tri3(1e-3, tall, 2, rows_wall), {width, 0.0});
    for (const char* wall : {"floor", "left", "right"}) {
      VelocityConstraint c;
      c.name = wall;
      c.nodes = model.mesh.node_set(fmt::format("{}.all", wall));
      c.constrain_x = c.constrain_y = true;
      model.constraints.push_back(c);
    }
    VelocityConstraint hold;
    hold.name = "ceiling";
    hold.nodes = model.mesh.node_set("ceiling.all");
    hold.constrain_x = true;
    model.constraints.push_back(hold);
    RigidGroup load;
    load.name = "ceiling";
    load.nodes = hold.nodes;
    load.move_x = false;
    load.move_y = true;
    load.applied_force = {0.0, -20e3 * (width - 0.1e-3) * model.thickness};
    model.rigid_groups.push_back(load);
    model.prepare();

    ContactParams params;  // E_p = 4 GPa, mu = 0.15, 3 points per edge, automatic skin
    contact = std::make_unique<ContactModel>(model.mesh, model.thickness, params);
    state = State::at_rest(model);
    stepper = std::make_unique<Stepper>(model, state, dt);
    stepper->add_contributor(*contact);
    const StableStep se = element_stable_time_step(model), sc = contact_stable_time_step(model, params);
    std::printf(
        "packing: %zu grains, %u nodes, %zu triangles (%u contact triangles, %u target points), gouge "
        "%.1f x %.2f mm\n",
        disks.size(), model.mesh.node_count(), model.mesh.triangles.size(), contact->triangles().size(),
        contact->triangles().boundary_edge_count() * 3, width * 1e3, ceiling * 1e3);
    std::printf("stable steps: element %.3e s, contact %.3e s (%s); dt = %.1e s; skin %.2e m\n", se.dt, sc.dt,
                sc.limited_by.c_str(), dt, contact->skin());
    // Consolidation: 200 kPa on the ceiling with light mass damping, then relaxation at 20 kPa
    // with damping near critical for the grains' contact modes.
    const Vec2 load20 = model.rigid_groups[0].applied_force;
    stepper->set_group_force("ceiling", 10.0 * load20);
    stepper->set_mass_damping(5e3);
    for (int s = 0; s < consolidation_steps; ++s) stepper->step(false);
    stepper->set_group_force("ceiling", load20);
    stepper->set_mass_damping(2e4);
    for (int s = 0; s < relaxation_steps; ++s) stepper->step(false);
    stepper->set_mass_damping(0.0);
    relax_rebuilds = contact->rebuilds();
    std::printf(
        "relaxed: 3000 damped steps, %llu pair rebuilds, kinetic energy %.3e J, %zu pairs, %zu active "
        "points, ceiling at %.2f mm\n",
        static_cast<unsigned long long>(relax_rebuilds), stepper->kinetic_energy_half_step(),
        contact->pair_count(), contact->active_point_count(),
        1e3 * state.y[model.mesh.node_set("ceiling.all").front()]);
  }
};

Packing& packing() {
  static Packing p;
  return p;
}

void BM_whole_step(benchmark::State& bs) {
  Packing& p = packing();
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  const std::uint64_t rebuilds0 = p.contact->rebuilds();
  std::uint64_t steps = 0;
  for (auto _ : bs) {
    p.stepper->step(false);
    ++steps;
  }
  bs.counters["steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  bs.counters["active_points"] = static_cast<double>(p.contact->active_point_count());
  bs.counters["pairs"] = static_cast<double>(p.contact->pair_count());
  bs.counters["rebuilds_per_1000_steps"] = 1e3 * static_cast<double>(p.contact->rebuilds() - rebuilds0) /
                                           static_cast<double>(std::max<std::uint64_t>(steps, 1));
}

// The same step without contact (a copy of the state, its own Stepper): the element and update part.
void BM_step_without_contact(benchmark::State& bs) {
  Packing& p = packing();
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  State state = p.state;
  Stepper stepper(p.model, state, dt);
  for (auto _ : bs) stepper.step(false);
}

// One rebuild of the candidate pairs of the packing (broad phase, role filter, adjacency).
void BM_rebuild(benchmark::State& bs) {
  Packing& p = packing();
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  ContactParams params;
  params.skin = p.contact->skin();
  ContactModel contact(p.model.mesh, p.model.thickness, params);
  std::vector<double> fx(p.state.x.size()), fy(p.state.x.size());
  std::vector<double> x = p.state.x;
  const NodeView view{x.data(), p.state.y.data(), p.state.vx.data(), p.state.vy.data(), fx.data(), fy.data()};
  double shift = 0.0;
  for (auto _ : bs) {
    // Move every node by the skin: the next evaluation rebuilds.
    shift = shift == 0.0 ? params.skin : 0.0;
    bs.PauseTiming();
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = p.state.x[i] + shift;
    bs.ResumeTiming();
    contact.evaluate(view, dt);
  }
  bs.counters["rebuilds"] = static_cast<double>(contact.rebuilds());
}

void BM_contact_only(benchmark::State& bs) {
  Packing& p = packing();
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  std::vector<double> fx(p.state.x.size()), fy(p.state.x.size());
  const NodeView view{p.state.x.data(),  p.state.y.data(), p.state.vx.data(),
                      p.state.vy.data(), fx.data(),        fy.data()};
  for (auto _ : bs) {
    p.contact->evaluate(view, dt);
    benchmark::ClobberMemory();
  }
  bs.counters["contact_steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  bs.counters["point_steps_per_s"] = benchmark::Counter(static_cast<double>(p.contact->active_point_count()),
                                                        benchmark::Counter::kIsIterationInvariantRate);
}

void BM_broad_phase(benchmark::State& bs) {
  const int grains = static_cast<int>(bs.range(0));
  double width = 0.0, ceiling = 0.0;
  const Mesh mesh = grain_mesh(disk_packing(grains, 9, 99, width, ceiling), 3);
  const ContactTriangles ct = build_contact_triangles(mesh);
  double length = 0.0;
  for (const BoundaryEdge& e : mesh.boundary_edges) length += norm(mesh.reference(e.b) - mesh.reference(e.a));
  const double skin = 0.1 * length / static_cast<double>(mesh.boundary_edges.size());
  omp_set_num_threads(1);
  BroadPhase bp;
  std::vector<CandidatePair> pairs;
  for (auto _ : bs) {
    bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), skin, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  bs.counters["time_per_grain"] =
      benchmark::Counter(static_cast<double>(grains),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  bs.counters["pairs_per_grain"] = static_cast<double>(pairs.size()) / grains;
}

}  // namespace

BENCHMARK(BM_whole_step)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step_without_contact)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_rebuild)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_contact_only)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_broad_phase)
    ->ArgName("grains")
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
