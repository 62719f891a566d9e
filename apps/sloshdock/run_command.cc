// `sloshdock run`: the main job a new user runs first (scripts/setup ends with it). It evaluates
// every shipped docking method on the same episodes at a size that finishes in a few minutes on
// two cores, writes the report, and prints the table and the report's path.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "commands.h"
#include "evaluation_report.h"
#include "sloshdock/eval/evaluation.h"

namespace sloshdock::cli {

void RegisterRunCommand(CLI::App* app) {
  auto options = std::make_shared<EvalOptions>();
  options->runs = 100;
  options->out_dir = "out/run";
  CLI::App* command = app->add_subcommand(
      "run", "The main job: every shipped docking method on the same random episodes (Table V "
             "at a small size), then the HTML report; prints the table and the report's path");
  command->add_option("--runs", options->runs,
                      "episodes per method, split over the fills 10/30/50/70/90 % (the paper: 1000)")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the first episode at each fill")
      ->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads")->capture_default_str();
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->add_flag("--quiet", options->quiet, "no progress on stderr");
  command->callback([options]() {
    const std::string table = RunEvaluation(*options);
    const std::string page = WriteEvaluationReport(options->out_dir, "");
    std::printf("%s\nreport: %s\n", table.c_str(), page.c_str());
  });
}

}  // namespace sloshdock::cli
