#include "gouge/io/snapshot.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gouge/core/error.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"

namespace gouge {

std::vector<Mat2> triangle_stresses(const Model& model, const State& state) {
  const Mesh& mesh = model.mesh;
  const NodeView v{state.x.data(), state.y.data(), state.vx.data(), state.vy.data(), nullptr, nullptr};
  std::vector<Mat2> s3(mesh.tri3.size()), s6(mesh.tri6.size());
  cst_stress(model.cst, model.laws, v, s3);
  composite_stress(model.composite, model.laws, v, s6);
  std::vector<Mat2> out(mesh.triangles.size());
  for (const Body& b : mesh.bodies) {
    for (Index t = b.triangle_begin; t < b.triangle_end; ++t) {
      const std::int32_t c = mesh.triangle_composite[t];
      out[t] = c >= 0 ? s6[static_cast<std::size_t>(c)] : s3[b.tri3_begin + (t - b.triangle_begin)];
    }
  }
  return out;
}

SnapshotWriter::SnapshotWriter(std::string directory, std::string name)
    : dir_(std::move(directory)), name_(std::move(name)) {
  std::filesystem::create_directories(std::filesystem::path(dir_) / "snapshots");
}

std::string SnapshotWriter::write(const Model& model, const State& state, const std::string& label) {
  const Mesh& mesh = model.mesh;
  const std::string rel = fmt::format("snapshots/{}_{:05d}.vtu", name_, entries_.size());
  const std::string path = (std::filesystem::path(dir_) / rel).string();
  const std::vector<Mat2> stress = triangle_stresses(model, state);
  const Index n = mesh.node_count();
  const std::size_t nt = mesh.triangles.size();
  std::string out;
  out.reserve(static_cast<std::size_t>(n) * 120 + nt * 160);
  out +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\">\n";
  out += fmt::format("<!-- gouge snapshot: {} t = {:.9g} s step {} -->\n", label, state.time, state.step);
  out += "<UnstructuredGrid>\n";
  out += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, nt);
  out += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Index i = 0; i < n; ++i) out += fmt::format("{:.12g} {:.12g} 0\n", state.x[i], state.y[i]);
  out +=
      "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Tri3& t : mesh.triangles) out += fmt::format("{} {} {}\n", t[0], t[1], t[2]);
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < nt; ++i) out += fmt::format("{}\n", 3 * (i + 1));
  out += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < nt; ++i) out += "5\n";
  out += "</DataArray>\n</Cells>\n<PointData Vectors=\"velocity\">\n";
  out += "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Index i = 0; i < n; ++i)
    out += fmt::format("{:.9g} {:.9g} 0\n", state.x[i] - mesh.x0[i], state.y[i] - mesh.y0[i]);
  out +=
      "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n";
  for (Index i = 0; i < n; ++i) out += fmt::format("{:.9g} {:.9g} 0\n", state.vx[i], state.vy[i]);
  out += "</DataArray>\n</PointData>\n<CellData Scalars=\"sigma_1\">\n";
  auto cell_array = [&](const char* name, auto&& value) {
    out += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", name);
    for (std::size_t i = 0; i < nt; ++i) out += fmt::format("{:.9g}\n", value(i));
    out += "</DataArray>\n";
  };
  cell_array("sigma_1", [&](std::size_t i) { return major_principal_compression(stress[i]); });
  cell_array("sigma_xx", [&](std::size_t i) { return stress[i].xx; });
  cell_array("sigma_yy", [&](std::size_t i) { return stress[i].yy; });
  cell_array("sigma_xy", [&](std::size_t i) { return stress[i].xy; });
  out += "<DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < nt; ++i) out += fmt::format("{}\n", mesh.triangle_body[i]);
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"body_kind\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < nt; ++i)
    out += fmt::format("{}\n", static_cast<int>(mesh.bodies[mesh.triangle_body[i]].kind));
  out += "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  {
    const std::string tmp = path + ".tmp";
    std::ofstream f(tmp, std::ios::binary);
    f << out;
    f.close();
    if (!f) fail("cannot write snapshot '{}'", path);
    std::filesystem::rename(tmp, path);
  }
  entries_.push_back({state.time, rel, label});
  write_index();
  return path;
}

void SnapshotWriter::write_index() const {
  const std::string path = (std::filesystem::path(dir_) / (name_ + ".pvd")).string();
  std::ofstream f(path + ".tmp");
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (const Entry& e : entries_) {
    f << fmt::format("<DataSet timestep=\"{:.12g}\" part=\"0\" file=\"{}\" name=\"{}\"/>\n", e.time, e.file,
                     e.label);
  }
  f << "</Collection>\n</VTKFile>\n";
  f.close();
  if (!f) fail("cannot write snapshot index '{}'", path);
  std::filesystem::rename(path + ".tmp", path);
}

void SnapshotWriter::resume(double time) {
  entries_.clear();
  const std::string path = (std::filesystem::path(dir_) / (name_ + ".pvd")).string();
  std::ifstream f(path);
  if (!f) return;
  // Lines written by write_index(): <DataSet timestep="T" part="0" file="F" name="N"/>
  auto attribute = [](const std::string& line, const std::string& name, std::string& value) {
    const std::string key = name + "=\"";
    const auto start = line.find(key);
    if (start == std::string::npos) return false;
    const auto begin = start + key.size();
    const auto end = line.find('"', begin);
    if (end == std::string::npos) return false;
    value = line.substr(begin, end - begin);
    return true;
  };
  std::string line;
  while (std::getline(f, line)) {
    std::string t, file, label;
    if (line.find("<DataSet") == std::string::npos || !attribute(line, "timestep", t) ||
        !attribute(line, "file", file) || !attribute(line, "name", label)) {
      continue;
    }
    const double when = std::stod(t);
    if (when <= time) entries_.push_back({when, file, label});
  }
  write_index();
}

}  // namespace gouge
