#include "gouge/io/case_config.hpp"

#include "gouge/core/error.hpp"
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

}  // namespace

const char* known_presets() {
  return "wave_bar";
}

std::unique_ptr<Case> build_case(Config& config) {
  const std::string preset = config.require_string("model.preset", {"wave_bar"});
  // Read every key first so that a bad configuration is refused before any meshing.
  if (preset == "wave_bar") {
    const WaveBarParams p = read_wave_bar(config);
    config.check_no_unknown_keys();
    return make_wave_bar(p);
  }
  fail("model.preset = '{}': unknown (known: {})", preset, known_presets());
}

}  // namespace gouge
