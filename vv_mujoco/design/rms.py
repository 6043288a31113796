"""RMS optimization of the 1/8 car and the quarter car under a road spectrum (Jazar & Marzbani 2024, §8.4, §9).

For a design family (:class:`~vv_mujoco.design.OneEighthFamily` over ``(wn, zeta)``,
:class:`~vv_mujoco.design.QuarterCarFamily` over ``(ks, cs)``) and a stationary road given by its displacement
PSD (:class:`~vv_mujoco.RoadPSD`, driven at a constant speed), this module computes

* :func:`rms`: the RMS of the absolute body acceleration, the suspension travel (and the other outputs of the
  family) for many designs at once, by spectral integration ``sigma^2 = int |H(f)|^2 G(f) df`` of the closed-form
  FRFs, or by the closed forms for white road velocity where they exist;
* :func:`design_chart`: the two RMS values over a grid of designs (the book's design chart), and
  :func:`simulated_design_chart` the same measured in MuJoCo (a :mod:`vv_mujoco.sweep` over road realizations);
* :func:`comfort_optimal_damping`: for each spring, the damping of least acceleration;
* :func:`design_curve`: the *optimal design curve*, the least RMS acceleration for each RMS-travel budget over a box
  of designs, with the spring and damping that achieve it (the optimal damping the curve implies);
* :func:`grid_design_curve`: the same on a discrete grid (a brute-force or a simulated grid).

White road velocity
-------------------
A w = 2 road seen at a constant speed has a white velocity of intensity ``q``
(:mod:`vv_mujoco.design.white`: :func:`white_velocity_intensity`). For the quarter car the variances have closed
forms (:func:`quarter_car_white_variances`). For the 1/8 car the absolute acceleration is not bounded:
the damper passes the road velocity to the body, ``x'' -> 2 zeta wn y'`` at high frequency, so a white velocity
gives an infinite variance. It must be band-limited explicitly (``n_max`` of the RoadPSD, or ``f_max`` of
:func:`white_velocity_road`); the result then grows with the band edge as ``4 zeta^2 wn^2 q (2 f_max)``
to leading order. :func:`rms` raises :class:`~vv_mujoco.ParameterError` when it is not.

What the optimum looks like for w = 2 roads
-------------------------------------------
The travel variance depends on the damping only through ``zeta wn`` for the 1/8 car (``q / (4 zeta wn)``) and only
through ``cs`` for the quarter car (``q (ms + mu) / (2 cs)``, independent of ``ks``), while the acceleration at a
fixed travel grows with the spring (exactly for the unbounded white road; measured for the band-limited ones). So on
white-velocity and ISO 8608 roads the least acceleration for a travel budget is found at the softest spring of the box
wherever the damping range can meet the budget (only the smallest budgets, beyond the largest damping, need a stiffer
spring), and the designer's real choice is the lower spring bound (static deflection ``g / wn^2``, handling). The
optimal damping then follows from the budget (``cs = q (ms + mu) / (2 s^2)`` for the quarter car) and is never below
the comfort optimum of that spring (for the quarter car ``cs* = ks sqrt((ms + mu) / kt)``,
``zeta* = 1/2 sqrt(ks (ms + mu) / (kt ms))``), below which both RMS values worsen together. Roads with another
waviness (``w != 2``) move the optimum to interior springs; :func:`design_curve` solves the general problem.

References
----------
Jazar & Marzbani (2024), §8.4 "Root Mean Square (RMS) Optimization" and ch. 9 (the text of these chapters is not in
the available seed; the design chart, optimal design curve and optimal damping follow its table of contents and
Jazar's earlier formulation of the same problem: the least absolute-acceleration RMS for a given relative-
displacement RMS). Closed forms for white road velocity: M. Gobbi and G. Mastinu (2001), "Analytical description
and optimization of the dynamic behaviour of passively suspended road vehicles", J. Sound Vib. 245(3), 457-481;
re-derived here from the Lyapunov equation. ISO 8608:2016 for the road spectra.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.integrate
import scipy.interpolate

from .._checks import ParameterError, interval, one_of, positive
from ..roads import RoadPSD, check_psd
from .families import QuarterCarFamily, check_family
from .white import (ACCEL, TRAVEL, one_eighth_white_travel_variance, quarter_car_white_variances,
                    white_velocity_intensity)

__all__ = [
    "rms",
    "DesignChart",
    "DesignCurve",
    "design_chart",
    "simulated_design_chart",
    "comfort_optimal_damping",
    "design_curve",
    "grid_design_curve",
]

_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0
_CHUNK = 2_000_000  # complex FRF values evaluated at once


# ------------------------------------------------------------------------------------------------------ RMS values
def _closed_form_applies(road) -> bool:
    """Whether the road is white velocity without band limits (the closed forms apply)."""
    return road.w == 2.0 and road.n_min is None and road.n_max is None


def rms(family, spring, damping, road: RoadPSD, speed: float, *, outputs=(ACCEL, TRAVEL),
        method: str = "auto") -> dict:
    """RMS responses of many designs of a family to a stationary random road.

    Parameters
    ----------
    family : OneEighthFamily or QuarterCarFamily
        The design family.
    spring, damping : float or array_like
        Design variables, broadcast together: ``(wn [rad/s], zeta [-])`` for the 1/8 car, ``(ks [N/m],
        cs [N s/m])`` for the quarter car.
    road : RoadPSD
        Displacement PSD ``Gd(n)`` [m^3] with its optional band ``[n_min, n_max]`` [cycle/m].
    speed : float
        Speed [m/s], > 0; the temporal PSD is ``G(f) = Gd(f/v)/v`` [m^2/Hz].
    outputs : sequence of str
        Outputs of the family (default body acceleration [m/s^2] and suspension travel [m]).
    method : {"auto", "spectral", "closed_form"}
        ``closed_form`` uses :func:`quarter_car_white_variances` or :func:`one_eighth_white_travel_variance`
        (w = 2, no band limits, undamped tire); ``spectral`` integrates ``|H(f)|^2 G(f)`` over ``ln f`` (Simpson,
        a grid fine enough for the lightest modal damping, power-law tails beyond unbounded ends); ``auto`` takes
        the closed form where it applies.

    Returns
    -------
    dict
        Output name -> array of RMS values in the output's unit, shape ``broadcast(spring, damping)``.

    Raises
    ------
    ParameterError
        For bad input, or when a variance is unbounded for this road (the 1/8 car's acceleration without
        ``n_max``, an undamped design).
    """
    family = check_family(family)
    road = check_psd(road)
    speed = positive("speed", speed, "m/s")
    method = one_of("method", method, {"auto", "spectral", "closed_form"})
    outputs = tuple(one_of("output", o, set(family.outputs)) for o in outputs)
    spring, damping = family.arrays(spring, damping)
    closed = _closed_form_applies(road)
    if method == "closed_form" and not closed:
        raise ParameterError("method 'closed_form' needs a white-velocity road: w = 2 and no band limits")
    result = {}
    spectral = []
    for name in outputs:
        if closed and method != "spectral":
            variance = _closed_variance(family, spring, damping, road, speed, name)
            if variance is not None:
                result[name] = np.sqrt(variance)
                continue
            if method == "closed_form":
                raise ParameterError(f"no closed form for {name} of {type(family).__name__}")
        spectral.append(name)
    if spectral:
        result.update(_spectral_rms(family, spring, damping, road, speed, spectral))
    return {name: result[name] for name in outputs}


def _closed_variance(family, spring, damping, road, speed, name):
    q = white_velocity_intensity(road, speed)
    if isinstance(family, QuarterCarFamily):
        if family.ct > 0 or name not in (ACCEL, TRAVEL, "tire_force", "tire_deflection"):
            return None
        return quarter_car_white_variances(family.ms, family.mu, spring, damping, family.kt, q)[name]
    if name == TRAVEL:
        return one_eighth_white_travel_variance(damping, spring, q)
    if name == ACCEL:
        raise ParameterError("the 1/8 car's absolute acceleration has an unbounded variance for white road "
                             "velocity (the damper passes y' to the body); give the RoadPSD an upper band limit "
                             "n_max (or white_velocity_road(..., f_max=...))")
    return None


def _modal_damping_floor(family, spring, damping) -> float:
    """The smallest modal damping ratio over the designs (sets the frequency resolution)."""
    A = family.state_space(spring, damping)[0]
    lam = np.linalg.eigvals(A)
    zeta = -lam.real / np.maximum(np.abs(lam), 1e-300)
    return float(np.clip(zeta.min(), 1e-4, 1.0))


def _spectral_rms(family, spring, damping, road, speed, outputs) -> dict:
    shape = spring.shape
    spring, damping = spring.ravel(), damping.ravel()
    if (damping <= 0).any():
        raise ParameterError(f"{family.damping_name} must be > 0 for a finite RMS response to a random road")
    wn = family.natural_frequencies(spring, damping) / (2 * np.pi)
    f_lo = road.n_min * speed if road.n_min is not None else 1e-4 * wn.min()
    f_hi = road.n_max * speed if road.n_max is not None else 1e4 * wn.max()
    if f_hi <= f_lo:
        raise ParameterError(f"the road band [{f_lo:.4g}, {f_hi:.4g}] Hz is empty at {speed} m/s")
    step = min(0.004, _modal_damping_floor(family, spring, damping) / 10.0)
    count = int(np.ceil(np.log(f_hi / f_lo) / step)) | 1
    f = np.geomspace(f_lo, f_hi, count)
    psd = np.asarray(road.temporal_psd(f, speed)) * f  # d(ln f) weight
    variance = {name: np.empty(spring.size) for name in outputs}
    chunk = max(1, _CHUNK // count)
    log_f = np.log(f)
    for start in range(0, spring.size, chunk):
        sl = slice(start, start + chunk)
        gains = family.power_gains(f, spring[sl], damping[sl], outputs)
        for name in outputs:
            density = gains[name] * psd
            variance[name][sl] = scipy.integrate.simpson(density, x=log_f, axis=-1)
            variance[name][sl] += _tails(density, log_f, name, road, family)
    return {name: np.sqrt(v).reshape(shape) for name, v in variance.items()}


def _tails(density, log_f, name, road, family) -> np.ndarray:
    """Variance beyond unbounded ends of the integration, for densities that fall as power laws there."""
    tails = np.zeros(density.shape[0])
    ends = []
    if road.n_min is None:
        ends.append((0, 8))
    if road.n_max is None:
        ends.append((-1, -9))
    for end, inner in ends:
        value, ref = density[:, end], density[:, inner]
        p = -np.log(np.maximum(value, 1e-300) / np.maximum(ref, 1e-300)) / abs(log_f[end] - log_f[inner])
        significant = value > 1e-12 * density.max(axis=1)
        if (significant & (p <= 0.05)).any() or (end == -1 and family.has_feedthrough(name)):
            limit = "an upper band limit n_max" if end == -1 else "a lower band limit n_min"
            raise ParameterError(f"the variance of {name} is unbounded for this road; give the RoadPSD {limit}")
        tails += np.where(significant, value / np.maximum(p, 0.05), 0.0)
    return tails


# --------------------------------------------------------------------------------------------------- design chart
@dataclass(frozen=True)
class DesignChart:
    """Two performance measures over a grid of designs (rows: springs, columns: dampings).

    Attributes
    ----------
    family : OneEighthFamily or QuarterCarFamily
    springs : (ns,) spring values (``wn`` [rad/s] or ``ks`` [N/m]).
    dampings : (nd,) damping values (``zeta`` [-] or ``cs`` [N s/m]).
    accel : (ns, nd) RMS (or peak) absolute body acceleration [m/s^2].
    travel : (ns, nd) RMS (or peak) suspension travel [m].
    measure : "rms" or "peak".
    """

    family: object
    springs: np.ndarray
    dampings: np.ndarray
    accel: np.ndarray
    travel: np.ndarray
    measure: str = "rms"


def design_chart(family, springs, dampings, road: RoadPSD, speed: float) -> DesignChart:
    """RMS acceleration and travel over the grid ``springs x dampings`` (the design chart of §8.4).

    Parameters
    ----------
    family : OneEighthFamily or QuarterCarFamily
    springs, dampings : array_like
        1-D grids of the design variables (units as in :func:`rms`).
    road : RoadPSD
    speed : float
        Speed [m/s].
    """
    springs, dampings = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (springs, dampings))
    values = rms(family, springs[:, None], dampings[None, :], road, speed)
    return DesignChart(family, springs, dampings, values[ACCEL], values[TRAVEL], "rms")


def simulated_design_chart(family, springs, dampings, road_class: str, speed: float, *, seeds=(0, 1),
                           duration: float = 60.0, skip: float = 5.0, band=None, backend: str = "threads",
                           workers: int | None = None, out=None, progress: bool = False) -> DesignChart:
    """The design chart measured in MuJoCo: a :mod:`vv_mujoco.sweep` of the grid over ISO 8608 road realizations.

    Each design (``family.vehicle(spring, damping)``) is driven from static equilibrium over the road realizations
    ``seeds`` of class ``road_class`` (the same roads for every design) and measured after ``skip``; the chart holds
    the RMS over all seeds' samples (``sqrt`` of the mean of the seeds' mean squares) of the unweighted body
    acceleration (``accel_rms``) and of the suspension travel (``travel_rms``). On a road where the wheel stays in
    contact it estimates :func:`design_chart` with ``RoadPSD.iso8608(road_class, n_min=band[0], n_max=band[1])``
    (a finite record: a few percent of sampling scatter, shrinking as ``1 / sqrt(duration * len(seeds))``); where
    the wheel leaves the road it measures what the linear chart cannot.

    Parameters
    ----------
    family : OneEighthFamily or QuarterCarFamily
    springs, dampings : array_like
        1-D grids of the design variables (``wn`` [rad/s] and ``zeta`` [-], or ``ks`` [N/m] and ``cs`` [N s/m]).
    road_class : str
        ISO 8608 class ``A``-``H``.
    speed : float
        Speed [m/s], > 0.
    seeds : sequence of int
        Road realizations (>= 0).
    duration, skip : float
        Simulated time per run and the settling time left out [s].
    band : (float, float), optional
        Synthesis band [cycle/m] (default the ISO 8608 classification band, :data:`~vv_mujoco.roads.ISO8608_BAND`).
    backend, workers, out, progress
        As :func:`vv_mujoco.sweep.run` takes them (``out`` makes the study resumable).

    Returns
    -------
    DesignChart
        ``measure="rms"``; a design whose run diverged has NaN entries.

    Warns
    -----
    RuntimeWarning
        When some runs' accuracy is in doubt (from :func:`vv_mujoco.sweep.run`: an unresolved mode, a long flight).
    """
    from .. import sweep
    from ..roads import ISO8608_BAND

    family = check_family(family)
    springs, dampings = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (springs, dampings))
    names = family.spring_name, family.damping_name
    variants = [sweep.Variant({names[0]: float(k), names[1]: float(c)}, family.vehicle(k, c))
                for k in springs for c in dampings]
    study = sweep.Study(variants, road_classes=[road_class], road_seeds=seeds, speeds=[speed], duration=duration,
                        skip=skip, band=ISO8608_BAND if band is None else tuple(band))
    table = sweep.run(study, out=out, backend=backend, workers=workers, progress=progress)
    per_variant = len(table) // len(variants)  # runs are ordered variant first (Study.runs)
    squares = table.assign(a2=table.accel_rms**2, z2=table.travel_rms**2).groupby(table.run // per_variant)
    return DesignChart(family, springs, dampings, *(np.sqrt(squares[k].mean().to_numpy()).reshape(
        springs.size, dampings.size) for k in ("a2", "z2")), "rms")


def _golden_min(fun, lo, hi, iterations=48):
    """Vectorized golden-section minimization of ``fun(x)`` (arrays) on ``[lo, hi]`` (arrays)."""
    a, b = lo.copy(), hi.copy()
    c, d = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    fc, fd = fun(c), fun(d)
    for _ in range(iterations):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        d_new = np.where(left, c, a + _GOLDEN * (b - a))
        c_new = np.where(left, b - _GOLDEN * (b - a), d)
        f_new = fun(np.where(left, c_new, d_new))
        fd, fc = np.where(left, fc, f_new), np.where(left, f_new, fd)
        c, d = c_new, d_new
    return 0.5 * (a + b)


def comfort_optimal_damping(family, springs, road: RoadPSD, speed: float, damping_bounds, *,
                            grid: int = 41) -> dict:
    """For each spring, the damping of least RMS acceleration within ``damping_bounds``.

    Below this damping the acceleration and the travel both grow, so it is the lower end of every optimal design
    (the *comfort optimum*).

    Parameters
    ----------
    family : OneEighthFamily or QuarterCarFamily
    springs : array_like
        Spring values (``wn`` [rad/s] or ``ks`` [N/m]).
    road : RoadPSD
    speed : float
        Speed [m/s].
    damping_bounds : (float, float)
        Search interval of the damping (``zeta`` [-] or ``cs`` [N s/m]).
    grid : int
        Points of the bracketing log grid before the golden-section refinement (default 41).

    Returns
    -------
    dict
        ``damping``, ``accel`` [m/s^2], ``travel`` [m] (arrays over ``springs``) and ``at_bound`` (the optimum lies
        on a damping bound, so it is the bound). For the quarter car on a white-velocity road the closed form
        ``cs* = ks sqrt((ms + mu)/kt)`` is used.

    References
    ----------
    Jazar & Marzbani (2024), §8.4 and §9; Gobbi & Mastinu (2001) for the closed form.
    """
    family = check_family(family)
    springs = np.atleast_1d(np.asarray(springs, dtype=float))
    lo, hi = interval(family.damping_name, damping_bounds, family.damping_unit)
    if isinstance(family, QuarterCarFamily) and family.ct == 0 and _closed_form_applies(road):
        c = springs * np.sqrt((family.ms + family.mu) / family.kt)
        damping = np.clip(c, lo, hi)
    else:
        log_grid = np.linspace(np.log(lo), np.log(hi), grid)
        accel = rms(family, springs[:, None], np.exp(log_grid)[None, :], road, speed, outputs=(ACCEL,))[ACCEL]
        best = np.argmin(accel, axis=1)
        a = log_grid[np.maximum(best - 1, 0)]
        b = log_grid[np.minimum(best + 1, grid - 1)]
        log_c = _golden_min(lambda x: rms(family, springs, np.exp(x), road, speed, outputs=(ACCEL,))[ACCEL], a, b)
        damping = np.clip(np.exp(log_c), lo, hi)
    values = rms(family, springs, damping, road, speed)
    at_bound = np.isclose(damping, lo, rtol=1e-8) | np.isclose(damping, hi, rtol=1e-8)
    return {"damping": damping, "accel": values[ACCEL], "travel": values[TRAVEL], "at_bound": at_bound}


# --------------------------------------------------------------------------------------------------- design curve
@dataclass(frozen=True)
class DesignCurve:
    """The optimal design curve: for each travel budget, the least acceleration and the design achieving it.

    Attributes
    ----------
    travel_budget : (nb,) budgets of the travel measure [m].
    accel : (nb,) least acceleration measure within the budget [m/s^2]; ``nan`` where no design meets it.
    travel : (nb,) travel measure of the optimal design [m] (equal to the budget where the budget binds).
    spring : (nb,) spring of the optimal design (``wn`` [rad/s] or ``ks`` [N/m]).
    damping : (nb,) damping of the optimal design (``zeta`` [-] or ``cs`` [N s/m]): the optimal damping.
    binding : (nb,) whether the budget binds; where it does not, the design is the comfort optimum, and the points
        where it binds form the Pareto front (less travel only at more acceleration).
    family : the design family.
    spring_bounds, damping_bounds : the design box.
    extra : diagnostics: the solving chart and the comfort optima (``"chart"``, ``"comfort"``), or
        ``"closed_form"`` and the comfort damping for the white-road quarter car.
    """

    travel_budget: np.ndarray
    accel: np.ndarray
    travel: np.ndarray
    spring: np.ndarray
    damping: np.ndarray
    binding: np.ndarray
    family: object = None
    spring_bounds: tuple = ()
    damping_bounds: tuple = ()
    extra: dict = field(default_factory=dict)


def design_curve(family, road: RoadPSD, speed: float, spring_bounds, damping_bounds, travel=None, *,
                 grid: tuple[int, int] = (41, 81)) -> DesignCurve:
    """The optimal design curve: least RMS acceleration for each RMS-travel budget over a box of designs.

    Solves, for each budget ``s``,

    .. math:: \\min_{k, c} \\sigma_{\\ddot x}(k, c) \\quad \\text{subject to} \\quad \\sigma_z(k, c) \\le s,
              \\quad k_{lo} \\le k \\le k_{hi},\\; c_{lo} \\le c \\le c_{hi},

    with ``(k, c) = (wn, zeta)`` for the 1/8 car and ``(ks, cs)`` for the quarter car.

    Parameters
    ----------
    family : OneEighthFamily or QuarterCarFamily
    road : RoadPSD
    speed : float
        Speed [m/s], > 0.
    spring_bounds, damping_bounds : (float, float)
        The design box (units as in :func:`rms`).
    travel : array_like, optional
        RMS travel budgets [m]; default 40 budgets spanning the travel range of the box.
    grid : (int, int)
        Log-spaced grid (springs, dampings) on which the problem is first solved (default 41 x 81).

    Returns
    -------
    DesignCurve

    Notes
    -----
    The travel RMS decreases monotonically with the damping for both families (every ``|H_z(f)|^2`` does, for
    ``ct = 0``), which is checked on the grid. Per spring row the comfort optimum ``c*`` is found by golden-section
    search; where its travel exceeds the budget, the damping that meets the budget exactly is interpolated (PCHIP in
    log-log) from the row and, the acceleration being unimodal in the damping, is the row's best design. The best
    row is refined by a parabola in ``log k`` when it lies inside the box, and the final design is polished so that
    its exactly computed travel equals the budget. For a quarter car on a white-velocity road the closed forms give
    the curve exactly: ``k = k_lo`` and ``cs = max(cs*(k_lo), q (ms + mu)/(2 s^2))``.

    References
    ----------
    Jazar & Marzbani (2024), §8.4 and §9.
    """
    family = check_family(family)
    road = check_psd(road)
    speed = positive("speed", speed, "m/s")
    k_lo, k_hi = interval(family.spring_name, spring_bounds, family.spring_unit)
    c_lo, c_hi = interval(family.damping_name, damping_bounds, family.damping_unit)
    ks = np.geomspace(k_lo, k_hi, grid[0])
    cs = np.geomspace(c_lo, c_hi, grid[1])
    chart = design_chart(family, ks, cs, road, speed)
    log_z = np.log(chart.travel)
    if (np.diff(log_z, axis=1) > 1e-9).any():
        raise ParameterError("the travel RMS does not decrease with the damping over this box; design_curve "
                             "needs the monotone case (ct = 0)")
    if travel is None:
        travel = np.geomspace(chart.travel.min(), chart.travel.max(), 40)
    budgets = np.atleast_1d(np.asarray(travel, dtype=float))
    if not (np.isfinite(budgets).all() and (budgets > 0).all()):
        raise ParameterError("travel budgets must be finite numbers > 0 m")
    if isinstance(family, QuarterCarFamily) and family.ct == 0 and _closed_form_applies(road):
        return _closed_quarter_curve(family, road, speed, budgets, (k_lo, k_hi), (c_lo, c_hi))
    comfort = comfort_optimal_damping(family, ks, road, speed, (c_lo, c_hi))
    rows = [_row_interpolants(np.log(cs), log_z[i], np.log(chart.accel[i])) for i in range(ks.size)]
    out = {key: np.full(budgets.size, np.nan) for key in ("accel", "travel", "spring", "damping")}
    binding = np.zeros(budgets.size, dtype=bool)
    for b, s in enumerate(budgets):
        best = _budget_design(family, road, speed, s, ks, rows, comfort, log_z[:, -1], (c_lo, c_hi))
        if best is None:
            continue
        k, c, binding[b] = best
        values = rms(family, k, c, road, speed)
        out["spring"][b], out["damping"][b] = k, c
        out["accel"][b], out["travel"][b] = float(values[ACCEL]), float(values[TRAVEL])
    return DesignCurve(budgets, out["accel"], out["travel"], out["spring"], out["damping"], binding, family,
                       (k_lo, k_hi), (c_lo, c_hi), {"chart": chart, "comfort": comfort})


def _budget_design(family, road, speed, s, ks, rows, comfort, log_z_max_c, damping_box):
    """The best design ``(k, c, binding)`` of one travel budget ``s`` [m] over the spring grid ``ks`` (rows of
    :func:`_row_interpolants`, the comfort optima and each row's log travel at the largest damping), or None when no
    design of the box meets the budget (see :func:`design_curve`)."""
    log_c, log_a = np.full(ks.size, np.nan), np.full(ks.size, np.inf)
    for i, (z_of_c, a_of_c, c_of_z) in enumerate(rows):
        if comfort["travel"][i] <= s:
            log_c[i], log_a[i] = np.log(comfort["damping"][i]), np.log(comfort["accel"][i])
        elif log_z_max_c[i] <= np.log(s):
            log_c[i] = float(c_of_z(np.log(s)))
            log_a[i] = float(a_of_c(log_c[i]))
    if not np.isfinite(log_a).any():
        return None
    i = int(np.argmin(log_a))
    log_k = np.log(ks[i])
    if 0 < i < ks.size - 1 and np.isfinite(log_a[i - 1:i + 2]).all():
        log_k, log_c_best = _parabola_vertex(np.log(ks[i - 1:i + 2]), log_a[i - 1:i + 2], log_c[i - 1:i + 2])
    else:
        log_c_best = log_c[i]
    k = float(np.exp(log_k))
    c_star = float(np.exp(np.interp(log_k, np.log(ks), np.log(comfort["damping"]))))
    c, binds = _polish(family, road, speed, k, float(np.exp(log_c_best)), s, damping_box, c_star)
    return k, c, binds


def _row_interpolants(log_c, log_z, log_a):
    """PCHIP interpolants of one spring row: log travel and log accel against log damping, and its inverse."""
    z_of_c = scipy.interpolate.PchipInterpolator(log_c, log_z)
    a_of_c = scipy.interpolate.PchipInterpolator(log_c, log_a)
    c_of_z = scipy.interpolate.PchipInterpolator(log_z[::-1], log_c[::-1])
    return z_of_c, a_of_c, c_of_z


def _parabola_vertex(x, y, c):
    """Vertex of the parabola through (x, y) (3 points), and ``c`` interpolated there (quadratic)."""
    coef = np.polyfit(x, y, 2)
    if coef[0] <= 0:
        i = int(np.argmin(y))
        return x[i], c[i]
    xv = float(np.clip(-coef[1] / (2 * coef[0]), x[0], x[-1]))
    return xv, float(np.polyval(np.polyfit(x, c, 2), xv))


def _polish(family, road, speed, k, c, budget, c_bounds, c_guess, iterations=8):
    """The exact best damping of spring ``k`` for the budget: the comfort optimum (golden section within 10 % of
    ``c_guess``) when its travel fits, else the damping whose travel equals the budget (secant in log-log)."""
    lo, hi = max(c_guess / 1.1, c_bounds[0]), min(c_guess * 1.1, c_bounds[1])
    accel = lambda x: rms(family, k, np.exp(x), road, speed, outputs=(ACCEL,))[ACCEL]  # noqa: E731
    c_star = float(np.exp(_golden_min(accel, np.array([np.log(lo)]), np.array([np.log(hi)]), 40)[0]))
    travel = lambda cc: float(rms(family, k, cc, road, speed, outputs=(TRAVEL,))[TRAVEL])  # noqa: E731
    if travel(c_star) <= budget:
        return c_star, False
    x0, x1 = np.log(max(c, c_star)), np.log(max(c, c_star) * 1.01)
    f0, f1 = np.log(travel(np.exp(x0))) - np.log(budget), np.log(travel(np.exp(x1))) - np.log(budget)
    for _ in range(iterations):
        if f1 == f0:
            break
        x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
        x1 = float(np.clip(x1, np.log(c_star), np.log(c_bounds[1])))
        f1 = np.log(travel(np.exp(x1))) - np.log(budget)
        if abs(f1) < 1e-12:
            break
    return float(np.exp(x1)), True


def _closed_quarter_curve(family, road, speed, budgets, k_bounds, c_bounds) -> DesignCurve:
    """Exact design curve of the quarter car on a white-velocity road (see :func:`design_curve`)."""
    q = white_velocity_intensity(road, speed)
    k = k_bounds[0]
    m = family.ms + family.mu
    c_star = float(np.clip(k * np.sqrt(m / family.kt), *c_bounds))
    c_need = q * m / (2.0 * budgets**2)
    damping = np.maximum(c_need, c_star)
    feasible = c_need <= c_bounds[1]
    damping = np.where(feasible, np.maximum(damping, c_bounds[0]), np.nan)
    var = quarter_car_white_variances(family.ms, family.mu, k, np.where(feasible, damping, 1.0), family.kt, q)
    accel = np.where(feasible, np.sqrt(var[ACCEL]), np.nan)
    travel = np.where(feasible, np.sqrt(var[TRAVEL]), np.nan)
    binding = feasible & (c_need >= max(c_star, c_bounds[0]))
    return DesignCurve(budgets, accel, travel, np.where(feasible, k, np.nan), damping, binding, family, k_bounds,
                       c_bounds, {"closed_form": True, "comfort_damping": c_star})


def grid_design_curve(chart: DesignChart, travel) -> DesignCurve:
    """The design curve of a discrete grid: for each budget, the grid design of least acceleration within it.

    Parameters
    ----------
    chart : DesignChart
        Any grid of designs (analytic, or simulated by brute force).
    travel : array_like
        Travel budgets [m].

    Returns
    -------
    DesignCurve
        ``binding`` marks the budgets where the grid's unconstrained best design does not fit.
    """
    budgets = np.atleast_1d(np.asarray(travel, dtype=float))
    accel, trav = np.asarray(chart.accel), np.asarray(chart.travel)
    best_free = np.unravel_index(np.argmin(accel), accel.shape)
    out = {key: np.full(budgets.size, np.nan) for key in ("accel", "travel", "spring", "damping")}
    binding = np.zeros(budgets.size, dtype=bool)
    for b, s in enumerate(budgets):
        masked = np.where(trav <= s, accel, np.inf)
        if not np.isfinite(masked).any():
            continue
        i, j = np.unravel_index(np.argmin(masked), masked.shape)
        out["accel"][b], out["travel"][b] = accel[i, j], trav[i, j]
        out["spring"][b], out["damping"][b] = chart.springs[i], chart.dampings[j]
        binding[b] = trav[best_free] > s
    return DesignCurve(budgets, out["accel"], out["travel"], out["spring"], out["damping"], binding, chart.family,
                       (chart.springs.min(), chart.springs.max()), (chart.dampings.min(), chart.dampings.max()),
                       {"chart": chart})
