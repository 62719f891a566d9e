// Proximal policy optimisation (paper eqs. 6-10), read top to bottom as CleanRL's
// ppo_continuous_action: args -> setup (networks, optimiser, vector env) -> rollout -> GAE ->
// minibatch epochs with the clipped surrogate -> periodic validation, logging, checkpoints and
// the policy export.
//
// Policy: u ~ N(mean(s), exp(log_std)) with a state-independent log_std; the task receives
// clip(u, -1, 1) or tanh(u), scaled to its action bounds. The ratio of eq. 7 is taken on the
// Gaussian density of u (tanh's Jacobian cancels in it). A step cut by the time limit is
// bootstrapped with gamma V(final observation); a terminated step is not.
//
// MPC guidance (beyond the paper, off by default; ppo_args.h): for a task whose observation
// carries a guide action (Task::guide_action_offset), a pre-training phase flies the guide plus
// noise and fits the actor's mean to it, and the loss can add a cloning term toward the guide
// of the rollout's states.
#include <fmt/format.h>
#include <torch/types.h>
#include <torch/utils.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/rl/io/flat_checkpoint.h"
#include "sloshdock/rl/nets/flat_optimizer.h"
#include "sloshdock/rl/buffers/gae.h"
#include "sloshdock/rl/nets/gaussian_policy.h"
#include "sloshdock/rl/nets/linear_stack.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/io/policy_export.h"
#include "sloshdock/rl/algorithms/ppo_loss.h"
#include "sloshdock/rl/algorithms/run_log.h"
#include "sloshdock/rl/nets/running_normalizer.h"
#include "sloshdock/rl/algorithms/torch_runtime.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/rl/algorithms/validation.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

namespace {

constexpr const char* kCheckpointFormat = "sloshdock-checkpoint-v1";

// Actor, critic and log_std in one flat parameter buffer with one Adam optimiser (gradient
// clipping acts on the norm over all of them, as in CleanRL).
class PpoAgent {
 public:
  PpoAgent(const PpoArgs& args, int observation_dim, int action_dim) : action_dim_(action_dim) {
    const Activation activation = ParseActivation(args.activation);
    actor_spec_ = {1, observation_dim, args.actor_hidden, action_dim, activation};
    critic_spec_ = {1, observation_dim, args.critic_hidden, 1, activation};
    const std::int64_t actor_count = actor_spec_.ParameterCount();
    const std::int64_t critic_count = critic_spec_.ParameterCount();
    parameters_ = torch::zeros({actor_count + critic_count + action_dim});
    gradients_ = torch::zeros_like(parameters_);
    actor_ = LinearStack(actor_spec_, parameters_, gradients_, 0);
    critic_ = LinearStack(critic_spec_, parameters_, gradients_, actor_count);
    log_std_ = parameters_.narrow(0, actor_count + critic_count, action_dim).detach();
    log_std_.set_requires_grad(true);
    log_std_.mutable_grad() = gradients_.narrow(0, actor_count + critic_count, action_dim);
    // CleanRL's initialisation: orthogonal, gain sqrt(2); policy head 0.01, value head 1.
    actor_.InitializeOrthogonal(std::sqrt(2.0), 0.01);
    critic_.InitializeOrthogonal(std::sqrt(2.0), 1.0);
    {
      torch::NoGradGuard no_grad;
      log_std_.fill_(args.log_std_init);
    }
    optimizer_ = FlatAdam(parameters_, gradients_, args.learning_rate, 0.9, 0.999, 1e-5);
  }

  const LinearStackSpec& actor_spec() const { return actor_spec_; }
  FlatAdam& optimizer() { return optimizer_; }
  torch::Tensor& gradients() { return gradients_; }
  const torch::Tensor& log_std() const { return log_std_; }
  torch::Tensor Mean(const torch::Tensor& observations) const { return actor_.Forward(observations); }
  torch::Tensor Value(const torch::Tensor& observations) const {
    return critic_.Forward(observations).squeeze(1);
  }
  // The actor's part of the flat buffer (what the policy file holds).
  torch::Tensor ActorParameters() const {
    return parameters_.narrow(0, 0, actor_spec_.ParameterCount());
  }
  std::string Layout() const {
    return "PPO actor " + actor_spec_.Describe() + ", critic " + critic_spec_.Describe();
  }
  void Save(CheckpointWriter& writer) {
    SaveNetwork(writer, "agent", parameters_, &optimizer_);
    writer.PutText("layout", Layout());
  }
  void Load(const CheckpointReader& reader) {
    const std::string stored = reader.GetText("layout");
    if (stored != Layout()) {
      throw InputError("checkpoint '" + reader.path() + "' does not match the configuration: it " +
                       "holds " + stored + ", the config asks for " + Layout());
    }
    LoadNetwork(reader, "agent", Layout(), parameters_, &optimizer_);
  }

 private:
  int action_dim_;
  LinearStackSpec actor_spec_, critic_spec_;
  torch::Tensor parameters_, gradients_, log_std_;
  LinearStack actor_, critic_;
  FlatAdam optimizer_;
};

// Copies rows of doubles into a float tensor row range.
void CopyRows(const tasks::RowMatrix& rows, float* out) {
  const Eigen::Index n = rows.size();
  for (Eigen::Index i = 0; i < n; ++i) out[i] = static_cast<float>(rows.data()[i]);
}

}  // namespace

TrainSummary TrainPpo(const PpoArgs& args, const tasks::Task& prototype, const RunOptions& options) {
  // ---- Setup: validated args, folder, env, agent, normalisers, buffers, log.
  ValidateArgs(args);
  ConfigureTorchRuntime();
  torch::manual_seed(args.seed);
  TrainingRun run(options, "ppo", prototype, ArgsToYaml(args));
  const std::string& checkpoint_path = run.checkpoint_path();
  const std::string& policy_path = run.policy_path();

  tasks::VectorEnv env(prototype, args.num_envs, args.num_threads,
                       tasks::DeriveSeed(args.seed, 1));
  const int n_envs = args.num_envs;
  const int n_steps = args.rollout_steps;
  const int observation_dim = env.observation_dim();
  const int action_dim = env.action_dim();
  const std::int64_t batch = static_cast<std::int64_t>(n_envs) * n_steps;
  const std::int64_t iterations = (args.total_steps + batch - 1) / batch;
  const bool tanh_squash = args.action_squash == "tanh";
  const Eigen::VectorXd action_low = prototype.action_space().low;
  const Eigen::VectorXd action_high = prototype.action_space().high;
  const int guide_offset = prototype.guide_action_offset();
  const bool guided = args.guide_pretrain_steps > 0 || args.guide_bc_weight > 0.0;
  if (guided && guide_offset < 0) {
    throw InputError("ppo: guide_pretrain_steps and guide_bc_weight need a task whose "
                     "observation carries a guide action (docking_mpc, planar_lab_mpc); task '" +
                     prototype.name() + "' has none");
  }
  PpoAgent agent(args, observation_dim, action_dim);
  RunningNormalizer observation_normalizer(observation_dim, args.observation_clip);
  RunningNormalizer return_normalizer(1, args.observation_clip);
  Eigen::VectorXd running_returns = Eigen::VectorXd::Zero(n_envs);  // for reward scaling
  Rng rng(tasks::DeriveSeed(args.seed, 2));
  EpisodeWindow episodes;
  std::vector<std::string> columns = {"iteration", "steps", "episodes", "return_mean",
                                      "return_min", "return_max", "policy_loss", "value_loss",
                                      "entropy", "approx_kl", "clip_fraction",
                                      "explained_variance", "epochs", "learning_rate"};
  if (args.guide_bc_weight > 0.0) columns.push_back("guide_loss");
  columns.insert(columns.end(), ValidationColumns().begin(), ValidationColumns().end());
  columns.insert(columns.end(), {"steps_per_second", "wall_seconds"});
  ProgressLog log(run.FilePath("progress.csv"), columns, /*timing_columns=*/2);
  std::int64_t iteration = 0;
  // A curriculum task starts at its first level (Task::SetTrainingProgress).
  env.SetTrainingProgress(0.0);
  env.Reset();

  // Rollout storage, time-major: index t * n_envs + n.
  torch::Tensor observations = torch::zeros({batch, observation_dim});
  torch::Tensor raw_actions = torch::zeros({batch, action_dim});
  torch::Tensor log_probs = torch::zeros({batch});
  torch::Tensor rewards = torch::zeros({batch});
  torch::Tensor values = torch::zeros({batch});
  torch::Tensor advantages = torch::zeros({batch});
  torch::Tensor returns = torch::zeros({batch});
  torch::Tensor guides = torch::zeros({args.guide_bc_weight > 0.0 ? batch : 0, action_dim});
  std::vector<std::uint8_t> ended(batch, 0);
  // The guide action of `raw` rows, squashed to [-1, 1], into `out` (rows x action_dim).
  auto write_guides = [&](const tasks::RowMatrix& raw, float* out) {
    for (int n = 0; n < raw.rows(); ++n) {
      for (int i = 0; i < action_dim; ++i) {
        const double squashed = UnscaleAction(raw(n, guide_offset + i), action_low[i], action_high[i]);
        out[n * action_dim + i] = static_cast<float>(std::clamp(squashed, -1.0, 1.0));
      }
    }
  };
  // The cloning loss: mean squared distance of the squashed mean to the guide ("clip": the
  // mean itself, so that the gradient does not vanish outside [-1, 1]).
  auto cloning_loss = [&](const torch::Tensor& mean, const torch::Tensor& guide) {
    return ((tanh_squash ? torch::tanh(mean) : mean) - guide).pow(2).mean();
  };

  // ---- Resume.
  if (options.resume) {
    CheckpointReader reader(checkpoint_path, kCheckpointFormat, "checkpoint");
    if (reader.GetText("algorithm") != "ppo") {
      throw InputError("checkpoint '" + checkpoint_path + "' was written by " +
                       reader.GetText("algorithm") + ", not ppo");
    }
    agent.Load(reader);
    observation_normalizer.LoadState(reader.GetText("observation_normalizer"));
    return_normalizer.LoadState(reader.GetText("return_normalizer"));
    {
      torch::Tensor r = reader.GetTensorAnyShape("running_returns");
      if (r.numel() != n_envs || r.scalar_type() != torch::kDouble) {
        throw InputError("checkpoint '" + checkpoint_path + "' was written with another num_envs");
      }
      for (int n = 0; n < n_envs; ++n) running_returns[n] = r.data_ptr<double>()[n];
    }
    env.LoadState(reader.GetText("env"));
    rng.LoadState(reader.GetText("rng"));
    episodes.LoadState(reader.GetText("episodes"));
    log.Restore(reader.GetText("progress_csv"));
    iteration = std::stoll(reader.GetText("iteration"));
  }

  auto describe_policy = [&]() {
    PolicyDescription d;
    d.algorithm = "ppo";
    d.task = prototype.name();
    d.actor = agent.actor_spec();
    d.squash = args.action_squash;
    d.action_low = action_low;
    d.action_high = action_high;
    d.normalize_observations = args.normalize_observations;
    d.normalizer = observation_normalizer;
    return d;
  };
  auto save_checkpoint = [&]() {
    CheckpointWriter writer(kCheckpointFormat);
    writer.PutText("algorithm", "ppo");
    writer.PutText("config", ArgsToYaml(args));
    agent.Save(writer);
    writer.PutText("observation_normalizer", observation_normalizer.SaveState());
    writer.PutText("return_normalizer", return_normalizer.SaveState());
    writer.PutTensor("running_returns",
                     torch::from_blob(running_returns.data(), {n_envs}, torch::kDouble).clone());
    writer.PutText("env", env.SaveState());
    writer.PutText("rng", rng.SaveState());
    writer.PutText("episodes", episodes.SaveState());
    writer.PutText("progress_csv", log.checkpoint_text());
    writer.PutText("iteration", std::to_string(iteration));
    writer.Save(checkpoint_path);
    ExportPolicy(policy_path, describe_policy(), agent.ActorParameters());
  };

  // The current observations, normalised (the statistics are updated by the caller).
  tasks::RowMatrix normalized(n_envs, observation_dim);
  auto normalize_rows = [&](const tasks::RowMatrix& raw, tasks::RowMatrix* out) {
    for (int n = 0; n < raw.rows(); ++n) {
      if (args.normalize_observations) {
        Eigen::VectorXd row(observation_dim);
        observation_normalizer.Normalize(raw.row(n).transpose(), row);
        out->row(n) = row.transpose();
      } else {
        out->row(n) = raw.row(n);
      }
    }
  };
  if (args.normalize_observations && iteration == 0) {
    observation_normalizer.Update(env.observations());
  }
  normalize_rows(env.observations(), &normalized);

  // ---- Guide pre-training (a fresh run only): fly the guide action plus noise, then fit the
  // actor's mean to the guide on the flown states.
  if (args.guide_pretrain_steps > 0 && iteration == 0) {
    const std::int64_t steps_per_copy = (args.guide_pretrain_steps + n_envs - 1) / n_envs;
    const std::int64_t rows = steps_per_copy * n_envs;
    tasks::RowMatrix flown(rows, observation_dim);
    torch::Tensor pretrain_guides = torch::zeros({rows, action_dim});
    tasks::RowMatrix pretrain_actions(n_envs, action_dim);
    for (std::int64_t t = 0; t < steps_per_copy; ++t) {
      const tasks::RowMatrix& current = env.observations();
      flown.middleRows(t * n_envs, n_envs) = current;
      float* g = pretrain_guides.data_ptr<float>() + t * n_envs * action_dim;
      write_guides(current, g);
      for (int n = 0; n < n_envs; ++n) {
        for (int i = 0; i < action_dim; ++i) {
          const double squashed = std::clamp(g[n * action_dim + i] + args.guide_noise * rng.Normal(),
                                             -1.0, 1.0);
          pretrain_actions(n, i) = ScaleAction(squashed, action_low[i], action_high[i]);
        }
      }
      env.Step(pretrain_actions);
      if (args.normalize_observations) observation_normalizer.Update(env.observations());
    }
    tasks::RowMatrix flown_normalized(rows, observation_dim);
    normalize_rows(flown, &flown_normalized);
    torch::Tensor inputs = torch::empty({rows, observation_dim});
    CopyRows(flown_normalized, inputs.data_ptr<float>());
    std::vector<std::int64_t> shuffled(rows);
    double loss_sum = 0.0;
    int loss_count = 0;
    for (int epoch = 0; epoch < args.guide_pretrain_epochs; ++epoch) {
      std::iota(shuffled.begin(), shuffled.end(), 0);
      for (std::int64_t i = rows - 1; i > 0; --i) {
        std::swap(shuffled[i], shuffled[static_cast<std::int64_t>(rng.NextU64() % (i + 1))]);
      }
      loss_sum = 0.0;
      loss_count = 0;
      for (std::int64_t start = 0; start < rows; start += args.minibatch_size) {
        const std::int64_t size = std::min<std::int64_t>(args.minibatch_size, rows - start);
        const torch::Tensor index = torch::from_blob(shuffled.data() + start, {size}, torch::kInt64);
        const torch::Tensor loss = cloning_loss(agent.Mean(inputs.index_select(0, index)),
                                                pretrain_guides.index_select(0, index));
        agent.gradients().zero_();
        loss.backward();
        ClipGradientNorm(agent.gradients(), args.max_grad_norm);
        agent.optimizer().Step();
        loss_sum += loss.item<double>();
        ++loss_count;
      }
    }
    normalize_rows(env.observations(), &normalized);
    if (options.progress) {
      std::fprintf(stderr, "ppo  guide pre-training: %lld steps flown, cloning loss %.3g after %d epochs\n",
                   static_cast<long long>(rows), loss_count > 0 ? loss_sum / loss_count : 0.0,
                   args.guide_pretrain_epochs);
    }
  }

  // The deterministic policy as exported (the mean action through the normaliser, which it does
  // not update), played by the validation episodes.
  auto act_deterministic = [&](const Eigen::Ref<const Eigen::VectorXd>& observation,
                               Eigen::Ref<Eigen::VectorXd> action) {
    Eigen::VectorXd x = observation;
    if (args.normalize_observations) observation_normalizer.Normalize(observation, x);
    torch::InferenceMode inference;
    torch::Tensor input = torch::empty({1, observation_dim});
    float* in = input.data_ptr<float>();
    for (int i = 0; i < observation_dim; ++i) in[i] = static_cast<float>(x[i]);
    const torch::Tensor mean = agent.Mean(input);
    for (int i = 0; i < action_dim; ++i) {
      action[i] = ScaleAction(SquashAction(mean.data_ptr<float>()[i], tanh_squash), action_low[i],
                              action_high[i]);
    }
  };

  tasks::RowMatrix env_actions(n_envs, action_dim);
  tasks::RowMatrix final_normalized(1, observation_dim);
  std::vector<std::int64_t> order(batch);
  torch::Tensor step_input = torch::zeros({n_envs, observation_dim});
  torch::Tensor final_input = torch::zeros({1, observation_dim});

  while (iteration < iterations) {
    const auto iteration_start = std::chrono::steady_clock::now();
    ++iteration;
    if (args.anneal_lr) {
      agent.optimizer().set_learning_rate(
          args.learning_rate * (1.0 - static_cast<double>(iteration - 1) / iterations));
    }

    // ---- Rollout: n_steps steps of every copy with the current stochastic policy, at the
    // curriculum level of the steps done before it.
    env.SetTrainingProgress(static_cast<double>(iteration - 1) * batch / static_cast<double>(args.total_steps));
    for (int t = 0; t < n_steps; ++t) {
      const std::int64_t row0 = static_cast<std::int64_t>(t) * n_envs;
      CopyRows(normalized, step_input.data_ptr<float>());
      observations.narrow(0, row0, n_envs).copy_(step_input);
      if (args.guide_bc_weight > 0.0) {
        write_guides(env.observations(), guides.data_ptr<float>() + row0 * action_dim);
      }
      {
        torch::InferenceMode inference;
        const torch::Tensor mean = agent.Mean(step_input);
        const torch::Tensor value = agent.Value(step_input);
        const torch::Tensor std = torch::exp(agent.log_std());
        const float* m = mean.data_ptr<float>();
        const float* s = std.data_ptr<float>();
        float* u = raw_actions.data_ptr<float>() + row0 * action_dim;
        for (int n = 0; n < n_envs; ++n) {
          for (int i = 0; i < action_dim; ++i) {
            const double sample = m[n * action_dim + i] + s[i] * rng.Normal();
            u[n * action_dim + i] = static_cast<float>(sample);
            env_actions(n, i) =
                ScaleAction(SquashAction(sample, tanh_squash), action_low[i], action_high[i]);
          }
        }
        log_probs.narrow(0, row0, n_envs)
            .copy_(GaussianLogProb(raw_actions.narrow(0, row0, n_envs), mean,
                                   std.unsqueeze(0)));
        values.narrow(0, row0, n_envs).copy_(value);
      }
      env.Step(env_actions);
      episodes.Add(env.finished_episodes());

      // Rewards (optionally scaled by the running std of the discounted return), with the
      // truncation bootstrap gamma V(final observation) in the same units.
      float* r = rewards.data_ptr<float>() + row0;
      for (int n = 0; n < n_envs; ++n) {
        const double raw = env.rewards()[n];
        running_returns[n] = running_returns[n] * args.gamma + raw;
      }
      if (args.normalize_rewards) return_normalizer.Update(running_returns);
      const double reward_scale = args.normalize_rewards ? return_normalizer.InverseStd()[0] : 1.0;
      for (int n = 0; n < n_envs; ++n) {
        const bool terminated = env.terminated()[n] != 0;
        const bool truncated = env.truncated()[n] != 0;
        double reward = env.rewards()[n] * reward_scale;
        if (args.normalize_rewards) {
          reward = std::clamp(reward, -args.observation_clip, args.observation_clip);
        }
        if (truncated && !terminated) {
          normalize_rows(env.final_observations().row(n), &final_normalized);
          CopyRows(final_normalized, final_input.data_ptr<float>());
          torch::InferenceMode inference;
          const double final_value = agent.Value(final_input).item<double>();
          reward = AddTruncationBootstrap(reward, final_value, terminated, truncated, args.gamma);
        }
        r[n] = static_cast<float>(reward);
        ended[row0 + n] = (terminated || truncated) ? 1 : 0;
        if (terminated || truncated) running_returns[n] = 0.0;
      }
      if (args.normalize_observations) observation_normalizer.Update(env.observations());
      normalize_rows(env.observations(), &normalized);
    }

    // ---- GAE(lambda) advantages and returns (eq. 9).
    std::vector<float> last_values(n_envs);
    {
      torch::InferenceMode inference;
      CopyRows(normalized, step_input.data_ptr<float>());
      const torch::Tensor v = agent.Value(step_input);
      for (int n = 0; n < n_envs; ++n) last_values[n] = v.data_ptr<float>()[n];
    }
    ComputeGae(n_steps, n_envs, rewards.data_ptr<float>(), values.data_ptr<float>(),
               ended.data(), last_values.data(), args.gamma, args.gae_lambda,
               advantages.data_ptr<float>(), returns.data_ptr<float>());

    // ---- Minibatch epochs on the clipped surrogate (eqs. 7, 8, 10), with KL early stop.
    double policy_loss_sum = 0, value_loss_sum = 0, entropy_sum = 0, kl_sum = 0, clip_sum = 0;
    double guide_loss_sum = 0;
    int minibatches = 0;
    int epochs_done = 0;
    bool kl_stop = false;
    for (int epoch = 0; epoch < args.update_epochs && !kl_stop; ++epoch) {
      std::iota(order.begin(), order.end(), 0);
      for (std::int64_t i = batch - 1; i > 0; --i) {
        const std::int64_t j = static_cast<std::int64_t>(rng.NextU64() % (i + 1));
        std::swap(order[i], order[j]);
      }
      for (std::int64_t start = 0; start < batch; start += args.minibatch_size) {
        const std::int64_t size = std::min<std::int64_t>(args.minibatch_size, batch - start);
        const torch::Tensor index =
            torch::from_blob(order.data() + start, {size}, torch::kInt64);
        const torch::Tensor mb_observations = observations.index_select(0, index);
        const torch::Tensor mb_actions = raw_actions.index_select(0, index);
        const torch::Tensor mb_old_log_probs = log_probs.index_select(0, index);
        const torch::Tensor mb_returns = returns.index_select(0, index);
        const torch::Tensor mb_old_values = values.index_select(0, index);
        torch::Tensor mb_advantages = advantages.index_select(0, index);
        if (args.normalize_advantages && size > 1) {
          mb_advantages = (mb_advantages - mb_advantages.mean()) / (mb_advantages.std() + 1e-8);
        }

        const torch::Tensor mean = agent.Mean(mb_observations);
        const torch::Tensor log_std = agent.log_std().unsqueeze(0);
        const torch::Tensor new_log_probs = GaussianLogProb(mb_actions, mean, torch::exp(log_std));
        const torch::Tensor log_ratio = new_log_probs - mb_old_log_probs;
        const torch::Tensor ratio = torch::exp(log_ratio);
        const double approx_kl = ApproximateKl(log_ratio);
        const double clip_fraction = ClipFraction(ratio, args.clip_coef);
        // Stop before a step that would move the policy beyond the KL target.
        if (args.target_kl > 0.0 && approx_kl > args.target_kl) {
          kl_stop = true;
          break;
        }
        const torch::Tensor policy_loss =
            ClippedSurrogateLoss(ratio, mb_advantages, args.clip_coef);
        const torch::Tensor new_values = agent.Value(mb_observations);
        torch::Tensor value_loss;
        if (args.clip_value_loss) {
          const torch::Tensor clipped =
              mb_old_values + torch::clamp(new_values - mb_old_values, -args.clip_coef,
                                           args.clip_coef);
          value_loss = 0.5 * torch::max((new_values - mb_returns).pow(2),
                                        (clipped - mb_returns).pow(2))
                                 .mean();
        } else {
          value_loss = 0.5 * (new_values - mb_returns).pow(2).mean();
        }
        const torch::Tensor entropy = GaussianEntropy(agent.log_std());
        torch::Tensor loss =
            policy_loss - args.entropy_coef * entropy + args.value_coef * value_loss;
        if (args.guide_bc_weight > 0.0) {
          const torch::Tensor cloning = cloning_loss(mean, guides.index_select(0, index));
          loss = loss + args.guide_bc_weight * cloning;
          guide_loss_sum += cloning.item<double>();
        }
        agent.gradients().zero_();
        loss.backward();
        const double gradient_norm = ClipGradientNorm(agent.gradients(), args.max_grad_norm);
        if (!std::isfinite(gradient_norm)) {
          ThrowDiverged("ppo", "gradient norm", gradient_norm, iteration * batch,
                        "learning_rate or max_grad_norm", checkpoint_path);
        }
        agent.optimizer().Step();

        policy_loss_sum += policy_loss.item<double>();
        value_loss_sum += value_loss.item<double>();
        entropy_sum += entropy.item<double>();
        kl_sum += approx_kl;
        clip_sum += clip_fraction;
        ++minibatches;
      }
      if (!kl_stop) ++epochs_done;
    }

    // This iteration's time for its speed (rollout and update, not the validation below).
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                         iteration_start).count();

    // ---- Validation every validation_every steps: the deterministic policy on fixed seeds.
    std::optional<ValidationResult> validation;
    if (ValidationDue((iteration - 1) * batch, iteration * batch, args.validation_every)) {
      validation = Validate(act_deterministic, prototype, args.validation_episodes,
                            args.validation_seed, iteration * batch);
      if (options.progress) PrintValidation("ppo", *validation);
    }

    // ---- Log row: losses, KL, clip fraction, explained variance, validation, speed.
    double explained_variance;
    {
      torch::NoGradGuard no_grad;
      const double var_returns = returns.var().item<double>();
      explained_variance = var_returns > 0
                               ? 1.0 - (returns - values).var().item<double>() / var_returns
                               : std::numeric_limits<double>::quiet_NaN();
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double mb = minibatches > 0 ? minibatches : nan;
    double mean, min, max;
    episodes.TakeWindow(&mean, &min, &max);
    std::vector<std::optional<double>> row = {
        static_cast<double>(iteration), static_cast<double>(iteration * batch),
        static_cast<double>(episodes.total_episodes()), mean, min, max, policy_loss_sum / mb,
        value_loss_sum / mb, entropy_sum / mb, kl_sum / mb, clip_sum / mb, explained_variance,
        static_cast<double>(epochs_done), agent.optimizer().learning_rate()};
    if (args.guide_bc_weight > 0.0) row.push_back(guide_loss_sum / mb);
    const std::vector<std::optional<double>> validation_cells = ValidationCells(validation);
    row.insert(row.end(), validation_cells.begin(), validation_cells.end());
    row.insert(row.end(), {seconds > 0 ? batch / seconds : 0.0, run.WallSeconds()});
    log.Append(row);
    if (options.progress) {
      std::fprintf(stderr,
                   "ppo  iteration %lld/%lld  step %lld  return %.1f (last 10)  kl %.2g  "
                   "epochs %d  %.0f steps/s\n",
                   static_cast<long long>(iteration), static_cast<long long>(iterations),
                   static_cast<long long>(iteration * batch), episodes.RecentMean(), kl_sum / mb,
                   epochs_done, seconds > 0 ? batch / seconds : 0.0);
    }
    if (iteration % args.checkpoint_every == 0 || iteration == iterations) save_checkpoint();
  }

  // ---- Final deterministic evaluation of the exported policy.
  ExportPolicy(policy_path, describe_policy(), agent.ActorParameters());
  return run.Finish(prototype, iteration * batch, episodes, args.final_eval_episodes,
                    tasks::DeriveSeed(args.seed, 3), iteration * batch);
}

}  // namespace sloshdock::rl
