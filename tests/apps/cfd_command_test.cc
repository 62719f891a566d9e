// `sloshdock cfd replay` run as a user would run it. Without OpenFOAM the bad-input checks run
// (a fake OpenFOAM stands in where a program must fail); with it (scripts/setup --with-cfd), a
// CI-sized interFoam case checks the physics: the liquid volume is conserved and the steady force
// under a constant acceleration is the liquid mass times that acceleration, and a resumed run
// finishes the same.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using sloshdock::testing::OpenFoamInstalled;
using ::testing::HasSubstr;

constexpr double kAcceleration = 0.5;   // [m/s^2], body +x
constexpr double kDuration = 6.0;       // [s]

class CfdCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_cfd_"); }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments, const std::string& environment = "") {
    const std::string command = environment + " " + std::string(SLOSHDOCK_CLI_PATH) + " " + arguments + " > " +
                                (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }

  // A recorded run: the tank accelerates at kAcceleration along body +x from rest, the liquid
  // settled aft (its equilibrium under that acceleration), no orbit, no rotation.
  fs::path ConstantAccelerationRun(double fill = 0.5) {
    const fs::path run = dir_ / "run";
    fs::create_directories(run);
    std::ofstream config(run / "resolved_config.yaml");
    config << "orbit:\n  model: inertial\ntank:\n  fill: " << fill << "\n";
    std::ofstream history(run / "history.csv");
    history << "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,qx,qy,qz,q4,wx_body,wy_body,wz_body,fs_x,fs_y,fs_z,"
               "taus_x,taus_y,taus_z,pendulum_ux,pendulum_uy,pendulum_uz\n";
    for (int k = 0; k <= static_cast<int>(kDuration); ++k) {
      const double t = k;
      history << t << "," << 0.5 * kAcceleration * t * t << ",0,0," << kAcceleration * t
              << ",0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,-1,0,0\n";
    }
    return run;
  }

  // Mean of a comparison.csv column over windows ending after `from` [s].
  static double ColumnMean(const fs::path& csv, const std::string& name, double from) {
    std::istringstream in(ReadFile(csv));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) header.push_back(cell);
    const std::size_t column = std::find(header.begin(), header.end(), name) - header.begin();
    double sum = 0.0;
    int count = 0;
    while (std::getline(in, line)) {
      std::vector<double> values;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
      if (values.at(0) > from) {
        sum += values.at(column);
        ++count;
      }
    }
    return count > 0 ? sum / count : NAN;
  }

  fs::path dir_;
};

TEST_F(CfdCommand, BadInputGivesOneLineAndLeavesNoResults) {
  // Not a folder, and a folder without a history.
  EXPECT_EQ(Run("cfd replay --run " + (dir_ / "absent").string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("is not a folder"));
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Run("cfd replay --run " + (dir_ / "empty").string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("holds no history.csv"));
  const std::string one_line = Stderr();
  EXPECT_EQ(std::count(one_line.begin(), one_line.end(), '\n'), 1);

  // A tank without liquid.
  const fs::path run = ConstantAccelerationRun();
  std::ofstream(run / "resolved_config.yaml") << "tank:\n  fill: 0\n";
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("tank.fill"));

  // A history with a NaN, and one without the pendulum direction.
  ConstantAccelerationRun();
  std::string text = ReadFile(run / "history.csv");
  std::ofstream(run / "history.csv") << text.substr(0, text.rfind('\n', text.size() - 2) + 1) << "6,nan,0,0,3,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,-1,0,0\n";
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("column 'x_rsw': 'nan' is not a finite number"));
  std::ofstream(run / "history.csv") << "time,x_rsw\n0,0\n";
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("has no column"));

  // OpenFOAM missing: how to install it.
  ConstantAccelerationRun();
  fs::create_directories(dir_ / "nofoam");
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "out").string(),
                "SLOSHDOCK_OPENFOAM_BIN=" + (dir_ / "nofoam").string()),
            2);
  EXPECT_THAT(Stderr(), HasSubstr("scripts/setup --with-cfd"));

  // A failed mesh: a stand-in snappyHexMesh that fails; its log's last lines are in the message.
  const fs::path fake = dir_ / "fakefoam";
  fs::create_directories(fake / "data" / "etc");
  std::ofstream(fake / "data" / "etc" / "controlDict") << "";
  for (const char* name : {"blockMesh", "postProcess", "interFoam"}) {
    std::ofstream(fake / name) << "#!/bin/sh\necho ok\n";
  }
  std::ofstream(fake / "snappyHexMesh") << "#!/bin/sh\necho 'Refining surfaces'\necho '--> FOAM FATAL ERROR: cannot cut the sphere'\nexit 1\n";
  std::system(("chmod +x " + (fake / "*").string()).c_str());
  const std::string fake_env =
      "SLOSHDOCK_OPENFOAM_BIN=" + fake.string() + " WM_PROJECT_DIR=" + (fake / "data").string();
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "out").string(), fake_env), 2);
  EXPECT_THAT(Stderr(), HasSubstr("the tank mesh failed (snappyHexMesh, exit status 1)"));
  EXPECT_THAT(Stderr(), HasSubstr("cannot cut the sphere"));
  const std::string mesh_error = Stderr();
  EXPECT_EQ(std::count(mesh_error.begin(), mesh_error.end(), '\n'), 2);  // the meshing line, the error
  EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "comparison.csv"));
}

// The CI-sized interFoam case (coarse mesh, 6 s): constant acceleration with the liquid settled.
TEST_F(CfdCommand, ConstantAccelerationGivesMassTimesAccelerationAndConservesTheLiquid) {
  if (!OpenFoamInstalled()) GTEST_SKIP() << "OpenFOAM is not installed (bash scripts/setup --with-cfd): skipped";
  const fs::path run = ConstantAccelerationRun();
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("cfd replay --run " + run.string() + " --out " + out.string() +
                " --checkpoint-interval 2 --no-figures --quiet"),
            0)
      << Stderr();
  const std::string summary = ReadFile(out / "summary.json");
  // Liquid volume: conserved by the VOF solver.
  const auto drift_at = summary.find("\"liquid_volume_drift\":");
  ASSERT_NE(drift_at, std::string::npos);
  EXPECT_LT(std::stod(summary.substr(drift_at + 22)), 1e-6);
  // The steady wall force: the liquid's mass times the acceleration, against it.
  const double liquid_mass = 900.0 * 0.5 * 4.0 / 3.0 * M_PI * 0.125;
  const double force = ColumnMean(out / "comparison.csv", "cfd_fx", 2.0);
  EXPECT_NEAR(force, -liquid_mass * kAcceleration, 0.02 * liquid_mass * kAcceleration);
  // Sideways nothing, and the pendulum model agrees (it is at rest at its equilibrium).
  EXPECT_NEAR(ColumnMean(out / "comparison.csv", "cfd_fy", 2.0), 0.0, 1e-3 * liquid_mass * kAcceleration);
  EXPECT_NEAR(ColumnMean(out / "comparison.csv", "model_fx", 2.0), -liquid_mass * kAcceleration, 1e-6);

  // An interrupted run resumes from its last restart point and ends the same: drop the last
  // written time, as a run killed before it would have, and run again.
  fs::remove_all(out / "case" / "6");
  fs::remove(out / "summary.json");
  ASSERT_EQ(Run("cfd replay --run " + run.string() + " --out " + out.string() +
                " --checkpoint-interval 2 --no-figures"),
            0)
      << Stderr();
  EXPECT_THAT(Stderr(), HasSubstr("resuming at t = 4 s"));
  EXPECT_NEAR(ColumnMean(out / "comparison.csv", "cfd_fx", 2.0), force, 0.002 * std::fabs(force));
  const std::string resumed = ReadFile(out / "summary.json");
  EXPECT_LT(std::stod(resumed.substr(resumed.find("\"liquid_volume_drift\":") + 22)), 1e-6);

  // A solver that crashes: its exit and the log's last lines, and no summary.
  const fs::path fake = dir_ / "crashfoam";
  fs::create_directories(fake);
  for (const char* name : {"blockMesh", "snappyHexMesh", "postProcess"}) {
    fs::create_symlink(std::string("/usr/bin/") + name, fake / name);
  }
  std::ofstream(fake / "interFoam") << "#!/bin/sh\necho 'Time = 0.05'\necho 'Floating point exception'\nkill -FPE $$\n";
  std::system(("chmod +x " + (fake / "interFoam").string()).c_str());
  EXPECT_EQ(Run("cfd replay --run " + run.string() + " --out " + (dir_ / "crash").string() + " --no-figures",
                "SLOSHDOCK_OPENFOAM_BIN=" + fake.string()),
            2);
  EXPECT_THAT(Stderr(), HasSubstr("the CFD solver failed (interFoam, killed by signal"));
  EXPECT_THAT(Stderr(), HasSubstr("Floating point exception"));
  EXPECT_FALSE(fs::exists(dir_ / "crash" / "summary.json"));
}

}  // namespace
