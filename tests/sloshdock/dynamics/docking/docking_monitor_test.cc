// The contact event of docs/physics.md section 5: constructed states that dock, come in too fast,
// misaligned, drifting sideways or turned, cut through the keep-out sphere, leave the zone or run
// out of time, each judged by DockingMonitor (the docking episode's judge, tasks/docking_episode.h);
// and the outcome classes with the passive-safety share (docs/physics.md 5b) of such episodes.
#include "sloshdock/dynamics/docking/docking_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {
namespace {

constexpr double kDegree = M_PI / 180.0;

// The judgement of a vehicle flown under no command from `start` until the monitor ends it
// (the truth's step, then the judge, as a docking episode does).
DockingEpisodeMetrics Judge(const TankerModel& model, const DockingScenarioSpec& spec,
                            const TankerState& start) {
  DockingMonitor monitor(spec, model.orbit.mean_motion, model.spec.integrator.control_step,
                         spec.time_limit);
  monitor.Reset(start);
  TankerState state = start;
  TankerStepOutput out;
  while (monitor.metrics().outcome == DockingOutcome::kRunning) {
    StepTanker(model, TankerWrench::Zero(), &state, &out);
    monitor.Update(state, out);
  }
  return monitor.metrics();
}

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

// What the tests read of a judged episode.
struct Judged {
  DockingEpisodeMetrics metrics;
  bool success = false;
};

Judged Coast(const DockingScenarioSpec& spec, const TankerState& start) {
  Judged j;
  j.metrics = Judge(CoastingModel(), spec, start);
  j.success = j.metrics.outcome == DockingOutcome::kDocked;
  return j;
}

double MeanMotion() { return CoastingModel().orbit.mean_motion; }

TEST(DockingContact, SlowAlignedContactDocks) {
  const DockingScenarioSpec spec;
  const Judged r =
      Coast(spec, Approach(spec, MeanMotion(), 0.105, 0.02, Eigen::Vector3d(0, 0.01, 0)));
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kDocked);
  EXPECT_EQ(ClassifyOutcome(r.metrics), OutcomeClass::kDocked);
  // Flown inside the sphere from start to contact: no step to share over, and the docked
  // state (inside) is not passively safe.
  EXPECT_TRUE(std::isnan(r.metrics.passive_safe_share));
  EXPECT_FALSE(r.metrics.ended_passively_safe);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.metrics.docked_precisely);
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

// A contact inside the capture envelope but outside the precision one docks (success) without
// "docked precisely"; beyond the capture envelope it is a collision.
void ExpectCapturedNotPrecise(const Judged& r) {
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kDocked);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.metrics.docked_precisely);
}
void ExpectCollision(const Judged& r) {
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.metrics.docked_precisely);
}

TEST(DockingContact, ClosingSpeedDecidesBetweenPreciseCapturedAndCollision) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  // 0.03 m/s: above the precision envelope's 0.02, inside IDSS capture's 0.10.
  Judged r = Coast(spec, Approach(spec, n, 0.1, 0.0, Eigen::Vector3d(0, 0.03, 0)));
  ExpectCapturedNotPrecise(r);
  EXPECT_NEAR(r.metrics.final_errors.closing_speed, 0.03, 1e-5);
  r = Coast(spec, Approach(spec, n, 0.1, 0.0, Eigen::Vector3d(0, 0.12, 0)));
  ExpectCollision(r);
  EXPECT_NEAR(r.metrics.final_errors.closing_speed, 0.12, 1e-5);
}

TEST(DockingContact, MisalignmentDecidesBetweenPreciseCapturedAndCollision) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  // An offset x0 along R at the crossing (t = 10.5 s) has grown by CW's 3 n^2 x term and the
  // Coriolis push: x0 (1 + 1.5 n^2 t^2) + n v t^2 (to second order in n t).
  const double t = 10.5;
  Judged r = Coast(spec, Approach(spec, n, 0.105, 0.08, Eigen::Vector3d(0, 0.01, 0)));
  ExpectCapturedNotPrecise(r);
  EXPECT_NEAR(r.metrics.contact_lateral_misalignment, 0.08 * (1 + 1.5 * n * n * t * t) + n * 0.01 * t * t, 2e-5);
  r = Coast(spec, Approach(spec, n, 0.105, 0.13, Eigen::Vector3d(0, 0.01, 0)));
  ExpectCollision(r);
  EXPECT_NEAR(r.metrics.contact_lateral_misalignment, 0.13 * (1 + 1.5 * n * n * t * t) + n * 0.01 * t * t, 2e-5);
}

TEST(DockingContact, LateralDriftDecidesBetweenPreciseCapturedAndCollision) {
  const DockingScenarioSpec spec;
  // Aligned at the crossing (5 s away) but drifting along W at 0.015 m/s (captured) or 0.05 m/s
  // (not); the start stays inside the approach corridor.
  for (const double drift : {0.015, 0.05}) {
    TankerState start = Approach(spec, MeanMotion(), 0.05, 0.0, Eigen::Vector3d(0, 0.01, drift));
    start.r_rsw.z() -= 5.0 * drift;
    const Judged r = Coast(spec, start);
    if (drift < 0.04) {
      ExpectCapturedNotPrecise(r);
    } else {
      ExpectCollision(r);
    }
    EXPECT_LT(r.metrics.contact_lateral_misalignment, 0.05);
    EXPECT_NEAR(r.metrics.final_errors.lateral_speed, drift, 1e-5);
  }
}

TEST(DockingContact, AttitudeDecidesBetweenPreciseCapturedAndCollision) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  // Turned about body y (pitch), holding that attitude in RSW: 1 deg is captured (4 deg
  // envelope) but not precise (0.5 deg); 5 deg is not captured.
  for (const double degrees : {1.0, 5.0}) {
    TankerState start = Approach(spec, n, 0.1, 0.0, Eigen::Vector3d(0, 0.01, 0));
    start.q_rsw_body =
        DockingAttitude() * math::QuatFromAxisAngle(Eigen::Vector3d::UnitY(), degrees * kDegree);
    start.w_body = RswHoldingRate(start.q_rsw_body, n);
    const Judged r = Coast(spec, start);
    if (degrees < 4.0) {
      ExpectCapturedNotPrecise(r);
    } else {
      ExpectCollision(r);
    }
    EXPECT_NEAR(r.metrics.final_errors.attitude, degrees * kDegree, 1e-6 * degrees);
    EXPECT_LT(r.metrics.final_errors.rate, 1e-6);  // a slight nutation: not about a principal axis
  }
}

TEST(DockingContact, CuttingThroughTheKeepOutSphereFailsBeforeContact) {
  const DockingScenarioSpec spec;
  const double n = MeanMotion();
  // Heading for the port from the side, outside the corridor, just outside the sphere.
  TankerState start = Approach(spec, n, 0.0, 0.0, Eigen::Vector3d::Zero());
  start.r_rsw = Eigen::Vector3d(10.02, -3.0, 0.0);
  const Eigen::Vector3d to_port = DockedPosition(spec) - start.r_rsw;
  start.v_rsw = 0.05 * to_port.normalized();
  const Judged r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kKeepOut);
  EXPECT_FALSE(r.metrics.contact);
  EXPECT_TRUE(r.metrics.violated);
  EXPECT_GT(r.metrics.peak_violation.keep_out, 0.0);
  EXPECT_LT(r.metrics.peak_violation.keep_out, 0.06);
  EXPECT_EQ(ClassifyOutcome(r.metrics), OutcomeClass::kUnsafe);
  // The one step outside (the first) already drifted into the sphere.
  EXPECT_EQ(r.metrics.passive_safe_share, 0.0);
  EXPECT_FALSE(r.metrics.ended_passively_safe);
}

TEST(DockingContact, LeavingTheZoneFails) {
  const DockingScenarioSpec spec;
  TankerState start = Approach(spec, MeanMotion(), 0.0, 0.0, Eigen::Vector3d(0.05, 0, 0));
  start.r_rsw = Eigen::Vector3d(59.88, -50.0, 0.0);
  const Judged r = Coast(spec, start);
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kLeftZone);
  EXPECT_GT(r.metrics.peak_violation.zone, 0.0);
  // 0.12 m at 0.05 m/s (plus a little CW drift): out during the third step.
  EXPECT_EQ(r.metrics.steps, 3);
}

// Coasting in the docking attitude from rest at `position` [m, RSW] until a 20 s time limit.
Judged CoastFromRestUntilTheTimeLimit(const Eigen::Vector3d& position) {
  DockingScenarioSpec spec;
  spec.time_limit = 20.0;
  TankerState start = Approach(spec, MeanMotion(), 0.0, 0.0, Eigen::Vector3d::Zero());
  start.r_rsw = position;
  return Coast(spec, start);
}

TEST(DockingContact, TimeLimitEndsAnEpisodeWithoutContact) {
  const Judged r = CoastFromRestUntilTheTimeLimit(Eigen::Vector3d(0.0, -50.0, 0.0));
  EXPECT_EQ(r.metrics.outcome, DockingOutcome::kTimeLimit);
  EXPECT_FALSE(IsTerminal(r.metrics.outcome));
  EXPECT_EQ(r.metrics.steps, 20);
  EXPECT_FALSE(r.metrics.contact);
}

// Holding on V-bar 50 m behind, at rest (a CW equilibrium), until the time limit: every step
// and the end are passively safe, a safe abort.
TEST(OutcomeClass, TimeLimitAtAVBarHoldIsASafeAbort) {
  const Judged r = CoastFromRestUntilTheTimeLimit(Eigen::Vector3d(0.0, -50.0, 0.0));
  ASSERT_EQ(r.metrics.outcome, DockingOutcome::kTimeLimit);
  EXPECT_EQ(r.metrics.passive_safe_share, 1.0);
  EXPECT_TRUE(r.metrics.ended_passively_safe);
  EXPECT_EQ(ClassifyOutcome(r.metrics), OutcomeClass::kSafeAbort);
  EXPECT_STREQ(ToString(OutcomeClass::kSafeAbort), "safe_abort");
}

// At rest 1 m below V-bar, 30 m behind: the CW secular drift carries the vehicle forward
// (x = x0 (4 - 3 cos nt), y = y0 - 6 x0 (nt - sin nt)) past the target, 5.6 m below it, two
// thirds of an orbit later.
// Drifting like that when time runs out is unsafe, though no constraint was broken.
TEST(OutcomeClass, TimeLimitWhileDriftingTowardTheTargetIsUnsafe) {
  const Judged r = CoastFromRestUntilTheTimeLimit(Eigen::Vector3d(-1.0, -30.0, 0.0));
  ASSERT_EQ(r.metrics.outcome, DockingOutcome::kTimeLimit);
  EXPECT_FALSE(r.metrics.violated);
  EXPECT_EQ(r.metrics.passive_safe_share, 0.0);
  EXPECT_FALSE(r.metrics.ended_passively_safe);
  EXPECT_EQ(ClassifyOutcome(r.metrics), OutcomeClass::kUnsafe);
}

TEST(OutcomeClass, ContactOutsideTheEnvelopeAndViolationsAreUnsafe) {
  const DockingScenarioSpec spec;
  // 0.3 m/s closing: a collision.
  const Judged collision = Coast(spec, Approach(spec, MeanMotion(), 0.5, 0.0, Eigen::Vector3d(0, 0.3, 0)));
  ASSERT_EQ(collision.metrics.outcome, DockingOutcome::kContactOutOfTolerance);
  EXPECT_EQ(ClassifyOutcome(collision.metrics), OutcomeClass::kUnsafe);
  // A passively safe end does not make up for a broken constraint: a time limit after one.
  DockingEpisodeMetrics violated;
  violated.outcome = DockingOutcome::kTimeLimit;
  violated.violated = true;
  violated.ended_passively_safe = true;
  EXPECT_EQ(ClassifyOutcome(violated), OutcomeClass::kUnsafe);
  violated.violated = false;
  EXPECT_EQ(ClassifyOutcome(violated), OutcomeClass::kSafeAbort);
  for (DockingOutcome o : {DockingOutcome::kLeftZone, DockingOutcome::kKeepOut, DockingOutcome::kNonFinite,
                           DockingOutcome::kSpeedViolation, DockingOutcome::kRunning}) {
    violated.outcome = o;
    EXPECT_EQ(ClassifyOutcome(violated), OutcomeClass::kUnsafe) << ToString(o);
  }
}

// The share counts the steps outside the sphere: states given one by one, four on a V-bar
// hold (safe), two inside the corridor (not counted), two below V-bar (drifting in).
TEST(OutcomeClass, PassiveSafeShareCountsTheStepsOutsideTheSphere) {
  DockingScenarioSpec spec;
  spec.time_limit = 8.0;
  DockingMonitor monitor(spec, MeanMotion(), 1.0, spec.time_limit);
  TankerState state = Approach(spec, MeanMotion(), 0.0, 0.0, Eigen::Vector3d::Zero());
  state.r_rsw = Eigen::Vector3d(0.0, -40.0, 0.0);
  monitor.Reset(state);
  const TankerStepOutput out;
  const Eigen::Vector3d positions[] = {{0.0, -40.0, 0.0}, {0.0, -40.0, 0.0}, {0.0, -30.0, 0.0},
                                       {0.0, -30.0, 0.0}, {0.0, -9.0, 0.0},  {0.0, -8.0, 0.0},
                                       {-1.0, -30.0, 0.0}, {-1.0, -30.0, 0.0}};
  for (int k = 0; k < 8; ++k) {
    state.time = k + 1.0;
    state.r_rsw = positions[k];
    monitor.Update(state, out);
    if (k == 3) {
      EXPECT_EQ(monitor.metrics().passive_safe_share, 1.0);
    }
  }
  ASSERT_EQ(monitor.metrics().outcome, DockingOutcome::kTimeLimit);
  EXPECT_FALSE(monitor.metrics().violated);  // at rest in the corridor
  EXPECT_EQ(monitor.metrics().passive_safe_share, 4.0 / 6.0);
  EXPECT_FALSE(monitor.metrics().ended_passively_safe);
  EXPECT_EQ(ClassifyOutcome(monitor.metrics()), OutcomeClass::kUnsafe);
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
  EXPECT_EQ(a.metrics().ended_passively_safe, b.metrics().ended_passively_safe);
  // A foreign string is refused.
  DockingMonitor c(spec, n, 1.0, 1000.0);
  StateWriter other("monitor");
  other.Value(1.0);
  StateReader bad(other.bytes(), "monitor");
  EXPECT_THROW(c.Load(&bad), InputError);
}

// The passive-safety counts resume: a monitor saved after five hold steps and two drifting
// ones ends with the share of one that judged all twelve steps (and of one that did not load,
// a different share).
TEST(DockingMonitor, SaveAndLoadCarryThePassiveSafetyCounts) {
  DockingScenarioSpec spec;
  spec.time_limit = 12.0;
  const double n = MeanMotion();
  TankerState state = Approach(spec, n, 0.0, 0.0, Eigen::Vector3d::Zero());
  state.r_rsw = Eigen::Vector3d(0.0, -40.0, 0.0);
  DockingMonitor a(spec, n, 1.0, spec.time_limit), b(spec, n, 1.0, spec.time_limit),
      fresh(spec, n, 1.0, spec.time_limit);
  a.Reset(state);
  fresh.Reset(state);
  const TankerStepOutput out;
  auto position = [](int k) {
    return k < 5 || k >= 9 ? Eigen::Vector3d(0.0, -40.0, 0.0) : Eigen::Vector3d(-1.0, -30.0, 0.0);
  };
  for (int k = 0; k < 7; ++k) {
    state.time = k + 1.0;
    state.r_rsw = position(k);
    a.Update(state, out);
  }
  StateWriter writer("monitor");
  a.Save(&writer);
  StateReader reader(writer.bytes(), "monitor");
  b.Load(&reader);
  reader.Finish();
  for (int k = 7; k < 12; ++k) {
    state.time = k + 1.0;
    state.r_rsw = position(k);
    a.Update(state, out);
    b.Update(state, out);
    fresh.Update(state, out);
  }
  ASSERT_EQ(b.metrics().outcome, DockingOutcome::kTimeLimit);
  EXPECT_EQ(a.metrics().passive_safe_share, 8.0 / 12.0);
  EXPECT_EQ(b.metrics().passive_safe_share, a.metrics().passive_safe_share);
  EXPECT_EQ(fresh.metrics().passive_safe_share, 3.0 / 5.0);
  EXPECT_TRUE(b.metrics().ended_passively_safe);
  EXPECT_EQ(ClassifyOutcome(b.metrics()), OutcomeClass::kSafeAbort);
}

}  // namespace
}  // namespace sloshdock::dynamics
