#include "sloshdock/mpc/docking/mpc_planner.h"

#include <algorithm>
#include <cmath>

namespace sloshdock::mpc {

namespace {

// The transfer phase's planner settings: coarse shrinking-horizon stages, the l1 input cost,
// and the gate weights as the terminal weights (the stage weights before the arrival are a
// millionth of them: a faint pull that keeps the plan unique without paying for haste).
MpcSpec TransferSpec(const MpcSpec& spec) {
  constexpr double kTerminalFactor = 1e6;
  MpcSpec t = spec;
  t.input_cost = InputCost::kL1;
  t.horizon = spec.transfer_horizon;
  t.stage_dt = spec.transfer_stage_dt;
  t.replan_period = spec.transfer_replan_period;
  t.max_speed = spec.transfer_max_speed;
  t.mode = HorizonMode::kArrival;
  t.terminal_weight_factor = kTerminalFactor;
  t.position_weight = spec.gate_position_weight / kTerminalFactor;
  t.velocity_weight = spec.gate_velocity_weight / kTerminalFactor;
  t.transfer_distance = 0.0;
  return t;
}

bool HasTransfer(const MpcSpec& spec) {
  return spec.input_cost == InputCost::kL1 && spec.transfer_distance > 0.0;
}

// The final approach after a transfer flies on at most the gate speed per axis: it enters at
// that speed and only slows down from there (a planner free to speed up again pays twice).
// Its input cost is approach_input_cost (the 1-norm's deadband costs contact precision).
MpcSpec FinalApproachSpec(const MpcSpec& spec) {
  MpcSpec f = spec;
  if (HasTransfer(spec)) {
    f.max_speed = std::min(spec.max_speed, std::max(std::min(spec.gate_speed, spec.transfer_speed), 0.01));
    f.input_cost = spec.approach_input_cost;
  }
  return f;
}

}  // namespace

MpcPlanner::MpcPlanner(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                       double mass, double mean_motion)
    : MpcPlanner(spec, FinalApproachSpec(spec), scenario, mass, mean_motion,
                 DockingQpBuilder::ContactTarget(spec, scenario)) {
  ValidateMpcSpec(spec);
  if (HasTransfer(spec)) {
    const MpcSpec transfer = TransferSpec(spec);
    transfer_.reset(new MpcPlanner(transfer, transfer, scenario, mass, mean_motion,
                                   GateState(spec, scenario)));
  }
}

MpcPlanner::MpcPlanner(const MpcSpec& spec, const MpcSpec& builder_spec,
                       const dynamics::DockingScenarioSpec& scenario, double mass,
                       double mean_motion, const Vector6& target)
    : spec_(spec), scenario_(scenario), builder_(builder_spec, scenario, mass, mean_motion, target) {
  const CwContinuous& c = builder_.continuous_model();
  augmented_.topLeftCorner<6, 6>() = c.A;
  augmented_.topRightCorner<6, 3>() = c.B;
}

IpmSettings MpcPlanner::SolverSettings() const {
  IpmSettings settings;
  settings.tolerance = spec_.solver_tolerance;
  settings.max_iterations = spec_.max_iterations;
  return settings;
}

MpcPlanner::~MpcPlanner() = default;

Vector6 MpcPlanner::GateState(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario) {
  Vector6 gate = Vector6::Zero();
  gate.head<3>() = dynamics::DockedPosition(scenario) - Eigen::Vector3d(0.0, spec.transfer_distance, 0.0);
  // Never faster than the transfer's mean speed: a transfer that had to speed up at its end
  // for the gate would pay for it twice (the final approach brakes again).
  gate(4) = std::min(spec.gate_speed, spec.transfer_speed);
  return gate;
}

void MpcPlanner::PrepareStorage(double t, const Vector6& s) {
  // Everything the first plan of this phase would allocate: the QP, the solver's workspace,
  // the solutions and the plan (so that the handover from the transfer allocates nothing).
  LinearisationPositions(t, s, &positions_);
  builder_.Build(s, positions_, t, &qp_);
  if (spec_.backend == QpBackend::kRiccatiIpm && !solver_ready_) {
    solver_ready_ = riccati_.Setup(qp_, SolverSettings()).status != QpStatus::kInvalidInput;
    last_solution_ = riccati_.solution();
    accepted_ = last_solution_;
    warm_start_ = last_solution_;
  }
  plan_.states.reserve(spec_.horizon + 1);
  plan_.forces.reserve(spec_.horizon);
}

MpcPlannerStats MpcPlanner::stats() const {
  if (!transfer_) return stats_;
  MpcPlannerStats total = stats_;
  const MpcPlannerStats& t = transfer_->stats_;
  total.plans += t.plans;
  total.qp_solves += t.qp_solves;
  total.failures += t.failures;
  total.cold_retries += t.cold_retries;
  total.total_iterations += t.total_iterations;
  total.total_solve_time_s += t.total_solve_time_s;
  total.max_slack = std::max(total.max_slack, t.max_slack);
  return total;
}

void MpcPlanner::UpdatePhase(double t, const Vector6& s) {
  if (!transfer_) return;
  const Eigen::Vector3d docked = dynamics::DockedPosition(scenario_);
  const double distance = (s.head<3>() - docked).norm();
  if (!phase_decided_) {
    // Farther out than the gate (with a metre to spare): fly the transfer, arriving at the gate
    // after the distance to it at transfer_speed (at least one transfer stage).
    phase_decided_ = true;
    transfer_active_ = distance > spec_.transfer_distance + 1.0;
    if (transfer_active_) {
      PrepareStorage(t, s);
      const Vector6 gate = GateState(spec_, scenario_);
      const double to_gate = (s.head<3>() - gate.head<3>()).norm();
      // A whole number of transfer stages, so that re-plans every stage keep the gate on a stage.
      const double stages = std::max(1.0, std::ceil(to_gate / spec_.transfer_speed / spec_.transfer_stage_dt));
      transfer_->builder_.SetArrivalTime(t + stages * spec_.transfer_stage_dt);
    }
    return;
  }
  // Hand over to the final approach at the gate, or at the arrival time wherever it is.
  if (transfer_active_ &&
      (distance <= spec_.transfer_distance + 1.0 || t >= transfer_->builder_.arrival_time())) {
    transfer_active_ = false;
  }
}

namespace {

void SaveResult(const QpResult& r, StateWriter* out) {
  out->Value(r.status);
  out->Value(r.iterations);
  out->Value(r.primal_residual);
  out->Value(r.dual_residual);
  out->Value(r.objective);
  out->Value(r.max_slack);
  out->Value(r.solve_time_s);
  out->String(r.message);
}

void LoadResult(StateReader* in, QpResult* r) {
  r->status = in->Value<QpStatus>("qp status");
  if (static_cast<int>(r->status) < 0 || static_cast<int>(r->status) > static_cast<int>(QpStatus::kInvalidInput)) {
    in->Fail("bad qp status");
  }
  r->iterations = in->Value<int>("qp iterations");
  r->primal_residual = in->Value<double>("qp residual");
  r->dual_residual = in->Value<double>("qp residual");
  r->objective = in->Value<double>("qp objective");
  r->max_slack = in->Value<double>("qp slack");
  r->solve_time_s = in->Value<double>("qp time");
  r->message = in->String("qp message");
}

void SaveSolution(const DockingQpSolution& s, StateWriter* out) {
  out->Matrices(s.x);
  out->Matrices(s.u);
  out->Matrices(s.pi);
  out->Matrices(s.lam_u_lower);
  out->Matrices(s.lam_u_upper);
  out->Matrices(s.lam_lower);
  out->Matrices(s.lam_upper);
  out->Matrices(s.slack_lower);
  out->Matrices(s.slack_upper);
}

void LoadSolution(StateReader* in, DockingQpSolution* s) {
  in->Matrices("solution x", &s->x);
  in->Matrices("solution u", &s->u);
  in->Matrices("solution pi", &s->pi);
  in->Matrices("solution multipliers", &s->lam_u_lower);
  in->Matrices("solution multipliers", &s->lam_u_upper);
  in->Matrices("solution multipliers", &s->lam_lower);
  in->Matrices("solution multipliers", &s->lam_upper);
  in->Matrices("solution slacks", &s->slack_lower);
  in->Matrices("solution slacks", &s->slack_upper);
}

}  // namespace

void MpcPlanner::Save(StateWriter* out) const {
  out->Value(plan_.start_time);
  out->Value(plan_.stage_dt);
  out->Matrices(plan_.states);
  out->Matrices(plan_.forces);
  SaveResult(plan_.result, out);
  out->Value(plan_.valid);
  SaveSolution(last_solution_, out);
  out->Value(stats_);
  out->Value(last_plan_time_);
  // The transfer phase (planners without one keep the format of earlier versions).
  if (transfer_) {
    out->Value(transfer_active_);
    out->Value(phase_decided_);
    out->Value(transfer_->builder_.arrival_time());
    transfer_->Save(out);
  }
}

void MpcPlanner::Load(StateReader* in) {
  plan_.start_time = in->Value<double>("plan start");
  plan_.stage_dt = in->Value<double>("plan stage");
  in->Matrices("plan states", &plan_.states);
  in->Matrices("plan forces", &plan_.forces);
  LoadResult(in, &plan_.result);
  plan_.valid = in->Value<bool>("plan valid");
  if (plan_.valid && (static_cast<int>(plan_.states.size()) != spec_.horizon + 1 ||
                      static_cast<int>(plan_.forces.size()) != spec_.horizon)) {
    in->Fail("plan length differs from mpc.horizon");
  }
  LoadSolution(in, &last_solution_);
  accepted_in_sync_ = false;
  stats_ = in->Value<MpcPlannerStats>("planner counters");
  last_plan_time_ = in->Value<double>("last plan time");
  if (transfer_) {
    transfer_active_ = in->Value<bool>("transfer phase");
    phase_decided_ = in->Value<bool>("transfer phase decided");
    transfer_->builder_.SetArrivalTime(in->Value<double>("transfer arrival time"));
    transfer_->Load(in);
  }
}

bool MpcPlanner::ReplanDue(double t) const {
  if (transfer_active_) return transfer_->ReplanDue(t);
  return !plan_.valid || t - last_plan_time_ >= spec_.replan_period - 1e-9;
}

bool MpcPlanner::ReplanDue(double t, const Vector6& s) const {
  if (ReplanDue(t)) return true;
  if (!transfer_active_) return false;
  Vector6 planned, unused;
  transfer_->Reference(t, &planned, &unused);
  return (s.head<3>() - planned.head<3>()).cwiseAbs().maxCoeff() > spec_.transfer_tube_position ||
         (s.tail<3>() - planned.tail<3>()).cwiseAbs().maxCoeff() > spec_.transfer_tube_speed;
}

void MpcPlanner::LinearisationPositions(double t, const Vector6& s,
                                        std::vector<Eigen::Vector3d>* out) const {
  const int N = spec_.horizon;
  out->assign(N + 1, s.head<3>());
  if (!plan_.valid) return;
  for (int k = 0; k <= N; ++k) {
    const double stage_time = t + k * spec_.stage_dt - plan_.start_time;
    const int index = std::clamp(static_cast<int>(std::lround(stage_time / spec_.stage_dt)), 0, N);
    (*out)[k] = plan_.states[index].head<3>();
  }
}

QpResult MpcPlanner::SolveQp(bool warm) {
  QpResult result;
  if (spec_.backend == QpBackend::kRiccatiIpm) {
    if (!solver_ready_) {
      result = riccati_.Setup(qp_, SolverSettings());
      if (result.status == QpStatus::kInvalidInput) return result;
      solver_ready_ = true;
    } else {
      // The planner's own problems: the settings were checked once and Plan() checks the state.
      riccati_.UpdateProblem(qp_, false);
    }
    if (warm) riccati_.WarmStart(warm_start_);
    result = riccati_.Solve();
    // A warm start that leads the interior point astray is retried cold once.
    if (warm && result.status != QpStatus::kSolved && result.status != QpStatus::kInaccurate) {
      ++stats_.cold_retries;
      stats_.total_iterations += result.iterations;
      stats_.total_solve_time_s += result.solve_time_s;
      riccati_.UpdateProblem(qp_, false);
      result = riccati_.Solve();
    }
    last_solution_ = riccati_.solution();
  } else {
    if (!solver_ready_) {
      IpoptQpSettings settings;
      settings.tolerance = spec_.solver_tolerance;
      settings.max_iterations = std::max(spec_.max_iterations, 200);
      result = ipopt_.Setup(qp_, settings);
      if (result.status == QpStatus::kInvalidInput) return result;
      solver_ready_ = true;
    } else {
      ipopt_.UpdateProblem(qp_);
    }
    if (warm) ipopt_.WarmStart(warm_start_);
    result = ipopt_.Solve();
    last_solution_ = ipopt_.solution();
  }
  // The l1 input rows are soft rows too; what the plan's slack reports is the state rows'.
  if (builder_.spec().input_cost == InputCost::kL1) result.max_slack = builder_.StateRowSlack(last_solution_);
  ++stats_.qp_solves;
  stats_.total_iterations += result.iterations;
  stats_.total_solve_time_s += result.solve_time_s;
  return result;
}

void MpcPlanner::StoreSolution(double t, const DockingQpSolution& solution) {
  plan_.start_time = t;
  plan_.stage_dt = spec_.stage_dt;
  plan_.states.assign(solution.x.begin(), solution.x.end());
  plan_.forces.assign(solution.u.begin(), solution.u.end());
  plan_.valid = true;
}

const QpResult& MpcPlanner::Plan(double t, const Vector6& s) {
  if (s.allFinite() && std::isfinite(t)) UpdatePhase(t, s);
  if (transfer_active_) return transfer_->Plan(t, s);
  ++stats_.plans;
  if (!s.allFinite() || !std::isfinite(t)) {
    // What the solver's validation would say of the problem built from it.
    ++stats_.failures;
    plan_.result = QpResult();
    plan_.result.status = QpStatus::kInvalidInput;
    plan_.result.message = "x0 is not finite";
    return plan_.result;
  }
  const bool first = !plan_.valid;
  // Warm start from the previous solution shifted to the new stage times.
  const int shift = first ? 0
                          : static_cast<int>(std::lround((t - plan_.start_time) / spec_.stage_dt));
  // After every Plan() accepted_ equals last_solution_ (copied into existing storage: no
  // allocation after the first plan); only a fresh or re-loaded planner needs the copy.
  if (!accepted_in_sync_) accepted_ = last_solution_;
  accepted_in_sync_ = true;
  if (!first) {
    warm_start_ = accepted_;
    for (int k = 0; k < shift; ++k) ShiftSolution(warm_start_, &warm_start_);
  }

  // The first plan re-convexifies about its own solution a few times.
  const int rounds = first ? spec_.initial_rounds : 1;
  for (int round = 0; round < rounds; ++round) {
    LinearisationPositions(t, s, &positions_);
    builder_.Build(s, positions_, t, &qp_);
    const bool warm = !first || round > 0;
    if (first && round > 0) warm_start_ = last_solution_;
    plan_.result = SolveQp(warm);
    const bool usable = plan_.result.status == QpStatus::kSolved ||
                        plan_.result.status == QpStatus::kInaccurate;
    if (!usable) {
      ++stats_.failures;
      // Keep the last accepted plan (it is defined in absolute time) and its solution.
      last_solution_ = accepted_;
      return plan_.result;
    }
    stats_.max_slack = std::max(stats_.max_slack, plan_.result.max_slack);
    accepted_ = last_solution_;
    StoreSolution(t, last_solution_);
  }
  last_plan_time_ = t;
  return plan_.result;
}

Eigen::Vector3d MpcPlanner::Force(double t) const {
  if (transfer_active_) return transfer_->Force(t);
  if (!plan_.valid) return Eigen::Vector3d::Zero();
  const int N = static_cast<int>(plan_.forces.size());
  const int stage = std::clamp(static_cast<int>(std::floor((t - plan_.start_time) / plan_.stage_dt + 1e-9)),
                               0, N - 1);
  return plan_.forces[stage];
}

void MpcPlanner::Reference(double t, Vector6* s_hat, Vector6* s_hat_dot) const {
  if (transfer_active_) return transfer_->Reference(t, s_hat, s_hat_dot);
  if (!plan_.valid) {
    s_hat->setZero();
    s_hat_dot->setZero();
    return;
  }
  const int N = static_cast<int>(plan_.forces.size());
  const double elapsed = t - plan_.start_time;
  const int stage = std::clamp(static_cast<int>(std::floor(elapsed / plan_.stage_dt + 1e-9)), 0, N - 1);
  const double tau = std::clamp(elapsed - stage * plan_.stage_dt, 0.0, plan_.stage_dt * (N - stage));
  const CwContinuous& c = builder_.continuous_model();
  const Eigen::Vector3d& u = plan_.forces[stage];
  if (tau <= 0.0) {
    *s_hat = plan_.states[stage];
  } else {
    // Exact ZOH propagation from the stage start over tau (allocation-free).
    using Matrix9 = Eigen::Matrix<double, 9, 9>;
    if (tau != reference_tau_) {
      reference_transition_ = MatrixExponential<Matrix9>(augmented_ * tau);
      reference_tau_ = tau;
    }
    const Matrix9& e = reference_transition_;
    *s_hat = e.topLeftCorner<6, 6>() * plan_.states[stage] + e.topRightCorner<6, 3>() * u;
  }
  *s_hat_dot = c.A * (*s_hat) + c.B * u;
}

}  // namespace sloshdock::mpc
