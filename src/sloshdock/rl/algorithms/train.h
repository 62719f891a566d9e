// Training entry points of sloshdock::rl (torch-free header; the algorithms live in ppo.cc and
// sac.cc).
//
// A run writes into its folder:
//   resolved_config.yaml  every Args field as used (loadable with --config)
//   progress.csv          one row per iteration (PPO) or per log_every steps (SAC), with the
//                         periodic validation's columns (validation_every; empty cells on
//                         rows without one; SAC adds a row per validation off its log grid)
//   checkpoint.pt         networks, optimisers, normaliser, RNG, env state, step counter
//                         (and the replay buffer for SAC), written atomically
//   policy.pt             the exported actor, loadable by rl::Policy / `sloshdock eval-policy`
//   summary.json          steps, wall time, final deterministic evaluation
// With resume, the run continues from checkpoint.pt in the same folder and reproduces the
// uninterrupted run bit for bit (SAC: only when the checkpoint holds the replay buffer).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"
#include "sloshdock/tasks/task.h"

namespace sloshdock::rl {

struct RunOptions {
  std::string out_dir = "out/train";
  bool resume = false;     // continue from out_dir/checkpoint.pt
  bool progress = true;    // print a progress line per log row on stderr
};

struct TrainSummary {
  std::int64_t steps = 0;             // environment steps done (all copies)
  double wall_seconds = 0.0;          // of this invocation
  double cpu_seconds = 0.0;           // process CPU time of this invocation
  int episodes = 0;                   // finished training episodes
  double recent_return_mean = 0.0;    // mean return of the last (up to) 10 training episodes
  double eval_return_mean = 0.0;      // final deterministic evaluation (NaN when not run)
  double eval_return_std = 0.0;
  std::vector<double> eval_returns;
  std::string policy_path;
  std::int64_t policy_step = 0;       // the environment steps of the exported policy (steps,
                                      // or the best validation's with keep_best_validation)
};

// Trains PPO on copies of `prototype`. Throws InputError on bad args, a checkpoint that does
// not match the args, or an unwritable folder.
TrainSummary TrainPpo(const PpoArgs& args, const tasks::Task& prototype, const RunOptions& options);

// Trains SAC on copies of `prototype`. Same errors as TrainPpo.
TrainSummary TrainSac(const SacArgs& args, const tasks::Task& prototype, const RunOptions& options);

// One SAC agent on a replay buffer filled with random transitions, for timing single updates
// (bench/rl_bench.cc) without the training loop.
class SacUpdateProbe {
 public:
  SacUpdateProbe(const SacArgs& args, int observation_dim, int action_dim);
  ~SacUpdateProbe();
  SacUpdateProbe(const SacUpdateProbe&) = delete;
  SacUpdateProbe& operator=(const SacUpdateProbe&) = delete;
  // One critic + actor + alpha update and the Polyak step on a sampled batch.
  void Update();
  // The critic loss of the last update (to keep the work observable).
  double last_critic_loss() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sloshdock::rl
