// The per-group aggregates of docking episodes (one fill of one method, or all of them): the
// success ratio with its Wilson interval, failures by reason, mean +- std of each metric over
// the successful episodes; and the note under every docking table.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sloshdock/eval/docking_record.h"
#include "sloshdock/eval/table_statistics.h"

namespace sloshdock::eval {

// The note under every docking table: what its means are over and what the ratios count.
inline constexpr const char* kDockingTableFootnote =
    "Means +- sample std over the successful episodes; success = contact inside the capture "
    "envelope (the IDSS initial-contact bounds) with no constraint violated; docked precisely = "
    "success with the contact inside the precision envelope as well (docs/physics.md 5; bounds in "
    "resolved_config.yaml). Fuel floor = the least translational impulse from the episode's start "
    "to the docked state in its flight time (docs/physics.md 5a); effort / floor = the per-episode "
    "ratio.\n";

// Aggregates of a group of episodes (one fill of one method, or all of them).
struct DockingAggregate {
  int episodes = 0;
  int successes = 0;
  double success_low = 0.0, success_high = 0.0;  // 95 % Wilson interval
  int precise = 0;                               // docked precisely (precision envelope)
  double precise_low = 0.0, precise_high = 0.0;  // 95 % Wilson interval
  std::vector<std::pair<std::string, int>> failures;  // by reason, in a fixed order, count > 0
  double peak_violation = 0.0;
  // Means +- std over the successful episodes.
  MeanStd lateral_misalignment, closing_speed, attitude_error_deg, control_effort, time_to_dock,
      slosh_force_rms, slosh_torque_rms;
  // The fuel floor and effort / floor over the successful episodes that have a floor, and the
  // ratio of the mean effort to the mean floor over the same episodes.
  MeanStd fuel_floor, effort_over_floor;
  double mean_effort_over_mean_floor = std::numeric_limits<double>::quiet_NaN();
  MeanStd wall_time;  // over every episode

  double success_ratio() const { return episodes > 0 ? static_cast<double>(successes) / episodes : 0.0; }
  double precise_ratio() const { return episodes > 0 ? static_cast<double>(precise) / episodes : 0.0; }
  // "none" or "reason n, reason m".
  std::string FailureText() const;
  // The summary.json entry (metrics as [mean, std], NaN as null); `timings` adds the wall time
  // per episode.
  nlohmann::json ToJson(bool timings = true) const;
};
DockingAggregate AggregateDocking(const std::vector<const DockingEpisodeRecord*>& records);

}  // namespace sloshdock::eval
