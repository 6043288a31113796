"""Survey of the step-size guard: random 1/8 and quarter cars within the vehicle bounds on a cosine bump or an
ISO 8608 road, each run at its default timestep against the same run at dt/8, beside the guard's measure
``|lambda|_max dt`` and whether the run warned (the guard before the run, the flight check after it).

    python scripts/step_size_survey.py [--cars 80] [--height 0.05] [--road-class E] [--seed 0] [--presets]

Prints one row per car and a summary: how many sets erred by more than 2 % of the peak of body displacement, body
acceleration, suspension travel or dynamic tire force, and how many of those ran without a warning (the guard's
misses). ``--presets`` runs the presets instead, at their default timestep and at the environments' 1 ms.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

import vv_mujoco as vv
from vv_mujoco.plant import RESOLVED_STEP

OUTPUTS = ("body_disp", "body_accel", "suspension_travel", "tire_force")
PRESETS = ("one_eighth_car", "passenger_quarter_car", "bus_quarter_car", "mathworks_quarter_car", "jazar_bicycle_car",
           "jazar_half_car", "jazar_full_car", "golden_car")


def random_car(rng):
    """A 1/8 car (40 %) or a quarter car with log-uniform parameters; None when the bounds refuse it."""
    def lu(a, b):
        return float(np.exp(rng.uniform(np.log(a), np.log(b))))
    try:
        if rng.random() < 0.4:
            m, k, zeta = lu(1, 1e4), lu(10, 1e9), lu(1e-3, 49)
            return vv.OneEighthCar(m=m, k=k, c=2 * zeta * np.sqrt(k * m))
        ms = lu(10, 3e3)
        mu, ks, zeta = ms * lu(0.01, 1), lu(1e2, 1e7), lu(1e-3, 49)
        return vv.QuarterCar(ms, mu, ks, 2 * zeta * np.sqrt(ks * ms * mu / (ms + mu)), ks * lu(1, 1e3))
    except vv.ParameterError:
        return None


def peak_error(coarse, fine, ratio: int) -> float:
    """Largest deviation of ``coarse`` from ``fine`` (sampled at the coarse times, ``t = k dt``) over OUTPUTS, per
    peak of fine."""
    worst = 0.0
    for name in OUTPUTS:
        x = np.asarray(getattr(coarse, name), float)
        y = np.asarray(getattr(fine, name), float)[::ratio]
        if name == "tire_force":
            x, y = x - coarse.static_tire_force, y - fine.static_tire_force
        n = min(len(x), len(y))
        if not np.isfinite(x[:n]).all():
            return np.inf
        worst = max(worst, float(np.abs(x[:n] - y[:n]).max() / max(np.abs(y[:n]).max(), 1e-300)))
    return worst


def survey_run(car, road, speed: float, duration: float, timestep=None):
    """``(|lambda|_max dt, error against dt/8, warned)`` of one run (a divergence counts as an infinite error)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        sim = vv.Simulator(car, road, speed, timestep=timestep)
        try:
            coarse = sim.run(duration)
        except vv.SimulationError:
            coarse = None
    warned = any(issubclass(w.category, RuntimeWarning) for w in caught)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            fine = vv.Simulator(car, road, speed, timestep=sim.timestep / 8).run(duration)
            err = np.inf if coarse is None else peak_error(coarse, fine, 8)
        except vv.SimulationError:
            err = np.inf
    return sim.plant.fastest * sim.timestep, err, warned


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cars", type=int, default=80, help="random parameter sets drawn (default 80)")
    parser.add_argument("--height", type=float, default=0.05, help="bump height [m] (default 0.05, length 1 m)")
    parser.add_argument("--road-class", default="", help="an ISO 8608 class (A-H): a random road instead of the bump")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--presets", action="store_true", help="survey the presets (default and 1 ms steps)")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    if args.road_class:
        road = vv.RoadPSD.iso8608(args.road_class, n_min=0.011, n_max=2.83).sample(40.0, 0.05, args.seed)
    else:
        road = vv.roads.CosineBump(args.height, 1.0, start=2.0)
    if args.presets:
        for name in PRESETS:
            for timestep in (None, 1e-3):
                g, err, warned = survey_run(getattr(vv.presets, name)(), road, 10.0, 1.5, timestep)
                step = "default" if timestep is None else "1 ms"
                print(f"{name:22s} {step:8s} |lambda| dt = {g:7.4f}   error = {100 * err:6.3g} % of peak   "
                      f"warned: {warned}")
        return 0
    rows = []
    for _ in range(args.cars):
        car = random_car(rng)
        if car is None:
            continue
        g, err, warned = survey_run(car, road, 10.0, 1.5)
        rows.append((g, err, warned))
        print(f"{type(car).__name__:12s} |lambda| dt = {g:9.4g}   error = {100 * err:10.3g} % of peak   "
              f"warned: {warned}")
    for label, keep in (("above", lambda g: g > RESOLVED_STEP), ("at or below", lambda g: g <= RESOLVED_STEP)):
        errs = [e for g, e, _ in rows if keep(g)]
        bad = sum(e > 0.02 for e in errs)
        worst = 100 * max(errs) if errs else float("nan")
        print(f"{label} {RESOLVED_STEP}: {bad} of {len(errs)} sets off by more than 2 % of the peak "
              f"(worst {worst:.3g} %)")
    missed = [e for _, e, warned in rows if e > 0.02 and not warned]
    false = sum(warned and e <= 0.02 for _, e, warned in rows)
    print(f"guard: {len(missed)} of {sum(e > 0.02 for _, e, _ in rows)} sets off by more than 2 % ran without a "
          f"warning; {false} of {sum(e <= 0.02 for _, e, _ in rows)} within 2 % were warned about")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
