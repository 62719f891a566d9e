// Time-varying state of the tanker (docs/physics.md section 1) and its packing into the integrator's
// state vector.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sloshdock::dynamics {

struct TankerState {
  double time = 0.0;                                       // [s]
  Eigen::Vector3d r_rsw = Eigen::Vector3d::Zero();         // dry CoM position [m, RSW]
  Eigen::Vector3d v_rsw = Eigen::Vector3d::Zero();         // its velocity relative to RSW [m/s, RSW]
  Eigen::Quaterniond q_rsw_body = Eigen::Quaterniond::Identity();  // body -> RSW (rotation.h)
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();        // inertial angular velocity [rad/s, body]
  // Unit vector from the tank centre to the slosh mass [-, body]; no singularity anywhere.
  Eigen::Vector3d pendulum_direction_body = Eigen::Vector3d(-1.0, 0.0, 0.0);
  // Inertial angular velocity of the pendulum rod [rad/s, body], perpendicular to the direction.
  Eigen::Vector3d pendulum_rate_body = Eigen::Vector3d::Zero();
};

// Integrator vector: [r(3), v(3), q(4, scalar last), w(3), u(3), Omega(3)].
using TankerVector = Eigen::Matrix<double, 19, 1>;

inline TankerVector PackTankerState(const TankerState& s) {
  TankerVector x;
  x.segment<3>(0) = s.r_rsw;
  x.segment<3>(3) = s.v_rsw;
  x.segment<4>(6) = s.q_rsw_body.coeffs();
  x.segment<3>(10) = s.w_body;
  x.segment<3>(13) = s.pendulum_direction_body;
  x.segment<3>(16) = s.pendulum_rate_body;
  return x;
}

inline void UnpackTankerState(const TankerVector& x, TankerState* s) {
  s->r_rsw = x.segment<3>(0);
  s->v_rsw = x.segment<3>(3);
  s->q_rsw_body.coeffs() = x.segment<4>(6);
  s->w_body = x.segment<3>(10);
  s->pendulum_direction_body = x.segment<3>(13);
  s->pendulum_rate_body = x.segment<3>(16);
}

}  // namespace sloshdock::dynamics
