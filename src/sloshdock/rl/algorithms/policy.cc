#include "sloshdock/rl/algorithms/policy.h"

#include <torch/utils.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/rl/nets/mlp_evaluator.h"
#include "sloshdock/rl/io/policy_export.h"
#include "sloshdock/rl/io/policy_metadata.h"
#include "sloshdock/rl/algorithms/validation.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

namespace {

constexpr const char* kPolicyFormat = "sloshdock-policy-v1";

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

struct Policy::Impl {
  PolicyDescription description;
  torch::Tensor parameters;
  LinearStack actor;          // libtorch forward (LibtorchActionMeans only), float
  torch::Tensor parameters_double;
  LinearStack actor_double;   // the same in double
  MlpEvaluator portable_actor;  // the flying path
  int action_dim = 0;

  // The normalised observation, written into `x` (observation_dim values).
  void Normalize(const Eigen::Ref<const Eigen::VectorXd>& observation, double* x) const {
    Eigen::Map<Eigen::VectorXd> normalized(x, description.actor.input_dim);
    if (description.normalize_observations) {
      description.normalizer.Normalize(observation, normalized);
    } else {
      normalized = observation;
    }
  }
};

void ExportPolicy(const std::string& path, const PolicyDescription& d,
                  const torch::Tensor& actor_parameters) {
  nlohmann::json meta;
  meta["algorithm"] = d.algorithm;
  meta["task"] = d.task;
  meta["ensemble"] = d.actor.ensemble;
  meta["input_dim"] = d.actor.input_dim;
  meta["hidden"] = d.actor.hidden;
  meta["output_dim"] = d.actor.output_dim;
  meta["activation"] = d.actor.activation == Activation::kTanh ? "tanh" : "relu";
  meta["squash"] = d.squash;
  meta["action_low"] = ToStd(d.action_low);
  meta["action_high"] = ToStd(d.action_high);
  meta["normalize_observations"] = d.normalize_observations;
  CheckpointWriter writer(kPolicyFormat);
  writer.PutText("meta", meta.dump());
  writer.PutText("normalizer", d.normalizer.SaveState());
  writer.PutTensor("actor", actor_parameters);
  writer.Save(path);
}

Policy Policy::Load(const std::string& path) {
  CheckpointReader reader(path, kPolicyFormat, "policy file");
  auto impl = std::make_unique<Impl>();
  PolicyDescription& d = impl->description;
  // The description and the normaliser: policy_metadata.h (torch-free, fuzzed).
  PolicyMetadata meta = ReadPolicyMetadata(reader.GetText("meta"), reader.GetText("normalizer"), path);
  d.algorithm = std::move(meta.algorithm);
  d.task = std::move(meta.task);
  d.actor.ensemble = meta.ensemble;
  d.actor.input_dim = meta.input_dim;
  d.actor.hidden = std::move(meta.hidden);
  d.actor.output_dim = meta.output_dim;
  d.actor.activation = meta.activation;
  d.squash = std::move(meta.squash);
  d.action_low = std::move(meta.action_low);
  d.action_high = std::move(meta.action_high);
  d.normalize_observations = meta.normalize_observations;
  d.normalizer = std::move(meta.normalizer);
  const int action_dim = static_cast<int>(d.action_low.size());
  impl->parameters =
      reader.GetTensor("actor", {d.actor.ParameterCount()}, "actor parameters").clone();
  impl->actor = LinearStack(d.actor, impl->parameters, torch::Tensor());
  impl->parameters_double = impl->parameters.to(torch::kDouble);
  impl->actor_double = LinearStack(d.actor, impl->parameters_double, torch::Tensor());
  try {
    impl->portable_actor =
        MlpEvaluator(d.actor.Widths(), d.actor.activation, impl->parameters.data_ptr<float>());
  } catch (const InputError& e) {
    throw InputError("policy file '" + path + "': " + e.what());
  }
  impl->action_dim = action_dim;
  return Policy(std::move(impl));
}

Policy::Policy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Policy::~Policy() = default;
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;

std::string Policy::algorithm() const { return impl_->description.algorithm; }
std::string Policy::task_name() const { return impl_->description.task; }
int Policy::observation_dim() const { return impl_->description.actor.input_dim; }
int Policy::action_dim() const { return impl_->action_dim; }

void Policy::ActionMeans(const Eigen::Ref<const Eigen::VectorXd>& observation,
                         Eigen::Ref<Eigen::VectorXd> means) const {
  const PolicyDescription& d = impl_->description;
  SLOSHDOCK_ASSERT(observation.size() == d.actor.input_dim && means.size() == impl_->action_dim,
                   "policy input/output sizes");
  double x[MlpEvaluator::kMaxWidth];
  double out[MlpEvaluator::kMaxWidth];
  impl_->Normalize(observation, x);
  impl_->portable_actor.Evaluate(x, out);
  for (int i = 0; i < impl_->action_dim; ++i) means[i] = out[i];
}

void Policy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation,
                 Eigen::Ref<Eigen::VectorXd> action) const {
  const PolicyDescription& d = impl_->description;
  ActionMeans(observation, action);
  for (int i = 0; i < impl_->action_dim; ++i) {
    action[i] = ScaleAction(SquashAction(action[i], d.squash == "tanh"), d.action_low[i],
                            d.action_high[i]);
  }
}

void Policy::LibtorchActionMeans(const Eigen::Ref<const Eigen::VectorXd>& observation,
                                 Eigen::Ref<Eigen::VectorXd> means, Precision precision) const {
  const PolicyDescription& d = impl_->description;
  SLOSHDOCK_ASSERT(observation.size() == d.actor.input_dim && means.size() == impl_->action_dim,
                   "policy input/output sizes");
  double x[MlpEvaluator::kMaxWidth];
  impl_->Normalize(observation, x);
  torch::InferenceMode inference;
  const bool in_double = precision == Precision::kDouble;
  torch::Tensor input = torch::from_blob(x, {1, d.actor.input_dim}, torch::kDouble);
  if (!in_double) input = input.to(torch::kFloat);
  const torch::Tensor output = (in_double ? impl_->actor_double : impl_->actor).Forward(input).to(torch::kDouble);
  const double* out = output.data_ptr<double>();
  for (int i = 0; i < impl_->action_dim; ++i) means[i] = out[i];
}

EvaluationResult EvaluatePolicy(const Policy& policy, const tasks::Task& prototype, int episodes,
                                std::uint64_t seed) {
  if (policy.observation_dim() != prototype.observation_space().dim() ||
      policy.action_dim() != prototype.action_space().dim()) {
    throw InputError("the policy (observation " + std::to_string(policy.observation_dim()) +
                     ", action " + std::to_string(policy.action_dim()) +
                     ") does not fit task '" + prototype.name() + "' (observation " +
                     std::to_string(prototype.observation_space().dim()) + ", action " +
                     std::to_string(prototype.action_space().dim()) + ")");
  }
  // The episode loop is the one of the training validation (validation.h).
  const EpisodeBatch batch = RunDeterministicEpisodes(
      [&policy](const Eigen::Ref<const Eigen::VectorXd>& observation,
                Eigen::Ref<Eigen::VectorXd> action) { policy.Act(observation, action); },
      prototype, episodes, seed);
  EvaluationResult result;
  result.returns = batch.returns;
  result.lengths = batch.lengths;
  const Eigen::Map<const Eigen::VectorXd> r(result.returns.data(), episodes);
  result.mean = r.mean();
  result.std = std::sqrt((r.array() - result.mean).square().mean());
  result.min = r.minCoeff();
  result.max = r.maxCoeff();
  return result;
}

}  // namespace sloshdock::rl
