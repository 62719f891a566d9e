// The per-group aggregates of docking episodes (one fill of one method, or all of them): the
// success ratio with its Wilson interval, failures by reason, the outcome classes, mean +- std
// of each metric over the successful episodes, the passive-safe share, the fault detector's
// counts; and the note under every docking table.
#pragma once

#include <array>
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
    "ratio. Outcome classes, over every episode: docked; safe abort = not docked, no constraint "
    "violated, and the time limit reached at a passively safe state (its one-orbit free drift "
    "stays clear of the keep-out sphere); unsafe = every other end. Passive-safe share = an "
    "episode's share of its control steps outside the keep-out sphere whose free drift stays clear, "
    "mean +- std over the episodes with such steps (docs/robustness.md, \"Outcome classes and "
    "passive safety\"). Faults detected / isolated = episodes in which the thruster fault detector "
    "raised its alarm / named the thruster.\n";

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
  // Episodes of each outcome class, indexed by dynamics::OutcomeClass.
  std::array<int, 3> outcome_classes{};
  // Over the episodes with a step outside the keep-out sphere.
  MeanStd passive_safe_share;
  // Episodes in which the fault detector raised its alarm, and isolated a thruster.
  int faults_detected = 0, faults_isolated = 0;

  double success_ratio() const { return episodes > 0 ? static_cast<double>(successes) / episodes : 0.0; }
  double precise_ratio() const { return episodes > 0 ? static_cast<double>(precise) / episodes : 0.0; }
  // The share of the episodes in `outcome_class` [-], 0 without episodes.
  double class_share(dynamics::OutcomeClass outcome_class) const {
    return episodes > 0 ? static_cast<double>(outcome_classes[static_cast<int>(outcome_class)]) / episodes : 0.0;
  }
  // "none" or "reason n, reason m".
  std::string FailureText() const;
  // "docked % / safe abort % / unsafe %", one decimal each.
  std::string OutcomeClassText() const;
  // "detected / isolated" episode counts.
  std::string FaultText() const;
  // The summary.json entry (metrics as [mean, std], NaN as null); `timings` adds the wall time
  // per episode.
  nlohmann::json ToJson(bool timings = true) const;
};
DockingAggregate AggregateDocking(const std::vector<const DockingEpisodeRecord*>& records);

}  // namespace sloshdock::eval
