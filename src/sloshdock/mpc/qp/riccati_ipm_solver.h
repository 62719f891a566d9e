// The project's structured QP solver (docs/design.md rule 3): a primal-dual interior-point method
// for the stage-wise OcpQp of ocp_qp.h whose Newton step is one backward Riccati recursion over
// the horizon, in the manner of HPIPM.
//
// Method. Every finite side of the input box and of the general rows becomes an inequality
// c(z) - t = 0 with a slack t > 0 and a multiplier lam > 0; a soft side also owns its penalty
// slack s > 0 (multiplier nu > 0). Each iteration is one Mehrotra predictor-corrector step: t,
// lam, s and nu are eliminated row by row (scalar algebra), which leaves an equality-constrained
// LQR with modified Q, S, R, q, r. Its square-root Riccati recursion (Cholesky factors of
// R + B'PB and of P, so that P stays positive semidefinite however large the barrier weights
// grow) is factorised once per iteration and solved twice, predictor and corrector, followed by
// a forward substitution for dx, du, dpi and the recovery of dt, dlam, ds, dnu. One step length
// for primal and dual variables, with a fraction to the boundary max(step_fraction, 1 - mu).
// The centring target never falls below a tenth of the complementarity tolerance, which keeps
// the barrier weights bounded.
//
// Convergence (kSolved) when all three hold at the current iterate:
//   primal:  max |dynamics residual|, |c(z) + s - t|         <= tolerance * primal_scale
//   dual:    max |gradient of the Lagrangian in x, u, s|      <= tolerance * dual_scale
//   compl.:  max over all pairs of t lam and s nu              <= tolerance * dual_scale
// with primal_scale = max(1, |x0|, |b|, finite |bounds|) (inf-norms of the data) and
// dual_scale = max(1, |q|, |r|, and the largest multiplier |pi|, lam, nu of the iterate).
// objective, max_slack and the residuals of the returned point are in the QpResult.
//
// Starting points. Cold: inputs at the projection of 0 on the box, states from the rollout,
// pi = 0, slacks t = max(c(z), cold_slack_min), lam = mu0 / t (soft sides alike with s). Warm
// (WarmStart()): the guess as given (x[0] replaced by the problem's x0), then every pair pushed
// off the boundary: products t lam (and s nu) below warm_start_mu are raised to it by raising
// the smaller partner, and the slack t of a row next to a dynamics inconsistency e of the guess
// (the repeated last stage of a shifted solution, the new x0) starts at least at
// warm_start_local_push * |c' e|, so that the step may move there without being blocked.
//
// Infeasibility. kPrimalInfeasible is declared from a Farkas certificate read off the iterate:
// when the hard-constraint multipliers have grown beyond 1e6 * max(1, |q|, |r|), the normalised
// multipliers y = (pi, lam) / |y| satisfy the homogeneous stationarity G'pi - A'lam = 0 to
// infeasibility_tolerance * (largest constraint coefficient) and certify h'pi + e'lam >
// infeasibility_tolerance * primal_scale (h, e: the constant parts of the dynamics and of the
// inequalities, so that no z satisfies them). kDualInfeasible: a stage cost Hessian
// [Q S'; S R] (or Q_N) is not positive semidefinite, or R + B'PB is singular even after a
// regularised retry (an input direction without cost and bounds).
//
// Non-finite values never leave Solve(): a non-finite step stops the iteration (message
// "numerical breakdown"), and the solution holds the last finite iterate.
//
// No heap allocation outside Setup(); not thread-safe (one solver per thread).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc {

struct IpmSettings {
  int max_iterations = 50;            // Newton (predictor-corrector) steps per Solve(), >= 0
  double tolerance = 1e-9;            // on the scaled primal/dual residuals and complementarity (see above), > 0
  double mu0 = 1.0;                   // cold start: complementarity product t lam of every pair [cost units], > 0
  double cold_slack_min = 1.0;        // cold start: smallest inequality slack t and soft slack s [row units], > 0
  double warm_start_mu = 1e-4;        // warm start: products t lam (s nu) below this are raised to it [cost units], > 0
  double warm_start_local_push = 1.0; // warm start: row slacks start >= this * |c' (dynamics inconsistency)| [-], >= 0
  double step_fraction = 0.995;       // smallest fraction of the step to the boundary t, lam, s, nu = 0, in (0, 1)
  double infeasibility_tolerance = 1e-7;  // relative accuracy of the Farkas certificate [-], > 0
  int max_stall_iterations = 5;       // stop after this many consecutive steps shorter than 1e-10, >= 1
};

// Shifts a solution by one stage for a receding-horizon warm start: stage k of `shifted`
// takes stage k + 1 of `previous` and the last stage is repeated (x_N, u_{N-1}, pi_{N-1}, the
// last input and row multipliers and slacks). `shifted` gets the structure of `previous` (no
// allocation when it already has it); a stage whose row count differs from that of the next
// stage gets zero multipliers and slacks. `shifted` may be `&previous`.
template <int NX, int NU>
void ShiftSolution(const OcpQpSolution<NX, NU>& previous, OcpQpSolution<NX, NU>* shifted);

template <int NX, int NU>
class RiccatiIpmSolver {
 public:
  using VecX = typename OcpQp<NX, NU>::VecX;
  using VecU = typename OcpQp<NX, NU>::VecU;
  using MatXX = typename OcpQp<NX, NU>::MatXX;
  using MatXU = typename OcpQp<NX, NU>::MatXU;
  using MatUU = typename OcpQp<NX, NU>::MatUU;
  using MatUX = typename OcpQp<NX, NU>::MatUX;

  // Allocates all workspace for the horizon and row counts of `problem`, copies and validates
  // the data (ValidateOcpQp) and the settings. Returns kInvalidInput with a message naming the
  // stage and the field when something is wrong (the solver then stays unusable until a valid
  // Setup()), and kSolved otherwise (meaning "ready"; nothing is solved yet, iterations = 0).
  QpResult Setup(const OcpQp<NX, NU>& problem, const IpmSettings& settings);

  // Copies all problem data (LTV relinearisation). Horizon and row counts must be those of
  // Setup(); otherwise, or with data that ValidateOcpQp rejects, the next Solve() returns
  // kInvalidInput with the message. No heap allocation (unless the data is invalid).
  // `validate` = false skips ValidateOcpQp (not the structure checks): for a caller that builds
  // every problem itself from checked settings and a finite state (the MPC planner re-plans
  // thousands of times per episode); non-finite data then ends the solve as a breakdown.
  void UpdateProblem(const OcpQp<NX, NU>& problem, bool validate = true);

  // Copies only x0, b, q, r, the input bounds and the row bounds lower/upper (same checks as
  // UpdateProblem). No heap allocation (unless the data is invalid).
  void UpdateVectors(const OcpQp<NX, NU>& problem);

  // Primal-dual starting point for the next Solve() only (without it Solve() starts cold):
  // x, u, pi, the multipliers and the soft slacks of a solution with the structure of the
  // problem, typically the previous solution shifted by ShiftSolution(). See the header comment
  // for how it is pushed off the boundary. A guess whose sizes differ or that is not finite is
  // ignored and the next result's message says so. No heap allocation.
  void WarmStart(const OcpQpSolution<NX, NU>& guess);

  // Solves the current problem. The status is an outcome, never an exception; solution() holds
  // the last iterate also when the status is not kSolved. No heap allocation.
  QpResult Solve();

  const OcpQpSolution<NX, NU>& solution() const { return solution_; }
  const IpmSettings& settings() const { return settings_; }

 private:
  // One general row, stored contiguously over all stages for cache-friendly sweeps.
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
    bool has_d = false;      // d != 0 (state-only rows skip the input terms)
  };
  // Primal-dual variables of one row side: slack t, multiplier lam, soft slack s and its
  // multiplier nu (s = nu = 0 for hard sides). Also used for directions and targets.
  struct Side {
    double t = 1.0, lam = 0.0, s = 0.0, nu = 0.0;
  };
  // Residuals, elimination data and Newton direction of one row side.
  struct SideWork {
    double rp = 0.0;   // c(z) + s - t
    double rs = 0.0;   // l1 + l2 s - lam - nu
    double w = 0.0;    // Hessian weight after eliminating t, lam, s, nu
    double den = 1.0;  // l2 + nu / s + lam / t (soft sides)
    double w1 = 0.0;   // lam / t of the iterate Factorize() saw (the Newton steps reuse it)
    double g1 = 0.0, rcs_over_s = 0.0;  // soft sides: kept from the gradient for the recovery
    double dt = 0.0, dlam = 0.0, ds = 0.0, dnu = 0.0;
  };

  // A row side's direction (dt, dlam, ds, dnu) in the fields (t, lam, s, nu).
  static Side AffineDirection(const SideWork& w) { return Side{w.dt, w.dlam, w.ds, w.dnu}; }
  bool CheckStructure(const OcpQp<NX, NU>& problem, bool validate = true);
  void CopyMatrices(const OcpQp<NX, NU>& problem);
  void CopyVectors(const OcpQp<NX, NU>& problem);
  void ComputeScales();
  void ColdStart();
  void ApplyWarmStart();
  void ComputeResiduals();
  bool Factorize(double regularization);
  enum class StepKind { kAffine, kCorrector };
  void SolveNewton(StepKind kind, double sigma_mu);
  double MaxStep() const;
  double AffineMu(double alpha) const;
  void TakeStep(double alpha);
  void ExtractSolution();
  void FillResult(QpResult* result) const;

  IpmSettings settings_;
  int N_ = 0;
  bool ready_ = false;          // Setup() succeeded
  std::string invalid_;         // non-empty: why the current problem cannot be solved
  std::string nonconvex_;       // non-empty: which stage Hessian is not positive semidefinite
  bool warm_pending_ = false;   // guess_ holds a start point for the next Solve()
  bool warm_ignored_ = false;   // the last WarmStart() guess was rejected

  // Problem data.
  VecX x0_ = VecX::Zero();
  std::vector<MatXX> A_, Q_;
  std::vector<MatXU> B_;
  std::vector<MatUU> R_;
  std::vector<MatUX> S_;
  std::vector<VecX> b_, q_;
  std::vector<VecU> r_, u_lower_, u_upper_;
  std::vector<VecU> has_u_lower_, has_u_upper_;  // 1 where the bound is finite, else 0
  std::vector<int> row_begin_;                    // rows of stage k: [row_begin_[k], row_begin_[k + 1])
  std::vector<Row> rows_;
  std::vector<int> active_;        // rows with a finite bound, by stage
  std::vector<int> active_begin_;
  std::vector<char> hessian_convex_;  // 1: the stored stage-k Hessian was checked convex  // active rows of stage k: active_[active_begin_[k] .. active_begin_[k + 1])
  int num_pairs_ = 0;                             // complementarity pairs (t lam and s nu)
  double primal_scale_ = 1.0, cost_scale_ = 1.0;  // max(1, |x0|, |b|, |bounds|), max(1, |q|, |r|)
  double coefficient_scale_ = 1.0;                // max(1, |A|, |B|, |C|, |D| of hard rows)

  // Iterate. Box sides: t and lam per input (t = 1, lam = 0 where the bound is infinite).
  std::vector<VecX> x_, pi_;
  std::vector<VecU> u_;
  std::vector<VecU> tb_lo_, tb_up_, lb_lo_, lb_up_;
  std::vector<Side> lo_, up_;  // per row

  // Residuals and their summaries.
  std::vector<VecX> rx_, rdyn_;        // stationarity in x (k = 1..N); dynamics residual (k = 0..N-1)
  std::vector<VecU> ru_;               // stationarity in u
  std::vector<VecU> rpb_lo_, rpb_up_;  // box primal residuals
  std::vector<SideWork> wlo_, wup_;
  double res_primal_ = 0.0, res_dual_ = 0.0, res_comp_ = 0.0, mu_ = 0.0;
  double ray_norm_ = 0.0, ray_value_ = 0.0;  // |G'pi - A'lam| and h'pi + e'lam (hard constraints)
  double z_norm1_ = 0.0;                     // |(u, x_1..x_N)|_1
  double hard_multiplier_ = 0.0;             // max |pi|, lam of hard sides
  double multiplier_ = 0.0;                  // max |pi|, lam, nu of all sides

  // Newton direction (box part; rows are in SideWork) and the affine direction kept for the
  // Mehrotra corrector.
  std::vector<VecX> dx_, dpi_;
  std::vector<VecU> du_;
  std::vector<VecU> dtb_lo_, dtb_up_, dlb_lo_, dlb_up_;
  std::vector<VecU> atb_lo_, atb_up_, alb_lo_, alb_up_;
  // The rows' affine directions are not copied: the corrector reads them from the rows'
  // SideWork (dt, dlam, ds, dnu) before it overwrites them, row by row.

  // Square-root Riccati factorisation and the vectors of the current solve.
  std::vector<MatXX> Lp_;  // P_k = Lp_k Lp_k', k = 1..N
  std::vector<MatUU> Lu_;  // Cholesky factor of R~ + B'PB, k = 0..N-1
  std::vector<MatUX> Lk_;  // Lu^{-1} (S~ + B'PA)
  std::vector<VecU> l_;    // Lu^{-1} (r~ + B'(P rdyn + p))
  std::vector<VecX> p_;    // p_k
  std::vector<VecX> qt_;   // modified gradient in x, k = 1..N
  std::vector<VecU> rt_;   // modified gradient in u

  OcpQpSolution<NX, NU> guess_;
  OcpQpSolution<NX, NU> solution_;
};

}  // namespace sloshdock::mpc
