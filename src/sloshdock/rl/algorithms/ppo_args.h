// Every setting of PPO (paper eqs. 6-10), with the paper's values as defaults: Table I networks
// (actor 128-64 tanh with a linear output, critic 128-64-8 tanh) and Table II/IV settings
// (gamma 0.98, KL target 0.001, learning rate 1e-4, batch 200). Task-specific files in
// configs/rl/ override them (configs/rl/ppo_pendulum.yaml).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sloshdock/rl/io/args_fields.h"

namespace sloshdock::rl {

struct PpoArgs {
  std::uint64_t seed = 1;
  std::int64_t total_steps = 1000000;
  int num_envs = 8;
  int num_threads = 2;
  int rollout_steps = 256;
  double gamma = 0.98;
  double gae_lambda = 0.95;
  double learning_rate = 1e-4;
  bool anneal_lr = false;
  int minibatch_size = 200;
  int update_epochs = 10;
  double clip_coef = 0.2;
  bool clip_value_loss = false;
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  double max_grad_norm = 0.5;
  double target_kl = 0.001;
  bool normalize_advantages = true;
  bool normalize_observations = true;
  bool normalize_rewards = false;
  double observation_clip = 10.0;
  std::vector<int> actor_hidden = {128, 64};
  std::vector<int> critic_hidden = {128, 64, 8};
  std::string activation = "tanh";
  double log_std_init = 0.0;
  std::string action_squash = "clip";
  // MPC guidance [beyond the paper]: for a task whose observation carries a guide action
  // (Task::guide_action_offset: the MPC-only wrench of docking_mpc and planar_lab_mpc).
  std::int64_t guide_pretrain_steps = 0;
  int guide_pretrain_epochs = 10;
  double guide_noise = 0.1;
  double guide_bc_weight = 0.0;
  int checkpoint_every = 10;
  int final_eval_episodes = 100;
  std::int64_t validation_every = 0;
  int validation_episodes = 10;
  std::uint64_t validation_seed = 777;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    VisitRunFields(v, &seed, &total_steps, &num_envs, &num_threads);
    v.Int("rollout_steps", &rollout_steps, 1, 1e7, "steps per copy in one rollout");
    v.Real("gamma", &gamma, 0, 1, "discount factor");
    v.Real("gae_lambda", &gae_lambda, 0, 1, "GAE(lambda) parameter (eq. 9)");
    v.Real("learning_rate", &learning_rate, 1e-10, 1, "Adam step size of actor and critic");
    v.Bool("anneal_lr", &anneal_lr, "decay the learning rate linearly to zero over the run");
    v.Int("minibatch_size", &minibatch_size, 1, 1e8, "samples per gradient step");
    v.Int("update_epochs", &update_epochs, 1, 1000, "passes over each rollout");
    v.Real("clip_coef", &clip_coef, 1e-6, 10, "surrogate clipping epsilon (eq. 7)");
    v.Bool("clip_value_loss", &clip_value_loss, "clip the value update around the old value");
    v.Real("value_coef", &value_coef, 0, 1e6, "weight of the value loss (eq. 10)");
    v.Real("entropy_coef", &entropy_coef, 0, 1e6, "weight of the entropy bonus (eq. 10)");
    v.Real("max_grad_norm", &max_grad_norm, 0, 1e9,
           "gradient-norm clipping threshold (0 = no clipping)");
    v.Real("target_kl", &target_kl, 0, 1e3,
           "stop the epochs when the approximate KL of a minibatch exceeds it (0 = never)");
    v.Bool("normalize_advantages", &normalize_advantages, "standardise advantages per minibatch");
    v.Bool("normalize_observations", &normalize_observations,
           "running mean/std observation normalisation");
    v.Bool("normalize_rewards", &normalize_rewards,
           "divide rewards by the running std of the discounted return");
    v.Real("observation_clip", &observation_clip, 0.1, 1e9,
           "clip normalised observations (and scaled rewards) to +-this");
    v.IntList("actor_hidden", &actor_hidden, 1, 65536, "hidden layer widths of the actor");
    v.IntList("critic_hidden", &critic_hidden, 1, 65536, "hidden layer widths of the critic");
    v.Choice("activation", &activation, {"tanh", "relu"}, "hidden-layer activation");
    v.Real("log_std_init", &log_std_init, -20, 5,
           "initial log standard deviation of the Gaussian policy (state-independent)");
    v.Choice("action_squash", &action_squash, {"clip", "tanh"},
             "map Gaussian samples to [-1, 1] by clipping or by tanh (with its log-det)");
    v.Int("guide_pretrain_steps", &guide_pretrain_steps, 0, 1e9,
          "before the first rollout, fly this many steps with the task's guide action plus "
          "noise and fit the actor's mean to the guide on them (0 = off)");
    v.Int("guide_pretrain_epochs", &guide_pretrain_epochs, 1, 1e6,
          "passes of the cloning fit over the guide_pretrain_steps transitions");
    v.Real("guide_noise", &guide_noise, 0, 2,
           "std of the Gaussian noise on the guide action while pre-training [-]");
    v.Real("guide_bc_weight", &guide_bc_weight, 0, 1e6,
           "weight of the behaviour-cloning term (mean squared distance of the squashed mean "
           "to the guide action on the rollout's states) in the loss (0 = off)");
    v.Int("checkpoint_every", &checkpoint_every, 1, 1e9,
          "iterations between checkpoints (and at the end)");
    v.Int("final_eval_episodes", &final_eval_episodes, 0, 1e7,
          "deterministic evaluation episodes after training (0 = none)");
    VisitValidationFields(v, &validation_every, &validation_episodes, &validation_seed);
  }
};

}  // namespace sloshdock::rl
