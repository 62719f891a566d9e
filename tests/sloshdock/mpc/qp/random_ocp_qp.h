// Random feasible OCP QPs for solver tests (header-only, seeded through sloshdock::Rng).
//
// A reference trajectory (u_ref inside the input box, x_ref from the dynamics) is drawn first and
// every bound is placed at a random margin around it, so the hard problem is always feasible
// with (x_ref, u_ref) strictly inside its inequalities. The linear cost terms pull the optimum
// away from the reference, so a good share of the box entries and rows end up active. Every
// constraint kind of OcpQp occurs: two-sided, lower-only and upper-only rows, equality rows,
// state rows (D = 0), mixed rows, terminal rows, stage-0 rows whose value C_0 x0 is fixed
// (D_0 = 0), one-sided and infinite input bounds, and soft rows with L1, L2 or both penalties.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc::testing {

struct RandomOcpQpOptions {
  int horizon = 10;                // N
  int max_rows_per_stage = 3;      // general rows per stage, drawn uniformly in 0..max
  bool input_box = true;           // finite input bounds (a few entries stay one-sided or free)
  double soft_fraction = 0.3;      // probability that a row is soft
  double equality_fraction = 0.1;  // probability that a hard mixed row is an equality (<= 1/stage)
  double margin = 0.3;             // scale of the distance of the bounds from the reference
  double cost_pull = 3.0;          // scale of q and r, which push the optimum onto the bounds
  bool stage0_fixed_rows = true;   // allow stage-0 rows with D_0 = 0 (value fixed by x0)
  double dynamics_spread = 0.2;    // A = I + dynamics_spread * randn / sqrt(NX)
};

namespace random_ocp_qp_detail {

template <int R, int C>
Eigen::Matrix<double, R, C> Randn(Rng& rng, int rows = R, int cols = C) {
  Eigen::Matrix<double, R, C> m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = rng.Normal();
  }
  return m;
}

// A random symmetric positive definite (n x n) matrix with eigenvalues around 1.
inline Eigen::MatrixXd RandomSpd(Rng& rng, int n, double floor) {
  const Eigen::MatrixXd g = Randn<Eigen::Dynamic, Eigen::Dynamic>(rng, n, n);
  Eigen::MatrixXd w = g * g.transpose() / n + floor * Eigen::MatrixXd::Identity(n, n);
  return 0.5 * (w + w.transpose());
}

}  // namespace random_ocp_qp_detail

// A random feasible problem; the same seed state of `rng` gives the same problem.
template <int NX, int NU>
OcpQp<NX, NU> RandomOcpQp(Rng& rng, const RandomOcpQpOptions& options = {}) {
  namespace d = random_ocp_qp_detail;
  using P = OcpQp<NX, NU>;
  const int N = options.horizon;

  // Row counts per stage.
  std::vector<int> rows(N + 1);
  for (int k = 0; k <= N; ++k) {
    rows[k] = static_cast<int>(rng.Uniform() * (options.max_rows_per_stage + 1));
    rows[k] = std::min(rows[k], options.max_rows_per_stage);
  }
  P p;
  p.Resize(N, rows);

  // Dynamics.
  p.x0 = d::Randn<NX, 1>(rng);
  for (int k = 0; k < N; ++k) {
    p.A[k] = P::MatXX::Identity() + options.dynamics_spread / std::sqrt(double(NX)) * d::Randn<NX, NX>(rng);
    p.B[k] = 0.5 * d::Randn<NX, NU>(rng);
    p.b[k] = 0.1 * d::Randn<NX, 1>(rng);
  }

  // Cost: [Q S'; S R] from one positive definite matrix per stage.
  for (int k = 0; k < N; ++k) {
    const Eigen::MatrixXd w = d::RandomSpd(rng, NX + NU, 0.05);
    p.Q[k] = w.topLeftCorner(NX, NX);
    p.S[k] = w.bottomLeftCorner(NU, NX);
    p.R[k] = w.bottomRightCorner(NU, NU);
    p.q[k] = options.cost_pull * d::Randn<NX, 1>(rng);
    p.r[k] = options.cost_pull * d::Randn<NU, 1>(rng);
  }
  p.Q[N] = d::RandomSpd(rng, NX, 0.1);
  p.q[N] = options.cost_pull * d::Randn<NX, 1>(rng);

  // Reference trajectory that satisfies everything below.
  std::vector<typename P::VecX> x_ref(N + 1);
  std::vector<typename P::VecU> u_ref(N);
  x_ref[0] = p.x0;
  for (int k = 0; k < N; ++k) {
    u_ref[k] = 0.5 * d::Randn<NU, 1>(rng);
    x_ref[k + 1] = p.A[k] * x_ref[k] + p.B[k] * u_ref[k] + p.b[k];
  }
  auto gap = [&]() { return options.margin * rng.Uniform(0.1, 1.5); };

  // Input box: mostly two-sided, sometimes one side or both infinite.
  if (options.input_box) {
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < NU; ++j) {
        const double kind = rng.Uniform();
        if (kind > 0.1) p.u_lower[k](j) = u_ref[k](j) - gap();
        if (kind < 0.9 && kind > 0.05) p.u_upper[k](j) = u_ref[k](j) + gap();
      }
    }
  }

  // General rows.
  for (int k = 0; k <= N; ++k) {
    bool has_equality = false;
    for (int i = 0; i < rows[k]; ++i) {
      // Stage 0: mixed rows, or (optionally) rows fixed by x0; stage N: state rows only.
      const bool state_row = k == N || (k == 0 ? options.stage0_fixed_rows && rng.Uniform() < 0.3
                                               : rng.Uniform() < 0.5);
      p.C[k].row(i) = d::Randn<1, NX>(rng);
      if (!state_row) p.D[k].row(i) = d::Randn<1, NU>(rng);
      double value = p.C[k].row(i).dot(x_ref[k]);
      if (k < N) value += p.D[k].row(i).dot(u_ref[k]);

      const bool soft = rng.Uniform() < options.soft_fraction;
      const bool equality = !soft && !state_row && !has_equality &&
                            rng.Uniform() < options.equality_fraction;
      if (equality) {
        p.lower[k](i) = p.upper[k](i) = value;
        has_equality = true;
      } else {
        const double kind = rng.Uniform();
        if (kind < 0.75) p.lower[k](i) = value - gap();
        if (kind > 0.35) p.upper[k](i) = value + gap();
      }
      if (soft) {
        const double penalty = rng.Uniform();
        if (penalty < 0.7) p.soft_l1[k](i) = rng.Uniform(0.5, 20.0);
        if (penalty > 0.4) p.soft_l2[k](i) = rng.Uniform(0.1, 5.0);
      }
    }
  }
  return p;
}

}  // namespace sloshdock::mpc::testing
