// `sloshdock simulate`: an open-loop run from a YAML config (vehicle, initial state, command
// schedule), writing the time history, a summary and the resolved config. The run itself is the
// evaluation library's (sloshdock/eval/simulation.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/eval/simulation.h"

namespace sloshdock::cli {

namespace {

struct SimulateOptions {
  std::string config_path;
  std::string out_dir = "out/simulate";
};

}  // namespace

void RegisterSimulateCommand(CLI::App* app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app->add_subcommand(
      "simulate",
      "Open-loop run of the tanker or the planar platform from a YAML config (initial state, "
      "fill, slosh model, command schedule); writes history.csv, summary.json and "
      "resolved_config.yaml");
  command->add_option("--config", options->config_path, "YAML config file (see configs/)")
      ->required();
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->callback([options]() {
    const ConfigNode root = ConfigNode::LoadFile(options->config_path);
    const SimulationOutput output = RunSimulation(options->config_path, root);
    // The files even after a non-finite state (the history up to it), then the error.
    CreateDirectories(options->out_dir);
    WriteFileAtomically(options->out_dir + "/history.csv", output.history_csv);
    WriteFileAtomically(options->out_dir + "/summary.json", output.summary.dump(2) + "\n");
    WriteFileAtomically(options->out_dir + "/resolved_config.yaml", output.resolved_config_yaml);
    std::printf("%s  wrote %s/{history.csv,summary.json,resolved_config.yaml}\n", output.report.c_str(),
                options->out_dir.c_str());
    if (!output.failure.empty()) throw InputError(output.failure);
  });
}

}  // namespace sloshdock::cli
