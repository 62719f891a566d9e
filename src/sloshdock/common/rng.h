// Seeded random numbers (docs/design.md rule 6): every random draw in sloshdock goes through a Rng
// passed in explicitly, so one seed reproduces a run exactly. The distributions are written
// here rather than taken from <random> so that results do not depend on the standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "sloshdock/common/portable_math.h"

namespace sloshdock {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller, both values used).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * portable::Log(u1));
    const double angle = 2.0 * M_PI * u2;
    spare_ = radius * portable::Sin(angle);
    has_spare_ = true;
    return radius * portable::Cos(angle);
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  std::uint64_t NextU64() { return engine_(); }

  // The complete generator state as text (for checkpoints); LoadState() restores it exactly.
  std::string SaveState() const;
  // Throws InputError when `state` was not written by SaveState().
  void LoadState(const std::string& state);

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace sloshdock
