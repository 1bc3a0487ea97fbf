// The sheared fault-gouge model of Gao et al. (2018), section 3 and Table 1 (PHYSICS.md 0):
// two soft plates with half-disk teeth on the faces that touch the gouge (6-node composite
// triangles, meshed by Gmsh: fine at the teeth, coarse far from them), rows x columns bidisperse
// 12-sided grains on a square grid between them, a soft foam block closing the gouge at each end,
// and a stiff loading bar on the outer face of each plate. Each bar and the plate face it is
// attached to form a rigid group ("bottom_bar", "top_bar") that the protocol drives. Sensors are
// nodes at tooth centres: one row per plate.
//
// Coordinates: x along the fault, y across it; the bottom plate's face (the base line of its teeth)
// is y = 0, the top plate's face is y = gap. Lengths in m.
#pragma once

#include <cstdint>
#include <vector>

#include "gouge/material/material.hpp"
#include "gouge/solver/model.hpp"

namespace gouge {

struct FaultGougeGeometry {
  int rows = 9;          // grain rows before consolidation
  int columns = 313;     // grain columns
  double grid = 1.6e-3;  // grain grid spacing, m (>= the large diameter)
  double small_diameter = 1.2e-3;
  double large_diameter = 1.6e-3;
  std::uint64_t seed = 1;  // assignment of the diameters
  double plate_width = 0.57;
  double plate_height = 0.25;
  double tooth_diameter = 1.6e-3;
  double tooth_gap = 0.8e-3;  // straight face between neighbouring teeth
  double clearance = 0.1e-3;  // initial gap between the grain grid and the tooth tips and foams
  double foam_width = 20e-3;
  // Foam height, m; 0: auto = foam_height_auto_ratio x rows x grid. The foams are centred between the
  // tooth tips and shorter than the grain grid, so that they do not carry the normal load once the
  // gouge has consolidated (G18's gouge is 11.7 mm face to face after consolidation, about 10.1 mm
  // between the tooth tips: 0.70 of its 9 x 1.6 mm grid; the auto ratio leaves 0.35 mm each side).
  double foam_height = 0.0;
  static constexpr double foam_height_auto_ratio = 0.65;
  double resolved_foam_height() const {
    return foam_height > 0.0 ? foam_height : foam_height_auto_ratio * rows * grid;
  }
  double foam_element = 1.6e-3;
  double bar_height = 10e-3;
  double bar_element = 5e-3;
  int sensors_per_row = 143;
  double face_element = 1.0e-3;    // plate element size at the teeth (sub-triangle edges half of it)
  double far_element = 10e-3;      // plate element size far from the face
  double refine_distance = 10e-3;  // distance from the face over which the plate coarsens
  double thickness = 1e-3;         // out of plane
  // Numbering of each plate's nodes and elements (docs/performance.md, "Plates along a
  // space-filling curve"): curve, along a Hilbert curve (mesh/curve_order.hpp); gmsh, Gmsh's own
  // numbering, as gouge had it before 2026-12-18 (whose checkpoints need it). Memory order only: the
  // same mesh either way, results that agree to rounding (not bit for bit).
  enum class PlateOrder : std::uint8_t { curve, gmsh };
  PlateOrder plate_order = PlateOrder::curve;
  // Order of the grains (and of the plates along their curve) in memory (docs/performance.md,
  // "Where the second thread's time goes"): rows, the grains row by row from the bottom and each
  // plate along its curve from the left, as gouge had it before 2026-12-22 (whose checkpoints
  // need it); columns, the grains column by column from the left and each plate along its curve
  // from the right, so that the nodes of the left and right halves of the model lie in few
  // contiguous ranges. Memory order only: the same model, results that agree to rounding.
  enum class NodeOrder : std::uint8_t { rows, columns };
  NodeOrder node_order = NodeOrder::rows;
};

struct FaultGougeMaterials {
  Material grain, plate, foam, bar;
  // Table 1 of the paper.
  static FaultGougeMaterials paper();
};

struct FaultGougeModel {
  Model model;
  Index bottom_bar = 0, bottom_plate = 0, top_plate = 0, top_bar = 0, left_foam = 0, right_foam = 0;
  Index first_grain = 0, grain_count = 0;
  int small_grains = 0, large_grains = 0;
  std::vector<Index> sensors_bottom, sensors_top;  // node ids, in x order
  std::vector<double> sensor_x;                    // reference x of the sensors (tooth centres)
  double sensor_spacing = 0.0;                     // mean spacing, m
  int teeth_per_plate = 0;
  double gouge_length = 0.0;  // columns * grid
  double gouge_start = 0.0;   // x of the left end of the grain grid
  double gap = 0.0;           // initial distance between the plate faces
};

// Checks the geometry (every error names `model.<key>`, the value and the allowed range) and
// builds the model (not yet prepared: the caller adds nothing and calls model.prepare()).
void validate(const FaultGougeGeometry& g);
FaultGougeModel build_fault_gouge(const FaultGougeGeometry& g, const FaultGougeMaterials& m);

}  // namespace gouge
