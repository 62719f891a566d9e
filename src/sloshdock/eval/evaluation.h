// The evaluation job of `sloshdock eval` and of the main job `run`, as a function of the library
// (also called by the Python module's sloshdock.evaluate).
#pragma once

#include <cstdint>
#include <string>

namespace sloshdock::eval {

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
  // Docking only: the equivalent-pendulum table file for every method's vehicle ("" = each
  // method's own table, the built-in one by default); `eval --slosh-table`.
  std::string slosh_table;
  // Docking only: a file whose `faults` section (tanker_faults.h) every method's truth flies
  // ("" = none); `eval --faults`. Part of the job's identity.
  std::string faults;
  // Docking only: "on" or "off" sets every method's thruster fault detection, "" leaves each
  // method's config (on by default); `eval --fdir`. Part of the job's identity.
  std::string fdir;
};

// `sloshdock eval`: flies the Monte Carlo and writes its files into out_dir; returns table.md's
// text ("" on the ranks of an MPI job other than 0, which write nothing). Throws InputError on
// bad input, before anything is written.
std::string RunEvaluation(const EvalOptions& options);

}  // namespace sloshdock::eval
