#include "sloshdock/mpc/planar/planar_mpc.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/mpc/qp/horizon_timing.h"

namespace sloshdock::mpc {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;
using Mat3 = Eigen::Matrix3d;

// Discrete algebraic Riccati equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA by fixed-point
// iteration from P = Q (converges for the stabilisable, detectable double integrator; the
// slowest closed-loop mode decays by about exp(-0.4 dt) per iteration).
Mat6 SolveDare(const Mat6& A, const Mat63& B, const Mat6& Q, const Mat3& R) {
  Mat6 P = Q;
  for (int iteration = 0; iteration < 200000; ++iteration) {
    const Mat3 S = R + B.transpose() * P * B;
    const Eigen::Matrix<double, 3, 6> K = S.ldlt().solve(B.transpose() * P * A);
    Mat6 next = Q + A.transpose() * P * A - (A.transpose() * P * B) * K;
    next = 0.5 * (next + next.transpose());
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = next;
    if (change <= 1e-13 * std::max(1.0, P.cwiseAbs().maxCoeff())) return P;
  }
  SLOSHDOCK_ASSERT(false, "the planar terminal-cost Riccati iteration did not converge");
  return P;
}

// Stage index containing `elapsed` [s] since the plan start, in [0, N - 1].
int StageOf(double elapsed, double stage_dt, int N) {
  return std::clamp(static_cast<int>(std::floor(elapsed / stage_dt + 1e-9)), 0, N - 1);
}

void WriteSolution(const PlanarQpSolution& s, StateWriter* w) {
  w->Value<std::int64_t>(static_cast<std::int64_t>(s.u.size()));
  for (const auto& v : s.x) w->Matrix(v);
  for (const auto& v : s.u) w->Matrix(v);
  for (const auto& v : s.pi) w->Matrix(v);
  for (const auto& v : s.lam_u_lower) w->Matrix(v);
  for (const auto& v : s.lam_u_upper) w->Matrix(v);
}

// Reads into `s`, which already has the planner's structure (rows are empty at every stage).
void ReadSolution(StateReader* r, PlanarQpSolution* s) {
  const auto N = r->Value<std::int64_t>("solution horizon");
  if (N != static_cast<std::int64_t>(s->u.size())) r->Fail("wrong horizon of the planar plan");
  for (auto& v : s->x) r->Matrix("solution x", &v);
  for (auto& v : s->u) r->Matrix("solution u", &v);
  for (auto& v : s->pi) r->Matrix("solution pi", &v);
  for (auto& v : s->lam_u_lower) r->Matrix("solution lam_u_lower", &v);
  for (auto& v : s->lam_u_upper) r->Matrix("solution lam_u_upper", &v);
}

// The fields of the `mpc` section, in the order of configs/tasks/planar_lab_mpc.yaml (horizon,
// stage_dt and replan_period are checked together before the walk, ValidateHorizonTiming).
template <class Fields>
void VisitPlanarMpcFields(Fields& f, PlanarMpcSpec& s) {
  f.Section("mpc", [&] {
    f.Number("horizon", &s.horizon);
    f.Number("stage_dt", &s.stage_dt);
    f.Number("replan_period", &s.replan_period);
    f.Number("position_weight", &s.position_weight, Allowed::Positive());
    f.Number("velocity_weight", &s.velocity_weight, Allowed::NonNegative());
    f.Number("angle_weight", &s.angle_weight, Allowed::Positive());
    f.Number("rate_weight", &s.rate_weight, Allowed::NonNegative());
    f.Number("force_weight", &s.force_weight, Allowed::Positive());
    f.Number("torque_weight", &s.torque_weight, Allowed::Positive());
    f.Number("torque_fraction", &s.torque_fraction, Allowed::InOpen(0.0, 1.0));
    f.Number("solver_tolerance", &s.solver_tolerance, Allowed::In(1e-14, 1e-3));
    f.Number("max_iterations", &s.max_iterations, Allowed::In(1, 10000));
  });
}

constexpr auto kPlanarMpcFields = [](auto& f, PlanarMpcSpec& s) { VisitPlanarMpcFields(f, s); };

}  // namespace

void ValidatePlanarMpcSpec(const PlanarMpcSpec& spec) {
  ValidateHorizonTiming(spec.horizon, spec.stage_dt, spec.replan_period, 1e-3, 10.0, false);
  ValidateSpecFields(spec, kPlanarMpcFields);
}

void ReadPlanarMpcSpec(const ConfigNode& root, PlanarMpcSpec* spec) {
  ReadSpecFields(root, spec, kPlanarMpcFields);
  ValidatePlanarMpcSpec(*spec);
}

std::string PlanarMpcSpecToYaml(const PlanarMpcSpec& spec) {
  return SpecFieldsToYaml(spec, kPlanarMpcFields);
}

PlanarMpcPlanner::PlanarMpcPlanner(const PlanarMpcSpec& spec,
                                   const dynamics::PlanarPlatformModel& platform)
    : spec_(spec) {
  ValidatePlanarMpcSpec(spec_);
  const int N = spec_.horizon;
  const double dt = spec_.stage_dt;
  wrench_limit_ = platform.layout().wrench_limit;
  inverse_mass_ << 0.0, 0.0, 0.0, platform.inverse_mass(), platform.inverse_mass(),
      platform.inverse_inertia();

  // Exact ZOH discretisation of the double integrator.
  A_.setIdentity();
  A_.topRightCorner<3, 3>() = dt * Mat3::Identity();
  B_.setZero();
  for (int i = 0; i < 3; ++i) {
    B_(i, i) = 0.5 * dt * dt * inverse_mass_(3 + i);
    B_(3 + i, i) = dt * inverse_mass_(3 + i);
  }

  // Weights and the LQR terminal cost.
  Mat6 Q = Mat6::Zero();
  Q.diagonal() << spec_.position_weight, spec_.position_weight, spec_.angle_weight,
      spec_.velocity_weight, spec_.velocity_weight, spec_.rate_weight;
  Mat3 R = Mat3::Zero();
  R.diagonal() << spec_.force_weight, spec_.force_weight, spec_.torque_weight;
  terminal_cost_ = SolveDare(A_, B_, Q, R);

  // The QP: no general rows, the input box at heading 0 until the first plan.
  qp_.Resize(N, std::vector<int>(N + 1, 0));
  const Eigen::Vector3d box = InputBox(0.0);
  for (int k = 0; k < N; ++k) {
    qp_.A[k] = A_;
    qp_.B[k] = B_;
    qp_.b[k].setZero();
    qp_.Q[k] = Q;
    qp_.q[k].setZero();
    qp_.R[k] = R;
    qp_.S[k].setZero();
    qp_.r[k].setZero();
    qp_.u_lower[k] = -box;
    qp_.u_upper[k] = box;
  }
  qp_.Q[N] = terminal_cost_;
  qp_.q[N].setZero();

  IpmSettings settings;
  settings.tolerance = spec_.solver_tolerance;
  settings.max_iterations = spec_.max_iterations;
  const QpResult setup = solver_.Setup(qp_, settings);
  SLOSHDOCK_ASSERT(setup.status == QpStatus::kSolved, "the planar MPC QP failed its own setup");
  solver_ready_ = true;

  // Buffers with their final sizes, so that planning never allocates.
  last_solution_.Resize(qp_);
  warm_start_.Resize(qp_);
  plan_.states.assign(N + 1, dynamics::PlanarVector::Zero());
  plan_.wrenches.assign(N, Eigen::Vector3d::Zero());
}

Eigen::Vector3d PlanarMpcPlanner::InputBox(double heading) const {
  const double force_diamond = (1.0 - spec_.torque_fraction) * wrench_limit_(0);
  const double widest = std::max(std::fabs(portable::Cos(heading)), std::fabs(portable::Sin(heading)));
  const double force = force_diamond / (2.0 * widest);
  return Eigen::Vector3d(force, force, spec_.torque_fraction * wrench_limit_(2));
}

void PlanarMpcPlanner::Reset() {
  plan_.valid = false;
  plan_.start_time = 0.0;
  stats_ = PlanarMpcStats();
  last_plan_time_ = -1e300;
}

bool PlanarMpcPlanner::ReplanDue(double t) const {
  return !plan_.valid || t - last_plan_time_ >= spec_.replan_period - 1e-9;
}

QpResult PlanarMpcPlanner::SolveQp(bool warm) {
  solver_.UpdateVectors(qp_);
  if (warm) solver_.WarmStart(warm_start_);
  QpResult result = solver_.Solve();
  // A warm start that leads the interior point astray is retried cold once.
  if (warm && result.status != QpStatus::kSolved && result.status != QpStatus::kInaccurate) {
    ++stats_.cold_retries;
    stats_.total_iterations += result.iterations;
    stats_.total_solve_time_s += result.solve_time_s;
    result = solver_.Solve();
  }
  stats_.total_iterations += result.iterations;
  stats_.total_solve_time_s += result.solve_time_s;
  return result;
}

const QpResult& PlanarMpcPlanner::Plan(double t, const dynamics::PlanarVector& x) {
  SLOSHDOCK_ASSERT(x.allFinite(), "planar MPC planned from a non-finite state");
  ++stats_.plans;
  const int N = spec_.horizon;

  // Initial state with the heading wrapped, and the input box at the measured heading.
  qp_.x0 = x;
  qp_.x0(2) = dynamics::WrapAngle(x(2));
  const Eigen::Vector3d box = InputBox(qp_.x0(2));
  for (int k = 0; k < N; ++k) {
    qp_.u_lower[k] = -box;
    qp_.u_upper[k] = box;
  }

  // Warm start: the previous solution shifted to the new stage times. Its states carry the
  // previous plan's heading branch; a re-wrap of more than pi between plans makes the guess
  // poor but still valid.
  const bool warm = plan_.valid;
  if (warm) {
    const int shift = std::clamp(
        static_cast<int>(std::lround((t - plan_.start_time) / spec_.stage_dt)), 0, N);
    warm_start_ = last_solution_;
    for (int k = 0; k < shift; ++k) ShiftSolution(warm_start_, &warm_start_);
  }
  plan_.result = SolveQp(warm);
  const bool usable = plan_.result.status == QpStatus::kSolved ||
                      plan_.result.status == QpStatus::kInaccurate;
  if (!usable) {
    ++stats_.failures;
    return plan_.result;
  }

  // Accept: keep the solution for the next warm start and store the plan in absolute time.
  last_solution_ = solver_.solution();
  plan_.start_time = t;
  for (int k = 0; k <= N; ++k) plan_.states[k] = last_solution_.x[k];
  for (int k = 0; k < N; ++k) plan_.wrenches[k] = last_solution_.u[k];
  plan_.valid = true;
  last_plan_time_ = t;
  return plan_.result;
}

Eigen::Vector3d PlanarMpcPlanner::Wrench(double t) const {
  if (!plan_.valid) return Eigen::Vector3d::Zero();
  return plan_.wrenches[StageOf(t - plan_.start_time, spec_.stage_dt, spec_.horizon)];
}

Eigen::Vector3d PlanarMpcPlanner::WrenchBody(double t, double heading) const {
  const Eigen::Vector3d floor = Wrench(t);
  const double c = portable::Cos(heading);
  const double s = portable::Sin(heading);
  return Eigen::Vector3d(c * floor(0) + s * floor(1), -s * floor(0) + c * floor(1), floor(2));
}

void PlanarMpcPlanner::Reference(double t, dynamics::PlanarVector* x_hat,
                                 dynamics::PlanarVector* x_hat_dot) const {
  if (!plan_.valid) {
    x_hat->setZero();
    x_hat_dot->setZero();
    return;
  }
  const int N = spec_.horizon;
  const double dt = spec_.stage_dt;
  const double elapsed = t - plan_.start_time;
  const int stage = StageOf(elapsed, dt, N);
  const double tau = std::clamp(elapsed - stage * dt, 0.0, dt);
  const dynamics::PlanarVector& start = plan_.states[stage];
  // Constant acceleration a = M^-1 u over the stage: p + v tau + a tau^2 / 2, v + a tau.
  const Eigen::Vector3d a = inverse_mass_.tail<3>().cwiseProduct(plan_.wrenches[stage]);
  x_hat->head<3>() = start.head<3>() + tau * start.tail<3>() + (0.5 * tau * tau) * a;
  x_hat->tail<3>() = start.tail<3>() + tau * a;
  x_hat_dot->head<3>() = x_hat->tail<3>();
  x_hat_dot->tail<3>() = a;
}

void PlanarMpcPlanner::Save(StateWriter* w) const {
  w->Value<std::int64_t>(spec_.horizon);
  w->Value(plan_.valid);
  w->Value(plan_.start_time);
  for (const auto& v : plan_.states) w->Matrix(v);
  for (const auto& v : plan_.wrenches) w->Matrix(v);
  w->Value(plan_.result.status);
  w->Value(plan_.result.iterations);
  w->Value(plan_.result.primal_residual);
  w->Value(plan_.result.dual_residual);
  w->Value(plan_.result.objective);
  w->Value(plan_.result.max_slack);
  w->Value(plan_.result.solve_time_s);
  w->String(plan_.result.message);
  WriteSolution(last_solution_, w);
  w->Value(last_plan_time_);
  w->Value(stats_.plans);
  w->Value(stats_.failures);
  w->Value(stats_.cold_retries);
  w->Value(stats_.total_iterations);
  w->Value(stats_.total_solve_time_s);
}

void PlanarMpcPlanner::Load(StateReader* r) {
  // Read into copies first, so that a malformed archive leaves the planner as it was.
  if (r->Value<std::int64_t>("planner horizon") != spec_.horizon) {
    r->Fail("planar planner horizon differs from this configuration's");
  }
  PlanarMpcPlan plan = plan_;
  plan.valid = r->Value<bool>("plan valid");
  plan.start_time = r->Value<double>("plan start time");
  for (auto& v : plan.states) r->Matrix("plan state", &v);
  for (auto& v : plan.wrenches) r->Matrix("plan wrench", &v);
  plan.result.status = r->Value<QpStatus>("plan status");
  plan.result.iterations = r->Value<int>("plan iterations");
  plan.result.primal_residual = r->Value<double>("plan primal residual");
  plan.result.dual_residual = r->Value<double>("plan dual residual");
  plan.result.objective = r->Value<double>("plan objective");
  plan.result.max_slack = r->Value<double>("plan max slack");
  plan.result.solve_time_s = r->Value<double>("plan solve time");
  plan.result.message = r->String("plan message");
  PlanarQpSolution solution = last_solution_;
  ReadSolution(r, &solution);
  const double last_plan_time = r->Value<double>("last plan time");
  PlanarMpcStats stats;
  stats.plans = r->Value<int>("plans");
  stats.failures = r->Value<int>("failures");
  stats.cold_retries = r->Value<int>("cold retries");
  stats.total_iterations = r->Value<long>("total iterations");
  stats.total_solve_time_s = r->Value<double>("total solve time");
  plan_ = plan;
  last_solution_ = solution;
  last_plan_time_ = last_plan_time;
  stats_ = stats;
}

}  // namespace sloshdock::mpc
