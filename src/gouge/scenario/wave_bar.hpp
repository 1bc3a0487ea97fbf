// Verification case "wave_bar" (PHYSICS.md 7.3): a long thin plane-stress strip, at rest, whose
// left end is driven with a half-sine velocity pulse and then held. The pulse travels at
// c = sqrt(E/rho) (thin strip, long wavelength: the default pulse is 5 strip widths long, so that
// lateral-inertia dispersion stays below 1%). Two stations on the centre line record the
// x-velocity; the time of flight between them, taken where the velocity first reaches half of its
// peak, gives the measured wave speed.
#pragma once

#include <array>

#include "gouge/scenario/case.hpp"

namespace gouge {

struct WaveBarParams {
  double length = 0.5;      // m
  double width = 0.01;      // m
  int nx = 500;             // elements along the strip
  int ny = 10;              // elements across
  double thickness = 1e-3;  // m
  Material material;
  double pulse_velocity = 0.01;                   // peak of the half-sine, m/s
  double pulse_duration = 0.0;                    // s; 0: the time to travel 50 element lengths
  std::array<double, 2> stations = {0.25, 0.75};  // positions as fractions of the length
  double dt = 0.0;                                // s; 0: safety * stable step
  double safety = 0.5;                            // fraction of the stable step when dt = 0
  double duration = 0.0;                          // s; 0: time for the front to reach 90% of the length
  std::uint64_t record_every = 10;
};

std::unique_ptr<Case> make_wave_bar(const WaveBarParams& params);

}  // namespace gouge
