"""A long ride in bounded memory: a full car streamed over an ISO 8608 road (two tracks of an isotropic surface), its ride metrics accumulated chunk by
chunk (``Simulator.stream`` and ``metrics.RideMetricsStream``), with the peak resident memory of the process.

    python scripts/long_run.py [--seconds 3600] [--chunk 10] [--road-class C] [--speed 20] [--compare 0]

``--compare S`` also runs the first S seconds as one whole record (about 1 KB per physics step) and prints the
largest relative difference between its ride_metrics and the streamed ones of the same S seconds.
"""

from __future__ import annotations

import argparse
import resource
import time

import vv_mujoco as vv


def streamed_metrics(sim, seconds: float, chunk: float) -> dict:
    """RideMetricsStream over ``sim.stream(seconds, chunk=chunk)``."""
    stream = vv.metrics.RideMetricsStream(1.0 / sim.timestep)
    for record in sim.stream(seconds, chunk=chunk):
        stream.update(record)
    return stream.result()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=3600.0, help="simulated time [s] (default 3600)")
    parser.add_argument("--chunk", type=float, default=10.0, help="simulated time per chunk [s] (default 10)")
    parser.add_argument("--road-class", default="C", help="ISO 8608 class (default C)")
    parser.add_argument("--speed", type=float, default=20.0, help="forward speed [m/s] (default 20)")
    parser.add_argument("--compare", type=float, default=0.0, help="also run this many seconds whole and compare")
    args = parser.parse_args(argv)
    length = args.speed * args.seconds + 10.0
    tracks = vv.RoadPSD.iso8608(args.road_class).sample(length, 0.05, seed=0, tracks=vv.roads.coherence_model)
    sim = vv.Simulator(vv.presets.jazar_full_car(), tracks, args.speed)
    start = time.perf_counter()
    metrics = streamed_metrics(sim, args.seconds, args.chunk)
    wall = time.perf_counter() - start
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"full car, class {args.road_class}, {args.speed:g} m/s, {args.seconds:g} s simulated at dt = "
          f"{sim.timestep:g} s in chunks of {args.chunk:g} s: {wall:.1f} s wall, peak RSS {peak_mb:.0f} MB")
    print("  " + ", ".join(f"{k} = {v:.6g}" for k, v in metrics.items()))
    if args.compare > 0:
        whole = vv.metrics.ride_metrics(sim.run(args.compare))
        part = streamed_metrics(sim, args.compare, args.chunk)
        worst = max(abs(part[k] / whole[k] - 1) for k in part if whole[k] != 0)
        print(f"first {args.compare:g} s streamed against the whole record: largest relative difference of the "
              f"metrics {worst:.2g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
