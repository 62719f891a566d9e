// Torch-free: built into sloshdock::rl and, without torch, into the fuzz targets.
#include "sloshdock/rl/policy_metadata.h"

#include <nlohmann/json.hpp>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

namespace {

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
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
    d.ensemble = meta.at("ensemble").get<int>();
    d.input_dim = meta.at("input_dim").get<int>();
    d.hidden = meta.at("hidden").get<std::vector<int>>();
    d.output_dim = meta.at("output_dim").get<int>();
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
