"""Every figure of vv_mujoco, drawn with matplotlib (the optional ``plot`` extra: ``pip install 'vv_mujoco[plot]'``).

The computing modules return data (arrays and dataclasses); the functions here draw them and never compute physics
beyond what they plot. This is the only module that imports matplotlib, and only when a function is called.

* :func:`plot_hysteresis`: a damper law's force-deflection loops (:func:`vv_mujoco.elements.hysteresis_loop`).
* :func:`plot_separation_map`: a simulated tire-road separation map (:func:`vv_mujoco.separation.separation_map`).
* :func:`plot_model_check`: a simulated run and MuJoCo's FRF points on the twin's curves (``vv-mujoco demo``).

Each function draws on ``ax`` (a ``matplotlib.axes.Axes``) or, when it is None, on the axes of a new figure, and
returns the axes; :func:`save` writes a figure to a file.
"""

from __future__ import annotations

import numpy as np

from .elements import hysteresis_loop, loop_energy

__all__ = ["plot_hysteresis", "plot_separation_map", "plot_model_check", "save"]


def _pyplot():
    """``matplotlib.pyplot``, or an ImportError naming the extra that installs it."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ImportError("figures need matplotlib: pip install 'vv_mujoco[plot]'") from error
    return plt


def _axes(ax, size):
    return ax or _pyplot().figure(figsize=size).gca()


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
    ax = _axes(ax, (7.5, 4))
    for f in np.atleast_1d(frequencies):
        x, force = hysteresis_loop(corner, amplitude, float(f), current=current)
        ax.plot(1e3 * x, force, label=f"{f:g} Hz, {loop_energy(x, force):.3g} J/cycle")
    ax.set(xlabel="travel [mm] (+ extension)", ylabel="damper force [N]", title="damper hysteresis loops")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, title="frequency, energy")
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


def plot_model_check(linear_model, trajectory, frf, *, title: str = "", band_hz=(0.3, 30.0)):
    """A simulated run's body acceleration over time, and the magnitude of the FRFs of body acceleration, suspension
    travel and tire force per metre of road: the twin's curve on a dense grid and MuJoCo's sine dwells as points.

    Parameters
    ----------
    linear_model : LinearModel
        The analytic twin (one corner).
    trajectory : Trajectory
        A run of the same vehicle (its ``t`` [s] and ``body_accel`` [m/s^2]).
    frf : dict
        A :func:`vv_mujoco.validate.check_frf` result of the same vehicle.
    title : str
        Title of the time panel.
    band_hz : (float, float)
        Frequency range of the analytic curves [Hz].

    Returns
    -------
    matplotlib.axes.Axes
        The time panel (the figure holds four).
    """
    fig, axes = _pyplot().subplots(2, 2, figsize=(11, 7.5))
    time_ax = axes[0, 0]
    time_ax.plot(trajectory.t, trajectory.body_accel, lw=0.4)
    time_ax.set(xlabel="time [s]", ylabel="body acceleration [m/s$^2$]", title=title)
    dense = np.geomspace(*band_hz, 600)
    panels = (("body_accel", "|body acceleration / road| [(m/s$^2$)/m]", axes[0, 1]),
              ("suspension_travel", "|suspension travel / road| [m/m]", axes[1, 0]),
              ("tire_force", "|dynamic tire force / road| [N/m]", axes[1, 1]))
    for name, label, ax in panels:
        ax.loglog(dense, np.abs(linear_model.frf(dense, name)), "-", lw=1.2, label="analytic twin")
        ax.loglog(frf["freqs_hz"], np.abs(frf["simulated"][name]), "o", ms=4, mfc="none", label="MuJoCo sine dwells")
        ax.set(xlabel="road frequency [Hz]", ylabel=label)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="lower center")
    return time_ax


def save(ax, path, *, dpi: int = 110) -> None:
    """Write the figure of ``ax`` to ``path`` [dpi: dots per inch] and close it."""
    ax.figure.tight_layout()
    ax.figure.savefig(path, dpi=dpi)
    _pyplot().close(ax.figure)
