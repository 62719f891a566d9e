// Ipopt backend of the MPC QP (docs/design.md rule 3): the independent oracle in tests and the
// baseline in benchmarks for the project's own structured solver.
//
// The OcpQp is handed to Ipopt as a general sparse QP. Variables are u_0, x_1, u_1, ..., x_N
// (stage-interleaved) followed by one slack per finite side of every soft row. Constraints are
// the dynamics equalities A_k x_k + B_k u_k - x_{k+1} = -b_k, one row lower <= C x + D u <= upper
// per hard row, and C x + D u + s_lo >= lower, C x + D u - s_up <= upper per soft row (only the
// finite sides). The input box and s >= 0 are variable bounds. The Jacobian and Hessian are
// constant and declared so (hessian_constant, jac_c_constant, jac_d_constant); the dense blocks
// A, B, C, D, Q, R, S are passed whole so that the sparsity pattern does not depend on values.
// A general row that depends on no decision variable (at stage 0 a row with D_0 = 0, whose
// value C_0 x0 is fixed) is evaluated directly instead: hard and violated gives
// kPrimalInfeasible without calling Ipopt, soft gives its slack in closed form.
//
// Multipliers follow ocp_qp.h: pi_k is Ipopt's multiplier of the k-th dynamics equality
// (Ipopt's Lagrangian is f + lambda' g - z_L' x + z_U' x), lam_upper = max(lambda, 0) and
// lam_lower = max(-lambda, 0) of a row, and lam_u_lower/upper are Ipopt's z_L/z_U of u. Ipopt
// treats fixed inputs (u_lower == u_upper) as parameters without bound multipliers; theirs are
// recovered from stationarity in u.
//
// Setup() allocates the Ipopt application and the NLP; Solve() reuses both. Solve() after an
// UpdateProblem() that keeps the Ipopt structure (sizes, which bounds are finite, which rows are
// equalities, soft or constant) re-optimises with warm_start_same_structure; otherwise it
// rebuilds Ipopt's structure. Do not run two solvers concurrently: Debian's sequential MUMPS is
// not known to be thread-safe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc {

struct IpoptQpSettings {
  double tolerance = 1e-10;          // Ipopt `tol`: scaled KKT error at which Ipopt stops, > 0
  int max_iterations = 500;          // Ipopt `max_iter` (restoration iterations count), >= 0
  bool warm_start = false;           // start each Solve() from the previous solution
  int print_level = 0;               // Ipopt `print_level`, 0 (silent) .. 12
  bool mehrotra = true;              // `mehrotra_algorithm`: predictor-corrector, no line search
  int mehrotra_max_iterations = 100; // a Mehrotra run that has not converged after this many
                                     // iterations hands over to standard Ipopt (see Solve), >= 1
  double bound_relax_factor = 0.0;   // Ipopt `bound_relax_factor`; 0 keeps the bounds exact, >= 0
  double warm_start_push = 1e-6;     // warm_start_{bound,slack_bound,mult_bound}_push/frac, > 0
  double warm_start_mu_init = 1e-4;  // `mu_init` of warm-started solves, > 0
};

namespace internal {
class IpoptQpEngine;
}  // namespace internal

template <int NX, int NU>
class IpoptOcpQpSolver {
 public:
  IpoptOcpQpSolver();
  ~IpoptOcpQpSolver();
  IpoptOcpQpSolver(IpoptOcpQpSolver&&) noexcept;
  IpoptOcpQpSolver& operator=(IpoptOcpQpSolver&&) noexcept;
  IpoptOcpQpSolver(const IpoptOcpQpSolver&) = delete;
  IpoptOcpQpSolver& operator=(const IpoptOcpQpSolver&) = delete;

  // Copies the problem, validates it and the settings and builds the Ipopt NLP. The returned
  // status is kInvalidInput with a message naming the field when something is wrong, and
  // kSolved otherwise (meaning "ready"; nothing is solved yet, iterations = 0). With an invalid
  // problem the solver stays usable: UpdateProblem() with valid data, then Solve().
  QpResult Setup(const OcpQp<NX, NU>& problem, const IpoptQpSettings& settings);

  // Replaces the problem data; sizes (horizon, rows per stage) must stay those of Setup(),
  // otherwise the next Solve() returns kInvalidInput. Any other change is accepted.
  void UpdateProblem(const OcpQp<NX, NU>& problem);

  // Primal-dual starting point for the next Solve() only (Ipopt warm_start_init_point with the
  // warm-start pushes of the settings). Sizes must match the problem (asserted).
  void WarmStart(const OcpQpSolution<NX, NU>& guess);

  // Solves the current problem. Status, iterations, residuals (recomputed from the returned
  // solution), objective, max_slack and the wall time are in the result; solution() holds the
  // primal-dual point Ipopt returned (also for non-converged statuses). Mehrotra's algorithm
  // has no line search, hence no restoration phase and no infeasibility detection: when it
  // stops without a verdict (iteration cap, tiny steps, step failure, divergence, acceptable
  // level only), standard Ipopt (filter line search) solves once more, cold, with the rest of
  // max_iterations; iterations counts both runs. Without a successful Setup(): kInvalidInput.
  QpResult Solve();

  const OcpQpSolution<NX, NU>& solution() const { return solution_; }

 private:
  // How one general row of the problem enters the NLP.
  enum class RowKind : unsigned char { kFree, kConstant, kHard, kSoft };
  struct RowMap {
    RowKind kind = RowKind::kFree;
    int con_lower = -1;    // NLP constraint carrying the lower side (hard: the row itself)
    int con_upper = -1;    // NLP constraint carrying the upper side (hard: the row itself)
    int slack_lower = -1;  // NLP variable s_lo (soft rows with a finite lower bound)
    int slack_upper = -1;  // NLP variable s_up (soft rows with a finite upper bound)
  };

  int InputIndex(int k) const { return k * (NX + NU); }
  int StateIndex(int k) const { return (k - 1) * (NX + NU) + NU; }
  std::string CheckSizes() const;
  void BuildNlp();
  void FillStartingPoint(const OcpQpSolution<NX, NU>& start, bool warm);
  void ExtractSolution();
  void FillResiduals(QpResult* result) const;

  OcpQp<NX, NU> problem_;
  IpoptQpSettings settings_;
  OcpQpSolution<NX, NU> solution_;
  OcpQpSolution<NX, NU> guess_;
  std::vector<std::vector<RowMap>> rows_;
  std::vector<int> setup_rows_;  // row count per stage fixed by Setup()
  std::string invalid_;          // non-empty: why the current problem cannot be solved
  bool is_setup_ = false;
  bool sized_ = false;           // solution_ and guess_ have the sizes of the problem
  bool have_solution_ = false;   // solution_ holds a solved (or inaccurate) point to warm start
  bool guess_pending_ = false;   // guess_ waits for the next Solve()
  std::unique_ptr<internal::IpoptQpEngine> engine_;
};

}  // namespace sloshdock::mpc
