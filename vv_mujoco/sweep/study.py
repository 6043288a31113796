"""What a study runs: vehicle variants (grids, Monte Carlo) crossed with ISO 8608 roads, seeds, speeds and
controllers, enumerated in a fixed order and cut into chunks.

No MuJoCo here: a :class:`Study` is a description, checked when it is made, that pickles to any worker.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .._checks import ParameterError, is_number, positive
from ..roads import ISO8608_BAND, ISO8608_CLASSES
from ..variants import with_values

__all__ = ["Variant", "Run", "Study", "grid", "monte_carlo"]


@dataclass(frozen=True)
class Variant:
    """One vehicle of a study and the values that tell it apart (the table's parameter columns).

    Attributes
    ----------
    labels : mapping
        Column name -> value, e.g. ``{"cs": 1500.0}`` [the field's unit], or ``{"sample": 3, "cs": 1432.1}``.
    vehicle : parameter object
        The vehicle (:class:`~vv_mujoco.QuarterCar`, ...).
    """

    labels: Mapping
    vehicle: object


@dataclass(frozen=True)
class Run:
    """One simulation of a study: its place in the study's order and what it drives."""

    index: int
    variant: int
    road_class: str
    road_seed: int
    speed: float
    controller: str


def grid(vehicle, **axes) -> tuple[Variant, ...]:
    """Every combination of field values of ``vehicle``, in the order the axes are given (the last varies fastest).

    Parameters
    ----------
    vehicle : parameter object
        The base vehicle.
    **axes : sequence of float
        Values per field, in the field's SI unit, named as :func:`~vv_mujoco.variants.with_values` takes them (a
        corner field such as ``cs`` applies to every corner; ``front.cs`` to one; pass dotted names as
        ``**{"front.cs": [...]}``).

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> variants = vv.sweep.grid(vv.presets.passenger_quarter_car(), cs=[800.0, 1600.0], ks=[15e3, 20e3])
    >>> [dict(v.labels) for v in variants[:2]]
    [{'cs': 800.0, 'ks': 15000.0}, {'cs': 800.0, 'ks': 20000.0}]
    """
    if not axes:
        raise ParameterError("grid needs at least one field to vary, e.g. grid(car, cs=[800.0, 1600.0]) [N s/m]")
    values = {name: _axis(name, v) for name, v in axes.items()}
    out = []
    for combo in itertools.product(*values.values()):
        labels = dict(zip(values, combo))
        out.append(Variant(MappingProxyType(labels), with_values(vehicle, labels)))
    return tuple(out)


def _axis(name: str, values) -> list[float]:
    values = list(np.atleast_1d(values).tolist()) if not isinstance(values, (list, tuple)) else list(values)
    if not values or not all(is_number(v) for v in values):
        raise ParameterError(f"grid axis {name!r} must be a non-empty sequence of numbers (the field's SI unit), "
                             f"got {values!r}")
    return [float(v) for v in values]


def monte_carlo(vehicle, n: int, spread: Mapping, *, seed: int = 0, distribution: str = "uniform"):
    """``n`` vehicles with fields drawn about ``vehicle``'s: manufacturing tolerances.

    Parameters
    ----------
    vehicle : parameter object
        The nominal vehicle.
    n : int
        Number of samples, >= 1.
    spread : mapping
        Field name (as :func:`~vv_mujoco.variants.with_values` takes it) -> relative spread r [-]: the field is
        multiplied by a factor uniform on ``[1 - r, 1 + r]`` (0 < r < 1), or, with ``distribution="normal"``, by
        ``1 + r N(0, 1)`` clipped to ``[1 - 3 r, 1 + 3 r]`` (0 < r < 1/3).
    seed : int
        The draws' seed; the same seed gives the same vehicles.
    distribution : {"uniform", "normal"}

    Returns
    -------
    tuple of Variant
        Labels ``sample`` (0 .. n-1) and the drawn factor of each field (``cs_factor`` [-]).
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ParameterError(f"n must be an int >= 1 (number of samples), got {n!r}")
    if distribution not in ("uniform", "normal"):
        raise ParameterError(f"distribution must be 'uniform' or 'normal', got {distribution!r}")
    largest = 1.0 if distribution == "uniform" else 1.0 / 3.0
    if not spread:
        raise ParameterError("spread needs at least one field, e.g. {'cs': 0.1} (relative spread, -)")
    for name, r in spread.items():
        if not is_number(r) or not 0.0 < r < largest:
            raise ParameterError(f"spread[{name!r}] must be a relative spread in (0, {largest:.3g}) for a "
                                 f"{distribution} draw, got {r!r}")
    rng = np.random.default_rng(seed)
    out = []
    for i in range(int(n)):
        if distribution == "uniform":
            factors = {k: float(rng.uniform(1.0 - r, 1.0 + r)) for k, r in spread.items()}
        else:
            factors = {k: float(np.clip(1.0 + r * rng.standard_normal(), 1.0 - 3 * r, 1.0 + 3 * r))
                       for k, r in spread.items()}
        labels = {"sample": i, **{f"{k}_factor": f for k, f in factors.items()}}
        out.append(Variant(MappingProxyType(labels), with_values(vehicle, factors, scale=True)))
    return tuple(out)


@dataclass(frozen=True)
class Study:
    """A parameter study: every variant x road class x road seed x speed x controller, simulated from static
    equilibrium for ``duration`` seconds and measured by :func:`~vv_mujoco.metrics.ride_metrics`.

    Parameters
    ----------
    vehicles : parameter object or sequence of Variant
        One vehicle, or the variants of :func:`grid` / :func:`monte_carlo` (all of one model type).
    road_classes : sequence of str
        ISO 8608 classes ``A``-``H``.
    road_seeds : sequence of int
        Road realizations (>= 0). Realization ``(class, seed)`` is the same road for every vehicle, speed and
        controller of the study: one profile as long as the fastest run needs.
    speeds : sequence of float
        Forward speeds [m/s], > 0.
    controllers : mapping, optional
        Name -> None (the passive car, batched in one ``mujoco.rollout``) or a factory ``make(vehicle, speed) ->
        controller`` returning a :meth:`Simulator.run <vv_mujoco.Simulator.run>` controller (run step by step in
        Python). Default ``{"passive": None}``.
    duration : float
        Simulated time per run [s], > 0.
    skip : float
        Time [s] left out of the metrics at the start of each run (the filters' and the car's settling), >= 0 and
        < duration.
    timestep : float, optional
        Physics timestep [s] (default: the model's, :func:`~vv_mujoco.mjcf.default_timestep`).
    dx : float
        Road grid step [m], > 0.
    band : (float, float)
        Synthesis band [cycle/m] of the random roads (default the ISO 8608 classification band).
    tracks : str or float
        The right track of two-track vehicles, as :func:`~vv_mujoco.roads.track_model` takes it (default
        ``"coherence"``, the isotropic road of the vehicle's track width).
    travel_limit : float, optional
        Available suspension travel [m] for the ``travel_use`` metrics.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> study = vv.sweep.Study(vv.sweep.grid(vv.presets.passenger_quarter_car(), cs=[800.0, 1600.0]),
    ...                        road_classes=["B", "C"], road_seeds=[0, 1], speeds=[20.0], duration=5.0)
    >>> len(study.runs())
    8
    """

    vehicles: object
    road_classes: tuple = ("C",)
    road_seeds: tuple = (0,)
    speeds: tuple = (20.0,)
    controllers: Mapping = field(default_factory=lambda: MappingProxyType({"passive": None}))
    duration: float = 20.0
    skip: float = 0.0
    timestep: float | None = None
    dx: float = 0.05
    band: tuple = ISO8608_BAND
    tracks: str | float = "coherence"
    travel_limit: float | None = None

    def __post_init__(self):
        variants = self.vehicles
        if not isinstance(variants, (list, tuple)):
            variants = (Variant(MappingProxyType({}), variants),)
        if not variants or not all(isinstance(v, Variant) for v in variants):
            raise ParameterError("vehicles must be a parameter object or a non-empty sequence of Variant "
                                 "(vv.sweep.grid, vv.sweep.monte_carlo)")
        kinds = {type(v.vehicle).__name__ for v in variants}
        if len(kinds) > 1:
            raise ParameterError(f"vehicles must all be of one model type, got {sorted(kinds)}")
        object.__setattr__(self, "vehicles", tuple(variants))
        classes = tuple(self.road_classes)
        bad = [c for c in classes if c not in ISO8608_CLASSES]
        if not classes or bad:
            raise ParameterError(f"road_classes must be ISO 8608 classes among {list(ISO8608_CLASSES)}, got "
                                 f"{list(classes)}")
        object.__setattr__(self, "road_classes", classes)
        seeds = tuple(self.road_seeds)
        if not seeds or not all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s >= 0
                                for s in seeds):
            raise ParameterError(f"road_seeds must be a non-empty sequence of ints >= 0, got {list(seeds)}")
        object.__setattr__(self, "road_seeds", tuple(int(s) for s in seeds))
        speeds = tuple(np.atleast_1d(self.speeds).tolist())
        object.__setattr__(self, "speeds", tuple(positive("speeds", s, "m/s") for s in speeds))
        if not speeds:
            raise ParameterError("speeds must be a non-empty sequence of speeds [m/s] > 0")
        self._check_controllers()
        positive("duration", self.duration, "s")
        if not is_number(self.skip) or not 0.0 <= self.skip < self.duration:
            raise ParameterError(f"skip must be in [0, duration = {self.duration:g}) s, got {self.skip!r}")
        if self.timestep is not None:
            positive("timestep", self.timestep, "s")
        positive("dx", self.dx, "m")
        if self.travel_limit is not None:
            positive("travel_limit", self.travel_limit, "m")

    def _check_controllers(self):
        ctrl = self.controllers
        if not isinstance(ctrl, Mapping) or not ctrl:
            raise ParameterError("controllers must be a non-empty mapping name -> None (passive) or a factory "
                                 "make(vehicle, speed) -> controller")
        for name, make in ctrl.items():
            if not isinstance(name, str) or not (make is None or callable(make)):
                raise ParameterError(f"controllers[{name!r}] must be None (passive) or a factory make(vehicle, "
                                     f"speed) -> controller, got {make!r}")
        object.__setattr__(self, "controllers", MappingProxyType(dict(ctrl)))

    def runs(self) -> list[Run]:
        """Every run, in the study's order: variant, then speed, controller, road class and seed (fastest)."""
        order = itertools.product(range(len(self.vehicles)), self.speeds, self.controllers, self.road_classes,
                                  self.road_seeds)
        return [Run(i, v, c, s, speed, ctrl) for i, (v, speed, ctrl, c, s) in enumerate(order)]

    @property
    def road_length(self) -> float:
        """Length of every road realization [m]: the fastest run's distance, the wheelbase and a margin of 1 s of
        travel, rounded up to the grid."""
        layout = self.vehicles[0].vehicle.layout()
        span = float(np.ptp([c.x for c in layout.corners]))
        reach = max(self.speeds) * (self.duration + 1.0) + span
        return self.dx * int(np.ceil(reach / self.dx))

    def describe(self) -> dict:
        """Everything that fixes the study's results, as JSON types (what a resumed sweep must match)."""
        return json.loads(json.dumps({
            "vehicles": [[dict(v.labels), repr(v.vehicle)] for v in self.vehicles],
            "road_classes": self.road_classes, "road_seeds": self.road_seeds, "speeds": self.speeds,
            "controllers": list(self.controllers), "duration": self.duration, "skip": self.skip,
            "timestep": self.timestep, "dx": self.dx, "band": list(self.band), "tracks": repr(self.tracks),
            "travel_limit": self.travel_limit}, default=str))
