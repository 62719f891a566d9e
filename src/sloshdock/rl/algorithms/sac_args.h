// Every setting of SAC (paper eqs. 11-14), with the paper's values as defaults: Table I networks
// (actor 256-128-64 tanh with linear means and softplus standard deviations, two critics
// 256-128-64 tanh with target copies) and Table IV settings (gamma 0.99, learning rates 1e-4,
// replay 1e6, batch 256, tau 0.005). Task-specific files in configs/rl/ override them
// (configs/rl/sac_pendulum.yaml).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sloshdock/rl/io/args_fields.h"

namespace sloshdock::rl {

struct SacArgs {
  std::uint64_t seed = 1;
  std::int64_t total_steps = 100000;
  int num_envs = 1;
  int num_threads = 1;
  std::int64_t buffer_size = 1000000;
  int batch_size = 256;
  double gamma = 0.99;
  double reward_scale = 1.0;
  double tau = 0.005;
  double actor_lr = 1e-4;
  double critic_lr = 1e-4;
  double alpha_lr = 1e-4;
  std::int64_t learning_starts = 1000;
  double updates_per_step = 1.0;
  int policy_frequency = 1;
  bool autotune_entropy = true;
  double initial_alpha = 1.0;
  double target_entropy_per_action = -1.0;
  // MPC guidance [beyond the paper]: for a task whose observation carries a guide action
  // (Task::guide_action_offset: the MPC-only wrench of docking_mpc and planar_lab_mpc).
  bool guide_warmup = false;
  double guide_noise = 0.1;
  double guide_bc_weight = 0.0;
  std::int64_t guide_bc_decay_steps = 0;
  std::int64_t guide_pretrain_updates = 0;
  std::vector<int> actor_hidden = {256, 128, 64};
  std::vector<int> critic_hidden = {256, 128, 64};
  std::string activation = "tanh";
  double min_std = 1e-4;
  bool normalize_observations = true;
  double observation_clip = 10.0;
  bool checkpoint_replay_buffer = true;
  std::int64_t checkpoint_every = 10000;
  std::int64_t log_every = 1000;
  int final_eval_episodes = 100;
  std::int64_t validation_every = 0;
  int validation_episodes = 10;
  std::uint64_t validation_seed = 777;
  // policy.pt holds the deterministic policy of the best validation so far instead of the
  // latest (BestValidation in validation.h); the checkpoint keeps the latest for a resume.
  bool keep_best_validation = false;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    VisitRunFields(v, &seed, &total_steps, &num_envs, &num_threads);
    v.Int("buffer_size", &buffer_size, 1, 1e9, "replay buffer capacity [transitions]");
    v.Int("batch_size", &batch_size, 1, 1e7, "transitions per gradient step");
    v.Real("gamma", &gamma, 0, 1, "discount factor");
    v.Real("reward_scale", &reward_scale, 1e-12, 1e12,
           "factor on every reward in the Bellman target (the logged returns stay unscaled)");
    v.Real("tau", &tau, 0, 1, "Polyak factor of the target critics (eq. 14)");
    v.Real("actor_lr", &actor_lr, 1e-10, 1, "Adam step size of the actor");
    v.Real("critic_lr", &critic_lr, 1e-10, 1, "Adam step size of the critics");
    v.Real("alpha_lr", &alpha_lr, 1e-10, 1, "Adam step size of log(alpha)");
    v.Int("learning_starts", &learning_starts, 0, 1e12,
          "steps of uniformly random actions before learning starts");
    v.Real("updates_per_step", &updates_per_step, 1e-3, 1000,
           "gradient steps per environment step (below 1: one step every 1/value environment "
           "steps, for example 0.25 with num_envs 4 is one gradient step per vector step)");
    v.Int("policy_frequency", &policy_frequency, 1, 1000,
          "critic updates per actor (and alpha) update");
    v.Bool("autotune_entropy", &autotune_entropy,
           "tune alpha to reach the target entropy (otherwise alpha = initial_alpha)");
    v.Real("initial_alpha", &initial_alpha, 1e-12, 1e6, "entropy coefficient alpha at the start");
    v.Real("target_entropy_per_action", &target_entropy_per_action, -1e3, 1e3,
           "target entropy divided by dim(A) (-1 gives the usual -dim(A))");
    v.Bool("guide_warmup", &guide_warmup,
           "the learning_starts warm-up flies the task's guide action plus noise instead of "
           "uniform random actions (docking_mpc, planar_lab_mpc)");
    v.Real("guide_noise", &guide_noise, 0, 2,
           "std of the Gaussian noise on the guide action in the warm-up [-]");
    v.Real("guide_bc_weight", &guide_bc_weight, 0, 1e6,
           "weight of the behaviour-cloning term toward the guide action in the actor loss, "
           "relative to mean |Q| (0 = off)");
    v.Int("guide_bc_decay_steps", &guide_bc_decay_steps, 0, 1e12,
          "the cloning weight falls linearly to 0 at this step (0 = constant)");
    v.Int("guide_pretrain_updates", &guide_pretrain_updates, 0, 1e9,
          "extra gradient steps on the warm-up's transitions when learning starts, before the "
          "actor first flies (with the cloning term: the actor starts near the guide)");
    v.IntList("actor_hidden", &actor_hidden, 1, 65536, "hidden layer widths of the actor");
    v.IntList("critic_hidden", &critic_hidden, 1, 65536,
              "hidden layer widths of each of the two critics");
    v.Choice("activation", &activation, {"tanh", "relu"}, "hidden-layer activation");
    v.Real("min_std", &min_std, 0, 1, "floor added to the softplus standard deviation");
    v.Bool("normalize_observations", &normalize_observations,
           "running mean/std observation normalisation");
    v.Real("observation_clip", &observation_clip, 0.1, 1e9, "clip normalised observations to +-this");
    v.Bool("checkpoint_replay_buffer", &checkpoint_replay_buffer,
           "store the replay buffer in checkpoints (needed for an exact resume)");
    v.Int("checkpoint_every", &checkpoint_every, 1, 1e12,
          "environment steps between checkpoints (and at the end)");
    v.Int("log_every", &log_every, 1, 1e12, "environment steps between log rows");
    v.Int("final_eval_episodes", &final_eval_episodes, 0, 1e7,
          "deterministic evaluation episodes after training (0 = none)");
    VisitValidationFields(v, &validation_every, &validation_episodes, &validation_seed);
    v.Bool("keep_best_validation", &keep_best_validation,
           "policy.pt is the deterministic policy of the best validation (highest success ratio, "
           "then highest mean return, the earliest on a tie) instead of the last one; needs "
           "validation_every > 0");
  }
};

}  // namespace sloshdock::rl
