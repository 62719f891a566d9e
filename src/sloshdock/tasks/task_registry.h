// The task factory: every task sloshdock knows, by the short name used in configs and on the
// command line.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

// A new task with its default configuration. Throws InputError naming the unknown name and
// the known ones when `name` is not one of TaskNames().
std::unique_ptr<Task> MakeTask(const std::string& name);

// The names MakeTask() accepts, in a fixed order.
std::vector<std::string> TaskNames();

}  // namespace sloshdock::tasks
