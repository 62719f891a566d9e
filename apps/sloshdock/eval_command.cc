// `sloshdock eval`: the command front-end of the evaluation job (sloshdock/eval/evaluation.h):
// the Monte Carlo of the paper's Table V (--task docking) or of the lab test (--task planar_lab),
// writing episodes.csv, summary.json, table.md, timing.json and histories/ into --out.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "sloshdock/eval/evaluation.h"
#include "sloshdock/eval/process_group.h"

namespace sloshdock::cli {

void RegisterEvalCommand(CLI::App* app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app->add_subcommand(
      "eval", "Monte Carlo of the paper's Table V (docking) or of the lab push test (planar_lab): "
              "every method on the same random episodes; writes episodes.csv, summary.json, "
              "table.md, timing.json and histories/ (runs over the ranks under mpirun)");
  command->add_option("--task", options->task, "task: docking | planar_lab")->capture_default_str();
  command->add_option("--methods", options->methods,
                      "comma-separated: mpc (MPC-only) and shipped policies (models/<task>/<method>/"
                      "policy.pt); docking: ppo, sac, ppo_mpc, sac_mpc, residual_sac_mpc (default: "
                      "all); planar_lab: ppo, sac, ppo_mpc, sac_mpc (default: mpc,ppo,ppo_mpc,sac_mpc)");
  command->add_option("--runs", options->runs,
                      "episodes per method (docking: split evenly over the fills)")
      ->capture_default_str();
  command->add_option("--fill", options->fills,
                      "docking: fill fractions in (0, 1), comma-separated (default: 0.1,0.3,0.5,0.7,0.9)");
  command->add_option("--seed", options->seed,
                      "seed of the first episode (docking: at each fill); episode i uses seed + i")
      ->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads (results do not depend on it)")
      ->capture_default_str();
  command->add_option("--models", options->models_dir,
                      "folder holding <task>/<method>/policy.pt (default: the shipped models/, "
                      "found relative to the program)");
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->add_option("--slosh-table", options->slosh_table,
                      "docking: equivalent-pendulum table CSV (fill_height,volume_fraction,"
                      "freq_param,slosh_mass_fraction,pendulum_length_over_R[,damping_ratio]) "
                      "for every method's vehicle instead of the built-in one");
  command->add_option("--faults", options->faults,
                      "docking: a YAML file whose faults section (navigation errors, thruster "
                      "faults, mass and slosh truth; docs/robustness.md) every method's truth flies");
  command->add_option("--fdir", options->fdir,
                      "docking: on or off, every method's thruster fault detection and isolation "
                      "(default: each method's config, on; docs/robustness.md)");
  command->add_flag("--quiet", options->quiet, "no progress on stderr");
  command->add_flag("--resume", options->resume,
                    "continue an interrupted evaluation of the same job in --out: fly only the "
                    "episodes missing from its eval_state.txt");
  command->callback([options]() {
    const std::string table = RunEvaluation(*options);
    if (!ProcessGroup::Get().is_writer()) return;
    std::printf("%s", table.c_str());
    std::printf("wrote %s/{episodes.csv,summary.json,table.md,timing.json,histories/}\n",
                options->out_dir.c_str());
  });
}

}  // namespace sloshdock::cli
