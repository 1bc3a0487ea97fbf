// Unstructured 6-node composite-triangle meshes (PHYSICS.md section 3.1) of plane regions bounded
// by one closed chain of straight segments and circular arcs, made with Gmsh (4.8, C++ API): the
// plates of the fault model, whose faces carry hundreds of half-disk teeth, and verification
// bodies such as plates with holes or disks. Sizes are given at the vertices (Gmsh interpolates
// along the boundary and into the interior) and optionally by distance fields that keep elements
// fine near chosen segments and coarsen them away from those.
//
// Gmsh has global state: mesh_arc_polygon_tri6 owns it for the duration of a call (initialize,
// build, mesh, read back, finalize), serialised by a mutex, so it may be called from any thread;
// nothing else in gouge may use Gmsh. Gmsh 4.8 changes the environment (PATH, PYTHONPATH), the
// locale and the calling thread's OpenMP thread count; the call puts them back before it returns,
// but other threads should not read the environment or the locale while a mesh is being made.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gouge/core/vec2.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

// A closed boundary: segment i runs from segments[i].start to segments[(i + 1) % n].start. List
// the segments so that the region is on their left (counter-clockwise round the outside). A
// segment with arc_center set is a circular arc about that centre, swept counter-clockwise (or
// clockwise when `clockwise` is set) from its start to its end; any sweep in (0, 360) degrees is
// allowed, so a half circle is unambiguous. On a counter-clockwise boundary an outward bump (a
// tooth) is a counter-clockwise arc and an inward notch is a clockwise one.
struct ArcPolygon {
  struct Segment {
    Vec2 start;                      // first point of the segment (m)
    double size = 0.0;               // target element edge length at `start` (m), > 0
    std::optional<Vec2> arc_center;  // empty: straight segment
    bool clockwise = false;          // arcs only: sweep direction about arc_center
    std::string tag;                 // name of the node and edge set this segment belongs to ("" = none)
  };
  std::vector<Segment> segments;
};

// A Gmsh Distance + Threshold field: element size size_min within dist_min of the segments that
// carry one of `tags`, growing linearly to size_max at dist_max and staying size_max beyond.
struct DistanceSizeField {
  std::vector<std::string> tags;
  double size_min = 0.0;  // m, > 0
  double size_max = 0.0;  // m, >= size_min
  double dist_min = 0.0;  // m, >= 0
  double dist_max = 0.0;  // m, > dist_min
};

struct GmshMeshOptions {
  // The local size is the smallest of the fields and of the vertex sizes. Without fields, the
  // vertex sizes are interpolated along the boundary and extended into the interior; with fields,
  // vertex sizes act on the boundary only and the fields set the interior
  // (Gmsh Mesh.MeshSizeExtendFromBoundary = 0), so that the mesh coarsens away from the fields.
  std::vector<DistanceSizeField> size_fields;
  // Gmsh Mesh.Algorithm: 1 MeshAdapt, 2 automatic, 5 Delaunay, 6 Frontal-Delaunay (default; best
  // shaped triangles).
  int algorithm = 6;
  // Mid-side nodes of element edges on an arc are placed on the arc (true) or at the chord
  // midpoint (false; the boundary is then the polygon of the corner nodes).
  bool midside_on_arcs = true;
  // Points strictly inside the region that must be corner nodes of the mesh (sensors at the tooth
  // centres of a plate). Node set "embedded" lists their nodes in this order. Each takes the size
  // of the nearest vertex, and must be distinct and farther than 1e-6 of the polygon's size from
  // the boundary.
  std::vector<Vec2> embedded_points;
};

// Signed area enclosed by the boundary (positive when counter-clockwise): the shoelace sum over
// the chords plus (r^2/2)(theta - sin theta) for each arc of signed sweep theta. Throws
// gouge::Error if the polygon is not valid (see mesh_arc_polygon_tri6), except for its orientation.
double arc_polygon_area(const ArcPolygon& polygon);

// Meshes the region with 6-node composite triangles (Gmsh second-order triangles, reordered to
// gouge's node order and made counter-clockwise). Nodes are numbered in Gmsh's order with the
// unused ones (such as arc centres) left out. Node sets and edge sets are named by the segment
// tags (nodes and sub-triangle edges on every segment with that tag), plus node set "all" and, with
// embedded points, node set "embedded".
// Checks: at least 2 segments (3 if none is an arc), finite coordinates, positive finite sizes, no
// zero-length segment, each arc's start and end at the same distance from its centre (to 1e-9
// relative), no two segments crossing or touching other than at their shared vertex, a
// counter-clockwise boundary, tags "all" and "embedded" reserved, field tags present and field
// values in range, algorithm one of 1, 2, 5, 6, embedded points inside and apart. Throws gouge::Error naming
// the segment and value; also if Gmsh fails, or if a mid-side node placed on an arc inverts a sub-triangle
// (the error names the element and suggests a smaller size on the arc or midside_on_arcs = false).
BodyMesh mesh_arc_polygon_tri6(const ArcPolygon& polygon, const GmshMeshOptions& options = {});

}  // namespace gouge
