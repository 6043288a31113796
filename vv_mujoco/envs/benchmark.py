"""The active-suspension benchmark: controllers scored on the linear-quadratic tasks against the task's optimum, and
on nonlinear suites against each other.

On an ``lq`` task (``reward.kind = "lq"``, the ``...ActiveLQ*-v0`` ids) the mean cost per step of a policy is an
estimate of its expected quadratic cost ``J``. In the ``linear`` suite the task's optimum ``J_opt`` is known
(:func:`~vv_mujoco.envs.optimum.lq_optimum`: the LQR, or the preview LQR when the road ahead is observed), and a
policy is scored by the **fraction of the optimal improvement** it reaches over the passive car on the same roads,

.. math::  f = \\frac{1 - J / J_{passive}}{1 - J_{opt} / J_{passive}^{twin}},

1 for the optimum and 0 for the passive car, with the measured ratio ``J / J_passive`` of each road (the realization
cancels) over the twin's optimal ratio. Every suite also gives the **improvement** ``1 - J / J_passive`` and the
ride metrics of each run. Each condition (road class, speed) runs on held-out road seeds (``TRAIN_ROAD_SEEDS`` and
up); means carry 95 % confidence intervals over the seeds (Student's t).

Suites (:data:`SUITES`):

* ``linear``: ISO 8608 classes B and C at 10, 20 and 30 m/s, no events, no stop reached. The multi-body cars' wheels
  lift off at class C and 20-30 m/s for a few percent of the time, where the task is not linear: :func:`score` warns,
  and each row gives the share (``separation``).
* ``events``: class B at 10 and 20 m/s with a speed hump (7.5 cm x 3.7 m), a pothole (5 cm x 0.6 m), a 3 cm step
  up and an 8 cm x 1 m bump that reaches the stops, 25 m apart from 50 m on.
* ``rough``: classes D and E at 10 and 20 m/s, where wheels lift off.

The nonlinear suites (``events``, ``rough``) put the book's bump stops at every corner (8 cm of travel either way, the
stop's slope 10 ``k_s``; Jazar & Marzbani 2024, §3.3.2, eq. 3.3; the book gives 5-20 ``k_s``) and limit the force
to 0.8 of the least static spring load of a corner (2.9 kN on the passenger quarter car, 1.6 kN on the full car,
about the limits of the ``...Active-v0`` tasks). There the LQR is clipped at the limit and no longer optimal, and no
optimum is known: ``fraction``, ``expected``, ``optimum`` and ``passive`` are NaN.

Baselines: the passive car; skyhook, groundhook and a 50/50 hybrid, each with the gain that minimizes the task's
expected cost on the twin (:func:`vv_mujoco.control.tuned_hook`); the LQR; the clipped-optimal semi-active damper
that follows the LQR within :data:`~vv_mujoco.envs.policies.SEMI_ACTIVE_RANGE`
(:class:`vv_mujoco.control.ClippedOptimal`, commanded as the equivalent active force); the preview LQR where the
road ahead is observed. Any other policy (a trained SB3 model or an ARS linear policy of
:mod:`vv_mujoco.envs.ars`: :func:`~vv_mujoco.envs.policies.as_policy`) is scored the same way (Tseng & Hrovat
2015, Vehicle System Dynamics 53(7):1034-1062, on scoring suspension controllers against their optimum).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np
from scipy import stats

from .. import control
from .._checks import ParameterError, one_of
from ..linear import LinearModel
from ..metrics import ride_metrics
from ..metrics.comfort import first_sample
from ..metrics.vehicle import corner_labels
from ..params import element
from ..plant import SimulationError
from .optimum import lq_optimum, task_road
from .policies import ControllerPolicy, make_policy
from .spec import TRAIN_ROAD_SEEDS

__all__ = ["Suite", "SUITES", "SKIP_SECONDS", "METRICS", "Score", "baselines", "score"]


@dataclass(frozen=True)
class Suite:
    """A benchmark suite: the conditions it scores and what makes the task nonlinear.

    Attributes
    ----------
    classes : tuple of str
        ISO 8608 road classes.
    speeds : tuple of float
        Forward speeds [m/s].
    episode_seconds : float
        Episode length [s] (the default of :func:`score`).
    events : tuple of dict
        ``[[road.events]]`` tables present in every episode (probability 1, fixed sizes and places).
    stops : dict
        ``[vehicle.stops]`` at every corner (empty: none).
    force_ratio : float or None
        Force limit over the least static spring load of a corner [-] (None: the task's own limit).
    """

    classes: tuple
    speeds: tuple
    episode_seconds: float = 10.0
    events: tuple = ()
    stops: dict = field(default_factory=dict)
    force_ratio: float | None = None

    @property
    def linear(self) -> bool:
        """Whether the task stays the linear one whose optimum :func:`~vv_mujoco.envs.optimum.lq_optimum` gives."""
        return not (self.events or self.stops or self.force_ratio)

    def overrides(self, config) -> dict:
        """The spec overrides that make the ``lq`` task ``config`` this suite's."""
        out = {"timing": {"episode_seconds": float(self.episode_seconds)}}
        if self.events:
            out["road"] = {"events": [dict(e) for e in self.events]}
        if self.stops:
            out["vehicle"] = {"stops": dict(self.stops)}
        if self.force_ratio is not None:
            lm = LinearModel(config.vehicle.make())
            loads = lm.static_loads()
            least = min(loads[element("spring", c)] for c in lm.layout.corner_names)
            out["actuator"] = {"force_limit": float(self.force_ratio * least)}
        return out

    def training_overrides(self, config) -> dict:
        """:meth:`overrides` plus the suite's road classes and speed range: the spec overrides that train a policy
        on the suite's conditions (on training roads; the suite scores on held-out ones)."""
        out = self.overrides(config)
        out.setdefault("road", {}).update(classes=list(self.classes), speed=[min(self.speeds), max(self.speeds)])
        return out


_BOOK_STOPS = {"compression": 0.08, "rebound": 0.08, "ratio": 10.0}
_EVENTS = ({"type": "SpeedHump", "height": 0.075, "length": 3.7, "start": 50.0},
           {"type": "Pothole", "depth": 0.05, "length": 0.6, "start": 75.0},
           {"type": "Step", "height": 0.03, "length": 0.2, "start": 100.0},
           {"type": "CosineBump", "height": 0.08, "length": 1.0, "start": 125.0})

SUITES = {"linear": Suite(("B", "C"), (10.0, 20.0, 30.0)),
          "events": Suite(("B",), (10.0, 20.0), 15.0, _EVENTS, _BOOK_STOPS, 0.8),
          "rough": Suite(("D", "E"), (10.0, 20.0), 10.0, (), _BOOK_STOPS, 0.8)}
"""The benchmark's suites by name (the module's docstring describes each)."""

SKIP_SECONDS = 2.0
"""Start of each episode left out of its cost and metrics [s] (the transient from rest onto the road)."""

METRICS = {"a_w": "ISO 2631-1 Wk-weighted CG acceleration r.m.s. [m/s^2]",
           "accel_rms": "unweighted CG acceleration r.m.s. [m/s^2]",
           "vdv": "its vibration dose value [m/s^1.75]",
           "mtvv": "its maximum transient vibration value (1 s) [m/s^2]",
           "travel_rms": "suspension travel r.m.s., largest corner [m]",
           "travel_use": "largest |travel| over limits.bump_stop (8 cm), largest corner [-]",
           "tire_load": "dynamic tire load r.m.s. over the static load, largest corner [-]",
           "separation": "share of the time a wheel is off the road, largest corner [-]",
           "strikes": "bump-stop engagements (compression and rebound), all corners [-]",
           "force_rms": "actuator force r.m.s., largest corner [N]",
           "power": "mean positive actuator power, all corners [W]"}
"""The ride metrics of every :class:`Score` (means over its roads), from :func:`vv_mujoco.metrics.ride_metrics`
after :data:`SKIP_SECONDS`."""


@dataclass(frozen=True)
class Score:
    """One policy on one condition of a suite: mean cost per step ``cost`` [m^2/s^4], the fraction of the optimal
    improvement ``fraction`` [-] (NaN outside the linear suite) and the improvement ``1 - J / J_passive``
    ``improvement`` [-], each with the half-width of its 95 % confidence interval over ``seeds`` roads of
    ``episode_seconds``; ``expected`` the twin's expected cost of a linear policy (NaN for others and outside the
    linear suite); ``optimum`` and ``passive`` the task's analytic costs (NaN outside the linear suite); and the
    means of the ride metrics of :data:`METRICS`."""

    env_id: str
    suite: str
    road_class: str
    speed: float
    policy: str
    cost: float
    cost_ci: float
    fraction: float
    fraction_ci: float
    improvement: float
    improvement_ci: float
    expected: float
    optimum: float
    passive: float
    seeds: int
    episode_seconds: float
    a_w: float
    accel_rms: float
    vdv: float
    mtvv: float
    travel_rms: float
    travel_use: float
    tire_load: float
    separation: float
    strikes: float
    force_rms: float
    power: float


def baselines(env, road_class: str, speed: float, *, linear: bool = True) -> dict:
    """The benchmark's baselines for one condition, name -> (policy, the twin's expected cost, or NaN when the
    policy is not linear or the task is not, ``linear=False``)."""
    config = env.unwrapped.config
    vehicle = config.vehicle.make()
    psd, tracks = task_road(config, road_class)
    lqr = control.LQR(vehicle, config.reward.lq)
    rest = np.zeros((lqr.nc, lqr.nq))
    expect = (lambda **kwargs: lqr.expected_cost(psd, speed, tracks=tracks, **kwargs)) if linear else \
        (lambda **kwargs: math.nan)
    out = {"passive": (make_policy("passive", env), expect(passive=True))}
    for name, alpha in (("skyhook", 1.0), ("hybrid", 0.5), ("groundhook", 0.0)):
        hook = control.tuned_hook(vehicle, alpha, psd, speed, weights=config.reward.lq, tracks=tracks)
        out[name] = (ControllerPolicy(hook, name), expect(gain=np.hstack([rest, hook.velocity_gain()])))
    out["lqr"] = (make_policy("lqr", env), expect())
    out["clipped_optimal"] = (make_policy("clipped_optimal", env), math.nan)
    if config.observation.preview_points:
        out["preview_lqr"] = (make_policy("preview_lqr", env),
                              lq_optimum(config, road_class, speed) if linear else math.nan)
    return out


def _episode(env, policy, road_class: str, speed: float, road_seed: int) -> tuple[float, dict]:
    """The mean cost per step after :data:`SKIP_SECONDS` of one episode, and its :data:`METRICS`."""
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
    return -float(np.mean(rewards)), _metrics(base)


def _metrics(base) -> dict:
    """:data:`METRICS` of the episode just run (NaN for a run that diverged or ended within :data:`SKIP_SECONDS`)."""
    stop = base.config.limits.bump_stop
    try:
        trajectory = base.trajectory()
        m = ride_metrics(trajectory, travel_limit=stop, compression_limit=stop, rebound_limit=stop,
                         skip=SKIP_SECONDS)
    except (SimulationError, ParameterError):
        return dict.fromkeys(METRICS, math.nan)
    labels = corner_labels(trajectory.corners, trajectory.suspension_travel.shape[1])

    def per_corner(key):
        return [m[element(key, c)] for c in labels]

    force = trajectory.actuator_force[first_sample(SKIP_SECONDS, 1.0 / base.physics_dt, trajectory.t.size):]
    return {"a_w": m["a_w"], "accel_rms": m["accel_rms"], "vdv": m["vdv"], "mtvv": m["mtvv"],
            "travel_rms": max(per_corner("travel_rms")),
            "travel_use": max(per_corner("travel_use")), "tire_load": max(per_corner("dynamic_tire_load")),
            "separation": max(per_corner("separation_fraction")),
            "strikes": float(sum(per_corner("bump_compression")) + sum(per_corner("bump_rebound"))),
            "force_rms": float(np.sqrt(np.mean(force * force, axis=0)).max()),
            "power": float(sum(per_corner("actuator_power_positive")))}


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


def score(env_id: str, policies=None, *, suite: str = "linear", seeds: int = 5, episode_seconds: float | None = None,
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
    episode_seconds : float, optional
        Episode length [s], longer than :data:`SKIP_SECONDS` (default the suite's; the events suite's last event
        starts 125 m down the road, 12.5 s at 10 m/s, and a shorter episode does not reach it).
    classes, speeds : sequence, optional
        A subset of the suite's road classes and speeds [m/s] (default all of them).
    progress : callable, optional
        Called with each :class:`Score` as it is computed.

    Returns
    -------
    list of Score
    """
    chosen = SUITES[one_of("suite", suite, set(SUITES))]
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) or seeds < 2:
        raise ParameterError(f"seeds must be an int >= 2 (a confidence interval needs two roads), got {seeds!r}")
    seconds = chosen.episode_seconds if episode_seconds is None else episode_seconds
    if not seconds > SKIP_SECONDS:
        raise ParameterError(f"episode_seconds must exceed SKIP_SECONDS = {SKIP_SECONDS} s, got {seconds!r}")
    conditions = [(c, v) for c in _subset("classes", classes, chosen.classes)
                  for v in _subset("speeds", speeds, chosen.speeds)]
    with gym.make(env_id, disable_env_checker=True) as probe:
        config = probe.unwrapped.config
    if config.reward.kind != "lq":
        raise ParameterError(f"{env_id} is not an lq task (reward.kind = {config.reward.kind!r})")
    overrides = chosen.overrides(config)
    overrides["timing"]["episode_seconds"] = float(seconds)
    env = gym.make(env_id, overrides=overrides, disable_env_checker=True)
    road_seeds = [TRAIN_ROAD_SEEDS + i for i in range(int(seeds))]
    out = []
    for road_class, speed in conditions:
        optimum, candidates = math.nan, baselines(env, road_class, speed, linear=chosen.linear)
        if chosen.linear:
            optimum = lq_optimum(env.unwrapped.config, road_class, speed)
        candidates.update({name: (policy, math.nan) for name, policy in (policies or {}).items()})
        passive = candidates["passive"][1]
        runs = {name: [_episode(env, policy, road_class, speed, s) for s in road_seeds]
                for name, (policy, _) in candidates.items()}
        passive_costs = np.array([cost for cost, _ in runs["passive"]])
        lift = max(m["separation"] for _, m in runs["passive"])
        if chosen.linear and lift > 0.0:
            warnings.warn(f"{env_id}, class {road_class} at {speed:g} m/s: the passive car's wheels lift off for "
                          f"{100 * lift:.2g} % of the time on some road, so the task is not the linear one there and "
                          "the fraction is measured against an optimum that assumes it", RuntimeWarning, stacklevel=2)
        for name, (_, expected) in candidates.items():
            costs = np.array([cost for cost, _ in runs[name]])
            gain = 1.0 - costs / passive_costs
            cost, cost_ci = _mean_ci(costs)
            improvement, improvement_ci = _mean_ci(gain)
            fraction, fraction_ci = _mean_ci(gain / (1.0 - optimum / passive)) if chosen.linear else (math.nan,) * 2
            metrics = {key: float(np.mean([m[key] for _, m in runs[name]])) for key in METRICS}
            row = Score(env_id, suite, road_class, float(speed), name, cost, cost_ci, fraction, fraction_ci,
                        improvement, improvement_ci, float(expected), optimum, passive, len(road_seeds),
                        float(seconds), **metrics)
            out.append(row)
            if progress is not None:
                progress(row)
    env.close()
    return out
