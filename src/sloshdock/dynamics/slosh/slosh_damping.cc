#include "sloshdock/dynamics/slosh/slosh_damping.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::dynamics {

double SphereFillHeight(double radius, double volume_fraction) {
  // The cap volume fraction h^2 (3R - h) / (4 R^3) increases monotonically on [0, 2R], so
  // bisection is guaranteed to converge; 200 halvings reach the double precision limit.
  double low = 0.0;
  double high = 2.0 * radius;
  for (int iteration = 0; iteration < 200 && high - low > 0.0; ++iteration) {
    const double mid = 0.5 * (low + high);
    if (mid == low || mid == high) break;
    const double fraction = mid * mid * (3.0 * radius - mid) / (4.0 * radius * radius * radius);
    (fraction < volume_fraction ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double HingeDampingAtAcceleration(double reference_coefficient, double exponent, double reference_acceleration,
                                  double floor_acceleration, double acceleration) {
  if (exponent == 0.0) return reference_coefficient;
  return reference_coefficient *
         portable::Pow(std::max(acceleration, floor_acceleration) / reference_acceleration, exponent);
}

double SphereSloshDampingRatio(double radius, double nu, double h, double acceleration) {
  const double a = std::max(acceleration, 1e-3);
  const double diameter = 2.0 * radius;
  const double b_parameter = 1e4 * nu / (portable::Pow(diameter, 1.5) * std::sqrt(a));
  const double base = 0.131 * portable::Pow(b_parameter, 0.359);
  const double depth_ratio = h / radius;
  // The two branches of the correlation meet at h = R (both give 0.131 B^0.359).
  const double log_decrement =
      depth_ratio <= 1.0
          ? base / std::max(depth_ratio, 1e-12)
          : base * (1.0 + 0.46 * (2.0 - depth_ratio)) / (1.46 * (2.0 - depth_ratio));
  return std::clamp(log_decrement / (2.0 * M_PI), 0.005, 0.3);
}

}  // namespace sloshdock::dynamics
