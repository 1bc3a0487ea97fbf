#include "gouge/contact/contact_params.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "gouge/core/error.hpp"

namespace gouge {

void ContactParams::set_friction(BodyKind a, BodyKind b, double mu) {
  friction[static_cast<int>(a)][static_cast<int>(b)] = mu;
  friction[static_cast<int>(b)][static_cast<int>(a)] = mu;
}

void ContactParams::set_pair_penalty(BodyKind a, BodyKind b, double penalty_pa) {
  pair_penalty[static_cast<int>(a)][static_cast<int>(b)] = penalty_pa;
  pair_penalty[static_cast<int>(b)][static_cast<int>(a)] = penalty_pa;
}

double ContactParams::largest_penalty_of(BodyKind a) const {
  double p = 0.0;
  for (int b = 0; b < body_kind_count; ++b) p = std::max(p, penalty_between(a, static_cast<BodyKind>(b)));
  return p;
}

std::string ContactParams::friction_key(BodyKind a, BodyKind b) {
  if (static_cast<int>(b) < static_cast<int>(a)) std::swap(a, b);
  return std::string(body_kind_name(a)) + "_" + body_kind_name(b);
}

void ContactParams::validate() const {
  if (!(penalty > 0.0) || !std::isfinite(penalty)) {
    fail("contact.penalty = {} Pa: must be > 0 (and finite)", penalty);
  }
  if (points_per_edge < 1 || points_per_edge > 16) {
    fail("contact.points_per_edge = {}: must be in [1, 16]", points_per_edge);
  }
  if (!(skin >= 0.0) || !std::isfinite(skin)) {
    fail("contact.skin = {} m: must be >= 0 (and finite; 0 selects the automatic skin)", skin);
  }
  for (int i = 0; i < body_kind_count; ++i) {
    for (int j = i; j < body_kind_count; ++j) {
      const auto a = static_cast<BodyKind>(i), b = static_cast<BodyKind>(j);
      const double mu = friction[i][j];
      if (!(mu >= 0.0 && mu <= 10.0)) {
        fail("contact.friction.{} = {}: must be in [0, 10]", friction_key(a, b), mu);
      }
      const double ep = pair_penalty[i][j];
      if (!(ep >= 0.0) || !std::isfinite(ep)) {
        fail("contact.pair_penalty.{} = {} Pa: must be > 0 (and finite; 0 or absent: contact.penalty)",
             friction_key(a, b), ep);
      }
      if (pair_penalty[j][i] != ep) {
        fail(
            "contact.pair_penalty.{} = {} Pa in one order and {} Pa in the other: the table must be "
            "symmetric",
            friction_key(a, b), ep, pair_penalty[j][i]);
      }
      if (friction[j][i] != mu) {
        fail(
            "contact.friction.{} = {} in one order and {} in the other: the friction table must be symmetric",
            friction_key(a, b), mu, friction[j][i]);
      }
    }
  }
}

}  // namespace gouge
