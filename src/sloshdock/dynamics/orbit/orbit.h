// Relative translational dynamics of the chaser in the target's RSW (Hill) frame,
// docs/physics.md sections 1-2.
//
// RSW: x radial (away from Earth), y along-track, z orbit normal; origin at the target's centre
// of mass on a circular orbit with mean motion n. The functions return the acceleration of a
// free-falling point relative to the rotating frame (gravity, Coriolis and centrifugal terms);
// the specific thrust force is added by the caller.
#pragma once

#include <Eigen/Core>
#include <string>

namespace sloshdock::dynamics {

enum class OrbitModelKind {
  kClohessyWiltshire,  // linearised relative motion (paper eq. 1), the default truth model
  kTwoBody,            // nonlinear relative two-body motion about a circular target orbit
  kInertial,           // no orbital terms (n = 0): RSW is an inertial frame; for physics tests
};

struct OrbitSpec {
  double altitude = 600e3;              // target circular-orbit altitude [m]
  double mu = 3.986004418e14;           // Earth's gravitational parameter [m^3/s^2]
  double earth_radius = 6378137.0;      // equatorial radius [m]
  OrbitModelKind model = OrbitModelKind::kClohessyWiltshire;
};

// Validated orbit constants.
struct OrbitModel {
  OrbitModelKind kind = OrbitModelKind::kClohessyWiltshire;
  double mu = 0.0;              // [m^3/s^2]
  double semi_major_axis = 0.0; // target orbit radius a = R_E + altitude [m]
  double mean_motion = 0.0;     // n = sqrt(mu / a^3) [rad/s]; 0 for kInertial
};

// Throws InputError naming the field (prefix.altitude, ...) when out of range.
OrbitModel BuildOrbitModel(const OrbitSpec& spec, const std::string& prefix);
OrbitModelKind ParseOrbitModelKind(const std::string& field, const std::string& text);
const char* ToString(OrbitModelKind kind);

// Acceleration [m/s^2, RSW] of a free-falling point at r_rsw [m] with velocity v_rsw [m/s]
// relative to the rotating RSW frame (no thrust).
Eigen::Vector3d RelativeGravityAcceleration(const OrbitModel& orbit, const Eigen::Vector3d& r_rsw,
                                            const Eigen::Vector3d& v_rsw);

// Angular velocity of the RSW frame relative to inertial space, in RSW components [rad/s].
inline Eigen::Vector3d RswFrameRate(const OrbitModel& orbit) {
  return Eigen::Vector3d(0.0, 0.0, orbit.mean_motion);
}

// Closed-form Clohessy-Wiltshire state transition matrix Phi(t) for the state
// [x, y, z, x', y', z'] (RSW): s(t) = Phi(t) s(0) for free motion.
Eigen::Matrix<double, 6, 6> CwStateTransition(double mean_motion, double t);

}  // namespace sloshdock::dynamics
