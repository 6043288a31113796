"""Every figure of vv_mujoco, drawn with matplotlib (the optional ``plot`` extra: ``pip install 'vv_mujoco[plot]'``).

The computing modules return data (arrays and dataclasses); the functions here draw them and never compute physics
beyond what they plot. This is the only module that imports matplotlib, and only when a function is called.

* :func:`plot_hysteresis`: a damper law's force-deflection loops (:func:`vv_mujoco.elements.hysteresis_loop`).
* :func:`plot_separation_map`: a simulated tire-road separation map (:func:`vv_mujoco.separation.separation_map`).

Each function draws on ``ax`` (a ``matplotlib.axes.Axes``) or, when it is None, on the axes of a new figure, and
returns the axes.
"""

from __future__ import annotations

import numpy as np

from .elements import hysteresis_loop, loop_energy

__all__ = ["plot_hysteresis", "plot_separation_map"]


def _axes(ax, size):
    import matplotlib.pyplot as plt

    return ax or plt.figure(figsize=size).gca()


def plot_hysteresis(corner, amplitude: float, frequencies, *, current=0.0, ax=None):
    """Plot a corner's damper force-deflection loops at several frequencies (Jazar & Marzbani 2024, ch. 2.3).

    Parameters
    ----------
    corner : Corner or QuarterCar
        The corner whose damper law (and semi-active damper) is drawn.
    amplitude : float
        Travel amplitude [m], > 0.
    frequencies : float or array_like
        Frequencies of the harmonic travel [Hz], > 0; one loop each, labelled with its energy per cycle [J].
    current : float
        Command current of a semi-active damper [A].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    """
    ax = _axes(ax, (5, 4))
    for f in np.atleast_1d(frequencies):
        x, force = hysteresis_loop(corner, amplitude, float(f), current=current)
        ax.plot(1e3 * x, force, label=f"{f:g} Hz, {loop_energy(x, force):.3g} J/cycle")
    ax.set(xlabel="travel [mm] (+ extension)", ylabel="damper force [N]", title="damper hysteresis loops")
    ax.legend()
    return ax


def plot_separation_map(result, ax=None):
    """Plot the airborne fraction over the (frequency, amplitude) plane with the analytic limit curve.

    Parameters
    ----------
    result : SeparationMap
        From :func:`vv_mujoco.separation.separation_map`: frequencies [Hz], amplitudes [m], airborne time fraction
        and the analytic onset amplitude ``Y_sep(f)`` [m] (Jazar & Marzbani 2024, ch. 14.2.2).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    """
    ax = _axes(ax, (6, 4))
    f = np.repeat(result.freqs[:, None], result.amplitudes.shape[1], axis=1)
    mesh = ax.scatter(f.ravel(), result.amplitudes.ravel(), c=result.airborne_fraction.ravel(), cmap="viridis",
                      s=18, vmin=0.0, vmax=max(float(result.airborne_fraction.max()), 1e-9))
    ax.plot(result.curve_freqs, result.curve, "r-", label="analytic limit $Y_{sep}(f)$")
    ax.set(xscale="log", yscale="log", xlabel="road frequency [Hz]", ylabel="road amplitude [m]",
           title=f"tire-road separation{' (' + result.corner + ')' if result.corner else ''}")
    ax.figure.colorbar(mesh, ax=ax, label="airborne time fraction")
    ax.legend()
    return ax
