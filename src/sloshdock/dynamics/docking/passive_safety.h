// Passive safety of a state (docs/physics.md 5b): whether its free drift, no thrust under the
// Clohessy-Wiltshire equations, stays at least a radius away from the target (the RSW origin)
// over a horizon, one orbit for the keep-out sphere. A point on V-bar at rest is a CW
// equilibrium, so a V-bar hold point outside the sphere is passively safe.
//
// Method. The drift is propagated by the closed-form CW state transition (CwStateTransition,
// orbit/orbit.h) in equal steps of at most 120 s, and each step's interval is bounded from below
// rigorously: with f(t) = |r|^2 - radius^2, its slope f' = 2 r.v known at both ends and a bound
// M on |f''| over the interval, f lies above both end tangents minus M s^2 / 2, and the lower of
// their upper envelope is the interval's bound. M follows from the CW equations alone: with
// rho = |r| and sigma = |v|, |a| <= 3 n^2 rho + 2 n sigma, so w = n rho + sigma grows at most
// as exp(3 n s); then sigma <= W = w(0) exp(3 n tau), rho <= rho(0) + tau W and
// |f''| = 2 |v^2 + r.a| <= 2 (W^2 + rho (3 n^2 rho + 2 n W)). An interval whose bound is below
// zero is halved, and its halves tested again, down to steps of 120 s / 2^24.
//
// The verdict is exact but for a band of kPassiveSafetyResolution about the radius: "not
// clear" is returned only for a drift that was sampled inside the radius; "clear" only when
// the bound shows that the whole drift stays farther than radius - kPassiveSafetyResolution.
// An interval still undecided after the last halving counts as not clear (the bound shrinks by
// 4^24, so that takes a drift of kilometres per second).
// Allocation-free; a few thousand flops for a state that passes well clear.
#pragma once

#include <Eigen/Core>
#include <array>

namespace sloshdock::dynamics {

// Width of the undecided band about the radius [m] (see above).
inline constexpr double kPassiveSafetyResolution = 1e-6;

// The check's constants for one orbit and radius, derived once (docs/design.md rule 1).
struct PassiveSafetyCheck {
  // Halvings of a sampling step while an interval stays undecided.
  static constexpr int kMaxHalvings = 24;

  double mean_motion = 0.0;  // n [rad/s]
  double radius = 0.0;       // [m]
  double horizon = 0.0;      // drift duration [s] (infinite only for n = 0)
  int steps = 0;             // sampling steps over the horizon (0 for n = 0: closed-form line)
  // Phi(step / 2^k), the CW transition over a sampling step halved k times.
  std::array<Eigen::Matrix<double, 6, 6>, kMaxHalvings + 1> transition;
  // Duration of a step halved k times [s], and exp(3 n that duration) [-].
  std::array<double, kMaxHalvings + 1> duration{};
  std::array<double, kMaxHalvings + 1> growth{};
};

// Throws InputError when mean_motion is negative or not finite, radius is not positive, or
// horizon is not positive (an infinite horizon is allowed only with n = 0, where the drift is
// a straight line and its closest approach has a closed form).
PassiveSafetyCheck BuildPassiveSafetyCheck(double mean_motion, double radius, double horizon);

// One orbit, 2 pi / n [s], or infinite for n = 0.
double OrbitPeriod(double mean_motion);

// True when the free drift from position r_rsw [m, RSW] and velocity v_rsw [m/s, RSW] stays at
// distance >= check.radius from the origin over [0, check.horizon] (to the resolution above).
// False for a start inside the radius and for a non-finite state.
bool DriftStaysClear(const PassiveSafetyCheck& check, const Eigen::Vector3d& r_rsw,
                     const Eigen::Vector3d& v_rsw);

}  // namespace sloshdock::dynamics
