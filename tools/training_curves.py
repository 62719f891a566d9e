#!/usr/bin/python3
"""The sample-efficiency figure of results/training.md (the paper's Figs. 4-5): validation
success and return against environment steps of the shipped docking models, SAC next to SAC-MPC
and PPO next to PPO-MPC (eval_report.sample_efficiency_figure, the report's figure).

    /usr/bin/python3 tools/training_curves.py MODELS_DIR OUT_DIR

writes OUT_DIR/sample_efficiency.png and .svg (atomically).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import eval_report  # noqa: E402


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    models, out = Path(argv[0]), Path(argv[1])
    if not (models / "docking").is_dir():
        eval_report.fail(f"{models}/docking is not a folder of models")
    eval_report.sample_efficiency_figure(models, out)


if __name__ == "__main__":
    main(sys.argv[1:])
