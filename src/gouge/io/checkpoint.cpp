#include "gouge/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cstring>
#include <filesystem>

#include "gouge/core/error.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/hdf5_file.hpp"

namespace gouge {

namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ull;
    }
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    bytes(&n, sizeof n);
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  void value(double d) { bytes(&d, sizeof d); }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
};

void write_blob(const H5Group& g, const Blob& b) {
  for (const auto& [name, v] : b.doubles) write_array(g, name, std::span<const double>(v));
  for (const auto& [name, v] : b.ints) write_array(g, "int_" + name, std::span<const std::int64_t>(v));
}

Blob read_blob(const H5Group& g) {
  Blob b;
  for (const std::string& name : g.dataset_names()) {
    if (name.rfind("int_", 0) == 0) {
      b.ints[name.substr(4)] = read_int64_array(g, name).data;
    } else {
      b.doubles[name] = read_double_array(g, name).data;
    }
  }
  return b;
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) fail("checkpoint: cannot open '{}' to flush it: {}", path, std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) fail("checkpoint: fsync of '{}' failed: {}", path, std::strerror(errno));
}

}  // namespace

std::string model_hash(const Model& m) {
  Fnv f;
  f.vec(m.mesh.x0);
  f.vec(m.mesh.y0);
  f.vec(m.mesh.tri3);
  f.vec(m.mesh.tri6);
  for (const Body& b : m.mesh.bodies) {
    f.text(b.name);
    const std::uint32_t v[] = {static_cast<std::uint32_t>(b.kind), b.material, b.node_begin, b.node_end};
    f.bytes(v, sizeof v);
  }
  for (const Material& mat : m.materials) {
    f.text(mat.name);
    f.value(mat.density);
    f.value(mat.youngs_modulus);
    f.value(mat.poisson_ratio);
    f.value(mat.viscosity);
    const int modes[] = {static_cast<int>(mat.plane_mode), static_cast<int>(mat.law)};
    f.bytes(modes, sizeof modes);
  }
  f.value(m.thickness);
  f.value(m.gravity.x);
  f.value(m.gravity.y);
  for (const VelocityConstraint& c : m.constraints) {
    f.text(c.name);
    f.vec(c.nodes);
  }
  for (const RigidGroup& g : m.rigid_groups) {
    f.text(g.name);
    f.vec(g.nodes);
  }
  return fmt::format("{:016x}", f.h);
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  {
    H5File file = H5File::create(tmp);
    file.set_string_attribute("kind", "gouge checkpoint");
    file.set_string_attribute("model_hash", c.model_hash);
    file.set_int_attribute("step", static_cast<std::int64_t>(c.state.step));
    file.set_double_attribute("time", c.state.time);
    file.set_int_attribute("rows", static_cast<std::int64_t>(c.rows));
    file.set_int_attribute("snapshots", static_cast<std::int64_t>(c.snapshots));
    H5Group s = file.create_group("state");
    write_array(s, "x", std::span<const double>(c.state.x));
    write_array(s, "y", std::span<const double>(c.state.y));
    write_array(s, "vx", std::span<const double>(c.state.vx));
    write_array(s, "vy", std::span<const double>(c.state.vy));
    const EnergyLedger& l = c.state.ledger;
    const std::vector<double> ledger = {l.external_work, l.constraint_work, l.damping_dissipation,
                                        l.viscous_dissipation, l.contact_dissipation};
    write_array(s, "ledger", std::span<const double>(ledger));
    write_blob(file.create_group("stepper"), c.stepper);
    write_blob(file.create_group("case"), c.case_state);
    file.flush();
  }
  fsync_path(tmp);
  std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) fail("no checkpoint at '{}'", path);
  H5File file = H5File::open_read(path);
  if (!file.has_attribute("kind") || file.string_attribute("kind") != "gouge checkpoint") {
    fail("'{}' is not a gouge checkpoint", path);
  }
  if (file.int_attribute("file_format_version") != file_format_version) {
    fail("checkpoint '{}' has file format {}, this gouge reads {}", path,
         file.int_attribute("file_format_version"), file_format_version);
  }
  Checkpoint c;
  c.model_hash = file.string_attribute("model_hash");
  c.state.step = static_cast<std::uint64_t>(file.int_attribute("step"));
  c.state.time = file.double_attribute("time");
  c.rows = static_cast<std::uint64_t>(file.int_attribute("rows"));
  c.snapshots = static_cast<std::uint64_t>(file.int_attribute("snapshots"));
  const H5Group s = file.open_group("state");
  c.state.x = read_doubles(s, "x");
  c.state.y = read_doubles(s, "y");
  c.state.vx = read_doubles(s, "vx");
  c.state.vy = read_doubles(s, "vy");
  const std::vector<double> l = read_doubles(s, "ledger");
  if (l.size() != 5) fail("checkpoint '{}': ledger has {} values, expected 5", path, l.size());
  c.state.ledger = {l[0], l[1], l[2], l[3], l[4]};
  c.stepper = read_blob(file.open_group("stepper"));
  c.case_state = read_blob(file.open_group("case"));
  return c;
}

}  // namespace gouge
