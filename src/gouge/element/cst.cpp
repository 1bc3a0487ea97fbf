#include "gouge/element/cst.hpp"

#include <algorithm>
#include <cmath>

#include "gouge/core/error.hpp"
#include "gouge/core/ordered_sum.hpp"
#include "gouge/element/colouring.hpp"
#include "gouge/material/constitutive.hpp"

namespace gouge {

CstSet build_cst_set(const Mesh& mesh, std::span<const Index> body_law) {
  const std::size_t n = mesh.tri3.size();
  std::vector<Index> flat(3 * n), law(n);
  for (const Body& b : mesh.bodies) {
    for (Index e = b.tri3_begin; e < b.tri3_end; ++e) law[e] = body_law[mesh.node_body[mesh.tri3[e][0]]];
  }
  for (std::size_t e = 0; e < n; ++e) {
    for (int k = 0; k < 3; ++k) flat[3 * e + k] = mesh.tri3[e][k];
  }
  const auto colour = colour_elements(flat, 3, mesh.node_count());
  BatchOrder order = order_by_colour_and_law(std::vector<std::uint8_t>(n, 0), law);

  CstSet s;
  s.batches = std::move(order.batches);
  s.element = std::move(order.order);
  s.gather = build_node_gather(flat, 3, colour, s.element, mesh.node_count());
  s.force_x.assign(3 * n, 0.0);
  s.force_y.assign(3 * n, 0.0);
  for (auto* v : {&s.n0, &s.n1, &s.n2}) v->resize(n);
  for (auto* v : {&s.gi_xx, &s.gi_xy, &s.gi_yx, &s.gi_yy, &s.area0}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri3& t = mesh.tri3[s.element[i]];
    s.n0[i] = t[0];
    s.n1[i] = t[1];
    s.n2[i] = t[2];
    const Vec2 p0 = mesh.reference(t[0]), p1 = mesh.reference(t[1]), p2 = mesh.reference(t[2]);
    const Mat2 g0 = Mat2::from_columns(p1 - p0, p2 - p0);
    const Mat2 gi = inverse(g0);
    s.gi_xx[i] = gi.xx;
    s.gi_xy[i] = gi.xy;
    s.gi_yx[i] = gi.yx;
    s.gi_yy[i] = gi.yy;
    s.area0[i] = 0.5 * det(g0);
  }
  return s;
}

namespace {

// SIMD lanes over elements (gathered node data, structure-of-arrays reference data), forces into
// the element's slots. The arithmetic is that of the colour-by-colour scatter it replaced,
// operation for operation (no contraction, src/CMakeLists.txt), so the nodal sums are bitwise the
// same; the viscous dissipation is a SIMD reduction (summed in another order: equal to rounding).
// SIMD lanes over elements (gathered node data, structure-of-arrays reference data), forces into
// the element's slots. The arithmetic is that of the colour-by-colour scatter it replaced,
// operation for operation (no contraction, src/CMakeLists.txt), so the nodal sums are bitwise the
// same; the viscous dissipation is a SIMD reduction (summed in another order: equal to rounding).
struct CstArrays {
  const Index *n0, *n1, *n2;
  const double *gxx, *gxy, *gyx, *gyy;
  const double *x, *y, *vx, *vy;
  double *f0x, *f1x, *f2x, *f0y, *f1y, *f2y;
};

// Forces of element i into its slots; returns its viscous dissipation rate (0 if not Viscous).
template <StressLaw Law, bool Viscous>
[[gnu::always_inline]] inline double cst_element(const CstArrays& p, unsigned i, double mu, double lambda,
                                                 double eta, double half_t, double lag) {
  const Index a = p.n0[i], b = p.n1[i], d = p.n2[i];
  const double x0 = p.x[a], y0 = p.y[a];
  const double e1x = p.x[b] - x0, e1y = p.y[b] - y0;
  const double e2x = p.x[d] - x0, e2y = p.y[d] - y0;
  // F = G G0^-1
  const double fxx = e1x * p.gxx[i] + e2x * p.gyx[i];
  const double fxy = e1x * p.gxy[i] + e2x * p.gyy[i];
  const double fyx = e1y * p.gxx[i] + e2y * p.gyx[i];
  const double fyy = e1y * p.gxy[i] + e2y * p.gyy[i];
  const double j = fxx * fyy - fxy * fyx;
  const double bxx = fxx * fxx + fxy * fxy;
  const double bxy = fxx * fyx + fxy * fyy;
  const double byy = fyx * fyx + fyy * fyy;
  const double m = mu / j;
  const double g = volumetric_stress<Law>(lambda, j);
  double sxx = m * (bxx - 1.0) + g;
  double sxy = m * bxy;
  double syy = m * (byy - 1.0) + g;
  double power = 0.0;
  if constexpr (Viscous) {
    // L = W G^-1 on the mid-step edges G - lag W (NodeView::rate_lag), D = sym(L)
    const double w1x = p.vx[b] - p.vx[a], w1y = p.vy[b] - p.vy[a];
    const double w2x = p.vx[d] - p.vx[a], w2y = p.vy[d] - p.vy[a];
    const double m1x = e1x - lag * w1x, m1y = e1y - lag * w1y;
    const double m2x = e2x - lag * w2x, m2y = e2y - lag * w2y;
    const double detg = m1x * m2y - m2x * m1y;
    const double inv = 1.0 / detg;
    // G^-1 = [[m2y, -m2x], [-m1y, m1x]] / det
    const double lxx = (w1x * m2y - w2x * m1y) * inv;
    const double lxy = (-w1x * m2x + w2x * m1x) * inv;
    const double lyx = (w1y * m2y - w2y * m1y) * inv;
    const double lyy = (-w1y * m2x + w2y * m1x) * inv;
    const double dxy = 0.5 * (lxy + lyx);
    sxx += eta * lxx;
    syy += eta * lyy;
    sxy += eta * dxy;
    power = 0.5 * detg * (2.0 * half_t) * eta * (lxx * lxx + lyy * lyy + 2.0 * dxy * dxy);
  }
  // f_i = (t/2) sigma n_jk, n_jk = (y_k - y_j, x_j - x_k)
  // n12 = (e2y - e1y, e1x - e2x), n20 = (-e2y, e2x), n01 = (e1y, -e1x)
  const double n12x = e2y - e1y, n12y = e1x - e2x;
  p.f0x[i] = half_t * (sxx * n12x + sxy * n12y);
  p.f0y[i] = half_t * (sxy * n12x + syy * n12y);
  p.f1x[i] = half_t * (-sxx * e2y + sxy * e2x);
  p.f1y[i] = half_t * (-sxy * e2y + syy * e2x);
  p.f2x[i] = half_t * (sxx * e1y - sxy * e1x);
  p.f2y[i] = half_t * (sxy * e1y - syy * e1x);
  return power;
}

template <StressLaw Law, bool Viscous>
double cst_batch(const CstSet& s, const ElementBatch& batch, const LawConstants& c, double thickness,
                 const NodeView& v) {
  const double half_t = 0.5 * thickness;
  const double mu = c.mu, lambda = c.lambda, eta = c.eta, lag = v.rate_lag;
  const std::size_t n = s.size();
  double* fx = s.force_x.data();
  double* fy = s.force_y.data();
  const CstArrays p{s.n0.data(),    s.n1.data(), s.n2.data(), s.gi_xx.data(), s.gi_xy.data(), s.gi_yx.data(),
                    s.gi_yy.data(), v.x,         v.y,         v.vx,           v.vy,           fx,
                    fx + n,         fx + 2 * n,  fy,          fy + n,         fy + 2 * n};
  double power = 0.0;
  if constexpr (Viscous) {
    // Blocks of elements shared among the threads, SIMD inside a block (the dissipation is a
    // reduction over this thread's elements).
    constexpr unsigned block = 256;
    const unsigned blocks = (batch.end - batch.begin + block - 1) / block;
#pragma omp for schedule(static) nowait
    for (unsigned q = 0; q < blocks; ++q) {
      const unsigned first = batch.begin + q * block, last = std::min(first + block, batch.end);
#pragma omp simd reduction(+ : power)
      for (unsigned i = first; i < last; ++i)
        power += cst_element<Law, true>(p, i, mu, lambda, eta, half_t, lag);
    }
  } else {
#pragma omp for simd schedule(simd : static) nowait
    for (unsigned i = batch.begin; i < batch.end; ++i)
      cst_element<Law, false>(p, i, mu, lambda, eta, half_t, lag);
  }
  return power;
}

template <bool Viscous>
double cst_batch_law(const CstSet& s, const ElementBatch& batch, const LawConstants& c, double thickness,
                     const NodeView& v) {
  switch (c.law) {
    case StressLaw::munjiza:
      return cst_batch<StressLaw::munjiza, Viscous>(s, batch, c, thickness, v);
    case StressLaw::y_compat:
      return cst_batch<StressLaw::y_compat, Viscous>(s, batch, c, thickness, v);
    case StressLaw::neo_hookean:
      return cst_batch<StressLaw::neo_hookean, Viscous>(s, batch, c, thickness, v);
  }
  return 0.0;
}

}  // namespace

double add_cst_forces(const CstSet& s, std::span<const LawConstants> laws, double thickness,
                      const NodeView& view) {
  if (s.size() == 0) return 0.0;
  double power = 0.0;
  const std::size_t nb = s.batches.size();
#pragma omp parallel reduction(+ : power) if (s.size() >= s.parallel_threshold)
  {
    for (std::size_t k = 0; k < nb; ++k) {
      const ElementBatch& batch = s.batches[k];
      const LawConstants& c = laws[batch.law];
      power += c.eta > 0.0 ? cst_batch_law<true>(s, batch, c, thickness, view)
                           : cst_batch_law<false>(s, batch, c, thickness, view);
    }
    // Every element's slots are written: add them to the nodes.
#pragma omp barrier
    s.gather.add(s.force_x.data(), s.force_y.data(), view.fx, view.fy);
  }
  return power;
}

double cst_strain_energy(const CstSet& s, std::span<const LawConstants> laws, double thickness,
                         const double* x, const double* y) {
  double energy = 0.0;
  for (const ElementBatch& batch : s.batches) {
    const LawConstants& c = laws[batch.law];
    energy += ordered_sum(batch.begin, batch.end, [&](unsigned i) {
      const Mat2 gi{s.gi_xx[i], s.gi_xy[i], s.gi_yx[i], s.gi_yy[i]};
      const Mat2 f = deformation_gradient({x[s.n0[i]], y[s.n0[i]]}, {x[s.n1[i]], y[s.n1[i]]},
                                          {x[s.n2[i]], y[s.n2[i]]}, gi);
      return s.area0[i] * thickness * strain_energy_density(c, f);
    });
  }
  return energy;
}

void cst_stress(const CstSet& s, std::span<const LawConstants> laws, const NodeView& v, std::span<Mat2> out) {
  for (const ElementBatch& batch : s.batches) {
    const LawConstants& c = laws[batch.law];
    for (unsigned i = batch.begin; i < batch.end; ++i) {
      const Vec2 p0{v.x[s.n0[i]], v.y[s.n0[i]]}, p1{v.x[s.n1[i]], v.y[s.n1[i]]},
          p2{v.x[s.n2[i]], v.y[s.n2[i]]};
      const Mat2 gi{s.gi_xx[i], s.gi_xy[i], s.gi_yx[i], s.gi_yy[i]};
      Mat2 sigma = cauchy_stress(c, deformation_gradient(p0, p1, p2, gi));
      if (c.eta > 0.0 && v.vx != nullptr) {
        const Vec2 u0{v.vx[s.n0[i]], v.vy[s.n0[i]]}, u1{v.vx[s.n1[i]], v.vy[s.n1[i]]},
            u2{v.vx[s.n2[i]], v.vy[s.n2[i]]};
        const double lag = v.rate_lag;
        sigma = sigma + c.eta * rate_of_deformation(p0 - lag * u0, p1 - lag * u1, p2 - lag * u2, u0, u1, u2);
      }
      out[s.element[i]] = sigma;
    }
  }
}

}  // namespace gouge
