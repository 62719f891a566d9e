// Where the task settings of a flown policy come from (`dock` and `stabilize`).
#pragma once

#include <filesystem>
#include <string>

namespace sloshdock::eval {

// `explicit_path` (--task-config) when given, else the training run's task_config.yaml beside
// the policy when it exists, else "" (the task's defaults).
inline std::string PolicyTaskConfigPath(const std::string& explicit_path, const std::string& policy_path) {
  if (!explicit_path.empty()) return explicit_path;
  const std::filesystem::path beside = std::filesystem::path(policy_path).parent_path() / "task_config.yaml";
  return std::filesystem::exists(beside) ? beside.string() : std::string();
}

}  // namespace sloshdock::eval
