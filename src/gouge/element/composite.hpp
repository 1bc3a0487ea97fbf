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
#include "gouge/element/thread_split.hpp"
#include "gouge/material/material.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

struct CompositeSet {
  // The reference data of `lanes` consecutive elements, lane by lane (element i in block
  // i / lanes, lane i % lanes): the elastic kernel computes one block per SIMD vector and reads
  // all of it through one pointer (with one array per quantity it kept 27 streams and ran out of
  // registers for their addresses).
  static constexpr std::size_t lanes = 4;
  struct alignas(32) Block {
    std::array<std::array<Index, lanes>, 6> n;           // node k of each element (Tri6 order)
    std::array<std::array<double, lanes>, 16> gi;        // G0^-1 of sub-triangle s, row-major: gi[4 s + 0..3]
    std::array<std::array<double, lanes>, 4> sub_area0;  // reference areas A_s
    std::array<double, lanes> area0;                     // A0 = sum A_s
  };
  std::vector<Block> blocks;   // the last one padded with copies of the last element
  std::size_t count = 0;       // elements
  std::vector<Index> element;  // index into Mesh::tri6
  // Elements are in mesh order, grouped by law (one batch per law); their forces go to a buffer
  // of 6 slots per element (slot()), which `gather` adds to the nodes in colour order
  // (node_gather.hpp).
  std::vector<ElementBatch> batches;
  NodeGather gather;
  mutable std::vector<double> force_x, force_y;  // scratch, slot(k, i) for node k of element i
  // Element count from which add_composite_forces runs on several threads (a composite element
  // costs about four 3-node elements).
  unsigned parallel_threshold = default_parallel_threshold / 4;
  std::size_t size() const { return count; }
  static std::size_t slot(std::size_t k, std::size_t i) {
    return (i / lanes) * (6 * lanes) + k * lanes + i % lanes;
  }
  Index node(std::size_t k, std::size_t i) const { return blocks[i / lanes].n[k][i % lanes]; }
  double gi(std::size_t m, std::size_t i) const { return blocks[i / lanes].gi[m][i % lanes]; }
  double sub_area0(std::size_t sub, std::size_t i) const {
    return blocks[i / lanes].sub_area0[sub][i % lanes];
  }
  double area0(std::size_t i) const { return blocks[i / lanes].area0[i % lanes]; }
};

// subset: the elements to take (indices into Mesh::tri6, ascending); empty: all of them.
CompositeSet build_composite_set(const Mesh& mesh, std::span<const Index> body_law,
                                 std::span<const Index> subset = {});

// The set's work split among the threads by the nodes' threads (thread_split.hpp): each block of
// `lanes` elements goes to the thread of most of its nodes, each gathered node to its own thread.
struct CompositeSplit {
  ThreadRuns blocks;
  NodeGather gather;
};
CompositeSplit split_composite_set(const CompositeSet& set, std::span<const std::uint8_t> node_owner,
                                   int threads);

// Adds internal forces to view.fx/fy; returns the viscous dissipation rate in W (rates and areas
// on the configuration x - view.rate_lag * v, see NodeView). With `split`, the threads of a team
// of split->blocks.threads take the work it gives them.
double add_composite_forces(const CompositeSet& set, std::span<const LawConstants> laws, double thickness,
                            const NodeView& view, const CompositeSplit* split = nullptr);

double composite_strain_energy(const CompositeSet& set, std::span<const LawConstants> laws, double thickness,
                               const double* x, const double* y);

// Area-weighted mean Cauchy stress of the sub-triangles, at out[element index in Mesh::tri6].
void composite_stress(const CompositeSet& set, std::span<const LawConstants> laws, const NodeView& view,
                      std::span<Mat2> out);

}  // namespace gouge
