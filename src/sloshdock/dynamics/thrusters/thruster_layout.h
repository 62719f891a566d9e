// On/off thruster layouts of the tanker (12 thrusters, 6-DOF) and of the planar lab platform
// (8 thrusters, 3-DOF), docs/physics.md sections 3 and 6.
//
// A layout is the wrench each thruster produces at full thrust about the body reference point
// (the dry centre of mass), in body axes. Wrenches are [force; torque]: 6-DOF
// [Fx, Fy, Fz, Mx, My, Mz] in [N, N m]; planar [Fx, Fy, Mz].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace sloshdock::dynamics {

// What to do with a thruster whose on-time falls below the minimum impulse bit.
enum class MinImpulsePolicy {
  kRound,  // round the on-time to 0 or to the minimum on-time, whichever is nearer (realistic)
  kExact,  // fire the thruster and its opposite for an extra minimum on-time: exact, costs fuel
};

// User-editable thruster parameters.
struct ThrusterSpec {
  double max_thrust = 10.0;     // thrust of one thruster when on [N]
  double arm = 0.5;             // offset d of each thruster from the axis it fires along [m]
  double min_on_time = 0.01;    // minimum impulse bit as an on-time [s]; 0 disables it
  MinImpulsePolicy min_impulse_policy = MinImpulsePolicy::kRound;
};

// Throws InputError naming the field (prefix + ".max_thrust" etc.) if a value is out of range.
void ValidateThrusterSpec(const ThrusterSpec& spec, const std::string& prefix);
MinImpulsePolicy ParseMinImpulsePolicy(const std::string& field, const std::string& text);
const char* ToString(MinImpulsePolicy policy);

// A thruster layout with kThrusters thrusters and a kDim-dimensional body wrench.
template <int kDim, int kThrusters>
struct ThrusterLayout {
  static constexpr int kWrenchDim = kDim;
  static constexpr int kCount = kThrusters;
  using Wrench = Eigen::Matrix<double, kDim, 1>;
  using OnTimes = Eigen::Matrix<double, kThrusters, 1>;
  using Influence = Eigen::Matrix<double, kDim, kThrusters>;

  ThrusterSpec spec;
  // Column i: wrench of thruster i at full thrust [N; N m], body axes, about the dry CoM.
  Influence influence = Influence::Zero();
  // Thruster positions [m, body] and unit firing directions (body), for logging and checks.
  Eigen::Matrix<double, 3, kThrusters> position = Eigen::Matrix<double, 3, kThrusters>::Zero();
  Eigen::Matrix<double, 3, kThrusters> direction = Eigen::Matrix<double, 3, kThrusters>::Zero();
  // Largest |component| of each wrench axis that the layout can produce alone [N or N m].
  // A normalised action a in [-1, 1]^kDim maps to the wrench a .* wrench_limit.
  Wrench wrench_limit = Wrench::Zero();
  // opposite[i]: the thruster whose influence column is the negative of column i (same
  // position, opposite firing direction). Firing a pair together adds fuel but no wrench.
  std::array<int, kThrusters> opposite{};
};

using TankerThrusterLayout = ThrusterLayout<6, 12>;
using PlanarThrusterLayout = ThrusterLayout<3, 8>;

// Two thrusters per body-axis direction (+x, -x, +y, -y, +z, -z), each pair offset +-arm
// along a second axis (x-firing along y, y-firing along z, z-firing along x), docs/physics.md 3.
// Thruster 4 * axis + 2 * (direction is -) + (offset is -): e.g. 0 fires +x from (0, +arm, 0),
// 3 fires -x from (0, -arm, 0). wrench_limit = [2 F, 2 F, 2 F, 2 arm F, 2 arm F, 2 arm F].
TankerThrusterLayout MakeTankerThrusterLayout(const ThrusterSpec& spec);

// Eight thrusters at the corners of a square of side 2 * spec.arm (default arm 0.15 m gives
// the lab's 0.3 m square), each corner firing tangentially both ways, docs/physics.md section 6.
// Corner k sits at arm * (+-1, +-1) at 45 + 90 k deg; thruster 2 k fires counter-clockwise
// (direction (-y, x) / |p|, torque +sqrt(2) arm F), thruster 2 k + 1 clockwise. Positions and
// directions have z = 0. wrench_limit = [2 sqrt(2) F, 2 sqrt(2) F, 4 sqrt(2) arm F].
PlanarThrusterLayout MakePlanarThrusterLayout(const ThrusterSpec& spec);

}  // namespace sloshdock::dynamics
