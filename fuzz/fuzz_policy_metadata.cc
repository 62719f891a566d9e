// What sloshdock parses itself from a policy file (rl::Policy::Load; libtorch's archive reader
// is not fuzzed here): the "meta" JSON text, a NUL byte, the "normalizer" state text, a NUL byte,
// then the actor's float parameters (raw bytes, in place of the archive's tensor). Read by
// rl::ReadPolicyMetadata as Load reads it; when the parameter bytes hold exactly the floats the
// actor's shape needs (the shape check Load makes on the tensor), the portable evaluator is
// built from them (rl::MlpEvaluator, refusing widths it cannot hold) and one observation is
// flown as Policy::Act flies it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "sloshdock/rl/nets/mlp_evaluator.h"
#include "sloshdock/rl/io/policy_metadata.h"

namespace rl = sloshdock::rl;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string nul(1, '\0');
  std::string meta, rest, normalizer, parameter_bytes;
  sloshdock::fuzz::SplitAt(sloshdock::fuzz::AsString(data, size), nul, &meta, &rest);
  sloshdock::fuzz::SplitAt(rest, nul, &normalizer, &parameter_bytes);
  sloshdock::fuzz::RefusingBadInput([&]() {
    const rl::PolicyMetadata d = rl::ReadPolicyMetadata(meta, normalizer, "policy.pt");
    const std::vector<int> widths = d.Widths();
    const long count = rl::MlpEvaluator::ParameterCount(widths);
    if (count < 0 || static_cast<std::size_t>(count) != parameter_bytes.size() / sizeof(float)) return;
    std::vector<float> parameters(static_cast<std::size_t>(count));
    if (count > 0) std::memcpy(parameters.data(), parameter_bytes.data(), parameters.size() * sizeof(float));
    const rl::MlpEvaluator actor(widths, d.activation, parameters.data());
    // Policy::Act: normalise, evaluate, squash and scale the first action_dim outputs.
    double x[rl::MlpEvaluator::kMaxWidth];
    double out[rl::MlpEvaluator::kMaxWidth];
    Eigen::Map<Eigen::VectorXd> normalized(x, d.input_dim);
    const Eigen::VectorXd observation = Eigen::VectorXd::Constant(d.input_dim, 0.5);
    if (d.normalize_observations) {
      d.normalizer.Normalize(observation, normalized);
    } else {
      normalized = observation;
    }
    actor.Evaluate(x, out);
    for (Eigen::Index i = 0; i < d.action_low.size(); ++i) {
      const double u = d.squash == "tanh" ? std::tanh(out[i]) : std::min(1.0, std::max(-1.0, out[i]));
      (void)(d.action_low[i] + 0.5 * (u + 1.0) * (d.action_high[i] - d.action_low[i]));
    }
  });
  return 0;
}
