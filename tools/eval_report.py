#!/usr/bin/python3
"""Figures and the self-contained HTML report of a `sloshdock eval` folder.

    /usr/bin/python3 tools/eval_report.py EVAL_DIR MODELS_DIR OUT.html [--cfd-snapshots DIR]

EVAL_DIR holds eval's summary.json, table.md and timing.json, and (newer folders) histories/:
index.json and one time-history CSV per method; MODELS_DIR the shipped models (their
progress.csv give the training curves). Writes into EVAL_DIR/figures/ (PNG and SVG):
  success_effort_vs_fill  docking: success and precise-docking ratios, mean control effort and
                          mean effort / fuel floor against the fill, one line per method
                          (effort over successful episodes only);
  training_curves         validation success and validation return against environment steps
                          of every shipped model of the task;
  sample_efficiency       docking: the same for SAC next to SAC-MPC and PPO next to PPO-MPC
                          (the paper's Figs. 4-5), PPO's guided pre-training steps included;
  trajectories            docking: every history's docking-port path in the three RSW planes with
                          the admissible zone, the keep-out sphere and the approach corridor, and
                          the last metres before the target port to scale;
  history_<method>        docking: port distance, attitude error, slosh force and torque and the
                          thruster raster of the method's history;
  push_recovery_<method>  planar lab: position and rotation error with the pushes, and the
                          thruster raster (the paper's Figs. 6-7);
and OUT.html: the tables of table.md, the figures inlined as PNG data, and the run's metadata
(git revision, machine, wall time, seeds). Without histories/ the history figures are left out.
The section "Liquid in the tank (OpenFOAM replay)" shows the snapshot PNGs of DIR (default
<repo>/results/cfd/snapshots) when DIR/index.json exists:
  {"snapshots": [{"file": "mpc_fill50.png", "caption": "..."}, ...], "command": "..."}
(files relative to DIR; made with tools/cfd_figures.py snapshots); no index.json, no section.
Exit status 2 with one line on bad input.
"""
import base64
import csv
import html
import json
import math
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, PathPatch, Rectangle  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402
from matplotlib.ticker import LogLocator  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_tables import guided_pretrain_steps  # noqa: E402

LABELS = {"mpc": "MPC-only", "ppo": "PPO", "sac": "SAC", "ppo_mpc": "PPO-MPC",
          "sac_mpc": "SAC-MPC", "residual_sac_mpc": "residual SAC-MPC (ours)"}
# One colour, marker and line style per method in every figure (lines at the same value stay
# visible: markers differ in size and shape).
STYLES = {"mpc": ("black", "o", "-", 9), "ppo": ("tab:blue", "s", "--", 8),
          "sac": ("tab:orange", "^", "--", 7), "ppo_mpc": ("tab:green", "D", "-.", 6),
          "sac_mpc": ("tab:red", "v", "-.", 5), "residual_sac_mpc": ("tab:purple", "*", "-", 10)}


def style(name):
    color, marker, line, size = STYLES.get(name, ("gray", "x", ":", 6))
    return {"color": color, "marker": marker, "linestyle": line, "markersize": size,
            "label": LABELS.get(name, name)}


def fail(message):
    print(f"eval_report: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        fail(f"cannot read {path}: {error}")


def save(fig, folder, name):
    folder.mkdir(parents=True, exist_ok=True)
    paths = {}
    for ext in ("png", "svg"):
        path = folder / f"{name}.{ext}"
        tmp = folder / f".{name}.{ext}.tmp"
        fig.savefig(tmp, format=ext, dpi=120, bbox_inches="tight")
        os.replace(tmp, path)
        paths[ext] = path
    plt.close(fig)
    return paths


def success_effort_figure(summary, folder):
    fig, (ax_success, ax_effort, ax_floor) = plt.subplots(1, 3, figsize=(15, 4))
    names = [n for n in LABELS if n in summary["methods"]] + \
        [n for n in summary["methods"] if n not in LABELS]

    def number(value):
        return value if isinstance(value, (int, float)) and math.isfinite(value) else float("nan")

    for name in names:
        entry = summary["methods"][name]
        fills = [100 * f["fill"] for f in entry["by_fill"]]
        success = [100 * f["success_ratio"] for f in entry["by_fill"]]
        precise = [100 * number(f.get("precise_docking_ratio")) for f in entry["by_fill"]]
        effort = [number(f["control_effort_N_s"][0]) for f in entry["by_fill"]]
        over_floor = [number((f.get("effort_over_floor") or [None])[0]) for f in entry["by_fill"]]
        line = ax_success.plot(fills, success, **style(name))[0]
        ax_success.plot(fills, precise, **{**style(name), "linestyle": "--", "label": None,
                                          "color": line.get_color()})
        ax_effort.plot(fills, effort, **style(name))
        ax_floor.plot(fills, over_floor, **style(name))
    ax_success.set(xlabel="fill (%)", ylabel="ratio (%)", ylim=(-5, 105),
                   title="Docked (capture envelope, solid)\nand docked precisely (dashed)")
    ax_effort.set(xlabel="fill (%)", ylabel="mean control effort (N s)",
                  title="Control effort (successful episodes)")
    ax_floor.axhline(1.0, color="0.5", linewidth=0.8)
    ax_floor.set(xlabel="fill (%)", ylabel="mean effort / fuel floor",
                 title="Effort over the episode's fuel floor\n(docs/physics.md 5a; 1 = the physics' least)")
    for ax in (ax_success, ax_effort, ax_floor):
        ax.grid(alpha=0.3)
    ax_success.legend(fontsize=8)
    return save(fig, folder, "success_effort_vs_fill")


def training_figure(models, task, folder):
    fig, (ax_success, ax_return) = plt.subplots(1, 2, figsize=(11, 4))
    drawn = 0
    task_models = Path(models) / task
    others = sorted(p.name for p in task_models.iterdir() if p.name not in LABELS) \
        if task_models.is_dir() else []
    for name in list(LABELS) + others:
        progress = task_models / name / "progress.csv"
        if not progress.exists():
            continue
        steps, success, returns = [], [], []
        with open(progress, newline="") as f:
            for row in csv.DictReader(f):
                if row.get("validation_success_ratio") not in ("", None):
                    steps.append(float(row["steps"]))
                    success.append(100 * float(row["validation_success_ratio"]))
                    returns.append(float(row["validation_return_mean"]))
        if steps:
            ax_success.plot(steps, success, **{**style(name), "markersize": 4})
            ax_return.plot(steps, returns, **{**style(name), "markersize": 4})
            drawn += 1
    ax_success.set(xscale="log", xlabel="environment steps", ylabel="validation success (%)",
                   ylim=(-5, 105), title="Training: validation success")
    ax_return.set(xscale="log", xlabel="environment steps", ylabel="validation return",
                  title="Training: validation return (symmetric log)")
    # Returns span -1e5 .. +1e5: linear within +-100, decades beyond (no crowded ticks at 0).
    ax_return.set_yscale("symlog", linthresh=100)
    for ax in (ax_success, ax_return):
        ax.grid(alpha=0.3)
    if drawn:
        ax_success.legend(fontsize=8)
    return save(fig, folder, "training_curves")


def validation_curve(model_folder):
    """(environment steps, success %, return) of a run's validations; PPO's guided pre-training
    steps are added, so that every method is placed by the environment steps it used."""
    progress = model_folder / "progress.csv"
    steps, success, returns = [], [], []
    if not progress.exists():
        return steps, success, returns
    offset = guided_pretrain_steps(model_folder)
    with open(progress, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("validation_success_ratio") not in ("", None):
                steps.append(float(row["steps"]) + offset)
                success.append(100 * float(row["validation_success_ratio"]))
                returns.append(float(row["validation_return_mean"]))
    return steps, success, returns


def sample_efficiency_figure(models, folder):
    """The paper's Figs. 4-5 for the docking models: validation success and return against the
    environment steps, SAC next to SAC-MPC (top) and PPO next to PPO-MPC (bottom)."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for row, pair in enumerate((("sac", "sac_mpc"), ("ppo", "ppo_mpc"))):
        ax_success, ax_return = axes[row]
        for name in pair:
            steps, success, returns = validation_curve(Path(models) / "docking" / name)
            if steps:
                ax_success.plot(steps, success, **{**style(name), "markersize": 4})
                ax_return.plot(steps, returns, **{**style(name), "markersize": 4})
        title = " vs ".join(LABELS[n] for n in pair)
        ax_success.set(xscale="log", xlabel="environment steps (incl. guided ones)",
                       ylabel="validation success (%)", ylim=(-5, 105), title=f"{title}: validation success")
        ax_return.set(xscale="log", xlabel="environment steps (incl. guided ones)", ylabel="validation return",
                      title=f"{title}: validation return (symmetric log)")
        ax_return.set_yscale("symlog", linthresh=100)
        for ax in (ax_success, ax_return):
            ax.grid(alpha=0.3)
            if ax.get_lines():
                ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, Path(folder), "sample_efficiency")


# Columns every history CSV of a task must have (besides thruster_1, thruster_2, ...).
HISTORY_COLUMNS = {
    "docking": ("time", "x_rsw", "y_rsw", "z_rsw", "qx", "qy", "qz", "q4", "fs_x", "fs_y", "fs_z",
                "taus_x", "taus_y", "taus_z", "position_error", "attitude_error_deg"),
    "planar_lab": ("time", "position_error", "rotation_error_deg", "push")}
# The chaser's docking port: on body +x, 1.0 m from the dry centre of mass (docs/physics.md 5).
PORT_OFFSET_BODY_M = 1.0
# Half-size of the near-port panels of the trajectory figure [m].
NEAR_PORT_M = 15.0
# Planar lab "stable" thresholds drawn on the push-recovery errors (docs/physics.md 6).
STABLE_POSITION_M = 0.05
STABLE_ROTATION_DEG = 5.0
# RSW axis names by index (x = R radial, y = S along-track, z = W cross-track).
RSW_AXES = ("R, radial (m)", "S, along-track (m)", "W, cross-track (m)")


def read_columns(path):
    """A numeric CSV with a header as {column: float array}; fail() on anything else."""
    try:
        with open(path, newline="") as f:
            rows = [row for row in csv.reader(f) if row]
    except (OSError, csv.Error) as error:
        fail(f"cannot read {path}: {error}")
    if len(rows) < 2:
        fail(f"{path} has no data rows")
    try:
        data = np.array(rows[1:], dtype=float)
    except ValueError:
        fail(f"{path} is not a table of numbers with one value per column")
    if data.ndim != 2 or data.shape[1] != len(rows[0]):
        fail(f"{path} has rows of another length than its header")
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def thruster_columns(columns):
    """thruster_1 ... thruster_n in thruster order."""
    names = [n for n in columns if re.fullmatch(r"thruster_\d+", n)]
    return sorted(names, key=lambda n: int(n.split("_")[1]))


def read_histories(eval_dir, task):
    """The episodes of EVAL_DIR/histories/index.json, each with its CSV's "columns"; [] when an
    older eval folder has no histories."""
    folder = eval_dir / "histories"
    if not (folder / "index.json").exists():
        return []
    index = read_json(folder / "index.json")
    episodes = index.get("episodes") if isinstance(index, dict) else None
    if not isinstance(episodes, list):
        fail(f"{folder / 'index.json'} has no list of episodes")
    histories = []
    for entry in episodes:
        if not isinstance(entry, dict) or not {"method", "file"} <= entry.keys():
            fail(f"{folder / 'index.json'}: an episode without method and file: {entry}")
        columns = read_columns(folder / entry["file"])
        missing = [c for c in HISTORY_COLUMNS[task] if c not in columns]
        if not thruster_columns(columns):
            missing.append("thruster_1...")
        if missing:
            fail(f"{folder / entry['file']} has no column {', '.join(missing)}")
        histories.append({**entry, "columns": columns})
    return histories


def episode_title(episode):
    """The title of an index.json entry, e.g. MPC-only: fill 50 %, seed 5000, docked."""
    parts = []
    if isinstance(episode.get("fill"), (int, float)):
        parts.append(f"fill {100 * episode['fill']:.0f} %")
    if episode.get("seed") is not None:
        parts.append(f"seed {episode['seed']}")
    if episode.get("outcome"):
        parts.append(str(episode["outcome"]).replace("_", " "))
    label = LABELS.get(episode["method"], episode["method"])
    return label + (": " + ", ".join(parts) if parts else "")


def port_path_rsw(columns):
    """The chaser docking port's path in RSW [m], 3 x n: centre of mass plus the body-to-RSW
    rotation of the scalar-last quaternion (qx, qy, qz, q4) applied to the port offset."""
    qx, qy, qz, qw = (columns[n] for n in ("qx", "qy", "qz", "q4"))
    body_x_rsw = np.stack([1 - 2 * (qy**2 + qz**2), 2 * (qx * qy + qw * qz), 2 * (qx * qz - qw * qy)])
    centre = np.stack([columns["x_rsw"], columns["y_rsw"], columns["z_rsw"]])
    return centre + PORT_OFFSET_BODY_M * body_x_rsw


def draw_scenario(ax, scenario, h, v):
    """Zone rectangle, keep-out sphere cut, corridor cone (in planes containing S) and the target
    port in the plane of RSW axes h (horizontal) and v (vertical)."""
    lo, hi = scenario["zone_min"], scenario["zone_max"]
    port, radius = scenario["target_port"], scenario["keep_out_radius"]
    zone = Rectangle((lo[h], lo[v]), hi[h] - lo[h], hi[v] - lo[v], fill=False, edgecolor="0.35",
                     linestyle="--", linewidth=1.2, zorder=1)
    ax.add_patch(zone)
    ax.add_patch(Circle((0, 0), radius, facecolor="#f4b6b6", edgecolor="firebrick", alpha=0.6, zorder=1))
    if h == 1:
        # The cone about -S with apex at the port, out to the zone's far S edge.
        length = port[1] - lo[1]
        half = length * math.tan(math.radians(scenario["corridor_half_angle_deg"]))
        cone = MplPath([(port[1], port[v]), (lo[1], port[v] + half), (lo[1], port[v] - half),
                        (port[1], port[v])], closed=True)
        inside = cone.clip_to_bbox(Bbox([[lo[h], lo[v]], [hi[h], hi[v]]]))
        ax.add_patch(PathPatch(inside, facecolor="#b9e4b9", edgecolor="forestgreen", alpha=0.6, zorder=1))
    ax.plot(port[h], port[v], marker="+", color="black", markersize=16, markeredgewidth=1.6,
            linestyle="none", zorder=6)


def draw_paths(ax, paths, h, v):
    """Every (episode, port path) with a hollow circle at the start and the method's marker at
    the last finite point."""
    for episode, path in paths:
        st = style(episode["method"])
        finite = np.flatnonzero(np.isfinite(path).all(axis=0))
        if not finite.size:
            continue
        first, last = finite[0], finite[-1]
        ax.plot(path[h], path[v], color=st["color"], linestyle=st["linestyle"], linewidth=1.4, zorder=3)
        ax.plot(path[h][first], path[v][first], marker="o", markersize=7, markerfacecolor="white",
                markeredgecolor=st["color"], linestyle="none", zorder=4)
        ax.plot(path[h][last], path[v][last], marker=st["marker"], markersize=st["markersize"],
                color=st["color"], markeredgecolor="black", linestyle="none", zorder=4)


def trajectory_legend(ax, histories):
    """The legend of the trajectory figure in its own (empty) panel."""
    handles = []
    for episode in histories:
        st = style(episode["method"])
        handles.append(Line2D([], [], color=st["color"], linestyle=st["linestyle"], marker=st["marker"],
                              markeredgecolor="black", label=episode_title(episode)))
    handles += [Line2D([], [], marker="o", markerfacecolor="white", markeredgecolor="0.3",
                       linestyle="none", label="start"),
                Line2D([], [], marker="+", color="black", markersize=12, markeredgewidth=1.6,
                       linestyle="none", label="target port"),
                Rectangle((0, 0), 1, 1, fill=False, edgecolor="0.35", linestyle="--",
                          label="admissible zone"),
                Rectangle((0, 0), 1, 1, facecolor="#f4b6b6", edgecolor="firebrick", alpha=0.6,
                          label="keep-out sphere (cut through the target)"),
                Rectangle((0, 0), 1, 1, facecolor="#b9e4b9", edgecolor="forestgreen", alpha=0.6,
                          label="approach corridor (cone about -S)")]
    ax.axis("off")
    ax.legend(handles=handles, loc="center", fontsize=9, frameon=False,
              title="docking-port path (end marker per method)", title_fontsize=9)


def trajectory_figure(histories, scenario, folder):
    """Docking-port paths in the S-R, S-W and R-W planes (left) and near the port (right)."""
    paths = [(episode, port_path_rsw(episode["columns"])) for episode in histories]
    lo, hi = scenario["zone_min"], scenario["zone_max"]
    port = scenario["target_port"]
    fig = plt.figure(figsize=(13, 11))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.6, 1), height_ratios=(1.2, 0.9, 0.8),
                            hspace=0.45, wspace=0.22)
    panels = [(grid[0, 0], 1, 0, "S-R plane (orbit plane), to scale", True),
              (grid[1, 0], 1, 2, "S-W plane, W stretched", False),
              (grid[2, 0], 0, 2, "R-W plane, W stretched", False),
              (grid[0, 1], 1, 0, f"S-R plane, last {NEAR_PORT_M:.0f} m to the port", True),
              (grid[1, 1], 1, 2, f"S-W plane, last {NEAR_PORT_M:.0f} m to the port", True)]
    for index, (cell, h, v, title, equal) in enumerate(panels):
        ax = fig.add_subplot(cell)
        draw_scenario(ax, scenario, h, v)
        draw_paths(ax, paths, h, v)
        if index < 3:
            margin_h, margin_v = 0.04 * (hi[h] - lo[h]), 0.08 * (hi[v] - lo[v])
            ax.set_xlim(lo[h] - margin_h, hi[h] + margin_h)
            ax.set_ylim(lo[v] - margin_v, hi[v] + margin_v)
        else:
            ax.set_xlim(port[1] - NEAR_PORT_M - 1, port[1] + 3)
            ax.set_ylim(port[v] - 0.5 * NEAR_PORT_M, port[v] + 0.5 * NEAR_PORT_M)
        if equal:
            # The near-port panels widen their limits to fill the cell rather than shrink.
            ax.set_aspect("equal", adjustable="box" if index < 3 else "datalim")
        ax.set(xlabel=RSW_AXES[h], ylabel=RSW_AXES[v], title=title)
        ax.grid(alpha=0.3)
    trajectory_legend(fig.add_subplot(grid[2, 1]), histories)
    fig.suptitle("Docking trajectories (approach along +S from behind the target)", y=0.93)
    return save(fig, folder, "trajectories")


def thruster_raster(ax, time, columns):
    """A tick for every control step in which a thruster fired, one row per thruster (ticks keep
    at least a pixel, so short pulses in a long episode stay visible)."""
    names = thruster_columns(columns)
    fired = [time[np.asarray(columns[n]) > 0] for n in names]
    ax.eventplot(fired, lineoffsets=range(1, len(names) + 1), linelengths=0.8, linewidths=0.8,
                 colors="black")
    ax.set_ylim(len(names) + 0.5, 0.5)
    step = float(np.median(np.diff(time))) if len(time) > 1 else 1.0
    ax.set_xlim(time[0] - step, time[-1])
    ax.set_yticks(range(1, len(names) + 1))
    ax.tick_params(axis="y", labelsize=7)
    # Faint lines between the thruster rows.
    ax.set_yticks(np.arange(1.5, len(names)), minor=True)
    ax.tick_params(axis="y", which="minor", length=0)
    ax.grid(axis="y", which="minor", color="0.85", linewidth=0.5)
    ax.set(ylabel="thruster fired", xlabel="time (s)")


def log_scale_if_wide(ax, values):
    """A log axis labelled at every decade when the positive values span more than one decade."""
    positive = values[np.isfinite(values) & (values > 0)]
    if positive.size and positive.max() > 10 * positive.min():
        ax.set_yscale("log")
        ax.yaxis.set_major_locator(LogLocator(base=10, numticks=12))


def history_figure(episode, folder, name):
    """Docking: port distance (log when it spans decades), attitude error, slosh force and
    torque and the thrusters over time."""
    columns, st = episode["columns"], style(episode["method"])
    time = columns["time"]
    fig, axes = plt.subplots(5, 1, sharex=True, figsize=(10, 10),
                             gridspec_kw={"height_ratios": (1, 1, 1, 1, 1.4)})
    force = np.linalg.norm(np.stack([columns[f"fs_{a}"] for a in "xyz"]), axis=0)
    torque = np.linalg.norm(np.stack([columns[f"taus_{a}"] for a in "xyz"]), axis=0)
    series = [(columns["position_error"], "port distance\nto target port (m)"),
              (columns["attitude_error_deg"], "attitude error\n(deg)"),
              (force, "slosh force on\nthe hub |F| (N)"),
              (torque, "slosh torque on\nthe hub |T| (N m)")]
    for ax, (values, label) in zip(axes, series):
        ax.plot(time, values, color=st["color"], linewidth=1.2)
        ax.set(ylabel=label)
        ax.grid(alpha=0.3)
    log_scale_if_wide(axes[0], columns["position_error"])
    thruster_raster(axes[-1], time, columns)
    axes[0].set_title(episode_title(episode))
    fig.align_ylabels(axes)
    return save(fig, folder, name)


def push_recovery_figure(episode, folder, name):
    """Planar lab: position and rotation error with the push instants, and the thrusters."""
    columns, st = episode["columns"], style(episode["method"])
    time = columns["time"]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(10, 7),
                             gridspec_kw={"height_ratios": (1, 1, 1)})
    series = [(columns["position_error"], "position error (m)", STABLE_POSITION_M, "m"),
              (columns["rotation_error_deg"], "rotation error (deg)", STABLE_ROTATION_DEG, "deg")]
    for ax, (values, label, stable, unit) in zip(axes, series):
        ax.plot(time, values, color=st["color"], linewidth=1.2, label=st["label"])
        ax.axhline(stable, color="0.4", linestyle=":", linewidth=1, label=f"stable below {stable:g} {unit}")
        ax.set(ylabel=label)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    for ax in axes:
        for t in time[columns["push"] > 0.5]:
            ax.axvline(t, color="0.35", linestyle="--", linewidth=1, zorder=0)
    axes[0].plot([], [], color="0.35", linestyle="--", linewidth=1, label="push")
    axes[0].legend(fontsize=8, loc="upper right")
    thruster_raster(axes[-1], time, columns)
    axes[0].set_title(episode_title(episode) + " (pose relative to the hold point)")
    fig.align_ylabels(axes)
    return save(fig, folder, name)


def figure_name(prefix, method, used):
    """prefix_method, made safe for a file name and unique among the figures of this report."""
    name = f"{prefix}_{re.sub(r'[^A-Za-z0-9_.-]', '_', method)}"
    candidate, n = name, 2
    while candidate in used:
        candidate, n = f"{name}_{n}", n + 1
    used.add(candidate)
    return candidate


def history_figures(task, histories, folder):
    """The per-method figures of the histories as (caption, paths)."""
    made, used = [], set()
    for episode in histories:
        if task == "docking":
            caption = (f"{episode_title(episode)}: distance of the chaser's docking port to the target "
                       "port, attitude error, slosh force and torque on the hub, and the thrusters' "
                       "firing (a tick per control step with the thruster on)")
            name = figure_name("history", episode["method"], used)
            made.append((caption, history_figure(episode, folder, name)))
        else:
            caption = (f"{episode_title(episode)}: position and rotation error relative to the hold "
                       "point with the pushes (dashed lines), and the thrusters' firing (a tick per "
                       "control step with the thruster on)")
            name = figure_name("push_recovery", episode["method"], used)
            made.append((caption, push_recovery_figure(episode, folder, name)))
    return made


def cell_html(text):
    """One table cell: escaped, "a +- b" with a plus-minus sign, and "30 %" and every bracket
    (an interval, the paper's value) kept on one line."""
    cell = html.escape(text.strip()).replace(" +- ", "\u00a0\u00b1\u00a0").replace(" %", "\u00a0%")
    return re.sub(r"\(([^()]*)\)", r'<span class="nowrap">(\1)</span>', cell)


def markdown_to_html(text):
    """Headings, paragraphs and pipe tables of table.md as HTML."""
    out, table = [], []

    def flush_table():
        if not table:
            return
        rows = [r for r in table if not set(r.replace("|", "").strip()) <= {"-"}]
        cells = [[cell_html(c) for c in r.strip().strip("|").split("|")] for r in rows]
        out.append('<div class="table-wrap"><table><thead><tr>' + "".join(f"<th>{c}</th>" for c in cells[0]) +
                   "</tr></thead><tbody>" +
                   "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in cells[1:]) +
                   "</tbody></table></div>")
        table.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            table.append(line)
            continue
        flush_table()
        if line.startswith("## "):
            out.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("# "):
            out.append(f"<h2>{html.escape(line[2:])}</h2>")
        elif line.strip():
            out.append(f"<p>{html.escape(line)}</p>")
    flush_table()
    return "\n".join(out)


def git_revision(folder):
    try:
        return subprocess.run(["git", "-C", str(folder), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


TITLES = {"docking": "sloshdock report: docking", "planar_lab": "sloshdock report: planar lab stabilisation"}
SCENARIO_VECTORS = ("target_port", "zone_min", "zone_max")
SCENARIO_NUMBERS = ("keep_out_radius", "corridor_half_angle_deg")


def read_scenario(summary, path):
    """summary.json's docking scenario (RSW frame, metres), checked field by field."""
    scenario = summary.get("scenario")
    if not isinstance(scenario, dict):
        fail(f"{path} has histories but no scenario object (target_port, zone_min, ...)")
    for key in SCENARIO_VECTORS + SCENARIO_NUMBERS:
        value = scenario.get(key)
        vector = isinstance(value, list) and len(value) == 3 and \
            all(isinstance(x, (int, float)) for x in value)
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not (vector if key in SCENARIO_VECTORS else number):
            fail(f"{path}: scenario.{key} = {json.dumps(value)} is not "
                 f"{'a list of 3 numbers' if key in SCENARIO_VECTORS else 'a number'}")
    return scenario


def make_figures(task, summary, histories, eval_dir, models):
    """The report's figures as sections: [(heading, [(caption, paths)])]."""
    folder = eval_dir / "figures"
    overview = []
    if task == "docking":
        overview.append(("Success and precise-docking ratios, control effort and effort over the "
                         "fuel floor against the fill",
                         success_effort_figure(summary, folder)))
    kind = "docking" if task == "docking" else "planar lab"
    overview.append((f"Training curves of the shipped {kind} models", training_figure(models, task, folder)))
    if task == "docking":
        overview.append(("Sample efficiency (the paper's Figs. 4-5): validation success and return against "
                         "environment steps, SAC next to SAC-MPC and PPO next to PPO-MPC (PPO-MPC's guided "
                         "pre-training steps included)", sample_efficiency_figure(models, folder)))
    sections = [("Figures", overview)]
    if histories:
        episodes = []
        if task == "docking":
            scenario = read_scenario(summary, eval_dir / "summary.json")
            episodes.append(("Docking trajectories, one episode per method: path of the chaser's docking "
                             "port in the three RSW planes with the admissible zone, the keep-out sphere "
                             "(cut through the target) and the approach corridor; right: the last "
                             f"{NEAR_PORT_M:.0f} m before the target port, to scale",
                             trajectory_figure(histories, scenario, folder)))
        episodes.extend(history_figures(task, histories, folder))
        sections.append(("Episode histories", episodes))
    return sections


def figure_html(caption, paths):
    data = base64.b64encode(paths["png"].read_bytes()).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


CFD_HEADING = "Liquid in the tank (OpenFOAM replay)"
# The snapshots shown when --cfd-snapshots is not given: <repo root>/results/cfd/snapshots.
DEFAULT_CFD_SNAPSHOTS = Path(os.path.abspath(__file__)).parent.parent / "results" / "cfd" / "snapshots"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def cfd_snapshots_html(folder):
    """The OpenFOAM snapshot section from folder/index.json; "" when there is no index.json (or
    it lists no snapshot)."""
    index_path = folder / "index.json"
    if not index_path.is_file():
        return ""
    index = read_json(index_path)
    snapshots = index.get("snapshots") if isinstance(index, dict) else None
    if not isinstance(snapshots, list):
        fail(f"{index_path} has no list of snapshots")
    command = index.get("command")
    if command is not None and not isinstance(command, str):
        fail(f"{index_path}: command is not a string")
    made = []
    for entry in snapshots:
        if not isinstance(entry, dict) or not isinstance(entry.get("file"), str) or not entry["file"]:
            fail(f"{index_path}: a snapshot without a file name: {json.dumps(entry)}")
        caption = entry.get("caption", "")
        if not isinstance(caption, str):
            fail(f"{index_path}: the caption of {entry['file']} is not a string")
        png = folder / entry["file"]
        if not png.is_file():
            fail(f"{index_path} names {entry['file']}, which is missing")
        try:
            signature = png.read_bytes()[:len(PNG_SIGNATURE)]
        except OSError as error:
            fail(f"{index_path} names {entry['file']}, which cannot be read: {error}")
        if signature != PNG_SIGNATURE:
            fail(f"{index_path} names {entry['file']}, which is not a PNG file")
        made.append(figure_html(caption or entry["file"], {"png": png}))
    if not made:
        return ""
    made.append(f"<p>Made with <code>{html.escape(command)}</code></p>" if command else "")
    return f"<h2>{html.escape(CFD_HEADING)}</h2>\n" + "\n".join(m for m in made if m)


def parse_arguments(argv):
    """EVAL_DIR, MODELS_DIR, OUT.html and the --cfd-snapshots folder (None when not given)."""
    positional, cfd_snapshots, i = [], None, 0
    while i < len(argv):
        if argv[i] == "--cfd-snapshots" and i + 1 < len(argv):
            cfd_snapshots, i = Path(argv[i + 1]), i + 2
        elif argv[i].startswith("--cfd-snapshots="):
            cfd_snapshots, i = Path(argv[i].split("=", 1)[1]), i + 1
        elif argv[i].startswith("--"):
            sys.exit(__doc__)
        else:
            positional, i = positional + [argv[i]], i + 1
    if len(positional) != 3:
        sys.exit(__doc__)
    return Path(positional[0]), Path(positional[1]), Path(positional[2]), cfd_snapshots


def run_metadata(summary, timing, models):
    """(name, value) rows of the run table; rows an older or planar summary lacks are left out."""
    meta = [("git revision", git_revision(models.parent)),
            ("machine", f"{platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs)"),
            ("runs per method", summary.get("runs_per_method")),
            ("fills", ", ".join(f"{100 * f:.0f} %" for f in summary.get("fills", []))),
            ("first seed at every fill" if "fills" in summary else "first seed", summary.get("first_seed")),
            ("wall time", f"{timing['wall_seconds'] / 60:.1f} min on {timing['threads']} threads"
             if "wall_seconds" in timing else "unknown"),
            ("episodes per second (one thread)", ", ".join(
                f"{LABELS.get(k, k)} {v:.2f}" for k, v in timing.get("episodes_per_second_one_thread", {}).items()))]
    meta.extend((f"source of {LABELS.get(k, k)}", v.get("source", "")) for k, v in summary["methods"].items()
                if isinstance(v, dict))
    return [(k, v) for k, v in meta if v not in (None, "")]


def main(argv):
    eval_dir, models, out, cfd_snapshots = parse_arguments(argv)
    summary = read_json(eval_dir / "summary.json")
    timing = read_json(eval_dir / "timing.json") if (eval_dir / "timing.json").exists() else {}
    try:
        table = (eval_dir / "table.md").read_text(encoding="utf-8")
    except OSError as error:
        fail(f"cannot read {eval_dir / 'table.md'}: {error}")
    if not isinstance(summary, dict) or not isinstance(summary.get("methods"), dict):
        fail(f"{eval_dir / 'summary.json'} is not a `sloshdock eval` summary (no methods)")
    task = summary.get("task", "docking")
    if task not in TITLES:
        fail(f"{eval_dir / 'summary.json'}: task '{task}' is not one of {', '.join(TITLES)}")
    # Checked before the figures are drawn: a bad snapshot index fails fast.
    cfd = cfd_snapshots_html(cfd_snapshots if cfd_snapshots is not None else DEFAULT_CFD_SNAPSHOTS)
    sections = make_figures(task, summary, read_histories(eval_dir, task), eval_dir, models)
    figures = "\n".join(f"<h2>{html.escape(heading)}</h2>\n" + "\n".join(figure_html(*f) for f in made)
                         for heading, made in sections)
    if cfd:
        figures += "\n" + cfd
    meta = run_metadata(summary, timing, models)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(TITLES[task])}</title>
<style>
body {{ font-family: sans-serif; margin: 2em auto; max-width: 1400px; padding: 0 1em; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }}
th, td {{ border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: left; }}
.table-wrap {{ overflow-x: auto; }} .nowrap {{ white-space: nowrap; }}
th {{ background: #eee; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; }}
figcaption {{ font-style: italic; }}
</style></head><body>
<h1>{html.escape(TITLES[task])}</h1>
{markdown_to_html(table)}
{figures}
<h2>Run</h2>
<table><tbody>{"".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>" for k, v in meta)}</tbody></table>
</body></html>
"""
    tmp = out.with_name("." + out.name + ".tmp")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(page, encoding="utf-8")
        os.replace(tmp, out)
    except OSError as error:
        fail(f"cannot write {out}: {error}")
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
