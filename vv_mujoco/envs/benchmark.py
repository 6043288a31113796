"""The active-suspension benchmark: controllers scored on the linear-quadratic tasks against the task's optimum.

On an ``lq`` task (``reward.kind = "lq"``, the ``...ActiveLQ*-v0`` ids) the mean cost per step of a policy is an estimate
of its expected quadratic cost ``J``, and the task's optimum ``J_opt`` is known
(:func:`~vv_mujoco.envs.optimum.lq_optimum`: the LQR, or the preview LQR when the road ahead is observed). A policy is
scored by the **fraction of the optimal improvement** it reaches over the passive car on the same roads,

.. math::  f = \\frac{1 - J / J_{passive}}{1 - J_{opt} / J_{passive}^{twin}},

1 for the optimum and 0 for the passive car, with the measured ratio ``J / J_passive`` of each road (the realization
cancels) over the twin's optimal ratio. Each condition (road class, speed) runs on held-out road seeds
(``TRAIN_ROAD_SEEDS`` and up); means carry 95 % confidence intervals over the seeds (Student's t).

Baselines: the passive car; skyhook, groundhook and a 50/50 hybrid, each with the gain that minimizes the task's
expected cost on the twin (:func:`vv_mujoco.control.tuned_hook`); the LQR; the preview LQR where the road ahead is
observed. Any other policy (a trained SB3 model: :func:`~vv_mujoco.envs.policies.as_policy`) is scored the same
way. Suites: ``linear``, ISO 8608 classes B and C at 10, 20 and 30 m/s, no events (Tseng & Hrovat 2015, Vehicle
System Dynamics 53(7):1034-1062, on scoring suspension controllers against their optimum).
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from scipy import stats

from .. import control
from .._checks import ParameterError, one_of
from .optimum import lq_optimum, task_road
from .policies import ControllerPolicy, make_policy
from .spec import TRAIN_ROAD_SEEDS

__all__ = ["SUITES", "SKIP_SECONDS", "Score", "baselines", "score"]

SUITES = {"linear": {"classes": ("B", "C"), "speeds": (10.0, 20.0, 30.0)}}
"""The benchmark's suites: road classes and speeds [m/s] of each."""

SKIP_SECONDS = 2.0
"""Start of each episode left out of its cost [s] (the transient from rest onto the road)."""


@dataclass(frozen=True)
class Score:
    """One policy on one condition: mean cost per step ``cost`` [m^2/s^4] and fraction of the optimal improvement
    ``fraction`` [-], each with the half-width of its 95 % confidence interval over ``seeds`` roads; ``expected`` the
    twin's expected cost of a linear policy (NaN for others); ``optimum`` and ``passive`` the task's analytic costs."""

    env_id: str
    road_class: str
    speed: float
    policy: str
    cost: float
    cost_ci: float
    fraction: float
    fraction_ci: float
    expected: float
    optimum: float
    passive: float
    seeds: int


def baselines(env, road_class: str, speed: float) -> dict:
    """The benchmark's baselines for one condition, name -> (policy, the twin's expected cost or NaN)."""
    base = env.unwrapped
    config = base.config
    vehicle = config.vehicle.make()
    psd, tracks = task_road(config, road_class)
    lqr = control.LQR(vehicle, config.reward.lq)
    rest = np.zeros((lqr.nc, lqr.nq))
    out = {"passive": (make_policy("passive", env), lqr.expected_cost(psd, speed, passive=True, tracks=tracks))}
    for name, alpha in (("skyhook", 1.0), ("hybrid", 0.5), ("groundhook", 0.0)):
        hook = control.tuned_hook(vehicle, alpha, psd, speed, weights=config.reward.lq, tracks=tracks)
        gain = np.hstack([rest, hook.velocity_gain()])
        out[name] = (ControllerPolicy(hook, name), lqr.expected_cost(psd, speed, gain=gain, tracks=tracks))
    out["lqr"] = (make_policy("lqr", env), lqr.expected_cost(psd, speed, tracks=tracks))
    if config.observation.preview_points:
        out["preview_lqr"] = (make_policy("preview_lqr", env), lq_optimum(config, road_class, speed))
    return out


def _episode_cost(env, policy, road_class: str, speed: float, road_seed: int) -> float:
    obs, _ = env.reset(seed=road_seed, options={"road_class": road_class, "speed": speed, "road_seed": road_seed})
    base = env.unwrapped
    skip = int(round(SKIP_SECONDS / base.dt))
    rewards = []
    for k in range(base.max_episode_steps):
        obs, reward, terminated, truncated, _ = policy.step(env, obs)
        if k >= skip:
            rewards.append(reward)
        if terminated or truncated:
            break
    return -float(np.mean(rewards))


def _subset(name: str, chosen, allowed) -> tuple:
    if chosen is None:
        return tuple(allowed)
    chosen = tuple(chosen)
    if not chosen or any(c not in allowed for c in chosen):
        raise ParameterError(f"{name} must be a non-empty subset of the suite's {list(allowed)}, got {list(chosen)}")
    return chosen


def _mean_ci(values) -> tuple[float, float]:
    values = np.asarray(values, dtype=float)
    if values.size < 2:
        return float(values.mean()), float("nan")
    return float(values.mean()), float(stats.t.ppf(0.975, values.size - 1) * values.std(ddof=1) / np.sqrt(values.size))


def score(env_id: str, policies=None, *, suite: str = "linear", seeds: int = 5, episode_seconds: float = 10.0,
          classes=None, speeds=None, progress=None) -> list:
    """Score the baselines (and ``policies``, name -> policy) on every condition of a suite.

    Parameters
    ----------
    env_id : str
        A registered ``lq`` task (``vv_mujoco/...LQ-v0``).
    policies : dict, optional
        More policies to score, name -> object with ``step(env, obs)`` (:mod:`vv_mujoco.envs.policies`).
    suite : str
        A key of :data:`SUITES`.
    seeds : int
        Held-out roads per condition (road seeds ``TRAIN_ROAD_SEEDS + i``), >= 2.
    episode_seconds : float
        Episode length [s], longer than :data:`SKIP_SECONDS`.
    classes, speeds : sequence, optional
        A subset of the suite's road classes and speeds [m/s] (default all of them).
    progress : callable, optional
        Called with each :class:`Score` as it is computed.

    Returns
    -------
    list of Score
    """
    conditions = SUITES[one_of("suite", suite, set(SUITES))]
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) or seeds < 2:
        raise ParameterError(f"seeds must be an int >= 2 (a confidence interval needs two roads), got {seeds!r}")
    if not episode_seconds > SKIP_SECONDS:
        raise ParameterError(f"episode_seconds must exceed SKIP_SECONDS = {SKIP_SECONDS} s, got {episode_seconds!r}")
    env = gym.make(env_id, overrides={"timing": {"episode_seconds": float(episode_seconds)}},
                   disable_env_checker=True)
    config = env.unwrapped.config
    if config.reward.kind != "lq":
        raise ParameterError(f"{env_id} is not an lq task (reward.kind = {config.reward.kind!r})")
    road_seeds = [TRAIN_ROAD_SEEDS + i for i in range(int(seeds))]
    out = []
    for road_class in _subset("classes", classes, conditions["classes"]):
        for speed in _subset("speeds", speeds, conditions["speeds"]):
            optimum = lq_optimum(config, road_class, speed)
            candidates = baselines(env, road_class, speed)
            candidates.update({name: (policy, float("nan")) for name, policy in (policies or {}).items()})
            passive = candidates["passive"][1]
            costs = {name: [_episode_cost(env, policy, road_class, speed, s) for s in road_seeds]
                     for name, (policy, _) in candidates.items()}
            for name, (_, expected) in candidates.items():
                ratio = np.array(costs[name]) / np.array(costs["passive"])
                cost, cost_ci = _mean_ci(costs[name])
                fraction, fraction_ci = _mean_ci((1.0 - ratio) / (1.0 - optimum / passive))
                row = Score(env_id, road_class, float(speed), name, cost, cost_ci, fraction, fraction_ci,
                            float(expected), optimum, passive, len(road_seeds))
                out.append(row)
                if progress is not None:
                    progress(row)
    env.close()
    return out
