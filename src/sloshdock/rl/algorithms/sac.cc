// Soft actor-critic (paper eqs. 11-14), read top to bottom as CleanRL's sac_continuous_action:
// args -> setup (networks, optimisers, replay buffer, env) -> collect/update loop -> periodic
// validation, logging, checkpoints and the policy export.
//
// Actor: a squashed Gaussian, a = tanh(u), u ~ N(mean(s), std(s)), with linear means and
// softplus standard deviations (Table I). Critics: two Q networks evaluated as one ensemble, each
// with a Polyak-averaged target copy. Entropy coefficient alpha fixed or tuned towards the
// target entropy -dim(A). The bootstrap of a transition is cut only when it terminated; a
// transition cut by the time limit keeps gamma * V(final observation).
//
// MPC guidance (beyond the paper, off by default; sac_args.h): for a task whose observation
// carries a guide action (Task::guide_action_offset), the warm-up can fly the guide plus noise,
// extra gradient steps can run when learning starts, and the actor's loss can add a cloning
// term toward the guide of the replayed states, weighted by max(1, mean |Q|) as in TD3+BC.
#include <fmt/format.h>
#include <torch/types.h>
#include <torch/utils.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/rl/io/flat_checkpoint.h"
#include "sloshdock/rl/nets/flat_optimizer.h"
#include "sloshdock/rl/nets/gaussian_policy.h"
#include "sloshdock/rl/nets/linear_stack.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/io/policy_export.h"
#include "sloshdock/rl/buffers/replay_buffer.h"
#include "sloshdock/rl/algorithms/run_log.h"
#include "sloshdock/rl/nets/running_normalizer.h"
#include "sloshdock/rl/algorithms/torch_runtime.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/rl/algorithms/update_schedule.h"
#include "sloshdock/rl/algorithms/validation.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

namespace {

constexpr const char* kCheckpointFormat = "sloshdock-checkpoint-v1";

// The networks, optimisers and per-update scratch of one SAC agent.
class SacAgent {
 public:
  // `guide_offset`: Task::guide_action_offset (-1: none); `action_low`/`action_high`: the
  // task's action bounds, which map the guide action to the squashed [-1, 1].
  SacAgent(const SacArgs& args, int observation_dim, int action_dim, int guide_offset = -1,
           const Eigen::VectorXd& action_low = Eigen::VectorXd(),
           const Eigen::VectorXd& action_high = Eigen::VectorXd())
      : args_(args),
        observation_dim_(observation_dim),
        action_dim_(action_dim),
        guide_offset_(guide_offset) {
    const Activation activation = ParseActivation(args.activation);
    // The actor outputs the means and the raw (pre-softplus) standard deviations.
    actor_spec_ = {1, observation_dim, args.actor_hidden, 2 * action_dim, activation};
    critic_spec_ = {2, observation_dim + action_dim, args.critic_hidden, 1, activation};
    actor_parameters_ = torch::zeros({actor_spec_.ParameterCount()});
    actor_gradients_ = torch::zeros_like(actor_parameters_);
    critic_parameters_ = torch::zeros({critic_spec_.ParameterCount()});
    critic_gradients_ = torch::zeros_like(critic_parameters_);
    actor_ = LinearStack(actor_spec_, actor_parameters_, actor_gradients_);
    critic_ = LinearStack(critic_spec_, critic_parameters_, critic_gradients_);
    // The actor's loss differentiates through the critics without training them.
    critic_constant_ = LinearStack(critic_spec_, critic_parameters_, torch::Tensor());
    actor_.InitializeUniformFanIn();
    critic_.InitializeUniformFanIn();
    target_parameters_ = critic_parameters_.clone();
    target_ = LinearStack(critic_spec_, target_parameters_, torch::Tensor());
    actor_optimizer_ = FlatAdam(actor_parameters_, actor_gradients_, args.actor_lr);
    critic_optimizer_ = FlatAdam(critic_parameters_, critic_gradients_, args.critic_lr);
    alpha_optimizer_.learning_rate = args.alpha_lr;
    log_alpha_ = std::log(args.initial_alpha);
    target_entropy_ = args.target_entropy_per_action * action_dim;
    normalizer_ = RunningNormalizer(observation_dim, args.observation_clip);
    indices_ = torch::zeros({args.batch_size}, torch::kInt64);
    next_noise_ = torch::zeros({args.batch_size, action_dim});
    policy_noise_ = torch::zeros({args.batch_size, action_dim});
    next_noise_log_density_ = torch::zeros({args.batch_size});
    policy_noise_log_density_ = torch::zeros({args.batch_size});
    if (guide_offset_ >= 0) {
      guide_mid_ = torch::empty({1, action_dim});
      guide_inverse_half_ = torch::empty({1, action_dim});
      for (int i = 0; i < action_dim; ++i) {
        guide_mid_.data_ptr<float>()[i] = static_cast<float>(0.5 * (action_low[i] + action_high[i]));
        guide_inverse_half_.data_ptr<float>()[i] =
            static_cast<float>(2.0 / (action_high[i] - action_low[i]));
      }
    }
  }

  const LinearStackSpec& actor_spec() const { return actor_spec_; }
  const LinearStackSpec& critic_spec() const { return critic_spec_; }
  const torch::Tensor& actor_parameters() const { return actor_parameters_; }
  RunningNormalizer& normalizer() { return normalizer_; }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  double alpha() const { return std::exp(log_alpha_); }

  // Sampled squashed actions in [-1, 1] for a batch of raw observations (the deterministic
  // action is the exported policy's, rl::Policy::Act).
  void Act(const tasks::RowMatrix& observations, Rng& rng, tasks::RowMatrix* actions) {
    torch::InferenceMode inference;
    const int rows = static_cast<int>(observations.rows());
    torch::Tensor input = torch::empty({rows, observation_dim_});
    float* in = input.data_ptr<float>();
    Eigen::VectorXd normalized(observation_dim_);
    for (int n = 0; n < rows; ++n) {
      if (args_.normalize_observations) {
        normalizer_.Normalize(observations.row(n).transpose(), normalized);
      } else {
        normalized = observations.row(n).transpose();
      }
      for (int i = 0; i < observation_dim_; ++i) in[n * observation_dim_ + i] = normalized[i];
    }
    const torch::Tensor output = actor_.Forward(input);
    const float* out = output.data_ptr<float>();
    for (int n = 0; n < rows; ++n) {
      for (int i = 0; i < action_dim_; ++i) {
        const double mean = out[n * 2 * action_dim_ + i];
        const double raw = out[n * 2 * action_dim_ + action_dim_ + i];
        const double std = (raw > 20.0 ? raw : std::log1p(std::exp(raw))) + args_.min_std;
        (*actions)(n, i) = std::tanh(mean + std * rng.Normal());
      }
    }
  }

  // The deterministic squashed action tanh(mean) in [-1, 1] for one raw observation (what
  // rl::Policy::Act gives before scaling); the normaliser is not updated.
  void ActDeterministic(const Eigen::Ref<const Eigen::VectorXd>& observation,
                        Eigen::Ref<Eigen::VectorXd> squashed) const {
    Eigen::VectorXd normalized = observation;
    if (args_.normalize_observations) normalizer_.Normalize(observation, normalized);
    torch::InferenceMode inference;
    torch::Tensor input = torch::empty({1, observation_dim_});
    for (int i = 0; i < observation_dim_; ++i) {
      input.data_ptr<float>()[i] = static_cast<float>(normalized[i]);
    }
    const torch::Tensor output = actor_.Forward(input);
    for (int i = 0; i < action_dim_; ++i) squashed[i] = std::tanh(output.data_ptr<float>()[i]);
  }

  // One gradient step of the critics, optionally of the actor and alpha, then the Polyak step.
  // `guide_weight` > 0 adds the cloning term toward the guide action to the actor's loss
  // (needs a guide_offset). Returns the name of the first loss that is not finite (and leaves
  // the networks untouched by it), or nullptr.
  const char* Update(const ReplayBuffer& buffer, Rng& rng, bool update_actor,
                     double guide_weight = 0.0) {
    // Sample a batch and the two noise draws from the run's generator.
    buffer.SampleIndices(rng, indices_);
    FillNormal(rng, next_noise_, next_noise_log_density_);
    FillNormal(rng, policy_noise_, policy_noise_log_density_);
    const torch::Tensor raw_observations = buffer.observations().index_select(0, indices_);
    torch::Tensor observations = Normalize(raw_observations);
    torch::Tensor next_observations =
        Normalize(buffer.next_observations().index_select(0, indices_));
    const torch::Tensor actions = buffer.actions().index_select(0, indices_);
    const torch::Tensor rewards = buffer.rewards().index_select(0, indices_);
    const torch::Tensor terminated = buffer.terminated().index_select(0, indices_);
    const double alpha = std::exp(log_alpha_);

    // Soft Bellman target (eq. 12) from the target critics at a fresh next action.
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      torch::Tensor next_u, next_log_prob;
      SampleActor(next_observations, next_noise_, next_noise_log_density_, &next_u,
                  &next_log_prob);
      const torch::Tensor next_q =
          std::get<0>(target_.Forward(torch::cat({next_observations, torch::tanh(next_u)}, 1))
                          .min(0));
      target = args_.reward_scale * rewards + args_.gamma * (1.0 - terminated) *
                             (next_q - alpha * next_log_prob.unsqueeze(1));
    }

    // Critic step (eq. 11): both critics' squared Bellman errors, summed.
    const torch::Tensor q = critic_.Forward(torch::cat({observations, actions}, 1));
    const torch::Tensor critic_loss = (q - target).pow(2).mean({1, 2}).sum();
    last_critic_loss_ = critic_loss.item<double>();
    if (!std::isfinite(last_critic_loss_)) return "critic loss";
    critic_gradients_.zero_();
    critic_loss.backward();
    critic_optimizer_.Step();
    last_q_mean_ = q.mean().item<double>();

    // Actor step (eq. 13) through the (not trained here) critics, then alpha.
    if (update_actor) {
      torch::Tensor u, log_prob, mean;
      SampleActor(observations, policy_noise_, policy_noise_log_density_, &u, &log_prob, &mean);
      const torch::Tensor q_pi =
          std::get<0>(critic_constant_.Forward(torch::cat({observations, torch::tanh(u)}, 1))
                          .min(0));
      torch::Tensor actor_loss = (alpha * log_prob - q_pi.squeeze(1)).mean();
      // Cloning toward the guide (as TD3+BC: weighted by the critics' mean |Q| so that the
      // weight does not depend on the reward scale, with a floor of 1 that keeps cloning alive
      // while the critics are still near zero): mean squared error of tanh(mean).
      if (guide_weight > 0.0) {
        const torch::Tensor guide =
            ((raw_observations.narrow(1, guide_offset_, action_dim_) - guide_mid_) *
             guide_inverse_half_)
                .clamp(-1.0, 1.0);
        const torch::Tensor cloning = (torch::tanh(mean) - guide).pow(2).mean();
        last_guide_loss_ = cloning.item<double>();
        const double q_scale = std::max(1.0, q_pi.abs().mean().item<double>());
        actor_loss = actor_loss + guide_weight * q_scale * cloning;
      }
      last_actor_loss_ = actor_loss.item<double>();
      if (!std::isfinite(last_actor_loss_)) return "actor loss";
      actor_gradients_.zero_();
      actor_loss.backward();
      actor_optimizer_.Step();
      const double mean_log_prob = log_prob.mean().item<double>();
      last_entropy_ = -mean_log_prob;
      // Alpha loss -log(alpha) (log pi + target entropy): its gradient in log(alpha).
      if (args_.autotune_entropy) {
        const double gradient = -(mean_log_prob + target_entropy_);
        last_alpha_loss_ = -log_alpha_ * (mean_log_prob + target_entropy_);
        log_alpha_ = alpha_optimizer_.Step(log_alpha_, gradient);
      }
    }
    PolyakUpdate(target_parameters_, critic_parameters_, args_.tau);
    return nullptr;
  }

  double last_critic_loss() const { return last_critic_loss_; }
  double last_actor_loss() const { return last_actor_loss_; }
  double last_alpha_loss() const { return last_alpha_loss_; }
  double last_entropy() const { return last_entropy_; }
  double last_q_mean() const { return last_q_mean_; }
  double last_guide_loss() const { return last_guide_loss_; }

  void Save(CheckpointWriter& writer) {
    SaveNetwork(writer, "actor", actor_parameters_, &actor_optimizer_);
    SaveNetwork(writer, "critic", critic_parameters_, &critic_optimizer_);
    SaveNetwork(writer, "critic_target", target_parameters_, nullptr);
    writer.PutText("layout", Layout());
    writer.PutText("alpha", fmt::format("{:a} {:a} {:a} {}", log_alpha_, alpha_optimizer_.m,
                                        alpha_optimizer_.v, alpha_optimizer_.steps));
    writer.PutText("normalizer", normalizer_.SaveState());
    // The last update's diagnostics, so that a log row written right after a resume matches.
    writer.PutText("last_losses", fmt::format("{:a} {:a} {:a} {:a} {:a}", last_critic_loss_,
                                              last_actor_loss_, last_alpha_loss_, last_entropy_,
                                              last_q_mean_));
  }

  void Load(const CheckpointReader& reader) {
    const std::string stored = reader.GetText("layout");
    if (stored != Layout()) {
      throw InputError("checkpoint '" + reader.path() + "' does not match the configuration: it " +
                       "holds " + stored + ", the config asks for " + Layout());
    }
    LoadNetwork(reader, "actor", actor_spec_.Describe(), actor_parameters_, &actor_optimizer_);
    LoadNetwork(reader, "critic", critic_spec_.Describe(), critic_parameters_,
                &critic_optimizer_);
    LoadNetwork(reader, "critic_target", critic_spec_.Describe(), target_parameters_, nullptr);
    const std::string alpha = reader.GetText("alpha");
    char* end = nullptr;
    log_alpha_ = std::strtod(alpha.c_str(), &end);
    alpha_optimizer_.m = std::strtod(end, &end);
    alpha_optimizer_.v = std::strtod(end, &end);
    alpha_optimizer_.steps = std::strtoll(end, &end, 10);
    if (!std::isfinite(log_alpha_)) {
      throw InputError("checkpoint '" + reader.path() + "': the entropy coefficient is corrupt");
    }
    normalizer_.LoadState(reader.GetText("normalizer"));
    const std::string losses = reader.GetText("last_losses");
    end = const_cast<char*>(losses.c_str());
    for (double* value : {&last_critic_loss_, &last_actor_loss_, &last_alpha_loss_,
                          &last_entropy_, &last_q_mean_}) {
      *value = std::strtod(end, &end);
    }
  }

 private:
  std::string Layout() const {
    return "SAC actor " + actor_spec_.Describe() + ", critics " + critic_spec_.Describe();
  }

  torch::Tensor Normalize(const torch::Tensor& observations) const {
    if (!args_.normalize_observations) return observations;
    const Eigen::VectorXd inverse_std = normalizer_.InverseStd();
    torch::Tensor mean = torch::empty({1, observation_dim_});
    torch::Tensor scale = torch::empty({1, observation_dim_});
    for (int i = 0; i < observation_dim_; ++i) {
      mean.data_ptr<float>()[i] = static_cast<float>(normalizer_.mean()[i]);
      scale.data_ptr<float>()[i] = static_cast<float>(inverse_std[i]);
    }
    return ((observations - mean) * scale).clamp(-args_.observation_clip, args_.observation_clip);
  }

  // u = mean + std * noise and the squashed Gaussian's log-density of tanh(u). With
  // z = (u - mean) / std = noise, the Gaussian part is sum(-noise^2 / 2 - log(2 pi) / 2 - log std);
  // its first term is a constant per draw (zero total gradient), precomputed by FillNormal.
  // Equals SquashedGaussianLogProb(u, mean, std) with fewer tensor operations.
  // `mean_out`, when given, receives the means.
  void SampleActor(const torch::Tensor& observations, const torch::Tensor& noise,
                   const torch::Tensor& noise_log_density, torch::Tensor* u,
                   torch::Tensor* log_prob, torch::Tensor* mean_out = nullptr) const {
    const torch::Tensor output = actor_.Forward(observations);
    const torch::Tensor mean = output.narrow(1, 0, action_dim_);
    if (mean_out != nullptr) *mean_out = mean;
    const torch::Tensor std = SoftplusStd(output.narrow(1, action_dim_, action_dim_),
                                          args_.min_std);
    *u = torch::addcmul(mean, std, noise);
    *log_prob = noise_log_density - (torch::log(std) + TanhLogDetJacobianTerms(*u)).sum(1);
  }

  // Standard normal draws, and per row sum(-z^2 / 2) - d log(2 pi) / 2.
  static void FillNormal(Rng& rng, torch::Tensor& tensor, torch::Tensor& row_log_density) {
    float* p = tensor.data_ptr<float>();
    float* row = row_log_density.data_ptr<float>();
    const std::int64_t rows = tensor.size(0), cols = tensor.size(1);
    const double half_log_two_pi = 0.5 * std::log(2.0 * M_PI);
    for (std::int64_t r = 0; r < rows; ++r) {
      double sum = 0.0;
      for (std::int64_t c = 0; c < cols; ++c) {
        const double z = rng.Normal();
        p[r * cols + c] = static_cast<float>(z);
        sum += -0.5 * z * z - half_log_two_pi;
      }
      row[r] = static_cast<float>(sum);
    }
  }

  SacArgs args_;
  int observation_dim_;
  int action_dim_;
  int guide_offset_ = -1;
  torch::Tensor guide_mid_, guide_inverse_half_;  // action units -> squashed, {1, action_dim}
  LinearStackSpec actor_spec_;
  LinearStackSpec critic_spec_;
  torch::Tensor actor_parameters_, actor_gradients_;
  torch::Tensor critic_parameters_, critic_gradients_;
  torch::Tensor target_parameters_;
  LinearStack actor_, critic_, critic_constant_, target_;
  FlatAdam actor_optimizer_, critic_optimizer_;
  ScalarAdam alpha_optimizer_;
  double log_alpha_ = 0.0;
  double target_entropy_ = -1.0;
  RunningNormalizer normalizer_;
  torch::Tensor indices_, next_noise_, policy_noise_;
  torch::Tensor next_noise_log_density_, policy_noise_log_density_;
  double last_critic_loss_ = std::numeric_limits<double>::quiet_NaN();
  double last_actor_loss_ = std::numeric_limits<double>::quiet_NaN();
  double last_alpha_loss_ = std::numeric_limits<double>::quiet_NaN();
  double last_entropy_ = std::numeric_limits<double>::quiet_NaN();
  double last_q_mean_ = std::numeric_limits<double>::quiet_NaN();
  double last_guide_loss_ = std::numeric_limits<double>::quiet_NaN();
};

PolicyDescription DescribePolicy(const SacAgent& agent, const SacArgs& args,
                                 const tasks::Task& task) {
  PolicyDescription d;
  d.algorithm = "sac";
  d.task = task.name();
  d.actor = agent.actor_spec();
  d.squash = "tanh";
  d.action_low = task.action_space().low;
  d.action_high = task.action_space().high;
  d.normalize_observations = args.normalize_observations;
  d.normalizer = agent.normalizer();
  return d;
}

}  // namespace

TrainSummary TrainSac(const SacArgs& args, const tasks::Task& prototype, const RunOptions& options) {
  // ---- Setup: validated args, folder, env, agent, buffer, log.
  ValidateArgs(args);
  if (args.keep_best_validation && args.validation_every == 0) {
    throw InputError("sac: keep_best_validation needs validations: validation_every must be in "
                     "[1, inf), not 0");
  }
  ConfigureTorchRuntime();
  torch::manual_seed(args.seed);
  TrainingRun run(options, "sac", prototype, ArgsToYaml(args));
  const std::string& checkpoint_path = run.checkpoint_path();
  const std::string& policy_path = run.policy_path();

  tasks::VectorEnv env(prototype, args.num_envs, args.num_threads,
                       tasks::DeriveSeed(args.seed, 1));
  const int observation_dim = env.observation_dim();
  const int action_dim = env.action_dim();
  const Eigen::VectorXd action_low = prototype.action_space().low;
  const Eigen::VectorXd action_high = prototype.action_space().high;
  const bool guided = args.guide_warmup || args.guide_bc_weight > 0.0;
  const int guide_offset = prototype.guide_action_offset();
  if (guided && guide_offset < 0) {
    throw InputError("sac: guide_warmup and guide_bc_weight need a task whose observation "
                     "carries a guide action (docking_mpc, planar_lab_mpc); task '" +
                     prototype.name() + "' has none");
  }
  SacAgent agent(args, observation_dim, action_dim, guided ? guide_offset : -1, action_low,
                 action_high);
  ReplayBuffer buffer(std::min<std::int64_t>(args.buffer_size, args.total_steps + args.num_envs),
                      observation_dim, action_dim);
  Rng rng(tasks::DeriveSeed(args.seed, 2));
  EpisodeWindow episodes;
  std::vector<std::string> columns = {"steps", "episodes", "return_mean", "return_min",
                                      "return_max", "critic_loss", "actor_loss", "alpha",
                                      "alpha_loss", "entropy", "q_mean"};
  if (args.guide_bc_weight > 0.0) columns.insert(columns.end(), {"guide_weight", "guide_loss"});
  columns.insert(columns.end(), ValidationColumns().begin(), ValidationColumns().end());
  columns.insert(columns.end(), {"steps_per_second", "wall_seconds"});
  ProgressLog log(run.FilePath("progress.csv"), columns, /*timing_columns=*/2);
  std::int64_t steps = 0;
  // The cloning weight at `step` (guide_bc_decay_steps: linear to 0).
  auto guide_weight = [&](std::int64_t step) {
    if (args.guide_bc_decay_steps <= 0) return args.guide_bc_weight;
    return args.guide_bc_weight *
           std::max(0.0, 1.0 - static_cast<double>(step) / args.guide_bc_decay_steps);
  };
  std::int64_t updates = 0;
  BestValidation best;  // keep_best_validation: the validation policy.pt holds
  // A curriculum task starts at its first level (Task::SetTrainingProgress).
  env.SetTrainingProgress(0.0);
  env.Reset();

  // ---- Resume: everything the loop depends on comes back from the checkpoint.
  if (options.resume) {
    CheckpointReader reader(checkpoint_path, kCheckpointFormat, "checkpoint");
    if (reader.GetText("algorithm") != "sac") {
      throw InputError("checkpoint '" + checkpoint_path + "' was written by " +
                       reader.GetText("algorithm") + ", not sac");
    }
    agent.Load(reader);
    env.LoadState(reader.GetText("env"));
    rng.LoadState(reader.GetText("rng"));
    episodes.LoadState(reader.GetText("episodes"));
    log.Restore(reader.GetText("progress_csv"));
    steps = std::stoll(reader.GetText("steps"));
    updates = std::stoll(reader.GetText("updates"));
    if (args.keep_best_validation) best.LoadState(reader.GetText("best_validation"));
    if (reader.GetText("has_replay") == "1") {
      buffer.Load(reader);
    } else {
      std::fprintf(stderr, "sac: warning: the checkpoint holds no replay buffer; the resumed run "
                           "refills it and will not reproduce an uninterrupted run\n");
    }
  }

  // policy.pt from the current actor (the latest one, or the best validation's with
  // keep_best_validation).
  auto export_policy = [&]() {
    ExportPolicy(policy_path, DescribePolicy(agent, args, prototype), agent.actor_parameters());
  };

  auto save_checkpoint = [&]() {
    CheckpointWriter writer(kCheckpointFormat);
    writer.PutText("algorithm", "sac");
    writer.PutText("config", ArgsToYaml(args));
    agent.Save(writer);
    writer.PutText("env", env.SaveState());
    writer.PutText("rng", rng.SaveState());
    writer.PutText("episodes", episodes.SaveState());
    writer.PutText("progress_csv", log.checkpoint_text());
    writer.PutText("steps", std::to_string(steps));
    writer.PutText("updates", std::to_string(updates));
    writer.PutText("has_replay", args.checkpoint_replay_buffer ? "1" : "0");
    if (args.checkpoint_replay_buffer) buffer.Save(writer);
    if (args.keep_best_validation) writer.PutText("best_validation", best.SaveState());
    writer.Save(checkpoint_path);
    if (!args.keep_best_validation) export_policy();
  };

  // The deterministic policy as exported, played by the validation episodes.
  auto act_deterministic = [&](const Eigen::Ref<const Eigen::VectorXd>& observation,
                               Eigen::Ref<Eigen::VectorXd> action) {
    agent.ActDeterministic(observation, action);
    for (int i = 0; i < action_dim; ++i) {
      action[i] = ScaleAction(action[i], action_low[i], action_high[i]);
    }
  };

  // ---- Collect and learn.
  tasks::RowMatrix observations = env.observations();
  tasks::RowMatrix squashed(args.num_envs, action_dim);
  tasks::RowMatrix env_actions(args.num_envs, action_dim);
  if (args.normalize_observations && steps == 0) agent.normalizer().Update(observations);
  std::int64_t steps_at_last_log = steps;
  auto last_log_time = std::chrono::steady_clock::now();
  std::int64_t next_log = (steps / args.log_every + 1) * args.log_every;
  std::int64_t next_checkpoint = (steps / args.checkpoint_every + 1) * args.checkpoint_every;
  while (steps < args.total_steps) {
    // Until learning starts uniform random actions (guide_warmup: the guide action plus
    // noise), then the stochastic actor.
    if (steps < args.learning_starts && args.guide_warmup) {
      for (int n = 0; n < args.num_envs; ++n) {
        for (int i = 0; i < action_dim; ++i) {
          const double guide =
              UnscaleAction(observations(n, guide_offset + i), action_low[i], action_high[i]);
          squashed(n, i) = std::clamp(guide + args.guide_noise * rng.Normal(), -1.0, 1.0);
        }
      }
    } else if (steps < args.learning_starts) {
      for (int n = 0; n < args.num_envs; ++n) {
        for (int i = 0; i < action_dim; ++i) squashed(n, i) = rng.Uniform(-1.0, 1.0);
      }
    } else {
      agent.Act(observations, rng, &squashed);
    }
    for (int n = 0; n < args.num_envs; ++n) {
      for (int i = 0; i < action_dim; ++i) {
        env_actions(n, i) = ScaleAction(squashed(n, i), action_low[i], action_high[i]);
      }
    }
    env.SetTrainingProgress(static_cast<double>(steps) / static_cast<double>(args.total_steps));
    env.Step(env_actions);
    buffer.AddVectorStep(observations, squashed, env);
    episodes.Add(env.finished_episodes());
    observations = env.observations();
    if (args.normalize_observations) agent.normalizer().Update(observations);
    steps += args.num_envs;

    if (steps >= args.learning_starts) {
      // guide_pretrain_updates extra steps the first time (a resumed run has made them).
      const std::int64_t extra =
          steps - args.num_envs < args.learning_starts ? args.guide_pretrain_updates : 0;
      for (std::int64_t k = 0; k < UpdatesDue(args.updates_per_step, steps - args.num_envs, steps) + extra;
           ++k) {
        if (const char* bad = agent.Update(buffer, rng, updates % args.policy_frequency == 0,
                                           guide_weight(steps))) {
          ThrowDiverged("sac", bad, std::nan(""), steps, "actor_lr / critic_lr",
                        checkpoint_path);
        }
        ++updates;
      }
    }

    // A log row (and progress line) every log_every steps, at each validation (every
    // validation_every steps: the deterministic policy on fixed seeds) and at the end.
    const bool validate = ValidationDue(steps - args.num_envs, steps, args.validation_every);
    if (validate || steps >= next_log || steps >= args.total_steps) {
      if (steps >= next_log) next_log += args.log_every;
      const auto now = std::chrono::steady_clock::now();
      const double interval = std::chrono::duration<double>(now - last_log_time).count();
      const double rate = interval > 0 ? (steps - steps_at_last_log) / interval : 0.0;
      steps_at_last_log = steps;
      std::optional<ValidationResult> validation;
      if (validate) {
        validation = Validate(act_deterministic, prototype, args.validation_episodes,
                              args.validation_seed, steps);
        if (options.progress) PrintValidation("sac", *validation);
        if (args.keep_best_validation && best.Offer(*validation)) {
          export_policy();
          if (options.progress) {
            std::fprintf(stderr, "sac  policy.pt is now the policy of step %lld\n",
                         static_cast<long long>(steps));
          }
        }
      }
      last_log_time = std::chrono::steady_clock::now();  // the rate leaves validations out
      double mean, min, max;
      episodes.TakeWindow(&mean, &min, &max);
      std::vector<std::optional<double>> row = {
          static_cast<double>(steps), static_cast<double>(episodes.total_episodes()), mean, min,
          max, agent.last_critic_loss(), agent.last_actor_loss(), agent.alpha(),
          agent.last_alpha_loss(), agent.last_entropy(), agent.last_q_mean()};
      if (args.guide_bc_weight > 0.0) {
        row.insert(row.end(), {guide_weight(steps), agent.last_guide_loss()});
      }
      const std::vector<std::optional<double>> validation_cells = ValidationCells(validation);
      row.insert(row.end(), validation_cells.begin(), validation_cells.end());
      row.insert(row.end(), {rate, run.WallSeconds()});
      log.Append(row);
      if (options.progress) {
        std::fprintf(stderr,
                     "sac  step %lld/%lld  return %.1f (last 10)  critic %.3g  alpha %.3g  "
                     "%.0f steps/s\n",
                     static_cast<long long>(steps), static_cast<long long>(args.total_steps),
                     episodes.RecentMean(), agent.last_critic_loss(), agent.alpha(), rate);
      }
    }
    if (steps >= next_checkpoint || steps >= args.total_steps) {
      next_checkpoint += args.checkpoint_every;
      save_checkpoint();
    }
  }

  // ---- Final deterministic evaluation of the exported policy: the last one, or the best
  // validation's (keep_best_validation; the last one when no validation ran).
  if (!args.keep_best_validation || best.empty()) export_policy();
  return run.Finish(prototype, steps, episodes, args.final_eval_episodes,
                    tasks::DeriveSeed(args.seed, 3), best.empty() ? steps : best.step());
}

// ---- The update-timing probe for bench/rl_bench.cc.
struct SacUpdateProbe::Impl {
  Impl(const SacArgs& args, int observation_dim, int action_dim)
      : agent(args, observation_dim, action_dim),
        buffer(10 * args.batch_size, observation_dim, action_dim),
        rng(args.seed) {
    std::vector<double> s(observation_dim), s_next(observation_dim);
    std::vector<float> a(action_dim);
    for (std::int64_t k = 0; k < buffer.capacity(); ++k) {
      for (double& x : s) x = rng.Normal();
      for (double& x : s_next) x = rng.Normal();
      for (float& x : a) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
      buffer.Add(s.data(), a.data(), rng.Normal(), s_next.data(), rng.Uniform() < 0.01);
    }
  }
  SacAgent agent;
  ReplayBuffer buffer;
  Rng rng;
};

SacUpdateProbe::SacUpdateProbe(const SacArgs& args, int observation_dim, int action_dim) {
  ValidateArgs(args);
  ConfigureTorchRuntime();
  torch::manual_seed(args.seed);
  impl_ = std::make_unique<Impl>(args, observation_dim, action_dim);
}
SacUpdateProbe::~SacUpdateProbe() = default;
void SacUpdateProbe::Update() {
  const char* diverged = impl_->agent.Update(impl_->buffer, impl_->rng, true);
  SLOSHDOCK_ASSERT(diverged == nullptr, "the probe's update diverged");
}
double SacUpdateProbe::last_critic_loss() const { return impl_->agent.last_critic_loss(); }

}  // namespace sloshdock::rl
