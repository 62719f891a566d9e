// Receding-horizon (or shrinking-horizon) MPC docking planner: re-plans the docking QP every
// replan_period from the measured state, warm-started from the previous plan, and provides
// the reference trajectory s_hat(t), s_hat'(t) on any time grid (needed by the RL-MPC reward,
// paper eq. 16) and the planned force.
#pragma once

#include <memory>
#include <vector>

#include "sloshdock/common/state_archive.h"
#include "sloshdock/mpc/docking/docking_qp.h"
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

namespace sloshdock::mpc {

struct MpcPlan {
  double start_time = 0.0;              // time of stage 0 [s]
  double stage_dt = 0.0;                // [s]
  std::vector<Vector6> states;          // s_k, k = 0..N (dry CoM [r, v], RSW)
  std::vector<Eigen::Vector3d> forces;  // u_k, k = 0..N-1 [N, RSW]
  QpResult result;                      // of the last solve
  bool valid = false;                   // a usable plan exists
};

// Counters over the planner's life.
struct MpcPlannerStats {
  int plans = 0;               // Plan() calls
  int qp_solves = 0;           // QP solves (several per plan on the first one)
  int failures = 0;            // solves whose status was not solved / inaccurate
  int cold_retries = 0;        // warm-started solves that failed and were re-solved cold
  long total_iterations = 0;
  double total_solve_time_s = 0.0;
  double max_slack = 0.0;      // largest soft-constraint slack any accepted plan used
};

// With input_cost l1 and transfer_distance > 0 the planner has two phases (mpc_spec.h): the
// far-range fuel-optimal transfer to the approach gate (a second planner of its own, the
// transfer, with a shrinking horizon of coarse stages) and then the final approach to contact.
// Plan, Force, Reference, plan() and last_qp() are those of the phase in flight.
class MpcPlanner {
 public:
  // mass [kg] of the vehicle with rigid liquid, mean_motion [rad/s].
  MpcPlanner(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario, double mass,
             double mean_motion);
  ~MpcPlanner();

  // Plans from state s (dry CoM [r, v], RSW) at time t [s]. Returns the last QP result; on a
  // failed solve the previous plan is kept (shifted in time) and the failure is counted.
  const QpResult& Plan(double t, const Vector6& s);
  // True when no plan exists or replan_period has passed since the last plan.
  bool ReplanDue(double t) const;
  // The same, and during the transfer also when the state s (dry CoM [r, v], RSW) has left the
  // tube about the plan (mpc.transfer_tube_position, mpc.transfer_tube_speed): the transfer
  // re-plans rarely, so a disturbance is answered when it shows, not at the next stage.
  bool ReplanDue(double t, const Vector6& s) const;
  // Planned force at time t [N, RSW] (zero without a plan; the last stage's beyond it).
  Eigen::Vector3d Force(double t) const;
  // Reference state and its time derivative at time t (exact CW propagation inside a stage).
  void Reference(double t, Vector6* s_hat, Vector6* s_hat_dot) const;

  // The planner's time-varying state (plan, last solution for the warm start, counters), so a
  // checkpointed episode resumes bit-identically. Load throws InputError on a foreign string.
  void Save(StateWriter* out) const;
  void Load(StateReader* in);

  const MpcPlan& plan() const { return active().plan_; }
  // Counters over both phases.
  MpcPlannerStats stats() const;
  const DockingQp& last_qp() const { return active().qp_; }
  const DockingQpBuilder& builder() const { return active().builder_; }
  // True while the far-range transfer is the phase in flight.
  bool in_transfer() const { return transfer_active_; }

  // The approach gate of `spec` (dry CoM [r, v], RSW): transfer_distance behind the docked
  // position along -S, closing at gate_speed.
  static Vector6 GateState(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario);

 private:
  // A planner of one phase (no transfer of its own): settings `spec`, its QP built with
  // `builder_spec` (the final approach's speed bound and input cost) toward `target`.
  MpcPlanner(const MpcSpec& spec, const MpcSpec& builder_spec,
             const dynamics::DockingScenarioSpec& scenario, double mass, double mean_motion,
             const Vector6& target);
  // The interior point's settings from mpc.solver_tolerance and mpc.max_iterations.
  IpmSettings SolverSettings() const;
  const MpcPlanner& active() const { return transfer_active_ ? *transfer_ : *this; }
  // Decides at the first plan whether the transfer flies, and when it hands over.
  void UpdatePhase(double t, const Vector6& s);
  // Allocates this planner's QP, solver workspace, solutions and plan for state s at time t.
  void PrepareStorage(double t, const Vector6& s);

  QpResult SolveQp(bool warm);
  void StoreSolution(double t, const DockingQpSolution& solution);
  // The linearisation positions for a plan at time t: the previous plan at the new stage
  // times, or the current position everywhere for the first plan.
  void LinearisationPositions(double t, const Vector6& s, std::vector<Eigen::Vector3d>* out) const;

  MpcSpec spec_;
  dynamics::DockingScenarioSpec scenario_;
  DockingQpBuilder builder_;
  // The far-range transfer (null without one; its builder holds the arrival time at the gate),
  // whether it is in flight, and whether the first plan has decided that.
  std::unique_ptr<MpcPlanner> transfer_;
  bool transfer_active_ = false;
  bool phase_decided_ = false;
  DockingQp qp_;
  DockingQpSolution warm_start_;
  RiccatiIpmSolver<6, 3> riccati_;
  IpoptOcpQpSolver<6, 3> ipopt_;
  bool solver_ready_ = false;
  MpcPlan plan_;
  DockingQpSolution last_solution_;
  DockingQpSolution accepted_;  // the last accepted solution during Plan() (scratch)
  bool accepted_in_sync_ = false;  // accepted_ == last_solution_ (true after every Plan())
  MpcPlannerStats stats_;
  double last_plan_time_ = -1e300;
  std::vector<Eigen::Vector3d> positions_;
  // Continuous CW model augmented with the input, for the exact propagation in Reference().
  Eigen::Matrix<double, 9, 9> augmented_ = Eigen::Matrix<double, 9, 9>::Zero();
  // The last ZOH transition exp(augmented_ tau) that Reference() computed, and its tau: the
  // control instants fall at the same few offsets into a stage, so it is mostly reused.
  mutable double reference_tau_ = -1.0;
  mutable Eigen::Matrix<double, 9, 9> reference_transition_ = Eigen::Matrix<double, 9, 9>::Zero();
};

}  // namespace sloshdock::mpc
