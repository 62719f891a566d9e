// The contact event of PHYSICS.md section 5 (issue 8, acceptance 1): constructed states that
// dock, come in too fast, misaligned, drifting sideways or turned, cut through the keep-out
// sphere, leave the zone or run out of time, each judged by RunDockingEpisode / DockingMonitor.
#include "sloshdock/dynamics/docking/docking_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/dynamics/docking/docking_episode.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {
namespace {

constexpr double kDegree = M_PI / 180.0;

// A controller that commands a fixed wrench.
class ConstantController : public DockingController {
 public:
  explicit ConstantController(const TankerWrench& w) : wrench_(w) {}
  void Reset(const TankerState&) override { ++resets; }
  TankerWrench Act(const TankerState&) override { return wrench_; }
  int resets = 0;

 private:
  TankerWrench wrench_;
};

// Rigid liquid and no thrust: the state coasts, so the contact values are known in advance.
TankerModel CoastingModel() {
  TankerSpec spec;
  spec.slosh.model = SloshModelKind::kRigid;
  return BuildTankerModel(spec);
}

// The docking attitude and holding rate, the port `gap` [m] before the plane, offset `lateral`
// [m] along R, moving at `velocity` [m/s, RSW].
TankerState Approach(const DockingScenarioSpec& spec, double n, double gap, double lateral,
                     const Eigen::Vector3d& velocity) {
  TankerState s;
  s.q_rsw_body = DockingAttitude();
  s.w_body = RswHoldingRate(s.q_rsw_body, n);
  s.r_rsw = DockedPosition(spec) + Eigen::Vector3d(lateral, -gap, 0.0);
  s.v_rsw = velocity;
  return s;
}

DockingEpisodeResult Coast(const DockingScenarioSpec& spec, const TankerState& start) {
  const TankerModel model = CoastingModel();
  ConstantController idle(TankerWrench::Zero());
  return RunDockingEpisode(model, spec, &idle, start, 7, nullptr);
}

double MeanMotion() { return CoastingModel().orbit.mean_motion; }

TEST(DockingContact, SlowAlignedContactDocks) {
  const DockingScenarioSpec spec;
  const DockingEpisodeResult r =
      Coast(spec, Approach(spec, MeanMotion(), 0.105, 0.02, Eigen::Vector3d(0, 0.01, 0)));
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kDocked);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.metrics.contact);
  EXPECT_FALSE(r.metrics.violated);
  // 0.105 m at 0.01 m/s: the port reaches the plane during the 11th one-second step.
  EXPECT_EQ(r.metrics.steps, 11);
  EXPECT_NEAR(r.metrics.elapsed_time, 11.0, 1e-9);
  EXPECT_NEAR(r.metrics.final_errors.closing_speed, 0.01, 1e-5);
  // Clohessy-Wiltshire's Coriolis term 2 n y' pushes the chaser along R: speed 2 n v t at the
  // step end (t = 11 s), offset 0.02 + n v t^2 at the crossing (t = 10.5 s, interpolated).
  const double n = MeanMotion();
  EXPECT_NEAR(r.metrics.final_errors.lateral_speed, 2.0 * n * 0.01 * 11.0, 2e-6);
  EXPECT_NEAR(r.metrics.contact_lateral_misalignment, 0.02 + n * 0.01 * 10.5 * 10.5, 2e-5);
  EXPECT_EQ(r.metrics.final_errors.lateral_misalignment, r.metrics.contact_lateral_misalignment);
  EXPECT_LT(r.metrics.final_errors.attitude, 1e-9);
  EXPECT_EQ(r.metrics.control_effort, 0.0);
}

TEST(DockingContact, TooFastIsOutOfTolerance) {
  const DockingScenarioSpec spec;
  const DockingEpisodeResult r =
      Coast(spec, Approach(spec, MeanMotion(), 0.1, 0.0, Eigen::Vector3d(0, 0.03, 0)));
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_FALSE(r.success);
  EXPECT_NEAR(r.metrics.final_errors.closing_speed, 0.03, 1e-5);
}

TEST(DockingContact, MisalignedIsOutOfTolerance) {
  const DockingScenarioSpec spec;
  const DockingEpisodeResult r =
      Coast(spec, Approach(spec, MeanMotion(), 0.105, 0.08, Eigen::Vector3d(0, 0.01, 0)));
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_NEAR(r.metrics.contact_lateral_misalignment, 0.08 + MeanMotion() * 0.01 * 10.5 * 10.5, 2e-5);
}

TEST(DockingContact, LateralDriftIsOutOfTolerance) {
  const DockingScenarioSpec spec;
  // Aligned at the crossing but drifting along W at 0.015 m/s.
  TankerState start = Approach(spec, MeanMotion(), 0.1, 0.0, Eigen::Vector3d(0, 0.01, 0.015));
  start.r_rsw.z() -= 0.15;
  const DockingEpisodeResult r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_LT(r.metrics.contact_lateral_misalignment, 0.05);
  EXPECT_NEAR(r.metrics.final_errors.lateral_speed, 0.015, 1e-5);
}

TEST(DockingContact, WrongAttitudeIsOutOfTolerance) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  TankerState start = Approach(spec, n, 0.1, 0.0, Eigen::Vector3d(0, 0.01, 0));
  // Turned 1 deg about body y (pitch), holding that attitude in RSW.
  start.q_rsw_body = DockingAttitude() * math::QuatFromAxisAngle(Eigen::Vector3d::UnitY(), 1.0 * kDegree);
  start.w_body = RswHoldingRate(start.q_rsw_body, n);
  const DockingEpisodeResult r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_NEAR(r.metrics.final_errors.attitude, 1.0 * kDegree, 1e-6);
  EXPECT_LT(r.metrics.final_errors.rate, 1e-6);  // a slight nutation: not about a principal axis
}

TEST(DockingContact, CuttingThroughTheKeepOutSphereFailsBeforeContact) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  // Heading for the port from the side, outside the corridor, just outside the sphere.
  TankerState start = Approach(spec, n, 0.0, 0.0, Eigen::Vector3d::Zero());
  start.r_rsw = Eigen::Vector3d(10.02, -3.0, 0.0);
  const Eigen::Vector3d to_port = DockedPosition(spec) - start.r_rsw;
  start.v_rsw = 0.05 * to_port.normalized();
  const DockingEpisodeResult r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kKeepOut);
  EXPECT_FALSE(r.metrics.contact);
  EXPECT_TRUE(r.metrics.violated);
  EXPECT_GT(r.metrics.peak_violation.keep_out, 0.0);
  EXPECT_LT(r.metrics.peak_violation.keep_out, 0.06);
}

TEST(DockingContact, LeavingTheZoneFails) {
  const DockingScenarioSpec spec;
  TankerState start = Approach(spec, MeanMotion(), 0.0, 0.0, Eigen::Vector3d(0.05, 0, 0));
  start.r_rsw = Eigen::Vector3d(59.88, -50.0, 0.0);
  const DockingEpisodeResult r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kLeftZone);
  EXPECT_GT(r.metrics.peak_violation.zone, 0.0);
  // 0.12 m at 0.05 m/s (plus a little CW drift): out during the third step.
  EXPECT_EQ(r.metrics.steps, 3);
}

TEST(DockingContact, TimeLimitEndsAnEpisodeWithoutContact) {
  DockingScenarioSpec spec;
  spec.time_limit = 20.0;
  TankerState start = Approach(spec, MeanMotion(), 0.0, 0.0, Eigen::Vector3d::Zero());
  start.r_rsw = Eigen::Vector3d(0.0, -50.0, 0.0);
  const DockingEpisodeResult r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kTimeLimit);
  EXPECT_FALSE(IsTerminal(r.metrics.outcome));
  EXPECT_EQ(r.metrics.steps, 20);
  EXPECT_FALSE(r.metrics.contact);
}

TEST(DockingContact, ThrustAddsUpAsEffortAndANanCommandEndsTheEpisode) {
  const TankerModel model = BuildTankerModel(TankerSpec());
  DockingScenarioSpec spec;
  spec.time_limit = 50;
  TankerWrench push = TankerWrench::Zero();
  push(0) = 20.0;  // straight ahead along body x
  ConstantController pusher(push);
  TankerState start;
  start.r_rsw = Eigen::Vector3d(0, -50, 0);
  start.q_rsw_body = Eigen::Quaterniond::Identity();  // body x along R
  const DockingEpisodeResult r = RunDockingEpisode(model, spec, &pusher, start, 1, nullptr);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kTimeLimit);
  EXPECT_EQ(pusher.resets, 1);
  EXPECT_EQ(r.seed, 1u);
  // Two +x thrusters full on for 50 s.
  EXPECT_NEAR(r.metrics.control_effort, 2 * 10.0 * 50.0, 1e-9);

  TankerWrench nan = TankerWrench::Zero();
  nan(2) = std::nan("");
  ConstantController broken(nan);
  const DockingEpisodeResult bad = RunDockingEpisode(model, spec, &broken, start, 1, nullptr);
  EXPECT_EQ(bad.metrics.outcome, DockingOutcome::kNonFinite);
  EXPECT_EQ(bad.metrics.steps, 0);
}

TEST(DockingMonitor, SaveAndLoadContinueIdentically) {
  const DockingScenarioSpec spec;
  const TankerModel model = CoastingModel();
  const double n = model.orbit.mean_motion;
  DockingMonitor a(spec, n, 1.0, 1000.0);
  TankerState s = Approach(spec, n, 0.3, 0.01, Eigen::Vector3d(0, 0.01, 0));
  a.Reset(s);
  TankerStepOutput out;
  for (int k = 0; k < 5; ++k) {
    StepTanker(model, TankerWrench::Zero(), &s, &out);
    a.Update(s, out);
  }
  StateWriter writer("monitor");
  a.Save(&writer);
  DockingMonitor b(spec, n, 1.0, 1000.0);
  StateReader reader(writer.bytes(), "monitor");
  b.Load(&reader);
  reader.Finish();
  TankerState s2 = s;
  DockingOutcome oa = DockingOutcome::kRunning, ob = DockingOutcome::kRunning;
  while (oa == DockingOutcome::kRunning) {
    StepTanker(model, TankerWrench::Zero(), &s, &out);
    oa = a.Update(s, out);
    StepTanker(model, TankerWrench::Zero(), &s2, &out);
    ob = b.Update(s2, out);
  }
  EXPECT_EQ(oa, ob);
  EXPECT_EQ(a.metrics().steps, b.metrics().steps);
  EXPECT_EQ(a.metrics().contact_lateral_misalignment, b.metrics().contact_lateral_misalignment);
  EXPECT_EQ(a.metrics().slosh_force_rms, b.metrics().slosh_force_rms);
  // A foreign string is refused.
  DockingMonitor c(spec, n, 1.0, 1000.0);
  StateWriter other("monitor");
  other.Value(1.0);
  StateReader bad(other.bytes(), "monitor");
  EXPECT_THROW(c.Load(&bad), InputError);
}

}  // namespace
}  // namespace sloshdock::dynamics
