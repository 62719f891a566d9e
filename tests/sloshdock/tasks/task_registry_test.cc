// The task factory: known names build the right task, unknown names list the known ones.
#include "sloshdock/tasks/task_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "sloshdock/common/error.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace sloshdock::tasks {
namespace {

using ::testing::ThrowsMessage;

TEST(TaskRegistry, EveryListedNameBuildsATaskOfThatName) {
  ASSERT_EQ(TaskNames(), (std::vector<std::string>{"pendulum", "docking", "docking_mpc",
                                                    "docking_residual", "planar_lab",
                                                    "planar_lab_mpc"}));
  for (const std::string& name : TaskNames()) {
    const std::unique_ptr<Task> task = MakeTask(name);
    ASSERT_NE(task, nullptr);
    EXPECT_EQ(task->name(), name);
  }
}

TEST(TaskRegistry, PendulumHasTheDefaultSpec) {
  const std::unique_ptr<Task> task = MakeTask("pendulum");
  ASSERT_NE(dynamic_cast<PendulumTask*>(task.get()), nullptr);
  EXPECT_EQ(task->max_episode_steps(), PendulumSpec().max_episode_steps);
  EXPECT_EQ(task->action_space().high[0], PendulumSpec().max_torque);
  EXPECT_EQ(task->observation_space().high[2], PendulumSpec().max_speed);
}

TEST(TaskRegistry, UnknownNameListsTheKnownOnes) {
  EXPECT_THAT([] { MakeTask("cartpole"); },
              ThrowsMessage<InputError>("task 'cartpole' is unknown; choose one of: pendulum, "
                                                "docking, docking_mpc, docking_residual, "
                                                "planar_lab, planar_lab_mpc"));
  EXPECT_THROW(MakeTask("Pendulum"), InputError);
}

// Every shipped file configs/tasks/<name>.yaml builds task <name>, with its defaults unchanged:
// the files document the defaults, so the resolved config of the file equals the default's.
TEST(TaskRegistry, ShippedTaskConfigsLoadAndMirrorTheDefaults) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SLOSHDOCK_SOURCE_DIR "/configs/tasks")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    const std::unique_ptr<Task> from_file = MakeTaskFromFile(name, entry.path().string());
    EXPECT_EQ(from_file->name(), name);
    EXPECT_EQ(from_file->ConfigYaml(), MakeTask(name)->ConfigYaml()) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 5);
}

TEST(TaskRegistry, TaskFilesWithUnknownKeysOrBadValuesAreRefused) {
  const ConfigNode typo = ConfigNode::Parse("task:\n  mode: train\nrewards: {}\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &typo); },
              ThrowsMessage<InputError>(::testing::HasSubstr("rewards")));
  const ConfigNode pendulum = ConfigNode::Parse("task:\n  mode: train\n", "t.yaml");
  EXPECT_THROW(MakeTask("pendulum", &pendulum), InputError);
  EXPECT_THROW(MakeTaskFromFile("docking", "/nonexistent/task.yaml"), InputError);
}

}  // namespace
}  // namespace sloshdock::tasks
