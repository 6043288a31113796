"""Command line: ``vv-mujoco demo``, ``validate``, ``rollout``, ``separation`` and ``hysteresis``.

The CLI is thin: it calls :mod:`vv_mujoco.validate` or the environments of :mod:`vv_mujoco.envs` and prints; errors
of the package print one line and exit 2.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from . import presets
from ._checks import ParameterError

_MODELS = {
    "one_eighth_car": presets.one_eighth_car,
    "quarter_car": presets.passenger_quarter_car,
    "mathworks_quarter_car": presets.mathworks_quarter_car,
}


def _print_table(title: str, rows) -> bool:
    print(f"\n{title}")
    print(f"  {'check':<46} {'measured':>11} {'bar':>9}  ok")
    ok = True
    for name, value, bar in rows:
        passed = value <= bar
        ok &= passed
        print(f"  {name:<46} {value:>11.3e} {bar:>9.1e}  {'yes' if passed else 'NO'}")
    return ok


def validate_command(args) -> int:
    """Print the cross-validation table for each chosen preset; exit 1 if a bar is missed."""
    from .validate import validation_table

    from .validate import check_road_psd

    names = list(_MODELS) if args.model == "all" else [args.model]
    roads = [check_road_psd(road_class, seed=seed) for road_class in "ABCDEFGH" for seed in range(3)]
    road_rows = [("every class A-H: Welch / target in 1/3 octaves", max(r["band_ratio_error"] for r in roads), 0.1),
                 ("every class A-H: band variance, rel. error", max(abs(r["variance_error"]) for r in roads), 0.05)]
    ok = _print_table("generated ISO 8608 profiles (20 km, dx 0.1 m, seeds 0-2) vs their PSD", road_rows)
    for name in names:
        ok &= _print_table(f"{name} (MuJoCo vs analytic twin and solve_ivp)", validation_table(_MODELS[name]()))
    return 0 if ok else 1


def demo_command(args) -> int:
    """A quarter car over a random ISO class C road: the validation table, the RMS responses and a plot."""
    import vv_mujoco as vv
    from .validate import check_frf, validation_table

    start = time.perf_counter()
    car = vv.presets.passenger_quarter_car()
    ok = _print_table("passenger quarter car: MuJoCo vs analytic twin and solve_ivp (point tire; the contact tire "
                      "is in vv-mujoco validate)", validation_table(car, contact=False))
    road = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    profile = road.sample(args.seconds * args.speed, 0.05, args.seed)
    trajectory = vv.Simulator(car, profile, args.speed).run(args.seconds * 0.999)
    analytic = vv.LinearModel(car).rms(road, args.speed)
    print(f"\nISO 8608 class C, {args.speed:g} m/s, {args.seconds:g} s (seed {args.seed}): RMS responses")
    for name, unit in (("body_accel", "m/s^2"), ("suspension_travel", "m"), ("tire_force", "N")):
        sim = float(np.sqrt(np.mean(trajectory.output(name) ** 2)))
        print(f"  {name:<20} MuJoCo {sim:10.4g}  analytic {analytic[name]:10.4g} {unit}")
    freqs = np.geomspace(0.5, 20, 15)
    frf = check_frf(car, freqs)
    _plot(args.plot, trajectory, frf)
    print(f"demo took {time.perf_counter() - start:.1f} s")
    return 0 if ok else 1


def _plot(path, trajectory, frf) -> None:
    def draw():
        import matplotlib.pyplot as plt

        fig, (ax_t, ax_f) = plt.subplots(2, 1, figsize=(8, 7))
        window = trajectory.t <= min(10.0, trajectory.t[-1])
        ax_t.plot(trajectory.t[window], trajectory.body_accel[window], lw=0.8)
        ax_t.set(xlabel="time [s]", ylabel="body acceleration [m/s$^2$]", title="quarter car, ISO 8608 class C road")
        for name in ("body_accel", "tire_force"):
            ax_f.loglog(frf["freqs_hz"], np.abs(frf["analytic"][name]), "-", label=f"{name} analytic")
            ax_f.loglog(frf["freqs_hz"], np.abs(frf["simulated"][name]), "o", ms=4, label=f"{name} MuJoCo sine dwell")
        ax_f.set(xlabel="frequency [Hz]", ylabel="|response| per m of road", title="frequency response")
        ax_f.legend(fontsize=8)
        return ax_f

    _save(path, draw)


def rollout_command(args) -> int:
    """Run one episode of a policy in an environment headless: print its metrics, optionally write an mp4."""
    import json
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")  # before MuJoCo is first imported
    import vv_mujoco as vv
    from .envs.policies import as_policy, run_episode, training_overrides

    base_kwargs = {"render_mode": "rgb_array"} if args.video else {}
    if args.video:
        base_kwargs.update(width=args.width, height=args.height, camera=args.camera)
    trained = training_overrides(args.policy)  # a saved policy runs in the env it was trained in
    probe = vv.make_env(args.env_id, overrides=trained)
    control_hz = probe.unwrapped.config.timing["control_hz"]
    probe.close()
    steps = int(round(args.seconds * control_hz))
    if steps < 1 or abs(steps - args.seconds * control_hz) > 1e-6 * max(1.0, steps):
        raise ParameterError(f"--seconds must be a positive whole number of control periods of {1 / control_hz:g} s, "
                             f"got {args.seconds!r}")
    timing = {**trained.get("timing", {}), "episode_seconds": steps / control_hz}
    env = vv.make_env(args.env_id, overrides={**trained, "timing": timing}, **base_kwargs)
    policy = as_policy(args.policy, env)
    every = max(1, int(round(control_hz / args.fps))) if args.video else 0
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
        if key in ("road_class", "speed", "road_seed", "steps"):
            continue
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"  {key:<34} {text}")
    if args.video:
        from .render import write_video

        write_video(np.stack(frames), args.video, fps=control_hz / every)
        print(f"video: {len(frames)} frames at {control_hz / every:g} fps -> {args.video}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"env_id": env.spec.id, "policy": args.policy, "seed": args.seed, **metrics}, handle,
                      indent=2, default=str)
    env.close()
    return 0


def separation_command(args) -> int:
    """Simulate the separation map of a preset and plot it with the analytic limit Y_sep(f)."""
    from .plots import plot_separation_map
    from .separation import separation_map

    car = _MODELS[args.model]()
    freqs = np.geomspace(args.fmin, args.fmax, args.nf)
    ratios = np.geomspace(args.rmin, args.rmax, args.nr)
    result = separation_map(car, freqs, ratios, relative=True, speed=args.speed)
    print(f"{args.model}: steady harmonic road, amplitudes {args.rmin:g}-{args.rmax:g} x Y_sep(f)")
    print(f"  {'f [Hz]':>8} {'Y_sep [mm]':>11} {'onset [mm]':>11} {'airborne at max':>16} {'impact at max':>14}")
    for i, f in enumerate(freqs):
        hit = np.flatnonzero(result.separated[i])
        onset = f"{1e3 * result.amplitudes[i, hit[0]]:11.3f}" if hit.size else f"{'none':>11}"
        print(f"  {f:8.3g} {1e3 * result.limit[i]:11.3f} {onset} {result.airborne_fraction[i, -1]:16.3f} "
              f"{result.impact[i, -1]:14.3f}")
    _save(args.plot, lambda: plot_separation_map(result))
    return 0


def hysteresis_command(args) -> int:
    """Force-deflection loops of a damper law; prints the energy dissipated per cycle (book eq. 4.13)."""
    import vv_mujoco as vv
    from .elements import hysteresis_loop, loop_energy
    from .plots import plot_hysteresis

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
        print(f"  {f:6.3g} Hz: {loop_energy(x, force):10.4g} J/cycle (linear cs: {linear:.4g} J)")
    _save(args.plot, lambda: plot_hysteresis(corner, args.amplitude, args.freqs, current=args.current))
    return 0


def _save(path, draw) -> None:
    """Draw with matplotlib (Agg) and save to ``path``."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ParameterError("the plot needs matplotlib: pip install 'vv_mujoco[plot]'") from error
    ax = draw()
    ax.figure.tight_layout()
    ax.figure.savefig(path, dpi=110)
    plt.close(ax.figure)
    print(f"plot written to {path}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="vv-mujoco", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="quarter car over a random road: validation table and a plot")
    demo.add_argument("--seconds", type=float, default=60.0, help="simulated time [s]")
    demo.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    demo.add_argument("--seed", type=int, default=0, help="road seed")
    demo.add_argument("--plot", default="vv_demo.png", help="output image path")
    demo.set_defaults(func=demo_command)
    val = sub.add_parser("validate", help="cross-validate MuJoCo models against their twins")
    val.add_argument("--model", choices=[*_MODELS, "all"], default="all")
    val.set_defaults(func=validate_command)
    roll = sub.add_parser("rollout", help="run a policy in an environment headless; metrics and an mp4")
    roll.add_argument("env_id", help="a registered id (vv_mujoco/QuarterCarActive-v0), a shipped spec name or a "
                                     "spec file")
    roll.add_argument("--policy", default="passive", help="passive, skyhook, lqr, or PATH.zip (a saved SB3 model)")
    roll.add_argument("--video", default=None, help="write an mp4 here")
    roll.add_argument("--seconds", type=float, default=10.0, help="episode length [s]")
    roll.add_argument("--seed", type=int, default=0, help="environment seed (road class, speed, realization)")
    roll.add_argument("--fps", type=float, default=25.0, help="video frame rate [1/s] (a divisor of the control rate)")
    roll.add_argument("--width", type=int, default=480, help="video width [pixels], <= 640")
    roll.add_argument("--height", type=int, default=360, help="video height [pixels], <= 480")
    roll.add_argument("--camera", default=None, help="camera: chase (default with several corners) or side")
    roll.add_argument("--json", default=None, help="also write the metrics to this JSON file")
    roll.set_defaults(func=rollout_command)
    sep = sub.add_parser("separation", help="tire-road separation map with the analytic limit (book ch. 14)")
    sep.add_argument("--model", choices=list(_MODELS), default="quarter_car")
    sep.add_argument("--fmin", type=float, default=1.0, help="lowest road frequency [Hz]")
    sep.add_argument("--fmax", type=float, default=25.0, help="highest road frequency [Hz]")
    sep.add_argument("--nf", type=int, default=12, help="number of frequencies (log spaced)")
    sep.add_argument("--rmin", type=float, default=0.5, help="smallest amplitude, as a multiple of Y_sep(f)")
    sep.add_argument("--rmax", type=float, default=2.0, help="largest amplitude, as a multiple of Y_sep(f)")
    sep.add_argument("--nr", type=int, default=13, help="number of amplitudes (log spaced)")
    sep.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    sep.add_argument("--plot", default="vv_separation.png", help="output image path")
    sep.set_defaults(func=separation_command)
    hys = sub.add_parser("hysteresis", help="force-deflection loops of a damper law (book ch. 2.3)")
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
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, FileNotFoundError) as error:
        print(f"vv-mujoco: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
