// Registration of the CLI's commands; each runs inside CLI11's callback and throws
// sloshdock::InputError on bad input.
#pragma once

namespace CLI {
class App;
}

namespace sloshdock::eval {}

namespace sloshdock::cli {

// The whole command tree of main(): the tool's description, one subcommand required, and every
// command of this build registered (commands.cc). Builds without parsing or running anything,
// so that fuzz/fuzz_cli.cc parses argv vectors through the real tree.
void RegisterCommands(CLI::App* app);

// The commands are front-ends of the evaluation library (src/sloshdock/eval/: docking and planar
// methods, the Monte Carlo engine, the shipped data paths) and name its parts unqualified.
using namespace sloshdock::eval;

// `sloshdock simulate --config FILE [--out DIR]`: open-loop run of the tanker or the planar
// platform, writing history.csv, summary.json and resolved_config.yaml.
void RegisterSimulateCommand(CLI::App* app);

// `sloshdock plan --config FILE [--out DIR]`: one MPC plan from the config's initial state.
void RegisterPlanCommand(CLI::App* app);

// `sloshdock dock --controller mpc --config FILE [--fill F[,F...]] [--seed S] [--episodes N]`:
// closed-loop docking episodes on the coupled slosh simulator with the metrics of docs/physics.md 5.
void RegisterDockCommand(CLI::App* app);

// `sloshdock eval --task docking --methods mpc,ppo,... --runs N --fill F,... --seed S
// [--threads T] [--models DIR] [--out DIR] [--quiet] [--slosh-table FILE]`: the Table V Monte
// Carlo, every method on the same episodes (on a calibrated slosh model with --slosh-table).
void RegisterEvalCommand(CLI::App* app);

// `sloshdock report --in DIR [--out FILE.html]`: figures and an HTML report of an eval folder.
void RegisterReportCommand(CLI::App* app);

// `sloshdock run [--runs N] [--seed S] [--threads T] [--out DIR] [--quiet]`: the main job, eval
// of every shipped docking method at a small size, then the report.
void RegisterRunCommand(CLI::App* app);

// `sloshdock cfd replay --run DIR --out DIR [--mesh coarse|fine] ...` and `sloshdock cfd
// calibrate [--fills ...] [--out DIR]`: the pendulum slosh model against OpenFOAM's interFoam on
// recorded trajectories, and its calibration (needs OpenFOAM at run time).
void RegisterCfdCommand(CLI::App* app);

// The RL commands exist only when the CLI is built with sloshdock::rl (SLOSHDOCK_HAVE_RL).
#if defined(SLOSHDOCK_HAVE_RL)
// `sloshdock train --task T --algo ppo|sac [--config FILE] [--steps N] [--seed S] [--threads T]
// [--out DIR] [--resume] [--quiet] [--print-config]`: trains an agent; the run folder gets the
// files listed in rl/algorithms/train.h.
void RegisterTrainCommand(CLI::App* app);

// `sloshdock eval-policy --task T --policy FILE [--episodes N] [--seed S] [--out DIR]`:
// deterministic episodes of an exported policy, mean +- std of the returns.
void RegisterEvalPolicyCommand(CLI::App* app);

// `sloshdock stabilize --controller mpc|policy [--policy FILE] [--task-config FILE]
// [--episodes N] [--seed S] [--threads T] [--out DIR]`: test-mode episodes of the planar lab
// platform (four pushes) with the stabilisation metrics of docs/physics.md 6.
void RegisterStabilizeCommand(CLI::App* app);
#endif

}  // namespace sloshdock::cli
