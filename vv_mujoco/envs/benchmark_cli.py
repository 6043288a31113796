"""``vv-mujoco benchmark``: the active-suspension benchmark (:mod:`vv_mujoco.envs.benchmark`) in one command.

``--suite quick`` scores the baselines on every full-state ``lq`` task on one condition of each suite (``linear`` at
ISO 8608 class C and 20 m/s, ``events`` at 10 m/s, ``rough`` at class E and 20 m/s) on 3 held-out roads (what CI
runs); ``--suite full`` on every condition of every suite on 5. Each row prints as it is computed; ``--out DIR``
receives ``benchmark.json`` (what ``vv-mujoco report --benchmark`` reads), ``benchmark.csv`` (one row per task,
suite, condition and policy, with every metric) and ``benchmark.md`` (the fraction of the optimal improvement on the
linear suite, and the cost reduction against the passive car on the nonlinear ones: one line per task and condition,
one column per policy), and for each one-corner task ``envelope_<task>.png``, its controllers on the performance
envelope (:func:`write_envelope`; needs matplotlib).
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

__all__ = ["RUNS", "ENVELOPE_CONDITION", "add_benchmark_command", "benchmark_command", "write_scores",
           "write_envelope"]

RUNS = {"quick": {"suites": (("linear", ("C",), (20.0,)), ("events", None, (10.0,)), ("rough", ("E",), (20.0,))),
                   "seeds": 3},
        "full": {"suites": (("linear", None, None), ("events", None, None), ("rough", None, None)), "seeds": 5}}
"""The ``--suite`` choices: (suite, road classes, speeds [m/s]) of :data:`~vv_mujoco.envs.benchmark.SUITES` (None:
all of the suite's) and held-out roads per condition."""

_FILES = ("benchmark.json", "benchmark.csv", "benchmark.md")

ENVELOPE_CONDITION = ("linear", "C", 20.0)
"""The condition (suite, road class, speed [m/s]) whose controllers ``envelope_<task>.png`` places on the
performance envelope of a one-corner task (:func:`vv_mujoco.control.performance_envelope`)."""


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
                       help="quick: one condition of each suite (linear, events, rough), 3 roads; full: every "
                            "condition, 5 roads")
    bench.add_argument("--out", default="results/benchmark", help="folder of benchmark.json, .csv and .md")
    bench.add_argument("--ids", nargs="+", default=None,
                       help="lq task ids (default: every full-state one, vv_mujoco/...ActiveLQ*-v0)")
    bench.add_argument("--seeds", type=int, default=None, help="held-out roads per condition (default: the suite's)")
    bench.add_argument("--episode-seconds", type=float, default=None,
                       help="episode length [s] (default: each suite's, 10 s; events 15 s)")
    bench.add_argument("--policy", action="append", default=[], metavar="NAME=PATH",
                       help="also score a saved policy: an SB3 model (.zip) or an ARS linear policy (.npz) of "
                            "scripts/train.py, trained on the task (pass its --ids)")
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
        raise ParameterError(f"--policy takes NAME=PATH, got {args.policy}")
    ids = args.ids or default_ids()
    unknown = [i for i in ids if i not in lq_ids()]
    if unknown:
        raise ParameterError(f"--ids: {unknown} are not lq tasks; the lq tasks are {lq_ids()}")
    out = Path(args.out)
    for name in _FILES:
        writable_path("--out", out / name)
    try:
        from .. import plots

        plots.require_pyplot()
        figures = True
    except ImportError as error:
        print(f"no envelope figures: {error}")
        figures = False
    rows, start = [], time.perf_counter()
    try:
        for env_id in ids:
            env = gym.make(env_id)
            extra = {name: as_policy(path, env) for name, path in policies}
            print(f"{env_id}\n  {'suite':7s} {'class':5s} {'speed':>5s} {'policy':15s} {'cost':>9s} {'+-95%':>8s} "
                  f"{'twin':>9s} {'fraction':>8s} {'+-95%':>6s} {'improved':>8s} {'lift-off':>8s} {'strikes':>7s}",
                  flush=True)
            mine = []
            for suite, classes, speeds in run["suites"]:
                mine += score(env_id, extra, suite=suite, seeds=seeds, episode_seconds=args.episode_seconds,
                              classes=classes, speeds=speeds, progress=_print_row)
            rows += mine
            if figures:
                write_envelope(out, env, mine)
            env.close()
    except gym.error.Error as error:
        raise ParameterError(str(error)) from None
    wall = time.perf_counter() - start
    write_scores(out, rows, {"machine": platform.processor() or platform.machine(), "seconds": wall,
                             "suite": args.suite, "seeds": seeds})
    print(f"{len(rows)} rows in {wall:.0f} s -> {out}/{{{','.join(_FILES)}}}")
    return 0


def write_envelope(out, env, rows):
    """Write ``out/envelope_<task>.png``: the performance envelope of a one-corner task at
    :data:`ENVELOPE_CONDITION` (its band, weights and preview) with the task's ``rows`` of that condition placed on
    it; return its path, or None for a task with more corners or without that condition."""
    from .. import plots
    from ..control import performance_envelope
    from .optimum import task_road

    base = env.unwrapped
    suite, road_class, speed = ENVELOPE_CONDITION
    mine = [r for r in rows if (r.suite, r.road_class, r.speed) == ENVELOPE_CONDITION]
    if base.nc != 1 or not mine:
        return None
    config = base.config
    psd, _ = task_road(config, road_class)
    curves = performance_envelope(config.vehicle.make(), psd, speed, weights=config.reward.lq,
                                  preview=config.observation.preview_distance or None)
    travel = next(r.travel_rms for r in mine if r.policy == "passive")
    points = [(r.policy, r.accel_rms, r.tire_load, r.travel_rms / travel) for r in mine]
    ax = plots.plot_envelope(curves, points, title=f"{config.id}: {suite} suite, class {road_class}, {speed:g} m/s")
    path = Path(out) / f"envelope_{config.id.rpartition('/')[2]}.png"
    Path(out).mkdir(parents=True, exist_ok=True)
    plots.save(ax, path)
    return path


def _print_row(row) -> None:
    def cell(value, spec):
        return "" if math.isnan(value) else format(value, spec)

    print(f"  {row.suite:7s} {row.road_class:5s} {row.speed:5.0f} {row.policy:15s} {row.cost:9.4f} {row.cost_ci:8.4f} "
          f"{cell(row.expected, '9.4f'):>9s} {cell(row.fraction, '8.3f'):>8s} {cell(row.fraction_ci, '6.3f'):>6s} "
          f"{row.improvement:8.3f} {row.separation:8.4f} {row.strikes:7.1f}", flush=True)


def write_scores(out, rows, meta: dict) -> None:
    """Write ``rows`` (:class:`~vv_mujoco.envs.benchmark.Score`) to ``out``: ``benchmark.json`` (``meta`` and the
    rows, NaN as null), ``benchmark.csv`` (the rows) and ``benchmark.md`` (fraction +- 95 % half-width per task,
    condition and policy, and the cost reduction on the nonlinear suites)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    records = [{k: None if isinstance(v, float) and math.isnan(v) else v for k, v in dataclasses.asdict(r).items()}
               for r in rows]  # NaN (no optimum, no twin) as JSON null and an empty CSV cell
    (out / "benchmark.json").write_text(json.dumps({**meta, "rows": records}, indent=1))
    with open(out / "benchmark.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=[f.name for f in dataclasses.fields(rows[0])])
        writer.writeheader()
        writer.writerows(records)
    (out / "benchmark.md").write_text(_markdown(rows))


def _markdown(rows) -> str:
    """Two tables, one line per (task, suite, class, speed) and one column per policy: the fraction of the optimal
    improvement on the linear suite, and the cost reduction against the passive car ``1 - J / J_passive`` on the
    nonlinear ones; each with the passive car's lift-off share."""
    linear = [r for r in rows if r.suite == "linear"]
    other = [r for r in rows if r.suite != "linear"]
    parts = []
    if linear:
        parts.append("Fraction of the optimal improvement, (J_passive - J) / (J_passive - J_optimum), +- 95 %:\n\n"
                     + _table(linear, "fraction"))
    if other:
        parts.append("Cost reduction against the passive car, 1 - J / J_passive (no optimum known), +- 95 %:\n\n"
                     + _table(other, "improvement"))
    return "\n".join(parts)


def _table(rows, key: str) -> str:
    """A Markdown table of ``key`` and its half-width (``<key>_ci``) per (task, suite, class, speed) and policy."""
    policies = list(dict.fromkeys(r.policy for r in rows))
    cells, lift = {}, {}
    for r in rows:
        value, ci = getattr(r, key), getattr(r, f"{key}_ci")
        condition = (r.env_id, r.suite, r.road_class, r.speed)
        cells.setdefault(condition, {})[r.policy] = f"{value:.2f}" + ("" if math.isnan(ci) else f" +- {ci:.2f}")
        if r.policy == "passive":
            lift[condition] = f"{r.separation:.3f}"
    lines = ["| task | suite | class | speed [m/s] | passive lift-off | " + " | ".join(policies) + " |",
             "|---|---|---|---|---|" + "---|" * len(policies)]
    for (env_id, suite, road_class, speed), by_policy in cells.items():
        lines.append(f"| `{env_id}` | {suite} | {road_class} | {speed:g} | "
                     f"{lift.get((env_id, suite, road_class, speed), '')} | "
                     + " | ".join(by_policy.get(p, "") for p in policies) + " |")
    return "\n".join(lines) + "\n"
