// The task factory: known names build the right task, unknown names list the known ones.
#include "sloshdock/tasks/task_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sloshdock/common/error.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace sloshdock::tasks {
namespace {

using ::testing::ThrowsMessage;

TEST(TaskRegistry, EveryListedNameBuildsATaskOfThatName) {
  ASSERT_EQ(TaskNames(), std::vector<std::string>{"pendulum"});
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
              ThrowsMessage<InputError>("task 'cartpole' is unknown; choose one of: pendulum"));
  EXPECT_THROW(MakeTask("Pendulum"), InputError);
}

}  // namespace
}  // namespace sloshdock::tasks
