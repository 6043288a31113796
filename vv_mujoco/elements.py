"""Nonlinear suspension elements: bump stops, a nonlinear damper law with friction, and semi-active (EH, MR)
dampers.

Each element is a frozen dataclass attached to a :class:`~vv_mujoco.params.Corner` (or a
:class:`~vv_mujoco.params.QuarterCar`); the defaults (None) keep the linear model. The analytic twin
(:class:`~vv_mujoco.linear.LinearModel`) is the linearization about static equilibrium, which these elements leave
unchanged: stops are off at rest, and the damper law's mean low-speed coefficient is the corner's ``cs``.

Travel ``x`` is the suspension travel from static equilibrium, positive in extension (rebound); the element forces
below act along the suspension, positive when they push the body up and the wheel down.

Friction and the MR damper's yield force are Coulomb forces regularized as a *bi-viscous* law (the idealized ER/MR
damper model of Wereley, Pang & Kamath 1998): the force grows with slope ``c_pre`` (the pre-yield damping) up to
the yield force and stays there,

.. math::  F_y(v) = -\\mathrm{clip}(c_{pre} v,\\; -F_0,\\; F_0),

so it is continuous and an ODE solver and MuJoCo integrate the same law. As ``c_pre -> inf`` it becomes
``-F_0 sign(v)``; the friction and yield forces are not part of the linear twin (their linearization would be the
artificial slope ``c_pre``).

Which laws run natively in MuJoCo (so batched ``mujoco.rollout`` runs keep them), see :mod:`vv_mujoco.mjcf`:
stops are dead-band tendon springs with polynomial stiffness, the damper law and friction are force-clamped affine
actuators, the quadratic term is tendon polynomial damping, and the EH damper's command drives an actuator whose
gain is proportional to the travel rate. The MR damper's yield force is a force-clamped actuator too, native at a
fixed current (the open-loop and batched runs, at ``I = 0``); a commanded current changes its force range, a model
parameter, which :meth:`vv_mujoco.Simulator.run` sets at every step of its Python loop (``mujoco.rollout`` has no
per-step model parameters). The power law ``c |v|^s sgn(v)`` is native for s = 0 (friction), 1 (linear) and 2
(quadratic), and not for other exponents.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import ParameterError, array, in_range, integer, nonnegative, number, positive
from .bounds import MAX_STATIC_DEFLECTION, RATIO_LIMIT

__all__ = ["BumpStops", "Damper", "SemiActiveDamper", "MRDamper", "STIFF_SLOPE", "damper_force", "stick_slip_law",
           "stiff_laws", "yield_force", "hysteresis_loop", "loop_energy"]


@dataclass(frozen=True)
class BumpStops:
    """Compression and rebound stops at the ends of the suspension travel (Jazar & Marzbani 2024, eq. 3.3).

    Beyond a limit the force-deflection slope is ``k`` instead of ``ks`` (force continuous at the limit), plus an
    optional progressive cubic term:

    .. math::  F_{stop}(x) = -(k - k_s)(x - d) - k_3 (x - d)^3 \\quad \\text{beyond the limit } d,

    with ``d = -compression`` on the compression side (x < d) and ``d = rebound`` on the rebound side (x > d).

    Parameters
    ----------
    compression : float
        Travel from static equilibrium to the compression stop [m], > 0.
    rebound : float
        Travel from static equilibrium to the rebound stop [m], > 0, at most the static spring compression (a rebound
        limit beyond the spring's free length lies inside the static sag).
    k : float
        Slope beyond the compression limit [N/m] (the book's ``k_r``), >= the corner's ``ks``.
    k_rebound : float, optional
        Slope beyond the rebound limit [N/m], >= ``ks`` (default ``k``).
    k3 : float
        Progressive cubic coefficient beyond either limit [N/m^3], >= 0 (default 0).
    """

    compression: float
    rebound: float
    k: float
    k_rebound: float | None = None
    k3: float = 0.0

    def __post_init__(self):
        for name, check, unit in (("compression", positive, "m"), ("rebound", positive, "m"), ("k", positive, "N/m"),
                                  ("k3", nonnegative, "N/m^3")):
            object.__setattr__(self, name, check(name, getattr(self, name), unit))
        rebound_k = self.k if self.k_rebound is None else positive("k_rebound", self.k_rebound, "N/m")
        object.__setattr__(self, "k_rebound", rebound_k)
        for name in ("compression", "rebound"):
            if getattr(self, name) > MAX_STATIC_DEFLECTION:
                raise ParameterError(f"{name} must be a travel in (0, {MAX_STATIC_DEFLECTION:g}] m (vv_mujoco.bounds."
                                     f"MAX_STATIC_DEFLECTION), got {getattr(self, name):.6g} m")
        _like("k_rebound / k", self.k_rebound / self.k, f"k = {self.k:.6g} N/m, k_rebound = {self.k_rebound:.6g} N/m")

    def check(self, ks: float, sag: float = math.inf) -> None:
        """Raise unless both slopes are at least ``ks`` [N/m] and at most ``RATIO_LIMIT ks`` (vv_mujoco.bounds), the
        rebound limit lies within the static spring compression ``sag`` [m], and both limits are at least
        ``sag / RATIO_LIMIT`` from the equilibrium."""
        ks = positive("ks", ks, "N/m")
        sag = number("sag", sag, "m", allow_inf=True)
        for name in ("k", "k_rebound"):
            if getattr(self, name) < ks:
                raise ParameterError(f"BumpStops.{name} must be >= the suspension stiffness ks = {ks:.6g} N/m "
                                     f"(the slope beyond the limit replaces ks), got {getattr(self, name):.6g} N/m")
            if getattr(self, name) > RATIO_LIMIT * ks:
                raise ParameterError(f"BumpStops.{name} must be <= {RATIO_LIMIT:g} ks = {RATIO_LIMIT * ks:.6g} N/m "
                                     f"(vv_mujoco.bounds.RATIO_LIMIT), got {getattr(self, name):.6g} N/m")
        if self.rebound > sag:
            raise ParameterError(f"BumpStops.rebound must be in (0, {sag:.6g}] m, the static spring compression "
                                 f"(a larger limit lies beyond the spring's free length), got {self.rebound:.6g} m")
        for name in ("compression", "rebound"):
            if math.isfinite(sag) and getattr(self, name) < sag / RATIO_LIMIT:
                raise ParameterError(f"BumpStops.{name} must be >= the static spring compression / {RATIO_LIMIT:g} = "
                                     f"{sag / RATIO_LIMIT:.3g} m (vv_mujoco.bounds.RATIO_LIMIT: a limit closer to "
                                     f"the equilibrium is engaged at rest for any practical purpose), got "
                                     f"{getattr(self, name):.3g} m")

    def scaled(self, factor: float) -> "BumpStops":
        """These stops with the stiffnesses multiplied by ``factor`` (limits unchanged)."""
        factor = positive("factor", factor, "(dimensionless)")
        return BumpStops(self.compression, self.rebound, self.k * factor, self.k_rebound * factor, self.k3 * factor)

    def force(self, x, ks: float):
        """The stop force [N] at travel ``x`` [m] from equilibrium, on top of the linear spring ``ks`` [N/m]."""
        x = array("x", x, "m")
        ks = positive("ks", ks, "N/m")
        under = np.minimum(x + self.compression, 0.0)
        over = np.maximum(x - self.rebound, 0.0)
        return -(self.k - ks) * under - (self.k_rebound - ks) * over - self.k3 * (under**3 + over**3)


@dataclass(frozen=True)
class Damper:
    """A nonlinear damper law about the corner's mean coefficient ``cs`` [N s/m].

    With ``v`` the travel rate [m/s] (+ extension, rebound), ``c = 2 r cs`` in rebound and ``2 (1 - r) cs`` in bound
    (compression), ``r`` = ``rebound_share``. Below the knee speed ``vk`` the force is ``-c v``; beyond it the slope is
    ``knee_ratio`` times smaller or larger (digressive below 1, progressive above 1). A quadratic term adds
    ``-b v |v|`` (power law with s = 2), and friction ``F_0`` a bi-viscous Coulomb force (power law with s = 0, see
    the module docstring) of pre-yield slope ``F_0 / v_f``:

    .. math::  F_d(v) = -c\\,[\\rho v + (1 - \\rho)\\,\\mathrm{sat}(v, v_k)] - b v |v|
               - \\mathrm{clip}(F_0 v / v_f,\\; -F_0,\\; F_0)

    Parameters
    ----------
    rebound_share : float
        Share of the damping in rebound, ``r`` in (0, 1) (default 0.5, symmetric; 0.7 is the typical 30/70
        bound/rebound split, range 0.5-0.8).
    knee : float
        Knee speed ``vk`` [m/s], > 0 (default inf: no knee).
    knee_ratio : float
        Slope beyond the knee over the slope below it, ``rho`` >= 0 (default 1).
    quadratic : float
        Quadratic coefficient ``b`` [N s^2/m^2], >= 0 (default 0).
    friction : float
        Coulomb friction force ``F_0`` [N], >= 0 (default 0; the book's ``F0 sign(v)`` of eq. 2.38, also for an EH
        damper).
    friction_speed : float
        Speed ``v_f`` [m/s], > 0, at which friction reaches ``F_0`` (default 0.02 m/s; see :data:`STIFF_SLOPE`).
    """

    rebound_share: float = 0.5
    knee: float = math.inf
    knee_ratio: float = 1.0
    quadratic: float = 0.0
    friction: float = 0.0
    friction_speed: float = 0.02

    def __post_init__(self):
        object.__setattr__(self, "rebound_share", in_range("rebound_share", self.rebound_share, 0.0, 1.0,
                                                           "(dimensionless)", closed=False))
        object.__setattr__(self, "knee", positive("knee", self.knee, "m/s",
                                                  allow_inf=True))
        ratio = nonnegative("knee_ratio", self.knee_ratio, "(dimensionless)")
        if ratio > RATIO_LIMIT:
            raise ParameterError(f"knee_ratio must be in [0, {RATIO_LIMIT:g}] (dimensionless, vv_mujoco.bounds."
                                 f"RATIO_LIMIT: the slope beyond the knee over the slope below it), got {ratio:.6g}")
        object.__setattr__(self, "knee_ratio", ratio)
        object.__setattr__(self, "quadratic", nonnegative("quadratic", self.quadratic, "N s^2/m^2"))
        object.__setattr__(self, "friction", nonnegative("friction", self.friction, "N"))
        object.__setattr__(self, "friction_speed", positive("friction_speed", self.friction_speed, "m/s"))

    @property
    def friction_slope(self) -> float:
        """Pre-yield slope of the friction force, ``F_0 / v_f`` [N s/m]."""
        return self.friction / self.friction_speed

    def coefficients(self, cs: float) -> tuple[float, float]:
        """Low-speed (bound, rebound) coefficients [N s/m] for the mean coefficient ``cs``."""
        cs = nonnegative("cs", cs, "N s/m")
        return 2.0 * (1.0 - self.rebound_share) * cs, 2.0 * self.rebound_share * cs

    def scaled(self, factor: float) -> "Damper":
        """This law with its quadratic coefficient and friction multiplied by ``factor`` (``cs`` scales with the
        corner)."""
        factor = positive("factor", factor, "(dimensionless)")
        return Damper(self.rebound_share, self.knee, self.knee_ratio, self.quadratic * factor, self.friction * factor,
                      self.friction_speed)

    def force(self, v, cs: float):
        """Damper force [N] at travel rate ``v`` [m/s] for the mean coefficient ``cs`` [N s/m]."""
        v = array("v", v, "m/s")
        bound, rebound = self.coefficients(cs)
        c = np.where(v > 0.0, rebound, bound)
        low = np.clip(v, -self.knee, self.knee)
        return (-c * (self.knee_ratio * v + (1.0 - self.knee_ratio) * low) - self.quadratic * v * np.abs(v)
                + yield_force(v, self.friction_slope, self.friction))


@dataclass(frozen=True)
class SemiActiveDamper:
    """An electrohydraulic (EH) semi-active damper (Jazar & Marzbani 2024, eqs. 2.38-2.39).

    The command current ``I`` [A] in ``[0, i_max]`` adds damping on top of the corner's passive damper, which plays
    ``c0`` (the command-off damping): ``c(I) = c0 + gamma I``, so the added force is ``-gamma I v``.

    Parameters
    ----------
    gamma : float
        Gain from command current to damping [N s/m per A], > 0.
    i_max : float
        Largest command current [A], > 0.
    """

    gamma: float
    i_max: float

    def __post_init__(self):
        object.__setattr__(self, "gamma", positive("gamma", self.gamma, "N s/(m A)"))
        object.__setattr__(self, "i_max", positive("i_max", self.i_max, "A"))

    def scaled(self, factor: float) -> "SemiActiveDamper":
        return SemiActiveDamper(self.gamma * positive("factor", factor, "(dimensionless)"), self.i_max)

    def damping(self, current):
        """Added damping [N s/m] for a command current [A], clipped to ``[0, i_max]``."""
        return self.gamma * np.clip(array("current", current, "A"), 0.0, self.i_max)


@dataclass(frozen=True)
class MRDamper:
    """A magnetorheological (MR) semi-active damper (Jazar & Marzbani 2024, eq. 2.41), Bingham-type.

    The corner's passive damper plays the post-yield viscosity ``c0``; the MR fluid adds a yield force set by the
    command current ``I`` [A] in ``[0, i_max]``, in the bi-viscous form of the module docstring:

    .. math::  F_{MR}(v, I) = -\\mathrm{clip}(c_{pre} v,\\; -F_y(I),\\; F_y(I)), \\qquad F_y(I) = F_{y0} + \\alpha I.

    Parameters
    ----------
    alpha : float
        Yield force per unit current [N/A], > 0.
    i_max : float
        Largest command current [A], > 0.
    yield_off : float
        Yield force at zero current ``F_y0`` [N], >= 0 (default 0; the remanent field).
    preyield : float
        Pre-yield damping ``c_pre`` [N s/m], > 0 (default 10 kN s/m, the yield force is reached at ``F_y / c_pre``:
        0.1 m/s for 1 kN; see :data:`STIFF_SLOPE`).
    """

    alpha: float
    i_max: float
    yield_off: float = 0.0
    preyield: float = 1e4

    def __post_init__(self):
        object.__setattr__(self, "alpha", positive("alpha", self.alpha, "N/A"))
        object.__setattr__(self, "i_max", positive("i_max", self.i_max, "A"))
        object.__setattr__(self, "yield_off", nonnegative("yield_off", self.yield_off, "N"))
        object.__setattr__(self, "preyield", positive("preyield", self.preyield, "N s/m"))

    def scaled(self, factor: float) -> "MRDamper":
        factor = positive("factor", factor, "(dimensionless)")
        return MRDamper(self.alpha * factor, self.i_max, self.yield_off * factor, self.preyield * factor)

    def yield_force(self, current):
        """Yield force ``F_y(I)`` [N] for a command current [A], clipped to ``[0, i_max]``."""
        return self.yield_off + self.alpha * np.clip(array("current", current, "A"), 0.0, self.i_max)

    def force(self, v, current=0.0):
        """MR force [N] at travel rate ``v`` [m/s] and command ``current`` [A] (without ``c0 v``)."""
        return yield_force(v, self.preyield, self.yield_force(current))


STIFF_SLOPE = 0.1
"""Largest pre-yield slope times timestep per unsprung mass, ``c_pre dt / m_u``, without a warning.

MuJoCo integrates a force-clamped actuator's slope to first order in dt, and its implicit integrators keep only the
diagonal of a suspension actuator's derivative (the body and the wheel are separate kinematic trees), so the stick
phases of a stiff bi-viscous law carry an error that grows with ``c_pre dt / m_u``. Measured on the quarter car
with a commanded MR damper over the bump of ``tests/test_nonlinear.py`` (body acceleration RMS error against
solve_ivp): about 6.5 % per unit of this ratio, on top of a stick-slip error first order in dt (about 4.6 % per ms);
1.5 % at the defaults (10 kN s/m, 0.25 ms), 0.62 % at 0.1 ms, 2.9 % at 50 kN s/m and 0.25 ms.
:class:`vv_mujoco.Simulator` warns above this ratio (about 0.65 % more error)."""


def stick_slip_law(corner) -> bool:
    """Whether a corner has a stick-slip (bi-viscous) law: damper friction or an MR damper."""
    return (corner.damper is not None and corner.damper.friction > 0) or isinstance(corner.semi_active, MRDamper)


def stiff_laws(corner, timestep: float) -> list:
    """``(field, c_pre dt / m_u)`` of a corner's bi-viscous laws whose ratio exceeds :data:`STIFF_SLOPE`, for a
    physics ``timestep`` [s]."""
    slopes = []
    if corner.damper is not None and corner.damper.friction > 0:
        slopes.append(("Damper.friction / friction_speed", corner.damper.friction_slope))
    if isinstance(corner.semi_active, MRDamper):
        slopes.append(("MRDamper.preyield", corner.semi_active.preyield))
    timestep = positive("timestep", timestep, "s")
    ratios = [(name, slope * timestep / corner.mu) for name, slope in slopes]
    return [(name, ratio) for name, ratio in ratios if ratio > STIFF_SLOPE]


def _like(label: str, value: float, detail: str) -> None:
    """Raise unless a ratio of like quantities lies in [1/RATIO_LIMIT, RATIO_LIMIT] (vv_mujoco.bounds)."""
    if not 1.0 / RATIO_LIMIT <= value <= RATIO_LIMIT:
        raise ParameterError(f"{label} must be in [{1 / RATIO_LIMIT:g}, {RATIO_LIMIT:g}] (dimensionless, "
                             f"vv_mujoco.bounds.RATIO_LIMIT), got {value:.3g}: {detail}")


def yield_force(v, slope: float, limit):
    """Bi-viscous Coulomb force ``-clip(slope v, -limit, limit)`` [N] at speed ``v`` [m/s] (slope [N s/m],
    limit [N])."""
    limit = array("limit", limit, "N", low=0.0)
    return -np.clip(nonnegative("slope", slope, "N s/m") * array("v", v, "m/s"), -limit, limit)


def damper_force(corner, v, current=0.0):
    """Total damper force [N] of a corner (:class:`~vv_mujoco.params.Corner` or ``QuarterCar``) at travel rate ``v``
    [m/s]: its damper law (or ``-cs v``) plus a semi-active damper at command ``current`` [A] (EH: ``-gamma I v``;
    MR: the yield force of :class:`MRDamper`)."""
    v = array("v", v, "m/s")
    force = corner.damper.force(v, corner.cs) if corner.damper is not None else -corner.cs * v
    semi = corner.semi_active
    if isinstance(semi, MRDamper):
        force = force + semi.force(v, current)
    elif semi is not None:
        force = force - semi.damping(current) * v
    return force


def hysteresis_loop(corner, amplitude: float, frequency: float, *, current=0.0, points: int = 721):
    """Force-deflection loop of a corner's damper under harmonic travel (Jazar & Marzbani 2024, ch. 2.3).

    Travel ``x = A sin(omega t)`` over one period; returns ``(x, force)`` [m, N] with the force of
    :func:`damper_force` at ``v = A omega cos(omega t)``. For a linear damper the loop is the ellipse of eq. 2.36.
    """
    amplitude, frequency = positive("amplitude", amplitude, "m"), positive("frequency", frequency, "Hz")
    omega = 2 * np.pi * frequency
    phase = np.linspace(0.0, 2 * np.pi, integer("points", points, 3, 10**7, "(samples)"))
    return amplitude * np.sin(phase), damper_force(corner, amplitude * omega * np.cos(phase), current)


def loop_energy(x, force) -> float:
    """Energy dissipated over a closed loop [J], ``-closed integral of f dx`` (eq. 4.13: ``pi c omega A^2`` for a
    linear damper), by the trapezoidal rule."""
    x, force = array("x", x, "m", ndims=(1,)), array("force", force, "N", ndims=(1,))
    if x.shape != force.shape:
        raise ParameterError(f"force must have the shape of x {x.shape}, got {force.shape}")
    return float(-np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(x)))
