#include "gouge/mesh/curve_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "gouge/core/error.hpp"

namespace gouge {

std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits) {
  if (bits < 1 || bits > 31) fail("hilbert_index: bits = {}: must be in [1, 31]", bits);
  const std::uint64_t n = std::uint64_t{1} << bits;
  if (x >= n || y >= n) fail("hilbert_index: cell ({}, {}) is outside the {} x {} grid", x, y, n, n);
  std::uint64_t d = 0;
  std::uint64_t px = x, py = y;
  // From the largest quadrant down: which quadrant the cell is in adds that many quadrants' cells,
  // then the cell is mapped into the quadrant's own frame (rotated or reflected so that the curve
  // through it runs as the curve through the whole grid does).
  for (std::uint64_t s = n / 2; s > 0; s /= 2) {
    const std::uint64_t rx = (px & s) != 0 ? 1 : 0, ry = (py & s) != 0 ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        px = n - 1 - px;
        py = n - 1 - py;
      }
      std::swap(px, py);
    }
  }
  return d;
}

std::vector<Index> hilbert_order(const std::vector<Vec2>& points) {
  if (points.size() > std::numeric_limits<Index>::max())
    fail("hilbert_order: {} points exceed the 32-bit index range", points.size());
  std::vector<Index> order(points.size());
  std::iota(order.begin(), order.end(), Index{0});
  if (points.empty()) return order;
  double x_min = points[0].x, x_max = points[0].x, y_min = points[0].y, y_max = points[0].y;
  for (const Vec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail("hilbert_order: a point is not finite");
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  constexpr int bits = 16;
  constexpr double cells = double(1u << bits);
  const double side = std::max(x_max - x_min, y_max - y_min);
  const double scale = side > 0.0 ? cells / side : 0.0;
  std::vector<std::uint64_t> key(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    auto cell = [&](double v, double lo) {
      return static_cast<std::uint32_t>(std::clamp((v - lo) * scale, 0.0, cells - 1.0));
    };
    key[k] = hilbert_index(cell(points[k].x, x_min), cell(points[k].y, y_min), bits);
  }
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[a] < key[b]; });
  return order;
}

namespace {

template <class Element>
std::vector<Element> elements_along_curve(const std::vector<Element>& elements,
                                          const std::vector<Vec2>& nodes) {
  std::vector<Vec2> centroid(elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) {
    // The corners (the first three nodes of a 6-node element).
    Vec2 c{0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      if (elements[e][k] >= nodes.size())
        fail("order_along_curve: element {} names node {} of {}", e, elements[e][k], nodes.size());
      c = c + nodes[elements[e][k]];
    }
    centroid[e] = (1.0 / 3.0) * c;
  }
  std::vector<Element> out;
  out.reserve(elements.size());
  for (Index e : hilbert_order(centroid)) out.push_back(elements[e]);
  return out;
}

}  // namespace

void order_along_curve(BodyMesh& body, bool reverse) {
  if (body.nodes.size() >= std::numeric_limits<Index>::max())
    fail("order_along_curve: {} nodes exceed the 32-bit index range", body.nodes.size());
  body.tri3 = elements_along_curve(body.tri3, body.nodes);
  body.tri6 = elements_along_curve(body.tri6, body.nodes);
  if (reverse) {
    std::reverse(body.tri3.begin(), body.tri3.end());
    std::reverse(body.tri6.begin(), body.tri6.end());
  }

  // New number of each old node: in the order of first use by the elements, 3-node ones first.
  constexpr Index none = std::numeric_limits<Index>::max();
  std::vector<Index> renumber(body.nodes.size(), none);
  Index next = 0;
  auto use = [&](Index v) {
    if (v >= renumber.size()) fail("order_along_curve: an element names node {} of {}", v, renumber.size());
    if (renumber[v] == none) renumber[v] = next++;
  };
  for (const Tri3& t : body.tri3) {
    for (Index v : t) use(v);
  }
  for (const Tri6& t : body.tri6) {
    for (Index v : t) use(v);
  }
  for (Index v = 0; v < renumber.size(); ++v) use(v);

  std::vector<Vec2> nodes(body.nodes.size());
  for (std::size_t v = 0; v < body.nodes.size(); ++v) nodes[renumber[v]] = body.nodes[v];
  body.nodes = std::move(nodes);
  for (Tri3& t : body.tri3) {
    for (Index& v : t) v = renumber[v];
  }
  for (Tri6& t : body.tri6) {
    for (Index& v : t) v = renumber[v];
  }
  for (auto& [name, set] : body.node_sets) {
    for (Index& v : set) {
      if (v >= renumber.size())
        fail("order_along_curve: node set '{}' names node {} of {}", name, v, renumber.size());
      v = renumber[v];
    }
  }
  for (auto& [name, set] : body.edge_sets) {
    for (auto& e : set) {
      for (Index& v : e) {
        if (v >= renumber.size())
          fail("order_along_curve: edge set '{}' names node {} of {}", name, v, renumber.size());
        v = renumber[v];
      }
    }
  }
}

}  // namespace gouge
