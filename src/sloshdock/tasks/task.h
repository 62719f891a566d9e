// The task interface of sloshdock, with Gymnasium's semantics, that every learning algorithm in
// sloshdock::rl trains against.
//
// A task owns its state and its own seeded random generator. Reset(seed) re-seeds it (as
// Gymnasium's reset(seed=...)); Reset() without a seed continues the current random stream.
// Step() applies one action and reports the reward and the two ways an episode can end:
// `terminated` (the task's own end: success, crash; the value of the next state is zero) and
// `truncated` (a time limit; the episode was cut, the next state still has a value). Nothing
// allocates inside Step(); Reset() may (a docking task rebuilds its vehicle model and planner
// for the episode's fill).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sloshdock::tasks {

// A continuous box space: low <= x <= high element-wise (entries may be +-infinity for
// observations; action bounds are always finite).
struct BoxSpace {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  int dim() const { return static_cast<int>(low.size()); }
};

// How one step ended.
struct StepOutcome {
  double reward = 0.0;
  bool terminated = false;  // the task's own end (success, failure)
  bool truncated = false;   // cut by the time limit
};

class Task {
 public:
  virtual ~Task() = default;

  // Short name used in configs and on the command line ("pendulum").
  virtual std::string name() const = 0;
  virtual const BoxSpace& observation_space() const = 0;
  virtual const BoxSpace& action_space() const = 0;
  // Names of the per-step info values (Gymnasium's info dict with a fixed key set); Step()
  // writes info_names().size() values into `info`. A task with a success criterion lists
  // "success": 1 on the step that ends a successful episode, 0 on every other step (training
  // validation and evaluation count it). Reward terms are listed one by one, named
  // "reward_<term>", so that a user can see what the agent is paid for.
  virtual const std::vector<std::string>& info_names() const = 0;
  // Episode length limit [steps] after which Step() reports truncated.
  virtual int max_episode_steps() const = 0;

  // Starts an episode and writes the first observation. With a seed the task's generator is
  // re-seeded first.
  virtual void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) = 0;
  // Applies `action` (in action_space(); values outside it are clipped, as Gymnasium's tasks
  // do) and writes the next observation and the info values.
  virtual StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                           Eigen::Ref<Eigen::VectorXd> observation,
                           Eigen::Ref<Eigen::VectorXd> info) = 0;

  // The whole time-varying state (physical state, step counter, generator) as an opaque byte
  // string, so that a checkpointed training run resumes bit-identically mid-episode.
  virtual std::string SaveState() const = 0;
  // Restores a state written by SaveState() of the same task type and configuration. Throws
  // InputError when `state` is not such a string.
  virtual void LoadState(const std::string& state) = 0;

  // An independent copy with the same configuration and state.
  virtual std::unique_ptr<Task> Clone() const = 0;

  // The task's resolved configuration as a task YAML file (configs/tasks/), which MakeTask
  // reads back to the same task; "" for a task without settings.
  virtual std::string ConfigYaml() const { return ""; }

  // Where the observation carries a guide's action for the coming step (an expert a learner
  // may imitate: the MPC-only controller's normalised wrench in docking_mpc and
  // planar_lab_mpc), the index of its first entry; its action_space().dim() entries are in
  // the action space. -1 for a task without a guide.
  virtual int guide_action_offset() const { return -1; }

  // The trainer's progress, the fraction of its environment steps done, in [0, 1], for tasks
  // with a curriculum (docking_curriculum.h); it takes effect at the next Reset. A task never
  // told its progress (validation, evaluation, tests) flies at 1, the full task. The trainers
  // set it from their step count before every rollout or step, so it needs no saved state.
  virtual void SetTrainingProgress(double /*progress*/) {}
};

}  // namespace sloshdock::tasks
