// The start-distance curriculum of the standalone docking task (docking_curriculum.h): the level
// against progress, where the near starts lie, and that only training sees it.
#include "sloshdock/tasks/docking_curriculum.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/tasks/docking_task.h"

namespace sloshdock::tasks {
namespace {

TEST(DockingCurriculum, ScaleGrowsLinearlyToOneAtTheFraction) {
  EXPECT_DOUBLE_EQ(CurriculumScale(0.05, 0.5, 0.0), 0.05);
  EXPECT_DOUBLE_EQ(CurriculumScale(0.05, 0.5, 0.25), 0.05 + 0.95 * 0.5);
  EXPECT_DOUBLE_EQ(CurriculumScale(0.05, 0.5, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(CurriculumScale(0.05, 0.5, 0.9), 1.0);
  EXPECT_DOUBLE_EQ(CurriculumScale(0.05, 0.0, 0.0), 1.0);  // off
}

TEST(DockingCurriculum, TheFirstStartsAreNearTheDockedPositionAndNeverAnImmediateFailure) {
  const dynamics::DockingScenarioSpec scenario;
  const Eigen::Vector3d docked = dynamics::DockedPosition(scenario);
  Rng rng(3);
  for (int k = 0; k < 500; ++k) {
    const double scale = k < 250 ? 0.05 : 0.2;
    dynamics::TankerState s = dynamics::SampleDockingInitialState(CurriculumScenario(scenario, scale), 0.0011, &rng);
    ApplyCurriculumScale(scenario, scale, &s);
    const Eigen::Vector3d offset = s.r_rsw - docked;
    // Along S at most scale x 96.5 m behind (the full region reaches S = -99, docked S = -2.5).
    EXPECT_LE(-offset.y(), scale * 96.5 + 1e-9);
    EXPECT_GE(-offset.y(), scale * 17.5 - 1e-9);
    EXPECT_LE(std::abs(offset.x()), scale * scale * 59.0 + 1e-9);
    // Never inside the keep-out sphere outside the corridor.
    EXPECT_TRUE(s.r_rsw.norm() >= scenario.keep_out_radius || dynamics::InsideCorridor(scenario, s.r_rsw))
        << s.r_rsw.transpose();
    EXPECT_EQ(dynamics::ComputeDockingViolation(scenario, s).keep_out, 0.0);
    // Speeds, attitude and rates scaled too.
    EXPECT_LE(s.v_rsw.cwiseAbs().maxCoeff(), scale * scenario.start_speed_per_axis + 1e-12);
    const dynamics::DockingErrors e = dynamics::ComputeDockingErrors(scenario, s, 0.0011);
    EXPECT_LE(e.attitude, scale * scenario.start_attitude_error_deg * M_PI / 180.0 + 1e-9);
  }
}

TEST(DockingCurriculum, OnlyTrainingEpisodesToldTheirProgressStartNear) {
  DockingTaskSpec spec = DefaultDockingTaskSpec(DockingTaskKind::kStandalone);
  ASSERT_GT(spec.curriculum_fraction, 0.0);
  spec.fill = 0.5;
  DockingTask told(spec), untold(spec);
  told.SetTrainingProgress(0.0);
  Eigen::VectorXd obs(told.observation_space().dim());
  const Eigen::Vector3d docked = dynamics::DockedPosition(spec.scenario);
  told.Reset(11, obs);
  untold.Reset(11, obs);
  EXPECT_LT((told.state().r_rsw - docked).norm(), 6.0);
  // Untold (validation, eval): the full region's start, the one `sloshdock dock` flies.
  Rng rng(11);
  const dynamics::TankerState full = dynamics::SampleDockingInitialState(spec.scenario, untold.model().orbit.mean_motion, &rng);
  EXPECT_EQ(untold.state().r_rsw, full.r_rsw);
  // Test mode ignores the progress.
  spec.mode = TaskMode::kTest;
  DockingTask test(spec);
  test.SetTrainingProgress(0.0);
  test.Reset(11, obs);
  EXPECT_EQ(test.state().r_rsw, full.r_rsw);
  // Past the fraction the training starts are the full region's too; a copy keeps the level.
  told.SetTrainingProgress(0.6);
  told.Reset(11, obs);
  EXPECT_EQ(told.state().r_rsw, full.r_rsw);
  told.SetTrainingProgress(0.1);
  std::unique_ptr<Task> copy = told.Clone();
  told.Reset(12, obs);
  copy->Reset(12, obs);
  EXPECT_EQ(static_cast<DockingTask&>(*copy).state().r_rsw, told.state().r_rsw);
}

TEST(DockingCurriculum, BadValuesNameTheField) {
  DockingTaskSpec spec = DefaultDockingTaskSpec(DockingTaskKind::kStandalone);
  spec.curriculum_start_scale = 0.0;
  EXPECT_THROW(ValidateDockingTaskSpec(spec), InputError);
  spec = DefaultDockingTaskSpec(DockingTaskKind::kStandalone);
  spec.curriculum_fraction = 2.0;  // a short run on a longer run's schedule: allowed
  EXPECT_NO_THROW(ValidateDockingTaskSpec(spec));
  spec.curriculum_fraction = 150.0;
  try {
    ValidateDockingTaskSpec(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("task.curriculum_fraction"), std::string::npos);
  }
}

}  // namespace
}  // namespace sloshdock::tasks
