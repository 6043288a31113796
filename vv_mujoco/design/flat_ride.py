"""Flat ride tuning of the bicycle car (Jazar & Marzbani 2024, ch. 13, §13.1-13.3).

A bump reaches the rear wheel a wheelbase delay ``tau = L / v`` after the front one. Olley's flat ride idea is to
make the rear suspension faster than the front, so that the rear oscillation catches up with the front one and the
body then bounces without pitching. This module gives

* the uncoupling condition of §13.1, ``a1 k1 = a2 k2`` (:func:`coupling`, :func:`uncoupled_rear_rate`), and the
  dynamic index ``Iy / (m a1 a2)`` (:func:`dynamic_index`; at 1 the axles are each other's centres of percussion,
  so front and rear ride as two independent 1-DOF systems);
* the front and rear ride frequencies and the bounce and pitch frequencies of the pitch-plane model on ride rates,
  and Olley's rules as given by Gillespie (1992) (:func:`ride_frequencies`, :func:`olley_criteria`);
* the catch-up time of the rear after the wheelbase delay and the speed at which it comes after a given number of
  front cycles (:func:`catch_up_time`, :func:`catch_up_speed`);
* the residual pitch after a bump, exactly from the linear twin (:func:`residual_pitch`), the *flat-ride speed*
  that minimizes it (:func:`flat_ride_speed`), and the same measured on MuJoCo simulations, which also run the
  nonlinear dampers of :class:`vv_mujoco.Damper` (:func:`simulated_residual_pitch`, §13.3).

The residual pitch ratio is the body's pitch motion after the rear wheel has left the bump, relative to its bounce,

.. math:: \\rho(v) = \\sqrt{\\frac{\\int_{t_r}^{\\infty} (L\\theta/2)^2\\,dt}{\\int_{t_r}^{\\infty} z^2\\,dt}},
          \\qquad t_r = \\frac{x_0 + L + \\ell}{v},

(``x0`` the bump's start ahead of the front wheel, ``ell`` its length): the corner motion due to pitch against the
bounce. It does not depend on the bump's height, and for bumps short against the body periods hardly on the bump's
size either, so it compares speeds fairly; ``rho = 0`` is a perfectly flat ride.

Sign convention of :mod:`vv_mujoco.params`: pitch positive nose down, a body point at x moves by ``z - x theta``.

References
----------
Jazar & Marzbani (2024), ch. 13 "Flat Ride Tuning": §13.1 "Uncoupling the Bicycle Car", §13.2 "Near Flat Ride
Suspension", §13.3 "Nonlinear Damper" (the text is not in the available seed). M. Olley's criteria as given by
T. D. Gillespie (1992), *Fundamentals of Vehicle Dynamics*, SAE, ch. 5 ("Olley's criteria", pitch-plane model on
ride rates, dynamic index).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.integrate import trapezoid

from .._checks import ParameterError, interval, nonnegative, positive
from ..linear import LinearModel
from ..mdof import expm
from ..params import BicycleCar

__all__ = ["pitch_response", "coupling", "uncoupled_rear_rate", "dynamic_index", "ride_frequencies", "olley_criteria",
           "catch_up_time", "catch_up_speed", "residual_pitch", "flat_ride_speed",
           "simulated_residual_pitch", "FlatRide"]

OLLEY_RATE_RATIO = 0.7
"""Olley's rule 1: the front ride rate at most 70 % of the rear (30 % lower)."""
OLLEY_SPRING_CENTRE = 0.065
"""Olley's rule 1, alternative form: the spring centre at least 6.5 % of the wheelbase behind the CG."""
OLLEY_BOUNCE_PITCH = 1.2
"""Olley's rule 2: the bounce frequency below 1.2 times the pitch frequency."""
OLLEY_MAX_HZ = 1.3
"""Olley's rule 3: neither frequency above 1.3 Hz (an effective static deflection above about 6 in)."""


def _check_car(car) -> BicycleCar:
    if not isinstance(car, BicycleCar):
        raise ParameterError(f"car must be a vv_mujoco.BicycleCar, got {type(car).__name__}")
    return car


def coupling(car) -> dict:
    """Heave-pitch coupling of the bicycle car's suspension.

    Returns
    -------
    dict
        ``stiffness`` = ``a2 k2 - a1 k1`` [N] and ``damping`` = ``a2 c2 - a1 c1`` [N s], the off-diagonal terms of
        the body's stiffness and damping matrices in (heave, pitch); both zero means heave and pitch are uncoupled
        (§13.1); ``spring_centre`` = ``(a1 k1 - a2 k2) / (k1 + k2)`` [m], the position of the suspension's elastic
        centre ahead of the CG (negative: behind it).

    References
    ----------
    Jazar & Marzbani (2024), §13.1; the body rows of :class:`vv_mujoco.LinearModel` (front body point
    ``z - a1 theta``, rear ``z + a2 theta``).
    """
    car = _check_car(car)
    f, r = car.front, car.rear
    return {"stiffness": car.a2 * r.ks - car.a1 * f.ks, "damping": car.a2 * r.cs - car.a1 * f.cs,
            "spring_centre": (car.a1 * f.ks - car.a2 * r.ks) / (f.ks + r.ks)}


def uncoupled_rear_rate(a1: float, a2: float, front_rate: float) -> float:
    """The rear rate that uncouples heave and pitch: ``k2 = a1 k1 / a2`` (stiffness [N/m] or damping [N s/m]).

    Parameters
    ----------
    a1, a2 : float
        CG to front and rear axle [m], > 0.
    front_rate : float
        Front stiffness [N/m] or damping [N s/m], > 0.

    References
    ----------
    Jazar & Marzbani (2024), §13.1 (``a1 k1 = a2 k2``).
    """
    return positive("a1", a1, "m") * positive("front_rate", front_rate, "N/m or N s/m") / positive("a2", a2, "m")


def dynamic_index(car) -> float:
    """The dynamic index ``DI = Iy / (m a1 a2) = r_y^2 / (a1 a2)`` [-] (``r_y`` the pitch radius of gyration).

    At ``DI = 1`` each axle is the other's centre of percussion: a force at one axle does not move the other, so
    front and rear ride as independent 1-DOF systems of masses ``m a2/L`` and ``m a1/L``.

    References
    ----------
    Jazar & Marzbani (2024), ch. 13; Gillespie (1992), ch. 5.
    """
    car = _check_car(car)
    return car.Iy / (car.m * car.a1 * car.a2)


def _ride_rates(car):
    rate = lambda c: c.ks * c.kt / (c.ks + c.kt)  # noqa: E731
    return rate(car.front), rate(car.rear)


def ride_frequencies(car) -> dict:
    """Ride frequencies of the bicycle car's pitch-plane model on ride rates [Hz].

    Returns
    -------
    dict
        ``front_hz``, ``rear_hz``: ``sqrt(K / M)/2 pi`` of each axle with its ride rate ``K = ks kt/(ks + kt)`` and
        its share of the sprung mass (``m a2/L`` front, ``m a1/L`` rear); ``bounce_hz``, ``pitch_hz``: the two
        body modes of the 2-DOF model ``diag(m, Iy) q'' + K q = 0`` with
        ``K = [[Kf + Kr, a2 Kr - a1 Kf], [a2 Kr - a1 Kf, a1^2 Kf + a2^2 Kr]]`` (the mode with more heave is the
        bounce); ``front_rate``, ``rear_rate`` [N/m].

    References
    ----------
    Gillespie (1992), ch. 5 (the pitch-plane model of Olley's criteria); Jazar & Marzbani (2024), ch. 10 and 13.
    """
    car = _check_car(car)
    kf, kr = _ride_rates(car)
    L = car.a1 + car.a2
    K = np.array([[kf + kr, car.a2 * kr - car.a1 * kf], [car.a2 * kr - car.a1 * kf, car.a1**2 * kf + car.a2**2 * kr]])
    M = np.diag([car.m, car.Iy])
    w2, vec = scipy.linalg.eigh(K, M)
    heave_share = vec[0] ** 2 * car.m / (vec[0] ** 2 * car.m + vec[1] ** 2 * car.Iy)
    bounce = int(np.argmax(heave_share))
    hz = np.sqrt(w2) / (2 * np.pi)
    return {"front_hz": math.sqrt(kf / (car.m * car.a2 / L)) / (2 * math.pi),
            "rear_hz": math.sqrt(kr / (car.m * car.a1 / L)) / (2 * math.pi),
            "bounce_hz": float(hz[bounce]), "pitch_hz": float(hz[1 - bounce]), "front_rate": kf, "rear_rate": kr}


def olley_criteria(car, *, roll_hz: float | None = None) -> list[dict]:
    """Olley's flat-ride rules for the bicycle car, as given by Gillespie (1992).

    Parameters
    ----------
    car : BicycleCar
    roll_hz : float, optional
        Roll frequency [Hz] of the full car, for rule 4 (reported, not judged: "approximately equal").

    Returns
    -------
    list of dict
        One entry per rule with ``rule``, ``value``, ``limit`` and ``met`` (None for rule 4):

        1. the front ride rate at least 30 % lower than the rear (``Kf / Kr <= 0.7``), or the spring centre at least
           6.5 % of the wheelbase behind the CG (``-x_e / L >= 0.065``, with the ride rates);
        2. the bounce frequency below 1.2 times the pitch frequency;
        3. neither bounce nor pitch frequency above 1.3 Hz;
        4. the roll frequency about equal to the bounce and pitch frequencies (ratio roll / bounce reported).

    References
    ----------
    Gillespie (1992), ch. 5, "Olley's criteria"; Jazar & Marzbani (2024), ch. 13 and p. 35 (Olley's flat ride).
    """
    car = _check_car(car)
    f = ride_frequencies(car)
    L = car.a1 + car.a2
    kf, kr = f["front_rate"], f["rear_rate"]
    centre_behind = -(car.a1 * kf - car.a2 * kr) / (kf + kr) / L
    ratio = f["bounce_hz"] / f["pitch_hz"]
    top = max(f["bounce_hz"], f["pitch_hz"])
    rules = [
        {"rule": "front ride rate <= 0.7 x rear", "value": kf / kr, "limit": OLLEY_RATE_RATIO,
         "met": kf / kr <= OLLEY_RATE_RATIO},
        {"rule": "or spring centre behind the CG >= 6.5 % of the wheelbase", "value": centre_behind,
         "limit": OLLEY_SPRING_CENTRE, "met": centre_behind >= OLLEY_SPRING_CENTRE},
        {"rule": "bounce frequency < 1.2 x pitch frequency", "value": ratio, "limit": OLLEY_BOUNCE_PITCH,
         "met": ratio < OLLEY_BOUNCE_PITCH},
        {"rule": "bounce and pitch frequencies <= 1.3 Hz", "value": top, "limit": OLLEY_MAX_HZ,
         "met": top <= OLLEY_MAX_HZ},
    ]
    if roll_hz is not None:
        rules.append({"rule": "roll frequency ~ bounce frequency (ratio)",
                      "value": positive("roll_hz", roll_hz, "Hz") / f["bounce_hz"], "limit": 1.0, "met": None})
    return rules


def catch_up_time(f_front: float, f_rear: float, delay: float) -> float:
    """Time after the front wheel's impact at which the rear oscillation catches up in phase with the front [s].

    With the front oscillating as ``sin(2 pi f_f t)`` and the rear, started ``delay`` later, as
    ``sin(2 pi f_r (t - delay))``, the phases meet at ``t_c = f_r delay / (f_r - f_f)``.

    Parameters
    ----------
    f_front, f_rear : float
        Front and rear (damped) ride frequencies [Hz], > 0, with ``f_rear > f_front`` (else the rear never catches
        up).
    delay : float
        Wheelbase delay ``L / v`` [s], >= 0.

    References
    ----------
    Jazar & Marzbani (2024), ch. 13 (the rear catching up with the front); Gillespie (1992), ch. 5.
    """
    f_front, f_rear = positive("f_front", f_front, "Hz"), positive("f_rear", f_rear, "Hz")
    delay = nonnegative("delay", delay, "s")
    if f_rear <= f_front:
        raise ParameterError(f"f_rear must be > f_front = {f_front} Hz for the rear to catch up, got {f_rear!r}")
    return f_rear * delay / (f_rear - f_front)


def catch_up_speed(f_front: float, f_rear: float, wheelbase: float, cycles: float = 1.0) -> float:
    """Speed [m/s] at which the rear catches up with the front after ``cycles`` front oscillations.

    ``t_c = cycles / f_f`` in :func:`catch_up_time` gives ``delay = cycles (f_r - f_f) / (f_f f_r)`` and
    ``v = L / delay = L f_f f_r / (cycles (f_r - f_f))``.

    Parameters
    ----------
    f_front, f_rear : float
        Front and rear ride frequencies [Hz], ``f_rear > f_front > 0``.
    wheelbase : float
        ``L = a1 + a2`` [m], > 0.
    cycles : float
        Front cycles before the catch-up [-], > 0 (default 1; Olley's rule of thumb aims at about one).
    """
    f_front, f_rear = positive("f_front", f_front, "Hz"), positive("f_rear", f_rear, "Hz")
    if f_rear <= f_front:
        raise ParameterError(f"f_rear must be > f_front = {f_front} Hz for the rear to catch up, got {f_rear!r}")
    return (positive("wheelbase", wheelbase, "m") * f_front * f_rear
            / (positive("cycles", cycles, "(dimensionless)") * (f_rear - f_front)))


# ------------------------------------------------------------------------------------------ exact linear twin
@dataclass(frozen=True)
class FlatRide:
    """Residual pitch ratio over a speed sweep and the flat-ride speed.

    Attributes
    ----------
    speeds : (n,) speeds [m/s].
    ratio : (n,) residual pitch ratio ``rho(v)`` [-] (see the module docstring).
    speed : flat-ride speed [m/s], the least ``rho`` (golden-section refined for the twin, parabola-refined for
        simulations); ``ratio_min`` its ratio.
    catch_up_cycles : front ride cycles (:func:`ride_frequencies`) after which the rear catches up with the front at
        that speed, ``f_f t_c`` with ``t_c`` of :func:`catch_up_time` (nan when the rear is not the faster end).
    at_end : the least ratio of the sweep lies at one of its ends, so the minimum may lie outside the range.
    """

    speeds: np.ndarray
    ratio: np.ndarray
    speed: float
    ratio_min: float
    catch_up_cycles: float = float("nan")
    at_end: bool = False


def _catch_up_cycles(car, speed) -> float:
    f = ride_frequencies(car)
    if f["rear_hz"] <= f["front_hz"]:
        return float("nan")
    return f["front_hz"] * catch_up_time(f["front_hz"], f["rear_hz"], (car.a1 + car.a2) / speed)


class _Twin:
    """The bicycle car's linear twin prepared for bump responses: state matrices and the pitch and bounce Gramians."""

    def __init__(self, car):
        self.car = _check_car(car)
        lm = LinearModel(car)
        ss = lm.state_space()
        self.A = ss.A
        names = list(ss.inputs)
        self.B = {c: ss.B[:, names.index(f"road_{c}")] for c in ("front", "rear")}
        self.Bv = {c: (ss.B[:, names.index(f"road_rate_{c}")] if f"road_rate_{c}" in names else np.zeros(len(ss.A)))
                   for c in ("front", "rear")}
        states = list(ss.states)
        half = 0.5 * (car.a1 + car.a2)
        pitch = np.zeros(len(states))
        pitch[states.index("pitch")] = half
        heave = np.zeros(len(states))
        heave[states.index("heave")] = 1.0
        self.W_pitch = scipy.linalg.solve_continuous_lyapunov(self.A.T, -np.outer(pitch, pitch))
        self.W_heave = scipy.linalg.solve_continuous_lyapunov(self.A.T, -np.outer(heave, heave))

    def _bump(self, x, corner, height, length, speed):
        """State after the corner crosses a cosine bump (exact, augmented matrix exponential)."""
        n = self.A.shape[0]
        omega = 2 * np.pi * speed / length
        G = np.array([[0.5 * height, -0.5 * height, 0.0], [0.0, 0.0, 0.5 * height * omega]])
        aug = np.zeros((n + 3, n + 3))
        aug[:n, :n] = self.A
        aug[:n, n:] = np.column_stack([self.B[corner], self.Bv[corner]]) @ G
        aug[n + 1, n + 2], aug[n + 2, n + 1] = -omega, omega
        out = expm(aug * (length / speed)) @ np.concatenate([x, [1.0, 1.0, 0.0]])
        return out[:n]

    def ratio(self, speed, length):
        L = self.car.a1 + self.car.a2
        x = np.zeros(self.A.shape[0])
        if L <= length:
            raise ParameterError(f"bump_length must be shorter than the wheelbase {L} m, got {length!r}")
        x = self._bump(x, "front", 1.0, length, speed)
        x = expm(self.A * ((L - length) / speed)) @ x
        x = self._bump(x, "rear", 1.0, length, speed)
        return math.sqrt((x @ self.W_pitch @ x) / (x @ self.W_heave @ x))


def residual_pitch(car, speeds, *, bump_length: float = 0.5) -> np.ndarray:
    """Residual pitch ratio ``rho(v)`` [-] after a cosine bump, from the exact linear twin.

    The front wheel crosses the bump, the car runs free for ``(L - ell)/v``, the rear wheel crosses it, and
    ``rho`` follows from the state at that moment by the Lyapunov (observability) Gramians of the pitch and heave:
    ``int_tr^inf y^2 dt = x(t_r)^T W x(t_r)`` with ``A^T W + W A + c c^T = 0``. Exact for the linear car.

    Parameters
    ----------
    car : BicycleCar
    speeds : array_like
        Speeds [m/s], > 0.
    bump_length : float
        Bump length ``ell`` [m], > 0 and shorter than the wheelbase (default 0.5 m). The height cancels.
    """
    twin = _Twin(car)
    length = positive("bump_length", bump_length, "m")
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if not (np.isfinite(speeds).all() and (speeds > 0).all()):
        raise ParameterError("speeds must be finite numbers > 0 m/s")
    return np.array([twin.ratio(v, length) for v in speeds])


def flat_ride_speed(car, speed_range=(5.0, 60.0), *, bump_length: float = 0.5, grid: int = 121) -> FlatRide:
    """The flat-ride speed: the speed of least residual pitch after a bump, from the exact linear twin.

    Parameters
    ----------
    car : BicycleCar
    speed_range : (float, float)
        Speeds searched [m/s] (default 5-60 m/s).
    bump_length : float
        Bump length [m] (default 0.5 m).
    grid : int
        Log-spaced speeds of the sweep before the golden-section refinement (default 121).

    Returns
    -------
    FlatRide
        The sweep and the refined optimum (the lowest local minimum of the sweep; at a range end when the ratio
        falls towards it).

    References
    ----------
    Jazar & Marzbani (2024), §13.2.
    """
    lo, hi = interval("speed_range", speed_range, "m/s")
    twin = _Twin(car)
    length = positive("bump_length", bump_length, "m")
    speeds = np.geomspace(lo, hi, grid)
    ratio = np.array([twin.ratio(v, length) for v in speeds])
    i = int(np.argmin(ratio))
    a, b = np.log(speeds[max(i - 1, 0)]), np.log(speeds[min(i + 1, grid - 1)])
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = twin.ratio(math.exp(c), length), twin.ratio(math.exp(d), length)
    for _ in range(60):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = twin.ratio(math.exp(c), length)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = twin.ratio(math.exp(d), length)
    best = math.exp(0.5 * (a + b))
    return FlatRide(speeds, ratio, best, twin.ratio(best, length), _catch_up_cycles(car, best), i in (0, grid - 1))


def pitch_response(car, speed: float, *, bump_length: float = 0.5, height: float = 0.02, duration: float = 4.0,
                   dt: float = 5e-4) -> tuple[np.ndarray, np.ndarray]:
    """Pitch-induced corner motion ``L theta / 2`` [m] of the linear twin after a cosine bump (front, then rear).

    Parameters
    ----------
    car : BicycleCar
    speed : float
        Speed [m/s], > 0.
    bump_length, height : float
        Bump length and height [m], > 0.
    duration : float
        Time after the front wheel meets the bump [s], > 0.
    dt : float
        Output step [s], > 0; the road is held constant over each step (zero-order hold), so the response is exact
        to ``O(dt)`` (the residual ratio of :func:`residual_pitch` is exact).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Times [s] and ``L theta / 2`` [m].
    """
    car = _check_car(car)
    speed = positive("speed", speed, "m/s")
    bump_length = positive("bump_length", bump_length, "m")
    height = positive("height", height, "m")
    duration = positive("duration", duration, "s")
    dt = positive("dt", dt, "s")
    ss = LinearModel(car).state_space()
    names = list(ss.inputs)
    t = np.linspace(0.0, duration, int(round(duration / dt)) + 1)
    step = t[1] - t[0]
    omega = 2 * np.pi * speed / bump_length
    u = np.zeros((t.size, len(names)))
    for corner, delay in (("front", 0.0), ("rear", (car.a1 + car.a2) / speed)):
        tau = t - delay
        on = (tau >= 0) & (tau <= bump_length / speed)
        u[on, names.index(f"road_{corner}")] = 0.5 * height * (1 - np.cos(omega * tau[on]))
        if f"road_rate_{corner}" in names:
            u[on, names.index(f"road_rate_{corner}")] = 0.5 * height * omega * np.sin(omega * tau[on])
    phi = expm(ss.A * step)
    gamma = np.linalg.solve(ss.A, (phi - np.eye(len(phi))) @ ss.B)
    pitch = list(ss.states).index("pitch")
    x = np.zeros(len(phi))
    theta = np.empty(t.size)
    for k in range(t.size):
        theta[k] = x[pitch]
        x = phi @ x + gamma @ u[k]
    return t, 0.5 * (car.a1 + car.a2) * theta


# ----------------------------------------------------------------------------------------------- simulation
def simulated_residual_pitch(car, speeds, *, bump_length: float = 0.5, height: float = 0.02, start: float = 0.5,
                             settle: float | None = None, timestep: float | None = None) -> FlatRide:
    """Residual pitch ratio measured on MuJoCo runs over a cosine bump at each speed (nonlinear elements included).

    Each speed is one :class:`vv_mujoco.Simulator` run over ``CosineBump(height, bump_length, start)``; the ratio
    integrates ``(L theta/2)^2`` and ``z^2`` (trapezoid) from the time the rear wheel leaves the bump to the end of
    the record. The car's dampers may be nonlinear (:class:`vv_mujoco.Damper`: asymmetric, digressive; §13.3), in
    which case the ratio depends on the height too.

    Parameters
    ----------
    car : BicycleCar
    speeds : array_like
        Speeds [m/s], > 0.
    bump_length, height, start : float
        Bump length [m], height [m] and start ahead of the front wheel [m] (defaults 0.5, 0.02, 0.5 m).
    settle : float, optional
        Record after the rear wheel leaves the bump [s]; default 12 time constants of the slowest body mode of the
        linear twin (the integrals then miss less than ``e^-24`` of their value).
    timestep : float, optional
        Physics timestep [s] (Simulator default).

    Returns
    -------
    FlatRide
        The sweep and its least ratio, the speed refined by a parabola in ``log v`` through the best point and its
        neighbours (the sweep's own point at an end).

    References
    ----------
    Jazar & Marzbani (2024), §13.3 "Nonlinear Damper".
    """
    from ..roads import CosineBump
    from ..sim import Simulator

    car = _check_car(car)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if not (np.isfinite(speeds).all() and (speeds > 0).all()):
        raise ParameterError("speeds must be finite numbers > 0 m/s")
    L = car.a1 + car.a2
    if settle is None:
        lam = LinearModel(car).eigenvalues()
        settle = 12.0 / float(np.min(-lam.real))
    settle = positive("settle", settle, "s")
    bump = CosineBump(positive("height", height, "m"), positive("bump_length", bump_length, "m"),
                      start=nonnegative("start", start, "m"))
    ratio = np.empty(speeds.size)
    for k, v in enumerate(speeds):
        t_rear = (start + L + bump_length) / v
        trajectory = Simulator(car, bump, v, timestep=timestep).run(t_rear + settle)
        after = trajectory.t >= t_rear
        pitch = trajectory.pitch[after] * 0.5 * L
        heave = trajectory.body_disp[after]
        t = trajectory.t[after]
        ratio[k] = math.sqrt(trapezoid(pitch**2, t) / trapezoid(heave**2, t))
    i = int(np.argmin(ratio))
    best = float(speeds[i])
    if 0 < i < speeds.size - 1:
        x, y = np.log(speeds[i - 1:i + 2]), ratio[i - 1:i + 2]
        coef = np.polyfit(x, y, 2)
        if coef[0] > 0:
            best = float(np.exp(np.clip(-coef[1] / (2 * coef[0]), x[0], x[-1])))
    return FlatRide(speeds, ratio, best, float(ratio[i]), _catch_up_cycles(car, best), i in (0, speeds.size - 1))
