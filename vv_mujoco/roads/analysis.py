"""Analysis of road profiles: the Welch PSD, the International Roughness Index and the ISO 8608 class.

References
----------
ISO 8608:2016, Annex C (road classes); Sayers, M. W. (1995), "On the calculation of International Roughness Index
from longitudinal road profile", Transportation Research Record 1501, 1-12; ASTM E1926 (the Golden Car); Sayers,
Gillespie & Queiroz (1986), World Bank Technical Papers 45 and 46.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from .._checks import ParameterError, integer
from .profiles import Profile
from .spectra import ISO8608_BAND, ISO8608_CLASSES, ISO8608_N0

__all__ = ["IRI_SPEED", "welch_psd", "iri", "iso8608_class"]

IRI_SPEED: float = 80.0 / 3.6
"""Golden Car reference speed [m/s] (80 km/h)."""

_GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}  # [1/s^2], [1/s^2], [1/s], [-]
_IRI_BASE = 0.25  # moving-average base (tyre footprint) [m]
_IRI_LEAD = 11.0  # initialisation length (0.5 s at 80 km/h) [m]
_UNIFORM_RTOL = 1e-4  # relative spacing jitter accepted as a uniform grid


def _uniform_step(profile: Profile, purpose: str) -> float:
    """Return the grid step dx [m] of ``profile``; raise ParameterError if the grid is not uniform."""
    steps = np.diff(profile.x)
    dx = (profile.x[-1] - profile.x[0]) / steps.size
    if np.max(np.abs(steps - dx)) > _UNIFORM_RTOL * dx:
        raise ParameterError(
            f"profile.x must be uniformly spaced for {purpose} (steps from {steps.min()} to {steps.max()} m); "
            "resample explicitly with sampled(profile, x)"
        )
    return float(dx)


def welch_psd(profile: Profile, *, nperseg: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One-sided displacement PSD of the left track by Welch's method (Hann window, 50 % overlap).

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road; use ``profile.track(1)`` for the right track.
    nperseg : int, optional
        Segment length [samples], in [8, len(x)]; default ``max(256, len(x)//8)`` (at most len(x)), i.e. about
        15 averages of 1/8 of the record.

    Returns
    -------
    n : ndarray
        Spatial frequency [cycle/m], from 0 to 1/(2 dx).
    G : ndarray
        PSD [m^3] (m^2 per cycle/m), comparable with :meth:`RoadPSD.psd`.
    """
    dx = _uniform_step(profile, "welch_psd")
    count = profile.x.size
    if nperseg is None:
        nperseg = min(count, max(256, count // 8))
    else:
        nperseg = integer("nperseg", nperseg, 8, count, "samples")
    return scipy.signal.welch(profile.z, fs=1.0 / dx, nperseg=nperseg)


def _golden_car_response(slope: np.ndarray, dt: float, state0: np.ndarray) -> np.ndarray:
    """Suspension-stroke output ``zu' - zs'`` of the Golden Car after each input sample.

    Exact (zero-order-hold) discretisation ``X <- expm(A dt) X + A^-1 (expm(A dt) - I) B s_i``, evaluated in the
    modal coordinates of A: with ``A = W diag(lam) W^-1`` each mode obeys the first-order recursion
    ``q <- exp(lam dt) q + expm1(lam dt)/lam (W^-1 B) s_i``, run by ``scipy.signal.lfilter``.
    """
    k1, k2, c, mu = (_GOLDEN_CAR[key] for key in ("k1", "k2", "c", "mu"))
    a = np.array(
        [[0.0, 1.0, 0.0, 0.0], [-k2, -c, k2, c], [0.0, 0.0, 0.0, 1.0], [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]]
    )
    b = np.array([0.0, 0.0, 0.0, k1 / mu])
    lam, modes = np.linalg.eig(a)
    gain = np.linalg.solve(modes, b) * np.expm1(lam * dt) / lam
    q0 = np.linalg.solve(modes, state0)
    weight = modes[2] - modes[0]
    pole = np.exp(lam * dt)
    drive = slope.astype(complex)
    out = np.zeros(slope.size)
    for j in range(lam.size):
        q, _ = scipy.signal.lfilter([gain[j]], [1.0, -pole[j]], drive, zi=[pole[j] * q0[j]])
        out += (weight[j] * q).real
    return out


def iri(profile: Profile) -> float:
    """International Roughness Index of the left track [m/km] by the Golden Car (ASTM E1926; Sayers 1995).

    Procedure:

    1. Smoothed slope input ``s_i = (z_{i+b} - z_i)/(b dx)``, ``b = max(1, nint(0.25/dx))``: the 0.25 m
       moving average (tyre footprint) and the conversion to slope in one step.
    2. Initial state ``X = [s0, 0, s0, 0]``, ``s0`` the mean slope over the first 11 m (0.5 s at 80 km/h).
    3. Quarter car at 80 km/h, normalised by the sprung mass: K1 = kt/ms = 653 1/s^2, K2 = ks/ms = 63.3 1/s^2,
       C = cs/ms = 6.0 1/s, U = mu/ms = 0.15; state ``[zs', zs'', zu', zu'']`` in slope units,

       .. math::

           \\dot X = \\begin{bmatrix} 0&1&0&0\\\\ -K_2&-C&K_2&C\\\\ 0&0&0&1\\\\
           K_2/U & C/U & -(K_1+K_2)/U & -C/U \\end{bmatrix} X + \\begin{bmatrix}0\\\\0\\\\0\\\\K_1/U\\end{bmatrix} s,

       stepped exactly over ``dt = dx/v`` with ``expm(A dt)`` (input held over each step).
    4. ``IRI = 1000 mean_i |zu' - zs'|`` (average rectified suspension slope), in m/km.

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road, longer than the 0.25 m base; use ``profile.track(1)`` for the right track.

    Returns
    -------
    float
        IRI [m/km] (= mm/m) over the whole profile.

    References
    ----------
    Sayers (1995), TRR 1501; ASTM E1926; World Bank Technical Papers 45/46 (1986).
    """
    dx = _uniform_step(profile, "iri")
    z = profile.z
    base = max(1, math.floor(_IRI_BASE / dx + 0.5))  # rounds half up, like Sayers' FORTRAN NINT
    if z.size <= base:
        raise ParameterError(f"profile.length must exceed the IRI base {_IRI_BASE} m, got {profile.length} m")
    lead = min(math.floor(_IRI_LEAD / dx + 0.5), z.size - 1)
    s0 = (z[lead] - z[0]) / (lead * dx)
    slope = (z[base:] - z[:-base]) / (base * dx)
    stroke = _golden_car_response(slope, dx / IRI_SPEED, np.array([s0, 0.0, s0, 0.0]))
    return 1000.0 * float(np.mean(np.abs(stroke)))


def _iso_class(gd_n0: float) -> str:
    """Return the ISO 8608 letter whose range [mean/2, 2 mean) holds ``gd_n0`` [m^3] (A open below, H above)."""
    for letter, mean in ISO8608_CLASSES.items():
        if gd_n0 < 2.0 * mean:
            return letter
    return "H"


def iso8608_class(profile: Profile) -> tuple[str, float]:
    """ISO 8608 class of a profile from a w = 2 fit of its Welch PSD.

    The Welch estimate (:func:`welch_psd`) gives per-bin values ``G_i (n_i/n0)^2``; they are averaged in
    1/3-octave bands about ``n0 2^(k/3)``, and the least-squares fit of ``log Gd(n0)`` with slope fixed at
    -2 over those bands is their mean log:

    .. math:: \\log \\hat G_d(n_0) = \\frac{1}{K}\\sum_{k} \\log \\Big\\langle G_i (n_i/n_0)^2 \\Big\\rangle_{k}

    over the standard band 0.011-2.83 cycle/m, cut to what the record resolves (from 4 Welch bins up to the
    Nyquist frequency). The class is the one whose range [mean/2, 2 mean) holds the estimate.

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road (left track).

    Returns
    -------
    letter : str
        "A" to "H".
    gd_n0 : float
        Fitted ``Gd(n0)`` [m^3].
    """
    n, g = welch_psd(profile)
    inside = (n >= max(ISO8608_BAND[0], 4.0 * n[1])) & (n <= min(ISO8608_BAND[1], n[-1]))
    if not inside.any():
        raise ParameterError(
            f"profile resolves no part of {ISO8608_BAND} cycle/m (it resolves {4.0 * n[1]}-{n[-1]} cycle/m); "
            "use a longer or finer record"
        )
    scaled = g[inside] * (n[inside] / ISO8608_N0) ** 2
    band = np.round(3.0 * np.log2(n[inside] / ISO8608_N0)).astype(int)
    _, index = np.unique(band, return_inverse=True)
    band_mean = np.bincount(index, weights=scaled) / np.bincount(index)
    gd_n0 = float(np.exp(np.mean(np.log(band_mean))))
    return _iso_class(gd_n0), gd_n0
