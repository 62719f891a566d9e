"""The examples in examples/python run, and the cross-entropy search measurably improves a
linear policy on planar_lab (fixed seeds, so the numbers are the same on every run)."""
import importlib.util
import os
import subprocess
import sys

import numpy as np

from conftest import BUILD_DIR, SOURCE_DIR


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(SOURCE_DIR, "examples", "python", f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_cem_improves_the_linear_policy_on_planar_lab():
    cem = load_example("cem_planar_lab")
    result = cem.run_cem(log=None)
    # The zero policy (no thrust) against the search's mean policy on held-out seeds.
    assert result["found_return"] >= result["zero_return"] + 10.0, result
    best = [b for b, _ in result["history"]]
    assert best[-1] > best[0]
    # Deterministic: the same seeds give the same search.
    again = cem.run_cem(iterations=2, log=None)
    np.testing.assert_array_equal(again["params"], cem.run_cem(iterations=2, log=None)["params"])


def test_random_rollout_writes_its_figure(tmp_path):
    out = tmp_path / "rollout.png"
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"), MPLBACKEND="Agg")
    result = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "random_rollout.py"),
                             "--steps", "200", "--out", str(out)], capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stderr
    assert out.stat().st_size > 10000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "after 200 steps" in result.stdout
