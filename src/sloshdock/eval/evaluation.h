// The evaluation and report steps of `eval`, `report` and the main job `run`, as functions.
#pragma once

#include <cstdint>
#include <string>

namespace sloshdock::cli {

struct EvalOptions {
  std::string task = "docking";
  std::string methods;  // "" = every shipped method of the task
  int runs = 1000;
  std::string fills;    // docking only; "" = 0.1,0.3,0.5,0.7,0.9
  std::uint64_t seed = 5000;
  int threads = 2;
  std::string models_dir;  // "" = ShippedDataDirectory()/models
  std::string out_dir = "out/eval";
  bool quiet = false;
  bool resume = false;
};

// `sloshdock eval`: flies the Monte Carlo and writes its files into out_dir; returns table.md's
// text ("" on the ranks of an MPI job other than 0, which write nothing). Throws InputError on
// bad input, before anything is written.
std::string RunEvaluation(const EvalOptions& options);

// `sloshdock report`: figures and the HTML page of the eval folder `in_dir` into `out_path`
// ("" = in_dir/report.html); returns the page's path. Throws InputError.
std::string WriteEvaluationReport(const std::string& in_dir, const std::string& out_path);

}  // namespace sloshdock::cli
