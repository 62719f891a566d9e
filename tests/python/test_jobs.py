"""The controllers and jobs from Python against the CLI: dock() gives the row of `sloshdock eval`'s
episodes.csv, evaluate() the same files' contents, load_policy() the returns `eval-policy`
computes, and MpcController docks a docking environment."""
import csv
import json
import math
import os

import numpy as np
import pytest

import sloshdock
from conftest import needs_rl

SOURCE_DIR = sloshdock._core.source_dir


def read_csv_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def assert_row_equal(columns, index, row):
    """Column dict (sloshdock's parse) entry `index` equals the CLI's CSV row, cell by cell."""
    assert set(columns) == set(row)
    for name, text in row.items():
        value = columns[name][index]
        if columns[name].dtype.kind == "U":
            assert value == text, name
        elif text in ("", "nan"):  # eval leaves a NaN empty, dock writes "nan"
            assert math.isnan(value), name
        else:
            assert value == float(text), name  # the same {:.10g} text parsed the same way


@pytest.fixture(scope="module")
def cli_mpc_eval(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_eval")
    cli("eval", "--task", "docking", "--methods", "mpc", "--runs", "2", "--fill", "0.3,0.7", "--seed", "41",
        "--threads", "1", "--quiet", "--out", str(out))
    return out


def test_dock_mpc_equals_cli_episodes_row(cli_mpc_eval):
    rows = read_csv_rows(cli_mpc_eval / "episodes.csv")
    assert [(r["fill"], r["seed"]) for r in rows] == [("0.3", "41"), ("0.7", "41")]
    columns = sloshdock.dock(method="mpc", fill=0.7, seed=41)
    assert columns["method"].tolist() == ["mpc"] and columns["seed"].dtype == np.int64
    assert_row_equal(columns, 0, rows[1])
    both = sloshdock.dock(method="mpc", fill=[0.3, 0.7], seed=41)
    for i in range(2):
        assert_row_equal(both, i, rows[i])


@pytest.mark.parametrize("faults", ["navigation_noise.yaml", "failed_plus_s.yaml"])
def test_dock_with_faults_and_slosh_table_equals_cli_dock_rows(cli, tmp_path, faults):
    """The same job as `sloshdock dock`: the truth's faults and another slosh table reach
    Python's dock, on two threads, and give the CLI's rows (all but its timing columns)."""
    faults_file = os.path.join(SOURCE_DIR, "configs", "faults", "robustness", faults)
    out = tmp_path / "cli_dock"
    cli("dock", "--method", "mpc", "--fill", "0.4", "--seed", "17", "--episodes", "2", "--faults", faults_file,
        "--slosh-table", "builtin:sp106", "--threads", "1", "--out", str(out))
    rows = read_csv_rows(out / "episodes.csv")
    columns = sloshdock.dock(method="mpc", fill=0.4, seed=17, episodes=2, faults=faults_file,
                             slosh_table="builtin:sp106", threads=2)
    assert columns["seed"].tolist() == [17, 18]
    for i, row in enumerate(rows):
        del row["mean_qp_ms"], row["wall_time_s"]
        row["method"] = "mpc"
        assert_row_equal(columns, i, row)
    # Without the faults the episodes differ: the faults were flown.
    nominal = sloshdock.dock(method="mpc", fill=0.4, seed=17, episodes=2, slosh_table="builtin:sp106")
    assert nominal["control_effort_N_s"].tolist() != columns["control_effort_N_s"].tolist()


def test_dock_fdir_switch_reaches_the_episode(cli, tmp_path):
    """fdir=False is `--fdir off`: the failed thruster stays unnoticed; by default it is isolated,
    as the CLI isolates it."""
    faults_file = os.path.join(SOURCE_DIR, "configs", "faults", "robustness", "failed_plus_s.yaml")
    on = sloshdock.dock(method="mpc", fill=0.5, seed=3, episodes=1, faults=faults_file)
    off = sloshdock.dock(method="mpc", fill=0.5, seed=3, episodes=1, faults=faults_file, fdir=False)
    assert on["isolated_thruster"].tolist() == [0]
    assert off["isolated_thruster"].tolist() == [-1]
    out = tmp_path / "cli_dock"
    cli("dock", "--method", "mpc", "--fill", "0.5", "--seed", "3", "--episodes", "1", "--faults", faults_file,
        "--fdir", "off", "--out", str(out))
    row = read_csv_rows(out / "episodes.csv")[0]
    del row["mean_qp_ms"], row["wall_time_s"]
    row["method"] = "mpc"
    assert_row_equal(off, 0, row)
    with pytest.raises(sloshdock.InputError, match="fdir"):
        sloshdock.dock(method="mpc", fill=0.5, episodes=1, fdir="off")


def test_evaluate_equals_cli_eval(cli_mpc_eval, tmp_path):
    episodes, summary = sloshdock.evaluate(methods=["mpc"], runs=2, fills=[0.3, 0.7], seed=41, threads=2,
                                           out_dir=tmp_path / "py_eval")
    rows = read_csv_rows(cli_mpc_eval / "episodes.csv")
    for i, row in enumerate(rows):
        assert_row_equal(episodes, i, row)
    with open(cli_mpc_eval / "summary.json") as f:
        assert summary == json.load(f)
    # The same files as the CLI's, byte for byte (the results do not depend on the thread count).
    for name in ("episodes.csv", "summary.json", "table.md"):
        assert (tmp_path / "py_eval" / name).read_bytes() == (cli_mpc_eval / name).read_bytes(), name
    # Without out_dir the files go to a temporary folder that is removed.
    again, _ = sloshdock.evaluate(methods="mpc", runs=1, fills=0.7, seed=41)
    assert_row_equal(again, 0, rows[1])


@needs_rl
def test_load_policy_gives_eval_policy_returns(cli, tmp_path):
    path = f"{SOURCE_DIR}/models/pendulum/ppo_pendulum_seed1/policy.pt"
    cli("eval-policy", "--task", "pendulum", "--policy", path, "--episodes", "3", "--seed", "9",
        "--out", str(tmp_path))
    rows = read_csv_rows(tmp_path / "returns.csv")
    policy = sloshdock.load_policy(path)
    assert (policy.algorithm, policy.task_name, policy.observation_dim, policy.action_dim) == ("ppo", "pendulum", 3, 1)
    env = sloshdock.make("pendulum")
    for k, row in enumerate(rows):
        obs, _ = env.reset(seed=sloshdock.derive_seed(9, k))
        assert int(row["seed"]) == sloshdock.derive_seed(9, k)
        episode_return, length = 0.0, 0
        while True:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            episode_return += reward
            length += 1
            if terminated or truncated:
                break
        assert f"{episode_return:.10g}" == row["return"] and length == int(row["length"])


@needs_rl
def test_policy_batch_equals_single_calls():
    policy = sloshdock.load_policy(f"{SOURCE_DIR}/models/docking/ppo/policy.pt")
    env = sloshdock.make("docking")
    rng = np.random.default_rng(1)
    batch = np.array([env.reset(seed=s)[0] for s in range(5)]) + rng.normal(0.0, 0.01, (5, policy.observation_dim))
    actions = policy(batch)
    assert actions.shape == (5, policy.action_dim)
    for i in range(5):
        np.testing.assert_array_equal(policy(batch[i]), actions[i])
    assert np.all(np.abs(actions) <= 1.0)


def test_mpc_controller_docks_a_docking_env():
    env = sloshdock.make("docking", mode="test", fill=0.5, action_mode="wrench")
    mpc = sloshdock.MpcController(env)
    for seed in (1, 2):
        obs, _ = env.reset(seed=seed)
        steps = 0
        while True:
            obs, reward, terminated, truncated, info = env.step(mpc(obs))
            steps += 1
            if terminated or truncated:
                break
        assert info["outcome_name"] == "docked", (seed, info["outcome_name"], steps)
        assert info["success"] == 1.0
        assert info["lateral_misalignment"] < 0.1


@pytest.mark.parametrize("config", ["configs/docking_fill30.yaml", "configs/planar_platform.yaml"])
def test_simulate_equals_cli_history(cli, tmp_path, config):
    path = os.path.join(SOURCE_DIR, config)
    cli("simulate", "--config", path, "--out", str(tmp_path))
    rows = read_csv_rows(tmp_path / "history.csv")
    columns, summary = sloshdock.simulate(path, with_summary=True)
    assert len(rows) == len(columns["time"]) == summary["steps"] > 10
    for i in (0, len(rows) // 2, len(rows) - 1):
        assert_row_equal(columns, i, rows[i])
    with open(tmp_path / "summary.json") as f:
        cli_summary = json.load(f)
    for key in ("wall_time_s", "substeps_per_second"):  # the machine's share
        cli_summary.pop(key, None)
        summary.pop(key, None)
    assert summary == cli_summary


def test_simulate_bad_config(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text("vehicle: tanker\nsimulation:\n  duraton: 10\n")
    with pytest.raises(ValueError, match=r"unknown key 'simulation.duraton'"):
        sloshdock.simulate(config)
