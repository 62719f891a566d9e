"""The examples in examples/python run, and the cross-entropy search measurably improves a
linear policy on planar_lab (fixed seeds, so the numbers are the same on every run)."""
import importlib.util
import os
import re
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
    # The zero policy (no thrust) against the search's mean policy on 8 held-out seeds: at least
    # twice the mean return (measured: 2623 -> 9592).
    assert result["zero_return"] > 0.0
    assert result["found_return"] >= 2.0 * result["zero_return"], result
    best = [b for b, _ in result["history"]]
    assert best[-1] > best[0]
    # Deterministic: the same seeds give the same search.
    again = cem.run_cem(iterations=2, log=None)
    np.testing.assert_array_equal(again["params"], cem.run_cem(iterations=2, log=None)["params"])


def run_rollout_example(out, *args):
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD_DIR, "python"), MPLBACKEND="Agg")
    result = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "random_rollout.py"),
                             "--out", str(out), *args], capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stderr
    assert out.stat().st_size > 10000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return result.stdout


def test_random_rollout_writes_its_figure(tmp_path):
    # Full-range random wrenches push the chaser out of the approach zone (seed 1: in 76 steps).
    stdout = run_rollout_example(tmp_path / "random.png", "--steps", "200")
    assert re.match(r"random actions: (left_zone|keep_out|running|contact_out_of_tolerance) after \d+ steps", stdout)
    # The MPC-only controller docks the same episode.
    stdout = run_rollout_example(tmp_path / "mpc.png", "--mpc", "--steps", "20000")
    assert stdout.startswith("MPC-only controller: docked after "), stdout
