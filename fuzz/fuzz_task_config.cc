// Task configs (configs/tasks/*.yaml; `train --task T --config`'s task sections, a policy's
// task_config.yaml): the first byte picks how the rest, a YAML document, is read.
//   0-5: tasks::MakeTask(TaskNames()[b], &root), as `train`, the vector env and the Python module.
//   6-8: a flown docking policy's task config (docking_method.cc): the defaults of older configs
//        pinned, then ReadDockingTaskSpec and the unknown-key check, then the task built.
// An accepted config's resolved YAML (Task::ConfigYaml, written as task_config.yaml) must read
// back to the same YAML.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "fuzz_support.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/mpc/docking/mpc_spec.h"
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/task_registry.h"

namespace {

using sloshdock::ConfigNode;
using sloshdock::InputError;
namespace tasks = sloshdock::tasks;

// The resolved YAML of an accepted task must be accepted and resolve to itself.
void CheckRoundTrip(const std::string& name, const std::string& yaml) {
  std::string again;
  try {
    const ConfigNode root = ConfigNode::Parse(yaml, "resolved task config");
    again = tasks::MakeTask(name, &root)->ConfigYaml();
  } catch (const InputError& e) {
    std::fprintf(stderr, "resolved config refused: %s\n--- yaml ---\n%s\n", e.what(), yaml.c_str());
    FUZZ_CHECK(false, "the resolved task config of an accepted config is refused");
  }
  if (again != yaml) {
    std::fprintf(stderr, "--- first ---\n%s\n--- second ---\n%s\n", yaml.c_str(), again.c_str());
  }
  FUZZ_CHECK(again == yaml, "the resolved task config does not read back to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text = sloshdock::fuzz::AsString(data + 1, size - 1);
  const int mode = data[0] % 9;
  sloshdock::fuzz::RefusingBadInput([&]() {
    const ConfigNode root = ConfigNode::Parse(text, "task config");
    if (mode < 6) {
      const std::string name = tasks::TaskNames()[mode];
      const std::unique_ptr<tasks::Task> task = tasks::MakeTask(name, &root);
      CheckRoundTrip(name, task->ConfigYaml());
      return;
    }
    static const tasks::DockingTaskKind kKinds[] = {tasks::DockingTaskKind::kStandalone,
                                                     tasks::DockingTaskKind::kMpcGuided,
                                                     tasks::DockingTaskKind::kResidual};
    tasks::DockingTaskSpec spec = tasks::DefaultDockingTaskSpec(kKinds[mode - 6]);
    sloshdock::mpc::PinPreFuelGuidanceDefaults(&spec.mpc);
    spec.tanker.slosh.table_path.clear();
    tasks::PinPreShapingTaskDefaults(&spec);
    tasks::ReadDockingTaskSpec(root, &spec, "");
    root.RequireAllKeysUsed();
    spec.mode = tasks::TaskMode::kTest;
    tasks::DockingTask probe(spec);
  });
  return 0;
}
