// One seeded MPC-only docking episode, as the closed-loop tests run it.
#pragma once

#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/mpc_docking_controller.h"

namespace sloshdock::mpc::testing {

struct SeededEpisode {
  dynamics::TankerState start;
  dynamics::DockingEpisodeResult result;
  MpcPlannerStats planner;
};

// Random initial state of docs/physics.md 5 from `seed`, the MPC settings `mpc` (default: the
// defaults) and the default attitude settings.
inline SeededEpisode RunSeededMpcEpisode(const dynamics::TankerModel& model,
                                         const dynamics::DockingScenarioSpec& scenario,
                                         std::uint64_t seed, const MpcSpec& mpc = MpcSpec()) {
  Rng rng(seed);
  const dynamics::TankerState start =
      dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng);
  MpcDockingController controller(mpc, AttitudeTrackerSpec(), scenario, model);
  SeededEpisode episode;
  episode.start = start;
  episode.result = dynamics::RunDockingEpisode(model, scenario, &controller, start, seed, nullptr);
  episode.planner = controller.planner().stats();
  return episode;
}

}  // namespace sloshdock::mpc::testing
