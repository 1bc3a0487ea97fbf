// Reproducible random numbers: every random choice in gouge comes from an Rng seeded from the
// configuration, so a run is reproducible from its seed on any machine (the engine and the
// distributions below are fully specified, unlike std::uniform_real_distribution).
#pragma once

#include <cstdint>
#include <random>

namespace gouge {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's unbiased method is not needed at our sizes:
  // rejection keeps it exact).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t r;
    do {
      r = engine_();
    } while (r >= limit);
    return r % n;
  }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace gouge
