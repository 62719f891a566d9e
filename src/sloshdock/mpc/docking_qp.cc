#include "sloshdock/mpc/docking_qp.h"

#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::mpc {

namespace {
constexpr double kDegree = M_PI / 180.0;
}

DockingQpBuilder::DockingQpBuilder(const MpcSpec& spec,
                                   const dynamics::DockingScenarioSpec& scenario, double mass,
                                   double mean_motion)
    : spec_(spec),
      scenario_(scenario),
      model_(DiscretizeCw(mean_motion, mass, spec.stage_dt)),
      continuous_(CwContinuousModel(mean_motion, mass)) {
  // Fly to contact: aim past the port plane, still closing along +S.
  target_.head<3>() = dynamics::DockedPosition(scenario) +
                      Eigen::Vector3d(0.0, spec.contact_overshoot, 0.0);
  target_(4) = spec.contact_speed;
}

void DockingQpBuilder::Build(const Vector6& s0, const std::vector<Eigen::Vector3d>& positions,
                             double t, DockingQp* qp) const {
  const int N = spec_.horizon;
  // Structure: stage 0 has no state rows (x0 is fixed); every other stage kRowsPerStage.
  if (qp->horizon != N || qp->C.size() != static_cast<std::size_t>(N + 1) ||
      qp->C[1].rows() != kRowsPerStage) {
    std::vector<int> rows(N + 1, kRowsPerStage);
    rows[0] = 0;
    qp->Resize(N, rows);
  }
  qp->x0 = s0;

  // Cost: ||s - s_f||^2_Omega (the factor 1/2 of the QP form is absorbed as 2 Omega), ||u||^2_R.
  Eigen::Matrix<double, 6, 1> omega_diagonal;
  omega_diagonal << Eigen::Vector3d::Constant(spec_.position_weight),
      Eigen::Vector3d::Constant(spec_.velocity_weight);
  const Matrix6 stage_weight = 2.0 * omega_diagonal.asDiagonal().toDenseMatrix();
  const Matrix6 terminal_weight = spec_.terminal_weight_factor * stage_weight;
  for (int k = 0; k <= N; ++k) {
    // Shrinking horizon: stages at or after the docking time are weighted as terminal.
    const bool terminal = k == N || (spec_.mode == HorizonMode::kShrinking &&
                                     t + k * spec_.stage_dt >= spec_.docking_time);
    qp->Q[k] = terminal ? terminal_weight : stage_weight;
    qp->q[k] = -qp->Q[k] * target_;
  }
  for (int k = 0; k < N; ++k) {
    qp->A[k] = model_.A;
    qp->B[k] = model_.B;
    qp->b[k].setZero();
    qp->R[k] = 2.0 * spec_.force_weight * Eigen::Matrix3d::Identity();
    qp->S[k].setZero();
    qp->r[k].setZero();
    qp->u_lower[k].setConstant(-spec_.max_force);
    qp->u_upper[k].setConstant(spec_.max_force);
  }

  // State rows, convexified about the linearisation positions.
  const dynamics::DockingScenarioSpec& sc = scenario_;
  const double pyramid = portable::Tan(sc.corridor_half_angle_deg * kDegree) / std::sqrt(2.0);
  const Eigen::Vector3d& apex = sc.target_port;
  const double speed_scale = (1.0 - spec_.speed_margin) / std::sqrt(3.0);
  const double speed_slope = sc.speed_limit_slope * speed_scale;
  for (int k = 1; k <= N; ++k) {
    DockingQp::MatCX& c = qp->C[k];
    Eigen::VectorXd& lo = qp->lower[k];
    Eigen::VectorXd& up = qp->upper[k];
    c.setZero();
    lo.setConstant(-kInfinity);
    up.setConstant(kInfinity);
    qp->soft_l1[k].setConstant(spec_.slack_l1);
    qp->soft_l2[k].setConstant(spec_.slack_l2);
    const Eigen::Vector3d& p = positions.at(static_cast<std::size_t>(k));

    // Rows 0-5: zone box and per-axis speed bound.
    for (int i = 0; i < 3; ++i) {
      c(i, i) = 1.0;
      lo(i) = sc.zone_min(i) + spec_.constraint_margin;
      up(i) = sc.zone_max(i) - spec_.constraint_margin;
      c(3 + i, 3 + i) = 1.0;
      lo(3 + i) = -spec_.max_speed;
      up(3 + i) = spec_.max_speed;
    }
    // Rows 6-9: corridor pyramid +-(x - a_x) + t (y - a_y) <= 0 and the same in z.
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      c(6 + side, 0) = sign;
      c(6 + side, 1) = pyramid;
      c(8 + side, 2) = sign;
      c(8 + side, 1) = pyramid;
    }
    // Row 10: tangent half-space of the keep-out sphere.
    const double norm = p.norm();
    const Eigen::Vector3d normal = norm > 1e-9 ? Eigen::Vector3d(p / norm) : Eigen::Vector3d(0, -1, 0);
    c.block<1, 3>(10, 0) = normal.transpose();
    // Corridor rows for a stage inside the pyramid near the sphere, the tangent half-space
    // otherwise (far from the sphere the corridor is not required).
    const Eigen::Vector3d from_apex = p - apex;
    const bool in_pyramid = std::fabs(from_apex.x()) <= -pyramid * from_apex.y() &&
                            std::fabs(from_apex.z()) <= -pyramid * from_apex.y();
    if (in_pyramid && norm <= sc.keep_out_radius + spec_.activation_margin) {
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;
        up(6 + side) = sign * apex.x() + pyramid * apex.y();
        up(8 + side) = sign * apex.z() + pyramid * apex.y();
      }
    } else {
      lo(10) = sc.keep_out_radius + spec_.constraint_margin;
    }
    // Rows 11-16: speed limit near the target, about the direction from the port.
    const Eigen::Vector3d from_port = p - apex;
    const Eigen::Vector3d port_normal =
        from_port.norm() > 1e-9 ? Eigen::Vector3d(from_port.normalized()) : Eigen::Vector3d(0, -1, 0);
    for (int i = 0; i < 3; ++i) {
      for (int side = 0; side < 2; ++side) {
        const int row = 11 + 2 * i + side;
        c(row, 3 + i) = side == 0 ? 1.0 : -1.0;
        c.block<1, 3>(row, 0) = -speed_slope * port_normal.transpose();
        if (norm <= sc.keep_out_radius + spec_.activation_margin) {
          up(row) = (sc.speed_limit_base - sc.speed_limit_slope * port_normal.dot(apex)) * speed_scale;
        }
      }
    }
  }
}

}  // namespace sloshdock::mpc
