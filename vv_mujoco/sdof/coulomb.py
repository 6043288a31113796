"""Free vibration with dry (Coulomb) friction, ``x'' + wn^2 x = -wn^2 d sign(x')`` (Jazar & Marzbani (2024), ch. 6).

Uses only numpy; never imports MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError, array, finite, positive

__all__ = ['coulomb_stops', 'coulomb_free_response']


def _coulomb_segments(wn: float, x0: float, friction_disp: float, v0: float) -> list[tuple[float, float, float, float]]:
    """Half-cycle segments ``(t_start, x_start, v_start, x_centre)`` of the dry-friction oscillator until rest.

    The last entry is the rest state, with ``x_centre = nan``.
    """
    d = friction_disp
    segments = []
    t, x, v = 0.0, x0, v0
    for _ in range(1_000_000):
        if v == 0.0 and abs(x) <= d:
            segments.append((t, x, 0.0, math.nan))
            return segments
        direction = math.copysign(1.0, v) if v != 0.0 else -math.copysign(1.0, x)
        centre = -direction * d
        amplitude = math.hypot(x - centre, v / wn)
        phase = math.atan2(v / wn, x - centre)
        duration = (phase if direction > 0 else math.pi + phase) / wn
        segments.append((t, x, v, centre))
        t, x, v = t + duration, centre + direction * amplitude, 0.0
    raise ParameterError("friction_disp is too small against the amplitude: more than 1e6 half cycles")


def coulomb_stops(wn: float, x0: float, friction_disp: float, v0: float = 0.0) -> dict:
    """Stop times and positions of the 1-DOF oscillator with Coulomb friction, ``m x'' + k x = -mu N sgn(x')``.

    Parameters
    ----------
    wn : float
        Natural frequency ``sqrt(k/m)`` [rad/s], > 0.
    x0 : float
        Initial displacement from the spring's free position [m].
    friction_disp : float
        Friction force over stiffness, ``d = mu N / k`` [m], > 0: the half-width of the band in which the mass can
        stay at rest.
    v0 : float
        Initial velocity [m/s] (default 0, the book's case).

    Returns
    -------
    dict
        ``times`` [s] and ``positions`` [m]: the stops (zero velocity) after each half cycle, the last being final
        rest; ``rest`` [m], the final position (``|rest| <= d``); ``rest_time`` [s]; ``half_cycles``, the number of
        moving half cycles; ``band`` = ``(-d, d)`` [m].

    Notes
    -----
    While the mass moves in one direction the friction is constant, so each half cycle is a cosine about
    ``-d sgn(x')`` (eqs. 6.233-6.246). From rest at ``x0 > d`` the stops come every ``pi/wn`` at
    ``x_i = (-1)^i (x0 - 2 i d)`` (eq. 6.251): the amplitude falls by ``2 d`` per half cycle, ``4 d`` per cycle
    (eq. 6.247). The mass stays at the first stop where ``k |x_s| <= mu N`` (eq. 6.253). (The book's recurrence
    eq. 6.252, ``x_{i+1} = -x_i + 2 mu N/k``, holds as printed for ``x_i > 0``; in general
    ``|x_{i+1}| = |x_i| - 2 d``.) With ``v0 != 0`` the first segment starts from ``(x0, v0)`` about
    ``-d sgn(v0)``.

    References
    ----------
    Jazar & Marzbani (2024), §6.1.5 "Coulomb Friction Damping", eqs. 6.231-6.253.
    """
    wn = positive("wn", wn, "rad/s")
    x0 = finite("x0", x0, "m")
    d = positive("friction_disp", friction_disp, "m")
    v0 = finite("v0", v0, "m/s")
    segments = _coulomb_segments(wn, x0, d, v0)
    stops = segments[1:]
    return {"times": np.array([seg[0] for seg in stops]), "positions": np.array([seg[1] for seg in stops]),
            "rest": float(segments[-1][1]), "rest_time": float(segments[-1][0]), "half_cycles": len(segments) - 1,
            "band": (-d, d)}


def coulomb_free_response(t, wn: float, x0: float, friction_disp: float, v0: float = 0.0) -> np.ndarray:
    """Free response x(t) [m] of the 1-DOF oscillator with Coulomb friction (see :func:`coulomb_stops`).

    .. math:: x(t) = x_c + (x_s - x_c)\\cos\\omega_n (t - t_s) + \\frac{v_s}{\\omega_n}\\sin\\omega_n (t - t_s),
              \\qquad x_c = -d\\,\\mathrm{sgn}\\,\\dot x,

    on each half cycle from its start ``(t_s, x_s, v_s)``; from rest at ``x0 > d`` this is
    ``x = (x0 - (2i - 1) d) cos wn t - (-1)^i d`` on the i-th half cycle (eq. 6.249), and ``x`` stays at its last
    stop once ``|x| <= d``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    wn, x0, friction_disp, v0 :
        As in :func:`coulomb_stops`.

    Returns
    -------
    numpy.ndarray
        Displacement [m], the shape of ``t``.

    References
    ----------
    Jazar & Marzbani (2024), eqs. 6.231-6.253.
    """
    t = array("t", t, "s", low=0.0)
    wn = positive("wn", wn, "rad/s")
    d = positive("friction_disp", friction_disp, "m")
    segments = _coulomb_segments(wn, finite("x0", x0, "m"), d, finite("v0", v0, "m/s"))
    starts = np.array([s[0] for s in segments])
    index = np.searchsorted(starts, t, side="right") - 1
    out = np.empty_like(t)
    for i, (ts, xs, vs, centre) in enumerate(segments):
        here = index == i
        if math.isnan(centre):
            out[here] = xs
        else:
            tau = wn * (t[here] - ts)
            out[here] = centre + (xs - centre) * np.cos(tau) + vs / wn * np.sin(tau)
    return out
