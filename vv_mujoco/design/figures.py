"""Charts of the design tools (matplotlib is imported only in this module). Every function returns its Axes.

* :func:`plot_design_chart`: a design chart (RMS or peak acceleration against travel) with lines of constant spring
  and constant damping, the optimal design curve and a chosen optimum marked.
* :func:`plot_invariant_frf`: a quarter car's FRF for a family of dampings, crossing at the invariant frequencies.
* :func:`plot_absorber_frf`: the absorbed primary's FRF for several dampings, with Den Hartog's optimum and the fixed
  points.
* :func:`plot_flat_ride`: pitch after a bump at several speeds (twin), or the residual pitch ratio against speed.

References
----------
Jazar & Marzbani (2024), §8.4-8.5, §9.4-9.5, ch. 13.
"""

from __future__ import annotations

import numpy as np

from .absorber import absorber_frf, den_hartog
from .invariant import invariant_frequencies
from .rms import DesignChart, DesignCurve

__all__ = ["plot_design_chart", "plot_invariant_frf", "plot_absorber_frf", "plot_flat_ride", "plot_pitch_responses"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 5))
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
        RMS (:func:`~vv_mujoco.design.rms.design_chart`) or peak (:func:`~vv_mujoco.design.time_response.
        bump_design_chart`) chart; thin lines join constant springs (solid) and constant dampings (dotted).
    curve : DesignCurve, optional
        Drawn as a thick line (its binding part, the Pareto front).
    optimum : int, optional
        Index of a budget of ``curve`` to mark and annotate with its design.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    ax = _axes(ax)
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
        Damping multipliers of ``car.cs``; None draws the locked suspension (``cs = 1e6 x`` nominal).
    freqs_hz : array_like, optional
        Frequencies [Hz] (default 0.3-30 Hz).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..linear import LinearModel
    from ..params import QuarterCar

    ax = _axes(ax)
    f = np.geomspace(0.3, 30.0, 2000) if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
    for factor in factors:
        cs = car.cs * (1e6 if factor is None else factor)
        lm = LinearModel(QuarterCar(car.ms, car.mu, car.ks, cs, car.kt))
        label = "locked" if factor is None else f"{factor:g} x cs"
        ax.loglog(f, np.abs(lm.frf(f, output)), lw=1.0, label=label)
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
    ax = _axes(ax)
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
    ax = _axes(ax)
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
    """
    from ..linear import LinearModel
    from ..mdof import expm

    ax = _axes(ax)
    ss = LinearModel(car).state_space()
    pitch = list(ss.states).index("pitch")
    names = list(ss.inputs)
    half = 0.5 * (car.a1 + car.a2)
    for v in speeds:
        t = np.linspace(0.0, duration, int(round(duration / 5e-4)) + 1)
        dt = t[1] - t[0]
        omega = 2 * np.pi * v / bump_length
        u = np.zeros((t.size, len(names)))
        for corner, delay in (("front", 0.0), ("rear", (car.a1 + car.a2) / v)):
            tau = t - delay
            on = (tau >= 0) & (tau <= bump_length / v)
            u[on, names.index(f"road_{corner}")] = 0.5 * height * (1 - np.cos(omega * tau[on]))
            if f"road_rate_{corner}" in names:
                u[on, names.index(f"road_rate_{corner}")] = 0.5 * height * omega * np.sin(omega * tau[on])
        phi = expm(ss.A * dt)
        gamma = np.linalg.solve(ss.A, (phi - np.eye(len(phi))) @ ss.B)
        x = np.zeros(len(phi))
        theta = np.empty(t.size)
        for k in range(t.size):
            theta[k] = x[pitch]
            x = phi @ x + gamma @ u[k]
        ax.plot(t, theta * half * 1e3, lw=1.0, label=f"{v:.3g} m/s")
    ax.set(xlabel="time after the front impact [s]", ylabel="L theta / 2 [mm]", title="pitch after a bump")
    ax.legend(fontsize=8)
    return ax
