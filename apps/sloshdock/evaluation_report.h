// The report step of `report` and of the main job `run`, as a function.
#pragma once

#include <string>

namespace sloshdock::cli {

// `sloshdock report`: figures and the HTML page of the eval folder `in_dir` into `out_path`
// ("" = in_dir/report.html); returns the page's path. Throws InputError.
std::string WriteEvaluationReport(const std::string& in_dir, const std::string& out_path);

}  // namespace sloshdock::cli
