// Passive safety (docs/physics.md 5b): the verdict of DriftStaysClear on drifts whose closest
// approach the CW closed form gives (V-bar equilibria, the radial-impulse ellipse, the secular
// drift below V-bar, an out-of-plane oscillation grazing the sphere), and against an RK4
// integration of the CW equations over one orbit.
#include "sloshdock/dynamics/docking/passive_safety.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/orbit/orbit.h"
#include "sloshdock/dynamics/rk4.h"

namespace sloshdock::dynamics {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr double kRadius = 10.0;  // the keep-out sphere [m]

OrbitModel CwOrbit() { return BuildOrbitModel(OrbitSpec(), "orbit"); }

PassiveSafetyCheck OneOrbitCheck() {
  const double n = CwOrbit().mean_motion;
  return BuildPassiveSafetyCheck(n, kRadius, OrbitPeriod(n));
}

// RK4 of the CW equations (orbit.h) over [0, duration] in steps of dt; calls visit(t, state)
// at every step's end.
template <typename Visit>
void IntegrateCw(const Vector6d& start, double duration, double dt, Visit&& visit) {
  const OrbitModel orbit = CwOrbit();
  Vector6d s = start;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 1; k <= steps; ++k) {
    Rk4Step(&s, dt, [&](const Vector6d& x, Vector6d* dx) {
      dx->head<3>() = x.tail<3>();
      dx->tail<3>() = RelativeGravityAcceleration(orbit, x.head<3>(), x.tail<3>());
    });
    visit(k * dt, s);
  }
}

TEST(PassiveSafety, OneOrbitAt600KmIs5801Seconds) {
  EXPECT_NEAR(OrbitPeriod(CwOrbit().mean_motion), 5801.0, 1.0);
  EXPECT_TRUE(std::isinf(OrbitPeriod(0.0)));
}

TEST(PassiveSafety, VBarPointsAtRestOutsideTheSphereAreSafe) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  for (double y : {-100.0, -20.0, -10.01, 10.01, 50.0}) {
    EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(0.0, y, 0.0), Eigen::Vector3d::Zero())) << y;
  }
}

TEST(PassiveSafety, StatesInsideTheSphereAreUnsafe) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  // At rest on V-bar (an equilibrium, but inside), and on the corridor's axis at 5 m.
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(0.0, -9.99, 0.0), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(0.0, -5.0, 0.0), Eigen::Vector3d(0.0, -0.01, 0.0)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(0.0, -50.0, nan), Eigen::Vector3d::Zero()));
}

// From rest on V-bar at y0, a radial velocity vx drifts on the ellipse x = (vx/n) sin nt,
// y = y0 - 2 (vx/n) (1 - cos nt): half an orbit later it is 4 vx / n further along-track, on
// V-bar again. With vx = 5 n (y0 = -20 m, 5.4 mm/s) toward Earth it arrives at the target.
TEST(PassiveSafety, RadialVelocityOnVBarDriftsIntoTheTargetOrAway) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  const double n = check.mean_motion;
  const Eigen::Vector3d start(0.0, -20.0, 0.0);
  EXPECT_FALSE(DriftStaysClear(check, start, Eigen::Vector3d(-5.0 * n, 0.0, 0.0)));
  // Slightly more than half of it (2.6 n) ends 9.6 m behind, inside; a third ends 13.3 m away.
  EXPECT_FALSE(DriftStaysClear(check, start, Eigen::Vector3d(-2.6 * n, 0.0, 0.0)));
  EXPECT_TRUE(DriftStaysClear(check, start, Eigen::Vector3d(-(5.0 / 3.0) * n, 0.0, 0.0)));
  // Away from Earth the ellipse runs backward: 20 m is its closest point.
  EXPECT_TRUE(DriftStaysClear(check, start, Eigen::Vector3d(5.0 * n, 0.0, 0.0)));
}

// At rest 1 m below V-bar, the CW secular drift carries a point forward at 6 n |x0| on average
// (x = x0 (4 - 3 cos nt), y = y0 - 6 x0 (nt - sin nt)): from 20 m behind it passes the target
// within the first orbit, about 7 m below it. From 1 m above it drifts backward, away.
TEST(PassiveSafety, SecularDriftBelowVBarReachesTheTarget) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(-1.0, -20.0, 0.0), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(1.0, -20.0, 0.0), Eigen::Vector3d::Zero()));
  // Ahead of the target the same drift goes the other way round.
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(1.0, 20.0, 0.0), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(-1.0, 20.0, 0.0), Eigen::Vector3d::Zero()));
  // Far enough behind, the first orbit's drift (12 pi |x0|, 37.7 m) falls short of the sphere.
  EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(-1.0, -60.0, 0.0), Eigen::Vector3d::Zero()));
}

// On V-bar at y0 with an out-of-plane oscillation z = z0 cos nt, the distance is
// sqrt(y0^2 + z^2): its minimum |y0| is reached for an instant twice an orbit, when z crosses
// zero at n z0 (54 mm/s for z0 = 50 m). A pass 20 um inside the sphere lasts 0.7 s.
TEST(PassiveSafety, GrazingOutOfPlanePassIsDecidedOnTheRightSide) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  for (double z0 : {50.0, 3.0}) {
    for (double miss : {20e-6, 1e-3, 0.1}) {
      EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(0.0, -(kRadius + miss), z0), Eigen::Vector3d::Zero()))
          << "z0 " << z0 << " miss " << miss;
      EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(0.0, -(kRadius - miss), z0), Eigen::Vector3d::Zero()))
          << "z0 " << z0 << " miss " << miss;
    }
  }
}

// The check's sampling transition, applied step after step, is the CW drift: it matches RK4 of
// the CW equations at a quarter, a half and a whole orbit.
TEST(PassiveSafety, SampledDriftMatchesRk4OfTheCwEquations) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  Vector6d start;
  start << 12.0, -45.0, 3.0, 0.02, -0.01, 0.005;
  const double step = check.duration[0];
  std::vector<Vector6d> sampled(check.steps + 1);
  sampled[0] = start;
  for (int k = 1; k <= check.steps; ++k) sampled[k] = check.transition[0] * sampled[k - 1];
  int compared = 0;
  IntegrateCw(start, check.horizon, step / 40.0, [&](double t, const Vector6d& s) {
    const long k = std::lround(t / step);
    if (std::fabs(t - k * step) > 1e-6) return;
    if (k != check.steps / 4 && k != check.steps / 2 && k != check.steps) return;
    EXPECT_LT((s.head<3>() - sampled[k].head<3>()).norm(), 1e-8 * (1.0 + s.head<3>().norm())) << "t " << t;
    EXPECT_LT((s.tail<3>() - sampled[k].tail<3>()).norm(), 1e-10) << "t " << t;
    ++compared;
  });
  EXPECT_EQ(compared, 3);
}

// Random states of the approach (within 10 m of V-bar radially, 5 m out of plane and 60 m
// along-track; speeds up to 0.1 m/s per axis, half of them closing on the target): the verdict
// agrees with the closest approach of an RK4 integration in 0.5 s steps wherever that is more
// than 5 cm from the radius (the most a 0.2 m/s drift can dip between two samples).
TEST(PassiveSafety, VerdictMatchesTheClosestApproachOfAnRk4Drift) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  Rng rng(20260);
  int safe = 0, unsafe = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Vector6d start;
    start << rng.Uniform(-10.0, 10.0), rng.Uniform(-60.0, 60.0), rng.Uniform(-5.0, 5.0),
        rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1);
    // Every fourth state slow, as a hold would be; every other one aimed at the target, as an
    // approach is (most of those drifts pass near it, on either side of the radius).
    if (trial % 4 == 0) start.tail<3>() *= 0.05;
    if (trial % 2 == 1) {
      start.tail<3>() = -rng.Uniform(0.02, 0.1) * start.head<3>().normalized() + 0.05 * start.tail<3>();
    }
    double closest = start.head<3>().norm();
    IntegrateCw(start, check.horizon, 0.5,
                [&](double, const Vector6d& s) { closest = std::min(closest, s.head<3>().norm()); });
    if (std::fabs(closest - kRadius) < 0.05) continue;
    const bool clear = DriftStaysClear(check, start.head<3>(), start.tail<3>());
    EXPECT_EQ(clear, closest > kRadius) << "trial " << trial << ", RK4 closest approach " << closest << " m";
    ++(clear ? safe : unsafe);
  }
  EXPECT_GT(safe, 20);
  EXPECT_GT(unsafe, 20);
}

// With n = 0 (the inertial orbit model) the drift is a straight line and the closed form over
// an infinite horizon applies: a line passing 10.001 m from the origin is clear, 9.999 m not.
TEST(PassiveSafety, StraightLineDriftWithoutOrbit) {
  const PassiveSafetyCheck check = BuildPassiveSafetyCheck(0.0, kRadius, OrbitPeriod(0.0));
  EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(10.001, -500.0, 0.0), Eigen::Vector3d(0.0, 0.1, 0.0)));
  EXPECT_FALSE(DriftStaysClear(check, Eigen::Vector3d(9.999, -500.0, 0.0), Eigen::Vector3d(0.0, 0.1, 0.0)));
  // Moving away, the start is the closest point.
  EXPECT_TRUE(DriftStaysClear(check, Eigen::Vector3d(0.0, -10.5, 0.0), Eigen::Vector3d(0.0, -0.1, 0.0)));
}

TEST(PassiveSafety, BadSettingsNameTheField) {
  const double n = CwOrbit().mean_motion;
  EXPECT_THROW(BuildPassiveSafetyCheck(n, 0.0, 5801.0), InputError);
  EXPECT_THROW(BuildPassiveSafetyCheck(-n, kRadius, 5801.0), InputError);
  try {
    BuildPassiveSafetyCheck(n, kRadius, std::numeric_limits<double>::infinity());
    ADD_FAILURE() << "an infinite horizon with an orbit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("passive safety horizon"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sloshdock::dynamics
