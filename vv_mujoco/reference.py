r"""Independent reference solutions: the vehicle's equations of motion with unilateral tires, by ``scipy.solve_ivp``.

The reference never imports MuJoCo. It integrates, in coordinates measured from the unloaded geometry and with gravity
explicit,

.. math::  M \\ddot q = -K_s q - C_s \\dot q + P F_t + f_g,
           \\qquad F_{t,j} = \\max\\bigl(0,\\; k_{t,j}(r_j - p_j^T q) + c_{t,j}(\\dot r_j - p_j^T \\dot q)\\bigr),

where ``K_s, C_s`` are the suspension (and anti-roll bar) matrices of :class:`~vv_mujoco.linear.LinearModel` without
the tires, ``p_j`` the point of corner j on its tire and ``f_g`` the weights. The nonlinear suspension elements of
:mod:`vv_mujoco.elements` add, along each corner's travel ``x_j = a_j^T (q - q_0)`` from equilibrium (rate ``v_j``),

.. math::  a_j \bigl[F_{stop}(x_j) - k_{s3} x_j^3 + F_d(v_j) + c_s v_j + F_{sa}(v_j, I_j(t))\bigr],

the bump stops, the progressive spring, the damper law (with its friction) in place of the linear damper, and a
semi-active damper at its commanded current: EH ``F_sa = -gamma I v``, MR ``F_sa = -clip(c_pre v, -F_y(I), F_y(I))``.
These laws are evaluated here from the parameter objects' documented formulas, never through MuJoCo. Contact loss
and landing are located as ``solve_ivp`` events and integration restarts there, so each segment is smooth; each bump
stop's engagement and release is located as an event too (the force is continuous there, so integration goes on).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ._checks import ParameterError, array, positive, shown
from .roads.input import RoadInput, Speed
from .elements import damper_force
from .linear import LinearModel

__all__ = ["reference_response", "ReferenceResponse"]


@dataclass(frozen=True)
class ReferenceResponse:
    """Reference record at the requested times (fields as in :class:`~vv_mujoco.sim.Trajectory`)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tire_force: np.ndarray
    static_tire_force: np.ndarray
    road: np.ndarray
    road_rate: np.ndarray
    linear: LinearModel
    contact_events: tuple
    stop_events: tuple = ()

    def output(self, name: str) -> np.ndarray:
        """Record of a :class:`LinearModel` output about static equilibrium (``tire_force``: dynamic part)."""
        lm = self.linear
        names = lm.layout.corner_names
        for j, corner in enumerate(names):
            if name == (f"tire_force_{corner}" if corner else "tire_force"):
                return self.tire_force[:, j] - self.static_tire_force[j]
        return lm.output_from(name, self.q - lm.static_state(), self.qd, self.qdd, self.road, self.road_rate)


def reference_response(vehicle, road, speed, t_eval, *, command=None, rtol: float = 1e-10, atol: float = 1e-12,
                       max_step: float = 1e-3) -> ReferenceResponse:
    """Solve the nonlinear (unilateral-tire) equations of motion from static equilibrium.

    Parameters
    ----------
    vehicle : parameter object
        Any vv_mujoco vehicle.
    road : callable, Profile or (left, right)
        As for :class:`~vv_mujoco.sim.Simulator`.
    speed : float or callable
        Forward speed [m/s], or ``v(t)``, as for :class:`~vv_mujoco.sim.Simulator`.
    t_eval : array_like
        Increasing output times [s], starting at or after 0.
    command : callable, optional
        ``command(t) -> currents`` [A] per corner for EH or MR semi-active dampers (open loop).
    rtol, atol, max_step : float
        ``solve_ivp`` (DOP853) tolerances and maximum step [s].
    """
    t_eval, rtol, atol, max_step = _checked_settings(t_eval, command, rtol, atol, max_step)
    speed = Speed(speed)
    lm = LinearModel(vehicle)
    road = RoadInput(road)
    kt = np.array([c.kt for c in lm.layout.corners])
    ct = np.array([c.ct for c in lm.layout.corners])
    P = lm.P
    Ks = lm.K - P @ np.diag(kt) @ P.T
    Cs = lm.C - P @ np.diag(ct) @ P.T
    fg = lm.gravity_force()
    Minv = np.linalg.inv(lm.M)
    nq = lm.M.shape[0]

    def tire_argument(t, y):
        z, rate = road.at(lm.layout, speed, t)
        return kt * (z[0] - P.T @ y[:nq]) + ct * (rate[0] - P.T @ y[nq:])

    suspension = _Suspension(lm, command)

    def accel(t, y, force):
        return Minv @ (-Ks @ y[:nq] - Cs @ y[nq:] + P @ force + fg + suspension.force(t, y))

    def rhs(t, y, contact):
        return np.concatenate([y[nq:], accel(t, y, np.where(contact, tire_argument(t, y), 0.0))])

    y = np.concatenate([lm.static_state(), np.zeros(nq)])
    t0 = 0.0
    contact = tire_argument(0.0, y) > 0
    events, stop_events = [], []
    pieces_t, pieces_y = [], []
    while True:
        triggers = [_crossing(tire_argument, j, -1.0 if contact[j] else 1.0) for j in range(len(kt))]
        triggers += suspension.events
        sol = solve_ivp(rhs, (t0, t_eval[-1]), y, method="DOP853", t_eval=t_eval[(t_eval >= t0)],
                        args=(contact,), events=triggers, rtol=rtol, atol=atol, max_step=max_step, dense_output=False)
        if not sol.success:
            raise RuntimeError(f"reference integration failed at t = {sol.t[-1] if sol.t.size else t0}: "
                               f"{sol.message}")
        end = sol.t_events[:len(kt)]
        t_end = min((te[0] for te in end if te.size), default=np.inf)
        stop_events += [(float(te), *label) for times, label in zip(sol.t_events[len(kt):], suspension.labels)
                        for te in times if te < t_end]
        sol.t, sol.y = _arrays(sol, y.size)
        if sol.status != 1:
            pieces_t.append(sol.t)
            pieces_y.append(sol.y)
            break
        j = min((i for i, te in enumerate(end) if te.size), key=lambda i: end[i][0])
        t0, y = sol.t_events[j][0], sol.y_events[j][0]
        pieces_t.append(sol.t[sol.t < t0])
        pieces_y.append(sol.y[:, sol.t < t0])
        contact = contact.copy()
        contact[j] = not contact[j]
        events.append((float(t0), lm.layout.corner_names[j], "landing" if contact[j] else "lift-off"))
    t = np.concatenate(pieces_t)
    Y = np.concatenate(pieces_y, axis=1).T
    force = np.array([np.maximum(tire_argument(ti, yi), 0.0) for ti, yi in zip(t, Y)])
    qdd = np.array([accel(ti, yi, fi) for ti, yi, fi in zip(t, Y, force)])
    z, rate = road.at(lm.layout, speed, t)
    return ReferenceResponse(t, Y[:, :nq], Y[:, nq:], qdd, force, kt * (-P.T @ lm.static_state()), z, rate, lm,
                             tuple(events), tuple(sorted(stop_events)))


def _checked_settings(t_eval, command, rtol, atol, max_step):
    """The validated output times [s] and solver settings of :func:`reference_response`."""
    t_eval = array("t_eval", t_eval, "s", ndims=(1,), low=0.0, nonempty=True)
    if np.any(np.diff(t_eval) <= 0.0):
        i = int(np.flatnonzero(np.diff(t_eval) <= 0.0)[0])
        raise ParameterError(f"t_eval must be strictly increasing [s], got t_eval[{i + 1}] = {t_eval[i + 1]!r} after "
                             f"t_eval[{i}] = {t_eval[i]!r}")
    if command is not None and not callable(command):
        raise ParameterError(f"command must be None or a callable command(t) -> currents [A], got {shown(command)}")
    return (t_eval, positive("rtol", rtol, "(relative)"), positive("atol", atol, "(absolute, in the state's units)"),
            positive("max_step", max_step, "s"))


class _Suspension:
    """The nonlinear suspension forces of every corner, as generalized forces, and their bump-stop events."""

    def __init__(self, lm: LinearModel, command):
        q0 = lm.static_state()
        self.command = command
        self.corners = []  # (index, corner, travel vector a, a.q0)
        for j, c in enumerate(lm.layout.corners):
            if c.has_wheel and (c.stops or c.damper or c.ks3 > 0 or c.semi_active):
                a = lm.Bu[:, j]  # the travel direction: body point minus wheel, along which the active force acts
                self.corners.append((j, c, a, float(a @ q0)))
        self.events, self.labels = [], []
        nq = lm.M.shape[0]
        for j, c, a, x0 in self.corners:
            if c.stops is not None:
                for kind, limit in (("compression", -c.stops.compression), ("rebound", c.stops.rebound)):
                    self.events.append(_located(lambda t, y, contact, a=a, x0=x0, d=limit: a @ y[:nq] - x0 - d))
                    self.labels.append((c.name, kind))
        self.nq = nq

    def force(self, t, y) -> np.ndarray:
        out = np.zeros(self.nq)
        currents = None if self.command is None else np.atleast_1d(self.command(t))
        for j, c, a, x0 in self.corners:
            x, v = a @ y[:self.nq] - x0, a @ y[self.nq:]
            f = -c.ks3 * x**3
            if c.stops is not None:
                f += c.stops.force(x, c.ks)
            current = 0.0 if currents is None else currents[j if currents.size > 1 else 0]
            f += damper_force(c, v, current) + c.cs * v  # the law replaces the linear damper inside C_s
            out += a * f
        return out


def _arrays(sol, n: int):
    """A solution's output times (k,) and states (n, k) as arrays: solve_ivp returns lists when no t_eval point is
    left in the span (an event after the last output time)."""
    return np.asarray(sol.t, dtype=float), np.asarray(sol.y, dtype=float).reshape(n, -1)


def _located(function):
    """A located, non-terminal event: the stop force is continuous, only its slope changes there."""
    function.terminal = False
    function.direction = 0.0
    return function


def _crossing(tire_argument, j, direction):
    """A terminal event when corner j's tire force argument crosses zero in ``direction`` (-1 lift-off, +1 landing)."""
    def event(t, y, contact):
        return tire_argument(t, y)[j]
    event.terminal = True
    event.direction = direction
    return event
