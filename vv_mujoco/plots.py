"""Every figure of vv_mujoco, drawn with matplotlib (the optional ``plot`` extra: ``pip install 'vv_mujoco[plot]'``).

The computing modules return data (arrays and dataclasses); the functions here draw them and never compute physics
beyond what they plot. This is the only module that imports matplotlib, and only when a function is called.

* :func:`plot_hysteresis`: a damper law's force-deflection loops (:func:`vv_mujoco.elements.hysteresis_loop`).
* :func:`plot_separation_map`: a simulated tire-road separation map (:func:`vv_mujoco.separation.separation_map`).
* :func:`plot_model_check`: a simulated run and MuJoCo's FRF points on the twin's curves (``vv-mujoco demo``).
* the design tools' figures (``vv-mujoco design ... --plot``): :func:`plot_design_chart` (RMS or peak acceleration
  against travel, lines of constant spring and damping, the optimal design curve), :func:`plot_invariant_frf` (a
  quarter car's FRF for a family of dampings, crossing at the invariant frequencies), :func:`plot_absorber_frf` (the
  absorbed primary's FRF, Den Hartog's optimum and the fixed points), :func:`plot_flat_ride` (residual pitch ratio
  against speed), :func:`plot_pitch_responses` and :func:`plot_flat_ride_study` (Jazar & Marzbani (2024), §8.4-8.5,
  §9.4-9.5, ch. 13).

Each function draws on ``ax`` (a ``matplotlib.axes.Axes``) or, when it is None, on the axes of a new figure, and
returns the axes; :func:`save` writes a figure to a file.
"""

from __future__ import annotations

import numpy as np

from .design.absorber import absorber_frf, den_hartog
from .design.flat_ride import pitch_response
from .design.invariant import family_magnitude, invariant_frequencies
from .design.rms import DesignChart, DesignCurve
from .elements import hysteresis_loop, loop_energy

__all__ = ["plot_hysteresis", "plot_separation_map", "plot_model_check", "plot_design_chart", "plot_invariant_frf",
           "plot_absorber_frf", "plot_flat_ride", "plot_pitch_responses", "plot_flat_ride_study", "save"]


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


def _label(family, which):
    name = family.spring_name if which == "spring" else family.damping_name
    unit = family.spring_unit if which == "spring" else family.damping_unit
    return name, "" if unit == "(dimensionless)" else f" {unit}"


def plot_design_chart(chart: DesignChart, curve: DesignCurve | None = None, *, optimum: int | None = None,
                      ax=None):
    """Acceleration against travel over a design chart, with the optimal design curve.

    Parameters
    ----------
    chart : DesignChart
        RMS (:func:`vv_mujoco.design.design_chart`) or peak (:func:`vv_mujoco.design.bump_design_chart`) chart; thin lines join constant springs (solid) and constant dampings (dotted).
    curve : DesignCurve, optional
        Drawn as a thick line (its binding part, the Pareto front).
    optimum : int, optional
        Index of a budget of ``curve`` to mark and annotate with its design.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    plt = _pyplot()
    ax = _axes(ax, (7, 5))
    kind = "RMS" if chart.measure == "rms" else "peak"
    spring, s_unit = _label(chart.family, "spring")
    damping, d_unit = _label(chart.family, "damping")
    colors = plt.cm.viridis(np.linspace(0, 1, chart.springs.size))
    for i, k in enumerate(chart.springs):
        ax.plot(chart.travel[i] * 1e3, chart.accel[i], "-", color=colors[i], lw=0.9,
                label=f"{spring} = {k:.4g}{s_unit}" if chart.springs.size <= 8 else None)
    for j in range(chart.dampings.size):
        ax.plot(chart.travel[:, j] * 1e3, chart.accel[:, j], ":", color="0.6", lw=0.7)
    if curve is not None:
        front = curve.binding & np.isfinite(curve.accel)
        ax.plot(curve.travel[front] * 1e3, curve.accel[front], "-", color="C3", lw=2.5, label="optimal design curve")
        if optimum is not None:
            b = int(optimum)
            ax.plot(curve.travel[b] * 1e3, curve.accel[b], "*", color="C3", ms=14, zorder=5)
            ax.annotate(f"{spring} = {curve.spring[b]:.4g}{s_unit}\n{damping} = {curve.damping[b]:.3g}{d_unit}",
                        (curve.travel[b] * 1e3, curve.accel[b]), textcoords="offset points", xytext=(10, 10))
    ax.set(xlabel=f"{kind} suspension travel [mm]", ylabel=f"{kind} body acceleration [m/s$^2$]",
           title=f"design chart ({kind})")
    ax.legend(fontsize=8)
    return ax


def plot_invariant_frf(car, output: str = "body_accel", *, factors=(0.0, 0.1, 0.3, 1.0, 3.0, 10.0, None),
                       freqs_hz=None, ax=None):
    """|H| of a quarter car's ``output`` for dampings ``factor x cs`` (None: locked), with the invariant points.

    Parameters
    ----------
    car : QuarterCar
        The nominal car (undamped tire).
    output : str
        An output of :func:`~vv_mujoco.design.invariant.invariant_frequencies`.
    factors : sequence of float or None
        Damping multipliers of ``car.cs``; None draws the locked suspension (``cs -> inf``).
    freqs_hz : array_like, optional
        Frequencies [Hz] (default 0.3-30 Hz).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (7, 5))
    f = np.geomspace(0.3, 30.0, 2000) if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
    for factor in factors:
        cs = np.inf if factor is None else car.cs * factor
        label = "locked" if factor is None else f"{factor:g} x cs"
        ax.loglog(f, family_magnitude(car, output, f, cs), lw=1.0, label=label)
    points = invariant_frequencies(car, output)
    ax.plot([p.freq_hz for p in points], [p.magnitude for p in points], "ko", ms=7, mfc="none",
            label="invariant points")
    ax.set(xlabel="frequency [Hz]", ylabel=f"|{output}| per m of road", title="quarter car: invariant frequencies")
    ax.legend(fontsize=8)
    return ax


def plot_absorber_frf(mass_ratio: float, *, zetas=(0.0, 0.05, 0.32, None), ax=None):
    """|X1/X_st| of the absorbed primary against ``w/w1`` at Den Hartog's tuning, for several dampings.

    Parameters
    ----------
    mass_ratio : float
        ``m2/m1`` [-].
    zetas : sequence of float or None
        ``c/(2 m2 w1)`` values; None draws Den Hartog's optimum. A very large value is the locked absorber.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (7, 5))
    opt = den_hartog(mass_ratio)
    g = np.linspace(0.5, 1.5, 3000)
    for z in zetas:
        zeta = opt["zeta"] if z is None else z
        label = f"optimum zeta = {zeta:.3f}" if z is None else f"zeta = {zeta:g}"
        ax.plot(g, np.abs(absorber_frf(g, mass_ratio, opt["freq_ratio"], zeta)), lw=2.0 if z is None else 1.0,
                label=label)
    ax.plot(opt["fixed_points"], [opt["peak"]] * 2, "ko", mfc="none", ms=8, label="fixed points")
    ax.axhline(opt["peak"], color="0.5", lw=0.7, ls="--")
    ax.set(xlabel="w / w1", ylabel="|X1 / X_st|", ylim=(0, 4 * opt["peak"]),
           title=f"absorber, mass ratio {mass_ratio:g}, tuning f = {opt['freq_ratio']:.4f}")
    ax.legend(fontsize=8)
    return ax


def plot_flat_ride(sweeps: dict, *, ax=None):
    """Residual pitch ratio against speed for one or more sweeps, each minimum marked.

    Parameters
    ----------
    sweeps : dict
        Label -> :class:`~vv_mujoco.design.flat_ride.FlatRide` (twin or simulated).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (7, 5))
    for label, sweep in sweeps.items():
        line, = ax.semilogx(sweep.speeds, sweep.ratio, "-o" if sweep.speeds.size < 40 else "-", ms=3, label=label)
        ax.plot(sweep.speed, sweep.ratio_min, "*", color=line.get_color(), ms=12)
    ax.set(xlabel="speed [m/s]", ylabel="residual pitch ratio (L theta/2) / z", title="flat ride: pitch after a bump")
    ax.legend(fontsize=8)
    return ax


def plot_pitch_responses(car, speeds, *, bump_length: float = 0.5, height: float = 0.02, duration: float = 4.0,
                         ax=None):
    """Pitch-induced corner motion ``L theta / 2`` [mm] after a cosine bump at several speeds (linear twin).

    Parameters
    ----------
    car : BicycleCar
    speeds : sequence of float
        Speeds [m/s].
    bump_length, height : float
        The bump [m].
    duration : float
        Time after the front wheel meets the bump [s].
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
        The curves of :func:`vv_mujoco.design.flat_ride.pitch_response`.
    """
    ax = _axes(ax, (7, 5))
    for v in speeds:
        t, motion = pitch_response(car, v, bump_length=bump_length, height=height, duration=duration)
        ax.plot(t, motion * 1e3, lw=1.0, label=f"{v:.3g} m/s")
    ax.set(xlabel="time after the front impact [s]", ylabel="L theta / 2 [mm]", title="pitch after a bump")
    ax.legend(fontsize=8)
    return ax


def plot_flat_ride_study(car, sweeps: dict, *, bump_length: float = 0.5, height: float = 0.02):
    """Two panels: :func:`plot_pitch_responses` at 1/1.6, 1 and 1.6 times the first sweep's flat-ride speed, and
    :func:`plot_flat_ride` of ``sweeps``. Returns the right-hand axes."""
    _, (left, right) = _pyplot().subplots(1, 2, figsize=(12, 4.5))
    speed = next(iter(sweeps.values())).speed
    plot_pitch_responses(car, [speed / 1.6, speed, 1.6 * speed], bump_length=bump_length, height=height, ax=left)
    return plot_flat_ride(sweeps, ax=right)


def save(ax, path, *, dpi: int = 110) -> None:
    """Write the figure of ``ax`` to ``path`` [dpi: dots per inch] and close it."""
    ax.figure.tight_layout()
    ax.figure.savefig(path, dpi=dpi)
    _pyplot().close(ax.figure)
