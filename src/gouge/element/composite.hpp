// The 6-node composite triangle (PHYSICS.md section 3): four linear sub-triangles; the shear part
// of the law, (mu/J_s)(B_s - I), per sub-triangle; the volumetric part g(Jbar) once per element
// from the element's area ratio Jbar = sum(a_s)/sum(A_s), which removes volumetric locking. The
// forces derive from the energy sum_s A_s (mu/2)(tr B_s - 2 - 2 ln J_s) + A0 U(Jbar).
// Viscous stress: eta (D_s - tr(D_s)/2 I) + eta tr(Dbar)/2 I, tr Dbar = sum(a_s tr D_s)/sum(a_s).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "gouge/core/vec2.hpp"
#include "gouge/element/node_gather.hpp"
#include "gouge/element/node_view.hpp"
#include "gouge/material/material.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

struct CompositeSet {
  std::array<std::vector<Index>, 6> n;  // node k of each element (Tri6 order)
  // Inverse reference edge matrix of sub-triangle s, row-major: gi[4*s + 0..3].
  std::array<std::vector<double>, 16> gi;
  std::array<std::vector<double>, 4> sub_area0;  // reference areas A_s
  std::vector<double> area0;                     // A0 = sum A_s
  std::vector<Index> element;                    // index into Mesh::tri6
  // Elements are in mesh order, grouped by law (one batch per law); their forces go to a buffer
  // of 6 slots per element, which `gather` adds to the nodes in colour order (node_gather.hpp).
  std::vector<ElementBatch> batches;
  NodeGather gather;
  mutable std::vector<double> force_x, force_y;  // scratch: slot k of element i at k * size() + i
  // Element count from which add_composite_forces runs on several threads (a composite element
  // costs about four 3-node elements).
  unsigned parallel_threshold = default_parallel_threshold / 4;
  std::size_t size() const { return area0.size(); }
};

CompositeSet build_composite_set(const Mesh& mesh, std::span<const Index> body_law);

// Adds internal forces to view.fx/fy; returns the viscous dissipation rate in W (rates and areas
// on the configuration x - view.rate_lag * v, see NodeView).
double add_composite_forces(const CompositeSet& set, std::span<const LawConstants> laws, double thickness,
                            const NodeView& view);

double composite_strain_energy(const CompositeSet& set, std::span<const LawConstants> laws, double thickness,
                               const double* x, const double* y);

// Area-weighted mean Cauchy stress of the sub-triangles, at out[element index in Mesh::tri6].
void composite_stress(const CompositeSet& set, std::span<const LawConstants> laws, const NodeView& view,
                      std::span<Mat2> out);

}  // namespace gouge
