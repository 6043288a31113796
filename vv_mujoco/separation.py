"""Tire-road separation by simulation: the separation frequency response and its onset (Jazar & Marzbani 2024, ch. 14).

For each road frequency f and amplitude Y a harmonic road ``Y sin(2 pi f t)`` drives the vehicle, in batched
``mujoco.rollout`` runs with the unilateral point tire; after a settling time the steady window is measured: whether
a wheel separates, the airborne time fraction, the peak wheel lift above the road and the landing impact (the largest
tire force over the static load). :func:`separation_onset` finds the smallest amplitude that separates on a fine
amplitude grid around the analytic limit :meth:`~vv_mujoco.linear.LinearModel.separation_limit`.
:func:`vv_mujoco.plots.plot_separation_map` draws a map.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import ParameterError, array, in_range, positive
from .linear import LinearModel
from .params import element
from .roads import Sine
from .sim import Simulator

__all__ = ["SeparationMap", "separation_map", "separation_onset"]


@dataclass(frozen=True)
class SeparationMap:
    """Steady-state separation measures on a (frequency, amplitude) grid, shape ``(nf, na)``, for one corner.

    ``limit`` is the analytic onset amplitude Y_sep(f) [m] from the in-contact FRF at ``freqs``, and
    ``curve_freqs``, ``curve`` the same limit on a dense log grid over their range, for plotting.
    """

    freqs: np.ndarray
    amplitudes: np.ndarray
    separated: np.ndarray
    airborne_fraction: np.ndarray
    peak_lift: np.ndarray
    impact: np.ndarray
    limit: np.ndarray
    corner: str
    curve_freqs: np.ndarray
    curve: np.ndarray


def separation_map(vehicle, freqs_hz, amplitudes, *, corner: str | None = None, speed: float = 20.0,
                   settle: float = 4.0, cycles: float = 10.0, relative: bool = False) -> SeparationMap:
    """Simulate harmonic roads on a frequency x amplitude grid and measure separation in the steady window.

    Parameters
    ----------
    vehicle : parameter object
        Any vv_mujoco vehicle; every corner sees the same road (the rear delayed by the wheelbase).
    freqs_hz : array_like
        Road frequencies [Hz], > 0.
    amplitudes : array_like
        Road amplitudes [m], > 0 (or, with ``relative``, multiples of the analytic limit at each frequency).
    corner : str, optional
        The corner measured (default: the only one, or the first).
    speed : float
        Forward speed [m/s] (> 0); the wavelength is ``speed / f``.
    settle : float
        Time [s] before the steady window, for the start transient to decay.
    cycles : float
        Length of the steady window in road periods.
    """
    freqs = np.atleast_1d(array("freqs_hz", freqs_hz, "Hz", ndims=(0, 1), low=0.0, strict=True, nonempty=True))
    amps = np.atleast_1d(array("amplitudes", amplitudes, "(m, or multiples of the limit with relative)",
                               ndims=(0, 1), low=0.0, strict=True, nonempty=True))
    speed, settle = positive("speed", speed, "m/s"), positive("settle", settle, "s")
    cycles = positive("cycles", cycles, "(road periods)")
    lm = LinearModel(vehicle)
    names = lm.layout.corner_names
    corner = names[0] if corner is None else corner
    j = names.index(corner) if corner in names else -1
    if j < 0:
        raise ParameterError(f"corner must be one of {list(names)}, got {corner!r}")
    limit = lm.separation_limit(freqs, corner=corner)
    shape = (freqs.size, amps.size)
    out = {k: np.zeros(shape) for k in ("airborne_fraction", "peak_lift", "impact")}
    for i, f in enumerate(freqs):
        grid = amps * limit[i] if relative else amps
        duration = settle + cycles / f
        sim = Simulator(vehicle, Sine(float(grid[0]), speed / f), speed)
        runs = sim.run_batch(duration, roads=[Sine(float(a), speed / f) for a in grid])
        static = sim.static_state()[element("tire", corner)]
        for k, traj in enumerate(runs):
            steady = traj.t >= settle
            air = ~traj.in_contact[steady, j]
            gap = traj.wheel_disp[steady, j] - traj.road[steady, j] - static / lm.layout.corners[j].kt
            out["airborne_fraction"][i, k] = air.mean()
            out["peak_lift"][i, k] = max(float(gap.max()), 0.0) if air.any() else 0.0
            out["impact"][i, k] = traj.tire_force[steady, j].max() / static
    rows = amps[None, :] * limit[:, None] if relative else np.broadcast_to(amps, shape).copy()
    dense = np.geomspace(freqs.min(), freqs.max(), 200) if freqs.size > 1 else freqs
    return SeparationMap(freqs, rows, out["airborne_fraction"] > 0, out["airborne_fraction"], out["peak_lift"],
                         out["impact"], limit, corner, dense, lm.separation_limit(dense, corner=corner))


def separation_onset(vehicle, freqs_hz, *, corner: str | None = None, span: float = 0.05, step: float = 0.005,
                     **kwargs) -> dict:
    """The smallest simulated amplitude [m] that separates, per frequency, on a grid of relative step ``step``
    within ``1 +- span`` of the analytic limit; returns ``onset``, ``limit`` and their ratio ``onset / limit``."""
    span = in_range("span", span, 0.0, 1.0, "(relative to the limit)", closed=False)
    step = in_range("step", step, 0.0, span, "(relative to the limit)", closed=False)
    ratios = np.arange(1.0 - span, 1.0 + span + step / 2, step)
    result = separation_map(vehicle, freqs_hz, ratios, corner=corner, relative=True, **kwargs)
    first = np.argmax(result.separated, axis=1)
    found = result.separated.any(axis=1)
    onset = np.where(found, result.amplitudes[np.arange(first.size), first], np.nan)
    return {"freqs": result.freqs, "onset": onset, "limit": result.limit, "ratio": onset / result.limit}
