// The project's structured QP solver (DESIGN.md rule 3): a primal-dual interior-point method
// for the stage-wise OcpQp of ocp_qp.h whose Newton step is one backward Riccati recursion
// over the horizon, in the manner of HPIPM.
//
// Method. Every finite side of the input box and of the general rows becomes an inequality
// c(z) - t = 0 with a slack t > 0 and a multiplier lam > 0; a soft side also owns its penalty
// slack s > 0 (multiplier nu > 0). Each iteration is one Mehrotra predictor-corrector step:
// the inequality slacks, multipliers and the soft slacks are eliminated row by row (diagonal
// algebra), which leaves an equality-constrained LQR with modified Q, S, R, q, r; its backward
// Riccati recursion (Cholesky of R + B'PB per stage) is factorised once per iteration and
// solved twice (predictor and corrector), followed by a forward substitution for dx, du, dpi and
// the recovery of dt, dlam, ds, dnu. One step length for primal and dual variables, a fraction
// to the boundary of step_fraction.
//
// Convergence (kSolved) when all three hold at the current iterate:
//   primal:  max |dynamics residual|, |c(z) - t|        <= tolerance * primal_scale
//   dual:    max |gradient of the Lagrangian| (x, u, s) <= tolerance * dual_scale
//   compl.:  max_i t_i lam_i and s_i nu_i                <= tolerance * dual_scale
// with primal_scale = max(1, |x0|, |b|, finite |bounds|) and dual_scale = max(1, |q|, |r|,
// soft_l1), both inf-norms of the problem data (recomputed by the Update calls).
//
// Primal infeasibility (kPrimalInfeasible) is declared from a Farkas certificate read off the
// iterate: when the hard-constraint multipliers grow beyond 1e6 * dual_scale, the normalised
// multipliers (pi, lam) / |(pi, lam)| satisfy the homogeneous stationarity G'pi - A'lam = 0 to
// infeasibility_tolerance and certify a positive value h'pi + e'lam (h, e: the constant parts
// of the dynamics and of the inequalities). A failing Cholesky factor of R + B'PB (after one
// regularised retry) means the problem is not convex: kDualInfeasible.
//
// No heap allocation outside Setup(); not thread-safe (one solver per thread).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/mpc/ocp_qp.h"

namespace sloshdock::mpc {

struct IpmSettings {
  int max_iterations = 50;            // Newton (predictor-corrector) steps per Solve(), >= 0
  double tolerance = 1e-9;            // on the scaled primal/dual residuals and complementarity (see above), > 0
  double mu0 = 1.0;                   // cold start: every complementarity product t lam starts here [cost units], > 0
  double cold_slack_min = 1.0;        // cold start: inequality slacks t and soft slacks s start at least here [row units], > 0
  double warm_start_mu = 1e-5;        // warm start: products t lam below this are pushed up to it [cost units], > 0
  double step_fraction = 0.995;       // fraction of the step to the boundary t, lam, s, nu = 0, in (0, 1)
  double infeasibility_tolerance = 1e-7;  // relative accuracy of the Farkas certificate, > 0
  int max_stall_iterations = 5;       // stop (kInaccurate/kMaxIterations) after this many steps shorter than 1e-10, >= 1
};

// Shifts a solution by one stage for a receding-horizon warm start: stage k of `shifted`
// takes stage k + 1 of `previous` and the last stage is repeated. `shifted` gets the structure
// of `previous` (no allocation when it already has it); a stage whose row count differs from
// that of the next stage gets zero multipliers and slacks. `shifted` may be `&previous`.
template <int NX, int NU>
void ShiftSolution(const OcpQpSolution<NX, NU>& previous, OcpQpSolution<NX, NU>* shifted);

template <int NX, int NU>
class RiccatiIpmSolver {
 public:
  using Problem = OcpQp<NX, NU>;
  using Solution = OcpQpSolution<NX, NU>;
  using VecX = typename Problem::VecX;
  using VecU = typename Problem::VecU;
  using MatXX = typename Problem::MatXX;
  using MatXU = typename Problem::MatXU;
  using MatUU = typename Problem::MatUU;
  using MatUX = typename Problem::MatUX;

  // Allocates all workspace for the horizon and row counts of `problem`, copies and validates
  // the data and the settings. Returns kInvalidInput with a message naming the stage and the
  // field when something is wrong (the solver is then not usable until a valid Setup), and
  // kSolved otherwise (meaning "ready"; nothing is solved, iterations = 0).
  QpResult Setup(const OcpQp<NX, NU>& problem, const IpmSettings& settings);

  // Copies all problem data (LTV relinearisation). Horizon and row counts must be those of
  // Setup(); otherwise, or with invalid data, the next Solve() returns kInvalidInput. No heap
  // allocation.
  void UpdateProblem(const OcpQp<NX, NU>& problem);

  // Copies only x0, b, q, r, the input bounds and the row bounds lower/upper (same sizes
  // required, as above). No heap allocation.
  void UpdateVectors(const OcpQp<NX, NU>& problem);

  // Primal-dual starting point for the next Solve() only (otherwise Solve() starts cold): x, u,
  // pi, the multipliers and the soft slacks of `guess` (x[0] is replaced by the problem's x0).
  // Slacks and multipliers are pushed off the boundary so that every product t lam is at least
  // warm_start_mu. A guess whose sizes do not match, or that is not finite, is ignored (the
  // next result's message says so). No heap allocation.
  void WarmStart(const OcpQpSolution<NX, NU>& guess);

  // Solves the current problem. The status is an outcome (never throws); solution() holds the
  // last iterate also when the status is not kSolved. No heap allocation.
  QpResult Solve();

  const OcpQpSolution<NX, NU>& solution() const { return solution_; }
  const IpmSettings& settings() const { return settings_; }

 private:
  // One general row, stored contiguously (all stages) for cache-friendly sweeps.
  struct Row {
    VecX c = VecX::Zero();
    VecU d = VecU::Zero();
    double lower = -kInfinity;
    double upper = kInfinity;
    double l1 = 0.0;
    double l2 = 0.0;
    bool has_lower = false;  // finite lower bound
    bool has_upper = false;  // finite upper bound
    bool soft = false;       // l1 > 0 or l2 > 0
  };
  // Primal-dual state of one row side: inequality slack t, multiplier lam, soft slack s and
  // its multiplier nu (s = nu = 0 for hard sides).
  struct Side {
    double t = 1.0, lam = 0.0, s = 0.0, nu = 0.0;
  };
  // Residuals and Newton-step data of one row side.
  struct SideWork {
    double rp = 0.0;     // c(z) + s - t
    double rs = 0.0;     // l1 + l2 s - lam - nu
    double w = 0.0;      // effective Hessian weight after eliminating t, lam, s, nu
    double den = 1.0;    // l2 + nu/s + lam/t (soft sides)
    double dt = 0.0, dlam = 0.0, ds = 0.0, dnu = 0.0;
  };

  bool CheckStructure(const OcpQp<NX, NU>& problem);
  void CopyMatrices(const OcpQp<NX, NU>& problem);
  void CopyVectors(const OcpQp<NX, NU>& problem);
  void ComputeScales();
  void ColdStart();
  void ApplyWarmStart();
  void ComputeResiduals();
  bool Factorize(double regularization);
  void SolveNewton(bool corrector, double sigma_mu);
  double MaxStep() const;
  double AffineMu(double alpha) const;
  void TakeStep(double alpha);
  void ExtractSolution();
  void FillResult(QpResult* result) const;

  IpmSettings settings_;
  int N_ = 0;
  bool ready_ = false;          // Setup() succeeded
  std::string invalid_;         // non-empty: why the current problem cannot be solved
  bool warm_pending_ = false;   // guess_ holds a start point for the next Solve()
  bool warm_ignored_ = false;   // the last WarmStart() guess was rejected
 public:
  bool warm_rollout_ = true;
  bool warm_pi_ = true;
  bool adaptive_tau_ = true;
  bool mu_floor_ = true;
  double warm_t_min_ = 0.0, warm_lam_min_ = 0.0, warm_local_ = 1.0;
  std::vector<double> stage_push_;
 private:

  // Problem data.
  VecX x0_ = VecX::Zero();
  std::vector<MatXX> A_, Q_;
  std::vector<MatXU> B_;
  std::vector<MatUU> R_;
  std::vector<MatUX> S_;
  std::vector<VecX> b_, q_;
  std::vector<VecU> r_, u_lower_, u_upper_;
  std::vector<VecU> has_u_lower_, has_u_upper_;  // 1 where the bound is finite, else 0
  std::vector<int> row_begin_;                    // rows of stage k: [row_begin_[k], row_begin_[k+1])
  std::vector<Row> rows_;
  int num_pairs_ = 0;                             // complementarity pairs (t lam and s nu)
  double primal_scale_ = 1.0, dual_scale_ = 1.0;
  double hard_cert_scale_ = 1.0;                  // max |coefficient| of hard rows and box (>= 1)

  // Iterate. Box sides: t and lam per input (lam = 0, t = 1 where the bound is infinite).
  std::vector<VecX> x_, pi_;
  std::vector<VecU> u_;
  std::vector<VecU> tb_lo_, tb_up_, lb_lo_, lb_up_;
  std::vector<Side> lo_, up_;        // per row
  std::vector<double> g_;            // C x + D u per row

  // Residuals.
  std::vector<VecX> rx_, rdyn_;      // stationarity in x (k = 1..N), dynamics residual (k = 0..N-1)
  std::vector<VecU> ru_;             // stationarity in u
  std::vector<VecU> rpb_lo_, rpb_up_;  // box primal residuals
  std::vector<SideWork> wlo_, wup_;
  double res_primal_ = 0.0, res_dual_ = 0.0, res_comp_ = 0.0, mu_ = 0.0;
  double ray_norm_ = 0.0, ray_value_ = 0.0, multiplier_norm_ = 0.0;
  double multiplier_all_ = 0.0;      // max |pi|, lam, nu of the iterate

  // Newton direction.
  std::vector<VecX> dx_, dpi_;
  std::vector<VecU> du_;
  std::vector<VecU> dtb_lo_, dtb_up_, dlb_lo_, dlb_up_;
  std::vector<VecU> wb_;             // box Hessian weights lam/t (both sides)
  // Affine-step increments kept for the Mehrotra corrector.
  std::vector<VecU> atb_lo_, atb_up_, alb_lo_, alb_up_;
  std::vector<Side> alo_, aup_;      // (dt, dlam, ds, dnu) of the affine step, stored as (t, lam, s, nu)

  // Riccati factorisation and vectors.
  std::vector<MatXX> Lp_;            // Cholesky factor of P_k = Lp Lp', k = 1..N
  std::vector<MatUU> L_;             // Cholesky factor of R + B'PB, k = 0..N-1
  std::vector<MatUX> Lk_;            // L^{-1} (S + B'PA)
  std::vector<VecU> l_;              // L^{-1} (r + B'(P rdyn + p))
  std::vector<VecX> p_;              // p_k
  std::vector<VecX> qt_;             // modified gradients q~ (x), k = 0..N
  std::vector<VecU> rt_;             // modified gradients r~ (u)

  Solution guess_;
  Solution solution_;
};

}  // namespace sloshdock::mpc
