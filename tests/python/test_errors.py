"""Bad input raises sloshdock.InputError (a ValueError) with the CLI's one-line message, and
never crashes the interpreter."""
import numpy as np
import pytest

import sloshdock
from conftest import needs_rl


def test_input_error_is_value_error():
    assert issubclass(sloshdock.InputError, ValueError)


def test_unknown_task():
    with pytest.raises(ValueError, match=r"^task 'dockin' is unknown; choose one of: pendulum, docking, "
                                         r"docking_mpc, docking_residual, planar_lab, planar_lab_mpc$"):
        sloshdock.make("dockin")
    with pytest.raises(ValueError, match="task 'x' is unknown"):
        sloshdock.VectorEnv("x", 2)


def test_unknown_config_key():
    with pytest.raises(ValueError, match=r"make\(\) keyword arguments: unknown key 'reward.impulse_typo'"):
        sloshdock.make("docking", reward={"impulse_typo": 1.0})
    with pytest.raises(ValueError, match=r"unknown key 'task.fil'"):
        sloshdock.make("docking_mpc", fil=0.5)
    with pytest.raises(ValueError, match=r"unknown key 'task'"):
        sloshdock.make("pendulum", fill=0.5)


def test_value_out_of_range_names_the_field():
    with pytest.raises(ValueError, match=r"task\.fill"):
        sloshdock.make("docking_mpc", fill=1.5)
    with pytest.raises(ValueError, match=r"field 'task.mode' = 'fast' is not allowed: allowed train, test"):
        sloshdock.make("docking", mode="fast")


def test_missing_config_file():
    with pytest.raises(ValueError, match=r"/no/such/task\.yaml"):
        sloshdock.make("docking", config="/no/such/task.yaml")
    with pytest.raises(ValueError, match=r"/no/such/task\.yaml"):
        sloshdock.make("docking", config="/no/such/task.yaml", fill=0.3)


def test_wrong_action_shape():
    env = sloshdock.make("docking")
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"^action of task 'docking' has shape \(5,\): expected \(3,\)$"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match=r"has shape \(1, 3\): expected \(3,\)"):
        env.step(np.zeros((1, 3)))
    with pytest.raises(ValueError, match=r"has shape \(\): expected \(1,\)"):
        pendulum = sloshdock.make("pendulum")
        pendulum.reset(seed=0)
        pendulum.step(0.5)
    # The env is still usable after the errors.
    obs, reward, terminated, truncated, info = env.step(np.zeros(3))
    assert obs.shape == env.observation_space.shape


@pytest.mark.parametrize("task", sloshdock.task_names())
def test_nan_action(task):
    env = sloshdock.make(task)
    env.reset(seed=1)
    action = np.zeros(env.action_space.shape)
    action[-1] = np.nan
    with pytest.raises(ValueError, match=rf"^action\[{action.size - 1}\] of task '{task}' is NaN$"):
        env.step(action)


def test_step_outside_an_episode():
    env = sloshdock.make("pendulum")
    with pytest.raises(ValueError, match=r"step\(\) of task 'pendulum' before reset\(\)"):
        env.step(np.zeros(1))
    env.reset(seed=0)
    for _ in range(env.max_episode_steps):
        _, _, terminated, truncated, _ = env.step(np.zeros(1))
    assert truncated
    with pytest.raises(ValueError, match=r"after the episode ended: call reset\(\)"):
        env.step(np.zeros(1))


def test_bad_state_bytes():
    env = sloshdock.make("planar_lab")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"set_state\(\): not a state of get_state\(\)"):
        env.set_state(b"")
    with pytest.raises(ValueError):
        env.set_state(b"\x01garbage")
    # A state of another task is refused too.
    other = sloshdock.make("pendulum")
    other.reset(seed=0)
    with pytest.raises(ValueError):
        env.set_state(other.get_state())


def test_vector_env_errors():
    with pytest.raises(ValueError, match=r"num_envs = 0 must be >= 1"):
        sloshdock.VectorEnv("pendulum", 0)
    vector = sloshdock.VectorEnv("pendulum", 2)
    with pytest.raises(ValueError, match=r"before reset\(\)"):
        vector.step(np.zeros((2, 1)))
    vector.reset(seed=0)
    with pytest.raises(ValueError, match=r"have shape \(3, 1\): expected \(2, 1\)"):
        vector.step(np.zeros((3, 1)))
    with pytest.raises(ValueError, match=r"is NaN"):
        vector.step(np.array([[0.0], [np.nan]]))


@needs_rl
def test_missing_and_foreign_policy_files(tmp_path):
    with pytest.raises(ValueError, match=r"/no/such/policy\.pt"):
        sloshdock.load_policy("/no/such/policy.pt")
    corrupt = tmp_path / "policy.pt"
    corrupt.write_bytes(b"not a policy")
    with pytest.raises(ValueError, match=str(corrupt)):
        sloshdock.load_policy(corrupt)
    policy = sloshdock.load_policy(f"{sloshdock._core.source_dir}/models/pendulum/ppo_pendulum_seed1/policy.pt")
    with pytest.raises(ValueError, match=r"has shape \(4,\): expected \(3,\) or \(N, 3\)"):
        policy(np.zeros(4))


def test_bad_job_input():
    with pytest.raises(ValueError, match=r"method = 'nope': no model file"):
        sloshdock.dock(method="nope")
    with pytest.raises(ValueError, match=r"fill"):
        sloshdock.dock(method="mpc", fill=1.2)
    with pytest.raises(ValueError, match=r"option '--task' = 'orbit' is not allowed: allowed docking, planar_lab"):
        sloshdock.evaluate(task="orbit", runs=1)
    with pytest.raises(ValueError, match=r"MpcController: the environment must be task 'docking'"):
        sloshdock.MpcController(sloshdock.make("planar_lab"))
    with pytest.raises(ValueError, match=r"task.action_mode wrench"):
        sloshdock.MpcController(sloshdock.make("docking"))  # the default action is a velocity
