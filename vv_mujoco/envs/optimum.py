"""The optimum of a linear-quadratic task: the least mean cost per step any full-state policy reaches.

For a spec with ``reward.kind = "lq"`` the reward is minus the LQR's quadratic cost per physics step
(:mod:`vv_mujoco.envs.reward`). On an ISO 8608 road of waviness 2 the road rate is white, so the full-state LQR on the
twin is the optimal controller (Hrovat 1997, Automatica 33(10):1781-1817, section 4) and its expected cost, on the
spec's band and track model, the best mean cost per step; with the road ahead observed the optimum is the preview
LQR (:class:`vv_mujoco.control.PreviewLQR`). The environment's 100 Hz zero-order hold of the force costs a few
percent more than these continuous-time optima in MuJoCo (``tests/test_envs.py``).
"""

from __future__ import annotations

from .. import control, roads
from .._checks import ParameterError
from .episodes import track_model
from .spec import load_spec

__all__ = ["lq_optimum"]


def lq_optimum(spec, road_class: str, speed: float, *, passive: bool = False) -> float:
    """Expected LQ cost per step [m^2/s^4] of the LQR (or of the passive car) on a spec's road.

    Parameters
    ----------
    spec : str, dict or EnvConfig
        A spec with ``reward.kind = "lq"`` (:func:`~vv_mujoco.envs.load_spec`).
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
        track model (:func:`~vv_mujoco.envs.episodes.track_model`); with road preview in the observation,
        ``PreviewLQR(..., preview=observation.preview_distance, speed=speed).expected_cost`` (one-corner cars).
    """
    config = load_spec(spec)
    if config.reward.kind != "lq":
        raise ParameterError(f"{config.source}: reward.kind must be 'lq' for lq_optimum, got {config.reward.kind!r}")
    vehicle = config.vehicle.make()
    band = config.road.band
    psd = roads.RoadPSD.iso8608(road_class, n_min=band[0], n_max=band[1])
    tracks = track_model(config.road, vehicle.layout()) or "identical"
    if config.observation.preview_points and not passive:
        ctrl = control.PreviewLQR(vehicle, config.reward.lq, preview=config.observation.preview_distance, speed=speed)
        return ctrl.expected_cost(psd, speed, tracks=tracks)
    return control.LQR(vehicle, config.reward.lq).expected_cost(psd, speed, passive=passive, tracks=tracks)
