#include "sloshdock/dynamics/docking/passive_safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace sloshdock::dynamics {

namespace {

using DriftState = Eigen::Matrix<double, 6, 1>;  // [r (m); v (m/s)], RSW

// The longest sampling step [s]; the bound of an interval shrinks with its length squared.
constexpr double kLongestStep = 120.0;

// f = |r|^2 - radius^2 [m^2] and its rate f' = 2 r.v [m^2/s] at one state.
struct Clearance {
  double value = 0.0;
  double rate = 0.0;
};
Clearance ClearanceOf(const DriftState& s, double radius_squared) {
  return {s.head<3>().squaredNorm() - radius_squared, 2.0 * s.head<3>().dot(s.tail<3>())};
}

// A lower bound of f over the interval of `duration` [s] from state `start` (clearance
// `at_start`) to the state of clearance `at_end`, by the bound on |f''| of the header.
double IntervalLowerBound(const PassiveSafetyCheck& check, const DriftState& start,
                          const Clearance& at_start, const Clearance& at_end, int halvings) {
  const double n = check.mean_motion;
  const double tau = check.duration[halvings];
  const double rho = start.head<3>().norm();
  const double speed_bound = (n * rho + start.tail<3>().norm()) * check.growth[halvings];
  const double rho_bound = rho + tau * speed_bound;
  const double curvature =
      2.0 * (speed_bound * speed_bound + rho_bound * (3.0 * n * n * rho_bound + 2.0 * n * speed_bound));
  double lower = std::min(at_start.value, at_end.value);
  // The end tangents, each minus curvature s^2 / 2, cross where their difference (linear in s
  // with this slope, <= 0 since |f''| <= curvature) vanishes; below them f cannot go.
  const double slope = at_start.rate - at_end.rate - curvature * tau;
  if (slope < 0.0) {
    const double offset = at_start.value - at_end.value + at_end.rate * tau + 0.5 * curvature * tau * tau;
    const double s = std::clamp(-offset / slope, 0.0, tau);
    lower = std::min(lower, at_start.value + at_start.rate * s - 0.5 * curvature * s * s);
  } else {
    // Only rounding gets here: the bound through the chord instead.
    lower -= curvature * tau * tau / 8.0;
  }
  return lower;
}

// An interval whose bound is undecided, with the states at its ends.
struct OpenInterval {
  DriftState start, end;
  Clearance at_start, at_end;
  int halvings = 0;
};

// Halves the interval [start, end] (`halvings` deep) depth first, earliest half first, until
// every piece is bounded clear or a sample falls inside the radius.
bool IntervalStaysClear(const PassiveSafetyCheck& check, const OpenInterval& interval,
                        double radius_squared, double tolerance) {
  // One pending interval per depth, plus the pair just split.
  std::array<OpenInterval, PassiveSafetyCheck::kMaxHalvings + 2> pending;
  int count = 0;
  pending[count++] = interval;
  while (count > 0) {
    const OpenInterval piece = pending[--count];
    if (piece.halvings == PassiveSafetyCheck::kMaxHalvings) return false;  // cannot be shown clear
    const int halvings = piece.halvings + 1;
    const DriftState middle = check.transition[halvings] * piece.start;
    const Clearance at_middle = ClearanceOf(middle, radius_squared);
    if (at_middle.value < 0.0) return false;
    if (IntervalLowerBound(check, middle, at_middle, piece.at_end, halvings) < -tolerance) {
      pending[count++] = {middle, piece.end, at_middle, piece.at_end, halvings};
    }
    if (IntervalLowerBound(check, piece.start, piece.at_start, at_middle, halvings) < -tolerance) {
      pending[count++] = {piece.start, middle, piece.at_start, at_middle, halvings};
    }
    SLOSHDOCK_ASSERT(count <= static_cast<int>(pending.size()), "passive safety: pending overflow");
  }
  return true;
}

// n = 0: the drift is the line r + v t; its closest point over [0, horizon] in closed form.
bool LineStaysClear(const PassiveSafetyCheck& check, const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  const double speed_squared = v.squaredNorm();
  const double t = speed_squared > 0.0 ? std::clamp(-r.dot(v) / speed_squared, 0.0, check.horizon) : 0.0;
  return (r + t * v).squaredNorm() >= check.radius * check.radius;
}

}  // namespace

double OrbitPeriod(double mean_motion) {
  return mean_motion > 0.0 ? 2.0 * M_PI / mean_motion : std::numeric_limits<double>::infinity();
}

PassiveSafetyCheck BuildPassiveSafetyCheck(double mean_motion, double radius, double horizon) {
  RequireNonNegative("passive safety mean_motion", mean_motion);
  RequirePositive("passive safety radius", radius);
  if (!(horizon > 0.0) || (std::isinf(horizon) && mean_motion > 0.0)) {
    ThrowOutOfRange("passive safety horizon", horizon,
                    "> 0, finite unless mean_motion = 0 (a straight-line drift)");
  }
  PassiveSafetyCheck check;
  check.mean_motion = mean_motion;
  check.radius = radius;
  check.horizon = horizon;
  if (mean_motion == 0.0) return check;
  check.steps = static_cast<int>(std::ceil(horizon / kLongestStep));
  for (int k = 0; k <= PassiveSafetyCheck::kMaxHalvings; ++k) {
    check.duration[k] = std::ldexp(horizon / check.steps, -k);
    check.transition[k] = CwStateTransition(mean_motion, check.duration[k]);
    check.growth[k] = portable::Exp(3.0 * mean_motion * check.duration[k]);
  }
  return check;
}

bool DriftStaysClear(const PassiveSafetyCheck& check, const Eigen::Vector3d& r_rsw,
                     const Eigen::Vector3d& v_rsw) {
  if (!r_rsw.allFinite() || !v_rsw.allFinite()) return false;
  const double radius_squared = check.radius * check.radius;
  if (r_rsw.squaredNorm() < radius_squared) return false;
  if (check.steps == 0) return LineStaysClear(check, r_rsw, v_rsw);
  // |r|^2 >= radius^2 - tolerance means |r| >= radius - kPassiveSafetyResolution (to first order).
  const double tolerance = 2.0 * check.radius * kPassiveSafetyResolution;
  DriftState start;
  start << r_rsw, v_rsw;
  Clearance at_start = ClearanceOf(start, radius_squared);
  for (int k = 0; k < check.steps; ++k) {
    const DriftState end = check.transition[0] * start;
    const Clearance at_end = ClearanceOf(end, radius_squared);
    if (at_end.value < 0.0) return false;
    if (IntervalLowerBound(check, start, at_start, at_end, 0) < -tolerance &&
        !IntervalStaysClear(check, {start, end, at_start, at_end, 0}, radius_squared, tolerance)) {
      return false;
    }
    start = end;
    at_start = at_end;
  }
  return true;
}

}  // namespace sloshdock::dynamics
