// Linear static solution of a prepared Model about its reference configuration, for verification
// cases where dynamic relaxation would need hundreds of thousands of steps (nearly incompressible
// plane strain on fine meshes). The tangent stiffness K = -df_int/du is assembled column by column
// from central differences of the element kernels' internal forces (add_cst_forces and
// add_composite_forces, the code under test), perturbing at once all the degrees of freedom of one
// colour of a distance-2 node colouring (no two share a row); then K u = f is solved on the free
// degrees of freedom by a banded Cholesky factorisation (the generators number nodes row by row, so
// the band is narrow).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "continuum.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/solver/model.hpp"

namespace gouge::test {

// Displacements (ux, uy) solving K u = f with the components in `mask` (bit 0 x, bit 1 y) held at
// zero. fx, fy are the applied nodal forces (N). Perturbation: `relative_step` times the smallest
// reference element size.
struct LinearStatic {
  std::vector<double> ux, uy;
  std::size_t dofs = 0, bandwidth = 0, colours = 0;
};

inline LinearStatic solve_linear_static(const Model& model, const std::vector<double>& fx,
                                        const std::vector<double>& fy, const std::vector<std::uint8_t>& mask,
                                        double relative_step = 1e-6) {
  const Mesh& mesh = model.mesh;
  const std::size_t n = mesh.node_count();
  // Nodes coupled to each node through an element (itself included).
  std::vector<std::vector<Index>> coupled(n);
  auto couple = [&](const Index* nodes, int count) {
    for (int a = 0; a < count; ++a) {
      for (int b = 0; b < count; ++b) coupled[nodes[a]].push_back(nodes[b]);
    }
  };
  for (const Tri3& t : mesh.tri3) couple(t.data(), 3);
  for (const Tri6& t : mesh.tri6) couple(t.data(), 6);
  double h = INFINITY;
  for (const Tri3& t : mesh.triangles) {
    const Vec2 a = mesh.reference(t[0]), b = mesh.reference(t[1]), c = mesh.reference(t[2]);
    h = std::min({h, norm(b - a), norm(c - b), norm(a - c)});
  }
  for (auto& c : coupled) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  // Free degrees of freedom, numbered node by node.
  std::vector<long> dof_x(n, -1), dof_y(n, -1);
  std::size_t nd = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(mask[i] & 1)) dof_x[i] = static_cast<long>(nd++);
    if (!(mask[i] & 2)) dof_y[i] = static_cast<long>(nd++);
  }
  std::size_t band = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (Index j : coupled[i]) {
      for (long a : {dof_x[i], dof_y[i]}) {
        for (long b : {dof_x[j], dof_y[j]}) {
          if (a >= 0 && b >= 0) band = std::max(band, static_cast<std::size_t>(std::abs(a - b)));
        }
      }
    }
  }
  // Distance-2 colouring: nodes of one colour share no coupled node.
  std::vector<int> colour(n, -1);
  std::vector<std::vector<int>> claimed(n);
  int colours = 0;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<char> taken(static_cast<std::size_t>(colours) + 1, 0);
    for (Index i : coupled[j]) {
      for (int c : claimed[i]) taken[static_cast<std::size_t>(c)] = 1;
    }
    int c = 0;
    while (taken[static_cast<std::size_t>(c)]) ++c;
    colour[j] = c;
    colours = std::max(colours, c + 1);
    for (Index i : coupled[j]) claimed[i].push_back(c);
  }

  // Lower band, row-major: a[r (band + 1) + (r - c)] = K(r, c) for c <= r.
  const std::size_t w = band + 1;
  std::vector<double> a(nd * w, 0.0);
  std::vector<double> x = mesh.x0, y = mesh.y0, zero(n, 0.0), gx(n), gy(n), px(n), py(n);
  const double step = relative_step * h;
  auto forces = [&](std::vector<double>& ox, std::vector<double>& oy) {
    std::fill(ox.begin(), ox.end(), 0.0);
    std::fill(oy.begin(), oy.end(), 0.0);
    const NodeView view{x.data(), y.data(), zero.data(), zero.data(), ox.data(), oy.data()};
    add_cst_forces(model.cst, model.laws, model.thickness, view);
    add_composite_forces(model.composite, model.laws, model.thickness, view);
  };
  for (int c = 0; c < colours; ++c) {
    for (int comp = 0; comp < 2; ++comp) {
      std::vector<double>& q = comp == 0 ? x : y;
      const std::vector<double>& q0 = comp == 0 ? mesh.x0 : mesh.y0;
      const std::vector<long>& dof = comp == 0 ? dof_x : dof_y;
      bool any = false;
      for (std::size_t j = 0; j < n; ++j) {
        if (colour[j] == c && dof[j] >= 0) {
          q[j] = q0[j] + step;
          any = true;
        }
      }
      if (!any) continue;
      forces(px, py);
      for (std::size_t j = 0; j < n; ++j) {
        if (colour[j] == c && dof[j] >= 0) q[j] = q0[j] - step;
      }
      forces(gx, gy);
      for (std::size_t j = 0; j < n; ++j) {
        if (colour[j] != c || dof[j] < 0) continue;
        q[j] = q0[j];
        const long col = dof[j];
        for (Index i : coupled[j]) {
          const long rows[2] = {dof_x[i], dof_y[i]};
          const double k[2] = {-(px[i] - gx[i]) / (2.0 * step), -(py[i] - gy[i]) / (2.0 * step)};
          for (int r = 0; r < 2; ++r) {
            if (rows[r] < 0 || rows[r] < col) continue;
            a[static_cast<std::size_t>(rows[r]) * w + static_cast<std::size_t>(rows[r] - col)] += 0.5 * k[r];
          }
          // The symmetric entry (col, row) for rows above the column, averaged with K(row, col).
          for (int r = 0; r < 2; ++r) {
            if (rows[r] < 0 || rows[r] > col) continue;
            a[static_cast<std::size_t>(col) * w + static_cast<std::size_t>(col - rows[r])] += 0.5 * k[r];
          }
        }
      }
    }
  }
  // Banded Cholesky K = L L^T in place.
  for (std::size_t j = 0; j < nd; ++j) {
    const std::size_t k0 = j > band ? j - band : 0;
    double d = a[j * w];
    for (std::size_t k = k0; k < j; ++k) d -= a[j * w + (j - k)] * a[j * w + (j - k)];
    const double ljj = std::sqrt(d);
    a[j * w] = ljj;
    for (std::size_t i = j + 1; i < std::min(nd, j + band + 1); ++i) {
      const std::size_t kk = i > band ? i - band : 0;
      double s = a[i * w + (i - j)];
      for (std::size_t k = std::max(kk, k0); k < j; ++k) s -= a[i * w + (i - k)] * a[j * w + (j - k)];
      a[i * w + (i - j)] = s / ljj;
    }
  }
  std::vector<double> b(nd);
  for (std::size_t i = 0; i < n; ++i) {
    if (dof_x[i] >= 0) b[static_cast<std::size_t>(dof_x[i])] = fx[i];
    if (dof_y[i] >= 0) b[static_cast<std::size_t>(dof_y[i])] = fy[i];
  }
  for (std::size_t i = 0; i < nd; ++i) {  // L z = b
    const std::size_t k0 = i > band ? i - band : 0;
    double s = b[i];
    for (std::size_t k = k0; k < i; ++k) s -= a[i * w + (i - k)] * b[k];
    b[i] = s / a[i * w];
  }
  for (std::size_t ii = nd; ii-- > 0;) {  // L^T u = z
    b[ii] /= a[ii * w];
    const std::size_t k0 = ii > band ? ii - band : 0;
    for (std::size_t k = k0; k < ii; ++k) b[k] -= a[ii * w + (ii - k)] * b[ii];
  }
  LinearStatic out;
  out.ux.assign(n, 0.0);
  out.uy.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (dof_x[i] >= 0) out.ux[i] = b[static_cast<std::size_t>(dof_x[i])];
    if (dof_y[i] >= 0) out.uy[i] = b[static_cast<std::size_t>(dof_y[i])];
  }
  out.dofs = nd;
  out.bandwidth = band;
  out.colours = static_cast<std::size_t>(colours);
  return out;
}

}  // namespace gouge::test
