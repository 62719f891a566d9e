// The replay's motion and pendulum against the coupled simulator, and the calibration's fit on
// data with a known answer (no OpenFOAM needed).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "sloshdock/cfd/driven_pendulum.h"
#include "sloshdock/cfd/openfoam_case.h"
#include "sloshdock/cfd/slosh_calibration.h"
#include "sloshdock/cfd/slosh_loads_comparison.h"
#include "sloshdock/cfd/tank_motion.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::cfd {
namespace {

constexpr double kDegree = M_PI / 180.0;

// A coupled-simulator episode recorded as a replay history, with the logged mean slosh force
// (-m1 a1, over each step) of each step.
struct RecordedEpisode {
  ReplayHistory history;
  dynamics::TankerModel model;
  Eigen::Vector3d initial_relative_rate = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> end_slosh_force;  // -m1 a1 at each step's end [N, body]
};

ReplayRow RowOf(const dynamics::TankerState& s) {
  ReplayRow row;
  row.time = s.time;
  row.r_rsw = s.r_rsw;
  row.v_rsw = s.v_rsw;
  row.q_rsw_body = s.q_rsw_body;
  row.w_body = s.w_body;
  row.pendulum_direction_body = s.pendulum_direction_body;
  return row;
}

// Forces up to `force` [N] per axis and torques up to `torque` [N m]; with min_x > 0, a
// forward thrust of min_x to `force` [N] with a tenth of it sideways.
RecordedEpisode Record(dynamics::OrbitModelKind orbit, double fill, int steps, double control_step, std::uint64_t seed,
                       double force, double torque, double min_x = -1e9) {
  RecordedEpisode e;
  dynamics::TankerSpec& spec = e.history.tanker;
  spec.orbit.model = orbit;
  spec.slosh.fill = fill;
  spec.actuation = dynamics::ActuationKind::kIdeal;
  spec.integrator.control_step = control_step;
  spec.integrator.max_substep = 0.02;
  e.model = dynamics::BuildTankerModel(spec);
  e.history.control_step = control_step;

  dynamics::TankerState s;
  s.r_rsw = Eigen::Vector3d(5.0, -60.0, 1.0);
  s.v_rsw = Eigen::Vector3d(0.01, 0.02, 0.0);
  s.q_rsw_body = Eigen::Quaterniond(Eigen::AngleAxisd(100.0 * kDegree, Eigen::Vector3d(0.1, 0.05, 1.0).normalized()));
  s.w_body = Eigen::Vector3d(0.2, -0.3, 0.4) * kDegree;
  s.pendulum_direction_body = Eigen::Vector3d(-std::cos(20 * kDegree), std::sin(20 * kDegree), 0.0);
  s.pendulum_rate_body = s.w_body + Eigen::Vector3d(0.0, 0.0, 1.0) * kDegree;
  s.pendulum_rate_body -= s.pendulum_direction_body * s.pendulum_direction_body.dot(s.pendulum_rate_body);
  e.initial_relative_rate = s.pendulum_rate_body - s.w_body;
  e.history.rows.push_back(RowOf(s));

  // Piecewise-constant random wrenches, held for 2-8 s.
  Rng rng(seed);
  dynamics::TankerWrench wrench = dynamics::TankerWrench::Zero();
  double hold_until = 0.0;
  dynamics::TankerStepOutput out;
  for (int k = 0; k < steps; ++k) {
    if (s.time >= hold_until) {
      wrench(0) = rng.Uniform(std::max(-force, min_x), force);
      for (int a = 1; a < 3; ++a) wrench(a) = rng.Uniform(-force, force) * (min_x > 0.0 ? 0.1 : 1.0);
      for (int a = 3; a < 6; ++a) wrench(a) = rng.Uniform(-torque, torque);
      hold_until = s.time + rng.Uniform(2.0, 8.0);
    }
    dynamics::StepTanker(e.model, wrench, &s, &out);
    ReplayRow row = RowOf(s);
    row.slosh_force_body = out.slosh_mean.force_body;
    row.slosh_torque_body = out.slosh_mean.torque_body;
    e.history.rows.push_back(row);
    e.end_slosh_force.push_back(out.slosh_end.force_body);
  }
  return e;
}

TEST(TankMotion, XyzAnglesInvertOpenFoamsRotationOrder) {
  const Eigen::Vector3d angles(0.3, -0.4, 2.9);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  EXPECT_LT((XyzAngles(r, Eigen::Vector3d::Zero()) - angles).norm(), 1e-12);
  // Continuity: the branch near the previous angles, past +-pi.
  const Eigen::Vector3d near = XyzAngles(r, Eigen::Vector3d(0.3, -0.4, 2.9 - 2.0 * M_PI));
  EXPECT_NEAR(near.z(), 2.9 - 2.0 * M_PI, 1e-12);
  EXPECT_LT((RotationExp(RotationLog(r)) - r).norm(), 1e-12);
}

// The motion's specific acceleration, turned from body axes into the CFD frame and integrated
// over a step, is the tank centre's recorded velocity change (inertial orbit model: RSW is then
// inertial and nothing is gravity), and its rotation between rows is the recorded one.
TEST(TankMotion, AccelerationIntegratesToTheRecordedVelocityChange) {
  const RecordedEpisode e = Record(dynamics::OrbitModelKind::kInertial, 0.5, 60, 1.0, 3, 20.0, 2.0);
  const TankMotion motion(e.history, e.model, 0, 60);
  const Eigen::Vector3d& b = e.model.tank_offset;
  const Eigen::Matrix3d c0 = e.history.rows[0].q_rsw_body.toRotationMatrix();
  auto tank_velocity = [&](const ReplayRow& row) {
    return Eigen::Vector3d(c0.transpose() * (row.v_rsw + row.q_rsw_body.toRotationMatrix() * row.w_body.cross(b)));
  };
  for (int k = 0; k < 60; ++k) {
    const ReplayRow& r0 = e.history.rows[k];
    const ReplayRow& r1 = e.history.rows[k + 1];
    Eigen::Vector3d integral = Eigen::Vector3d::Zero();
    constexpr int kPoints = 200;
    for (int i = 0; i < kPoints; ++i) {
      const TankKinematics kin = motion.At(r0.time + (i + 0.5) * (r1.time - r0.time) / kPoints);
      integral += kin.body_to_cfd * kin.accel_body * (r1.time - r0.time) / kPoints;
    }
    EXPECT_LT((integral - (tank_velocity(r1) - tank_velocity(r0))).norm(), 1e-9) << "step " << k;
    const Eigen::Matrix3d recorded = c0.transpose() * r1.q_rsw_body.toRotationMatrix();
    EXPECT_LT((motion.At(r1.time).body_to_cfd - recorded).norm(), 1e-12) << "step " << k;
  }
}

// The one-way pendulum on the replayed motion reproduces the coupled simulator's slosh force
// (-m1 a1 at each step's end) on the same episode: the replay feeds the liquid what the
// simulator's liquid felt. Random thrust of 5-20 N forward and up to 2 N sideways: a thrust
// that reverses flips the pendulum through its inverted position, where motions diverge
// exponentially (the replay's 1e-6 m/s^2 interpolation error grows to O(1) in a minute), so the
// check keeps the liquid on one side.
TEST(DrivenPendulum, ReproducesTheCoupledSimulatorsSloshForce) {
  for (const auto orbit : {dynamics::OrbitModelKind::kInertial, dynamics::OrbitModelKind::kClohessyWiltshire}) {
    const double step = 0.2;
    const int steps = 300;
    const RecordedEpisode e = Record(orbit, 0.5, steps, step, 11, 20.0, 0.05, 5.0);
    const TankMotion motion(e.history, e.model, 0, steps);
    const PendulumParameters params = PendulumParametersOf(e.model);
    // Just before each row: the step's end, before the next step's wrench.
    std::vector<double> times;
    for (int k = 1; k <= steps; ++k) times.push_back(e.history.rows[k].time - 1e-9);
    const std::vector<LiquidLoads> replay = ReplayPendulum(
        motion, params, e.history.rows[0].pendulum_direction_body, e.initial_relative_rate, times, 0.01);
    double error = 0.0, scale = 0.0;
    for (int k = 0; k < steps; ++k) {
      // -m1 a1 = force + m0 a_c.
      const Eigen::Vector3d slosh = replay[k].force + (params.liquid_mass - params.slosh_mass) * replay[k].accel;
      error += (slosh - e.end_slosh_force[k]).squaredNorm();
      scale += e.end_slosh_force[k].squaredNorm();
    }
    EXPECT_LT(std::sqrt(error / scale), 0.01) << "orbit " << dynamics::ToString(orbit);
  }
}

// Model data in place of CFD for the fit tests: a recorded episode replayed by a pendulum of
// known parameters, and the fit's start (the reference table's 50 % values).
struct KnownFitCase {
  RecordedEpisode episode;
  std::unique_ptr<TankMotion> motion;
  PendulumTank tank;
  CalibrationReplay replay;
  PendulumFit start;

  KnownFitCase(RecordedEpisode e, int steps, double fraction, double length, double zeta, double exponent,
               double quadratic)
      : episode(std::move(e)) {
    motion = std::make_unique<TankMotion>(episode.history, episode.model, 0, steps);
    tank = PendulumTank{episode.model.slosh.liquid_mass, 0.5, episode.model.slosh.reference_acceleration,
                        episode.model.tank_offset};
    const std::vector<double> times = SampleTimes(0.0, steps, 1.0);
    const Eigen::Vector3d u0 = episode.history.rows[0].pendulum_direction_body;
    replay = CalibrationReplay{motion.get(), u0, times, {}, 1.0};
    replay.cfd = PendulumWindowMeans(*motion, ToPendulumParameters(tank, fraction, length, zeta, exponent, quadratic),
                                     u0, Eigen::Vector3d::Zero(), times, 1.0);
    start.slosh_mass_fraction = 0.58;
    start.length_over_radius = 0.641;
    start.damping_ratio = 0.01;
  }
  PendulumFit Fit(const PendulumFitForm& form = {}) const { return FitPendulum({replay}, tank, start, form); }
};

// The fit recovers the parameters that made the data, from the reference table's start values.
TEST(SloshCalibration, RecoversKnownPendulumParameters) {
  const KnownFitCase c(Record(dynamics::OrbitModelKind::kInertial, 0.5, 150, 1.0, 5, 6.0, 0.05), 150, 0.45, 0.52,
                       0.04, 0.0, 0.0);
  const PendulumFit fit = c.Fit();
  EXPECT_NEAR(fit.slosh_mass_fraction, 0.45, 1e-3);
  EXPECT_NEAR(fit.length_over_radius, 0.52, 1e-3);
  EXPECT_NEAR(fit.damping_ratio, 0.04, 1e-3);
  EXPECT_LT(fit.force_rms_error, 1e-3 * PendulumForceRmsError({c.replay}, c.tank, c.start));
}

// The same with the damping law's acceleration exponent fitted too: data made with c proportional
// to a^0.5 (a constant damping ratio) under forward thrust of changing level (0.5-8 N).
TEST(SloshCalibration, RecoversKnownDampingExponent) {
  const KnownFitCase c(Record(dynamics::OrbitModelKind::kInertial, 0.5, 200, 1.0, 7, 8.0, 0.05, 0.5), 200, 0.45, 0.52,
                       0.08, 0.5, 0.0);
  // Held at a constant coefficient, the fit cannot explain the data; with the exponent free it
  // recovers every parameter.
  const PendulumFit viscous = c.Fit();
  const PendulumFit fit = c.Fit(PendulumFitForm{true, false});
  EXPECT_NEAR(fit.slosh_mass_fraction, 0.45, 1e-3);
  EXPECT_NEAR(fit.length_over_radius, 0.52, 1e-3);
  EXPECT_NEAR(fit.damping_ratio, 0.08, 1e-3);
  EXPECT_NEAR(fit.damping_exponent, 0.5, 1e-2);
  EXPECT_EQ(viscous.damping_exponent, 0.0);
  EXPECT_LT(fit.force_rms_error, 1e-2 * viscous.force_rms_error);
}

// And the quadratic hinge damping: data made with q = 1 on a random-thrust episode.
TEST(SloshCalibration, RecoversKnownQuadraticDamping) {
  const KnownFitCase c(Record(dynamics::OrbitModelKind::kInertial, 0.5, 150, 1.0, 5, 6.0, 0.05), 150, 0.45, 0.52,
                       0.03, 0.0, 1.0);
  const PendulumFit fit = c.Fit(PendulumFitForm{false, true});
  EXPECT_NEAR(fit.slosh_mass_fraction, 0.45, 1e-3);
  EXPECT_NEAR(fit.length_over_radius, 0.52, 1e-3);
  EXPECT_NEAR(fit.damping_ratio, 0.03, 1e-3);
  EXPECT_NEAR(fit.quadratic_damping, 1.0, 1e-2);
  EXPECT_LT(fit.force_rms_error, 1e-2 * c.Fit().force_rms_error);
}

TEST(OpenFoamCase, CubeFractionBeyondAPlane) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, x, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, x, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, x, 0.6), 0.0);
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, -x, 0.6), 0.0);
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, x, -0.6), 1.0);
  // A diagonal plane through the centre halves the cube by symmetry.
  EXPECT_DOUBLE_EQ(CubeFractionBeyondPlane(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(1, 1, 1).normalized(), 0.0),
                   0.5);
}

}  // namespace
}  // namespace sloshdock::cfd
