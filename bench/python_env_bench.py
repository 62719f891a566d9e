"""Environment steps per second from Python against the C++ task_step_bench on the same machine.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py [--seconds 5] [--build build]

Rows: a single sloshdock.make() env for `docking` and `planar_lab` (Env.step with its info dict,
as a user calls it) against BM_DockingStep / BM_PlanarLabStep, and sloshdock.VectorEnv with 8
copies on 1 and 2 threads against BM_VectorDocking8 / BM_VectorPlanarLab8 (the C++ vector env
with the same copies and threads). Actions as in task_step_bench: centre +- a quarter of the
box, uniform. Single envs: the time of the resets at an episode's end is left out, as the C++
bench pauses its timer for them; the vector envs autoreset inside their step on both sides.
Clocks: the single envs and the 1-thread vector envs are timed by CPU time on both sides
(Google Benchmark's default: the main thread's; Python's process_time), which a machine busy with
other work does not distort; the 2-thread vector envs by wall time on both sides (the load
average is printed with the table: on a busy machine these rows are noisy).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def cpp_rates(build, seconds):
    """env_steps_per_s of the C++ benchmarks, by benchmark name."""
    program = os.path.join(build, "bench", "task_step_bench")
    result = subprocess.run(
        [program, "--benchmark_filter=^BM_(DockingStep|PlanarLabStep|VectorDocking8|VectorPlanarLab8)",
         f"--benchmark_min_time={seconds}", "--benchmark_format=json"],
        capture_output=True, text=True, check=True)
    return {b["name"]: b["env_steps_per_s"] for b in json.loads(result.stdout)["benchmarks"]}


def actions_bank(space, rng, count=4096, rows=None):
    low, high = space.low, space.high
    shape = (count,) + ((rows,) if rows else ()) + low.shape
    return 0.5 * (low + high) + 0.25 * (high - low) * rng.uniform(-1.0, 1.0, size=shape)


def single_env_rate(sloshdock, task, seconds):
    """Steps per CPU second of one env (resets left out)."""
    env = sloshdock.make(task)
    bank = actions_bank(env.action_space, np.random.default_rng(1))
    env.reset(seed=0)
    steps, reset_time, episode = 0, 0.0, 0
    clock = time.process_time
    start = clock()
    while True:
        for action in bank:
            _, _, terminated, truncated, _ = env.step(action)
            steps += 1
            if terminated or truncated:
                t = clock()
                episode += 1
                env.reset(seed=episode)
                reset_time += clock() - t
        elapsed = clock() - start
        if elapsed >= seconds:
            return steps / (elapsed - reset_time)


def vector_env_rate(sloshdock, task, threads, seconds, copies=8):
    """Copies' steps per second: per CPU second with one thread, per wall second with more."""
    env = sloshdock.VectorEnv(task, copies, threads=threads)
    bank = actions_bank(env.single_action_space, np.random.default_rng(1), count=512, rows=copies)
    env.reset(seed=1)
    calls = 0
    clock = time.process_time if threads == 1 else time.perf_counter
    start = clock()
    while True:
        for actions in bank:
            env.step(actions)
            calls += 1
        elapsed = clock() - start
        if elapsed >= seconds:
            return copies * calls / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="per measurement")
    parser.add_argument("--build", default="build")
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.build, "python"))
    import sloshdock

    load_before = os.getloadavg()
    cpp = cpp_rates(args.build, args.seconds)
    rows = [
        ("docking, single env (CPU)", single_env_rate(sloshdock, "docking", args.seconds), cpp["BM_DockingStep"], 0.5),
        ("planar_lab, single env (CPU)", single_env_rate(sloshdock, "planar_lab", args.seconds), cpp["BM_PlanarLabStep"],
         None),
    ]
    for task, name in (("docking", "BM_VectorDocking8"), ("planar_lab", "BM_VectorPlanarLab8")):
        for threads in (1, 2):
            rows.append((f"{task}, VectorEnv 8 copies, {threads} thread{'s (wall)' if threads > 1 else ' (CPU)'}",
                         vector_env_rate(sloshdock, task, threads, args.seconds),
                         cpp[f"{name}/1" if threads == 1 else f"{name}/2/real_time"], 0.8))
    load_after = os.getloadavg()

    print("| environment (clock) | Python steps/s | C++ steps/s | Python / C++ | target |")
    print("|---|---:|---:|---:|---:|")
    for label, python_rate, cpp_rate, target in rows:
        ratio = python_rate / cpp_rate
        goal = "-" if target is None else f">= {100 * target:.0f} % ({'met' if ratio >= target else 'missed'})"
        print(f"| {label} | {python_rate:,.0f} | {cpp_rate:,.0f} | {100 * ratio:.0f} % | {goal} |")
    print(f"\nload average (1 min) before {load_before[0]:.2f}, after {load_after[0]:.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
