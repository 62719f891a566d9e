#include "sloshdock/tasks/task_registry.h"

#include <functional>
#include <utility>

#include "sloshdock/common/error.h"
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/planar_lab_task.h"

namespace sloshdock::tasks {

namespace {

using Factory = std::function<std::unique_ptr<Task>(const ConfigNode*)>;

// A docking task of `kind`, from its defaults or a task file.
Factory DockingFactory(DockingTaskKind kind) {
  return [kind](const ConfigNode* config) -> std::unique_ptr<Task> {
    DockingTaskSpec spec = DefaultDockingTaskSpec(kind);
    if (config != nullptr) {
      ReadDockingTaskSpec(*config, &spec);
      config->RequireAllKeysUsed();
    }
    return std::make_unique<DockingTask>(spec);
  };
}

// A planar lab task, with or without the MPC reference, from its defaults or a task file.
Factory PlanarFactory(bool with_mpc) {
  return [with_mpc](const ConfigNode* config) -> std::unique_ptr<Task> {
    PlanarLabTaskSpec spec = DefaultPlanarLabTaskSpec(with_mpc);
    if (config != nullptr) {
      ReadPlanarLabTaskSpec(*config, with_mpc, &spec);
      config->RequireAllKeysUsed();
    }
    return std::make_unique<PlanarLabTask>(spec, with_mpc);
  };
}

// Every task, in the order TaskNames() lists them. A factory reads the whole config (when one is
// given) and rejects unknown keys.
const std::vector<std::pair<std::string, Factory>>& Registry() {
  static const std::vector<std::pair<std::string, Factory>> registry = {
      {"pendulum",
       [](const ConfigNode* config) -> std::unique_ptr<Task> {
         if (config != nullptr) config->RequireAllKeysUsed();
         return std::make_unique<PendulumTask>();
       }},
      {"docking", DockingFactory(DockingTaskKind::kStandalone)},
      {"docking_mpc", DockingFactory(DockingTaskKind::kMpcGuided)},
      {"docking_residual", DockingFactory(DockingTaskKind::kResidual)},
      {"planar_lab", PlanarFactory(/*with_mpc=*/false)},
      {"planar_lab_mpc", PlanarFactory(/*with_mpc=*/true)},
  };
  return registry;
}

}  // namespace

std::unique_ptr<Task> MakeTask(const std::string& name, const ConfigNode* config) {
  for (const auto& [candidate, factory] : Registry()) {
    if (candidate == name) return factory(config);
  }
  // Unknown: list every known name so the message alone says how to fix the input.
  std::string known;
  for (const std::string& candidate : TaskNames()) {
    if (!known.empty()) known += ", ";
    known += candidate;
  }
  throw InputError("task '" + name + "' is unknown; choose one of: " + known);
}

std::unique_ptr<Task> MakeTaskFromFile(const std::string& name, const std::string& config_path) {
  if (config_path.empty()) return MakeTask(name, nullptr);
  const ConfigNode root = ConfigNode::LoadFile(config_path);
  return MakeTask(name, &root);
}

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

}  // namespace sloshdock::tasks
