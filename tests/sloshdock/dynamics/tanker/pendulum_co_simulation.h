// A slosh-load provider for tests (slosh/slosh_load_provider.h): the project's own equivalent
// pendulum, integrated on its own and driven by the hub's motion, a co-simulation of the model
// that the coupled tanker integrates inside its RK4 step.
#pragma once

#include <Eigen/Core>

#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/dynamics/slosh/slosh_load_provider.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"

namespace sloshdock::dynamics::testing {

// The equivalent pendulum of docs/physics.md 4 integrated on its own (RK4), the hub's motion
// interpolated linearly over each substep; the hub carries m0 = m_L - m1 rigidly.
class PendulumCoSimulation : public SloshLoadProvider {
 public:
  explicit PendulumCoSimulation(const TankerModel& model)
      : m1_(model.slosh.slosh_mass),
        length_(model.slosh.pendulum_length),
        damping_(model.slosh.hinge_damping),
        b_(model.tank_offset),
        rigid_(model.slosh.fixed_mass) {}
  double rigid_liquid_mass() const override { return rigid_; }
  SloshLoads Start(const Eigen::Vector3d& direction, const Eigen::Vector3d& rate,
                   const HubMotion& motion) override {
    u_ = direction;
    omega_ = rate;
    return LoadsAt(motion.acceleration_start, motion.rate_start, motion.angular_acceleration_start);
  }
  SloshLoads Advance(const HubMotion& motion) override {
    if (motion.substep == last_substep_) {  // a re-call: the substep again from its start
      u_ = u_start_;
      omega_ = omega_start_;
    }
    last_substep_ = motion.substep;
    u_start_ = u_;
    omega_start_ = omega_;
    ++calls;
    const double h = motion.end_time - motion.start_time;
    auto hub_at = [&](double s, Eigen::Vector3d* a, Eigen::Vector3d* w, Eigen::Vector3d* alpha) {
      *a = (1 - s) * motion.acceleration_start + s * motion.acceleration_end;
      *w = (1 - s) * motion.rate_start + s * motion.rate_end;
      *alpha = (1 - s) * motion.angular_acceleration_start + s * motion.angular_acceleration_end;
    };
    // RK4 on (u, Omega).
    using State = Eigen::Matrix<double, 6, 1>;
    auto derivative = [&](double s, const State& y) {
      Eigen::Vector3d a, w, alpha;
      hub_at(s, &a, &w, &alpha);
      const Eigen::Vector3d u = y.head<3>(), omega = y.tail<3>();
      State dy;
      dy.head<3>() = (omega - w).cross(u);
      dy.tail<3>() = Beta(u, omega, a, w, alpha) - w.cross(omega);
      return dy;
    };
    State y;
    y << u_, omega_;
    const State k1 = derivative(0.0, y);
    const State k2 = derivative(0.5, y + 0.5 * h * k1);
    const State k3 = derivative(0.5, y + 0.5 * h * k2);
    const State k4 = derivative(1.0, y + h * k3);
    y += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    u_ = y.head<3>().normalized();
    omega_ = y.tail<3>() - u_ * u_.dot(y.tail<3>());
    return LoadsAt(motion.acceleration_end, motion.rate_end, motion.angular_acceleration_end);
  }
  int calls = 0;

 private:
  Eigen::Vector3d DampingTorque(const Eigen::Vector3d& u, const Eigen::Vector3d& omega, const Eigen::Vector3d& w) const {
    const Eigen::Vector3d relative = omega - w;
    return HingeDampingTorque(damping_, 0.0, relative - u * u.dot(relative));
  }
  Eigen::Vector3d Beta(const Eigen::Vector3d& u, const Eigen::Vector3d& omega, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& w, const Eigen::Vector3d& alpha) const {
    const Eigen::Vector3d a_centre = a + alpha.cross(b_) + w.cross(w.cross(b_));
    return DampingTorque(u, omega, w) / (m1_ * length_ * length_) - u.cross(a_centre) / length_;
  }
  SloshLoads LoadsAt(const Eigen::Vector3d& a, const Eigen::Vector3d& w, const Eigen::Vector3d& alpha) const {
    const Eigen::Vector3d a_centre = a + alpha.cross(b_) + w.cross(w.cross(b_));
    const Eigen::Vector3d beta = Beta(u_, omega_, a, w, alpha);
    const Eigen::Vector3d a1 = a_centre + length_ * (beta.cross(u_) + omega_.cross(omega_.cross(u_)));
    SloshLoads loads;
    loads.force_body = -m1_ * a1;
    loads.torque_body = b_.cross(loads.force_body) - DampingTorque(u_, omega_, w);
    return loads;
  }

  double m1_, length_, damping_;
  Eigen::Vector3d b_;
  double rigid_;
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitX(), omega_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_start_, omega_start_;
  long last_substep_ = -2;
};

}  // namespace sloshdock::dynamics::testing
