#include "sloshdock/dynamics/thrusters/pwm_allocation.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {
namespace {

constexpr double kTankerDt = 1.0;   // [s], docs/physics.md section 3
constexpr double kPlanarDt = 0.1;   // [s], docs/physics.md section 6
constexpr double kMinOnTime = 0.01; // [s]

ThrusterSpec TankerSpec(double min_on_time, MinImpulsePolicy policy) {
  ThrusterSpec spec;
  spec.max_thrust = 10.0;
  spec.arm = 0.5;
  spec.min_on_time = min_on_time;
  spec.min_impulse_policy = policy;
  return spec;
}

ThrusterSpec PlanarSpec(double min_on_time, MinImpulsePolicy policy) {
  ThrusterSpec spec;
  spec.max_thrust = 1.0;
  spec.arm = 0.15;
  spec.min_on_time = min_on_time;
  spec.min_impulse_policy = policy;
  return spec;
}

// Independent LP oracle: min c^T u subject to A u = b, 0 <= u <= 1, by enumerating every basic
// solution (kRows basic columns, the others at 0 or 1). A must have full row rank. Returns +inf
// when infeasible. Exact up to rounding, exponential, fine for 8 or 12 thrusters.
template <int kRows, int kCols>
double SolveBoxLp(const Eigen::Matrix<double, kRows, kCols>& a,
                  const Eigen::Matrix<double, kRows, 1>& b,
                  const Eigen::Matrix<double, kCols, 1>& c) {
  constexpr int kFree = kCols - kRows;
  double best = std::numeric_limits<double>::infinity();
  for (int basis_mask = 0; basis_mask < (1 << kCols); ++basis_mask) {
    if (__builtin_popcount(basis_mask) != kRows) continue;
    int basic[kRows];
    int nonbasic[kFree];
    int nb = 0;
    int nn = 0;
    for (int j = 0; j < kCols; ++j) {
      if (basis_mask & (1 << j)) {
        basic[nb++] = j;
      } else {
        nonbasic[nn++] = j;
      }
    }
    Eigen::Matrix<double, kRows, kRows> basis_matrix;
    for (int k = 0; k < kRows; ++k) basis_matrix.col(k) = a.col(basic[k]);
    const Eigen::FullPivLU<Eigen::Matrix<double, kRows, kRows>> lu(basis_matrix);
    if (lu.rank() < kRows) continue;
    for (int bound_mask = 0; bound_mask < (1 << kFree); ++bound_mask) {
      Eigen::Matrix<double, kCols, 1> u = Eigen::Matrix<double, kCols, 1>::Zero();
      Eigen::Matrix<double, kRows, 1> rhs = b;
      for (int k = 0; k < kFree; ++k) {
        if (bound_mask & (1 << k)) {
          u(nonbasic[k]) = 1.0;
          rhs -= a.col(nonbasic[k]);
        }
      }
      const Eigen::Matrix<double, kRows, 1> u_basic = lu.solve(rhs);
      bool inside = true;
      for (int k = 0; k < kRows; ++k) {
        if (u_basic(k) < -1e-9 || u_basic(k) > 1.0 + 1e-9) inside = false;
        u(basic[k]) = u_basic(k);
      }
      if (inside) best = std::min(best, c.dot(u));
    }
  }
  return best;
}

// Minimum total on-fraction that realises the average wrench w exactly (LP oracle).
template <int kDim, int kThrusters>
double OracleMinFuelFraction(const ThrusterLayout<kDim, kThrusters>& layout,
                             const typename ThrusterLayout<kDim, kThrusters>::Wrench& w) {
  return SolveBoxLp<kDim, kThrusters>(layout.influence, w,
                                      ThrusterLayout<kDim, kThrusters>::OnTimes::Ones());
}

// Use of the wrench set along the ray of w (1 on its boundary), written from the geometry:
// tanker, the largest of three diamonds |F|/(2 F) + |M|/(2 d F); planar, the e1/e2 force
// diamonds sharing the torque: max(|f1|/2, |f2|/2, (|f1| + |f2| + |m|)/4).
double SetUsage(const TankerThrusterLayout& layout, const TankerThrusterLayout::Wrench& w) {
  const double f = layout.spec.max_thrust;
  const double d = layout.spec.arm;
  return std::max({0.5 * (std::fabs(w(0)) / f + std::fabs(w(5)) / (d * f)),
                   0.5 * (std::fabs(w(1)) / f + std::fabs(w(3)) / (d * f)),
                   0.5 * (std::fabs(w(2)) / f + std::fabs(w(4)) / (d * f))});
}

double SetUsage(const PlanarThrusterLayout& layout, const PlanarThrusterLayout::Wrench& w) {
  const double f = layout.spec.max_thrust;
  const double r = std::sqrt(2.0) * layout.spec.arm * f;
  const double f1 = std::fabs(w(0) + w(1)) / (std::sqrt(2.0) * f);
  const double f2 = std::fabs(w(1) - w(0)) / (std::sqrt(2.0) * f);
  const double m = std::fabs(w(2)) / r;
  return std::max({0.5 * f1, 0.5 * f2, 0.25 * (f1 + f2 + m)});
}

// A feasible wrench by construction: the average wrench of random on-fractions (many at 0 or
// 1), shrunk half of the time by up to 10^-2.5 so that many on-times fall below t_min.
template <int kDim, int kThrusters>
typename ThrusterLayout<kDim, kThrusters>::Wrench RandomFeasibleWrench(
    const ThrusterLayout<kDim, kThrusters>& layout, Rng* rng) {
  typename ThrusterLayout<kDim, kThrusters>::OnTimes u;
  for (int i = 0; i < kThrusters; ++i) {
    const double r = rng->Uniform();
    u(i) = r < 0.4 ? 0.0 : (r < 0.55 ? 1.0 : rng->Uniform());
  }
  typename ThrusterLayout<kDim, kThrusters>::Wrench w = layout.influence * u;
  if (rng->Uniform() < 0.5) w *= std::pow(10.0, rng->Uniform(-2.5, 0.0));
  // Zeroing a component keeps both sets (symmetric in each axis) feasible.
  if (rng->Uniform() < 0.3) w(static_cast<int>(rng->Uniform() * kDim)) = 0.0;
  return w;
}

// A random direction scaled so that its set usage is `usage`.
template <int kDim, int kThrusters>
typename ThrusterLayout<kDim, kThrusters>::Wrench RandomWrenchWithUsage(
    const ThrusterLayout<kDim, kThrusters>& layout, double usage, Rng* rng) {
  typename ThrusterLayout<kDim, kThrusters>::Wrench w;
  for (int k = 0; k < kDim; ++k) w(k) = rng->Normal() * layout.wrench_limit(k);
  return w * (usage / SetUsage(layout, w));
}

double MaxRelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& limit) {
  return ((a - b).array() / limit.array()).abs().maxCoeff();
}

// The realised wrench and the impulse must be what the on-times deliver.
template <int kDim, int kThrusters>
void ExpectHonest(const ThrusterLayout<kDim, kThrusters>& layout,
                  const PwmCommand<kDim, kThrusters>& pwm, double dt) {
  EXPECT_LE(MaxRelativeError(pwm.realised, layout.influence * pwm.on_time / dt,
                             layout.wrench_limit),
            1e-14);
  EXPECT_NEAR(pwm.impulse, layout.spec.max_thrust * pwm.on_time.sum(), 1e-12);
}

// kExact: realised == commanded, on-times in [0, dt] and 0 or >= t_min; returns how many
// commands needed the minimum-bit correction.
template <int kDim, int kThrusters>
int CheckExactPolicy(const ThrusterLayout<kDim, kThrusters>& exact,
                     const ThrusterLayout<kDim, kThrusters>& unlimited, double dt,
                     std::uint64_t seed) {
  Rng rng(seed);
  int corrected = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const auto w = RandomFeasibleWrench(exact, &rng);
    PwmCommand<kDim, kThrusters> pwm;
    PwmCommand<kDim, kThrusters> free_pwm;
    AllocatePwm(exact, w, dt, &pwm);
    AllocatePwm(unlimited, w, dt, &free_pwm);
    EXPECT_FALSE(pwm.saturated) << "trial " << trial;
    EXPECT_FALSE(pwm.quantised) << "trial " << trial;
    EXPECT_LE(MaxRelativeError(pwm.realised, w, exact.wrench_limit), 1e-9) << "trial " << trial;
    ExpectHonest(exact, pwm, dt);
    int short_pulses = 0;
    for (int i = 0; i < kThrusters; ++i) {
      const double t = pwm.on_time(i);
      EXPECT_GE(t, 0.0);
      EXPECT_LE(t, dt);
      EXPECT_TRUE(t == 0.0 || t >= kMinOnTime) << "trial " << trial << " t " << t;
      if (free_pwm.on_time(i) > 0.0 && free_pwm.on_time(i) < kMinOnTime) ++short_pulses;
    }
    // Fuel: never less than the unconstrained optimum, at most t_min extra per thruster
    // touched (the short one and its opposite).
    const double f = exact.spec.max_thrust;
    EXPECT_GE(pwm.impulse, free_pwm.impulse - 1e-12);
    EXPECT_LE(pwm.impulse, free_pwm.impulse + 2.0 * f * kMinOnTime * short_pulses + 1e-12);
    if (short_pulses > 0) {
      ++corrected;
    } else {
      EXPECT_NEAR(pwm.impulse, free_pwm.impulse, 1e-12);
    }
  }
  return corrected;
}

// kRound: every on-time in (0, t_min) of the unconstrained allocation goes to the nearer of
// 0 and t_min, the others are untouched; the wrench error follows from the rounding (each
// rounded pulse moves by at most t_min / 2) and the a priori bound `error_bound` [N; N m]
// holds. Returns how many commands were rounded.
template <int kDim, int kThrusters>
int CheckRoundPolicy(const ThrusterLayout<kDim, kThrusters>& round,
                     const ThrusterLayout<kDim, kThrusters>& unlimited, double dt,
                     const typename ThrusterLayout<kDim, kThrusters>::Wrench& error_bound,
                     std::uint64_t seed) {
  Rng rng(seed);
  int rounded_commands = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const auto w = RandomFeasibleWrench(round, &rng);
    PwmCommand<kDim, kThrusters> pwm;
    PwmCommand<kDim, kThrusters> free_pwm;
    AllocatePwm(round, w, dt, &pwm);
    AllocatePwm(unlimited, w, dt, &free_pwm);
    EXPECT_FALSE(pwm.saturated);
    ExpectHonest(round, pwm, dt);
    bool any_rounded = false;
    typename ThrusterLayout<kDim, kThrusters>::Wrench per_pulse_bound =
        ThrusterLayout<kDim, kThrusters>::Wrench::Zero();
    for (int i = 0; i < kThrusters; ++i) {
      const double t0 = free_pwm.on_time(i);
      const double t = pwm.on_time(i);
      if (t0 > 0.0 && t0 < kMinOnTime) {
        any_rounded = true;
        EXPECT_EQ(t, t0 < 0.5 * kMinOnTime ? 0.0 : kMinOnTime);
        per_pulse_bound += round.influence.col(i).cwiseAbs() * std::min(t0, kMinOnTime - t0) / dt;
      } else {
        EXPECT_EQ(t, t0);
      }
      EXPECT_TRUE(t == 0.0 || t >= kMinOnTime);
    }
    EXPECT_EQ(pwm.quantised, any_rounded) << "trial " << trial;
    const auto error = (pwm.realised - w).cwiseAbs().eval();
    const auto slack = (1e-12 * round.wrench_limit).eval();
    for (int k = 0; k < kDim; ++k) {
      EXPECT_LE(error(k), per_pulse_bound(k) + slack(k)) << "trial " << trial << " axis " << k;
      EXPECT_LE(error(k), error_bound(k) + slack(k)) << "trial " << trial << " axis " << k;
    }
    if (!any_rounded) {
      EXPECT_LE(MaxRelativeError(pwm.realised, w, round.wrench_limit), 1e-12);
    }
    if (any_rounded) ++rounded_commands;
  }
  return rounded_commands;
}

TEST(PwmAllocationTest, TankerExactPolicyRealisesFeasibleWrenchesExactly) {
  const auto exact = MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kExact));
  const auto unlimited = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kExact));
  const int corrected = CheckExactPolicy(exact, unlimited, kTankerDt, 11);
  // The draw must exercise the minimum-bit correction often.
  EXPECT_GT(corrected, 100);
}

TEST(PwmAllocationTest, PlanarExactPolicyRealisesFeasibleWrenchesExactly) {
  const auto exact = MakePlanarThrusterLayout(PlanarSpec(kMinOnTime, MinImpulsePolicy::kExact));
  const auto unlimited = MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kExact));
  const int corrected = CheckExactPolicy(exact, unlimited, kPlanarDt, 12);
  EXPECT_GT(corrected, 100);
}

TEST(PwmAllocationTest, TankerRoundPolicyErrorIsBoundedByTheRounding) {
  const auto round = MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kRound));
  const auto unlimited = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  // A fuel-optimal group fires at most two thrusters, each moved by <= t_min / 2:
  // force error <= F t_min / dt, torque error <= d F t_min / dt.
  const double f = 10.0;
  const double d = 0.5;
  Eigen::Matrix<double, 6, 1> bound;
  bound << f, f, f, d * f, d * f, d * f;
  bound *= kMinOnTime / kTankerDt;
  const int rounded = CheckRoundPolicy(round, unlimited, kTankerDt, bound, 21);
  EXPECT_GT(rounded, 100);
}

TEST(PwmAllocationTest, PlanarRoundPolicyErrorIsBoundedByTheRounding) {
  const auto round = MakePlanarThrusterLayout(PlanarSpec(kMinOnTime, MinImpulsePolicy::kRound));
  const auto unlimited = MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound));
  // Two diamond groups of at most two firing thrusters: each diagonal force errs by at most
  // F t_min / dt, so Fx, Fy by sqrt(2) F t_min / dt; four pulses of torque sqrt(2) d F moved
  // by t_min / 2 give 2 sqrt(2) d F t_min / dt.
  const double f = 1.0;
  const double d = 0.15;
  const double sqrt2 = std::sqrt(2.0);
  Eigen::Vector3d bound(sqrt2 * f, sqrt2 * f, 2.0 * sqrt2 * d * f);
  bound *= kMinOnTime / kPlanarDt;
  const int rounded = CheckRoundPolicy(round, unlimited, kPlanarDt, bound, 22);
  EXPECT_GT(rounded, 100);
}

TEST(PwmAllocationTest, ExactPolicyFallsBackToRoundingWhenThePairDoesNotFit) {
  // dt = 15 ms: a 6 ms pulse plus the 10 ms bit would not fit, so it is rounded up to 10 ms.
  const double dt = 0.015;
  const auto layout = MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kExact));
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  w(0) = 0.8 * 10.0;  // two +x thrusters at 40 % = 6 ms each
  PwmCommand<6, 12> pwm;
  AllocatePwm(layout, w, dt, &pwm);
  EXPECT_TRUE(pwm.quantised);
  EXPECT_FALSE(pwm.saturated);
  ExpectHonest(layout, pwm, dt);
  EXPECT_NEAR(pwm.realised(0), 2.0 * 10.0 * kMinOnTime / dt, 1e-12);
  for (int i = 0; i < 12; ++i) {
    EXPECT_TRUE(pwm.on_time(i) == 0.0 || pwm.on_time(i) == kMinOnTime);
  }
}

// Outside the set: scaled along its own ray onto the boundary and flagged; inside: untouched.
template <int kDim, int kThrusters>
void CheckSaturation(const ThrusterLayout<kDim, kThrusters>& layout, double dt,
                     std::uint64_t seed) {
  Rng rng(seed);
  int oracle_checks = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const double usage = rng.Uniform(1.01, 5.0);
    const auto w = RandomWrenchWithUsage(layout, usage, &rng);
    PwmCommand<kDim, kThrusters> pwm;
    AllocatePwm(layout, w, dt, &pwm);
    EXPECT_TRUE(pwm.saturated) << "trial " << trial;
    ExpectHonest(layout, pwm, dt);
    const double cosine = pwm.realised.dot(w) / (pwm.realised.norm() * w.norm());
    EXPECT_NEAR(cosine, 1.0, 1e-12) << "trial " << trial;
    EXPECT_NEAR(SetUsage(layout, pwm.realised), 1.0, 1e-9) << "trial " << trial;
    EXPECT_LE(MaxRelativeError(pwm.realised, w / usage, layout.wrench_limit), 1e-9);
    EXPECT_EQ(pwm.commanded, w);
    // The LP oracle confirms the boundary: just inside is feasible, just outside is not.
    if (trial % 50 == 0) {
      ++oracle_checks;
      EXPECT_TRUE(std::isinf(OracleMinFuelFraction(layout, w)));
      const auto just_inside = ((1.0 - 1e-7) * pwm.realised).eval();
      const auto just_outside = ((1.0 + 1e-7) * pwm.realised).eval();
      EXPECT_TRUE(std::isfinite(OracleMinFuelFraction(layout, just_inside)));
      EXPECT_TRUE(std::isinf(OracleMinFuelFraction(layout, just_outside)));
    }

    const auto inside = RandomWrenchWithUsage(layout, rng.Uniform(0.0, 0.999), &rng);
    AllocatePwm(layout, inside, dt, &pwm);
    EXPECT_FALSE(pwm.saturated) << "trial " << trial;
    EXPECT_LE(MaxRelativeError(pwm.realised, inside, layout.wrench_limit), 1e-12);
  }
  EXPECT_EQ(oracle_checks, 20);
}

TEST(PwmAllocationTest, TankerSaturationKeepsDirectionOnTheBoundary) {
  CheckSaturation(MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kExact)),
                  kTankerDt, 31);
  CheckSaturation(MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound)), kTankerDt,
                  32);
}

TEST(PwmAllocationTest, PlanarSaturationKeepsDirectionOnTheBoundary) {
  CheckSaturation(MakePlanarThrusterLayout(PlanarSpec(kMinOnTime, MinImpulsePolicy::kExact)),
                  kPlanarDt, 33);
  CheckSaturation(MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound)), kPlanarDt,
                  34);
}

// Fuel: the allocation's impulse equals the LP optimum, and no random witness on-time vector
// that produces the same wrench ever uses less.
template <int kDim, int kThrusters>
void CheckFuelOptimality(const ThrusterLayout<kDim, kThrusters>& layout, double dt,
                         int oracle_trials, std::uint64_t seed) {
  Rng rng(seed);
  const double f = layout.spec.max_thrust;
  for (int trial = 0; trial < 1000; ++trial) {
    typename ThrusterLayout<kDim, kThrusters>::OnTimes witness;
    for (int i = 0; i < kThrusters; ++i) {
      const double r = rng.Uniform();
      witness(i) = r < 0.5 ? 0.0 : (r < 0.6 ? dt : rng.Uniform(0.0, dt));
    }
    const auto w = (layout.influence * witness / dt).eval();
    PwmCommand<kDim, kThrusters> pwm;
    AllocatePwm(layout, w, dt, &pwm);
    EXPECT_FALSE(pwm.saturated);
    EXPECT_LE(MaxRelativeError(pwm.realised, w, layout.wrench_limit), 1e-12);
    EXPECT_LE(pwm.impulse, f * witness.sum() + 1e-12) << "trial " << trial;
    if (trial < oracle_trials) {
      const double oracle = f * dt * OracleMinFuelFraction(layout, w);
      EXPECT_NEAR(pwm.impulse, oracle, 1e-9 * (1.0 + oracle)) << "trial " << trial;
    }
  }
}

TEST(PwmAllocationTest, TankerAllocationIsFuelOptimal) {
  CheckFuelOptimality(MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound)),
                      kTankerDt, 40, 41);
}

TEST(PwmAllocationTest, PlanarAllocationIsFuelOptimal) {
  CheckFuelOptimality(MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound)),
                      kPlanarDt, 400, 42);
}

TEST(PwmAllocationTest, PlanarFuelOptimalNearTheBoundaryAndForPureAxes) {
  // Cases where the proportional torque split is infeasible or ties: the LP decides.
  const auto layout = MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound));
  const double s = std::sqrt(2.0);
  const double r = s * 0.15;  // torque of one thruster [N m]
  const Eigen::Vector3d cases[] = {
      {s, s, 0.5 * r},          // f1 = 2 (group 1 full), torque must go to group 2
      {s, s, -1.9 * r},         // f1 = 2, torque near its limit 2
      {0.9 * s, 0.9 * s, 1.5 * r},
      {0.0, 0.0, 3.0 * r},      // pure torque
      {0.3, -0.2, 0.0},         // pure force
      {2.0 * s, 0.0, 0.0},      // Fx limit
      {0.5 * s, -0.2 * s, 2.7 * r}};
  for (const Eigen::Vector3d& w : cases) {
    PwmCommand<3, 8> pwm;
    AllocatePwm(layout, w, kPlanarDt, &pwm);
    EXPECT_FALSE(pwm.saturated);
    EXPECT_LE(MaxRelativeError(pwm.realised, w, layout.wrench_limit), 1e-12);
    const double oracle = kPlanarDt * OracleMinFuelFraction(layout, w);
    EXPECT_NEAR(pwm.impulse, oracle, 1e-12) << w.transpose();
  }
}

TEST(PwmAllocationTest, TankerGroupFuelIsMaxOfForceAndTorqueShare) {
  // Per group the optimal total on-time is dt max(|F| / F, |M| / (d F)).
  const auto layout = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  Eigen::Matrix<double, 6, 1> w;
  w << 5.0, -12.0, 0.0, 1.0, 0.0, -4.0;  // (Fx, Mz) = (5, -4), (Fy, Mx) = (-12, 1)
  PwmCommand<6, 12> pwm;
  AllocatePwm(layout, w, kTankerDt, &pwm);
  const double expected = 10.0 * kTankerDt * (std::max(0.5, 0.8) + std::max(1.2, 0.2));
  EXPECT_NEAR(pwm.impulse, expected, 1e-12);
  EXPECT_LE(MaxRelativeError(pwm.realised, w, layout.wrench_limit), 1e-14);
}

TEST(PwmAllocationTest, LimitsAreTheLpMaximaAlongEachAxis) {
  // max w_k subject to the other components being zero, by the LP oracle.
  const auto tanker = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  for (int axis = 0; axis < 6; ++axis) {
    Eigen::Matrix<double, 5, 12> others;
    int row = 0;
    for (int k = 0; k < 6; ++k) {
      if (k != axis) others.row(row++) = tanker.influence.row(k);
    }
    const Eigen::Matrix<double, 12, 1> cost = -tanker.influence.row(axis).transpose();
    const double best = -SolveBoxLp<5, 12>(others, Eigen::Matrix<double, 5, 1>::Zero(), cost);
    EXPECT_NEAR(best, tanker.wrench_limit(axis), 1e-12) << "axis " << axis;
  }
  const auto planar = MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound));
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Matrix<double, 2, 8> others;
    int row = 0;
    for (int k = 0; k < 3; ++k) {
      if (k != axis) others.row(row++) = planar.influence.row(k);
    }
    const Eigen::Matrix<double, 8, 1> cost = -planar.influence.row(axis).transpose();
    const double best = -SolveBoxLp<2, 8>(others, Eigen::Vector2d::Zero(), cost);
    EXPECT_NEAR(best, planar.wrench_limit(axis), 1e-12) << "axis " << axis;
  }
}

TEST(PwmAllocationTest, WrenchFromActionClipsAndScales) {
  const auto layout = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  Eigen::Matrix<double, 6, 1> action;
  action << 2.0, -3.0, 0.5, -0.25, 1.0, 0.0;
  Eigen::Matrix<double, 6, 1> expected;
  expected << 20.0, -20.0, 10.0, -2.5, 10.0, 0.0;
  EXPECT_LE((WrenchFromAction(layout, action) - expected).cwiseAbs().maxCoeff(), 1e-14);
  const auto planar = MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound));
  const Eigen::Vector3d planar_wrench = WrenchFromAction(planar, Eigen::Vector3d(-7.0, 0.5, 1.0));
  EXPECT_NEAR(planar_wrench(0), -planar.wrench_limit(0), 1e-15);
  EXPECT_NEAR(planar_wrench(1), 0.5 * planar.wrench_limit(1), 1e-15);
  EXPECT_NEAR(planar_wrench(2), planar.wrench_limit(2), 1e-15);
}

// Windows: strictly increasing, covering [0, dt], within the capacity; returns the integral
// of the wrench over the step [N s; N m s].
template <int kDim, int kThrusters>
Eigen::Matrix<double, kDim, 1> IntegrateWindows(const ThrustWindows<kDim, kThrusters>& windows,
                                                double dt) {
  EXPECT_GE(windows.window_count, 1);
  EXPECT_LE(windows.window_count, (ThrustWindows<kDim, kThrusters>::kMaxWindows));
  EXPECT_EQ(windows.start[0], 0.0);
  EXPECT_EQ(windows.start[windows.window_count], dt);
  Eigen::Matrix<double, kDim, 1> integral = Eigen::Matrix<double, kDim, 1>::Zero();
  for (int k = 0; k < windows.window_count; ++k) {
    // Strictly increasing, and no sliver windows from rounding.
    EXPECT_GT(windows.start[k + 1] - windows.start[k], 1e-12 * dt) << "window " << k;
    integral += windows.wrench[k] * (windows.start[k + 1] - windows.start[k]);
  }
  return integral;
}

// Random on-times with repeats, zeros and full pulses, so that breakpoints coincide.
template <int kThrusters>
Eigen::Matrix<double, kThrusters, 1> RandomOnTimes(double dt, Rng* rng) {
  Eigen::Matrix<double, kThrusters, 1> t;
  for (int i = 0; i < kThrusters; ++i) {
    const double r = rng->Uniform();
    t(i) = r < 0.2 ? 0.0 : (r < 0.35 ? dt : (r < 0.5 && i > 0 ? t(i - 1) : rng->Uniform(0.0, dt)));
  }
  return t;
}

template <int kDim, int kThrusters>
void CheckWindows(const ThrusterLayout<kDim, kThrusters>& layout, double dt,
                  std::uint64_t seed) {
  using OnTimes = typename ThrusterLayout<kDim, kThrusters>::OnTimes;
  Rng rng(seed);
  const double scale = layout.influence.cwiseAbs().maxCoeff() * kThrusters * dt;
  for (int trial = 0; trial < 500; ++trial) {
    const OnTimes c1 = RandomOnTimes<kThrusters>(dt, &rng);
    const OnTimes c2 = RandomOnTimes<kThrusters>(dt, &rng);
    ThrustWindows<kDim, kThrusters> windows;

    // No delay: the step delivers exactly influence * on_time; `previous` is ignored.
    BuildThrustWindows(layout, c1, c2, dt, 0.0, &windows);
    EXPECT_LE((IntegrateWindows(windows, dt) - layout.influence * c1).cwiseAbs().maxCoeff(),
              1e-12 * scale);

    // Delay: two steps deliver both commands minus the tail of the second spilled to step 3.
    const double delay = rng.Uniform() < 0.2 ? 0.5 * dt : rng.Uniform(0.0, 0.5 * dt);
    BuildThrustWindows(layout, c1, OnTimes::Zero().eval(), dt, delay, &windows);
    const auto step1 = IntegrateWindows(windows, dt);
    BuildThrustWindows(layout, c2, c1, dt, delay, &windows);
    const auto step2 = IntegrateWindows(windows, dt);
    const OnTimes spill = (c2.array() + delay - dt).cwiseMax(0.0).matrix();
    EXPECT_LE((step1 + step2 - layout.influence * (c1 + c2 - spill)).cwiseAbs().maxCoeff(),
              1e-12 * scale)
        << "trial " << trial;
  }
}

TEST(PwmThrustWindowsTest, IntegralMatchesOnTimesWithAndWithoutDelay) {
  CheckWindows(MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound)), kTankerDt,
               51);
  CheckWindows(MakePlanarThrusterLayout(PlanarSpec(0.0, MinImpulsePolicy::kRound)), kPlanarDt,
               52);
}

TEST(PwmThrustWindowsTest, KnownSwitchingPattern) {
  // Thruster 0: previous 0.9 s with 0.2 s delay spills on [0, 0.1); current 0.5 s runs on
  // [0.2, 0.7). Thruster 5 runs the whole step (its pulse is cut at dt).
  const auto layout = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  Eigen::Matrix<double, 12, 1> current = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Matrix<double, 12, 1> previous = Eigen::Matrix<double, 12, 1>::Zero();
  current(0) = 0.5;
  previous(0) = 0.9;
  current(5) = 1.0;
  previous(5) = 1.0;
  ThrustWindows<6, 12> windows;
  BuildThrustWindows(layout, current, previous, 1.0, 0.2, &windows);
  ASSERT_EQ(windows.window_count, 4);
  const double expected_start[5] = {0.0, 0.1, 0.2, 0.7, 1.0};
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(windows.start[k], expected_start[k], 1e-15);
  const Eigen::Matrix<double, 6, 1> both = layout.influence.col(0) + layout.influence.col(5);
  const Eigen::Matrix<double, 6, 1> only5 = layout.influence.col(5);
  EXPECT_EQ(windows.wrench[0], both);
  EXPECT_EQ(windows.wrench[1], only5);
  EXPECT_EQ(windows.wrench[2], both);
  EXPECT_EQ(windows.wrench[3], only5);

  // Switch-offs a rounding error apart are one instant: a pulse of dt - delay ends with the
  // step, and 0.3 s and 0.3 s + 1e-15 s are merged.
  current.setZero();
  previous.setZero();
  current(1) = 0.8;
  current(2) = 0.3;
  current(3) = 0.3 + 1e-15;
  BuildThrustWindows(layout, current, previous, 1.0, 0.2, &windows);
  ASSERT_EQ(windows.window_count, 3);
  EXPECT_EQ(windows.start[3], 1.0);
  EXPECT_EQ(windows.wrench[0], (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_LE((windows.wrench[1] - layout.influence.col(1) - layout.influence.col(2) -
             layout.influence.col(3)).norm(), 1e-14);
  EXPECT_EQ(windows.wrench[2], layout.influence.col(1));

  // All off: one window of zero wrench.
  BuildThrustWindows(layout, Eigen::Matrix<double, 12, 1>::Zero().eval(),
                     Eigen::Matrix<double, 12, 1>::Zero().eval(), 1.0, 0.0, &windows);
  ASSERT_EQ(windows.window_count, 1);
  EXPECT_EQ(windows.wrench[0], (Eigen::Matrix<double, 6, 1>::Zero()));
}

TEST(PwmThrustWindowsTest, AllocatedPulsesThroughWindowsDeliverTheRealisedImpulse) {
  // End to end: allocation then windows reproduce realised * dt.
  const auto layout = MakePlanarThrusterLayout(PlanarSpec(kMinOnTime, MinImpulsePolicy::kExact));
  Rng rng(61);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d w = RandomFeasibleWrench(layout, &rng);
    PwmCommand<3, 8> pwm;
    AllocatePwm(layout, w, kPlanarDt, &pwm);
    ThrustWindows<3, 8> windows;
    BuildThrustWindows(layout, pwm.on_time, pwm.on_time, kPlanarDt, 0.0, &windows);
    const Eigen::Vector3d delivered = IntegrateWindows(windows, kPlanarDt);
    EXPECT_LE(MaxRelativeError(delivered / kPlanarDt, w, layout.wrench_limit), 1e-9);
  }
}

// The allocation over the healthy thrusters (AllocateTankerPwm).

// The normalised wrench of the reallocation's norm: forces over F, torques over arm F.
Eigen::Matrix<double, 6, 1> Normalised(const TankerThrusterLayout& layout, const Eigen::Matrix<double, 6, 1>& w) {
  Eigen::Matrix<double, 6, 1> n;
  n << w.head<3>() / layout.spec.max_thrust, w.tail<3>() / (layout.spec.arm * layout.spec.max_thrust);
  return n;
}

// Independent oracle of the closest reachable wrench: projected gradient descent on the
// on-fractions u in [0, 1]^12 (the excluded ones held at 0) of || N (B u - w) ||^2, a convex
// problem; returns the least distance it reaches.
double ClosestDistanceByProjectedGradient(const TankerThrusterLayout& layout, std::uint16_t excluded,
                                          const Eigen::Matrix<double, 6, 1>& w) {
  Eigen::Matrix<double, 6, 12> nb;
  for (int i = 0; i < 12; ++i) nb.col(i) = Normalised(layout, layout.influence.col(i));
  const Eigen::Matrix<double, 6, 1> target = Normalised(layout, w);
  const double step = 1.0 / (nb.transpose() * nb).diagonal().sum();  // 1 / trace >= 1 / L
  Eigen::Matrix<double, 12, 1> u = Eigen::Matrix<double, 12, 1>::Constant(0.5);
  for (int iteration = 0; iteration < 20000; ++iteration) {
    u -= step * 2.0 * nb.transpose() * (nb * u - target);
    u = u.cwiseMax(0.0).cwiseMin(1.0);
    for (int i = 0; i < 12; ++i) {
      if (excluded >> i & 1U) u(i) = 0.0;
    }
  }
  return (nb * u - target).norm();
}

TEST(HealthyAllocationTest, WithNoThrusterExcludedItIsTodaysAllocationBitForBit) {
  const auto layout = MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kRound));
  Rng rng(71);
  for (int trial = 0; trial < 500; ++trial) {
    const auto w = RandomWrenchWithUsage(layout, rng.Uniform(0.0, 2.0), &rng);
    PwmCommand<6, 12> today, healthy;
    AllocatePwm(layout, w, kTankerDt, &today);
    AllocateTankerPwm(layout, 0, w, kTankerDt, &healthy);
    EXPECT_EQ(today.on_time, healthy.on_time);
    EXPECT_EQ(today.realised, healthy.realised);
    EXPECT_EQ(today.saturated, healthy.saturated);
  }
}

TEST(HealthyAllocationTest, ReachesTheClosestWrenchOfTheHealthyThrustersWithTheLeastFuel) {
  const auto layout = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  Rng rng(72);
  for (int failed = 0; failed < 12; ++failed) {
    const std::uint16_t excluded = static_cast<std::uint16_t>(1U << failed);
    TankerThrusterLayout healthy_columns = layout;
    healthy_columns.influence.col(failed).setZero();
    for (int trial = 0; trial < 12; ++trial) {
      const auto w = RandomWrenchWithUsage(layout, rng.Uniform(0.1, 1.5), &rng);
      PwmCommand<6, 12> pwm;
      AllocateTankerPwm(layout, excluded, w, kTankerDt, &pwm);
      ExpectHonest(layout, pwm, kTankerDt);
      EXPECT_EQ(pwm.on_time(failed), 0.0) << "thruster " << failed;
      EXPECT_LE(MaxRelativeError(pwm.realised + pwm.unachieved, w, layout.wrench_limit), 1e-12);
      const double distance = Normalised(layout, pwm.unachieved).norm();
      const double oracle = ClosestDistanceByProjectedGradient(layout, excluded, w);
      EXPECT_LE(distance, oracle + 1e-9) << "thruster " << failed << " trial " << trial;
      EXPECT_NEAR(distance, oracle, 1e-6) << "thruster " << failed << " trial " << trial;
      EXPECT_EQ(pwm.saturated, distance > 0.0);
      const double least = layout.spec.max_thrust * kTankerDt * OracleMinFuelFraction(healthy_columns, pwm.realised);
      EXPECT_NEAR(pwm.impulse, least, 1e-9 * (1.0 + least)) << "thruster " << failed << " trial " << trial;
    }
  }
}

TEST(HealthyAllocationTest, AWrenchTheHealthyThrustersReachIsRealisedExactly) {
  // Thruster 0 (+x from +arm, torque -z) failed: a pure +x force needed it beside thruster 1
  // (+x, torque +z), so it is cut; a -x force (2 and 3), a pure +z torque (1 and 2), any y or z
  // wrench and +x with its +z side effect (1 alone) are still reached.
  const auto layout = MakeTankerThrusterLayout(TankerSpec(0.0, MinImpulsePolicy::kRound));
  const std::uint16_t excluded = 1U << 0;
  Eigen::Matrix<double, 6, 1> reachable[4];
  reachable[0] << -6.0, 0, 0, 0, 0, 0;
  reachable[1] << 0, 0, 0, 0, 0, 2.0;
  reachable[2] << 0, 7.0, -3.0, 1.0, -2.0, 0;
  reachable[3] << 4.0, 0, 0, 0, 0, 2.0;  // thruster 1 alone at 40 %: +x with +z torque
  for (const auto& w : reachable) {
    PwmCommand<6, 12> pwm;
    AllocateTankerPwm(layout, excluded, w, kTankerDt, &pwm);
    EXPECT_FALSE(pwm.saturated) << w.transpose();
    EXPECT_TRUE(pwm.unachieved.isZero(0.0)) << w.transpose();
    EXPECT_LE(MaxRelativeError(pwm.realised, w, layout.wrench_limit), 1e-14) << w.transpose();
  }
  Eigen::Matrix<double, 6, 1> pure_plus_x;
  pure_plus_x << 6.0, 0, 0, 0, 0, 0;
  PwmCommand<6, 12> pwm;
  AllocateTankerPwm(layout, excluded, pure_plus_x, kTankerDt, &pwm);
  EXPECT_TRUE(pwm.saturated);
  // The closest reachable: thruster 1 alone, a = 0.3 of (1, 1), i.e. 3 N of +x with +1.5 N m of z
  // torque (the half of the force the lost thruster would have given, and its torque).
  EXPECT_NEAR(pwm.realised(0), 3.0, 1e-12);
  EXPECT_NEAR(pwm.realised(5), 1.5, 1e-12);
  EXPECT_NEAR(pwm.unachieved(0), 3.0, 1e-12);
  EXPECT_NEAR(pwm.unachieved(5), -1.5, 1e-12);
}

TEST(HealthyAllocationTest, TheExactMinimumBitNeverFiresAnExcludedOpposite) {
  const auto layout = MakeTankerThrusterLayout(TankerSpec(kMinOnTime, MinImpulsePolicy::kExact));
  Rng rng(73);
  for (int failed = 0; failed < 12; ++failed) {
    for (int trial = 0; trial < 50; ++trial) {
      // Small commands, so that many pulses fall below the minimum bit.
      const auto w = RandomWrenchWithUsage(layout, rng.Uniform(0.0, 0.01), &rng);
      PwmCommand<6, 12> pwm;
      AllocateTankerPwm(layout, static_cast<std::uint16_t>(1U << failed), w, kTankerDt, &pwm);
      EXPECT_EQ(pwm.on_time(failed), 0.0) << "thruster " << failed;
      for (int i = 0; i < 12; ++i) {
        EXPECT_TRUE(pwm.on_time(i) == 0.0 || pwm.on_time(i) >= kMinOnTime - 1e-15);
      }
    }
  }
}

}  // namespace
}  // namespace sloshdock::dynamics
