"""The environments of the Python module against the C++ tasks: the same seed and actions give
the same observations, rewards and flags bit for bit; get_state/set_state continues exactly; the
vector env equals n single envs; the spaces and the info dict."""
import numpy as np
import pytest

import sloshdock


def bits(values):
    """The exact bit patterns of float64 values (NaN-safe equality)."""
    return np.asarray(values, dtype=np.float64).view(np.uint64)


# Steps per task: every episode end of pendulum (200 steps) and planar_lab is crossed; the
# docking tasks run long enough to re-plan their MPC several times.
ROLLOUTS = [("pendulum", 3, 450), ("docking", 11, 400), ("docking_mpc", 12, 150),
            ("docking_residual", 13, 150), ("planar_lab", 14, 400), ("planar_lab_mpc", 15, 150)]


@pytest.mark.parametrize("task,seed,steps", ROLLOUTS)
def test_episode_equals_cpp_task_bit_for_bit(reference_rollout, task, seed, steps):
    reference = reference_rollout(task, seed, steps)
    env = sloshdock.make(task)
    obs, info = env.reset(seed=seed)
    assert reference[0][0] == "reset"
    assert obs.dtype == np.float64
    np.testing.assert_array_equal(bits(obs), bits(reference[0][1]))
    resets = 0
    for entry in reference[1:]:
        if entry[0] == "reset":
            obs, _ = env.reset()  # no seed: the task's generator continues, as in C++
            resets += 1
            np.testing.assert_array_equal(bits(obs), bits(entry[1]))
            continue
        _, action, expected_obs, expected_reward, expected_terminated, expected_truncated = entry
        obs, reward, terminated, truncated, info = env.step(np.array(action))
        np.testing.assert_array_equal(bits(obs), bits(expected_obs))
        assert bits(reward) == bits(expected_reward)
        assert (terminated, truncated) == (expected_terminated, expected_truncated)
    if task == "pendulum":
        assert resets == 2  # the rollout crossed episode ends


@pytest.mark.parametrize("task", ["docking_mpc", "planar_lab_mpc", "pendulum"])
def test_set_state_continues_bit_identically(task):
    rng = np.random.default_rng(5)
    env = sloshdock.make(task)
    env.reset(seed=21)
    low, high = env.action_space.low, env.action_space.high
    actions = [rng.uniform(low, high) for _ in range(120)]
    for a in actions[:60]:
        env.step(a)
    state = env.get_state()
    assert isinstance(state, bytes)
    first = [env.step(a) for a in actions[60:]]
    # The same env rewound, and a fresh env of the same task, continue identically.
    for target in (env, sloshdock.make(task)):
        target.set_state(state)
        for (obs, reward, terminated, truncated, info), a in zip(first, actions[60:]):
            obs2, reward2, terminated2, truncated2, info2 = target.step(a)
            np.testing.assert_array_equal(bits(obs2), bits(obs))
            assert bits(reward2) == bits(reward)
            assert (terminated2, truncated2) == (terminated, truncated)
            assert info2 == info


@pytest.mark.parametrize("task,num_envs,threads,steps", [("pendulum", 3, 2, 430), ("planar_lab", 4, 2, 120),
                                                         ("docking", 2, 2, 60)])
def test_vector_env_equals_single_envs(task, num_envs, threads, steps):
    seed = 77
    vector = sloshdock.VectorEnv(task, num_envs, threads=threads)
    singles = [sloshdock.make(task) for _ in range(num_envs)]
    obs, _ = vector.reset(seed=seed)
    assert obs.shape == (num_envs, vector.single_observation_space.shape[0])
    for i, env in enumerate(singles):
        single_obs, _ = env.reset(seed=sloshdock.derive_seed(seed, i))
        np.testing.assert_array_equal(bits(obs[i]), bits(single_obs))
    rng = np.random.default_rng(3)
    low, high = vector.single_action_space.low, vector.single_action_space.high
    ends = 0
    for _ in range(steps):
        actions = rng.uniform(low, high, size=(num_envs, low.size))
        obs, rewards, terminated, truncated, info = vector.step(actions)
        assert rewards.shape == (num_envs,) and terminated.dtype == np.bool_
        for i, env in enumerate(singles):
            single_obs, reward, single_terminated, single_truncated, single_info = env.step(actions[i])
            assert bits(rewards[i]) == bits(reward)
            assert (terminated[i], truncated[i]) == (single_terminated, single_truncated)
            for name in vector.info_names:
                assert bits(info[name][i]) == bits(single_info[name]), name
            if single_terminated or single_truncated:
                # Same-step autoreset: the final observation in info, the next episode's first in obs.
                ends += 1
                assert info["_final_observation"][i]
                np.testing.assert_array_equal(bits(info["final_observation"][i]), bits(single_obs))
                single_obs, _ = env.reset()
            np.testing.assert_array_equal(bits(obs[i]), bits(single_obs))
    if task == "pendulum":
        assert ends == 2 * num_envs


def test_spaces_and_info():
    env = sloshdock.make("docking_mpc", fill=0.5)
    obs, info = env.reset(seed=2)
    assert isinstance(env.observation_space, sloshdock.Box)
    assert env.observation_space.shape == obs.shape and env.action_space.shape == (6,)
    assert env.action_space.dtype == np.float64
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
    assert env.observation_space.contains(obs)
    action = env.action_space.sample()
    assert env.action_space.contains(action) and not env.action_space.contains(action + 3.0)
    assert not env.action_space.contains(np.zeros(5))
    obs, reward, terminated, truncated, info = env.step(action)
    # The reward terms, the outcome and the contact metrics, all named.
    assert info["outcome_name"] == "running" and info["outcome"] == 0.0
    assert info["fill"] == 0.5
    assert any(name.startswith("reward_") for name in info)
    for name in ("lateral_misalignment", "closing_speed", "attitude_error_deg", "success"):
        assert name in info
    assert isinstance(reward, float) and isinstance(terminated, bool)
    # The guide (the MPC-only action) sits in the observation at guide_action_offset.
    guide = obs[env.guide_action_offset:env.guide_action_offset + 6]
    assert np.all(np.abs(guide) <= 1.0)
    assert "fill: 0.5" in env.config_yaml


def test_fallback_box_without_gymnasium():
    if sloshdock.HAVE_GYMNASIUM:
        pytest.skip("gymnasium is installed: its Box is used")
    box = sloshdock.Box(np.array([-1.0, 0.0, -np.inf]), np.array([1.0, np.inf, np.inf]), seed=4)
    assert box.shape == (3,) and box.dtype == np.float64
    samples = np.array([box.sample() for _ in range(200)])
    assert np.all(samples[:, 0] >= -1.0) and np.all(samples[:, 0] <= 1.0) and np.all(samples[:, 1] >= 0.0)
    assert np.std(samples[:, 0]) > 0.3  # spread over the interval, not a constant
    assert all(box.contains(s) for s in samples)
    assert not box.contains(np.array([2.0, 0.0, 0.0])) and not box.contains(np.zeros(2))


def test_make_with_config_file_and_sections():
    env = sloshdock.make("planar_lab", config=f"{sloshdock._core.source_dir}/configs/tasks/planar_lab.yaml")
    default = sloshdock.make("planar_lab")
    assert env.config_yaml == default.config_yaml  # the shipped file spells out the defaults
    changed = sloshdock.make("docking", reward={"impulse": 0.5}, mode="test")
    assert "impulse: 0.5" in changed.config_yaml and "mode: test" in changed.config_yaml
    assert changed.max_episode_steps > sloshdock.make("docking").max_episode_steps
