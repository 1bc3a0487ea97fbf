#include "gouge/element/composite.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gouge/core/ordered_sum.hpp"
#include "gouge/element/colouring.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/material/constitutive.hpp"

namespace gouge {

CompositeSet build_composite_set(const Mesh& mesh, std::span<const Index> body_law,
                                 std::span<const Index> subset) {
  const bool all = subset.empty();
  const std::size_t n = all ? mesh.tri6.size() : subset.size();
  auto tri6_of = [&](std::size_t e) { return all ? static_cast<Index>(e) : subset[e]; };
  std::vector<Index> flat(6 * n), law(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Tri6& t = mesh.tri6[tri6_of(e)];
    for (int k = 0; k < 6; ++k) flat[6 * e + k] = t[k];
    law[e] = body_law[mesh.node_body[t[0]]];
  }
  const auto colour = colour_elements(flat, 6, mesh.node_count());
  BatchOrder order = order_by_colour_and_law(std::vector<std::uint8_t>(n, 0), law);

  CompositeSet s;
  s.batches = std::move(order.batches);
  s.count = n;
  s.gather = build_node_gather(flat, 6, colour, order.order, mesh.node_count());
  s.element = std::move(order.order);
  for (Index& e : s.element) e = tri6_of(e);
  // The gather's slots are numbered k * n + i: renumber them to the blocked layout.
  for (Index& slot : s.gather.slot) slot = static_cast<Index>(CompositeSet::slot(slot / n, slot % n));
  s.gather.group_by_count();
  const std::size_t nb = (n + CompositeSet::lanes - 1) / CompositeSet::lanes;
  s.blocks.resize(nb);
  s.force_x.assign(6 * CompositeSet::lanes * nb, 0.0);
  s.force_y.assign(6 * CompositeSet::lanes * nb, 0.0);
  for (std::size_t i = 0; i < nb * CompositeSet::lanes; ++i) {
    CompositeSet::Block& b = s.blocks[i / CompositeSet::lanes];
    const std::size_t l = i % CompositeSet::lanes;
    const Tri6& t = mesh.tri6[s.element[std::min(i, n - 1)]];
    for (int k = 0; k < 6; ++k) b.n[k][l] = t[k];
    double total = 0.0;
    for (int sub = 0; sub < 4; ++sub) {
      const auto& st = composite_sub_triangles[sub];
      const Vec2 p0 = mesh.reference(t[st[0]]), p1 = mesh.reference(t[st[1]]), p2 = mesh.reference(t[st[2]]);
      const Mat2 g0 = Mat2::from_columns(p1 - p0, p2 - p0);
      const Mat2 gi = inverse(g0);
      b.gi[4 * sub + 0][l] = gi.xx;
      b.gi[4 * sub + 1][l] = gi.xy;
      b.gi[4 * sub + 2][l] = gi.yx;
      b.gi[4 * sub + 3][l] = gi.yy;
      b.sub_area0[sub][l] = 0.5 * det(g0);
      total += 0.5 * det(g0);
    }
    b.area0[l] = total;
  }
  return s;
}

namespace {

struct SubKinematics {
  Vec2 p[3];
  Mat2 f;
  double j;         // J_s
  double area;      // current area a_s
  Mat2 d;           // rate of deformation on the mid-step configuration (viscous only)
  double area_mid;  // area on that configuration (viscous only)
};

inline void gather(const CompositeSet& s, unsigned i, const NodeView& v, Vec2 p[6], Vec2 u[6],
                   bool velocities) {
  for (int k = 0; k < 6; ++k) {
    const Index nk = s.node(k, i);
    p[k] = {v.x[nk], v.y[nk]};
    if (velocities) u[k] = {v.vx[nk], v.vy[nk]};
  }
}

inline Mat2 sub_gi(const CompositeSet& s, int sub, unsigned i) {
  return {s.gi(4 * sub, i), s.gi(4 * sub + 1, i), s.gi(4 * sub + 2, i), s.gi(4 * sub + 3, i)};
}

// Kinematics of the four sub-triangles and Jbar; returns Jbar. The rates D_s and the weights of
// tr Dbar are taken on the configuration p - lag u (NodeView::rate_lag).
inline double composite_kinematics(const CompositeSet& s, unsigned i, const Vec2 p[6], const Vec2 u[6],
                                   bool viscous, double lag, SubKinematics k[4], double& tr_dbar) {
  double area = 0.0, area_mid = 0.0, tr_weighted = 0.0;
  for (int sub = 0; sub < 4; ++sub) {
    const auto& st = composite_sub_triangles[sub];
    SubKinematics& q = k[sub];
    q.p[0] = p[st[0]];
    q.p[1] = p[st[1]];
    q.p[2] = p[st[2]];
    q.f = deformation_gradient(q.p[0], q.p[1], q.p[2], sub_gi(s, sub, i));
    q.j = det(q.f);
    q.area = q.j * s.sub_area0(sub, i);
    area += q.area;
    if (viscous) {
      const Vec2 m0 = q.p[0] - lag * u[st[0]], m1 = q.p[1] - lag * u[st[1]], m2 = q.p[2] - lag * u[st[2]];
      q.d = rate_of_deformation(m0, m1, m2, u[st[0]], u[st[1]], u[st[2]]);
      q.area_mid = 0.5 * cross(m1 - m0, m2 - m0);
      area_mid += q.area_mid;
      tr_weighted += q.area_mid * trace(q.d);
    }
  }
  tr_dbar = viscous ? tr_weighted / area_mid : 0.0;
  return area / s.area0(i);
}

// Cauchy stress of sub-triangle q given the shared volumetric stress g and trace of Dbar.
inline Mat2 sub_stress(const LawConstants& c, const SubKinematics& q, double g, bool viscous,
                       double tr_dbar) {
  const Mat2 b = q.f * transpose(q.f);
  const double m = c.mu / q.j;
  Mat2 sigma{m * (b.xx - 1.0) + g, m * b.xy, m * b.yx, m * (b.yy - 1.0) + g};
  if (viscous) {
    const double half_tr = 0.5 * trace(q.d);
    const double vol = 0.5 * tr_dbar;
    sigma = sigma + c.eta * Mat2{q.d.xx - half_tr + vol, q.d.xy, q.d.yx, q.d.yy - half_tr + vol};
  }
  return sigma;
}

// Viscous batches: element by element, into the force slots.
double composite_batch_viscous(const CompositeSet& s, const ElementBatch& batch, const LawConstants& c,
                               double thickness, const NodeView& v, const ThreadRuns* split) {
  const double half_t = 0.5 * thickness;
  double power = 0.0;
  for_my_items(split, CompositeSet::lanes, batch.begin, batch.end, [&](std::size_t e) {
    const unsigned i = static_cast<unsigned>(e);
    Vec2 p[6], u[6];
    gather(s, i, v, p, u, true);
    SubKinematics k[4];
    double tr_dbar = 0.0;
    const double jbar = composite_kinematics(s, i, p, u, true, v.rate_lag, k, tr_dbar);
    const double g = volumetric_stress(c.law, c.lambda, jbar);
    Vec2 f[6] = {};
    for (int sub = 0; sub < 4; ++sub) {
      const Mat2 sigma = sub_stress(c, k[sub], g, true, tr_dbar);
      const SubKinematics& q = k[sub];
      const double shift = 0.5 * (tr_dbar - trace(q.d));
      const Mat2 visc = c.eta * Mat2{q.d.xx + shift, q.d.xy, q.d.yx, q.d.yy + shift};
      power += q.area_mid * thickness * ddot(visc, q.d);
      Vec2 fs[3];
      triangle_nodal_forces(k[sub].p[0], k[sub].p[1], k[sub].p[2], sigma, half_t, fs);
      const auto& st = composite_sub_triangles[sub];
      f[st[0]] += fs[0];
      f[st[1]] += fs[1];
      f[st[2]] += fs[2];
    }
    for (std::size_t kk = 0; kk < 6; ++kk) {
      s.force_x[CompositeSet::slot(kk, i)] = f[kk].x;
      s.force_y[CompositeSet::slot(kk, i)] = f[kk].y;
    }
  });
  return power;
}

// Elastic batches, vectorised: the four lanes of a block (CompositeSet::Block) in one 4-wide
// vector (GCC/Clang vector extension; AVX2 with -march=x86-64-v3), node positions gathered. The
// arithmetic is that of the element-by-element form (sub_stress, triangle_nodal_forces, the
// per-element sums in sub-triangle order), operation for operation and lane by lane (compiled
// without contraction, see src/CMakeLists.txt), so the forces are bitwise the same.
using v4d = double __attribute__((vector_size(32)));
static_assert(CompositeSet::lanes == 4);

[[gnu::always_inline]] inline v4d load4(const std::array<double, 4>& a) {
  v4d v;
  std::memcpy(&v, a.data(), sizeof v);
  return v;
}
[[gnu::always_inline]] inline v4d gather4(const double* x, const std::array<Index, 4>& n) {
  return v4d{x[n[0]], x[n[1]], x[n[2]], x[n[3]]};
}

// Kinematics of one sub-triangle (x0, x1, x2): F = G G0^-1 with G = [x1 - x0 | x2 - x0], J = det F.
[[gnu::always_inline]] inline void sub_kinematics(v4d x0, v4d y0, v4d x1, v4d y1, v4d x2, v4d y2, v4d gxx,
                                                  v4d gxy, v4d gyx, v4d gyy, v4d& fxx, v4d& fxy, v4d& fyx,
                                                  v4d& fyy, v4d& j) {
  const v4d e1x = x1 - x0, e1y = y1 - y0, e2x = x2 - x0, e2y = y2 - y0;
  fxx = e1x * gxx + e2x * gyx;
  fxy = e1x * gxy + e2x * gyy;
  fyx = e1y * gxx + e2y * gyx;
  fyy = e1y * gxy + e2y * gyy;
  j = fxx * fyy - fxy * fyx;
}

// Forces (t/2) sigma n_jk on the vertices of one sub-triangle, sigma = (mu/J)(B - I) + g I with
// B = F F^T (B_xy = B_yx bitwise, so sigma is symmetric), n_jk = (y_k - y_j, x_j - x_k).
[[gnu::always_inline]] inline void sub_forces(v4d x0, v4d y0, v4d x1, v4d y1, v4d x2, v4d y2, v4d fxx,
                                              v4d fxy, v4d fyx, v4d fyy, v4d j, double mu, v4d g,
                                              double half_t, v4d& f0x, v4d& f0y, v4d& f1x, v4d& f1y, v4d& f2x,
                                              v4d& f2y) {
  const v4d bxx = fxx * fxx + fxy * fxy;
  const v4d bxy = fxx * fyx + fxy * fyy;
  const v4d byy = fyx * fyx + fyy * fyy;
  const v4d m = mu / j;
  const v4d sxx = m * (bxx - 1.0) + g, sxy = m * bxy, syy = m * (byy - 1.0) + g;
  const v4d n12x = y2 - y1, n12y = x1 - x2;
  const v4d n20x = y0 - y2, n20y = x2 - x0;
  const v4d n01x = y1 - y0, n01y = x0 - x1;
  f0x = half_t * (sxx * n12x + sxy * n12y);
  f0y = half_t * (sxy * n12x + syy * n12y);
  f1x = half_t * (sxx * n20x + sxy * n20y);
  f1y = half_t * (sxy * n20x + syy * n20y);
  f2x = half_t * (sxx * n01x + sxy * n01y);
  f2y = half_t * (sxy * n01x + syy * n01y);
}

// The four elements of block b: their forces in e[node][lane] (x) and e[6 + node][lane] (y).
template <StressLaw Law>
[[gnu::always_inline]] inline void composite_block_elastic(const CompositeSet::Block& b, const double* x,
                                                           const double* y, double mu, double lambda,
                                                           double half_t, v4d e[12]) {
  const v4d x0 = gather4(x, b.n[0]), x1 = gather4(x, b.n[1]), x2 = gather4(x, b.n[2]),
            x3 = gather4(x, b.n[3]), x4 = gather4(x, b.n[4]), x5 = gather4(x, b.n[5]);
  const v4d y0 = gather4(y, b.n[0]), y1 = gather4(y, b.n[1]), y2 = gather4(y, b.n[2]),
            y3 = gather4(y, b.n[3]), y4 = gather4(y, b.n[4]), y5 = gather4(y, b.n[5]);
  // Sub-triangles (0, 3, 5), (3, 1, 4), (5, 4, 2), (3, 4, 5) (composite_sub_triangles).
  v4d fa[4], fb[4], fc[4], fd[4], j[4];
  sub_kinematics(x0, y0, x3, y3, x5, y5, load4(b.gi[0]), load4(b.gi[1]), load4(b.gi[2]), load4(b.gi[3]),
                 fa[0], fb[0], fc[0], fd[0], j[0]);
  sub_kinematics(x3, y3, x1, y1, x4, y4, load4(b.gi[4]), load4(b.gi[5]), load4(b.gi[6]), load4(b.gi[7]),
                 fa[1], fb[1], fc[1], fd[1], j[1]);
  sub_kinematics(x5, y5, x4, y4, x2, y2, load4(b.gi[8]), load4(b.gi[9]), load4(b.gi[10]), load4(b.gi[11]),
                 fa[2], fb[2], fc[2], fd[2], j[2]);
  sub_kinematics(x3, y3, x4, y4, x5, y5, load4(b.gi[12]), load4(b.gi[13]), load4(b.gi[14]), load4(b.gi[15]),
                 fa[3], fb[3], fc[3], fd[3], j[3]);
  v4d area = {0.0, 0.0, 0.0, 0.0};
  area += j[0] * load4(b.sub_area0[0]);
  area += j[1] * load4(b.sub_area0[1]);
  area += j[2] * load4(b.sub_area0[2]);
  area += j[3] * load4(b.sub_area0[3]);
  const v4d g = volumetric_stress<Law>(lambda, area / load4(b.area0));
  v4d s0x, s0y, s1x, s1y, s2x, s2y;
  const v4d zero = {0.0, 0.0, 0.0, 0.0};
  // Per-node sums in sub-triangle order, each from 0 (as the element-by-element form).
  sub_forces(x0, y0, x3, y3, x5, y5, fa[0], fb[0], fc[0], fd[0], j[0], mu, g, half_t, s0x, s0y, s1x, s1y, s2x,
             s2y);
  v4d e0x = zero + s0x, e0y = zero + s0y, e3x = zero + s1x, e3y = zero + s1y, e5x = zero + s2x,
      e5y = zero + s2y;
  sub_forces(x3, y3, x1, y1, x4, y4, fa[1], fb[1], fc[1], fd[1], j[1], mu, g, half_t, s0x, s0y, s1x, s1y, s2x,
             s2y);
  e3x += s0x;
  e3y += s0y;
  v4d e1x = zero + s1x, e1y = zero + s1y, e4x = zero + s2x, e4y = zero + s2y;
  sub_forces(x5, y5, x4, y4, x2, y2, fa[2], fb[2], fc[2], fd[2], j[2], mu, g, half_t, s0x, s0y, s1x, s1y, s2x,
             s2y);
  e5x += s0x;
  e5y += s0y;
  e4x += s1x;
  e4y += s1y;
  const v4d e2x = zero + s2x, e2y = zero + s2y;
  sub_forces(x3, y3, x4, y4, x5, y5, fa[3], fb[3], fc[3], fd[3], j[3], mu, g, half_t, s0x, s0y, s1x, s1y, s2x,
             s2y);
  e3x += s0x;
  e3y += s0y;
  e4x += s1x;
  e4y += s1y;
  e5x += s2x;
  e5y += s2y;
  e[0] = e0x;
  e[1] = e1x;
  e[2] = e2x;
  e[3] = e3x;
  e[4] = e4x;
  e[5] = e5x;
  e[6] = e0y;
  e[7] = e1y;
  e[8] = e2y;
  e[9] = e3y;
  e[10] = e4y;
  e[11] = e5y;
}

// Elastic batches, block by block into the force slots; in a block that the batch shares with
// a neighbouring batch only the batch's own lanes are stored.
template <StressLaw Law>
void composite_batch_elastic(const CompositeSet& s, const ElementBatch& batch, const LawConstants& c,
                             double thickness, const NodeView& v, const ThreadRuns* split) {
  constexpr std::size_t w = CompositeSet::lanes;
  const double half_t = 0.5 * thickness;
  const double mu = c.mu, lambda = c.lambda;
  const double* x = v.x;
  const double* y = v.y;
  const CompositeSet::Block* blocks = s.blocks.data();
  double* fx = s.force_x.data();
  double* fy = s.force_y.data();
  const std::size_t begin = batch.begin, end = batch.end;
  const std::size_t first = begin / w, last = (end + w - 1) / w;
  for_my_items(split, 1, first, last, [=](std::size_t k) {  // by value: see Stepper::step
    v4d e[12];
    composite_block_elastic<Law>(blocks[k], x, y, mu, lambda, half_t, e);
    double* ox = fx + k * 6 * w;
    double* oy = fy + k * 6 * w;
    if (k * w >= begin && (k + 1) * w <= end) {
      for (std::size_t node = 0; node < 6; ++node) {
        std::memcpy(ox + node * w, &e[node], sizeof(v4d));
        std::memcpy(oy + node * w, &e[6 + node], sizeof(v4d));
      }
    } else {
      for (std::size_t l = 0; l < w; ++l) {
        if (k * w + l < begin || k * w + l >= end) continue;
        for (std::size_t node = 0; node < 6; ++node) {
          ox[node * w + l] = e[node][l];
          oy[node * w + l] = e[6 + node][l];
        }
      }
    }
  });
}

}  // namespace

CompositeSplit split_composite_set(const CompositeSet& s, std::span<const std::uint8_t> node_owner,
                                   int threads) {
  CompositeSplit split;
  std::vector<std::uint8_t> owner(s.blocks.size(), 0);
  std::vector<Index> nodes;
  for (std::size_t k = 0; k < s.blocks.size(); ++k) {
    nodes.clear();
    for (std::size_t l = 0; l < CompositeSet::lanes && k * CompositeSet::lanes + l < s.size(); ++l) {
      for (std::size_t node = 0; node < 6; ++node) nodes.push_back(s.blocks[k].n[node][l]);
    }
    owner[k] = majority_owner(nodes, node_owner, threads);
  }
  split.blocks = runs_by_owner(owner, threads);
  split.gather = s.gather.split_by_owner(node_owner, threads);
  return split;
}

double add_composite_forces(const CompositeSet& s, std::span<const LawConstants> laws, double thickness,
                            const NodeView& view, const CompositeSplit* split) {
  if (s.size() == 0) return 0.0;
  const ThreadRuns* runs = split ? &split->blocks : nullptr;
  double power = 0.0;
  const std::size_t nb = s.batches.size();
#pragma omp parallel reduction(+ : power) if (s.size() >= s.parallel_threshold)
  {
    for (std::size_t b = 0; b < nb; ++b) {
      const ElementBatch& batch = s.batches[b];
      const LawConstants& c = laws[batch.law];
      if (c.eta > 0.0) {
        power += composite_batch_viscous(s, batch, c, thickness, view, runs);
      } else {
        switch (c.law) {
          case StressLaw::munjiza:
            composite_batch_elastic<StressLaw::munjiza>(s, batch, c, thickness, view, runs);
            break;
          case StressLaw::y_compat:
            composite_batch_elastic<StressLaw::y_compat>(s, batch, c, thickness, view, runs);
            break;
          case StressLaw::neo_hookean:
            composite_batch_elastic<StressLaw::neo_hookean>(s, batch, c, thickness, view, runs);
            break;
        }
      }
    }
    // Every element's slots are written: add them to the nodes.
#pragma omp barrier
    (split ? split->gather : s.gather).add(s.force_x.data(), s.force_y.data(), view.fx, view.fy);
  }
  return power;
}

double composite_strain_energy(const CompositeSet& s, std::span<const LawConstants> laws, double thickness,
                               const double* x, const double* y) {
  double energy = 0.0;
  const NodeView v{x, y, nullptr, nullptr, nullptr, nullptr};
  for (const ElementBatch& batch : s.batches) {
    const LawConstants& c = laws[batch.law];
    energy += ordered_sum(batch.begin, batch.end, [&](unsigned i) {
      Vec2 p[6], u[6];
      gather(s, i, v, p, u, false);
      SubKinematics k[4];
      double tr_dbar = 0.0;
      const double jbar = composite_kinematics(s, i, p, u, false, 0.0, k, tr_dbar);
      double e = s.area0(i) * volumetric_energy(c.law, c.lambda, jbar);
      for (int sub = 0; sub < 4; ++sub) e += s.sub_area0(sub, i) * shear_energy(c.mu, k[sub].f);
      return thickness * e;
    });
  }
  return energy;
}

void composite_stress(const CompositeSet& s, std::span<const LawConstants> laws, const NodeView& v,
                      std::span<Mat2> out) {
  const bool have_velocity = v.vx != nullptr;
  for (const ElementBatch& batch : s.batches) {
    const LawConstants& c = laws[batch.law];
    const bool viscous = c.eta > 0.0 && have_velocity;
    for (unsigned i = batch.begin; i < batch.end; ++i) {
      Vec2 p[6], u[6];
      gather(s, i, v, p, u, viscous);
      SubKinematics k[4];
      double tr_dbar = 0.0;
      const double jbar = composite_kinematics(s, i, p, u, viscous, v.rate_lag, k, tr_dbar);
      const double g = volumetric_stress(c.law, c.lambda, jbar);
      Mat2 mean{};
      double area = 0.0;
      for (int sub = 0; sub < 4; ++sub) {
        mean = mean + k[sub].area * sub_stress(c, k[sub], g, viscous, tr_dbar);
        area += k[sub].area;
      }
      out[s.element[i]] = (1.0 / area) * mean;
    }
  }
}

}  // namespace gouge
