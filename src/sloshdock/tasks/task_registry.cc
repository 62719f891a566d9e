#include "sloshdock/tasks/task_registry.h"

#include "sloshdock/common/error.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace sloshdock::tasks {

std::unique_ptr<Task> MakeTask(const std::string& name) {
  if (name == "pendulum") return std::make_unique<PendulumTask>();

  // Unknown: list every known name so the message alone says how to fix the input.
  std::string known;
  for (const std::string& candidate : TaskNames()) {
    if (!known.empty()) known += ", ";
    known += candidate;
  }
  throw InputError("task '" + name + "' is unknown; choose one of: " + known);
}

std::vector<std::string> TaskNames() { return {"pendulum"}; }

}  // namespace sloshdock::tasks
