#include "sloshdock/mpc/docking/fuel_floor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

namespace sloshdock::mpc {

namespace {

// The docking thrusters' force per RSW axis and the simulator's control step (docs/physics.md 5a).
constexpr double kDockingMaxForce = 20.0;  // [N]
constexpr double kDockingStep = 1.0;       // [s]
// A flight time this fraction of a step above a whole number of steps still counts as that
// number (987.0000000001 s at 1 s steps is 987 steps, not 988).
constexpr double kStepRounding = 1e-9;
// Widest mean motion accepted [rad/s] (a 63 s orbit; Earth orbits are below 1.3e-3).
constexpr double kMaxMeanMotion = 0.1;
// A certified plan reaches the target within this [m and m/s] (the QP's band is 1e-9) and
// keeps |F_i| <= max_force (1 + kForceRounding).
constexpr double kCertifiedTerminalError = 1e-8;
constexpr double kForceRounding = 1e-12;

// Riccati IPM settings, measured on 300 random docking starts (n = 0 and CW, 100-10000 s
// flights): at tolerance 1e-9 all 300 reached kSolved (24 iterations on average) with plan and
// Lagrangian bound within 3.6e-7 of each other. At 1e-10 some LPs never met the test (one of
// 60 CW and n = 0 starts at 1000-10000 s, and seed 5000's start at n = 0, 2000 s): their
// residuals stopped falling after ~20 iterations and the solve ended at the iteration limit.
IpmSettings FloorIpmSettings() {
  IpmSettings settings;
  settings.tolerance = 1e-9;
  settings.max_iterations = 100;
  return settings;
}

IpoptQpSettings FloorIpoptSettings() {
  IpoptQpSettings settings;
  settings.tolerance = 1e-10;
  settings.max_iterations = 1000;
  return settings;
}

// What a solve leaves: its result, the last iterate's forces and terminal multiplier
// y = lam_upper - lam_lower of the stage-N rows.
struct SolvedQp {
  QpResult result;
  std::vector<Eigen::Vector3d> force;
  Vector6 y = Vector6::Zero();
};

template <class Solver, class Settings>
SolvedQp SetupAndSolve(const OcpQp<6, 3>& qp, const Settings& settings, Solver* solver) {
  SolvedQp out;
  out.result = solver->Setup(qp, settings);
  if (out.result.status != QpStatus::kSolved) return out;
  out.result = solver->Solve();
  const OcpQpSolution<6, 3>& solution = solver->solution();
  const int N = qp.horizon;
  out.force.assign(solution.u.begin(), solution.u.end());
  if (solution.lam_upper[N].size() == 6) out.y = solution.lam_upper[N] - solution.lam_lower[N];
  return out;
}

// Lagrangian (dual) bound of the LP for a terminal multiplier y. For every force history within
// the box that reaches the target, sum |F| dt = sum |F| dt + y'(s_N(F) - target), and the
// minimum of the right-hand side over the whole box separates by step and axis:
//   g(y) = y'(A^N s_0 - target) - max_force sum_k sum_i max(0, |(B'(A')^{N-1-k} y)_i| - dt),
// so g(y) <= the floor for any y, and = the floor for the optimal multiplier.
double LagrangianBound(const FuelFloorProblem& p, const CwDiscrete& model, int steps,
                       const Vector6& y) {
  Vector6 free = p.start;  // A^N s_0: the unforced flight
  for (int k = 0; k < steps; ++k) free = model.A * free;
  double bound = y.dot(free - p.target);
  Vector6 w = y;  // (A')^{N-1-k} y
  for (int k = steps - 1; k >= 0; --k) {
    const Eigen::Vector3d c = model.B.transpose() * w;
    for (int i = 0; i < 3; ++i) bound -= p.max_force * std::max(0.0, std::abs(c(i)) - p.step);
    w = model.A.transpose() * w;
  }
  return bound;
}

// Checks that `force` is a plan within the box that reaches the target (terminal_error, from
// the roll-out) and costs within the gap tolerance of `bound`. Returns "" when it is, else why
// not.
std::string CertificateFailure(const FuelFloorProblem& p,
                               const std::vector<Eigen::Vector3d>& force, double plan_impulse,
                               double terminal_error, double bound) {
  double largest = 0.0;
  for (const Eigen::Vector3d& f : force) largest = std::max(largest, f.cwiseAbs().maxCoeff());
  const double allowed = kFuelFloorGapTolerance * std::max(std::abs(bound), p.max_force * p.step);
  if (!(largest <= p.max_force * (1.0 + kForceRounding))) {
    return "its plan breaks the force box (|F_i| = " + FormatNumber(largest) + " N)";
  }
  if (!(terminal_error <= kCertifiedTerminalError)) {
    return "its plan misses the target by " + FormatNumber(terminal_error) + " (m or m/s)";
  }
  if (!(std::abs(plan_impulse - bound) <= allowed)) {
    return "its plan (" + FormatNumber(plan_impulse) + " N s) and the Lagrangian bound (" +
           FormatNumber(bound) + " N s) differ by more than " + FormatNumber(allowed) + " N s";
  }
  return "";
}

}  // namespace

const char* ToString(FuelFloorSolver solver) {
  switch (solver) {
    case FuelFloorSolver::kRiccatiIpm: return "riccati_ipm";
    case FuelFloorSolver::kIpopt: return "ipopt";
  }
  return "?";
}

void ValidateFuelFloorProblem(const FuelFloorProblem& p) {
  for (int i = 0; i < 6; ++i) {
    RequireFinite("fuel_floor.start[" + std::to_string(i) + "]", p.start(i));
    RequireFinite("fuel_floor.target[" + std::to_string(i) + "]", p.target(i));
  }
  RequirePositive("fuel_floor.mass", p.mass);
  RequireInRange("fuel_floor.mean_motion", p.mean_motion, 0.0, kMaxMeanMotion);
  RequirePositive("fuel_floor.max_force", p.max_force);
  RequirePositive("fuel_floor.step", p.step);
  RequirePositive("fuel_floor.flight_time", p.flight_time);
  // The step count, compared as a ratio so that nothing overflows an int.
  if (!(p.flight_time / p.step <= kMaxFuelFloorSteps)) {
    ThrowOutOfRange("fuel_floor.flight_time", p.flight_time,
                    "(0, " + FormatNumber(kMaxFuelFloorSteps * p.step) + "] s (at most " +
                        std::to_string(kMaxFuelFloorSteps) + " steps of fuel_floor.step = " +
                        FormatNumber(p.step) + " s)");
  }
}

int FuelFloorSteps(const FuelFloorProblem& p) {
  const int steps = static_cast<int>(std::ceil(p.flight_time / p.step - kStepRounding));
  return std::max(steps, 1);
}

OcpQp<6, 3> BuildFuelFloorQp(const FuelFloorProblem& p) {
  ValidateFuelFloorProblem(p);
  const int N = FuelFloorSteps(p);
  const CwDiscrete model = DiscretizeCw(p.mean_motion, p.mass, p.step);
  // Stages 0..N-1: the three |F_i| rows; stage N: the six terminal rows.
  std::vector<int> rows(N + 1, 3);
  rows[N] = 6;
  OcpQp<6, 3> qp;
  qp.Resize(N, rows);
  qp.x0 = p.start;
  // Dynamics, the force box and |F_i| as soft rows 0 <= F_i <= 0 with L1 weight dt (the slack
  // of the violated side is |F_i|, its penalty dt |F_i|). No quadratic cost: R = 0.
  for (int k = 0; k < N; ++k) {
    qp.A[k] = model.A;
    qp.B[k] = model.B;
    qp.R[k].setZero();
    qp.u_lower[k].setConstant(-p.max_force);
    qp.u_upper[k].setConstant(p.max_force);
    qp.D[k].setIdentity();
    qp.lower[k].setZero();
    qp.upper[k].setZero();
    qp.soft_l1[k].setConstant(p.step);
  }
  // Terminal state: hard rows target - tolerance <= s_N <= target + tolerance.
  qp.C[N].setIdentity();
  qp.lower[N] = p.target.array() - kFuelFloorTerminalTolerance;
  qp.upper[N] = p.target.array() + kFuelFloorTerminalTolerance;
  return qp;
}

FuelFloorResult ComputeFuelFloor(const FuelFloorProblem& p, FuelFloorSolver solver) {
  const auto start_time = std::chrono::steady_clock::now();
  ValidateFuelFloorProblem(p);  // InputError
  FuelFloorResult result;
  const CwDiscrete model = DiscretizeCw(p.mean_motion, p.mass, p.step);

  // Build and solve (the QP and the solver's workspace live only in this block).
  SolvedQp solved;
  {
    const OcpQp<6, 3> qp = BuildFuelFloorQp(p);
    if (solver == FuelFloorSolver::kRiccatiIpm) {
      RiccatiIpmSolver<6, 3> ipm;
      solved = SetupAndSolve(qp, FloorIpmSettings(), &ipm);
    } else {
      IpoptOcpQpSolver<6, 3> ipopt;
      solved = SetupAndSolve(qp, FloorIpoptSettings(), &ipopt);
    }
  }
  const int N = FuelFloorSteps(p);
  result.steps = N;
  result.status = solved.result.status;
  result.iterations = solved.result.iterations;

  // The plan's impulse and terminal miss, from its forces rolled out through the dynamics (not
  // the solver's objective and x_N).
  double plan_impulse = std::numeric_limits<double>::quiet_NaN();
  if (static_cast<int>(solved.force.size()) == N) {
    Vector6 s = p.start;
    plan_impulse = 0.0;
    for (const Eigen::Vector3d& f : solved.force) {
      plan_impulse += f.cwiseAbs().sum() * p.step;
      s = model.A * s + model.B * f;
    }
    result.terminal_error = (s - p.target).cwiseAbs().maxCoeff();
  }

  // The floor: the Lagrangian bound of the terminal multiplier, accepted when the plan is
  // certified against it (plan and bound then bracket the LP optimum). The certificate does
  // not depend on how the solver stopped, so an iterate at kInaccurate or kMaxIterations that
  // passes it is accepted too; one that fails it gives kInaccurate.
  const QpStatus status = solved.result.status;
  const std::string stopped = std::string(ToString(solver)) + " stopped with " + ToString(status) +
                              " after " + std::to_string(result.iterations) + " iterations";
  if ((status == QpStatus::kSolved || status == QpStatus::kInaccurate ||
       status == QpStatus::kMaxIterations) && std::isfinite(plan_impulse)) {
    const double bound = LagrangianBound(p, model, N, solved.y);
    const std::string failure =
        CertificateFailure(p, solved.force, plan_impulse, result.terminal_error, bound);
    if (failure.empty()) {
      result.status = QpStatus::kSolved;
      result.impulse = bound;
      result.plan_impulse = plan_impulse;
      result.force = std::move(solved.force);
    } else {
      result.status = QpStatus::kInaccurate;
      result.message = stopped + ", but " + failure;
    }
  } else if (status == QpStatus::kPrimalInfeasible) {
    result.message = "the target state cannot be reached in " + std::to_string(N) + " steps of " +
                     FormatNumber(p.step) + " s with |F_i| <= " + FormatNumber(p.max_force) +
                     " N (flight_time " + FormatNumber(p.flight_time) + " s is too short)";
  } else {
    result.message = stopped + (solved.result.message.empty() ? "" : ": " + solved.result.message);
  }
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

FuelFloorProblem DockingFuelFloorProblem(const dynamics::DockingScenarioSpec& scenario,
                                         const Vector6& start, double mass, double mean_motion,
                                         double flight_time, double contact_speed) {
  RequireFinite("fuel_floor.contact_speed", contact_speed);
  FuelFloorProblem p;
  p.start = start;
  p.target.head<3>() = dynamics::DockedPosition(scenario);
  p.target.tail<3>() = Eigen::Vector3d(0.0, contact_speed, 0.0);
  p.mass = mass;
  p.mean_motion = mean_motion;
  p.flight_time = flight_time;
  p.max_force = kDockingMaxForce;
  p.step = kDockingStep;
  return p;
}

}  // namespace sloshdock::mpc
