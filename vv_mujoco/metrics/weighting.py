"""ISO 2631-1 frequency weightings: their analog definition, the digital filters, and filtering a sampled signal.

* :data:`WEIGHTINGS` (:class:`Weighting`): the weighting parameters of ISO 2631-1:1997 Annex A, Table A.1 (identical
  to ISO 8041-1:2017 Table 3); Wb is the rail weighting of ISO 2631-4.
* :func:`weighting_response`, :func:`weighting_magnitude`: the analog transfer function (ISO 2631-1 Annex A;
  ISO 8041-1 Formulae 1-5).
* :func:`weighting_sos`: the digital filter for a sampling rate fs >= 250 Hz, as second-order sections;
  :func:`weighted` filters a record with it, and :class:`ChunkFilter` steps it a block of samples at a time (the
  Gymnasium environments run it at the physics rate).

References
----------
ISO 2631-1:1997, *Mechanical vibration and shock - Evaluation of human exposure to whole-body vibration - Part 1:
General requirements*, Annex A; ISO 8041-1:2017, *Human response to vibration - Measuring instrumentation*, Table 3,
Formulae 1-5 and Annex B (weighting factors at the one-third-octave centres).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
import scipy.signal

from .._checks import ParameterError, array, integer, positive

__all__ = ["MIN_FILTER_FS", "WEIGHTINGS", "ChunkFilter", "Weighting", "sampling_rate", "weighted",
           "weighting_magnitude", "weighting_response", "weighting_sos"]

MIN_FILTER_FS = 250.0
"""Lowest sampling rate [Hz] of the digital weighting filters (their error against the analog weighting at this
rate is stated in :func:`weighting_sos`)."""
_Q_BAND = 1.0 / math.sqrt(2.0)  # Q1 = Q2 of the band-limiting high- and low-pass
_FIT_POINTS = 600  # frequencies of the least-squares fit of the digital filter's zeros
_FIT_OUT_OF_BAND = 0.01  # relative fit weight above the band-limiting corner f2


# --- weightings ------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Weighting:
    """Parameters of one ISO 2631-1 / ISO 8041-1 frequency weighting (frequencies [Hz], Q and K dimensionless).

    ``f1``, ``f2``: band-limiting high-pass and low-pass corners (Q1 = Q2 = 1/sqrt(2)); ``f3``, ``f4``, ``q4``:
    acceleration-velocity transition; ``f5``, ``q5``, ``f6``, ``q6``: upward step; ``k``: gain. An infinite
    frequency collapses its stage to 1 (``q`` is then unused, stored as NaN).
    """

    name: str
    use: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    k: float = 1.0


_INF, _NAN = math.inf, math.nan
# ISO 2631-1:1997 Table A.1 / ISO 8041-1:2017 Table 3 (phonometry's _WEIGHTINGS table and
# Chrono's ChISO2631_1_Wk/Wd/Wf agree). Wb is the rail weighting of ISO 2631-4.
WEIGHTINGS: dict[str, Weighting] = {
    w.name: w
    for w in (
        Weighting("k", "seat z (vertical): comfort and health", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
        Weighting("d", "seat x, y (horizontal): comfort and health", 0.4, 100.0, 2.0, 2.0, 0.63, _INF, _NAN, _INF, _NAN),
        Weighting("f", "z, motion sickness", 0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
        Weighting("c", "seat-back x", 0.4, 100.0, 8.0, 8.0, 0.63, _INF, _NAN, _INF, _NAN),
        Weighting("e", "rotational (roll, pitch, yaw)", 0.4, 100.0, 1.0, 1.0, 0.63, _INF, _NAN, _INF, _NAN),
        Weighting("j", "recumbent, head x", 0.4, 100.0, _INF, _INF, _NAN, 3.75, 0.91, 5.32, 0.91),
        Weighting("b", "rail vehicles z (ISO 2631-4)", 0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024),
    )
}


def _weighting(name) -> Weighting:
    """The :class:`Weighting` called ``name`` ("k" or "Wk", any case); raise ParameterError otherwise."""
    key = name.lower().removeprefix("w") if isinstance(name, str) else None
    if key not in WEIGHTINGS:
        raise ParameterError(f"weighting must be one of {sorted(WEIGHTINGS)} (or 'Wk', 'Wd', ...), got {name!r}")
    return WEIGHTINGS[key]


def _analog_sections(w: Weighting) -> list[tuple[np.ndarray, np.ndarray]]:
    """The analog stages as (numerator, denominator) polynomials in s (highest power first); the gain K is in the
    low-pass stage.

    Hh = s^2 / (s^2 + w1/Q1 s + w1^2); Hl = w2^2 / (s^2 + w2/Q2 s + w2^2);
    Ht = K w4^2 (1 + s/w3) / (s^2 + w4/Q4 s + w4^2); Hs = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2),
    the last being ISO's ``(1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) (w5/w6)^2`` multiplied out.
    """
    two_pi = 2.0 * math.pi
    w1, w2 = two_pi * w.f1, two_pi * w.f2
    sections = [(np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / _Q_BAND, w1 * w1])),
                (np.array([w.k * w2 * w2]), np.array([1.0, w2 / _Q_BAND, w2 * w2]))]
    if math.isfinite(w.f4):
        w4 = two_pi * w.f4
        num = [w4 * w4] if math.isinf(w.f3) else [w4 * w4 / (two_pi * w.f3), w4 * w4]
        sections.append((np.array(num), np.array([1.0, w4 / w.q4, w4 * w4])))
    if math.isfinite(w.f5):
        w5, w6 = two_pi * w.f5, two_pi * w.f6
        sections.append((np.array([1.0, w5 / w.q5, w5 * w5]), np.array([1.0, w6 / w.q6, w6 * w6])))
    return sections


def _section_response(section, s: np.ndarray) -> np.ndarray:
    b, a = section
    return np.polyval(b, s) / np.polyval(a, s)


def weighting_response(freq_hz, name: str = "k") -> np.ndarray:
    """Complex frequency response H(j 2 pi f) of an ISO 2631-1 weighting, from the analog definition.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies [Hz], finite and > 0.
    name : str
        Weighting: "k" (Wk, vertical), "d" (Wd, horizontal), "f" (Wf, motion sickness), "c", "e", "j" or "b";
        "Wk" etc. are accepted too.

    Returns
    -------
    numpy.ndarray
        H(j 2 pi f) [dimensionless], complex, the shape of ``freq_hz``.

    Notes
    -----
    With s = j 2 pi f and w_i = 2 pi f_i (ISO 2631-1:1997 Annex A; ISO 8041-1:2017 Formulae 1-5):

    .. math::

        H = H_h H_l H_t H_s,\\quad
        H_h = \\frac{1}{1 + \\frac{w_1}{Q_1 s} + (\\frac{w_1}{s})^2},\\quad
        H_l = \\frac{1}{1 + \\frac{s}{Q_2 w_2} + (\\frac{s}{w_2})^2},

        H_t = K \\frac{1 + s/w_3}{1 + \\frac{s}{Q_4 w_4} + (\\frac{s}{w_4})^2},\\quad
        H_s = \\frac{1 + \\frac{s}{Q_5 w_5} + (\\frac{s}{w_5})^2}{1 + \\frac{s}{Q_6 w_6} + (\\frac{s}{w_6})^2}
              (\\frac{w_5}{w_6})^2,

    with Q1 = Q2 = 1/sqrt(2); an infinite f_i collapses its stage to 1.
    """
    w = _weighting(name)
    f = _frequencies(freq_hz)
    s = 2j * math.pi * f
    h = np.ones_like(s)
    for section in _analog_sections(w):
        h = h * _section_response(section, s)
    return h


def weighting_magnitude(freq_hz, name: str = "k") -> np.ndarray:
    """Weighting factor |W(f)| of an ISO 2631-1 weighting, from the analog definition.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies [Hz], finite and > 0.
    name : str
        Weighting name, see :func:`weighting_response`.

    Returns
    -------
    numpy.ndarray
        |H(j 2 pi f)| [dimensionless], e.g. 1.054 for Wk at the 6.31 Hz band centre (ISO 8041-1 Table B.8).
    """
    return np.abs(weighting_response(freq_hz, name))


def _frequencies(freq_hz) -> np.ndarray:
    return array("freq_hz", freq_hz, "Hz", low=0.0, strict=True, nonempty=True)


def sampling_rate(fs, minimum: float = 0.0) -> float:
    """Return the sampling rate ``fs`` [Hz] as a float; raise unless it is finite, > 0 and >= ``minimum`` (the
    digital weighting filters need :data:`MIN_FILTER_FS`)."""
    x = positive("fs", fs, "Hz")
    if x < minimum:
        raise ParameterError(f"fs must be a finite number >= {minimum:g} Hz for the digital weighting filters, "
                             f"got {fs!r}")
    return x


def weighting_sos(fs: float, name: str = "k") -> np.ndarray:
    """Digital ISO 2631-1 weighting filter for signals sampled at ``fs``, as second-order sections.

    Parameters
    ----------
    fs : float
        Sampling rate [Hz], >= 250 (:data:`MIN_FILTER_FS`).
    name : str
        Weighting name, see :func:`weighting_response`.

    Returns
    -------
    numpy.ndarray
        (n_sections, 6) array for :func:`scipy.signal.sosfilt`; a fresh copy on each call.

    Raises
    ------
    ParameterError
        For an unknown weighting or fs < 250 Hz.
    RuntimeError
        If the designed filter has a pole on or outside the unit circle (never for the tabulated weightings).

    Notes
    -----
    Design from the analog transfer function (:func:`weighting_response`), better than the bilinear transform
    (which, even pre-warped per stage, is 1.4 % off at 80 Hz for fs = 1 kHz and 26 % at fs = 250 Hz):

    1. Poles by the matched z-transform, z_p = exp(s_p / fs): exact pole frequencies and damping, always stable.
    2. The band-limiting high-pass keeps its double zero at z = 1 (exact rejection of DC); the low-pass and the
       next stage (the transition, or the step of Wj) share one free 4th-order numerator, and a remaining
       upward step has a free 2nd-order one.
    3. The free numerator coefficients minimise the weighted complex error
       sum |(B(z)/A(z) - H(j 2 pi f)) / H(j 2 pi f)|^2 over 600 log-spaced frequencies from f1/16 to 0.45 fs, a
       linear least-squares problem; above f2 the weight drops to 1 %.

    Measured against the analog |W| over 0.5-80 Hz: Wk, Wd, Wc, We and Wb within 0.51 % at fs = 250 Hz, 0.03 %
    at 1 kHz and 0.06 % at 4 kHz, the phase within 1.3 deg at 250 Hz and 0.03 deg at 1 kHz; Wf within 0.005 %
    over 0.02-2 Hz at any fs >= 250 Hz. Wj, flat up to its 100 Hz corner, is 7 % low at 80 Hz (2 % at 63 Hz)
    for fs = 250 Hz and within 0.35 % from fs = 400 Hz.
    """
    w = _weighting(name)
    rate = sampling_rate(fs, MIN_FILTER_FS)
    return _design_sos(w.name, rate).copy()


@lru_cache(maxsize=64)
def _design_sos(name: str, fs: float) -> np.ndarray:
    w = WEIGHTINGS[name]
    sections = _analog_sections(w)
    f = np.geomspace(w.f1 / 16.0, 0.45 * fs, _FIT_POINTS)
    s = 2j * math.pi * f
    zinv = np.exp(-s / fs)  # z^-1 on the unit circle
    weight = np.where(f <= w.f2, 1.0, _FIT_OUT_OF_BAND)
    # stages fitted together, with the zeros each group keeps: the high-pass (double zero at z = 1), the low-pass
    # with the next stage, and the upward step if one is left
    groups = [(sections[:1], [1.0, 1.0]), (sections[1:3], [])] + ([(sections[3:], [])] if sections[3:] else [])
    zeros, poles, gain = [], [], 1.0
    for group, fixed in groups:
        target = np.ones_like(s)
        ratio = np.ones_like(s)  # fixed zeros over poles, as functions of z^-1
        for section in group:
            target = target * _section_response(section, s)
            for p in np.exp(np.roots(section[1]) / fs):
                poles.append(p)
                ratio = ratio / (1.0 - p * zinv)
        for z0 in fixed:
            ratio = ratio * (1.0 - z0 * zinv)
        n_free = 2 * len(group) - len(fixed) + 1
        basis = np.stack([zinv**i for i in range(n_free)], axis=1) * (ratio * weight / np.abs(target))[:, None]
        rhs = target * weight / np.abs(target)
        coef = np.linalg.lstsq(np.vstack([basis.real, basis.imag]), np.concatenate([rhs.real, rhs.imag]),
                               rcond=None)[0]
        zeros.extend(fixed)
        zeros.extend(np.roots(coef) if n_free > 1 else [])
        gain *= coef[0]
    sos = scipy.signal.zpk2sos(np.array(zeros), np.array(poles), gain)
    radius = max(np.abs(np.roots(np.r_[1.0, row[4:]])).max() for row in sos)
    if not radius < 1.0:
        raise RuntimeError(f"the W{name} filter designed for fs = {fs:g} Hz is unstable (pole radius {radius:.9f})")
    sos.setflags(write=False)
    return sos


def weighted(signal, fs: float, name: str = "k") -> np.ndarray:
    """Frequency-weighted time history a_w(t): ``signal`` filtered by :func:`weighting_sos` from rest.

    Parameters
    ----------
    signal : array_like
        (nt,) or (nt, n) acceleration [m/s^2], finite, sampled at ``fs``; filtered along the first axis.
    fs : float
        Sampling rate [Hz], >= 250.
    name : str
        Weighting name, see :func:`weighting_response`.

    Returns
    -------
    numpy.ndarray
        a_w(t) [m/s^2], same shape. The filter starts at rest, so the first seconds carry its transient (the
        0.4 Hz high-pass of Wk and Wd settles to 1e-4 in about 5 s); discard them with ``skip`` in the metrics.
    """
    x = array("signal", signal, "m/s^2", ndims=(1, 2), nonempty=True)
    return scipy.signal.sosfilt(weighting_sos(fs, name), x, axis=0)


# --- stepping a filter by blocks --------------------------------------------------------------------------------------


def _cascade(sos: np.ndarray):
    """State space (A, B, C, D) of second-order sections in series (``y[k] = C x[k] + D u[k]``)."""
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for row in sos:
        a2, b2, c2, d2 = scipy.signal.tf2ss(row[:3], row[3:])
        n1, n2 = A.shape[0], a2.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [b2 @ C, a2]])
        B = np.vstack([B, b2 @ D])
        C = np.hstack([d2 @ C, c2])
        D = d2 @ D
    return A, B, C, D


class ChunkFilter:
    """A digital filter given as SOS, advanced ``steps`` samples per call.

    ``F @ [u; x] = [y; x_next]`` with ``u`` the ``steps`` inputs and ``x`` the filter state; the state starts at
    rest (zero), like :func:`scipy.signal.sosfilt`.

    Parameters
    ----------
    sos : numpy.ndarray
        (n_sections, 6) second-order sections.
    steps : int
        Samples per call.
    """

    def __init__(self, sos: np.ndarray, steps: int):
        sos = array("sos", sos, "(second-order sections)", ndims=(2,), nonempty=True)
        if sos.shape[1] != 6:
            raise ParameterError(f"sos must have 6 columns (b0, b1, b2, a0, a1, a2), got shape {sos.shape}")
        steps = integer("steps", steps, 1, 10**4, "(samples per call)")
        A, B, C, D = _cascade(sos)
        n = A.shape[0]
        powers = [np.eye(n)]
        for _ in range(steps):
            powers.append(A @ powers[-1])
        Ox = np.vstack([C @ powers[j] for j in range(steps)])
        Tu = np.zeros((steps, steps))
        for i in range(steps):
            Tu[i, i] = D[0, 0]
            for j in range(i):
                Tu[i, j] = (C @ powers[i - j - 1] @ B)[0, 0]
        Bx = np.hstack([powers[steps - 1 - j] @ B for j in range(steps)])
        self.matrix = np.block([[Tu, Ox], [Bx, powers[steps]]])
        self.order = n
        self.steps = steps
        # input-normal coordinates: unit covariance of the state for a unit white input (x_n = T x)
        gramian = scipy.linalg.solve_discrete_lyapunov(A, B @ B.T)
        self.input_normal = np.linalg.inv(np.linalg.cholesky(0.5 * (gramian + gramian.T)))
