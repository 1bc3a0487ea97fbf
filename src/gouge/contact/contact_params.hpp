// Parameters of the penalty contact model (PHYSICS.md sections 4.2 and 5.2), the values of the
// `[contact]` configuration table. A plain struct: the config reader fills it and calls validate(),
// which checks every value once (DESIGN.md section 8) and names the key, the value and the range.
//
//   [contact]
//   penalty = 4e9            # E_p, Pa
//   points_per_edge = 3      # target points n_t on every boundary edge
//   potential = "triangle"   # the height of the penalty energy: "triangle" or "edge" (G18 as written)
//   skin = 0.0               # Verlet skin, m (0: automatic, from 0.1 x the mean boundary-edge length)
//   [contact.friction]       # Coulomb coefficient per pair of body kinds
//   default = 0.15
//   grain_plate = 0.15       # keys <kind>_<kind>, kinds in the order grain, plate, foam, bar, block
//   [contact.pair_penalty]   # E_p of one pair of body kinds instead of `penalty`, Pa
//   plate_foam = 2.5e7       # keys <kind>_<kind> as in [contact.friction]
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "gouge/mesh/mesh.hpp"

namespace gouge {

// Which height H the penalty energy (1/2) A E_p t H lambda_min^2 of a target point in a contactor
// triangle takes (docs/contact.md, "The penalty potential"):
// - edge (G18 eq. 2 as written): the height over the contacting edge e*, so f_N = A E_p lambda t.
//   Where e* changes (lambda equal for two edges) the energy jumps by the ratio of the two heights,
//   and a point that goes in over the lower one and comes out over the higher one gains that
//   difference: negligible at the small penetrations of a stiff penalty, not when a soft E_p lets a
//   corner into a distorted triangle.
// - triangle (the default): one height for the contactor triangle, its height over its boundary
//   edge (the mean over its boundary edges where it has several), so the energy is continuous
//   where e* changes. The force, its gradient, is f_N = A E_p lambda t H/H_e*: G18's where e* is
//   the boundary edge (every shallow contact), larger or smaller beyond the point where e* changes.
enum class ContactPotential : std::uint8_t { edge, triangle };

struct ContactParams {
  // Penalty parameter E_p of the normal force f_N = A E_p (h/H) t and of the tangential spring
  // A E_p d / l_c (Pa). G18 uses 10 x the grains' Young's modulus: 4 GPa. Range: > 0.
  double penalty = 4e9;
  // E_p of one pair of body kinds (Pa), indexed by BodyKind, symmetric; 0: `penalty`. G18 sets
  // E_p to 10 times the particles' Young's modulus for particle-particle and particle-plate
  // contacts, "1-2 orders of the Young's modulus" (Tatone & Grasselli 2015); between two bodies
  // much softer than the grains (the foams and the plates) the same rule gives a much smaller E_p
  // (docs/contact.md, "Penalty per pair of body kinds"). Range: 0 or > 0 (finite).
  std::array<std::array<double, body_kind_count>, body_kind_count> pair_penalty{};
  // Target points per boundary edge, at the midpoint-rule positions s_k = (k - 1/2)/n_t.
  // Range: 1 to 16.
  int points_per_edge = 3;
  // The height of the penalty energy (ContactPotential); config `contact.potential`, "triangle" or
  // "edge".
  ContactPotential potential = ContactPotential::triangle;
  // Verlet skin (m): candidate pairs are the contact triangles whose bounding circles are closer
  // than `skin`; they are rebuilt when the largest node move of one body since the last build plus
  // the largest of any other body's exceeds `skin` (both at most skin/2 in the worst case).
  // 0 selects the automatic skin: 0.1 x the mean length of the boundary edges, widened at rebuilds
  // that come quickly (ContactModel::skin). A skin given here stays fixed. Range: >= 0.
  double skin = 0.0;
  // Coulomb friction coefficient mu for every pair of body kinds, indexed by BodyKind; symmetric.
  // Range: 0 to 10. G18: 0.15 for grain-grain and grain-plate contacts.
  std::array<std::array<double, body_kind_count>, body_kind_count> friction = default_friction(0.15);

  // E_p between bodies of kinds a and b (Pa): the pair's own value, or `penalty`.
  double penalty_between(BodyKind a, BodyKind b) const {
    const double p = pair_penalty[static_cast<int>(a)][static_cast<int>(b)];
    return p > 0.0 ? p : penalty;
  }
  // Sets E_p for the pair (a, b) in both orders; 0 restores `penalty` for it.
  void set_pair_penalty(BodyKind a, BodyKind b, double penalty_pa);
  // The largest E_p of any pair with kind a (Pa).
  double largest_penalty_of(BodyKind a) const;

  double friction_between(BodyKind a, BodyKind b) const {
    return friction[static_cast<int>(a)][static_cast<int>(b)];
  }
  // Sets mu for the pair (a, b) in both orders.
  void set_friction(BodyKind a, BodyKind b, double mu);
  // Sets mu for every pair of body kinds.
  void set_friction_all(double mu) { friction = default_friction(mu); }

  // Throws gouge::Error naming `contact.<key>`, the value and the allowed range (for friction:
  // `contact.friction.<kind>_<kind>`, for a pair's penalty `contact.pair_penalty.<kind>_<kind>`,
  // also when the table is not symmetric).
  void validate() const;

  // "grain_plate": the key of a pair of kinds in `[contact.friction]`, the kind that comes first
  // in the BodyKind order first.
  static std::string friction_key(BodyKind a, BodyKind b);

  static std::array<std::array<double, body_kind_count>, body_kind_count> default_friction(double mu) {
    std::array<std::array<double, body_kind_count>, body_kind_count> f{};
    for (auto& row : f) row.fill(mu);
    return f;
  }
};

}  // namespace gouge
