// The Monte Carlo job of one docking method (`sloshdock dock`, Python's sloshdock.dock): the
// method's episodes at every fill for seeds seed .. seed + episodes - 1 (fill-major), flown by
// the Monte Carlo engine (monte_carlo.h): on worker threads and, under mpirun, over the ranks,
// with a state file in out_dir for --resume. A failed episode's error names its fill and seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sloshdock/eval/docking_method.h"
#include "sloshdock/eval/monte_carlo.h"

namespace sloshdock::eval {

struct DockingJobOptions {
  std::string label = "dock";   // the progress lines' prefix
  std::vector<double> fills;    // at least one
  int episodes_per_fill = 1;
  std::uint64_t seed = 1;       // of the first episode at every fill
  int threads = 2;              // worker threads (one for a method that is not thread-safe)
  std::string out_dir;          // holds eval_state.txt and the histories ("" = no files)
  bool resume = false;          // go on from out_dir's state file
  bool quiet = false;           // no progress on stderr
  // Write each episode's per-step history into out_dir as it is flown: history.csv for a job of
  // one episode, else history_fillNN_seedS.csv (a resumed episode keeps the file written then).
  bool histories = false;
};

struct DockingJobResult {
  std::vector<DockingEpisodeRecord> records;  // fill-major; on the writer (rank 0) only
  MonteCarloResult run;
};

// The name of the history file of an episode of a job of `total` episodes.
std::string DockingHistoryFileName(int total, double fill, std::uint64_t seed);

// Flies the job. Throws InputError for bad options (naming the option), a --resume without a
// state file of this very job, or a failed episode (named by its fill and seed).
DockingJobResult FlyDockingJob(const DockingMethod& method, const DockingJobOptions& options);

}  // namespace sloshdock::eval
