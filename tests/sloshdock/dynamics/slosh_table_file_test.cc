// A calibrated equivalent-pendulum table loaded from a file (tank.slosh_table): the optional
// damping_ratio column, interpolation between rows, the model built from YAML with it, the
// precedence of an explicit tank.damping_ratio, the SP-106 fallback of a five-column file, and
// one-line errors naming the file for bad files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"

namespace sloshdock::dynamics {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr const char* kHeader5 =
    "fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R";
constexpr const char* kHeader6 =
    "fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R,"
    "damping_ratio";

// A calibrated table far from the built-in one (m1/mL 0.580 and L1/R 0.641 at half fill).
const std::string kTable6 = std::string("# calibrated: a test table\n") + kHeader6 + "\n" +
                            "0.30,0.2160,1.263,0.30,0.80,0.02\n"
                            "0.50,0.5000,1.560,0.20,0.70,0.04\n"
                            "0.70,0.7840,2.143,0.10,0.60,0.06\n";
const std::string kTable5 = std::string(kHeader5) + "\n" +
                            "0.30,0.2160,1.263,0.30,0.80\n"
                            "0.50,0.5000,1.560,0.20,0.70\n";

class SloshTableFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sloshdock_slosh_table_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `text` to dir_/name and returns its path.
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // The tanker spec of a YAML file in dir_ holding `yaml`, read as a config file would be.
  TankerSpec ReadYaml(const std::string& yaml) {
    const std::string path = Write("tanker.yaml", yaml);
    const ConfigNode root = ConfigNode::LoadFile(path);
    TankerSpec spec;
    ReadTankerSpec(root, &spec, dir_.string());
    root.RequireAllKeysUsed();
    return spec;
  }

  fs::path dir_;
};

// Linear interpolation between two table values at volume fraction v.
double Lerp(double v, double v0, double y0, double v1, double y1) {
  return y0 + (v - v0) / (v1 - v0) * (y1 - y0);
}

TEST_F(SloshTableFile, SixColumnTableInterpolatesEveryColumnBetweenRows) {
  const SpherePendulumTable table = SpherePendulumTable::LoadFile(Write("t6.csv", kTable6));
  ASSERT_TRUE(table.has_damping_ratio());
  ASSERT_EQ(table.rows().size(), 3u);
  // Between the first two rows, and on a row.
  const double v = 0.3;
  EXPECT_NEAR(table.SloshMassFraction(v), Lerp(v, 0.216, 0.30, 0.5, 0.20), 1e-15);
  EXPECT_NEAR(table.LengthOverRadius(v), Lerp(v, 0.216, 0.80, 0.5, 0.70), 1e-15);
  EXPECT_NEAR(table.DampingRatio(v), Lerp(v, 0.216, 0.02, 0.5, 0.04), 1e-15);
  EXPECT_DOUBLE_EQ(table.DampingRatio(0.5), 0.04);
  // Outside the tabulated range the end rows hold.
  EXPECT_DOUBLE_EQ(table.DampingRatio(0.9), 0.06);
  // The five-column format stays valid and has no damping column.
  const SpherePendulumTable five = SpherePendulumTable::Parse(kTable5, "five");
  EXPECT_FALSE(five.has_damping_ratio());
  EXPECT_FALSE(SpherePendulumTable::BuiltIn().has_damping_ratio());
}

TEST_F(SloshTableFile, ModelFromYamlUsesTheTableMassLengthAndDamping) {
  Write("t6.csv", kTable6);
  // A path relative to the YAML file's folder, stored absolute.
  const TankerSpec spec = ReadYaml("tank: {fill: 0.3, slosh_table: t6.csv}\n");
  EXPECT_EQ(spec.slosh.table_path, (dir_ / "t6.csv").string());
  const TankerModel model = BuildTankerModel(spec);
  const SloshParams& p = model.slosh;
  const double R = spec.slosh.radius;
  const double liquid_mass = spec.slosh.liquid_density * 0.3 * 4.0 / 3.0 * M_PI * R * R * R;
  const double m1 = Lerp(0.3, 0.216, 0.30, 0.5, 0.20) * liquid_mass;
  const double L1 = Lerp(0.3, 0.216, 0.80, 0.5, 0.70) * R;
  const double zeta = Lerp(0.3, 0.216, 0.02, 0.5, 0.04);
  EXPECT_NEAR(p.slosh_mass, m1, 1e-12 * m1);
  EXPECT_NEAR(p.fixed_mass, liquid_mass - m1, 1e-12 * liquid_mass);
  EXPECT_NEAR(p.pendulum_length, L1, 1e-15);
  EXPECT_NEAR(p.damping_ratio, zeta, 1e-15);
  const double c = 2.0 * zeta * m1 * L1 * L1 * std::sqrt(p.reference_acceleration / L1);
  EXPECT_NEAR(p.hinge_damping, c, 1e-12 * c);

  // The built-in model at the same fill differs (the table is really used).
  TankerSpec built_in = spec;
  built_in.slosh.table_path.clear();
  EXPECT_GT(std::fabs(BuildTankerModel(built_in).slosh.slosh_mass - m1), 0.1 * m1);

  // The resolved YAML names the table and reads back to the same spec; without a table it
  // has no slosh_table line.
  const std::string yaml = TankerSpecToYaml(spec);
  EXPECT_THAT(yaml, HasSubstr("  slosh_table: " + (dir_ / "t6.csv").string() + "\n"));
  TankerSpec back;
  const ConfigNode root = ConfigNode::Parse(yaml, "resolved");
  ReadTankerSpec(root, &back);
  EXPECT_EQ(back.slosh.table_path, spec.slosh.table_path);
  EXPECT_EQ(TankerSpecToYaml(back), yaml);
  EXPECT_THAT(TankerSpecToYaml(built_in), ::testing::Not(HasSubstr("slosh_table")));
}

TEST_F(SloshTableFile, ExplicitDampingRatioWinsOverTheTable) {
  Write("t6.csv", kTable6);
  const TankerSpec spec = ReadYaml("tank: {fill: 0.3, slosh_table: t6.csv, damping_ratio: 0.2}\n");
  const SloshParams p = BuildTankerModel(spec).slosh;
  EXPECT_DOUBLE_EQ(p.damping_ratio, 0.2);
  const double c = 2.0 * 0.2 * p.slosh_mass * p.pendulum_length * p.pendulum_length *
                   std::sqrt(p.reference_acceleration / p.pendulum_length);
  EXPECT_NEAR(p.hinge_damping, c, 1e-12 * c);
}

TEST_F(SloshTableFile, FiveColumnTableFallsBackToSp106Damping) {
  Write("t5.csv", kTable5);
  const TankerSpec spec = ReadYaml("tank: {fill: 0.3, slosh_table: t5.csv}\n");
  const SloshParams p = BuildTankerModel(spec).slosh;
  EXPECT_NEAR(p.slosh_mass / p.liquid_mass, Lerp(0.3, 0.216, 0.30, 0.5, 0.20), 1e-14);
  const double zeta_sp106 =
      SphereSloshDampingRatio(spec.slosh.radius, spec.slosh.liquid_viscosity / spec.slosh.liquid_density,
                              p.fill_height, p.reference_acceleration);
  EXPECT_DOUBLE_EQ(p.damping_ratio, zeta_sp106);
  // The same ratio as the built-in table's model (SP-106 does not depend on the table).
  TankerSpec built_in = spec;
  built_in.slosh.table_path.clear();
  EXPECT_DOUBLE_EQ(BuildTankerModel(built_in).slosh.damping_ratio, zeta_sp106);
}

TEST_F(SloshTableFile, BadFilesAreInputErrorsNamingTheFile) {
  struct Case {
    std::string name;
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"header.csv",
       "fill_height,volume_fraction,freq_param,slosh_mass_fraction,L1\n0.3,0.2,1,0.3,0.8\n"
       "0.5,0.5,1.5,0.2,0.7\n",
       "line 1: header 'fill_height,volume_fraction,freq_param,slosh_mass_fraction,L1' is not "
       "allowed: expected fill_height,volume_fraction,freq_param,slosh_mass_fraction,"
       "pendulum_length_over_R[,damping_ratio[,damping_exponent[,quadratic_damping]]]"},
      {"seventh.csv", std::string(kHeader6) + ",extra\n", "line 1: header"},
      {"ninth.csv", std::string(kHeader6) + ",damping_exponent,quadratic_damping,extra\n", "line 1: header"},
      {"exponent.csv", std::string(kHeader6) + ",damping_exponent\n0.3,0.2,1,0.3,0.8,0.02,0.5\n0.5,0.5,1.5,0.2,0.7,0.04,1.5\n",
       "line 3: damping_exponent = 1.5 is out of range: allowed [0, 1]"},
      {"text.csv", std::string(kHeader6) + "\n0.3,0.2,1,0.3,0.8,0.02\n0.5,0.5,1.5,0.2,abc,0.04\n",
       "line 3: 'abc' is not a number"},
      {"zero_damping.csv", std::string(kHeader6) + "\n0.3,0.2,1,0.3,0.8,0\n0.5,0.5,1.5,0.2,0.7,0.04\n",
       "line 2: damping_ratio = 0 is out of range: allowed (0, 1]"},
      {"big_damping.csv", std::string(kHeader6) + "\n0.3,0.2,1,0.3,0.8,0.02\n0.5,0.5,1.5,0.2,0.7,1.5\n",
       "line 3: damping_ratio = 1.5 is out of range: allowed (0, 1]"},
      {"decreasing.csv", std::string(kHeader5) + "\n0.5,0.5,1.5,0.2,0.7\n0.3,0.2,1,0.3,0.8\n",
       "line 3: volume fractions must increase"},
      {"columns.csv", std::string(kHeader6) + "\n0.3,0.2,1,0.3,0.8\n",
       "line 2: expected 6 columns, got 5"},
      {"one_row.csv", std::string(kHeader5) + "\n0.3,0.2,1,0.3,0.8\n", "fewer than two data rows"},
  };
  for (const Case& c : cases) {
    const std::string path = Write(c.name, c.text);
    EXPECT_THAT([&] { SpherePendulumTable::LoadFile(path); },
                ThrowsMessage<InputError>(AllOf(HasSubstr(path), HasSubstr(c.message))))
        << c.name;
    // Through the model: the field and the path are named as well.
    TankerSpec spec;
    spec.slosh.table_path = path;
    EXPECT_THAT([&] { BuildTankerModel(spec); },
                ThrowsMessage<InputError>(AllOf(HasSubstr("'tank.slosh_table' = '" + path + "'"),
                                                HasSubstr(c.message))))
        << c.name;
  }
  // A missing file.
  TankerSpec spec;
  spec.slosh.table_path = (dir_ / "missing.csv").string();
  EXPECT_THAT([&] { BuildTankerModel(spec); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("'tank.slosh_table'"),
                                              HasSubstr(spec.slosh.table_path),
                                              HasSubstr("cannot be opened"))));
}

}  // namespace
}  // namespace sloshdock::dynamics
