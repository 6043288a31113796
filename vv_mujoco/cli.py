"""Command line: ``vv-mujoco demo``, ``validate``, ``report``, ``rollout``, ``separation``, ``hysteresis``,
``benchmark`` (:mod:`vv_mujoco.envs.benchmark_cli`) and ``design ...`` (:mod:`vv_mujoco.design.cli`).

The CLI is thin: it calls :mod:`vv_mujoco.validate` or the environments of :mod:`vv_mujoco.envs` and prints; errors
of the package print one line and exit 2. Output files are checked (their folders created) before any work is done.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from . import presets
from ._checks import ParameterError, writable_path
from .design.cli import add_design_commands
from .envs.benchmark_cli import add_benchmark_command

PRESETS = tuple(presets.__all__)
"""The parameter sets of :mod:`vv_mujoco.presets`, by function name (``--model`` choices)."""

_QUARTER_CARS = tuple(name for name in PRESETS if type(getattr(presets, name)()).__name__ in ("QuarterCar",
                                                                                              "OneEighthCar"))
_DEMO_BAND = (0.011, 2.83)  # [cycle/m] the ISO 8608 classification band, synthesized by the demo's road


def _table(title: str) -> None:
    print(f"\n{title}")
    print(f"  {'check':<52} {'measured':>11} {'bar':>9}  ok  {'elapsed':>8}", flush=True)


def _row(name: str, value: float, bar: float | None, start: float) -> bool:
    """Print one row as soon as it is computed; return whether it meets its bar (a row without a bar is reported
    only)."""
    passed = bar is None or bool(value <= bar)
    verdict = "-  " if bar is None else "yes" if passed else "NO "
    limit = f"{'-':>9}" if bar is None else f"{bar:>9.1e}"
    elapsed = time.perf_counter() - start
    print(f"  {name:<52} {value:>11.3e} {limit}  {verdict} {elapsed:7.1f}s", flush=True)
    return passed


def _rows(rows, start: float) -> bool:
    ok = True
    for name, value, bar in rows:
        ok &= _row(name, value, bar, start)
    return ok


def validate_command(args) -> int:
    """Print the cross-validation rows of each chosen preset as they are computed; exit 1 if a bar is missed."""
    from .validate import road_rows, validation_rows

    start = time.perf_counter()
    names = list(PRESETS) if args.model == "all" else [args.model]
    _table("generated ISO 8608 profiles (20 km, dx 0.1 m, seeds 0-2) vs their PSD")
    ok = _rows(road_rows(), start)
    for i, name in enumerate(names, 1):
        _table(f"[{i}/{len(names)}] {name} (MuJoCo vs analytic twin and solve_ivp)")
        ok &= _rows(validation_rows(getattr(presets, name)(), contact=not args.point_only), start)
    verdict = "every check meets its bar" if ok else "SOME CHECKS MISS THEIR BAR"
    print(f"\n{verdict} ({time.perf_counter() - start:.0f} s; rows with bar '-' are reported without a claim)")
    return 0 if ok else 1


def report_command(args) -> int:
    """Write the validation report (an HTML page with its figures) to ``--out``, a row printed per check."""
    from pathlib import Path

    from .report import read_benchmark, write_report

    writable_path("--out", Path(args.out) / "index.html")
    if args.benchmark is not None:
        read_benchmark(args.benchmark)
    start = time.perf_counter()
    index = write_report(args.out, quick=args.quick, benchmark=args.benchmark, progress=lambda line: print(
        line, flush=True))
    print(f"report written to {index} ({time.perf_counter() - start:.1f} s)")
    return 0


def demo_command(args) -> int:
    """A quarter car over a random ISO class C road: the validation table, the RMS responses and a figure."""
    import vv_mujoco as vv
    from . import plots
    from .validate import check_frf, validation_rows

    plot = writable_path("--plot", args.plot)
    start = time.perf_counter()
    car = vv.presets.passenger_quarter_car()
    _table("passenger quarter car: MuJoCo vs analytic twin and solve_ivp (point tire; the contact tire is in "
           "vv-mujoco validate)")
    ok = _rows(validation_rows(car, contact=False), start)
    road = vv.RoadPSD.iso8608("C", n_min=_DEMO_BAND[0], n_max=_DEMO_BAND[1])
    profile = road.sample(args.seconds * args.speed, 0.05, args.seed)
    trajectory = vv.Simulator(car, profile, args.speed).run(args.seconds * 0.999)
    lm = vv.LinearModel(car)
    analytic = lm.rms(road, args.speed)
    unbounded = lm.rms(vv.RoadPSD.iso8608("C"), args.speed)
    print(f"\nISO 8608 class C, {args.speed:g} m/s, {args.seconds:g} s (seed {args.seed}), road band "
          f"{_DEMO_BAND[0]:g}-{_DEMO_BAND[1]:g} cycle/m: RMS responses")
    print(f"  {'output':<20} {'MuJoCo':>10} {'analytic':>10} {'(all n)':>10}")
    for name, unit in (("body_accel", "m/s^2"), ("suspension_travel", "m"), ("tire_force", "N")):
        sim = float(np.sqrt(np.mean(trajectory.output(name) ** 2)))
        print(f"  {name:<20} {sim:10.4g} {analytic[name]:10.4g} {unbounded[name]:10.4g} {unit}")
    print("  analytic: LinearModel.rms over the same band as the synthesized profile; (all n): over the whole ISO\n"
          "  spectrum, which adds the road's power outside the band (most of it short waves, above the wheel hop)")
    frf = check_frf(car, np.geomspace(0.5, 20, 15))
    _save(plot, lambda: plots.plot_model_check(lm, trajectory, frf, title=f"ISO 8608 class C road at "
                                                                          f"{args.speed:g} m/s, {args.seconds:g} s"))
    print(f"demo took {time.perf_counter() - start:.1f} s")
    return 0 if ok else 1


def _metric_line(key: str, value) -> str:
    from .metrics import metric_unit

    units = {"bump_stop_strikes": "steps", "reward": "-", "diverged": ""}
    unit = units.get(key, metric_unit(key))
    text = f"{value:.6g}" if isinstance(value, float) else str(value)
    return f"  {key:<34} {text:>12} {unit}"


def rollout_command(args) -> int:
    """Run one episode of a policy in an environment headless: print its metrics, optionally write an mp4."""
    import json

    import vv_mujoco as vv
    from .envs.policies import as_policy, run_episode, training_overrides

    video = writable_path("--video", args.video) if args.video else None
    report = writable_path("--json", args.json) if args.json else None
    base_kwargs = {"render_mode": "rgb_array", "width": args.width, "height": args.height,
                   "camera": args.camera} if video else {}
    trained = training_overrides(args.policy)  # a saved policy runs in the env it was trained in
    probe = vv.make_env(args.env_id, overrides=trained)
    control_hz = probe.unwrapped.config.timing.control_hz
    probe.close()
    steps = int(round(args.seconds * control_hz))
    if steps < 1 or abs(steps - args.seconds * control_hz) > 1e-6 * max(1.0, steps):
        raise ParameterError(f"--seconds must be a positive whole number of control periods of {1 / control_hz:g} s, "
                             f"got {args.seconds!r}")
    timing = {**trained.get("timing", {}), "episode_seconds": steps / control_hz}
    env = vv.make_env(args.env_id, overrides={**trained, "timing": timing}, **base_kwargs)
    policy = as_policy(args.policy, env)
    every = max(1, int(round(control_hz / args.fps))) if video else 0
    bar = None
    try:
        from tqdm import tqdm

        bar = tqdm(total=steps, unit="step", desc=f"{args.policy} on {env.spec.id}", disable=None, leave=False)
    except ImportError:  # the progress bar is optional
        pass
    start = time.perf_counter()
    try:
        info, frames = run_episode(env, policy, seed=args.seed, render_every=every,
                                   progress=bar.update if bar is not None else None)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - start
    metrics = info["episode_metrics"]
    print(f"{args.policy} on {env.spec.id}: {metrics['steps']} steps ({metrics['steps'] / control_hz:g} s), "
          f"road class {metrics['road_class']}, {metrics['speed']:.2f} m/s, road seed {metrics['road_seed']}, "
          f"{wall:.1f} s wall")
    for key, value in metrics.items():
        if key not in ("road_class", "speed", "road_seed", "steps"):
            print(_metric_line(key, value))
    if video:
        from .render import write_video

        write_video(np.stack(frames), video, fps=control_hz / every)
        print(f"video: {len(frames)} frames at {control_hz / every:g} fps -> {video}")
    if report:
        report.write_text(json.dumps({"env_id": env.spec.id, "policy": args.policy, "seed": args.seed, **metrics},
                                     indent=2, default=str))
    env.close()
    return 0


def separation_command(args) -> int:
    """Simulate the separation map of a preset and plot it with the analytic limit Y_sep(f)."""
    from .plots import plot_separation_map
    from .separation import separation_map

    plot = writable_path("--plot", args.plot)
    car = getattr(presets, args.model)()
    freqs = np.geomspace(args.fmin, args.fmax, args.nf)
    ratios = np.geomspace(args.rmin, args.rmax, args.nr)
    result = separation_map(car, freqs, ratios, relative=True, speed=args.speed)
    print(f"{args.model}: steady harmonic road, amplitudes {args.rmin:g}-{args.rmax:g} x Y_sep(f), corner "
          f"{result.corner or '(the only one)'}; at the largest amplitude: airborne share of the time and peak tire "
          "force over the static load")
    print(f"  {'f [Hz]':>8} {'Y_sep [mm]':>11} {'onset [mm]':>11} {'airborne [-]':>13} {'impact [x static]':>18}")
    for i, f in enumerate(freqs):
        hit = np.flatnonzero(result.separated[i])
        onset = f"{1e3 * result.amplitudes[i, hit[0]]:11.3f}" if hit.size else f"{'none':>11}"
        print(f"  {f:8.3g} {1e3 * result.limit[i]:11.3f} {onset} {result.airborne_fraction[i, -1]:13.3f} "
              f"{result.impact[i, -1]:18.3f}")
    _save(plot, lambda: plot_separation_map(result))
    return 0


def hysteresis_command(args) -> int:
    """Force-deflection loops of a damper law; prints the energy dissipated per cycle (book eq. 4.13)."""
    import vv_mujoco as vv
    from .elements import hysteresis_loop, loop_energy
    from .plots import plot_hysteresis

    plot = writable_path("--plot", args.plot)
    mr = None if args.mr_alpha <= 0 else vv.MRDamper(args.mr_alpha, args.mr_i_max)
    corner = vv.Corner(mu=45.0, ks=20e3, cs=args.cs, kt=200e3, semi_active=mr,
                       damper=vv.Damper(rebound_share=args.rebound_share, knee=args.knee,
                                        knee_ratio=args.knee_ratio, quadratic=args.quadratic, friction=args.friction))
    print(f"damper: cs {args.cs:g} N s/m, rebound share {args.rebound_share:g}, knee {args.knee:g} m/s, "
          f"knee ratio {args.knee_ratio:g}, quadratic {args.quadratic:g} N s^2/m^2, friction {args.friction:g} N"
          + (f", MR {args.mr_alpha:g} N/A at {args.current:g} A" if mr else "") + f"; amplitude {args.amplitude:g} m")
    for f in args.freqs:
        x, force = hysteresis_loop(corner, args.amplitude, f, current=args.current, points=4001)
        linear = np.pi * args.cs * 2 * np.pi * f * args.amplitude**2
        print(f"  {f:6.3g} Hz: {loop_energy(x, force):10.4g} J/cycle (linear cs: {linear:.4g} J/cycle)")
    _save(plot, lambda: plot_hysteresis(corner, args.amplitude, args.freqs, current=args.current))
    return 0


def _save(path, draw) -> None:
    """Draw a figure of :mod:`vv_mujoco.plots` and write it to ``path``."""
    from . import plots

    try:
        ax = draw()
    except ImportError as error:
        raise ParameterError(str(error)) from None
    plots.save(ax, path)
    print(f"plot written to {path}")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``vv-mujoco`` (every subcommand, with its defaults in --help)."""
    fmt = argparse.ArgumentDefaultsHelpFormatter
    parser = argparse.ArgumentParser(prog="vv-mujoco", description=__doc__.splitlines()[0], formatter_class=fmt)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="quarter car over a random road: validation table and a figure",
                          formatter_class=fmt)
    demo.add_argument("--seconds", type=float, default=60.0, help="simulated time [s]")
    demo.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    demo.add_argument("--seed", type=int, default=0, help="road seed")
    demo.add_argument("--plot", default="vv_demo.png", help="output image path")
    demo.set_defaults(func=demo_command)
    val = sub.add_parser("validate", help="cross-validate MuJoCo models against their twins, row by row",
                         formatter_class=fmt)
    val.add_argument("--model", choices=[*PRESETS, "all"], default="all", help="a preset of vv_mujoco.presets")
    val.add_argument("--point-only", action="store_true", help="skip the contact-tire (height field) checks")
    val.set_defaults(func=validate_command)
    rep = sub.add_parser("report", help="an HTML page of every check with its figures and bars (self-contained)",
                         formatter_class=fmt)
    rep.add_argument("--out", default="vv_report", help="folder of index.html and the figures' PNG files")
    rep.add_argument("--quick", action="store_true", help="one preset (passenger_quarter_car), point tire and the "
                                                          "contact statics, fewer FRF frequencies (about 20 s)")
    rep.add_argument("--benchmark", default=None, metavar="PATH.json",
                     help="also show the table of vv-mujoco benchmark (its DIR/benchmark.json)")
    rep.set_defaults(func=report_command)
    roll = sub.add_parser("rollout", help="run a policy in an environment headless; metrics and an mp4",
                          formatter_class=fmt)
    roll.add_argument("env_id", help="a registered id (vv_mujoco/QuarterCarActive-v0), a shipped spec name or a "
                                     "spec file")
    roll.add_argument("--policy", default="passive",
                      help="passive, skyhook, lqr, preview_lqr, clipped_optimal, PATH.zip (a saved SB3 model) or "
                           "PATH.npz (an ARS linear policy)")
    roll.add_argument("--video", default=None, help="write an mp4 here (folders are created)")
    roll.add_argument("--seconds", type=float, default=10.0, help="episode length [s]")
    roll.add_argument("--seed", type=int, default=0, help="environment seed (road class, speed, realization)")
    roll.add_argument("--fps", type=float, default=25.0, help="video frame rate [1/s] (a divisor of the control rate)")
    roll.add_argument("--width", type=int, default=480, help="video width [pixels], <= 640")
    roll.add_argument("--height", type=int, default=360, help="video height [pixels], <= 480")
    roll.add_argument("--camera", default=None, help="camera: chase (default with several corners; follows the "
                                                     "body) or side (fixed to the road frame)")
    roll.add_argument("--json", default=None, help="also write the metrics to this JSON file")
    roll.set_defaults(func=rollout_command)
    sep = sub.add_parser("separation", help="tire-road separation map with the analytic limit (book ch. 14)",
                         formatter_class=fmt)
    sep.add_argument("--model", choices=list(_QUARTER_CARS), default="passenger_quarter_car",
                     help="a quarter-car or 1/8-car preset")
    sep.add_argument("--fmin", type=float, default=1.0, help="lowest road frequency [Hz]")
    sep.add_argument("--fmax", type=float, default=25.0, help="highest road frequency [Hz]")
    sep.add_argument("--nf", type=int, default=12, help="number of frequencies (log spaced)")
    sep.add_argument("--rmin", type=float, default=0.5, help="smallest amplitude, as a multiple of Y_sep(f)")
    sep.add_argument("--rmax", type=float, default=2.0, help="largest amplitude, as a multiple of Y_sep(f)")
    sep.add_argument("--nr", type=int, default=13, help="number of amplitudes (log spaced)")
    sep.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    sep.add_argument("--plot", default="vv_separation.png", help="output image path")
    sep.set_defaults(func=separation_command)
    hys = sub.add_parser("hysteresis", help="force-deflection loops of a damper law (book ch. 2.3)",
                         formatter_class=fmt)
    hys.add_argument("--cs", type=float, default=1500.0, help="mean low-speed damping [N s/m]")
    hys.add_argument("--rebound-share", type=float, default=0.7, help="share of the damping in rebound (0-1)")
    hys.add_argument("--knee", type=float, default=float("inf"), help="knee speed [m/s]")
    hys.add_argument("--knee-ratio", type=float, default=1.0, help="slope beyond the knee / slope below it")
    hys.add_argument("--quadratic", type=float, default=0.0, help="quadratic coefficient [N s^2/m^2]")
    hys.add_argument("--friction", type=float, default=0.0, help="Coulomb friction force [N]")
    hys.add_argument("--mr-alpha", type=float, default=0.0, help="MR damper: yield force per ampere [N/A] (0: none)")
    hys.add_argument("--mr-i-max", type=float, default=2.0, help="MR damper: largest current [A]")
    hys.add_argument("--current", type=float, default=0.0, help="command current of an MR damper [A]")
    hys.add_argument("--amplitude", type=float, default=0.03, help="travel amplitude [m]")
    hys.add_argument("--freqs", type=float, nargs="+", default=[0.5, 1.0, 2.0, 4.0], help="frequencies [Hz]")
    hys.add_argument("--plot", default="vv_hysteresis.png", help="output image path")
    hys.set_defaults(func=hysteresis_command)
    add_benchmark_command(sub)
    add_design_commands(sub)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, FileNotFoundError) as error:
        print(f"vv-mujoco: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
