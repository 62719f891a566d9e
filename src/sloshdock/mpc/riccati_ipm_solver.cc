#include "sloshdock/mpc/riccati_ipm_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#if defined(IPM_TRACE) || defined(IPM_TRACE2)
#include <cstdio>
#include <Eigen/Eigenvalues>
#include <iostream>
#endif

namespace sloshdock::mpc {

namespace {

// Largest finite |value| of a bound (infinite bounds do not count).
inline double FiniteAbs(double value) { return std::isfinite(value) ? std::abs(value) : 0.0; }

// Multipliers grow past this multiple of dual_scale before infeasibility is considered.
constexpr double kInfeasibleMultiplier = 1e6;
// Steps shorter than this count as a stall.
constexpr double kStallStep = 1e-10;
// Residuals within this factor of the tolerances give kInaccurate instead of a failure.
constexpr double kInaccurateFactor = 1e3;

// Cholesky factor L (lower) of a symmetric positive semidefinite matrix, M = L L'. A pivot that
// falls to the rounding level of its diagonal entry (1e-14 relative) is taken as an exact zero:
// its column of L is zero. Returns false when that happened (M is singular to working
// precision) or M has a non-finite entry.
template <int n>
bool CholeskySemidefinite(const Eigen::Matrix<double, n, n>& M, Eigen::Matrix<double, n, n>* L_out) {
  Eigen::Matrix<double, n, n>& L = *L_out;
  L.setZero();
  bool regular = true;
  for (int j = 0; j < n; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 1e-14 * std::abs(M(j, j))) || !(d > 0.0)) {
      if (!std::isfinite(d)) return false;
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
  ready_ = false;
  warm_pending_ = false;
  warm_ignored_ = false;
  // Settings.
  std::string bad;
  if (settings.max_iterations < 0) bad = "max_iterations must be >= 0";
  else if (!(settings.tolerance > 0.0)) bad = "tolerance must be > 0";
  else if (!(settings.mu0 > 0.0) || !std::isfinite(settings.mu0)) bad = "mu0 must be finite and > 0";
  else if (!(settings.cold_slack_min > 0.0) || !std::isfinite(settings.cold_slack_min)) bad = "cold_slack_min must be finite and > 0";
  else if (!(settings.warm_start_mu > 0.0) || !std::isfinite(settings.warm_start_mu)) bad = "warm_start_mu must be finite and > 0";
  else if (!(settings.step_fraction > 0.0 && settings.step_fraction < 1.0)) bad = "step_fraction must be in (0, 1)";
  else if (!(settings.infeasibility_tolerance > 0.0)) bad = "infeasibility_tolerance must be > 0";
  else if (settings.max_stall_iterations < 1) bad = "max_stall_iterations must be >= 1";
  if (!bad.empty()) {
    result.status = QpStatus::kInvalidInput;
    result.message = "IpmSettings: " + bad;
    invalid_ = result.message;
    return result;
  }
  const std::string message = ValidateOcpQp(problem);
  if (!message.empty()) {
    result.status = QpStatus::kInvalidInput;
    result.message = message;
    invalid_ = message;
    return result;
  }
  settings_ = settings;
  N_ = problem.horizon;
  const int N = N_;

  // Stage data and row layout.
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
  stage_push_.assign(N + 1, 0.0);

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
  g_.assign(m, 0.0);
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
  wb_.assign(N, VecU::Zero());
  atb_lo_.assign(N, VecU::Zero());
  atb_up_.assign(N, VecU::Zero());
  alb_lo_.assign(N, VecU::Zero());
  alb_up_.assign(N, VecU::Zero());
  alo_.assign(m, Side());
  aup_.assign(m, Side());
  Lp_.assign(N + 1, MatXX::Zero());
  L_.assign(N, MatUU::Identity());
  Lk_.assign(N, MatUX::Zero());
  l_.assign(N, VecU::Zero());
  p_.assign(N + 1, VecX::Zero());
  qt_.assign(N + 1, VecX::Zero());
  rt_.assign(N, VecU::Zero());
  guess_.Resize(problem);
  solution_.Resize(problem);

  CopyMatrices(problem);
  CopyVectors(problem);
  ComputeScales();
  invalid_.clear();
  ready_ = true;
  result.status = QpStatus::kSolved;
  return result;
}

template <int NX, int NU>
bool RiccatiIpmSolver<NX, NU>::CheckStructure(const OcpQp<NX, NU>& problem) {
  if (!ready_) return false;
  if (problem.horizon != N_ || static_cast<int>(problem.C.size()) != N_ + 1) {
    invalid_ = "horizon differs from Setup()";
    return false;
  }
  for (int k = 0; k <= N_; ++k) {
    if (problem.C[k].rows() != row_begin_[k + 1] - row_begin_[k]) {
      invalid_ = "C[" + std::to_string(k) + "] row count differs from Setup()";
      return false;
    }
  }
  const std::string message = ValidateOcpQp(problem);
  if (!message.empty()) {
    invalid_ = message;
    return false;
  }
  invalid_.clear();
  return true;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::UpdateProblem(const OcpQp<NX, NU>& problem) {
  if (!CheckStructure(problem)) return;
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
      row.d = k < N_ ? VecU(p.D[k].row(j).transpose()) : VecU::Zero();
      row.l1 = p.soft_l1[k](j);
      row.l2 = p.soft_l2[k](j);
      row.soft = row.l1 > 0.0 || row.l2 > 0.0;
      if (!row.soft) {
        coefficient = std::max({coefficient, row.c.cwiseAbs().maxCoeff(), row.d.cwiseAbs().maxCoeff()});
      }
    }
  }
  hard_cert_scale_ = coefficient;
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
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ComputeScales() {
  double primal = std::max(1.0, x0_.cwiseAbs().maxCoeff());
  double dual = 1.0;
  int pairs = 0;
  for (int k = 0; k < N_; ++k) {
    primal = std::max(primal, b_[k].cwiseAbs().maxCoeff());
    dual = std::max(dual, r_[k].cwiseAbs().maxCoeff());
    for (int i = 0; i < NU; ++i) {
      primal = std::max({primal, FiniteAbs(u_lower_[k](i)), FiniteAbs(u_upper_[k](i))});
    }
    pairs += static_cast<int>(has_u_lower_[k].sum() + has_u_upper_[k].sum());
  }
  for (int k = 0; k <= N_; ++k) dual = std::max(dual, q_[k].cwiseAbs().maxCoeff());
  for (const Row& row : rows_) {
    primal = std::max({primal, FiniteAbs(row.lower), FiniteAbs(row.upper)});
    const int sides = (row.has_lower ? 1 : 0) + (row.has_upper ? 1 : 0);
    pairs += row.soft ? 2 * sides : sides;
  }
  primal_scale_ = primal;
  dual_scale_ = dual;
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
  // Copy into the preallocated guess (same sizes: no allocation).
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
  // Box sides: t = max(c, theta), lam = mu0 / t.
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < NU; ++i) {
      if (has_u_lower_[k](i) > 0.0) {
        tb_lo_[k](i) = std::max(u_[k](i) - u_lower_[k](i), theta);
        lb_lo_[k](i) = mu0 / tb_lo_[k](i);
      } else {
        tb_lo_[k](i) = 1.0;
        lb_lo_[k](i) = 0.0;
      }
      if (has_u_upper_[k](i) > 0.0) {
        tb_up_[k](i) = std::max(u_upper_[k](i) - u_[k](i), theta);
        lb_up_[k](i) = mu0 / tb_up_[k](i);
      } else {
        tb_up_[k](i) = 1.0;
        lb_up_[k](i) = 0.0;
      }
    }
  }
  // Row sides: hard t = max(c, theta); soft s = max(theta, theta - c), t = c + s.
  auto start_side = [&](bool present, bool soft, double c, Side* side) {
    if (!present) {
      *side = Side();
      return;
    }
    if (soft) {
      side->s = std::max(theta, theta - c);
      side->t = c + side->s;
      side->nu = mu0 / side->s;
    } else {
      side->s = 0.0;
      side->t = std::max(c, theta);
      side->nu = 0.0;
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
  // Push a (slack, multiplier) pair off the boundary so that its product is at least mu_w.
  double local = 0.0;  // slack floor of the current stage
  auto push = [&](double* t, double* lam) {
    const double t0 = std::max(*t, 0.0);
    const double l0 = std::max(*lam, 0.0);
    *t = std::max({t0, mu_w / std::max(l0, root), warm_t_min_, local});
    *lam = std::max({l0, mu_w / std::max(t0, root), warm_lam_min_});
  };
  // Local inconsistency of the guess: the dynamics residual into each stage (rdyn_ as scratch).
  x_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    const VecX& xk = k == 0 ? x0_ : guess_.x[k];
    rdyn_[k] = A_[k] * xk + B_[k] * guess_.u[k] + b_[k] - guess_.x[k + 1];
  }
  for (int k = 0; k < N_; ++k) {
    u_[k] = guess_.u[k];
    pi_[k] = guess_.pi[k];
    if (warm_rollout_) {
      x_[k + 1].noalias() = A_[k] * x_[k] + B_[k] * u_[k];
      x_[k + 1] += b_[k];
    } else {
      x_[k + 1] = guess_.x[k + 1];
    }
  }
  for (int k = 0; k < N_; ++k) {
    local = 0.0;
    for (int i = 0; i < NU; ++i) {
      if (has_u_lower_[k](i) > 0.0) {
        tb_lo_[k](i) = u_[k](i) - u_lower_[k](i);
        lb_lo_[k](i) = guess_.lam_u_lower[k](i);
        push(&tb_lo_[k](i), &lb_lo_[k](i));
      } else {
        tb_lo_[k](i) = 1.0;
        lb_lo_[k](i) = 0.0;
      }
      if (has_u_upper_[k](i) > 0.0) {
        tb_up_[k](i) = u_upper_[k](i) - u_[k](i);
        lb_up_[k](i) = guess_.lam_u_upper[k](i);
        push(&tb_up_[k](i), &lb_up_[k](i));
      } else {
        tb_up_[k](i) = 1.0;
        lb_up_[k](i) = 0.0;
      }
    }
  }
  auto start_side = [&](bool present, const Row& row, double c, double lam, double s, Side* side) {
    *side = Side();
    if (!present) return;
    side->lam = lam;
    if (row.soft) {
      // Soft slack and its multiplier from the slack stationarity l1 + l2 s = lam + nu.
      side->s = s;
      side->nu = row.l1 + row.l2 * std::max(s, 0.0) - lam;
      const double keep = local;
      local = 0.0;
      push(&side->s, &side->nu);
      local = keep;
      side->t = c + side->s;
    } else {
      side->t = c;
    }
    push(&side->t, &side->lam);
  };
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const Row& row = rows_[i];
      local = k >= 1 ? std::abs(row.c.dot(rdyn_[k - 1])) : 0.0;
      if (k < N_) local = std::max(local, std::abs(row.c.dot(rdyn_[k])));
      local *= warm_local_;
      double g = row.c.dot(x_[k]);
      if (k < N_) g += row.d.dot(u_[k]);
      start_side(row.has_lower, row, g - row.lower, guess_.lam_lower[k](j), guess_.slack_lower[k](j), &lo_[i]);
      start_side(row.has_upper, row, row.upper - g, guess_.lam_upper[k](j), guess_.slack_upper[k](j), &up_[i]);
    }
  }
  if (warm_pi_) {
    // Dynamics multipliers from the stationarity in x, backwards: pi_{k-1} = Q x + S'u + q + A'pi_k + C'y.
    for (int k = N_; k >= 1; --k) {
      VecX v = Q_[k] * x_[k] + q_[k];
      if (k < N_) v.noalias() += S_[k].transpose() * u_[k] + A_[k].transpose() * pi_[k];
      for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
        const double y = (rows_[i].has_upper ? up_[i].lam : 0.0) - (rows_[i].has_lower ? lo_[i].lam : 0.0);
        v += y * rows_[i].c;
      }
      pi_[k - 1] = v;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Residuals, including the pieces of the Farkas certificate.

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ComputeResiduals() {
  const int N = N_;
  double res_p = 0.0, res_d = 0.0, comp_max = 0.0, comp_sum = 0.0;
  double ray_norm = 0.0, ray_value = 0.0, mult = 0.0, mult_soft = 0.0;
  for (int k = 0; k <= N; ++k) {
    // Row contributions: y = lam_up - lam_lo multiplies [c; d] in the stationarity; hard rows
    // go to the ray part (the homogeneous stationarity G'pi - A'lam), soft rows to the rest.
    VecX ray_x = VecX::Zero(), rest_x = VecX::Zero();
    VecU ray_u = VecU::Zero(), rest_u = VecU::Zero();
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const Row& row = rows_[i];
      double g = row.c.dot(x_[k]);
      if (k < N) g += row.d.dot(u_[k]);
      g_[i] = g;
      const double c0 = k == 0 ? row.c.dot(x0_) : 0.0;  // constant part at stage 0
      double y = 0.0;
      if (row.has_lower) {
        const Side& s = lo_[i];
        SideWork& w = wlo_[i];
        w.rp = g - row.lower + s.s - s.t;
        res_p = std::max(res_p, std::abs(w.rp));
        const double prod = s.t * s.lam;
        comp_max = std::max(comp_max, prod);
        comp_sum += prod;
        y -= s.lam;
        if (row.soft) {
          w.rs = row.l1 + row.l2 * s.s - s.lam - s.nu;
          res_d = std::max(res_d, std::abs(w.rs));
          const double prod_s = s.s * s.nu;
          comp_max = std::max(comp_max, prod_s);
          comp_sum += prod_s;
          mult_soft = std::max({mult_soft, s.lam, s.nu});
        } else {
          ray_value += s.lam * (row.lower - c0);
          mult = std::max(mult, s.lam);
        }
      }
      if (row.has_upper) {
        const Side& s = up_[i];
        SideWork& w = wup_[i];
        w.rp = row.upper - g + s.s - s.t;
        res_p = std::max(res_p, std::abs(w.rp));
        const double prod = s.t * s.lam;
        comp_max = std::max(comp_max, prod);
        comp_sum += prod;
        y += s.lam;
        if (row.soft) {
          w.rs = row.l1 + row.l2 * s.s - s.lam - s.nu;
          res_d = std::max(res_d, std::abs(w.rs));
          const double prod_s = s.s * s.nu;
          comp_max = std::max(comp_max, prod_s);
          comp_sum += prod_s;
          mult_soft = std::max({mult_soft, s.lam, s.nu});
        } else {
          ray_value -= s.lam * (row.upper - c0);
          mult = std::max(mult, s.lam);
        }
      }
      if (y != 0.0) {
        if (row.soft) {
          rest_x += y * row.c;
          if (k < N) rest_u += y * row.d;
        } else {
          ray_x += y * row.c;
          if (k < N) ray_u += y * row.d;
        }
      }
    }
    if (k >= 1) ray_x -= pi_[k - 1];
    if (k < N) {
      // Input box.
      for (int i = 0; i < NU; ++i) {
        if (has_u_lower_[k](i) > 0.0) {
          rpb_lo_[k](i) = u_[k](i) - u_lower_[k](i) - tb_lo_[k](i);
          const double prod = tb_lo_[k](i) * lb_lo_[k](i);
          comp_max = std::max(comp_max, prod);
          comp_sum += prod;
          ray_value += lb_lo_[k](i) * u_lower_[k](i);
          mult = std::max(mult, lb_lo_[k](i));
        } else {
          rpb_lo_[k](i) = 0.0;
        }
        if (has_u_upper_[k](i) > 0.0) {
          rpb_up_[k](i) = u_upper_[k](i) - u_[k](i) - tb_up_[k](i);
          const double prod = tb_up_[k](i) * lb_up_[k](i);
          comp_max = std::max(comp_max, prod);
          comp_sum += prod;
          ray_value -= lb_up_[k](i) * u_upper_[k](i);
          mult = std::max(mult, lb_up_[k](i));
        } else {
          rpb_up_[k](i) = 0.0;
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
      mult = std::max(mult, pi_[k].cwiseAbs().maxCoeff());
      // Stationarity in u.
      ru_[k].noalias() = R_[k] * u_[k] + S_[k] * x_[k];
      ru_[k] += r_[k] + rest_u + ray_u;
      res_d = std::max(res_d, ru_[k].cwiseAbs().maxCoeff());
      ray_norm = std::max(ray_norm, ray_u.cwiseAbs().maxCoeff());
    }
    // Stationarity in x (x_0 is fixed: no condition).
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
  ray_value_ = ray_value;
  multiplier_norm_ = mult;
  multiplier_all_ = std::max(mult, mult_soft);
}

// ---------------------------------------------------------------------------------------------
// Newton step: eliminate the inequalities, factorise the Riccati recursion, solve.

template <int NX, int NU>
bool RiccatiIpmSolver<NX, NU>::Factorize(double regularization) {
  const int N = N_;
  // Effective weight of one side after eliminating t, lam (and s, nu for soft sides).
  auto weigh = [](const Row& row, const Side& s, SideWork* w) {
    const double w1 = s.lam / s.t;
    if (row.soft) {
      const double w2 = s.nu / s.s;
      w->den = row.l2 + w1 + w2;
      w->w = w1 * (row.l2 + w2) / w->den;
    } else {
      w->den = 1.0;
      w->w = w1;
    }
  };
  // Adds the rows of stage k to the Hessian blocks (Qt, St may be null at stage 0, St and Rt
  // at stage N).
  auto add_rows = [&](int k, MatXX* Qt, MatUX* St, MatUU* Rt) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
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
      if (Rt != nullptr) {
        if (St != nullptr) St->noalias() += row.d * wc.transpose();
        Rt->noalias() += (W * row.d) * row.d.transpose();
      }
    }
  };

  // Square-root Riccati recursion: P_k = Lp_k Lp_k' stays positive semidefinite by
  // construction, which keeps the recursion stable when the barrier weights are large.
  MatXX Qt = Q_[N];
  add_rows(N, &Qt, nullptr, nullptr);
  CholeskySemidefinite<NX>(Qt, &Lp_[N]);
  MatUX St = MatUX::Zero();
  MatUU Rt;
  MatXU LtB;
  MatXX LtA;
  MatUX Sb;
  for (int k = N - 1; k >= 0; --k) {
    wb_[k] = lb_lo_[k].cwiseQuotient(tb_lo_[k]) + lb_up_[k].cwiseQuotient(tb_up_[k]);
    Rt = R_[k];
    Rt.diagonal() += wb_[k];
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
    if (!CholeskySemidefinite<NU>(Rt, &L_[k]) || !L_[k].allFinite()) {
#ifdef IPM_TRACE2
      std::printf("chol fail stage %d reg %g wb %g %g %g\n", k, regularization, wb_[k](0), wb_[k](NU-1), Lp_[k+1].cwiseAbs().maxCoeff());
      std::cout << Rt << std::endl;
#endif
      return false;
    }
    if (k > 0) {
      LtA.noalias() = Lp.transpose() * A_[k];
      Sb = St;
      Sb.noalias() += LtB.transpose() * LtA;
      L_[k].template triangularView<Eigen::Lower>().solveInPlace(Sb);
      Lk_[k] = Sb;
      Qt.noalias() += LtA.transpose() * LtA;
      Qt.noalias() -= Sb.transpose() * Sb;
      CholeskySemidefinite<NX>(Qt, &Lp_[k]);
    }
  }
  return true;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::SolveNewton(bool corrector, double sigma_mu) {
  const int N = N_;
  // Complementarity right-hand sides: affine t lam, corrected t lam + dt_a dlam_a - sigma mu.
  auto rc_pair = [&](double t, double lam, double at, double alam) {
    return corrector ? t * lam + at * alam - sigma_mu : t * lam;
  };
  // Gradient contribution G of one side (sign: lower +, upper -), see the header comment.
  auto side_gradient = [&](const Row& row, const Side& s, const Side& a, const SideWork& w) {
    const double rc = rc_pair(s.t, s.lam, a.t, a.lam);
    const double g1 = (rc + s.lam * w.rp) / s.t;
    if (!row.soft) return g1;
    const double rcs = rc_pair(s.s, s.nu, a.s, a.nu);
    const double w1 = s.lam / s.t;
    return g1 - w1 * (w.rs + rcs / s.s + g1) / w.den;
  };

  // Modified gradients q~, r~.
  for (int k = 0; k <= N; ++k) {
    VecX qt = k >= 1 ? rx_[k] : VecX::Zero();
    VecU rt = k < N ? ru_[k] : VecU::Zero();
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const Row& row = rows_[i];
      double G = 0.0;
      if (row.has_lower) G += side_gradient(row, lo_[i], alo_[i], wlo_[i]);
      if (row.has_upper) G -= side_gradient(row, up_[i], aup_[i], wup_[i]);
      if (G == 0.0) continue;
      if (k >= 1) qt += G * row.c;
      if (k < N) rt += G * row.d;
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

  // Backward vector recursion.
  p_[N] = qt_[N];
  VecX tmp, v;
  VecU rb;
  for (int k = N - 1; k >= 0; --k) {
    v.noalias() = Lp_[k + 1].transpose() * rdyn_[k];
    tmp.noalias() = Lp_[k + 1] * v;
    tmp += p_[k + 1];
    rb = rt_[k];
    rb.noalias() += B_[k].transpose() * tmp;
    L_[k].template triangularView<Eigen::Lower>().solveInPlace(rb);
    l_[k] = rb;
    if (k > 0) {
      p_[k] = qt_[k];
      p_[k].noalias() += A_[k].transpose() * tmp;
      p_[k].noalias() -= Lk_[k].transpose() * rb;
    }
  }

  // Forward substitution: du = -L^{-T} (Lk dx + l), dx' = A dx + B du + rdyn, dpi = P dx' + p.
  dx_[0].setZero();
  VecX w;
  for (int k = 0; k < N; ++k) {
    VecU g = l_[k];
    if (k > 0) g.noalias() += Lk_[k] * dx_[k];
    L_[k].transpose().template triangularView<Eigen::Upper>().solveInPlace(g);
    du_[k] = -g;
    dx_[k + 1].noalias() = A_[k] * dx_[k] + B_[k] * du_[k];
    dx_[k + 1] += rdyn_[k];
    w.noalias() = Lp_[k + 1].transpose() * dx_[k + 1];
    dpi_[k].noalias() = Lp_[k + 1] * w;
    dpi_[k] += p_[k + 1];
  }

  // Recover the inequality directions.
  auto recover = [&](const Row& row, const Side& s, const Side& a, const SideWork& w_in, double delta,
                     SideWork* w) {
    const double rc = rc_pair(s.t, s.lam, a.t, a.lam);
    const double g1 = (rc + s.lam * w_in.rp) / s.t;
    if (row.soft) {
      const double rcs = rc_pair(s.s, s.nu, a.s, a.nu);
      const double w1 = s.lam / s.t;
      w->ds = -(w_in.rs + rcs / s.s + g1 + w1 * delta) / w_in.den;
      w->dnu = -(rcs + s.nu * w->ds) / s.s;
    } else {
      w->ds = 0.0;
      w->dnu = 0.0;
    }
    w->dt = delta + w->ds + w_in.rp;
    w->dlam = -(rc + s.lam * w->dt) / s.t;
  };
  for (int k = 0; k <= N; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const Row& row = rows_[i];
      double delta = k >= 1 ? row.c.dot(dx_[k]) : 0.0;
      if (k < N) delta += row.d.dot(du_[k]);
      if (row.has_lower) recover(row, lo_[i], alo_[i], wlo_[i], delta, &wlo_[i]);
      if (row.has_upper) recover(row, up_[i], aup_[i], wup_[i], -delta, &wup_[i]);
    }
    if (k < N) {
      for (int i = 0; i < NU; ++i) {
        if (has_u_lower_[k](i) > 0.0) {
          const double rc = rc_pair(tb_lo_[k](i), lb_lo_[k](i), atb_lo_[k](i), alb_lo_[k](i));
          dtb_lo_[k](i) = du_[k](i) + rpb_lo_[k](i);
          dlb_lo_[k](i) = -(rc + lb_lo_[k](i) * dtb_lo_[k](i)) / tb_lo_[k](i);
        } else {
          dtb_lo_[k](i) = 0.0;
          dlb_lo_[k](i) = 0.0;
        }
        if (has_u_upper_[k](i) > 0.0) {
          const double rc = rc_pair(tb_up_[k](i), lb_up_[k](i), atb_up_[k](i), alb_up_[k](i));
          dtb_up_[k](i) = -du_[k](i) + rpb_up_[k](i);
          dlb_up_[k](i) = -(rc + lb_up_[k](i) * dtb_up_[k](i)) / tb_up_[k](i);
        } else {
          dtb_up_[k](i) = 0.0;
          dlb_up_[k](i) = 0.0;
        }
      }
    }
  }

  // Keep the affine directions for the corrector.
  if (!corrector) {
    for (int k = 0; k < N; ++k) {
      atb_lo_[k] = dtb_lo_[k];
      atb_up_[k] = dtb_up_[k];
      alb_lo_[k] = dlb_lo_[k];
      alb_up_[k] = dlb_up_[k];
    }
    for (size_t i = 0; i < rows_.size(); ++i) {
      alo_[i].t = wlo_[i].dt;
      alo_[i].lam = wlo_[i].dlam;
      alo_[i].s = wlo_[i].ds;
      alo_[i].nu = wlo_[i].dnu;
      aup_[i].t = wup_[i].dt;
      aup_[i].lam = wup_[i].dlam;
      aup_[i].s = wup_[i].ds;
      aup_[i].nu = wup_[i].dnu;
    }
  }
}

template <int NX, int NU>
double RiccatiIpmSolver<NX, NU>::MaxStep() const {
  double alpha = 1.0;
#ifdef IPM_TRACE
  static int who = -1; static const char* what = ""; int cur = -1; const char* cw = "";
  auto limit = [&](double v, double dv) {
    if (dv < 0.0 && -v / dv < alpha) { alpha = -v / dv; who = cur; what = cw; }
  };
#else
  auto limit = [&alpha](double v, double dv) {
    if (dv < 0.0) alpha = std::min(alpha, -v / dv);
  };
#endif
  for (int k = 0; k < N_; ++k) {
#ifdef IPM_TRACE
    cur = k; cw = "box";
#endif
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
  for (size_t i = 0; i < rows_.size(); ++i) {
    const Row& row = rows_[i];
#ifdef IPM_TRACE
    cur = static_cast<int>(i); cw = "row";
#endif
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
#ifdef IPM_TRACE
  if (alpha < 0.5) {
    if (what[0] == 'r') { int k = 0; while (row_begin_[k + 1] <= who) ++k; std::printf("   block %s stage %d row %d alpha %.2e\n", what, k, who - row_begin_[k], alpha); }
    else std::printf("   block %s stage %d alpha %.2e\n", what, who, alpha);
  }
#endif
  return alpha;
}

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
  for (size_t i = 0; i < rows_.size(); ++i) {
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
  for (size_t i = 0; i < rows_.size(); ++i) {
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
  const bool warm = warm_pending_;
  if (warm) {
    ApplyWarmStart();
  } else {
    ColdStart();
  }
  warm_pending_ = false;

  const double tol = settings_.tolerance;
  const double tol_p = tol * primal_scale_;
  bool breakdown = false;
  bool stalled = false;
  int stall_count = 0;
  int iterations = 0;
  QpStatus status = QpStatus::kMaxIterations;
  for (;;) {
    ComputeResiduals();
    if (!std::isfinite(res_primal_ + res_dual_ + res_comp_ + ray_value_)) {
      breakdown = true;
      break;
    }
    // The dual scale grows with the multipliers: the residual of a stationarity row that sums
    // large multipliers cannot be resolved more finely than their size.
    const double tol_d = tol * std::max(dual_scale_, multiplier_all_);
    if (res_primal_ <= tol_p && res_dual_ <= tol_d && res_comp_ <= tol_d) {
      status = QpStatus::kSolved;
      break;
    }
    // Farkas certificate of primal infeasibility from diverging multipliers.
    if (multiplier_norm_ > kInfeasibleMultiplier * dual_scale_ &&
        ray_norm_ <= settings_.infeasibility_tolerance * hard_cert_scale_ * multiplier_norm_ &&
        ray_value_ > settings_.infeasibility_tolerance * primal_scale_ * multiplier_norm_) {
      status = QpStatus::kPrimalInfeasible;
      break;
    }
    if (iterations >= settings_.max_iterations || stalled) break;

    // Factorise (one regularised retry); failure means a non-convex problem.
    if (!Factorize(0.0) && !Factorize(1e-10)) {
      status = QpStatus::kDualInfeasible;
      break;
    }
    // Predictor (affine scaling) step.
    double alpha = 1.0;
    double sigma_mu = 0.0;
    SolveNewton(false, 0.0);
    if (num_pairs_ > 0) {
      const double alpha_aff = MaxStep();
      const double mu_aff = AffineMu(alpha_aff);
      const double ratio = mu_ > 0.0 ? std::min(1.0, std::max(0.0, mu_aff / mu_)) : 0.0;
      sigma_mu = ratio * ratio * ratio * mu_;
      if (mu_floor_) sigma_mu = std::max(sigma_mu, 0.1 * tol * std::max(dual_scale_, multiplier_all_));
      // Corrector with centring.
      SolveNewton(true, sigma_mu);
      const double tau = adaptive_tau_ ? std::max(settings_.step_fraction, 1.0 - mu_) : settings_.step_fraction;
      alpha = std::min(1.0, tau * MaxStep());
    }
    if (!std::isfinite(alpha)) {
      breakdown = true;
      break;
    }
#ifdef IPM_TRACE
    std::printf("it %2d rp %.2e rd %.2e comp %.2e mu %.2e sigma %.2e alpha %.3e M %.2e ray %.2e val %.2e\n", iterations, res_primal_, res_dual_, res_comp_, mu_, mu_ > 0 ? sigma_mu / mu_ : 0.0, alpha, multiplier_norm_, ray_norm_, ray_value_);
#endif
    TakeStep(alpha);
    ++iterations;
    stall_count = alpha < kStallStep ? stall_count + 1 : 0;
    stalled = stall_count >= settings_.max_stall_iterations;
  }

  const double tol_d = tol * std::max(dual_scale_, multiplier_all_);
  if (status == QpStatus::kMaxIterations &&
      res_primal_ <= kInaccurateFactor * tol_p && res_dual_ <= kInaccurateFactor * tol_d &&
      res_comp_ <= kInaccurateFactor * tol_d) {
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
    result.message = "R + B'PB is not positive definite: the problem is not convex";
  } else if (stalled && status != QpStatus::kSolved) {
    result.message = "step length stalled below 1e-10";
  }
  if (warm_ignored_ && !warm) {
    result.message += result.message.empty() ? "" : "; ";
    result.message += "warm start ignored (sizes differ or not finite)";
  }
  warm_ignored_ = false;
  result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::ExtractSolution() {
  // A non-finite iterate is never handed out: those entries become zero (the status says so).
  auto clean = [](auto& v) {
    if (!v.allFinite()) v = v.unaryExpr([](double a) { return std::isfinite(a) ? a : 0.0; });
  };
  Solution& s = solution_;
  for (int k = 0; k <= N_; ++k) {
    s.x[k] = x_[k];
    clean(s.x[k]);
  }
  for (int k = 0; k < N_; ++k) {
    s.u[k] = u_[k];
    s.pi[k] = pi_[k];
    s.lam_u_lower[k] = lb_lo_[k];
    s.lam_u_upper[k] = lb_up_[k];
    clean(s.u[k]);
    clean(s.pi[k]);
    clean(s.lam_u_lower[k]);
    clean(s.lam_u_upper[k]);
  }
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const Row& row = rows_[i];
      auto finite = [](double a) { return std::isfinite(a) ? a : 0.0; };
      s.lam_lower[k](j) = row.has_lower ? finite(lo_[i].lam) : 0.0;
      s.lam_upper[k](j) = row.has_upper ? finite(up_[i].lam) : 0.0;
      s.slack_lower[k](j) = row.has_lower && row.soft ? finite(lo_[i].s) : 0.0;
      s.slack_upper[k](j) = row.has_upper && row.soft ? finite(up_[i].s) : 0.0;
    }
  }
}

template <int NX, int NU>
void RiccatiIpmSolver<NX, NU>::FillResult(QpResult* result) const {
  result->primal_residual = res_primal_;
  result->dual_residual = res_dual_;
  double max_slack = 0.0;
  for (int k = 0; k <= N_; ++k) {
    if (solution_.slack_lower[k].size() > 0) {
      max_slack = std::max({max_slack, solution_.slack_lower[k].maxCoeff(), solution_.slack_upper[k].maxCoeff()});
    }
  }
  result->max_slack = max_slack;
  // OcpQpObjective needs the problem; evaluate the same formula on the stored data.
  double f = 0.0;
  const Solution& s = solution_;
  for (int k = 0; k < N_; ++k) {
    f += 0.5 * s.x[k].dot(Q_[k] * s.x[k]) + s.u[k].dot(S_[k] * s.x[k]) + 0.5 * s.u[k].dot(R_[k] * s.u[k]) +
         q_[k].dot(s.x[k]) + r_[k].dot(s.u[k]);
  }
  f += 0.5 * s.x[N_].dot(Q_[N_] * s.x[N_]) + q_[N_].dot(s.x[N_]);
  for (int k = 0; k <= N_; ++k) {
    for (int i = row_begin_[k]; i < row_begin_[k + 1]; ++i) {
      const int j = i - row_begin_[k];
      const double sl = s.slack_lower[k](j), su = s.slack_upper[k](j);
      f += rows_[i].l1 * (sl + su) + 0.5 * rows_[i].l2 * (sl * sl + su * su);
    }
  }
  result->objective = f;
}

#define SLOSHDOCK_INSTANTIATE_RICCATI_IPM(NX, NU)                                              \
  template class RiccatiIpmSolver<NX, NU>;                                                     \
  template void ShiftSolution(const OcpQpSolution<NX, NU>&, OcpQpSolution<NX, NU>*);
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(6, 3)
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(12, 6)
SLOSHDOCK_INSTANTIATE_RICCATI_IPM(2, 1)
#undef SLOSHDOCK_INSTANTIATE_RICCATI_IPM

}  // namespace sloshdock::mpc
