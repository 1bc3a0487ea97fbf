#include "gouge/element/composite.hpp"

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
  BatchOrder order = order_by_colour_and_law(colour, law);

  CompositeSet s;
  s.batches = std::move(order.batches);
  s.element = std::move(order.order);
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

template <bool Viscous>
double composite_batch(const CompositeSet& s, const ElementBatch& batch, const LawConstants& c,
                       double thickness, const NodeView& v) {
  const double half_t = 0.5 * thickness;
  double power = 0.0;
#pragma omp for schedule(static)
  for (unsigned i = batch.begin; i < batch.end; ++i) {
    Vec2 p[6], u[6];
    gather(s, i, v, p, u, Viscous);
    SubKinematics k[4];
    double tr_dbar = 0.0;
    const double jbar = composite_kinematics(s, i, p, u, Viscous, v.rate_lag, k, tr_dbar);
    const double g = volumetric_stress(c.law, c.lambda, jbar);
    Vec2 f[6] = {};
    for (int sub = 0; sub < 4; ++sub) {
      const Mat2 sigma = sub_stress(c, k[sub], g, Viscous, tr_dbar);
      if constexpr (Viscous) {
        const SubKinematics& q = k[sub];
        const double shift = 0.5 * (tr_dbar - trace(q.d));
        const Mat2 visc = c.eta * Mat2{q.d.xx + shift, q.d.xy, q.d.yx, q.d.yy + shift};
        power += q.area_mid * thickness * ddot(visc, q.d);
      }
      Vec2 fs[3];
      triangle_nodal_forces(k[sub].p[0], k[sub].p[1], k[sub].p[2], sigma, half_t, fs);
      const auto& st = composite_sub_triangles[sub];
      f[st[0]] += fs[0];
      f[st[1]] += fs[1];
      f[st[2]] += fs[2];
    }
    for (int kk = 0; kk < 6; ++kk) {
      const Index nk = s.n[kk][i];
      v.fx[nk] += f[kk].x;
      v.fy[nk] += f[kk].y;
    }
  }
  return power;
}

}  // namespace

double add_composite_forces(const CompositeSet& s, std::span<const LawConstants> laws, double thickness,
                            const NodeView& view) {
  if (s.size() == 0) return 0.0;
  double power = 0.0;
#pragma omp parallel reduction(+ : power)
  {
    for (const ElementBatch& batch : s.batches) {
      const LawConstants& c = laws[batch.law];
      power += c.eta > 0.0 ? composite_batch<true>(s, batch, c, thickness, view)
                           : composite_batch<false>(s, batch, c, thickness, view);
    }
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
