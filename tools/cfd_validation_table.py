#!/usr/bin/python3
"""results/cfd/validation.md from the replays of tools/make_cfd_validation.

Usage: cfd_validation_table.py OUT_DIR SET_FILE MODELS REVISION
  OUT_DIR   the tool's work folder: OUT_DIR/NAME/{run/history.csv, cfd/summary.json,
            comparison_LABEL.csv, summary_LABEL.json}
  SET_FILE  results/cfd/validation_set.txt (name method fill mesh start duration)
  MODELS    LABEL=TABLE,... as given to the tool. Each LABEL's comparison_LABEL.csv holds the
            flown model (SP-106, the same in every file) in its model_* columns and TABLE's in
            its calibrated_* columns; the SP-106 columns are read from the first LABEL's file.

Metrics are those of `sloshdock cfd replay` (slosh_loads_comparison.cc), on 1 s means: RMS of
the force error |F_model - F_cfd| over the samples, that over the CFD slosh force's RMS, the
correlation of the slosh force components, and the RMS torque error about the dry CoM.
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_provenance import made_at  # noqa: E402

WINDOW_S = 100.0      # phase windows
ACTIVE_N = 0.1        # the target applies where the CFD slosh force RMS exceeds this [N]
TARGET_ERROR = 0.25   # RMS force error / CFD slosh force RMS
TARGET_CORR = 0.97

METHOD_NAMES = {"mpc": "MPC-only", "residual_sac_mpc": "residual SAC-MPC", "sac_mpc": "SAC-MPC"}


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def vec(row, prefix):
    return [row[prefix + a] for a in ("x", "y", "z")]


def metrics(rows, model_prefix):
    """The replay's metrics for model columns model_prefix{fx,..,mx,..,slosh_fx,..}."""
    n = len(rows)
    if n == 0:
        return None
    fe = se = te = ts = 0.0
    xs, ys = [], []
    for r in rows:
        cf, cm, cs = vec(r, "cfd_f"), vec(r, "cfd_m"), vec(r, "cfd_slosh_f")
        mf, mm, ms = vec(r, model_prefix + "f"), vec(r, model_prefix + "m"), vec(r, model_prefix + "slosh_f")
        fe += sum((a - b) ** 2 for a, b in zip(mf, cf))
        se += sum(a * a for a in cs)
        te += sum((a - b) ** 2 for a, b in zip(mm, cm))
        ts += sum(a * a for a in cm)
        xs += cs
        ys += ms
    k = len(xs)
    mx, my = sum(xs) / k, sum(ys) / k
    vx = sum((x - mx) ** 2 for x in xs) / k
    vy = sum((y - my) ** 2 for y in ys) / k
    cov = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / k
    out = {
        "force_rms_error": math.sqrt(fe / n),
        "cfd_slosh_force_rms": math.sqrt(se / n),
        "torque_rms_error": math.sqrt(te / n),
        "cfd_torque_rms": math.sqrt(ts / n),
        "correlation": cov / math.sqrt(vx * vy) if vx > 0 and vy > 0 else 0.0,
        "samples": n,
    }
    out["relative"] = out["force_rms_error"] / out["cfd_slosh_force_rms"] if out["cfd_slosh_force_rms"] > 0 else 0.0
    out["meets"] = out["relative"] <= TARGET_ERROR and out["correlation"] >= TARGET_CORR
    return out


def activity(history, start, end):
    """What the thrusters did in [start, end) of episode time: impulse per body axis and the
    torque impulse, as a short label."""
    imp = [0.0] * 3
    pos = [0.0] * 3
    torque = 0.0
    for r in history:
        t = r["time"]
        if start <= t < end:
            f = [r["real_fx"], r["real_fy"], r["real_fz"]]
            for a in range(3):
                imp[a] += abs(f[a])
                pos[a] += f[a]
            torque += math.sqrt(r["real_mx"] ** 2 + r["real_my"] ** 2 + r["real_mz"] ** 2)
    parts = []
    total = sum(imp)
    if total < 1.0:
        parts.append("coast")
    else:
        if imp[0] >= 0.3 * total:
            parts.append("forward burn" if pos[0] > 0 else "braking")
        if imp[1] + imp[2] >= 0.3 * total:
            parts.append("lateral burn")
        if any(abs(p) < 0.5 * i for p, i in zip(pos, imp) if i > 2.0):
            parts.append("reversals")
    if torque > 2.0:
        parts.append("slew")
    return ", ".join(parts) + f" ({total:.0f} N s)"


def fmt_pct(x):
    return f"{100 * x:.0f} %"


def table_head(fixed, per_model, models):
    """The header and separator lines of a table: the fixed columns, then one per model."""
    head = "| " + " | ".join(fixed) + " |" + "".join(f" {name}: {per_model} |" for name, _, _ in models)
    return [head, "|" + "---|" * (len(fixed) + len(models))]


def main():
    out_dir, set_file, models_arg, seconds = sys.argv[1:4] + [float(sys.argv[4])]
    labels = [m.split("=", 1) for m in models_arg.split(",") if m]
    cases = []
    with open(set_file) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            name, method, fill, mesh, start, duration = line.split()
            cases.append({"name": name, "method": method, "fill": float(fill), "mesh": mesh,
                          "start": start, "duration": duration})

    # Model columns: the flown model (SP-106, the same in every comparison file) and each table.
    models = [("SP-106 (built-in)", labels[0][0], "model_")] + [(lab, lab, "calibrated_") for lab, _ in labels]
    lines = []
    p = lines.append
    p("# Slosh models against interFoam on held-out docking episodes")
    p("")
    p(f"Made by `tools/make_cfd_validation` (resumable) {made_at(seconds)} (of the call that finished it; a "
      "resumed run's earlier calls are not counted, interFoam's own time per replay is in the first table). "
      "The episodes are seed 5000 (`sloshdock dock --method METHOD --fill FILL --seed 5000`, flown on the SP-106 "
      "pendulum), listed in [validation_set.txt](validation_set.txt); no calibration used them. Each is replayed "
      "through interFoam (`sloshdock cfd replay`), and every slosh model below is driven by the same tank motion "
      "from the CFD case's initial liquid position. Forces and torques are the whole liquid's on the tank, body "
      "axes, as 1 s means; the *slosh force* is that minus the rigid-liquid part m_L a_c. Error = RMS of "
      "|F_model - F_cfd| over the samples, % = that over the CFD slosh force RMS; corr = correlation of the slosh "
      "force components; torque error = RMS about the dry CoM (the stair-stepped CFD wall adds a spurious torque, "
      "so forces are the better judge).")
    p("")
    p("Models: " + "; ".join(
        [f"**SP-106 (built-in)**: `configs/reference/sphere_pendulum_first_mode.csv` with the SP-106 damping"] +
        [f"**{lab}**: `{table}`" for lab, table in labels]) + ".")
    p("")
    p(f"Target: the default model's RMS force error at most {fmt_pct(TARGET_ERROR)} of the CFD slosh force "
      f"with correlation at least {TARGET_CORR}, wherever that force exceeds {ACTIVE_N} N RMS: judged here on every "
      f"replay and on every {WINDOW_S:.0f} s window of a replay.")
    p("")

    # Per replay.
    per_case = []
    for c in cases:
        d = os.path.join(out_dir, c["name"])
        summary = json.load(open(os.path.join(d, f"summary_{labels[0][0]}.json")))
        history = read_rows(os.path.join(d, "run", "history.csv"))
        comps = {lab: read_rows(os.path.join(d, f"comparison_{lab}.csv")) for lab, _ in labels}
        per_case.append((c, summary, history, comps))

    p("## Every replay")
    p("")
    for line in table_head(["replay", "method", "fill", "mesh", "replayed (s)", "CFD wall time (min)",
                            "CFD slosh force RMS (N)"], "force error (N, %), corr, torque error (N m)", models):
        p(line)
    totals = {name: [0, 0] for name, _, _ in models}
    relative = {name: [] for name, _, _ in models}  # per replay, for the summary
    for c, summary, history, comps in per_case:
        replay_metrics = [metrics(comps[lab], prefix) for _, lab, prefix in models]
        row = (f"| {c['name']} | {METHOD_NAMES.get(c['method'], c['method'])} | {100 * c['fill']:.0f} % | {c['mesh']} | "
               f"{summary['duration']:.0f} | {summary['solver_wall_time_s'] / 60:.1f} | "
               f"{replay_metrics[0]['cfd_slosh_force_rms']:.3f} |")
        for (name, _, _), m in zip(models, replay_metrics):
            relative[name].append(m["relative"])
            mark = "" if m["cfd_slosh_force_rms"] <= ACTIVE_N else (" ✓" if m["meets"] else " ✗")
            row += (f" {m['force_rms_error']:.3f} ({fmt_pct(m['relative'])}), {m['correlation']:.3f}, "
                    f"{m['torque_rms_error']:.3f}{mark} |")
            if m["cfd_slosh_force_rms"] > ACTIVE_N:
                totals[name][0] += 1
                totals[name][1] += int(m["meets"])
        p(row)
    p("")
    p(f"✓ / ✗: the replay's slosh force exceeds {ACTIVE_N} N RMS and the model meets / misses the target.")
    p("")

    # Windows.
    p(f"## {WINDOW_S:.0f} s windows where the CFD slosh force exceeds {ACTIVE_N} N RMS")
    p("")
    for line in table_head(["replay", "window (s)", "what the thrusters did", "CFD slosh force RMS (N)"],
                           "error %, corr", models):
        p(line)
    wtotals = {name: [0, 0] for name, _, _ in models}
    worst = {name: None for name, _, _ in models}
    for c, summary, history, comps in per_case:
        t0 = summary["start"]
        rows0 = comps[labels[0][0]]
        end = rows0[-1]["time"] if rows0 else 0.0
        w = 0.0
        while w < end - 1e-9:
            sel = {lab: [r for r in comps[lab] if w < r["time"] <= w + WINDOW_S + 1e-9] for lab, _ in labels}
            first = metrics(sel[labels[0][0]], "model_")
            if first and first["cfd_slosh_force_rms"] > ACTIVE_N and first["samples"] >= 20:
                row = (f"| {c['name']} | {t0 + w:.0f}-{t0 + min(w + WINDOW_S, end):.0f} | "
                       f"{activity(history, t0 + w, t0 + w + WINDOW_S)} | {first['cfd_slosh_force_rms']:.3f} |")
                for name, lab, prefix in models:
                    m = metrics(sel[lab], prefix)
                    row += f" {fmt_pct(m['relative'])}, {m['correlation']:.3f}{' ✓' if m['meets'] else ' ✗'} |"
                    wtotals[name][0] += 1
                    wtotals[name][1] += int(m["meets"])
                    if worst[name] is None or m["relative"] > worst[name][0]:
                        worst[name] = (m["relative"], m["correlation"], c["name"], t0 + w)
                p(row)
            w += WINDOW_S
    p("")

    p("## Summary")
    p("")
    p("| model | mean force error over the replays | best on replays | replays meeting the target | windows meeting the "
      "target | worst window (error, corr, replay, start) |")
    p("|---|---|---|---|---|---|")
    best_count = {name: 0 for name, _, _ in models}
    for k in range(len(per_case)):
        best_count[min(relative, key=lambda n: relative[n][k])] += 1
    for name, _, _ in models:
        wst = worst[name]
        wtext = f"{fmt_pct(wst[0])}, {wst[1]:.3f}, {wst[2]}, {wst[3]:.0f} s" if wst else "-"
        p(f"| {name} | {fmt_pct(sum(relative[name]) / len(relative[name]))} | {best_count[name]} of {len(per_case)} | "
          f"{totals[name][1]} of {totals[name][0]} | {wtotals[name][1]} of {wtotals[name][0]} | {wtext} |")
    p("")
    best = min(relative, key=lambda n: sum(relative[n]))
    p(f"The smallest mean force error is **{best}**'s. The docking default `tank.slosh_table: builtin:cfd` "
      "(configs/reference/cfd_calibrated_slosh_table.csv) is a copy of the quadratic fit's table; the target above "
      "is missed by every model at every fill, so training randomises the default over the spread below (docs/cfd.md, "
      "\"The slosh model of the docking tasks\").")
    p("")

    # The spread of the best fits (step 3 of the tool).
    cal = os.path.join(out_dir, "calibrate_docking_quadratic", "calibration.json")
    spreads = [("calibration (seed 1, MPC-only)", cal)] + [
        (f"validation, {METHOD_NAMES[m]}", os.path.join(out_dir, f"spread_{m}", "calibration.json"))
        for m in ("mpc", "residual_sac_mpc")]
    if all(os.path.exists(path) for _, path in spreads):
        fits = [(name, {r["fill"]: r["calibrated"] for r in json.load(open(path))["rows"]}) for name, path in spreads]
        base = fits[0][1]
        p("## Spread of the best fits (the domain randomisation's range)")
        p("")
        p("The quadratic-damping fit of the calibration, and the same fit on each validation replay of MPC-only and of "
          "residual SAC-MPC by itself (`sloshdock cfd calibrate --excitation docking --damping-law quadratic` on "
          "those replays; never used for the default). Each cell: m1/mL, L1/R, zeta, q, and the RMS force error of "
          "that fit on its own replay; in brackets the ratio to the calibration's value.")
        p("")
        p("| fill | " + " | ".join(name for name, _ in fits) + " |")
        p("|---|" + "---|" * len(fits))
        ratios = {"m": [], "L": [], "d": []}
        for fill in sorted(base):
            row = f"| {100 * fill:.0f} % |"
            b0 = base[fill]
            for k, (name, f) in enumerate(fits):
                r = f[fill]
                if k == 0:
                    row += (f" {r['slosh_mass_fraction']:.3f}, {r['length_over_radius']:.3f}, {r['damping_ratio']:.4f}, "
                            f"{r['quadratic_damping']:.3f}; {r['force_rms_error']:.3f} N |")
                    continue
                rm = r["slosh_mass_fraction"] / b0["slosh_mass_fraction"]
                rl = r["length_over_radius"] / b0["length_over_radius"]
                rz = r["damping_ratio"] / b0["damping_ratio"]
                rq = r["quadratic_damping"] / b0["quadratic_damping"] if b0["quadratic_damping"] > 0 else float("nan")
                ratios["m"].append(rm)
                ratios["L"].append(rl)
                ratios["d"] += [rz, rq]
                row += (f" {r['slosh_mass_fraction']:.3f} ({rm:.2f}), {r['length_over_radius']:.3f} ({rl:.2f}), "
                        f"{r['damping_ratio']:.4f} ({rz:.2f}), {r['quadratic_damping']:.3f} ({rq:.2f}); "
                        f"{r['force_rms_error']:.3f} N |")
            p(row)
        p("")
        finite = lambda v: [x for x in v if x == x]
        p(f"Ratios to the calibration over every fill and replay: m1/mL {min(ratios['m']):.2f}-{max(ratios['m']):.2f}, "
          f"L1/R {min(ratios['L']):.2f}-{max(ratios['L']):.2f}, damping (zeta and q) "
          f"{min(finite(ratios['d'])):.2f}-{max(finite(ratios['d'])):.2f}.")
        p("")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
