// Snapshots for ParaView (DESIGN.md 6): one VTU file per snapshot (unstructured grid of the linear
// triangles, composite sub-triangles included) and a .pvd index listing them with their times.
// Point data: displacement and velocity (m, m/s). Cell data: Cauchy stress sigma_xx, sigma_yy,
// sigma_xy (Pa, tension positive), sigma_1 = the major principal stress with compression positive
// (Pa, as in G18 Figs 4-5), body id and body kind. Readable by ParaView and by meshio.
#pragma once

#include <string>
#include <vector>

#include "gouge/core/vec2.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"

namespace gouge {

// Cauchy stress of every linear triangle of the mesh (Mesh::triangles order): a 3-node element's
// own stress, or the area-weighted mean stress of the composite element a sub-triangle belongs to.
std::vector<Mat2> triangle_stresses(const Model& model, const State& state);

// Major principal stress with compression positive: -min eigenvalue of sigma (Pa).
inline double major_principal_compression(const Mat2& sigma) {
  return -min_eigenvalue(sigma);
}

class SnapshotWriter {
 public:
  // Snapshots go to DIR/snapshots/NAME_<index>.vtu, the index to DIR/NAME.pvd.
  SnapshotWriter(std::string directory, std::string name = "fields");
  // Writes one snapshot and rewrites the index; returns the VTU path.
  std::string write(const Model& model, const State& state, const std::string& label);
  // Continues an existing index (after a resume): keeps the entries with time <= `time`.
  void resume(double time);
  std::size_t count() const { return entries_.size(); }

 private:
  void write_index() const;
  struct Entry {
    double time;
    std::string file;  // relative to the directory
    std::string label;
  };
  std::string dir_, name_;
  std::vector<Entry> entries_;
};

}  // namespace gouge
