"""Vehicle parameter objects: one frozen dataclass per model, validated on construction.

Every model (the MJCF model, the analytic twin, the simulator) is built from one of these objects, so they are the
single source of truth for the physics. All quantities are SI.

Sign convention (used everywhere in vv_mujoco)
---------------------------------------------
* z is up; displacements are measured from static equilibrium unless stated otherwise.
* x points forward, y to the left. Pitch ``theta`` is a rotation about +y (nose down positive), roll ``phi`` a rotation
  about +x (left side up positive). A body point at (x, y) moves by ``z - x theta + y phi``.
* Suspension travel (deflection) is positive in extension: ``z_body_corner - z_wheel``.
* Tire deflection is positive in compression: ``z_road - z_wheel``; tire force is positive when it pushes the wheel up
  and is never negative (the tire is unilateral).
* The active suspension force is positive when it pushes the body up and the wheel down (Jazar & Marzbani 2024,
  eqs. 3.15-3.16).

Validation
----------
Every field follows the scalar rule of :mod:`vv_mujoco._checks` (Python or numpy ints and floats; bools, strings,
None and containers are refused) and its own range; every vehicle is then checked as a whole against the bounds of
:mod:`vv_mujoco.bounds` (here, and on its assembled twin in :mod:`vv_mujoco.twin_bounds`). A refusal is a
:class:`~vv_mujoco.ParameterError` naming the fields, the allowed range and the unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ._checks import ParameterError, bounded, nonnegative, positive
from .bounds import (DAMPING_SPEED, LENGTH_RANGE, MASS_RANGE, MAX_DAMPING_RATIO, MAX_STATIC_DEFLECTION,
                     RATIO_LIMIT)
from .elements import BumpStops, Damper, MRDamper, SemiActiveDamper

__all__ = [
    "Corner",
    "OneEighthCar",
    "QuarterCar",
    "BicycleCar",
    "HalfCar",
    "FullCar",
    "Layout",
    "CornerLayout",
    "RollBar",
    "GRAVITY",
    "element",
    "split_element",
    "BumpStops",
    "Damper",
    "SemiActiveDamper",
    "MRDamper",
]

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2] used by every model."""


def element(base: str, corner: str) -> str:
    """The name of a per-corner quantity or model element: ``element("tire", "fl") == "tire_fl"``.

    A vehicle with one corner (the 1/8 and quarter cars) names its corner ``""``, which takes no suffix:
    ``element("tire", "") == "tire"``. Every per-corner name in vv_mujoco is built by this function: linear-model
    outputs (``suspension_travel_fl``), static loads (``tire_fl``), MJCF elements (``susp_fl``), metric keys.
    """
    return f"{base}_{corner}" if corner else base


def split_element(name: str, corners) -> tuple[str, str]:
    """The inverse of :func:`element`: ``(base, corner)`` when ``name`` ends in ``_<corner>`` for one of the corner
    names ``corners``, else ``(name, "")``; ``split_element("tire_force_fl", ("fl", "fr")) == ("tire_force", "fl")``.
    """
    for corner in corners:
        if corner and name.endswith("_" + corner):
            return name[: -len(corner) - 1], corner
    return name, ""


def _check_fields(obj, rules: dict) -> None:
    """Validate and normalize the dataclass fields of ``obj`` with ``rules = {name: (check, unit)}``."""
    for name, (check, unit) in rules.items():
        object.__setattr__(obj, name, check(name, getattr(obj, name), unit))


# --- whole-vehicle bounds (the reasons are in vv_mujoco.bounds) ------------------------------------------------------

_RATIO_RANGE = f"[{1 / RATIO_LIMIT:g}, {RATIO_LIMIT:g}]"


def _mass(name: str, value, unit: str = "kg") -> float:
    """A mass [kg]: a finite number > 0 within :data:`~vv_mujoco.bounds.MASS_RANGE`."""
    low, high = MASS_RANGE
    return bounded(name, value, unit, high, low=low, what="a mass", source="1 g to 1000 t, vv_mujoco.bounds.MASS_RANGE")


def _length(name: str, value, unit: str = "m") -> float:
    """A CG distance [m]: a finite number > 0 within :data:`~vv_mujoco.bounds.LENGTH_RANGE`."""
    low, high = LENGTH_RANGE
    return bounded(name, value, unit, high, low=low, what="a distance", source="vv_mujoco.bounds.LENGTH_RANGE")


def _ratio(label: str, value: float, detail: str, *, upper_only: bool = False) -> None:
    """Raise unless the like-quantity ratio ``value`` lies in [1/RATIO_LIMIT, RATIO_LIMIT] (``upper_only``: is at
    most RATIO_LIMIT)."""
    if not (0.0 if upper_only else 1.0 / RATIO_LIMIT) <= value <= RATIO_LIMIT:
        rule = f"<= {RATIO_LIMIT:g}" if upper_only else f"in {_RATIO_RANGE}"
        raise ParameterError(f"{label} must be {rule} (dimensionless, vv_mujoco.bounds.RATIO_LIMIT), "
                             f"got {value:.3g}: {detail}")


def _deflection(label: str, value: float, detail: str) -> None:
    """Raise unless a static deflection [m] lies in (0, MAX_STATIC_DEFLECTION]."""
    if not 0.0 < value <= MAX_STATIC_DEFLECTION:
        lowest = math.sqrt(GRAVITY / MAX_STATIC_DEFLECTION) / (2 * math.pi)
        raise ParameterError(f"{label} must be in (0, {MAX_STATIC_DEFLECTION:g}] m (vv_mujoco.bounds."
                             f"MAX_STATIC_DEFLECTION: an element frequency of at least {lowest:.2f} Hz), "
                             f"got {value:.3g} m: {detail}")


def _damping_ratio(label: str, c: float, k: float, m: float, detail: str) -> None:
    """Raise unless the damping ratio ``c / (2 sqrt(k m))`` is at most MAX_DAMPING_RATIO."""
    zeta = c / (2.0 * math.sqrt(k * m))
    if not zeta <= MAX_DAMPING_RATIO:
        raise ParameterError(f"{label} must be <= {MAX_DAMPING_RATIO:g} (dimensionless, vv_mujoco.bounds."
                             f"MAX_DAMPING_RATIO), got {zeta:.3g}: {detail}")


def _check_corner_load(prefix: str, corner: "Corner", share: float, how: str) -> None:
    """The bounds of one corner against the sprung mass ``share`` [kg] it carries at rest (``how`` says from which
    fields): mass ratio, static deflections of the spring and the tire, damping ratios of every damping element,
    and the cubic stiffnesses at the static sag."""
    c, p = corner, prefix
    carried = f"the sprung mass {how} = {share:.6g} kg the corner carries"
    _ratio(f"{p}mu / {how}", c.mu / share, f"{p}mu = {c.mu:.6g} kg against {carried}")
    sag = share * GRAVITY / c.ks
    _deflection(f"the static spring deflection {how} g / {p}ks", sag,
                f"{p}ks = {c.ks:.6g} N/m under {carried}")
    _deflection(f"the static tire deflection ({how} + {p}mu) g / {p}kt", (share + c.mu) * GRAVITY / c.kt,
                f"{p}kt = {c.kt:.6g} N/m under {share + c.mu:.6g} kg")
    reduced = share * c.mu / (share + c.mu)
    oscillator = f"of the suspension: spring {p}ks = {c.ks:.6g} N/m, body and wheel {reduced:.6g} kg reduced"
    slopes = [(f"{p}cs", c.cs)]
    if c.damper is not None:
        d = c.damper
        slopes.append((f"{p}damper's steepest slope (2 max(r, 1 - r) max(1, knee_ratio) {p}cs)",
                       2.0 * max(d.rebound_share, 1.0 - d.rebound_share) * max(1.0, d.knee_ratio) * c.cs))
        slopes.append((f"{p}damper.quadratic x {DAMPING_SPEED:g} m/s", d.quadratic * DAMPING_SPEED))
        slopes.append((f"{p}damper's friction slope friction / friction_speed", d.friction_slope))
    if isinstance(c.semi_active, MRDamper):
        slopes.append((f"{p}semi_active.preyield", c.semi_active.preyield))
    elif c.semi_active is not None:
        slopes.append((f"{p}cs + semi_active.gamma i_max", c.cs + c.semi_active.gamma * c.semi_active.i_max))
    for name, slope in slopes:
        _damping_ratio(f"the damping ratio of {name}", slope, c.ks, reduced, f"{name} = {slope:.6g} N s/m, "
                       f"{oscillator}")
    cubics = [(f"{p}ks3", c.ks3)] + ([(f"{p}stops.k3", c.stops.k3)] if c.stops is not None else [])
    for name, k3 in cubics:
        _ratio(f"the cubic over the linear spring force at the static sag, {name} sag^2 / {p}ks",
               k3 * sag**2 / c.ks, f"{name} = {k3:.6g} N/m^3, sag = {sag:.6g} m, {p}ks = {c.ks:.6g} N/m",
               upper_only=True)


def _check_twin(vehicle) -> None:
    """The whole-vehicle bounds that need the assembled twin: natural frequencies and their spread, the spread of
    the damped eigenvalues, the exact static loads and the bump-stop limits (run by LinearModel itself)."""
    from .linear import LinearModel  # the twin imports this module

    LinearModel(vehicle)


@dataclass(frozen=True)
class CornerLayout:
    """One suspension corner in the generic layout shared by the MJCF builder and the analytic twin.

    ``mu``, ``ks`` and ``cs`` are None for the 1/8 car, whose only element (``kt``, ``ct``) joins the body to the road.
    The nonlinear elements (see :class:`Corner`) are None or 0 when absent.
    """

    name: str
    x: float
    y: float
    mu: float | None
    ks: float | None
    cs: float | None
    kt: float
    ct: float
    ks3: float = 0.0
    stops: BumpStops | None = None
    damper: Damper | None = None
    semi_active: SemiActiveDamper | MRDamper | None = None

    @property
    def has_wheel(self) -> bool:
        """Whether the corner has an unsprung mass between the suspension and the tire."""
        return self.mu is not None

    @property
    def track(self) -> int:
        """The road track the corner runs on: 1 (right) for a corner right of the centre line (``y < 0``), else 0
        (left, and the centre corners of the 1/8, quarter and bicycle cars)."""
        return 1 if self.y < 0 else 0


@dataclass(frozen=True)
class RollBar:
    """An anti-roll bar joining the corners ``left`` and ``right`` with torsional stiffness ``k_roll`` [N m/rad]."""

    left: str
    right: str
    k_roll: float


@dataclass(frozen=True)
class Layout:
    """The generic description of a vehicle: body degrees of freedom, inertia, corners and anti-roll bars.

    ``dofs`` is a tuple drawn from ("heave", "pitch", "roll"); ``inertia`` maps each dof to its mass [kg] or moment of
    inertia [kg m^2] about the CG.
    """

    dofs: tuple[str, ...]
    inertia: dict
    corners: tuple[CornerLayout, ...]
    bars: tuple[RollBar, ...] = ()

    @property
    def corner_names(self) -> tuple[str, ...]:
        """The corner names, in layout order (``("",)`` for one corner)."""
        return tuple(c.name for c in self.corners)

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Names of the generalized coordinates ``q`` of the twin and the simulator, in order: the body dofs, then
        ``wheel_<corner>`` for every corner with a wheel (heave [m], pitch and roll [rad], wheel heights [m])."""
        return tuple(self.dofs) + tuple(element("wheel", c.name) for c in self.corners if c.has_wheel)

    @property
    def setbacks(self) -> tuple[float, ...]:
        """Distance of every corner behind the front corners, ``x_front - x`` [m], in layout order: a corner meets
        the road the front corners saw once the car has moved on by its setback."""
        front = max(c.x for c in self.corners)
        return tuple(front - c.x for c in self.corners)

    @property
    def tracks(self) -> tuple[int, ...]:
        """The road track of every corner (:attr:`CornerLayout.track`), in layout order."""
        return tuple(c.track for c in self.corners)

    @property
    def mass(self) -> float:
        """Sprung mass [kg]."""
        return self.inertia["heave"]

    @property
    def total_mass(self) -> float:
        """Sprung plus unsprung mass [kg]."""
        return self.mass + sum(c.mu for c in self.corners if c.has_wheel)


@dataclass(frozen=True)
class Corner:
    """One suspension corner: unsprung mass, suspension spring and damper, and tire.

    Parameters
    ----------
    mu : float
        Unsprung (wheel) mass [kg], > 0.
    ks : float
        Suspension spring stiffness [N/m], > 0.
    cs : float
        Suspension damping coefficient [N s/m], >= 0.
    kt : float
        Tire vertical stiffness [N/m], > 0.
    ct : float
        Tire damping coefficient [N s/m], >= 0 (default 0; "damping of tires is much smaller than cs and can be
        ignored", Jazar & Marzbani 2024, p. 43).
    ks3 : float
        Progressive spring: cubic stiffness about static equilibrium [N/m^3], >= 0 (default 0); the spring force
        along the suspension is ``-ks x - ks3 x^3`` at travel ``x`` from equilibrium.
    stops : BumpStops, optional
        Compression and rebound bump stops (default none).
    damper : Damper, optional
        A nonlinear damper law about the mean coefficient ``cs`` (asymmetric, digressive, quadratic; default linear).
    semi_active : SemiActiveDamper or MRDamper, optional
        A commanded semi-active damper (default none): EH, adding ``gamma I`` to ``cs``, or MR, adding a yield force
        ``F_y(I)``.
    """

    mu: float
    ks: float
    cs: float
    kt: float
    ct: float = 0.0
    ks3: float = 0.0
    stops: BumpStops | None = None
    damper: Damper | None = None
    semi_active: SemiActiveDamper | MRDamper | None = None

    def __post_init__(self):
        _check_fields(self, {"mu": (_mass, "kg"), "ks": (positive, "N/m"), "cs": (nonnegative, "N s/m"),
                             "kt": (positive, "N/m"), "ct": (nonnegative, "N s/m"), "ks3": (nonnegative, "N/m^3")})
        for name, kinds in (("stops", (BumpStops,)), ("damper", (Damper,)),
                            ("semi_active", (SemiActiveDamper, MRDamper))):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kinds):
                allowed = " or ".join(f"vv_mujoco.{k.__name__}" for k in kinds)
                raise ParameterError(f"{name} must be a {allowed} or None, got {type(value).__name__}")
        if self.stops is not None:
            self.stops.check(self.ks)  # the rebound limit against the static sag: LinearModel, which has the loads
        _ratio("kt / ks", self.kt / self.ks, f"the tire stiffness kt = {self.kt:.6g} N/m against the spring "
               f"ks = {self.ks:.6g} N/m")
        _damping_ratio("the tire damping ratio ct / (2 sqrt(kt mu))", self.ct, self.kt, self.mu,
                       f"ct = {self.ct:.6g} N s/m, kt = {self.kt:.6g} N/m, mu = {self.mu:.6g} kg")

    def scaled(self, factor: float) -> "Corner":
        """Return this corner with every mass, stiffness and damping multiplied by ``factor`` (> 0).

        Summing two identical corners is ``corner.scaled(2)``, as used to reduce a symmetric full car to a bicycle or
        half car. Nonlinear elements scale their forces the same way.
        """
        factor = positive("factor", factor)
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        for name in ("mu", "ks", "cs", "kt", "ct", "ks3"):
            values[name] *= factor
        for name in ("stops", "damper", "semi_active"):
            values[name] = values[name] and values[name].scaled(factor)
        return Corner(**values)

    def _layout(self, name: str, x: float, y: float) -> CornerLayout:
        return CornerLayout(name, x, y, self.mu, self.ks, self.cs, self.kt, self.ct, self.ks3, self.stops,
                            self.damper, self.semi_active)


@dataclass(frozen=True)
class OneEighthCar:
    """The 1/8 car: a mass on a spring and damper whose base follows the road (1 DOF, base excited).

    Jazar & Marzbani (2024), ch. 8: ``m x'' + c (x' - y') + k (x - y) = 0``. The spring-damper pushes on the mass
    from the road and cannot pull (the mass may leave the road when its acceleration falls below -g).

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    k : float
        Spring stiffness [N/m], > 0.
    c : float
        Damping coefficient [N s/m], >= 0.
    """

    m: float
    k: float
    c: float

    def __post_init__(self):
        _check_fields(self, {"m": (_mass, "kg"), "k": (positive, "N/m"), "c": (nonnegative, "N s/m")})
        _deflection("the static deflection m g / k", self.m * GRAVITY / self.k,
                    f"k = {self.k:.6g} N/m under m = {self.m:.6g} kg")
        _damping_ratio("the damping ratio c / (2 sqrt(k m))", self.c, self.k, self.m,
                       f"c = {self.c:.6g} N s/m, k = {self.k:.6g} N/m, m = {self.m:.6g} kg")
        _check_twin(self)

    def layout(self) -> Layout:
        """The generic layout of this vehicle."""
        corner = CornerLayout("", 0.0, 0.0, None, None, None, self.k, self.c)
        return Layout(("heave",), {"heave": self.m}, (corner,))


@dataclass(frozen=True)
class QuarterCar:
    """The quarter car: sprung mass on a suspension over a wheel on a tire (2 DOF).

    Jazar & Marzbani (2024), eq. 5.14 and eqs. 3.15-3.16.

    Parameters
    ----------
    ms : float
        Sprung mass [kg], > 0.
    mu : float
        Unsprung mass [kg], > 0.
    ks : float
        Suspension stiffness [N/m], > 0.
    cs : float
        Suspension damping [N s/m], >= 0.
    kt : float
        Tire stiffness [N/m], > 0.
    ct : float
        Tire damping [N s/m], >= 0 (default 0).
    ks3, stops, damper, semi_active :
        Nonlinear suspension elements, as for :class:`Corner` (defaults: none, the linear quarter car).
    """

    ms: float
    mu: float
    ks: float
    cs: float
    kt: float
    ct: float = 0.0
    ks3: float = 0.0
    stops: BumpStops | None = None
    damper: Damper | None = None
    semi_active: SemiActiveDamper | MRDamper | None = None

    def __post_init__(self):
        object.__setattr__(self, "ms", _mass("ms", self.ms))
        corner = Corner(**{f.name: getattr(self, f.name) for f in fields(Corner)})
        for f in fields(corner):
            object.__setattr__(self, f.name, getattr(corner, f.name))
        _check_corner_load("", corner, self.ms, "ms")
        _check_twin(self)

    @property
    def corner(self) -> Corner:
        """The suspension corner of this quarter car."""
        return Corner(**{f.name: getattr(self, f.name) for f in fields(Corner)})

    def layout(self) -> Layout:
        """The generic layout of this vehicle."""
        return Layout(("heave",), {"heave": self.ms}, (self.corner._layout("", 0.0, 0.0),))


def _check_corners(obj, names) -> None:
    for name in names:
        if not isinstance(getattr(obj, name), Corner):
            raise ParameterError(f"{name} must be a vv_mujoco.Corner, got {type(getattr(obj, name)).__name__}")


def _check_axles(obj, near: str, far: str, inertia: str) -> None:
    """The distances ``near`` and ``far`` of the CG from two axles (or tracks) against each other, and the dynamic
    index ``inertia / (m near far)`` (the squared radius of gyration over the product of the distances)."""
    a, b, i = getattr(obj, near), getattr(obj, far), getattr(obj, inertia)
    _ratio(f"{near} / {far}", a / b, f"{near} = {a:.6g} m, {far} = {b:.6g} m")
    _ratio(f"the dynamic index {inertia} / (m {near} {far})", i / (obj.m * a * b),
           f"{inertia} = {i:.6g} kg m^2, m = {obj.m:.6g} kg, {near} = {a:.6g} m, {far} = {b:.6g} m")


def _check_bar(obj, name: str, left: "Corner", right: "Corner", track: float, corners: str) -> None:
    """An anti-roll bar's stiffness on the travel difference, ``k_roll / track^2`` [N/m], against the softer of the
    two springs it couples."""
    k_roll = getattr(obj, name)
    if k_roll > 0.0:
        spring = min(left.ks, right.ks)
        _ratio(f"{name} / (track^2 min(ks)) (the bar against the springs it couples)", k_roll / track**2 / spring,
               f"{name} = {k_roll:.6g} N m/rad, track = {track:.6g} m, the softer spring of {corners} "
               f"{spring:.6g} N/m", upper_only=True)


@dataclass(frozen=True)
class BicycleCar:
    """The bicycle car: body bounce and pitch on a front and a rear corner (4 DOF).

    Jazar & Marzbani (2024), ch. 10. The rear wheel sees the front wheel's road after ``(a1 + a2) / v``.

    Parameters
    ----------
    m : float
        Sprung mass [kg], > 0.
    Iy : float
        Pitch moment of inertia about the CG [kg m^2], > 0.
    a1 : float
        Distance from the CG to the front axle [m], > 0 (the CG lies between the axles).
    a2 : float
        Distance from the CG to the rear axle [m], > 0.
    front, rear : Corner
        The front and rear suspension corners (axle sums, i.e. both wheels of an axle in one corner).
    """

    m: float
    Iy: float
    a1: float
    a2: float
    front: Corner
    rear: Corner

    def __post_init__(self):
        _check_fields(self, {"m": (_mass, "kg"), "Iy": (positive, "kg m^2"), "a1": (_length, "m"),
                             "a2": (_length, "m")})
        _check_corners(self, ("front", "rear"))
        _check_axles(self, "a1", "a2", "Iy")
        length = self.a1 + self.a2
        _check_corner_load("front.", self.front, self.m * self.a2 / length, "m a2 / (a1 + a2)")
        _check_corner_load("rear.", self.rear, self.m * self.a1 / length, "m a1 / (a1 + a2)")
        _check_twin(self)

    def layout(self) -> Layout:
        """The generic layout of this vehicle."""
        corners = (self.front._layout("front", self.a1, 0.0), self.rear._layout("rear", -self.a2, 0.0))
        return Layout(("heave", "pitch"), {"heave": self.m, "pitch": self.Iy}, corners)


@dataclass(frozen=True)
class HalfCar:
    """The half car: body bounce and roll on a left and a right corner, with an anti-roll bar (4 DOF).

    Jazar & Marzbani (2024), ch. 11. The bar resists the difference of the two suspension travels with the moment
    ``k_roll (delta_left - delta_right) / (b1 + b2)`` on a twist angle ``(delta_left - delta_right) / (b1 + b2)``.

    Parameters
    ----------
    m : float
        Sprung mass [kg], > 0.
    Ix : float
        Roll moment of inertia about the CG [kg m^2], > 0.
    b1 : float
        Lateral distance from the CG to the left wheel track [m], > 0.
    b2 : float
        Lateral distance from the CG to the right wheel track [m], > 0.
    left, right : Corner
        The left and right suspension corners.
    k_roll : float
        Anti-roll bar torsional stiffness [N m/rad], >= 0 (default 0: no bar).
    """

    m: float
    Ix: float
    b1: float
    b2: float
    left: Corner
    right: Corner
    k_roll: float = 0.0

    def __post_init__(self):
        _check_fields(self, {"m": (_mass, "kg"), "Ix": (positive, "kg m^2"), "b1": (_length, "m"),
                             "b2": (_length, "m"), "k_roll": (nonnegative, "N m/rad")})
        _check_corners(self, ("left", "right"))
        _check_axles(self, "b1", "b2", "Ix")
        track = self.b1 + self.b2
        _check_corner_load("left.", self.left, self.m * self.b2 / track, "m b2 / (b1 + b2)")
        _check_corner_load("right.", self.right, self.m * self.b1 / track, "m b1 / (b1 + b2)")
        _check_bar(self, "k_roll", self.left, self.right, track, "left and right")
        _check_twin(self)

    def layout(self) -> Layout:
        """The generic layout of this vehicle."""
        corners = (self.left._layout("left", 0.0, self.b1), self.right._layout("right", 0.0, -self.b2))
        bars = (RollBar("left", "right", self.k_roll),) if self.k_roll > 0 else ()
        return Layout(("heave", "roll"), {"heave": self.m, "roll": self.Ix}, corners, bars)


@dataclass(frozen=True)
class FullCar:
    """The full car: body bounce, pitch and roll on four corners, with front and rear anti-roll bars (7 DOF).

    Jazar & Marzbani (2024), ch. 12 and eqs. 3.7-3.12.

    Parameters
    ----------
    m : float
        Sprung mass [kg], > 0.
    Ix : float
        Roll moment of inertia about the CG [kg m^2], > 0.
    Iy : float
        Pitch moment of inertia about the CG [kg m^2], > 0.
    a1, a2 : float
        Distances from the CG to the front and rear axles [m], > 0.
    b1, b2 : float
        Distances from the CG to the left and right wheel tracks [m], > 0.
    front_left, front_right, rear_left, rear_right : Corner
        The four suspension corners.
    k_roll_front, k_roll_rear : float
        Front and rear anti-roll bar torsional stiffness [N m/rad], >= 0 (default 0: no bar).
    """

    m: float
    Ix: float
    Iy: float
    a1: float
    a2: float
    b1: float
    b2: float
    front_left: Corner
    front_right: Corner
    rear_left: Corner
    rear_right: Corner
    k_roll_front: float = 0.0
    k_roll_rear: float = 0.0

    def __post_init__(self):
        _check_fields(self, {"m": (_mass, "kg"), "Ix": (positive, "kg m^2"), "Iy": (positive, "kg m^2"),
                             "a1": (_length, "m"), "a2": (_length, "m"), "b1": (_length, "m"),
                             "b2": (_length, "m"), "k_roll_front": (nonnegative, "N m/rad"),
                             "k_roll_rear": (nonnegative, "N m/rad")})
        _check_corners(self, ("front_left", "front_right", "rear_left", "rear_right"))
        _check_axles(self, "a1", "a2", "Iy")
        _check_axles(self, "b1", "b2", "Ix")
        length, track = self.a1 + self.a2, self.b1 + self.b2
        for name, axle, side in (("front_left", "a2", "b2"), ("front_right", "a2", "b1"), ("rear_left", "a1", "b2"),
                                 ("rear_right", "a1", "b1")):
            share = self.m * getattr(self, axle) / length * getattr(self, side) / track
            _check_corner_load(f"{name}.", getattr(self, name), share, f"m {axle} {side} / ((a1 + a2)(b1 + b2))")
        _check_bar(self, "k_roll_front", self.front_left, self.front_right, track, "front_left and front_right")
        _check_bar(self, "k_roll_rear", self.rear_left, self.rear_right, track, "rear_left and rear_right")
        _check_twin(self)

    def layout(self) -> Layout:
        """The generic layout of this vehicle."""
        corners = (self.front_left._layout("fl", self.a1, self.b1), self.front_right._layout("fr", self.a1, -self.b2),
                   self.rear_left._layout("rl", -self.a2, self.b1), self.rear_right._layout("rr", -self.a2, -self.b2))
        bars = tuple(RollBar(left, right, k) for left, right, k in
                     (("fl", "fr", self.k_roll_front), ("rl", "rr", self.k_roll_rear)) if k > 0)
        return Layout(("heave", "pitch", "roll"), {"heave": self.m, "pitch": self.Iy, "roll": self.Ix}, corners, bars)
