#!/usr/bin/python3
"""Figures of the OpenFOAM slosh replays of `sloshdock cfd replay` (interFoam, VOF two-phase CFD
in a spherical tank of radius R).

    /usr/bin/python3 tools/cfd_figures.py compare RUN_DIR [--out PREFIX]
    /usr/bin/python3 tools/cfd_figures.py snapshots RUN_DIR --times T1,T2,... [--out FILE.png]
    /usr/bin/python3 tools/cfd_figures.py calibration CAL_DIR [--out PREFIX]

compare      RUN_DIR/comparison.csv and RUN_DIR/summary.json: stacked panels over time of the three
             body-axis components of the slosh force (CFD, pendulum model and, when the CSV has
             the calibrated_* columns, the calibrated model), the magnitude of the total force and
             the three moment components (about the dry centre of mass); the title gives fill,
             mesh and the model's errors from summary.json. Writes PREFIX.png and PREFIX.svg
             (default RUN_DIR/comparison).
snapshots    RUN_DIR/snapshots/slice.json and slice_alpha.csv (time,u,v,alpha[,accel_u,accel_v]):
             the liquid volume fraction on the tank's mid-plane slice at the sampled times nearest
             to T1, T2, ... (one panel each, the paper's Fig. 10), the tank outline, an arrow along
             the in-plane apparent acceleration when the CSV has accel_u and accel_v, one shared
             colour bar. Writes FILE.png (default RUN_DIR/snapshots/snapshots.png).
calibration  CAL_DIR/calibration.json: slosh mass fraction, pendulum length over R, damping ratio
             and force RMS error against the fill, default vs calibrated pendulum parameters.
             Writes PREFIX.png and PREFIX.svg (default CAL_DIR/calibration).

A PREFIX ending in .png or .svg is taken without that ending. Exit status 2 with one line
`cfd_figures: ...` on stderr on bad input (missing folder or file, missing column, no data).
"""
import argparse
import csv
import json
import math
import os
import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patheffects as path_effects  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

DPI = 130
plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                     "legend.fontsize": 9, "xtick.labelsize": 9, "ytick.labelsize": 9,
                     "figure.titlesize": 12, "svg.fonttype": "none"})

# Line styles of the three sources in every figure.
SOURCES = {"cfd": {"color": "black", "linestyle": "-", "linewidth": 1.3, "label": "OpenFOAM (interFoam)"},
           "model": {"color": "tab:blue", "linestyle": "--", "linewidth": 1.3, "label": "pendulum model"},
           "calibrated": {"color": "tab:orange", "linestyle": "-.", "linewidth": 1.3,
                          "label": "calibrated pendulum model"}}
AXES = "xyz"
# Columns of comparison.csv the compare figure needs, and the optional calibrated ones.
COMPARE_COLUMNS = ["time"] + [f"{s}_{q}{a}" for s in ("cfd", "model") for q in ("f", "m") for a in AXES] + \
    [f"{s}_slosh_f{a}" for s in ("cfd", "model") for a in AXES]
CALIBRATED_COLUMNS = [f"calibrated_{q}{a}" for q in ("f", "m") for a in AXES] + \
    [f"calibrated_slosh_f{a}" for a in AXES]
METRICS = ("force_rms_error", "slosh_force_correlation", "torque_rms_error")
CAL_PARAMETERS = (("slosh_mass_fraction", "slosh mass / liquid mass"),
                  ("length_over_radius", "pendulum length / R"),
                  ("damping_ratio", "damping ratio"),
                  ("force_rms_error", "force RMS error vs CFD (N)"))
# Above this many cells along one side the slice is not a mid-plane of a tank.
MAX_GRID_CELLS = 4000


class BadInput(Exception):
    """Bad input: main() prints the message as one line and exits with status 2."""


def fail(message):
    raise BadInput(message)


class Parser(argparse.ArgumentParser):
    """argparse with its usage errors as one line and status 2."""

    def error(self, message):
        fail(f"{message} (see {self.prog} --help)")


def finite_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def existing_dir(path):
    folder = Path(path)
    if not folder.is_dir():
        fail(f"{folder} is not a folder")
    return folder


def read_json(path):
    if not path.is_file():
        fail(f"{path} is missing")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        fail(f"cannot read {path}: {error}")


def read_columns(path, required):
    """A numeric CSV with a header as {column: float array} (empty cells are NaN)."""
    if not path.is_file():
        fail(f"{path} is missing")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            header = next((row for row in csv.reader(f) if row), None)
            data = None
            if header is not None:
                # numpy's fast parser first; the row by row parse below names what is wrong.
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")  # "input contained no data"
                        data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=float)
                except ValueError:
                    data = None
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        fail(f"cannot read {path}: {error}")
    if header is None:
        fail(f"{path} is empty (no header)")
    header = [name.strip() for name in header]
    missing = [c for c in required if c not in header]
    if missing:
        fail(f"{path} has no column {', '.join(missing)}")
    if data is None or data.shape[1] != len(header):
        data = parse_rows(path, len(header))
    if data.shape[0] == 0:
        fail(f"{path} has no data rows")
    return {name: data[:, i] for i, name in enumerate(header)}


def parse_rows(path, width):
    """The data rows of a CSV row by row (empty cells NaN); fail() naming the first bad line."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            lines = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        fail(f"cannot read {path}: {error}")
    header_line = next(i for i, row in enumerate(lines) if row)
    data = []
    for number, row in enumerate(lines[header_line + 1:], header_line + 2):
        if not row:
            continue
        if len(row) != width:
            fail(f"{path} line {number} has {len(row)} values, the header {width}")
        try:
            data.append([float(x) if x.strip() else math.nan for x in row])
        except ValueError as error:
            fail(f"{path} line {number} is not a row of numbers: {error}")
    return np.array(data, dtype=float).reshape(len(data), width)


def check_time(path, time):
    if not np.isfinite(time).all():
        fail(f"{path}: column time has a value that is not a finite number")


def out_prefix(text, default):
    if text is None:
        return default
    prefix = Path(text)
    return prefix.with_suffix("") if prefix.suffix.lower() in (".png", ".svg") else prefix


def save(fig, path, formats):
    """path with each format's suffix, written atomically; the written paths."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        fail(f"cannot make the folder {path.parent}: {error}")
    written = []
    for ext in formats:
        target = path.with_name(f"{path.name}.{ext}") if ext else path
        tmp = target.with_name(f".{target.name}.tmp")
        try:
            fig.savefig(tmp, format=ext or "png", dpi=DPI, bbox_inches="tight", pad_inches=0.12)
            os.replace(tmp, target)
        except OSError as error:
            fail(f"cannot write {target}: {error}")
        written.append(target)
    plt.close(fig)
    for target in written:
        print(target)
    return written


def fmt(value, unit=""):
    if not finite_number(value):
        return "n/a"
    text = f"{value:.3g}"
    return f"{text} {unit}" if unit else text


def percent(fill):
    return f"{100 * fill:.0f} %" if finite_number(fill) else "?"


# ---------------------------------------------------------------------------------------- compare

def metrics_text(name, metrics):
    return (f"{SOURCES[name]['label']}: force RMS error {fmt(metrics['force_rms_error'], 'N')}, "
            f"slosh-force correlation {fmt(metrics['slosh_force_correlation'])}, "
            f"torque RMS error {fmt(metrics['torque_rms_error'], 'N m')}")


def read_summary(path, calibrated):
    summary = read_json(path)
    if not isinstance(summary, dict):
        fail(f"{path} is not a JSON object")
    metrics = summary.get("metrics")
    if not isinstance(metrics, dict) or not isinstance(metrics.get("model"), dict):
        fail(f"{path} has no metrics.model object")
    names = ["model"] + (["calibrated"] if calibrated and isinstance(metrics.get("calibrated"), dict) else [])
    for name in names:
        missing = [k for k in METRICS if k not in metrics[name]]
        if missing:
            fail(f"{path}: metrics.{name} has no {', '.join(missing)}")
    return summary, {name: metrics[name] for name in names}


def compare_title(summary, metrics):
    mesh = summary.get("mesh")
    parts = [f"fill {percent(summary.get('fill'))}"]
    if mesh is not None:
        cells = summary.get("cells")
        parts.append(f"{mesh} mesh" + (f" ({cells:,.0f} cells)" if finite_number(cells) else ""))
    if finite_number(summary.get("radius")):
        parts.append(f"R = {summary['radius']:g} m")
    if finite_number(summary.get("liquid_mass")):
        parts.append(f"liquid {summary['liquid_mass']:.1f} kg")
    if finite_number(summary.get("duration")) and finite_number(summary.get("wall_time_s")):
        parts.append(f"{summary['duration']:g} s replayed in {summary['wall_time_s'] / 60:.1f} min")
    lines = ["OpenFOAM slosh replay vs pendulum model: " + ", ".join(parts)]
    lines += [metrics_text(name, m) for name, m in metrics.items()]
    return "\n".join(lines)


def compare(args):
    run = existing_dir(args.run_dir)
    path = run / "comparison.csv"
    columns = read_columns(path, COMPARE_COLUMNS)
    present = [c for c in CALIBRATED_COLUMNS if c in columns]
    if present and len(present) < len(CALIBRATED_COLUMNS):
        fail(f"{path} has {present[0]} but no column "
             f"{', '.join(c for c in CALIBRATED_COLUMNS if c not in columns)}")
    sources = ["cfd", "model"] + (["calibrated"] if present else [])
    empty = [c for c in COMPARE_COLUMNS + present if not np.isfinite(columns[c]).any()]
    if empty:
        fail(f"{path}: column {empty[0]} has no finite value")
    summary, metrics = read_summary(run / "summary.json", bool(present))
    time = columns["time"]
    check_time(path, time)

    fig, axes = plt.subplots(7, 1, sharex=True, figsize=(11, 14.5), layout="constrained")
    series = [(f"slosh_f{a}", f"slosh force\n$F_{{s,{a}}}$ (N)") for a in AXES]
    series += [(None, "total force\n|F| (N)")]
    series += [(f"m{a}", f"moment\n$M_{a}$ (N m)") for a in AXES]
    for ax, (key, label) in zip(axes, series):
        for source in sources:
            if key is None:
                values = np.linalg.norm(np.stack([columns[f"{source}_f{a}"] for a in AXES]), axis=0)
            else:
                values = columns[f"{source}_{key}"]
            ax.plot(time, values, **SOURCES[source])
        if key is not None:
            ax.axhline(0, color="0.6", linewidth=0.6, zorder=0)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[3].set_ylim(bottom=0)
    axes[0].legend(loc="upper right", ncol=len(sources), framealpha=0.9)
    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(time.min(), time.max() if time.max() > time.min() else time.min() + 1)
    axes[0].set_title("slosh force: total force minus the rigid-liquid part (body axes)",
                      loc="left", fontsize=9.5)
    axes[3].set_title("total force of the liquid on the tank wall", loc="left", fontsize=9.5)
    axes[4].set_title("moment of the liquid on the tank about the dry centre of mass (body axes)",
                      loc="left", fontsize=9.5)
    fig.suptitle(compare_title(summary, metrics), fontsize=10.5)
    fig.align_ylabels(axes)
    save(fig, out_prefix(args.out, run / "comparison"), ("png", "svg"))


# -------------------------------------------------------------------------------------- snapshots

def parse_times(text):
    try:
        times = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        fail(f"--times '{text}' is not a comma-separated list of numbers")
    if not times:
        fail(f"--times '{text}' gives no time")
    if not all(math.isfinite(t) for t in times):
        fail(f"--times '{text}' has a time that is not a finite number")
    return times


def read_slice(folder):
    meta_path = folder / "slice.json"
    meta = read_json(meta_path)
    if not isinstance(meta, dict):
        fail(f"{meta_path} is not a JSON object")
    for key in ("cell_size", "radius"):
        if not finite_number(meta.get(key)) or meta[key] <= 0:
            fail(f"{meta_path}: {key} = {json.dumps(meta.get(key))} is not a positive number")
    axes = meta.get("axes", ["u", "v"])
    if not (isinstance(axes, list) and len(axes) == 2 and all(isinstance(a, str) for a in axes)):
        fail(f"{meta_path}: axes = {json.dumps(axes)} is not a list of two names")
    path = folder / "slice_alpha.csv"
    columns = read_columns(path, ("time", "u", "v", "alpha"))
    has_accel = "accel_u" in columns or "accel_v" in columns
    if has_accel and not ("accel_u" in columns and "accel_v" in columns):
        fail(f"{path} has {'accel_u' if 'accel_u' in columns else 'accel_v'} but not "
             f"{'accel_v' if 'accel_u' in columns else 'accel_u'}")
    check_time(path, columns["time"])
    for key in ("u", "v"):
        if not np.isfinite(columns[key]).all():
            fail(f"{path}: column {key} has a value that is not a finite number")
    return meta, columns, has_accel


def slice_grid(columns, rows, h, radius, path):
    """The cells of rows on a regular grid: (image with NaN where no cell, extent)."""
    u, v, alpha = columns["u"][rows], columns["v"][rows], columns["alpha"][rows]
    # Grid lines through the first cell centre; centres off the grid mean a wrong cell_size.
    u0, v0 = u.min(), v.min()
    iu, iv = (u - u0) / h, (v - v0) / h
    if max(np.abs(iu - np.round(iu)).max(), np.abs(iv - np.round(iv)).max()) > 0.25:
        fail(f"{path}: the cell centres are not on a regular grid of cell_size {h:g} m")
    iu, iv = np.round(iu).astype(int), np.round(iv).astype(int)
    nu, nv = iu.max() + 1, iv.max() + 1
    if max(nu, nv) > MAX_GRID_CELLS:
        fail(f"{path}: the slice spans {max(nu, nv)} cells of {h:g} m; is cell_size right?")
    image = np.full((nv, nu), np.nan)
    image[iv, iu] = alpha
    # For display only: where a cell is not listed but reaches into the tank (centre within
    # R + 0.75 cell), take the mean of its listed neighbours (two passes), so the image clipped
    # to the tank circle has no gaps at the rim.
    pad = 2
    image = np.pad(image, pad, constant_values=np.nan)
    cu = u0 + (np.arange(nu + 2 * pad) - pad) * h
    cv = v0 + (np.arange(nv + 2 * pad) - pad) * h
    near = np.hypot(*np.meshgrid(cu, cv)) < radius + 0.75 * h
    for _ in range(2):
        known = np.isfinite(image)
        values = np.where(known, image, 0.0)
        total = np.zeros_like(values)
        count = np.zeros_like(values)
        for du, dv in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            total += np.roll(np.roll(values, dv, axis=0), du, axis=1)
            count += np.roll(np.roll(known, dv, axis=0), du, axis=1)
        fill = ~known & near & (count > 0)
        image[fill] = total[fill] / count[fill]
    extent = (cu[0] - h / 2, cu[-1] + h / 2, cv[0] - h / 2, cv[-1] + h / 2)
    return image, extent


def draw_accel(ax, columns, rows, radius):
    au = np.nanmean(columns["accel_u"][rows]) if np.isfinite(columns["accel_u"][rows]).any() else math.nan
    av = np.nanmean(columns["accel_v"][rows]) if np.isfinite(columns["accel_v"][rows]).any() else math.nan
    norm = math.hypot(au, av) if math.isfinite(au) and math.isfinite(av) else 0.0
    if norm < 1e-12:
        ax.text(0.5, 0.02, "no in-plane acceleration", transform=ax.transAxes, ha="center",
                va="bottom", fontsize=8, color="tab:red")
        return
    length = 0.6 * radius
    arrow = ax.annotate("", xy=(length * au / norm, length * av / norm), xytext=(0, 0),
                        arrowprops={"arrowstyle": "-|>,head_width=0.35,head_length=0.7",
                                    "color": "tab:red", "linewidth": 2.2, "shrinkA": 0, "shrinkB": 0},
                        zorder=5)
    arrow.arrow_patch.set_path_effects([path_effects.withStroke(linewidth=4.5, foreground="white")])


def snapshots(args):
    run = existing_dir(args.run_dir)
    folder = run / "snapshots"
    if not folder.is_dir():
        fail(f"{folder} is not a folder")
    requested = parse_times(args.times)
    meta, columns, has_accel = read_slice(folder)
    h, radius = float(meta["cell_size"]), float(meta["radius"])
    path = folder / "slice_alpha.csv"
    sampled = np.unique(columns["time"])
    axes_names = meta.get("axes", ["u", "v"])

    n = len(requested)
    nrows = math.ceil(n / 4)
    ncols = math.ceil(n / nrows)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.5 * ncols + 1.4, 3.6 * nrows + 1.0),
                             squeeze=False, layout="constrained")
    cmap = plt.get_cmap("Blues").copy()
    cmap.set_bad((1, 1, 1, 0))
    image_artist = None
    half = 1.12 * radius
    for ax, want in zip(axes.flat, requested):
        t = sampled[np.argmin(np.abs(sampled - want))]
        rows = columns["time"] == t
        if not np.isfinite(columns["alpha"][rows]).any():
            fail(f"{path} has no alpha value at t = {t:g} s")
        image, extent = slice_grid(columns, rows, h, radius, path)
        image_artist = ax.imshow(np.clip(image, 0, 1), origin="lower", extent=extent, cmap=cmap,
                                 vmin=0, vmax=1, interpolation="nearest")
        tank = Circle((0, 0), radius, fill=False, edgecolor="black", linewidth=1.4, zorder=4)
        ax.add_patch(tank)
        image_artist.set_clip_path(Circle((0, 0), radius, transform=ax.transData))
        if has_accel:
            draw_accel(ax, columns, rows, radius)
        title = f"t = {t:g} s"
        if abs(t - want) > 1e-6 * max(1.0, abs(t)):
            title += f"\n(nearest sample to {want:g} s)"
        ax.set_title(title)
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{axes_names[0]} (m)")
        ax.set_ylabel(f"{axes_names[1]} (m)")
    for ax in axes.flat[n:]:
        ax.axis("off")
    bar = fig.colorbar(image_artist, ax=axes, shrink=0.85 if nrows > 1 else 0.9, pad=0.02,
                       aspect=25 if nrows > 1 else 18)
    bar.set_label("liquid volume fraction α (0 gas, 1 liquid)")
    label = meta.get("label") if isinstance(meta.get("label"), str) else None
    details = [f"mid-plane slice{' ' + meta['plane'] if isinstance(meta.get('plane'), str) else ''}",
               f"R = {radius:g} m", f"cell {1000 * h:.3g} mm"]
    if finite_number(meta.get("fill")) and (label is None or "fill" not in label):
        details.insert(0, f"fill {percent(meta['fill'])}")
    if has_accel:
        details.append("red arrow: in-plane apparent acceleration")
    # Whole items per line, as many as fit over the panels.
    lines = [details[0]]
    for item in details[1:]:
        if len(lines[-1]) + 2 + len(item) > 45 * ncols:
            lines[-1] += ","
            lines.append(item)
        else:
            lines[-1] += ", " + item
    details = "\n".join(lines)
    fig.suptitle((label + "\n" if label else "") + details,
                 fontsize=12 if label else 10.5)
    out = Path(args.out) if args.out else folder / "snapshots.png"
    save(fig, out, (None,))


# ------------------------------------------------------------------------------------ calibration

def read_calibration(folder):
    path = folder / "calibration.json"
    data = read_json(path)
    rows = data.get("rows") if isinstance(data, dict) else None
    if not isinstance(rows, list) or not rows:
        fail(f"{path} has no non-empty list of rows")
    table = []
    for i, row in enumerate(rows):
        where = f"{path}: rows[{i}]"
        if not isinstance(row, dict) or not finite_number(row.get("fill")):
            fail(f"{where} has no numeric fill")
        entry = {"fill": float(row["fill"])}
        for kind in ("default", "calibrated"):
            values = row.get(kind)
            if not isinstance(values, dict):
                fail(f"{where} has no {kind} object")
            missing = [k for k, _ in CAL_PARAMETERS if k not in values]
            if missing:
                fail(f"{where}.{kind} has no {', '.join(missing)}")
            bad = [k for k, _ in CAL_PARAMETERS if values[k] is not None and not finite_number(values[k])]
            if bad:
                fail(f"{where}.{kind}.{bad[0]} = {json.dumps(values[bad[0]])} is not a number")
            entry[kind] = {k: math.nan if values[k] is None else float(values[k]) for k, _ in CAL_PARAMETERS}
        table.append(entry)
    return data, sorted(table, key=lambda e: e["fill"])


def calibration(args):
    folder = existing_dir(args.cal_dir)
    data, table = read_calibration(folder)
    fills = np.array([100 * e["fill"] for e in table])
    fig, axes = plt.subplots(2, 2, sharex=True, figsize=(10, 7.2), layout="constrained")
    kinds = {"default": {"color": "0.35", "linestyle": "--", "marker": "o", "markersize": 7,
                         "markerfacecolor": "white", "label": "default parameters"},
             "calibrated": {"color": "tab:orange", "linestyle": "-", "marker": "s", "markersize": 6,
                            "label": "calibrated to OpenFOAM"}}
    for ax, (key, label) in zip(axes.flat, CAL_PARAMETERS):
        for kind, st in kinds.items():
            ax.plot(fills, [e[kind][key] for e in table], linewidth=1.5, **st)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
        if len(fills) <= 10:
            ax.set_xticks(fills)
    for ax in axes[1]:
        ax.set_xlabel("fill (%)")
    pad = max(5.0, 0.06 * (fills.max() - fills.min()))
    axes[0, 0].set_xlim(fills.min() - pad, fills.max() + pad)
    axes[0, 0].legend(loc="best")
    extra = [f"{data['mesh']} mesh" if isinstance(data.get("mesh"), str) else None,
             f"R = {data['radius']:g} m" if finite_number(data.get("radius")) else None]
    extra = ", ".join(e for e in extra if e)
    fig.suptitle("Pendulum slosh model against fill: default vs calibrated to OpenFOAM"
                 + (f" ({extra})" if extra else ""))
    save(fig, out_prefix(args.out, folder / "calibration"), ("png", "svg"))


def main(argv):
    parser = Parser(prog="cfd_figures.py", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    p = commands.add_parser("compare", help="CFD vs pendulum model force and moment over time")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--out", metavar="PREFIX")
    p.set_defaults(run=compare)
    p = commands.add_parser("snapshots", help="liquid volume fraction on the mid-plane slice")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--times", required=True, metavar="T1,T2,...")
    p.add_argument("--out", metavar="FILE.png")
    p.set_defaults(run=snapshots)
    p = commands.add_parser("calibration", help="pendulum parameters against fill")
    p.add_argument("cal_dir", metavar="CAL_DIR")
    p.add_argument("--out", metavar="PREFIX")
    p.set_defaults(run=calibration)
    try:
        args = parser.parse_args(argv)
        args.run(args)
    except BadInput as error:
        print(f"cfd_figures: {error}", file=sys.stderr)
        sys.exit(2)
    except (OSError, ValueError, MemoryError) as error:
        print(f"cfd_figures: {type(error).__name__}: {error}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv[1:])
