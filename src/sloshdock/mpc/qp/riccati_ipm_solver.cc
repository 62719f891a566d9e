#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace sloshdock::mpc {

namespace {

// Largest finite |value| of a bound (infinite bounds do not count).
inline double FiniteAbs(double value) { return std::isfinite(value) ? std::abs(value) : 0.0; }

// Hard multipliers must exceed this multiple of max(1, |q|, |r|) before infeasibility is tested.
constexpr double kInfeasibleMultiplier = 1e3;
// Safety factor of the Farkas test h'pi + e'lam > margin |G'pi - A'lam| (|z|_1 + primal_scale).
constexpr double kCertificateMargin = 10.0;
// The fraction to the boundary grows as max(step_fraction, 1 - mu) up to this value: near
// the solution almost full steps, but no pair collapses by more than 1e4 in one step.
constexpr double kMaxStepFraction = 0.9999;
// Steps shorter than this count as a stall.
constexpr double kStallStep = 1e-10;
// Residuals within this factor of the tolerances give kInaccurate instead of kMaxIterations.
constexpr double kInaccurateFactor = 1e3;
// Smallest resolvable complementarity relative to primal_scale * largest multiplier.
constexpr double kCompResolution = 100.0 * std::numeric_limits<double>::epsilon();
// The centring target sigma mu stays above this fraction of the complementarity tolerance.
constexpr double kMuFloorFraction = 0.1;
// Regularisation of the retry when R + B'PB is singular to working precision.
constexpr double kRetryRegularization = 1e-10;

// Cholesky factor L (lower) of a symmetric positive semidefinite matrix, M = L L'. A pivot that
// falls to the rounding level of its diagonal entry (1e-14 relative) is taken as an exact zero
// and its column of L is zero. Returns false when that happened (M is singular to working
// precision) or M has a non-finite entry.
template <int n>
bool CholeskySemidefinite(const Eigen::Matrix<double, n, n>& M, Eigen::Matrix<double, n, n>* L_out) {
  Eigen::Matrix<double, n, n>& L = *L_out;
  L.setZero();
  bool regular = true;
  for (int j = 0; j < n; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!std::isfinite(d)) return false;
    if (!(d > 1e-14 * std::abs(M(j, j))) || !(d > 0.0)) {
      regular = false;
      continue;
    }
    const double ljj = std::sqrt(d);
    L(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double v = M(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / ljj;
    }
  }
  return regular;
}

// Solves L X = B in place for a regular lower-triangular L (small fixed sizes: plain loops).
template <int n, int m>
inline void LowerSolve(const Eigen::Matrix<double, n, n>& L, Eigen::Matrix<double, n, m>* B) {
  for (int c = 0; c < m; ++c) {
    for (int i = 0; i < n; ++i) {
      double v = (*B)(i, c);
      for (int k = 0; k < i; ++k) v -= L(i, k) * (*B)(k, c);
      (*B)(i, c) = v / L(i, i);
    }
  }
}

// Solves L' x = b in place for a regular lower-triangular L.
template <int n>
inline void LowerTransposeSolve(const Eigen::Matrix<double, n, n>& L, Eigen::Matrix<double, n, 1>* b) {
  for (int i = n - 1; i >= 0; --i) {
    double v = (*b)(i);
    for (int k = i + 1; k < n; ++k) v -= L(k, i) * (*b)(k);
    (*b)(i) = v / L(i, i);
  }
}

// True when the symmetric matrix M is positive semidefinite up to 1e-10 of its largest entry
// (pivoted LDL'; fixed sizes, no allocation).
template <int n>
bool IsPositiveSemidefinite(const Eigen::Matrix<double, n, n>& M) {
  const double scale = M.cwiseAbs().maxCoeff();
  if (scale == 0.0) return true;
  const Eigen::LDLT<Eigen::Matrix<double, n, n>> ldlt(M);
  return ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() >= -1e-10 * scale;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Receding-horizon shift.

template <int NX, int NU>
void ShiftSolution(const OcpQpSolution<NX, NU>& previous, OcpQpSolution<NX, NU>* shifted) {
  const int N = static_cast<int>(previous.u.size());
  OcpQpSolution<NX, NU>& out = *shifted;
  if (&out != &previous) {
    // Take the structure of `previous` (vector assignment reuses storage of equal size).
    out.x.resize(N + 1);
    out.u.resize(N);
    out.pi.resize(N);
    out.lam_u_lower.resize(N);
    out.lam_u_upper.resize(N);
    out.lam_lower.resize(N + 1);
    out.lam_upper.resize(N + 1);
    out.slack_lower.resize(N + 1);
    out.slack_upper.resize(N + 1);
    for (int k = 0; k <= N; ++k) {
      const Eigen::Index m = previous.lam_lower[k].size();
      if (out.lam_lower[k].size() != m) out.lam_lower[k].resize(m);
      if (out.lam_upper[k].size() != m) out.lam_upper[k].resize(m);
      if (out.slack_lower[k].size() != m) out.slack_lower[k].resize(m);
      if (out.slack_upper[k].size() != m) out.slack_upper[k].resize(m);
    }
  }
  if (N == 0) return;
  // Ascending order reads stage k + 1 before overwriting it, so the shift works in place.
  for (int k = 0; k < N; ++k) {
    out.x[k] = previous.x[k + 1];
    if (k + 1 < N) {
      out.u[k] = previous.u[k + 1];
      out.pi[k] = previous.pi[k + 1];
      out.lam_u_lower[k] = previous.lam_u_lower[k + 1];
      out.lam_u_upper[k] = previous.lam_u_upper[k + 1];
    }
  }
  out.x[N] = previous.x[N];
  out.u[N - 1] = previous.u[N - 1];
  out.pi[N - 1] = previous.pi[N - 1];
  out.lam_u_lower[N - 1] = previous.lam_u_lower[N - 1];
  out.lam_u_upper[N - 1] = previous.lam_u_upper[N - 1];
  for (int k = 0; k < N; ++k) {
    if (previous.lam_lower[k + 1].size() == out.lam_lower[k].size()) {
      out.lam_lower[k] = previous.lam_lower[k + 1];
      out.lam_upper[k] = previous.lam_upper[k + 1];
      out.slack_lower[k] = previous.slack_lower[k + 1];
      out.slack_upper[k] = previous.slack_upper[k + 1];
    } else {
      out.lam_lower[k].setZero();
      out.lam_upper[k].setZero();
      out.slack_lower[k].setZero();
      out.slack_upper[k].setZero();
    }
  }
  out.lam_lower[N] = previous.lam_lower[N];
  out.lam_upper[N] = previous.lam_upper[N];
  out.slack_lower[N] = previous.slack_lower[N];
  out.slack_upper[N] = previous.slack_upper[N];
}

// ---------------------------------------------------------------------------------------------
// Setup and data updates.

template <int NX, int NU>
QpResult RiccatiIpmSolver<NX, NU>::Setup(const OcpQp<NX, NU>& problem, const IpmSettings& settings) {
  QpResult result;
  result.status = QpStatus::kInvalidInput;
  ready_ = false;
  warm_pending_ = false;
  warm_ignored_ = false;
  // Settings.
  std::string bad;
  if (settings.max_iterations < 0) {
    bad = "max_iterations = " + std::to_string(settings.max_iterations) + " must be >= 0";
  } else if (!(settings.tolerance > 0.0) || !std::isfinite(settings.tolerance)) {
    bad = "tolerance must be finite and > 0";
  } else if (!(settings.mu0 > 0.0) || !std::isfinite(settings.mu0)) {
    bad = "mu0 must be finite and > 0";
  } else if (!(settings.cold_slack_min > 0.0) || !std::isfinite(settings.cold_slack_min)) {
    bad = "cold_slack_min must be finite and > 0";
  } else if (!(settings.warm_start_mu > 0.0) || !std::isfinite(settings.warm_start_mu)) {
    bad = "warm_start_mu must be finite and > 0";
  } else if (!(settings.warm_start_local_push >= 0.0) || !std::isfinite(settings.warm_start_local_push)) {
    bad = "warm_start_local_push must be finite and >= 0";
  } else if (!(settings.step_fraction > 0.0 && settings.step_fraction < 1.0)) {
    bad = "step_fraction must be in (0, 1)";
  } else if (!(settings.infeasibility_tolerance > 0.0) || !std::isfinite(settings.infeasibility_tolerance)) {
    bad = "infeasibility_tolerance must be finite and > 0";
  } else if (settings.max_stall_iterations < 1) {
    bad = "max_stall_iterations must be >= 1";
  }
  if (!bad.empty()) {
    result.message = "IpmSettings: " + bad;
    invalid_ = result.message;
    return result;
  }
  const std::string message = ValidateOcpQp(problem);
  if (!message.empty()) {
    result.message = message;
    invalid_ = message;
    return result;
  }
  settings_ = settings;
  N_ = problem.horizon;
  const int N = N_;

  // Problem data and row layout.
  A_.assign(N, MatXX::Zero());
  B_.assign(N, MatXU::Zero());
  b_.assign(N, VecX::Zero());
  Q_.assign(N + 1, MatXX::Zero());
  q_.assign(N + 1, VecX::Zero());
  R_.assign(N, MatUU::Identity());
  S_.assign(N, MatUX::Zero());
  r_.assign(N, VecU::Zero());
  u_lower_.assign(N, VecU::Zero());
  u_upper_.assign(N, VecU::Zero());
  has_u_lower_.assign(N, VecU::Zero());
  has_u_upper_.assign(N, VecU::Zero());
  row_begin_.assign(N + 2, 0);
  for (int k = 0; k <= N; ++k) row_begin_[k + 1] = row_begin_[k] + static_cast<int>(problem.C[k].rows());
  const int m = row_begin_[N + 1];
  rows_.assign(m, Row());
  active_.clear();
  active_.reserve(m);
  active_begin_.assign(N + 2, 0);
  hessian_convex_.assign(N + 1, 0);

  // Iterate, residuals, directions and factorisation.
  x_.assign(N + 1, VecX::Zero());
  pi_.assign(N, VecX::Zero());
  u_.assign(N, VecU::Zero());
  tb_lo_.assign(N, VecU::Ones());
  tb_up_.assign(N, VecU::Ones());
  lb_lo_.assign(N, VecU::Zero());
  lb_up_.assign(N, VecU::Zero());
  lo_.assign(m, Side());
  up_.assign(m, Side());
  rx_.assign(N + 1, VecX::Zero());
  rdyn_.assign(N, VecX::Zero());
  ru_.assign(N, VecU::Zero());
  rpb_lo_.assign(N, VecU::Zero());
  rpb_up_.assign(N, VecU::Zero());
  wlo_.assign(m, SideWork());
  wup_.assign(m, SideWork());
  dx_.assign(N + 1, VecX::Zero());
  dpi_.assign(N, VecX::Zero());
  du_.assign(N, VecU::Zero());
  dtb_lo_.assign(N, VecU::Zero());
  dtb_up_.assign(N, VecU::Zero());
  dlb_lo_.assign(N, VecU::Zero());
  dlb_up_.assign(N, VecU::Zero());
  atb_lo_.assign(N, VecU::Zero());
  atb_up_.assign(N, VecU::Zero());
  alb_lo_.assign(N, VecU::Zero());
  alb_up_.assign(N, VecU::Zero());
  Lp_.assign(N + 1, MatXX::Zero());
  Lu_.assign(N, MatUU::Identity());
  Lk_.assign(N, MatUX::Zero());
  l_.assign(N, VecU::Zero());
  p_.assign(N + 1, VecX::Zero());
  qt_.assign(N + 1, VecX::Zero());
  rt_.assign(N, VecU::Zero());
  guess_.Resize(problem);
  solution_.Resize(problem);
  solution_.x[0] = problem.x0;

  CopyMatrices(problem);
  CopyVectors(problem);
  ComputeScales();
  invalid_.clear();
  ready_ = true;
  result.status = QpStatus::kSolved;
  return result;
}

template <int NX, int NU>
bool RiccatiIpmSolver<NX, NU>::CheckStructure(const OcpQp<NX, NU>& problem, bool validate) {
  if (!ready_) return false;
  if (problem.horizon != N_ || static_cast<int>(problem.C.size()) != N_ + 1) {
    invalid_ = "horizon " + std::to_string(problem.horizon) + " differs from Setup() (" + std::to_string(N_) + ")";
    return false;
  }
  for (int k = 0; k <= N_; ++k) {
    if (problem.C[k].rows() != row_begin_[k + 1] - row_begin_[k]) {
      invalid_ = "C[" + std::to_string(k) + "] has " + std::to_string(problem.C[k].rows()) +
                 " rows, Setup() had " + std::to_string(row_begin_[k + 1] - row_begin_[k]);
      return false;
    }
  }
  if (validate) {
    const std::string message = ValidateOcpQp(problem);
    if (!message.empty()) {
      invalid_ = message;
      return false;
    }
  }
  invalid_.clear();
  return true;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::UpdateProblem(const OcpQp<NX, NU>& problem, bool validate) {
  if (!CheckStructure(problem, validate)) return;
  CopyMatrices(problem);
  CopyVectors(problem);
  ComputeScales();
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::UpdateVectors(const OcpQp<NX, NU>& problem) {
  if (!CheckStructure(problem)) return;
  CopyVectors(problem);
  ComputeScales();
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::CopyMatrices(const OcpQp<NX, NU>& p) {
  double coefficient = 1.0;
  nonconvex_.clear();
  // A stage whose Hessian blocks are unchanged keeps its convexity verdict (a re-plan with the
  // same weights skips the check).
  for (int k = 0; k <= N_; ++k) {
    if (Q_[k] != p.Q[k] || (k < N_ && (R_[k] != p.R[k] || S_[k] != p.S[k]))) hessian_convex_[k] = 0;
  }
  for (int k = 0; k < N_; ++k) {
    A_[k] = p.A[k];
    B_[k] = p.B[k];
    R_[k] = p.R[k];
    S_[k] = p.S[k];
    coefficient = std::max({coefficient, A_[k].cwiseAbs().maxCoeff(), B_[k].cwiseAbs().maxCoeff()});
  }
  for (int k = 0; k <= N_; ++k) {
    Q_[k] = p.Q[k];
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      Row& row = rows_[i];
      row.c = p.C[k].row(j).transpose();
      if (k < N_) {
        row.d = p.D[k].row(j).transpose();
      } else {
        row.d.setZero();  // D_N is unused
      }
      row.has_d = !row.d.isZero(0.0);
      row.l1 = p.soft_l1[k](j);
      row.l2 = p.soft_l2[k](j);
      row.soft = row.l1 > 0.0 || row.l2 > 0.0;
      if (!row.soft) {
        coefficient = std::max({coefficient, row.c.cwiseAbs().maxCoeff(), row.d.cwiseAbs().maxCoeff()});
      }
    }
  }
  coefficient_scale_ = coefficient;
  // Convexity: [Q_k S_k'; S_k R_k] (k >= 1), R_0 and Q_N positive semidefinite. The message is
  // only built for a non-convex problem.
  for (int k = 0; k <= N_ && nonconvex_.empty(); ++k) {
    if (hessian_convex_[k]) continue;
    bool psd = true;
    if (k == 0) {
      psd = IsPositiveSemidefinite<NU>(R_[0]);
    } else if (k == N_) {
      psd = IsPositiveSemidefinite<NX>(Q_[N_]);
    } else {
      Eigen::Matrix<double, NX + NU, NX + NU> H;
      H.template topLeftCorner<NX, NX>() = Q_[k];
      H.template topRightCorner<NX, NU>() = S_[k].transpose();
      H.template bottomLeftCorner<NU, NX>() = S_[k];
      H.template bottomRightCorner<NU, NU>() = R_[k];
      psd = IsPositiveSemidefinite<NX + NU>(H);
    }
    hessian_convex_[k] = psd ? 1 : 0;
    if (!psd) {
      nonconvex_ = "stage " + std::to_string(k) + ": the cost Hessian " +
                   (k == 0 ? std::string("R") : k == N_ ? std::string("Q") : std::string("[Q S'; S R]")) +
                   " is not positive semidefinite (the QP is not convex)";
    }
  }
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::CopyVectors(const OcpQp<NX, NU>& p) {
  x0_ = p.x0;
  for (int k = 0; k < N_; ++k) {
    b_[k] = p.b[k];
    r_[k] = p.r[k];
    u_lower_[k] = p.u_lower[k];
    u_upper_[k] = p.u_upper[k];
    for (int i = 0; i < NU; ++i) {
      has_u_lower_[k](i) = std::isfinite(u_lower_[k](i)) ? 1.0 : 0.0;
      has_u_upper_[k](i) = std::isfinite(u_upper_[k](i)) ? 1.0 : 0.0;
    }
  }
  for (int k = 0; k <= N_; ++k) {
    q_[k] = p.q[k];
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      Row& row = rows_[i];
      row.lower = p.lower[k](j);
      row.upper = p.upper[k](j);
      row.has_lower = std::isfinite(row.lower);
      row.has_upper = std::isfinite(row.upper);
    }
  }
  // The rows with a finite bound: a free row adds nothing to the residuals, the Hessian or the
  // directions, so the iteration skips it. (The storage is reserved in Setup(): no allocation.)
  active_.clear();
  for (int k = 0; k <= N_; ++k) {
    active_begin_[k] = static_cast<int>(active_.size());
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      if (rows_[i].has_lower || rows_[i].has_upper) active_.push_back(i);
    }
  }
  active_begin_[N_ + 1] = static_cast<int>(active_.size());
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ComputeScales() {
  double primal = std::max(1.0, x0_.cwiseAbs().maxCoeff());
  double cost = 1.0;
  int pairs = 0;
  for (int k = 0; k < N_; ++k) {
    primal = std::max(primal, b_[k].cwiseAbs().maxCoeff());
    cost = std::max(cost, r_[k].cwiseAbs().maxCoeff());
    for (int i = 0; i < NU; ++i) {
      primal = std::max({primal, FiniteAbs(u_lower_[k](i)), FiniteAbs(u_upper_[k](i))});
    }
    pairs += static_cast<int>(has_u_lower_[k].sum() + has_u_upper_[k].sum());
  }
  for (int k = 0; k <= N_; ++k) cost = std::max(cost, q_[k].cwiseAbs().maxCoeff());
  for (const Row& row : rows_) {
    primal = std::max({primal, FiniteAbs(row.lower), FiniteAbs(row.upper)});
    const int sides = (row.has_lower ? 1 : 0) + (row.has_upper ? 1 : 0);
    pairs += row.soft ? 2 * sides : sides;
  }
  primal_scale_ = primal;
  cost_scale_ = cost;
  num_pairs_ = pairs;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::WarmStart(const OcpQpSolution<NX, NU>& guess) {
  warm_pending_ = false;
  warm_ignored_ = true;
  if (!ready_) return;
  const int N = N_;
  // Sizes and finiteness.
  if (static_cast<int>(guess.x.size()) != N + 1 || static_cast<int>(guess.u.size()) != N ||
      static_cast<int>(guess.pi.size()) != N || static_cast<int>(guess.lam_u_lower.size()) != N ||
      static_cast<int>(guess.lam_u_upper.size()) != N || static_cast<int>(guess.lam_lower.size()) != N + 1 ||
      static_cast<int>(guess.lam_upper.size()) != N + 1 || static_cast<int>(guess.slack_lower.size()) != N + 1 ||
      static_cast<int>(guess.slack_upper.size()) != N + 1) {
    return;
  }
  bool finite = true;
  for (int k = 0; k <= N; ++k) {
    const Eigen::Index m = row_begin_[k + 1] - row_begin_[k];
    if (guess.lam_lower[k].size() != m || guess.lam_upper[k].size() != m || guess.slack_lower[k].size() != m ||
        guess.slack_upper[k].size() != m) {
      return;
    }
    finite = finite && guess.x[k].allFinite() && guess.lam_lower[k].allFinite() && guess.lam_upper[k].allFinite() &&
             guess.slack_lower[k].allFinite() && guess.slack_upper[k].allFinite();
    if (k < N) {
      finite = finite && guess.u[k].allFinite() && guess.pi[k].allFinite() && guess.lam_u_lower[k].allFinite() &&
               guess.lam_u_upper[k].allFinite();
    }
  }
  if (!finite) return;
  // Copy into the preallocated guess (equal sizes: no allocation).
  for (int k = 0; k <= N; ++k) {
    guess_.x[k] = guess.x[k];
    guess_.lam_lower[k] = guess.lam_lower[k];
    guess_.lam_upper[k] = guess.lam_upper[k];
    guess_.slack_lower[k] = guess.slack_lower[k];
    guess_.slack_upper[k] = guess.slack_upper[k];
  }
  for (int k = 0; k < N; ++k) {
    guess_.u[k] = guess.u[k];
    guess_.pi[k] = guess.pi[k];
    guess_.lam_u_lower[k] = guess.lam_u_lower[k];
    guess_.lam_u_upper[k] = guess.lam_u_upper[k];
  }
  warm_pending_ = true;
  warm_ignored_ = false;
}

// ---------------------------------------------------------------------------------------------
// Starting points.

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ColdStart() {
  const double theta = settings_.cold_slack_min;
  const double mu0 = settings_.mu0;
  // Inputs at the projection of 0 on the box, states from the rollout, pi = 0.
  x_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    u_[k] = VecU::Zero().cwiseMax(u_lower_[k]).cwiseMin(u_upper_[k]);
    x_[k + 1].noalias() = A_[k] * x_[k] + B_[k] * u_[k];
    x_[k + 1] += b_[k];
    pi_[k].setZero();
  }
  // Box sides: t = max(c, theta), lam = mu0 / t; absent sides keep t = 1, lam = 0.
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < NU; ++i) {
      tb_lo_[k](i) = 1.0;
      lb_lo_[k](i) = 0.0;
      tb_up_[k](i) = 1.0;
      lb_up_[k](i) = 0.0;
      if (has_u_lower_[k](i) > 0.0) {
        tb_lo_[k](i) = std::max(u_[k](i) - u_lower_[k](i), theta);
        lb_lo_[k](i) = mu0 / tb_lo_[k](i);
      }
      if (has_u_upper_[k](i) > 0.0) {
        tb_up_[k](i) = std::max(u_upper_[k](i) - u_[k](i), theta);
        lb_up_[k](i) = mu0 / tb_up_[k](i);
      }
    }
  }
  // Row sides: hard t = max(c, theta); soft s = max(theta, theta - c) and t = c + s >= theta.
  auto start_side = [&](bool present, bool soft, double c, Side* side) {
    *side = Side();
    if (!present) return;
    if (soft) {
      side->s = std::max(theta, theta - c);
      side->t = c + side->s;
      side->nu = mu0 / side->s;
    } else {
      side->t = std::max(c, theta);
    }
    side->lam = mu0 / side->t;
  };
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const Row& row = rows_[i];
      double g = row.c.dot(x_[k]);
      if (k < N_) g += row.d.dot(u_[k]);
      start_side(row.has_lower, row.soft, g - row.lower, &lo_[i]);
      start_side(row.has_upper, row.soft, row.upper - g, &up_[i]);
    }
  }
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ApplyWarmStart() {
  const double mu_w = settings_.warm_start_mu;
  const double root = std::sqrt(mu_w);
  // Pushes a (slack, multiplier) pair off the boundary: the product becomes at least mu_w by
  // raising the smaller partner, and the slack at least `floor`.
  auto push = [&](double floor, double* t, double* lam) {
    const double t0 = std::max(*t, 0.0);
    const double l0 = std::max(*lam, 0.0);
    *t = std::max({t0, mu_w / std::max(l0, root), floor});
    *lam = std::max(l0, mu_w / std::max(t0, root));
  };
  // Primal-dual point of the guess; the dynamics inconsistency into each stage (rdyn_ used as
  // scratch; it is recomputed by ComputeResiduals) sets the local slack floor.
  x_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    x_[k + 1] = guess_.x[k + 1];
    u_[k] = guess_.u[k];
    pi_[k] = guess_.pi[k];
  }
  for (int k = 0; k < N_; ++k) {
    rdyn_[k].noalias() = A_[k] * x_[k] + B_[k] * u_[k];
    rdyn_[k] += b_[k] - x_[k + 1];
  }
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < NU; ++i) {
      tb_lo_[k](i) = 1.0;
      lb_lo_[k](i) = 0.0;
      tb_up_[k](i) = 1.0;
      lb_up_[k](i) = 0.0;
      if (has_u_lower_[k](i) > 0.0) {
        tb_lo_[k](i) = u_[k](i) - u_lower_[k](i);
        lb_lo_[k](i) = guess_.lam_u_lower[k](i);
        push(0.0, &tb_lo_[k](i), &lb_lo_[k](i));
      }
      if (has_u_upper_[k](i) > 0.0) {
        tb_up_[k](i) = u_upper_[k](i) - u_[k](i);
        lb_up_[k](i) = guess_.lam_u_upper[k](i);
        push(0.0, &tb_up_[k](i), &lb_up_[k](i));
      }
    }
  }
  auto start_side = [&](bool present, const Row& row, double c, double lam, double s, double floor, Side* side) {
    *side = Side();
    if (!present) return;
    side->lam = lam;
    if (row.soft) {
      // Soft slack and its multiplier from the slack stationarity l1 + l2 s = lam + nu.
      side->s = s;
      side->nu = row.l1 + row.l2 * std::max(s, 0.0) - lam;
      push(0.0, &side->s, &side->nu);
      side->t = c + side->s;
    } else {
      side->t = c;
    }
    push(floor, &side->t, &side->lam);
  };
  const double kappa = settings_.warm_start_local_push;
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const Row& row = rows_[i];
      double g = row.c.dot(x_[k]);
      if (k < N_) g += row.d.dot(u_[k]);
      // How far the row would move if the inconsistency into or out of this stage were closed.
      double floor = 0.0;
      if (kappa > 0.0) {
        if (k >= 1) floor = std::abs(row.c.dot(rdyn_[k - 1]));
        if (k < N_) floor = std::max(floor, std::abs(row.c.dot(rdyn_[k])));
        floor *= kappa;
      }
      start_side(row.has_lower, row, g - row.lower, guess_.lam_lower[k](j), guess_.slack_lower[k](j), floor, &lo_[i]);
      start_side(row.has_upper, row, row.upper - g, guess_.lam_upper[k](j), guess_.slack_upper[k](j), floor, &up_[i]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Residuals, with the pieces of the Farkas certificate.

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ComputeResiduals() {
  const int N = N_;
  double res_p = 0.0, res_d = 0.0, comp_max = 0.0, comp_sum = 0.0;
  double ray_norm = 0.0, ray_value = 0.0, hard_mult = 0.0, soft_mult = 0.0, z_norm1 = 0.0;
  // One side: primal residual, complementarity, and either the soft-slack stationarity or the
  // certificate value lam * e (e: the constant part of the inequality, sign = +1 lower side).
  auto side = [&](const Row& row, const Side& s, double c, double e, SideWork* w) {
    w->rp = c + s.s - s.t;
    res_p = std::max(res_p, std::abs(w->rp));
    const double prod = s.t * s.lam;
    comp_max = std::max(comp_max, prod);
    comp_sum += prod;
    if (row.soft) {
      w->rs = row.l1 + row.l2 * s.s - s.lam - s.nu;
      res_d = std::max(res_d, std::abs(w->rs));
      const double prod_s = s.s * s.nu;
      comp_max = std::max(comp_max, prod_s);
      comp_sum += prod_s;
      soft_mult = std::max(soft_mult, s.lam);
    } else {
      ray_value += s.lam * e;
      hard_mult = std::max(hard_mult, s.lam);
    }
  };
  for (int k = 0; k <= N; ++k) {
    // Row contributions y [c; d] with y = lam_up - lam_lo. Hard rows go to the "ray" part (the
    // homogeneous stationarity G'pi - A'lam of the certificate), soft rows to the rest.
    VecX ray_x = VecX::Zero(), rest_x = VecX::Zero();
    VecU ray_u = VecU::Zero(), rest_u = VecU::Zero();
    for (int a = active_begin_[k]; a < active_begin_[k + 1]; ++a) {
      const int i = active_[a];
      const Row& row = rows_[i];
      double g = row.c.dot(x_[k]);
      if (k < N && row.has_d) g += row.d.dot(u_[k]);
      const double c0 = k == 0 ? row.c.dot(x0_) : 0.0;  // constant part at stage 0 (x_0 fixed)
      double y = 0.0;
      if (row.has_lower) {
        side(row, lo_[i], g - row.lower, row.lower - c0, &wlo_[i]);
        y -= lo_[i].lam;
      }
      if (row.has_upper) {
        side(row, up_[i], row.upper - g, -(row.upper - c0), &wup_[i]);
        y += up_[i].lam;
      }
      if (y == 0.0) continue;
      if (row.soft) {
        rest_x += y * row.c;
        if (k < N && row.has_d) rest_u += y * row.d;
      } else {
        ray_x += y * row.c;
        if (k < N && row.has_d) ray_u += y * row.d;
      }
    }
    if (k >= 1) ray_x -= pi_[k - 1];
    if (k < N) {
      // Input box.
      for (int i = 0; i < NU; ++i) {
        rpb_lo_[k](i) = 0.0;
        rpb_up_[k](i) = 0.0;
        if (has_u_lower_[k](i) > 0.0) {
          rpb_lo_[k](i) = u_[k](i) - u_lower_[k](i) - tb_lo_[k](i);
          const double prod = tb_lo_[k](i) * lb_lo_[k](i);
          comp_max = std::max(comp_max, prod);
          comp_sum += prod;
          ray_value += lb_lo_[k](i) * u_lower_[k](i);
          hard_mult = std::max(hard_mult, lb_lo_[k](i));
        }
        if (has_u_upper_[k](i) > 0.0) {
          rpb_up_[k](i) = u_upper_[k](i) - u_[k](i) - tb_up_[k](i);
          const double prod = tb_up_[k](i) * lb_up_[k](i);
          comp_max = std::max(comp_max, prod);
          comp_sum += prod;
          ray_value -= lb_up_[k](i) * u_upper_[k](i);
          hard_mult = std::max(hard_mult, lb_up_[k](i));
        }
      }
      res_p = std::max({res_p, rpb_lo_[k].cwiseAbs().maxCoeff(), rpb_up_[k].cwiseAbs().maxCoeff()});
      ray_u += lb_up_[k] - lb_lo_[k];
      // Dynamics.
      rdyn_[k].noalias() = A_[k] * x_[k] + B_[k] * u_[k];
      rdyn_[k] += b_[k] - x_[k + 1];
      res_p = std::max(res_p, rdyn_[k].cwiseAbs().maxCoeff());
      ray_x.noalias() += A_[k].transpose() * pi_[k];
      ray_u.noalias() += B_[k].transpose() * pi_[k];
      ray_value += pi_[k].dot(b_[k]);
      if (k == 0) ray_value += pi_[0].dot(A_[0] * x0_);
      hard_mult = std::max(hard_mult, pi_[k].cwiseAbs().maxCoeff());
      z_norm1 += u_[k].cwiseAbs().sum() + x_[k + 1].cwiseAbs().sum();
      // Stationarity in u.
      ru_[k].noalias() = R_[k] * u_[k] + S_[k] * x_[k];
      ru_[k] += r_[k] + rest_u + ray_u;
      res_d = std::max(res_d, ru_[k].cwiseAbs().maxCoeff());
      ray_norm = std::max(ray_norm, ray_u.cwiseAbs().maxCoeff());
    }
    // Stationarity in x (x_0 is fixed: no condition there).
    if (k >= 1) {
      rx_[k].noalias() = Q_[k] * x_[k];
      if (k < N) rx_[k].noalias() += S_[k].transpose() * u_[k];
      rx_[k] += q_[k] + rest_x + ray_x;
      res_d = std::max(res_d, rx_[k].cwiseAbs().maxCoeff());
      ray_norm = std::max(ray_norm, ray_x.cwiseAbs().maxCoeff());
    }
  }
  res_primal_ = res_p;
  res_dual_ = res_d;
  res_comp_ = comp_max;
  mu_ = num_pairs_ > 0 ? comp_sum / num_pairs_ : 0.0;
  ray_norm_ = ray_norm;
  z_norm1_ = z_norm1;
  ray_value_ = ray_value;
  hard_multiplier_ = hard_mult;
  multiplier_ = std::max(hard_mult, soft_mult);
}

// ---------------------------------------------------------------------------------------------
// Newton step: eliminate the inequalities, factorise the Riccati recursion, solve.

template <int NX, int NU>
bool RiccatiIpmSolver<NX, NU>::Factorize(double regularization) {
  const int N = N_;
  // Hessian weight of one side after eliminating t, lam (and s, nu of a soft side).
  auto weigh = [](const Row& row, const Side& s, SideWork* w) {
    const double w1 = s.lam / s.t;
    w->w1 = w1;
    if (row.soft) {
      const double w2 = s.nu / s.s;
      w->den = row.l2 + w1 + w2;
      w->w = w1 * (row.l2 + w2) / w->den;
    } else {
      w->den = 1.0;
      w->w = w1;
    }
  };
  // Adds W [c; d] [c; d]' of the rows of stage k to the Hessian blocks (Qt and St are null at
  // stage 0, where x_0 is fixed; St and Rt at stage N).
  auto add_rows = [&](int k, MatXX* Qt, MatUX* St, MatUU* Rt) {
    for (int a = active_begin_[k]; a < active_begin_[k + 1]; ++a) {
      const int i = active_[a];
      const Row& row = rows_[i];
      double W = 0.0;
      if (row.has_lower) {
        weigh(row, lo_[i], &wlo_[i]);
        W += wlo_[i].w;
      }
      if (row.has_upper) {
        weigh(row, up_[i], &wup_[i]);
        W += wup_[i].w;
      }
      if (W == 0.0) continue;
      const VecX wc = W * row.c;
      if (Qt != nullptr) Qt->noalias() += wc * row.c.transpose();
      if (Rt != nullptr && row.has_d) {
        if (St != nullptr) St->noalias() += row.d * wc.transpose();
        Rt->noalias() += (W * row.d) * row.d.transpose();
      }
    }
  };

  // Square-root recursion: P_k = Lp_k Lp_k' is positive semidefinite by construction.
  MatXX Qt = Q_[N];
  add_rows(N, &Qt, nullptr, nullptr);
  CholeskySemidefinite<NX>(Qt, &Lp_[N]);
  MatUX St = MatUX::Zero();
  MatUU Rt;
  MatXU LtB;
  MatXX LtA;
  MatUX Sb;
  for (int k = N - 1; k >= 0; --k) {
    Rt = R_[k];
    Rt.diagonal() += lb_lo_[k].cwiseQuotient(tb_lo_[k]) + lb_up_[k].cwiseQuotient(tb_up_[k]);
    if (k > 0) {
      Qt = Q_[k];
      St = S_[k];
      add_rows(k, &Qt, &St, &Rt);
    } else {
      add_rows(k, nullptr, nullptr, &Rt);
    }
    const MatXX& Lp = Lp_[k + 1];
    LtB.noalias() = Lp.transpose() * B_[k];
    Rt.noalias() += LtB.transpose() * LtB;
    if (regularization > 0.0) Rt.diagonal().array() += regularization * (1.0 + Rt.diagonal().cwiseAbs().maxCoeff());
    if (!CholeskySemidefinite<NU>(Rt, &Lu_[k])) return false;
    if (k > 0) {
      LtA.noalias() = Lp.transpose() * A_[k];
      Sb = St;
      Sb.noalias() += LtB.transpose() * LtA;
      LowerSolve<NU, NX>(Lu_[k], &Sb);
      Lk_[k] = Sb;
      Qt.noalias() += LtA.transpose() * LtA;
      Qt.noalias() -= Sb.transpose() * Sb;
      CholeskySemidefinite<NX>(Qt, &Lp_[k]);
    }
  }
  return true;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::SolveNewton(StepKind kind, double sigma_mu) {
  const int N = N_;
  // Complementarity right-hand side: affine t lam; corrector t lam + dt_aff dlam_aff - sigma mu.
  const bool corrector = kind == StepKind::kCorrector;
  auto rc_pair = [&](double t, double lam, double at, double alam) {
    return corrector ? t * lam + at * alam - sigma_mu : t * lam;
  };
  // Gradient contribution of one side, G = g1 (hard) or g1 - w1 (rs + rcs / s + g1) / den
  // (soft) with g1 = (rc + lam rp) / t; it enters the modified gradient as +-G [c; d].
  // g1 and rcs / s are kept for the recovery below.
  auto side_gradient = [&](const Row& row, const Side& s, const Side& a, SideWork* w) {
    const double rc = rc_pair(s.t, s.lam, a.t, a.lam);
    const double g1 = (rc + s.lam * w->rp) / s.t;
    if (!row.soft) return g1;
    w->g1 = g1;
    w->rcs_over_s = rc_pair(s.s, s.nu, a.s, a.nu) / s.s;
    return g1 - w->w1 * (w->rs + w->rcs_over_s + g1) / w->den;
  };

  // Modified gradients q~ (k = 1..N) and r~ (k = 0..N-1).
  for (int k = 0; k <= N; ++k) {
    VecX qt = k >= 1 ? rx_[k] : VecX::Zero();
    VecU rt = k < N ? ru_[k] : VecU::Zero();
    for (int a = active_begin_[k]; a < active_begin_[k + 1]; ++a) {
      const int i = active_[a];
      const Row& row = rows_[i];
      double G = 0.0;
      if (row.has_lower) G += side_gradient(row, lo_[i], AffineDirection(wlo_[i]), &wlo_[i]);
      if (row.has_upper) G -= side_gradient(row, up_[i], AffineDirection(wup_[i]), &wup_[i]);
      if (G == 0.0) continue;
      if (k >= 1) qt += G * row.c;
      if (k < N && row.has_d) rt += G * row.d;
    }
    if (k < N) {
      for (int i = 0; i < NU; ++i) {
        if (has_u_lower_[k](i) > 0.0) {
          const double rc = rc_pair(tb_lo_[k](i), lb_lo_[k](i), atb_lo_[k](i), alb_lo_[k](i));
          rt(i) += (rc + lb_lo_[k](i) * rpb_lo_[k](i)) / tb_lo_[k](i);
        }
        if (has_u_upper_[k](i) > 0.0) {
          const double rc = rc_pair(tb_up_[k](i), lb_up_[k](i), atb_up_[k](i), alb_up_[k](i));
          rt(i) -= (rc + lb_up_[k](i) * rpb_up_[k](i)) / tb_up_[k](i);
        }
      }
      rt_[k] = rt;
    }
    qt_[k] = qt;
  }

  // Backward vector recursion: with v = P_{k+1} rdyn_k + p_{k+1}, l_k = Lu^{-1} (r~ + B'v) and
  // p_k = q~ + A'v - Lk' l_k.
  p_[N] = qt_[N];
  VecX v, tmp;
  VecU rb;
  for (int k = N - 1; k >= 0; --k) {
    tmp.noalias() = Lp_[k + 1].transpose() * rdyn_[k];
    v.noalias() = Lp_[k + 1] * tmp;
    v += p_[k + 1];
    rb = rt_[k];
    rb.noalias() += B_[k].transpose() * v;
    LowerSolve<NU, 1>(Lu_[k], &rb);
    l_[k] = rb;
    if (k > 0) {
      p_[k] = qt_[k];
      p_[k].noalias() += A_[k].transpose() * v;
      p_[k].noalias() -= Lk_[k].transpose() * rb;
    }
  }

  // Forward substitution: du = -Lu^{-T} (Lk dx + l), dx' = A dx + B du + rdyn, dpi = P dx' + p.
  dx_[0].setZero();
  for (int k = 0; k < N; ++k) {
    VecU g = l_[k];
    if (k > 0) g.noalias() += Lk_[k] * dx_[k];
    LowerTransposeSolve<NU>(Lu_[k], &g);
    du_[k] = -g;
    dx_[k + 1].noalias() = A_[k] * dx_[k] + B_[k] * du_[k];
    dx_[k + 1] += rdyn_[k];
    tmp.noalias() = Lp_[k + 1].transpose() * dx_[k + 1];
    dpi_[k].noalias() = Lp_[k + 1] * tmp;
    dpi_[k] += p_[k + 1];
  }

  // Recover the inequality directions of one side from delta = +-[c; d]'[dx; du]:
  // ds = -(rs + rcs / s + g1 + w1 delta) / den, dt = delta + ds + rp,
  // dlam = -(rc + lam dt) / t, dnu = -(rcs + nu ds) / s.
  auto recover = [&](const Row& row, const Side& s, const Side& a, double delta, SideWork* w) {
    const double rc = rc_pair(s.t, s.lam, a.t, a.lam);
    if (row.soft) {
      const double rcs = rc_pair(s.s, s.nu, a.s, a.nu);
      w->ds = -(w->rs + w->rcs_over_s + w->g1 + w->w1 * delta) / w->den;
      w->dnu = -(rcs + s.nu * w->ds) / s.s;
    } else {
      w->ds = 0.0;
      w->dnu = 0.0;
    }
    w->dt = delta + w->ds + w->rp;
    w->dlam = -(rc + s.lam * w->dt) / s.t;
  };
  for (int k = 0; k <= N; ++k) {
    for (int a = active_begin_[k]; a < active_begin_[k + 1]; ++a) {
      const int i = active_[a];
      const Row& row = rows_[i];
      double delta = k >= 1 ? row.c.dot(dx_[k]) : 0.0;
      if (k < N && row.has_d) delta += row.d.dot(du_[k]);
      if (row.has_lower) recover(row, lo_[i], AffineDirection(wlo_[i]), delta, &wlo_[i]);
      if (row.has_upper) recover(row, up_[i], AffineDirection(wup_[i]), -delta, &wup_[i]);
    }
    if (k < N) {
      for (int i = 0; i < NU; ++i) {
        dtb_lo_[k](i) = 0.0;
        dlb_lo_[k](i) = 0.0;
        dtb_up_[k](i) = 0.0;
        dlb_up_[k](i) = 0.0;
        if (has_u_lower_[k](i) > 0.0) {
          const double rc = rc_pair(tb_lo_[k](i), lb_lo_[k](i), atb_lo_[k](i), alb_lo_[k](i));
          dtb_lo_[k](i) = du_[k](i) + rpb_lo_[k](i);
          dlb_lo_[k](i) = -(rc + lb_lo_[k](i) * dtb_lo_[k](i)) / tb_lo_[k](i);
        }
        if (has_u_upper_[k](i) > 0.0) {
          const double rc = rc_pair(tb_up_[k](i), lb_up_[k](i), atb_up_[k](i), alb_up_[k](i));
          dtb_up_[k](i) = -du_[k](i) + rpb_up_[k](i);
          dlb_up_[k](i) = -(rc + lb_up_[k](i) * dtb_up_[k](i)) / tb_up_[k](i);
        }
      }
    }
  }

  // Keep the affine directions for the corrector.
  if (kind == StepKind::kAffine) {
    for (int k = 0; k < N; ++k) {
      atb_lo_[k] = dtb_lo_[k];
      atb_up_[k] = dtb_up_[k];
      alb_lo_[k] = dlb_lo_[k];
      alb_up_[k] = dlb_up_[k];
    }
  }
}

// Largest step in (0, 1] that keeps t, lam, s, nu >= 0; NaN when the direction is not finite.
template <int NX, int NU>
double RiccatiIpmSolver<NX, NU>::MaxStep() const {
  double alpha = 1.0;
  double check = 0.0;  // sum of all direction entries: NaN or inf if any of them is
  auto limit = [&](double v, double dv) {
    check += dv;
    if (dv < 0.0) alpha = std::min(alpha, -v / dv);
  };
  for (int k = 0; k < N_; ++k) {
    check += dx_[k + 1].sum() + du_[k].sum() + dpi_[k].sum();
    for (int i = 0; i < NU; ++i) {
      if (has_u_lower_[k](i) > 0.0) {
        limit(tb_lo_[k](i), dtb_lo_[k](i));
        limit(lb_lo_[k](i), dlb_lo_[k](i));
      }
      if (has_u_upper_[k](i) > 0.0) {
        limit(tb_up_[k](i), dtb_up_[k](i));
        limit(lb_up_[k](i), dlb_up_[k](i));
      }
    }
  }
  for (const int i : active_) {
    const Row& row = rows_[i];
    if (row.has_lower) {
      limit(lo_[i].t, wlo_[i].dt);
      limit(lo_[i].lam, wlo_[i].dlam);
      if (row.soft) {
        limit(lo_[i].s, wlo_[i].ds);
        limit(lo_[i].nu, wlo_[i].dnu);
      }
    }
    if (row.has_upper) {
      limit(up_[i].t, wup_[i].dt);
      limit(up_[i].lam, wup_[i].dlam);
      if (row.soft) {
        limit(up_[i].s, wup_[i].ds);
        limit(up_[i].nu, wup_[i].dnu);
      }
    }
  }
  return std::isfinite(check) ? alpha : std::numeric_limits<double>::quiet_NaN();
}

// Mean complementarity after a step alpha along the current direction.
template <int NX, int NU>
double RiccatiIpmSolver<NX, NU>::AffineMu(double alpha) const {
  if (num_pairs_ == 0) return 0.0;
  double sum = 0.0;
  auto pair = [&](double t, double dt, double l, double dl) { sum += (t + alpha * dt) * (l + alpha * dl); };
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < NU; ++i) {
      if (has_u_lower_[k](i) > 0.0) pair(tb_lo_[k](i), dtb_lo_[k](i), lb_lo_[k](i), dlb_lo_[k](i));
      if (has_u_upper_[k](i) > 0.0) pair(tb_up_[k](i), dtb_up_[k](i), lb_up_[k](i), dlb_up_[k](i));
    }
  }
  for (const int i : active_) {
    const Row& row = rows_[i];
    if (row.has_lower) {
      pair(lo_[i].t, wlo_[i].dt, lo_[i].lam, wlo_[i].dlam);
      if (row.soft) pair(lo_[i].s, wlo_[i].ds, lo_[i].nu, wlo_[i].dnu);
    }
    if (row.has_upper) {
      pair(up_[i].t, wup_[i].dt, up_[i].lam, wup_[i].dlam);
      if (row.soft) pair(up_[i].s, wup_[i].ds, up_[i].nu, wup_[i].dnu);
    }
  }
  return sum / num_pairs_;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::TakeStep(double alpha) {
  for (int k = 0; k < N_; ++k) {
    x_[k + 1] += alpha * dx_[k + 1];
    u_[k] += alpha * du_[k];
    pi_[k] += alpha * dpi_[k];
    // Infinite sides keep t = 1, lam = 0 (their directions are zero).
    tb_lo_[k] += alpha * dtb_lo_[k];
    tb_up_[k] += alpha * dtb_up_[k];
    lb_lo_[k] += alpha * dlb_lo_[k];
    lb_up_[k] += alpha * dlb_up_[k];
  }
  auto step = [alpha](Side* s, const SideWork& w) {
    s->t += alpha * w.dt;
    s->lam += alpha * w.dlam;
    s->s += alpha * w.ds;
    s->nu += alpha * w.dnu;
  };
  for (const int i : active_) {
    if (rows_[i].has_lower) step(&lo_[i], wlo_[i]);
    if (rows_[i].has_upper) step(&up_[i], wup_[i]);
  }
}

// ---------------------------------------------------------------------------------------------
// Solve.

template <int NX, int NU>
QpResult RiccatiIpmSolver<NX, NU>::Solve() {
  const auto start = std::chrono::steady_clock::now();
  QpResult result;
  if (!ready_ || !invalid_.empty()) {
    result.status = QpStatus::kInvalidInput;
    result.message = invalid_.empty() ? "Setup() has not succeeded" : invalid_;
    return result;
  }
  if (!nonconvex_.empty()) {
    result.status = QpStatus::kDualInfeasible;
    result.message = nonconvex_;
    warm_pending_ = false;
    return result;
  }
  const bool warm = warm_pending_;
  if (warm) {
    ApplyWarmStart();
  } else {
    ColdStart();
  }
  warm_pending_ = false;

  const double tol = settings_.tolerance;
  const double tol_p = tol * primal_scale_;
  double tol_d = tol * cost_scale_;
  double tol_c = tol_d;
  bool breakdown = false;
  bool stalled = false;
  int stall_count = 0;
  int iterations = 0;
  QpStatus status = QpStatus::kMaxIterations;
  for (;;) {
    ComputeResiduals();
    if (!std::isfinite(res_primal_ + res_dual_ + res_comp_ + ray_norm_ + ray_value_)) {
      breakdown = true;
      break;
    }
    // Stationarity sums multipliers and cannot be resolved more finely than their size;
    // complementarity is held to the cost scale unless double precision cannot resolve t lam
    // that finely (t known to eps * primal_scale).
    tol_d = tol * std::max(cost_scale_, multiplier_);
    tol_c = std::max(tol * cost_scale_, kCompResolution * primal_scale_ * multiplier_);
    if (res_primal_ <= tol_p && res_dual_ <= tol_d && res_comp_ <= tol_c) {
      status = QpStatus::kSolved;
      break;
    }
    // Farkas certificate of primal infeasibility from diverging hard multipliers: for any
    // feasible z*, h'pi + e'lam = -(G'pi - A'lam)'z* - lam'c(z*) <= |G'pi - A'lam|_inf |z*|_1,
    // so a value well above that bound (the iterate's |z|_1 standing in for |z*|_1) proves
    // that no feasible point exists.
    if (hard_multiplier_ > kInfeasibleMultiplier * cost_scale_ &&
        ray_value_ > kCertificateMargin * ray_norm_ * (z_norm1_ + primal_scale_) &&
        ray_value_ > settings_.infeasibility_tolerance * primal_scale_ * hard_multiplier_) {
      status = QpStatus::kPrimalInfeasible;
      break;
    }
    if (iterations >= settings_.max_iterations || stalled) break;

    // Factorise (one regularised retry); a singular R + B'PB means an input direction with
    // neither cost nor bounds.
    if (!Factorize(0.0) && !Factorize(kRetryRegularization)) {
      status = QpStatus::kDualInfeasible;
      break;
    }
    // Predictor (affine scaling), then Mehrotra's corrector with centring sigma mu, sigma from
    // his rule (mu_aff / mu)^3.
    SolveNewton(StepKind::kAffine, 0.0);
    double alpha = MaxStep();  // NaN for a non-finite direction; 1 without inequalities
    if (num_pairs_ > 0 && std::isfinite(alpha)) {
      const double alpha_aff = alpha;
      const double ratio = mu_ > 0.0 ? std::min(1.0, std::max(0.0, AffineMu(alpha_aff) / mu_)) : 0.0;
      const double sigma_mu = std::max(ratio * ratio * ratio * mu_, kMuFloorFraction * tol_c);
      SolveNewton(StepKind::kCorrector, sigma_mu);
      const double alpha_max = MaxStep();
      const double tau = std::min(std::max(settings_.step_fraction, 1.0 - mu_), kMaxStepFraction);
      alpha = std::min(1.0, tau * alpha_max);
    }
    if (!std::isfinite(alpha)) {
      breakdown = true;
      break;
    }
    TakeStep(alpha);
    ++iterations;
    stall_count = alpha < kStallStep ? stall_count + 1 : 0;
    stalled = stall_count >= settings_.max_stall_iterations;
  }

  if (status == QpStatus::kMaxIterations && res_primal_ <= kInaccurateFactor * tol_p &&
      res_dual_ <= kInaccurateFactor * tol_d && res_comp_ <= kInaccurateFactor * tol_c) {
    status = QpStatus::kInaccurate;
  }
  ExtractSolution();
  result.status = status;
  result.iterations = iterations;
  FillResult(&result);
  if (breakdown) {
    result.message = "numerical breakdown (non-finite values) after " + std::to_string(iterations) +
                     " iterations; the solution holds the last finite iterate";
  } else if (status == QpStatus::kDualInfeasible) {
    result.message = "R + B'PB is singular: an input direction has neither cost nor bounds";
  } else if (stalled && status != QpStatus::kSolved) {
    result.message = "stalled: " + std::to_string(settings_.max_stall_iterations) + " steps shorter than 1e-10";
  }
  if (warm_ignored_ && !warm) {
    if (!result.message.empty()) result.message += "; ";
    result.message += "warm start ignored (sizes differ or not finite)";
  }
  warm_ignored_ = false;
  result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ExtractSolution() {
  OcpQpSolution<NX, NU>& s = solution_;
  s.x[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    s.x[k + 1] = x_[k + 1];
    s.u[k] = u_[k];
    s.pi[k] = pi_[k];
    s.lam_u_lower[k] = lb_lo_[k];
    s.lam_u_upper[k] = lb_up_[k];
  }
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const Row& row = rows_[i];
      s.lam_lower[k](j) = row.has_lower ? lo_[i].lam : 0.0;
      s.lam_upper[k](j) = row.has_upper ? up_[i].lam : 0.0;
      s.slack_lower[k](j) = row.has_lower && row.soft ? lo_[i].s : 0.0;
      s.slack_upper[k](j) = row.has_upper && row.soft ? up_[i].s : 0.0;
    }
  }
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::FillResult(QpResult* result) const {
  result->primal_residual = res_primal_;
  result->dual_residual = res_dual_;
  // Objective of ocp_qp.h on the stored data (the same formula as OcpQpObjective).
  const OcpQpSolution<NX, NU>& s = solution_;
  double f = 0.0;
  for (int k = 0; k < N_; ++k) {
    f += 0.5 * s.x[k].dot(Q_[k] * s.x[k]) + s.u[k].dot(S_[k] * s.x[k]) + 0.5 * s.u[k].dot(R_[k] * s.u[k]) +
         q_[k].dot(s.x[k]) + r_[k].dot(s.u[k]);
  }
  f += 0.5 * s.x[N_].dot(Q_[N_] * s.x[N_]) + q_[N_].dot(s.x[N_]);
  double max_slack = 0.0;
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const double sl = s.slack_lower[k](j), su = s.slack_upper[k](j);
      f += rows_[i].l1 * (sl + su) + 0.5 * rows_[i].l2 * (sl * sl + su * su);
      max_slack = std::max({max_slack, sl, su});
    }
  }
  result->objective = f;
  result->max_slack = max_slack;
}

#define SLOSHDOCK_INSTANTIATE_RICCATI_IPM(NX, NU) \
  template class RiccatiIpmSolver<NX, NU>;        \
  template void ShiftSolution(const OcpQpSolution<NX, NU>&, OcpQpSolution<NX, NU>*);
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(6, 3)
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(12, 6)
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(2, 1)
#undef SLOSHDOCK_INSTANTIATE_RICCATI_IPM

}  // namespace sloshdock::mpc
