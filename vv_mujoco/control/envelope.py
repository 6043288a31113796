"""The performance envelope of a one-corner car: comfort against road holding at equal suspension travel.

Tseng & Hrovat (2015), Vehicle System Dynamics 53(7):1034-1062, compare suspensions in the plane of r.m.s. body
acceleration against r.m.s. dynamic tire load on a random road, at equal r.m.s. travel.
:func:`performance_envelope` computes, on the analytic twin
(:meth:`LQR.expected_mean_squares <vv_mujoco.control.LQR.expected_mean_squares>`):

* ``passive``: the passive car with its damping ``cs`` swept (its travel varies along the curve);
* ``lq``: the active LQ optima with the tire-deflection weight ``w_t`` swept and the travel weight found, for each,
  so that the travel equals the passive car's;
* ``preview_lq``: the same with road preview (:class:`~vv_mujoco.control.PreviewLQR`), when ``preview`` is given.

Along the LQ curves only comfort and road holding trade. The passive car is a linear feedback too, so at its travel
it cannot beat an LQ point in that point's own cost, ``a^2 + w_t d^2`` (``d`` the tire deflection), and preview
lowers every LQ point's cost further. A semi-active damper lies between the passive and the active curves (Tseng &
Hrovat 2015). Pure numpy/scipy: this module never imports MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from .._checks import ParameterError, positive
from ..linear import LinearModel
from .lqr import DEFAULT_LQR_WEIGHTS, LQR
from .preview import PreviewLQR

__all__ = ["Curve", "performance_envelope"]

_TRAVEL_WEIGHTS = (1e-2, 1e9)  # [1/s^4] bracket of the travel weight that matches the passive travel


@dataclass(frozen=True)
class Curve:
    """One curve of the envelope: per point its swept ``parameter`` (``cs`` [N s/m] for the passive car, the
    tire-deflection weight ``w_t`` [1/s^4] for the LQ curves) and r.m.s. body acceleration ``accel_rms``
    [m/s^2], dynamic tire load over the static load ``tire_load`` [-], travel ``travel_rms`` [m] and active force
    ``force_rms`` [N] (0 for the passive car)."""

    name: str
    parameter: np.ndarray
    accel_rms: np.ndarray
    tire_load: np.ndarray
    travel_rms: np.ndarray
    force_rms: np.ndarray


def performance_envelope(vehicle, road, speed: float, *, weights=None, preview: float | None = None, points: int = 12,
             damping=(0.3, 4.0), tire_weights=(1e2, 1e7)) -> dict:
    """The passive, LQ and (with ``preview``) preview-LQ curves of a one-corner car on a random road.

    Parameters
    ----------
    vehicle : QuarterCar
        The car (its ``cs`` is the passive car whose travel the LQ curves hold).
    road : RoadPSD
        The road's displacement PSD (with its band).
    speed : float
        Forward speed [m/s], > 0.
    weights : dict, optional
        LQR weights over :data:`~vv_mujoco.control.DEFAULT_LQR_WEIGHTS` (the body acceleration's and the force's are
        kept; the travel and tire weights are what the curves vary).
    preview : float, optional
        Road preview [m], > 0, for the ``preview_lq`` curve.
    points : int
        Points per curve, >= 2.
    damping : (float, float)
        Range of the passive damping over the car's ``cs`` [-], log-spaced.
    tire_weights : (float, float)
        Range of the tire-deflection weight ``w_t`` [1/s^4], log-spaced.

    Returns
    -------
    dict
        ``name -> Curve`` for ``passive``, ``lq`` and, with ``preview``, ``preview_lq``. A weight at which no
        travel weight in ``[1e-2, 1e9]`` 1/s^4 reaches the passive travel gives NaN.
    """
    lm = LinearModel(vehicle)
    if len(lm.layout.corners) != 1:
        raise ParameterError(f"envelope needs a one-corner car (QuarterCar), got {type(vehicle).__name__} with "
                             f"{len(lm.layout.corners)} corners")
    speed = positive("speed", speed, "m/s")
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise ParameterError(f"points must be an int >= 2, got {points!r}")
    static = lm.static_loads()["tire"]
    base = {**DEFAULT_LQR_WEIGHTS, **(weights or {})}

    def point(ms: dict) -> tuple:
        return (np.sqrt(ms["body_accel"]), vehicle.kt * np.sqrt(ms["tire_deflection"]) / static,
                np.sqrt(ms["suspension_travel"]), np.sqrt(ms["force"]))

    cs = vehicle.cs * np.geomspace(*damping, points)
    passive = [point(LQR(replace(vehicle, cs=c), base).expected_mean_squares(road, speed, passive=True)) for c in cs]
    out = {"passive": _curve("passive", cs, passive)}
    travel = point(LQR(vehicle, base).expected_mean_squares(road, speed, passive=True))[2]
    w_t = np.geomspace(*tire_weights, points)
    designs = {"lq": lambda w: LQR(vehicle, w)}
    if preview is not None:
        length = positive("preview", preview, "m")
        designs["preview_lq"] = lambda w: PreviewLQR(vehicle, w, preview=length, speed=speed)
    for name, design in designs.items():
        out[name] = _curve(name, w_t, [_at_travel(design, base, w, road, speed, travel, point) for w in w_t])
    return out


def _at_travel(design, base: dict, w_t: float, road, speed: float, travel: float, point) -> tuple:
    """The optimum of ``design`` at tire weight ``w_t`` whose r.m.s. travel is ``travel`` [m] (NaN if none)."""
    def excess(log_w: float) -> float:
        ms = design({**base, "tire_deflection": w_t, "suspension_travel": 10.0 ** log_w}).expected_mean_squares(
            road, speed)
        return np.log(np.sqrt(ms["suspension_travel"]) / travel)

    low, high = np.log10(_TRAVEL_WEIGHTS)
    if excess(low) < 0.0 or excess(high) > 0.0:  # the travel falls with its weight; the target is out of reach
        return (np.nan,) * 4
    log_w = brentq(excess, low, high, xtol=1e-10)
    ms = design({**base, "tire_deflection": w_t, "suspension_travel": 10.0 ** log_w}).expected_mean_squares(
        road, speed)
    return point(ms)


def _curve(name: str, parameter, rows) -> Curve:
    return Curve(name, np.asarray(parameter, dtype=float), *(np.array(col, dtype=float) for col in zip(*rows)))
