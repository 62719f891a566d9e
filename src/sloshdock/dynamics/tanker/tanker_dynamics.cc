#include "sloshdock/dynamics/tanker/tanker_dynamics.h"

#include <Eigen/Cholesky>

#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/math/rotation.h"

// Derivation of the coupled equations (body components throughout; ' is the time derivative
// of body components; the frame of the equations is the local free-fall frame, so gravity does
// not appear).
//
//   Dry CoM O: inertial acceleration a. Hub point masses m_k at p_k rigid with the body.
//   Slosh mass m1 at p1 = b + L1 u, u' = (Omega - w) x u, Omega = rod inertial rate,
//   beta = Omega' + w x Omega its inertial angular acceleration:
//     a1 = a + alpha x b + w x (w x b) + L1 (beta x u + Omega x (Omega x u)).
//   The massless rod carries force F = m1 a1 to the mass and the hinge torque tau_d (on the rod,
//   tau_d = -c (Omega - w) projected perpendicular to u); the rod's torque balance about the
//   hinge gives L1 u x F = tau_d. The tank receives -F at b and -tau_d.
//   Hub linear:   m_hub (a + ...) + m1 a1 = F_thrust
//   Hub angular:  I_hub alpha + w x I_hub w + h x a + m1 b x a1 = tau_thrust - tau_d
//   Pendulum:     m1 L1 u x a1 = tau_d, and u . beta = 0 (added as m1 L1^2 u (u . beta)).
//   Collecting the unknowns [a, alpha, beta] gives the symmetric system
//     [ m I      -[h]x    -m1 L1 [u]x       ] [a    ]   [F - w x (w x h) - m1 L1 Omega x (Omega x u)      ]
//     [ [h]x      I_T     -m1 L1 [b]x [u]x  ] [alpha] = [tau - tau_d - w x I_T w - m1 L1 b x (Omega x (Omega x u))]
//     [ m1L1[u]x -m1L1[u]x[b]x   m1 L1^2 I  ] [beta ]   [tau_d - m1 L1 u x (w x (w x b)) - m1 L1^2 u x (Omega x (Omega x u))]
//   with m = M + m_L, h = hub first moment (pendulum mass at its hinge), I_T = hub inertia.

namespace sloshdock::dynamics {

namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

}  // namespace

void TankerDerivative(const TankerModel& model, const TankerVector& x, const TankerWrench& applied,
                      TankerVector* dx, SloshLoads* loads) {
  TankerDerivative(model, x, applied, model.slosh.hinge_damping, dx, loads);
}

void TankerDerivative(const TankerModel& model, const TankerVector& x, const TankerWrench& applied,
                      double hinge_damping, TankerVector* dx, SloshLoads* loads) {
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector4d q = x.segment<4>(6);
  const Eigen::Vector3d w = x.segment<3>(10);
  const Eigen::Vector3d u = x.segment<3>(13);
  const Eigen::Vector3d rod_rate = x.segment<3>(16);
  const Eigen::Vector3d& b = model.tank_offset;
  const Eigen::Vector3d& h = model.hub_first_moment;
  const Eigen::Matrix3d body_to_rsw =
      Eigen::Quaterniond(q(3), q(0), q(1), q(2)).toRotationMatrix();

  // Hub right-hand side: thrust and the hub's own centripetal / gyroscopic terms.
  Vector6 hub_rhs;
  hub_rhs.head<3>() = applied.head<3>() - w.cross(w.cross(h));
  hub_rhs.tail<3>() = applied.tail<3>() - w.cross(model.hub_inertia * w);

  Eigen::Vector3d a_body;
  Eigen::Vector3d alpha_body;
  Eigen::Vector3d beta_body = Eigen::Vector3d::Zero();
  if (model.pendulum_free) {
    const double m1 = model.slosh.slosh_mass;
    const double length = model.slosh.pendulum_length;
    const double m1l = m1 * length;
    // Hinge damping torque on the rod, opposing the rod's motion relative to the tank.
    const Eigen::Vector3d relative_rate = rod_rate - w;
    const Eigen::Vector3d swing_rate = relative_rate - u * u.dot(relative_rate);
    const Eigen::Vector3d damping_torque =
        HingeDampingTorque(hinge_damping, model.slosh.quadratic_damping, swing_rate);
    const Eigen::Vector3d rod_centripetal = rod_rate.cross(rod_rate.cross(u));

    hub_rhs.head<3>() -= m1l * rod_centripetal;
    hub_rhs.tail<3>() += -damping_torque - m1l * b.cross(rod_centripetal);
    const Eigen::Vector3d pendulum_rhs = damping_torque - m1l * u.cross(w.cross(w.cross(b))) -
                                         m1l * length * u.cross(rod_centripetal);

    // Coupling block C (3x6) and the Schur complement S = m1 L1^2 I - C A^-1 C^T.
    const Eigen::Matrix3d skew_u = math::Skew(u);
    Matrix36 coupling;
    coupling.leftCols<3>() = m1l * skew_u;
    coupling.rightCols<3>() = -m1l * skew_u * math::Skew(b);
    const Eigen::Matrix<double, 6, 3> inverse_times_coupling_t =
        model.hub_mass_matrix_inverse * coupling.transpose();
    const Eigen::Matrix3d schur =
        m1l * length * Eigen::Matrix3d::Identity() - coupling * inverse_times_coupling_t;
    const Vector6 hub_only = model.hub_mass_matrix_inverse * hub_rhs;
    beta_body = schur.llt().solve(pendulum_rhs - coupling * hub_only);
    const Vector6 hub_acceleration = hub_only - inverse_times_coupling_t * beta_body;
    a_body = hub_acceleration.head<3>();
    alpha_body = hub_acceleration.tail<3>();

    if (loads != nullptr) {
      // Reaction of the slosh mass on the tank through the hinge, and its moment about the dry CoM.
      const Eigen::Vector3d a1 = a_body + alpha_body.cross(b) + w.cross(w.cross(b)) +
                                 length * (beta_body.cross(u) + rod_centripetal);
      loads->force_body = -m1 * a1;
      loads->torque_body = b.cross(loads->force_body) - damping_torque;
    }
  } else {
    const Vector6 hub_acceleration = model.hub_mass_matrix_inverse * hub_rhs;
    a_body = hub_acceleration.head<3>();
    alpha_body = hub_acceleration.tail<3>();
    if (loads != nullptr) {
      // A locked slosh mass moves with the hub; a rigid liquid has none (m1 = 0).
      const Eigen::Vector3d p1 = b + model.slosh.pendulum_length * model.slosh.frozen_direction;
      const Eigen::Vector3d a1 = a_body + alpha_body.cross(p1) + w.cross(w.cross(p1));
      loads->force_body = -model.slosh.slosh_mass * a1;
      loads->torque_body = p1.cross(loads->force_body);
    }
  }

  // Kinematics and the orbit: the RSW frame turns at n about its z axis.
  dx->segment<3>(0) = v;
  dx->segment<3>(3) = RelativeGravityAcceleration(model.orbit, x.segment<3>(0), v) +
                      body_to_rsw * a_body;
  dx->segment<4>(6) = AttitudeDerivative(q, body_to_rsw, w, model.orbit.mean_motion);
  dx->segment<3>(10) = alpha_body;
  if (model.pendulum_free) {
    dx->segment<3>(13) = (rod_rate - w).cross(u);
    dx->segment<3>(16) = beta_body - w.cross(rod_rate);
  } else {
    // Locked liquid: the direction is fixed in the body and the rod turns with the hub.
    dx->segment<3>(13).setZero();
    dx->segment<3>(16) = alpha_body;
  }
}

void ProjectTankerConstraints(const TankerModel& model, TankerVector* x) {
  x->segment<4>(6).normalize();
  if (model.pendulum_free) {
    x->segment<3>(13).normalize();
    const Eigen::Vector3d u = x->segment<3>(13);
    x->segment<3>(16) -= u * u.dot(x->segment<3>(16));
  } else {
    x->segment<3>(13) = model.slosh.frozen_direction;
    x->segment<3>(16) = x->segment<3>(10);
  }
}

Eigen::Vector3d PendulumRelativeRate(const TankerState& state) {
  return state.pendulum_rate_body - state.w_body;
}

TankerInvariants ComputeTankerInvariants(const TankerModel& model, const TankerState& s) {
  const Eigen::Matrix3d c = s.q_rsw_body.normalized().toRotationMatrix();
  const Eigen::Vector3d frame_rate = RswFrameRate(model.orbit);
  const Eigen::Vector3d& b = model.tank_offset;
  const Eigen::Vector3d w = s.w_body;

  // The system as point masses plus the dry body's own inertia: dry CoM, m0 at the tank
  // centre, m1 at the pendulum bob (locked position for a frozen liquid, at the centre if rigid).
  const Eigen::Vector3d bob_body =
      model.pendulum_free
          ? Eigen::Vector3d(b + model.slosh.pendulum_length * s.pendulum_direction_body)
          : Eigen::Vector3d(b + model.slosh.pendulum_length * model.slosh.frozen_direction);
  const Eigen::Vector3d bob_velocity_body =
      model.pendulum_free
          ? Eigen::Vector3d(w.cross(b) + model.slosh.pendulum_length *
                                             s.pendulum_rate_body.cross(s.pendulum_direction_body))
          : Eigen::Vector3d(w.cross(bob_body));
  const double masses[3] = {model.dry_mass, model.slosh.fixed_mass, model.slosh.slosh_mass};
  const Eigen::Vector3d positions[3] = {s.r_rsw, s.r_rsw + c * b, s.r_rsw + c * bob_body};
  // Velocities in the non-rotating frame: the dry CoM's is its RSW velocity plus n x r; the
  // rates w and Omega are already inertial, so the body-fixed offsets need no frame term.
  const Eigen::Vector3d v_origin = s.v_rsw + frame_rate.cross(s.r_rsw);
  const Eigen::Vector3d velocities[3] = {v_origin, v_origin + c * w.cross(b),
                                         v_origin + c * bob_velocity_body};

  TankerInvariants out;
  double total_mass = 0.0;
  for (int k = 0; k < 3; ++k) {
    total_mass += masses[k];
    out.center_of_mass += masses[k] * positions[k];
    out.linear_momentum += masses[k] * velocities[k];
    out.kinetic_energy += 0.5 * masses[k] * velocities[k].squaredNorm();
  }
  out.center_of_mass /= total_mass;
  // Dry body spin: inertial angular velocity w (body), inertia about the dry CoM.
  out.angular_momentum = c * (model.dry_inertia * w);
  out.kinetic_energy += 0.5 * w.dot(model.dry_inertia * w);
  for (int k = 0; k < 3; ++k) {
    out.angular_momentum +=
        (positions[k] - out.center_of_mass).cross(masses[k] * velocities[k]);
  }
  return out;
}

}  // namespace sloshdock::dynamics
