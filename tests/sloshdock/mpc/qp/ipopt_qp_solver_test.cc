// The Ipopt backend against independent references: a dense KKT solve, a finite-horizon LQR
// Riccati recursion, first-order optimality conditions, closed-form soft-constraint answers,
// error statuses and warm starts.
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sloshdock/common/rng.h"
#include "random_ocp_qp.h"

namespace sloshdock::mpc {
namespace {

using testing::RandomOcpQp;
using testing::RandomOcpQpOptions;

// Largest violation of each first-order optimality condition, in the sign convention of
// ocp_qp.h, computed here from the problem data alone.
struct KktErrors {
  double stationarity = 0.0;     // gradient of the Lagrangian in u, x and the slacks
  double primal = 0.0;           // dynamics, box, rows (soft rows net of slack), hard-row slacks
  double dual_sign = 0.0;        // negative multipliers, multipliers on infinite bounds
  double complementarity = 0.0;  // multiplier times distance to its bound
  double Max() const { return std::max({stationarity, primal, dual_sign, complementarity}); }
};

template <int NX, int NU>
KktErrors CheckKkt(const OcpQp<NX, NU>& p, const OcpQpSolution<NX, NU>& s) {
  KktErrors e;
  const int N = p.horizon;
  auto worse = [](double* field, double value) { *field = std::max(*field, std::abs(value)); };
  auto sign = [&](double multiplier, double bound) {
    worse(&e.dual_sign, std::min(multiplier, 0.0));
    if (!std::isfinite(bound)) worse(&e.dual_sign, multiplier);
  };
  auto complement = [&](double multiplier, double distance) {
    if (std::isfinite(distance)) worse(&e.complementarity, multiplier * distance);
  };
  worse(&e.primal, (s.x[0] - p.x0).cwiseAbs().maxCoeff());
  for (int k = 0; k <= N; ++k) {
    const Eigen::VectorXd lam = s.lam_upper[k] - s.lam_lower[k];
    // Stationarity in u_k and x_k.
    if (k < N) {
      Eigen::Matrix<double, NU, 1> gu = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k] +
                                        p.B[k].transpose() * s.pi[k] + s.lam_u_upper[k] -
                                        s.lam_u_lower[k];
      if (lam.size() > 0) gu += p.D[k].transpose() * lam;
      worse(&e.stationarity, gu.cwiseAbs().maxCoeff());
    }
    if (k >= 1) {
      Eigen::Matrix<double, NX, 1> gx = p.Q[k] * s.x[k] + p.q[k] - s.pi[k - 1];
      if (k < N) gx += p.S[k].transpose() * s.u[k] + p.A[k].transpose() * s.pi[k];
      if (lam.size() > 0) gx += p.C[k].transpose() * lam;
      worse(&e.stationarity, gx.cwiseAbs().maxCoeff());
    }
    // Dynamics and input box.
    if (k < N) {
      worse(&e.primal, (p.A[k] * s.x[k] + p.B[k] * s.u[k] + p.b[k] - s.x[k + 1]).cwiseAbs().maxCoeff());
      for (int j = 0; j < NU; ++j) {
        worse(&e.primal, std::max({p.u_lower[k](j) - s.u[k](j), s.u[k](j) - p.u_upper[k](j), 0.0}));
        sign(s.lam_u_lower[k](j), p.u_lower[k](j));
        sign(s.lam_u_upper[k](j), p.u_upper[k](j));
        complement(s.lam_u_lower[k](j), s.u[k](j) - p.u_lower[k](j));
        complement(s.lam_u_upper[k](j), p.u_upper[k](j) - s.u[k](j));
      }
    }
    // General rows with their slacks.
    for (Eigen::Index i = 0; i < lam.size(); ++i) {
      double row = p.C[k].row(i).dot(s.x[k]);
      if (k < N) row += p.D[k].row(i).dot(s.u[k]);
      const double lo = p.lower[k](i), up = p.upper[k](i);
      const double s_lo = s.slack_lower[k](i), s_up = s.slack_upper[k](i);
      const double l1 = p.soft_l1[k](i), l2 = p.soft_l2[k](i);
      const bool soft = l1 > 0.0 || l2 > 0.0;
      if (soft) {
        // Slack stationarity: l1 + l2 s - lam = z >= 0 with z s = 0.
        if (std::isfinite(lo)) {
          const double z = l1 + l2 * s_lo - s.lam_lower[k](i);
          worse(&e.stationarity, std::min(z, 0.0));
          complement(z, s_lo);
        }
        if (std::isfinite(up)) {
          const double z = l1 + l2 * s_up - s.lam_upper[k](i);
          worse(&e.stationarity, std::min(z, 0.0));
          complement(z, s_up);
        }
        worse(&e.primal, std::min({s_lo, s_up, 0.0}));
      } else {
        worse(&e.primal, s_lo);
        worse(&e.primal, s_up);
      }
      worse(&e.primal, std::max({lo - s_lo - row, row - up - s_up, 0.0}));
      sign(s.lam_lower[k](i), lo);
      sign(s.lam_upper[k](i), up);
      complement(s.lam_lower[k](i), row + s_lo - lo);
      complement(s.lam_upper[k](i), up + s_up - row);
    }
  }
  return e;
}

// Number of active inequality multipliers above `threshold` (shows that a test exercises them).
template <int NX, int NU>
int CountActive(const OcpQpSolution<NX, NU>& s, double threshold) {
  int count = 0;
  for (std::size_t k = 0; k < s.u.size(); ++k) {
    count += static_cast<int>((s.lam_u_lower[k].array() > threshold).count() +
                              (s.lam_u_upper[k].array() > threshold).count());
  }
  for (std::size_t k = 0; k < s.lam_lower.size(); ++k) {
    count += static_cast<int>((s.lam_lower[k].array() > threshold).count() +
                              (s.lam_upper[k].array() > threshold).count());
  }
  return count;
}

template <int NX, int NU>
double MaxTrajectoryDifference(const OcpQpSolution<NX, NU>& a, const OcpQpSolution<NX, NU>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) d = std::max(d, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff());
  for (std::size_t k = 0; k < a.u.size(); ++k) d = std::max(d, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
  return d;
}

template <int NX, int NU>
OcpQpSolution<NX, NU> SolveOrFail(const OcpQp<NX, NU>& problem, QpResult* result,
                                  const IpoptQpSettings& settings = {}) {
  IpoptOcpQpSolver<NX, NU> solver;
  const QpResult setup = solver.Setup(problem, settings);
  EXPECT_EQ(setup.status, QpStatus::kSolved) << setup.message;
  *result = solver.Solve();
  EXPECT_EQ(result->status, QpStatus::kSolved) << result->message;
  return solver.solution();
}

// ---------------------------------------------------------------------------------------------
// 1. Equality-constrained problem against a dense KKT solve.

TEST(IpoptQpSolver, EqualityOnlyProblemMatchesDenseKktSolve) {
  constexpr int NX = 6, NU = 3;
  Rng rng(11);
  RandomOcpQpOptions options;
  options.horizon = 8;
  options.max_rows_per_stage = 0;
  options.input_box = false;
  OcpQp<NX, NU> p = RandomOcpQp<NX, NU>(rng, options);
  // One random equality row per stage: mixed rows on stages 0..N-1, a state row on stage N.
  for (int k = 0; k <= p.horizon; ++k) {
    p.C[k] = testing::random_ocp_qp_detail::Randn<Eigen::Dynamic, NX>(rng, 1, NX);
    p.D[k] = Eigen::Matrix<double, Eigen::Dynamic, NU>::Zero(1, NU);
    if (k < p.horizon) p.D[k] = testing::random_ocp_qp_detail::Randn<Eigen::Dynamic, NU>(rng, 1, NU);
    p.lower[k] = p.upper[k] = Eigen::VectorXd::Constant(1, rng.Normal());
    p.soft_l1[k] = p.soft_l2[k] = Eigen::VectorXd::Zero(1);
  }
  ASSERT_EQ(ValidateOcpQp(p), "");
  const int N = p.horizon;

  // Dense KKT: z = [u_0..u_{N-1}, x_1..x_N], L = f + nu'(E z - e).
  const int nz = N * (NU + NX);
  auto ui = [&](int k) { return k * NU; };
  auto xi = [&](int k) { return N * NU + (k - 1) * NX; };
  std::vector<std::pair<int, int>> eq_rows;  // (stage, row) of each equality row
  for (int k = 0; k <= N; ++k) {
    for (Eigen::Index i = 0; i < p.C[k].rows(); ++i) {
      if (std::isfinite(p.lower[k](i))) eq_rows.emplace_back(k, static_cast<int>(i));
    }
  }
  const int ne = N * NX + static_cast<int>(eq_rows.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nz, nz), E = Eigen::MatrixXd::Zero(ne, nz);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nz), e = Eigen::VectorXd::Zero(ne);
  for (int k = 0; k < N; ++k) {
    H.block(ui(k), ui(k), NU, NU) += p.R[k];
    c.segment(ui(k), NU) += p.r[k];
    if (k == 0) {
      c.segment(ui(0), NU) += p.S[0] * p.x0;
    } else {
      H.block(xi(k), xi(k), NX, NX) += p.Q[k];
      H.block(ui(k), xi(k), NU, NX) += p.S[k];
      H.block(xi(k), ui(k), NX, NU) += p.S[k].transpose();
      c.segment(xi(k), NX) += p.q[k];
    }
    // A_k x_k + B_k u_k - x_{k+1} = -b_k
    E.block(k * NX, ui(k), NX, NU) = p.B[k];
    E.block(k * NX, xi(k + 1), NX, NX) = -Eigen::MatrixXd::Identity(NX, NX);
    e.segment(k * NX, NX) = -p.b[k];
    if (k == 0) e.segment(0, NX) -= p.A[0] * p.x0;
    else E.block(k * NX, xi(k), NX, NX) = p.A[k];
  }
  H.block(xi(N), xi(N), NX, NX) += p.Q[N];
  c.segment(xi(N), NX) += p.q[N];
  for (std::size_t r = 0; r < eq_rows.size(); ++r) {
    const auto [k, i] = eq_rows[r];
    const int row = N * NX + static_cast<int>(r);
    e(row) = p.lower[k](i);
    if (k == 0) e(row) -= p.C[0].row(i).dot(p.x0);
    else E.block(row, xi(k), 1, NX) = p.C[k].row(i);
    if (k < N) E.block(row, ui(k), 1, NU) = p.D[k].row(i);
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nz + ne, nz + ne);
  K.topLeftCorner(nz, nz) = H;
  K.topRightCorner(nz, ne) = E.transpose();
  K.bottomLeftCorner(ne, nz) = E;
  Eigen::VectorXd rhs(nz + ne);
  rhs << -c, e;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  ASSERT_LT((K * sol - rhs).cwiseAbs().maxCoeff(), 1e-10);

  QpResult result;
  const OcpQpSolution<NX, NU> s = SolveOrFail(p, &result);
  double dx = 0.0, dpi = 0.0, dmu = 0.0;
  for (int k = 0; k < N; ++k) {
    dx = std::max(dx, (s.u[k] - sol.segment(ui(k), NU)).cwiseAbs().maxCoeff());
    dx = std::max(dx, (s.x[k + 1] - sol.segment(xi(k + 1), NX)).cwiseAbs().maxCoeff());
    dpi = std::max(dpi, (s.pi[k] - sol.segment(nz + k * NX, NX)).cwiseAbs().maxCoeff());
  }
  for (std::size_t r = 0; r < eq_rows.size(); ++r) {
    const auto [k, i] = eq_rows[r];
    const double mu = s.lam_upper[k](i) - s.lam_lower[k](i);
    dmu = std::max(dmu, std::abs(mu - sol(nz + N * NX + static_cast<int>(r))));
  }
  EXPECT_LT(dx, 1e-7);
  EXPECT_LT(dpi, 1e-7);
  EXPECT_LT(dmu, 1e-7);
  EXPECT_GT(sol.tail(ne).cwiseAbs().maxCoeff(), 1e-2);  // multipliers are not trivially zero
  const double f_dense = 0.5 * sol.head(nz).dot(H * sol.head(nz)) + c.dot(sol.head(nz)) +
                         0.5 * p.x0.dot(p.Q[0] * p.x0) + p.q[0].dot(p.x0);
  EXPECT_NEAR(result.objective, f_dense, 1e-7 * (1.0 + std::abs(f_dense)));
  EXPECT_LT(result.primal_residual, 1e-8);
  EXPECT_LT(result.dual_residual, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// 2. Unconstrained problem against a finite-horizon affine LQR Riccati recursion.

template <int NX, int NU>
void CheckAgainstRiccati(std::uint64_t seed) {
  using P = OcpQp<NX, NU>;
  Rng rng(seed);
  RandomOcpQpOptions options;
  options.horizon = 15;
  options.max_rows_per_stage = 0;
  options.input_box = false;
  P p = RandomOcpQp<NX, NU>(rng, options);
  const int N = p.horizon;

  // Backward pass: V_k(x) = 1/2 x' P_k x + p_k' x (+ const); u_k = K_k x_k + k_k.
  std::vector<typename P::MatXX> Pm(N + 1);
  std::vector<typename P::VecX> pv(N + 1);
  std::vector<Eigen::Matrix<double, NU, NX>> Kf(N);
  std::vector<typename P::VecU> kf(N);
  Pm[N] = p.Q[N];
  pv[N] = p.q[N];
  for (int k = N - 1; k >= 0; --k) {
    const typename P::MatUU Huu = p.R[k] + p.B[k].transpose() * Pm[k + 1] * p.B[k];
    const typename P::MatUX Hux = p.S[k] + p.B[k].transpose() * Pm[k + 1] * p.A[k];
    const typename P::VecX tail = Pm[k + 1] * p.b[k] + pv[k + 1];
    const typename P::VecU hu = p.r[k] + p.B[k].transpose() * tail;
    const Eigen::LLT<typename P::MatUU> llt(Huu);
    Kf[k] = -llt.solve(Hux);
    kf[k] = -llt.solve(hu);
    Pm[k] = p.Q[k] + p.A[k].transpose() * Pm[k + 1] * p.A[k] + Hux.transpose() * Kf[k];
    Pm[k] = 0.5 * (Pm[k] + Pm[k].transpose()).eval();
    pv[k] = p.q[k] + p.A[k].transpose() * tail + Hux.transpose() * kf[k];
  }
  // Forward pass; the dynamics multiplier is the cost-to-go gradient pi_k = P_{k+1} x_{k+1} + p_{k+1}.
  std::vector<typename P::VecX> x(N + 1), pi(N);
  std::vector<typename P::VecU> u(N);
  x[0] = p.x0;
  for (int k = 0; k < N; ++k) {
    u[k] = Kf[k] * x[k] + kf[k];
    x[k + 1] = p.A[k] * x[k] + p.B[k] * u[k] + p.b[k];
    pi[k] = Pm[k + 1] * x[k + 1] + pv[k + 1];
  }

  QpResult result;
  const OcpQpSolution<NX, NU> s = SolveOrFail(p, &result);
  double dx = 0.0, dpi = 0.0, scale = 1.0;
  for (int k = 0; k < N; ++k) {
    dx = std::max({dx, (s.u[k] - u[k]).cwiseAbs().maxCoeff(), (s.x[k + 1] - x[k + 1]).cwiseAbs().maxCoeff()});
    dpi = std::max(dpi, (s.pi[k] - pi[k]).cwiseAbs().maxCoeff());
    scale = std::max(scale, pi[k].cwiseAbs().maxCoeff());
  }
  EXPECT_LT(dx, 1e-7) << "seed " << seed;
  EXPECT_LT(dpi, 1e-7 * scale) << "seed " << seed;
  EXPECT_GT(scale, 1.0);
}

TEST(IpoptQpSolver, UnconstrainedProblemMatchesLqrRiccatiRecursion) {
  CheckAgainstRiccati<2, 1>(21);
  CheckAgainstRiccati<6, 3>(22);
  CheckAgainstRiccati<12, 6>(23);
}

// ---------------------------------------------------------------------------------------------
// 3. Box- and row-constrained random problems satisfy the KKT conditions.

template <int NX, int NU>
void CheckRandomKkt(std::uint64_t seed, int* active_total) {
  Rng rng(seed);
  RandomOcpQpOptions options;
  options.soft_fraction = 0.0;
  const OcpQp<NX, NU> p = RandomOcpQp<NX, NU>(rng, options);
  QpResult result;
  const OcpQpSolution<NX, NU> s = SolveOrFail(p, &result);
  const KktErrors e = CheckKkt(p, s);
  EXPECT_LT(e.stationarity, 1e-7) << "seed " << seed;
  EXPECT_LT(e.primal, 1e-8) << "seed " << seed;
  EXPECT_LT(e.dual_sign, 1e-9) << "seed " << seed;
  EXPECT_LT(e.complementarity, 1e-7) << "seed " << seed;
  EXPECT_LT(result.dual_residual, 1e-7) << "seed " << seed;
  EXPECT_LT(result.primal_residual, 1e-8) << "seed " << seed;
  EXPECT_NEAR(result.objective, OcpQpObjective(p, s), 1e-12 * (1.0 + std::abs(result.objective)));
  EXPECT_GT(result.iterations, 0);
  *active_total += CountActive(s, 1e-3);
}

TEST(IpoptQpSolver, ConstrainedRandomProblemsSatisfyKkt) {
  int active_small = 0, active_mid = 0, active_large = 0;
  for (std::uint64_t seed = 100; seed < 110; ++seed) CheckRandomKkt<2, 1>(seed, &active_small);
  for (std::uint64_t seed = 200; seed < 206; ++seed) CheckRandomKkt<6, 3>(seed, &active_mid);
  CheckRandomKkt<12, 6>(250, &active_large);
  // The constraints bind: many multipliers are clearly positive.
  EXPECT_GE(active_small, 20);
  EXPECT_GE(active_mid, 20);
  EXPECT_GE(active_large, 10);
}

TEST(IpoptQpSolver, RandomProblemsWithSoftRowsSatisfyKkt) {
  int active = 0;
  double max_slack = 0.0;
  for (std::uint64_t seed = 300; seed < 306; ++seed) {
    Rng rng(seed);
    RandomOcpQpOptions options;
    options.soft_fraction = 0.6;
    options.margin = 0.05;  // tight rows, so that some soft rows take slack
    const OcpQp<6, 3> p = RandomOcpQp<6, 3>(rng, options);
    QpResult result;
    const OcpQpSolution<6, 3> s = SolveOrFail(p, &result);
    const KktErrors e = CheckKkt(p, s);
    EXPECT_LT(e.Max(), 1e-7) << "seed " << seed;
    active += CountActive(s, 1e-3);
    max_slack = std::max(max_slack, result.max_slack);
  }
  EXPECT_GE(active, 20);
  EXPECT_GT(max_slack, 1e-3);
}

// ---------------------------------------------------------------------------------------------
// 4. Soft rows: exact L1 penalty.

// Double integrator (dt = 1 s) moving at 1 m/s towards a wall at 1 m with |u| <= 0.1 m/s^2:
// it cannot stop in time, position p_k <= 1 is infeasible as a hard row from k = 2 on.
OcpQp<2, 1> WallProblem(double soft_l1, int stage0_rows = 0) {
  constexpr int N = 10;
  OcpQp<2, 1> p;
  std::vector<int> rows(N + 1, 1);
  rows[0] = stage0_rows;
  p.Resize(N, rows);
  p.x0 << 0.0, 1.0;
  for (int k = 0; k < N; ++k) {
    p.A[k] << 1.0, 1.0, 0.0, 1.0;
    p.B[k] << 0.5, 1.0;
    p.R[k] << 1e-3;
    p.u_lower[k] << -0.1;
    p.u_upper[k] << 0.1;
  }
  for (int k = 0; k <= N; ++k) p.Q[k] = 1e-3 * Eigen::Matrix2d::Identity();
  for (int k = 1; k <= N; ++k) {
    p.C[k] << 1.0, 0.0;
    p.upper[k] << 1.0;
    p.soft_l1[k] << soft_l1;
  }
  return p;
}

TEST(IpoptQpSolver, InfeasibleHardRowMadeSoftUsesSlackEqualToTheViolation) {
  const OcpQp<2, 1> p = WallProblem(10.0);
  QpResult result;
  const OcpQpSolution<2, 1> s = SolveOrFail(p, &result);
  // Full braking minimises every position at once: p_k = k - 0.05 k^2.
  for (int k = 1; k <= p.horizon; ++k) {
    const double position = k - 0.05 * k * k;
    EXPECT_NEAR(s.x[k](0), position, 1e-7) << "k " << k;
    EXPECT_NEAR(s.slack_upper[k](0), std::max(position - 1.0, 0.0), 1e-7) << "k " << k;
    EXPECT_NEAR(s.slack_upper[k](0), std::max(s.x[k](0) - 1.0, 0.0), 1e-8) << "k " << k;
    EXPECT_NEAR(s.slack_lower[k](0), 0.0, 1e-12);
  }
  for (int k = 0; k < p.horizon; ++k) EXPECT_NEAR(s.u[k](0), -0.1, 1e-7);
  EXPECT_NEAR(result.max_slack, 10.0 - 0.05 * 100.0 - 1.0, 1e-7);
  EXPECT_LT(CheckKkt(p, s).Max(), 1e-7);
  // A violated row's multiplier equals its L1 weight.
  EXPECT_NEAR(s.lam_upper[5](0), 10.0, 1e-6);
}

TEST(IpoptQpSolver, SoftRowsOfAFeasibleProblemTakeNoSlack) {
  for (std::uint64_t seed = 400; seed < 404; ++seed) {
    Rng rng(seed);
    RandomOcpQpOptions options;
    options.soft_fraction = 0.0;
    OcpQp<6, 3> hard = RandomOcpQp<6, 3>(rng, options);
    QpResult hard_result;
    const OcpQpSolution<6, 3> hard_solution = SolveOrFail(hard, &hard_result);
    // Soften every inequality row with an L1 weight above its multiplier.
    double largest = 0.0;
    for (std::size_t k = 0; k < hard_solution.lam_lower.size(); ++k) {
      if (hard_solution.lam_lower[k].size() == 0) continue;
      largest = std::max({largest, hard_solution.lam_lower[k].maxCoeff(), hard_solution.lam_upper[k].maxCoeff()});
    }
    ASSERT_GT(largest, 1e-3) << "seed " << seed;
    OcpQp<6, 3> soft = hard;
    for (int k = 0; k <= soft.horizon; ++k) {
      for (Eigen::Index i = 0; i < soft.C[k].rows(); ++i) {
        if (soft.lower[k](i) != soft.upper[k](i)) soft.soft_l1[k](i) = 2.0 * largest + 1.0;
      }
    }
    QpResult soft_result;
    const OcpQpSolution<6, 3> soft_solution = SolveOrFail(soft, &soft_result);
    EXPECT_LT(soft_result.max_slack, 1e-8) << "seed " << seed;
    EXPECT_LT(MaxTrajectoryDifference(hard_solution, soft_solution), 1e-7) << "seed " << seed;
    EXPECT_NEAR(soft_result.objective, hard_result.objective, 1e-7 * (1.0 + std::abs(hard_result.objective)));
    EXPECT_LT(CheckKkt(soft, soft_solution).Max(), 1e-7) << "seed " << seed;
  }
}

TEST(IpoptQpSolver, StageZeroRowFixedByTheInitialStateIsHandledInClosedForm) {
  OcpQp<2, 1> q = WallProblem(10.0, /*stage0_rows=*/1);
  // Stage 0: velocity v_0 = 1 against a soft upper bound 0.5 with weights l1 = 2, l2 = 4.
  q.C[0] << 0.0, 1.0;
  q.upper[0] << 0.5;
  q.soft_l1[0] << 2.0;
  q.soft_l2[0] << 4.0;
  QpResult result;
  const OcpQpSolution<2, 1> s = SolveOrFail(q, &result);
  EXPECT_NEAR(s.slack_upper[0](0), 0.5, 1e-14);
  EXPECT_NEAR(s.lam_upper[0](0), 2.0 + 4.0 * 0.5, 1e-14);
  EXPECT_LT(CheckKkt(q, s).Max(), 1e-7);
  // The same row hard cannot hold: infeasible without asking Ipopt.
  q.soft_l1[0] << 0.0;
  q.soft_l2[0] << 0.0;
  IpoptOcpQpSolver<2, 1> solver;
  ASSERT_EQ(solver.Setup(q, {}).status, QpStatus::kSolved);
  const QpResult hard = solver.Solve();
  EXPECT_EQ(hard.status, QpStatus::kPrimalInfeasible);
  EXPECT_NE(hard.message.find("stage 0 row 0"), std::string::npos) << hard.message;
}

// ---------------------------------------------------------------------------------------------
// 5. Bad input and infeasibility.

TEST(IpoptQpSolver, InconsistentBoundsAreInvalidInput) {
  Rng rng(500);
  OcpQp<2, 1> p = RandomOcpQp<2, 1>(rng);
  OcpQp<2, 1> bad_box = p;
  bad_box.u_lower[3] << 1.0;
  bad_box.u_upper[3] << 0.5;
  IpoptOcpQpSolver<2, 1> solver;
  QpResult setup = solver.Setup(bad_box, {});
  EXPECT_EQ(setup.status, QpStatus::kInvalidInput);
  EXPECT_NE(setup.message.find("u_lower[3]"), std::string::npos) << setup.message;
  EXPECT_EQ(solver.Solve().status, QpStatus::kInvalidInput);

  // Recovers with valid data; then a row with lower > upper is rejected again.
  solver.UpdateProblem(p);
  EXPECT_EQ(solver.Solve().status, QpStatus::kSolved);
  OcpQp<2, 1> bad_row = p;
  int k = 0;
  while (bad_row.C[k].rows() == 0) ++k;
  bad_row.lower[k](0) = 2.0;
  bad_row.upper[k](0) = 1.0;
  solver.UpdateProblem(bad_row);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kInvalidInput);
  EXPECT_NE(result.message.find("inconsistent bounds"), std::string::npos) << result.message;

  // Wrong sizes after Setup and bad settings.
  OcpQp<2, 1> longer = RandomOcpQp<2, 1>(rng, RandomOcpQpOptions{12});
  solver.UpdateProblem(longer);
  EXPECT_EQ(solver.Solve().status, QpStatus::kInvalidInput);
  IpoptQpSettings bad_settings;
  bad_settings.tolerance = -1.0;
  IpoptOcpQpSolver<2, 1> other;
  const QpResult bad = other.Setup(p, bad_settings);
  EXPECT_EQ(bad.status, QpStatus::kInvalidInput);
  EXPECT_NE(bad.message.find("IpoptQpSettings.tolerance"), std::string::npos) << bad.message;
  EXPECT_EQ(other.Solve().status, QpStatus::kInvalidInput);
}

TEST(IpoptQpSolver, InfeasibleHardProblemIsPrimalInfeasible) {
  IpoptOcpQpSolver<2, 1> solver;
  ASSERT_EQ(solver.Setup(WallProblem(0.0), {}).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kPrimalInfeasible) << ToString(result.status) << " " << result.message;
  EXPECT_GT(result.primal_residual, 1e-3);
}

TEST(IpoptQpSolver, UnboundedProblemIsDualInfeasible) {
  // R = 0 and a linear input cost without an input box: the cost falls without bound.
  OcpQp<2, 1> p = WallProblem(0.0);
  for (int k = 0; k < p.horizon; ++k) {
    p.R[k] << 0.0;
    p.r[k] << 1.0;
    p.u_lower[k] << -kInfinity;
    p.u_upper[k] << kInfinity;
  }
  for (int k = 0; k <= p.horizon; ++k) p.Q[k].setZero();
  for (int k = 1; k <= p.horizon; ++k) p.upper[k] << kInfinity;
  IpoptOcpQpSolver<2, 1> solver;
  ASSERT_EQ(solver.Setup(p, {}).status, QpStatus::kSolved);
  EXPECT_EQ(solver.Solve().status, QpStatus::kDualInfeasible);
  // With the input box back the same cost is bounded: u = -0.1 throughout.
  p.u_lower = WallProblem(0.0).u_lower;
  p.u_upper = WallProblem(0.0).u_upper;
  solver.UpdateProblem(p);
  const QpResult bounded = solver.Solve();
  EXPECT_EQ(bounded.status, QpStatus::kSolved);
  EXPECT_NEAR(bounded.objective, -0.1 * p.horizon, 1e-8);
}

TEST(IpoptQpSolver, IterationLimitIsReported) {
  Rng rng(550);
  IpoptQpSettings settings;
  settings.max_iterations = 3;
  IpoptOcpQpSolver<6, 3> solver;
  ASSERT_EQ(solver.Setup(RandomOcpQp<6, 3>(rng), settings).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kMaxIterations);
  EXPECT_EQ(result.iterations, 3);
}

// ---------------------------------------------------------------------------------------------
// 6. Warm starts and problem updates.

TEST(IpoptQpSolver, WarmStartFromTheSolutionNeedsFewerIterations) {
  for (std::uint64_t seed = 600; seed < 604; ++seed) {
    Rng rng(seed);
    RandomOcpQpOptions options;
    options.horizon = 20;
    const OcpQp<6, 3> p = RandomOcpQp<6, 3>(rng, options);
    IpoptOcpQpSolver<6, 3> solver;
    ASSERT_EQ(solver.Setup(p, {}).status, QpStatus::kSolved);
    const QpResult cold = solver.Solve();
    ASSERT_EQ(cold.status, QpStatus::kSolved);
    const OcpQpSolution<6, 3> exact = solver.solution();
    solver.WarmStart(exact);
    const QpResult warm = solver.Solve();
    ASSERT_EQ(warm.status, QpStatus::kSolved) << warm.message;
    EXPECT_LE(warm.iterations, cold.iterations / 3) << "seed " << seed;  // 2 against 17 seen
    EXPECT_LT(MaxTrajectoryDifference(exact, solver.solution()), 1e-7);
    // Without a new guess the next solve is cold again.
    EXPECT_EQ(solver.Solve().iterations, cold.iterations);
  }
}

void CheckUpdatesMatchFreshSolves(bool warm_start) {
  Rng rng(700);
  RandomOcpQpOptions options;
  options.stage0_fixed_rows = false;
  const OcpQp<6, 3> first = RandomOcpQp<6, 3>(rng, options);
  IpoptQpSettings settings;
  settings.warm_start = warm_start;
  IpoptOcpQpSolver<6, 3> solver;
  ASSERT_EQ(solver.Setup(first, settings).status, QpStatus::kSolved);
  ASSERT_EQ(solver.Solve().status, QpStatus::kSolved);

  // New data, same structure: every matrix, vector and bound value changes.
  Rng rng2(701);
  OcpQp<6, 3> second = first;
  for (int k = 0; k < second.horizon; ++k) {
    second.A[k] += 0.05 * testing::random_ocp_qp_detail::Randn<6, 6>(rng2);
    second.B[k] *= 1.3;
    second.R[k] *= 2.0;
    second.r[k] *= -0.5;
    second.u_lower[k].array() -= 0.05;
  }
  for (int k = 0; k <= second.horizon; ++k) {
    second.Q[k] *= 0.7;
    second.C[k] *= 1.1;
    second.upper[k].array() += 0.02;
  }
  second.x0 *= 0.9;
  // Then a change of Ipopt structure: one input bound becomes infinite, one input fixed.
  OcpQp<6, 3> third = second;
  third.u_upper[2](1) = kInfinity;
  third.u_lower[4](0) = third.u_upper[4](0) = 0.1;
  // Then a small perturbation of the initial state (the MPC case).
  OcpQp<6, 3> fourth = third;
  fourth.x0 += 0.05 * testing::random_ocp_qp_detail::Randn<6, 1>(rng2);

  for (const OcpQp<6, 3>* p : std::vector<const OcpQp<6, 3>*>{&second, &third, &fourth, &first}) {
    solver.UpdateProblem(*p);
    const QpResult updated = solver.Solve();
    ASSERT_EQ(updated.status, QpStatus::kSolved) << updated.message;
    QpResult fresh_result;
    const OcpQpSolution<6, 3> fresh = SolveOrFail(*p, &fresh_result);
    EXPECT_LT(MaxTrajectoryDifference(fresh, solver.solution()), 1e-7);
    EXPECT_NEAR(updated.objective, fresh_result.objective, 1e-8 * (1.0 + std::abs(fresh_result.objective)));
    EXPECT_LT(CheckKkt(*p, solver.solution()).Max(), 1e-7);
  }
}

TEST(IpoptQpSolver, UpdatedProblemsMatchFreshSolves) {
  CheckUpdatesMatchFreshSolves(false);
  CheckUpdatesMatchFreshSolves(true);
}

}  // namespace
}  // namespace sloshdock::mpc
