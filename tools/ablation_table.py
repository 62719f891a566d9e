#!/usr/bin/python3
"""results/ablation.md of tools/make_ablation: the shipped SAC-MPC (eq. 15's bonuses as
potential-based shaping) against the same run with the bonuses paid every step (the paper's
literal form), on the same test episodes, with both runs' validation curves.

    /usr/bin/python3 tools/ablation_table.py WORK TRAIN_COMMAND EVAL_COMMAND SECONDS > results/ablation.md

WORK holds eval_shipped/ and eval_per_step/ (sloshdock eval folders) and models/docking/sac_mpc
(the per-step run). SECONDS, the wall time of tools/make_ablation's call, and the per-step run's
training time (its summary.json) go into the line naming the run. Exit status 2 with one line on
bad input.
"""
import csv
import json
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outcome_classes import classes_text, faults_text, outcome_columns  # noqa: E402
from run_provenance import made_at  # noqa: E402


def fail(message):
    print(f"ablation_table: error: {message}", file=sys.stderr)
    sys.exit(2)


def episodes(eval_dir):
    try:
        with open(Path(eval_dir) / "episodes.csv", newline="") as f:
            return [r for r in csv.DictReader(f) if r["method"] == "sac_mpc"]
    except OSError as error:
        fail(f"cannot read {eval_dir}/episodes.csv: {error}")


def validations(run):
    try:
        with open(Path(run) / "progress.csv", newline="") as f:
            return [(int(r["validation_step"]), float(r["validation_success_ratio"]),
                     float(r["validation_return_mean"]), float(r["validation_length_mean"]))
                    for r in csv.DictReader(f) if r.get("validation_success_ratio") not in ("", None)]
    except (OSError, KeyError, ValueError) as error:
        fail(f"cannot read the validations of {run}: {error}")


def mean(values, digits):
    return f"{sum(values) / len(values):.{digits}f}" if values else "-"


def row(label, rows):
    docked = [r for r in rows if r["success"] == "1"]
    failures = Counter(r["outcome"] for r in rows if r["success"] != "1")
    reasons = ", ".join(f"{k} {v}" for k, v in failures.most_common()) or "none"
    shares, passive_share, detected, isolated = outcome_columns(rows)
    return (f"| {label} | {len(rows)} | {100 * len(docked) / len(rows):.1f} % | "
            f"{100 * sum(r['docked_precisely'] == '1' for r in rows) / len(rows):.1f} % | "
            f"{mean([float(r['time_to_dock_s']) for r in docked], 0)} | "
            f"{mean([float(r['control_effort_N_s']) for r in docked], 0)} | "
            f"{mean([float(r['final_port_distance_m']) for r in rows if r['success'] != '1'], 3)} | "
            f"{classes_text(shares)} | {'-' if passive_share is None else f'{passive_share[0]:.3f}'} | "
            f"{faults_text(detected, isolated)} | {reasons} |")


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    work, train_command, eval_command, seconds = Path(argv[0]), argv[1], argv[2], float(argv[3])
    try:
        training = json.loads((work / "models/docking/sac_mpc/summary.json").read_text())["wall_seconds"]
    except (OSError, ValueError, KeyError) as error:
        fail(f"cannot read the per-step run's wall_seconds in {work}/models/docking/sac_mpc/summary.json: {error}")
    shipped, per_step = episodes(work / "eval_shipped"), episodes(work / "eval_per_step")
    if not shipped or not per_step:
        fail("no sac_mpc episodes in the eval folders")
    print("# Ablation: eq. 15's bonuses as potential-based shaping against the paper's per-step form\n")
    print("SAC-MPC trained twice with the same settings, seed and budget (configs/rl/sac_docking_mpc.yaml); "
          "the runs differ only in `reward.bonus_form` (the shipped run: `potential`, the bonuses paid as "
          "gamma Phi(s') - Phi(s); the ablation: `per_step`, the paper's literal eq. 15, "
          "configs/tasks/ablation/docking_mpc_per_step_bonuses.yaml). Made by `tools/make_ablation`:\n")
    print("```sh\n" + train_command + "\n" + eval_command + "\n```\n")
    print(f"Made {made_at(seconds)} (of the call that finished it); the per-step run's training took "
          f"{training / 60:.1f} min on one thread, its own wall time (a reused or resumed run's is its "
          "summary.json's).\n")
    print("## Test episodes (test mode, 10 000 s limit)\n")
    print("| bonuses | episodes | capture success | docked precisely | time to dock (s) | control effort (N s) "
          "| port distance at a failed end (m) | docked / safe abort / unsafe (%) | passive-safe share "
          "| faults detected / isolated | failures |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    print(row("potential-based shaping (shipped)", shipped))
    print(row("per step (paper's literal eq. 15)", per_step))
    print("\nMeans over the docked episodes (the port distance over the failed ones; the outcome classes and "
          "the mean passive-safe share over every episode, docs/robustness.md).\n")
    print("## Validation during training (10 fixed episodes, train mode, 5000 s limit)\n")
    print("| environment steps | shaping: success | shaping: mean length (s) | per step: success | "
          "per step: mean length (s) | per step: mean return |")
    print("|---|---|---|---|---|---|")
    shipped_runs = dict((v[0], v) for v in validations(Path("models/docking/sac_mpc")))
    for step, success, ret, length in validations(work / "models/docking/sac_mpc"):
        s = shipped_runs.get(step)
        shaped = f"{100 * s[1]:.0f} % | {s[3]:.0f}" if s else "- | -"
        print(f"| {step} | {shaped} | {100 * success:.0f} % | {length:.0f} | {ret:.0f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
