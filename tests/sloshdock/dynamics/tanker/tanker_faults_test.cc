// Faults of the truth: thrusters scaled, tilted, failed and stuck through the nominal
// allocation; the truth's mass properties; navigation errors with their stated statistics; the
// `faults` section read, written and refused field by field.
#include "sloshdock/dynamics/tanker/tanker_faults.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/math/rotation.h"
#include "tanker_test_support.h"

namespace sloshdock::dynamics {
namespace {

using ::testing::HasSubstr;

constexpr double kDegree = M_PI / 180.0;

TankerSpec ThrusterTanker() {
  TankerSpec spec = testing::TestTankerSpec(0.5);
  spec.actuation = ActuationKind::kThrusters;
  return spec;
}

TankerWrench SomeCommand() {
  TankerWrench command;
  command << 7.0, -3.0, 2.5, 0.5, -1.0, 0.8;
  return command;
}

TEST(TankerFaults, NoFaultsIsTheNominalVehicle) {
  const FaultsSpec none;
  EXPECT_FALSE(AnyFault(none));
  const TankerModel nominal = BuildTankerModel(ThrusterTanker());
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), none);
  EXPECT_FALSE(truth.thruster_faults.active);
  EXPECT_EQ(truth.dry_mass, nominal.dry_mass);
  EXPECT_EQ(truth.hub_mass_matrix_inverse, nominal.hub_mass_matrix_inverse);
  TankerState a, b;
  TankerStepOutput out_a, out_b;
  StepTanker(nominal, SomeCommand(), &a, &out_a);
  StepTanker(truth, SomeCommand(), &b, &out_b);
  EXPECT_EQ(a.v_rsw, b.v_rsw);
  EXPECT_EQ(a.w_body, b.w_body);
}

TEST(TankerFaults, AThrustScaleScalesTheRealisedWrenchAndTheImpulseOfTheSameOnTimes) {
  FaultsSpec faults;
  faults.thrusters.thrust_scale.fill(0.8);
  const TankerModel nominal = BuildTankerModel(ThrusterTanker());
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), faults);
  ASSERT_TRUE(truth.thruster_faults.active);
  TankerState a, b;
  TankerStepOutput out_a, out_b;
  StepTanker(nominal, SomeCommand(), &a, &out_a);
  StepTanker(truth, SomeCommand(), &b, &out_b);
  // The controller's allocation is the nominal one: the same on-times, 80 % of the wrench.
  EXPECT_EQ(out_a.pwm.on_time, out_b.pwm.on_time);
  EXPECT_LT((out_b.pwm.realised - 0.8 * out_a.pwm.realised).norm(), 1e-12);
  EXPECT_NEAR(out_b.pwm.impulse, 0.8 * out_a.pwm.impulse, 1e-12);
}

TEST(TankerFaults, AFailedThrusterFiresNothingFromItsFailureTime) {
  const TankerModel nominal = BuildTankerModel(ThrusterTanker());
  TankerState probe;
  TankerStepOutput out;
  StepTanker(nominal, SomeCommand(), &probe, &out);
  int fired = 0;
  out.pwm.on_time.maxCoeff(&fired);
  ASSERT_GT(out.pwm.on_time(fired), 0.3);

  FaultsSpec faults;
  faults.thrusters.failed_off = {{fired, 0.0}};
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), faults);
  TankerState state;
  TankerStepOutput failed;
  StepTanker(truth, SomeCommand(), &state, &failed);
  EXPECT_EQ(failed.pwm.on_time(fired), 0.0);
  // The wrench is the nominal one less that thruster's.
  const TankerWrench expected =
      out.pwm.realised - nominal.thrusters.influence.col(fired) * out.pwm.on_time(fired) / 1.0;
  EXPECT_LT((failed.pwm.realised - expected).norm(), 1e-12);

  // A failure inside a step cuts the on-time at the failure instant.
  faults.thrusters.failed_off = {{fired, 0.2}};
  const TankerModel late = BuildTruthTankerModel(ThrusterTanker(), faults);
  TankerState late_state;
  StepTanker(late, SomeCommand(), &late_state, &failed);
  EXPECT_DOUBLE_EQ(failed.pwm.on_time(fired), 0.2);
}

TEST(TankerFaults, AStuckThrusterFiresForItsWindowUnderAZeroCommand) {
  FaultsSpec faults;
  faults.thrusters.stuck_on = {{4, 2.25, 3.5}};
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), faults);
  TankerState state;
  TankerStepOutput out;
  const double expected_on[] = {0.0, 0.0, 0.75, 0.5, 0.0};
  for (double on : expected_on) {
    StepTanker(truth, TankerWrench::Zero(), &state, &out);
    EXPECT_DOUBLE_EQ(out.pwm.on_time(4), on) << "step ending at " << state.time;
    EXPECT_DOUBLE_EQ(out.pwm.on_time.sum(), on);
    EXPECT_LT((out.pwm.realised - truth.thrusters.influence.col(4) * on).norm(), 1e-12);
    EXPECT_NEAR(out.pwm.impulse, truth.thrusters.spec.max_thrust * on, 1e-12);
  }
}

TEST(TankerFaults, AMisalignedThrusterFiresAtTheGivenAngleWithItsFullThrust) {
  FaultsSpec faults;
  faults.thrusters.misalignment_deg.fill(2.0);
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), faults);
  const TankerThrusterLayout& nominal = truth.thrusters;
  const TankerThrusterLayout& tilted = truth.thruster_faults.truth;
  for (int i = 0; i < 12; ++i) {
    const double angle = std::acos(std::clamp(nominal.direction.col(i).dot(tilted.direction.col(i)), -1.0, 1.0));
    EXPECT_NEAR(angle, 2.0 * kDegree, 1e-12) << "thruster " << i;
    EXPECT_NEAR(tilted.influence.col(i).head<3>().norm(), nominal.spec.max_thrust, 1e-12);
    // The torque is still r x F of the thruster's own position.
    EXPECT_LT((tilted.influence.col(i).tail<3>() -
               nominal.position.col(i).cross(Eigen::Vector3d(tilted.influence.col(i).head<3>()))).norm(), 1e-12);
  }
}

TEST(TankerFaults, TheTruthsMassPropertiesAreTheModelsTimesOnePlusTheFraction) {
  FaultsSpec faults;
  faults.mass.dry_mass = 0.1;
  faults.mass.inertia = 0.1;
  faults.mass.tank_offset = -0.5;
  faults.slosh.damping_scale = 2.0;
  const TankerSpec nominal = ThrusterTanker();
  const TankerModel model = BuildTankerModel(nominal);
  const TankerModel truth = BuildTruthTankerModel(nominal, faults);
  EXPECT_DOUBLE_EQ(truth.dry_mass, 1.1 * model.dry_mass);
  EXPECT_LT((truth.dry_inertia - 1.1 * model.dry_inertia).norm(), 1e-12);
  EXPECT_LT((truth.tank_offset - 0.5 * model.tank_offset).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(truth.total_mass - truth.dry_mass, model.total_mass - model.dry_mass);  // same liquid
  // A pure force from rest accelerates the rigid tanker by F / m_total: the truth's is slower.
  TankerSpec rigid = nominal;
  rigid.slosh.model = SloshModelKind::kRigid;
  rigid.actuation = ActuationKind::kIdeal;
  rigid.body.tank_offset.setZero();
  const TankerModel rigid_model = BuildTankerModel(rigid);
  const TankerModel rigid_truth = BuildTruthTankerModel(rigid, faults);
  TankerWrench push = TankerWrench::Zero();
  push(0) = 10.0;
  TankerState a, b;
  TankerStepOutput out;
  StepTanker(rigid_model, push, &a, &out);
  StepTanker(rigid_truth, push, &b, &out);
  EXPECT_NEAR(a.v_rsw.norm(), 10.0 / rigid_model.total_mass, 1e-12);
  EXPECT_NEAR(b.v_rsw.norm(), 10.0 / rigid_truth.total_mass, 1e-12);
}

TEST(TankerFaults, NavigationNoiseAndBiasHaveTheirSigmasAndRepeatWithTheSeed) {
  NavigationErrorSpec spec;
  spec.position_noise = 0.02;
  spec.rate_noise_deg_s = 0.01;
  spec.velocity_bias = 0.001;
  spec.attitude_noise_deg = 0.1;
  TankerState truth;
  truth.r_rsw << 5.0, -30.0, 1.0;
  truth.q_rsw_body = math::QuatFromAxisAngle(Eigen::Vector3d(0, 1, 1), 0.3);
  NavigationErrors nav(spec, 42);
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  double rate_sq = 0.0, angle_sq = 0.0;
  Eigen::Vector3d velocity_offset = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const TankerState m = nav.Measure(truth);
    const Eigen::Vector3d e = m.r_rsw - truth.r_rsw;
    sum += e;
    sum_sq += e.cwiseProduct(e);
    rate_sq += m.w_body.squaredNorm();
    angle_sq += std::pow(math::AttitudeErrorAngle(truth.q_rsw_body, m.q_rsw_body), 2);
    if (k == 0) velocity_offset = m.v_rsw - truth.v_rsw;
    EXPECT_EQ(m.v_rsw - truth.v_rsw, velocity_offset);  // the bias is constant
    EXPECT_EQ(m.pendulum_direction_body, truth.pendulum_direction_body);
  }
  // Mean 0 and sigma 0.02 per axis (3-sigma bounds of the estimates).
  EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 3.0 * 0.02 / std::sqrt(n));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(sum_sq(i) / n), 0.02, 0.02 * 3.0 / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(rate_sq / (3 * n)), 0.01 * kDegree, 0.01 * kDegree * 0.02);
  EXPECT_NEAR(std::sqrt(angle_sq / (3 * n)), 0.1 * kDegree, 0.1 * kDegree * 0.02);
  EXPECT_GT(velocity_offset.norm(), 0.0);
  EXPECT_LT(velocity_offset.cwiseAbs().maxCoeff(), 0.005);

  // The same seed repeats the draws; another seed gives another bias; a save continues exactly.
  NavigationErrors again(spec, 42), other(spec, 43);
  EXPECT_EQ(again.Measure(truth).r_rsw, NavigationErrors(spec, 42).Measure(truth).r_rsw);
  EXPECT_NE(other.Measure(truth).v_rsw, truth.v_rsw + velocity_offset);
  NavigationErrors saved(spec, 7);
  saved.Measure(truth);
  NavigationErrors loaded;
  loaded.LoadState(saved.SaveState());
  EXPECT_EQ(loaded.Measure(truth).r_rsw, saved.Measure(truth).r_rsw);
  EXPECT_THROW(loaded.LoadState("garbage"), InputError);
  // Without errors the measurement is the truth, bit for bit.
  NavigationErrors off(NavigationErrorSpec(), 42);
  EXPECT_FALSE(off.active());
  EXPECT_EQ(off.Measure(truth).r_rsw, truth.r_rsw);
  EXPECT_EQ(off.Measure(truth).q_rsw_body.coeffs(), truth.q_rsw_body.coeffs());
}

// The navigation keys in degrees were renamed to carry their unit; a file with the old names
// still loads, to the same values, and names the new key in its notice; both names at once is
// refused.
TEST(TankerFaults, NavigationKeysReadUnderTheirOldNamesToo) {
  const char* const renamed[][2] = {{"attitude_noise_deg", "attitude_noise"},
                                    {"rate_noise_deg_s", "rate_noise"},
                                    {"attitude_bias_deg", "attitude_bias"},
                                    {"rate_bias_deg_s", "rate_bias"}};
  const auto read = [](const std::string& navigation) {
    const ConfigNode root = ConfigNode::Parse("faults:\n  navigation: {" + navigation + "}\n", "old.yaml");
    FaultsSpec f;
    ReadFaultsSpec(root, &f);
    root.RequireAllKeysUsed();
    return f.navigation;
  };
  for (const auto& names : renamed) {
    const std::string new_name = names[0], old_name = names[1];
    ::testing::internal::CaptureStderr();
    const NavigationErrorSpec from_old = read(old_name + ": 0.03");
    const std::string notice = ::testing::internal::GetCapturedStderr();
    const NavigationErrorSpec from_new = read(new_name + ": 0.03");
    EXPECT_EQ(from_old.attitude_noise_deg, from_new.attitude_noise_deg) << old_name;
    EXPECT_EQ(from_old.rate_noise_deg_s, from_new.rate_noise_deg_s) << old_name;
    EXPECT_EQ(from_old.attitude_bias_deg, from_new.attitude_bias_deg) << old_name;
    EXPECT_EQ(from_old.rate_bias_deg_s, from_new.rate_bias_deg_s) << old_name;
    EXPECT_TRUE(AnyNavigationError(from_old)) << old_name;
    EXPECT_NE(notice.find("faults.navigation." + old_name), std::string::npos) << notice;
    EXPECT_NE(notice.find("faults.navigation." + new_name), std::string::npos) << notice;
    EXPECT_EQ(std::count(notice.begin(), notice.end(), '\n'), 1) << notice;
    EXPECT_THROW(read(old_name + ": 0.03, " + new_name + ": 0.03"), InputError) << old_name;
  }
  // The written section uses the new names only.
  FaultsSpec f;
  f.navigation.rate_bias_deg_s = 0.001;
  const std::string yaml = FaultsSpecToYaml(f);
  EXPECT_NE(yaml.find("rate_bias_deg_s: 0.001"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("rate_bias:"), std::string::npos) << yaml;
}

TEST(TankerFaults, TheSectionReadsWritesAndReadsBack) {
  const ConfigNode root = ConfigNode::Parse(
      "faults:\n"
      "  navigation: {position_noise: 0.01, attitude_bias_deg: 0.05}\n"
      "  thrusters:\n"
      "    thrust_scale: 0.8\n"
      "    misalignment_deg: [0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2]\n"
      "    failed_off: [{thruster: 0, from: 0}]\n"
      "    stuck_on: [{thruster: 3, start: 100, end: 110}]\n"
      "  mass: {dry_mass: 0.1, inertia: 0.1}\n"
      "  slosh: {damping_scale: 0.5, table: builtin:sp106}\n"
      "  orbit_model: two_body\n",
      "faults.yaml");
  FaultsSpec f;
  ReadFaultsSpec(root, &f);
  root.RequireAllKeysUsed();
  EXPECT_TRUE(AnyFault(f));
  EXPECT_DOUBLE_EQ(f.navigation.position_noise, 0.01);
  EXPECT_DOUBLE_EQ(f.thrusters.thrust_scale[7], 0.8);
  EXPECT_DOUBLE_EQ(f.thrusters.misalignment_deg[11], 2.0);
  ASSERT_EQ(f.thrusters.stuck_on.size(), 1u);
  EXPECT_DOUBLE_EQ(f.thrusters.stuck_on[0].end, 110.0);
  EXPECT_EQ(f.slosh.table, "builtin:sp106");
  EXPECT_EQ(BuildTruthTankerModel(ThrusterTanker(), f).spec.orbit.model, OrbitModelKind::kTwoBody);
  EXPECT_EQ(BuildTruthTankerModel(ThrusterTanker(), f).spec.slosh.table_path, "builtin:sp106");
  const ConfigNode written = ConfigNode::Parse(FaultsSpecToYaml(f), "written");
  FaultsSpec back;
  ReadFaultsSpec(written, &back);
  written.RequireAllKeysUsed();
  EXPECT_EQ(FaultsSpecToYaml(back), FaultsSpecToYaml(f));
  // The neutral spec writes and reads back neutral.
  FaultsSpec neutral;
  ReadFaultsSpec(ConfigNode::Parse(FaultsSpecToYaml(FaultsSpec()), "neutral"), &neutral);
  EXPECT_FALSE(AnyFault(neutral));
}

TEST(TankerFaults, RangedTimesAreDrawnPerEpisodeFromTheirOwnStream) {
  const ConfigNode root = ConfigNode::Parse(
      "faults:\n"
      "  thrusters:\n"
      "    failed_off: [{thruster: 2, from: [200, 600]}, {thruster: 5, from: 30}]\n"
      "    stuck_on: [{thruster: 3, start: [100, 400], duration: 60}, {thruster: 8, start: 7}]\n",
      "faults.yaml");
  FaultsSpec f;
  ReadFaultsSpec(root, &f);
  root.RequireAllKeysUsed();
  EXPECT_TRUE(AnyDrawnThrusterFault(f.thrusters));
  // The file's text reads back to the same spec, and a fixed record keeps its old text.
  FaultsSpec back;
  ReadFaultsSpec(ConfigNode::Parse(FaultsSpecToYaml(f), "written"), &back);
  EXPECT_EQ(FaultsSpecToYaml(back), FaultsSpecToYaml(f));
  EXPECT_NE(FaultsSpecToYaml(f).find("from: [200, 600]"), std::string::npos) << FaultsSpecToYaml(f);
  EXPECT_NE(FaultsSpecToYaml(f).find("{thruster: 8, start: 7}"), std::string::npos) << FaultsSpecToYaml(f);

  TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), f);
  double lowest = 1e9, highest = 0.0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    DrawThrusterFaultTimes(f.thrusters, seed, &truth.thruster_faults);
    const ThrusterFaultModel& drawn = truth.thruster_faults;
    EXPECT_GE(drawn.failed_from[2], 200.0);
    EXPECT_LT(drawn.failed_from[2], 600.0);
    lowest = std::min(lowest, drawn.failed_from[2]);
    highest = std::max(highest, drawn.failed_from[2]);
    EXPECT_EQ(drawn.failed_from[5], 30.0);
    ASSERT_EQ(drawn.stuck_on.size(), 2u);
    EXPECT_GE(drawn.stuck_on[0].start, 100.0);
    EXPECT_LT(drawn.stuck_on[0].start, 400.0);
    EXPECT_DOUBLE_EQ(drawn.stuck_on[0].end - drawn.stuck_on[0].start, 60.0);
    EXPECT_EQ(drawn.stuck_on[1].start, 7.0);
    EXPECT_EQ(drawn.stuck_on[1].end, std::numeric_limits<double>::infinity());  // stuck for good
    // The same seed draws the same times; the generator is the episode's own (another seed,
    // other times).
    ThrusterFaultModel again = drawn;
    DrawThrusterFaultTimes(f.thrusters, seed, &again);
    EXPECT_EQ(again.failed_from, drawn.failed_from);
    EXPECT_EQ(again.stuck_on[0].start, drawn.stuck_on[0].start);
  }
  EXPECT_LT(lowest, 210.0);  // 400 uniform draws cover the range
  EXPECT_GT(highest, 590.0);
}

TEST(TankerFaults, AThrusterStuckForGoodFiresToTheEnd) {
  FaultsSpec faults;
  faults.thrusters.stuck_on.push_back({4, 1.0});
  const TankerModel truth = BuildTruthTankerModel(ThrusterTanker(), faults);
  TankerState state;
  for (int k = 0; k < 200; ++k) {
    TankerStepOutput out;
    StepTanker(truth, TankerWrench::Zero(), &state, &out);
    EXPECT_EQ(out.pwm.on_time(4), k == 0 ? 0.0 : truth.spec.integrator.control_step) << "step " << k;
  }
}

TEST(TankerFaults, BadValuesNameTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"faults:\n  navigation: {position_noise: -1}\n", "faults.navigation.position_noise"},
      {"faults:\n  thrusters: {thrust_scale: [1, 1, 1, 3, 1, 1, 1, 1, 1, 1, 1, 1]}\n", "faults.thrusters.thrust_scale[3]"},
      {"faults:\n  thrusters: {thrust_scale: [1, 1]}\n", "faults.thrusters.thrust_scale"},
      {"faults:\n  thrusters: {failed_off: [{thruster: 12, from: 0}]}\n", "faults.thrusters.failed_off[0].thruster"},
      {"faults:\n  thrusters: {stuck_on: [{thruster: 1, start: 5, end: 4}]}\n", "faults.thrusters.stuck_on[0].end"},
      {"faults:\n  thrusters: {failed_off: [{thruster: 2, from: [600, 200]}]}\n", "faults.thrusters.failed_off[0].from"},
      {"faults:\n  thrusters: {failed_off: [{thruster: 2, from: [-1, 200]}]}\n", "faults.thrusters.failed_off[0].from[0]"},
      {"faults:\n  thrusters: {failed_off: [{thruster: 2, from: [1, 2, 3]}]}\n", "faults.thrusters.failed_off[0].from"},
      {"faults:\n  thrusters: {stuck_on: [{thruster: 1, start: [5, 50], end: 40}]}\n", "faults.thrusters.stuck_on[0].end"},
      {"faults:\n  thrusters: {stuck_on: [{thruster: 1, start: 5, end: 40, duration: 3}]}\n", "faults.thrusters.stuck_on[0]"},
      {"faults:\n  thrusters: {stuck_on: [{thruster: 1, start: 5, duration: 0}]}\n", "faults.thrusters.stuck_on[0].duration"},
      {"faults:\n  mass: {dry_mass: -0.7}\n", "faults.mass.dry_mass"},
      {"faults:\n  slosh: {damping_scale: 0}\n", "faults.slosh.damping_scale"},
      {"faults:\n  navigation: {position_noise: .nan}\n", "faults.navigation.position_noise"},
      {"faults:\n  orbit_model: kepler\n", "faults.orbit_model"},
  };
  for (const auto& [text, field] : cases) {
    const ConfigNode root = ConfigNode::Parse(text, "faults.yaml");
    FaultsSpec f;
    EXPECT_THAT([&] { ReadFaultsSpec(root, &f); }, ::testing::ThrowsMessage<InputError>(HasSubstr(field))) << text;
  }
  const ConfigNode unknown = ConfigNode::Parse("faults:\n  thrusters: {thrust_scal: 0.8}\n", "faults.yaml");
  FaultsSpec f;
  ReadFaultsSpec(unknown, &f);
  EXPECT_THAT([&] { unknown.RequireAllKeysUsed(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("faults.thrusters.thrust_scal")));
  EXPECT_THROW(LoadFaultsFile("/nonexistent/faults.yaml"), InputError);
}

}  // namespace
}  // namespace sloshdock::dynamics
