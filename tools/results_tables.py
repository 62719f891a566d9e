#!/usr/bin/env python3
"""Markdown result tables (Table V per fill, the planar lab, training) from the output folders
of `sloshdock dock`, `sloshdock stabilize` and `sloshdock train` (tools/make_results calls it).

Usage:
  tools/results_tables.py docking  WORK_DIR COMMAND_FILE [SECONDS] > results/docking_table_v.md
  tools/results_tables.py planar   WORK_DIR COMMAND_FILE [SECONDS] > results/planar_lab.md
  tools/results_tables.py training MODELS_DIR COMMAND_FILE > results/training.md

WORK_DIR/dock/<method>/summary.json (docking) and WORK_DIR/stabilize/<method>/summary.json
(planar) are the evaluation outputs; MODELS_DIR/<task>/<method>/ are the shipped run folders
(summary.json, progress.csv). COMMAND_FILE holds the command that made the table; it is
printed above the table; SECONDS, the wall time of those commands, goes into the line naming
the run (revision, machine, wall time; tools/run_provenance.py).
"""
import csv
import json
import math
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outcome_classes import classes_text, faults_text, outcome_columns  # noqa: E402
from run_provenance import made_at  # noqa: E402

DOCKING_METHODS = [
    ("mpc", "MPC-only"),
    ("ppo", "PPO"),
    ("sac", "SAC"),
    ("ppo_mpc", "PPO-MPC"),
    ("sac_mpc", "SAC-MPC"),
    ("residual_sac_mpc", "residual SAC-MPC (ours)"),
]
PLANAR_METHODS = [
    ("mpc", "MPC-only"),
    ("ppo", "PPO"),
    ("ppo_mpc", "PPO-MPC"),
    ("sac_mpc", "SAC-MPC"),
]
# docs/physics.md section 9 (the paper's Table V, 1000 Monte Carlo runs, fills pooled).
PAPER_TABLE_V = {
    "ppo": {"success": "78", "position": "0.06 +- 0.03", "attitude": "0.5 +- 0.2", "effort": "115 +- 15"},
    "sac": {"success": "81", "position": "0.05 +- 0.02", "attitude": "0.5 +- 0.15", "effort": "114 +- 10"},
    "ppo_mpc": {"success": "92", "position": "0.03 +- 0.01", "attitude": "0.3 +- 0.1", "effort": "86 +- 8"},
    "sac_mpc": {"success": "96", "position": "0.02 +- 0.01", "attitude": "0.2 +- 0.08", "effort": "79 +- 5"},
}


def fail(message):
    sys.exit(f"results_tables: {message}")


def read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        fail(f"cannot read {path}: {error}")


def mean_std(pair, digits):
    if pair is None or pair[0] is None:
        return "-"
    mean, std = pair
    if std is None or (isinstance(std, float) and math.isnan(std)):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} +- {std:.{digits}f}"


def percent(ratio, interval=None):
    text = f"{100.0 * ratio:.1f} %"
    if interval:
        text += f" ({100.0 * interval[0]:.1f}-{100.0 * interval[1]:.1f})"
    return text


def failures_text(failures):
    parts = [f"{name} {count}" for name, count in sorted(failures.items()) if count]
    return ", ".join(parts) if parts else "none"


def episode_rows(folder):
    path = Path(folder) / "episodes.csv"
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as error:
        fail(f"cannot read {path}: {error}")


def wilson(k, n):
    """The ratio k / n and its 95 % Wilson interval (None without episodes)."""
    z = 1.959963984540054
    p = k / n if n else float("nan")
    if not n:
        return p, None
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return p, (max(0.0, centre - half), min(1.0, centre + half))


def pooled(rows):
    """Success ratio, Wilson interval and means +- std over successful episodes, all fills."""
    n = len(rows)
    ok = [r for r in rows if r["success"] == "1"]
    p, interval = wilson(len(ok), n)

    def stat(column):
        values = [float(r[column]) for r in ok if r[column] not in ("", "nan")]
        if not values:
            return None
        m = sum(values) / len(values)
        s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else float("nan")
        return (m, s)

    return p, interval, stat


def evaluated(work, folder, methods):
    """The (method, label) pairs with WORK/folder/<method>/summary.json, and those summaries."""
    present = [(m, label) for m, label in methods if (work / folder / m / "summary.json").exists()]
    if not present:
        fail(f"no {folder} results under {work}/{folder}/<method>/")
    return present, {m: read_json(work / folder / m / "summary.json") for m, _ in present}


def threads(command):
    """The --threads of the commands that made a table (None when they do not say)."""
    found = set(re.findall(r"--threads (\d+)", command))
    return int(found.pop()) if len(found) == 1 else None


def policy_slosh_models(methods):
    """What the shipped docking policies fly: the slosh table their task_config.yaml names (the
    task reads a file without the key as the SP-106 pendulum it was trained on)."""
    tables = {}
    for m in methods:
        table = "SP-106 (no `tank.slosh_table` in its task_config.yaml)"
        path = Path("models/docking") / m / "task_config.yaml"
        if path.exists():
            for line in path.read_text().splitlines():
                key, _, value = line.strip().partition(":")
                if key == "slosh_table":
                    table = "`" + value.strip().strip('"') + "`"
        tables.setdefault(table, []).append(m)
    if len(tables) == 1:
        return f"every shipped policy flies the table its task_config.yaml names, {next(iter(tables))}"
    return "the shipped policies fly the tables their task_config.yaml names: " + "; ".join(
        f"{table} ({', '.join(names)})" for table, names in tables.items())


def docking(work, command, seconds=None):
    work = Path(work)
    present, summaries = evaluated(work, "dock", DOCKING_METHODS)
    mpc_effort = {}
    if "mpc" in summaries:
        for f in summaries["mpc"]["fills"]:
            mpc_effort[f["fill"]] = f["control_effort_N_s"][0]
    episodes = summaries[present[0][0]]["episodes_per_fill"]
    print("# Docking: the paper's Table V, measured\n")
    print(f"{episodes} test episodes per fill level (10000 s limit), seeds from "
          f"{summaries[present[0][0]].get('first_seed', 5000)}, every method on the same seeds and "
          "start states; success = contact inside the capture envelope (the IDSS initial-contact "
          "bounds) with no constraint violated, docked precisely = inside the precision envelope "
          "as well (docs/physics.md 5); effort / floor = control effort over the episode's fuel floor "
          "(docs/physics.md 5a). Means +- sample std over the successful episodes. Outcome classes over every "
          "episode: docked, safe abort (not docked, nothing violated, the time limit at a passively safe state), "
          "unsafe (the rest); passive-safe share = the share of an episode's steps outside the keep-out sphere "
          "whose one-orbit free drift stays clear of it, mean +- std over the episodes (docs/robustness.md, "
          "\"Outcome classes and passive safety\"). MPC-only flies the docking "
          "default slosh model, the CFD-calibrated pendulum (`tank.slosh_table: builtin:cfd`, results/cfd/"
          f"validation.md); {policy_slosh_models(m for m, _ in present if m != 'mpc')}. Made by:\n")
    print("```sh\n" + command.strip() + "\n```\n")
    print(f"Flown {made_at(seconds, threads(command))}.\n")

    print("## All fills pooled, beside the paper\n")
    print("| method | success (95 % CI) | paper | docked precisely (95 % CI) | lateral misalignment (m) "
          "| paper | attitude error (deg) | paper | control effort (N s) | paper | effort / floor "
          "| closing speed (m/s) | time to dock (s) | slosh force RMS (N) | docked / safe abort / unsafe (%) "
          "| passive-safe share | faults detected / isolated | failures |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for m, label in present:
        rows = episode_rows(work / "dock" / m)
        p, interval, stat = pooled(rows)
        shares, passive_share, detected, isolated = outcome_columns(rows)
        paper = PAPER_TABLE_V.get(m, {})
        failures = {}
        for r in rows:
            if r["success"] != "1":
                failures[r["outcome"]] = failures.get(r["outcome"], 0) + 1
        precise, precise_interval = wilson(sum(r["docked_precisely"] == "1" for r in rows), len(rows))
        print(f"| {label} | {percent(p, interval)} | {paper.get('success', '-')}"
              f"{' %' if 'success' in paper else ''} | {percent(precise, precise_interval)} | "
              f"{mean_std(stat('lateral_misalignment_m'), 4)} | "
              f"{paper.get('position', '-')} | {mean_std(stat('attitude_error_deg'), 3)} | "
              f"{paper.get('attitude', '-')} | {mean_std(stat('control_effort_N_s'), 1)} | "
              f"{paper.get('effort', '-')} | {mean_std(stat('effort_over_floor'), 2)} | "
              f"{mean_std(stat('closing_speed_m_s'), 4)} | "
              f"{mean_std(stat('time_to_dock_s'), 0)} | {mean_std(stat('slosh_force_rms_N'), 4)} | "
              f"{classes_text(shares)} | {mean_std(passive_share, 3)} | {faults_text(detected, isolated)} | "
              f"{failures_text(failures)} |")
    print()

    print("## Per fill level\n")
    print("Effort ratio: the method's mean control effort over MPC-only's at the same fill.\n")
    print("| method | fill | success (95 % CI) | docked precisely (95 % CI) | lateral misalignment (m) "
          "| attitude error (deg) | control effort (N s) | effort / floor | effort / MPC-only "
          "| closing speed (m/s) | time to dock (s) | slosh force RMS (N) | docked / safe abort / unsafe (%) "
          "| passive-safe share | faults detected / isolated | failures |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for m, label in present:
        for f in summaries[m]["fills"]:
            effort = f["control_effort_N_s"]
            ratio = "-"
            if effort and effort[0] is not None and f["fill"] in mpc_effort and mpc_effort[f["fill"]]:
                ratio = f"{effort[0] / mpc_effort[f['fill']]:.3f}"
            print(f"| {label} | {100 * f['fill']:.0f} % | {percent(f['success_ratio'], f['success_ratio_95ci'])} | "
                  f"{percent(f['precise_docking_ratio'], f['precise_docking_ratio_95ci'])} | "
                  f"{mean_std(f['lateral_misalignment_m'], 4)} | {mean_std(f['attitude_error_deg'], 3)} | "
                  f"{mean_std(effort, 1)} | {mean_std(f['effort_over_floor'], 2)} | {ratio} | "
                  f"{mean_std(f['closing_speed_m_s'], 4)} | "
                  f"{mean_std(f['time_to_dock_s'], 0)} | {mean_std(f['slosh_force_rms_N'], 4)} | "
                  f"{classes_text(f.get('outcome_class_shares'))} | {mean_std(f.get('passive_safe_share'), 3)} | "
                  f"{faults_text(f.get('faults_detected'), f.get('faults_isolated'))} | "
                  f"{failures_text(f['failures'])} |")
    print()
    print("The paper's numbers are its Table V (1000 Monte Carlo runs per method, fills pooled; "
          "docs/physics.md 9). Its vehicle, thrusters and tolerances are not all given, so the effort "
          "columns compare orders of magnitude, not values.")


def planar(work, command, seconds=None):
    work = Path(work)
    present, summaries = evaluated(work, "stabilize", PLANAR_METHODS)
    first = summaries[present[0][0]]
    print("# Planar lab: push recovery (the paper's Figs. 5-7)\n")
    print(f"{first['episodes']} test episodes of 100 s from seed {first['first_seed']}, each with four "
          "random pushes (up to 0.3 m/s and 20 deg/s), every method on the same seeds. Stable after "
          "every push: after each push the true state is inside the docs/physics.md 6 thresholds at some "
          "control instant before the next push (or the end). Made by:\n")
    print("```sh\n" + command.strip() + "\n```\n")
    print(f"Flown {made_at(seconds, threads(command))}.\n")
    print("| method | stable after every push | re-stabilise push 1-4 (s) | mean position error (m) "
          "| mean rotation error (deg) | impulse (N s) | paper |")
    print("|---|---|---|---|---|---|---|")
    paper = {"ppo": "PPO-only: 0.15 m, 10 deg", "ppo_mpc": "re-stabilised after every push"}
    for m, label in present:
        s = summaries[m]
        stable = s["stable_after_every_push"]
        times = " / ".join(f"{t['mean']:.1f}" if t["recovered"] else "-" for t in s["restabilise_time_s"])
        print(f"| {label} | {percent(stable['fraction'])} ({stable['episodes']}/{s['episodes']}) | {times} | {mean_std(s['mean_position_error_m'], 3)} | "
              f"{mean_std(s['mean_rotation_error_deg'], 2)} | {mean_std(s['impulse_N_s'], 1)} | "
              f"{paper.get(m, '-')} |")


def steps_to_criterion(progress, by_success):
    """Environment steps to the first validation with at least 90 % success (by_success) or to the
    first validation whose return reached 90 % of the last validation's."""
    try:
        with open(progress, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError:
        return "-"
    if by_success:
        for r in rows:
            v = r.get("validation_success_ratio", "")
            if v not in ("", None) and float(v) >= 0.9:
                return r["validation_step"]
        return "not reached"
    returns = [(int(r["validation_step"]), float(r["validation_return_mean"])) for r in rows
               if r.get("validation_return_mean") not in ("", None)
               and r["validation_return_mean"].lower() != "nan"]
    if not returns:
        return "-"
    final = returns[-1][1]
    threshold = final - 0.1 * abs(final)
    for step, value in returns:
        if value >= threshold:
            return str(step)
    return "-"


def resolved_values(resolved_config):
    """The top-level `key: value` pairs of a run's resolved_config.yaml ({} when unreadable)."""
    values = {}
    try:
        for line in Path(resolved_config).read_text().splitlines():
            key, sep, rest = line.partition(":")
            if sep and not line.startswith("#"):
                values[key.strip()] = rest.split("#")[0].strip()
    except OSError:
        pass
    return values


def guided_steps(resolved_config):
    """The MPC-guided steps of a run from its resolved_config.yaml: SAC's guided warm-up
    (learning_starts, inside its steps) or PPO's guided pre-training (before them); "-" when
    unguided."""
    values = resolved_values(resolved_config)
    if values.get("guide_warmup") == "true":
        return f"{int(values.get('learning_starts', '0'))} warm-up (included)"
    pretrain = guided_pretrain_steps(Path(resolved_config).parent)
    if pretrain > 0:
        return f"{pretrain} pre-training (extra)"
    return "-"


def guided_pretrain_steps(folder):
    """PPO's guided pre-training steps of the run in `folder` (flown before its first rollout, not
    in progress.csv's steps) from its resolved_config.yaml; 0 when there are none."""
    try:
        return int(float(resolved_values(Path(folder) / "resolved_config.yaml").get("guide_pretrain_steps", "0") or 0))
    except ValueError:
        return 0


def with_pretraining(steps, folder):
    """`steps` to a criterion, with PPO's guided pre-training steps added when the run had them
    (they are environment steps the method used, before its first rollout)."""
    pretrain = guided_pretrain_steps(folder)
    if pretrain <= 0 or not steps.isdigit():
        return steps
    return f"{int(steps) + pretrain} ({steps} + {pretrain} pre-training)"


def training(models, command, seconds=None):
    models = Path(models)
    print("# Training of the shipped models\n")
    print("Every model was trained by `sloshdock train` through tools/train_all (its seed, resolved "
          "configs, progress.csv and summary.json are in its folder). Validations fly the deterministic "
          "policy on fixed episodes (docking 10, planar 20); the learning criterion is the first "
          "column of steps for docking and the second for planar. Made by:\n")
    print("```sh\n" + command.strip() + "\n```\n")
    print("The table was written " + made_at() + ". The machine a model was trained on is not "
          "recorded in its folder; its training wall time is the column below.\n")
    print("MPC guidance (docs/tasks.md, \"MPC guidance\"): SAC's guided warm-up steps are part of its steps; "
          "PPO's guided pre-training steps come before its first rollout and are not, so the column "
          "lists them.\n")
    print("The shipped policy is the last one, or with `keep_best_validation` (SAC) the one of the best "
          "validation: the column gives its step and that validation's success.\n")
    print("| model | task | algorithm | steps | MPC-guided steps | wall time (min) | steps/s | final validation success "
          "| shipped policy: step (validation success) "
          "| steps to 90 % validation success | steps to 90 % of the final validation return |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for group, methods in (("docking", DOCKING_METHODS), ("planar_lab", PLANAR_METHODS)):
        for m, label in methods:
            folder = models / group / m
            if not (folder / "summary.json").exists():
                continue
            s = read_json(folder / "summary.json")
            final_success = "-"
            policy_step = int(s.get("policy_step", s["steps"]))
            shipped = f"{policy_step} (-)"
            try:
                with open(folder / "progress.csv", newline="") as f:
                    rows = [r for r in csv.DictReader(f)
                            if r.get("validation_success_ratio") not in ("", None)]
                if rows:
                    final_success = percent(float(rows[-1]["validation_success_ratio"]))
                for r in rows:
                    if int(float(r["validation_step"])) == policy_step:
                        shipped = f"{policy_step} ({percent(float(r['validation_success_ratio']))})"
            except OSError:
                pass
            print(f"| {group}/{m} | {s['task']} | {s['algorithm']} | {s['steps']} | "
                  f"{guided_steps(folder / 'resolved_config.yaml')} | "
                  f"{s['wall_seconds'] / 60:.1f} | {s['steps'] / s['wall_seconds']:.0f} | {final_success} | {shipped} | "
                  f"{with_pretraining(steps_to_criterion(folder / 'progress.csv', True), folder)} | "
                  f"{steps_to_criterion(folder / 'progress.csv', False)} |")
    print("\nSample efficiency (the paper's Figs. 4-5; `tools/training_curves.py models results`, run by "
          "`tools/make_results training`): validation success and return against environment steps, "
          "SAC next to SAC-MPC and PPO next to PPO-MPC, PPO-MPC's guided pre-training steps included.\n")
    print("![sample efficiency](sample_efficiency.png)")


def main(argv):
    if len(argv) not in (3, 4) or argv[0] not in ("docking", "planar", "training"):
        sys.exit(__doc__)
    kind, folder, command_file = argv[:3]
    seconds = float(argv[3]) if len(argv) == 4 else None
    try:
        command = Path(command_file).read_text()
    except OSError as error:
        fail(f"cannot read {command_file}: {error}")
    {"docking": docking, "planar": planar, "training": training}[kind](folder, command, seconds)


if __name__ == "__main__":
    main(sys.argv[1:])
