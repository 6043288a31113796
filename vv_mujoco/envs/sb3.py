"""A stable-baselines3 ``VecEnv`` on the native batched cars: what ``make_vec_env`` builds, in one rollout per step.

:class:`NativeVecEnv` gives stable-baselines3 exactly what ``make_vec_env(env_id, n_envs, seed=seed,
wrapper_class=RelativeToPassive or None)`` gives (a ``DummyVecEnv`` of ``Monitor``-wrapped environments, each
seeded ``seed + i`` at its first reset): the same observations, float32 rewards, dones, and infos with
``TimeLimit.truncated``, ``terminal_observation`` and the ``Monitor`` episode record, reset in the same step as
the episode ends. With ``relative_to_passive`` a passive twin of every car drives the same road in the same batch,
and each reward is the car's minus its twin's (:class:`~vv_mujoco.envs.wrappers.RelativeToPassive`). Importing
this module needs stable-baselines3 (the ``rl`` extra).
"""

from __future__ import annotations

import os
import time

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .._checks import ParameterError
from .core import Cars
from .spec import load_spec
from .suspension import UnitBox, check_action, step_info

__all__ = ["NativeVecEnv"]


class NativeVecEnv(VecEnv):
    """``n_envs`` cars of one spec as a stable-baselines3 ``VecEnv`` (same-step autoreset, as ``DummyVecEnv``).

    Parameters
    ----------
    spec : str, path, dict or EnvConfig
        A registered id, spec name or file, or a parsed spec.
    n_envs : int
        Number of cars, >= 1.
    overrides : dict, optional
        Spec tables merged before validation.
    relative_to_passive : bool
        Reward each car relative to a passive twin on the same road (twins are refused for specs that randomize
        the vehicle, as by ``RelativeToPassive``).
    road_seeds : sequence of int, optional
        As for :class:`~vv_mujoco.envs.suspension.SuspensionEnv`.
    nthread : int, optional
        Rollout worker threads (default: the number of CPUs).
    """

    def __init__(self, spec, n_envs: int, *, overrides: dict | None = None, relative_to_passive: bool = False,
                 road_seeds=None, nthread: int | None = None):
        config = load_spec(_spec_name(spec), overrides=overrides)
        if relative_to_passive and config.vehicle.randomize:
            raise ParameterError("relative_to_passive needs a spec without vehicle.randomize (got "
                                 f"{config.vehicle.randomize}): the passive twin would drive another car")
        self.config, self.relative, self.render_mode = config, bool(relative_to_passive), None
        n = int(n_envs)
        total = 2 * n if self.relative else n
        self.cars = Cars(config, total, nthread=min(nthread or os.cpu_count() or 1, total))
        clip = config.observation.clip
        super().__init__(n, spaces.Box(-clip, clip, (self.cars.observation.size,), np.float32),
                         UnitBox(-1.0, 1.0, (self.cars.nc,), np.float32))
        self.road_seeds = None if road_seeds is None else [int(s) for s in road_seeds]
        self._rngs = [None] * n
        self._episodes = np.zeros(n, dtype=int)
        self._started = np.zeros(n)
        self._lengths = np.zeros(n, dtype=int)
        self._twins = np.arange(n, total)
        self._passive = None
        if self.relative:
            self._passive = np.zeros((n, self.cars.nc)) if config.actuator.active else np.array(
                [[c.cs for c in self.cars.layout.corners]] * n)
        self.actions = None

    def _reset_car(self, i: int, seed) -> dict:
        if seed is not None or self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(seed)
        road_seed = None if self.road_seeds is None else self.road_seeds[self._episodes[i] % len(self.road_seeds)]
        _, info = self.cars.reset(i, self._rngs[i], road_seed, None)
        self._episodes[i] += 1
        self._started[i], self._lengths[i] = time.time(), 0
        if self.relative:  # the twin drives the same road (its own RNG draws nothing: the road seed fixes it all)
            same = {"road_seed": info["road_seed"], "road_class": info["road_class"], "speed": info["speed"]}
            self.cars.reset(int(self._twins[i]), seeding.np_random()[0], None, same)
        return dict(info)

    def reset(self):
        for i in range(self.num_envs):
            self.reset_infos[i] = self._reset_car(i, self._seeds[i])
        self._reset_seeds()
        self._reset_options()
        return self.cars.obs[:self.num_envs].copy()

    def step_async(self, actions: np.ndarray) -> None:
        self.actions = actions

    def step_wait(self):
        n = self.num_envs
        a = check_action(self.actions, (n, self.cars.nc))
        controls = self.cars.commands(a, np.arange(n))
        if self.relative:
            controls = np.vstack([controls, self.cars.controls_of(self._passive, self._twins)])
        outcome = self.cars.advance(controls)
        plain = outcome["reward"][:n]
        rewards = (plain - outcome["reward"][n:] if self.relative else plain).astype(np.float32)
        dones = outcome["terminated"][:n] | outcome["truncated"][:n]
        obs = self.cars.obs[:n].copy()
        values = self.cars.step_values(outcome)
        infos = []
        self._lengths += 1
        for i in range(n):
            info = step_info(outcome, values, i)
            if self.relative:
                info["reward_passive"] = float(outcome["reward"][n + i])
            terminated, truncated = bool(outcome["terminated"][i]), bool(outcome["truncated"][i])
            info["TimeLimit.truncated"] = truncated and not terminated
            if dones[i]:
                info["episode_metrics"] = self.cars.summary(i, bool(outcome["diverged"][i]))
                info["episode"] = {"r": round(float(self.cars.returns[i]), 6), "l": int(self._lengths[i]),
                                   "t": round(time.time() - self._started[i], 6)}
                info["terminal_observation"] = obs[i].copy()
                self.reset_infos[i] = self._reset_car(i, None)
                obs[i] = self.cars.obs[i]
            infos.append(info)
        return obs, rewards, dones, infos

    def close(self) -> None:
        self.cars.close()

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        raise ParameterError(f"NativeVecEnv has no per-car attribute {attr_name!r} to set")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        raise ParameterError(f"NativeVecEnv has no per-car method {method_name!r}")

    def env_is_wrapped(self, wrapper_class, indices=None) -> list:
        """Each car records what ``Monitor`` records (``info["episode"]``); it is wrapped by nothing else."""
        from stable_baselines3.common.monitor import Monitor

        return [wrapper_class is Monitor for _ in self._get_indices(indices)]


def _spec_name(spec):
    """A registered Gymnasium id's spec (its ``spec`` keyword), else ``spec`` itself."""
    import gymnasium as gym

    if isinstance(spec, str) and spec in gym.registry:
        return gym.registry[spec].kwargs["spec"]
    return spec
