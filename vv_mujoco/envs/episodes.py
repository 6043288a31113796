"""What an episode drives: its road seed, ISO 8608 class, speed, road realization and vehicle factors.

The road seed alone fixes the road: its class (drawn from ``road.classes``), speed (uniform in ``road.speed``),
realization and events, each from a stream of its own, so a held-out evaluation road is the same in every
evaluation. Vehicle factors (``vehicle.randomize``) come from the environment's RNG.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import roads
from .._checks import ParameterError
from ..variants import with_values
from .spec import TRAIN_ROAD_SEEDS

__all__ = ["Episode", "draw_episode", "make_road", "randomized_vehicle", "RESET_OPTIONS", "MAX_SPEED"]

RESET_OPTIONS = ("road", "road_class", "road_seed", "speed")
"""The keys ``reset(options=...)`` accepts."""

MAX_SPEED = 100.0
"""Largest forward speed an episode may have [m/s], as for ``road.speed`` in a spec."""

_ROAD_CLASSES = tuple("ABCDEFGH")
_CLASS_SPEED_STREAM = 1  # the road seed's second stream draws the class and the speed (the first, the road)
ROAD_MARGIN = 2.0  # [m] road beyond the last distance any corner or preview point reaches


@dataclasses.dataclass(frozen=True)
class Episode:
    """One episode's road: its class (None for a road given in the reset options), speed [m/s], road seed (None
    likewise), the road itself, and the vehicle factors drawn for it."""

    road_class: str | None
    speed: float
    road_seed: int | None
    road: object
    factors: dict

    @property
    def info(self) -> dict:
        """What ``reset`` returns as its info."""
        return {"road_class": self.road_class, "speed": self.speed, "road_seed": self.road_seed}


def draw_episode(config, layout, rng: np.random.Generator, road_seed: int | None, options: dict | None) -> Episode:
    """The next episode of a spec: ``road_seed`` (or one drawn from ``rng`` in ``[0, TRAIN_ROAD_SEEDS)``) fixes the
    class, speed and road, and the reset ``options`` (:data:`RESET_OPTIONS`) override them; the vehicle factors are
    drawn from ``rng``.

    Raises
    ------
    ParameterError
        For an unknown option, a road seed that is not an int >= 0, a class outside A-H, or a speed outside
        (0, :data:`MAX_SPEED`] m/s.
    """
    options = dict(options or {})
    unknown = set(options) - set(RESET_OPTIONS)
    if unknown:
        raise ParameterError(f"reset options must be among {list(RESET_OPTIONS)}, got {sorted(unknown)}")
    if road_seed is None:
        road_seed = int(rng.integers(TRAIN_ROAD_SEEDS))
    factors = {k: float(rng.uniform(1 - r, 1 + r)) for k, r in config.vehicle.randomize.items()}
    road_seed = options.get("road_seed", road_seed)
    if isinstance(road_seed, bool) or not isinstance(road_seed, (int, np.integer)) or road_seed < 0:
        raise ParameterError(f"options['road_seed'] must be an int >= 0, got {road_seed!r}")
    road_seed = int(road_seed)
    draw = np.random.default_rng([road_seed, _CLASS_SPEED_STREAM])
    classes = config.road.classes
    road_class = classes[int(draw.integers(len(classes)))]
    low, high = config.road.speed
    speed = float(draw.uniform(low, high)) if high > low else low
    road_class = options.get("road_class", road_class)
    if road_class not in _ROAD_CLASSES:
        raise ParameterError(f"options['road_class'] must be an ISO 8608 class {list(_ROAD_CLASSES)}, "
                             f"got {road_class!r}")
    speed = options.get("speed", speed)
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.integer, np.floating)) or not (
            0.0 < speed <= MAX_SPEED):
        raise ParameterError(f"options['speed'] must be a number in (0, {MAX_SPEED:g}] m/s, got {speed!r}")
    if "road" in options:
        return Episode(None, float(speed), None, options["road"], factors)
    return Episode(road_class, float(speed), road_seed, make_road(config, layout, road_class, float(speed), road_seed),
                   factors)


def make_road(config, layout, road_class: str, speed: float, road_seed: int) -> roads.Profile:
    """An episode's road: an ISO 8608 realization (one or two tracks, leveled at height 0 at their start so the car
    starts in equilibrium on it) with the spec's random events, long enough for the episode and the preview."""
    spec = config.road
    dx = spec.dx
    reach = speed * config.timing.episode_seconds + config.observation.preview_distance + ROAD_MARGIN
    count = max(2, int(math.ceil(reach / dx)))
    rng = np.random.default_rng(road_seed)
    psd = roads.RoadPSD.iso8608(road_class)
    profile = psd.sample(count * dx, dx, rng, tracks=roads.track_model(spec.tracks, layout), n_min=spec.band[0],
                         n_max=spec.band[1])
    right = None if profile.z_right is None else profile.z_right - profile.z_right[0]
    profile = roads.Profile(profile.x, profile.z - profile.z[0], right)
    events = []
    for ev in spec.events:
        draw = lambda span: float(rng.uniform(*span)) if span[1] > span[0] else span[0]  # noqa: E731
        present = rng.uniform() < ev.probability
        amplitude, length, start = draw(ev.amplitude), draw(ev.length), draw(ev.start)
        if present:
            events.append(_road_event(ev.type, amplitude, length, start))
    return roads.compose(profile, *events) if events else profile


def _road_event(kind: str, amplitude: float, length: float, start: float):
    """The road event ``kind`` (a class of :mod:`vv_mujoco.roads`) of height or depth ``amplitude``, length (a
    Step's ramp) ``length`` and leading edge ``start`` [m]."""
    if kind == "Step":
        return roads.Step(amplitude, start, ramp_length=length)
    return getattr(roads, kind)(amplitude, length, start)


def randomized_vehicle(base, factors: dict):
    """``base`` with its fields scaled by ``factors`` (corner fields scale every corner together)."""
    return with_values(base, factors, scale=True) if factors else base
