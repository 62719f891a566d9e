"""A docking episode with random actions, and matplotlib plots of it.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_rollout.py --out out/random_rollout.png

Flies task `docking` (the standalone RL task: the action is the normalised body wrench) at a
fixed fill with uniformly random actions for up to --steps control steps, then plots the chaser's
position and speed relative to the target (RSW frame), the slosh force on the tank and the reward
terms. With --mpc the MPC-only controller flies it instead (sloshdock.MpcController), which docks.
The figure is written to a file (no display needed).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sloshdock  # noqa: E402


def rollout(steps, seed, fill, use_mpc):
    """Runs one episode; returns the observations, the info dicts and the rewards."""
    # The wrench action (the paper's; the task's default is a velocity tracked by an inner loop).
    env = sloshdock.make("docking", mode="test", fill=fill, action_mode="wrench")
    env.action_space.seed(seed)  # reproducible random actions (gymnasium's Box and sloshdock.Box)
    controller = sloshdock.MpcController(env) if use_mpc else None
    obs, _ = env.reset(seed=seed)
    observations, infos, rewards = [obs], [], []
    for _ in range(steps):
        action = controller(obs) if controller else env.action_space.sample()
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        infos.append(info)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), infos, np.array(rewards)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600, help="control steps at most")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--fill", type=float, default=0.5)
    parser.add_argument("--mpc", action="store_true", help="fly the MPC-only controller instead")
    parser.add_argument("--out", default="random_rollout.png")
    args = parser.parse_args()

    observations, infos, rewards = rollout(args.steps, args.seed, args.fill, args.mpc)
    # Observation layout of the docking task (tasks/docking_task.h): [0, 3) the port's position
    # error in RSW [m], [3, 6) the relative velocity in RSW [m/s], ...
    t = np.arange(len(observations))
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for k, label in enumerate(("R", "S", "W")):
        axes[0, 0].plot(t, observations[:, k], label=label)
        axes[0, 1].plot(t, observations[:, 3 + k], label=label)
    axes[0, 0].set_ylabel("position error [m]")
    axes[0, 1].set_ylabel("relative velocity [m/s]")
    axes[1, 0].plot(t[1:], [i["slosh_force_norm"] for i in infos])
    axes[1, 0].set_ylabel("slosh force |F| [N]")
    terms = [name for name in infos[0] if name.startswith("reward_")]
    for name in terms:
        axes[1, 1].plot(t[1:], [i[name] for i in infos], label=name[len("reward_"):])
    axes[1, 1].set_ylabel("reward terms per step (symlog)")
    axes[1, 1].set_yscale("symlog", linthresh=1.0)  # the end bonus dwarfs the per-step terms
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in (axes[0, 0], axes[0, 1], axes[1, 1]):
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("step")
    who = "MPC-only controller" if args.mpc else "random actions"
    fig.suptitle(f"docking, fill {args.fill}, seed {args.seed}, {who}: {infos[-1]['outcome_name']} after "
                 f"{len(infos)} steps, return {rewards.sum():.1f}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"{who}: {infos[-1]['outcome_name']} after {len(infos)} steps, return {rewards.sum():.2f}; wrote {args.out}")


if __name__ == "__main__":
    main()
