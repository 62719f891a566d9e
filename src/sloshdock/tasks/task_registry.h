// The task factory: every task sloshdock knows, by the short name used in configs and on the
// command line, built from its defaults or from a task config file (configs/tasks/*.yaml).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

// A new task. `config` is the root of a task YAML file (its keys are the task's own sections;
// unknown keys are rejected) or null for the task's defaults. Throws InputError naming the
// unknown name and the known ones when `name` is not one of TaskNames(), and naming the field
// when a config value is out of range.
std::unique_ptr<Task> MakeTask(const std::string& name, const ConfigNode* config = nullptr);

// The same from a file path ("" for the defaults).
std::unique_ptr<Task> MakeTaskFromFile(const std::string& name, const std::string& config_path);

// The names MakeTask() accepts, in a fixed order.
std::vector<std::string> TaskNames();

}  // namespace sloshdock::tasks
