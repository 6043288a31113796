"""Fuzzing every public constructor and the profile loader: bad input gets a ParameterError naming the field, and
nothing bad is accepted.

Each constructor gets at least 2000 hypothesis examples (``derandomize=True``, so CI draws the same cases every run).
Hypothesis draws a seed per example and a numpy generator turns it into the case, which keeps an example to a few
tenths of a millisecond (per-field hypothesis strategies cost about 3 ms an example here, too slow for 2000 cases of
twenty constructors in a minute); the case is printed with ``note`` when it fails. Fields are drawn from negative,
zero, tiny, huge, NaN and infinite numbers, random float64 bit patterns, Python and numpy bools, numeric and other
strings, None, containers, arrays, complex numbers, ints too large for a float, numpy scalars and 0-d arrays, next
to plausible values (so that the accepting paths run too). The oracle is the scalar rule of :mod:`vv_mujoco._checks`
and the physics of :mod:`vv_mujoco.bounds`: a refused value must raise ParameterError (or a TypeError for a wrong
number of arguments) naming one of the fields that were changed; a value of a refused kind must never be accepted;
an accepted object holds finite floats in the documented ranges, and its twin builds with finite results that
satisfy the closed forms and the static balance.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

import vv_mujoco as vv
from vv_mujoco import ParameterError, bounds, roads
from vv_mujoco.control import LQR, Groundhook, Hybrid, Skyhook
from vv_mujoco.reference import reference_response

G = vv.params.GRAVITY
CASES = 2000


def fuzz_settings(examples: int = CASES):
    return settings(max_examples=examples, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


SEEDS = st.integers(0, 2**63 - 1)

# --- values ------------------------------------------------------------------------------------------------------

REFUSED_KINDS = [True, False, np.True_, np.False_, "100", "0.3", "1e3", "", "abc", "nan", " 1 ", b"1", None,
                 [1.0], (2.0,), {"a": 1}, np.array([1.0, 2.0]), np.array([3.0]), 1j, complex(2.0, 0.0),
                 np.complex128(1.0), 10**400, -(10**400), np.array(True), np.array("1.0"), object()]
SPECIAL = [0.0, -0.0, 5e-324, 1e-300, 1e-12, 1e12, 1e300, -1e-12, -1.0, math.nan, math.inf, -math.inf,
           np.float64(math.nan), np.float32(math.inf), np.array(math.nan)]


class Draw:
    """The values of one case, from a numpy generator seeded by hypothesis."""

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def pick(self, items):
        return items[int(self.rng.integers(len(items)))]

    def plausible(self, typical: float, decades: float = 1.0):
        """A value within ``decades`` of ``typical``, as a float, an int, a numpy scalar or a 0-d array."""
        x = typical * 10.0 ** self.rng.uniform(-decades, decades)
        kind = int(self.rng.integers(6))
        if kind == 4 and x >= 1:
            return int(x)
        return [x, x, np.float64(x), np.float32(x) if x < 3e38 else x, np.array(x), x][kind]

    def wild(self, typical: float, decades: float = 1.0):
        """Anything: a plausible value, an extreme number, a random float64, or a value of a refused kind."""
        kind = int(self.rng.integers(9))
        if kind <= 2:
            return self.plausible(typical, decades)
        if kind == 3:
            return float(self.pick([-1.0, 1.0]) * 10.0 ** self.rng.uniform(-320, 308))
        if kind == 4:
            return self.pick(SPECIAL)
        if kind == 5:
            return self.pick(REFUSED_KINDS)
        if kind == 6:
            return float(self.rng.integers(0, 2**64, dtype=np.uint64).view(np.float64))
        if kind == 7:
            return int(self.rng.integers(-(10**6), 10**6))
        return typical * float(self.pick([0.0, -1.0, 1e-12, 1e12, 1e-6, 1e6]))

    def change(self, spec: dict, base: dict, *, at_least: int = 1) -> tuple[dict, dict]:
        """Replace a random subset (of at least ``at_least`` fields) of ``base`` by draws ``spec[name](self)``."""
        names = sorted(spec)
        count = int(self.rng.integers(at_least, len(names) + 1))
        chosen = [names[i] for i in self.rng.choice(len(names), size=count, replace=False)]
        kwargs, changed = dict(base), {}
        for name in chosen:
            kwargs[name] = changed[name] = spec[name](self)
        return kwargs, changed


def W(typical: float, decades: float = 1.0, *, none: bool = False, inf: bool = False):
    """A field spec: wild values around ``typical`` (sometimes None or inf, where those are allowed values)."""
    def draw(d: Draw):
        if none and d.rng.random() < 0.15:
            return None
        if inf and d.rng.random() < 0.15:
            return math.inf
        return d.wild(typical, decades)
    return draw


def P(typical: float, decades: float = 1.0):
    """A field spec: plausible values around ``typical``."""
    return lambda d: d.plausible(typical, decades)


def refused_kind(value, *, inf_ok: bool = False, none_ok: bool = False) -> bool:
    """Whether the scalar rule refuses ``value`` by its kind or non-finiteness, whatever the range."""
    if value is None:
        return not none_ok
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        return True
    try:
        x = float(value)
    except OverflowError:
        return True
    return math.isnan(x) or (math.isinf(x) and not inf_ok)


def names_a_field(message: str, changed) -> bool:
    """Whether ``message`` names one of the ``changed`` fields as a word (``front.mu``, ``x[3]`` count)."""
    return any(re.search(rf"(?<![\w]){re.escape(name)}(?![\w])", message) for name in changed)


def assert_refusal_names_field(error: Exception, changed) -> None:
    assert isinstance(error, ParameterError), f"{type(error).__name__}: {error}"
    assert names_a_field(str(error), changed), f"message names none of {sorted(changed)}: {error}"


def assert_floats(obj, names) -> None:
    for name in names:
        value = getattr(obj, name)
        assert type(value) is float and not math.isnan(value), f"{name} = {value!r} is not a float"


# --- vehicles ----------------------------------------------------------------------------------------------------

CORNER_BASE = dict(mu=45.0, ks=20e3, cs=1.5e3, kt=200e3, ct=0.0, ks3=0.0)
CORNER_SPEC = {"mu": W(45.0, 2), "ks": W(20e3, 2), "cs": W(1.5e3, 2), "kt": W(200e3, 2), "ct": W(50.0, 2),
               "ks3": W(1e4, 3)}
CORNER_PLAUSIBLE = {"mu": P(45.0), "ks": P(20e3), "cs": P(1.5e3), "kt": P(200e3), "ct": P(50.0), "ks3": P(1e4, 2)}
MASS = lambda x: bounds.MASS_RANGE[0] <= x <= bounds.MASS_RANGE[1]  # noqa: E731
LENGTH = lambda x: bounds.LENGTH_RANGE[0] <= x <= bounds.LENGTH_RANGE[1]  # noqa: E731
POSITIVE, NONNEGATIVE = (lambda x: x > 0), (lambda x: x >= 0)
CORNER_RULES = {"mu": MASS, "ks": POSITIVE, "cs": NONNEGATIVE, "kt": POSITIVE, "ct": NONNEGATIVE,
                "ks3": NONNEGATIVE}


def assert_in_rules(obj, rules: dict) -> None:
    assert_floats(obj, rules)
    for name, rule in rules.items():
        assert math.isfinite(getattr(obj, name)) and rule(getattr(obj, name)), f"{name} = {getattr(obj, name)!r}"


def assert_corner_physics(corner, share: float) -> None:
    """The documented whole-vehicle bounds of one corner, from the physics of its static load ``share`` [kg]."""
    r = bounds.RATIO_LIMIT
    assert 1 / r <= corner.kt / corner.ks <= r
    assert 1 / r <= corner.mu / share <= r
    assert share * G / corner.ks <= bounds.MAX_STATIC_DEFLECTION
    assert (share + corner.mu) * G / corner.kt <= bounds.MAX_STATIC_DEFLECTION
    reduced = share * corner.mu / (share + corner.mu)
    assert corner.cs / (2 * math.sqrt(corner.ks * reduced)) <= bounds.MAX_DAMPING_RATIO
    assert corner.ct / (2 * math.sqrt(corner.kt * corner.mu)) <= bounds.MAX_DAMPING_RATIO


def assert_twin_sound(vehicle) -> vv.LinearModel:
    """The twin builds, its results are finite, its frequencies are within the bounds, and its statics balance:
    the tires carry the total weight, with no moment about the CG from the body weight."""
    lm = vv.LinearModel(vehicle)
    freqs = lm.natural_frequencies()
    assert np.all(np.isfinite(freqs)) and freqs.min() > 0 and freqs.max() <= bounds.MAX_FREQUENCY
    assert freqs.max() / freqs.min() <= bounds.RATIO_LIMIT * (1 + 1e-9)
    assert np.all(np.isfinite(lm.eigenvalues())) and np.all(np.isfinite(lm.static_state()))
    assert np.all(np.isfinite(lm.frf([0.1, 1.0, 10.0, 100.0], "body_accel", speed=10.0)))
    loads = lm.static_loads()
    corners = lm.layout.corners
    tire = np.array([loads[vv.params.element("tire", c.name)] for c in corners])
    assert np.all(tire > 0)
    wheels = np.array([c.mu if c.has_wheel else 0.0 for c in corners])
    weight = lm.layout.total_mass * G
    np.testing.assert_allclose(tire.sum(), weight, rtol=1e-7)
    for coordinate in ("x", "y"):
        arm = np.array([getattr(c, coordinate) for c in corners])
        assert abs(np.sum((tire - wheels * G) * arm)) <= 1e-7 * weight * max(np.abs(arm).max(), 1e-300)
    return lm


def quarter_car_exact(ms, mu, ks, kt):
    """Closed forms of the quarter car: static displacements [m] and undamped natural frequencies [Hz]."""
    zu = -(ms + mu) * G / kt
    zs = zu - ms * G / ks
    a, b = ks / ms, (ks + kt) / mu
    high = 0.5 * (a + b + math.sqrt((a - b) ** 2 + 4 * ks * ks / (ms * mu)))
    return np.array([zs, zu]), np.sqrt([ks * kt / (ms * mu) / high, high]) / (2 * math.pi)


QC_SPEC = {"ms": W(375.0, 2), **CORNER_SPEC}
QC_BASE = {"ms": 375.0, **CORNER_BASE}


@fuzz_settings()
@given(seed=SEEDS)
def test_quarter_car_refuses_bad_input_and_accepts_only_sound_cars(seed):
    """Asserts that QuarterCar raises only ParameterError naming a changed field, never accepts a refused kind, and
    that an accepted car holds floats in range, meets the bounds, and has a twin matching the closed-form statics
    and frequencies to 1e-6."""
    kwargs, changed = Draw(seed).change(QC_SPEC, QC_BASE)
    note(repr(changed))
    try:
        car = vv.QuarterCar(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(car, {"ms": MASS, **CORNER_RULES})
    assert_corner_physics(car.corner, car.ms)
    lm = assert_twin_sound(car)
    static, freqs = quarter_car_exact(car.ms, car.mu, car.ks, car.kt)
    np.testing.assert_allclose(lm.static_state(), static, rtol=1e-6)
    np.testing.assert_allclose(lm.natural_frequencies(), freqs, rtol=1e-6)


@fuzz_settings()
@given(seed=SEEDS)
def test_corner_refuses_bad_input_and_holds_floats(seed):
    """Asserts that Corner raises only ParameterError naming a changed field and that an accepted corner holds finite
    floats within its field ranges and the tire-to-spring stiffness ratio."""
    kwargs, changed = Draw(seed).change(CORNER_SPEC, CORNER_BASE)
    note(repr(changed))
    try:
        corner = vv.Corner(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(corner, CORNER_RULES)
    assert 1 / bounds.RATIO_LIMIT <= corner.kt / corner.ks <= bounds.RATIO_LIMIT


@fuzz_settings()
@given(seed=SEEDS)
def test_one_eighth_car_refuses_bad_input_and_accepts_only_sound_cars(seed):
    """Asserts that OneEighthCar raises only ParameterError naming a changed field, and that an accepted car meets
    the mass window, the static deflection and damping-ratio bounds, and has the closed-form frequency and sag."""
    spec = {"m": W(375.0, 2), "k": W(20e3, 2), "c": W(1.5e3, 2)}
    kwargs, changed = Draw(seed).change(spec, {"m": 375.0, "k": 20e3, "c": 1.5e3})
    note(repr(changed))
    try:
        car = vv.OneEighthCar(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(car, {"m": MASS, "k": POSITIVE, "c": NONNEGATIVE})
    assert car.m * G / car.k <= bounds.MAX_STATIC_DEFLECTION
    assert car.c / (2 * math.sqrt(car.k * car.m)) <= bounds.MAX_DAMPING_RATIO
    lm = assert_twin_sound(car)
    np.testing.assert_allclose(lm.natural_frequencies(), [math.sqrt(car.k / car.m) / (2 * math.pi)], rtol=1e-12)
    np.testing.assert_allclose(lm.static_state(), [-car.m * G / car.k], rtol=1e-12)


def _vehicle_case(seed, cls, top_spec, top_base, corner_names):
    """A vehicle of ``cls`` with some top-level fields and some corner fields changed; None when it was refused
    (after checking the refusal), else ``(vehicle, changed)``."""
    d = Draw(seed)
    kwargs, changed = d.change(top_spec, top_base, at_least=0)
    corners = {}
    for name in corner_names:
        kind = d.pick(["base", "base", "plausible", "wild"])
        spec = CORNER_SPEC if kind == "wild" else CORNER_PLAUSIBLE
        values, corner_changed = d.change(spec, CORNER_BASE) if kind != "base" else (dict(CORNER_BASE), {})
        corners[name] = values
        changed.update(corner_changed)
        changed.update({f"{name}.{k}": v for k, v in corner_changed.items()})
    note(repr(changed))
    if not changed:
        return None
    try:
        return cls(**kwargs, **{name: vv.Corner(**c) for name, c in corners.items()}), changed
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return None


GEOMETRY_RULES = {"m": MASS, "Iy": POSITIVE, "Ix": POSITIVE, "a1": LENGTH, "a2": LENGTH, "b1": LENGTH,
                  "b2": LENGTH, "k_roll": NONNEGATIVE, "k_roll_front": NONNEGATIVE, "k_roll_rear": NONNEGATIVE}
BICYCLE_BASE = {"m": 840.0, "Iy": 1100.0, "a1": 1.4, "a2": 1.47}
HALF_BASE = {"m": 600.0, "Ix": 580.0, "b1": 0.7, "b2": 0.75, "k_roll": 1e4}
FULL_BASE = {"m": 840.0, "Ix": 820.0, "Iy": 1100.0, "a1": 1.4, "a2": 1.47, "b1": 0.7, "b2": 0.75,
             "k_roll_front": 1e4, "k_roll_rear": 0.0}


def _spec(base: dict) -> dict:
    return {k: W(v or 1e4, 3 if k.startswith("k_roll") else 2) for k, v in base.items()}


@fuzz_settings()
@given(seed=SEEDS)
def test_bicycle_car_refuses_bad_input_and_accepts_only_sound_cars(seed):
    """Asserts that BicycleCar raises only ParameterError naming a changed field, and that an accepted car meets the
    field ranges, the per-corner bounds for its axle loads, and has a sound twin whose tires carry the weight."""
    case = _vehicle_case(seed, vv.BicycleCar, _spec(BICYCLE_BASE), BICYCLE_BASE, ("front", "rear"))
    if case is None:
        return
    car, changed = case
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(car, {k: GEOMETRY_RULES[k] for k in BICYCLE_BASE})
    length = car.a1 + car.a2
    assert_corner_physics(car.front, car.m * car.a2 / length)
    assert_corner_physics(car.rear, car.m * car.a1 / length)
    assert_twin_sound(car)


@fuzz_settings()
@given(seed=SEEDS)
def test_half_car_refuses_bad_input_and_accepts_only_sound_cars(seed):
    """Asserts that HalfCar raises only ParameterError naming a changed field, and that an accepted car meets the
    field ranges, the per-corner bounds for its track loads, and has a sound twin whose tires carry the weight."""
    case = _vehicle_case(seed, vv.HalfCar, _spec(HALF_BASE), HALF_BASE, ("left", "right"))
    if case is None:
        return
    car, changed = case
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(car, {k: GEOMETRY_RULES[k] for k in HALF_BASE})
    track = car.b1 + car.b2
    assert_corner_physics(car.left, car.m * car.b2 / track)
    assert_corner_physics(car.right, car.m * car.b1 / track)
    assert_twin_sound(car)


@fuzz_settings()
@given(seed=SEEDS)
def test_full_car_refuses_bad_input_and_accepts_only_sound_cars(seed):
    """Asserts that FullCar raises only ParameterError naming a changed field, and that an accepted car holds floats
    in range and has a sound twin: finite results, frequencies within the bounds, tires that carry the weight
    without a moment about the CG."""
    case = _vehicle_case(seed, vv.FullCar, _spec(FULL_BASE), FULL_BASE,
                         ("front_left", "front_right", "rear_left", "rear_right"))
    if case is None:
        return
    car, changed = case
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(car, {k: GEOMETRY_RULES[k] for k in FULL_BASE})
    assert_twin_sound(car)


def test_vehicles_refuse_wrong_argument_counts_with_type_error():
    """Asserts that a missing or extra positional argument is a TypeError (the dataclass signature)."""
    with pytest.raises(TypeError):
        vv.QuarterCar(375.0, 45.0, 20e3)
    with pytest.raises(TypeError):
        vv.OneEighthCar(1.0, 2.0, 3.0, 4.0)


# --- nonlinear elements ------------------------------------------------------------------------------------------

STOPS_SPEC = {"compression": W(0.05, 2), "rebound": W(0.05, 2), "k": W(2e5, 2), "k_rebound": W(2e5, 2, none=True),
              "k3": W(1e6, 3)}
STOPS_BASE = {"compression": 0.05, "rebound": 0.05, "k": 2e5, "k_rebound": None, "k3": 0.0}


@fuzz_settings()
@given(seed=SEEDS)
def test_bump_stops_refuse_bad_input_and_fit_the_car_they_are_on(seed):
    """Asserts that BumpStops raise only ParameterError naming a changed field, and that accepted stops hold floats
    (limits within MAX_STATIC_DEFLECTION, slopes > 0) and, on a quarter car, are refused naming a stop field or lie
    outside its static equilibrium with slopes within [ks, RATIO_LIMIT ks]."""
    kwargs, changed = Draw(seed).change(STOPS_SPEC, STOPS_BASE)
    note(repr(changed))
    try:
        stops = vv.BumpStops(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v, none_ok=name == "k_rebound") for name, v in changed.items()), changed
    assert_in_rules(stops, {"compression": lambda x: 0 < x <= bounds.MAX_STATIC_DEFLECTION,
                            "rebound": lambda x: 0 < x <= bounds.MAX_STATIC_DEFLECTION, "k": POSITIVE,
                            "k_rebound": POSITIVE, "k3": NONNEGATIVE})
    try:
        car = vv.QuarterCar(**QC_BASE, stops=stops)
    except Exception as error:
        assert_refusal_names_field(error, set(changed) | {"BumpStops.k", "BumpStops.k_rebound", "stops.k3"})
        return
    ks, sag = car.ks, car.ms * G / car.ks
    assert ks <= stops.k <= bounds.RATIO_LIMIT * ks and ks <= stops.k_rebound <= bounds.RATIO_LIMIT * ks
    assert stops.rebound <= sag and stops.k3 * sag**2 / ks <= bounds.RATIO_LIMIT


DAMPER_SPEC = {"rebound_share": W(0.5, 0.3), "knee": W(0.3, 2, inf=True), "knee_ratio": W(0.5, 2),
               "quadratic": W(500.0, 3), "friction": W(50.0, 3), "friction_speed": W(0.02, 2)}
DAMPER_BASE = {"rebound_share": 0.5, "knee": math.inf, "knee_ratio": 1.0, "quadratic": 0.0, "friction": 0.0,
               "friction_speed": 0.02}


@fuzz_settings()
@given(seed=SEEDS)
def test_damper_refuses_bad_input_and_accepts_only_sound_laws(seed):
    """Asserts that Damper raises only ParameterError naming a changed field (knee: numpy scalars accepted, bools and
    text refused), and that an accepted law holds floats in range and, on a quarter car, is refused naming a
    damping ratio or damps within MAX_DAMPING_RATIO."""
    kwargs, changed = Draw(seed).change(DAMPER_SPEC, DAMPER_BASE)
    note(repr(changed))
    try:
        law = vv.Damper(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v, inf_ok=name == "knee") for name, v in changed.items()), changed
    assert_in_rules(law, {"rebound_share": lambda x: 0 < x < 1, "knee_ratio": lambda x: 0 <= x <= 1e4,
                          "quadratic": NONNEGATIVE, "friction": NONNEGATIVE, "friction_speed": POSITIVE})
    assert type(law.knee) is float and law.knee > 0
    try:
        car = vv.QuarterCar(**QC_BASE, damper=law)
    except Exception as error:
        assert isinstance(error, ParameterError) and "damping ratio" in str(error), error
        return
    reduced = car.ms * car.mu / (car.ms + car.mu)
    critical = 2 * math.sqrt(car.ks * reduced)
    assert law.friction / law.friction_speed <= bounds.MAX_DAMPING_RATIO * critical
    assert law.quadratic * bounds.DAMPING_SPEED <= bounds.MAX_DAMPING_RATIO * critical


@fuzz_settings()
@given(seed=SEEDS)
def test_semi_active_dampers_refuse_bad_input_and_hold_floats(seed):
    """Asserts that SemiActiveDamper and MRDamper raise only ParameterError naming a changed field and that an
    accepted damper holds finite floats in range."""
    d = Draw(seed)
    if d.rng.random() < 0.5:
        cls, spec, base = vv.SemiActiveDamper, {"gamma": W(1e3, 2), "i_max": W(2.0, 2)}, {"gamma": 1e3, "i_max": 2.0}
    else:
        cls = vv.MRDamper
        spec = {"alpha": W(500.0, 2), "i_max": W(2.0, 2), "yield_off": W(50.0, 2), "preyield": W(1e4, 2)}
        base = {"alpha": 500.0, "i_max": 2.0, "yield_off": 0.0, "preyield": 1e4}
    kwargs, changed = d.change(spec, base)
    note(repr(changed))
    try:
        damper = cls(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v) for v in changed.values()), changed
    assert_in_rules(damper, {name: NONNEGATIVE if name == "yield_off" else POSITIVE for name in base})


# --- roads -------------------------------------------------------------------------------------------------------

PSD_SPEC = {"gd_n0": W(256e-6, 3), "w": W(2.0, 1), "n0": W(0.1, 2), "n_min": W(0.011, 2, none=True),
            "n_max": W(2.83, 2, none=True)}


@fuzz_settings()
@given(seed=SEEDS)
def test_road_psd_refuses_bad_input_and_gives_finite_spectra(seed):
    """Asserts that RoadPSD raises only ParameterError naming a changed field and that an accepted PSD holds floats
    in the documented bounds with a finite, non-negative PSD over the ISO band."""
    kwargs, changed = Draw(seed).change(PSD_SPEC, {"gd_n0": 256e-6, "w": 2.0, "n0": 0.1, "n_min": None,
                                                   "n_max": None})
    note(repr(changed))
    try:
        psd = vv.RoadPSD(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v, none_ok=name in ("n_min", "n_max")) for name, v in changed.items()), changed
    low, high = bounds.SPATIAL_FREQUENCY_RANGE
    assert 0 < psd.gd_n0 <= bounds.MAX_ROAD_PSD and 0 < psd.w <= bounds.MAX_WAVINESS and low <= psd.n0 <= high
    for limit in (psd.n_min, psd.n_max):
        assert limit is None or (type(limit) is float and low <= limit <= high)
    values = psd.psd(np.geomspace(0.011, 2.83, 16))
    assert np.all(np.isfinite(values)) and np.all(values >= 0)


@fuzz_settings()
@given(seed=SEEDS)
def test_iso8608_refuses_bad_classes_and_limits(seed):
    """Asserts that RoadPSD.iso8608 raises only ParameterError naming road_class or n_min, and that an accepted PSD
    is the class mean of ISO 8608 (16e-6 m^3 times 4 per class)."""
    d = Draw(seed)
    road_class = d.pick(list("ABCDEFGHabch") + ["AB", "Z", "", " A"]) if d.rng.random() < 0.7 else d.wild(1.0)
    n_min = W(0.011, 2, none=True)(d)
    note(repr((road_class, n_min)))
    try:
        psd = vv.RoadPSD.iso8608(road_class, n_min=n_min)
    except Exception as error:
        assert_refusal_names_field(error, {"road_class", "n_min"})
        return
    assert isinstance(road_class, str) and len(road_class) == 1 and road_class.upper() in "ABCDEFGH"
    assert psd.gd_n0 == pytest.approx(16e-6 * 4.0 ** "ABCDEFGH".index(road_class.upper()), rel=1e-15)


_ENTRIES = [math.nan, math.inf, True, np.True_, "1.0", None, 1j, 10**400, 3, -2]


def _profile_array(d: Draw, name: str, size: int):
    """An array for ``name`` and whether it must be refused (True), must pass the rule (False), or either (None)."""
    if name == "x":
        good = np.cumsum(d.rng.uniform(1e-3, 10.0, size))
    else:
        good = d.rng.uniform(-1.0, 1.0, size)
    kind = d.pick(["good", "good", "list", "dtype", "shape", "short", "wild"])
    if kind == "good":
        return good, False
    if kind == "list":
        values = good.tolist()
        values[int(d.rng.integers(size))] = d.pick(_ENTRIES)
        return values, None
    if kind == "dtype":
        dtype = d.pick([bool, object, str, complex, np.float32, np.int64])
        return good.astype(dtype), dtype not in (np.float32, np.int64)
    if kind == "shape":
        return d.pick([good[None, :], np.array(good[0])]), True
    if kind == "short":
        return good[:-1], None
    return d.wild(1.0), None


@fuzz_settings()
@given(seed=SEEDS)
def test_profile_refuses_bad_arrays_and_holds_finite_increasing_floats(seed):
    """Asserts that Profile raises only ParameterError naming x, z or z_right, never accepts bool, text, object or
    complex entries, and that an accepted profile holds read-only finite float arrays with increasing x and finite
    slopes."""
    d = Draw(seed)
    size = int(d.rng.integers(2, 13))
    names = ("x", "z") + (("z_right",) if d.rng.random() < 0.5 else ())
    arrays, refused = {}, {}
    for name in names:
        arrays[name], refused[name] = _profile_array(d, name, size)
    note(repr(arrays))
    try:
        profile = vv.Profile(**arrays)
    except Exception as error:
        assert_refusal_names_field(error, set(arrays))
        return
    assert not any(flag for flag in refused.values()), refused
    for name, raw in arrays.items():
        value = getattr(profile, name)
        assert value.dtype == np.float64 and not value.flags.writeable and np.all(np.isfinite(value))
        if isinstance(raw, list):
            assert not any(isinstance(v, (bool, np.bool_, str, complex)) or v is None or v == 10**400 for v in raw)
    assert np.all(np.diff(profile.x) > 0) and profile.z.shape == profile.x.shape
    assert np.all(np.isfinite(np.diff(profile.z) / np.diff(profile.x)))


EVENTS = {  # field specs, base values, and the sign of each field: 1 > 0, 0 any finite, 2 finite and non-zero
    roads.CosineBump: ({"height": W(0.05), "length": W(1.0), "start": W(1.0, 2)},
                       {"height": 0.05, "length": 1.0, "start": 0.0}, {"height": 1, "length": 1, "start": 0}),
    roads.HalfSineBump: ({"height": W(0.05), "length": W(1.0), "start": W(1.0, 2)},
                         {"height": 0.05, "length": 1.0, "start": 0.0}, {"height": 1, "length": 1, "start": 0}),
    roads.SpeedHump: ({"height": W(0.089), "length": W(3.66), "start": W(1.0, 2)},
                      {"height": 0.089, "length": 3.66, "start": 0.0}, {"height": 1, "length": 1, "start": 0}),
    roads.Pothole: ({"depth": W(0.05), "length": W(1.0), "start": W(1.0, 2)},
                    {"depth": 0.05, "length": 1.0, "start": 0.0}, {"depth": 1, "length": 1, "start": 0}),
    roads.Step: ({"height": W(0.05), "start": W(1.0, 2), "ramp_length": W(0.05)},
                 {"height": 0.05, "start": 0.0, "ramp_length": 0.05}, {"height": 2, "start": 0, "ramp_length": 1}),
    roads.Ramp: ({"slope": W(0.05), "start": W(1.0, 2), "length": W(10.0, none=True)},
                 {"slope": 0.05, "start": 0.0, "length": None}, {"slope": 0, "start": 0, "length": 1}),
    roads.Sine: ({"amplitude": W(0.01), "wavelength": W(5.0), "phase": W(1.0)},
                 {"amplitude": 0.01, "wavelength": 5.0, "phase": 0.0}, {"amplitude": 1, "wavelength": 1, "phase": 0}),
    roads.SweptSine: ({"amplitude": W(0.01), "n_start": W(0.1), "n_end": W(1.0), "length": W(50.0)},
                      {"amplitude": 0.01, "n_start": 0.1, "n_end": 1.0, "length": 50.0},
                      {"amplitude": 1, "n_start": 1, "n_end": 1, "length": 1}),
}


@pytest.mark.parametrize("event", list(EVENTS), ids=lambda c: c.__name__)
@fuzz_settings()
@given(seed=SEEDS)
def test_road_events_refuse_bad_input_and_give_finite_roads(event, seed):
    """Asserts that every road event raises only ParameterError naming a changed field and that an accepted event
    holds finite floats of the documented sign and bounds, with finite heights and slopes."""
    spec, base, signs = EVENTS[event]
    kwargs, changed = Draw(seed).change(spec, base)
    note(repr(changed))
    try:
        road = event(**kwargs)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert not any(refused_kind(v, none_ok=name == "length" and event is roads.Ramp)
                   for name, v in changed.items()), changed
    for name, sign in signs.items():
        value = getattr(road, "grade" if name == "slope" else name)
        if value is None:
            continue
        assert type(value) is float and math.isfinite(value)
        assert value > 0 if sign == 1 else (value != 0 if sign == 2 else True)
    x = np.linspace(-5.0, 60.0, 33)
    assert np.all(np.isfinite(road(x))) and np.all(np.isfinite(road.slope(x)))


# --- controllers -------------------------------------------------------------------------------------------------

VEHICLES = [vv.presets.passenger_quarter_car(), vv.presets.one_eighth_car(), vv.presets.jazar_bicycle_car()]
HOOK_SPEC = {
    "gain": lambda d: W(2e3, 2)(d) if d.rng.random() < 0.7 else [W(2e3, 2)(d) for _ in range(d.rng.integers(1, 4))],
    "mode": lambda d: d.pick(["active", "on_off", "continuous", "Active", "", None, 1.0, ["active"]]),
    "vehicle": lambda d: d.pick(VEHICLES + [None, "car", 3.0]),
    "c_min": W(300.0, 2, none=True), "c_max": W(4000.0, 2, none=True), "alpha": W(0.5, 0.5)}
HOOK_BASE = {"gain": 2e3, "mode": "active", "vehicle": None, "c_min": None, "c_max": None, "alpha": 0.5}


class _RestState:
    """A vehicle state at rest with ``nq`` coordinates and ``nc`` corners (the attributes the controllers read)."""

    def __init__(self, nq: int, nc: int):
        self.q, self.qdot, self.road, self.road_rate = np.zeros(nq), np.zeros(nq), np.zeros(nc), np.zeros(nc)
        self.wheel_vel = self.travel_rate = np.zeros(nc)


@fuzz_settings()
@given(seed=SEEDS)
def test_hook_controllers_refuse_bad_input_and_hold_sound_gains(seed):
    """Asserts that Skyhook, Groundhook and Hybrid raise only ParameterError naming a changed argument, and that an
    accepted controller has finite gains >= 0, a valid mode, 0 <= c_min <= c_max when semi-active, and returns
    finite forces for a state at rest."""
    d = Draw(seed)
    kind = d.pick([Skyhook, Groundhook, Hybrid])
    kwargs, changed = d.change(HOOK_SPEC, HOOK_BASE)
    gain_name = {Skyhook: "c_sky", Groundhook: "c_gnd", Hybrid: "gain"}[kind]
    changed = {gain_name if k == "gain" else k: v for k, v in changed.items()}
    note(repr((kind, changed)))
    options = {k: kwargs[k] for k in ("mode", "vehicle", "c_min", "c_max")}
    positional = (kwargs["alpha"], kwargs["gain"]) if kind is Hybrid else (kwargs["gain"],)
    try:
        ctrl = kind(*positional, **options)
    except Exception as error:
        assert_refusal_names_field(error, changed)
        return
    assert ctrl.mode in ("active", "on_off", "continuous")
    gain = np.asarray(ctrl.gain)
    assert gain.dtype == np.float64 and np.all(np.isfinite(gain)) and np.all(gain >= 0)
    if ctrl.semi_active:
        assert np.all(ctrl.c_min >= 0) and np.all(ctrl.c_min <= ctrl.c_max) and np.all(np.isfinite(ctrl.c_max))
    if options["vehicle"] is not None:
        lm = vv.LinearModel(options["vehicle"])
        assert np.all(np.isfinite(ctrl(0.0, _RestState(lm.M.shape[0], len(lm.layout.corners)))))


LQR_KEYS = ["body_accel", "suspension_travel", "tire_deflection", "force", "pitch_accel", "tire_force", "speed",
            "body_disp", 3]


@fuzz_settings()
@given(seed=SEEDS)
def test_lqr_refuses_bad_weights_and_vehicles_and_stabilizes_what_it_accepts(seed):
    """Asserts that LQR raises only ParameterError naming the vehicle or the weights, and that an accepted design
    has finite gains, finite non-negative weights and a stable closed loop."""
    d = Draw(seed)
    vehicle = d.pick(VEHICLES[:2] + ["car", None, 1.0])
    if d.rng.random() < 0.15:
        weights = d.pick([None, [1.0], "abc", 3.0, {}])
    else:
        weights = {d.pick(LQR_KEYS): W(1e3, 6)(d) for _ in range(d.rng.integers(1, 5))}
    note(repr((vehicle, weights)))
    if vehicle in VEHICLES and isinstance(weights, dict) and all(
            k in LQR_KEYS[:6] and not refused_kind(v) and float(np.asarray(v)) >= 0 for k, v in weights.items()):
        if d.rng.random() < 0.95:
            return  # a valid design: the expensive Riccati path (15 ms), sampled on one case in twenty
    try:
        lqr = LQR(vehicle, weights)
    except Exception as error:
        assert_refusal_names_field(error, {"vehicle", "weights"})
        return
    assert np.all(np.isfinite(lqr.gain)) and np.all(lqr.closed_loop_eigenvalues().real < 0)
    assert all(type(w) is float and w >= 0 for w in lqr.term_weights.values())


# --- profile files -----------------------------------------------------------------------------------------------

_HEADER_WORDS = ["distance", "Höhe", "x", "z_left", "height (m)", "m", "[m]", "Entfernung", "km/h", "z-right", "°",
                 "naná", "info", "Infos"]
_DEFECTS = ["none", "none", "mixed", "text_after", "nan", "repeat_x", "columns", "decimal_comma", "empty_field"]


def _format(value: float, style: int) -> str:
    return [repr(value), f"{value:.6e}", f"{value:.4f}", f"{value:+.3f}"][style]


def profile_file(d: Draw):
    """A profile text file (bytes), the rows it must load to, and the 1-based line of its one defect (or None)."""
    sep = d.pick([",", ";", "\t", " "])
    columns = d.pick([2, 3])
    count = int(d.rng.integers(2, 13))
    style = int(d.rng.integers(4))
    x = np.round(np.cumsum(d.rng.uniform(0.01, 100.0, count)) - 1.0, 3)
    z = np.round(d.rng.uniform(-1.0, 1.0, (count, columns - 1)), 3)
    trailing = d.rng.random() < 0.4 and sep != " "
    lines = []
    for _ in range(int(d.rng.integers(0, 4))):  # headers, units rows, comments and blank lines before the data
        kind = d.pick(["header", "comment", "blank"])
        if kind == "header":
            lines.append(sep.join(d.pick(_HEADER_WORDS).replace(sep, "_") for _ in range(columns)))
        elif kind == "comment":
            lines.append("# survey 12, 0.5 m, " + d.pick(["", "x;z", "1,2,3"]))
        else:
            lines.append(d.pick(["", "   "]))
    rows, data_lines = [], []
    for i in range(count):
        texts = [_format(float(v), style) for v in [x[i], *z[i]]]
        rows.append([float(t) for t in texts])
        if i > 0 and d.rng.random() < 0.2:
            lines.append(d.pick(["", "# note", "   "]))
        lines.append(sep.join(texts) + (sep if trailing else "") + d.pick(["", "", "  # c"]))
        data_lines.append(len(lines))
    defect, where = d.pick(_DEFECTS), None
    if defect != "none":
        k = int(d.rng.integers(1, count))
        fields = [_format(float(v), style) for v in [x[k], *z[k]]]
        if defect == "mixed":
            fields[int(d.rng.integers(columns))] = d.pick(["abc", "0.1x", "1_0", "--1", "e5", "0x10", "1.2.3"])
        elif defect == "text_after":
            fields = ["end"] * columns
        elif defect == "nan":
            fields[int(d.rng.integers(columns))] = d.pick(["nan", "inf", "-inf", "1e999", "NaN"])
        elif defect == "repeat_x":
            fields[0] = _format(float(x[k - 1]) - d.pick([0.0, 0.5]), 0)
        elif defect == "columns":
            fields = fields + ["0.5"] if columns == 2 else fields[:2]
        elif defect == "decimal_comma" and sep != ",":
            fields[0] = "1,5"
        elif defect == "empty_field" and sep != " ":
            fields.insert(1, "")
        else:
            fields = None
        if fields is not None:
            lines[data_lines[k] - 1] = sep.join(fields)
            where = data_lines[k]
    ending = d.pick(["\n", "\r\n"])
    text = ending.join(lines) + ending
    encoding = d.pick(["utf-8", "utf-8-sig", "latin-1", "utf-16"])
    return text.encode(encoding), np.array(rows), where


@fuzz_settings()
@given(seed=SEEDS)
def test_load_profile_reads_every_documented_text_form_and_refuses_defects_by_line(seed, tmp_path_factory):
    """Asserts that a generated text profile (headers, units rows, comments, blank lines, BOM, UTF-16, Latin-1,
    separators, trailing separators, inline comments) loads to exactly its numeric rows, none eaten as a header, and
    that a file with one defect raises ParameterError naming the path and the defect's 1-based line."""
    raw, rows, where = profile_file(Draw(seed))
    note(repr(raw))
    path = tmp_path_factory.getbasetemp() / "fuzz_profile.csv"
    path.write_bytes(raw)
    try:
        profile = roads.load_profile(path)
    except Exception as error:
        assert isinstance(error, ParameterError), f"{type(error).__name__}: {error}"
        assert str(path) in str(error)
        assert where is not None, f"a well-formed file was refused: {error}"
        assert re.search(rf"line {where}\b", str(error)), f"expected line {where}: {error}"
        return
    assert where is None, f"the defect on line {where} was accepted"
    loaded = np.column_stack([profile.x, profile.z] + ([profile.z_right] if profile.n_tracks == 2 else []))
    np.testing.assert_array_equal(loaded, rows)


@fuzz_settings()
@given(seed=SEEDS)
def test_load_profile_refuses_junk_files_naming_the_path(seed, tmp_path_factory):
    """Asserts that arbitrary bytes (with or without a NumPy, zip or BOM prefix) under any supported extension
    either load as a sound profile or raise ParameterError naming the path (never a raw numpy, zip or decoding
    error)."""
    d = Draw(seed)
    payload = d.pick([b"", b"\x93NUMPY", b"PK\x03\x04", b"\xef\xbb\xbf", b"\xff\xfe", b"0,0\n1,"]) + bytes(
        d.rng.integers(0, 256, int(d.rng.integers(0, 64)), dtype=np.uint8))
    path = tmp_path_factory.getbasetemp() / f"junk{d.pick(['.npy', '.npz', '.csv', '.txt'])}"
    path.write_bytes(payload)
    note(repr(payload))
    try:
        profile = roads.load_profile(path)
    except Exception as error:
        assert isinstance(error, ParameterError), f"{type(error).__name__}: {error}"
        assert str(path) in str(error)
        return
    assert np.all(np.isfinite(profile.z)) and np.all(np.diff(profile.x) > 0)


@fuzz_settings()
@given(seed=SEEDS)
def test_load_profile_reads_numpy_files_or_refuses_them_naming_the_path(seed, tmp_path_factory):
    """Asserts that .npy and .npz files of any shape and dtype load only when they hold 2 or 3 numeric columns (or
    the documented keys and fields) of at least 2 increasing rows, and otherwise raise ParameterError naming the
    path."""
    d = Draw(seed)
    columns, rows = d.pick([1, 2, 3, 4]), int(d.rng.integers(0, 7))
    dtype = d.pick([float, np.float32, int, bool, complex, object, "U3"])
    layout = d.pick(["plain", "npz_keys", "npz_single", "npz_typo", "structured"])
    note(repr((columns, rows, dtype, layout)))
    base = np.column_stack([np.arange(rows, dtype=float)] + [np.full(rows, 0.1 * k) for k in range(1, columns)])
    data = base.astype(dtype)
    folder = tmp_path_factory.getbasetemp()
    names = ["x", "z", "z_right", "extra"][:columns]
    if layout == "plain":
        path = folder / "arr.npy"
        np.save(path, data if columns > 1 else data[:, 0], allow_pickle=True)
    elif layout == "structured":
        path = folder / "struct.npy"
        record = np.zeros(rows, dtype=[(n, float) for n in names])
        for j, n in enumerate(names):
            record[n] = base[:, j]
        np.save(path, record)
    else:
        path = folder / f"{layout}.npz"
        if layout == "npz_single":
            np.savez(path, data)
        else:
            keys = names if layout == "npz_keys" else ["x", "height", "zright", "extra"][:columns]
            np.savez(path, allow_pickle=True, **{k: data[:, j] for j, k in enumerate(keys)})
    numeric = np.dtype(dtype).kind in "iuf" or layout == "structured"
    expect = numeric and rows >= 2 and columns in (2, 3) and layout != "npz_typo"
    try:
        profile = roads.load_profile(path)
    except Exception as error:
        assert isinstance(error, ParameterError), f"{type(error).__name__}: {error}"
        assert str(path) in str(error)
        assert not expect, f"refused a valid file: {error}"
        return
    assert expect, f"accepted {layout} {columns} columns {rows} rows of {dtype}"
    assert profile.n_tracks == columns - 1 and profile.x.size == rows


# --- the analytic twin over accepted extremes --------------------------------------------------------------------


@fuzz_settings(200)
@given(seed=SEEDS)
def test_twin_of_any_accepted_quarter_car_is_finite_and_matches_closed_forms(seed):
    """Asserts that for every accepted quarter car over wide ranges (damping ratios 1e-6 to 40) the twin's statics
    and frequencies match the closed forms to 1e-6, its eigenvalues and FRF are finite, and its RMS on an ISO road is
    finite, by the spectral integral and by the Lyapunov equation where that is well conditioned, the two agreeing to
    1e-4 (a lightly damped resonance is resolved)."""
    d = Draw(seed)
    ms, mu = 375.0 * 10 ** d.rng.uniform(-3, 3), 45.0 * 10 ** d.rng.uniform(-3, 3)
    ks, kt = 20e3 * 10 ** d.rng.uniform(-4, 4), 200e3 * 10 ** d.rng.uniform(-4, 4)
    zeta = 10 ** d.rng.uniform(-6, 1.6)
    note(repr((ms, mu, ks, kt, zeta)))
    try:
        car = vv.QuarterCar(ms=ms, mu=mu, ks=ks, cs=2 * zeta * math.sqrt(ks * ms * mu / (ms + mu)), kt=kt)
    except ParameterError:
        return
    lm = assert_twin_sound(car)
    static, freqs = quarter_car_exact(car.ms, car.mu, car.ks, car.kt)
    np.testing.assert_allclose(lm.static_state(), static, rtol=1e-6)
    np.testing.assert_allclose(lm.natural_frequencies(), freqs, rtol=1e-6)
    road = vv.RoadPSD.iso8608("C")
    try:
        spectral = lm.rms(road, 20.0, method="spectral")
    except ParameterError as error:
        assert "unbounded" in str(error)
        return
    assert all(math.isfinite(v) and v >= 0 for v in spectral.values())
    try:
        lyapunov = lm.rms(road, 20.0, method="lyapunov")
    except ParameterError as error:
        assert "ill-conditioned" in str(error)
        return
    for name in spectral:
        assert spectral[name] == pytest.approx(lyapunov[name], rel=1e-4)


def test_reference_response_of_extreme_but_accepted_car_is_finite():
    """Asserts that the reference ODE solution of an accepted heavy, stiff, heavily damped quarter car over a short
    bump is finite and starts at the closed-form static equilibrium."""
    car = vv.QuarterCar(ms=5e5, mu=5e3, ks=5e8, cs=2e7, kt=5e9)
    ref = reference_response(car, roads.CosineBump(0.01, 1.0, start=0.5), 10.0, np.linspace(0.0, 0.3, 31))
    assert np.all(np.isfinite(ref.q)) and np.all(np.isfinite(ref.qdd))
    static, _ = quarter_car_exact(car.ms, car.mu, car.ks, car.kt)
    np.testing.assert_allclose(ref.q[0], static, rtol=1e-9)
