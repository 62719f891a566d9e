// A trained docking policy as the controller of a docking episode (tasks/docking_episode.h):
// each step it is given the observation its task gave it in training (tasks/docking_agent_maps.h),
// and its action is mapped to the wrench as in training. Deterministic (the policy's mean
// action). Exists only in builds with the RL layer (SLOSHDOCK_HAVE_RL).
#pragma once

#if defined(SLOSHDOCK_HAVE_RL)

#include <Eigen/Core>

#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/tasks/docking_agent_maps.h"

namespace sloshdock::eval {

class PolicyDockingController : public tasks::DockingEpisodeController {
 public:
  // `policy` and `episode` must outlive this; `spec` is the policy's task (test mode).
  PolicyDockingController(const rl::Policy& policy, const tasks::DockingTaskSpec& spec,
                          const tasks::DockingEpisode& episode);
  void Begin(const tasks::DockingEpisode& episode) override;
  dynamics::TankerWrench Command(const tasks::DockingEpisode& episode) override;
  // Moves the maps on after the step (re-plans when due), as the task does after its step.
  void AfterStep(const tasks::DockingEpisode& episode) override { maps_.Advance(last_, episode); }
  const mpc::MpcDockingController* guidance() const override { return maps_.guidance(); }

 private:
  const rl::Policy& policy_;
  tasks::DockingAgentMaps maps_;
  Eigen::VectorXd observation_;
  Eigen::VectorXd action_;
  tasks::DockingCommand last_;
};

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
