// Torch-free: built into sloshdock::rl and, without torch, into the fuzz targets.
#include "sloshdock/rl/io/policy_metadata.h"

#include <cstdint>
#include <nlohmann/json.hpp>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/nets/mlp_evaluator.h"

namespace sloshdock::rl {

namespace {

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A whole number in [lo, hi] (lo >= 0) of the description. A float or an out-of-range number is
// refused before it is converted (a float such as 1e300 converts to no int).
int WholeNumber(const nlohmann::json& value, const std::string& field, int lo, int hi, const std::string& path) {
  if (!value.is_number_unsigned() || value.get<std::uint64_t>() < static_cast<std::uint64_t>(lo) ||
      value.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
    throw InputError("policy file '" + path + "' has a corrupt description (field '" + field + "' = " +
                     value.dump() + ": allowed a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "])");
  }
  return value.get<int>();
}

}  // namespace

std::vector<int> PolicyMetadata::Widths() const {
  std::vector<int> widths;
  widths.push_back(input_dim);
  widths.insert(widths.end(), hidden.begin(), hidden.end());
  widths.push_back(output_dim);
  return widths;
}

PolicyMetadata ReadPolicyMetadata(const std::string& meta_json, const std::string& normalizer_state,
                                  const std::string& path) {
  PolicyMetadata d;
  try {
    const nlohmann::json meta = nlohmann::json::parse(meta_json);
    d.algorithm = meta.at("algorithm").get<std::string>();
    d.task = meta.at("task").get<std::string>();
    // One network, each layer as wide as the portable evaluator holds.
    d.ensemble = WholeNumber(meta.at("ensemble"), "ensemble", 1, 1, path);
    d.input_dim = WholeNumber(meta.at("input_dim"), "input_dim", 1, MlpEvaluator::kMaxWidth, path);
    const nlohmann::json& hidden = meta.at("hidden");
    if (!hidden.is_array()) {
      throw InputError("policy file '" + path + "' has a corrupt description (field 'hidden' = " +
                       hidden.dump() + ": allowed a list of layer widths)");
    }
    for (std::size_t i = 0; i < hidden.size(); ++i) {
      d.hidden.push_back(WholeNumber(hidden[i], "hidden[" + std::to_string(i) + "]", 1, MlpEvaluator::kMaxWidth, path));
    }
    d.output_dim = WholeNumber(meta.at("output_dim"), "output_dim", 1, MlpEvaluator::kMaxWidth, path);
    d.activation = ParseActivation(meta.at("activation").get<std::string>());
    d.squash = meta.at("squash").get<std::string>();
    d.action_low = ToEigen(meta.at("action_low").get<std::vector<double>>());
    d.action_high = ToEigen(meta.at("action_high").get<std::vector<double>>());
    d.normalize_observations = meta.at("normalize_observations").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError("policy file '" + path + "' has a corrupt description (" + e.what() + ")");
  }
  const int action_dim = static_cast<int>(d.action_low.size());
  bool valid = d.ensemble == 1 && d.input_dim >= 1 && action_dim >= 1 &&
               d.action_high.size() == action_dim && d.output_dim >= action_dim &&
               (d.squash == "clip" || d.squash == "tanh");
  for (int width : d.hidden) valid = valid && width >= 1;
  if (!valid) throw InputError("policy file '" + path + "' describes an invalid actor");
  d.normalizer = RunningNormalizer(d.input_dim, 10.0);
  d.normalizer.LoadState(normalizer_state);
  return d;
}

}  // namespace sloshdock::rl
