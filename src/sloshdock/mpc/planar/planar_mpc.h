// MPC path planner of the planar Zero-G lab platform (docs/physics.md sections 6 and 7): the same
// structure as the docking planner (paper eq. 5) on the 3-DOF double integrator.
//
// Model. State x = [x, y, theta, vx, vy, omega] [m, m, rad, m/s, m/s, rad/s] in the lab frame,
// input u = [Fx, Fy, tau] [N, N, N m], the wrench in the floor (lab) frame, held constant over
// a stage of stage_dt (zero-order hold). The exact discretisation of x'' = M^-1 u with
// M = diag(m, m, I) is
//   A = [I3, dt I3; 0, I3],   B = [dt^2 / 2 M^-1; dt M^-1],
// so no matrix exponential is needed anywhere (the same closed form propagates the reference
// inside a stage). The floor slope, the actuation delay and the rotation of the body force with
// the heading inside a stage are disturbances the re-planning absorbs.
//
// Heading. The platform state counts whole turns; the planner wraps the measured heading to
// (-pi, pi] at plan time, so the plan always turns the short way to theta = 0. Plan states are
// in these wrapped coordinates: compare them with a state through WrapAngle(theta - theta_hat).
//
// Cost. sum_k ||x_k||^2_Q + ||u_k||^2_R over k = 0..N-1 (target pose = origin, theta 0, at rest)
// plus ||x_N||^2_P with P the solution of the discrete algebraic Riccati equation of (A, B, Q,
// R): the unconstrained infinite-horizon cost-to-go, so that the finite horizon behaves like
// the infinite-horizon LQR whenever the input box is inactive at the end of the horizon.
// (Stage costs carry a factor 1/2 in OcpQp; all weights are scaled alike, which does not change
// the minimiser.)
//
// Input box (docs/physics.md 7: a box set by the 8 thrusters at the current heading; the shape
// is chosen here). The eight tangential corner thrusters of MakePlanarThrusterLayout fire along the
// four body diagonals, two per direction with opposite torques, so the body forces they give
// without torque fill the diamond |Fx_b| + |Fy_b| <= L_F (L_F = wrench_limit(0) = 2 sqrt(2) F)
// and the pure torques |tau| <= L_tau (wrench_limit(2)). A share torque_fraction = beta of the
// wrench set is kept for torque: {|F_b|_1 <= (1 - beta) L_F, |tau| <= beta L_tau} lies inside the
// thrusters' wrench set (a convex combination of a zero-torque and a pure-torque point). In the
// floor frame the force diamond is rotated by the heading theta; the largest axis-aligned box
// inside it is the square |Fx|, |Fy| <= (1 - beta) L_F / (2 max(|cos theta|, |sin theta|)),
// between (1 - beta) sqrt(2) F at theta = 0 and (1 - beta) 2 F at 45 deg. Every stage of a plan
// uses the box at the heading measured at plan time (the plan is re-made every replan_period;
// the allocation scales a command that the heading change has pushed outside the set).
//
// Use: Plan(t, x) when ReplanDue(t); then Wrench(t) / WrenchBody(t, heading) give the command
// and Reference(t, ...) the nominal trajectory x_hat(t) and its derivative (the RL-MPC reward,
// paper eq. 16). Nothing allocates in Plan(), Reference() or the wrench getters after the first
// Plan() (the solver is set up, and every buffer sized, by the constructor and the first plan).
// Not thread-safe; copyable (the copy owns its own solver).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/state_archive.h"
#include "sloshdock/dynamics/planar/planar_platform.h"
#include "sloshdock/mpc/qp/ocp_qp.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

namespace sloshdock::mpc {

struct PlanarMpcSpec {
  int horizon = 50;               // N stages (50 x 0.1 s = 5 s, plus the LQR terminal cost)
  double stage_dt = 0.1;          // stage length [s] (the platform's control step)
  double replan_period = 0.1;     // time between re-plans [s], a whole multiple of stage_dt
  double position_weight = 1.0;   // Q on x and y [1/m^2]
  double velocity_weight = 4.0;   // Q on vx and vy [s^2/m^2]
  double angle_weight = 1.0;      // Q on theta [1/rad^2]
  double rate_weight = 2.0;       // Q on omega [s^2/rad^2]
  double force_weight = 0.16;     // R on Fx and Fy [1/N^2]
  double torque_weight = 10.0;    // R on tau [1/(N m)^2]
  // Share of the thrusters' wrench set kept for torque (see the header comment), in (0, 1) [-].
  double torque_fraction = 0.25;
  double solver_tolerance = 1e-9; // RiccatiIpmSolver tolerance [-]
  int max_iterations = 50;        // RiccatiIpmSolver iteration limit per solve
};
// With the defaults the unconstrained closed loop has natural frequency 0.5 rad/s and damping
// 0.87 in translation (kp = sqrt(1 / 0.16) = 2.5 N/m on 10 kg) and 1.03 rad/s, damping 1.0 in
// rotation (sqrt(1 / 10) = 0.32 N m/rad on 0.3 kg m^2).

// Throws InputError naming the field ("mpc.horizon") with its value and the allowed range.
void ValidatePlanarMpcSpec(const PlanarMpcSpec& spec);
// Reads the `mpc` section of `root` when present (keys = the field names) and validates.
void ReadPlanarMpcSpec(const ConfigNode& root, PlanarMpcSpec* spec);
// The `mpc` section, every field, as YAML.
std::string PlanarMpcSpecToYaml(const PlanarMpcSpec& spec);

using PlanarQp = OcpQp<6, 3>;
using PlanarQpSolution = OcpQpSolution<6, 3>;

// A plan in absolute time.
struct PlanarMpcPlan {
  double start_time = 0.0;                       // time of stage 0 [s]
  std::vector<dynamics::PlanarVector> states;    // x_k, k = 0..N (heading wrapped at k = 0)
  std::vector<Eigen::Vector3d> wrenches;         // u_k, k = 0..N-1 [N, N, N m, floor frame]
  QpResult result;                               // of the last solve
  bool valid = false;                            // a usable plan exists
};

struct PlanarMpcStats {
  int plans = 0;               // Plan() calls
  int failures = 0;            // plans whose solve was not solved / inaccurate (plan kept)
  int cold_retries = 0;        // warm-started solves re-done cold
  long total_iterations = 0;
  double total_solve_time_s = 0.0;
};

class PlanarMpcPlanner {
 public:
  // Validates `spec` (InputError) and precomputes A, B, the weights and the terminal cost for
  // the mass, inertia and thrusters of `platform`; sets up the solver.
  PlanarMpcPlanner(const PlanarMpcSpec& spec, const dynamics::PlanarPlatformModel& platform);

  // Plans from the (measured) state x at time t [s]. On a failed solve the previous plan is
  // kept (it is defined in absolute time) and the failure counted. Returns the solve's result.
  const QpResult& Plan(double t, const dynamics::PlanarVector& x);
  // Forgets the plan and the counters (a new episode); the solver stays set up. No allocation.
  void Reset();
  // True when no plan exists or replan_period has passed since the last plan.
  bool ReplanDue(double t) const;
  // Planned wrench at time t [N, N, N m, floor frame]: the stage containing t (zero without a
  // plan, the last stage's beyond the horizon).
  Eigen::Vector3d Wrench(double t) const;
  // The same force in body axes at heading `heading` [rad] (R(-heading) F), torque unchanged.
  Eigen::Vector3d WrenchBody(double t, double heading) const;
  // Reference state x_hat(t) and its time derivative (exact propagation inside a stage; x_N
  // with the last stage's derivative beyond the horizon; zero without a plan).
  void Reference(double t, dynamics::PlanarVector* x_hat, dynamics::PlanarVector* x_hat_dot) const;

  // The input box [N, N, N m] (upper side; the lower is its negative) at heading `heading`.
  Eigen::Vector3d InputBox(double heading) const;

  const PlanarMpcSpec& spec() const { return spec_; }
  const PlanarMpcPlan& plan() const { return plan_; }
  const PlanarMpcStats& stats() const { return stats_; }
  // The QP of the last plan (for checks against another solver).
  const PlanarQp& last_qp() const { return qp_; }
  // Terminal cost matrix P (DARE solution, in OcpQp's 1/2 x'Px scaling).
  const Eigen::Matrix<double, 6, 6>& terminal_cost() const { return terminal_cost_; }

  // Everything that changes over time (plan, warm start, timing, counters), for bit-identical
  // save and restore of the tasks that own a planner. Load() throws InputError (through the
  // reader) on a malformed archive and leaves the planner usable.
  void Save(StateWriter* writer) const;
  void Load(StateReader* reader);

 private:
  QpResult SolveQp(bool warm);

  PlanarMpcSpec spec_;
  Eigen::Vector3d wrench_limit_ = Eigen::Vector3d::Zero();  // thrusters' per-axis limits
  dynamics::PlanarVector inverse_mass_ = dynamics::PlanarVector::Zero();  // [0,0,0,1/m,1/m,1/I]
  Eigen::Matrix<double, 6, 6> A_ = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 3> B_ = Eigen::Matrix<double, 6, 3>::Zero();
  Eigen::Matrix<double, 6, 6> terminal_cost_ = Eigen::Matrix<double, 6, 6>::Zero();
  PlanarQp qp_;
  RiccatiIpmSolver<6, 3> solver_;
  bool solver_ready_ = false;
  PlanarQpSolution warm_start_;
  PlanarQpSolution last_solution_;  // of the last accepted plan
  PlanarMpcPlan plan_;
  PlanarMpcStats stats_;
  double last_plan_time_ = -1e300;
};

}  // namespace sloshdock::mpc
