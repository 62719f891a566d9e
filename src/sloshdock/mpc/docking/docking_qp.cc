#include "sloshdock/mpc/docking/docking_qp.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::mpc {

namespace {
constexpr double kDegree = M_PI / 180.0;
}

DockingQpBuilder::DockingQpBuilder(const MpcSpec& spec,
                                   const dynamics::DockingScenarioSpec& scenario, double mass,
                                   double mean_motion)
    : DockingQpBuilder(spec, scenario, mass, mean_motion, ContactTarget(spec, scenario)) {}

DockingQpBuilder::DockingQpBuilder(const MpcSpec& spec,
                                   const dynamics::DockingScenarioSpec& scenario, double mass,
                                   double mean_motion, const Vector6& target)
    : spec_(spec),
      scenario_(scenario),
      model_(DiscretizeCw(mean_motion, mass, spec.stage_dt)),
      continuous_(CwContinuousModel(mean_motion, mass)),
      target_(target),
      arrival_time_(spec.docking_time) {}

Vector6 DockingQpBuilder::ContactTarget(const MpcSpec& spec,
                                        const dynamics::DockingScenarioSpec& scenario) {
  // Fly to contact: aim past the port plane, still closing along +S.
  Vector6 target = Vector6::Zero();
  target.head<3>() = dynamics::DockedPosition(scenario) +
                     Eigen::Vector3d(0.0, spec.contact_overshoot, 0.0);
  target(4) = spec.contact_speed;
  return target;
}

void DockingQpBuilder::Build(const Vector6& s0, const std::vector<Eigen::Vector3d>& positions,
                             double t, DockingQp* qp) const {
  const int N = spec_.horizon;
  // Structure: stage 0 has no state rows (x0 is fixed); every other stage kRowsPerStage. The
  // l1 input cost gives every stage kRowsPerStage + kL1RowsPerStage rows, the same count at
  // every stage so that a shifted solution warm-starts every row (stage 0's state rows and
  // stage N's input rows are unbounded).
  const bool l1 = spec_.input_cost == InputCost::kL1;
  const int rows_per_stage = kRowsPerStage + (l1 ? kL1RowsPerStage : 0);
  const int first_stage_rows = l1 ? rows_per_stage : 0;
  if (qp->horizon != N || qp->C.size() != static_cast<std::size_t>(N + 1) ||
      qp->C[0].rows() != first_stage_rows || qp->C[N].rows() != rows_per_stage) {
    std::vector<int> rows(N + 1, rows_per_stage);
    rows[0] = first_stage_rows;
    qp->Resize(N, rows);
  }
  qp->x0 = s0;

  // Cost: ||s - s_f||^2_Omega (the factor 1/2 of the QP form is absorbed as 2 Omega), ||u||^2_R.
  Eigen::Matrix<double, 6, 1> omega_diagonal;
  omega_diagonal << Eigen::Vector3d::Constant(spec_.position_weight),
      Eigen::Vector3d::Constant(spec_.velocity_weight);
  const Matrix6 stage_weight = 2.0 * omega_diagonal.asDiagonal().toDenseMatrix();
  const Matrix6 terminal_weight = spec_.terminal_weight_factor * stage_weight;
  // Arrival mode: the stage nearest the arrival time (the last one if it lies beyond).
  const int arrival_stage =
      std::clamp(static_cast<int>(std::lround((arrival_time_ - t) / spec_.stage_dt)), 1, N);
  for (int k = 0; k <= N; ++k) {
    // Shrinking horizon: stages at or after the docking time are weighted as terminal.
    if (spec_.mode == HorizonMode::kArrival) {
      qp->Q[k] = k == arrival_stage ? terminal_weight : k < arrival_stage ? stage_weight : Matrix6::Zero();
    } else {
      const bool terminal = k == N || (spec_.mode == HorizonMode::kShrinking &&
                                       t + k * spec_.stage_dt >= arrival_time_);
      qp->Q[k] = terminal ? terminal_weight : stage_weight;
    }
    qp->q[k] = -qp->Q[k] * target_;
  }
  for (int k = 0; k < N; ++k) {
    qp->A[k] = model_.A;
    qp->B[k] = model_.B;
    qp->b[k].setZero();
    qp->R[k] = 2.0 * (l1 ? spec_.l1_force_quadratic_weight : spec_.force_weight) *
               Eigen::Matrix3d::Identity();
    qp->S[k].setZero();
    qp->r[k].setZero();
    qp->u_lower[k].setConstant(-spec_.max_force);
    qp->u_upper[k].setConstant(spec_.max_force);
  }

  // The l1 input cost: per axis one soft row u_i in [0, 0] whose exact-penalty slacks are
  // the positive and negative parts of u_i, priced at l1_force_weight per N s of impulse.
  if (l1) {
    // Stage 0's state rows: unbounded (x0 is fixed).
    qp->C[0].setZero();
    qp->D[0].setZero();
    qp->lower[0].setConstant(-kInfinity);
    qp->upper[0].setConstant(kInfinity);
    qp->soft_l1[0].setConstant(spec_.slack_l1);
    qp->soft_l2[0].setConstant(spec_.slack_l2);
    for (int k = 0; k <= N; ++k) {
      for (int i = 0; i < kL1RowsPerStage; ++i) {
        const int row = kRowsPerStage + i;
        qp->C[k].row(row).setZero();
        qp->D[k].row(row).setZero();
        qp->D[k](row, i) = k < N ? 1.0 : 0.0;
        qp->lower[k](row) = k < N ? 0.0 : -kInfinity;
        qp->upper[k](row) = k < N ? 0.0 : kInfinity;
        qp->soft_l1[k](row) = spec_.l1_force_weight * spec_.stage_dt;
        qp->soft_l2[k](row) = 0.0;
      }
    }
  }

  // State rows, convexified about the linearisation positions.
  const dynamics::DockingScenarioSpec& sc = scenario_;
  const double pyramid = portable::Tan(sc.corridor_half_angle_deg * kDegree) / std::sqrt(2.0);
  const Eigen::Vector3d& apex = sc.target_port;
  // The box inscribed in the speed ball: the same share 1/sqrt(3) on every axis, or, with
  // speed_box_axial_share a, a on S (the approach axis) and sqrt((1 - a^2) / 2) on R and W.
  Eigen::Vector3d speed_scale = Eigen::Vector3d::Constant((1.0 - spec_.speed_margin) / std::sqrt(3.0));
  if (spec_.speed_box_axial_share > 0.0) {
    const double a = spec_.speed_box_axial_share;
    const double lateral = std::sqrt((1.0 - a * a) / 2.0);
    speed_scale = (1.0 - spec_.speed_margin) * Eigen::Vector3d(lateral, a, lateral);
  }
  for (int k = 1; k <= N; ++k) {
    // The state rows are the first kRowsPerStage rows of the stage.
    auto c = qp->C[k].topRows<kRowsPerStage>();
    auto lo = qp->lower[k].head<kRowsPerStage>();
    auto up = qp->upper[k].head<kRowsPerStage>();
    c.setZero();
    qp->D[k].topRows<kRowsPerStage>().setZero();
    lo.setConstant(-kInfinity);
    up.setConstant(kInfinity);
    qp->soft_l1[k].head<kRowsPerStage>().setConstant(spec_.slack_l1);
    qp->soft_l2[k].head<kRowsPerStage>().setConstant(spec_.slack_l2);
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
        c.block<1, 3>(row, 0) = -sc.speed_limit_slope * speed_scale(i) * port_normal.transpose();
        if (norm <= sc.keep_out_radius + spec_.activation_margin) {
          up(row) = (sc.speed_limit_base - sc.speed_limit_slope * port_normal.dot(apex)) * speed_scale(i);
        }
      }
    }
  }
}

double DockingQpBuilder::StateRowSlack(const DockingQpSolution& solution) const {
  double slack = 0.0;
  for (int k = 1; k < static_cast<int>(solution.slack_lower.size()); ++k) {
    slack = std::max({slack, solution.slack_lower[k].head<kRowsPerStage>().maxCoeff(),
                      solution.slack_upper[k].head<kRowsPerStage>().maxCoeff()});
  }
  return slack;
}

}  // namespace sloshdock::mpc
