#include "gouge/element/cst.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

#include "gouge/core/error.hpp"
#include "gouge/core/ordered_sum.hpp"
#include "gouge/element/colouring.hpp"
#include "gouge/material/constitutive.hpp"

namespace gouge {

namespace {

// The local mesh of body b, if it fits a CstSet::GrainMesh: 3-node elements only, at most
// max_grain_nodes nodes and max_grain_elements elements. The key is the node count, then the
// elements.
bool local_mesh(const Mesh& mesh, const Body& b, std::vector<std::uint8_t>& key) {
  key.clear();
  const Index elements = b.tri3_end - b.tri3_begin;
  if (elements == 0 || elements > CstSet::max_grain_elements || b.tri6_begin != b.tri6_end ||
      b.node_count() > CstSet::max_grain_nodes)
    return false;
  key.push_back(static_cast<std::uint8_t>(b.node_count()));
  for (Index e = b.tri3_begin; e < b.tri3_end; ++e) {
    for (Index v : mesh.tri3[e]) {
      if (v < b.node_begin || v >= b.node_end) return false;
      key.push_back(static_cast<std::uint8_t>(v - b.node_begin));
    }
  }
  return true;
}

// The corners on each local node of body b, in the colour order of the node gather
// (build_node_gather: a node's slots sorted by their elements' colours, all different).
void colour_schedule(const Body& b, std::span<const std::uint8_t> key, std::span<const std::uint8_t> colour,
                     std::vector<std::uint16_t>& begin, std::vector<std::uint8_t>& entry) {
  const std::size_t nodes = key[0], elements = (key.size() - 1) / 3;
  std::vector<std::vector<std::uint8_t>> on(nodes);
  for (std::size_t e = 0; e < elements; ++e) {
    for (std::size_t c = 0; c < 3; ++c)
      on[key[1 + 3 * e + c]].push_back(static_cast<std::uint8_t>(3 * e + c));
  }
  begin.assign(1, 0);
  entry.clear();
  for (auto& list : on) {
    std::sort(list.begin(), list.end(), [&](std::uint8_t p, std::uint8_t q) {
      return colour[b.tri3_begin + p / 3] < colour[b.tri3_begin + q / 3];
    });
    entry.insert(entry.end(), list.begin(), list.end());
    begin.push_back(static_cast<std::uint16_t>(entry.size()));
  }
}

// The grain blocks of s: the bodies of the most repeated local mesh (at least one block's worth)
// whose colour schedule is that of the first of them, four per block in body order, by law.
void build_grains(const Mesh& mesh, std::span<const Index> body_law, std::span<const std::uint8_t> colour,
                  CstSet& s) {
  // The distinct local meshes and how many bodies have each (a few kinds of bodies).
  std::vector<std::vector<std::uint8_t>> keys;
  std::vector<std::size_t> count;
  std::vector<std::uint8_t> key;
  for (const Body& b : mesh.bodies) {
    if (!local_mesh(mesh, b, key)) continue;
    std::size_t k = 0;
    while (k < keys.size() && keys[k] != key) ++k;
    if (k == keys.size()) {
      keys.push_back(key);
      count.push_back(0);
    }
    ++count[k];
  }
  const std::vector<std::uint8_t>* best = nullptr;
  std::size_t best_count = CstSet::grain_lanes - 1;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (count[k] > best_count) {
      best = &keys[k];
      best_count = count[k];
    }
  }
  const std::size_t n = s.size();
  std::vector<unsigned> position(n);  // kernel index of each mesh element
  for (std::size_t i = 0; i < n; ++i) position[s.element[i]] = static_cast<unsigned>(i);
  std::vector<char> in_grain(n, 0);
  std::vector<char> grain_node(mesh.node_count(), 0);
  if (best != nullptr) {
    const std::vector<std::uint8_t> grain_key = *best;
    const std::size_t elements = (grain_key.size() - 1) / 3;
    std::vector<std::uint16_t> begin;
    std::vector<std::uint8_t> entry;
    std::map<Index, std::vector<Index>> by_law;  // grain bodies by law, in body order
    for (Index bi = 0; bi < mesh.bodies.size(); ++bi) {
      const Body& b = mesh.bodies[bi];
      if (!local_mesh(mesh, b, key) || key != grain_key) continue;
      colour_schedule(b, key, colour, begin, entry);
      if (s.grain.node_begin.empty()) {
        s.grain.node_begin = begin;
        s.grain.entry = entry;
        for (std::size_t e = 0; e < elements; ++e)
          s.grain.element.push_back({key[1 + 3 * e], key[2 + 3 * e], key[3 + 3 * e]});
      } else if (begin != s.grain.node_begin || entry != s.grain.entry) {
        continue;  // other colours: the general way
      }
      by_law[body_law[bi]].push_back(bi);
    }
    for (const auto& [law, list] : by_law) {
      s.grain_laws.push_back(law);
      for (std::size_t first = 0; first < list.size(); first += CstSet::grain_lanes) {
        CstSet::GrainBlock block{};
        block.law = law;
        block.lanes = static_cast<unsigned>(std::min(CstSet::grain_lanes, list.size() - first));
        const std::size_t q = s.grain_blocks.size();
        s.grain_gi.resize((q + 1) * elements * 4 * CstSet::grain_lanes);
        for (std::size_t l = 0; l < CstSet::grain_lanes; ++l) {
          const Body& b = mesh.bodies[list[first + std::min<std::size_t>(l, block.lanes - 1)]];
          block.base[l] = b.node_begin;
          for (std::size_t e = 0; e < elements; ++e) {
            const unsigned i = position[b.tri3_begin + e];
            const double gi[4] = {s.gi_xx[i], s.gi_xy[i], s.gi_yx[i], s.gi_yy[i]};
            for (std::size_t c = 0; c < 4; ++c)
              s.grain_gi[((q * elements + e) * 4 + c) * CstSet::grain_lanes + l] = gi[c];
            if (l < block.lanes) in_grain[i] = 1;
          }
          if (l < block.lanes) {
            for (Index v = b.node_begin; v < b.node_end; ++v) grain_node[v] = 1;
          }
        }
        s.grain_blocks.push_back(block);
      }
    }
  }
  // The other elements, in runs inside the batches, and the gather of their nodes.
  for (const ElementBatch& batch : s.batches) {
    for (unsigned i = batch.begin; i < batch.end;) {
      if (in_grain[i]) {
        ++i;
        continue;
      }
      ElementBatch run = batch;
      run.begin = i;
      while (i < batch.end && !in_grain[i]) ++i;
      run.end = i;
      s.rest.push_back(run);
    }
  }
  const NodeGather& all = s.gather;
  NodeGather& rest = s.rest_gather;
  rest.begin.push_back(0);
  for (std::size_t k = 0; k < all.node.size(); ++k) {
    if (grain_node[all.node[k]]) continue;
    rest.node.push_back(all.node[k]);
    rest.slot.insert(rest.slot.end(), all.slot.begin() + all.begin[k], all.slot.begin() + all.begin[k + 1]);
    rest.begin.push_back(static_cast<Index>(rest.slot.size()));
  }
  rest.group_by_count();
}

}  // namespace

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
  build_grains(mesh, body_law, colour, s);
  return s;
}

namespace {

// The elastic Cauchy stress of a triangle from its edge vectors e1 = x1 - x0, e2 = x2 - x0 and
// G0^-1; T a double or a vector of doubles (one element per lane, the same operations).
template <StressLaw Law, class T>
[[gnu::always_inline]] inline void elastic_stress(T e1x, T e1y, T e2x, T e2y, T gxx, T gxy, T gyx, T gyy,
                                                  double mu, double lambda, T& sxx, T& sxy, T& syy) {
  // F = G G0^-1
  const T fxx = e1x * gxx + e2x * gyx;
  const T fxy = e1x * gxy + e2x * gyy;
  const T fyx = e1y * gxx + e2y * gyx;
  const T fyy = e1y * gxy + e2y * gyy;
  const T j = fxx * fyy - fxy * fyx;
  const T bxx = fxx * fxx + fxy * fxy;
  const T bxy = fxx * fyx + fxy * fyy;
  const T byy = fyx * fyx + fyy * fyy;
  const T m = mu / j;
  const T g = volumetric_stress<Law>(lambda, j);
  sxx = m * (bxx - 1.0) + g;
  sxy = m * bxy;
  syy = m * (byy - 1.0) + g;
}

// f_i = (t/2) sigma n_jk, n_jk = (y_k - y_j, x_j - x_k):
// n12 = (e2y - e1y, e1x - e2x), n20 = (-e2y, e2x), n01 = (e1y, -e1x).
template <class T>
[[gnu::always_inline]] inline void nodal_forces(T e1x, T e1y, T e2x, T e2y, T sxx, T sxy, T syy,
                                                double half_t, T& f0x, T& f0y, T& f1x, T& f1y, T& f2x,
                                                T& f2y) {
  const T n12x = e2y - e1y, n12y = e1x - e2x;
  f0x = half_t * (sxx * n12x + sxy * n12y);
  f0y = half_t * (sxy * n12x + syy * n12y);
  f1x = half_t * (-sxx * e2y + sxy * e2x);
  f1y = half_t * (-sxy * e2y + syy * e2x);
  f2x = half_t * (sxx * e1y - sxy * e1x);
  f2y = half_t * (sxy * e1y - syy * e1x);
}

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
  double sxx, sxy, syy;
  elastic_stress<Law>(e1x, e1y, e2x, e2y, p.gxx[i], p.gxy[i], p.gyx[i], p.gyy[i], mu, lambda, sxx, sxy, syy);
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
  nodal_forces(e1x, e1y, e2x, e2y, sxx, sxy, syy, half_t, p.f0x[i], p.f0y[i], p.f1x[i], p.f1y[i], p.f2x[i],
               p.f2y[i]);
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

// Grain blocks (CstSet::GrainMesh): four grains in the lanes of one 4-wide vector (GCC/Clang
// vector extension; AVX2 with -march=x86-64-v3), each element's forces by the arithmetic of
// cst_element lane by lane, then each node's sum from its force before in the gather's order.
using v4d = double __attribute__((vector_size(32)));
static_assert(CstSet::grain_lanes == 4);

[[gnu::always_inline]] inline v4d lanes_at(const double* x, const std::array<Index, 4>& base, Index k) {
  return v4d{x[base[0] + k], x[base[1] + k], x[base[2] + k], x[base[3] + k]};
}

template <StressLaw Law>
void grain_block(const CstSet& s, std::size_t q, double mu, double lambda, double half_t, const double* x,
                 const double* y, double* fx, double* fy) {
  const CstSet::GrainMesh& g = s.grain;
  const CstSet::GrainBlock& b = s.grain_blocks[q];
  const std::size_t elements = g.element.size();
  const double* gi = s.grain_gi.data() + q * elements * 4 * CstSet::grain_lanes;
  v4d f[2 * 3 * CstSet::max_grain_elements];  // x and y of corner c of element e at 2 (3 e + c) and + 1
  for (std::size_t e = 0; e < elements; ++e) {
    const auto [a, bb, d] = g.element[e];
    const v4d x0 = lanes_at(x, b.base, a), y0 = lanes_at(y, b.base, a);
    const v4d e1x = lanes_at(x, b.base, bb) - x0, e1y = lanes_at(y, b.base, bb) - y0;
    const v4d e2x = lanes_at(x, b.base, d) - x0, e2y = lanes_at(y, b.base, d) - y0;
    const double* ge = gi + e * 4 * CstSet::grain_lanes;
    v4d gxx, gxy, gyx, gyy;
    std::memcpy(&gxx, ge, sizeof gxx);
    std::memcpy(&gxy, ge + CstSet::grain_lanes, sizeof gxy);
    std::memcpy(&gyx, ge + 2 * CstSet::grain_lanes, sizeof gyx);
    std::memcpy(&gyy, ge + 3 * CstSet::grain_lanes, sizeof gyy);
    v4d sxx, sxy, syy;
    elastic_stress<Law>(e1x, e1y, e2x, e2y, gxx, gxy, gyx, gyy, mu, lambda, sxx, sxy, syy);
    v4d* fe = f + 6 * e;
    nodal_forces(e1x, e1y, e2x, e2y, sxx, sxy, syy, half_t, fe[0], fe[1], fe[2], fe[3], fe[4], fe[5]);
  }
  const std::size_t nodes = g.nodes();
  for (std::size_t k = 0; k < nodes; ++k) {
    const Index local = static_cast<Index>(k);
    v4d sx = lanes_at(fx, b.base, local), sy = lanes_at(fy, b.base, local);
    for (std::uint16_t j = g.node_begin[k]; j < g.node_begin[k + 1]; ++j) {
      const std::size_t c = 2 * static_cast<std::size_t>(g.entry[j]);
      sx += f[c];
      sy += f[c + 1];
    }
    for (unsigned l = 0; l < b.lanes; ++l) {
      fx[b.base[l] + local] = sx[l];
      fy[b.base[l] + local] = sy[l];
    }
  }
}

}  // namespace

CstSplit split_cst_set(const CstSet& s, std::span<const std::uint8_t> node_owner, int threads) {
  CstSplit split;
  std::vector<std::uint8_t> owner(s.grain_blocks.size(), 0);
  std::vector<Index> nodes;
  const Index per = static_cast<Index>(s.grain.nodes());
  for (std::size_t q = 0; q < s.grain_blocks.size(); ++q) {
    const CstSet::GrainBlock& b = s.grain_blocks[q];
    nodes.clear();
    for (unsigned l = 0; l < b.lanes; ++l) {
      for (Index k = 0; k < per; ++k) nodes.push_back(b.base[l] + k);
    }
    owner[q] = majority_owner(nodes, node_owner, threads);
  }
  split.grain_blocks = runs_by_owner(owner, threads);
  split.gather = s.gather.split_by_owner(node_owner, threads);
  split.rest_gather = s.rest_gather.split_by_owner(node_owner, threads);
  return split;
}

double add_cst_forces(const CstSet& s, std::span<const LawConstants> laws, double thickness,
                      const NodeView& view, const CstSplit* split) {
  if (s.size() == 0) return 0.0;
  double power = 0.0;
  bool grains = !s.grain_blocks.empty();
  for (unsigned law : s.grain_laws) grains = grains && !(laws[law].eta > 0.0);
  // The element ranges into slots and the nodes to gather: all of them, or those beside the grains.
  const std::vector<ElementBatch>& ranges = grains ? s.rest : s.batches;
  const NodeGather& gather =
      split ? (grains ? split->rest_gather : split->gather) : (grains ? s.rest_gather : s.gather);
  const std::size_t nr = ranges.size();
  const std::size_t nq = grains ? s.grain_blocks.size() : 0;
  const double half_t = 0.5 * thickness;
#pragma omp parallel reduction(+ : power) if (s.size() >= s.parallel_threshold)
  {
    for (std::size_t k = 0; k < nr; ++k) {
      const ElementBatch& batch = ranges[k];
      const LawConstants& c = laws[batch.law];
      power += c.eta > 0.0 ? cst_batch_law<true>(s, batch, c, thickness, view)
                           : cst_batch_law<false>(s, batch, c, thickness, view);
    }
    // The grains' nodes take no slot: no other element writes them. Each thread's blocks, or an
    // equal share of them.
    auto grain = [&](std::size_t q) {
      const LawConstants& c = laws[s.grain_blocks[q].law];
      switch (c.law) {
        case StressLaw::munjiza:
          grain_block<StressLaw::munjiza>(s, q, c.mu, c.lambda, half_t, view.x, view.y, view.fx, view.fy);
          break;
        case StressLaw::y_compat:
          grain_block<StressLaw::y_compat>(s, q, c.mu, c.lambda, half_t, view.x, view.y, view.fx, view.fy);
          break;
        case StressLaw::neo_hookean:
          grain_block<StressLaw::neo_hookean>(s, q, c.mu, c.lambda, half_t, view.x, view.y, view.fx, view.fy);
          break;
      }
    };
    for_my_items(split ? &split->grain_blocks : nullptr, 1, 0, nq, grain);
    // Every slot is written: add them to the nodes.
#pragma omp barrier
    gather.add(s.force_x.data(), s.force_y.data(), view.fx, view.fy);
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
