// The Riccati interior-point QP solver against independent answers: the closed-form
// finite-horizon LQR (own backward Riccati recursion), a dense KKT solve of an equality-only
// problem, an exhaustive active-set enumeration of a tiny QP, and the first-order optimality
// conditions of random constrained problems checked from the returned primal-dual point.
// Then bound activation, exact soft penalties, warm starts along receding-horizon sequences,
// statuses of bad and infeasible problems, determinism and the absence of heap allocation.
#include "sloshdock/mpc/docking/reference_docking_qp.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

// This program's heap-allocation counting (see counting_malloc.h) is installed here.
#define SLOSHDOCK_DEFINE_COUNTING_MALLOC
#include "../../counting_malloc.h"

namespace sloshdock::mpc {
namespace {

using sloshdock::testing::g_count_mallocs;
using sloshdock::testing::g_mallocs;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---------------------------------------------------------------------------------------------
// Problem builders.

template <int R, int C>
Eigen::Matrix<double, R, C> Randn(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < C; ++j) m(i, j) = normal(rng);
  }
  return m;
}

double Uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

// Random dynamics and a convex cost: [Q S'; S R] = M M' / n + 0.1 I, random linear terms.
template <int NX, int NU>
void RandomDynamicsAndCost(std::mt19937& rng, OcpQp<NX, NU>* p, double linear = 1.0) {
  using MatH = Eigen::Matrix<double, NX + NU, NX + NU>;
  const int N = p->horizon;
  for (int k = 0; k < N; ++k) {
    p->A[k] = Eigen::Matrix<double, NX, NX>::Identity() + 0.2 / std::sqrt(double(NX)) * Randn<NX, NX>(rng);
    p->B[k] = 0.5 * Randn<NX, NU>(rng);
    p->b[k] = 0.1 * Randn<NX, 1>(rng);
    const MatH M = Randn<NX + NU, NX + NU>(rng);
    const MatH H = M * M.transpose() / double(NX + NU) + 0.1 * MatH::Identity();
    p->Q[k] = H.template topLeftCorner<NX, NX>();
    p->S[k] = H.template bottomLeftCorner<NU, NX>();
    p->R[k] = H.template bottomRightCorner<NU, NU>();
    p->q[k] = linear * Randn<NX, 1>(rng);
    p->r[k] = linear * Randn<NU, 1>(rng);
  }
  const Eigen::Matrix<double, NX, NX> M = Randn<NX, NX>(rng);
  p->Q[N] = M * M.transpose() / double(NX) + 0.1 * Eigen::Matrix<double, NX, NX>::Identity();
  p->q[N] = linear * Randn<NX, 1>(rng);
  p->x0 = Randn<NX, 1>(rng);
}

// Random feasible constrained problem: a reference trajectory (u_ref in [-1, 1], x_ref from the
// dynamics) lies strictly inside every bound, which sits at a random margin around it (some
// sides infinite); the linear cost pulls the optimum onto many of the bounds. `soft` makes
// about a third of the rows soft with random L1/L2 weights.
template <int NX, int NU>
OcpQp<NX, NU> RandomConstrainedProblem(std::mt19937& rng, int N, int max_rows, bool soft) {
  std::vector<int> rows(N + 1);
  for (int k = 0; k <= N; ++k) rows[k] = std::uniform_int_distribution<int>(0, max_rows)(rng);
  OcpQp<NX, NU> p;
  p.Resize(N, rows);
  RandomDynamicsAndCost(rng, &p, 3.0);
  std::vector<typename OcpQp<NX, NU>::VecX> x(N + 1);
  std::vector<typename OcpQp<NX, NU>::VecU> u(N);
  x[0] = p.x0;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i) u[k](i) = Uniform(rng, -1.0, 1.0);
    x[k + 1] = p.A[k] * x[k] + p.B[k] * u[k] + p.b[k];
  }
  auto maybe_infinite = [&](double value) { return Uniform(rng, 0.0, 1.0) < 0.15 ? kInfinity : value; };
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i) {
      p.u_lower[k](i) = -maybe_infinite(-(u[k](i) - Uniform(rng, 0.05, 0.6)));
      p.u_upper[k](i) = maybe_infinite(u[k](i) + Uniform(rng, 0.05, 0.6));
    }
  }
  for (int k = 0; k <= N; ++k) {
    for (int j = 0; j < rows[k]; ++j) {
      p.C[k].row(j) = Randn<1, NX>(rng);
      if (k < N) p.D[k].row(j) = Uniform(rng, 0.0, 1.0) < 0.5 ? Randn<1, NU>(rng) : Eigen::Matrix<double, 1, NU>::Zero();
      double g = p.C[k].row(j).dot(x[k]);
      if (k < N) g += p.D[k].row(j).dot(u[k]);
      p.lower[k](j) = -maybe_infinite(-(g - Uniform(rng, 0.05, 0.5)));
      p.upper[k](j) = maybe_infinite(g + Uniform(rng, 0.05, 0.5));
      if (soft && Uniform(rng, 0.0, 1.0) < 0.35) {
        p.soft_l1[k](j) = Uniform(rng, 0.0, 1.0) < 0.8 ? Uniform(rng, 0.2, 3.0) : 0.0;
        p.soft_l2[k](j) = Uniform(rng, 0.0, 1.0) < 0.5 ? Uniform(rng, 0.5, 5.0) : 0.0;
        if (p.soft_l1[k](j) == 0.0 && p.soft_l2[k](j) == 0.0) p.soft_l2[k](j) = 1.0;
      }
    }
  }
  return p;
}

// Double integrator (position, velocity), step dt, |u| <= u_max.
OcpQp<2, 1> DoubleIntegrator(int N, const std::vector<int>& rows, double dt = 0.1, double u_max = 1.0) {
  OcpQp<2, 1> p;
  p.Resize(N, rows);
  for (int k = 0; k < N; ++k) {
    p.A[k] << 1.0, dt, 0.0, 1.0;
    p.B[k] << 0.5 * dt * dt, dt;
    p.R[k](0, 0) = 0.1;
    p.u_lower[k](0) = -u_max;
    p.u_upper[k](0) = u_max;
  }
  for (int k = 0; k <= N; ++k) p.Q[k] = Eigen::Vector2d(1.0, 0.1).asDiagonal();
  p.Q[N] *= 10.0;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Independent checks.

// First-order optimality conditions of `s` for `p`, as maxima over all entries.
struct KktError {
  double stationarity = 0.0;   // gradient of the Lagrangian in x_1..x_N, u, soft slacks
  double primal = 0.0;         // dynamics, box, rows with their slacks, slacks >= 0
  double dual = 0.0;           // negative multipliers, lam > l1 + l2 s, multipliers of infinite sides
  double complementarity = 0.0;
  double multiplier = 0.0;     // largest multiplier (for scaling)
};

template <int NX, int NU>
KktError CheckKkt(const OcpQp<NX, NU>& p, const OcpQpSolution<NX, NU>& s) {
  KktError e;
  const int N = p.horizon;
  auto upd = [](double* m, double v) { *m = std::max(*m, v); };
  upd(&e.primal, (s.x[0] - p.x0).cwiseAbs().maxCoeff());
  for (int k = 0; k <= N; ++k) {
    Eigen::Matrix<double, NX, 1> gx = p.Q[k] * s.x[k] + p.q[k];
    Eigen::Matrix<double, NU, 1> gu = Eigen::Matrix<double, NU, 1>::Zero();
    if (k < N) {
      gx += p.S[k].transpose() * s.u[k] + p.A[k].transpose() * s.pi[k];
      gu = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k] + p.B[k].transpose() * s.pi[k] + s.lam_u_upper[k] -
           s.lam_u_lower[k];
      upd(&e.primal, (p.A[k] * s.x[k] + p.B[k] * s.u[k] + p.b[k] - s.x[k + 1]).cwiseAbs().maxCoeff());
      upd(&e.multiplier, s.pi[k].cwiseAbs().maxCoeff());
      for (int i = 0; i < NU; ++i) {
        const double cl = s.u[k](i) - p.u_lower[k](i), cu = p.u_upper[k](i) - s.u[k](i);
        const double ll = s.lam_u_lower[k](i), lu = s.lam_u_upper[k](i);
        upd(&e.primal, std::max(-cl, -cu));
        upd(&e.dual, std::max(-ll, -lu));
        upd(&e.multiplier, std::max(ll, lu));
        if (std::isfinite(cl)) upd(&e.complementarity, std::abs(ll * cl)); else upd(&e.dual, std::abs(ll));
        if (std::isfinite(cu)) upd(&e.complementarity, std::abs(lu * cu)); else upd(&e.dual, std::abs(lu));
      }
    }
    if (k >= 1) gx -= s.pi[k - 1];
    for (Eigen::Index j = 0; j < p.C[k].rows(); ++j) {
      double g = p.C[k].row(j).dot(s.x[k]);
      if (k < N) g += p.D[k].row(j).dot(s.u[k]);
      const double ll = s.lam_lower[k](j), lu = s.lam_upper[k](j);
      const double sl = s.slack_lower[k](j), su = s.slack_upper[k](j);
      const double l1 = p.soft_l1[k](j), l2 = p.soft_l2[k](j);
      const bool soft = l1 > 0.0 || l2 > 0.0;
      gx += (lu - ll) * p.C[k].row(j).transpose();
      if (k < N) gu += (lu - ll) * p.D[k].row(j).transpose();
      const double cl = g - p.lower[k](j) + sl, cu = p.upper[k](j) - g + su;
      upd(&e.primal, std::max({-cl, -cu, -sl, -su}));
      upd(&e.dual, std::max(-ll, -lu));
      upd(&e.multiplier, std::max(ll, lu));
      if (std::isfinite(cl)) upd(&e.complementarity, std::abs(ll * cl)); else upd(&e.dual, std::abs(ll) + sl);
      if (std::isfinite(cu)) upd(&e.complementarity, std::abs(lu * cu)); else upd(&e.dual, std::abs(lu) + su);
      if (soft) {
        // nu = l1 + l2 s - lam is the multiplier of s >= 0.
        const double nl = l1 + l2 * sl - ll, nu = l1 + l2 * su - lu;
        upd(&e.dual, std::max(-nl, -nu));
        upd(&e.complementarity, std::max(std::abs(nl * sl), std::abs(nu * su)));
      } else {
        upd(&e.primal, std::max(std::abs(sl), std::abs(su)));
      }
    }
    if (k >= 1) upd(&e.stationarity, gx.cwiseAbs().maxCoeff());
    if (k < N) upd(&e.stationarity, gu.cwiseAbs().maxCoeff());
  }
  return e;
}

// The OcpQp as a dense QP in z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N]: minimise
// 1/2 z'Hz + f'z subject to E z = e (dynamics), and ranged rows lo <= G z <= hi (box, rows).
struct DenseQp {
  MatrixXd H, E, G;
  VectorXd f, e, lo, hi;
};

template <int NX, int NU>
DenseQp Densify(const OcpQp<NX, NU>& p) {
  const int N = p.horizon, n = N * (NX + NU);
  auto iu = [](int k) { return k * (NX + NU); };
  auto ix = [](int k) { return (k - 1) * (NX + NU) + NU; };
  DenseQp d;
  d.H = MatrixXd::Zero(n, n);
  d.f = VectorXd::Zero(n);
  d.E = MatrixXd::Zero(N * NX, n);
  d.e = VectorXd::Zero(N * NX);
  int m = 0;
  for (int k = 0; k <= N; ++k) m += static_cast<int>(p.C[k].rows()) + (k < N ? NU : 0);
  d.G = MatrixXd::Zero(m, n);
  d.lo = VectorXd::Zero(m);
  d.hi = VectorXd::Zero(m);
  int row = 0;
  for (int k = 0; k <= N; ++k) {
    if (k >= 1) {
      d.H.block(ix(k), ix(k), NX, NX) += p.Q[k];
      d.f.segment(ix(k), NX) += p.q[k];
    }
    if (k < N) {
      d.H.block(iu(k), iu(k), NU, NU) += p.R[k];
      d.f.segment(iu(k), NU) += p.r[k];
      if (k >= 1) {
        d.H.block(iu(k), ix(k), NU, NX) += p.S[k];
        d.H.block(ix(k), iu(k), NX, NU) += p.S[k].transpose();
      } else {
        d.f.segment(iu(0), NU) += p.S[0] * p.x0;
      }
      // x_{k+1} - A x_k - B u_k = b_k (+ A_0 x0 at k = 0)
      d.E.block(k * NX, ix(k + 1), NX, NX).setIdentity();
      d.E.block(k * NX, iu(k), NX, NU) = -p.B[k];
      d.e.segment(k * NX, NX) = p.b[k];
      if (k >= 1) {
        d.E.block(k * NX, ix(k), NX, NX) = -p.A[k];
      } else {
        d.e.segment(0, NX) += p.A[0] * p.x0;
      }
      for (int i = 0; i < NU; ++i, ++row) {
        d.G(row, iu(k) + i) = 1.0;
        d.lo(row) = p.u_lower[k](i);
        d.hi(row) = p.u_upper[k](i);
      }
    }
    for (Eigen::Index j = 0; j < p.C[k].rows(); ++j, ++row) {
      double shift = 0.0;
      if (k >= 1) {
        d.G.block(row, ix(k), 1, NX) = p.C[k].row(j);
      } else {
        shift = p.C[0].row(j).dot(p.x0);
      }
      if (k < N) d.G.block(row, iu(k), 1, NU) = p.D[k].row(j);
      d.lo(row) = p.lower[k](j) - shift;
      d.hi(row) = p.upper[k](j) - shift;
    }
  }
  return d;
}

template <int NX, int NU>
VectorXd Stack(const OcpQpSolution<NX, NU>& s) {
  const int N = static_cast<int>(s.u.size());
  VectorXd z(N * (NX + NU));
  for (int k = 0; k < N; ++k) {
    z.segment(k * (NX + NU), NU) = s.u[k];
    z.segment(k * (NX + NU) + NU, NX) = s.x[k + 1];
  }
  return z;
}

// Solves the dense QP with the given sides of G held as equalities: side[i] = -1 lower,
// +1 upper, 0 free. Returns false if the KKT matrix is singular; else z and the signed
// multipliers nu of the active rows (nu < 0 for a correctly active lower side).
bool SolveWithActiveSet(const DenseQp& d, const std::vector<int>& side, VectorXd* z, VectorXd* nu_rows) {
  const int n = static_cast<int>(d.H.rows());
  std::vector<int> active;
  for (size_t i = 0; i < side.size(); ++i) {
    if (side[i] != 0) active.push_back(static_cast<int>(i));
  }
  const int me = static_cast<int>(d.E.rows()), ma = static_cast<int>(active.size());
  MatrixXd K = MatrixXd::Zero(n + me + ma, n + me + ma);
  VectorXd rhs = VectorXd::Zero(n + me + ma);
  K.topLeftCorner(n, n) = d.H;
  K.block(0, n, n, me) = d.E.transpose();
  K.block(n, 0, me, n) = d.E;
  rhs.head(n) = -d.f;
  rhs.segment(n, me) = d.e;
  for (int a = 0; a < ma; ++a) {
    const int i = active[a];
    K.block(0, n + me + a, n, 1) = d.G.row(i).transpose();
    K.block(n + me + a, 0, 1, n) = d.G.row(i);
    rhs(n + me + a) = side[i] < 0 ? d.lo(i) : d.hi(i);
  }
  Eigen::FullPivLU<MatrixXd> lu(K);
  if (lu.rank() < K.rows()) return false;
  const VectorXd sol = lu.solve(rhs);
  *z = sol.head(n);
  nu_rows->setZero(d.G.rows());
  for (int a = 0; a < ma; ++a) (*nu_rows)(active[a]) = sol(n + me + a);
  return true;
}

// ---------------------------------------------------------------------------------------------
// 1. Unconstrained: the closed-form finite-horizon LQR with affine terms.

template <int NX, int NU>
void CheckUnconstrainedAgainstLqr(unsigned seed) {
  std::mt19937 rng(seed);
  const int N = 30;
  OcpQp<NX, NU> p;
  p.Resize(N, std::vector<int>(N + 1, 0));
  RandomDynamicsAndCost(rng, &p);
  // Backward Riccati recursion (classical form, computed here independently).
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  std::vector<MatXX> P(N + 1);
  std::vector<VecX> pv(N + 1);
  std::vector<Eigen::Matrix<double, NU, NX>> K(N);
  std::vector<Eigen::Matrix<double, NU, 1>> kff(N);
  P[N] = p.Q[N];
  pv[N] = p.q[N];
  for (int k = N - 1; k >= 0; --k) {
    const Eigen::Matrix<double, NU, NU> H = p.R[k] + p.B[k].transpose() * P[k + 1] * p.B[k];
    const Eigen::Matrix<double, NU, NX> G = p.S[k] + p.B[k].transpose() * P[k + 1] * p.A[k];
    const Eigen::Matrix<double, NU, 1> h = p.r[k] + p.B[k].transpose() * (P[k + 1] * p.b[k] + pv[k + 1]);
    K[k] = -H.ldlt().solve(G);
    kff[k] = -H.ldlt().solve(h);
    P[k] = p.Q[k] + p.A[k].transpose() * P[k + 1] * p.A[k] + G.transpose() * K[k];
    pv[k] = p.q[k] + p.A[k].transpose() * (P[k + 1] * p.b[k] + pv[k + 1]) + G.transpose() * kff[k];
  }
  std::vector<VecX> x(N + 1);
  std::vector<Eigen::Matrix<double, NU, 1>> u(N);
  x[0] = p.x0;
  for (int k = 0; k < N; ++k) {
    u[k] = K[k] * x[k] + kff[k];
    x[k + 1] = p.A[k] * x[k] + p.B[k] * u[k] + p.b[k];
  }

  RiccatiIpmSolver<NX, NU> solver;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  EXPECT_EQ(result.iterations, 1);  // no inequalities: one exact Newton step
  const OcpQpSolution<NX, NU>& s = solver.solution();
  double scale = 1.0;
  for (int k = 0; k <= N; ++k) scale = std::max(scale, x[k].cwiseAbs().maxCoeff());
  for (int k = 0; k < N; ++k) {
    EXPECT_LE((s.u[k] - u[k]).cwiseAbs().maxCoeff(), 1e-9 * scale) << "stage " << k;
    EXPECT_LE((s.x[k + 1] - x[k + 1]).cwiseAbs().maxCoeff(), 1e-9 * scale) << "stage " << k + 1;
    // The dynamics multiplier is the costate P x + p of the recursion.
    const VecX costate = P[k + 1] * x[k + 1] + pv[k + 1];
    EXPECT_LE((s.pi[k] - costate).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + costate.cwiseAbs().maxCoeff()));
  }
  EXPECT_NEAR(result.objective, OcpQpObjective(p, s), 1e-9 * (1.0 + std::abs(result.objective)));
}

TEST(RiccatiIpmSolver, UnconstrainedProblemMatchesClosedFormLqr) {
  CheckUnconstrainedAgainstLqr<2, 1>(1);
  CheckUnconstrainedAgainstLqr<6, 3>(2);
  CheckUnconstrainedAgainstLqr<12, 6>(3);
}

// ---------------------------------------------------------------------------------------------
// 2. Equality-only: terminal state and a mid-horizon mixed row as equalities, vs dense KKT.

TEST(RiccatiIpmSolver, EqualityConstrainedProblemMatchesDenseKkt) {
  std::mt19937 rng(7);
  const int N = 12;
  std::vector<int> rows(N + 1, 0);
  rows[5] = 2;
  rows[N] = 6;
  OcpQp<6, 3> p;
  p.Resize(N, rows);
  RandomDynamicsAndCost(rng, &p);
  p.C[5] = Randn<2, 6>(rng);
  p.D[5] = Randn<2, 3>(rng);
  p.lower[5] = p.upper[5] = Randn<2, 1>(rng);
  p.C[N].setIdentity();
  p.lower[N] = p.upper[N] = Randn<6, 1>(rng);
  // Dense KKT: [H E'; E 0] with the row equalities appended to E.
  const DenseQp d = Densify(p);
  std::vector<int> side(d.G.rows(), 0);
  for (Eigen::Index i = 0; i < d.G.rows(); ++i) {
    if (std::isfinite(d.lo(i)) && d.lo(i) == d.hi(i)) side[i] = -1;
  }
  VectorXd z_ref, nu;
  ASSERT_TRUE(SolveWithActiveSet(d, side, &z_ref, &nu));

  RiccatiIpmSolver<6, 3> solver;
  IpmSettings settings;
  settings.tolerance = 1e-10;
  ASSERT_EQ(solver.Setup(p, settings).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  const VectorXd z = Stack(solver.solution());
  EXPECT_LE((z - z_ref).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + z_ref.cwiseAbs().maxCoeff()));
  EXPECT_LE((solver.solution().x[N] - p.lower[N]).cwiseAbs().maxCoeff(), 1e-8);
  // Row multiplier lam_up - lam_lo equals the dense equality multiplier.
  for (int j = 0; j < 6; ++j) {
    const Eigen::Index i = d.G.rows() - 6 + j;
    const double lam = solver.solution().lam_upper[N](j) - solver.solution().lam_lower[N](j);
    EXPECT_NEAR(lam, nu(i), 1e-6 * (1.0 + std::abs(nu(i))));
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Constrained random problems: optimality conditions, and exhaustive enumeration when tiny.

template <int NX, int NU>
void CheckRandomKkt(unsigned seed, int N, int max_rows, bool soft) {
  std::mt19937 rng(seed);
  const OcpQp<NX, NU> p = RandomConstrainedProblem<NX, NU>(rng, N, max_rows, soft);
  RiccatiIpmSolver<NX, NU> solver;
  IpmSettings settings;
  settings.tolerance = 1e-10;
  settings.max_iterations = 100;
  ASSERT_EQ(solver.Setup(p, settings).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved) << "seed " << seed << ": " << result.message;
  const KktError e = CheckKkt(p, solver.solution());
  const double scale = 1.0 + e.multiplier;
  EXPECT_LE(e.stationarity, 1e-8 * scale) << "seed " << seed;
  EXPECT_LE(e.primal, 1e-8) << "seed " << seed;
  EXPECT_LE(e.dual, 1e-8 * scale) << "seed " << seed;
  EXPECT_LE(e.complementarity, 1e-8 * scale) << "seed " << seed;
  EXPECT_NEAR(result.objective, OcpQpObjective(p, solver.solution()), 1e-9 * (1.0 + std::abs(result.objective)));
  EXPECT_LE(result.iterations, 40) << "seed " << seed;
}

TEST(RiccatiIpmSolver, RandomConstrainedProblemsSatisfyKktConditions) {
  for (unsigned seed = 0; seed < 20; ++seed) CheckRandomKkt<2, 1>(100 + seed, 15, 2, seed % 2 == 1);
  for (unsigned seed = 0; seed < 20; ++seed) CheckRandomKkt<6, 3>(200 + seed, 25, 5, seed % 2 == 1);
  for (unsigned seed = 0; seed < 4; ++seed) CheckRandomKkt<12, 6>(300 + seed, 20, 8, seed % 2 == 1);
}

TEST(RiccatiIpmSolver, TinyProblemsMatchActiveSetEnumeration) {
  // N = 3, one ranged input and one ranged row per stage: 3^6 active sets, each a dense KKT
  // solve; the optimum is the unique primal- and dual-feasible one (strictly convex QP).
  int constrained = 0;
  for (unsigned seed = 0; seed < 12; ++seed) {
    std::mt19937 rng(400 + seed);
    const int N = 3;
    std::vector<int> rows = {0, 1, 1, 1};
    OcpQp<2, 1> p;
    p.Resize(N, rows);
    RandomDynamicsAndCost(rng, &p, 3.0);
    for (int k = 0; k < N; ++k) {
      p.u_lower[k](0) = -Uniform(rng, 0.1, 1.0);
      p.u_upper[k](0) = Uniform(rng, 0.1, 1.0);
    }
    // Rows around the zero-input rollout, so that the problem is feasible.
    Eigen::Vector2d x = p.x0;
    for (int k = 1; k <= N; ++k) {
      x = p.A[k - 1] * x + p.b[k - 1];
      p.C[k].row(0) = Randn<1, 2>(rng);
      if (k < N) p.D[k](0, 0) = Uniform(rng, -1.0, 1.0);
      const double g = p.C[k].row(0).dot(x);
      p.lower[k](0) = g - Uniform(rng, 0.05, 0.5);
      p.upper[k](0) = g + Uniform(rng, 0.05, 0.5);
    }
    const DenseQp d = Densify(p);
    const int m = static_cast<int>(d.G.rows());
    ASSERT_EQ(m, 6);
    VectorXd best;
    int found = 0;
    std::vector<int> side(m);
    for (int code = 0; code < 729; ++code) {
      int c = code;
      for (int i = 0; i < m; ++i, c /= 3) side[i] = c % 3 - 1;
      VectorXd z, nu;
      if (!SolveWithActiveSet(d, side, &z, &nu)) continue;
      bool ok = true;
      for (int i = 0; i < m && ok; ++i) {
        const double g = d.G.row(i).dot(z);
        ok = g >= d.lo(i) - 1e-10 && g <= d.hi(i) + 1e-10 && (side[i] >= 0 || nu(i) <= 1e-10) &&
             (side[i] <= 0 || nu(i) >= -1e-10);
      }
      if (ok) {
        best = z;
        ++found;
        if (std::count_if(side.begin(), side.end(), [](int v) { return v != 0; }) > 0) ++constrained;
      }
    }
    ASSERT_GE(found, 1) << "seed " << seed;

    RiccatiIpmSolver<2, 1> solver;
    IpmSettings settings;
    settings.tolerance = 1e-11;
    ASSERT_EQ(solver.Setup(p, settings).status, QpStatus::kSolved);
    const QpResult result = solver.Solve();
    ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
    EXPECT_LE((Stack(solver.solution()) - best).cwiseAbs().maxCoeff(), 1e-7) << "seed " << seed;
  }
  EXPECT_GE(constrained, 6);  // most optima have active constraints (the test is not vacuous)
}

// ---------------------------------------------------------------------------------------------
// 4. A bound that must be active.

TEST(RiccatiIpmSolver, KnownBoundsAreActiveAtTheOptimum) {
  // Double integrator from rest at 0 pulled to position 10 m: the thrust saturates at the
  // upper bound 1, and a position row p <= 0.05 m at stage 5 must hold with equality.
  const int N = 20;
  std::vector<int> rows(N + 1, 0);
  rows[5] = 1;
  OcpQp<2, 1> p = DoubleIntegrator(N, rows);
  p.x0.setZero();
  for (int k = 0; k <= N; ++k) p.q[k] = -p.Q[k] * Eigen::Vector2d(10.0, 0.0);
  p.C[5](0, 0) = 1.0;
  p.upper[5](0) = 0.05;
  RiccatiIpmSolver<2, 1> solver;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  const OcpQpSolution<2, 1>& s = solver.solution();
  EXPECT_NEAR(s.x[5](0), 0.05, 1e-8);
  EXPECT_GT(s.lam_upper[5](0), 1e-2);
  EXPECT_NEAR(s.u[10](0), 1.0, 1e-8);  // after the row, full thrust toward the target
  EXPECT_GT(s.lam_u_upper[10](0), 1e-3);
  EXPECT_LT(s.lam_u_lower[10](0), 1e-6);
  const KktError e = CheckKkt(p, s);
  EXPECT_LE(e.complementarity, 1e-8 * (1.0 + e.multiplier));
}

// ---------------------------------------------------------------------------------------------
// 5. Soft constraints.

TEST(RiccatiIpmSolver, LargeL1PenaltyIsExactOnAFeasibleProblem) {
  const int N = 20;
  std::vector<int> rows(N + 1, 1);
  rows[0] = 0;
  OcpQp<2, 1> hard = DoubleIntegrator(N, rows);
  hard.x0 << 1.0, 0.0;
  for (int k = 0; k <= N; ++k) hard.q[k] = -hard.Q[k] * Eigen::Vector2d(-2.0, 0.0);
  for (int k = 1; k <= N; ++k) {
    hard.C[k](0, 0) = 1.0;
    hard.lower[k](0) = 0.2;  // active over most of the horizon
  }
  OcpQp<2, 1> soft = hard;
  for (int k = 1; k <= N; ++k) {
    soft.soft_l1[k](0) = 1e3;
    soft.soft_l2[k](0) = 1.0;
  }
  RiccatiIpmSolver<2, 1> hard_solver, soft_solver;
  IpmSettings settings;
  ASSERT_EQ(hard_solver.Setup(hard, settings).status, QpStatus::kSolved);
  ASSERT_EQ(soft_solver.Setup(soft, settings).status, QpStatus::kSolved);
  const QpResult rh = hard_solver.Solve(), rs = soft_solver.Solve();
  ASSERT_EQ(rh.status, QpStatus::kSolved) << rh.message;
  ASSERT_EQ(rs.status, QpStatus::kSolved) << rs.message;
  EXPECT_LT(rs.max_slack, 1e-9);
  EXPECT_GT(hard_solver.solution().lam_lower[N](0), 1e-2);  // the row does bind
  for (int k = 0; k < N; ++k) {
    EXPECT_NEAR(soft_solver.solution().u[k](0), hard_solver.solution().u[k](0), 1e-7);
    EXPECT_LE((soft_solver.solution().x[k + 1] - hard_solver.solution().x[k + 1]).cwiseAbs().maxCoeff(), 1e-7);
  }
  EXPECT_NEAR(rs.objective, rh.objective, 1e-6 * (1.0 + std::abs(rh.objective)));
}

TEST(RiccatiIpmSolver, SoftSlackTakesTheViolationOfAnInfeasibleStateRow) {
  // From p = 1 at rest, p <= 0 at stage 2 (0.2 s) is out of reach with |u| <= 1.
  const int N = 10;
  std::vector<int> rows(N + 1, 0);
  rows[2] = 1;
  OcpQp<2, 1> p = DoubleIntegrator(N, rows);
  p.x0 << 1.0, 0.0;
  p.C[2](0, 0) = 1.0;
  p.upper[2](0) = 0.0;
  RiccatiIpmSolver<2, 1> solver;
  OcpQp<2, 1> hard = p;
  ASSERT_EQ(solver.Setup(hard, IpmSettings()).status, QpStatus::kSolved);
  EXPECT_EQ(solver.Solve().status, QpStatus::kPrimalInfeasible);

  p.soft_l1[2](0) = 10.0;
  p.soft_l2[2](0) = 2.0;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  const OcpQpSolution<2, 1>& s = solver.solution();
  const double violation = s.x[2](0) - p.upper[2](0);
  EXPECT_GT(violation, 0.9);                      // x_2 >= 1 - 0.02
  EXPECT_NEAR(s.slack_upper[2](0), violation, 1e-8);
  EXPECT_NEAR(result.max_slack, violation, 1e-8);
  EXPECT_NEAR(s.u[0](0), -1.0, 1e-8);            // braking as hard as possible
  // The row multiplier prices the slack: lam = l1 + l2 s.
  EXPECT_NEAR(s.lam_upper[2](0), 10.0 + 2.0 * s.slack_upper[2](0), 1e-6);
  const KktError e = CheckKkt(p, s);
  EXPECT_LE(e.stationarity, 1e-8 * (1.0 + e.multiplier));
  EXPECT_LE(e.complementarity, 1e-8 * (1.0 + e.multiplier));
}

// ---------------------------------------------------------------------------------------------
// 6. Warm starts.

struct WarmColdCount {
  int cold = 0, warm = 0, solves = 0;
  double Ratio() const { return static_cast<double>(warm) / cold; }
};

// Receding horizon: solve, move x0 to a point near the previous x1 (seeded noise), then solve
// cold and warm from the shifted previous solution; both must agree.
template <int NX, int NU>
WarmColdCount RecedingHorizon(OcpQp<NX, NU> p, int steps, double position_noise, double velocity_noise,
                              unsigned seed, void (*advance)(int step, OcpQp<NX, NU>*) = nullptr) {
  WarmColdCount count;
  RiccatiIpmSolver<NX, NU> solver;
  EXPECT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  EXPECT_EQ(solver.Solve().status, QpStatus::kSolved);
  OcpQpSolution<NX, NU> previous = solver.solution(), shifted;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int step = 0; step < steps; ++step) {
    typename OcpQp<NX, NU>::VecX x0 = previous.x[1];
    for (int i = 0; i < NX / 2; ++i) {
      x0(i) += position_noise * normal(rng);
      x0(NX / 2 + i) += velocity_noise * normal(rng);
    }
    p.x0 = x0;
    if (advance != nullptr) advance(step, &p);
    solver.UpdateVectors(p);
    const QpResult cold = solver.Solve();
    const OcpQpSolution<NX, NU> cold_solution = solver.solution();
    ShiftSolution(previous, &shifted);
    solver.WarmStart(shifted);
    const QpResult warm = solver.Solve();
    EXPECT_EQ(cold.status, QpStatus::kSolved) << "step " << step << ": " << cold.message;
    EXPECT_EQ(warm.status, QpStatus::kSolved) << "step " << step << ": " << warm.message;
    EXPECT_NEAR(warm.objective, cold.objective, 1e-7 * (1.0 + std::abs(cold.objective))) << "step " << step;
    EXPECT_LE((solver.solution().u[0] - cold_solution.u[0]).cwiseAbs().maxCoeff(), 1e-5) << "step " << step;
    count.cold += cold.iterations;
    count.warm += warm.iterations;
    ++count.solves;
    previous = solver.solution();
  }
  return count;
}

// Step `step` of a docking receding-horizon sequence starts at t0 = 2 s * (step + 1).
void AdvanceDocking(int step, OcpQp<6, 3>* p) { SetReferenceKeepOut(2.0 * (step + 1), 2.0, p); }

TEST(RiccatiIpmSolver, WarmStartTakesAThirdOfColdIterationsAlongDockingApproach) {
  // The reference docking QP (docs/mpc.md, "Reference solver figures") with N = 100 (dt = 2 s), 40
  // receding-horizon steps; x0 perturbed by 5 cm and 2 mm/s around the previous x1.
  Eigen::Matrix<double, 6, 1> x0;
  x0 << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  const WarmColdCount c = RecedingHorizon(MakeReferenceDockingQp(100, 2.0, x0), 40, 0.05, 0.002, 11, AdvanceDocking);
  std::cout << "[ receding horizon docking N=100 ] mean iterations cold " << double(c.cold) / c.solves
            << ", warm " << double(c.warm) / c.solves << ", warm/cold " << c.Ratio() << "\n";
  EXPECT_LE(3 * c.warm, c.cold);
}

TEST(RiccatiIpmSolver, WarmStartTakesAThirdOfColdIterationsOnPerturbedSamples) {
  // The chain of docs/mpc.md's "Reference solver figures": the same N = 50 docking QP with x0
  // perturbed around (-60, 80, 20) m (0.1 m, 1 mm/s per axis), each solve warm-started from the
  // previous sample's solution.
  Eigen::Matrix<double, 6, 1> center;
  center << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  OcpQp<6, 3> p = MakeReferenceDockingQp(50, 2.0, center);
  RiccatiIpmSolver<6, 3> solver;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(solver.Solve().status, QpStatus::kSolved);
  OcpQpSolution<6, 3> previous = solver.solution();
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  WarmColdCount c;
  for (int sample = 0; sample < 40; ++sample) {
    p.x0 = center;
    for (int i = 0; i < 3; ++i) {
      p.x0(i) += 0.1 * normal(rng);
      p.x0(3 + i) += 0.001 * normal(rng);
    }
    solver.UpdateVectors(p);
    const QpResult cold = solver.Solve();
    solver.WarmStart(previous);
    const QpResult warm = solver.Solve();
    ASSERT_EQ(cold.status, QpStatus::kSolved);
    ASSERT_EQ(warm.status, QpStatus::kSolved);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-7 * cold.objective);
    c.cold += cold.iterations;
    c.warm += warm.iterations;
    ++c.solves;
    previous = solver.solution();
  }
  std::cout << "[ perturbed samples docking N=50 ] mean iterations cold " << double(c.cold) / c.solves
            << ", warm " << double(c.warm) / c.solves << ", warm/cold " << c.Ratio() << "\n";
  EXPECT_LE(3 * c.warm, c.cold);
}

TEST(RiccatiIpmSolver, WarmStartPaysOffOnShortHorizons) {
  // Shorter horizons change more of the plan per shift (the tail moves every step), so the
  // gain is smaller there; the numbers are reported, and warm must still save 40 %.
  Eigen::Matrix<double, 6, 1> x0;
  x0 << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  const WarmColdCount docking = RecedingHorizon(MakeReferenceDockingQp(50, 2.0, x0), 40, 0.05, 0.002, 12, AdvanceDocking);
  std::vector<int> rows(41, 2);
  rows[0] = 0;
  OcpQp<2, 1> di = DoubleIntegrator(40, rows);
  for (int k = 1; k <= 40; ++k) {
    di.C[k](0, 1) = 1.0;  // |v| <= 1
    di.lower[k](0) = -1.0;
    di.upper[k](0) = 1.0;
    di.C[k](1, 0) = 1.0;  // p + v / 2 >= -2
    di.C[k](1, 1) = 0.5;
    di.lower[k](1) = -2.0;
  }
  di.x0 << 5.0, 0.0;
  const WarmColdCount integrator = RecedingHorizon(di, 40, 0.01, 0.01, 13);
  std::cout << "[ receding horizon docking N=50 ] mean iterations cold " << double(docking.cold) / docking.solves
            << ", warm " << double(docking.warm) / docking.solves << ", warm/cold " << docking.Ratio() << "\n"
            << "[ receding horizon double integrator N=40 ] mean iterations cold "
            << double(integrator.cold) / integrator.solves << ", warm " << double(integrator.warm) / integrator.solves
            << ", warm/cold " << integrator.Ratio() << "\n";
  EXPECT_LE(docking.Ratio(), 0.6);
  EXPECT_LE(integrator.Ratio(), 0.6);
}

TEST(RiccatiIpmSolver, ShiftSolutionMovesStagesAndRepeatsTheLast) {
  const int N = 4;
  std::vector<int> rows = {0, 2, 2, 2, 1};
  OcpQp<2, 1> p = DoubleIntegrator(N, rows);
  OcpQpSolution<2, 1> s;
  s.Resize(p);
  for (int k = 0; k <= N; ++k) {
    s.x[k].setConstant(k);
    s.lam_lower[k].setConstant(10 + k);
    s.slack_upper[k].setConstant(20 + k);
  }
  for (int k = 0; k < N; ++k) {
    s.u[k].setConstant(k);
    s.pi[k].setConstant(k);
    s.lam_u_upper[k].setConstant(k);
  }
  OcpQpSolution<2, 1> shifted;
  ShiftSolution(s, &shifted);
  for (int k = 0; k < N; ++k) EXPECT_EQ(shifted.x[k](0), k + 1);
  EXPECT_EQ(shifted.x[N](0), N);
  for (int k = 0; k + 1 < N; ++k) EXPECT_EQ(shifted.u[k](0), k + 1);
  EXPECT_EQ(shifted.u[N - 1](0), N - 1);
  EXPECT_EQ(shifted.pi[N - 1](0), N - 1);
  EXPECT_EQ(shifted.lam_u_upper[0](0), 1);
  EXPECT_EQ(shifted.lam_lower[0].size(), 0);     // stage 0 keeps its (zero) rows
  EXPECT_EQ(shifted.lam_lower[1](1), 12);        // stage 2 -> 1 (same row count)
  EXPECT_EQ(shifted.lam_lower[3](0), 0);         // stage 4 has 1 row, stage 3 has 2: zeroed
  EXPECT_EQ(shifted.slack_upper[N](0), 20 + N);  // last stage repeated
  ShiftSolution(s, &s);                          // in place
  for (int k = 0; k <= N; ++k) EXPECT_EQ(s.x[k](0), shifted.x[k](0));
}

// ---------------------------------------------------------------------------------------------
// 7. Invalid input, infeasibility, iteration limit, non-convexity.

TEST(RiccatiIpmSolver, InconsistentBoundsAreInvalidInputNamingTheStage) {
  std::vector<int> rows(11, 1);
  OcpQp<2, 1> p = DoubleIntegrator(10, rows);
  p.lower[3](0) = 2.0;
  p.upper[3](0) = 1.0;
  RiccatiIpmSolver<2, 1> solver;
  const QpResult result = solver.Setup(p, IpmSettings());
  EXPECT_EQ(result.status, QpStatus::kInvalidInput);
  EXPECT_NE(result.message.find("lower[3]"), std::string::npos) << result.message;
  EXPECT_EQ(solver.Solve().status, QpStatus::kInvalidInput);

  OcpQp<2, 1> q = DoubleIntegrator(10, rows);
  q.u_lower[6](0) = 3.0;
  const QpResult box = solver.Setup(q, IpmSettings());
  EXPECT_EQ(box.status, QpStatus::kInvalidInput);
  EXPECT_NE(box.message.find("u_lower[6]"), std::string::npos) << box.message;
}

TEST(RiccatiIpmSolver, NonFiniteDataAndWrongSizesAreInvalidInput) {
  std::vector<int> rows(11, 1);
  OcpQp<2, 1> p = DoubleIntegrator(10, rows);
  p.A[4](0, 1) = std::numeric_limits<double>::quiet_NaN();
  RiccatiIpmSolver<2, 1> solver;
  const QpResult bad = solver.Setup(p, IpmSettings());
  EXPECT_EQ(bad.status, QpStatus::kInvalidInput);
  EXPECT_NE(bad.message.find("[4]"), std::string::npos) << bad.message;

  // A valid Setup, then a NaN through UpdateVectors and a different row count through
  // UpdateProblem: the next Solve reports it; valid data makes the solver usable again.
  OcpQp<2, 1> good = DoubleIntegrator(10, rows);
  good.x0 << 1.0, 0.0;
  ASSERT_EQ(solver.Setup(good, IpmSettings()).status, QpStatus::kSolved);
  OcpQp<2, 1> nan = good;
  nan.q[7](1) = std::numeric_limits<double>::quiet_NaN();
  solver.UpdateVectors(nan);
  EXPECT_EQ(solver.Solve().status, QpStatus::kInvalidInput);
  std::vector<int> other_rows(11, 1);
  other_rows[2] = 3;
  solver.UpdateProblem(DoubleIntegrator(10, other_rows));
  const QpResult sizes = solver.Solve();
  EXPECT_EQ(sizes.status, QpStatus::kInvalidInput);
  EXPECT_NE(sizes.message.find("C[2]"), std::string::npos) << sizes.message;
  solver.UpdateProblem(good);
  EXPECT_EQ(solver.Solve().status, QpStatus::kSolved);
  // A NaN warm start is ignored (cold start), and the result says so.
  OcpQpSolution<2, 1> guess = solver.solution();
  guess.u[3](0) = std::numeric_limits<double>::infinity();
  solver.WarmStart(guess);
  const QpResult ignored = solver.Solve();
  EXPECT_EQ(ignored.status, QpStatus::kSolved);
  EXPECT_NE(ignored.message.find("warm start ignored"), std::string::npos);

  IpmSettings settings;
  settings.step_fraction = 1.5;
  EXPECT_EQ(solver.Setup(good, settings).status, QpStatus::kInvalidInput);
}

TEST(RiccatiIpmSolver, HardInfeasibleRowsArePrimalInfeasible) {
  RiccatiIpmSolver<2, 1> solver;
  IpmSettings settings;
  settings.max_iterations = 200;
  // (a) Out of reach: p >= 10 m at stage 5 (0.5 s) from rest at 1 m with |u| <= 1.
  std::vector<int> rows(11, 0);
  rows[5] = 1;
  OcpQp<2, 1> reach = DoubleIntegrator(10, rows);
  reach.x0 << 1.0, 0.0;
  reach.C[5](0, 0) = 1.0;
  reach.lower[5](0) = 10.0;
  // (b) Two rows of one stage that contradict each other: p >= 1 and p <= 0.9.
  rows[5] = 2;
  OcpQp<2, 1> contradict = DoubleIntegrator(10, rows);
  contradict.C[5](0, 0) = contradict.C[5](1, 0) = 1.0;
  contradict.lower[5](0) = 1.0;
  contradict.upper[5](1) = 0.9;
  // (c) A stage-0 row whose fixed value C_0 x0 breaks its bound.
  rows.assign(11, 0);
  rows[0] = 1;
  OcpQp<2, 1> fixed = DoubleIntegrator(10, rows);
  fixed.x0 << 1.0, 0.0;
  fixed.C[0](0, 0) = 1.0;
  fixed.upper[0](0) = 0.5;
  // (d) The docking QP with the terminal position pinned to the origin: out of reach in 100 s
  // at 0.3 m/s.
  Eigen::Matrix<double, 6, 1> x0;
  x0 << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  OcpQp<6, 3> docking = MakeReferenceDockingQp(50, 2.0, x0);
  for (int i = 0; i < 3; ++i) docking.lower[50](i) = docking.upper[50](i) = 0.0;
  for (const OcpQp<2, 1>* p : {&reach, &contradict, &fixed}) {
    ASSERT_EQ(solver.Setup(*p, settings).status, QpStatus::kSolved);
    const QpResult result = solver.Solve();
    EXPECT_EQ(result.status, QpStatus::kPrimalInfeasible) << ToString(result.status) << " " << result.message;
    EXPECT_LT(result.iterations, 50);
    EXPECT_TRUE(std::isfinite(result.objective));
  }
  RiccatiIpmSolver<6, 3> docking_solver;
  ASSERT_EQ(docking_solver.Setup(docking, settings).status, QpStatus::kSolved);
  const QpResult result = docking_solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kPrimalInfeasible) << ToString(result.status);
  EXPECT_LT(result.iterations, 50);
}

TEST(RiccatiIpmSolver, FeasibleProblemWithLargeMultipliersIsNotDeclaredInfeasible) {
  // Cost scaled by 1e8 makes multipliers ~1e8 on the active rows p_k >= 1 + 1e-3 k.
  std::vector<int> rows(11, 1);
  rows[0] = 0;
  OcpQp<2, 1> p = DoubleIntegrator(10, rows);
  p.x0 << 1.0, 0.0;
  for (int k = 0; k <= 10; ++k) p.Q[k] *= 1e8;
  for (int k = 1; k <= 10; ++k) {
    p.C[k](0, 0) = 1.0;
    p.lower[k](0) = 1.0 + 1e-3 * k;
  }
  RiccatiIpmSolver<2, 1> solver;
  IpmSettings settings;
  settings.max_iterations = 100;
  ASSERT_EQ(solver.Setup(p, settings).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kSolved) << ToString(result.status) << " " << result.message;
  EXPECT_GT(solver.solution().lam_lower[5](0), 1e5);
}

TEST(RiccatiIpmSolver, IterationLimitGivesMaxIterations) {
  std::mt19937 rng(9);
  const OcpQp<6, 3> p = RandomConstrainedProblem<6, 3>(rng, 20, 4, false);
  RiccatiIpmSolver<6, 3> solver;
  IpmSettings settings;
  settings.max_iterations = 2;
  ASSERT_EQ(solver.Setup(p, settings).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kMaxIterations);
  EXPECT_EQ(result.iterations, 2);
  EXPECT_GT(result.primal_residual + result.dual_residual, 0.0);
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(solver.solution().u[k].allFinite());
}

TEST(RiccatiIpmSolver, NonConvexCostIsDualInfeasible) {
  std::vector<int> rows(11, 0);
  OcpQp<2, 1> p = DoubleIntegrator(10, rows);
  p.Q[4](1, 1) = -1.0;
  RiccatiIpmSolver<2, 1> solver;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  const QpResult result = solver.Solve();
  EXPECT_EQ(result.status, QpStatus::kDualInfeasible);
  EXPECT_NE(result.message.find("stage 4"), std::string::npos) << result.message;
}

// ---------------------------------------------------------------------------------------------
// 8. Determinism, data updates and allocation.

template <int NX, int NU>
bool BitIdentical(const OcpQpSolution<NX, NU>& a, const OcpQpSolution<NX, NU>& b) {
  // An empty vector's data() may be null, which memcmp must not get (UBSan's nonnull check
  // found this under scripts/test --sanitize): empty vectors are compared by size alone.
  auto same = [](const auto& u, const auto& v) {
    return u.size() == v.size() &&
           (u.size() == 0 || std::memcmp(u.data(), v.data(), sizeof(double) * u.size()) == 0);
  };
  for (size_t k = 0; k < a.x.size(); ++k) {
    if (!same(a.x[k], b.x[k]) || !same(a.lam_lower[k], b.lam_lower[k]) || !same(a.lam_upper[k], b.lam_upper[k]) ||
        !same(a.slack_lower[k], b.slack_lower[k]) || !same(a.slack_upper[k], b.slack_upper[k])) {
      return false;
    }
  }
  for (size_t k = 0; k < a.u.size(); ++k) {
    if (!same(a.u[k], b.u[k]) || !same(a.pi[k], b.pi[k]) || !same(a.lam_u_lower[k], b.lam_u_lower[k]) ||
        !same(a.lam_u_upper[k], b.lam_u_upper[k])) {
      return false;
    }
  }
  return true;
}

TEST(RiccatiIpmSolver, SameProblemTwiceGivesBitIdenticalSolutions) {
  std::mt19937 rng(21);
  const OcpQp<6, 3> p = RandomConstrainedProblem<6, 3>(rng, 30, 5, true);
  RiccatiIpmSolver<6, 3> a, b;
  ASSERT_EQ(a.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(b.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  const QpResult r1 = a.Solve();
  const OcpQpSolution<6, 3> first = a.solution();
  const QpResult r2 = a.Solve();
  const QpResult r3 = b.Solve();
  ASSERT_EQ(r1.status, QpStatus::kSolved);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.iterations, r3.iterations);
  EXPECT_TRUE(BitIdentical(first, a.solution()));
  EXPECT_TRUE(BitIdentical(first, b.solution()));
  EXPECT_EQ(std::memcmp(&r1.objective, &r3.objective, sizeof(double)), 0);
}

TEST(RiccatiIpmSolver, UpdatesGiveTheSolutionOfAFreshSetup) {
  // p2 has the structure of p1 and different matrices and vectors (small changes of A keep the
  // reference trajectory inside the bounds); p3 differs from p2 in vectors only.
  std::mt19937 rng(22);
  const OcpQp<6, 3> p1 = RandomConstrainedProblem<6, 3>(rng, 20, 3, true);
  OcpQp<6, 3> p2 = p1;
  for (int k = 0; k < 20; ++k) {
    p2.A[k] += 1e-4 * Randn<6, 6>(rng);
    p2.R[k] *= 2.0;
    p2.r[k] += Randn<3, 1>(rng);
  }
  RiccatiIpmSolver<6, 3> updated, fresh;
  ASSERT_EQ(updated.Setup(p1, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(updated.Solve().status, QpStatus::kSolved);
  const OcpQpSolution<6, 3> first = updated.solution();
  updated.UpdateProblem(p2);
  ASSERT_EQ(fresh.Setup(p2, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(updated.Solve().status, QpStatus::kSolved);
  ASSERT_EQ(fresh.Solve().status, QpStatus::kSolved);
  EXPECT_TRUE(BitIdentical(updated.solution(), fresh.solution()));
  EXPECT_FALSE(BitIdentical(updated.solution(), first));
  OcpQp<6, 3> p3 = p2;
  for (int k = 0; k <= 20; ++k) p3.q[k] *= 0.5;
  updated.UpdateVectors(p3);
  ASSERT_EQ(fresh.Setup(p3, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(updated.Solve().status, QpStatus::kSolved);
  ASSERT_EQ(fresh.Solve().status, QpStatus::kSolved);
  EXPECT_TRUE(BitIdentical(updated.solution(), fresh.solution()));
}

TEST(RiccatiIpmSolver, UpdatesWarmStartsAndSolvesDoNotAllocate) {
  // Probe: the interposed malloc must see allocations (another definition may have won).
  g_mallocs = 0;
  g_count_mallocs = true;
  void* volatile probe = std::malloc(64);
  g_count_mallocs = false;
  std::free(probe);
  if (g_mallocs.load() == 0) GTEST_SKIP() << "malloc is not interposed in this program";

  Eigen::Matrix<double, 6, 1> x0;
  x0 << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  OcpQp<6, 3> p = MakeReferenceDockingQp(50, 2.0, x0);
  RiccatiIpmSolver<6, 3> solver;
  ASSERT_EQ(solver.Setup(p, IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(solver.Solve().status, QpStatus::kSolved);
  OcpQpSolution<6, 3> previous = solver.solution(), shifted = solver.solution();
  p.x0 = previous.x[1];
  QpResult cold, warm;

  g_mallocs = 0;
  g_count_mallocs = true;
  solver.UpdateProblem(p);
  solver.UpdateVectors(p);
  cold = solver.Solve();
  ShiftSolution(previous, &shifted);
  solver.WarmStart(shifted);
  warm = solver.Solve();
  g_count_mallocs = false;

  EXPECT_EQ(g_mallocs.load(), 0);
  EXPECT_EQ(cold.status, QpStatus::kSolved);
  EXPECT_EQ(warm.status, QpStatus::kSolved);
}

}  // namespace
}  // namespace sloshdock::mpc
