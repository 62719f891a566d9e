// The start-distance curriculum of the standalone docking task (task.curriculum_fraction)
// [beyond the paper]: training starts close to the port, where exploring finds the docking
// bonus, and moves out as it goes (why: docs/tasks.md, "Docking tasks"):
//
//   scale(p) = start_scale + (1 - start_scale) min(1, p / fraction),   p = training progress
//
// Each start is drawn as always (docs/physics.md 5, the same draws) from a scenario whose start
// speed, attitude error and rate bounds are multiplied by scale (CurriculumScenario), and is then
// pulled toward the docked position: its offset from there shrinks by scale along S and by
// scale^2 across (R, W), so that the near starts also line up with the approach axis. A start
// that would still lie inside the keep-out sphere outside the corridor (an immediate failure)
// has its lateral offset cut to 80 % of the corridor's radius at its depth. The pendulum is
// drawn as always. From p >= fraction on (and in test mode, and for any task the trainer never
// told its progress: validation, eval, dock) the starts are the full region's.
#pragma once

#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"

namespace sloshdock::tasks {

// scale(p) of the formula above; fraction 0 = no curriculum (1).
double CurriculumScale(double start_scale, double fraction, double progress);

// The scenario whose start bounds (speed, attitude error, rate) are scaled by `scale`.
dynamics::DockingScenarioSpec CurriculumScenario(const dynamics::DockingScenarioSpec& scenario, double scale);

// Pulls `state`'s position toward the docked position by `scale` in (0, 1] (see above); scale
// 1 leaves it unchanged.
void ApplyCurriculumScale(const dynamics::DockingScenarioSpec& scenario, double scale,
                          dynamics::TankerState* state);

}  // namespace sloshdock::tasks
