"""Worked sweep: the damping of the passenger quarter car that minimizes ride discomfort or dynamic tire load, over
ISO 8608 road class and speed.

    python scripts/damping_study.py [--out runs/damping] [--backend threads|ray] [--address auto] [--plot PNG]

A grid of dampings cs (a_w, ISO 2631-1 Wk-weighted, and the dynamic tire load r.m.s. / static load, means over the
road seeds) at every class and speed; for each (class, speed) the cs of the least a_w and of the least tire load,
and the share of the time a wheel was off the road. The figure sets the simulated tire load beside the linear
twin's (``LinearModel.rms`` on the same band-limited road): where the wheel stays on the road the two agree, where it
lifts off (rough roads, light damping) the simulation leaves the linear theory. The results are stored per chunk
under ``--out``, so a rerun after an interruption only simulates what is missing, and ``--backend ray`` runs the
same study on a Ray cluster.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pandas

import vv_mujoco as vv
from vv_mujoco._checks import writable_path


def damping_study(duration: float, seeds: int) -> vv.sweep.Study:
    car = vv.presets.passenger_quarter_car()
    return vv.sweep.Study(vv.sweep.grid(car, cs=np.geomspace(400.0, 6400.0, 13)), road_classes=["C", "D", "E"],
                          road_seeds=range(seeds), speeds=[10.0, 20.0, 30.0], duration=duration, skip=2.0)


def seed_means(table):
    """Per (class, speed, cs): the mean a_w and dynamic tire load over the road seeds, the largest airborne share."""
    means = table.groupby(["road_class", "speed", "cs"])[["a_w", "dynamic_tire_load", "separation_fraction"]]
    return means.agg({"a_w": "mean", "dynamic_tire_load": "mean", "separation_fraction": "max"}).reset_index()


def twin_tire_load(study):
    """The linear twin's dynamic tire load r.m.s. / static on each (class, speed, cs) of ``study``: ``LinearModel.rms``
    of the tire force on the study's band-limited ISO 8608 road (Jazar & Marzbani 2024, ch. 9)."""
    rows = []
    for variant in study.vehicles:
        twin = vv.LinearModel(variant.vehicle)
        static = twin.static_loads()["tire"]
        for road_class in study.road_classes:
            psd = vv.RoadPSD.iso8608(road_class, n_min=study.band[0], n_max=study.band[1])
            for speed in study.speeds:
                force = twin.rms(psd, speed, outputs=["tire_force"])["tire_force"]
                rows.append({"road_class": road_class, "speed": speed, "cs": variant.labels["cs"],
                             "dynamic_tire_load": force / static})
    return pandas.DataFrame(rows)


def optima(means):
    """Per (class, speed): the cs [N s/m] of the least mean a_w and of the least mean dynamic tire load, and the
    largest airborne share of any run."""
    rows = []
    for (road_class, speed), group in means.groupby(["road_class", "speed"]):
        comfort, grip = group.loc[group.a_w.idxmin()], group.loc[group.dynamic_tire_load.idxmin()]
        rows.append({"road_class": road_class, "speed": speed, "cs_comfort": comfort.cs, "a_w": comfort.a_w,
                     "cs_road_holding": grip.cs, "dynamic_tire_load": grip.dynamic_tire_load,
                     "airborne": group.separation_fraction.max()})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--out", default="runs/damping", help="sweep folder (resumed if it holds this study)")
    parser.add_argument("--backend", choices=vv.sweep.BACKENDS, default="threads")
    parser.add_argument("--address", default=None, help="Ray cluster address (with --backend ray)")
    parser.add_argument("--duration", type=float, default=30.0, help="simulated time per run [s]")
    parser.add_argument("--seeds", type=int, default=4, help="road realizations per class")
    parser.add_argument("--plot", default="damping_study.png", help="figure path")
    args = parser.parse_args()
    plot = writable_path("--plot", args.plot)
    study = damping_study(args.duration, args.seeds)
    start = time.perf_counter()
    table = vv.sweep.run(study, out=args.out, backend=args.backend, address=args.address)
    print(f"{len(table)} runs in {time.perf_counter() - start:.1f} s wall ({args.backend}) -> {args.out}")
    print(f"{'class':>5} {'speed':>6} {'cs comfort':>11} {'a_w':>7} {'cs holding':>11} {'tire load':>10} "
          f"{'airborne':>9}")
    means = seed_means(table)
    for r in optima(means):
        print(f"{r['road_class']:>5} {r['speed']:6.0f} {r['cs_comfort']:11.0f} {r['a_w']:7.3f} "
              f"{r['cs_road_holding']:11.0f} {r['dynamic_tire_load']:10.3f} {r['airborne']:9.4f}")
    from vv_mujoco import plots

    plots.save(plots.plot_damping_study(means, twin_tire_load(study)), plot)
    print(f"plot written to {plot}")


if __name__ == "__main__":
    main()
