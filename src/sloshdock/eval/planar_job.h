// The Monte Carlo job of one planar lab method (`sloshdock stabilize`): the method's episodes
// for seeds seed .. seed + episodes - 1, flown by the Monte Carlo engine (monte_carlo.h) on
// worker threads and, under mpirun, over the ranks, with a state file in out_dir for --resume.
// A failed episode's error names its seed. Exists only in builds with the RL layer (the planar
// methods need the tasks' policies; SLOSHDOCK_HAVE_RL).
#pragma once

#if defined(SLOSHDOCK_HAVE_RL)

#include <cstdint>
#include <string>
#include <vector>

#include "sloshdock/eval/monte_carlo.h"
#include "sloshdock/eval/planar_runs.h"

namespace sloshdock::eval {

struct PlanarJobOptions {
  std::string label = "stabilize";  // the progress lines' prefix
  int episodes = 1;
  std::uint64_t seed = 1;
  int threads = 2;
  std::string out_dir;  // holds eval_state.txt ("" = none)
  bool resume = false;
  bool quiet = false;
};

struct PlanarJobResult {
  std::vector<PlanarEpisodeRecord> records;  // by seed; on the writer (rank 0) only
  MonteCarloResult run;
};

PlanarJobResult FlyPlanarJob(const PlanarMethod& method, const PlanarJobOptions& options);

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
