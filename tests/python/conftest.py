"""Shared setup of the Python module's tests: the build tree (SLOSHDOCK_BUILD_DIR, default
<source>/build) holds the module (build/python), the CLI and the C++ reference program.

    PYTHONPATH=build/python /usr/bin/python3 -m pytest -q tests/python
"""
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD_DIR = os.environ.get("SLOSHDOCK_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
sys.path.insert(0, os.path.join(BUILD_DIR, "python"))


def _build_has_rl():
    try:
        from sloshdock import _sloshdock
    except ImportError:
        return True  # no module: the tests fail on the import itself, with its reason
    return hasattr(_sloshdock, "Policy")


# Marks a test of the RL layer (policies, eval-policy), which a build with
# SLOSHDOCK_WITH_TORCH=OFF leaves out.
needs_rl = pytest.mark.skipif(not _build_has_rl(), reason="needs the RL layer (a build with SLOSHDOCK_WITH_TORCH=ON)")


def build_program(*relative):
    path = os.path.join(BUILD_DIR, *relative)
    if not os.path.exists(path):
        pytest.fail(f"{path} is missing: build it first (cmake --build build -j2)")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the sloshdock CLI of the same build; returns its stdout."""
    program = build_program("apps", "sloshdock")

    def run(*args):
        result = subprocess.run([program, *args], capture_output=True, text=True)
        if result.returncode != 0:
            raise AssertionError(f"sloshdock {' '.join(args)} failed:\n{result.stderr}")
        return result.stdout

    return run


@pytest.fixture(scope="session")
def reference_rollout():
    """The C++ rollout of tests/python/task_rollout_reference.cc, parsed: a list of
    ("reset", obs) and ("step", action, obs, reward, terminated, truncated) entries."""
    program = build_program("tests", "task_rollout_reference")

    def run(task, seed, steps):
        out = subprocess.run([program, task, str(seed), str(steps)], capture_output=True, text=True, check=True)
        entries = []
        for line in out.stdout.splitlines():
            kind, _, rest = line.partition(" ")
            if kind == "reset":
                entries.append(("reset", [float.fromhex(x) for x in rest.split()]))
            else:
                action, obs, tail = rest.split(" | ")
                reward, terminated, truncated = tail.split()
                entries.append(("step", [float.fromhex(x) for x in action.split()],
                                [float.fromhex(x) for x in obs.split()], float.fromhex(reward),
                                terminated == "1", truncated == "1"))
        return entries

    return run
