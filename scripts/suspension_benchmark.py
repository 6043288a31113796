"""The active-suspension benchmark on the linear-quadratic tasks (``vv_mujoco.envs.benchmark``).

    python scripts/suspension_benchmark.py [--ids ID ...] [--seeds 5] [--episode-seconds 10] [--policy NAME=PATH.zip]
                                           [--out results/suspension_benchmark.json]

For every task and condition of the ``linear`` suite (ISO 8608 classes B and C at 10, 20 and 30 m/s, held-out road
seeds), prints each controller's mean cost per step with its 95 % confidence interval, the twin's expected cost of
the linear controllers, and the fraction of the optimal improvement; writes every row to the JSON file.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import platform
import sys
import time
from pathlib import Path

import gymnasium as gym

from vv_mujoco import ParameterError
from vv_mujoco.envs import registered_ids
from vv_mujoco.envs.benchmark import score
from vv_mujoco.envs.policies import as_policy


def main(argv=None) -> int:
    lq_ids = [i for i in registered_ids() if "ActiveLQ" in i and "Measured" not in i]  # measured: same baselines
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ids", nargs="+", default=lq_ids,
                        help="lq task ids (default: all but the ...LQMeasured-v0 ones, whose baselines are the same)")
    parser.add_argument("--seeds", type=int, default=5, help="held-out roads per condition (default 5)")
    parser.add_argument("--episode-seconds", type=float, default=10.0, help="episode length [s] (default 10)")
    parser.add_argument("--policy", action="append", default=[], metavar="NAME=PATH.zip",
                        help="also score a saved SB3 model (trained on the task)")
    parser.add_argument("--out", default="results/suspension_benchmark.json")
    args = parser.parse_args(argv)
    policies = [p.split("=", 1) for p in args.policy]
    if any(len(p) != 2 for p in policies):
        parser.error(f"--policy takes NAME=PATH.zip, got {args.policy}")
    try:
        return run(args, policies)
    except (ParameterError, FileNotFoundError, gym.error.Error) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2


def run(args, policies) -> int:
    rows, start = [], time.perf_counter()
    for env_id in args.ids:
        env = gym.make(env_id)
        extra = {name: as_policy(path, env) for name, path in policies}
        print(f"{env_id}\n  {'class':5s} {'speed':>5s} {'policy':12s} {'cost':>9s} {'+-95%':>8s} {'twin':>9s} "
              f"{'fraction':>8s} {'+-95%':>6s}")

        def show(row):
            twin = "" if math.isnan(row.expected) else f"{row.expected:9.4f}"
            print(f"  {row.road_class:5s} {row.speed:5.0f} {row.policy:12s} {row.cost:9.4f} {row.cost_ci:8.4f} "
                  f"{twin:>9s} {row.fraction:8.3f} {row.fraction_ci:6.3f}", flush=True)

        rows += score(env_id, extra, seeds=args.seeds, episode_seconds=args.episode_seconds, progress=show)
    wall = time.perf_counter() - start
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"machine": platform.processor() or platform.machine(), "seconds": wall,
                               "seeds": args.seeds, "episode_seconds": args.episode_seconds,
                               "rows": [dataclasses.asdict(r) for r in rows]}, indent=1))
    print(f"{len(rows)} rows in {wall:.0f} s -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
