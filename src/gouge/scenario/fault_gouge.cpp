#include "gouge/scenario/fault_gouge.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "gouge/core/error.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/mesh/curve_order.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/mesh/gmsh_polygon.hpp"

namespace gouge {

FaultGougeMaterials FaultGougeMaterials::paper() {
  FaultGougeMaterials m;
  m.grain = {"grain", 1150.0, 0.4e9, 0.4, PlaneMode::plane_stress, 0.0, StressLaw::munjiza};
  m.plate = {"plate", 1150.0, 2.5e6, 0.49, PlaneMode::plane_stress, 0.0, StressLaw::munjiza};
  m.foam = {"foam", 1150.0, 1e6, 0.4, PlaneMode::plane_stress, 0.0, StressLaw::munjiza};
  m.bar = {"bar", 2800.0, 30e9, 0.33, PlaneMode::plane_stress, 0.0, StressLaw::munjiza};
  return m;
}

namespace {

void positive(const char* key, double v, const char* unit = "m") {
  if (!(v > 0.0) || !std::isfinite(v)) fail("model.{} = {} {}: must be > 0", key, v, unit);
}

// Tooth centres along a face of length `width`: as many as fit with a gap at both ends, centred.
std::vector<double> tooth_centres(const FaultGougeGeometry& g) {
  const double pitch = g.tooth_diameter + g.tooth_gap;
  const int n = static_cast<int>(std::floor((g.plate_width - g.tooth_gap) / pitch));
  const double first = 0.5 * (g.plate_width - (n - 1) * pitch);
  std::vector<double> c(n);
  for (int k = 0; k < n; ++k) c[k] = first + k * pitch;
  return c;
}

// A plate's boundary, counter-clockwise. `face_y` is the face's base line; teeth point up (bottom
// plate, body below the face) or down (top plate, body above it).
ArcPolygon plate_polygon(const FaultGougeGeometry& g, const std::vector<double>& teeth, double face_y,
                         bool bottom) {
  const double r = 0.5 * g.tooth_diameter, w = g.plate_width, h = g.plate_height;
  const double fine = g.face_element, coarse = g.far_element;
  ArcPolygon p;
  auto seg = [&](Vec2 start, double size, const char* tag) {
    p.segments.push_back({start, size, std::nullopt, false, tag});
  };
  auto arc = [&](Vec2 start, Vec2 centre) { p.segments.push_back({start, fine, centre, false, "face"}); };
  if (bottom) {
    const double y0 = face_y - h;
    seg({0.0, y0}, coarse, "bottom");
    seg({w, y0}, coarse, "right");
    seg({w, face_y}, fine, "face");
    for (std::size_t i = teeth.size(); i-- > 0;) {  // right to left, bumps upward
      arc({teeth[i] + r, face_y}, {teeth[i], face_y});
      seg({teeth[i] - r, face_y}, fine, "face");
    }
    seg({0.0, face_y}, fine, "left");
  } else {
    const double y1 = face_y + h;
    seg({0.0, face_y}, fine, "face");
    for (double c : teeth) {  // left to right, bumps downward
      arc({c - r, face_y}, {c, face_y});
      seg({c + r, face_y}, fine, "face");
    }
    seg({w, face_y}, fine, "right");
    seg({w, y1}, coarse, "top");
    seg({0.0, y1}, coarse, "left");
  }
  return p;
}

}  // namespace

void validate(const FaultGougeGeometry& g) {
  if (g.rows < 1 || g.rows > 1000) fail("model.rows = {}: must be in [1, 1000]", g.rows);
  if (g.columns < 2 || g.columns > 100000) fail("model.columns = {}: must be in [2, 100000]", g.columns);
  positive("grid", g.grid);
  positive("small_diameter", g.small_diameter);
  positive("large_diameter", g.large_diameter);
  positive("plate_width", g.plate_width);
  positive("plate_height", g.plate_height);
  positive("tooth_diameter", g.tooth_diameter);
  positive("tooth_gap", g.tooth_gap);
  positive("foam_width", g.foam_width);
  positive("foam_element", g.foam_element);
  if (!(g.foam_height >= 0.0) || g.foam_height > g.rows * g.grid) {
    fail("model.foam_height = {} m: must be in [0, rows x grid = {} m] (0: auto, {} x rows x grid)",
         g.foam_height, g.rows * g.grid, FaultGougeGeometry::foam_height_auto_ratio);
  }
  positive("bar_height", g.bar_height);
  positive("bar_element", g.bar_element);
  positive("face_element", g.face_element);
  positive("far_element", g.far_element);
  positive("refine_distance", g.refine_distance);
  positive("thickness", g.thickness);
  if (!(g.clearance >= 0.0)) fail("model.clearance = {} m: must be >= 0", g.clearance);
  if (g.small_diameter > g.large_diameter) {
    fail("model.small_diameter = {} m: must not exceed model.large_diameter = {} m", g.small_diameter,
         g.large_diameter);
  }
  if (g.large_diameter > g.grid) {
    fail("model.large_diameter = {} m: grains wider than the grid spacing model.grid = {} m would overlap",
         g.large_diameter, g.grid);
  }
  const double length = g.columns * g.grid;
  const double margin = 0.5 * (g.plate_width - length);
  if (margin < g.foam_width + g.clearance + g.tooth_gap) {
    fail(
        "model.plate_width = {} m: too short for {} columns of {} m ({} m) and two foams of model.foam_width "
        "= {} m",
        g.plate_width, g.columns, g.grid, length, g.foam_width);
  }
  if (g.face_element > 0.75 * g.tooth_diameter) {
    fail("model.face_element = {} m: must be at most 0.75 x the tooth diameter ({} m) to resolve the teeth",
         g.face_element, 0.75 * g.tooth_diameter);
  }
  if (g.far_element < g.face_element) {
    fail("model.far_element = {} m: must be >= model.face_element = {} m", g.far_element, g.face_element);
  }
  if (g.bar_height < g.bar_element * 0.5) {
    fail("model.bar_element = {} m: larger than twice model.bar_height = {} m", g.bar_element, g.bar_height);
  }
  const double pitch = g.tooth_diameter + g.tooth_gap;
  const int under = static_cast<int>(std::floor(length / pitch));
  if (g.sensors_per_row < 1 || g.sensors_per_row > under) {
    fail(
        "model.sensors_per_row = {}: must be in [1, {}] (the teeth along the gouge, {} m at a pitch of {} m)",
        g.sensors_per_row, under, length, pitch);
  }
}

FaultGougeModel build_fault_gouge(const FaultGougeGeometry& g, const FaultGougeMaterials& mats) {
  validate(g);
  FaultGougeModel out;
  Model& model = out.model;
  model.thickness = g.thickness;
  model.materials = {mats.grain, mats.plate, mats.foam, mats.bar};
  model.materials[0].name = "grain";
  model.materials[1].name = "plate";
  model.materials[2].name = "foam";
  model.materials[3].name = "bar";
  const Index grain_mat = 0, plate_mat = 1, foam_mat = 2, bar_mat = 3;

  const double r_tooth = 0.5 * g.tooth_diameter;
  out.gouge_length = g.columns * g.grid;
  out.gouge_start = 0.5 * (g.plate_width - out.gouge_length);
  out.gap = 2.0 * r_tooth + g.rows * g.grid + 2.0 * g.clearance;
  const std::vector<double> teeth = tooth_centres(g);
  out.teeth_per_plate = static_cast<int>(teeth.size());

  // Sensors: the tooth centres nearest to N_s evenly spaced positions along the gouge (PHYSICS 6.1).
  std::vector<std::size_t> sensor_teeth;
  for (int k = 0; k < g.sensors_per_row; ++k) {
    const double target = out.gouge_start + (k + 0.5) * out.gouge_length / g.sensors_per_row;
    std::size_t best = 0;
    for (std::size_t i = 1; i < teeth.size(); ++i) {
      if (std::abs(teeth[i] - target) < std::abs(teeth[best] - target)) best = i;
    }
    if (!sensor_teeth.empty() && sensor_teeth.back() >= best) best = sensor_teeth.back() + 1;
    sensor_teeth.push_back(best);
    out.sensor_x.push_back(teeth[best]);
  }
  out.sensor_spacing = g.sensors_per_row > 1
                           ? (out.sensor_x.back() - out.sensor_x.front()) / (g.sensors_per_row - 1)
                           : out.gouge_length;

  GmshMeshOptions opts;
  opts.size_fields.push_back(
      {{"face"}, g.face_element, g.far_element, 0.5 * g.tooth_diameter, g.refine_distance});
  std::vector<Vec2> bottom_points, top_points;
  for (double x : out.sensor_x) {
    bottom_points.push_back({x, 0.0});
    top_points.push_back({x, out.gap});
  }

  // Bottom bar and plate.
  const int bar_nx = std::max(1, static_cast<int>(std::ceil(g.plate_width / g.bar_element)));
  const int bar_ny = std::max(1, static_cast<int>(std::ceil(g.bar_height / g.bar_element)));
  out.bottom_bar = model.mesh.add_body("bottom_bar", BodyKind::bar, bar_mat,
                                       rectangle_tri3(g.plate_width, g.bar_height, bar_nx, bar_ny),
                                       {0.0, -g.plate_height - g.bar_height});
  opts.embedded_points = bottom_points;
  // Each plate's elements and nodes along a Hilbert curve (curve) or in Gmsh's numbering.
  auto plate_mesh = [&](double y, bool bottom) {
    BodyMesh m = mesh_arc_polygon_tri6(plate_polygon(g, teeth, y, bottom), opts);
    if (g.plate_order == FaultGougeGeometry::PlateOrder::curve)
      order_along_curve(m, g.node_order == FaultGougeGeometry::NodeOrder::columns);
    return m;
  };
  out.bottom_plate = model.mesh.add_body("bottom_plate", BodyKind::plate, plate_mat, plate_mesh(0.0, true));

  // Grains: bidisperse, equal numbers (one more small grain when the count is odd), shuffled.
  const int n = g.rows * g.columns;
  std::vector<char> large(n, 0);
  for (int i = 0; i < n / 2; ++i) large[i] = 1;
  Rng rng(g.seed);
  for (int i = n - 1; i > 0; --i) std::swap(large[i], large[rng.below(static_cast<std::uint64_t>(i) + 1)]);
  const BodyMesh small_mesh = grain_12gon(g.small_diameter), large_mesh = grain_12gon(g.large_diameter);
  out.first_grain = static_cast<Index>(model.mesh.bodies.size());
  const double y_first = r_tooth + g.clearance + 0.5 * g.grid;
  const bool by_columns = g.node_order == FaultGougeGeometry::NodeOrder::columns;
  for (int outer = 0; outer < (by_columns ? g.columns : g.rows); ++outer) {
    for (int inner = 0; inner < (by_columns ? g.rows : g.columns); ++inner) {
      // Grain k at column i, row j whatever the order in memory (its name, size and place).
      const int i = by_columns ? outer : inner, j = by_columns ? inner : outer;
      const int k = j * g.columns + i;
      const Vec2 c{out.gouge_start + (i + 0.5) * g.grid, y_first + j * g.grid};
      model.mesh.add_body(fmt::format("grain_{}", k), BodyKind::grain, grain_mat,
                          large[k] ? large_mesh : small_mesh, c);
      (large[k] ? out.large_grains : out.small_grains) += 1;
    }
  }
  out.grain_count = static_cast<Index>(n);

  // Foams closing both ends of the gouge, centred between the tooth tips.
  const double foam_h = g.resolved_foam_height();
  const int foam_nx = std::max(1, static_cast<int>(std::round(g.foam_width / g.foam_element)));
  const int foam_ny = std::max(1, static_cast<int>(std::round(foam_h / g.foam_element)));
  const BodyMesh foam = rectangle_tri3(g.foam_width, foam_h, foam_nx, foam_ny);
  const double foam_y = r_tooth + g.clearance + 0.5 * (g.rows * g.grid - foam_h);
  out.left_foam = model.mesh.add_body("left_foam", BodyKind::foam, foam_mat, foam,
                                      {out.gouge_start - g.clearance - g.foam_width, foam_y});
  out.right_foam = model.mesh.add_body("right_foam", BodyKind::foam, foam_mat, foam,
                                       {out.gouge_start + out.gouge_length + g.clearance, foam_y});

  // Top plate and bar.
  opts.embedded_points = top_points;
  out.top_plate = model.mesh.add_body("top_plate", BodyKind::plate, plate_mat, plate_mesh(out.gap, false));
  out.top_bar = model.mesh.add_body("top_bar", BodyKind::bar, bar_mat,
                                    rectangle_tri3(g.plate_width, g.bar_height, bar_nx, bar_ny),
                                    {0.0, out.gap + g.plate_height});

  out.sensors_bottom = model.mesh.node_sets.at("bottom_plate.embedded");
  out.sensors_top = model.mesh.node_sets.at("top_plate.embedded");

  // Rigid groups: each bar with the outer face of its plate.
  auto group_nodes = [&](Index bar, const std::string& face) {
    std::vector<Index> nodes;
    const Body& b = model.mesh.bodies[bar];
    for (Index v = b.node_begin; v < b.node_end; ++v) nodes.push_back(v);
    const auto& f = model.mesh.node_sets.at(face);
    nodes.insert(nodes.end(), f.begin(), f.end());
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    return nodes;
  };
  model.rigid_groups.push_back(
      {"bottom_bar", group_nodes(out.bottom_bar, "bottom_plate.bottom"), true, true, {}});
  model.rigid_groups.push_back({"top_bar", group_nodes(out.top_bar, "top_plate.top"), true, true, {}});
  return out;
}

}  // namespace gouge
