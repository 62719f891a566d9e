// One flown docking episode as evaluation records it: the episode's outcome and metrics, the
// planner's statistics, the fuel floor and what the thruster fault detector concluded; and the
// record as one line of exact text (the state file of an interrupted job).
#pragma once

#include <limits>
#include <string>

#include "sloshdock/fdir/thruster_fault_detector.h"
#include "sloshdock/mpc/docking/mpc_planner.h"
#include "sloshdock/tasks/docking_episode.h"

namespace sloshdock::eval {

struct DockingEpisodeRecord {
  double fill = 0.0;
  tasks::DockingEpisodeResult result;
  mpc::MpcPlannerStats planner;
  // The episode's fuel floor (docs/physics.md 5a, mpc/docking/fuel_floor.h) [N s]: NaN unless docked.
  double fuel_floor = std::numeric_limits<double>::quiet_NaN();
  // What the thruster fault detection concluded (nothing detected without a fault).
  fdir::ThrusterFaultReport fdir;
  // The truth's thruster fault: when it began and first showed (the measure of detection delays).
  tasks::TruthThrusterFault truth_fault;
  // Control effort over the fuel floor [-], NaN without a floor.
  double effort_over_floor() const { return result.metrics.control_effort / fuel_floor; }
};

// One record as one line of exact text (hex floats), and back: the state file of an
// interrupted evaluation. Parse returns false for a line that is not such a record, a line of
// the shorter format before passive safety and fault detection were recorded included.
std::string SerializeDockingEpisodeRecord(const DockingEpisodeRecord& record);
bool ParseDockingEpisodeRecord(const std::string& line, DockingEpisodeRecord* record);

}  // namespace sloshdock::eval
