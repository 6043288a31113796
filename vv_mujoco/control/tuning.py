"""Classical controllers tuned to a quadratic cost on the analytic twin.

The ideal active hooks (:class:`~vv_mujoco.control.Hybrid`: skyhook, groundhook and their blends) are linear state
feedback on the twin's rates, ``u = -K_v qdot`` (:meth:`Hybrid.velocity_gain
<vv_mujoco.control.Hybrid.velocity_gain>`), so their expected cost on a random road is the LQR's cost evaluator
applied to that gain (:meth:`LQR.expected_cost <vv_mujoco.control.LQR.expected_cost>` with ``gain=``). The tuned
hook is the one gain that minimizes it: the best a hook of that blend can do on the task, which the LQR then bounds
from below (Hrovat 1997, Automatica 33(10):1781-1817, compares skyhook with the LQ optimum in the same way).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.optimize import minimize_scalar

from .._checks import ParameterError, interval
from .hooks import Hybrid
from .lqr import LQR

__all__ = ["tuned_hook"]


def tuned_hook(vehicle, alpha: float, road, speed: float, *, weights=None, tracks="identical",
               gain_bounds=(10.0, 1e6)) -> Hybrid:
    """The ideal active hook of blend ``alpha`` whose gain minimizes the LQR's expected cost.

    Parameters
    ----------
    vehicle : parameter object with wheels
        The car (quarter, bicycle, half or full).
    alpha : float
        Skyhook share in [0, 1] (1: skyhook, 0: groundhook).
    road : RoadPSD
        The road spectrum the cost is expected on.
    speed : float
        Forward speed [m/s], > 0.
    weights : mapping, optional
        The cost, as for :class:`~vv_mujoco.control.LQR` (default :data:`~vv_mujoco.control.DEFAULT_LQR_WEIGHTS`).
    tracks
        Right track relative to the left, as for :meth:`LQR.expected_cost <vv_mujoco.control.LQR.expected_cost>`.
    gain_bounds : (float, float)
        Range of the hook gain G searched [N s/m], one G for every corner (bounded search in ``log G``).

    Returns
    -------
    Hybrid
        The tuned hook (active mode, built with ``vehicle``). Gains that leave a closed-loop mode unstable count as
        infinitely costly.

    Raises
    ------
    ParameterError
        For a bad vehicle (no wheels), road, speed or tracks (checked on the passive car first), or when no gain in
        ``gain_bounds`` gives a stable closed loop.

    Warns
    -----
    RuntimeWarning
        When the optimum sits at an end of ``gain_bounds`` (a groundhook whose tire damping costs more than it saves
        ends at the lowest gain, nearly the passive car): the range may be too narrow for the car.
    """
    Hybrid(alpha, 1.0, vehicle=vehicle).velocity_gain()  # the blend, and a car with wheels
    lo, hi = interval("gain_bounds", _pair(gain_bounds), "N s/m")
    lqr = LQR(vehicle, weights)
    unstable = 1e6 * lqr.expected_cost(road, speed, passive=True, tracks=tracks)  # checks road, speed and tracks
    rest = np.zeros((lqr.nc, lqr.nq))

    def feedback(log_gain: float) -> np.ndarray:
        return np.hstack([rest, Hybrid(alpha, math.exp(log_gain), vehicle=vehicle).velocity_gain()])

    def cost(log_gain: float) -> float:
        K = feedback(log_gain)
        if np.linalg.eigvals(lqr.A - lqr.B @ K).real.max() >= 0.0:
            return unstable  # a gain that destabilizes a mode (a strong groundhook lifts the body): finite, so
            # that the bounded search's parabolic steps stay defined
        return lqr.expected_cost(road, speed, gain=K, tracks=tracks)

    span = (math.log(lo), math.log(hi))
    best = minimize_scalar(cost, bounds=span, method="bounded", options={"xatol": 1e-4})
    if best.fun >= unstable:
        raise ParameterError(f"no hook gain in gain_bounds = [{lo:g}, {hi:g}] N s/m found with a stable closed loop "
                             f"for alpha = {alpha:g}")
    if min(best.x - span[0], span[1] - best.x) < 1e-3:
        end = lo if best.x - span[0] < span[1] - best.x else hi
        warnings.warn(f"the tuned hook gain (alpha = {alpha:g}) sits at the end {end:g} N s/m of gain_bounds; widen "
                      "the range for this car", RuntimeWarning, stacklevel=2)
    return Hybrid(alpha, math.exp(best.x), vehicle=vehicle)


def _pair(bounds) -> tuple:
    if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2:
        raise ParameterError(f"gain_bounds must be a (low, high) pair [N s/m], got {bounds!r}")
    return tuple(bounds)
