#include "sloshdock/mpc/qp/horizon_timing.h"

#include <cmath>
#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::mpc {

void ValidateHorizonTiming(int horizon, double stage_dt, double replan_period,
                           double min_stage_dt, double max_stage_dt, bool replan_within_stage) {
  RequireInRange("mpc.horizon", horizon, 2, 1000);
  RequireInRange("mpc.stage_dt", stage_dt, min_stage_dt, max_stage_dt);
  auto whole = [](double ratio) { return std::fabs(ratio - std::round(ratio)) <= 1e-9; };
  if (replan_within_stage && replan_period < stage_dt) {
    // Re-planning inside a stage: the stage must hold a whole number of re-plan periods.
    RequireInRange("mpc.replan_period", replan_period, 0.01, stage_dt);
    if (!whole(stage_dt / replan_period)) {
      ThrowOutOfRange("mpc.replan_period", replan_period,
                      "a whole multiple or a whole fraction of mpc.stage_dt = " + FormatNumber(stage_dt));
    }
    return;
  }
  RequireInRange("mpc.replan_period", replan_period, stage_dt, stage_dt * horizon);
  if (!whole(replan_period / stage_dt)) {
    ThrowOutOfRange("mpc.replan_period", replan_period,
                    std::string("a whole multiple ") + (replan_within_stage ? "or a whole fraction " : "") +
                        "of mpc.stage_dt = " + FormatNumber(stage_dt));
  }
}

}  // namespace sloshdock::mpc
