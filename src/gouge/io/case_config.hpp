// Turns a validated configuration into a runnable Case (scenario/case.hpp). The key
// `model.preset` chooses the builder; every key is checked for type and range when read, and a
// key that no builder reads is an error (Config::check_no_unknown_keys).
#pragma once

#include <memory>
#include <string>

#include "gouge/io/config.hpp"
#include "gouge/material/material.hpp"
#include "gouge/scenario/case.hpp"

namespace gouge {

// Reads the table `materials.<name>` (density, youngs_modulus, poisson_ratio, plane_mode,
// viscosity, law), applying `defaults` for absent keys.
Material read_material(Config& config, const std::string& name, const Material& defaults);

// Builds the case the configuration describes and checks that no key was left unread.
std::unique_ptr<Case> build_case(Config& config);

// Presets `gouge run` knows.
const char* known_presets();

}  // namespace gouge
