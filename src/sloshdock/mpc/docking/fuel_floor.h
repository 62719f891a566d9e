// The fuel floor of a docking episode (docs/physics.md section 5a): the least translational impulse
// that takes the tanker (liquid treated as rigid, total mass m) from a start state to a target
// state in a given flight time under Clohessy-Wiltshire dynamics, with each RSW axis's force
// limited to max_force. It is the linear programme
//
//   minimise   sum_{k=0}^{N-1} sum_{i=1..3} |F_{k,i}| dt
//   subject to s_{k+1} = A s_k + B F_k   (exact zero-order hold of CW over dt, cw_discretization.h)
//              |F_{k,i}| <= max_force,   s_0 = start,   s_N = target,
//
// with N = max(1, ceil(flight_time / dt - 1e-9)) steps (never less time than the flight, so the
// floor stays a lower bound). Keep-out, corridor and attitude are left out.
//
// How it is solved. The LP is the stage-wise OcpQp<6, 3> of ocp_qp.h with a zero cost Hessian
// (R = 0: the barrier terms of the force box and of the rows keep the Riccati IPM's Newton
// system definite; no regularisation is needed). Each |F_{k,i}| is a soft row
// 0 <= F_{k,i} <= 0 with L1 weight dt, whose optimal slack is |F_{k,i}|. The terminal condition
// is six hard rows at stage N, |s_N - target| <= kFuelFloorTerminalTolerance. An exact
// equality (lower = upper) has no interior: on a CW docking case with N = 1000 the Riccati IPM
// then stalled at tolerance 1e-10 (its dual residual grew from 9e-9 at iteration 20 to 1e4 at
// iteration 52, measured). The 1e-9 band removes that and moves the optimum by at most
// |y|_1 1e-9 N s (y the terminal multiplier, a few times m: ~1e-6 N s). Soft terminal rows
// with an exact-penalty weight instead (1e4-1e6) failed outright: from the cold start the
// solver stalled or diverged (measured).
//
// The floor reported is the Lagrangian bound of the solver's terminal multiplier y
// (fuel_floor.cc): a value that no force history within the box reaching the target exactly
// undercuts, whatever the accuracy of y. It is accepted (kSolved) only when the solver's plan,
// rolled out through the dynamics, stays in the box, reaches the target within 1e-8 (m, m/s)
// and costs within kFuelFloorGapTolerance of the bound: plan and bound then bracket the LP
// optimum. The Riccati IPM and Ipopt give the same bound to ~1e-10 (tests).
//
// Errors (docs/design.md rule 4): bad input (non-finite states, mass, step or max_force <= 0, a
// mean motion outside [0, 0.1] rad/s, a flight time outside (0, kMaxFuelFloorSteps * step])
// throws InputError naming the field and the allowed range; an unreachable target (flight time
// too short for max_force) or a solver that does not converge is a status in the result, never
// an exception.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/mpc/docking/cw_discretization.h"
#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc {

// Largest number of zero-order-hold steps a fuel-floor problem may have.
constexpr int kMaxFuelFloorSteps = 100000;
// Half-width of the terminal band around the target state [m and m/s].
constexpr double kFuelFloorTerminalTolerance = 1e-9;
// Largest accepted |plan impulse - floor|, relative to max(floor, max_force * step) [-].
constexpr double kFuelFloorGapTolerance = 1e-6;

enum class FuelFloorSolver {
  kRiccatiIpm,  // the project's structured interior-point solver (riccati_ipm_solver.h)
  kIpopt,       // Ipopt on the same QP (ipopt_qp_solver.h), the independent oracle
};

struct FuelFloorProblem {
  Vector6 start = Vector6::Zero();   // dry-CoM state at time 0 [r (m), v (m/s), RSW]
  Vector6 target = Vector6::Zero();  // dry-CoM state to reach at flight_time [r (m), v (m/s), RSW]
  double mass = 0.0;                 // total vehicle mass, liquid rigid [kg], > 0
  double mean_motion = 0.0;          // target orbit's [rad/s], in [0, 0.1]; 0: double integrator
  double flight_time = 0.0;          // [s], in (0, kMaxFuelFloorSteps * step]
  double max_force = 20.0;           // force bound per RSW axis [N], > 0 (the two thrusters' 20 N)
  double step = 1.0;                 // zero-order-hold step dt [s], > 0
};

struct FuelFloorResult {
  // kSolved: impulse is the floor (certified, see above). kPrimalInfeasible: the target cannot
  // be reached in the flight time with max_force. kInaccurate: the solver's last iterate failed
  // the certificate. Other statuses: the solver's own. The message says what happened.
  QpStatus status = QpStatus::kInvalidInput;
  // The floor [N s], and sum |F_i| dt of `force` [N s] (equal to kFuelFloorGapTolerance); both
  // NaN unless kSolved.
  double impulse = std::numeric_limits<double>::quiet_NaN();
  double plan_impulse = std::numeric_limits<double>::quiet_NaN();
  // Largest |s_N - target| of the solver's last forces, rolled out through the dynamics
  // [m or m/s, whichever component is largest]; also for an unreachable target (its miss).
  double terminal_error = std::numeric_limits<double>::quiet_NaN();
  int steps = 0;                     // N
  int iterations = 0;                // of the QP solver
  std::string message;               // empty when solved
  double solve_time_s = 0.0;         // wall time of ComputeFuelFloor, QP build included [s]
  // The optimal force history F_k held over [k dt, (k + 1) dt), k = 0..N-1 [N, RSW]; empty
  // unless kSolved.
  std::vector<Eigen::Vector3d> force;
};

// Throws InputError naming the field (fuel_floor.start[i], fuel_floor.mass, ...) and the
// allowed range when `problem` is not valid.
void ValidateFuelFloorProblem(const FuelFloorProblem& problem);

// Number of zero-order-hold steps N of a valid problem (see above).
int FuelFloorSteps(const FuelFloorProblem& problem);

// The LP as the OcpQp described above (validates `problem` first: InputError).
OcpQp<6, 3> BuildFuelFloorQp(const FuelFloorProblem& problem);

// Builds and solves the LP with `solver`. Throws InputError for invalid input; everything else
// is a status in the result.
FuelFloorResult ComputeFuelFloor(const FuelFloorProblem& problem,
                                 FuelFloorSolver solver = FuelFloorSolver::kRiccatiIpm);

// The fuel-floor problem of a docking episode: target = the docked state, i.e. the dry CoM at
// dynamics::DockedPosition(scenario) with velocity [0, contact_speed, 0] (closing along +S at
// the MPC's contact speed, MpcSpec::contact_speed [m/s]); max_force 20 N and step 1 s
// (docs/physics.md 5a). mass [kg], mean_motion [rad/s], flight_time [s]; validated by
// ComputeFuelFloor (contact_speed here: InputError when not finite).
FuelFloorProblem DockingFuelFloorProblem(const dynamics::DockingScenarioSpec& scenario,
                                         const Vector6& start, double mass, double mean_motion,
                                         double flight_time, double contact_speed);

const char* ToString(FuelFloorSolver solver);

}  // namespace sloshdock::mpc
