// Speed of the RL layer, single-threaded:
// - one SAC update (critics, actor, alpha, Polyak) with our flat-parameter agent, against the
//   in-process baseline of the same update written the usual libtorch way (torch::nn::Linear
//   modules, torch::optim::Adam per network, separate twin critics);
// - the whole SAC 64-64 Pendulum run of 20 000 steps (configs/rl/sac_pendulum.yaml, batch 256, and
//   RLtools' batch 100);
// - PPO environment steps per second on Pendulum;
// - single-observation inference of the shipped docking actors, PPO 128-64 and SAC 256-128-64:
//   the portable path every flight uses (rl::MlpEvaluator in double) against libtorch's float
//   forward of the same weights (Policy::LibtorchActionMeans), in the same process.
// Compare with docs/rl.md, "Reference figures of other libraries" (RLtools, Stable-Baselines3,
// CleanRL on this kind of machine).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <filesystem>

#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/rl/algorithms/torch_runtime.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace {

using sloshdock::rl::SacArgs;

SacArgs UpdateArgs(int width_case, int batch) {
  SacArgs args;
  args.batch_size = batch;
  if (width_case == 0) {
    args.actor_hidden = {64, 64};
    args.critic_hidden = {64, 64};
    args.activation = "relu";
  }
  return args;
}

const char* WidthName(int width_case) { return width_case == 0 ? "64-64" : "256-128-64"; }

// Our update: range(0) = 0 for 64-64 relu, 1 for 256-128-64 tanh; range(1) = batch.
void BM_SacUpdate(benchmark::State& state) {
  const SacArgs args = UpdateArgs(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  sloshdock::rl::SacUpdateProbe probe(args, 3, 1);
  for (int i = 0; i < 20; ++i) probe.Update();  // warm the allocator
  for (auto _ : state) {
    probe.Update();
    benchmark::DoNotOptimize(probe.last_critic_loss());
  }
  state.SetLabel(std::string(WidthName(static_cast<int>(state.range(0)))) + ", batch " +
                 std::to_string(state.range(1)));
}
BENCHMARK(BM_SacUpdate)->Args({0, 100})->Args({0, 256})->Args({1, 256})->Unit(benchmark::kMillisecond);

// The baseline: the same SAC update the way a libtorch user would write it first.
torch::nn::Sequential Mlp(int in, const std::vector<int>& hidden, int out, bool relu) {
  torch::nn::Sequential net;
  int width = in;
  for (int h : hidden) {
    net->push_back(torch::nn::Linear(width, h));
    if (relu) {
      net->push_back(torch::nn::ReLU());
    } else {
      net->push_back(torch::nn::Tanh());
    }
    width = h;
  }
  net->push_back(torch::nn::Linear(width, out));
  return net;
}

void BM_SacUpdateNaiveLibtorch(benchmark::State& state) {
  sloshdock::rl::ConfigureTorchRuntime();
  torch::manual_seed(1);
  const SacArgs args = UpdateArgs(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const bool relu = args.activation == "relu";
  const int od = 3, ad = 1, batch = args.batch_size;
  auto actor = Mlp(od, args.actor_hidden, 2 * ad, relu);
  auto q1 = Mlp(od + ad, args.critic_hidden, 1, relu);
  auto q2 = Mlp(od + ad, args.critic_hidden, 1, relu);
  auto q1_target = Mlp(od + ad, args.critic_hidden, 1, relu);
  auto q2_target = Mlp(od + ad, args.critic_hidden, 1, relu);
  {
    torch::NoGradGuard no_grad;
    for (std::size_t i = 0; i < q1->parameters().size(); ++i) {
      q1_target->parameters()[i].copy_(q1->parameters()[i]);
      q2_target->parameters()[i].copy_(q2->parameters()[i]);
    }
  }
  std::vector<torch::Tensor> critic_parameters = q1->parameters();
  for (auto& p : q2->parameters()) critic_parameters.push_back(p);
  torch::optim::Adam actor_optimizer(actor->parameters(), torch::optim::AdamOptions(1e-3));
  torch::optim::Adam critic_optimizer(critic_parameters, torch::optim::AdamOptions(1e-3));
  torch::Tensor log_alpha = torch::zeros({1}, torch::requires_grad());
  torch::optim::Adam alpha_optimizer({log_alpha}, torch::optim::AdamOptions(1e-3));
  const int capacity = 10 * batch;
  const torch::Tensor s = torch::randn({capacity, od}), a = torch::rand({capacity, ad}) * 2 - 1,
                      r = torch::randn({capacity, 1}), s2 = torch::randn({capacity, od}),
                      d = (torch::rand({capacity, 1}) < 0.01).to(torch::kFloat);
  auto sample = [&](const torch::Tensor& obs, torch::Tensor* action, torch::Tensor* log_prob) {
    const torch::Tensor out = actor->forward(obs);
    const torch::Tensor mean = out.narrow(1, 0, ad);
    const torch::Tensor std = torch::softplus(out.narrow(1, ad, ad)) + 1e-4;
    const torch::Tensor u = mean + std * torch::randn_like(mean);
    *action = torch::tanh(u);
    *log_prob = (-0.5 * ((u - mean) / std).pow(2) - std.log() - 0.9189385)
                    .sum(1, true) -
                torch::log(1 - action->pow(2) + 1e-6).sum(1, true);
  };
  double loss_value = 0;
  for (auto _ : state) {
    const torch::Tensor idx = torch::randint(capacity, {batch}, torch::kLong);
    const torch::Tensor obs = s.index_select(0, idx), act = a.index_select(0, idx),
                        rew = r.index_select(0, idx), next = s2.index_select(0, idx),
                        done = d.index_select(0, idx);
    const torch::Tensor alpha = log_alpha.exp().detach();
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      torch::Tensor next_action, next_log_prob;
      sample(next, &next_action, &next_log_prob);
      const torch::Tensor x = torch::cat({next, next_action}, 1);
      target = rew + 0.99 * (1 - done) *
                         (torch::min(q1_target->forward(x), q2_target->forward(x)) -
                          alpha * next_log_prob);
    }
    const torch::Tensor x = torch::cat({obs, act}, 1);
    const torch::Tensor critic_loss = torch::mse_loss(q1->forward(x), target) +
                                      torch::mse_loss(q2->forward(x), target);
    critic_optimizer.zero_grad();
    critic_loss.backward();
    critic_optimizer.step();
    torch::Tensor pi, log_prob;
    sample(obs, &pi, &log_prob);
    const torch::Tensor xp = torch::cat({obs, pi}, 1);
    const torch::Tensor actor_loss =
        (alpha * log_prob - torch::min(q1->forward(xp), q2->forward(xp))).mean();
    actor_optimizer.zero_grad();
    actor_loss.backward();
    actor_optimizer.step();
    const torch::Tensor alpha_loss = -(log_alpha * (log_prob.detach() - 1.0)).mean();
    alpha_optimizer.zero_grad();
    alpha_loss.backward();
    alpha_optimizer.step();
    {
      torch::NoGradGuard no_grad;
      auto p1 = q1->parameters(), p2 = q2->parameters();
      auto t1 = q1_target->parameters(), t2 = q2_target->parameters();
      for (std::size_t i = 0; i < p1.size(); ++i) {
        t1[i].mul_(0.995).add_(p1[i], 0.005);
        t2[i].mul_(0.995).add_(p2[i], 0.005);
      }
    }
    loss_value = critic_loss.item<double>();
    benchmark::DoNotOptimize(loss_value);
  }
  state.SetLabel(std::string(WidthName(static_cast<int>(state.range(0)))) + ", batch " +
                 std::to_string(state.range(1)) + " (baseline)");
}
BENCHMARK(BM_SacUpdateNaiveLibtorch)
    ->Args({0, 100})
    ->Args({0, 256})
    ->Args({1, 256})
    ->Unit(benchmark::kMillisecond);

// Whole runs on Pendulum: wall time per 20 000-step SAC run and PPO steps per second.
std::string BenchFolder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("sloshdock_bench_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

void BM_SacPendulum20k(benchmark::State& state) {
  SacArgs args = UpdateArgs(0, static_cast<int>(state.range(0)));
  args.total_steps = 20000;
  args.actor_lr = args.critic_lr = args.alpha_lr = 1e-3;
  args.learning_starts = 100;
  args.normalize_observations = false;
  args.final_eval_episodes = 0;
  args.checkpoint_every = 20000;
  args.checkpoint_replay_buffer = false;
  sloshdock::tasks::PendulumTask task;
  double recent = 0;
  for (auto _ : state) {
    sloshdock::rl::RunOptions options;
    options.out_dir = BenchFolder("sac");
    options.progress = false;
    const sloshdock::rl::TrainSummary summary = sloshdock::rl::TrainSac(args, task, options);
    recent = summary.recent_return_mean;
    state.counters["cpu_s"] = summary.cpu_seconds;
  }
  state.counters["return_last10"] = recent;
  state.SetLabel("SAC 64-64 relu, batch " + std::to_string(state.range(0)) + ", 20000 steps");
}
BENCHMARK(BM_SacPendulum20k)->Arg(256)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond);

void BM_PpoPendulumSteps(benchmark::State& state) {
  sloshdock::rl::PpoArgs args;
  args.total_steps = 200704;
  args.num_envs = 4;
  args.num_threads = 1;
  args.rollout_steps = 512;
  args.minibatch_size = 256;
  args.actor_hidden = {64, 64};
  args.critic_hidden = {64, 64};
  args.target_kl = 0;
  args.final_eval_episodes = 0;
  args.checkpoint_every = 1000000;
  sloshdock::tasks::PendulumTask task;
  for (auto _ : state) {
    sloshdock::rl::RunOptions options;
    options.out_dir = BenchFolder("ppo");
    options.progress = false;
    const sloshdock::rl::TrainSummary summary = sloshdock::rl::TrainPpo(args, task, options);
    state.counters["steps_per_s"] = summary.steps / summary.wall_seconds;
    state.counters["cpu_s"] = summary.cpu_seconds;
  }
  state.SetLabel("PPO 64-64 tanh, 4 envs x 512 steps, 10 epochs of minibatch 256");
}
BENCHMARK(BM_PpoPendulumSteps)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

// Single-observation inference: range(0) = 0 for the shipped PPO docking actor (128-64),
// 1 for SAC's (256-128-64); range(1) = 0 for the portable path, 1 for libtorch's forward.
void BM_PolicyInference(benchmark::State& state) {
  sloshdock::rl::ConfigureTorchRuntime();
  const bool sac = state.range(0) == 1;
  const bool libtorch = state.range(1) == 1;
  const std::filesystem::path path = std::filesystem::path(SLOSHDOCK_SOURCE_DIR) / "models/docking" /
                                     (sac ? "sac" : "ppo") / "policy.pt";
  const sloshdock::rl::Policy policy = sloshdock::rl::Policy::Load(path.string());
  Eigen::VectorXd observation = Eigen::VectorXd::LinSpaced(policy.observation_dim(), -1.0, 1.0);
  Eigen::VectorXd means(policy.action_dim());
  for (auto _ : state) {
    if (libtorch) {
      policy.LibtorchActionMeans(observation, means);
    } else {
      policy.ActionMeans(observation, means);
    }
    benchmark::DoNotOptimize(means.data());
    observation[0] = means[0] * 1e-3;  // a new input each call
  }
  state.SetLabel(std::string(sac ? "SAC 256-128-64" : "PPO 128-64") + (libtorch ? ", libtorch" : ", portable"));
}
BENCHMARK(BM_PolicyInference)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
