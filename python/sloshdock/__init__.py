"""sloshdock from Python: every task as a Gymnasium-style environment, the C++ vector
environment, exported policies, the MPC-only docking controller and the `dock` and `eval` jobs.

Use Debian's interpreter (it has numpy) on the build tree:

    PYTHONPATH=build/python /usr/bin/python3 -c "import sloshdock; print(sloshdock.task_names())"

The environments follow Gymnasium's API (reset(seed, options) -> (obs, info), step(action) ->
(obs, reward, terminated, truncated, info)). When the `gymnasium` package is importable they
subclass gymnasium.Env and use gymnasium.spaces.Box, so that Stable-Baselines3 takes them as they
are; otherwise `sloshdock.Box` is a small stand-in with the same attributes. Bad input raises
sloshdock.InputError, a ValueError carrying the CLI's one-line message.
"""

import csv
import io
import json
import os
import shutil
import tempfile

import numpy as np

from . import _sloshdock as _core
from ._sloshdock import InputError

__all__ = ["Box", "Env", "InputError", "MpcController", "Policy", "VectorEnv", "derive_seed", "dock",
           "evaluate", "load_policy", "make", "simulate", "task_names", "HAVE_GYMNASIUM"]

# The shipped models/ of the build's source tree, unless the user points elsewhere (the C++
# library reads SLOSHDOCK_DATA_DIR; eval/data_paths.h).
if not os.environ.get("SLOSHDOCK_DATA_DIR") and os.path.isdir(os.path.join(_core.source_dir, "models")):
    os.environ["SLOSHDOCK_DATA_DIR"] = _core.source_dir

try:  # the real package when the user has installed it (not packaged for Debian)
    import gymnasium as _gymnasium
    from gymnasium.spaces import Box

    HAVE_GYMNASIUM = True
    _EnvBase = _gymnasium.Env
except ImportError:
    HAVE_GYMNASIUM = False
    _EnvBase = object

    class Box:
        """A box space low <= x <= high (gymnasium.spaces.Box's attributes, without gymnasium)."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            self.dtype = np.dtype(dtype)
            if shape is None:
                shape = np.shape(low)
            self.shape = tuple(int(n) for n in shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
            self.np_random = np.random.default_rng(seed)

        def seed(self, seed=None):
            self.np_random = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            """Uniform inside finite bounds; normal (or shifted exponential) along infinite ones."""
            low, high = self.low, self.high
            finite = np.isfinite(low) & np.isfinite(high)
            sample = np.empty(self.shape, dtype=self.dtype)
            sample[finite] = self.np_random.uniform(low[finite], high[finite])
            below = np.isfinite(low) & ~np.isfinite(high)
            above = ~np.isfinite(low) & np.isfinite(high)
            free = ~np.isfinite(low) & ~np.isfinite(high)
            sample[below] = low[below] + self.np_random.exponential(size=int(below.sum()))
            sample[above] = high[above] - self.np_random.exponential(size=int(above.sum()))
            sample[free] = self.np_random.normal(size=int(free.sum()))
            return sample

        def contains(self, x):
            x = np.asarray(x)
            return bool(x.shape == self.shape and np.all(x >= self.low) and np.all(x <= self.high))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def task_names():
    """The task names make() accepts."""
    return list(_core.task_names())


def derive_seed(seed, index):
    """The seed copy `index` of a VectorEnv reset with `seed` starts from (SplitMix64)."""
    return _core.derive_seed(seed, index)


def _overrides_json(overrides):
    """make()'s keyword arguments as a task file's sections: a dict is a section (merged key by
    key into the file's), a plain value a key of the `task:` section (fill=0.5 -> task.fill)."""
    if not overrides:
        return ""
    sections = {}
    for key, value in overrides.items():
        if isinstance(value, dict):
            sections.setdefault(key, {}).update(value)
        else:
            sections.setdefault("task", {})[key] = value

    def plain(value):
        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
        raise InputError(f"make(): keyword value {value!r} is not a number, string, bool, list or dict")

    return json.dumps(sections, default=plain)


def _config_path(config):
    return "" if config is None else os.fspath(config)


class Env(_EnvBase):
    """One sloshdock task with Gymnasium's API. Made by sloshdock.make()."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, task, config=None, **overrides):
        self._core = _core.Env(task, _config_path(config), _overrides_json(overrides))
        self.task_name = self._core.name
        self.observation_space = Box(self._core.observation_low, self._core.observation_high, dtype=np.float64)
        self.action_space = Box(self._core.action_low, self._core.action_high, dtype=np.float64)
        self.info_names = tuple(self._core.info_names)
        self.max_episode_steps = self._core.max_episode_steps
        # Where the observation carries the MPC-only guide action (docking_mpc, planar_lab_mpc), else -1.
        self.guide_action_offset = self._core.guide_action_offset

    def reset(self, *, seed=None, options=None):
        """Starts an episode; with a seed the task's generator is re-seeded first (as the C++
        Task::Reset). Returns (obs, info)."""
        if options:
            raise InputError(f"reset(): options {sorted(options)} are not used by task '{self.task_name}' "
                             "(settings go to make())")
        if HAVE_GYMNASIUM:
            super().reset(seed=seed)
        if seed is not None:
            seed = int(seed)
            if seed < 0:
                raise InputError(f"reset(): seed = {seed} must be >= 0")
        obs = self._core.reset(seed)
        return obs, {}

    def step(self, action):
        """Applies `action` (shape action_space.shape; values outside the bounds are clipped).
        info holds every info value of the task (reward terms, contact metrics) and
        'outcome_name' (docking: 'running', 'docked', 'keep_out', ...)."""
        obs, reward, terminated, truncated, values, outcome = self._core.step(np.asarray(action, dtype=np.float64))
        info = dict(zip(self.info_names, values.tolist()))
        info["outcome_name"] = outcome
        return obs, reward, terminated, truncated, info

    def get_state(self):
        """The whole time-varying state as bytes (Task::SaveState)."""
        return self._core.save_state()

    def set_state(self, state):
        """Restores get_state()'s bytes; the episode continues bit-identically."""
        self._core.load_state(bytes(state))

    @property
    def config_yaml(self):
        """The resolved task settings as a task YAML file."""
        return self._core.config_yaml

    def close(self):
        pass

    def __repr__(self):
        return f"<sloshdock.Env {self.task_name}>"


def make(task, config=None, **overrides):
    """A task as an environment: make("docking_mpc", fill=0.5), make("planar_lab",
    config="configs/tasks/planar_lab.yaml"), make("docking", reward={"impulse": 0}).

    Plain keywords are keys of the task file's `task:` section; dict keywords are whole sections
    (task, reward, tank, mpc, ...), merged into `config`'s. Unknown tasks and keys, and values out
    of range, raise InputError (a ValueError) naming them."""
    return Env(task, config=config, **overrides)


class VectorEnv:
    """`num_envs` copies of a task stepped together by C++ threads (tasks/vector_env.h), with
    batched numpy observations, rewards and flags.

    Autoreset follows Gymnasium's same-step convention (gymnasium 0.26-0.29 vector envs): when copy
    i ends in step(), the returned obs[i] is already the first observation of its next episode;
    the last one is in info["final_observation"][i] (mask info["_final_observation"]). Copy i is
    seeded with derive_seed(seed, i) by reset(seed=seed) (seed 0 when the first reset has none),
    so it equals a single env reset with that seed and stepped with the same actions."""

    def __init__(self, task, num_envs, threads=1, config=None, **overrides):
        self._core = _core.VectorEnv(task, int(num_envs), int(threads), _config_path(config),
                                     _overrides_json(overrides))
        self.num_envs = int(num_envs)
        self.task_name = task
        self.info_names = tuple(self._core.info_names)
        self.single_observation_space = Box(self._core.observation_low, self._core.observation_high, dtype=np.float64)
        self.single_action_space = Box(self._core.action_low, self._core.action_high, dtype=np.float64)
        self.observation_space = Box(np.tile(self._core.observation_low, (self.num_envs, 1)),
                                     np.tile(self._core.observation_high, (self.num_envs, 1)), dtype=np.float64)
        self.action_space = Box(np.tile(self._core.action_low, (self.num_envs, 1)),
                                np.tile(self._core.action_high, (self.num_envs, 1)), dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        """Resets every copy; returns (obs of shape (num_envs, obs_dim), info)."""
        if options:
            raise InputError(f"VectorEnv.reset(): options {sorted(options)} are not used")
        if seed is not None and int(seed) < 0:
            raise InputError(f"VectorEnv.reset(): seed = {seed} must be >= 0")
        return self._core.reset(None if seed is None else int(seed)), {}

    def step(self, actions):
        """Steps every copy with its row of `actions` (num_envs x action_dim). Returns (obs,
        rewards, terminated, truncated, info), info holding one array per info value."""
        obs, rewards, terminated, truncated, values, final = self._core.step(np.asarray(actions, dtype=np.float64))
        info = {name: values[:, j] for j, name in enumerate(self.info_names)}
        if final is not None:
            ended = terminated | truncated
            final_observation = np.empty(self.num_envs, dtype=object)
            for i in range(self.num_envs):
                final_observation[i] = final[i] if ended[i] else None
            info["final_observation"] = final_observation
            info["_final_observation"] = ended
        return obs, rewards, terminated, truncated, info

    def close(self):
        pass


class Policy:
    """An exported policy (policy.pt) as a callable: action = policy(obs) for one observation,
    actions = policy(batch) for an (N, obs_dim) batch. The CLI's inference path (rl::Policy::Act:
    deterministic, portable across x86-64 processors)."""

    def __init__(self, path):
        if not hasattr(_core, "Policy"):
            raise InputError(f"policy '{os.fspath(path)}' cannot be loaded: this build has no RL "
                             "(build with SLOSHDOCK_WITH_TORCH=ON)")
        self._core = _core.Policy(os.fspath(path))
        self.path = os.fspath(path)
        self.algorithm = self._core.algorithm
        self.task_name = self._core.task_name
        self.observation_dim = self._core.observation_dim
        self.action_dim = self._core.action_dim

    def __call__(self, observation):
        return self._core.act(np.asarray(observation, dtype=np.float64))

    def __repr__(self):
        return f"<sloshdock.Policy {self.algorithm} on {self.task_name} from {self.path}>"


def load_policy(path):
    """Loads an exported policy; raises InputError for a missing, truncated or foreign file."""
    return Policy(path)


class MpcController:
    """The MPC-only docking controller flying a `docking` environment (task.action_mode wrench):
    controller() returns the normalised body wrench for the environment's current state, which
    it reads directly (as `sloshdock dock --controller mpc` does; the observation is not enough
    for the planner). It re-plans on the schedule of the config's mpc section and follows new
    episodes and set_state() by itself.

        env = sloshdock.make("docking", mode="test", fill=0.5, action_mode="wrench")
        mpc = sloshdock.MpcController(env)
        obs, info = env.reset(seed=1)
        while True:
            obs, reward, terminated, truncated, info = env.step(mpc())
            if terminated or truncated: break
    """

    def __init__(self, env):
        core_env = getattr(getattr(env, "unwrapped", env), "_core", None)
        if not isinstance(core_env, _core.Env):
            raise InputError("MpcController: expected an environment of sloshdock.make('docking', ...)")
        self._core = _core.MpcController(core_env)

    def __call__(self, observation=None):
        return self._core.act()


def _read_csv_columns(text):
    """A CSV text as a dict of numpy arrays, one per column: int64 when every cell is an
    integer, float64 when every cell is a number (empty cells: NaN), else str."""
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    columns = {}
    for j, name in enumerate(header):
        cells = np.array([row[j] for row in body], dtype=str)
        try:
            columns[name] = cells.astype(np.int64)
            continue
        except ValueError:
            pass
        try:
            columns[name] = np.where(cells == "", "nan", cells).astype(np.float64)
        except ValueError:
            columns[name] = cells
    return columns


def simulate(config, with_summary=False):
    """The open-loop run of `sloshdock simulate --config CONFIG` (tanker or planar platform, the
    same library code): history.csv's columns as a dict of numpy arrays (time, x_rsw, ...), and
    with with_summary=True also summary.json as a dict. A run that ends on a non-finite state
    raises InputError with the CLI's message."""
    history, summary, failure = _core.simulate(os.fspath(config))
    if failure:
        raise InputError(failure)
    columns = _read_csv_columns(history)
    return (columns, json.loads(summary)) if with_summary else columns


def dock(method="mpc", fill=None, seed=1, episodes=1, config=None, policy=None, task_config=None,
         models_dir=None, faults=None, slosh_table=None, threads=1, fdir=None):
    """Docking episodes as `sloshdock dock --method METHOD` flies them (the same job): `method`
    is mpc (the MPC-only controller with `config`, default the built-in configs/mpc_docking.yaml)
    or a shipped model (models/docking/METHOD/policy.pt, or under models_dir); `policy` flies a
    given policy.pt instead. One episode per fill (a number or a list; default the config's) and
    seed seed .. seed + episodes - 1. `faults` is a YAML file whose faults section the truth flies
    (`--faults`), `slosh_table` an equivalent-pendulum table CSV or builtin: keyword for the
    vehicle (`--slosh-table`), `threads` the worker threads (the results do not depend on it),
    `fdir` True or False the thruster fault detection and isolation (`--fdir on|off`; None: the
    config's, on).
    Returns episodes.csv's columns for these episodes (the rows `sloshdock eval` writes), as a
    dict of numpy arrays."""
    if fill is None:
        fills = []
    else:
        fills = [float(f) for f in np.atleast_1d(fill)]
    text = _core.dock_csv(method, _config_path(config), "" if policy is None else os.fspath(policy),
                          "" if task_config is None else os.fspath(task_config), fills, int(seed), int(episodes),
                          "" if models_dir is None else os.fspath(models_dir),
                          "" if faults is None else os.fspath(faults),
                          "" if slosh_table is None else os.fspath(slosh_table), _fdir_word(fdir), int(threads))
    return _read_csv_columns(text)


def _fdir_word(fdir):
    """`fdir` (None, True, False) as the CLI's --fdir word ("", "on", "off")."""
    if fdir is None:
        return ""
    if not isinstance(fdir, bool):
        raise InputError(f"fdir = {fdir!r} is not allowed: allowed True, False or None")
    return "on" if fdir else "off"


def evaluate(task="docking", methods=None, runs=1000, fills=None, seed=5000, threads=2, models_dir=None,
             out_dir=None, slosh_table=None, faults=None, fdir=None):
    """The Monte Carlo of `sloshdock eval` (the same library code): every method on the same
    episodes (docking: `slosh_table`, `faults` and `fdir` as `--slosh-table`, `--faults` and
    `--fdir`; fdir True, False or None). Returns (episodes, summary): episodes.csv as a dict of numpy arrays, summary.json
    as a dict. With out_dir the files (episodes.csv, summary.json, table.md, timing.json,
    histories/) are kept there; otherwise in a temporary folder that is removed."""
    if isinstance(methods, (list, tuple)):
        methods = ",".join(methods)
    if isinstance(fills, (list, tuple, np.ndarray)):
        fills = ",".join(repr(float(f)) for f in fills)
    elif fills is not None:
        fills = repr(float(fills))
    folder = os.fspath(out_dir) if out_dir is not None else tempfile.mkdtemp(prefix="sloshdock_eval_")
    try:
        _core.run_evaluation(task, methods or "", int(runs), fills or "", int(seed), int(threads),
                             "" if models_dir is None else os.fspath(models_dir), folder,
                             "" if slosh_table is None else os.fspath(slosh_table),
                             "" if faults is None else os.fspath(faults), _fdir_word(fdir))
        with open(os.path.join(folder, "episodes.csv")) as f:
            episodes = _read_csv_columns(f.read())
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
    finally:
        if out_dir is None:
            shutil.rmtree(folder, ignore_errors=True)
    return episodes, summary
