// RL args files (`train --algo ppo|sac --config FILE`, configs/rl/*.yaml): the first byte picks
// PpoArgs (even) or SacArgs (odd), the rest is the YAML document, read as rl::LoadArgsFile reads
// a file (rl::ArgsFromConfig), then checked as `train` checks it (rl::ValidateArgs). An accepted
// file's resolved YAML (rl::ArgsToYaml, written as config.yaml of a run) must read back to
// itself.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"

namespace {

using sloshdock::ConfigNode;
using sloshdock::InputError;
namespace rl = sloshdock::rl;

template <class Args>
void ReadArgs(const std::string& text) {
  const Args args = rl::ArgsFromConfig<Args>(ConfigNode::Parse(text, "args.yaml"));
  rl::ValidateArgs(args);
  const std::string yaml = rl::ArgsToYaml(args);
  std::string again;
  try {
    again = rl::ArgsToYaml(rl::ArgsFromConfig<Args>(ConfigNode::Parse(yaml, "resolved args")));
  } catch (const InputError& e) {
    std::fprintf(stderr, "resolved args refused: %s\n--- yaml ---\n%s\n", e.what(), yaml.c_str());
    FUZZ_CHECK(false, "the resolved args of an accepted args file are refused");
  }
  FUZZ_CHECK(again == yaml, "the resolved args do not read back to themselves");
  rl::ArgsHelp(args);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text = sloshdock::fuzz::AsString(data + 1, size - 1);
  sloshdock::fuzz::RefusingBadInput([&]() {
    if (data[0] % 2 == 0) {
      ReadArgs<rl::PpoArgs>(text);
    } else {
      ReadArgs<rl::SacArgs>(text);
    }
  });
  return 0;
}
