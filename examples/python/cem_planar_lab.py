"""A linear policy for the planar lab platform found by the cross-entropy method, numpy only.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cem_planar_lab.py

Task `planar_lab` (standalone RL on the 3-DOF Zero-G lab platform): the observation is the pose
error, sin/cos of the heading, the velocity and the previous action; the action the normalised
body wrench in [-1, 1]^3. The policy is action = clip(W obs + b, -1, 1) (36 numbers). Every
candidate is scored by its mean return over the same training seeds (common random numbers,
so candidates are compared on the same starts); the search distribution's mean starts at
zero (no thrust), and each iteration refits a diagonal Gaussian to the best candidates. The
final mean policy is then scored on held-out seeds against the zero policy.

With the defaults (20-s episodes of 200 steps, 20 iterations of 32 candidates on 5 training
seeds, about 650 000 environment steps) it runs in about 10 s on one core and raises the mean
return on 8 held-out seeds from 2623 (zero policy) to 9592 (tests/python/test_examples.py checks
that it at least doubles, on these fixed seeds).
"""
import argparse
import time

import numpy as np

import sloshdock


def make_env(duration):
    """planar_lab in train mode with `duration`-second episodes (10 control steps per second)."""
    return sloshdock.make("planar_lab", train_duration=float(duration))


def episode_return(env, params, seed):
    """The return of the linear policy `params` (W row-major, then b) from the start of `seed`."""
    obs_dim, act_dim = env.observation_space.shape[0], env.action_space.shape[0]
    weights = params[: act_dim * obs_dim].reshape(act_dim, obs_dim)
    bias = params[act_dim * obs_dim:]
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        action = np.clip(weights @ obs + bias, -1.0, 1.0)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += reward
        if terminated or truncated:
            return total


def mean_return(env, params, seeds):
    return float(np.mean([episode_return(env, params, s) for s in seeds]))


def run_cem(iterations=20, population=32, elite=8, train_seeds=(0, 1, 2, 3, 4), test_seeds=tuple(range(100, 108)),
            duration=20.0, initial_std=0.2, rng_seed=0, log=print):
    """Cross-entropy search. Returns a dict with the zero policy's and the found policy's mean
    held-out returns, the per-iteration best and mean-candidate training returns, and the
    parameters."""
    env = make_env(duration)
    size = env.action_space.shape[0] * (env.observation_space.shape[0] + 1)
    rng = np.random.default_rng(rng_seed)
    mean, std = np.zeros(size), np.full(size, initial_std)
    history = []
    for iteration in range(iterations):
        candidates = mean + std * rng.standard_normal((population, size))
        scores = np.array([mean_return(env, c, train_seeds) for c in candidates])
        best = candidates[np.argsort(scores)[-elite:]]
        # Refit, with a small floor on the spread so the search does not collapse early.
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.02
        history.append((float(scores.max()), float(scores.mean())))
        if log:
            log(f"iteration {iteration + 1:2d}: best {scores.max():8.2f}, candidates' mean {scores.mean():8.2f}")
    zero = mean_return(env, np.zeros(size), test_seeds)
    found = mean_return(env, mean, test_seeds)
    return {"zero_return": zero, "found_return": found, "history": history, "params": mean}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--population", type=int, default=32)
    parser.add_argument("--elite", type=int, default=8)
    parser.add_argument("--duration", type=float, default=20.0, help="episode length [s]")
    parser.add_argument("--seed", type=int, default=0, help="seed of the search's own generator")
    args = parser.parse_args()
    start = time.perf_counter()
    result = run_cem(args.iterations, args.population, args.elite, duration=args.duration, rng_seed=args.seed)
    print(f"held-out mean return: zero policy {result['zero_return']:.2f} -> CEM linear policy "
          f"{result['found_return']:.2f} ({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
