// A reproducible family of docking QPs for solver tests and benchmarks: states drawn across the
// scenario, including near the zone walls, on the keep-out sphere, in the corridor and close to the
// port, each convexified about a plan of its own so that every constraint type is active somewhere
// in the family.
#pragma once

#include <cstdint>
#include <vector>

#include "sloshdock/mpc/docking/docking_qp.h"

namespace sloshdock::mpc {

struct DockingQpSample {
  DockingQp qp;
  const char* region = "";  // where the initial state was drawn
};

// `count` QPs with horizon `horizon` and stage length `stage_dt` [s], for the default tanker
// at 50 % fill, from `seed`; the other planner settings (the input cost among them) from `base`.
std::vector<DockingQpSample> MakeDockingQpSamples(int count, int horizon, double stage_dt,
                                                  std::uint64_t seed, const MpcSpec& base = MpcSpec());

// A closed-loop sequence: the QPs an MPC re-solves while flying the coupled slosh simulator
// from one random start (one QP per re-plan, at most `count`), for warm-start studies.
std::vector<DockingQp> MakeClosedLoopDockingQps(int count, int horizon, std::uint64_t seed,
                                                const MpcSpec& base = MpcSpec());

}  // namespace sloshdock::mpc
