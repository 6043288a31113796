"""Responses to polynomial and ramp forces (Jazar & Marzbani (2024), Example 67).

Uses only numpy; never imports MuJoCo.
"""

from __future__ import annotations

import numpy as np

from .._checks import ParameterError, array, finite, positive
from .responses import DIMENSIONLESS, free_motion

__all__ = ['polynomial_response', 'ramp_response']


def _polynomial_coefficients(name: str, coefficients) -> np.ndarray:
    b = np.atleast_1d(np.asarray(coefficients))
    if b.ndim != 1 or b.size == 0 or b.dtype.kind not in "iuf" or not np.isfinite(b.astype(float)).all():
        raise ParameterError(f"{name} must be one or more finite numbers [m/s^j], got {coefficients!r}")
    return b.astype(float)


def polynomial_response(t, zeta: float, wn: float, coefficients, x0: float = 0.0, v0: float = 0.0) -> np.ndarray:
    """Response to a polynomial force, ``x'' + 2 zeta wn x' + wn^2 x = wn^2 sum_j b_j t^j`` (Example 67).

    The force is given as ``f(t)/k = sum_j b_j t^j`` (``b_0 = F/k`` is a step of :func:`step_response`, ``b_1`` a
    ramp), applied from t = 0 to the system starting at ``(x0, v0)``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    zeta : float
        Damping ratio [-], any finite value.
    wn : float
        Natural frequency [rad/s], > 0.
    coefficients : array_like
        ``b_0, b_1, ..., b_n`` of ``f/k`` [m/s^j].
    x0, v0 : float
        Initial displacement [m] and velocity [m/s] (default rest).

    Returns
    -------
    numpy.ndarray
        Displacement [m], the shape of ``t``.

    Notes
    -----
    The particular solution is a polynomial of the same degree (§6.3, the table of particular solutions),
    ``x_p = sum_j c_j t^j`` with ``c_n = b_n`` and, from the top down,

    .. math:: c_j = b_j - \\frac{2\\zeta (j+1)}{\\omega_n} c_{j+1} - \\frac{(j+2)(j+1)}{\\omega_n^2} c_{j+2};

    the free response of :func:`free_response` from ``(x0 - c_0, v0 - c_1)`` is added. For a unit ramp
    (``b = [0, 1]``) this is the classical ``x = t - 2 zeta/wn + ...``, with the steady lag ``2 zeta / wn``.

    References
    ----------
    Jazar & Marzbani (2024), §6.3 (eqs. 6.508-6.514) and Example 67 "Response to a polynomial and ramp input" (the
    text breaks off at its start; the method is the book's undetermined coefficients of §6.3).
    """
    t = array("t", t, "s", low=0.0)
    zeta = finite("zeta", zeta, DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    b = _polynomial_coefficients("coefficients", coefficients)
    c = np.zeros(b.size + 2)
    for j in range(b.size - 1, -1, -1):
        c[j] = b[j] - 2.0 * zeta * (j + 1) / wn * c[j + 1] - (j + 2) * (j + 1) / wn**2 * c[j + 2]
    c = c[: b.size]
    c1 = c[1] if c.size > 1 else 0.0
    homogeneous = free_motion(t, zeta, wn, finite("x0", x0, "m") - c[0], finite("v0", v0, "m/s") - c1)
    return np.polynomial.polynomial.polyval(t, c) + homogeneous


def ramp_response(t, zeta: float, wn: float) -> np.ndarray:
    """Response to the unit ramp ``f(t)/k = t`` [m/s x s] from rest: :func:`polynomial_response` with ``b = [0, 1]``.

    For 0 < zeta < 1 this is
    ``x = t - 2 zeta/wn + e^{-zeta wn t} ((2 zeta/wn) cos wd t + ((2 zeta^2 - 1)/wd) sin wd t)``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    zeta : float
        Damping ratio [-].
    wn : float
        Natural frequency [rad/s], > 0.

    References
    ----------
    Jazar & Marzbani (2024), §6.3 and Example 67.
    """
    return polynomial_response(t, zeta, wn, [0.0, 1.0])
