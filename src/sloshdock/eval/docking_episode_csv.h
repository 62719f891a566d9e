// The per-episode CSV of the docking jobs (`dock`'s and `eval`'s episodes.csv).
#pragma once

#include <string>

#include "sloshdock/eval/docking_record.h"

namespace sloshdock::eval {

// The per-episode CSV: header line (with its newline) and one row per episode. Without
// `timings` the two timing columns (mean_qp_ms, wall_time_s) are left out, so that the file
// depends only on the episodes.
//
// The last columns, after those of files written before them (whose rows are therefore a prefix
// of today's): outcome_class (docked, safe_abort, unsafe; dynamics::ClassifyOutcome),
// fault_detected_s and isolated_s (episode time of the fault detector's alarm and isolation [s],
// nan when there was none, as for the other missing values), isolated_thruster (0-11, -1 when
// none was isolated), isolation_mode (none, failed_off, stuck_on) and passive_safe_share (nan
// when no step was outside the keep-out sphere).
std::string DockingEpisodeCsvHeader(bool timings = true);
void AppendDockingEpisodeCsvRow(const DockingEpisodeRecord& record, std::string* csv,
                                bool timings = true);

}  // namespace sloshdock::eval
