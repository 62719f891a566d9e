#!/usr/bin/env python3
"""Markdown table of training runs from their summary.json files.

Usage: tools/train_summary_table.py RUN_DIR [RUN_DIR ...]
Each RUN_DIR is a `sloshdock train` run folder (summary.json, resolved_config.yaml).
"""
import json
import sys
from pathlib import Path


def main(folders):
    if not folders:
        sys.exit(__doc__)
    print("| run | algorithm | steps | eval episodes | eval return (mean +- std) | wall s | CPU s |")
    print("|---|---|---|---|---|---|---|")
    for folder in folders:
        path = Path(folder) / "summary.json"
        try:
            s = json.loads(path.read_text())
        except (OSError, ValueError) as error:
            sys.exit(f"train_summary_table: cannot read {path}: {error}")
        mean, std = s.get("eval_return_mean"), s.get("eval_return_std")
        ret = "-" if mean is None else f"{mean:.1f} +- {std:.1f}"
        print(f"| {Path(folder).name} | {s['algorithm']} | {s['steps']} | {s['eval_episodes']} | "
              f"{ret} | {s['wall_seconds']:.1f} | {s['cpu_seconds']:.1f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
