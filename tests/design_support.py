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


def sine_dwell(vehicle, freqs_hz, outputs, *, amplitude, duration, fit_from, timestep, speed=10.0):
    """Complex FRFs per metre of road from MuJoCo sine dwells, one batched rollout over the frequencies.

    The approach of ``vv_mujoco.validate.check_frf`` on shorter records: each output is fitted over
    ``[fit_from, duration]`` [s] by least squares on ``[cos wt, sin wt, 1]`` plus the free modes of MuJoCo's own
    linearization (``Simulator.eigenvalues``), so the transient need not have died out. The road is
    ``amplitude sin(2 pi f x / v)``, i.e. ``amplitude sin(w t)`` under the front corner.
    """
    import vv_mujoco as vv

    sim = vv.Simulator(vehicle, lambda x: np.zeros_like(np.asarray(x, dtype=float)), speed, timestep=timestep)
    lam = sim.eigenvalues()
    lam = lam[lam.imag >= 0]
    runs = sim.run_batch(duration, roads=[vv.roads.Sine(amplitude, speed / f) for f in freqs_hz])
    result = {name: np.empty(len(freqs_hz), dtype=complex) for name in outputs}
    for run, f in zip(runs, freqs_hz):
        keep = run.t >= fit_from
        t = run.t[keep]
        tau = t - fit_from
        w = 2 * np.pi * f
        columns = [np.cos(w * t), np.sin(w * t), np.ones_like(t)]
        for mode in lam:
            if mode.real * tau[-1] > -30:
                decay = np.exp(mode.real * tau)
                columns += [decay * np.cos(mode.imag * tau), decay * np.sin(mode.imag * tau)]
        basis = np.column_stack(columns)
        for name in outputs:
            coef, *_ = np.linalg.lstsq(basis, run.output(name)[keep], rcond=None)
            result[name][list(freqs_hz).index(f)] = (coef[0] - 1j * coef[1]) / (-1j * amplitude)
        assert run.in_contact.all()
    return result
