"""Gymnasium wrappers for the suspension environments."""

from __future__ import annotations

import gymnasium as gym

from .._checks import ParameterError
from .policies import make_policy
from .suspension import SuspensionEnv


class RelativeToPassive(gym.Wrapper):
    """Reward relative to the passive car on the same road: ``r_t - r_t^passive``.

    A twin of the environment (the same validated spec) drives the same road in lockstep under the passive policy
    (zero active force, or the passive damping ``cs`` of a semi-active damper), and each step's reward is the
    wrapped environment's minus the twin's; ``info["reward_passive"]`` holds the twin's. The passive car's reward
    does not depend on the policy's actions, so the return differs from the plain one by a policy-independent
    amount and the optimal policy is the same. What cancels is the road's share of the reward, which dominates
    its spread across episodes (the passive quarter car's return on an ISO class C road at 30 m/s is 12 times
    that on a class B road at 10 m/s): common random numbers, a variance reduction for training. Observations,
    actions, episode end and ``info["episode_metrics"]`` are the wrapped environment's.

    Raises:
        ParameterError: If the spec randomizes vehicle parameters (``vehicle.randomize``): the twin could not drive
            the same vehicle.
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        base = env.unwrapped
        if not isinstance(base, SuspensionEnv):
            raise ParameterError(f"RelativeToPassive wraps a vv_mujoco SuspensionEnv, got {type(base).__name__}")
        if base.config.vehicle.randomize:
            raise ParameterError("RelativeToPassive needs a spec without vehicle.randomize (got "
                                 f"{base.config.vehicle.randomize}): the passive twin would drive another car")
        self.twin = SuspensionEnv(base.config, episode_metrics=False)
        self._passive = make_policy("passive", self.twin)
        self._twin_obs = None

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        same_road = dict(options or {})
        if info["road_seed"] is not None:
            same_road.update(road_seed=info["road_seed"], road_class=info["road_class"], speed=info["speed"])
        self._twin_obs, _ = self.twin.reset(options=same_road)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._twin_obs, passive, *_ = self._passive.step(self.twin, self._twin_obs)
        info["reward_passive"] = passive
        return obs, reward - passive, terminated, truncated, info

    def close(self):
        self.twin.close()
        super().close()
