#!/usr/bin/python3
"""Figures and the self-contained HTML report of a `sloshdock eval` folder (issue 10).

    /usr/bin/python3 tools/eval_report.py EVAL_DIR MODELS_DIR OUT.html

EVAL_DIR holds eval's summary.json, table.md and timing.json; MODELS_DIR the shipped models
(their progress.csv give the training curves). Writes into EVAL_DIR/figures/ (PNG and SVG):
  success_effort_vs_fill  success ratio and mean control effort against the fill, one line per
                          method (effort over successful episodes only);
  training_curves         validation success and validation return against environment steps
                          of every shipped docking model (the paper's Figs. 4-5);
and OUT.html: the tables of table.md, the figures inlined as PNG data, and the run's metadata
(git revision, machine, wall time, seeds). Exit status 2 with one line on bad input.
"""
import base64
import csv
import html
import json
import math
import os
import platform
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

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
    fig, (ax_success, ax_effort) = plt.subplots(1, 2, figsize=(11, 4))
    names = [n for n in LABELS if n in summary["methods"]] + \
        [n for n in summary["methods"] if n not in LABELS]
    for name in names:
        entry = summary["methods"][name]
        fills = [100 * f["fill"] for f in entry["by_fill"]]
        success = [100 * f["success_ratio"] for f in entry["by_fill"]]
        effort = [f["control_effort_N_s"][0] for f in entry["by_fill"]]
        effort = [e if e is not None and math.isfinite(e) else float("nan") for e in effort]
        ax_success.plot(fills, success, **style(name))
        ax_effort.plot(fills, effort, **style(name))
    ax_success.set(xlabel="fill (%)", ylabel="success ratio (%)", ylim=(-5, 105),
                   title="Docking success")
    ax_effort.set(xlabel="fill (%)", ylabel="mean control effort (N s)",
                  title="Control effort (successful episodes)")
    for ax in (ax_success, ax_effort):
        ax.grid(alpha=0.3)
    ax_success.legend(fontsize=8)
    return save(fig, folder, "success_effort_vs_fill")


def training_figure(models, folder):
    fig, (ax_success, ax_return) = plt.subplots(1, 2, figsize=(11, 4))
    drawn = 0
    for name in LABELS:
        progress = Path(models) / "docking" / name / "progress.csv"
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
                  yscale="symlog", title="Training: validation return")
    for ax in (ax_success, ax_return):
        ax.grid(alpha=0.3)
    if drawn:
        ax_success.legend(fontsize=8)
    return save(fig, folder, "training_curves")


def markdown_to_html(text):
    """Headings, paragraphs and pipe tables of table.md as HTML."""
    out, table = [], []

    def flush_table():
        if not table:
            return
        rows = [r for r in table if not set(r.replace("|", "").strip()) <= {"-"}]
        cells = [[html.escape(c.strip()) for c in r.strip().strip("|").split("|")] for r in rows]
        out.append("<table><thead><tr>" + "".join(f"<th>{c}</th>" for c in cells[0]) +
                   "</tr></thead><tbody>" +
                   "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in cells[1:]) +
                   "</tbody></table>")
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


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    eval_dir, models, out = Path(argv[0]), Path(argv[1]), Path(argv[2])
    summary = read_json(eval_dir / "summary.json")
    timing = read_json(eval_dir / "timing.json") if (eval_dir / "timing.json").exists() else {}
    try:
        table = (eval_dir / "table.md").read_text()
    except OSError as error:
        fail(f"cannot read {eval_dir / 'table.md'}: {error}")
    if "methods" not in summary:
        fail(f"{eval_dir / 'summary.json'} is not a `sloshdock eval` summary (no methods)")
    figures = eval_dir / "figures"
    made = [("Success ratio and control effort against the fill", success_effort_figure(summary, figures)),
            ("Training curves of the shipped docking models", training_figure(models, figures))]
    images = []
    for caption, paths in made:
        data = base64.b64encode(paths["png"].read_bytes()).decode("ascii")
        images.append(f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
                      f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    meta = [("git revision", git_revision(models.parent)),
            ("machine", f"{platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs)"),
            ("runs per method", summary.get("runs_per_method")),
            ("fills", ", ".join(f"{100 * f:.0f} %" for f in summary.get("fills", []))),
            ("first seed at every fill", summary.get("first_seed")),
            ("wall time", f"{timing['wall_seconds'] / 60:.1f} min on {timing['threads']} threads"
             if "wall_seconds" in timing else "unknown"),
            ("episodes per second (one thread)", ", ".join(
                f"{LABELS.get(k, k)} {v:.2f}" for k, v in timing.get("episodes_per_second_one_thread", {}).items()))]
    meta.extend((f"source of {LABELS.get(k, k)}", v.get("source", "")) for k, v in summary["methods"].items())
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>sloshdock evaluation</title>
<style>
body {{ font-family: sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }}
th, td {{ border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: left; }}
th {{ background: #eee; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; }}
figcaption {{ font-style: italic; }}
</style></head><body>
<h1>sloshdock: docking Monte Carlo</h1>
{markdown_to_html(table)}
<h2>Figures</h2>
{"".join(images)}
<h2>Run</h2>
<table><tbody>{"".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>" for k, v in meta)}</tbody></table>
</body></html>
"""
    tmp = out.with_name("." + out.name + ".tmp")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(page)
        os.replace(tmp, out)
    except OSError as error:
        fail(f"cannot write {out}: {error}")
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
