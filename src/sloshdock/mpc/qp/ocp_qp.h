// The optimal-control-structured QP that the MPC planner builds and every QP backend solves
// (docs/design.md rule 3). Stage-wise, HPIPM style, with the initial state fixed:
//
//   minimise   sum_{k=0}^{N-1} [ 1/2 x_k' Q_k x_k + u_k' S_k x_k + 1/2 u_k' R_k u_k + q_k' x_k + r_k' u_k ]
//            + 1/2 x_N' Q_N x_N + q_N' x_N
//            + sum_k sum_rows [ soft_l1 * (s_lo + s_up) + 1/2 soft_l2 * (s_lo^2 + s_up^2) ]
//   subject to x_0 = x0 (given; Q_0, S_0 x_0 and q_0 then only add constants and linear terms),
//              x_{k+1} = A_k x_k + B_k u_k + b_k                      k = 0..N-1
//              u_lower_k <= u_k <= u_upper_k   (hard)                 k = 0..N-1
//              lower_k - s_lo <= C_k x_k + D_k u_k <= upper_k + s_up  k = 0..N (D_N unused)
//              s_lo, s_up >= 0, and s = 0 for rows with soft_l1 = soft_l2 = 0 (hard rows).
//
// Bounds may be +-infinity (one-sided rows). A soft row with soft_l1 larger than the row's
// optimal multiplier is an exact penalty: no slack is used when the hard problem is feasible.
// Stage k = 0 constraints involve u_0 only in effect (x_0 is fixed).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace sloshdock::mpc {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

template <int NX, int NU>
struct OcpQp {
  static constexpr int kStateDim = NX;
  static constexpr int kInputDim = NU;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatCX = Eigen::Matrix<double, Eigen::Dynamic, NX>;
  using MatCU = Eigen::Matrix<double, Eigen::Dynamic, NU>;

  int horizon = 0;                 // N
  VecX x0 = VecX::Zero();          // fixed initial state

  // Dynamics, k = 0..N-1.
  std::vector<MatXX> A;
  std::vector<MatXU> B;
  std::vector<VecX> b;

  // Cost. Q, q: k = 0..N; R, S, r: k = 0..N-1. Q_k, R_k symmetric, R_k positive definite,
  // [Q S'; S R] positive semidefinite.
  std::vector<MatXX> Q;
  std::vector<VecX> q;
  std::vector<MatUU> R;
  std::vector<MatUX> S;
  std::vector<VecU> r;

  // Hard input box, k = 0..N-1.
  std::vector<VecU> u_lower;
  std::vector<VecU> u_upper;

  // General (polytopic) constraints, k = 0..N; row counts may differ per stage (0 allowed).
  std::vector<MatCX> C;
  std::vector<MatCU> D;
  std::vector<Eigen::VectorXd> lower;
  std::vector<Eigen::VectorXd> upper;
  // Per-row slack penalties (both 0 = hard row).
  std::vector<Eigen::VectorXd> soft_l1;
  std::vector<Eigen::VectorXd> soft_l2;

  // Sizes every vector for horizon N with `rows[k]` constraint rows at stage k (all zero data,
  // unbounded rows, hard). rows.size() must be N + 1.
  void Resize(int N, const std::vector<int>& rows);
};

// Primal-dual solution. Multipliers follow the Lagrangian
//   L = f + sum_k pi_k' (A_k x_k + B_k u_k + b_k - x_{k+1}) + ... so that at the optimum
//   0 = grad_x f + A' pi_k - pi_{k-1} + C' (lam_up - lam_lo) + ..., with lam_lo, lam_up >= 0.
template <int NX, int NU>
struct OcpQpSolution {
  std::vector<typename OcpQp<NX, NU>::VecX> x;   // k = 0..N (x[0] == x0)
  std::vector<typename OcpQp<NX, NU>::VecU> u;   // k = 0..N-1
  std::vector<typename OcpQp<NX, NU>::VecX> pi;  // dynamics multipliers, k = 0..N-1
  std::vector<typename OcpQp<NX, NU>::VecU> lam_u_lower, lam_u_upper;  // input box, >= 0
  std::vector<Eigen::VectorXd> lam_lower, lam_upper;                   // general rows, >= 0
  std::vector<Eigen::VectorXd> slack_lower, slack_upper;               // soft slacks, >= 0
  void Resize(const OcpQp<NX, NU>& problem);
};

enum class QpStatus {
  kSolved,             // converged to the requested tolerances
  kInaccurate,         // stopped with residuals within 1e3 x the tolerances
  kPrimalInfeasible,   // hard constraints cannot all hold
  kDualInfeasible,     // unbounded below (non-convex or missing cost)
  kMaxIterations,      // iteration limit reached
  kInvalidInput,       // NaN in the data, lower > upper, wrong sizes (message in QpResult)
};

const char* ToString(QpStatus status);

struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;
  int iterations = 0;
  double primal_residual = 0.0;    // max |equality or bound violation| (inf-norm)
  double dual_residual = 0.0;      // inf-norm of the Lagrangian gradient
  double objective = 0.0;          // the objective above, including slack penalties
  double max_slack = 0.0;          // largest soft-constraint slack = largest violation of a soft row
  double solve_time_s = 0.0;       // wall time of Solve() [s]
  std::string message;             // for kInvalidInput and failures: what is wrong
};

// Objective value of `solution` for `problem` (the formula above).
template <int NX, int NU>
double OcpQpObjective(const OcpQp<NX, NU>& problem, const OcpQpSolution<NX, NU>& solution);

// Largest violation of the hard constraints (dynamics, input box, hard rows) and, separately,
// of the soft rows without slack, by `solution`.
template <int NX, int NU>
void OcpQpViolation(const OcpQp<NX, NU>& problem, const OcpQpSolution<NX, NU>& solution,
                    double* hard_violation, double* soft_row_violation);

// Checks sizes, finiteness (bounds may be infinite), lower <= upper, symmetric Q and R.
// Returns an empty string when valid, else a message naming the stage and the field.
template <int NX, int NU>
std::string ValidateOcpQp(const OcpQp<NX, NU>& problem);

}  // namespace sloshdock::mpc
