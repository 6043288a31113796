"""Natural and invariant frequencies of the quarter car (Jazar & Marzbani 2024, §9.4).

With an undamped tire (``ct = 0``) every response of the quarter car to the road is a bilinear function of the
suspension damping: at ``s = i w``,

.. math:: H(\\omega; c_s) = \\frac{N_0(\\omega) + i \\omega c_s N_1(\\omega)}{P(\\omega) + i \\omega c_s R(\\omega)},
          \\qquad P = m_s m_u \\omega^4 - (m_s (k_s + k_t) + m_u k_s)\\omega^2 + k_s k_t,
          \\quad R = k_t - (m_s + m_u)\\omega^2,

with real ``N0, N1, P, R``, so

.. math:: |H|^2 = \\frac{N_0^2 + \\omega^2 c_s^2 N_1^2}{P^2 + \\omega^2 c_s^2 R^2}

is independent of ``cs`` exactly where ``N0^2 R^2 = N1^2 P^2``: where the undamped response ``|N0/P|`` (``cs = 0``)
equals the locked one ``|N1/R|`` (``cs -> inf``). These are the invariant frequencies; every FRF of the family
``cs in [0, inf)`` passes through the same point there. For the body (displacement and acceleration) they are the
tire-wheel frequency ``sqrt(kt/mu)``, where ``|X_s/Y| = mu/ms``, and the two roots of
``ms mu w^4 - (ms kt + 2 (ms + mu) ks) w^2 + 2 ks kt = 0``; for the suspension travel the single frequency
``sqrt(kt/(ms + mu))`` of the locked car (``R = 0``).

With a damped tire the three conditions of cs-independence are not met together, so :func:`invariant_frequencies`
refuses ``ct > 0``.

References
----------
Jazar & Marzbani (2024), §9.4 "Natural and Invariant Frequencies" (text not in the available seed; the method,
equating the ``cs = 0`` and ``cs -> inf`` responses, is the standard one, e.g. for the 1/8 car's invariant point
``r = sqrt(2)``); transfer functions from eq. 5.14. Natural-frequency approximations: T. D. Gillespie (1992),
*Fundamentals of Vehicle Dynamics*, SAE, ch. 5 (ride rate ``ks kt/(ks + kt)``, wheel hop ``sqrt((ks + kt)/mu)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as poly

from .._checks import ParameterError, array, nonnegative, one_of
from ..params import QuarterCar

__all__ = ["INVARIANT_OUTPUTS", "InvariantPoint", "natural_frequencies", "invariant_frequencies", "family_magnitude"]

INVARIANT_OUTPUTS = ("body_disp", "body_accel", "wheel_disp", "wheel_accel", "suspension_travel", "tire_deflection",
                     "tire_force")
"""Outputs accepted by :func:`invariant_frequencies` (names as in :class:`vv_mujoco.LinearModel`)."""


@dataclass(frozen=True)
class InvariantPoint:
    """A frequency at which ``|H|`` of an output does not depend on the suspension damping.

    Attributes
    ----------
    output : str
        Output name.
    freq_hz : float
        Invariant frequency [Hz].
    magnitude : float
        The common ``|H|`` there, in the output's unit per metre of road ([m/m], [(m/s^2)/m], [N/m]).
    kind : str
        ``"crossing"`` (``|N0/P| = |N1/R|``, both finite) or ``"locked"`` (``R = 0`` and ``N1 = 0``: the travel,
        whose locked response is identically zero, is invariant where the locked car resonates).
    """

    output: str
    freq_hz: float
    magnitude: float
    kind: str


def _check_car(car) -> QuarterCar:
    if not isinstance(car, QuarterCar):
        raise ParameterError(f"car must be a vv_mujoco.QuarterCar, got {type(car).__name__}")
    return car


def natural_frequencies(car) -> dict:
    """Natural frequencies of the quarter car [Hz], exact and in the usual approximations.

    Parameters
    ----------
    car : QuarterCar

    Returns
    -------
    dict
        ``body_hz`` and ``wheel_hz``: undamped 2-DOF frequencies, roots of
        ``w^4 - ((1 + eps) ws^2 + wu^2) w^2 + ws^2 wu^2 = 0`` with ``eps = ms/mu``, ``ws^2 = ks/ms``,
        ``wu^2 = kt/mu`` (Jazar & Marzbani 2024, ch. 3 key symbols, §9.4);
        ``locked_hz``: the suspension locked (``cs -> inf``), ``sqrt(kt/(ms + mu))``;
        ``sprung_hz``: ``ws = sqrt(ks/ms)``; ``unsprung_hz``: ``wu = sqrt(kt/mu)`` (wheel on its tire, body held);
        ``ride_hz``: ``sqrt(RR/ms)`` with the ride rate ``RR = ks kt/(ks + kt)``; ``wheel_hop_hz``:
        ``sqrt((ks + kt)/mu)`` (Gillespie 1992, ch. 5).
    """
    car = _check_car(car)
    ms, mu, ks, kt = car.ms, car.mu, car.ks, car.kt
    ws2, wu2, eps = ks / ms, kt / mu, ms / mu
    b = (1 + eps) * ws2 + wu2
    root = np.sqrt(b * b - 4 * ws2 * wu2)
    hz = lambda w2: float(np.sqrt(w2) / (2 * np.pi))  # noqa: E731
    return {"body_hz": hz(2 * ws2 * wu2 / (b + root)), "wheel_hz": hz((b + root) / 2), "locked_hz": hz(kt / (ms + mu)),
            "sprung_hz": hz(ws2), "unsprung_hz": hz(wu2), "ride_hz": hz(ks * kt / (ks + kt) / ms),
            "wheel_hop_hz": hz((ks + kt) / mu)}


def _polynomials(car, output):
    """``(N0, N1, P, R, power)`` as polynomials in ``u = w^2`` (numpy.polynomial order) for ``output``; the response
    magnitude carries a further factor ``w^power`` (2 for accelerations)."""
    ms, mu, ks, kt = car.ms, car.mu, car.ks, car.kt
    P = np.array([ks * kt, -(ms * (ks + kt) + mu * ks), ms * mu])
    R = np.array([kt, -(ms + mu)])
    base = output.replace("_accel", "_disp")
    N = {
        "body_disp": (np.array([kt * ks]), np.array([kt])),
        "wheel_disp": (np.array([kt * ks, -kt * ms]), np.array([kt])),
        "suspension_travel": (np.array([0.0, kt * ms]), np.array([0.0])),
        "tire_deflection": (poly.polysub(P, np.array([kt * ks, -kt * ms])), np.array([0.0, -(ms + mu)])),
        "tire_force": (kt * poly.polysub(P, np.array([kt * ks, -kt * ms])), np.array([0.0, -kt * (ms + mu)])),
    }[base]
    return N[0], N[1], P, R, (2 if output.endswith("_accel") else 0)


def family_magnitude(car, output: str, freqs_hz, cs: float) -> np.ndarray:
    """``|H|`` of ``output`` at suspension damping ``cs`` from the bilinear form of the module docstring.

    Parameters
    ----------
    car : QuarterCar
        The quarter car (its own ``cs`` is replaced); the tire must be undamped (``ct = 0``).
    output : str
        One of :data:`INVARIANT_OUTPUTS`.
    freqs_hz : array_like
        Frequencies [Hz], > 0.
    cs : float
        Suspension damping [N s/m], >= 0; ``math.inf`` gives the locked suspension ``|N1/R|`` exactly (no finite
        damping of a valid :class:`~vv_mujoco.QuarterCar` reaches it).

    Returns
    -------
    numpy.ndarray
        ``|H|`` in the output's unit per metre of road, one per frequency.
    """
    car = _check_car(car)
    output = one_of("output", output, set(INVARIANT_OUTPUTS))
    if car.ct > 0:
        raise ParameterError(f"the bilinear damping family needs an undamped tire (ct = 0 N s/m), got ct = {car.ct!r}")
    cs = np.inf if cs == np.inf else nonnegative("cs", cs, "N s/m")
    w = 2 * np.pi * array("freqs_hz", freqs_hz, "Hz", ndims=(1,), low=0.0, strict=True, nonempty=True)
    n0, n1, P, R, power = (poly.polyval(w * w, c) if isinstance(c, np.ndarray) else c
                           for c in _polynomials(car, output))
    if np.isinf(cs):
        return np.abs(n1 / R) * w**power
    return np.abs((n0 + 1j * w * cs * n1) / (P + 1j * w * cs * R)) * w**power


def invariant_frequencies(car, output: str = "body_accel") -> list[InvariantPoint]:
    """Frequencies where ``|H|`` of ``output`` is the same for every suspension damping ``cs >= 0``.

    Parameters
    ----------
    car : QuarterCar
        The quarter car (its ``cs`` is irrelevant); the tire must be undamped (``ct = 0``).
    output : str
        One of :data:`INVARIANT_OUTPUTS`.

    Returns
    -------
    list of InvariantPoint
        Ascending in frequency (``w = 0``, the static limit, excluded).

    Notes
    -----
    Solves ``N0(u) R(u) = +-N1(u) P(u)`` for ``u = w^2 > 0`` (the factors of ``N0^2 R^2 - N1^2 P^2``; see the
    module docstring) in the scaled variable ``u mu / kt``, keeping real positive roots once. The magnitude is
    ``w^p |N0/P|``, or ``w^p |N1/R|`` where ``P = 0``.

    Raises
    ------
    ParameterError
        If ``car`` is not a QuarterCar, ``ct > 0``, or ``output`` is unknown.

    References
    ----------
    Jazar & Marzbani (2024), §9.4.
    """
    car = _check_car(car)
    output = one_of("output", output, set(INVARIANT_OUTPUTS))
    if car.ct > 0:
        raise ParameterError(f"invariant frequencies need an undamped tire (ct = 0 N s/m), got ct = {car.ct!r}: with "
                             "tire damping |H| is not independent of cs at any frequency")
    n0, n1, P, R, power = _polynomials(car, output)
    u_ref = car.kt / car.mu
    scale = u_ref ** np.arange(4)  # polynomials in v = u / u_ref: coefficients of one order of magnitude
    n0, n1, P, R = (c * scale[: c.size] for c in (n0, n1, P, R))
    keep = []
    for sign in (1.0, -1.0):  # N0^2 R^2 - N1^2 P^2 = (N0 R - N1 P)(N0 R + N1 P): no squared (double) roots
        G = poly.polysub(poly.polymul(n0, R), sign * poly.polymul(n1, P))
        G = np.where(np.abs(G) <= 1e-12 * np.abs(G).max(), 0.0, G) if np.abs(G).max() > 0 else G
        G = np.trim_zeros(G, "b")
        for r in poly.polyroots(G) if G.size > 1 else []:
            v = float(r.real)
            if abs(r.imag) > 1e-9 * max(abs(r), 1.0) or v <= 1e-12:
                continue
            if all(abs(v - k) > 1e-9 * v for k in keep):
                keep.append(v)
    points = []
    for v in sorted(keep):
        p, rr = poly.polyval(v, P), poly.polyval(v, R)
        a0, a1 = poly.polyval(v, n0), poly.polyval(v, n1)
        w = np.sqrt(v * u_ref)
        locked = abs(a1) <= 1e-9 * (abs(a0) + 1e-300) and abs(rr) <= 1e-9 * abs(p)
        value = abs(a0 / p) if abs(p) > 1e-9 * np.abs(P).max() else abs(a1 / rr)
        points.append(InvariantPoint(output, float(w / (2 * np.pi)), float(value * w**power),
                                     "locked" if locked else "crossing"))
    return points
