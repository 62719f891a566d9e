"""Stable-Baselines3's PPO on a sloshdock task: the recipe for users who install SB3 themselves.

Neither gymnasium nor stable-baselines3 is a Debian package, so this project does not install or
run them (the tests cover sloshdock's gymnasium-free fallback). In a virtual environment that
sees Debian's numpy and the build tree:

    /usr/bin/python3 -m venv --system-site-packages ~/sb3
    ~/sb3/bin/pip install gymnasium stable-baselines3      # pulls PyTorch from PyPI
    PYTHONPATH=build/python ~/sb3/bin/python examples/python/sb3_ppo_planar_lab.py

With gymnasium importable, sloshdock.make() returns a gymnasium.Env subclass with
gymnasium.spaces.Box spaces, so SB3 takes it unchanged (its env checker passes it first).
Observations are float64; SB3 casts them to float32 tensors itself.
"""
import argparse

import sloshdock


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="planar_lab")
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--out", default="sb3_ppo_planar_lab")
    args = parser.parse_args()
    try:
        from stable_baselines3 import PPO
        from stable_baselines3.common.env_checker import check_env
    except ImportError:
        raise SystemExit("stable-baselines3 is not installed: see this file's docstring for the recipe")
    if not sloshdock.HAVE_GYMNASIUM:
        raise SystemExit("gymnasium is not importable: sloshdock falls back to its own Box, which SB3 does not take")

    env = sloshdock.make(args.task)
    check_env(env)
    model = PPO("MlpPolicy", env, n_steps=2048, batch_size=64, gamma=0.99, verbose=1, seed=1)
    model.learn(total_timesteps=args.steps)
    model.save(args.out)

    # A deterministic test episode of the trained agent.
    obs, _ = env.reset(seed=1000)
    total = 0.0
    while True:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            break
    print(f"test episode: return {total:.2f}, success {info.get('success')}")


if __name__ == "__main__":
    main()
