#!/usr/bin/python3
"""Writes results/fdir.md from the evaluations of tools/make_fdir (its --work folder): the false
alarms of the thruster fault detection, its detection and isolation times over every single
thruster fault, and the success with the reallocation alone. Run by tools/make_fdir; not meant
to be run alone.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from docking_methods import METHOD_NAMES  # noqa: E402
from outcome_classes import OUTCOME_CLASSES  # noqa: E402
from run_provenance import made_at  # noqa: E402

FALSE_ALARM_CASES = [
    ("nominal", "nominal, fills 10-90 %"),
    ("navigation_noise", "navigation noise and bias"),
    ("thrust_80", "every thruster at 80 %"),
    ("mass_plus_10", "+10 % dry mass and inertia"),
    ("two_body", "two-body relative orbit as truth"),
    ("sp106_slosh", "SP-106 slosh as truth"),
    ("fills_outside", "fills 5 % and 95 %"),
] + [(f"navigation_noise_x{s}", f"navigation noise x {s}") for s in ("0.5", "1", "2", "3", "4")]
FAULT_KINDS = [
    ("off_start", "failed off from the start", False),
    ("off_mid", "failed off from a drawn 100-500 s", False),
    ("stuck_10", "stuck on 10 s from a drawn 100-500 s", True),
    ("stuck_60", "stuck on 60 s from a drawn 100-500 s", True),
    ("stuck_for_good", "stuck on for good from a drawn 100-500 s", True),
]
REQUIRED = ["method", "outcome", "success", "outcome_class", "fault_detected_s", "isolated_thruster",
            "isolation_mode", "isolated_s", "fault_thruster", "fault_onset_s", "fault_first_firing_s"]


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_episodes(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"fdir_table: cannot read {path}: {e} (run tools/make_fdir)")
    if not rows:
        sys.exit(f"fdir_table: {path} has no episodes")
    missing = [c for c in REQUIRED if c not in rows[0]]
    if missing:
        sys.exit(f"fdir_table: {path} lacks the columns {', '.join(missing)}")
    return rows


def quantile(values, q):
    """The q-quantile of a non-empty list (linear between order statistics)."""
    s = sorted(values)
    position = q * (len(s) - 1)
    low = math.floor(position)
    high = min(low + 1, len(s) - 1)
    return s[low] + (s[high] - s[low]) * (position - low)


def spread(values):
    if not values:
        return "-"
    return f"{quantile(values, 0.5):.0f} / {quantile(values, 0.9):.0f} / {max(values):.0f}"


def percent(part, whole):
    return f"{100.0 * part / whole:.1f} %" if whole else "-"


def methods_in(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def false_alarm_lines(work):
    lines = ["| case | method | episodes | detected | isolated |", "|---|---|---|---|---|"]
    total = isolated_total = 0
    for case, title in FALSE_ALARM_CASES:
        rows = read_episodes(os.path.join(work, "false_alarms", case, "episodes.csv"))
        for m in methods_in(rows):
            mine = [r for r in rows if r["method"] == m]
            detected = sum(1 for r in mine if not math.isnan(number(r["fault_detected_s"])))
            isolated = sum(1 for r in mine if int(number(r["isolated_thruster"]) if r["isolated_thruster"] else -1) >= 0)
            total += len(mine)
            isolated_total += isolated
            lines.append(f"| {title} | {METHOD_NAMES.get(m, m)} | {len(mine)} | {detected} | {isolated} |")
    return lines, total, isolated_total


def fault_rows(work, kind):
    rows = []
    for thruster in range(12):
        for r in read_episodes(os.path.join(work, "faults", f"{kind}_{thruster}", "episodes.csv")):
            r["_thruster"] = thruster
            rows.append(r)
    return rows


def isolated_thruster(r):
    text = r["isolated_thruster"]
    return int(number(text)) if text and not math.isnan(number(text)) else -1


def detection_lines(work):
    lines = ["| fault | episodes | latent | missed | detected | detection delay (s) median / 90 % / max | isolated | "
             "isolation delay (s) median / 90 % / max | correct isolation | detected before the onset |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    per_thruster = ["| fault | " + " | ".join(str(i) for i in range(12)) + " |", "|---|" + "---|" * 12]
    summary = {}
    for kind, title, stuck in FAULT_KINDS:
        rows = fault_rows(work, kind)
        latent = missed = detected = isolated = correct = early = 0
        detection, isolation = [], []
        correct_by_thruster = [[0, 0] for _ in range(12)]
        for r in rows:
            onset = number(r["fault_onset_s"])
            shown = onset if stuck else number(r["fault_first_firing_s"])
            detected_s = number(r["fault_detected_s"])
            if not math.isnan(detected_s) and detected_s < onset:
                early += 1
                continue
            if math.isnan(shown):
                latent += 1
                continue
            if math.isnan(detected_s):
                missed += 1
                continue
            detected += 1
            detection.append(detected_s - shown)
            thruster = isolated_thruster(r)
            if thruster >= 0:
                isolated += 1
                isolation.append(number(r["isolated_s"]) - shown)
                right = thruster == r["_thruster"] and r["isolation_mode"] == ("stuck_on" if stuck else "failed_off")
                correct += right
                correct_by_thruster[r["_thruster"]][0] += right
            correct_by_thruster[r["_thruster"]][1] += 1
        summary[kind] = (detection, correct, detected)
        lines.append(f"| {title} | {len(rows)} | {latent} | {missed} | {detected} | {spread(detection)} | {isolated} | "
                     f"{spread(isolation)} | {correct} of {detected} ({percent(correct, detected)}) | {early} |")
        per_thruster.append(f"| {title} | " + " | ".join(f"{c}/{n}" for c, n in correct_by_thruster) + " |")
    return lines, per_thruster, summary


def success_lines(work):
    header = "| fault | thruster | " + " | ".join(
        f"{METHOD_NAMES[m]}: docked / safe abort / unsafe" for m in ("mpc", "residual_sac_mpc")) + " |"
    lines = [header, "|---|---|---|---|"]
    by_kind = []
    for kind, title, _ in FAULT_KINDS:
        totals = {m: [0, 0, 0, 0] for m in ("mpc", "residual_sac_mpc")}
        for thruster in range(12):
            rows = read_episodes(os.path.join(work, "faults", f"{kind}_{thruster}", "episodes.csv"))
            cells = []
            for m in ("mpc", "residual_sac_mpc"):
                mine = [r for r in rows if r["method"] == m]
                counts = [sum(1 for r in mine if r["outcome_class"] == c) for c in OUTCOME_CLASSES]
                for k in range(3):
                    totals[m][k] += counts[k]
                totals[m][3] += len(mine)
                cells.append(" / ".join(percent(c, len(mine)) for c in counts))
            lines.append(f"| {title} | {thruster} | " + " | ".join(cells) + " |")
        by_kind.append(f"| {title} | " + " | ".join(
            " / ".join(percent(t[k], t[3]) for k in range(3)) for t in totals.values()) + " |")
    kind_header = ["| fault (all 12 thrusters) | " + " | ".join(
        f"{METHOD_NAMES[m]}: docked / safe abort / unsafe" for m in ("mpc", "residual_sac_mpc")) + " |", "|---|---|---|"]
    return kind_header + by_kind, lines


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--work", required=True)
    p.add_argument("--episodes", type=int, required=True)
    p.add_argument("--false-alarm-episodes", type=int, required=True)
    p.add_argument("--minutes", required=True)
    p.add_argument("--threads", type=int, required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()

    alarms, alarm_total, alarm_isolations = false_alarm_lines(a.work)
    detection, per_thruster, summary = detection_lines(a.work)
    by_kind, per_fault = success_lines(a.work)
    off = summary["off_start"][0] + summary["off_mid"][0]
    stuck = summary["stuck_10"][0] + summary["stuck_60"][0] + summary["stuck_for_good"][0]
    correct = sum(s[1] for s in summary.values())
    detected = sum(s[2] for s in summary.values())

    out = [
        "# Thruster fault detection and isolation",
        "",
        "Made by `tools/make_fdir` (every command in its work folder's commands.txt), "
        f"{made_at(seconds=60.0 * float(a.minutes), threads=a.threads)}. The method and its settings: "
        "docs/robustness.md, \"Thruster fault detection and isolation\".",
        "",
        f"- False alarms: {alarm_isolations} isolations in {alarm_total} episodes without a thruster failure.",
        f"- Failed off: median detection {quantile(off, 0.5):.0f} s after the first commanded firing "
        f"({len(off)} detected faults)." if off else "- Failed off: nothing detected.",
        f"- Stuck on: median detection {quantile(stuck, 0.5):.0f} s after the onset ({len(stuck)} detected faults)."
        if stuck else "- Stuck on: nothing detected.",
        f"- Correct isolation (thruster and mode): {correct} of {detected} detected faults ({percent(correct, detected)}).",
        "",
        "## False alarms",
        "",
        f"No thruster fails in these episodes, so every isolation is a false one. Nominal: 500 episodes per "
        f"method at 10/30/50/70/90 %; the other cases {a.false_alarm_episodes} per fill at 10/50/90 % "
        "(5/95 % for the fills outside training); the navigation scales multiply every noise and bias of "
        "configs/faults/robustness/navigation_noise.yaml.",
        "",
        *alarms,
        "",
        "## Detection and isolation of every single thruster fault",
        "",
        f"Each of the 12 thrusters, {a.episodes} episodes per fill at 10/50/90 % for MPC-only and the residual "
        "SAC-MPC (both pooled here). A failed-off thruster's delays count from its first commanded firing of at "
        "least 0.1 s after the failure; a fault never so commanded stays latent (nothing to see) and is "
        "counted apart; missed: commanded so, but not detected by the episode's end. A stuck-on thruster's "
        "delays count from its onset. Correct isolation: the failed "
        "thruster and its mode, of the detected faults.",
        "",
        *detection,
        "",
        "Correct isolations per thruster (correct / detected):",
        "",
        *per_thruster,
        "",
        "## Success with the reallocation alone",
        "",
        "The isolated thruster's valve shut and the allocation flying the healthy eleven (the closest reachable "
        "wrench); no new guidance. Outcome classes (docs/physics.md 5b): docked, safe abort (not docked, no "
        "constraint violated, ending at a passively safe state), unsafe (everything else). The baseline of the "
        "recovery guidance.",
        "",
        *by_kind,
        "",
        "Per fault:",
        "",
        *per_fault,
        "",
    ]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(out))
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
