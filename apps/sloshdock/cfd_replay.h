// `sloshdock cfd replay`: one recorded episode through interFoam (sloshdock/cfd), with the
// pendulum model beside it. Shared by `cfd calibrate`, which replays its excitation runs.
#pragma once

#include <string>

#include "sloshdock/cfd/openfoam_case.h"
#include "sloshdock/cfd/replay_history.h"
#include "sloshdock/cfd/slosh_loads_comparison.h"

namespace sloshdock::cli {

struct CfdReplayOptions {
  std::string run_dir;
  std::string out_dir;
  cfd::CfdMesh mesh = cfd::CfdMesh::kCoarse;
  double start = -1.0;            // episode time of the replay's start [s]; < 0 = first row
  double duration = -1.0;         // [s]; < 0 = to the last row
  double sample_step = -1.0;      // comparison windows [s]; < 0 = the control step (one thrust pulse)
  double max_delta_t = -1.0;      // CFD step limit [s]; < 0 = 0.1 coarse, 0.05 fine
  std::string calibrated_table;   // a `cfd calibrate` table: adds the calibrated model's columns
  std::string snapshot_times;     // "t1,t2,..." [s from the replay's start]; empty = six evenly spaced
  std::string label;              // the snapshot figure's title
  double checkpoint_interval = -1.0;  // restart points [s]; < 0 = duration / 30, at least 10 s
  bool figures = true;            // run tools/cfd_figures.py
  bool quiet = false;
};

struct CfdReplayResult {
  cfd::ReplayHistory history;
  double start = 0.0, end = 0.0;  // episode times [s]
  double wall_time_s = 0.0;       // of the solver in this call
  double liquid_mass = 0.0;       // [kg]
  cfd::LoadsErrorMetrics model;
  cfd::LoadsErrorMetrics calibrated;
  bool has_calibrated = false;
  std::vector<double> times;              // window ends [s, episode time]
  double sample_step = 0.5;               // window length [s]
  std::vector<cfd::LiquidLoads> cfd_loads;  // CFD window means
  Eigen::Vector3d initial_direction = Eigen::Vector3d(-1.0, 0.0, 0.0);
  int first_row = 0, last_row = 0;  // the history rows replayed
};

// Writes OUT/case (the OpenFOAM case, resumed when it is this run's), OUT/comparison.csv,
// OUT/summary.json, OUT/snapshots/{slice.json,slice_alpha.csv} and, with figures, the PNGs.
// Throws InputError on bad input and on a failed mesh or solver (the log's last lines).
CfdReplayResult RunCfdReplay(const CfdReplayOptions& options);

}  // namespace sloshdock::cli
