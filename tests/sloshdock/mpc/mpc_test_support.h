// One seeded MPC-only docking episode, as the closed-loop tests run it.
#pragma once

#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/mpc_docking_controller.h"

namespace sloshdock::mpc::testing {

struct SeededEpisode {
  dynamics::DockingEpisodeResult result;
  MpcPlannerStats planner;
};

// Random initial state of PHYSICS.md 5 from `seed`, default MPC and attitude settings.
inline SeededEpisode RunSeededMpcEpisode(const dynamics::TankerModel& model,
                                         const dynamics::DockingScenarioSpec& scenario,
                                         std::uint64_t seed) {
  Rng rng(seed);
  const dynamics::TankerState start =
      dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng);
  MpcDockingController controller(MpcSpec(), AttitudeTrackerSpec(), scenario, model);
  SeededEpisode episode;
  episode.result = dynamics::RunDockingEpisode(model, scenario, &controller, start, seed, nullptr);
  episode.planner = controller.planner().stats();
  return episode;
}

}  // namespace sloshdock::mpc::testing
