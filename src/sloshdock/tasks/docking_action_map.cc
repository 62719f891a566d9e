#include "sloshdock/tasks/docking_action_map.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::tasks {

double ResidualBound(const DockingTaskSpec& spec, double port_distance) {
  if (!(spec.residual_taper_distance > 0.0)) return spec.residual_fraction;
  const double span = spec.residual_taper_distance - spec.residual_off_distance;
  return spec.residual_fraction *
         std::clamp((port_distance - spec.residual_off_distance) / span, 0.0, 1.0);
}

Eigen::Matrix<double, 6, 1> ResidualDeadband(const DockingTaskSpec& spec, const Eigen::Matrix<double, 6, 1>& action) {
  const double d = spec.residual_deadband;
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 6; ++i) {
    const double a = std::clamp(action[i], -1.0, 1.0);
    const double excess = std::max(0.0, std::abs(a) - d) / (1.0 - d);
    out[i] = a < 0.0 ? -excess : excess;
  }
  return out;
}

namespace {

Eigen::Matrix<double, 6, 1> SignedPower(const Eigen::Matrix<double, 6, 1>& x, double exponent) {
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 6; ++i) {
    const double v = std::clamp(x[i], -1.0, 1.0);
    const double magnitude = exponent == 1.0 ? std::abs(v) : portable::Pow(std::abs(v), exponent);
    out[i] = v < 0.0 ? -magnitude : magnitude;
  }
  return out;
}

}  // namespace

Eigen::Matrix<double, 6, 1> WrenchFromShapedAction(double exponent, const Eigen::Matrix<double, 6, 1>& action) {
  return SignedPower(action, exponent);
}

Eigen::Matrix<double, 6, 1> ShapedActionForWrench(double exponent, const Eigen::Matrix<double, 6, 1>& wrench) {
  return SignedPower(wrench, 1.0 / exponent);
}

}  // namespace sloshdock::tasks
