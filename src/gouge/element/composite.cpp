#include "gouge/element/composite.hpp"

#include <algorithm>

#include "gouge/element/colouring.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/material/constitutive.hpp"

namespace gouge {

CompositeSet build_composite_set(const Mesh& mesh, std::span<const Index> body_law) {
  const std::size_t n = mesh.tri6.size();
  std::vector<Index> flat(6 * n), law(n);
  for (std::size_t e = 0; e < n; ++e) {
    for (int k = 0; k < 6; ++k) flat[6 * e + k] = mesh.tri6[e][k];
    law[e] = body_law[mesh.node_body[mesh.tri6[e][0]]];
  }
  const auto colour = colour_elements(flat, 6, mesh.node_count());
  BatchOrder order = order_by_colour_and_law(std::vector<std::uint8_t>(n, 0), law);

  CompositeSet s;
  s.batches = std::move(order.batches);
  s.element = std::move(order.order);
  s.gather = build_node_gather(flat, 6, colour, s.element, mesh.node_count());
  s.force_x.assign(6 * n, 0.0);
  s.force_y.assign(6 * n, 0.0);
  for (auto& v : s.n) v.resize(n);
  for (auto& v : s.gi) v.resize(n);
  for (auto& v : s.sub_area0) v.resize(n);
  s.area0.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri6& t = mesh.tri6[s.element[i]];
    for (int k = 0; k < 6; ++k) s.n[k][i] = t[k];
    double total = 0.0;
    for (int sub = 0; sub < 4; ++sub) {
      const auto& st = composite_sub_triangles[sub];
      const Vec2 p0 = mesh.reference(t[st[0]]), p1 = mesh.reference(t[st[1]]), p2 = mesh.reference(t[st[2]]);
      const Mat2 g0 = Mat2::from_columns(p1 - p0, p2 - p0);
      const Mat2 gi = inverse(g0);
      s.gi[4 * sub + 0][i] = gi.xx;
      s.gi[4 * sub + 1][i] = gi.xy;
      s.gi[4 * sub + 2][i] = gi.yx;
      s.gi[4 * sub + 3][i] = gi.yy;
      s.sub_area0[sub][i] = 0.5 * det(g0);
      total += 0.5 * det(g0);
    }
    s.area0[i] = total;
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
    const Index nk = s.n[k][i];
    p[k] = {v.x[nk], v.y[nk]};
    if (velocities) u[k] = {v.vx[nk], v.vy[nk]};
  }
}

inline Mat2 sub_gi(const CompositeSet& s, int sub, unsigned i) {
  return {s.gi[4 * sub][i], s.gi[4 * sub + 1][i], s.gi[4 * sub + 2][i], s.gi[4 * sub + 3][i]};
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
    q.area = q.j * s.sub_area0[sub][i];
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
  return area / s.area0[i];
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
                               double thickness, const NodeView& v) {
  const double half_t = 0.5 * thickness;
  double power = 0.0;
#pragma omp for schedule(static) nowait
  for (unsigned i = batch.begin; i < batch.end; ++i) {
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
    const std::size_t n = s.size();
    for (std::size_t kk = 0; kk < 6; ++kk) {
      s.force_x[kk * n + i] = f[kk].x;
      s.force_y[kk * n + i] = f[kk].y;
    }
  }
  return power;
}

// Elastic batches, vectorised (SIMD lanes over elements: gathered node positions, structure-of-
// arrays reference data), into the force slots. The arithmetic is that of the element-by-element
// form (sub_stress, triangle_nodal_forces, the per-element sums in sub-triangle order), operation
// for operation (compiled without contraction, see src/CMakeLists.txt), so the forces are bitwise
// the same.
// Kinematics of one sub-triangle (x0, x1, x2): F = G G0^-1 with G = [x1 - x0 | x2 - x0], J = det F.
[[gnu::always_inline]] inline void sub_kinematics(double x0, double y0, double x1, double y1, double x2,
                                                  double y2, double gxx, double gxy, double gyx, double gyy,
                                                  double& fxx, double& fxy, double& fyx, double& fyy,
                                                  double& j) {
  const double e1x = x1 - x0, e1y = y1 - y0, e2x = x2 - x0, e2y = y2 - y0;
  fxx = e1x * gxx + e2x * gyx;
  fxy = e1x * gxy + e2x * gyy;
  fyx = e1y * gxx + e2y * gyx;
  fyy = e1y * gxy + e2y * gyy;
  j = fxx * fyy - fxy * fyx;
}

// Forces (t/2) sigma n_jk on the vertices of one sub-triangle, sigma = (mu/J)(B - I) + g I with
// B = F F^T (B_xy = B_yx bitwise, so sigma is symmetric), n_jk = (y_k - y_j, x_j - x_k).
[[gnu::always_inline]] inline void sub_forces(double x0, double y0, double x1, double y1, double x2,
                                              double y2, double fxx, double fxy, double fyx, double fyy,
                                              double j, double mu, double g, double half_t, double& f0x,
                                              double& f0y, double& f1x, double& f1y, double& f2x,
                                              double& f2y) {
  const double bxx = fxx * fxx + fxy * fxy;
  const double bxy = fxx * fyx + fxy * fyy;
  const double byy = fyx * fyx + fyy * fyy;
  const double m = mu / j;
  const double sxx = m * (bxx - 1.0) + g, sxy = m * bxy, syy = m * (byy - 1.0) + g;
  const double n12x = y2 - y1, n12y = x1 - x2;
  const double n20x = y0 - y2, n20y = x2 - x0;
  const double n01x = y1 - y0, n01y = x0 - x1;
  f0x = half_t * (sxx * n12x + sxy * n12y);
  f0y = half_t * (sxy * n12x + syy * n12y);
  f1x = half_t * (sxx * n20x + sxy * n20y);
  f1y = half_t * (sxy * n20x + syy * n20y);
  f2x = half_t * (sxx * n01x + sxy * n01y);
  f2y = half_t * (sxy * n01x + syy * n01y);
}

template <StressLaw Law>
void composite_batch_elastic(const CompositeSet& s, const ElementBatch& batch, const LawConstants& c,
                             double thickness, const NodeView& v) {
  const double half_t = 0.5 * thickness;
  const double mu = c.mu, lambda = c.lambda;
  const double* x = v.x;
  const double* y = v.y;
  const Index* n0 = s.n[0].data();
  const Index* n1 = s.n[1].data();
  const Index* n2 = s.n[2].data();
  const Index* n3 = s.n[3].data();
  const Index* n4 = s.n[4].data();
  const Index* n5 = s.n[5].data();
  const double *g0xx = s.gi[0].data(), *g0xy = s.gi[1].data(), *g0yx = s.gi[2].data(), *g0yy = s.gi[3].data();
  const double *g1xx = s.gi[4].data(), *g1xy = s.gi[5].data(), *g1yx = s.gi[6].data(), *g1yy = s.gi[7].data();
  const double *g2xx = s.gi[8].data(), *g2xy = s.gi[9].data(), *g2yx = s.gi[10].data(),
               *g2yy = s.gi[11].data();
  const double *g3xx = s.gi[12].data(), *g3xy = s.gi[13].data(), *g3yx = s.gi[14].data(),
               *g3yy = s.gi[15].data();
  const double *a0 = s.sub_area0[0].data(), *a1 = s.sub_area0[1].data(), *a2 = s.sub_area0[2].data(),
               *a3 = s.sub_area0[3].data();
  const double* area0 = s.area0.data();
  const std::size_t n = s.size();
  double* fx[6];
  double* fy[6];
  for (std::size_t k = 0; k < 6; ++k) {
    fx[k] = s.force_x.data() + k * n;
    fy[k] = s.force_y.data() + k * n;
  }
#pragma omp for simd schedule(simd : static) nowait
  for (unsigned i = batch.begin; i < batch.end; ++i) {
    const double x0 = x[n0[i]], x1 = x[n1[i]], x2 = x[n2[i]], x3 = x[n3[i]], x4 = x[n4[i]], x5 = x[n5[i]];
    const double y0 = y[n0[i]], y1 = y[n1[i]], y2 = y[n2[i]], y3 = y[n3[i]], y4 = y[n4[i]], y5 = y[n5[i]];
    // Sub-triangles (0, 3, 5), (3, 1, 4), (5, 4, 2), (3, 4, 5) (composite_sub_triangles).
    double fa[4], fb[4], fc[4], fd[4], j[4];
    sub_kinematics(x0, y0, x3, y3, x5, y5, g0xx[i], g0xy[i], g0yx[i], g0yy[i], fa[0], fb[0], fc[0], fd[0],
                   j[0]);
    sub_kinematics(x3, y3, x1, y1, x4, y4, g1xx[i], g1xy[i], g1yx[i], g1yy[i], fa[1], fb[1], fc[1], fd[1],
                   j[1]);
    sub_kinematics(x5, y5, x4, y4, x2, y2, g2xx[i], g2xy[i], g2yx[i], g2yy[i], fa[2], fb[2], fc[2], fd[2],
                   j[2]);
    sub_kinematics(x3, y3, x4, y4, x5, y5, g3xx[i], g3xy[i], g3yx[i], g3yy[i], fa[3], fb[3], fc[3], fd[3],
                   j[3]);
    double area = 0.0;
    area += j[0] * a0[i];
    area += j[1] * a1[i];
    area += j[2] * a2[i];
    area += j[3] * a3[i];
    const double g = volumetric_stress<Law>(lambda, area / area0[i]);
    double s0x, s0y, s1x, s1y, s2x, s2y;
    // Per-node sums in sub-triangle order, each from 0 (as the element-by-element form).
    sub_forces(x0, y0, x3, y3, x5, y5, fa[0], fb[0], fc[0], fd[0], j[0], mu, g, half_t, s0x, s0y, s1x, s1y,
               s2x, s2y);
    double e0x = 0.0 + s0x, e0y = 0.0 + s0y, e3x = 0.0 + s1x, e3y = 0.0 + s1y, e5x = 0.0 + s2x,
           e5y = 0.0 + s2y;
    sub_forces(x3, y3, x1, y1, x4, y4, fa[1], fb[1], fc[1], fd[1], j[1], mu, g, half_t, s0x, s0y, s1x, s1y,
               s2x, s2y);
    e3x += s0x;
    e3y += s0y;
    double e1x = 0.0 + s1x, e1y = 0.0 + s1y, e4x = 0.0 + s2x, e4y = 0.0 + s2y;
    sub_forces(x5, y5, x4, y4, x2, y2, fa[2], fb[2], fc[2], fd[2], j[2], mu, g, half_t, s0x, s0y, s1x, s1y,
               s2x, s2y);
    e5x += s0x;
    e5y += s0y;
    e4x += s1x;
    e4y += s1y;
    const double e2x = 0.0 + s2x, e2y = 0.0 + s2y;
    sub_forces(x3, y3, x4, y4, x5, y5, fa[3], fb[3], fc[3], fd[3], j[3], mu, g, half_t, s0x, s0y, s1x, s1y,
               s2x, s2y);
    e3x += s0x;
    e3y += s0y;
    e4x += s1x;
    e4y += s1y;
    e5x += s2x;
    e5y += s2y;
    fx[0][i] = e0x;
    fx[1][i] = e1x;
    fx[2][i] = e2x;
    fx[3][i] = e3x;
    fx[4][i] = e4x;
    fx[5][i] = e5x;
    fy[0][i] = e0y;
    fy[1][i] = e1y;
    fy[2][i] = e2y;
    fy[3][i] = e3y;
    fy[4][i] = e4y;
    fy[5][i] = e5y;
  }
}

}  // namespace

double add_composite_forces(const CompositeSet& s, std::span<const LawConstants> laws, double thickness,
                            const NodeView& view) {
  if (s.size() == 0) return 0.0;
  double power = 0.0;
  const std::size_t nb = s.batches.size();
#pragma omp parallel reduction(+ : power) if (s.size() >= s.parallel_threshold)
  {
    for (std::size_t b = 0; b < nb; ++b) {
      const ElementBatch& batch = s.batches[b];
      const LawConstants& c = laws[batch.law];
      if (c.eta > 0.0) {
        power += composite_batch_viscous(s, batch, c, thickness, view);
      } else {
        switch (c.law) {
          case StressLaw::munjiza:
            composite_batch_elastic<StressLaw::munjiza>(s, batch, c, thickness, view);
            break;
          case StressLaw::y_compat:
            composite_batch_elastic<StressLaw::y_compat>(s, batch, c, thickness, view);
            break;
          case StressLaw::neo_hookean:
            composite_batch_elastic<StressLaw::neo_hookean>(s, batch, c, thickness, view);
            break;
        }
      }
    }
    // Every element's slots are written: add them to the nodes.
#pragma omp barrier
    s.gather.add(s.force_x.data(), s.force_y.data(), view.fx, view.fy);
  }
  return power;
}

double composite_strain_energy(const CompositeSet& s, std::span<const LawConstants> laws, double thickness,
                               const double* x, const double* y) {
  double energy = 0.0;
  const NodeView v{x, y, nullptr, nullptr, nullptr, nullptr};
  for (const ElementBatch& batch : s.batches) {
    const LawConstants& c = laws[batch.law];
#pragma omp parallel for schedule(static) reduction(+ : energy)
    for (unsigned i = batch.begin; i < batch.end; ++i) {
      Vec2 p[6], u[6];
      gather(s, i, v, p, u, false);
      SubKinematics k[4];
      double tr_dbar = 0.0;
      const double jbar = composite_kinematics(s, i, p, u, false, 0.0, k, tr_dbar);
      double e = s.area0[i] * volumetric_energy(c.law, c.lambda, jbar);
      for (int sub = 0; sub < 4; ++sub) e += s.sub_area0[sub][i] * shear_energy(c.mu, k[sub].f);
      energy += thickness * e;
    }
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
