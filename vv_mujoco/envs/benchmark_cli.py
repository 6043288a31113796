"""``vv-mujoco benchmark``: the active-suspension benchmark (:mod:`vv_mujoco.envs.benchmark`) in one command.

``--suite quick`` scores the baselines on every full-state ``lq`` task at ISO 8608 class C and 20 m/s on 3 held-out
roads (what CI runs); ``--suite full`` on the whole ``linear`` suite (classes B and C at 10, 20 and 30 m/s) on 5. Each
row prints as it is computed; ``--out DIR`` receives ``benchmark.json`` (what ``vv-mujoco report --benchmark`` reads),
``benchmark.csv`` (one row per task, condition and policy) and ``benchmark.md`` (the fraction of the optimal
improvement, one line per task and condition, one column per policy).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import platform
import time
from pathlib import Path

from .._checks import ParameterError, integer, writable_path

__all__ = ["RUNS", "add_benchmark_command", "benchmark_command", "write_scores"]

RUNS = {"quick": {"classes": ("C",), "speeds": (20.0,), "seeds": 3},
        "full": {"classes": None, "speeds": None, "seeds": 5}}
"""The ``--suite`` choices: road classes and speeds [m/s] of the ``linear`` suite (None: all of them) and held-out
roads per condition."""

_FILES = ("benchmark.json", "benchmark.csv", "benchmark.md")


def lq_ids() -> list:
    """The registered ``lq`` task ids (``vv_mujoco/...ActiveLQ*-v0``)."""
    from . import registered_ids

    return [i for i in registered_ids() if "ActiveLQ" in i]


def default_ids() -> list:
    """The full-state ``lq`` task ids (the ``...LQMeasured-v0`` tasks have the same baselines)."""
    return [i for i in lq_ids() if "Measured" not in i]


def add_benchmark_command(subparsers) -> argparse.ArgumentParser:
    """Register ``benchmark`` on ``subparsers`` (from ``ArgumentParser.add_subparsers``); it sets ``func``."""
    bench = subparsers.add_parser("benchmark", formatter_class=argparse.ArgumentDefaultsHelpFormatter,
                                  help="score controllers on the lq tasks against their analytic optimum")
    bench.add_argument("--suite", choices=list(RUNS), default="quick",
                       help="quick: class C at 20 m/s, 3 roads; full: classes B, C at 10, 20, 30 m/s, 5 roads")
    bench.add_argument("--out", default="results/benchmark", help="folder of benchmark.json, .csv and .md")
    bench.add_argument("--ids", nargs="+", default=None,
                       help="lq task ids (default: every full-state one, vv_mujoco/...ActiveLQ*-v0)")
    bench.add_argument("--seeds", type=int, default=None, help="held-out roads per condition (default: the suite's)")
    bench.add_argument("--episode-seconds", type=float, default=10.0, help="episode length [s]")
    bench.add_argument("--policy", action="append", default=[], metavar="NAME=PATH.zip",
                       help="also score a saved SB3 model (trained on the task; pass its --ids)")
    bench.set_defaults(func=benchmark_command)
    return bench


def benchmark_command(args) -> int:
    """Score every task of ``args`` (printing each row), write the three files; exit 0."""
    import gymnasium as gym

    from .benchmark import score
    from .policies import as_policy

    run = RUNS[args.suite]
    seeds = run["seeds"] if args.seeds is None else integer("--seeds", args.seeds, 2, math.inf, "roads")
    policies = [p.split("=", 1) for p in args.policy]
    if any(len(p) != 2 or not all(p) for p in policies):
        raise ParameterError(f"--policy takes NAME=PATH.zip, got {args.policy}")
    ids = args.ids or default_ids()
    unknown = [i for i in ids if i not in lq_ids()]
    if unknown:
        raise ParameterError(f"--ids: {unknown} are not lq tasks; the lq tasks are {lq_ids()}")
    out = Path(args.out)
    for name in _FILES:
        writable_path("--out", out / name)
    rows, start = [], time.perf_counter()
    try:
        for env_id in ids:
            env = gym.make(env_id)
            extra = {name: as_policy(path, env) for name, path in policies}
            print(f"{env_id}\n  {'class':5s} {'speed':>5s} {'policy':12s} {'cost':>9s} {'+-95%':>8s} {'twin':>9s} "
                  f"{'fraction':>8s} {'+-95%':>6s}", flush=True)
            rows += score(env_id, extra, seeds=seeds, episode_seconds=args.episode_seconds, classes=run["classes"],
                          speeds=run["speeds"], progress=_print_row)
    except gym.error.Error as error:
        raise ParameterError(str(error)) from None
    wall = time.perf_counter() - start
    write_scores(out, rows, {"machine": platform.processor() or platform.machine(), "seconds": wall,
                             "suite": args.suite, "seeds": seeds, "episode_seconds": args.episode_seconds})
    print(f"{len(rows)} rows in {wall:.0f} s -> {out}/{{{','.join(_FILES)}}}")
    return 0


def _print_row(row) -> None:
    twin = "" if math.isnan(row.expected) else f"{row.expected:9.4f}"
    print(f"  {row.road_class:5s} {row.speed:5.0f} {row.policy:12s} {row.cost:9.4f} {row.cost_ci:8.4f} {twin:>9s} "
          f"{row.fraction:8.3f} {row.fraction_ci:6.3f}", flush=True)


def write_scores(out, rows, meta: dict) -> None:
    """Write ``rows`` (:class:`~vv_mujoco.envs.benchmark.Score`) to ``out``: ``benchmark.json`` (``meta`` and the
    rows), ``benchmark.csv`` (the rows) and ``benchmark.md`` (fraction +- 95 % half-width per task, condition and
    policy)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    records = [dataclasses.asdict(r) for r in rows]
    (out / "benchmark.json").write_text(json.dumps({**meta, "rows": records}, indent=1))
    with open(out / "benchmark.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=[f.name for f in dataclasses.fields(rows[0])])
        writer.writeheader()
        writer.writerows(records)
    (out / "benchmark.md").write_text(_markdown(rows))


def _markdown(rows) -> str:
    """The fraction of the optimal improvement, one line per (task, class, speed), one column per policy."""
    policies = list(dict.fromkeys(r.policy for r in rows))
    cells = {}
    for r in rows:
        ci = "" if math.isnan(r.fraction_ci) else f" +- {r.fraction_ci:.2f}"
        cells.setdefault((r.env_id, r.road_class, r.speed), {})[r.policy] = f"{r.fraction:.2f}{ci}"
    lines = ["| task | class | speed [m/s] | " + " | ".join(policies) + " |",
             "|---|---|---|" + "---|" * len(policies)]
    for (env_id, road_class, speed), by_policy in cells.items():
        lines.append(f"| `{env_id}` | {road_class} | {speed:g} | "
                     + " | ".join(by_policy.get(p, "") for p in policies) + " |")
    return "\n".join(lines) + "\n"
