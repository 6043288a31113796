"""The exact settling time and the identification of ``zeta`` and ``wn`` from a measured step response
(Jazar & Marzbani (2024), Example 66).

Uses numpy and scipy; never imports MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError, array, finite, in_range, positive
from .responses import DIMENSIONLESS, free_motion

__all__ = ['settling_time', 'identify_step']


def settling_time(zeta: float, wn: float, band: float = 0.02) -> float:
    """Exact settling time [s] of the step response: the last time ``|x/(F/k) - 1|`` equals ``band``.

    Parameters
    ----------
    zeta : float
        Damping ratio [-], > 0 (an undamped response never settles).
    wn : float
        Natural frequency [rad/s], > 0.
    band : float
        Half-width of the band as a fraction of the final value, in (0, 1) (default 0.02, the 2 % band).

    Returns
    -------
    float
        ``t_s`` [s]. Beside the book's rule ``4/(zeta wn)`` (eq. 6.585, :func:`step_metrics`) and the envelope
        estimate ``-ln(band sqrt(1 - zeta^2))/(zeta wn)`` (eq. 6.586), this is the time the response itself leaves
        the band for the last time (Example 66, zeta = 0.3, wn = 1 rad/s: 11.230 s, against 13.333 and 13.197 s).

    Notes
    -----
    For 0 < zeta < 1 the extremes of ``x - 1`` are at ``t_k = k pi / wd`` with ``|x - 1| = exp(-zeta wn t_k)``; the
    last one outside the band, ``k*``, is followed by the crossing of the band before the next zero of ``x - 1``,
    found by Brent's method (``k* = 0``: on the initial rise). For zeta >= 1 the response rises monotonically and
    ``1 - x = band`` has one root.

    References
    ----------
    Jazar & Marzbani (2024), §6.3, eqs. 6.585-6.586 and Example 66.
    """
    from scipy.optimize import brentq

    zeta = positive("zeta", zeta, DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    band = in_range("band", band, 0.0, 1.0, DIMENSIONLESS, closed=False)
    gap = lambda t: abs(1.0 - free_motion(np.array([t]), zeta, wn, 1.0, 0.0)[0] - 1.0) - band  # noqa: E731
    if zeta >= 1.0:
        hi = 1.0 / wn
        while gap(hi) > 0:
            hi *= 2.0
        return float(brentq(gap, 0.0, hi, xtol=1e-14, rtol=1e-13))
    wd = wn * math.sqrt((1.0 - zeta) * (1.0 + zeta))
    sigma = zeta * wn
    k = max(0, math.ceil(math.log(1.0 / band) * wd / (sigma * math.pi)) - 1)
    while k > 0 and math.exp(-sigma * k * math.pi / wd) <= band:
        k -= 1
    while math.exp(-sigma * (k + 1) * math.pi / wd) > band:
        k += 1
    # x - 1 = -exp(-sigma t) sqrt(1 + (sigma/wd)^2) cos(wd t - psi): its zero after the extreme t_k = k pi/wd
    psi = math.atan2(sigma, wd)
    zero = (0.5 * math.pi + psi + k * math.pi) / wd
    return float(brentq(gap, k * math.pi / wd, zero, xtol=1e-14, rtol=1e-13))


def identify_step(t, x, *, final_value: float | None = None) -> dict:
    """Identify ``zeta`` and ``wn`` from a measured step response (the inverse of Example 66).

    Parameters
    ----------
    t : array_like
        Sample times [s], increasing, with the step applied at t = 0 to the system at rest.
    x : array_like
        Measured response [any unit, e.g. m], same length as ``t``.
    final_value : float, optional
        The final value ``F/k`` in the unit of ``x`` if known; otherwise it is identified too.

    Returns
    -------
    dict
        ``zeta`` [-], ``wn`` [rad/s], ``final_value`` (unit of x), the first-guess ``peak_time`` [s] and
        ``overshoot`` [-] read off the record, and ``residual`` (RMS misfit over the final value, [-]).

    Notes
    -----
    The first guess inverts eqs. 6.580-6.583: from the peak (largest sample refined by a parabola) ``t_P`` and the
    overshoot ``S = x_P / (F/k) - 1``,

    .. math:: \\zeta = \\frac{-\\ln S}{\\sqrt{\\pi^2 + \\ln^2 S}}, \\qquad
              \\omega_n = \\frac{\\pi}{t_P \\sqrt{1 - \\zeta^2}},

    ("measuring only two of the four characteristics ... would be enough to evaluate xi, wn", §6.3), with ``F/k``
    first taken as the mean of the last tenth of the record when not given. The whole record is then fitted by
    least squares to ``(F/k) step_response(t; zeta, wn)`` (:func:`step_response`, eq. 6.569), which uses every
    sample and does not need the response to have settled. A response without overshoot starts the fit at
    ``zeta = 1.5``.

    Raises
    ------
    ParameterError
        If the inputs are not finite, of different lengths, not increasing in time, or the record is flat.

    References
    ----------
    Jazar & Marzbani (2024), §6.3, eqs. 6.569 and 6.577-6.583, Example 66.
    """
    from scipy.optimize import least_squares

    t = array("t", t, "s", low=0.0)
    x = array("x", x, "")
    if t.ndim != 1 or t.shape != x.shape or t.size < 10 or (np.diff(t) <= 0).any():
        raise ParameterError("t and x must be 1-D records of the same length (>= 10 samples), t increasing [s]")
    tail = x[int(0.9 * x.size):].mean()
    xf = tail if final_value is None else finite("final_value", final_value, "")
    if xf == 0.0 or np.ptp(x) == 0.0:
        raise ParameterError("the record must rise to a non-zero final value")
    y = x / xf
    i = int(np.argmax(y))
    if 0 < i < y.size - 1 and y[i] > 1.0:
        y0, y1, y2 = y[i - 1], y[i], y[i + 1]
        curvature = y0 - 2 * y1 + y2
        peak = y1 - (y0 - y2) ** 2 / (8 * curvature) if curvature < 0 else y1
        shift = 0.5 * (y0 - y2) / curvature if curvature < 0 else 0.0
        peak_time = t[i] + shift * 0.5 * (t[i + 1] - t[i - 1])
        overshoot = peak - 1.0
        log_s = math.log(overshoot)
        zeta0 = -log_s / math.sqrt(math.pi**2 + log_s**2)
        wn0 = math.pi / (peak_time * math.sqrt(1.0 - zeta0**2))
    else:
        peak_time, overshoot = math.inf, 0.0
        t63 = float(np.interp(1.0 - math.exp(-1.0), np.maximum.accumulate(y), t))
        zeta0 = 1.5
        wn0 = 1.0 / (t63 * (zeta0 - math.sqrt(zeta0**2 - 1.0)))  # the slow pole's time constant is about t63

    def model(p):
        zeta, wn = p[0], p[1]
        scale = p[2] if final_value is None else xf
        return scale * (1.0 - free_motion(t, zeta, wn, 1.0, 0.0)) - x

    start = [zeta0, wn0] + ([xf] if final_value is None else [])
    lower = [1e-6, 1e-9 * wn0] + ([-np.inf] if final_value is None else [])
    fit = least_squares(model, start, bounds=(lower, np.inf), x_scale="jac", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    scale = fit.x[2] if final_value is None else xf
    return {"zeta": float(fit.x[0]), "wn": float(fit.x[1]), "final_value": float(scale), "peak_time": float(peak_time),
            "overshoot": float(overshoot), "residual": float(np.sqrt(np.mean(fit.fun**2)) / abs(scale))}
