#!/usr/bin/python3
"""Writes results/robustness.md and results/robustness.{png,svg} from the evaluations of
tools/make_robustness (its --work folder): every docking controller on every case, and the planar
controllers with the lab effects on and off. Run by tools/make_robustness; not meant to be run alone.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from docking_methods import METHOD_NAMES  # noqa: E402
from outcome_classes import classes_text, faults_text  # noqa: E402
from run_provenance import made_at  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASES = [
    ("nominal", "nominal (the controllers' own model)"),
    ("navigation_noise", "navigation noise and bias"),
    ("thrust_80", "every thruster at 80 %"),
    ("failed_plus_s", "+S thruster 0 failed off at the start"),
    ("mass_plus_10", "+10 % dry mass and inertia"),
    ("two_body", "two-body relative orbit as truth"),
    ("sp106_slosh", "SP-106 slosh as truth (trained on CFD)"),
    ("fills_outside", "fills 5 % and 95 % (outside training)"),
]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"robustness_table: cannot read {path}: {e}")


def leading_failure(entry, episodes):
    failures = {k: v for k, v in entry["failures"].items() if v > 0}
    if not failures:
        return "none"
    reason = max(sorted(failures), key=lambda k: failures[k])
    return f"{reason.replace('_', ' ')} {failures[reason]}/{episodes}"


def percent(x):
    return f"{100.0 * x:.1f}"


def mean_of(entry, key):
    value = entry.get(key)
    if not value or value[0] is None:
        return "-"
    return f"{value[0]:.0f}"


def classes_cell(entry):
    """An aggregate's outcome classes "docked / safe abort / unsafe" (%), its mean passive-safe
    share and its episodes with a fault detected / isolated; "-" for a summary written before
    them."""
    shares = entry.get("outcome_class_shares")
    if not shares:
        return "-"
    share = entry.get("passive_safe_share")
    share_text = "-" if not share or share[0] is None else f"{share[0]:.2f}"
    return f"{classes_text(shares)} / {share_text} / {faults_text(entry['faults_detected'], entry['faults_isolated'])}"


def header(first_columns, methods):
    """A markdown table's two header lines: the first columns, then one per method."""
    names = [METHOD_NAMES.get(m, m) for m in methods]
    return ["| " + " | ".join(first_columns + names) + " |", "|" + "---|" * (len(first_columns) + len(methods))]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--work", required=True)
    p.add_argument("--episodes", type=int, required=True)
    p.add_argument("--minutes", required=True)
    p.add_argument("--threads", type=int, required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()

    summaries = {c: load(os.path.join(a.work, "docking", c, "summary.json")) for c, _ in CASES}
    # The table order of Table V (the JSON's keys are sorted by name).
    present = summaries["nominal"]["methods"].keys()
    methods = [m for m in METHOD_NAMES if m in present] + sorted(m for m in present if m not in METHOD_NAMES)
    with open(os.path.join(a.work, "commands.txt")) as f:
        commands = f.read().strip().splitlines()

    lines = [
        "# Robustness: every shipped controller on worlds that are not its model",
        "",
        f"Made by `tools/make_robustness --episodes {a.episodes}` "
        f"{made_at(float(a.minutes) * 60, a.threads)}. The faults of each case are `configs/faults/robustness/<case>.yaml` "
        "(docs/robustness.md): they change the truth only; every controller keeps its nominal model and the "
        "judge uses the truth. The commands, one per case:",
        "",
        "```",
        *commands,
        "```",
        "",
        f"## Docking: {a.episodes} episodes at each of 10/50/90 % fill (5/95 % for the last case), seeds "
        f"5000-{5000 + a.episodes - 1}, the same episodes for every controller",
        "",
        "Each cell: capture success % / docked precisely % / mean control effort of the docked episodes "
        "(N s) / the leading failure reason with its count.",
        "",
        *header(["case"], methods),
    ]
    for case, label in CASES:
        methods_json = summaries[case]["methods"]
        cells = []
        for m in methods:
            e = methods_json[m]["all_fills"]
            n = e["episodes"]
            cells.append(
                f"{percent(e['success_ratio'])} / {percent(e['precise_docking_ratio'])} / "
                f"{mean_of(e, 'control_effort_N_s')} / {leading_failure(e, n)}"
            )
        lines.append(f"| {label} | " + " | ".join(cells) + " |")

    lines += [
        "",
        "### Outcome classes and passive safety",
        "",
        "Each cell, over every episode: docked % / safe abort % (not docked, nothing violated, the time limit "
        "reached at a passively safe state) / unsafe % / the mean passive-safe share (of the steps outside the "
        "keep-out sphere, those whose one-orbit free drift stays clear of it) / episodes with a thruster fault "
        "detected / isolated (docs/robustness.md, \"Outcome classes and passive safety\").",
        "",
        *header(["case"], methods),
    ]
    for case, label in CASES:
        methods_json = summaries[case]["methods"]
        lines.append(f"| {label} | " + " | ".join(classes_cell(methods_json[m]["all_fills"]) for m in methods) + " |")

    lines += [
        "",
        "### Capture success by fill",
        "",
        *header(["case", "fill"], methods),
    ]
    for case, label in CASES:
        fills = summaries[case]["fills"]
        for i, fill in enumerate(fills):
            cells = [percent(summaries[case]["methods"][m]["by_fill"][i]["success_ratio"]) for m in methods]
            lines.append(f"| {label} | {100 * fill:.0f} % | " + " | ".join(cells) + " |")

    # Planar.
    planar_dir = os.path.join(a.work, "planar")
    planar = sorted(d for d in os.listdir(planar_dir) if os.path.isdir(os.path.join(planar_dir, d)))
    planar.sort(key=lambda m: (m != "mpc", m))
    lines += [
        "",
        f"## Planar lab platform: {2 * a.episodes} test episodes with four pushes (seeds 6000-{6000 + 2 * a.episodes - 1})",
        "",
        "Lab effects (docs/physics.md 6): motion-capture noise at 240 Hz, 20 ms actuation delay, a residual floor "
        "slope up to 2e-3 m/s^2 per episode. On: the controller's task config as shipped; off: the same with "
        "`measurement_noise`, `actuation_delay` and `floor_slope` false. Each cell: stable after every push % / "
        "mean position error (m) / impulse (N s).",
        "",
        "| controller | lab effects on | lab effects off |",
        "|---|---|---|",
    ]
    planar_rows = {}
    for m in planar:
        cells = []
        for effects in ("on", "off"):
            s = load(os.path.join(planar_dir, m, effects, "summary.json"))
            frac = s["stable_after_every_push"]["fraction"]
            cells.append(f"{percent(frac)} / {s['mean_position_error_m'][0]:.4f} / {s['impulse_N_s'][0]:.1f}")
            planar_rows.setdefault(m, []).append(frac)
        lines.append(f"| {METHOD_NAMES.get(m, m)} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Figure: `results/robustness.png` (and `.svg`): capture success and precise docking per case.")
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".tmp", a.out)

    # Figure: capture success and precise docking per case, one bar per controller.
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    width = 0.8 / len(methods)
    for row, (key, title) in enumerate((("success_ratio", "capture success"), ("precise_docking_ratio", "docked precisely"))):
        ax = axes[row]
        for k, m in enumerate(methods):
            values = [100 * summaries[c]["methods"][m]["all_fills"][key] for c, _ in CASES]
            ax.bar([i + (k - (len(methods) - 1) / 2) * width for i in range(len(CASES))], values, width,
                   label=METHOD_NAMES.get(m, m))
        ax.set_ylabel(f"{title} (%)")
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(ncol=len(methods), fontsize=8, loc="lower left")
    axes[1].set_xticks(range(len(CASES)))
    axes[1].set_xticklabels([c for c, _ in CASES], rotation=20, ha="right")
    fig.suptitle("Docking on worlds that are not the controllers' model (tools/make_robustness)")
    fig.tight_layout()
    base = os.path.splitext(a.out)[0]
    for ext in ("png", "svg"):
        fig.savefig(f"{base}.{ext}.tmp", format=ext, dpi=110)
        os.replace(f"{base}.{ext}.tmp", f"{base}.{ext}")


if __name__ == "__main__":
    main()
