"""``vv-mujoco design ...``: the design tools from the command line (print the optimum, draw the figure).

:func:`add_design_commands` registers the ``design`` subparser, with the subcommands ``rms``, ``bump``,
``invariant``, ``absorber``, ``flat-ride`` and ``spring``, on the subparsers of ``vv-mujoco``
(:func:`vv_mujoco.cli.build_parser`); each subcommand sets ``func`` to a function of the parsed arguments returning
the exit code. The figures are drawn by :mod:`vv_mujoco.plots`.
"""

from __future__ import annotations

import argparse
import functools

import numpy as np

from .._checks import ParameterError, integer, positive, writable_path
from ..presets import passenger_quarter_car

__all__ = ["add_design_commands"]

_FORMATTER = argparse.ArgumentDefaultsHelpFormatter
_END = " (at the end of the speed range: the minimum may lie beyond it; widen --speed-range)"
_PASSENGER = passenger_quarter_car()


def _plot_checked_first(command):
    """``command`` with its ``--plot`` path checked before any work (a bad path fails at once, not after it)."""
    @functools.wraps(command)
    def run(args) -> int:
        if args.plot:
            writable_path("--plot", args.plot)
        return command(args)

    return run


def _save(path, draw) -> None:
    """Draw (``draw()`` returns the axes) and write the figure to ``path``; nothing when ``path`` is empty."""
    if path:
        from .. import plots

        plots.save(draw(), path)
        print(f"plot written to {path}")


def _car_arguments(parser, *, damping=True) -> None:
    parser.add_argument("--ms", type=float, default=_PASSENGER.ms, help="sprung mass [kg]")
    parser.add_argument("--mu", type=float, default=_PASSENGER.mu, help="unsprung mass [kg]")
    parser.add_argument("--kt", type=float, default=_PASSENGER.kt, help="tire stiffness [N/m]")
    if damping:
        parser.add_argument("--ks", type=float, default=_PASSENGER.ks, help="suspension stiffness [N/m]")
        parser.add_argument("--cs", type=float, default=_PASSENGER.cs, help="suspension damping [N s/m]")


def _design_box_arguments(parser) -> None:
    parser.add_argument("--model", choices=["quarter_car", "one_eighth_car"], default="quarter_car",
                        help="design family: quarter car over (ks, cs) or 1/8 car over (fn, zeta)")
    _car_arguments(parser, damping=False)
    parser.add_argument("--ks-range", type=float, nargs=2, default=[12e3, 35e3], metavar=("LO", "HI"),
                        help="quarter car: suspension stiffness range [N/m]")
    parser.add_argument("--cs-range", type=float, nargs=2, default=[300.0, 6000.0], metavar=("LO", "HI"),
                        help="quarter car: damping range [N s/m]")
    parser.add_argument("--fn-range", type=float, nargs=2, default=[0.8, 1.5], metavar=("LO", "HI"),
                        help="1/8 car: natural frequency range [Hz]")
    parser.add_argument("--zeta-range", type=float, nargs=2, default=[0.05, 1.0], metavar=("LO", "HI"),
                        help="1/8 car: damping ratio range [-]")
    parser.add_argument("--travel", type=float, default=12.0, help="travel budget to report the optimum at [mm]")
    parser.add_argument("--plot", default="", help="write the design chart to this image (empty: no plot)")


def _family_and_box(args):
    from .families import OneEighthFamily, QuarterCarFamily

    if args.model == "quarter_car":
        return QuarterCarFamily(args.ms, args.mu, args.kt), tuple(args.ks_range), tuple(args.cs_range)
    return (OneEighthFamily(args.ms), tuple(2 * np.pi * np.asarray(args.fn_range)), tuple(args.zeta_range))


def _design_label(family, spring, damping) -> str:
    if family.spring_name == "wn":
        return f"fn = {spring / (2 * np.pi):.4g} Hz, zeta = {damping:.4g}"
    return f"ks = {spring:.5g} N/m, cs = {damping:.5g} N s/m (zeta = {damping / (2 * np.sqrt(spring * family.ms)):.3g})"


def _print_curve(curve, budget_mm, kind) -> int:
    family = curve.family
    rows = np.flatnonzero(np.isfinite(curve.accel))
    print(f"  {kind} travel budget [mm]  {kind} accel [m/s^2]  optimal design")
    for b in rows[:: max(1, rows.size // 8)]:
        print(f"  {1e3 * curve.travel_budget[b]:22.3f}  {curve.accel[b]:18.4f}  "
              f"{_design_label(family, curve.spring[b], curve.damping[b])}"
              f"{'' if curve.binding[b] else '  (comfort optimum, budget not binding)'}")
    b = int(np.argmin(np.abs(curve.travel_budget - budget_mm * 1e-3)))
    if not np.isfinite(curve.accel[b]):
        print(f"optimum at {budget_mm:g} mm: no design of the box meets the budget")
        return 1
    print(f"optimum at {1e3 * curve.travel_budget[b]:.3f} mm {kind} travel: {kind} accel {curve.accel[b]:.4f} m/s^2, "
          f"{_design_label(family, curve.spring[b], curve.damping[b])}")
    return 0


@_plot_checked_first
def rms_command(args) -> int:
    """RMS optimization (§8.4, §9): the optimal design curve and the optimum at a travel budget."""
    from ..roads import RoadPSD
    from ..plots import plot_design_chart
    from .rms import design_chart, design_curve
    from .white import white_velocity_road

    family, k_box, c_box = _family_and_box(args)
    for name, value in zip(("--grid NK", "--grid NC"), args.grid):
        integer(name, value, 1, 1000, "grid points")
    if args.simulate:
        if args.road != "iso":
            raise ParameterError("--simulate drives MuJoCo over realizations of an ISO 8608 road: use --road iso")
        integer("--seeds", args.seeds, 1, 10_000, "road realizations")
        positive("--duration", args.duration, "s")
    if args.road == "iso":
        road = RoadPSD.iso8608(args.road_class, n_min=args.n_range[0], n_max=args.n_range[1])
        text = f"ISO 8608 class {args.road_class}, band {args.n_range[0]:g}-{args.n_range[1]:g} cycle/m"
    else:
        gd = RoadPSD.iso8608(args.road_class).gd_n0
        velocity_psd = 4 * np.pi**2 * 0.01 * gd * args.speed
        f_max = args.f_max if args.f_max > 0 else None
        road = white_velocity_road(velocity_psd, args.speed, f_max=f_max)
        text = (f"white road velocity, {velocity_psd:.4g} (m/s)^2/Hz (class {args.road_class} level)"
                + (f", band-limited to {f_max:g} Hz" if f_max else ", unbounded"))
    budgets = np.concatenate([np.geomspace(2e-3, 60e-3, 36), [args.travel * 1e-3]])
    curve = design_curve(family, road, args.speed, k_box, c_box, np.sort(budgets))
    print(f"{args.model}: {text}, {args.speed:g} m/s")
    code = _print_curve(curve, args.travel, "RMS")
    springs, dampings = np.geomspace(*k_box, args.grid[0]), np.geomspace(*c_box, args.grid[1])
    chart = design_chart(family, springs, dampings, road, args.speed)
    if args.simulate:
        _print_simulated(args, family, chart)
    b = int(np.argmin(np.abs(curve.travel_budget - args.travel * 1e-3)))
    _save(args.plot, lambda: plot_design_chart(chart, curve, optimum=b if np.isfinite(curve.accel[b]) else None))
    return code


def _print_simulated(args, family, chart) -> None:
    """The chart's grid simulated in MuJoCo on the same ISO 8608 road: its RMS beside the analytic chart's, and the
    grid optimum of both at the travel budget."""
    import time

    from .rms import grid_design_curve, simulated_design_chart

    start = time.perf_counter()
    simulated = simulated_design_chart(family, chart.springs, chart.dampings, args.road_class, args.speed,
                                       seeds=range(args.seeds), duration=args.duration,
                                       skip=min(5.0, args.duration / 4), band=tuple(args.n_range), progress=True)
    errors = [100 * np.nanmax(np.abs(getattr(simulated, k) / getattr(chart, k) - 1)) for k in ("accel", "travel")]
    print(f"simulated in MuJoCo: {chart.accel.size} designs x {args.seeds} road seeds x {args.duration:g} s "
          f"({time.perf_counter() - start:.1f} s wall); RMS against the analytic chart: worst accel "
          f"{errors[0]:.2f} %, travel {errors[1]:.2f} %")
    for kind, grid in (("simulated", simulated), ("analytic", chart)):
        curve = grid_design_curve(grid, [args.travel * 1e-3])
        text = (f"{curve.accel[0]:.4f} m/s^2, {_design_label(family, curve.spring[0], curve.damping[0])}"
                if np.isfinite(curve.accel[0]) else "no grid design meets the budget")
        print(f"{kind} grid optimum at {args.travel:g} mm RMS travel: {text}")


@_plot_checked_first
def bump_command(args) -> int:
    """Time-response optimization on a cosine bump (§8.5): least peak acceleration for each peak travel."""
    from ..plots import plot_design_chart
    from .time_response import bump_design_chart, bump_design_curve

    family, k_box, c_box = _family_and_box(args)
    budgets = np.sort(np.concatenate([np.geomspace(2e-3, 80e-3, 30), [args.travel * 1e-3]]))
    curve = bump_design_curve(family, k_box, c_box, args.height, args.length, args.speed, budgets,
                              grid=tuple(args.grid))
    print(f"{args.model}: cosine bump {1e3 * args.height:g} mm x {args.length:g} m at {args.speed:g} m/s "
          f"(optimum on a {args.grid[0]} x {args.grid[1]} log grid)")
    code = _print_curve(curve, args.travel, "peak")
    chart = bump_design_chart(family, np.geomspace(*k_box, 5), np.geomspace(*c_box, 15), args.height, args.length,
                              args.speed)
    b = int(np.argmin(np.abs(curve.travel_budget - args.travel * 1e-3)))
    _save(args.plot, lambda: plot_design_chart(chart, curve, optimum=b if np.isfinite(curve.accel[b]) else None))
    return code


@_plot_checked_first
def invariant_command(args) -> int:
    """Natural and invariant frequencies of a quarter car (§9.4)."""
    from ..params import QuarterCar
    from ..plots import plot_invariant_frf
    from .invariant import INVARIANT_OUTPUTS, invariant_frequencies, natural_frequencies

    car = QuarterCar(args.ms, args.mu, args.ks, args.cs, args.kt)
    print("natural frequencies [Hz]: " + ", ".join(f"{k[:-3]} {v:.4g}" for k, v in natural_frequencies(car).items()))
    outputs = INVARIANT_OUTPUTS if args.output == "all" else [args.output]
    for name in outputs:
        points = invariant_frequencies(car, name)
        print(f"  {name:<18} " + "; ".join(f"{p.freq_hz:.4f} Hz |H| = {p.magnitude:.5g}" for p in points))
    _save(args.plot, lambda: plot_invariant_frf(car, "body_accel" if args.output == "all" else outputs[0]))
    return 0


@_plot_checked_first
def absorber_command(args) -> int:
    """Den Hartog's optimal absorber (§9.5) and its tuning for a primary mass-spring."""
    from .absorber import den_hartog, tune_absorber
    from ..plots import plot_absorber_frf

    opt = den_hartog(args.mass_ratio)
    print(f"mass ratio {args.mass_ratio:g}: tuning f = w2/w1 = {opt['freq_ratio']:.5f}, damping c/(2 m2 w1) = "
          f"{opt['zeta']:.5f} (c/(2 m2 w2) = {opt['absorber_zeta']:.5f}), peak |X1/X_st| = {opt['peak']:.4f} at "
          f"w/w1 = {opt['fixed_points'][0]:.4f}, {opt['fixed_points'][1]:.4f}")
    tuned = tune_absorber(args.primary_mass, args.primary_stiffness, args.mass_ratio)
    print(f"for m1 = {args.primary_mass:g} kg, k1 = {args.primary_stiffness:g} N/m: m2 = {tuned['mass']:.4g} kg, "
          f"k2 = {tuned['stiffness']:.5g} N/m, c = {tuned['damping']:.5g} N s/m")
    _save(args.plot, lambda: plot_absorber_frf(args.mass_ratio))
    return 0


@_plot_checked_first
def flat_ride_command(args) -> int:
    """Flat ride tuning of a bicycle car (ch. 13): Olley's rules and the flat-ride speed."""
    import vv_mujoco as vv

    from ..plots import plot_flat_ride_study
    from .flat_ride import (coupling, dynamic_index, flat_ride_speed, olley_criteria, ride_frequencies,
                            simulated_residual_pitch)

    car = vv.presets.jazar_bicycle_car()
    front, rear = car.front, car.rear
    front = vv.Corner(front.mu, args.front_ks or front.ks, args.front_cs or front.cs, front.kt)
    rear = vv.Corner(rear.mu, args.rear_ks or rear.ks, args.rear_cs or rear.cs, rear.kt)
    car = vv.BicycleCar(car.m, args.iy or car.Iy, car.a1, car.a2, front, rear)
    f = ride_frequencies(car)
    c = coupling(car)
    print(f"bicycle car: front {f['front_hz']:.3f} Hz, rear {f['rear_hz']:.3f} Hz, bounce {f['bounce_hz']:.3f} Hz, "
          f"pitch {f['pitch_hz']:.3f} Hz; dynamic index {dynamic_index(car):.3f}; a2 k2 - a1 k1 = "
          f"{c['stiffness']:.5g} N (0: uncoupled)")
    for rule in olley_criteria(car):
        print(f"  Olley: {rule['rule']:<58} {rule['value']:.4g} (limit {rule['limit']:g}) "
              f"{'met' if rule['met'] else 'not met'}")
    sweep = flat_ride_speed(car, tuple(args.speed_range), bump_length=args.bump_length)
    print(f"flat-ride speed (linear twin): {sweep.speed:.3f} m/s, residual pitch ratio {sweep.ratio_min:.4f}; the rear "
          f"catches up after {sweep.catch_up_cycles:.3f} front cycles{_END if sweep.at_end else ''}")
    sweeps = {"linear twin": sweep}
    if args.simulate:
        speeds = np.geomspace(*args.speed_range, args.points)
        sim = simulated_residual_pitch(car, speeds, bump_length=args.bump_length, height=args.height)
        print(f"MuJoCo, linear dampers: {sim.speed:.3f} m/s (ratio {sim.ratio_min:.4f}){_END if sim.at_end else ''}")
        sweeps["MuJoCo, linear"] = sim
        if args.rebound_share != 0.5 or np.isfinite(args.knee):
            damper = vv.Damper(rebound_share=args.rebound_share, knee=args.knee, knee_ratio=args.knee_ratio)
            nonlinear = vv.BicycleCar(car.m, car.Iy, car.a1, car.a2,
                                      vv.Corner(front.mu, front.ks, front.cs, front.kt, damper=damper),
                                      vv.Corner(rear.mu, rear.ks, rear.cs, rear.kt, damper=damper))
            sim_nl = simulated_residual_pitch(nonlinear, speeds, bump_length=args.bump_length, height=args.height)
            print(f"MuJoCo, damper rebound share {args.rebound_share:g}, knee {args.knee:g} m/s: "
                  f"{sim_nl.speed:.3f} m/s (ratio {sim_nl.ratio_min:.4f}){_END if sim_nl.at_end else ''}")
            sweeps["MuJoCo, nonlinear damper"] = sim_nl
    _save(args.plot, lambda: plot_flat_ride_study(car, sweeps, bump_length=args.bump_length, height=args.height))
    return 0


def spring_command(args) -> int:
    """Spring and damper calculators (ch. 1 and 4)."""
    from . import springs

    if args.kind == "coil":
        k = springs.coil_spring_rate(args.wire_diameter, args.coil_diameter, args.coils, shear_modulus=args.g)
        print(f"coil spring rate: {k:.6g} N/m (G d^4 / (8 n D^3), eq. 1.5)")
    elif args.kind == "leaf":
        k = springs.semi_elliptic_leaf_rate(args.half_length, args.width, args.thickness, leaves=args.leaves,
                                            full_length_leaves=args.full_length_leaves, youngs_modulus=args.e)
        print(f"semi-elliptic leaf spring rate 2F/x: {k:.6g} N/m ((2 n + n') E b t^3 / (6 L^3), eq. 1.17)")
    elif args.kind == "torsion":
        k = springs.torsion_bar_rate(args.diameter, args.length, inner_diameter=args.inner_diameter,
                                     shear_modulus=args.g)
        print(f"torsion bar rate: {k:.6g} N m/rad (pi G (do^4 - di^4) / (32 l), eqs. 1.23, 1.28)")
    else:
        combine = springs.series if args.kind == "series" else springs.parallel
        print(f"{args.kind}: equivalent rate {combine(*args.rates):.6g} (unit of the inputs; eqs. 4.29-4.36)")
    return 0


def add_design_commands(subparsers) -> argparse.ArgumentParser:
    """Register ``design`` and its subcommands on ``subparsers`` (from ``ArgumentParser.add_subparsers``).

    Returns the ``design`` parser. Every subcommand sets ``func(args) -> exit code``.
    """
    design = subparsers.add_parser("design", help="analysis and design tools (book ch. 1, 4, 8, 9, 13)",
                                   formatter_class=_FORMATTER,
                                   description="Design tools of Jazar & Marzbani (2024): print the optimum, draw the "
                                               "figure.")
    sub = design.add_subparsers(dest="design_command", required=True)

    rms = sub.add_parser("rms", formatter_class=_FORMATTER, help="RMS optimization on a road spectrum (§8.4, §9)")
    _design_box_arguments(rms)
    rms.add_argument("--road", choices=["iso", "white"], default="iso",
                     help="ISO 8608 class, or white road velocity of the same level")
    rms.add_argument("--road-class", default="C", help="ISO 8608 class letter A-H (sets the road level)")
    rms.add_argument("--n-range", type=float, nargs=2, default=[0.011, 2.83], metavar=("LO", "HI"),
                     help="ISO road: spatial band [cycle/m]")
    rms.add_argument("--f-max", type=float, default=25.0,
                     help="white road: upper band limit [Hz] (0: unbounded, quarter car only)")
    rms.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    rms.add_argument("--grid", type=int, nargs=2, default=[5, 15], metavar=("NK", "NC"),
                     help="springs and dampings of the design chart (log spaced over the box)")
    rms.add_argument("--simulate", action="store_true",
                     help="also simulate the chart's grid in MuJoCo on realizations of the ISO road (vv.sweep)")
    rms.add_argument("--seeds", type=int, default=4, help="with --simulate: road realizations per design")
    rms.add_argument("--duration", type=float, default=60.0, help="with --simulate: simulated time per run [s]")
    rms.set_defaults(func=rms_command)
    _add_time_and_frequency_commands(sub)
    _add_flat_ride_command(sub)
    _add_spring_commands(sub)
    return design


def _add_time_and_frequency_commands(sub) -> None:
    """The ``bump``, ``invariant`` and ``absorber`` subcommands."""
    bump = sub.add_parser("bump", formatter_class=_FORMATTER, help="peak acceleration vs peak travel on a bump (§8.5)")
    _design_box_arguments(bump)
    bump.add_argument("--height", type=float, default=0.02, help="cosine bump height [m]")
    bump.add_argument("--length", type=float, default=2.0, help="cosine bump length [m]")
    bump.add_argument("--speed", type=float, default=5.0, help="speed [m/s]")
    bump.add_argument("--grid", type=int, nargs=2, default=[41, 61], metavar=("NK", "NC"),
                      help="log grid of the optimum (springs, dampings)")
    bump.set_defaults(func=bump_command)

    inv = sub.add_parser("invariant", formatter_class=_FORMATTER,
                         help="natural and invariant frequencies of a quarter car (§9.4)")
    _car_arguments(inv)
    inv.add_argument("--output", default="all", help="an output (body_accel, suspension_travel, tire_force, ...) "
                                                     "or all")
    inv.add_argument("--plot", default="", help="write the FRF family (first output) to this image")
    inv.set_defaults(func=invariant_command)

    ab = sub.add_parser("absorber", formatter_class=_FORMATTER, help="Den Hartog's optimal absorber (§9.5)")
    ab.add_argument("--mass-ratio", type=float, default=0.1, help="absorber mass / primary mass [-]")
    ab.add_argument("--primary-mass", type=float, default=375.0, help="primary mass m1 [kg]")
    ab.add_argument("--primary-stiffness", type=float, default=20e3, help="primary stiffness k1 [N/m]")
    ab.add_argument("--plot", default="", help="write the absorbed FRFs to this image")
    ab.set_defaults(func=absorber_command)


def _add_flat_ride_command(sub) -> None:
    """The ``flat-ride`` subcommand."""
    fr = sub.add_parser("flat-ride", formatter_class=_FORMATTER,
                        help="flat ride tuning of the bicycle car (ch. 13); presets.jazar_bicycle_car with overrides")
    fr.add_argument("--front-ks", type=float, default=0.0, help="front axle suspension stiffness [N/m] (0: preset)")
    fr.add_argument("--rear-ks", type=float, default=0.0, help="rear axle suspension stiffness [N/m] (0: preset)")
    fr.add_argument("--front-cs", type=float, default=0.0, help="front axle damping [N s/m] (0: preset)")
    fr.add_argument("--rear-cs", type=float, default=0.0, help="rear axle damping [N s/m] (0: preset)")
    fr.add_argument("--iy", type=float, default=0.0, help="pitch inertia [kg m^2] (0: preset)")
    fr.add_argument("--speed-range", type=float, nargs=2, default=[5.0, 60.0], metavar=("LO", "HI"),
                    help="speeds searched [m/s]")
    fr.add_argument("--bump-length", type=float, default=0.5, help="cosine bump length [m]")
    fr.add_argument("--height", type=float, default=0.02, help="bump height for the simulations [m]")
    fr.add_argument("--simulate", action="store_true", help="also sweep the speeds in MuJoCo")
    fr.add_argument("--points", type=int, default=15, help="speeds of the MuJoCo sweep (log spaced)")
    fr.add_argument("--rebound-share", type=float, default=0.5,
                    help="with --simulate: damper share in rebound (0.5: linear; 0.7: 30/70 asymmetric)")
    fr.add_argument("--knee", type=float, default=float("inf"), help="with --simulate: damper knee speed [m/s]")
    fr.add_argument("--knee-ratio", type=float, default=1.0, help="with --simulate: slope ratio beyond the knee [-]")
    fr.add_argument("--plot", default="", help="write the pitch ratio against speed to this image")
    fr.set_defaults(func=flat_ride_command)


def _add_spring_commands(sub) -> None:
    """The ``spring`` subcommand and its calculators."""
    sp = sub.add_parser("spring", formatter_class=_FORMATTER, help="spring and damper calculators (ch. 1, 4)")
    kinds = sp.add_subparsers(dest="kind", required=True)
    coil = kinds.add_parser("coil", formatter_class=_FORMATTER, help="coil spring rate (eq. 1.5)")
    coil.add_argument("--wire-diameter", type=float, required=True, help="wire diameter d [m]")
    coil.add_argument("--coil-diameter", type=float, required=True, help="mean coil diameter D [m]")
    coil.add_argument("--coils", type=float, required=True, help="active coils n [-]")
    coil.add_argument("--g", type=float, default=80e9, help="shear modulus [Pa]")
    leaf = kinds.add_parser("leaf", formatter_class=_FORMATTER, help="semi-elliptic leaf spring rate (eq. 1.17)")
    leaf.add_argument("--half-length", type=float, required=True, help="half length of the longest leaf L [m]")
    leaf.add_argument("--width", type=float, required=True, help="leaf width b [m]")
    leaf.add_argument("--thickness", type=float, required=True, help="leaf thickness t [m]")
    leaf.add_argument("--leaves", type=int, default=1, help="number of leaves n")
    leaf.add_argument("--full-length-leaves", type=int, default=None, help="full-length leaves n' (default n)")
    leaf.add_argument("--e", type=float, default=210e9, help="Young's modulus [Pa]")
    tor = kinds.add_parser("torsion", formatter_class=_FORMATTER, help="torsion bar rate (eqs. 1.23, 1.28)")
    tor.add_argument("--diameter", type=float, required=True, help="outer diameter [m]")
    tor.add_argument("--length", type=float, required=True, help="active length [m]")
    tor.add_argument("--inner-diameter", type=float, default=0.0, help="inner diameter [m] (0: solid)")
    tor.add_argument("--g", type=float, default=80e9, help="shear modulus [Pa]")
    for name in ("series", "parallel"):
        p = kinds.add_parser(name, formatter_class=_FORMATTER, help=f"rates in {name} (eqs. 4.29-4.36)")
        p.add_argument("rates", type=float, nargs="+", help="stiffnesses [N/m] or damping coefficients [N s/m]")
    sp.set_defaults(func=spring_command)
