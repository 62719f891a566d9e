// Registration of the CLI's commands; each runs inside CLI11's callback and throws
// sloshdock::InputError on bad input.
#pragma once

namespace CLI {
class App;
}

namespace sloshdock::cli {

// `sloshdock simulate --config FILE [--out DIR]`: open-loop run of the tanker or the planar
// platform, writing history.csv, summary.json and resolved_config.yaml.
void RegisterSimulateCommand(CLI::App* app);

// `sloshdock plan --config FILE [--out DIR]`: one MPC plan from the config's initial state.
void RegisterPlanCommand(CLI::App* app);

// `sloshdock dock --controller mpc --config FILE [--fill F[,F...]] [--seed S] [--episodes N]`:
// closed-loop docking episodes on the coupled slosh simulator with the metrics of PHYSICS.md 5.
void RegisterDockCommand(CLI::App* app);

}  // namespace sloshdock::cli
