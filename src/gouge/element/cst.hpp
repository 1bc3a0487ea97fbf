// The 3-node finite-strain triangle of Munjiza (PHYSICS.md 2.1-2.5): deformation gradient from edge
// vectors, the stress law of material/constitutive.hpp plus viscous stress eta*D, and nodal forces
// f_i += (t/2) sigma n_jk from the length-scaled outward normal of the opposite edge.
// Data is structure of arrays in mesh order, grouped by law; each element writes its three nodal
// forces to its own slots, which a NodeGather adds to the nodes in colour order (node_gather.hpp),
// so the sums are bitwise those of a colour-by-colour scatter whatever the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "gouge/core/vec2.hpp"
#include "gouge/element/node_gather.hpp"
#include "gouge/element/node_view.hpp"
#include "gouge/element/thread_split.hpp"
#include "gouge/material/material.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

struct CstSet {
  std::vector<Index> n0, n1, n2;
  // Inverse of the reference edge matrix G0 = [X1 - X0 | X2 - X0], row-major.
  std::vector<double> gi_xx, gi_xy, gi_yx, gi_yy;
  std::vector<double> area0;          // reference area, m^2
  std::vector<Index> element;         // index into Mesh::tri3
  std::vector<ElementBatch> batches;  // one per law, in mesh order
  NodeGather gather;
  mutable std::vector<double> force_x, force_y;  // scratch: slot k of element i at k * size() + i

  // Grains: bodies that repeat one small mesh, with the same element colours. Without viscosity
  // they are computed four at a time, one grain per SIMD lane, their nodes' forces summed in
  // registers in the gather's (colour) order and written once: no slots, no gather, and the same
  // sums bit for bit. The other elements (`rest`, into their slots) and their nodes
  // (`rest_gather`) go the general way. With viscosity in a grain's law, all elements do.
  struct GrainMesh {
    std::vector<std::array<std::uint8_t, 3>> element;  // local node indices (node - Body::node_begin)
    // The forces on local node k: entry[node_begin[k]] ... entry[node_begin[k + 1] - 1], each
    // 3 * (local element) + (corner), in colour order.
    std::vector<std::uint16_t> node_begin;
    std::vector<std::uint8_t> entry;
    std::size_t nodes() const { return node_begin.empty() ? 0 : node_begin.size() - 1; }
  };
  static constexpr std::size_t grain_lanes = 4;
  // The largest grain mesh: entries 3 e + c and local node indices fit in a byte.
  static constexpr std::size_t max_grain_elements = 85, max_grain_nodes = 255;
  struct GrainBlock {
    std::array<Index, grain_lanes> base;  // first node of each lane's grain
    unsigned lanes;                       // lanes in use (the others repeat the last one's grain)
    unsigned law;                         // index into the model's LawConstants
  };
  GrainMesh grain;
  std::vector<GrainBlock> grain_blocks;
  std::vector<unsigned> grain_laws;  // the laws of the grain blocks, once each
  // G0^-1 of element e of block q, component c (xx, xy, yx, yy), lane l:
  // grain_gi[((q * elements + e) * 4 + c) * grain_lanes + l].
  std::vector<double> grain_gi;
  std::vector<ElementBatch> rest;                            // the other elements: ranges inside the batches
  NodeGather rest_gather;                                    // the nodes of the other elements
  unsigned parallel_threshold = default_parallel_threshold;  // element count for several threads
  std::size_t size() const { return n0.size(); }
};

// Builds the kernel data for every 3-node element of the mesh; body_law[b] is the index of the
// LawConstants of body b.
CstSet build_cst_set(const Mesh& mesh, std::span<const Index> body_law);

// The set's work split among the threads by the nodes' threads (thread_split.hpp): each grain
// block goes to the thread of most of its nodes, each gathered node to its own thread.
struct CstSplit {
  ThreadRuns grain_blocks;
  NodeGather gather, rest_gather;
};
CstSplit split_cst_set(const CstSet& set, std::span<const std::uint8_t> node_owner, int threads);

// Adds the internal (elastic + viscous) forces of every element to view.fx/fy (N, thickness t in m).
// Returns the viscous dissipation rate sum(a t eta D:D) in W, with D and the area a on the
// configuration x - view.rate_lag * v (see NodeView).
// With `split`, the threads of a team of split->grain_blocks.threads take the work it gives them.
double add_cst_forces(const CstSet& set, std::span<const LawConstants> laws, double thickness,
                      const NodeView& view, const CstSplit* split = nullptr);

// Elastic strain energy sum(A0 t W(F)) in J.
double cst_strain_energy(const CstSet& set, std::span<const LawConstants> laws, double thickness,
                         const double* x, const double* y);

// Cauchy stress (elastic + viscous) of every element, stored at out[element index in Mesh::tri3].
void cst_stress(const CstSet& set, std::span<const LawConstants> laws, const NodeView& view,
                std::span<Mat2> out);

// Deformation gradient F = G G0^-1 of one triangle.
inline Mat2 deformation_gradient(Vec2 x0, Vec2 x1, Vec2 x2, const Mat2& g0_inverse) {
  return Mat2::from_columns(x1 - x0, x2 - x0) * g0_inverse;
}

// Rate of deformation D = sym(W G^-1) with W the velocity-difference and G the edge matrix of the
// positions given (callers pass x - rate_lag * v, see NodeView).
inline Mat2 rate_of_deformation(Vec2 x0, Vec2 x1, Vec2 x2, Vec2 v0, Vec2 v1, Vec2 v2) {
  const Mat2 g = Mat2::from_columns(x1 - x0, x2 - x0);
  const Mat2 w = Mat2::from_columns(v1 - v0, v2 - v0);
  return sym(w * inverse(g));
}

// Forces (t/2) sigma n_jk on the three nodes of a triangle with constant stress sigma.
inline void triangle_nodal_forces(Vec2 x0, Vec2 x1, Vec2 x2, const Mat2& s, double half_t, Vec2 f[3]) {
  const Vec2 n12{x2.y - x1.y, x1.x - x2.x};
  const Vec2 n20{x0.y - x2.y, x2.x - x0.x};
  const Vec2 n01{x1.y - x0.y, x0.x - x1.x};
  f[0] = half_t * (s * n12);
  f[1] = half_t * (s * n20);
  f[2] = half_t * (s * n01);
}

}  // namespace gouge
