#include "sloshdock/mpc/qp/ocp_qp.h"

#include <algorithm>
#include <cmath>

namespace sloshdock::mpc {

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kInaccurate: return "inaccurate";
    case QpStatus::kPrimalInfeasible: return "primal_infeasible";
    case QpStatus::kDualInfeasible: return "dual_infeasible";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

template <int NX, int NU>
void OcpQp<NX, NU>::Resize(int N, const std::vector<int>& rows) {
  horizon = N;
  A.assign(N, MatXX::Zero());
  B.assign(N, MatXU::Zero());
  b.assign(N, VecX::Zero());
  Q.assign(N + 1, MatXX::Zero());
  q.assign(N + 1, VecX::Zero());
  R.assign(N, MatUU::Identity());
  S.assign(N, MatUX::Zero());
  r.assign(N, VecU::Zero());
  u_lower.assign(N, VecU::Constant(-kInfinity));
  u_upper.assign(N, VecU::Constant(kInfinity));
  C.resize(N + 1);
  D.resize(N + 1);
  lower.resize(N + 1);
  upper.resize(N + 1);
  soft_l1.resize(N + 1);
  soft_l2.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    const int m = rows.at(k);
    C[k] = MatCX::Zero(m, NX);
    D[k] = MatCU::Zero(m, NU);
    lower[k] = Eigen::VectorXd::Constant(m, -kInfinity);
    upper[k] = Eigen::VectorXd::Constant(m, kInfinity);
    soft_l1[k] = Eigen::VectorXd::Zero(m);
    soft_l2[k] = Eigen::VectorXd::Zero(m);
  }
}

template <int NX, int NU>
void OcpQpSolution<NX, NU>::Resize(const OcpQp<NX, NU>& problem) {
  const int N = problem.horizon;
  x.assign(N + 1, OcpQp<NX, NU>::VecX::Zero());
  u.assign(N, OcpQp<NX, NU>::VecU::Zero());
  pi.assign(N, OcpQp<NX, NU>::VecX::Zero());
  lam_u_lower.assign(N, OcpQp<NX, NU>::VecU::Zero());
  lam_u_upper.assign(N, OcpQp<NX, NU>::VecU::Zero());
  lam_lower.resize(N + 1);
  lam_upper.resize(N + 1);
  slack_lower.resize(N + 1);
  slack_upper.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    const Eigen::Index m = problem.C[k].rows();
    lam_lower[k] = Eigen::VectorXd::Zero(m);
    lam_upper[k] = Eigen::VectorXd::Zero(m);
    slack_lower[k] = Eigen::VectorXd::Zero(m);
    slack_upper[k] = Eigen::VectorXd::Zero(m);
  }
}

template <int NX, int NU>
double OcpQpObjective(const OcpQp<NX, NU>& p, const OcpQpSolution<NX, NU>& s) {
  double f = 0.0;
  for (int k = 0; k < p.horizon; ++k) {
    f += 0.5 * s.x[k].dot(p.Q[k] * s.x[k]) + s.u[k].dot(p.S[k] * s.x[k]) +
         0.5 * s.u[k].dot(p.R[k] * s.u[k]) + p.q[k].dot(s.x[k]) + p.r[k].dot(s.u[k]);
  }
  const int N = p.horizon;
  f += 0.5 * s.x[N].dot(p.Q[N] * s.x[N]) + p.q[N].dot(s.x[N]);
  for (int k = 0; k <= N; ++k) {
    f += p.soft_l1[k].dot(s.slack_lower[k] + s.slack_upper[k]) +
         0.5 * p.soft_l2[k].dot(s.slack_lower[k].cwiseAbs2() + s.slack_upper[k].cwiseAbs2());
  }
  return f;
}

template <int NX, int NU>
void OcpQpViolation(const OcpQp<NX, NU>& p, const OcpQpSolution<NX, NU>& s,
                    double* hard_violation, double* soft_row_violation) {
  double hard = (s.x[0] - p.x0).template lpNorm<Eigen::Infinity>();
  double soft = 0.0;
  for (int k = 0; k < p.horizon; ++k) {
    hard = std::max(hard, (p.A[k] * s.x[k] + p.B[k] * s.u[k] + p.b[k] - s.x[k + 1])
                              .template lpNorm<Eigen::Infinity>());
    hard = std::max(hard, (p.u_lower[k] - s.u[k]).maxCoeff());
    hard = std::max(hard, (s.u[k] - p.u_upper[k]).maxCoeff());
  }
  for (int k = 0; k <= p.horizon; ++k) {
    Eigen::VectorXd row = p.C[k] * s.x[k];
    if (k < p.horizon) row += p.D[k] * s.u[k];
    for (Eigen::Index i = 0; i < row.size(); ++i) {
      const double violation = std::max(p.lower[k](i) - row(i), row(i) - p.upper[k](i));
      const bool is_soft = p.soft_l1[k](i) > 0.0 || p.soft_l2[k](i) > 0.0;
      (is_soft ? soft : hard) = std::max(is_soft ? soft : hard, violation);
    }
  }
  *hard_violation = std::max(0.0, hard);
  *soft_row_violation = std::max(0.0, soft);
}

template <int NX, int NU>
std::string ValidateOcpQp(const OcpQp<NX, NU>& p) {
  const int N = p.horizon;
  if (N < 1) return "horizon must be >= 1";
  auto stage = [](const char* field, int k) { return std::string(field) + "[" + std::to_string(k) + "]"; };
  if (static_cast<int>(p.A.size()) != N || static_cast<int>(p.B.size()) != N ||
      static_cast<int>(p.b.size()) != N || static_cast<int>(p.Q.size()) != N + 1 ||
      static_cast<int>(p.q.size()) != N + 1 || static_cast<int>(p.R.size()) != N ||
      static_cast<int>(p.S.size()) != N || static_cast<int>(p.r.size()) != N ||
      static_cast<int>(p.u_lower.size()) != N || static_cast<int>(p.u_upper.size()) != N ||
      static_cast<int>(p.C.size()) != N + 1 || static_cast<int>(p.D.size()) != N + 1 ||
      static_cast<int>(p.lower.size()) != N + 1 || static_cast<int>(p.upper.size()) != N + 1 ||
      static_cast<int>(p.soft_l1.size()) != N + 1 || static_cast<int>(p.soft_l2.size()) != N + 1) {
    return "stage vectors do not match the horizon (call Resize)";
  }
  if (!p.x0.allFinite()) return "x0 is not finite";
  for (int k = 0; k <= N; ++k) {
    if (!p.Q[k].allFinite() || !p.q[k].allFinite()) return stage("Q/q", k) + " is not finite";
    if ((p.Q[k] - p.Q[k].transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + p.Q[k].cwiseAbs().maxCoeff())) {
      return stage("Q", k) + " is not symmetric";
    }
    const Eigen::Index m = p.C[k].rows();
    if (p.D[k].rows() != m || p.lower[k].size() != m || p.upper[k].size() != m ||
        p.soft_l1[k].size() != m || p.soft_l2[k].size() != m) {
      return stage("C/D/lower/upper/soft", k) + " row counts differ";
    }
    if (!p.C[k].allFinite() || !p.D[k].allFinite()) return stage("C/D", k) + " is not finite";
    for (Eigen::Index i = 0; i < m; ++i) {
      if (std::isnan(p.lower[k](i)) || std::isnan(p.upper[k](i))) {
        return stage("lower/upper", k) + " row " + std::to_string(i) + " is NaN";
      }
      if (p.lower[k](i) > p.upper[k](i)) {
        return stage("lower", k) + " row " + std::to_string(i) + " exceeds upper (inconsistent bounds)";
      }
      if (!(p.soft_l1[k](i) >= 0.0) || !(p.soft_l2[k](i) >= 0.0) || !std::isfinite(p.soft_l1[k](i)) ||
          !std::isfinite(p.soft_l2[k](i))) {
        return stage("soft_l1/soft_l2", k) + " row " + std::to_string(i) + " must be finite and >= 0";
      }
    }
  }
  for (int k = 0; k < N; ++k) {
    if (!p.A[k].allFinite() || !p.B[k].allFinite() || !p.b[k].allFinite()) {
      return stage("A/B/b", k) + " is not finite";
    }
    if (!p.R[k].allFinite() || !p.S[k].allFinite() || !p.r[k].allFinite()) {
      return stage("R/S/r", k) + " is not finite";
    }
    if ((p.R[k] - p.R[k].transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + p.R[k].cwiseAbs().maxCoeff())) {
      return stage("R", k) + " is not symmetric";
    }
    for (int i = 0; i < NU; ++i) {
      if (std::isnan(p.u_lower[k](i)) || std::isnan(p.u_upper[k](i))) {
        return stage("u_lower/u_upper", k) + " entry " + std::to_string(i) + " is NaN";
      }
      if (p.u_lower[k](i) > p.u_upper[k](i)) {
        return stage("u_lower", k) + " entry " + std::to_string(i) + " exceeds u_upper (inconsistent bounds)";
      }
    }
  }
  return "";
}

// The sizes sloshdock uses: translation-only docking (6 states, 3 inputs), the full
// translation + attitude model (12, 6), and a small size for tests (2, 1).
#define SLOSHDOCK_INSTANTIATE_OCP_QP(NX, NU)                                              \
  template struct OcpQp<NX, NU>;                                                          \
  template struct OcpQpSolution<NX, NU>;                                                  \
  template double OcpQpObjective(const OcpQp<NX, NU>&, const OcpQpSolution<NX, NU>&);     \
  template void OcpQpViolation(const OcpQp<NX, NU>&, const OcpQpSolution<NX, NU>&, double*, \
                               double*);                                                  \
  template std::string ValidateOcpQp(const OcpQp<NX, NU>&);
SLOSHDOCK_INSTANTIATE_OCP_QP(6, 3)
SLOSHDOCK_INSTANTIATE_OCP_QP(12, 6)
SLOSHDOCK_INSTANTIATE_OCP_QP(2, 1)
#undef SLOSHDOCK_INSTANTIATE_OCP_QP

}  // namespace sloshdock::mpc
