// Mesh generators for the bodies gouge builds without Gmsh: structured rectangles (bars, strips,
// patch tests), the 19-node 12-sided grain of G18 (PHYSICS.md section 0), and the verification
// geometries of PHYSICS.md sections 3.6 and 7 (quarter thick-walled cylinder, Cook's membrane).
// Each returns a BodyMesh in local numbering (mesh.hpp): counter-clockwise elements, node sets and
// edge sets (edges with the body on their left) named after the parts of the boundary that loads
// and constraints refer to, and a node set "all". Lengths are in metres (Cook's membrane: the
// benchmark's own units, see below). Every generator checks its arguments and throws gouge::Error
// naming the parameter, its value and the allowed range.
//
// Structured meshes (rectangle, quarter annulus, Cook's membrane) map the unit square onto the body
// and split every cell into two triangles along alternating diagonals: cell (i, j) is cut from its
// lower-left to its upper-right corner when i + j is even, and from its lower-right to its
// upper-left corner when i + j is odd, so that the mesh has no preferred direction. A 6-node
// composite mesh (Tri6, PHYSICS.md section 3.1) on nx x ny cells uses the same corners and adds
// the mid-side nodes: its nodes are those of the (2 nx + 1) x (2 ny + 1) grid, and its linear
// sub-triangles form the structured mesh of the 2 nx x 2 ny grid. Edge sets of a composite mesh
// list the sub-triangle edges (two per element side), because those are the boundary edges that
// Mesh::finalize() resolves.
#pragma once

#include <cstdint>

#include "gouge/mesh/mesh.hpp"

namespace gouge {

// Rectangle [0, width] x [0, height] on nx x ny cells of 3-node triangles:
// (nx + 1)(ny + 1) nodes, 2 nx ny triangles.
// Node sets "left" (x = 0), "right" (x = width), "bottom" (y = 0), "top" (y = height), each ordered
// along the side in the direction of increasing coordinate, and "all". Edge sets "left", "right",
// "bottom", "top" (nx or ny edges each).
BodyMesh rectangle_tri3(double width, double height, int nx, int ny);

// The same rectangle with 6-node composite triangles: straight edges with the mid-side nodes at
// their midpoints, shared between neighbours; (2 nx + 1)(2 ny + 1) nodes, 2 nx ny elements, the
// same node and edge sets (2 nx or 2 ny edges on a side).
BodyMesh rectangle_tri6(double width, double height, int nx, int ny);

// Moves the interior nodes of a mesh at random to make an irregular mesh (patch tests). Each
// interior corner node moves by a vector drawn uniformly from the disc of radius
// amplitude_fraction x (its shortest corner-to-corner edge); a node on the boundary (an end of a
// boundary edge) does not move, so the boundary, the node sets and the edge sets stay as they were.
// When a corner node moves, the mid-side nodes of the composite-element edges at it are put at the
// midpoints of those edges (mid-side nodes of boundary edges never move, on curved boundaries
// too). A move that would leave any triangle (3-node element or composite sub-triangle) it changes
// with less than 20 % of its original area is halved, up to three times, and otherwise not made,
// so every element stays counter-clockwise and of fair shape. The random stream is
// gouge::Rng(seed), two numbers per node in node order: the result is reproducible.
// amplitude_fraction must be in [0, 0.5].
BodyMesh perturb(BodyMesh mesh, double amplitude_fraction, std::uint64_t seed);

// The particle of G18 (PHYSICS.md section 0): the regular 12-gon inscribed in the circle of the
// given diameter, centred at the origin, with a vertex on the +x axis. 19 nodes: node 0 at the
// centre, nodes 1-6 on an inner ring of radius diameter/4 at angles 0, 60, ..., 300 degrees, nodes
// 7-18 on the 12-gon at angles 0, 30, ..., 330 degrees. 24 CST triangles: 6 round the centre and 18
// in the ring between the inner hexagon and the 12-gon (in each 60-degree sector, two with an edge
// on the 12-gon and one with an edge on the hexagon). Area = 3 (diameter/2)^2 =
// (12/(2 pi)) sin(30 deg) = 0.955 of the circle.
// Inner-ring radius: with R the 12-gon radius and rho the ring radius, the three kinds of
// triangle have areas (sqrt(3)/4) rho^2, R (R - rho)/4 and rho R/2 - (sqrt(3)/4) rho^2, whose mean
// is R^2/8. rho = R/2 makes the largest relative deviation from the mean the smallest possible:
// the areas are 0.866, 1.000 and 1.134 times the mean (no single radius does better than
// +-13.4 %; minimising the RMS deviation instead gives rho = 0.5206 R and +14.4 % / -6.1 %).
// The smallest altitude of each triangle is then 0.40 R to 0.46 R (0.24 to 0.27 mm for a 1.2 mm
// grain).
// Node set "all"; edge set "boundary" (the 12 edges of the 12-gon, counter-clockwise).
BodyMesh grain_12gon(double diameter);

// A quarter of the thick-walled cylinder a <= r <= b in the first quadrant (0 <= theta <= 90 deg),
// PHYSICS.md section 3.6 (a): n_radial x n_hoop cells, uniform in r and in theta, every node on its
// true circle r = const (a mapped structured mesh, x = r cos theta, y = r sin theta; nodes on the
// axes have y = 0 or x = 0 exactly). The composite variant places every node, mid-side nodes
// included, at the polar image of the (2 n_radial + 1) x (2 n_hoop + 1) grid, so its mid-side nodes
// on the hoop lines lie on the arcs (not at the chord midpoints) and its sub-triangles are the
// 3-node mesh of that finer grid.
// Mesh area: (1/2)(b^2 - a^2) N sin(pi/(2N)) with N = n_hoop (3-node) or 2 n_hoop (composite)
// segments per quarter circle, which tends to pi (b^2 - a^2)/4 with relative chord error
// (pi/(2N))^2/6.
// Node sets "inner" (r = a), "outer" (r = b), "x_axis" (y = 0), "y_axis" (x = 0), "all"; edge sets
// "inner", "outer" (for pressure loads), "x_axis", "y_axis".
BodyMesh quarter_annulus_tri3(double r_inner, double r_outer, int n_radial, int n_hoop);
BodyMesh quarter_annulus_tri6(double r_inner, double r_outer, int n_radial, int n_hoop);

// Cook's membrane (PHYSICS.md section 3.6 (b)): the quadrilateral with corners (0, 0), (48, 44),
// (48, 60), (0, 44) in the benchmark's units (scale the coordinates for SI runs), n x n cells of
// the bilinear map of the unit square (straight cell edges), area 1440. In the composite variant
// every mid-side node is the midpoint of its edge.
// Node sets "left" (x = 0, clamped), "right" (x = 48, loaded), "bottom", "top", "all", and "tip":
// the single node at the top-right corner (48, 60) whose vertical displacement the benchmark
// reports. Edge sets "left", "right", "bottom", "top".
BodyMesh cook_membrane_tri3(int n);
BodyMesh cook_membrane_tri6(int n);

}  // namespace gouge
