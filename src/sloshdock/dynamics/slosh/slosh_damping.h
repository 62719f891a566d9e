// Viscous damping of the first slosh mode in a spherical tank: the NASA SP-106 (Mikishev)
// correlation of PHYSICS.md section 4. An extrapolation to low g; keep it overridable.
#pragma once

namespace sloshdock::dynamics {

// Liquid depth h [m] of a sphere of radius R [m] filled to `volume_fraction` in (0, 1)
// (spherical cap V = pi h^2 (3R - h) / 3), solved by bisection to machine precision.
double SphereFillHeight(double radius, double volume_fraction);

// SP-106 damping ratio zeta [-] for radius R [m], kinematic viscosity nu [m^2/s], liquid depth
// h [m] and apparent acceleration a [m/s^2] (floored at 1e-3), clamped to [0.005, 0.3].
double SphereSloshDampingRatio(double radius, double kinematic_viscosity, double fill_height,
                               double acceleration);

}  // namespace sloshdock::dynamics
