// The horizon timing every receding-horizon planner checks: stage count, stage length and
// re-plan period.
#pragma once

namespace sloshdock::mpc {

// The horizon checks every planner shares (InputError naming the field): mpc.horizon in
// [2, 1000], mpc.stage_dt in [min_stage_dt, max_stage_dt] [s], and mpc.replan_period [s] a whole
// multiple of the stage length within the horizon, or, with `replan_within_stage`, also a
// whole fraction of it (re-plans inside a stage: each plan's first stage starts at the re-plan).
void ValidateHorizonTiming(int horizon, double stage_dt, double replan_period,
                           double min_stage_dt, double max_stage_dt, bool replan_within_stage);

}  // namespace sloshdock::mpc
