"""Shared MuJoCo brute-force helpers of the design tests: periodic roads and the periodic steady-state RMS.

A random road synthesized with fixed harmonic amplitudes (``RoadPSD.sample``) is periodic over its length; driven at
a constant speed it is a periodic input of period T. A linear car's response from rest is then its periodic steady
state plus a transient of free modes, ``y(t) = p(t) + sum_k a_k exp(lambda_k t)``. The difference
``y(t + T) - y(t)`` contains only the transient, so its modal coefficients are fitted by least squares over a short
window (with ``t exp(lambda t)`` columns too, which absorb the small difference between MuJoCo's and the twin's
eigenvalues), and the steady state over one whole period is ``y - transient``. The record needs ``T + window``
seconds instead of the many decay times a plain settle-then-measure run needs.
"""

from __future__ import annotations

import numpy as np


class PeriodicRoad:
    """The road ``profile(x mod length)`` with its exact slope (a periodic ``vv_mujoco.Profile``)."""

    def __init__(self, profile):
        self.profile = profile
        self.length = profile.length

    def __call__(self, x):
        return self.profile(np.mod(np.asarray(x, dtype=float), self.length))

    def slope(self, x):
        return self.profile.slope(np.mod(np.asarray(x, dtype=float), self.length))


def steady_rms(t, y, period, eigenvalues, window):
    """RMS over one period of the periodic steady state of ``y`` (see the module docstring).

    ``t`` is uniform from 0 and covers at least ``period + window`` [s]; ``eigenvalues`` [rad/s] are the free modes
    (complex pairs once, with non-negative imaginary part, or real).
    """
    dt = t[1] - t[0]
    n, m = int(round(period / dt)), int(round(window / dt))
    basis = []
    for lam in eigenvalues[eigenvalues.imag >= -1e-9]:
        for power in (0, 1):
            if abs(lam.imag) > 1e-9:
                basis.append(lambda s, lam=lam, p=power: s**p * np.exp(lam.real * s) * np.cos(lam.imag * s))
                basis.append(lambda s, lam=lam, p=power: s**p * np.exp(lam.real * s) * np.sin(lam.imag * s))
            else:
                basis.append(lambda s, lam=lam, p=power: s**p * np.exp(lam.real * s))
    head = t[:m]
    difference = y[n:n + m] - y[:m]
    columns = np.column_stack([f(head + period) - f(head) for f in basis])
    coef, *_ = np.linalg.lstsq(columns, difference, rcond=None)
    measured = t[m:m + n]
    transient = np.column_stack([f(measured) for f in basis]) @ coef
    return float(np.sqrt(np.mean((y[m:m + n] - transient) ** 2)))
