r"""The optimal preview controller: the LQR of :mod:`vv_mujoco.control.lqr` plus a feedforward of the road ahead.

A sensor (or a map) gives the road over a preview time ``tau = L / v`` ahead of the wheel. With the road rate
``w = r'`` white (ISO 8608 roads of waviness 2), the controller that minimizes the LQR's expected cost
``J = E[xi^T Q xi + 2 xi^T N u + u^T R u]`` knowing ``w`` over ``[t, t + tau]`` is (Bender 1968; Tomizuka 1976;
Hrovat 1991)

.. math::

    u(t) = -K \xi(t) - R^{-1} B^T v(t), \qquad v(t) = \int_0^\tau e^{A_c^T \sigma} P B_w\, w(t + \sigma)\, d\sigma,

with ``K``, ``P`` the LQR's gain and Riccati solution and ``A_c = A - B K`` its closed loop: ``v`` is the costate's
response to the known future input (``v' = -A_c^T v - P B_w w``), cut at the preview horizon because the road beyond
it has zero mean. Its expected cost is the LQR's less what the preview buys,

.. math::

    J(\tau) = J(0) - q\, (P B_w)^T W(\tau)\, P B_w, \qquad
    W(\tau) = \int_0^\tau e^{A_c \sigma} B R^{-1} B^T e^{A_c^T \sigma} d\sigma = W_\infty - e^{A_c \tau} W_\infty
    e^{A_c^T \tau},

``A_c W_\infty + W_\infty A_c^T + B R^{-1} B^T = 0`` and ``q = 2 pi^2 n0^2 Gd(n0) v`` the road rate's two-sided
intensity [m^2/s]: it falls with ``tau`` and levels off once ``tau`` exceeds the closed loop's time constants.
:meth:`PreviewLQR.expected_cost <vv_mujoco.control.LQR.expected_cost>` evaluates it on any
:class:`~vv_mujoco.roads.RoadPSD` (band limits, any waviness) by integrating the closed loop's frequency response, with the preview as the factor
``Phi(w) = (i w I + A_c^T)^-1 (e^{i w tau} e^{A_c^T tau} - I) P B_w``.

The law is applied to heights: by parts, ``R^-1 B^T v = g(tau) h(tau) - integral_0^tau g'(s) h(s) ds`` with the
kernel ``g(s) = R^-1 B^T e^{A_c^T s} P B_w`` and ``h(s) = r(t + s) - r(t)`` the road ``s`` seconds ahead relative
to the road under the wheel, so a previewed profile enters through its heights, which a sampled road has exactly.

References: Bender (1968), "Optimum linear preview control with application to vehicle suspension", J. Basic Eng.
90(2):213-221; Tomizuka (1976), "Optimum linear preview control with application to vehicle suspension - revisited",
J. Dyn. Sys. Meas. Control 98(3):309-315; Hrovat (1991), "Optimal suspension performance for 2-D vehicle models",
J. Sound Vib. 146(1):93-110; Hrovat (1997), Automatica 33(10):1781-1817, section 4.3.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from .. import response
from .._checks import ParameterError, nonnegative, positive
from ..roads import check_psd
from ..roads.input import RoadInput, Speed
from .lqr import LQR

__all__ = ["PreviewLQR", "PREVIEW_POINTS"]

PREVIEW_POINTS = 101
"""Default number of road heights over the preview horizon the law sums (trapezoidal rule on the kernel) [-]."""


class PreviewLQR(LQR):
    """The optimal preview LQ controller of a one-corner car (the 1/8 car or the quarter car) at constant speed.

    Parameters
    ----------
    vehicle : OneEighthCar or QuarterCar
        The parameter object.
    weights : mapping, optional
        Cost weights, as for :class:`~vv_mujoco.control.LQR` (default :data:`~vv_mujoco.control.DEFAULT_LQR_WEIGHTS`).
    preview : float
        Preview distance ahead of the wheel [m], >= 0 (0: the LQR).
    speed : float
        Forward speed [m/s], > 0: the preview time is ``tau = preview / speed``.
    road : callable, Profile or (left, right), optional
        The road the controller looks ahead on, as for :class:`~vv_mujoco.Simulator`; needed to call the controller,
        not for :meth:`expected_cost`.
    points : int
        Heights over the horizon that :meth:`__call__` sums (:data:`PREVIEW_POINTS`), >= 2.

    Notes
    -----
    The weighted outputs must not feed the road height or rate straight through (the white road rate would give them
    an unbounded variance): not the tire force of a damped tire, the 1/8 car's body acceleration (so the 1/8 car needs
    weights without it), or absolute displacements. The controller is built for one speed: run it at that speed.
    Cars with several corners, whose rear wheels are previewed by the front ones, are not covered.

    Attributes
    ----------
    tau : float
        Preview time [s].
    offsets : (points,) float
        Times ahead [s] of the heights the law sums; ``preview_gain`` their gains [N/m] (per corner row).

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> car, road = vv.presets.passenger_quarter_car(), vv.RoadPSD.iso8608("C")
    >>> blind = vv.control.PreviewLQR(car, preview=0.0, speed=20.0)
    >>> ahead = vv.control.PreviewLQR(car, preview=1.0, speed=20.0)
    >>> ahead.expected_cost(road, 20.0) < blind.expected_cost(road, 20.0)
    True
    """

    def __init__(self, vehicle, weights=None, *, preview: float, speed: float, road=None,
                 points: int = PREVIEW_POINTS):
        super().__init__(vehicle, weights)
        if self.nc != 1:
            raise ParameterError(f"PreviewLQR needs a one-corner car (OneEighthCar or QuarterCar), got "
                                 f"{type(vehicle).__name__} with {self.nc} corners")
        feed = np.abs(self.design.Dv).max(initial=0.0) + np.abs(self.design.Dr).max(initial=0.0)
        if feed > 0.0:
            raise ParameterError("PreviewLQR needs weighted outputs that the road height and rate do not feed straight "
                                 "through (not the tire force of a damped tire, the 1/8 car's body acceleration, or "
                                 "absolute displacements such as body_disp); weigh travel, tire deflection and "
                                 "accelerations")
        self.speed = positive("speed", speed, "m/s")
        self.tau = nonnegative("preview", preview, "m") / self.speed
        if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
            raise ParameterError(f"points must be an int >= 2, got {points!r}")
        self.road = None if road is None else RoadInput(road)
        Ac = self.A - self.B @ self.gain
        self.closed_loop = Ac
        self.costate_input = self.P @ self.Bw  # P B_w, (nx, nc)
        self.offsets = np.linspace(0.0, self.tau, int(points))
        self.preview_gain = self._height_gains(Ac)
        self._speed = Speed(self.speed)

    def _height_gains(self, Ac: np.ndarray) -> np.ndarray:
        """Gains (nc, points) on the heights ``h(s_j)`` so that ``sum_j gain_j h_j = g(tau) h(tau) - integral g' h``
        (trapezoidal rule), ``g(s) = R^-1 B^T e^{A_c^T s} P B_w``."""
        RB = np.linalg.solve(self.R, self.B.T)
        kernel = np.array([RB @ scipy.linalg.expm(Ac.T * s) for s in self.offsets])  # (points, nc, nx)
        slope = np.einsum("pcx,xy,yk->pck", kernel, Ac.T, self.costate_input)[:, :, 0]  # g'(s_j), (points, nc)
        weights = np.full(self.offsets.size, self.offsets[1] - self.offsets[0] if self.tau > 0 else 0.0)
        weights[[0, -1]] *= 0.5
        gains = -(weights[:, None] * slope).T
        gains[:, -1] += (kernel[-1] @ self.costate_input)[:, 0]
        return gains

    def __call__(self, t: float, state) -> np.ndarray:
        """Active force [N]: the LQR's law on ``state`` minus the preview term on the road ahead of ``t``."""
        if self.road is None:
            raise ParameterError("PreviewLQR was built without a road: pass road=... to look ahead on it")
        z = self.road.at(self.linear.layout, self._speed, t + self.offsets)[0]  # (points, nc)
        return super().__call__(t, state) - self.preview_gain @ (z[:, 0] - z[0, 0])

    # ------------------------------------------------------------------------------------------- expected cost
    def expected_mean_squares(self, road, speed: float, *, passive: bool = False, gain=None, tracks="identical",
                              method: str = "auto") -> dict:
        """Mean square of every weighted term under the preview law on a stationary random road at the design speed
        (:meth:`expected_cost <vv_mujoco.control.LQR.expected_cost>` sums them with the weights).

        The closed loop's spectrum is integrated (band limits and any waviness; ``method`` ``"auto"`` or
        ``"spectral"``; :meth:`white_road_cost` is the closed form). ``passive=True`` or a ``gain`` evaluate the
        passive car or that state feedback without preview, as :class:`~vv_mujoco.control.LQR` does.
        """
        if passive or gain is not None:
            return super().expected_mean_squares(road, speed, passive=passive, gain=gain, tracks=tracks,
                                                 method=method)
        if not math.isclose(positive("speed", speed, "m/s"), self.speed, rel_tol=1e-9):
            raise ParameterError(f"speed must be the design speed {self.speed:g} m/s (the preview time is "
                                 f"preview / speed), got {speed!r}")
        if method not in ("auto", "spectral"):
            raise ParameterError(f"method must be 'auto' or 'spectral' for the preview law, got {method!r}")
        return response.mean_squares(_PreviewLoop(self), road, self.linear.layout, speed, tracks=tracks,
                                     method="spectral")

    def white_road_cost(self, road) -> float:
        """``J(tau) = J(0) - q (P B_w)^T W(tau) P B_w`` [m^2/s^4] on an ISO 8608 road of waviness 2 without band
        limits, ``q = 2 pi^2 n0^2 Gd(n0) v`` (the module docstring)."""
        road = check_psd(road)
        if road.w != 2.0 or road.n_min is not None or road.n_max is not None:
            raise ParameterError("white_road_cost needs a RoadPSD of waviness 2 without band limits (a white road "
                                 "rate)")
        q = 2 * np.pi**2 * road.n0**2 * road.gd_n0 * self.speed
        Ac, S = self.closed_loop, self.costate_input
        drive = self.B @ np.linalg.solve(self.R, self.B.T)
        W_inf = scipy.linalg.solve_continuous_lyapunov(Ac, -drive)
        E = scipy.linalg.expm(Ac * self.tau)
        W = W_inf - E @ W_inf @ E.T
        blind = super().expected_mean_squares(road, self.speed, method="lyapunov")
        return sum(self.term_weights[n] * v for n, v in blind.items()) - q * float(np.trace(S.T @ W @ S))


class _PreviewLoop:
    """The closed loop under the preview law as :func:`vv_mujoco.response.mean_squares` integrates it: the outputs'
    frequency responses per unit road height, with the preview factor (the module docstring)."""

    def __init__(self, ctrl: PreviewLQR):
        self.ctrl = ctrl
        self.A = ctrl.closed_loop
        self.outputs = tuple(ctrl.design.outputs) + tuple(ctrl.terms[len(ctrl.design.outputs):])

    def modal_frequencies(self) -> np.ndarray:
        lam = np.abs(np.linalg.eigvals(self.A)) / (2 * np.pi)
        return lam[lam > 0]

    def frequency_response(self, freqs_hz) -> np.ndarray:
        """(nf, ny, 1): ``y = [C - D K; -K] xi + [D; I] u_p``, ``xi = (sI - A_c)^-1 (B_w - B R^-1 B^T Phi) w``,
        ``u_p = -R^-1 B^T Phi w``, ``w = s r`` at ``s = i 2 pi f``."""
        c = self.ctrl
        nx = self.A.shape[0]
        s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
        eye = np.eye(nx)
        decay = scipy.linalg.expm(self.A.T * c.tau)
        Phi = np.linalg.solve(s[:, None, None] * eye + self.A.T[None],
                              (np.exp(s * c.tau)[:, None, None] * decay[None] - eye) @ c.costate_input)
        up = -np.linalg.solve(c.R, c.B.T)[None] @ Phi  # (nf, nu, 1): the preview force per unit road rate
        xi = np.linalg.solve(s[:, None, None] * eye - self.A[None], c.Bw[None] + c.B[None] @ up)
        C = np.vstack([c.design.C - c.design.Du @ c.gain, -c.gain])
        D = np.vstack([c.design.Du, np.eye(c.nc)])
        return (C[None] @ xi + D[None] @ up) * s[:, None, None]
