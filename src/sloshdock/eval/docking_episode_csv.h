// The per-episode CSV of the docking jobs (`dock`'s and `eval`'s episodes.csv).
#pragma once

#include <string>

#include "sloshdock/eval/docking_record.h"

namespace sloshdock::eval {

// The per-episode CSV: header line (with its newline) and one row per episode. Without
// `timings` the two timing columns (mean_qp_ms, wall_time_s) are left out, so that the file
// depends only on the episodes.
std::string DockingEpisodeCsvHeader(bool timings = true);
void AppendDockingEpisodeCsvRow(const DockingEpisodeRecord& record, std::string* csv,
                                bool timings = true);

}  // namespace sloshdock::eval
