// The fuel floor (docs/physics.md 5a) against closed forms of the double integrator (bang-coast-bang
// burns, the ZOH limit of long flights, separable axes, the shortest feasible flight), against
// Ipopt on random docking starts, against constructed feasible plans it must undercut, and
// for monotonicity in the flight time; then unreachable targets and bad input.
#include "sloshdock/mpc/docking/fuel_floor.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/orbit/orbit.h"
#include "sloshdock/mpc/docking/mpc_spec.h"

namespace sloshdock::mpc {
namespace {

double OrbitMeanMotion() {
  return dynamics::BuildOrbitModel(dynamics::OrbitSpec(), "orbit").mean_motion;
}

// A double-integrator (n = 0) rest-to-rest problem: displacement d [m] in flight_time [s].
FuelFloorProblem RestToRest(const Eigen::Vector3d& d, double mass, double flight_time) {
  FuelFloorProblem p;
  p.start.head<3>() = Eigen::Vector3d(5.0, -3.0, 2.0);
  p.target.head<3>() = p.start.head<3>() + d;
  p.mass = mass;
  p.mean_motion = 0.0;
  p.flight_time = flight_time;
  p.max_force = 20.0;
  p.step = 1.0;
  return p;
}

// Rolls `force` out from the problem's start: the terminal state.
Vector6 RollOut(const FuelFloorProblem& p, const std::vector<Eigen::Vector3d>& force) {
  const CwDiscrete model = DiscretizeCw(p.mean_motion, p.mass, p.step);
  Vector6 s = p.start;
  for (const Eigen::Vector3d& f : force) s = model.A * s + model.B * f;
  return s;
}

double Impulse(const std::vector<Eigen::Vector3d>& force, double step) {
  double impulse = 0.0;
  for (const Eigen::Vector3d& f : force) impulse += f.cwiseAbs().sum() * step;
  return impulse;
}

// The solved result's plan is feasible and costs the floor.
void ExpectPlanAttainsFloor(const FuelFloorProblem& p, const FuelFloorResult& r) {
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  ASSERT_EQ(static_cast<int>(r.force.size()), r.steps);
  for (const Eigen::Vector3d& f : r.force) {
    ASSERT_LE(f.cwiseAbs().maxCoeff(), p.max_force * (1.0 + 1e-12));
  }
  EXPECT_LE((RollOut(p, r.force) - p.target).cwiseAbs().maxCoeff(), 1e-8);
  const double tolerance = 1e-6 * std::max(r.impulse, p.max_force * p.step);
  EXPECT_NEAR(Impulse(r.force, p.step), r.impulse, tolerance);
  EXPECT_DOUBLE_EQ(Impulse(r.force, p.step), r.plan_impulse);
}

// ---------------------------------------------------------------------------------------------
// Closed forms (n = 0).

TEST(FuelFloor, ZeroMeanMotionDiscretisesTheDoubleIntegrator) {
  const double m = 400.0, dt = 1.0;
  const CwDiscrete d = DiscretizeCw(0.0, m, dt);
  Matrix6 A = Matrix6::Identity();
  A.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  Matrix63 B;
  B << 0.5 * dt * dt / m * Eigen::Matrix3d::Identity(), dt / m * Eigen::Matrix3d::Identity();
  EXPECT_LE((d.A - A).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((d.B - B).cwiseAbs().maxCoeff(), 1e-18);
}

// Rest to rest along one axis with |F| <= Fmax: bang-coast-bang, burns of t_b at both ends with
// (Fmax t_b / m)(T - t_b) = D, fuel 2 Fmax t_b. With t_b a whole number of steps the ZOH plan
// is exactly the continuous optimum (ZOH forces are a subset of all forces, and it attains it).
TEST(FuelFloor, BangCoastBangMatchesClosedForm) {
  const double m = 400.0, fmax = 20.0, burn = 10.0, T = 200.0;
  const double D = fmax / m * burn * (T - burn);  // 95 m
  const FuelFloorProblem p = RestToRest(Eigen::Vector3d(D, 0.0, 0.0), m, T);
  for (const FuelFloorSolver solver : {FuelFloorSolver::kRiccatiIpm, FuelFloorSolver::kIpopt}) {
    SCOPED_TRACE(ToString(solver));
    const FuelFloorResult r = ComputeFuelFloor(p, solver);
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    EXPECT_EQ(r.steps, 200);
    EXPECT_NEAR(r.impulse, 2.0 * fmax * burn, 1e-6 * 2.0 * fmax * burn);
    ExpectPlanAttainsFloor(p, r);
    // The burns: full thrust for t_b at each end along +R then -R, nothing in between.
    for (int k = 0; k < r.steps; ++k) {
      const double expected = k < burn ? fmax : k >= T - burn ? -fmax : 0.0;
      EXPECT_NEAR(r.force[k](0), expected, 1e-4) << "step " << k;
      EXPECT_NEAR(r.force[k].tail<2>().cwiseAbs().maxCoeff(), 0.0, 1e-4) << "step " << k;
    }
  }
}

// The shortest flights: rest to rest over D = 95 m at Fmax / m = 0.05 m/s^2. With N = 88 steps,
// burns of 38 s give 0.05 * 38 * 50 = 95 m (fuel 2 * 20 * 38 = 1520 N s); with N = 87 the ZOH
// reach is at most 0.05 * 43 * 44 = 94.6 m: unreachable, a status and no number.
TEST(FuelFloor, ShortestFlightsAreSolvedOrReportedUnreachable) {
  const FuelFloorProblem feasible = RestToRest(Eigen::Vector3d(0.0, 95.0, 0.0), 400.0, 88.0);
  FuelFloorProblem unreachable = feasible;
  unreachable.flight_time = 87.0;
  for (const FuelFloorSolver solver : {FuelFloorSolver::kRiccatiIpm, FuelFloorSolver::kIpopt}) {
    SCOPED_TRACE(ToString(solver));
    const FuelFloorResult ok = ComputeFuelFloor(feasible, solver);
    ASSERT_EQ(ok.status, QpStatus::kSolved) << ok.message;
    EXPECT_NEAR(ok.impulse, 1520.0, 1520.0 * 1e-6);
    ExpectPlanAttainsFloor(feasible, ok);

    const FuelFloorResult bad = ComputeFuelFloor(unreachable, solver);
    EXPECT_EQ(bad.status, QpStatus::kPrimalInfeasible) << bad.message;
    EXPECT_TRUE(std::isnan(bad.impulse));
    EXPECT_TRUE(std::isnan(bad.plan_impulse));
    EXPECT_TRUE(bad.force.empty());
    EXPECT_NE(bad.message.find("cannot be reached in 87 steps"), std::string::npos) << bad.message;
    EXPECT_GT(bad.terminal_error, 1e-3);  // the last iterate misses the target
  }
}

// Long flights, where the bound hardly binds: the ZOH optimum puts F' = m D / ((N - 1) dt^2) in
// the first and the last step (their lever arms differ by (N - 1) dt^2), fuel 2 m D / ((N - 1) dt).
// It lies above the continuous bang-coast-bang optimum, which lies above the impulsive limit
// 2 m D / T, and it approaches that limit from above as T grows.
TEST(FuelFloor, LongFlightsApproachTheImpulsiveLimitFromAbove) {
  const double m = 400.0, D = 10.0, fmax = 20.0;
  double previous_ratio = std::numeric_limits<double>::infinity();
  for (const double T : {500.0, 1000.0, 2000.0, 4000.0}) {
    SCOPED_TRACE(T);
    const FuelFloorProblem p = RestToRest(Eigen::Vector3d(0.0, 0.0, -D), m, T);
    const FuelFloorResult r = ComputeFuelFloor(p);
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    const double zoh = 2.0 * m * D / (T - 1.0);
    EXPECT_NEAR(r.impulse, zoh, 1e-6 * zoh);
    ExpectPlanAttainsFloor(p, r);
    // Continuous optimum: t_b from (fmax / m) t_b (T - t_b) = D.
    const double a = fmax / m;
    const double burn = 0.5 * (T - std::sqrt(T * T - 4.0 * D / a));
    EXPECT_GT(r.impulse, 2.0 * fmax * burn);
    EXPECT_GT(2.0 * fmax * burn, 2.0 * m * D / T);
    const double ratio = r.impulse / (2.0 * m * D / T);
    EXPECT_LT(ratio, previous_ratio);
    previous_ratio = ratio;
  }
  EXPECT_LT(previous_ratio, 1.0 + 1e-3);
}

// n = 0 separates by axis: three rest-to-rest bang-coast-bang problems at once (burns of 10,
// 20 and 5 s, one of them backwards), fuel 2 Fmax (10 + 20 + 5) s.
TEST(FuelFloor, AxesOfTheDoubleIntegratorAddUp) {
  const double m = 400.0, fmax = 20.0, T = 200.0, a = fmax / m;
  const Eigen::Vector3d burn(10.0, 20.0, 5.0);
  const Eigen::Vector3d d(a * burn(0) * (T - burn(0)), a * burn(1) * (T - burn(1)),
                          -a * burn(2) * (T - burn(2)));
  const FuelFloorProblem p = RestToRest(d, m, T);
  const FuelFloorResult r = ComputeFuelFloor(p);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_NEAR(r.impulse, 2.0 * fmax * burn.sum(), 1e-6 * 2.0 * fmax * burn.sum());
  ExpectPlanAttainsFloor(p, r);
}

// ---------------------------------------------------------------------------------------------
// Against Ipopt on the docking scenario's random starts.

TEST(FuelFloor, RiccatiIpmMatchesIpoptOnRandomDockingStarts) {
  const dynamics::DockingScenarioSpec scenario;
  const double n = OrbitMeanMotion();
  Rng rng(20240611);
  double worst = 0.0, ipm_time = 0.0, ipopt_time = 0.0;
  for (int i = 0; i < 100; ++i) {
    const dynamics::TankerState state = dynamics::SampleDockingInitialState(scenario, n, &rng);
    Vector6 start;
    start << state.r_rsw, state.v_rsw;
    const double mass = rng.Uniform(297.0, 674.0);
    const double flight_time = rng.Uniform(150.0, 300.0);
    const FuelFloorProblem p =
        DockingFuelFloorProblem(scenario, start, mass, n, flight_time, MpcSpec().contact_speed);
    SCOPED_TRACE(i);
    const FuelFloorResult ipm = ComputeFuelFloor(p, FuelFloorSolver::kRiccatiIpm);
    const FuelFloorResult ipopt = ComputeFuelFloor(p, FuelFloorSolver::kIpopt);
    ASSERT_EQ(ipm.status, QpStatus::kSolved) << ipm.message;
    ASSERT_EQ(ipopt.status, QpStatus::kSolved) << ipopt.message;
    const double relative = std::abs(ipm.impulse - ipopt.impulse) / ipopt.impulse;
    EXPECT_LE(relative, 1e-6) << ipm.impulse << " vs " << ipopt.impulse;
    EXPECT_LE(std::abs(ipm.plan_impulse - ipopt.plan_impulse), 1e-6 * ipopt.impulse);
    worst = std::max(worst, relative);
    ipm_time += ipm.solve_time_s;
    ipopt_time += ipopt.solve_time_s;
  }
  std::printf("[ fuel floor ] 100 starts, 150-300 s: largest relative difference %.2g; "
              "Riccati IPM %.3f s, Ipopt %.3f s in all\n", worst, ipm_time, ipopt_time);
}

// ---------------------------------------------------------------------------------------------
// A lower bound, falling with the flight time.

// Feasible plans built by hand on CW cost at least the floor: constant forces over the first
// and last K steps solving the 6 x 6 terminal condition (the smallest K within the box), and
// the minimum-energy plan u_k = G_k' W^-1 (s_f - A^N s_0) (G_k = A^{N-1-k} B, W the Gramian).
TEST(FuelFloor, FeasiblePlansCostAtLeastTheFloor) {
  const dynamics::DockingScenarioSpec scenario;
  const double n = OrbitMeanMotion();
  Rng rng(77);
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    const dynamics::TankerState state = dynamics::SampleDockingInitialState(scenario, n, &rng);
    Vector6 start;
    start << state.r_rsw, state.v_rsw;
    const double mass = rng.Uniform(297.0, 674.0);
    const double flight_time = rng.Uniform(600.0, 1500.0);
    const FuelFloorProblem p = DockingFuelFloorProblem(scenario, start, mass, n, flight_time, 0.01);
    const FuelFloorResult r = ComputeFuelFloor(p);
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    ExpectPlanAttainsFloor(p, r);
    const int N = r.steps;
    const CwDiscrete model = DiscretizeCw(p.mean_motion, p.mass, p.step);
    // G_k = A^{N-1-k} B and the miss of the unforced flight.
    std::vector<Matrix63> G(N);
    Matrix6 power = Matrix6::Identity();
    for (int k = N - 1; k >= 0; --k) {
      G[k] = power * model.B;
      power = model.A * power;
    }
    const Vector6 miss = p.target - power * p.start;

    // Two burn windows.
    bool built = false;
    for (int K = 1; K <= N / 2 && !built; ++K) {
      Matrix6 M = Matrix6::Zero();
      for (int k = 0; k < K; ++k) {
        M.leftCols<3>() += G[k];
        M.rightCols<3>() += G[N - 1 - k];
      }
      const Vector6 u = M.fullPivLu().solve(miss);
      if (u.cwiseAbs().maxCoeff() > p.max_force) continue;
      std::vector<Eigen::Vector3d> plan(N, Eigen::Vector3d::Zero());
      for (int k = 0; k < K; ++k) {
        plan[k] = u.head<3>();
        plan[N - 1 - k] = u.tail<3>();
      }
      ASSERT_LE((RollOut(p, plan) - p.target).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_GE(Impulse(plan, p.step), r.impulse);
      built = true;
    }
    EXPECT_TRUE(built);

    // Minimum energy.
    Matrix6 W = Matrix6::Zero();
    for (const Matrix63& g : G) W += g * g.transpose();
    const Vector6 lambda = W.ldlt().solve(miss);
    std::vector<Eigen::Vector3d> plan(N);
    for (int k = 0; k < N; ++k) plan[k] = G[k].transpose() * lambda;
    ASSERT_LE((RollOut(p, plan) - p.target).cwiseAbs().maxCoeff(), 1e-8);
    double largest = 0.0;
    for (const Eigen::Vector3d& f : plan) largest = std::max(largest, f.cwiseAbs().maxCoeff());
    ASSERT_LE(largest, p.max_force);
    EXPECT_GT(Impulse(plan, p.step), 1.01 * r.impulse);  // smooth thrust is far from fuel-optimal
  }
}

// From rest on V-bar (an equilibrium of CW) to rest at the docked position (another), waiting
// first is free: a longer flight can never cost more. Up to N = 10000 steps.
TEST(FuelFloor, FloorFallsAsTheFlightTimeGrows) {
  const double n = OrbitMeanMotion();
  FuelFloorProblem p;
  p.start.head<3>() = Eigen::Vector3d(0.0, -91.0, 0.0);
  p.target.head<3>() = dynamics::DockedPosition(dynamics::DockingScenarioSpec());
  p.mass = 486.0;
  p.mean_motion = n;
  double previous = std::numeric_limits<double>::infinity(), first = 0.0;
  for (const double T : {300.0, 600.0, 1200.0, 2400.0, 10000.0}) {
    SCOPED_TRACE(T);
    p.flight_time = T;
    const FuelFloorResult r = ComputeFuelFloor(p);
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    ExpectPlanAttainsFloor(p, r);
    EXPECT_LE(r.impulse, previous * (1.0 + 1e-6));
    if (T == 300.0) first = r.impulse;
    previous = r.impulse;
    std::printf("[ fuel floor ] V-bar hop 88.5 m, 486 kg, T = %5.0f s: %.4f N s "
                "(%d iterations, %.3f s)\n", T, r.impulse, r.iterations, r.solve_time_s);
  }
  EXPECT_LT(previous, 0.5 * first);
}

// ---------------------------------------------------------------------------------------------
// Unreachable targets, bad input, the docking problem.

TEST(FuelFloor, TooShortDockingFlightIsAStatus) {
  const dynamics::DockingScenarioSpec scenario;
  Vector6 start;
  start << 30.0, -91.0, -5.0, 0.0, 0.0, 0.0;
  const FuelFloorProblem p =
      DockingFuelFloorProblem(scenario, start, 674.0, OrbitMeanMotion(), 60.0, 0.01);
  for (const FuelFloorSolver solver : {FuelFloorSolver::kRiccatiIpm, FuelFloorSolver::kIpopt}) {
    SCOPED_TRACE(ToString(solver));
    const FuelFloorResult r = ComputeFuelFloor(p, solver);
    EXPECT_EQ(r.status, QpStatus::kPrimalInfeasible) << r.message;
    EXPECT_TRUE(std::isnan(r.impulse));
    EXPECT_FALSE(r.message.empty());
  }
}

// Expects InputError from ComputeFuelFloor whose message names `field`.
void ExpectInputError(const FuelFloorProblem& p, const std::string& field) {
  try {
    ComputeFuelFloor(p);
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
  }
}

TEST(FuelFloor, BadInputThrowsInputErrorNamingTheField) {
  const FuelFloorProblem good = RestToRest(Eigen::Vector3d(10.0, 0.0, 0.0), 400.0, 200.0);
  ASSERT_EQ(ComputeFuelFloor(good).status, QpStatus::kSolved);
  FuelFloorProblem p = good;
  p.start(2) = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(p, "fuel_floor.start[2]");
  p = good;
  p.target(4) = std::numeric_limits<double>::infinity();
  ExpectInputError(p, "fuel_floor.target[4]");
  p = good;
  p.mass = 0.0;
  ExpectInputError(p, "fuel_floor.mass");
  p = good;
  p.mean_motion = -1e-3;
  ExpectInputError(p, "fuel_floor.mean_motion");
  p = good;
  p.flight_time = 0.0;
  ExpectInputError(p, "fuel_floor.flight_time");
  p = good;
  p.flight_time = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(p, "fuel_floor.flight_time");
  p = good;
  p.max_force = -20.0;
  ExpectInputError(p, "fuel_floor.max_force");
  p = good;
  p.step = 0.0;
  ExpectInputError(p, "fuel_floor.step");
  // More than kMaxFuelFloorSteps steps.
  p = good;
  p.flight_time = 2.0e5;
  ExpectInputError(p, "fuel_floor.flight_time");
  p.step = 2.0;  // 1e5 steps: allowed
  EXPECT_NO_THROW(ValidateFuelFloorProblem(p));
  EXPECT_THROW(DockingFuelFloorProblem(dynamics::DockingScenarioSpec(), good.start, 400.0, 0.0,
                                       100.0, std::numeric_limits<double>::quiet_NaN()),
               InputError);
}

TEST(FuelFloor, DockingProblemAimsAtTheDockedStateClosingAtContactSpeed) {
  dynamics::DockingScenarioSpec scenario;
  scenario.target_port = Eigen::Vector3d(0.2, -2.0, 0.1);
  const Vector6 start = (Vector6() << 1, -50, 2, 0.01, 0.02, 0.03).finished();
  const FuelFloorProblem p = DockingFuelFloorProblem(scenario, start, 486.0, 1.1e-3, 987.2, 0.01);
  EXPECT_EQ(p.start, start);
  // The chaser port (1 m ahead of the dry CoM along body +x = +S when docked) on the target port.
  EXPECT_LE((p.target.head<3>() - Eigen::Vector3d(0.2, -3.0, 0.1)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(p.target.tail<3>(), Eigen::Vector3d(0.0, 0.01, 0.0));
  EXPECT_EQ(p.mass, 486.0);
  EXPECT_EQ(p.mean_motion, 1.1e-3);
  EXPECT_EQ(p.max_force, 20.0);
  EXPECT_EQ(p.step, 1.0);
  // Whole steps covering the flight: 987.2 s -> 988 steps; a rounding excess is not a step.
  EXPECT_EQ(FuelFloorSteps(p), 988);
  FuelFloorProblem q = p;
  q.flight_time = 987.0 * (1.0 + 1e-15);
  EXPECT_EQ(FuelFloorSteps(q), 987);
  q.flight_time = 0.25;
  EXPECT_EQ(FuelFloorSteps(q), 1);
}

}  // namespace
}  // namespace sloshdock::mpc
