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
        The tuned hook (active mode, built with ``vehicle``). Gains that leave a mode unstable count as infinitely
        costly. The optimum may sit at an end of ``gain_bounds``: a groundhook whose tire damping costs more than it
        saves ends at the lowest gain, nearly the passive car.
    """
    lo, hi = interval("gain_bounds", gain_bounds, "N s/m")
    lqr = LQR(vehicle, weights)
    rest = np.zeros((lqr.nc, lqr.nq))

    def cost(log_gain: float) -> float:
        hook = Hybrid(alpha, math.exp(log_gain), vehicle=vehicle)
        try:
            return lqr.expected_cost(road, speed, gain=np.hstack([rest, hook.velocity_gain()]), tracks=tracks)
        except ParameterError:  # a gain that destabilizes a mode (a strong groundhook lifts the body)
            return math.inf

    best = minimize_scalar(cost, bounds=(math.log(lo), math.log(hi)), method="bounded", options={"xatol": 1e-4})
    return Hybrid(alpha, math.exp(best.x), vehicle=vehicle)
