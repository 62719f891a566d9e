// The slosh parameters against their sources: the reference table rows, the spherical-cap
// volume, and the SP-106 correlation evaluated independently here.
#include "sloshdock/dynamics/slosh/slosh_params.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::dynamics {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SpherePendulumTable, BuiltInTableIsTheReferenceFile) {
  const std::string repo_copy =
      ReadText(std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/reference/sphere_pendulum_first_mode.csv");
  ASSERT_FALSE(repo_copy.empty());
  const SpherePendulumTable from_file = SpherePendulumTable::Parse(repo_copy, "repo copy");
  const SpherePendulumTable& built_in = SpherePendulumTable::BuiltIn();
  ASSERT_EQ(built_in.rows().size(), from_file.rows().size());
  ASSERT_EQ(built_in.rows().size(), 14u);
  // Row by row the same numbers: the compiled-in table is the repository's data file.
  for (std::size_t i = 0; i < built_in.rows().size(); ++i) {
    EXPECT_EQ(built_in.rows()[i].volume_fraction, from_file.rows()[i].volume_fraction) << i;
    EXPECT_EQ(built_in.rows()[i].slosh_mass_fraction, from_file.rows()[i].slosh_mass_fraction) << i;
    EXPECT_EQ(built_in.rows()[i].length_over_radius, from_file.rows()[i].length_over_radius) << i;
  }
}

TEST(SpherePendulumTable, InterpolatesLinearlyBetweenRowsAndHitsRowsExactly) {
  const SpherePendulumTable& table = SpherePendulumTable::BuiltIn();
  // docs/physics.md 4: 50 % volume fill gives m1/mL = 0.580 and L1/R = 0.641.
  EXPECT_DOUBLE_EQ(table.SloshMassFraction(0.5), 0.580);
  EXPECT_DOUBLE_EQ(table.LengthOverRadius(0.5), 0.641);
  for (std::size_t i = 0; i + 1 < table.rows().size(); ++i) {
    const SpherePendulumRow& lo = table.rows()[i];
    const SpherePendulumRow& hi = table.rows()[i + 1];
    const double mid = 0.5 * (lo.volume_fraction + hi.volume_fraction);
    EXPECT_NEAR(table.SloshMassFraction(mid), 0.5 * (lo.slosh_mass_fraction + hi.slosh_mass_fraction), 1e-14);
    EXPECT_NEAR(table.LengthOverRadius(mid), 0.5 * (lo.length_over_radius + hi.length_over_radius), 1e-14);
  }
  // Outside the tabulated range the end rows hold.
  EXPECT_DOUBLE_EQ(table.SloshMassFraction(0.001), table.rows().front().slosh_mass_fraction);
  EXPECT_DOUBLE_EQ(table.LengthOverRadius(0.999), table.rows().back().length_over_radius);
}

TEST(SpherePendulumTable, PendulumReproducesTheTabulatedFrequencyParameter) {
  // The table's own consistency: omega1^2 R / a = R / L1 for a pendulum of length L1.
  for (const SpherePendulumRow& row : SpherePendulumTable::BuiltIn().rows()) {
    EXPECT_NEAR(row.frequency_parameter * row.length_over_radius, 1.0, 0.01)
        << "volume fraction " << row.volume_fraction;
  }
}

TEST(SpherePendulumTable, MalformedTablesAreRejectedWithTheLine) {
  static const std::string kHeader =
      "fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R\n";
  EXPECT_THAT([] { SpherePendulumTable::Parse(kHeader + "0.1,0.2,0.3\n", "t.csv"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("t.csv line 2")));
  EXPECT_THAT([] { SpherePendulumTable::Parse(kHeader + "0.1,0.5,1,1,1\n0.2,0.4,1,1,1\n", "t.csv"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("must increase")));
  EXPECT_THAT([] { SpherePendulumTable::Parse(kHeader + "0.1,x,1,1,1\n", "t.csv"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("'x' is not a number")));
  EXPECT_THROW(SpherePendulumTable::LoadFile("/nonexistent/table.csv"), InputError);
}

TEST(SloshDamping, FillHeightInvertsTheSphericalCapVolume) {
  for (double fraction : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double radius = 0.5;
    const double h = SphereFillHeight(radius, fraction);
    const double volume = M_PI * h * h * (3.0 * radius - h) / 3.0;
    EXPECT_NEAR(volume / (4.0 / 3.0 * M_PI * radius * radius * radius), fraction, 1e-14);
  }
  EXPECT_NEAR(SphereFillHeight(0.5, 0.5), 0.5, 1e-14);
  // Against the table's own fill-height column.
  for (const SpherePendulumRow& row : SpherePendulumTable::BuiltIn().rows()) {
    EXPECT_NEAR(SphereFillHeight(1.0, row.volume_fraction) / 2.0, row.fill_height_over_diameter, 2e-3);
  }
}

TEST(SloshDamping, Sp106CorrelationEvaluatedIndependently) {
  const double radius = 0.5, nu = 0.1 / 900.0, a = 0.03;
  const double b = 1e4 * nu / (std::pow(1.0, 1.5) * std::sqrt(a));
  // Half full: h = R, both branches give 0.131 B^0.359.
  EXPECT_NEAR(SphereSloshDampingRatio(radius, nu, radius, a),
              0.131 * std::pow(b, 0.359) / (2 * M_PI), 1e-15);
  // Shallow (h/R = 0.6) and deep (h/R = 1.6) branches.
  EXPECT_NEAR(SphereSloshDampingRatio(radius, nu, 0.3, a),
              0.131 * std::pow(b, 0.359) / 0.6 / (2 * M_PI), 1e-15);
  EXPECT_NEAR(SphereSloshDampingRatio(radius, nu, 0.8, a),
              0.131 * std::pow(b, 0.359) * (1 + 0.46 * 0.4) / (1.46 * 0.4) / (2 * M_PI), 1e-15);
  // Floors and clamps.
  EXPECT_DOUBLE_EQ(SphereSloshDampingRatio(radius, nu, radius, 0.0),
                   SphereSloshDampingRatio(radius, nu, radius, 1e-3));
  EXPECT_DOUBLE_EQ(SphereSloshDampingRatio(radius, nu, 0.999 * 2 * radius, a), 0.3);
  EXPECT_DOUBLE_EQ(SphereSloshDampingRatio(radius, 1e-12, radius, a), 0.005);
}

TEST(SloshParams, MassSplitAndHingeCoefficientFollowTheModel) {
  SloshSpec spec;
  spec.fill = 0.5;
  const SloshParams p = BuildSloshParams(spec, 0.03, "tank");
  const double liquid = 900.0 * 0.5 * 4.0 / 3.0 * M_PI * 0.125;
  EXPECT_NEAR(p.liquid_mass, liquid, 1e-12);
  EXPECT_NEAR(p.slosh_mass, 0.580 * liquid, 1e-12);
  EXPECT_NEAR(p.fixed_mass + p.slosh_mass, liquid, 1e-12);
  EXPECT_NEAR(p.pendulum_length, 0.641 * 0.5, 1e-15);
  EXPECT_NEAR(p.hinge_damping, 2.0 * p.damping_ratio * p.slosh_mass * p.pendulum_length *
                                   p.pendulum_length * std::sqrt(0.03 / p.pendulum_length), 1e-14);
  // docs/physics.md 3: R = 0.5 m gives 47-424 kg of liquid over 10-90 % fill.
  spec.fill = 0.1;
  EXPECT_NEAR(BuildSloshParams(spec, 0.03, "tank").liquid_mass, 47.1, 0.1);
  spec.fill = 0.9;
  EXPECT_NEAR(BuildSloshParams(spec, 0.03, "tank").liquid_mass, 424.1, 0.1);
  // Overrides and the rigid model.
  spec.damping_ratio = 0.02;
  EXPECT_DOUBLE_EQ(BuildSloshParams(spec, 0.03, "tank").damping_ratio, 0.02);
  spec.model = SloshModelKind::kRigid;
  const SloshParams rigid = BuildSloshParams(spec, 0.03, "tank");
  EXPECT_EQ(rigid.slosh_mass, 0.0);
  EXPECT_NEAR(rigid.fixed_mass, rigid.liquid_mass, 1e-12);
}

TEST(SloshParams, BadInputNamesFieldValueAndRange) {
  SloshSpec spec;
  spec.fill = 1.2;
  EXPECT_THAT([&] { BuildSloshParams(spec, 0.03, "tank"); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::HasSubstr("field 'tank.fill' = 1.2 is out of range: allowed (0, 1)")));
  spec.fill = 0.5;
  spec.radius = std::nan("");
  EXPECT_THAT([&] { BuildSloshParams(spec, 0.03, "tank"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("'tank.radius' = nan")));
  spec.radius = 0.5;
  spec.damping_ratio = 2.0;
  EXPECT_THAT([&] { BuildSloshParams(spec, 0.03, "tank"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("tank.damping_ratio")));
  EXPECT_THROW(ParseSloshModelKind("tank.slosh_model", "foam"), InputError);
}

}  // namespace
}  // namespace sloshdock::dynamics
