"""Every figure of vv_mujoco, drawn with matplotlib (the optional ``plot`` extra: ``pip install 'vv_mujoco[plot]'``).

The computing modules return data (arrays and dataclasses); the functions here draw them and never compute physics
beyond what they plot. This is the only module that imports matplotlib, and only when a function is called.

* :func:`plot_hysteresis`: a damper law's force-deflection loops (:func:`vv_mujoco.elements.hysteresis_loop`).
* :func:`plot_separation_map`: a simulated tire-road separation map (:func:`vv_mujoco.separation.separation_map`).
* :func:`plot_model_check`: a simulated run and MuJoCo's FRF points on the twin's curves (``vv-mujoco demo``).
* the report's figures (``vv-mujoco report``, :mod:`vv_mujoco.report`): :func:`plot_eigenvalues` (MuJoCo's
  eigenvalues beside the twin's), :func:`plot_frf_check` (MuJoCo's sine dwells on the twin's FRFs, with their
  errors), :func:`plot_bump_check` (a bump response against the solve_ivp reference), :func:`plot_rms_check`
  (random-road RMS against the twin) and :func:`plot_road_psd` (a generated road's PSD against ISO 8608).
* :func:`plot_damping_study`: a damping sweep's comfort and road holding over road class and speed
  (:mod:`vv_mujoco.sweep`, ``scripts/damping_study.py``).
* :func:`plot_envelope`: the performance envelope (:func:`vv_mujoco.control.performance_envelope`) with measured
  controllers placed on it (``vv-mujoco benchmark``).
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

__all__ = ["plot_hysteresis", "plot_separation_map", "plot_model_check", "plot_eigenvalues", "plot_frf_check",
           "plot_bump_check", "plot_rms_check", "plot_road_psd", "plot_damping_study", "plot_envelope",
           "plot_design_chart", "plot_invariant_frf", "plot_absorber_frf", "plot_flat_ride", "plot_pitch_responses",
           "plot_flat_ride_study", "require_pyplot", "save"]


def _pyplot():
    """``matplotlib.pyplot``, or an ImportError naming the extra that installs it."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ImportError("figures need matplotlib: pip install 'vv_mujoco[plot]'") from error
    return plt


def require_pyplot() -> None:
    """Import matplotlib now (before a long computation whose figures need it); raise the ImportError naming
    ``pip install 'vv_mujoco[plot]'`` if it is missing."""
    _pyplot()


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


_GROUPS = ("body", "suspension_travel", "tire_force")
"""The report's figure columns: the body's accelerations, then suspension travel and tire force of every corner."""


def _grouped(names) -> dict:
    """Output names by column of :data:`_GROUPS` (travel and tire force by their prefix, the rest on the body)."""
    groups = {key: [] for key in _GROUPS}
    for name in names:
        groups[next((key for key in _GROUPS[1:] if name.startswith(key)), "body")].append(name)
    return groups


def _bar_lines(ax, bar, *, symmetric: bool = False) -> None:
    """Dashed red lines at an acceptance bar (and at minus it), labelled; nothing when the bar is None."""
    if bar is None:
        return
    for level in (bar, -bar) if symmetric else (bar,):
        ax.axhline(level, color="C3", ls="--", lw=0.9, label=f"bar {bar:g}" if level > 0 else None)


def plot_eigenvalues(check: dict, *, bar: float | None = None):
    """MuJoCo's damped eigenvalues beside the twin's in the complex plane, and their relative errors.

    Parameters
    ----------
    check : dict
        A :func:`vv_mujoco.validate.check_eigenvalues` result: matched ``analytic`` and ``mujoco`` eigenvalues
        [1/s] and ``rel_error`` [-].
    bar : float, optional
        The acceptance bar of the relative error, drawn as a line.

    Returns
    -------
    matplotlib.axes.Axes
        The error panel (the figure holds two).
    """
    _, (plane, error) = _pyplot().subplots(1, 2, figsize=(11, 4))
    analytic, mujoco = check["analytic"], check["mujoco"]
    plane.plot(analytic.real, analytic.imag, "o", ms=10, mfc="none", label="analytic twin")
    plane.plot(mujoco.real, mujoco.imag, "x", ms=7, label="MuJoCo (mjd_transitionFD)")
    plane.set(xlabel="Re(lambda) [1/s]", ylabel="Im(lambda) [rad/s]", title="damped eigenvalues")
    plane.grid(alpha=0.3)
    plane.legend(fontsize=8)
    error.semilogy(np.abs(analytic) / (2 * np.pi), check["rel_error"], "o", label="|lambda_MuJoCo / lambda - 1|")
    _bar_lines(error, bar)
    error.set(xlabel="|lambda| / 2 pi [Hz]", ylabel="relative error [-]", title="eigenvalue error")
    error.grid(alpha=0.3, which="both")
    error.legend(fontsize=8)
    return error


_FRF_LABELS = {"body": "|body accelerations / road| [1/s$^2$, rad/(m s$^2$)]",
               "suspension_travel": "|suspension travel / road| [m/m]",
               "tire_force": "|dynamic tire force / road| [N/m]"}


def plot_frf_check(linear_model, frf: dict, *, speed: float, bars=(1e-2, 2.0), near_zero: float = 0.1,
                   excluded=(), band_hz=(0.3, 30.0)):
    """MuJoCo's sine dwells on the twin's FRF curves, with their magnitude and phase errors below.

    Columns: body accelerations, suspension travel and tire force (every corner). Where ``|H|`` is below
    ``near_zero`` times the output's peak over the checked frequencies, the middle panel shows the complex error
    over the peak (squares) instead of the relative magnitude error and the phase is not drawn, as in
    :func:`vv_mujoco.validate.frf_error_summary`; outputs in ``excluded`` are grey, reported without a bar.

    Parameters
    ----------
    linear_model : LinearModel
        The vehicle's analytic twin, drawn on a dense grid over ``band_hz`` [Hz].
    frf : dict
        A :func:`vv_mujoco.validate.check_frf` result of the same vehicle.
    speed : float
        The speed of the sine dwells [m/s] (the wheelbase delay of the analytic curves).
    bars : (float, float)
        Acceptance bars of the relative magnitude error [-] (also the near-zero error) and of the phase [deg].
    near_zero : float
        Share of the peak below which an FRF value counts as near a zero [-].
    excluded : collection of str
        Outputs not held to the bars (cross-coupled responses).
    band_hz : (float, float)
        Frequency range of the analytic curves [Hz].

    Returns
    -------
    matplotlib.axes.Axes
        The top-left panel (the figure holds nine).
    """
    _, axes = _pyplot().subplots(3, 3, figsize=(13, 9.5), sharex=True)
    dense = np.geomspace(*band_hz, 400)
    for col, (key, names) in enumerate(_grouped(frf["outputs"]).items()):
        for name in names:
            _frf_output(axes[:, col], linear_model.frf(dense, name, speed=speed, tracks=frf["tracks"]), dense, frf,
                        name, near_zero, held=name not in excluded)
        axes[0, col].set(xscale="log", yscale="log", ylabel=_FRF_LABELS[key])
        axes[1, col].set(yscale="log", ylabel="magnitude error [-]")
        axes[2, col].set(yscale="log", ylabel="|phase error| [deg]", xlabel="road frequency [Hz]")
        _bar_lines(axes[1, col], bars[0])
        _bar_lines(axes[2, col], bars[1])
        for ax in axes[:, col]:
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
    axes[0, 0].set_title(f"FRFs, {frf['tracks']} tracks at {speed:g} m/s: twin (lines), MuJoCo (points)",
                         loc="left")
    return axes[0, 0]


def _frf_output(column, dense_response, dense, frf: dict, name: str, near_zero: float, *, held: bool) -> None:
    """One output of :func:`plot_frf_check` in its column of three panels (skipped when the input does not drive
    it at all)."""
    top, magnitude, phase = column
    analytic, simulated, f = frf["analytic"][name], frf["simulated"][name], frf["freqs_hz"]
    peak = np.abs(analytic).max()
    if peak < 1e-9:
        return
    line, = top.plot(dense, np.abs(dense_response), "-", lw=1.1, color=None if held else "0.6",
                     label=name if held else f"{name} (no bar)")
    color = line.get_color()
    top.plot(f, np.abs(simulated), "o", ms=4, mfc="none", color=color)
    large = np.abs(analytic) >= near_zero * peak
    magnitude.plot(f[large], np.abs(frf["mag_error"][name][large]), "o-", ms=4, lw=0.7, color=color)
    if (~large).any():
        magnitude.plot(f[~large], np.abs(simulated - analytic)[~large] / peak, "s", ms=5, mfc="none", color=color,
                       label=f"{name}: near a zero, |error| / peak")
    phase.plot(f[large], np.abs(frf["phase_error_deg"][name][large]), "o-", ms=4, lw=0.7, color=color)


_BUMP_LABELS = {"body": "body accelerations [m/s$^2$, rad/s$^2$]", "suspension_travel": "suspension travel [m]",
                "tire_force": "dynamic tire force [N]"}


def plot_bump_check(run: dict, *, bar: float | None = None, excluded=(), title: str = ""):
    """A bump response: MuJoCo (dashed) over the solve_ivp reference (solid), and the error over the peak below.

    Parameters
    ----------
    run : dict
        ``t`` [s] and per output the ``simulated`` and ``reference`` records (SI units of each output, about static
        equilibrium), as :func:`vv_mujoco.validate.check_bump` returns.
    bar : float, optional
        Acceptance bar of ``max|sim - ref| / max|ref|`` [-], drawn at plus and minus.
    excluded : collection of str
        Outputs not held to the bar (drawn grey).
    title : str
        Title of the first panel.

    Returns
    -------
    matplotlib.axes.Axes
        The top-left panel (the figure holds six).
    """
    _, axes = _pyplot().subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for col, (key, names) in enumerate(_grouped(run["simulated"]).items()):
        top, error = axes[:, col]
        for name in names:
            ref, sim = run["reference"][name], run["simulated"][name]
            grey = {"color": "0.6"} if name in excluded else {}
            line, = top.plot(run["t"], ref, "-", lw=1.3, label=name, **grey)
            top.plot(run["t"], sim, "--", lw=0.9, color=line.get_color())
            error.plot(run["t"], (sim - ref) / np.abs(ref).max(), lw=0.8, color=line.get_color(), label=name)
        _bar_lines(error, bar, symmetric=True)
        top.set(ylabel=_BUMP_LABELS[key])
        error.set(ylabel="(MuJoCo - reference) / peak [-]", xlabel="time [s]")
        for ax in (top, error):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    axes[0, 0].set_title(title, loc="left")
    return axes[0, 0]


def plot_rms_check(rms: dict, *, bar: float | None = None, title: str = "", ax=None):
    """RMS responses over a random road: MuJoCo's relative error against the twin's ensemble RMS and against the
    RMS of the very realization driven.

    Parameters
    ----------
    rms : dict
        A :func:`vv_mujoco.validate.check_random_road` result (``rel_error``, ``rel_error_realization`` [-]).
    bar : float, optional
        Acceptance bar of the error against the ensemble [-], drawn at plus and minus.
    title : str
        Axes title.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    """
    names = list(rms["rel_error"])
    ax = _axes(ax, (9, 2.2 + 0.45 * len(names)))
    y = np.arange(len(names))
    ax.barh(y - 0.2, [rms["rel_error"][n] for n in names], height=0.4, label="vs LinearModel.rms (ensemble)")
    ax.barh(y + 0.2, [rms["rel_error_realization"][n] for n in names], height=0.4,
            label="vs LinearModel.periodic_rms (the realization driven)")
    if bar is not None:
        for level in (bar, -bar):
            ax.axvline(level, color="C3", ls="--", lw=0.9, label=f"bar +-{bar:g}" if level > 0 else None)
    ax.set_yticks(y, names)
    ax.set(xlabel="MuJoCo RMS / twin RMS - 1 [-]", title=title)
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.3), ncol=3)
    return ax


def plot_road_psd(n, welch, target, *, band=None, title: str = "", ax=None):
    """A generated road profile's Welch PSD against its ISO 8608 target.

    Parameters
    ----------
    n : array_like
        Spatial frequencies [cycle/m].
    welch, target : array_like
        The profile's Welch estimate and the target displacement PSD ``G_d(n)`` [m^3] (m^2 per cycle/m) at ``n``.
    band : (float, float), optional
        The synthesized band [cycle/m], drawn as vertical lines.
    title : str
        Axes title.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    """
    ax = _axes(ax, (7, 4.5))
    ax.loglog(n, welch, "-", lw=0.6, label="generated profile (Welch)")
    ax.loglog(n, target, "-", lw=1.5, color="C3", label="ISO 8608 target $G_d(n)$")
    for edge in band or ():
        ax.axvline(edge, color="0.5", ls=":", lw=0.9)
    ax.set(xlabel="spatial frequency n [cycle/m]", ylabel="displacement PSD [m$^3$]", title=title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return ax


def plot_damping_study(means, twin=None):
    """A damping sweep: Wk-weighted comfort and dynamic tire load against the damping, one line per road class and
    speed, the least of each line marked.

    Parameters
    ----------
    means : pandas.DataFrame
        Columns ``road_class``, ``speed`` [m/s], ``cs`` [N s/m], ``a_w`` [m/s^2] (ISO 2631-1) and
        ``dynamic_tire_load`` (r.m.s. / static load) [-], one row per (class, speed, cs): means over road seeds of a
        :func:`vv_mujoco.sweep.run` table.
    twin : pandas.DataFrame, optional
        The linear twin's ``dynamic_tire_load`` on the same ``road_class``, ``speed`` and ``cs`` columns
        (:meth:`vv_mujoco.LinearModel.rms`), drawn as thin lines under the simulated points.

    Returns
    -------
    matplotlib.axes.Axes
        The comfort panel (the figure holds two).
    """
    _, (comfort, holding) = _pyplot().subplots(1, 2, figsize=(13, 5))
    speeds = sorted(means["speed"].unique())
    styles = dict(zip(sorted(means["road_class"].unique()), ("-", "--", ":", "-.")))
    for (road_class, speed), group in means.groupby(["road_class", "speed"]):
        group = group.sort_values("cs")
        color = f"C{speeds.index(speed)}"
        label = f"class {road_class}, {speed:g} m/s"
        for ax, key in ((comfort, "a_w"), (holding, "dynamic_tire_load")):
            ax.plot(group["cs"], group[key], styles[road_class], marker="o", ms=3, color=color, label=label)
            best = group.loc[group[key].idxmin()]
            ax.plot(best["cs"], best[key], "*", ms=13, color=color, mec="k", mew=0.6)
        if twin is not None:
            line = twin[(twin["road_class"] == road_class) & (twin["speed"] == speed)].sort_values("cs")
            holding.plot(line["cs"], line["dynamic_tire_load"], "-", lw=2.5, alpha=0.25, color=color)
    comfort.set(xscale="log", yscale="log", xlabel="suspension damping cs [N s/m]",
                ylabel="a_w, ISO 2631-1 Wk [m/s$^2$]", title="comfort (stars: least a_w)")
    holding.set(xscale="log", yscale="log", xlabel="suspension damping cs [N s/m]",
                ylabel="dynamic tire load r.m.s. / static [-]",
                title="road holding (stars: least; wide lines: linear twin)")
    for ax in (comfort, holding):
        ax.grid(alpha=0.3, which="both")
    comfort.legend(fontsize=7, ncol=3)
    return comfort


def plot_envelope(curves: dict, points=(), *, title: str = "", ax=None):
    """Comfort against road holding: the envelope's curves and measured controllers (Tseng & Hrovat 2015).

    Parameters
    ----------
    curves : dict
        ``name -> Curve`` of :func:`vv_mujoco.control.performance_envelope` (``passive`` is drawn with its damping
        ``cs`` marked, the LQ curves at the passive car's travel).
    points : sequence of (str, float, float, float)
        Measured controllers: label, r.m.s. body acceleration [m/s^2], dynamic tire load over static [-] and r.m.s.
        travel over the passive car's [-], printed beside each point.
    title : str
        Axes title.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (8, 6))
    styles = {"passive": ("k-", "passive, cs swept"), "lq": ("C0-", "active LQ, at the passive travel"),
              "preview_lq": ("C2-", "preview LQ, at the passive travel")}
    for name, curve in curves.items():
        style, label = styles.get(name, ("C3-", name))
        ax.plot(curve.tire_load, curve.accel_rms, style, marker=".", label=label)
    if "passive" in curves:
        passive = curves["passive"]
        for cs, x, y in zip(passive.parameter[::3], passive.tire_load[::3], passive.accel_rms[::3]):
            ax.annotate(f"{cs:.0f}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    for i, (label, accel, tire, travel) in enumerate(points):
        ax.plot(tire, accel, "osD^vPX*"[i % 8], ms=8, color=f"C{(i + 3) % 10}", mec="k", mew=0.5, alpha=0.85,
                label=f"{label} (travel x{travel:.2f})")
    ax.set(xlabel="dynamic tire load r.m.s. / static [-]", ylabel="body acceleration r.m.s. [m/s$^2$]",
           title=title or "performance envelope")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return ax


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
