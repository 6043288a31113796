"""One chunk of a study, simulated: the same function on every backend, so every backend gives the same rows.

The passive runs of a chunk at one speed go through one batched ``mujoco.rollout``
(:meth:`Simulator.run_batch <vv_mujoco.Simulator.run_batch>`, one thread: the backends run chunks in parallel);
controlled runs step in Python (:meth:`Simulator.run <vv_mujoco.Simulator.run>`), each with a fresh controller from
its factory. A run that diverges gives a row of NaN metrics with its error; the others of its batch are kept. A run
whose accuracy the plant doubts (a timestep that does not resolve the fastest mode, a wheel that flew too long)
keeps its metrics and says so in its ``warning`` column (:attr:`Trajectory.notes <vv_mujoco.Trajectory.notes>`).
"""

from __future__ import annotations

import copy
import math

import numpy as np

from .. import roads
from ..metrics import ride_metrics
from ..sim import SimulationError, Simulator

__all__ = ["run_chunk", "road_of"]


def road_of(study, road_class: str, seed: int) -> roads.Profile:
    """Realization ``seed`` of ISO 8608 class ``road_class`` for ``study``: :meth:`RoadPSD.sample
    <vv_mujoco.roads.RoadPSD.sample>` over the study's band and :attr:`~vv_mujoco.sweep.Study.road_length`, with
    ``numpy.random.default_rng(seed)`` (the same phases for every class, so classes differ by amplitude only), both
    tracks leveled to height 0 at the start, where the car starts in static equilibrium."""
    layout = study.vehicles[0].vehicle.layout()
    psd = roads.RoadPSD.iso8608(road_class, n_min=study.band[0], n_max=study.band[1])
    profile = psd.sample(study.road_length, study.dx, np.random.default_rng(seed),
                         tracks=roads.track_model(study.tracks, layout))
    right = None if profile.z_right is None else profile.z_right - profile.z_right[0]
    return roads.Profile(profile.x, profile.z - profile.z[0], right)


def run_chunk(study, runs) -> list[dict]:
    """Simulate ``runs`` (:class:`~vv_mujoco.sweep.Run` of ``study``) and return one row per run, in their order.

    A row holds the run's index (``run``), the variant's labels, ``road_class``, ``road_seed``, ``speed`` [m/s],
    ``controller``, every :func:`~vv_mujoco.metrics.ride_metrics` value (``skip`` and ``travel_limit`` of the
    study), ``warning`` (empty, or the run's :attr:`Trajectory.notes <vv_mujoco.Trajectory.notes>` joined by ``"; "``:
    its metrics may be off by more than the validation bars) and ``error`` (empty, or why the run has no metrics).
    """
    profiles = {key: road_of(study, *key) for key in dict.fromkeys((r.road_class, r.road_seed) for r in runs)}
    road = {r.index: profiles[r.road_class, r.road_seed] for r in runs}
    results = {}
    passive = [r for r in runs if study.controllers[r.controller] is None]
    for speed in dict.fromkeys(r.speed for r in passive):
        batch = [r for r in passive if r.speed == speed]
        results.update(_batch(study, batch, [road[r.index] for r in batch]))
    for r in runs:
        if r.index not in results:
            results[r.index] = _controlled(study, r, road[r.index])
    return [_row(study, r, *results[r.index]) for r in runs]


def _batch(study, runs, profiles) -> dict:
    """Passive runs at one speed in one batched rollout; if one diverges, each on its own."""
    vehicles = [study.vehicles[r.variant].vehicle for r in runs]
    sim = Simulator(vehicles[0], profiles[0], runs[0].speed, timestep=study.timestep)
    try:
        trajectories = sim.run_batch(study.duration, vehicles=vehicles, roads=profiles, nthread=1)
    except SimulationError as error:
        if len(runs) == 1:
            return {runs[0].index: (None, f"SimulationError: {error}")}
        return {k: v for r, p in zip(runs, profiles) for k, v in _batch(study, [r], [p]).items()}
    return {r.index: (traj, "") for r, traj in zip(runs, trajectories)}


def _controlled(study, run, profile):
    vehicle = study.vehicles[run.variant].vehicle
    controller = copy.deepcopy(study.controllers[run.controller](vehicle, run.speed))
    try:
        sim = Simulator(vehicle, profile, run.speed, timestep=study.timestep)
        return sim.run(study.duration, controller), ""
    except SimulationError as error:
        return None, f"SimulationError: {error}"


def _row(study, run, trajectory, error: str) -> dict:
    row = {"run": run.index, **study.vehicles[run.variant].labels, "road_class": run.road_class,
           "road_seed": run.road_seed, "speed": run.speed, "controller": run.controller}
    if trajectory is not None:
        row.update(ride_metrics(trajectory, travel_limit=study.travel_limit, skip=study.skip))
    else:
        row["a_w"] = math.nan
    row["warning"] = "" if trajectory is None else "; ".join(trajectory.notes)
    row["error"] = error
    return row
