#!/usr/bin/python3
"""results/mpc_fuel.md and the trade-off figure from the runs of tools/make_mpc_fuel.

    tools/mpc_fuel_table.py [--seconds S --threads N] WORK TABLE FIGURE_STEM SPEED...

WORK holds one `sloshdock dock` output folder per run (quadratic, l1, l1_two_body and
l1_transfer_speed_<SPEED>); the table goes to TABLE, the figure to FIGURE_STEM.{png,svg}.
--seconds and --threads, the wall time and threads of those runs, go into the line naming the
run (revision, machine, wall time; tools/run_provenance.py).
"""
import math
import os
import statistics
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outcome_classes import classes_text, faults_text, outcome_columns  # noqa: E402
from results_tables import episode_rows as episodes  # noqa: E402
from run_provenance import made_at  # noqa: E402


def fail(message):
    print(f"mpc_fuel_table: error: {message}", file=sys.stderr)
    sys.exit(2)


def mean_std(values, digits):
    if not values:
        return "-"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.mean(values):.{digits}f} +- {sd:.{digits}f}"


def summarise(rows):
    """Per-group figures of docs/physics.md 5 and 5a (means over the docked episodes)."""
    ok = [r for r in rows if r["success"] == "1"]
    with_floor = [r for r in ok if r["fuel_floor_N_s"] not in ("", "nan")]

    def column(name, group=ok):
        return [float(r[name]) for r in group]

    effort, floor = column("control_effort_N_s", with_floor), column("fuel_floor_N_s", with_floor)
    failures = {}
    for r in rows:
        if r["success"] != "1":
            failures[r["outcome"]] = failures.get(r["outcome"], 0) + 1
    return {
        "episodes": len(rows),
        "success": len(ok) / len(rows),
        "precise": sum(r["docked_precisely"] == "1" for r in rows) / len(rows),
        "violated": sum(r["violated"] == "1" for r in rows),
        "effort": column("control_effort_N_s"),
        "floor": floor,
        "over_floor": column("effort_over_floor", with_floor),
        "mean_over_mean": statistics.mean(effort) / statistics.mean(floor) if floor else math.nan,
        "time": column("time_to_dock_s"),
        "slosh": column("slosh_force_rms_N"),
        "qp_ms": column("mean_qp_ms", rows),
        "qp_iterations": column("mean_qp_iterations", rows),
        "failures": ", ".join(f"{k} {v}" for k, v in sorted(failures.items())) or "none",
        "outcome_columns": outcome_columns(rows),
    }


def row(label, fill, s):
    shares, passive_share, detected, isolated = s["outcome_columns"]
    return (f"| {label} | {fill} | {100 * s['success']:.1f} % | {100 * s['precise']:.1f} % | "
            f"{s['violated']} | {mean_std(s['effort'], 1)} | {mean_std(s['floor'], 1)} | "
            f"{mean_std(s['over_floor'], 2)} | {s['mean_over_mean']:.2f} | {mean_std(s['time'], 0)} | "
            f"{mean_std(s['slosh'], 3)} | {statistics.median(s['qp_ms']):.2f} | "
            f"{statistics.mean(s['qp_iterations']):.1f} | {classes_text(shares)} | "
            f"{'-' if passive_share is None else f'{passive_share[0]:.3f}'} | {faults_text(detected, isolated)} | "
            f"{s['failures']} |")


def main():
    argv, seconds, threads = sys.argv[1:], None, None
    while argv[:1] in (["--seconds"], ["--threads"]) and len(argv) > 1:
        if argv[0] == "--seconds":
            seconds = float(argv[1])
        else:
            threads = int(argv[1])
        argv = argv[2:]
    if len(argv) < 4:
        fail("usage: mpc_fuel_table.py [--seconds S --threads N] WORK TABLE FIGURE_STEM SPEED...")
    work, table_path, stem, speeds = Path(argv[0]), Path(argv[1]), argv[2], argv[3:]
    runs = {name: episodes(work / name) for name in ("quadratic", "l1", "l1_two_body")}
    fills = sorted({r["fill"] for r in runs["l1"]}, key=float)
    header = ("| planner | fill | success | docked precisely | episodes with a violation | "
              "effort (N s) | fuel floor (N s) | effort / floor | mean effort / mean floor | "
              "time to dock (s) | slosh force RMS last 100 s (N) | median re-plan QP (ms) | "
              "QP iterations per solve | docked / safe abort / unsafe (%) | passive-safe share | "
              "faults detected / isolated | failures |\n" + "|---" * 17 + "|")
    lines = ["# MPC-only: quadratic input cost against the fuel-optimal guidance (l1)", "",
             f"Made by `tools/make_mpc_fuel` {made_at(seconds, threads)}: `sloshdock dock` on "
             "configs/mpc_docking.yaml (its slosh model: the CFD-calibrated pendulum, `builtin:cfd`), "
             "100 episodes per fill, seeds 5000-5099 at every fill, the "
             "same start states for every planner. quadratic = `mpc.input_cost: quadratic` (the "
             "paper's eq. 5 planner, the default before the fuel-optimal guidance); l1 = the default, a 1-norm "
             "transfer to the approach gate and the quadratic final approach (docs/mpc.md); "
             "l1, two-body = the same with `orbit.model: two_body` as the truth model. Means +- "
             "sample std over the docked episodes; success = contact inside the capture envelope, "
             "docked precisely = inside the precision envelope as well (docs/physics.md 5); fuel floor "
             "= the least translational impulse for the episode's start and flight time "
             "(docs/physics.md 5a), effort / floor its per-episode ratio. QP times are the episodes' "
             "mean wall time per solve, median over the episodes, measured with two episodes "
             "running at once.", "", header]
    for label, name in (("quadratic", "quadratic"), ("l1", "l1"), ("l1, two-body", "l1_two_body")):
        for fill in fills:
            group = [r for r in runs[name] if r["fill"] == fill]
            lines.append(row(label, f"{100 * float(fill):.0f} %", summarise(group)))
        lines.append(row(label, "all", summarise(runs[name])))

    # The trade-off: effort and effort / floor against time to dock, one point per transfer speed.
    lines += ["", "## Time against fuel: the transfer speed (50 % fill, 30 episodes each)", "",
              "| mpc.transfer_speed (m/s) | success | docked precisely | time to dock (s) | "
              "effort (N s) | fuel floor (N s) | effort / floor |", "|---|---|---|---|---|---|---|"]
    points = []
    for speed in speeds:
        s = summarise(episodes(work / f"l1_transfer_speed_{speed}"))
        lines.append(f"| {speed} | {100 * s['success']:.1f} % | {100 * s['precise']:.1f} % | "
                     f"{mean_std(s['time'], 0)} | {mean_std(s['effort'], 1)} | "
                     f"{mean_std(s['floor'], 1)} | {mean_std(s['over_floor'], 2)} |")
        points.append((float(speed), statistics.mean(s["time"]), statistics.mean(s["effort"]),
                       statistics.mean(s["floor"])))
    quad = summarise([r for r in runs["quadratic"] if float(r["fill"]) == 0.5])
    lines += ["", f"Quadratic planner at 50 % fill for comparison: {mean_std(quad['time'], 0)} s, "
              f"{mean_std(quad['effort'], 1)} N s. Figure: `results/{Path(stem).name}.png`.", ""]
    tmp = table_path.with_suffix(".md.tmp")
    tmp.write_text("\n".join(lines))
    os.replace(tmp, table_path)

    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot([p[1] for p in points], [p[2] for p in points], "o-", label="l1 guidance: effort")
    ax.plot([p[1] for p in points], [p[3] for p in points], "s--", label="fuel floor in the same time")
    for speed, time, effort, _ in points:
        ax.annotate(f"{speed:g} m/s", (time, effort), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.plot([statistics.mean(quad["time"])], [statistics.mean(quad["effort"])], "x", color="black",
            markersize=9, label="quadratic planner")
    ax.set(xlabel="mean time to dock (s)", ylabel="mean control effort (N s)",
           title="MPC-only at 50 % fill: time against fuel (transfer speed)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    for ext in ("png", "svg"):
        tmp = f"{stem}.tmp.{ext}"
        fig.savefig(tmp, format=ext, dpi=120, bbox_inches="tight")
        os.replace(tmp, f"{stem}.{ext}")


if __name__ == "__main__":
    main()
