#include "gouge/mesh/gmsh_polygon.hpp"

#include <gmsh.h>
#include <omp.h>
#include <stdlib.h>  // setenv, unsetenv (POSIX)
#include <unistd.h>  // environ

#include <algorithm>
#include <array>
#include <clocale>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gouge/core/error.hpp"

namespace gouge {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double infinity = std::numeric_limits<double>::infinity();

// The geometry of a checked polygon: per segment its end point, signed sweep (0 for a straight
// segment, positive counter-clockwise) and radius.
struct Geometry {
  std::vector<Vec2> end;
  std::vector<double> sweep;
  std::vector<double> radius;
  double scale = 0.0;  // diagonal of the bounding box of the vertices
};

// Point of segment i at fraction t in [0, 1] of its length.
Vec2 point_on(const ArcPolygon& p, const Geometry& g, std::size_t i, double t) {
  const auto& s = p.segments[i];
  if (!s.arc_center) return s.start + t * (g.end[i] - s.start);
  const Vec2 c = *s.arc_center;
  const Vec2 d = s.start - c;
  const double angle = std::atan2(d.y, d.x) + t * g.sweep[i];
  return c + g.radius[i] * Vec2{std::cos(angle), std::sin(angle)};
}

// Whether closed segments [p1, q1] and [p2, q2] share a point.
bool segments_meet(Vec2 p1, Vec2 q1, Vec2 p2, Vec2 q2) {
  const double d1 = cross(q1 - p1, p2 - p1), d2 = cross(q1 - p1, q2 - p1);
  const double d3 = cross(q2 - p2, p1 - p2), d4 = cross(q2 - p2, q1 - p2);
  if (d1 == 0.0 && d2 == 0.0) {  // collinear: do the projections overlap?
    const Vec2 u = q1 - p1;
    const double len2 = dot(u, u);
    if (len2 == 0.0) return false;
    const double t0 = dot(p2 - p1, u) / len2, t1 = dot(q2 - p1, u) / len2;
    return std::max(t0, t1) >= 0.0 && std::min(t0, t1) <= 1.0;
  }
  return ((d1 <= 0.0 && d2 >= 0.0) || (d1 >= 0.0 && d2 <= 0.0)) &&
         ((d3 <= 0.0 && d4 >= 0.0) || (d3 >= 0.0 && d4 <= 0.0));
}

// Fails if two segments that are not neighbours meet, or two neighbours meet away from their
// shared vertex. Arcs are sampled as polylines of at most 10-degree chords.
void check_simple(const ArcPolygon& p, const Geometry& g, const char* where) {
  struct Chord {
    Vec2 a, b;
    std::size_t segment;
    double xmin, xmax;
  };
  std::vector<Chord> chords;
  const std::size_t n = p.segments.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int pieces = p.segments[i].arc_center
                           ? std::max(4, static_cast<int>(std::ceil(std::abs(g.sweep[i]) / (two_pi / 36.0))))
                           : 1;
    for (int k = 0; k < pieces; ++k) {
      const Vec2 a = k == 0 ? p.segments[i].start : point_on(p, g, i, static_cast<double>(k) / pieces);
      const Vec2 b = k + 1 == pieces ? g.end[i] : point_on(p, g, i, static_cast<double>(k + 1) / pieces);
      chords.push_back({a, b, i, std::min(a.x, b.x), std::max(a.x, b.x)});
    }
  }
  const std::size_t m = chords.size();
  std::vector<std::size_t> order(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return chords[a].xmin < chords[b].xmin; });
  for (std::size_t oi = 0; oi < m; ++oi) {
    const Chord& c1 = chords[order[oi]];
    for (std::size_t oj = oi + 1; oj < m && chords[order[oj]].xmin <= c1.xmax; ++oj) {
      const std::size_t k1 = std::min(order[oi], order[oj]), k2 = std::max(order[oi], order[oj]);
      if (k2 - k1 == 1 || (k1 == 0 && k2 == m - 1)) continue;  // consecutive chords share a vertex
      const Chord& a = chords[k1];
      const Chord& b = chords[k2];
      if (segments_meet(a.a, a.b, b.a, b.b)) {
        fail(
            "{}: segments[{}] and segments[{}] cross or touch near ({:.6g}, {:.6g}); the boundary must be a "
            "simple closed curve",
            where, a.segment, b.segment, 0.5 * (a.a.x + a.b.x), 0.5 * (a.a.y + a.b.y));
      }
    }
  }
}

Geometry check_polygon(const ArcPolygon& p, const char* where) {
  const std::size_t n = p.segments.size();
  bool any_arc = false;
  for (const auto& s : p.segments) any_arc = any_arc || s.arc_center.has_value();
  if (n < 2 || (n < 3 && !any_arc)) {
    fail("{}: the polygon has {} segments; it needs at least 3 (or 2 if one is an arc)", where, n);
  }
  Vec2 lo{infinity, infinity}, hi{-infinity, -infinity};
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = p.segments[i];
    if (!(std::isfinite(s.start.x) && std::isfinite(s.start.y))) {
      fail("{}: segments[{}].start = ({}, {}): coordinates must be finite", where, i, s.start.x, s.start.y);
    }
    if (s.arc_center && !(std::isfinite(s.arc_center->x) && std::isfinite(s.arc_center->y))) {
      fail("{}: segments[{}].arc_center = ({}, {}): coordinates must be finite", where, i, s.arc_center->x,
           s.arc_center->y);
    }
    if (!(std::isfinite(s.size) && s.size > 0.0)) {
      fail("{}: segments[{}].size = {}: must be a finite length > 0 m", where, i, s.size);
    }
    if (s.tag == "all" || s.tag == "embedded") {
      fail("{}: segments[{}].tag = '{}': the name is reserved for a node set the mesher makes", where, i,
           s.tag);
    }
    lo = {std::min(lo.x, s.start.x), std::min(lo.y, s.start.y)};
    hi = {std::max(hi.x, s.start.x), std::max(hi.y, s.start.y)};
  }
  Geometry g;
  g.scale = norm(hi - lo);
  g.end.resize(n);
  g.sweep.assign(n, 0.0);
  g.radius.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = p.segments[i];
    const Vec2 e = p.segments[(i + 1) % n].start;
    g.end[i] = e;
    if (!(norm(e - s.start) > 1e-12 * g.scale)) {
      fail("{}: segments[{}] has zero length (from ({:.6g}, {:.6g}) to ({:.6g}, {:.6g}))", where, i,
           s.start.x, s.start.y, e.x, e.y);
    }
    if (!s.arc_center) continue;
    const Vec2 c = *s.arc_center;
    const double r0 = norm(s.start - c), r1 = norm(e - c);
    if (!(r0 > 1e-12 * g.scale)) {
      fail("{}: segments[{}].arc_center = ({:.6g}, {:.6g}) is the start point: the radius must be > 0", where,
           i, c.x, c.y);
    }
    if (std::abs(r1 - r0) > 1e-9 * std::max(r0, r1)) {
      fail(
          "{}: segments[{}] is an arc about ({:.6g}, {:.6g}) but its start is {:.9g} m and its end {:.9g} m "
          "from the centre; they must be equal to 1e-9 relative",
          where, i, c.x, c.y, r0, r1);
    }
    const double a0 = std::atan2(s.start.y - c.y, s.start.x - c.x);
    const double a1 = std::atan2(e.y - c.y, e.x - c.x);
    double ccw = std::fmod(a1 - a0, two_pi);
    if (ccw < 0.0) ccw += two_pi;
    g.sweep[i] = s.clockwise ? -(two_pi - ccw) : ccw;
    g.radius[i] = 0.5 * (r0 + r1);
  }
  check_simple(p, g, where);
  return g;
}

double enclosed_area(const ArcPolygon& p, const Geometry& g) {
  double area = 0.0;
  for (std::size_t i = 0; i < p.segments.size(); ++i) {
    area += 0.5 * cross(p.segments[i].start, g.end[i]);
    if (p.segments[i].arc_center) {
      const double t = g.sweep[i], r = g.radius[i];
      area += 0.5 * r * r * (t - std::sin(t));
    }
  }
  return area;
}

// Whether q, a point off the boundary, lies inside the region: the winding number of the boundary
// about q. A straight segment turns the direction from q by the angle it subtends; an arc turns it
// by the angle its chord subtends, plus a full turn (in the arc's sense) when q lies in the
// circular segment between the chord and the arc, or by half a turn when q lies on the chord
// (tooth centres do).
bool inside(const ArcPolygon& p, const Geometry& g, Vec2 q) {
  double turn = 0.0;
  for (std::size_t i = 0; i < p.segments.size(); ++i) {
    const Vec2 a = p.segments[i].start, b = g.end[i];
    const double chord = std::atan2(cross(a - q, b - q), dot(a - q, b - q));
    const auto& c = p.segments[i].arc_center;
    if (!c) {
      turn += chord;
      continue;
    }
    const double sense = g.sweep[i] > 0.0 ? 1.0 : -1.0;
    const Vec2 e = b - a;
    const double side = cross(e, q - a);  // > 0: q left of the chord
    const double along = dot(q - a, e) / dot(e, e);
    if (std::abs(side) <= 1e-12 * g.scale * norm(e) && along > 0.0 && along < 1.0) {
      turn += sense * std::numbers::pi;
    } else {
      const bool arc_side =
          sense > 0.0 ? side < 0.0 : side > 0.0;  // counter-clockwise arcs lie right of the chord
      turn += chord + (arc_side && norm(q - *c) < g.radius[i] ? sense * two_pi : 0.0);
    }
  }
  return std::abs(turn) > std::numbers::pi;  // winding number +-1 (0 outside)
}

// Distance from q to the boundary.
double distance_to_boundary(const ArcPolygon& p, const Geometry& g, Vec2 q) {
  double d = infinity;
  for (std::size_t i = 0; i < p.segments.size(); ++i) {
    const Vec2 a = p.segments[i].start, b = g.end[i];
    d = std::min({d, norm(q - a), norm(q - b)});
    if (const auto& c = p.segments[i].arc_center) {
      // On the arc if the direction of q from the centre is within the sweep.
      const Vec2 u = a - *c, v = q - *c;
      double angle = std::atan2(cross(u, v), dot(u, v));  // from the start, in (-pi, pi]
      if (g.sweep[i] > 0.0 && angle < 0.0) angle += two_pi;
      if (g.sweep[i] < 0.0 && angle > 0.0) angle -= two_pi;
      if (std::abs(angle) <= std::abs(g.sweep[i])) d = std::min(d, std::abs(norm(v) - g.radius[i]));
    } else {
      const Vec2 e = b - a;
      const double t = dot(q - a, e) / dot(e, e);
      if (t > 0.0 && t < 1.0) d = std::min(d, std::abs(cross(e, q - a)) / norm(e));
    }
  }
  return d;
}

void check_options(const ArcPolygon& p, const Geometry& g, const GmshMeshOptions& o, const char* where) {
  if (o.algorithm != 1 && o.algorithm != 2 && o.algorithm != 5 && o.algorithm != 6) {
    fail(
        "{}: algorithm = {}: must be a Gmsh 2D algorithm: 1 (MeshAdapt), 2 (automatic), 5 (Delaunay) or 6 "
        "(Frontal-Delaunay)",
        where, o.algorithm);
  }
  for (std::size_t k = 0; k < o.embedded_points.size(); ++k) {
    const Vec2 q = o.embedded_points[k];
    if (!(std::isfinite(q.x) && std::isfinite(q.y))) {
      fail("{}: embedded_points[{}] = ({}, {}): coordinates must be finite", where, k, q.x, q.y);
    }
    const double d = distance_to_boundary(p, g, q);
    if (!(d > 1e-6 * g.scale)) {
      fail(
          "{}: embedded_points[{}] = ({:.6g}, {:.6g}) is {:.3g} m from the boundary; it must be farther than "
          "{:.3g} m (1e-6 of the polygon's size)",
          where, k, q.x, q.y, d, 1e-6 * g.scale);
    }
    if (!inside(p, g, q)) {
      fail("{}: embedded_points[{}] = ({:.6g}, {:.6g}) is outside the region", where, k, q.x, q.y);
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (!(norm(o.embedded_points[j] - q) > 1e-6 * g.scale)) {
        fail("{}: embedded_points[{}] and embedded_points[{}] coincide at ({:.6g}, {:.6g})", where, j, k, q.x,
             q.y);
      }
    }
  }
  std::set<std::string> tags;
  for (const auto& s : p.segments) tags.insert(s.tag);
  for (std::size_t f = 0; f < o.size_fields.size(); ++f) {
    const DistanceSizeField& d = o.size_fields[f];
    if (d.tags.empty())
      fail("{}: size_fields[{}].tags is empty: name the segments the field measures from", where, f);
    for (const auto& t : d.tags) {
      if (t.empty() || !tags.count(t)) {
        fail("{}: size_fields[{}].tags names '{}', which is not the tag of any segment", where, f, t);
      }
    }
    if (!(std::isfinite(d.size_min) && d.size_min > 0.0)) {
      fail("{}: size_fields[{}].size_min = {}: must be a finite length > 0 m", where, f, d.size_min);
    }
    if (!(std::isfinite(d.size_max) && d.size_max >= d.size_min)) {
      fail("{}: size_fields[{}].size_max = {}: must be finite and >= size_min = {} m", where, f, d.size_max,
           d.size_min);
    }
    if (!(std::isfinite(d.dist_min) && d.dist_min >= 0.0)) {
      fail("{}: size_fields[{}].dist_min = {}: must be a finite distance >= 0 m", where, f, d.dist_min);
    }
    if (!(std::isfinite(d.dist_max) && d.dist_max > d.dist_min)) {
      fail("{}: size_fields[{}].dist_max = {}: must be finite and > dist_min = {} m", where, f, d.dist_max,
           d.dist_min);
    }
  }
}

// What Gmsh 4.8 changes in the process and does not put back: the environment (it appends its
// directory to PATH and sets PYTHONPATH; newer Gmsh has -noenv for this, 4.8 rejects that option),
// the locale (it calls setlocale(LC_ALL, "") and sets LC_NUMERIC to "C"; -nolocale is likewise
// unknown to 4.8) and the calling thread's OpenMP thread count (General.NumThreads calls
// omp_set_num_threads, which would leave the solver's parallel loops on one thread). Saved before
// gmsh::initialize and restored after gmsh::finalize.
class ProcessState {
 public:
  ProcessState() : threads_(omp_get_max_threads()) {
    if (const char* l = std::setlocale(LC_ALL, nullptr)) locale_ = l;
    for (char** e = environ; e && *e; ++e) {
      const std::string entry(*e);
      const auto eq = entry.find('=');
      if (eq != std::string::npos) environment_[entry.substr(0, eq)] = entry.substr(eq + 1);
    }
  }
  void restore() const {
    std::vector<std::string> added;
    for (char** e = environ; e && *e; ++e) {
      const std::string entry(*e);
      const auto eq = entry.find('=');
      if (eq != std::string::npos && !environment_.count(entry.substr(0, eq)))
        added.push_back(entry.substr(0, eq));
    }
    for (const auto& name : added) ::unsetenv(name.c_str());
    for (const auto& [name, value] : environment_) {
      const char* now = std::getenv(name.c_str());
      if (!now || value != now) ::setenv(name.c_str(), value.c_str(), 1);
    }
    if (!locale_.empty()) std::setlocale(LC_ALL, locale_.c_str());
    omp_set_num_threads(threads_);
  }

 private:
  int threads_;
  std::string locale_;
  std::map<std::string, std::string> environment_;
};

// Owns Gmsh for one meshing call. Gmsh's state is global: one session at a time. Gmsh reads no
// configuration files (readConfigFiles = false) and prints nothing (General.Terminal = 0).
class GmshSession {
 public:
  GmshSession() : lock_(mutex()) {
    const char* argv[] = {"gouge"};
    try {
      gmsh::initialize(1, const_cast<char**>(argv), /*readConfigFiles=*/false);
      gmsh::option::setNumber("General.Terminal", 0);
      gmsh::option::setNumber("General.Verbosity", 1);
      gmsh::option::setNumber("General.NumThreads", 1);  // deterministic meshes
    } catch (...) {
      saved_.restore();
      throw;
    }
  }
  ~GmshSession() {
    try {
      gmsh::finalize();
    } catch (...) {  // nothing sensible to do in a destructor
    }
    saved_.restore();
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  ProcessState saved_;  // after lock_: saved under the lock, restored before it is released
};

std::string last_gmsh_error() {
  std::string error;
  try {
    gmsh::logger::getLastError(error);
  } catch (...) {
    error.clear();
  }
  return error.empty() ? std::string("none recorded") : error;
}

// The Gmsh model of the polygon: curve tags per segment, and the point tags of the embedded points.
std::vector<std::vector<int>> build_model(const ArcPolygon& p, const Geometry& g, const GmshMeshOptions& o,
                                          std::vector<int>& embedded) {
  const std::size_t n = p.segments.size();
  // Longest piece of a segment that a distance field measures from (see below).
  std::vector<double> split_length(n, infinity);
  for (const auto& f : o.size_fields) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::find(f.tags.begin(), f.tags.end(), p.segments[i].tag) != f.tags.end()) {
        split_length[i] = std::min(split_length[i], 50.0 * f.size_min);
      }
    }
  }
  std::vector<int> vertex(n);
  for (std::size_t i = 0; i < n; ++i) {
    vertex[i] =
        gmsh::model::geo::addPoint(p.segments[i].start.x, p.segments[i].start.y, 0.0, p.segments[i].size);
  }
  std::vector<std::vector<int>> curves(n);
  std::vector<int> loop;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = p.segments[i];
    const double size_end = p.segments[(i + 1) % n].size;
    const double length = s.arc_center ? std::abs(g.sweep[i]) * g.radius[i] : norm(g.end[i] - s.start);
    // Gmsh arcs must be shorter than a half circle: split arcs into pieces of at most 120 degrees.
    // Segments measured by a distance field are split into pieces of at most 50 size_min, so
    // that the field's sampling (points per curve) resolves the distance to size_min / 2.
    int pieces = s.arc_center ? static_cast<int>(std::ceil(std::abs(g.sweep[i]) / (two_pi / 3.0) - 1e-9)) : 1;
    pieces =
        std::max({pieces, 1, static_cast<int>(std::min(1e6, std::ceil(length / split_length[i] - 1e-9)))});
    const int center = s.arc_center ? gmsh::model::geo::addPoint(s.arc_center->x, s.arc_center->y, 0.0) : 0;
    int from = vertex[i];
    for (int k = 1; k <= pieces; ++k) {
      int to = vertex[(i + 1) % n];
      if (k < pieces) {
        const double t = static_cast<double>(k) / pieces;
        const Vec2 q = point_on(p, g, i, t);
        to = gmsh::model::geo::addPoint(q.x, q.y, 0.0, (1.0 - t) * s.size + t * size_end);
      }
      const int c = s.arc_center ? gmsh::model::geo::addCircleArc(from, center, to)
                                 : gmsh::model::geo::addLine(from, to);
      curves[i].push_back(c);
      loop.push_back(c);
      from = to;
    }
  }
  const int wire = gmsh::model::geo::addCurveLoop(loop);
  const int surface = gmsh::model::geo::addPlaneSurface({wire});
  embedded.clear();
  for (const Vec2& q : o.embedded_points) {
    // The element size of the nearest vertex (a point without one would coarsen the mesh round it).
    double size = 0.0, nearest = infinity;
    for (const auto& s : p.segments) {
      if (norm(s.start - q) < nearest) {
        nearest = norm(s.start - q);
        size = s.size;
      }
    }
    embedded.push_back(gmsh::model::geo::addPoint(q.x, q.y, 0.0, size));
  }
  gmsh::model::geo::synchronize();
  if (!embedded.empty()) gmsh::model::mesh::embed(0, embedded, 2, surface);

  std::vector<double> fields;
  for (const auto& f : o.size_fields) {
    std::vector<double> list;
    double longest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::find(f.tags.begin(), f.tags.end(), p.segments[i].tag) == f.tags.end()) continue;
      const double length = p.segments[i].arc_center ? std::abs(g.sweep[i]) * g.radius[i]
                                                     : norm(g.end[i] - p.segments[i].start);
      longest = std::max(longest, length / static_cast<double>(curves[i].size()));
      for (int c : curves[i]) list.push_back(c);
    }
    const int distance = gmsh::model::mesh::field::add("Distance");
    gmsh::model::mesh::field::setNumbers(distance, "CurvesList", list);
    const double points = std::clamp(std::ceil(longest / (0.5 * f.size_min)) + 1.0, 20.0, 200.0);
    gmsh::model::mesh::field::setNumber(distance, "NumPointsPerCurve", points);
    const int threshold = gmsh::model::mesh::field::add("Threshold");
    gmsh::model::mesh::field::setNumber(threshold, "InField", distance);
    gmsh::model::mesh::field::setNumber(threshold, "SizeMin", f.size_min);
    gmsh::model::mesh::field::setNumber(threshold, "SizeMax", f.size_max);
    gmsh::model::mesh::field::setNumber(threshold, "DistMin", f.dist_min);
    gmsh::model::mesh::field::setNumber(threshold, "DistMax", f.dist_max);
    fields.push_back(threshold);
  }
  if (!fields.empty()) {
    int background = static_cast<int>(fields.front());
    if (fields.size() > 1) {
      background = gmsh::model::mesh::field::add("Min");
      gmsh::model::mesh::field::setNumbers(background, "FieldsList", fields);
    }
    gmsh::model::mesh::field::setAsBackgroundMesh(background);
  }
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", fields.empty() ? 1 : 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.Algorithm", o.algorithm);
  gmsh::option::setNumber("Mesh.ElementOrder", 2);
  gmsh::option::setNumber("Mesh.SecondOrderLinear", o.midside_on_arcs ? 0 : 1);
  gmsh::option::setNumber("Mesh.HighOrderOptimize", 0);
  return curves;
}

}  // namespace

double arc_polygon_area(const ArcPolygon& polygon) {
  return enclosed_area(polygon, check_polygon(polygon, "arc_polygon_area"));
}

BodyMesh mesh_arc_polygon_tri6(const ArcPolygon& polygon, const GmshMeshOptions& options) {
  constexpr const char* where = "mesh_arc_polygon_tri6";
  const Geometry g = check_polygon(polygon, where);
  const double area = enclosed_area(polygon, g);
  if (!(area > 0.0)) {
    fail(
        "{}: the boundary is clockwise (enclosed signed area {:.6g} m^2); list the segments "
        "counter-clockwise, "
        "with the region on their left",
        where, area);
  }
  check_options(polygon, g, options, where);
  const std::size_t n = polygon.segments.size();

  // Read back from Gmsh: nodes by tag, second-order triangles, second-order lines per segment.
  std::vector<double> coords_by_tag;  // x, y of node tag k at 2k, 2k + 1
  std::vector<std::size_t> triangle_nodes;
  std::vector<std::vector<std::size_t>> line_nodes(n);
  std::vector<std::size_t> embedded_nodes;
  try {
    GmshSession session;
    gmsh::model::add("gouge_polygon");
    gmsh::option::setNumber("Geometry.AutoCoherence", 0);
    std::vector<int> points;
    const auto curves = build_model(polygon, g, options, points);
    gmsh::model::mesh::generate(2);
    for (int point : points) {
      std::vector<std::size_t> node;
      std::vector<double> xyz, uv;
      gmsh::model::mesh::getNodes(node, xyz, uv, 0, point, false, false);
      if (node.size() != 1) fail("{}: Gmsh gave {} nodes for embedded point {}", where, node.size(), point);
      embedded_nodes.push_back(node[0]);
    }

    // Gmsh 4.8 takes non-empty output vectors of getElementsByType for preallocated ones: pass
    // empty vectors to every call.
    std::vector<std::size_t> tags, element_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(tags, coords, parametric, -1, -1, false, false);
    const std::size_t max_tag = tags.empty() ? 0 : *std::max_element(tags.begin(), tags.end());
    coords_by_tag.assign(2 * (max_tag + 1), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < tags.size(); ++k) {
      coords_by_tag[2 * tags[k]] = coords[3 * k];
      coords_by_tag[2 * tags[k] + 1] = coords[3 * k + 1];
    }
    gmsh::model::mesh::getElementsByType(9, element_tags, triangle_nodes);  // 6-node triangles
    for (std::size_t i = 0; i < n; ++i) {
      for (int c : curves[i]) {
        std::vector<std::size_t> lines, nodes;
        gmsh::model::mesh::getElementsByType(8, lines, nodes, c);  // 3-node lines
        line_nodes[i].insert(line_nodes[i].end(), nodes.begin(), nodes.end());
      }
    }
  } catch (const std::string& e) {
    fail("{}: Gmsh failed: {}", where, e);
  } catch (const gouge::Error&) {
    throw;
  } catch (const std::exception& e) {
    fail("{}: Gmsh failed: {} (last Gmsh error: {})", where, e.what(), last_gmsh_error());
  }
  if (triangle_nodes.empty()) fail("{}: Gmsh produced no 6-node triangles", where);

  // Compact numbering of the nodes the triangles use, in Gmsh's order.
  constexpr std::size_t no_node = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> index(coords_by_tag.size() / 2, no_node);
  for (std::size_t t : triangle_nodes) {
    if (t >= index.size() || std::isnan(coords_by_tag[2 * t])) {
      fail("{}: Gmsh returned a triangle with unknown node tag {}", where, t);
    }
    index[t] = 0;
  }
  BodyMesh m;
  for (std::size_t t = 0; t < index.size(); ++t) {
    if (index[t] == no_node) continue;
    index[t] = m.nodes.size();
    m.nodes.push_back({coords_by_tag[2 * t], coords_by_tag[2 * t + 1]});
  }
  if (m.nodes.size() > std::numeric_limits<Index>::max())
    fail("{}: {} nodes exceed the 32-bit index range", where, m.nodes.size());

  // Gmsh's 6-node triangle orders its nodes as gouge does (corners, then mid-sides on 0-1, 1-2,
  // 2-0); reverse clockwise ones and check every sub-triangle.
  m.tri6.reserve(triangle_nodes.size() / 6);
  for (std::size_t e = 0; 6 * e < triangle_nodes.size(); ++e) {
    Tri6 t;
    for (int k = 0; k < 6; ++k) t[k] = static_cast<Index>(index[triangle_nodes[6 * e + k]]);
    if (signed_area(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]) < 0.0)
      t = {t[0], t[2], t[1], t[5], t[4], t[3]};
    for (std::size_t s = 0; s < composite_sub_triangles.size(); ++s) {
      const auto& sub = composite_sub_triangles[s];
      const Vec2 a = m.nodes[t[sub[0]]], b = m.nodes[t[sub[1]]], c = m.nodes[t[sub[2]]];
      const double sub_area = signed_area(a, b, c);
      const double longest = std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)});
      if (!(sub_area > 1e-10 * longest)) {
        const Vec2 p0 = m.nodes[t[0]], p1 = m.nodes[t[1]], p2 = m.nodes[t[2]];
        fail(
            "{}: composite element {} (corners ({:.6g}, {:.6g}), ({:.6g}, {:.6g}), ({:.6g}, {:.6g})) has an "
            "inverted or degenerate sub-triangle {} (signed area {:.3e} m^2): a mid-side node placed on a "
            "circular arc bulges too far into a coarse element; use a smaller size on that arc or set "
            "midside_on_arcs = false",
            where, e, p0.x, p0.y, p1.x, p1.y, p2.x, p2.y, s, sub_area);
      }
    }
    m.tri6.push_back(t);
  }

  // Boundary sub-edges, oriented with the body on their left.
  std::vector<std::tuple<Index, Index, Index, Index>> uses;  // (lo, hi, a, b)
  for (const Tri6& t : m.tri6) {
    for (const auto& sub : composite_sub_triangles) {
      for (int k = 0; k < 3; ++k) {
        const Index a = t[sub[k]], b = t[sub[(k + 1) % 3]];
        uses.emplace_back(std::min(a, b), std::max(a, b), a, b);
      }
    }
  }
  std::sort(uses.begin(), uses.end());
  std::vector<std::tuple<Index, Index, Index, Index>> boundary;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && std::get<0>(uses[j]) == std::get<0>(uses[i]) &&
           std::get<1>(uses[j]) == std::get<1>(uses[i])) {
      ++j;
    }
    if (j - i == 1) boundary.push_back(uses[i]);
    i = j;
  }
  auto oriented = [&](Index a, Index b, std::size_t segment) -> std::array<Index, 2> {
    const auto key = std::make_tuple(std::min(a, b), std::max(a, b), Index{0}, Index{0});
    const auto it = std::lower_bound(boundary.begin(), boundary.end(), key);
    if (it == boundary.end() || std::get<0>(*it) != std::get<0>(key) ||
        std::get<1>(*it) != std::get<1>(key)) {
      fail("{}: Gmsh's boundary mesh of segments[{}] does not match its triangles (edge of nodes {}, {})",
           where, segment, a, b);
    }
    return {std::get<2>(*it), std::get<3>(*it)};
  };
  std::size_t line_edges = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& tag = polygon.segments[i].tag;
    for (std::size_t k = 0; 3 * k < line_nodes[i].size(); ++k) {
      std::array<Index, 3> v{};
      for (int q = 0; q < 3; ++q) {
        const std::size_t t = line_nodes[i][3 * k + q];
        if (t >= index.size() || index[t] == no_node) {
          fail("{}: Gmsh's boundary mesh of segments[{}] names node tag {}, which no triangle uses", where, i,
               t);
        }
        v[q] = static_cast<Index>(index[t]);
      }
      const auto e0 = oriented(v[0], v[2], i), e1 = oriented(v[2], v[1], i);
      line_edges += 2;
      if (tag.empty()) continue;
      m.edge_sets[tag].push_back(e0);
      m.edge_sets[tag].push_back(e1);
      auto& nodes = m.node_sets[tag];
      nodes.insert(nodes.end(), v.begin(), v.end());
    }
  }
  if (line_edges != boundary.size()) {
    fail(
        "{}: the mesh has {} boundary edges but Gmsh's boundary mesh has {}; the mesh is not one region "
        "bounded "
        "by the polygon",
        where, boundary.size(), line_edges);
  }
  for (auto& [tag, nodes] : m.node_sets) {
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  }
  auto& all = m.node_sets["all"];
  all.resize(m.nodes.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<Index>(k);
  if (!embedded_nodes.empty()) {
    auto& set = m.node_sets["embedded"];
    for (std::size_t k = 0; k < embedded_nodes.size(); ++k) {
      const std::size_t t = embedded_nodes[k];
      if (t >= index.size() || index[t] == no_node) {
        fail("{}: embedded_points[{}] did not become a node of the triangles", where, k);
      }
      set.push_back(static_cast<Index>(index[t]));
    }
  }
  return m;
}

}  // namespace gouge
