"""Environment spec files: strict loading and validation of the declarative TOML specs in ``envs/``.

A spec file describes one environment (see ``envs/quarter_car_active.toml`` for a commented example):

.. code-block:: toml

    id = "vv_mujoco/QuarterCarActive-v0"       # namespaced, versioned Gymnasium id
    description = "..."

    [vehicle]      # preset (a function of vv_mujoco.presets), params overrides, randomize half-ranges
    [road]         # ISO 8608 classes, speed [m/s] or range, tracks, grid step, band, [[road.events]]
    [actuator]     # type "active" (force_limit [N], lag [s]) or "semi_active" (c_min, c_max [N s/m])
    [observation]  # signals, road preview, clip
    [reward]       # kind (ride or lq), weights of the documented terms, accel weighting; [reward.lq] LQR weights
    [limits]       # bump-stop travel [m], terminate, penalty
    [timing]       # physics_hz, control_hz, episode_seconds

Every section and key is optional except ``id`` and ``vehicle.preset``. Each section is a frozen dataclass below
whose fields carry their meaning, unit and default (``DEFAULTS`` collects the defaults). Unknown sections or keys,
values out of range and inconsistent combinations raise :class:`SpecError` (a :class:`~vv_mujoco.ParameterError`)
naming the file, the field and the allowed range.

This module imports neither MuJoCo nor Gymnasium.
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .._checks import ParameterError
from ..bounds import RATIO_LIMIT
from ..control.lqr import DEFAULT_LQR_WEIGHTS
from .checker import Checker, SpecError

__all__ = ["SpecError", "EnvConfig", "VehicleSpec", "RoadSpec", "EventSpec", "ActuatorSpec", "ObservationSpec",
           "RewardSpec", "LimitsSpec", "TimingSpec", "load_spec", "read_spec", "spec_dir", "spec_path",
           "available_specs", "DEFAULTS", "OBSERVATIONS", "MEASURED_OBSERVATIONS", "EVENT_TYPES", "TRAIN_ROAD_SEEDS"]

TRAIN_ROAD_SEEDS = 1_000_000
"""Training episodes draw their road seed from ``[0, TRAIN_ROAD_SEEDS)``; seeds from here on are held out for
evaluation (``road_seeds=`` of the environment)."""

MEASURED_OBSERVATIONS = ("body_accel", "body_vel", "travel", "travel_rate", "wheel_accel", "weighted_accel", "speed",
                         "action")
"""Observation signals a car can measure (accelerometers and their integrals, suspension travel and rate, the state
of an onboard ISO 2631 Wk filter of the body accelerometer, speed, the previous action)."""

OBSERVATIONS = MEASURED_OBSERVATIONS + ("state",)
"""Every observation signal; ``"state"`` is the full state of the analytic twin plus the road under each wheel."""

EVENT_TYPES = ("CosineBump", "HalfSineBump", "SpeedHump", "Pothole", "Step")
"""Road events a spec may place (classes of :mod:`vv_mujoco.roads`; fields ``height`` (a Step's may be negative, a
step down) or ``depth``, and ``length``, a Step's ramp length)."""

_ROAD_CLASSES = tuple("ABCDEFGH")
_ACTUATORS = ("active", "semi_active")
_WEIGHTINGS = ("Wk", "none")
_REWARD_KINDS = ("ride", "lq")
_TRACKS = ("identical", "independent", "coherence")
_WHEELED_PRESETS = None  # filled lazily: presets returning a car with wheels


def _doc(default, doc: str):
    """A dataclass field with its default and its documentation (meaning and unit) in the metadata."""
    factory = {"default_factory": lambda: copy.deepcopy(default)} if isinstance(default, (dict, list)) else \
        {"default": default}
    return field(metadata={"doc": doc}, **factory)


# ------------------------------------------------------------------------------------------------------ sections
@dataclass(frozen=True)
class VehicleSpec:
    """``[vehicle]``: the car."""

    preset: str = _doc(None, "a function of vv_mujoco.presets returning a car with wheels (required)")
    params: dict = _doc({}, "overrides of the preset's top-level number fields [SI units of each field]")
    randomize: dict = _doc({}, "per-episode uniform factor in [1 - r, 1 + r] on these fields (r <= 0.5); "
                               "corner fields (mu, ks, cs, kt, ct) scale every corner")
    stops: dict = _doc({}, "bump stops at every corner (Jazar & Marzbani 2024, §3.3.2, eq. 3.3): compression and "
                           "rebound, the travel from equilibrium to each stop [m], and ratio, the stop's slope over "
                           "the corner's ks [-] (the book: 5-20); empty: none")

    def make(self):
        """The parameter object: the preset with ``params`` and ``stops`` applied."""
        from .. import presets
        from ..variants import with_stops

        vehicle = getattr(presets, self.preset)()
        vehicle = dataclasses.replace(vehicle, **self.params) if self.params else vehicle
        return with_stops(vehicle, **self.stops) if self.stops else vehicle


@dataclass(frozen=True)
class EventSpec:
    """One ``[[road.events]]`` entry: a random road event, present in an episode with ``probability``; the ranges
    ``(low, high)`` [m] are drawn uniformly."""

    type: str = _doc(None, f"one of {list(EVENT_TYPES)}")
    probability: float = _doc(1.0, "share of the episodes with the event, in [0, 1]")
    amplitude: tuple = _doc((0.0, 0.0), "height (a Step's: negative steps down), or depth of a Pothole [m]")
    length: tuple = _doc((1.0, 1.0), "length along the road (a Step's ramp) [m]")
    start: tuple = _doc((0.0, 0.0), "distance of its leading edge from the start of the road [m]")


@dataclass(frozen=True)
class RoadSpec:
    """``[road]``: the random road of each episode."""

    classes: tuple = _doc(("C",), "ISO 8608 classes, one drawn per episode")
    speed: tuple = _doc((20.0, 20.0), "forward speed range [m/s], drawn uniformly per episode")
    tracks: str | float = _doc("identical", "right track: identical, independent, coherence (isotropic road at "
                                            "the track width) or a cross-spectral ratio rho in [0, 1]")
    dx: float = _doc(0.05, "road grid step [m]")
    band: tuple = _doc((0.011, 2.83), "synthesis band [cycle/m] (ISO 8608 standard band)")
    events: tuple = _doc((), "random road events (EventSpec)")


@dataclass(frozen=True)
class ActuatorSpec:
    """``[actuator]``: what the agent commands at each corner."""

    type: str = _doc("active", "active (a force) or semi_active (a damping coefficient)")
    force_limit: float | None = _doc(2000.0, "active: force of action 1 [N] (+ extends the suspension)")
    lag: float | None = _doc(0.0, "active: first-order lag time constant [s] (0: none)")
    c_min: float | None = _doc(None, "semi_active: damping of action -1 [N s/m]")
    c_max: float | None = _doc(None, "semi_active: damping of action 1 [N s/m]")

    @property
    def active(self) -> bool:
        return self.type == "active"


@dataclass(frozen=True)
class ObservationSpec:
    """``[observation]``: what the agent sees (signals of SuspensionEnv's Observation Space table)."""

    signals: tuple = _doc(("body_accel", "travel", "travel_rate"), f"drawn from {list(OBSERVATIONS)}")
    preview_distance: float = _doc(0.0, "road preview ahead of each wheel [m] (0: none)")
    preview_points: int = _doc(0, "road heights in the preview, evenly spaced up to preview_distance")
    clip: float = _doc(10.0, "bound of the scaled observation")


@dataclass(frozen=True)
class RewardSpec:
    """``[reward]``: weights of the reward terms (SuspensionEnv's Rewards table), all >= 0."""

    kind: str = _doc("ride", "ride: the terms below; lq: the LQR's quadratic cost per physics step, weights in "
                             "[reward.lq]")
    lq: dict = _doc({}, "kind = 'lq': vv_mujoco.control.LQR weights over DEFAULT_LQR_WEIGHTS (body_accel [1], "
                        "pitch_accel, roll_accel [m^2/rad^2], suspension_travel, tire_deflection per corner [1/s^4], "
                        "force per corner [1/kg^2])")
    weighting: str = _doc("Wk", "ISO 2631-1 weighting of the body acceleration: Wk or none")
    body_accel: float = _doc(1.0, "comfort: mean square weighted CG acceleration [1/(m/s^2)^2]")
    pitch_accel: float = _doc(0.0, "mean square pitch acceleration [1/(rad/s^2)^2]")
    roll_accel: float = _doc(0.0, "mean square roll acceleration [1/(rad/s^2)^2]")
    travel: float = _doc(0.0, "mean square travel over the bump-stop travel [-]")
    travel_soft_limit: float = _doc(0.0, "travel below which the travel term is zero [m]")
    tire_load: float = _doc(0.0, "mean square dynamic tire load over the static load [-]")
    force: float = _doc(0.0, "active: mean square force over the force limit [-]")
    power: float = _doc(0.0, "active: mean absolute actuator power over force_limit x 1 m/s [-]")
    action_rate: float = _doc(0.0, "square of the action's change per control step [-]")


@dataclass(frozen=True)
class LimitsSpec:
    """``[limits]``: the bump stop the travel is judged against."""

    bump_stop: float = _doc(0.08, "travel at which the bump stop is struck [m]")
    terminate: bool = _doc(True, "a strike ends the episode (else it costs the penalty in every step it lasts)")
    penalty: float = _doc(100.0, "cost of a strike step (and of every remaining step when an episode terminates)")


@dataclass(frozen=True)
class TimingSpec:
    """``[timing]``: rates and episode length."""

    physics_hz: int = _doc(1000, "physics rate [Hz]")
    control_hz: int = _doc(100, "control rate [Hz], a divisor of physics_hz")
    episode_seconds: float = _doc(10.0, "episode length [s], a whole number of control periods")


SECTIONS = {"vehicle": VehicleSpec, "road": RoadSpec, "actuator": ActuatorSpec, "observation": ObservationSpec,
            "reward": RewardSpec, "limits": LimitsSpec, "timing": TimingSpec}

DEFAULTS = {name: {f.name: (f.default if f.default is not dataclasses.MISSING else f.default_factory())
                   for f in dataclasses.fields(cls)} for name, cls in SECTIONS.items()}
"""Default value of every spec key (``None``: required, or only meaningful for another actuator type)."""
DEFAULTS["road"]["events"] = []

_EVENT_KEYS = {"type", "probability", "height", "depth", "length", "start"}
_TOP_KEYS = {"id", "description"} | set(SECTIONS)


@dataclass(frozen=True)
class EnvConfig:
    """A validated environment spec: one frozen dataclass per section, and numbers derived from them.

    Attributes
    ----------
    id, description, source : str
        Gymnasium id, one-line description, and the file it came from.
    vehicle, road, actuator, observation, reward, limits, timing
        The validated sections (:class:`VehicleSpec`, :class:`RoadSpec`, ...).
    """

    id: str
    description: str
    source: str
    vehicle: VehicleSpec
    road: RoadSpec
    actuator: ActuatorSpec
    observation: ObservationSpec
    reward: RewardSpec
    limits: LimitsSpec
    timing: TimingSpec

    @property
    def frame_skip(self) -> int:
        """Physics steps per control step."""
        return self.timing.physics_hz // self.timing.control_hz

    @property
    def max_episode_steps(self) -> int:
        """Control steps per episode."""
        return int(round(self.timing.episode_seconds * self.timing.control_hz))

    @property
    def physics_dt(self) -> float:
        """Physics timestep [s]."""
        return 1.0 / self.timing.physics_hz

    @property
    def control_dt(self) -> float:
        """Control period [s]."""
        return 1.0 / self.timing.control_hz


# --------------------------------------------------------------------------------------------------- file lookup
def _spec_dirs() -> list[Path]:
    here = Path(__file__).resolve().parent.parent
    return [here / "_data" / "envs", here.parent / "envs"]


def spec_dir() -> Path:
    """The folder of the shipped spec files: the wheel's ``vv_mujoco/_data/envs`` or a checkout's ``envs/``."""
    for folder in _spec_dirs():
        if folder.is_dir() and any(folder.glob("*.toml")):
            return folder
    raise FileNotFoundError(f"no environment spec folder found in {[str(d) for d in _spec_dirs()]}")


def available_specs() -> list[str]:
    """Names (file stems) of the shipped spec files."""
    try:
        return sorted(p.stem for p in spec_dir().glob("*.toml"))
    except FileNotFoundError:
        return []


def spec_path(name) -> Path:
    """Resolve a spec: an explicit path to a TOML file, or the stem of a shipped one (``"quarter_car_active"``).

    Raises
    ------
    FileNotFoundError
        Naming the path tried and listing the shipped specs (with a close match when there is one).
    """
    candidate = Path(name)
    if candidate.is_file():
        return candidate.resolve()
    stem = candidate.name.removesuffix(".toml")
    for folder in _spec_dirs():
        if (folder / f"{stem}.toml").is_file():
            return folder / f"{stem}.toml"
    names = available_specs()
    guess = difflib.get_close_matches(stem, names, n=1)
    hint = f" Did you mean {guess[0]!r}?" if guess else ""
    raise FileNotFoundError(f"environment spec {str(name)!r} is neither a file nor a shipped spec; shipped specs: "
                            f"{names}.{hint}")


# --------------------------------------------------------------------------------------------------- validation
def _wheeled_presets() -> tuple[str, ...]:
    global _WHEELED_PRESETS
    if _WHEELED_PRESETS is None:
        from .. import presets
        from ..params import OneEighthCar

        _WHEELED_PRESETS = tuple(n for n in presets.__all__ if not isinstance(getattr(presets, n)(), OneEighthCar))
    return _WHEELED_PRESETS


def _section(chk: Checker, name: str, table: dict) -> dict:
    """The section's keys checked against its dataclass, merged over its defaults."""
    chk.keys(name, table, DEFAULTS[name])
    return _merge(DEFAULTS[name], table)


def _merge(base: dict, override: dict) -> dict:
    """Deep merge of two spec tables (override wins; lists are replaced)."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict) and key not in ("params", "randomize",
                                                                                       "stops"):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _vehicle(chk: Checker, table: dict) -> VehicleSpec:
    chk.keys("vehicle", table, DEFAULTS["vehicle"])
    if table.get("preset") is None:
        chk.fail("vehicle.preset", f"is required: one of {list(_wheeled_presets())}")
    preset = chk.choice("vehicle.preset", table["preset"], _wheeled_presets())
    from .. import presets

    vehicle = getattr(presets, preset)()
    scalar = {f.name for f in dataclasses.fields(vehicle) if isinstance(getattr(vehicle, f.name), (int, float))}
    nested = any(not isinstance(getattr(vehicle, f.name), (int, float)) for f in dataclasses.fields(vehicle))
    params = table.get("params", {})
    chk.keys("vehicle.params", params, scalar)
    params = {key: chk.number(f"vehicle.params.{key}", value, 0.0) for key, value in params.items()}
    try:
        dataclasses.replace(vehicle, **params)
    except ParameterError as error:
        chk.fail("vehicle.params", f"gives an invalid vehicle: {error}")
    randomize = table.get("randomize", {})
    chk.keys("vehicle.randomize", randomize, scalar | ({"mu", "ks", "cs", "kt", "ct"} if nested else set()))
    spread = {key: chk.number(f"vehicle.randomize.{key}", value, 0.0, 0.5,
                              "(relative half-range: the value is scaled by a uniform factor in [1 - r, 1 + r])")
              for key, value in randomize.items()}
    stops = _stops(chk, table.get("stops", {}), spread.get("ks", 0.0))
    made = VehicleSpec(preset=preset, params=params, randomize=spread, stops=stops)
    try:
        made.make()
    except ParameterError as error:
        chk.fail("vehicle.stops", f"gives an invalid vehicle: {error}")
    return made


def _stops(chk: Checker, table: dict, ks_spread: float) -> dict:
    """``[vehicle.stops]``: all three keys or none; the slope ratio at least the largest randomized ks factor."""
    if not table:
        return {}
    keys = {"compression", "rebound", "ratio"}
    chk.keys("vehicle.stops", table, keys)
    missing = sorted(keys - set(table))
    if missing:
        chk.fail(f"vehicle.stops.{missing[0]}", "is required with any other key of vehicle.stops")
    out = {key: chk.number(f"vehicle.stops.{key}", table[key], 0.0, 1.0, "m (from static equilibrium)",
                           low_open=True) for key in ("compression", "rebound")}
    out["ratio"] = chk.number("vehicle.stops.ratio", table["ratio"], 1.0 + ks_spread, RATIO_LIMIT,
                              "(stop slope over ks; at least 1 + vehicle.randomize.ks)")
    return out


def _tracks(chk: Checker, value):
    if isinstance(value, str):
        return chk.choice("road.tracks", value, _TRACKS)
    return chk.number("road.tracks", value, 0.0, 1.0, "(cross-spectral ratio rho of the right track)")


def _event(chk: Checker, field: str, event: dict, dx: float, shortest: float) -> EventSpec:
    chk.keys(field, event, _EVENT_KEYS)
    kind = chk.choice(f"{field}.type", event.get("type"), EVENT_TYPES)
    key = "depth" if kind == "Pothole" else "height"
    other = "height" if key == "depth" else "depth"
    if other in event:
        chk.fail(f"{field}.{other}", f"does not apply to a {kind} (use {key})")
    if key not in event:
        chk.fail(f"{field}.{key}", f"is required for a {kind} [m]")
    amplitude = chk.span(f"{field}.{key}", event[key], -1.0 if kind == "Step" else 0.0, 1.0, "m",
                         low_open=kind != "Step")
    if amplitude[0] * amplitude[1] <= 0.0:
        chk.fail(f"{field}.{key}", f"must be non-zero and of one sign over its range [m], got {event[key]!r}")
    return EventSpec(
        type=kind, probability=chk.number(f"{field}.probability", event.get("probability", 1.0), 0.0, 1.0),
        amplitude=amplitude,
        length=chk.span(f"{field}.length", event.get("length", 1.0), 4 * dx, 100.0,
                        f"m (at least 4 road grid steps of {dx:g} m)"),
        start=chk.span(f"{field}.start", event.get("start", 0.5 * shortest), 0.0, 1e5,
                       "m (from the start of the road; beyond an episode's road it is not met)"))


def _road(chk: Checker, table: dict, episode_seconds: float) -> RoadSpec:
    road = _section(chk, "road", table)
    classes = road["classes"]
    if isinstance(classes, str):
        classes = [classes]
    if not isinstance(classes, (list, tuple)) or not classes:
        chk.fail("road.classes", f"must be a non-empty list of ISO 8608 classes {list(_ROAD_CLASSES)}, "
                                 f"got {classes!r}")
    classes = tuple(chk.choice(f"road.classes[{i}]", c, _ROAD_CLASSES) for i, c in enumerate(classes))
    speed = chk.span("road.speed", road["speed"], 0.0, 100.0, "m/s", low_open=True)
    dx = chk.number("road.dx", road["dx"], 0.001, 1.0, "m")
    band = chk.span("road.band", road["band"], 0.0, 100.0, "cycle/m", low_open=True)
    if band[1] <= band[0]:
        chk.fail("road.band", f"must be a [n_min, n_max] range with n_max > n_min cycle/m, got {list(band)}")
    if band[1] > 0.5 / dx:
        chk.fail("road.band", f"upper limit must be <= the grid's Nyquist frequency 1/(2 dx) = {0.5 / dx:g} "
                              f"cycle/m, got {band[1]:g}")
    events = road["events"]
    if not isinstance(events, (list, tuple)):
        chk.fail("road.events", f"must be an array of tables ([[road.events]]), got {events!r}")
    events = tuple(_event(chk, f"road.events[{i}]", e, dx, speed[0] * episode_seconds) for i, e in enumerate(events))
    return RoadSpec(classes=classes, speed=speed, tracks=_tracks(chk, road["tracks"]), dx=dx, band=band,
                    events=events)


def _actuator(chk: Checker, table: dict) -> ActuatorSpec:
    act = _section(chk, "actuator", table)
    kind = chk.choice("actuator.type", act["type"], _ACTUATORS)
    if kind == "active":
        for key in ("c_min", "c_max"):
            if act[key] is not None:
                chk.fail(f"actuator.{key}", "applies to type = 'semi_active' only")
        return ActuatorSpec(type=kind,
                            force_limit=chk.number("actuator.force_limit", act["force_limit"], 0.0, 1e6, "N",
                                                   low_open=True),
                            lag=chk.number("actuator.lag", act["lag"], 0.0, 1.0,
                                           "s (first-order lag time constant, 0: none)"))
    if "force_limit" in table or "lag" in table:
        key = "force_limit" if "force_limit" in table else "lag"
        chk.fail(f"actuator.{key}", "applies to type = 'active' only")
    for key in ("c_min", "c_max"):
        if act[key] is None:
            chk.fail(f"actuator.{key}", "is required for type = 'semi_active' [N s/m]")
    c_min = chk.number("actuator.c_min", act["c_min"], 0.0, 1e6, "N s/m")
    c_max = chk.number("actuator.c_max", act["c_max"], 0.0, 1e6, "N s/m")
    if c_max <= c_min:
        chk.fail("actuator.c_max", f"must be > c_min = {c_min:g} N s/m, got {c_max:g}")
    return ActuatorSpec(type=kind, force_limit=None, lag=None, c_min=c_min, c_max=c_max)


def _observation(chk: Checker, table: dict) -> ObservationSpec:
    obs = _section(chk, "observation", table)
    signals = obs["signals"]
    if not isinstance(signals, (list, tuple)) or not signals:
        chk.fail("observation.signals", f"must be a non-empty list drawn from {list(OBSERVATIONS)}, got {signals!r}")
    for i, name in enumerate(signals):
        chk.choice(f"observation.signals[{i}]", name, OBSERVATIONS)
    if len(set(signals)) != len(signals):
        chk.fail("observation.signals", f"must not repeat a signal, got {signals!r}")
    distance = chk.number("observation.preview_distance", obs["preview_distance"], 0.0, 50.0, "m")
    points = chk.number("observation.preview_points", obs["preview_points"], 0, 100, integer=True)
    if (points > 0) != (distance > 0):
        chk.fail("observation.preview_points", "and preview_distance must be both > 0 (a road preview) or both 0, "
                                               f"got {points} and {distance:g} m")
    clip = chk.number("observation.clip", obs["clip"], 1.0, 1e3, "(bound of the scaled observation)")
    return ObservationSpec(signals=tuple(signals), preview_distance=distance, preview_points=points, clip=clip)


def _reward(chk: Checker, table: dict, actuator: ActuatorSpec, limits: LimitsSpec) -> RewardSpec:
    rew = _section(chk, "reward", table)
    if chk.choice("reward.kind", rew["kind"], _REWARD_KINDS) == "lq":
        return _lq_reward(chk, table, actuator)
    if table.get("lq"):
        chk.fail("reward.lq", "applies to kind = 'lq'")
    values = {"weighting": chk.choice("reward.weighting", rew["weighting"], _WEIGHTINGS)}
    for key in ("body_accel", "pitch_accel", "roll_accel", "travel", "tire_load", "force", "power", "action_rate"):
        values[key] = chk.number(f"reward.{key}", rew[key], 0.0, 1e6, "(weight)")
    values["travel_soft_limit"] = chk.number("reward.travel_soft_limit", rew["travel_soft_limit"], 0.0,
                                             limits.bump_stop, "m (at most limits.bump_stop)")
    if not actuator.active:
        for key in ("force", "power"):
            if values[key] > 0:
                chk.fail(f"reward.{key}", "applies to type = 'active' actuators only (a semi-active damper only "
                                          "dissipates)")
    return RewardSpec(**values)


def _lq_reward(chk: Checker, table: dict, actuator: ActuatorSpec) -> RewardSpec:
    """``kind = "lq"``: the weights of ``[reward.lq]`` over :data:`~vv_mujoco.control.DEFAULT_LQR_WEIGHTS`; the ride
    terms' weights do not apply (zero)."""
    for key in table:
        if key not in ("kind", "lq", "weighting"):
            chk.fail(f"reward.{key}", "applies to kind = 'ride'; with kind = 'lq' the weights are in [reward.lq]")
    if table.get("weighting", "none") != "none":
        chk.fail("reward.weighting", "must be 'none' with kind = 'lq' (the LQR's cost weighs the raw acceleration)")
    if not actuator.active:
        chk.fail("reward.kind", "'lq' needs type = 'active' actuators (the LQR's task)")
    lq = table.get("lq", {})
    chk.keys("reward.lq", lq, DEFAULT_LQR_WEIGHTS)
    weights = {key: chk.number(f"reward.lq.{key}", value, 0.0, 1e12, "(cost weight)")
               for key, value in {**DEFAULT_LQR_WEIGHTS, **lq}.items()}
    if not any(weights.values()):
        chk.fail("reward.lq", "needs a weight > 0 (every weight is 0: the reward would be 0)")
    zero = {key: 0.0 for key in ("body_accel", "pitch_accel", "roll_accel", "travel", "travel_soft_limit", "tire_load",
                                 "force", "power", "action_rate")}
    return RewardSpec(kind="lq", lq=weights, weighting="none", **zero)


def _limits(chk: Checker, table: dict) -> LimitsSpec:
    lim = _section(chk, "limits", table)
    return LimitsSpec(bump_stop=chk.number("limits.bump_stop", lim["bump_stop"], 0.0, 1.0, "m", low_open=True),
                      terminate=chk.boolean("limits.terminate", lim["terminate"]),
                      penalty=chk.number("limits.penalty", lim["penalty"], 0.0, 1e9))


def _timing(chk: Checker, table: dict) -> TimingSpec:
    tim = _section(chk, "timing", table)
    physics = chk.number("timing.physics_hz", tim["physics_hz"], 100, 20000, "Hz", integer=True)
    control = chk.number("timing.control_hz", tim["control_hz"], 1, physics, "Hz", integer=True)
    if physics % control:
        chk.fail("timing.control_hz", f"must divide physics_hz = {physics} Hz (a whole number of physics steps per "
                                      f"control step), got {control}")
    seconds = chk.number("timing.episode_seconds", tim["episode_seconds"], 0.0, 3600.0, "s", low_open=True)
    steps = seconds * control
    if abs(steps - round(steps)) > 1e-9 * max(steps, 1.0) or round(steps) < 1:
        chk.fail("timing.episode_seconds", f"must be a whole number (>= 1) of control periods of {1 / control:g} s, "
                                           f"got {seconds:g}")
    return TimingSpec(physics_hz=physics, control_hz=control, episode_seconds=seconds)


def validate(raw: dict, source: str = "<spec>") -> EnvConfig:
    """Validate a parsed spec (a dict as read from TOML) and return its :class:`EnvConfig`."""
    chk = Checker(source)
    chk.keys("", raw, _TOP_KEYS)
    spec_id = raw.get("id")
    if not isinstance(spec_id, str) or not spec_id:
        chk.fail("id", f"is required: a Gymnasium id such as 'vv_mujoco/QuarterCarActive-v0', got {spec_id!r}")
    try:
        from gymnasium.envs.registration import parse_env_id
    except ImportError:  # the id's grammar is checked where Gymnasium is installed
        parse_env_id = None
    if parse_env_id is not None:
        try:
            parse_env_id(spec_id)
        except Exception as error:  # gymnasium.error.Error
            chk.fail("id", f"is not a valid Gymnasium id ([namespace/]name[-vN]): {error}")
    description = raw.get("description", "")
    if not isinstance(description, str):
        chk.fail("description", f"must be a string, got {description!r}")
    timing = _timing(chk, raw.get("timing", {}))
    limits = _limits(chk, raw.get("limits", {}))
    actuator = _actuator(chk, raw.get("actuator", {}))
    config = EnvConfig(id=spec_id, description=description, source=source,
                       vehicle=_vehicle(chk, raw.get("vehicle", {})),
                       road=_road(chk, raw.get("road", {}), timing.episode_seconds), actuator=actuator,
                       observation=_observation(chk, raw.get("observation", {})),
                       reward=_reward(chk, raw.get("reward", {}), actuator, limits), limits=limits, timing=timing)
    if config.reward.kind == "lq":
        from ..control import LQR

        try:
            LQR(config.vehicle.make(), config.reward.lq)
        except ParameterError as error:
            chk.fail("reward.lq", f"has no LQR on this vehicle: {error}")
    return config


def read_spec(spec) -> tuple[dict, str]:
    """The raw table of a spec (path, shipped name, or dict) and its source name, without validation."""
    if isinstance(spec, dict):
        return copy.deepcopy(spec), "<dict spec>"
    path = spec_path(spec)
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle), str(path)
    except tomllib.TOMLDecodeError as error:
        raise SpecError(f"{path}: not valid TOML: {error}") from None


def load_spec(spec, *, overrides: dict | None = None) -> EnvConfig:
    """Load and validate a spec.

    Parameters
    ----------
    spec : str, os.PathLike, dict or EnvConfig
        A path to a TOML file, the stem of a shipped spec (``"quarter_car_active"``), an already parsed table, or
        an :class:`EnvConfig` (returned as is when there are no overrides).
    overrides : dict, optional
        Tables merged into the spec before validation, e.g. ``{"road": {"classes": ["B"]}}``.

    Raises
    ------
    SpecError
        Naming the file, the field and the allowed range.
    FileNotFoundError
        If the spec cannot be found.
    """
    if isinstance(spec, EnvConfig):
        if not overrides:
            return spec
        spec = spec.source
    raw, source = read_spec(spec)
    if overrides:
        if not isinstance(overrides, dict):
            raise SpecError(f"overrides must be a dict of spec tables, got {overrides!r}")
        raw = _merge(raw, overrides)
        source = f"{source} (with overrides)"
    return validate(raw, source)
