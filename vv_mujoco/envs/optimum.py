"""The optimum of a linear-quadratic task: the least mean cost per step any full-state policy reaches.

For a spec with ``reward.kind = "lq"`` the reward is minus the LQR's quadratic cost per physics step
(:mod:`vv_mujoco.envs.reward`). On an ISO 8608 road of waviness 2 the road rate is white, so the full-state LQR on the
twin is the optimal controller (Hrovat 1997, Automatica 33(10):1781-1817, section 4) and its expected cost, on the
spec's band and track model, the best mean cost per step; with the road ahead observed the optimum is the preview
LQR (:class:`vv_mujoco.control.PreviewLQR`). The environment's 100 Hz zero-order hold of the force costs a few
percent more than these continuous-time optima in MuJoCo (``tests/test_envs.py``).
"""

from __future__ import annotations

import os

from .. import control, roads
from .._checks import ParameterError
from .spec import EnvConfig, load_spec

__all__ = ["lq_optimum", "task_road"]


def lq_optimum(spec, road_class: str, speed: float, *, passive: bool = False) -> float:
    """Expected LQ cost per step [m^2/s^4] of the LQR (or of the passive car) on a spec's road.

    Parameters
    ----------
    spec : str, dict, EnvConfig or gymnasium.Env
        A spec with ``reward.kind = "lq"``: a registered id, anything :func:`~vv_mujoco.envs.load_spec` takes, or
        an environment. It must be the linear task: no road events, actuator lag, vehicle randomization, bump stops
        or penalty (a force limit the policy reaches makes it nonlinear too; the shipped lq specs set 10 kN).
    road_class : str
        ISO 8608 class letter ``A``-``H``.
    speed : float
        Forward speed [m/s], > 0.
    passive : bool
        True: the passive car under the same cost (the baseline the fraction of the optimum is measured from).

    Returns
    -------
    float
        ``LQR(vehicle, reward.lq).expected_cost`` on ``RoadPSD.iso8608(road_class)`` over the spec's band, with its
        track model (:func:`~vv_mujoco.roads.track_model`); with road preview in the observation,
        ``PreviewLQR(..., preview=observation.preview_distance, speed=speed).expected_cost`` (one-corner cars).
    """
    config = _config(spec)
    if config.reward.kind != "lq":
        raise ParameterError(f"{config.source}: reward.kind must be 'lq' for lq_optimum, got {config.reward.kind!r}")
    for field, nonlinear in (("road.events", config.road.events), ("actuator.lag", config.actuator.lag),
                             ("vehicle.randomize", config.vehicle.randomize), ("vehicle.stops", config.vehicle.stops),
                             ("limits.penalty", config.limits.penalty)):
        if nonlinear:
            raise ParameterError(f"{config.source}: lq_optimum is the optimum of the linear task; {field} = "
                                 f"{nonlinear!r} makes it another (use none, 0 or an empty table)")
    vehicle = config.vehicle.make()
    psd, tracks = task_road(config, road_class)
    if config.observation.preview_points and not passive:
        ctrl = control.PreviewLQR(vehicle, config.reward.lq, preview=config.observation.preview_distance, speed=speed)
        return ctrl.expected_cost(psd, speed, tracks=tracks)
    return control.LQR(vehicle, config.reward.lq).expected_cost(psd, speed, passive=passive, tracks=tracks)


def task_road(config, road_class: str):
    """``(psd, tracks)``: the RoadPSD of ``road_class`` over the spec's band [cycle/m] and the right track relative to
    the left (:func:`~vv_mujoco.roads.track_model`), as the expected costs of the spec's task take them."""
    band = config.road.band
    tracks = roads.track_model(config.road.tracks, config.vehicle.make().layout()) or "identical"
    return roads.RoadPSD.iso8608(road_class, n_min=band[0], n_max=band[1]), tracks


def _config(spec):
    """The validated spec of an id, a spec (path, name, table, EnvConfig) or an environment."""
    if hasattr(spec, "unwrapped"):
        return spec.unwrapped.config
    if isinstance(spec, str) and "/" in spec:
        import gymnasium

        if spec in gymnasium.registry:
            spec = gymnasium.spec(spec).kwargs["spec"]
    if not isinstance(spec, (str, os.PathLike, dict, EnvConfig)):
        raise ParameterError(f"spec must be a registered id, a spec name or path, a table, an EnvConfig or an "
                             f"environment, got {type(spec).__name__}")
    return load_spec(spec)
