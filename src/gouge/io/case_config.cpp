#include "gouge/io/case_config.hpp"

#include "gouge/core/error.hpp"
#include "gouge/scenario/fault_gouge_case.hpp"
#include "gouge/scenario/wave_bar.hpp"

namespace gouge {

Material read_material(Config& config, const std::string& name, const Material& defaults) {
  Config c = config.sub("materials." + name);
  Material m;
  m.name = name;
  m.density = c.get_double("density", defaults.density, Range::positive(), "kg/m^3");
  m.youngs_modulus = c.get_double("youngs_modulus", defaults.youngs_modulus, Range::positive(), "Pa");
  m.poisson_ratio = c.get_double("poisson_ratio", defaults.poisson_ratio,
                                 Range::between(-1.0, 0.5, Bound::open, Bound::open));
  m.plane_mode = parse_plane_mode(
      c.get_string("plane_mode", plane_mode_name(defaults.plane_mode), {"plane_stress", "plane_strain"}),
      "materials." + name + ".plane_mode");
  m.viscosity = c.get_double("viscosity", defaults.viscosity, Range::non_negative(), "Pa*s");
  m.law = parse_stress_law(
      c.get_string("law", stress_law_name(defaults.law), {"munjiza", "y_compat", "neo_hookean"}),
      "materials." + name + ".law");
  return m;
}

namespace {

WaveBarParams read_wave_bar(Config& config) {
  WaveBarParams p;
  Config m = config.sub("model");
  p.length = m.get_double("length", p.length, Range::positive(), "m");
  p.width = m.get_double("width", p.width, Range::positive(), "m");
  p.nx = static_cast<int>(m.get_int("nx", p.nx, Range::between(2, 1e6)));
  p.ny = static_cast<int>(m.get_int("ny", p.ny, Range::between(1, 1e5)));
  p.thickness = m.get_double("thickness", p.thickness, Range::positive(), "m");
  const auto st = m.get_double_array("stations", {p.stations[0], p.stations[1]}, Range::between(0.0, 1.0), "",
                                     std::size_t{2});
  p.stations = {st[0], st[1]};
  Material defaults;
  defaults.density = 1150.0;
  defaults.youngs_modulus = 0.4e9;
  defaults.poisson_ratio = 0.4;
  p.material = read_material(config, "bar", defaults);
  Config pulse = config.sub("pulse");
  p.pulse_velocity = pulse.get_double("velocity", p.pulse_velocity, Range::positive(), "m/s");
  p.pulse_duration = pulse.get_double("duration", p.pulse_duration, Range::non_negative(), "s");
  Config time = config.sub("time");
  p.dt = time.get_double("dt", p.dt, Range::non_negative(), "s");
  p.safety = time.get_double("safety", p.safety, Range::between(0.0, 1.0, Bound::open, Bound::closed));
  p.duration = time.get_double("duration", p.duration, Range::non_negative(), "s");
  p.record_every = static_cast<std::uint64_t>(config.get_int("output.record_every", 10, Range::at_least(1)));
  return p;
}

std::uint64_t read_steps(Config& c, const char* key, std::int64_t fallback, std::int64_t lo) {
  return static_cast<std::uint64_t>(
      c.get_int(key, fallback, Range::at_least(static_cast<double>(lo)), "steps"));
}

FaultGougeParams read_fault_gouge(Config& config) {
  FaultGougeParams p;
  FaultGougeGeometry& g = p.geometry;
  Config m = config.sub("model");
  p.preset = m.get_string("name", p.preset);
  g.rows = static_cast<int>(m.get_int("rows", g.rows, Range::between(1, 1000)));
  g.columns = static_cast<int>(m.get_int("columns", g.columns, Range::between(2, 100000)));
  g.grid = m.get_double("grid", g.grid, Range::positive(), "m");
  g.small_diameter = m.get_double("small_diameter", g.small_diameter, Range::positive(), "m");
  g.large_diameter = m.get_double("large_diameter", g.large_diameter, Range::positive(), "m");
  g.seed =
      static_cast<std::uint64_t>(m.get_int("seed", static_cast<std::int64_t>(g.seed), Range::at_least(0)));
  g.plate_width = m.get_double("plate_width", g.plate_width, Range::positive(), "m");
  g.plate_height = m.get_double("plate_height", g.plate_height, Range::positive(), "m");
  g.tooth_diameter = m.get_double("tooth_diameter", g.tooth_diameter, Range::positive(), "m");
  g.tooth_gap = m.get_double("tooth_gap", g.tooth_gap, Range::positive(), "m");
  g.clearance = m.get_double("clearance", g.clearance, Range::non_negative(), "m");
  g.foam_width = m.get_double("foam_width", g.foam_width, Range::positive(), "m");
  g.foam_element = m.get_double("foam_element", g.foam_element, Range::positive(), "m");
  g.foam_height = m.get_double("foam_height", g.foam_height, Range::non_negative(), "m");
  g.bar_height = m.get_double("bar_height", g.bar_height, Range::positive(), "m");
  g.bar_element = m.get_double("bar_element", g.bar_element, Range::positive(), "m");
  g.sensors_per_row =
      static_cast<int>(m.get_int("sensors_per_row", g.sensors_per_row, Range::between(1, 100000)));
  g.face_element = m.get_double("face_element", g.face_element, Range::positive(), "m");
  g.far_element = m.get_double("far_element", g.far_element, Range::positive(), "m");
  g.refine_distance = m.get_double("refine_distance", g.refine_distance, Range::positive(), "m");
  g.thickness = m.get_double("thickness", g.thickness, Range::positive(), "m");
  g.plate_order = m.get_string("plate_order", "curve", {"curve", "gmsh"}) == "gmsh"
                      ? FaultGougeGeometry::PlateOrder::gmsh
                      : FaultGougeGeometry::PlateOrder::curve;
  g.node_order = m.get_string("node_order", "rows", {"rows", "columns"}) == "columns"
                     ? FaultGougeGeometry::NodeOrder::columns
                     : FaultGougeGeometry::NodeOrder::rows;

  const FaultGougeMaterials paper = FaultGougeMaterials::paper();
  p.materials.grain = read_material(config, "grain", paper.grain);
  p.materials.plate = read_material(config, "plate", paper.plate);
  p.materials.foam = read_material(config, "foam", paper.foam);
  p.materials.bar = read_material(config, "bar", paper.bar);

  Config ct = config.sub("contact");
  p.contact.penalty = ct.get_double("penalty", p.contact.penalty, Range::positive(), "Pa");
  p.contact.points_per_edge =
      static_cast<int>(ct.get_int("points_per_edge", p.contact.points_per_edge, Range::between(1, 16)));
  p.contact.skin = ct.get_double("skin", p.contact.skin, Range::non_negative(), "m");
  p.contact.potential = ct.get_string("potential", "triangle", {"triangle", "edge"}) == "triangle"
                            ? ContactPotential::triangle
                            : ContactPotential::edge;
  Config fr = ct.sub("friction");
  p.contact.set_friction_all(fr.get_double("default", 0.15, Range::between(0.0, 10.0)));
  // Per pair of body kinds: its friction coefficient and its own E_p, where given.
  Config pp = ct.sub("pair_penalty");
  for (int a = 0; a < body_kind_count; ++a) {
    for (int b = a; b < body_kind_count; ++b) {
      const auto ka = static_cast<BodyKind>(a), kb = static_cast<BodyKind>(b);
      const std::string key = ContactParams::friction_key(ka, kb);
      if (fr.has(key)) p.contact.set_friction(ka, kb, fr.get_double(key, 0.15, Range::between(0.0, 10.0)));
      if (pp.has(key)) p.contact.set_pair_penalty(ka, kb, pp.get_double(key, 0.0, Range::positive(), "Pa"));
    }
  }
  p.contact.validate();

  p.dt = config.get_double("time.dt", p.dt, Range::positive(), "s");
  p.composite_every = static_cast<int>(
      config.get_int("time.composite_every", p.composite_every, Range::between(1, 1000), "steps"));
  p.protocol.composite_from_shear =
      config.get_string("time.composite_from", "start", {"start", "shear"}) == "shear";

  Config pr = config.sub("protocol");
  ProtocolParams& q = p.protocol;
  q.consolidation_velocity = pr.get_double("consolidation_velocity", q.consolidation_velocity,
                                           Range::between(0.0, 10.0, Bound::open), "m/s");
  q.consolidation_ramp_time =
      pr.get_double("consolidation_ramp_time", q.consolidation_ramp_time, Range::non_negative(), "s");
  q.consolidation_stress =
      pr.get_double("consolidation_stress", q.consolidation_stress, Range::non_negative(), "Pa");
  q.consolidation_damping =
      pr.get_double("consolidation_damping", q.consolidation_damping, Range::non_negative(), "1/s");
  q.max_consolidation_time =
      pr.get_double("max_consolidation_time", q.max_consolidation_time, Range::positive(), "s");
  q.normal_load = pr.get_double("normal_load", q.normal_load, Range::between(0.0, 1e8, Bound::open), "Pa");
  q.load_ramp_time = pr.get_double("load_ramp_time", q.load_ramp_time, Range::non_negative(), "s");
  q.relax_damping = pr.get_double("relax_damping", q.relax_damping, Range::non_negative(), "1/s");
  q.relax_tolerance = pr.get_double("relax_tolerance", q.relax_tolerance, Range::positive());
  q.relax_fraction = pr.get_double("relax_fraction", q.relax_fraction, Range::positive());
  q.relax_window = read_steps(pr, "relax_window", static_cast<std::int64_t>(q.relax_window), 1);
  q.relax_max_time = pr.get_double("relax_max_time", q.relax_max_time, Range::positive(), "s");
  q.shear_velocity =
      pr.get_double("shear_velocity", q.shear_velocity, Range::between(0.0, 10.0, Bound::open), "m/s");
  q.shear_damping = pr.get_double("shear_damping", q.shear_damping, Range::non_negative(), "1/s");
  q.shear_duration = pr.get_double("shear_duration", q.shear_duration, Range::non_negative(), "s");

  Config out = config.sub("output");
  p.record_every = read_steps(out, "record_every", static_cast<std::int64_t>(p.record_every), 1);
  p.snapshot_every = read_steps(out, "snapshot_every", 0, 0);
  p.checkpoint_every = read_steps(out, "checkpoint_every", 0, 0);
  return p;
}

}  // namespace

const char* known_presets() {
  return "wave_bar, fault_gouge";
}

// Every key must have been read, except the [analysis] table, which belongs to `gouge analyze`
// (it may sit in a run's configuration and is kept in the resolved config.toml).
void check_unread(Config& config) {
  for (const std::string& key : config.table_keys()) {
    if (key == "analysis") continue;
    config.sub(key).check_no_unknown_keys();
  }
}

std::unique_ptr<Case> build_case(Config& config) {
  const std::string preset = config.require_string("model.preset", {"wave_bar", "fault_gouge"});
  // Read every key first so that a bad configuration is refused before any meshing.
  if (preset == "wave_bar") {
    const WaveBarParams p = read_wave_bar(config);
    check_unread(config);
    return make_wave_bar(p);
  }
  if (preset == "fault_gouge") {
    const FaultGougeParams p = read_fault_gouge(config);
    check_unread(config);
    return make_fault_gouge(p);
  }
  fail("model.preset = '{}': unknown (known: {})", preset, known_presets());
}

}  // namespace gouge
