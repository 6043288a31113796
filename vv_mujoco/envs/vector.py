"""A native vector environment: N cars of one spec advanced by one ``mujoco.rollout`` call per control step.

``vv_mujoco.make_vec(env_id, num_envs=N)`` returns a :class:`SuspensionVectorEnv`, a ``gymnasium.vector.VectorEnv``
with Gymnasium 1.x's next-step autoreset: the step after an episode ends resets that car and returns its first
observation, reward 0 and no termination. Each car's arithmetic does not depend on the others (one matrix product
per car, see :mod:`vv_mujoco.envs.core`), so sub-environment i gives, bit for bit, what a single
:class:`~vv_mujoco.envs.suspension.SuspensionEnv` seeded ``seed + i`` gives in a ``gymnasium.vector.SyncVectorEnv``.
"""

from __future__ import annotations

import os

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from .._checks import ParameterError
from .core import Cars
from .reward import TERMS
from .spec import load_spec
from .suspension import UnitBox, check_action

__all__ = ["SuspensionVectorEnv", "seeds_of"]

_STEP_KEYS = tuple(f"reward_{t}" for t in TERMS) + ("accel_rms_step", "travel_max")
_FLAG_KEYS = ("bump_stop_strike", "diverged")


def seeds_of(seed, n: int) -> list:
    """Per-car seeds as Gymnasium's vector environments take them: None, an int (``seed + i``) or a list of n."""
    if seed is None or isinstance(seed, (int, np.integer)):
        return [None if seed is None else int(seed) + i for i in range(n)]
    seeds = list(seed)
    if len(seeds) != n:
        raise ValueError(f"seeds must be None, an int or a list of {n}, got {len(seeds)} seeds")
    return seeds


class SuspensionVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` cars of one spec in one batched rollout per step (Gymnasium 1.x, next-step autoreset).

    Parameters
    ----------
    spec : str, path, dict or EnvConfig
        As for :class:`~vv_mujoco.envs.suspension.SuspensionEnv` (a registered id resolves to its spec).
    num_envs : int
        Number of cars, >= 1.
    nthread : int, optional
        Rollout worker threads (default: the number of CPUs, at most ``num_envs``; 0: the calling thread).
    road_seeds : sequence of int, optional
        As for SuspensionEnv: each car drives these road seeds in turn.
    overrides : dict, optional
        Spec tables merged before validation.
    episode_metrics : bool
        Compute each episode's ride metrics at its end (``info["episode_metrics"]``).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, spec, num_envs: int, *, nthread: int | None = None, road_seeds=None,
                 overrides: dict | None = None, episode_metrics: bool = True):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ParameterError(f"num_envs must be an int >= 1, got {num_envs!r}")
        self.config = load_spec(spec, overrides=overrides)
        self.num_envs = int(num_envs)
        if nthread is None:
            nthread = min(os.cpu_count() or 1, self.num_envs)
        self.cars = Cars(self.config, self.num_envs, nthread=nthread, episode_metrics=episode_metrics)
        nc = self.cars.nc
        clip = self.config.observation.clip
        self.single_action_space = UnitBox(-1.0, 1.0, (nc,), np.float32)
        self.single_observation_space = spaces.Box(-clip, clip, (self.cars.observation.size,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.road_seeds = None if road_seeds is None else [int(s) for s in road_seeds]
        self._rngs = [None] * self.num_envs
        self._episodes = np.zeros(self.num_envs, dtype=int)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self.observation_names = self.cars.observation.names

    def _reset_car(self, i: int, options: dict | None) -> dict:
        if self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random()
        road_seed = None if self.road_seeds is None else self.road_seeds[self._episodes[i] % len(self.road_seeds)]
        _, info = self.cars.reset(i, self._rngs[i], road_seed, options)
        self._episodes[i] += 1
        return dict(info)

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every car; ``seed`` None, an int (car i gets ``seed + i``) or one per car."""
        super().reset(seed=None)
        infos = {}
        for i, s in enumerate(seeds_of(seed, self.num_envs)):
            if s is not None:
                self._rngs[i], _ = seeding.np_random(s)
            infos = self._add_info(infos, self._reset_car(i, options), i)
        self._autoreset[:] = False
        return self.cars.obs.copy(), infos

    def step(self, actions):
        """Advance every car one control period (cars whose episode ended at the previous step are reset instead)."""
        a = check_action(actions, (self.num_envs, self.cars.nc))
        n = self.num_envs
        rewards, terminated, truncated = np.zeros(n), np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        infos = {}
        ended = np.flatnonzero(self._autoreset)
        if ended.size:
            stepping = np.flatnonzero(~self._autoreset)
            outcome = self.cars.advance(self.cars.commands(a[stepping], stepping), stepping) if stepping.size else None
        else:  # every car steps: the batch's slices, no indexing
            stepping = slice(None)
            outcome = self.cars.advance(self.cars.commands(a))
        if outcome is not None:
            rewards[stepping] = outcome["reward"]
            terminated[stepping], truncated[stepping] = outcome["terminated"], outcome["truncated"]
            infos = self._step_infos(outcome, stepping)
            order = np.arange(n)[stepping]
            for j in np.flatnonzero(outcome["terminated"] | outcome["truncated"]):
                summary = self.cars.summary(int(order[j]), bool(outcome["diverged"][j]))
                infos = self._add_info(infos, {"episode_metrics": summary}, int(order[j]))
        for i in ended:
            infos = self._add_info(infos, self._reset_car(int(i), None), int(i))
        self._autoreset = terminated | truncated
        return self.cars.obs.copy(), rewards, terminated, truncated, infos

    def _step_infos(self, outcome: dict, stepping) -> dict:
        """The per-step info arrays (one value per car, with its ``_key`` mask) of the cars ``stepping``."""
        n = self.num_envs
        values = np.zeros((len(_STEP_KEYS), n))
        values[:len(TERMS), stepping] = -outcome["terms"].T
        extra = self.cars.step_values(outcome)
        for j, key in enumerate(_STEP_KEYS[len(TERMS):], start=len(TERMS)):
            values[j, stepping] = extra[key]
        flags = np.zeros((len(_FLAG_KEYS), n), dtype=bool)
        flags[0, stepping], flags[1, stepping] = outcome["strike"], outcome["diverged"]
        mask = np.zeros(n, dtype=bool)
        mask[stepping] = True
        infos = {}
        for key, row in zip(_STEP_KEYS + _FLAG_KEYS, [*values, *flags]):
            infos[key], infos[f"_{key}"] = row, mask
        return infos

    def close_extras(self, **kwargs):
        self.cars.close()
