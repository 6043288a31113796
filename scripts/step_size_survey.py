"""Survey of the step-size guard: random 1/8 and quarter cars within the vehicle bounds on a cosine bump, each run at
its default timestep against the same run at dt/8, beside the guard's measure ``|lambda|_max dt``.

    python scripts/step_size_survey.py [--cars 80] [--height 0.05] [--seed 0]

Prints one row per car and a summary: how many sets above and below ``vv_mujoco.plant.RESOLVED_STEP`` erred by more
than 2 % of the peak of body displacement, body acceleration, suspension travel or dynamic tire force.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

import vv_mujoco as vv
from vv_mujoco.plant import RESOLVED_STEP

OUTPUTS = ("body_disp", "body_accel", "suspension_travel", "tire_force")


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
    """Largest deviation of ``coarse`` from ``fine`` (sampled at the coarse times) over OUTPUTS, per peak of fine."""
    worst = 0.0
    for name in OUTPUTS:
        x, y = np.asarray(getattr(coarse, name), float), np.asarray(getattr(fine, name), float)[ratio - 1::ratio]
        if name == "tire_force":
            x, y = x - coarse.static_tire_force, y - fine.static_tire_force
        n = min(len(x), len(y))
        if not np.isfinite(x[:n]).all():
            return np.inf
        worst = max(worst, float(np.abs(x[:n] - y[:n]).max() / max(np.abs(y[:n]).max(), 1e-300)))
    return worst


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cars", type=int, default=80, help="random parameter sets drawn (default 80)")
    parser.add_argument("--height", type=float, default=0.05, help="bump height [m] (default 0.05, length 1 m)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    bump = vv.roads.CosineBump(args.height, 1.0, start=2.0)
    rows = []
    for _ in range(args.cars):
        car = random_car(rng)
        if car is None:
            continue
        lam = float(np.abs(vv.LinearModel(car).eigenvalues()).max())
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sim = vv.Simulator(car, bump, 10.0)
            dt = sim.timestep
            try:
                err = peak_error(sim.run(1.5), vv.Simulator(car, bump, 10.0, timestep=dt / 8).run(1.5), 8)
            except vv.SimulationError:
                err = np.inf
        rows.append((lam * dt, err))
        print(f"{type(car).__name__:12s} |lambda| dt = {lam * dt:9.4g}   error = {100 * err:10.3g} % of peak")
    for label, keep in (("above", lambda g: g > RESOLVED_STEP), ("at or below", lambda g: g <= RESOLVED_STEP)):
        errs = [e for g, e in rows if keep(g)]
        bad = sum(e > 0.02 for e in errs)
        worst = 100 * max(errs) if errs else float("nan")
        print(f"{label} {RESOLVED_STEP}: {bad} of {len(errs)} sets off by more than 2 % of the peak "
              f"(worst {worst:.3g} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
