// The YAML configs of the commands, the first byte picking the reader of the rest:
//   0: `simulate --config` (eval::CheckSimulationConfig: tanker or planar, everything read and
//      checked before the first step, the model built);
//   1: `plan --config` / `dock --config` (eval::ReadDockingSetup), then the nominal and the
//      truth tanker models built;
//   2: `eval/dock --faults` (the faults file's reader, dynamics::LoadFaultsFile on the text),
//      then the truth model of the default vehicle with these faults.
// An accepted docking config's resolved YAML (DockingSetupToYaml, written as
// resolved_config.yaml) must be accepted again and resolve to itself.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/eval/simulation.h"

namespace {

using sloshdock::ConfigNode;
using sloshdock::InputError;
namespace dynamics = sloshdock::dynamics;
namespace eval = sloshdock::eval;

void CheckDockingRoundTrip(const std::string& yaml) {
  std::string again;
  try {
    again = eval::DockingSetupToYaml(
        eval::ReadDockingSetup(ConfigNode::Parse(yaml, "resolved docking config"), "", std::nullopt));
  } catch (const InputError& e) {
    std::fprintf(stderr, "resolved config refused: %s\n--- yaml ---\n%s\n", e.what(), yaml.c_str());
    FUZZ_CHECK(false, "the resolved docking config of an accepted config is refused");
  }
  if (again != yaml) {
    std::fprintf(stderr, "--- first ---\n%s\n--- second ---\n%s\n", yaml.c_str(), again.c_str());
  }
  FUZZ_CHECK(again == yaml, "the resolved docking config does not read back to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text = sloshdock::fuzz::AsString(data + 1, size - 1);
  const int mode = data[0] % 3;
  sloshdock::fuzz::RefusingBadInput([&]() {
    const ConfigNode root = ConfigNode::Parse(text, "config.yaml");
    if (mode == 0) {
      eval::CheckSimulationConfig("config.yaml", root);
    } else if (mode == 1) {
      const eval::DockingSetup setup = eval::ReadDockingSetup(root, "", std::nullopt);
      dynamics::BuildTankerModel(setup.tanker);
      dynamics::BuildTruthTankerModel(setup.tanker, setup.faults);
      // Round trip of the resolved config (rounded once: compare the second pass with the first).
      const std::string first = eval::DockingSetupToYaml(
          eval::ReadDockingSetup(ConfigNode::Parse(eval::DockingSetupToYaml(setup), "resolved"), "", std::nullopt));
      CheckDockingRoundTrip(first);
    } else {
      const dynamics::FaultsSpec faults = dynamics::FaultsFromConfig(root, "");
      dynamics::BuildTruthTankerModel(dynamics::TankerSpec{}, faults);
    }
  });
  return 0;
}
