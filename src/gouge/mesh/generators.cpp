#include "gouge/mesh/generators.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "gouge/core/error.hpp"
#include "gouge/core/rng.hpp"

namespace gouge {

namespace {

// Largest node count a generator produces (Index is 32-bit; stay far below its range).
constexpr long long max_nodes = 100'000'000;

void check_positive_length(const char* where, const char* name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    fail("{}: {} = {}: must be a finite length > 0 m", where, name, value);
  }
}

void check_divisions(const char* where, const char* name, int value) {
  if (value < 1 || value > 100'000)
    fail("{}: {} = {}: must be an integer in [1, 100000]", where, name, value);
}

// How the mid-side nodes of a composite structured mesh are placed.
enum class Midside {
  mapped,  // at the image of the parameter midpoint (nodes on curved grid lines stay on them)
  chord,   // at the midpoint of the straight edge between the two corners
};

// A structured mesh of the image of the unit square under `map` (orientation preserving), on
// nx x ny cells; order 1 gives 3-node triangles, order 2 composite 6-node triangles. The four
// sides are named side_names = {xi = 0, xi = 1, eta = 0, eta = 1}.
struct GridSpec {
  const char* where;
  int nx, ny;
  std::function<Vec2(double xi, double eta)> map;
  Midside midside;
  std::array<const char*, 4> side_names;
};

BodyMesh structured_grid(const GridSpec& g, int order) {
  const long long nodes_ll =
      (static_cast<long long>(order) * g.nx + 1) * (static_cast<long long>(order) * g.ny + 1);
  if (nodes_ll > max_nodes) {
    fail("{}: nx = {}, ny = {} give {} nodes; at most {} are allowed", g.where, g.nx, g.ny, nodes_ll,
         max_nodes);
  }
  const int NX = order * g.nx, NY = order * g.ny;  // fine grid: (NX + 1) x (NY + 1) nodes
  auto id = [NX](int I, int J) { return static_cast<Index>(J * (NX + 1) + I); };
  auto diagonal_up = [](int i, int j) { return (i + j) % 2 == 0; };  // lower-left to upper-right

  BodyMesh m;
  m.nodes.resize(static_cast<std::size_t>(nodes_ll));
  for (int J = 0; J <= NY; ++J) {
    for (int I = 0; I <= NX; ++I) {
      const bool corner = I % order == 0 && J % order == 0;
      if (corner || g.midside == Midside::mapped) {
        m.nodes[id(I, J)] = g.map(static_cast<double>(I) / NX, static_cast<double>(J) / NY);
      }
    }
  }
  if (order == 2 && g.midside == Midside::chord) {
    for (int J = 0; J <= NY; ++J) {
      for (int I = 0; I <= NX; ++I) {
        const bool odd_i = I % 2 == 1, odd_j = J % 2 == 1;
        if (!odd_i && !odd_j) continue;
        Vec2 a, b;
        if (odd_i && !odd_j) {
          a = m.nodes[id(I - 1, J)];
          b = m.nodes[id(I + 1, J)];
        } else if (!odd_i && odd_j) {
          a = m.nodes[id(I, J - 1)];
          b = m.nodes[id(I, J + 1)];
        } else if (diagonal_up(I / 2, J / 2)) {
          a = m.nodes[id(I - 1, J - 1)];
          b = m.nodes[id(I + 1, J + 1)];
        } else {
          a = m.nodes[id(I + 1, J - 1)];
          b = m.nodes[id(I - 1, J + 1)];
        }
        m.nodes[id(I, J)] = 0.5 * (a + b);
      }
    }
  }

  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int I = order * i, J = order * j, s = order;
      const Index bl = id(I, J), br = id(I + s, J), tr = id(I + s, J + s), tl = id(I, J + s);
      if (order == 1) {
        if (diagonal_up(i, j)) {
          m.tri3.push_back({bl, br, tr});
          m.tri3.push_back({bl, tr, tl});
        } else {
          m.tri3.push_back({bl, br, tl});
          m.tri3.push_back({br, tr, tl});
        }
      } else {
        const Index b = id(I + 1, J), r = id(I + 2, J + 1), t = id(I + 1, J + 2), l = id(I, J + 1);
        const Index c = id(I + 1, J + 1);
        if (diagonal_up(i, j)) {
          m.tri6.push_back({bl, br, tr, b, r, c});
          m.tri6.push_back({bl, tr, tl, c, t, l});
        } else {
          m.tri6.push_back({bl, br, tl, b, c, l});
          m.tri6.push_back({br, tr, tl, r, t, c});
        }
      }
    }
  }

  // Sides: nodes in increasing parameter order; edges with the body on their left.
  auto& left_nodes = m.node_sets[g.side_names[0]];
  auto& right_nodes = m.node_sets[g.side_names[1]];
  auto& bottom_nodes = m.node_sets[g.side_names[2]];
  auto& top_nodes = m.node_sets[g.side_names[3]];
  for (int J = 0; J <= NY; ++J) {
    left_nodes.push_back(id(0, J));
    right_nodes.push_back(id(NX, J));
  }
  for (int I = 0; I <= NX; ++I) {
    bottom_nodes.push_back(id(I, 0));
    top_nodes.push_back(id(I, NY));
  }
  auto& left_edges = m.edge_sets[g.side_names[0]];
  auto& right_edges = m.edge_sets[g.side_names[1]];
  auto& bottom_edges = m.edge_sets[g.side_names[2]];
  auto& top_edges = m.edge_sets[g.side_names[3]];
  for (int J = 0; J < NY; ++J) {
    left_edges.push_back({id(0, J + 1), id(0, J)});
    right_edges.push_back({id(NX, J), id(NX, J + 1)});
  }
  for (int I = 0; I < NX; ++I) {
    bottom_edges.push_back({id(I, 0), id(I + 1, 0)});
    top_edges.push_back({id(I + 1, NY), id(I, NY)});
  }
  auto& all = m.node_sets["all"];
  all.resize(m.nodes.size());
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = static_cast<Index>(n);
  return m;
}

GridSpec rectangle_spec(const char* where, double width, double height, int nx, int ny) {
  check_positive_length(where, "width", width);
  check_positive_length(where, "height", height);
  check_divisions(where, "nx", nx);
  check_divisions(where, "ny", ny);
  return {where,
          nx,
          ny,
          [width, height](double xi, double eta) {
            return Vec2{width * xi, height * eta};
          },
          Midside::mapped,
          {"left", "right", "bottom", "top"}};
}

GridSpec quarter_annulus_spec(const char* where, double r_inner, double r_outer, int n_radial, int n_hoop) {
  check_positive_length(where, "r_inner", r_inner);
  check_positive_length(where, "r_outer", r_outer);
  if (!(r_outer > r_inner)) {
    fail("{}: r_outer = {} m: must be greater than r_inner = {} m", where, r_outer, r_inner);
  }
  check_divisions(where, "n_radial", n_radial);
  check_divisions(where, "n_hoop", n_hoop);
  auto map = [r_inner, r_outer](double xi, double eta) {
    const double r = xi == 1.0 ? r_outer : r_inner + (r_outer - r_inner) * xi;
    if (eta == 0.0) return Vec2{r, 0.0};
    if (eta == 1.0) return Vec2{0.0, r};
    const double theta = 0.5 * std::numbers::pi * eta;
    return Vec2{r * std::cos(theta), r * std::sin(theta)};
  };
  return {where, n_radial, n_hoop, map, Midside::mapped, {"inner", "outer", "x_axis", "y_axis"}};
}

BodyMesh cook_membrane(const char* where, int n, int order) {
  check_divisions(where, "n", n);
  constexpr Vec2 p0{0.0, 0.0}, p1{48.0, 44.0}, p2{48.0, 60.0}, p3{0.0, 44.0};
  auto map = [](double xi, double eta) {
    return (1.0 - xi) * (1.0 - eta) * p0 + xi * (1.0 - eta) * p1 + xi * eta * p2 + (1.0 - xi) * eta * p3;
  };
  BodyMesh m = structured_grid({where, n, n, map, Midside::chord, {"left", "right", "bottom", "top"}}, order);
  m.node_sets["tip"] = {static_cast<Index>(m.nodes.size() - 1)};
  return m;
}

}  // namespace

BodyMesh rectangle_tri3(double width, double height, int nx, int ny) {
  return structured_grid(rectangle_spec("rectangle_tri3", width, height, nx, ny), 1);
}

BodyMesh rectangle_tri6(double width, double height, int nx, int ny) {
  return structured_grid(rectangle_spec("rectangle_tri6", width, height, nx, ny), 2);
}

BodyMesh quarter_annulus_tri3(double r_inner, double r_outer, int n_radial, int n_hoop) {
  return structured_grid(quarter_annulus_spec("quarter_annulus_tri3", r_inner, r_outer, n_radial, n_hoop), 1);
}

BodyMesh quarter_annulus_tri6(double r_inner, double r_outer, int n_radial, int n_hoop) {
  return structured_grid(quarter_annulus_spec("quarter_annulus_tri6", r_inner, r_outer, n_radial, n_hoop), 2);
}

BodyMesh cook_membrane_tri3(int n) {
  return cook_membrane("cook_membrane_tri3", n, 1);
}

BodyMesh cook_membrane_tri6(int n) {
  return cook_membrane("cook_membrane_tri6", n, 2);
}

BodyMesh grain_12gon(double diameter) {
  check_positive_length("grain_12gon", "diameter", diameter);
  const double R = 0.5 * diameter;
  const double rho = 0.5 * R;  // inner-ring radius: see generators.hpp
  BodyMesh m;
  m.nodes.reserve(19);
  m.nodes.push_back({0.0, 0.0});
  // Exact values at the multiples of 30 degrees, so the mesh is symmetric to round-off.
  const double c30 = 0.5 * std::numbers::sqrt3, s30 = 0.5;
  const std::array<Vec2, 12> unit = {{{1.0, 0.0},
                                      {c30, s30},
                                      {s30, c30},
                                      {0.0, 1.0},
                                      {-s30, c30},
                                      {-c30, s30},
                                      {-1.0, 0.0},
                                      {-c30, -s30},
                                      {-s30, -c30},
                                      {0.0, -1.0},
                                      {s30, -c30},
                                      {c30, -s30}}};
  for (int k = 0; k < 6; ++k) m.nodes.push_back(rho * unit[2 * k]);
  for (int j = 0; j < 12; ++j) m.nodes.push_back(R * unit[j]);
  auto inner = [](int k) { return static_cast<Index>(1 + k % 6); };
  auto outer = [](int j) { return static_cast<Index>(7 + j % 12); };
  for (int k = 0; k < 6; ++k) m.tri3.push_back({0, inner(k), inner(k + 1)});
  for (int k = 0; k < 6; ++k) {
    m.tri3.push_back({inner(k), outer(2 * k), outer(2 * k + 1)});
    m.tri3.push_back({inner(k), outer(2 * k + 1), inner(k + 1)});
    m.tri3.push_back({inner(k + 1), outer(2 * k + 1), outer(2 * k + 2)});
  }
  auto& all = m.node_sets["all"];
  for (Index n = 0; n < 19; ++n) all.push_back(n);
  auto& boundary = m.edge_sets["boundary"];
  for (int j = 0; j < 12; ++j) boundary.push_back({outer(j), outer(j + 1)});
  return m;
}

BodyMesh perturb(BodyMesh m, double amplitude_fraction, std::uint64_t seed) {
  if (!(amplitude_fraction >= 0.0 && amplitude_fraction <= 0.5)) {
    fail("perturb: amplitude_fraction = {}: must be in [0, 0.5]", amplitude_fraction);
  }
  const std::size_t n = m.nodes.size();
  for (const Tri3& t : m.tri3) {
    for (Index v : t) {
      if (v >= n) fail("perturb: a 3-node element names node {}, but the mesh has {} nodes", v, n);
    }
  }
  for (const Tri6& t : m.tri6) {
    for (Index v : t) {
      if (v >= n) fail("perturb: a composite element names node {}, but the mesh has {} nodes", v, n);
    }
  }

  // Linear triangles (3-node elements and composite sub-triangles) and their reference areas.
  std::vector<Tri3> tris = m.tri3;
  for (const Tri6& t : m.tri6) {
    for (const auto& s : composite_sub_triangles) tris.push_back({t[s[0]], t[s[1]], t[s[2]]});
  }
  std::vector<double> area0(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    area0[i] = signed_area(m.nodes[tris[i][0]], m.nodes[tris[i][1]], m.nodes[tris[i][2]]);
  }

  // Boundary nodes: ends of edges used by one linear triangle.
  std::vector<std::pair<Index, Index>> edges;
  edges.reserve(3 * tris.size());
  for (const Tri3& t : tris) {
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<char> fixed(n, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) fixed[edges[i].first] = fixed[edges[i].second] = 1;
    i = j;
  }

  // Mid-side nodes follow their edges; they never move on their own.
  struct MidSide {
    Index node, a, b;
  };
  std::vector<MidSide> mids;
  std::vector<std::vector<Index>> mids_of(n);  // corner node -> indices into mids
  std::vector<double> scale(
      n, std::numeric_limits<double>::infinity());  // shortest corner-to-corner edge at a node
  auto add_corner_edge = [&](Index a, Index b) {
    const double len = norm(m.nodes[b] - m.nodes[a]);
    scale[a] = std::min(scale[a], len);
    scale[b] = std::min(scale[b], len);
  };
  for (const Tri3& t : m.tri3) {
    for (int k = 0; k < 3; ++k) add_corner_edge(t[k], t[(k + 1) % 3]);
  }
  for (const Tri6& t : m.tri6) {
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3], mid = t[3 + k];
      add_corner_edge(a, b);
      fixed[mid] = 1;
      if (fixed[a] && fixed[b]) continue;  // a boundary edge, or one between two fixed nodes
      mids_of[a].push_back(static_cast<Index>(mids.size()));
      mids_of[b].push_back(static_cast<Index>(mids.size()));
      mids.push_back({mid, a, b});
    }
  }
  std::vector<std::vector<Index>> tris_of(n);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    for (Index v : tris[i]) tris_of[v].push_back(static_cast<Index>(i));
  }

  Rng rng(seed);
  std::vector<Index> touched;
  std::vector<Vec2> saved;
  for (Index v = 0; v < n; ++v) {
    const double radius = amplitude_fraction * scale[v] * std::sqrt(rng.uniform());
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    if (fixed[v] || !(radius > 0.0 && std::isfinite(radius))) continue;
    const Vec2 home = m.nodes[v];
    saved.clear();
    for (Index k : mids_of[v]) saved.push_back(m.nodes[mids[k].node]);
    const Vec2 step{radius * std::cos(angle), radius * std::sin(angle)};
    bool accepted = false;
    for (int attempt = 0; attempt < 4 && !accepted; ++attempt) {
      m.nodes[v] = home + std::ldexp(1.0, -attempt) * step;
      touched.assign(tris_of[v].begin(), tris_of[v].end());
      for (Index k : mids_of[v]) {
        const MidSide& e = mids[k];
        m.nodes[e.node] = 0.5 * (m.nodes[e.a] + m.nodes[e.b]);
        touched.insert(touched.end(), tris_of[e.node].begin(), tris_of[e.node].end());
      }
      accepted = std::all_of(touched.begin(), touched.end(), [&](Index i) {
        const Tri3& t = tris[i];
        return signed_area(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]) >= 0.2 * area0[i];
      });
    }
    if (!accepted) {
      m.nodes[v] = home;
      for (std::size_t k = 0; k < saved.size(); ++k) m.nodes[mids[mids_of[v][k]].node] = saved[k];
    }
  }
  return m;
}

}  // namespace gouge
