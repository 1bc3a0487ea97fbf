// The fault-gouge model as a runnable Case: the model of fault_gouge.hpp, triangle-to-point
// contact with friction (contact/), the automatic loading protocol (protocol/fault_protocol.hpp)
// and the recorded quantities of DESIGN.md 6: macroscopic friction of each plate (plate-grain
// shear force over normal force), plate-grain forces, kinetic energy in total and by body kind,
// gouge thickness (mean y of the top sensor row minus the bottom row), sensor positions.
#pragma once

#include <memory>
#include <string>

#include "gouge/contact/contact_params.hpp"
#include "gouge/protocol/fault_protocol.hpp"
#include "gouge/scenario/case.hpp"
#include "gouge/scenario/fault_gouge.hpp"

namespace gouge {

struct FaultGougeParams {
  std::string preset = "fault_gouge";  // label stored in the files
  FaultGougeGeometry geometry;
  FaultGougeMaterials materials = FaultGougeMaterials::paper();
  ContactParams contact;
  ProtocolParams protocol;
  double dt = 1e-7;  // s (Table 1)
  // Multi-rate plates (Stepper::set_composite_every): the plates' forces every k steps, held;
  // 1: every step (the reference path).
  int composite_every = 1;
  std::uint64_t record_every = 20000;  // steps (2 ms at dt = 1e-7 s)
  std::uint64_t snapshot_every = 0;    // steps, 0: at the end of each phase only
  std::uint64_t checkpoint_every = 0;  // steps, 0: none
};

// Inertial number I = (V/H_m) d / sqrt(P/rho) (G18 eqs 5-6, PHYSICS.md 6.8).
double inertial_number(double shear_velocity, double model_height, double mean_diameter, double normal_load,
                       double density);

// Builds the model, checks the time step against the element and contact limits (error naming
// time.dt) and returns the case.
std::unique_ptr<Case> make_fault_gouge(const FaultGougeParams& params);

}  // namespace gouge
