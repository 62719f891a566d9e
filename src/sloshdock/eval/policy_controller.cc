#include "sloshdock/eval/policy_controller.h"

#if defined(SLOSHDOCK_HAVE_RL)

namespace sloshdock::eval {

PolicyDockingController::PolicyDockingController(const rl::Policy& policy,
                                                 const tasks::DockingTaskSpec& spec,
                                                 const tasks::DockingEpisode& episode)
    : policy_(policy),
      maps_(spec, episode.scenario(), episode),
      observation_(tasks::DockingObservationDim(spec)),
      action_(tasks::DockingActionDim(spec)) {}

void PolicyDockingController::Begin(const tasks::DockingEpisode& episode) { maps_.Begin(episode); }

dynamics::TankerWrench PolicyDockingController::Command(const tasks::DockingEpisode& episode) {
  maps_.WriteObservation(episode, observation_);
  policy_.Act(observation_, action_);
  last_ = maps_.Command(action_, episode);
  return last_.wrench;
}

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
