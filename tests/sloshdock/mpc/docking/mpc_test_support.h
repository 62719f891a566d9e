// One seeded MPC-only docking episode, as the closed-loop tests run it: the docking episode of
// tasks/ (the one `sloshdock dock` flies) with the MPC-only controller.
#pragma once

#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#include "sloshdock/tasks/docking_episode.h"

namespace sloshdock::mpc::testing {

struct SeededEpisode {
  dynamics::TankerState start;
  tasks::DockingEpisodeResult result;
  MpcPlannerStats planner;
};

// Random initial state of docs/physics.md 5 from `seed`, the MPC settings `mpc` (default: the
// defaults) and the default attitude settings, on the vehicle of `model` without faults.
inline SeededEpisode RunSeededMpcEpisode(const dynamics::TankerModel& model,
                                         const dynamics::DockingScenarioSpec& scenario,
                                         std::uint64_t seed, const MpcSpec& mpc = MpcSpec()) {
  Rng rng(seed);
  tasks::DockingEpisode flown(model.spec, scenario, dynamics::FaultsSpec(), fdir::ThrusterFdirSpec());
  flown.Reset(dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng), seed);
  MpcDockingController controller(mpc, AttitudeTrackerSpec(), scenario, flown.model());
  tasks::MeasuredStateController measured(&controller, &controller);
  tasks::FlyDockingEpisode(&flown, &measured, nullptr);
  SeededEpisode episode;
  episode.start = flown.start();
  episode.result.seed = seed;
  episode.result.metrics = flown.metrics();
  episode.result.success = flown.outcome() == dynamics::DockingOutcome::kDocked;
  episode.planner = controller.planner().stats();
  return episode;
}

}  // namespace sloshdock::mpc::testing
