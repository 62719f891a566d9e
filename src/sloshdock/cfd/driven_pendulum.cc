#include "sloshdock/cfd/driven_pendulum.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"

namespace sloshdock::cfd {

namespace {

struct RodState {
  Eigen::Vector3d u = Eigen::Vector3d(-1.0, 0.0, 0.0);  // unit direction [-, body]
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();      // inertial rod rate [rad/s, body]
};

// Rod angular acceleration and the damping torque on the rod, for the tank kinematics k.
void RodAcceleration(const PendulumParameters& p, const RodState& x, const TankKinematics& k,
                     Eigen::Vector3d* beta, Eigen::Vector3d* damping_torque) {
  const Eigen::Vector3d relative = x.omega - k.w_body;
  const double c = dynamics::HingeDampingAtAcceleration(p.hinge_damping, p.damping_exponent, p.reference_acceleration,
                                                        p.damping_floor_acceleration, k.accel_body.norm());
  *damping_torque = dynamics::HingeDampingTorque(c, p.quadratic_damping, relative - x.u * x.u.dot(relative));
  *beta = *damping_torque / (p.slosh_mass * p.length * p.length) - x.u.cross(k.accel_body) / p.length;
}

RodState Derivative(const PendulumParameters& p, const RodState& x, const TankKinematics& k) {
  Eigen::Vector3d beta, damping_torque;
  RodAcceleration(p, x, k, &beta, &damping_torque);
  RodState d;
  d.u = (x.omega - k.w_body).cross(x.u);
  d.omega = beta - k.w_body.cross(x.omega);
  return d;
}

RodState Add(const RodState& x, const RodState& d, double h) {
  RodState y;
  y.u = x.u + h * d.u;
  y.omega = x.omega + h * d.omega;
  return y;
}

LiquidLoads Loads(const PendulumParameters& p, const RodState& x, const TankKinematics& k, double time) {
  LiquidLoads out;
  out.time = time;
  out.accel = k.accel_body;
  const double m0 = p.liquid_mass - p.slosh_mass;
  Eigen::Vector3d beta = Eigen::Vector3d::Zero(), damping_torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d relative_accel = Eigen::Vector3d::Zero();
  if (p.slosh_mass > 0.0) {
    RodAcceleration(p, x, k, &beta, &damping_torque);
    relative_accel = p.length * (beta.cross(x.u) + x.omega.cross(x.omega.cross(x.u)));
  }
  // The slosh mass pulls with -m1 a1 at the hinge, the fixed mass with -m0 a_c; the hinge
  // damping reacts on the tank with -tau_d.
  out.slosh_force = -p.slosh_mass * relative_accel;
  out.force = -m0 * k.accel_body - p.slosh_mass * (k.accel_body + relative_accel);
  out.torque = p.tank_offset.cross(out.force) - damping_torque;
  return out;
}

}  // namespace

PendulumParameters PendulumParametersOf(const dynamics::TankerModel& model) {
  PendulumParameters p;
  p.liquid_mass = model.slosh.liquid_mass;
  p.slosh_mass = model.slosh.slosh_mass;
  p.length = model.slosh.pendulum_length;
  p.hinge_damping = model.slosh.hinge_damping;
  p.damping_exponent = model.slosh.damping_exponent;
  p.reference_acceleration = model.slosh.reference_acceleration;
  p.damping_floor_acceleration = model.slosh.damping_floor_acceleration;
  p.quadratic_damping = model.slosh.quadratic_damping;
  p.tank_offset = model.tank_offset;
  return p;
}

double HingeDampingFromRatio(double damping_ratio, double slosh_mass, double length,
                             double reference_acceleration) {
  return 2.0 * damping_ratio * slosh_mass * length * length * std::sqrt(reference_acceleration / length);
}

std::vector<LiquidLoads> ReplayPendulum(const TankMotion& motion, const PendulumParameters& params,
                                        const Eigen::Vector3d& direction_body,
                                        const Eigen::Vector3d& relative_rate_body,
                                        const std::vector<double>& times, double max_step) {
  SLOSHDOCK_ASSERT(params.length > 0.0 && params.slosh_mass >= 0.0, "pendulum parameters");
  RodState x;
  x.u = direction_body.normalized();
  double t = motion.start_time();
  x.omega = motion.At(t).w_body + relative_rate_body;
  x.omega -= x.u * x.u.dot(x.omega);

  std::vector<LiquidLoads> out;
  out.reserve(times.size());
  for (double target : times) {
    SLOSHDOCK_ASSERT(target >= t - 1e-9 && target <= motion.end_time() + 1e-9, "sample time order");
    // RK4 up to the sample time, then restore |u| = 1 and Omega . u = 0 as the simulator does.
    while (target - t > 1e-12 && params.slosh_mass > 0.0) {
      const double h = std::min(max_step, target - t);
      const TankKinematics k0 = motion.At(t), k1 = motion.At(t + 0.5 * h), k2 = motion.At(t + h);
      const RodState d1 = Derivative(params, x, k0);
      const RodState d2 = Derivative(params, Add(x, d1, 0.5 * h), k1);
      const RodState d3 = Derivative(params, Add(x, d2, 0.5 * h), k1);
      const RodState d4 = Derivative(params, Add(x, d3, h), k2);
      x.u += h / 6.0 * (d1.u + 2.0 * d2.u + 2.0 * d3.u + d4.u);
      x.omega += h / 6.0 * (d1.omega + 2.0 * d2.omega + 2.0 * d3.omega + d4.omega);
      x.u.normalize();
      x.omega -= x.u * x.u.dot(x.omega);
      t += h;
    }
    t = std::max(t, target);
    out.push_back(Loads(params, x, motion.At(target), target));
  }
  return out;
}

}  // namespace sloshdock::cfd
