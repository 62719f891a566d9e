// Viscous damping of the first slosh mode in a spherical tank: the NASA SP-106 (Mikishev)
// correlation of docs/physics.md section 4. An extrapolation to low g; keep it overridable.
#pragma once

#include <Eigen/Core>

namespace sloshdock::dynamics {

// Liquid depth h [m] of a sphere of radius R [m] filled to `volume_fraction` in (0, 1)
// (spherical cap V = pi h^2 (3R - h) / 3), solved by bisection to machine precision.
double SphereFillHeight(double radius, double volume_fraction);

// SP-106 damping ratio zeta [-] for radius R [m], kinematic viscosity nu [m^2/s], liquid depth
// h [m] and apparent acceleration a [m/s^2] (floored at 1e-3), clamped to [0.005, 0.3].
double SphereSloshDampingRatio(double radius, double kinematic_viscosity, double fill_height,
                               double acceleration);

// The hinge coefficient of the pendulum's damping law at apparent acceleration a [m/s^2]:
// c(a) = c_ref (max(a, floor) / a_ref)^exponent. Exponent 0 is a constant coefficient (a linear
// viscous hinge, exactly c_ref); 0.5 keeps the damping ratio constant at every acceleration (c
// grows with the pendulum's frequency sqrt(a / L1)); SP-106's ratio falls as a^-0.18, i.e. 0.32.
double HingeDampingAtAcceleration(double reference_coefficient, double exponent, double reference_acceleration,
                                  double floor_acceleration, double acceleration);

// The hinge's damping torque on the rod for its swing rate relative to the tank (perpendicular
// to the rod) [rad/s]: -(c + c2 |w|) w with the linear coefficient c [N m s/rad] and the
// quadratic one c2 [N m s^2/rad^2]. With c2 = 0 no norm is taken (the simulator's hot path).
inline Eigen::Vector3d HingeDampingTorque(double linear, double quadratic, const Eigen::Vector3d& swing_rate) {
  if (quadratic == 0.0) return -linear * swing_rate;
  return -(linear + quadratic * swing_rate.norm()) * swing_rate;
}

}  // namespace sloshdock::dynamics
