#include "gouge/scenario/case.hpp"

#include <cmath>

namespace gouge {

bool CheckResult::passed() const {
  if (tolerance <= 0.0) return true;
  return std::abs(measured - expected) <= tolerance * std::abs(expected);
}

}  // namespace gouge
