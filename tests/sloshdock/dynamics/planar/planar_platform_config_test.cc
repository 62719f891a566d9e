// Reading the planar lab platform from YAML: the shipped default config mirrors the spec's
// in-class defaults, and every bad value is rejected with a message naming its field.
#include "sloshdock/dynamics/planar/planar_platform_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/planar/planar_platform_yaml.h"

namespace sloshdock::dynamics {
namespace {

using testing::HasSubstr;

constexpr double kDegToRad = M_PI / 180.0;

std::string DefaultConfigPath() {
  return std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/planar_platform.yaml";
}

// A valid spec that differs from the defaults in every field, so that reading the default
// file into it proves each field is present in the file.
PlanarPlatformSpec PoisonedSpec() {
  PlanarPlatformSpec spec;
  spec.mass = 11.0;
  spec.inertia = 0.4;
  spec.floor_length_x = 6.0;
  spec.floor_length_y = 4.0;
  spec.control_step = 0.2;
  spec.max_substep = 0.02;
  spec.stability.position_tolerance = 0.06;
  spec.stability.speed_tolerance = 0.2;
  spec.stability.angle_tolerance_deg = 6.0;
  spec.stability.rate_tolerance_deg = 2.0;
  spec.thrusters.max_thrust = 2.0;
  spec.thrusters.arm = 0.2;
  spec.thrusters.min_on_time = 0.02;
  spec.thrusters.min_impulse_policy = MinImpulsePolicy::kExact;
  PlanarLabEffectsSpec& lab = spec.lab_effects;
  lab.measurement_noise = !lab.measurement_noise;
  lab.position_noise_std = 2e-3;
  lab.angle_noise_std_deg = 0.2;
  lab.measurement_rate = 120.0;
  lab.actuation_delay = !lab.actuation_delay;
  lab.delay = 0.03;
  lab.floor_slope = !lab.floor_slope;
  lab.slope_mode = PlanarSlopeMode::kFixed;
  lab.slope_acceleration = 1e-3;
  lab.slope_direction_deg = 45.0;
  return spec;
}

void ExpectSpecsEqual(const PlanarPlatformSpec& a, const PlanarPlatformSpec& b) {
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.floor_length_x, b.floor_length_x);
  EXPECT_EQ(a.floor_length_y, b.floor_length_y);
  EXPECT_EQ(a.control_step, b.control_step);
  EXPECT_EQ(a.max_substep, b.max_substep);
  EXPECT_EQ(a.stability.position_tolerance, b.stability.position_tolerance);
  EXPECT_EQ(a.stability.speed_tolerance, b.stability.speed_tolerance);
  EXPECT_EQ(a.stability.angle_tolerance_deg, b.stability.angle_tolerance_deg);
  EXPECT_EQ(a.stability.rate_tolerance_deg, b.stability.rate_tolerance_deg);
  EXPECT_EQ(a.thrusters.max_thrust, b.thrusters.max_thrust);
  EXPECT_EQ(a.thrusters.arm, b.thrusters.arm);
  EXPECT_EQ(a.thrusters.min_on_time, b.thrusters.min_on_time);
  EXPECT_EQ(a.thrusters.min_impulse_policy, b.thrusters.min_impulse_policy);
  EXPECT_EQ(a.lab_effects.measurement_noise, b.lab_effects.measurement_noise);
  EXPECT_EQ(a.lab_effects.position_noise_std, b.lab_effects.position_noise_std);
  EXPECT_EQ(a.lab_effects.angle_noise_std_deg, b.lab_effects.angle_noise_std_deg);
  EXPECT_EQ(a.lab_effects.measurement_rate, b.lab_effects.measurement_rate);
  EXPECT_EQ(a.lab_effects.actuation_delay, b.lab_effects.actuation_delay);
  EXPECT_EQ(a.lab_effects.delay, b.lab_effects.delay);
  EXPECT_EQ(a.lab_effects.floor_slope, b.lab_effects.floor_slope);
  EXPECT_EQ(a.lab_effects.slope_mode, b.lab_effects.slope_mode);
  EXPECT_EQ(a.lab_effects.slope_acceleration, b.lab_effects.slope_acceleration);
  EXPECT_EQ(a.lab_effects.slope_direction_deg, b.lab_effects.slope_direction_deg);
}

TEST(PlanarPlatformConfigTest, PoisonedSpecDiffersFromDefaultsAndIsValid) {
  // Guards the next test: it is only meaningful if every poisoned field differs.
  const PlanarPlatformSpec poisoned = PoisonedSpec();
  const PlanarPlatformSpec defaults;
  EXPECT_NO_THROW(ValidatePlanarPlatformSpec(poisoned));
  EXPECT_NE(poisoned.mass, defaults.mass);
  EXPECT_NE(poisoned.lab_effects.slope_mode, defaults.lab_effects.slope_mode);
  EXPECT_NE(poisoned.thrusters.min_impulse_policy, defaults.thrusters.min_impulse_policy);
  EXPECT_NE(poisoned.lab_effects.measurement_noise, defaults.lab_effects.measurement_noise);
}

TEST(PlanarPlatformConfigTest, DefaultFileHoldsEveryFieldWithItsDefault) {
  const ConfigNode root = ConfigNode::LoadFile(DefaultConfigPath());
  PlanarPlatformSpec spec = PoisonedSpec();
  ReadPlanarPlatformSpec(root, &spec);
  ExpectSpecsEqual(spec, PlanarPlatformSpec{});
  EXPECT_NO_THROW(PlanarPlatformModel{spec});
}

TEST(PlanarPlatformConfigTest, DefaultFileHasNoUnknownKeys) {
  // Read the file as `sloshdock simulate` does: this module's sections, then the CLI's.
  const ConfigNode root = ConfigNode::LoadFile(DefaultConfigPath());
  PlanarPlatformSpec spec;
  ReadPlanarPlatformSpec(root, &spec);
  PlanarVector x0 = PlanarVector::Zero();
  ReadPlanarInitialState(root, spec, &x0);
  std::string vehicle;
  root.ReadChoice("vehicle", {"planar", "docking"}, &vehicle);
  EXPECT_EQ(vehicle, "planar");
  const ConfigNode simulation = root.Child("simulation");
  double duration = 0.0;
  simulation.Read("duration", &duration);
  std::string actuation = "thrusters";
  simulation.ReadChoice("actuation", {"thrusters", "ideal"}, &actuation);
  EXPECT_NO_THROW(ParsePlanarActuation(simulation.PathOf("actuation"), actuation));
  int seed = 0;
  simulation.Read("seed", &seed);
  const std::vector<ConfigNode> commands = root.Sequence("commands");
  EXPECT_FALSE(commands.empty());
  for (const ConfigNode& command : commands) {
    double start = 0.0;
    double end = 0.0;
    Eigen::Vector3d value;
    command.Read("start", &start);
    command.Read("end", &end);
    EXPECT_LT(start, end);
    EXPECT_TRUE(command.Has("action") != command.Has("wrench"));
    command.Read("action", &value);
    command.Read("wrench", &value);
  }
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
}

// The resolved-config writer (planar_platform_yaml.h) and this reader must agree on every key.
TEST(PlanarPlatformConfigTest, WrittenYamlReadsBackToTheSameSpec) {
  PlanarPlatformSpec odd = PoisonedSpec();
  odd.mass = 0.1 + 0.2;  // not short in decimal: needs all 17 digits
  odd.lab_effects.slope_direction_deg = -1.0 / 3.0;
  // Each read starts from a spec that differs in every field from the one written.
  const std::vector<std::pair<PlanarPlatformSpec, PlanarPlatformSpec>> cases = {
      {PlanarPlatformSpec{}, PoisonedSpec()}, {PoisonedSpec(), PlanarPlatformSpec{}},
      {odd, PlanarPlatformSpec{}}};
  for (const auto& [written, start] : cases) {
    const std::string yaml = PlanarPlatformSpecToYaml(written);
    const ConfigNode root = ConfigNode::Parse(yaml, "written");
    PlanarPlatformSpec read = start;
    ReadPlanarPlatformSpec(root, &read);
    ExpectSpecsEqual(read, written);
    EXPECT_NO_THROW(root.RequireAllKeysUsed()) << yaml;
  }
}

TEST(PlanarPlatformConfigTest, InitialStateIsReadInDegreesAndStoredInRadians) {
  const ConfigNode root = ConfigNode::Parse(
      "initial_state: {position: [-1.5, 0.75], angle_deg: 30.0, velocity: [0.02, -0.01], "
      "rate_deg: -4.0}\n",
      "test");
  const PlanarPlatformSpec spec;
  PlanarVector x0 = PlanarVector::Constant(7.0);
  ReadPlanarInitialState(root, spec, &x0);
  EXPECT_EQ(x0(0), -1.5);
  EXPECT_EQ(x0(1), 0.75);
  EXPECT_NEAR(x0(2), 30.0 * kDegToRad, 1e-15);
  EXPECT_EQ(x0(3), 0.02);
  EXPECT_EQ(x0(4), -0.01);
  EXPECT_NEAR(x0(5), -4.0 * kDegToRad, 1e-15);

  // Absent keys keep their values.
  PlanarVector kept = PlanarVector::Constant(0.5);
  ReadPlanarInitialState(ConfigNode::Parse("initial_state: {angle_deg: 10.0}\n", "test"), spec,
                         &kept);
  EXPECT_EQ(kept(0), 0.5);
  EXPECT_EQ(kept(5), 0.5);
  EXPECT_NEAR(kept(2), 10.0 * kDegToRad, 1e-15);
}

TEST(PlanarPlatformConfigTest, AbsentSectionsKeepTheDefaults) {
  PlanarPlatformSpec spec;
  ReadPlanarPlatformSpec(ConfigNode::Parse("vehicle: planar\n", "test"), &spec);
  ExpectSpecsEqual(spec, PlanarPlatformSpec{});
}

// Reads `text` and returns the InputError message ("" if nothing was thrown).
std::string ErrorOf(const std::string& text) {
  try {
    const ConfigNode root = ConfigNode::Parse(text, "test");
    PlanarPlatformSpec spec;
    ReadPlanarPlatformSpec(root, &spec);
    PlanarVector x0 = PlanarVector::Zero();
    ReadPlanarInitialState(root, spec, &x0);
    root.RequireAllKeysUsed();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(PlanarPlatformConfigTest, BadValuesNameTheirField) {
  struct Case {
    const char* yaml;
    std::vector<std::string> message_parts;
  };
  const std::vector<Case> cases = {
      {"platform: {mass: -10.0}", {"platform.mass", FormatNumber(-10.0), "> 0"}},
      {"platform: {mass: .nan}", {"platform.mass", "nan"}},
      {"platform: {inertia: 0.0}", {"platform.inertia", "> 0"}},
      {"platform: {floor_length_y: -3}", {"platform.floor_length_y"}},
      {"platform: {max_substep: 0.2}", {"platform.max_substep", "0.2", "(0, 0.1]"}},
      {"platform: {control_step: 0.0}", {"platform.control_step"}},
      {"platform: {angle_tolerance_deg: 200}",
       {"platform.angle_tolerance_deg", FormatNumber(200.0), FormatNumber(180.0)}},
      {"platform: {speed_tolerance: -0.1}", {"platform.speed_tolerance"}},
      {"platform: {mass: heavy}", {"platform.mass", "not a number"}},
      {"thrusters: {max_thrust: -1.0}", {"thrusters.max_thrust"}},
      {"thrusters: {min_on_time: 0.5}", {"thrusters.min_on_time", "0.5", "[0, 0.1]"}},
      {"thrusters: {min_impulse_policy: sometimes}", {"thrusters.min_impulse_policy", "sometimes"}},
      {"lab_effects: {slope_acceleration: 0.1}", {"lab_effects.slope_acceleration", "0.1", "0.05"}},
      {"lab_effects: {slope_acceleration: -1e-3}", {"lab_effects.slope_acceleration"}},
      {"lab_effects: {slope_direction_deg: 400}",
       {"lab_effects.slope_direction_deg", FormatNumber(400.0), FormatNumber(360.0)}},
      {"lab_effects: {slope_mode: tilted}", {"lab_effects.slope_mode", "tilted", "fixed, random"}},
      {"lab_effects: {delay: 0.1}", {"lab_effects.delay", "[0, 0.1)"}},
      {"lab_effects: {delay: -0.01}", {"lab_effects.delay"}},
      {"lab_effects: {measurement_rate: 10}",
       {"lab_effects.measurement_rate", FormatNumber(10.0), FormatNumber(2.0 / 0.1)}},
      {"lab_effects: {position_noise_std: -1e-3}", {"lab_effects.position_noise_std"}},
      {"lab_effects: {angle_noise_std_deg: .inf}", {"lab_effects.angle_noise_std_deg"}},
      {"lab_effects: {measurement_noise: maybe}", {"lab_effects.measurement_noise", "boolean"}},
      {"lab_effects: {delays: 0.02}", {"lab_effects.delays", "unknown key"}},
      {"platform: 3", {"platform", "map"}},
      {"initial_state: {position: [3.0, 0.0]}",
       {"initial_state.position[0]", FormatNumber(3.0), "[-2.5, 2.5]"}},
      {"initial_state: {position: [0.0, -1.6]}", {"initial_state.position[1]", "[-1.5, 1.5]"}},
      {"initial_state: {position: [0.0, 0.0, 0.0]}", {"initial_state.position", "exactly 2"}},
      {"initial_state: {angle_deg: .nan}", {"initial_state.angle_deg"}},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.yaml);
    EXPECT_FALSE(message.empty()) << "accepted: " << c.yaml;
    for (const std::string& part : c.message_parts) {
      EXPECT_THAT(message, HasSubstr(part)) << "for: " << c.yaml;
    }
  }
}

TEST(PlanarPlatformConfigTest, RangesFollowTheControlStep) {
  // A longer control step admits a longer delay and fewer frames per second.
  EXPECT_EQ(ErrorOf("platform: {control_step: 0.5}\nlab_effects: {delay: 0.3, "
                    "measurement_rate: 10}"),
            "");
  EXPECT_THAT(ErrorOf("platform: {control_step: 0.5}\nlab_effects: {delay: 0.5}"),
              HasSubstr("[0, 0.5)"));
}

TEST(PlanarPlatformConfigTest, ActuationChoiceNamesTheField) {
  EXPECT_EQ(ParsePlanarActuation("simulation.actuation", "ideal"), PlanarActuation::kIdeal);
  EXPECT_EQ(ParsePlanarActuation("simulation.actuation", ToString(PlanarActuation::kThrusters)),
            PlanarActuation::kThrusters);
  try {
    ParsePlanarActuation("simulation.actuation", "magic");
    FAIL() << "an unknown actuation was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("simulation.actuation"));
    EXPECT_THAT(error.what(), HasSubstr("thrusters, ideal"));
  }
}

}  // namespace
}  // namespace sloshdock::dynamics
