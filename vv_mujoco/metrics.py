"""Ride metrics: ISO 2631-1 frequency weightings and comfort values, and the suspension, tire and actuator metrics
of a simulated ride.

Pure numpy/scipy; this module never imports MuJoCo. Units are SI: accelerations [m/s^2], frequencies [Hz],
times [s], travel [m], forces [N], power [W], energy [J].

* Frequency weighting (ISO 2631-1:1997 Annex A, identical to ISO 8041-1:2017 Table 3 / Formulae 1-5):
  :data:`WEIGHTINGS`, :func:`weighting_response`, :func:`weighting_magnitude` (analog), :func:`weighting_sos`
  (digital, fs >= 250 Hz) and :func:`weighted` (filter a sampled signal).
* Comfort metrics (ISO 2631-1 clause 6): :func:`a_w`, :func:`a_v`, :func:`running_rms`, :func:`mtvv`, :func:`vdv`,
  :func:`crest_factor`, :func:`comfort_reactions` and :func:`comfort_class` (Annex C).
* Vehicle metrics: :func:`travel_rms`, :func:`travel_use`, :func:`bump_stop_engagements`,
  :func:`dynamic_tire_load`, :func:`separation_fraction`, :func:`actuator_power`, :func:`mean_power`,
  :func:`actuator_energy`, and the one-call summary :func:`ride_metrics` of a :class:`~vv_mujoco.sim.Trajectory`.

Signals are sampled uniformly at ``fs`` [Hz]; per-corner arrays have one row per sample and one column per corner.
Sign convention (as in :mod:`vv_mujoco.sim`): suspension travel and actuator force are positive in extension, so
compression is negative travel.

References
----------
ISO 2631-1:1997, *Mechanical vibration and shock - Evaluation of human exposure to whole-body vibration*, Annex A
(weightings), clause 6 (Eqs. 1-5, 10), Annex C.2.3 (comfort reactions); ISO 8041-1:2017 Table 3 and Annex B.
Coefficients and formulas as collected in ``/work/shared/refs/iso.md`` section 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.signal

from ._checks import ParameterError, array, nonnegative, one_of, positive

__all__ = [
    "COMFORT_MULTIPLIERS",
    "COMFORT_REACTIONS",
    "HEALTH_MULTIPLIERS",
    "MIN_FILTER_FS",
    "WEIGHTINGS",
    "Weighting",
    "a_v",
    "a_w",
    "actuator_energy",
    "actuator_power",
    "bump_stop_engagements",
    "comfort_class",
    "comfort_reactions",
    "crest_factor",
    "dynamic_tire_load",
    "mean_power",
    "mtvv",
    "ride_metrics",
    "running_rms",
    "separation_fraction",
    "travel_rms",
    "travel_use",
    "vdv",
    "weighted",
    "weighting_magnitude",
    "weighting_response",
    "weighting_sos",
]

MIN_FILTER_FS = 250.0  # [Hz] lowest sampling rate of the digital weighting filters (refs/iso.md 2.1)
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
# ISO 2631-1:1997 Table A.1 / ISO 8041-1:2017 Table 3, as in refs/iso.md 2.1 (phonometry's _WEIGHTINGS table and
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
    With s = j 2 pi f and w_i = 2 pi f_i (ISO 2631-1 Annex A, ISO 8041-1 Formulae 1-5; refs/iso.md 2.1):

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


def _sampling_rate(fs, minimum: float = 0.0) -> float:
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
    rate = _sampling_rate(fs, MIN_FILTER_FS)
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


# --- comfort metrics -------------------------------------------------------------------------------------------------


def _start(skip, fs: float, n: int) -> int:
    """Index of the first sample at t >= skip; raise unless at least one sample remains."""
    seconds = nonnegative("skip", skip, "s")
    i0 = math.ceil(seconds * fs - 1e-9)
    if i0 >= n:
        raise ParameterError(f"skip must be >= 0 s and shorter than the record ({n / fs:g} s), got {skip!r}")
    return i0


def _weighted_series(signal, fs, weighting) -> tuple[np.ndarray, float]:
    """The 1-D weighted acceleration a_w(t) and fs; ``weighting=None`` takes ``signal`` as already weighted."""
    x = array("signal", signal, "m/s^2", ndims=(1,), nonempty=True)
    if weighting is None:
        return x, _sampling_rate(fs)
    rate = _sampling_rate(fs, MIN_FILTER_FS)
    return scipy.signal.sosfilt(weighting_sos(rate, weighting), x), rate


def a_w(signal, fs: float, weighting: str | None = "k", *, skip: float = 0.0) -> float:
    """Frequency-weighted r.m.s. acceleration, ISO 2631-1 Eq. (1).

    Parameters
    ----------
    signal : array_like
        (nt,) acceleration [m/s^2] sampled at ``fs``.
    fs : float
        Sampling rate [Hz]; >= 250 when a weighting is applied.
    weighting : str or None
        Weighting name (see :func:`weighting_response`), or None when ``signal`` is already weighted.
    skip : float
        Time [s] discarded from the start, after filtering (the filter's transient).

    Returns
    -------
    float
        a_w = [ (1/T) integral_0^T a_w(t)^2 dt ]^(1/2) [m/s^2], the integral as the mean over samples t >= skip.
    """
    x, rate = _weighted_series(signal, fs, weighting)
    x = x[_start(skip, rate, x.size):]
    return float(np.sqrt(np.mean(x * x)))


COMFORT_MULTIPLIERS = (1.0, 1.0, 1.0)  # kx, ky, kz for comfort on the seat surface (ISO 2631-1 8.2.3)
HEALTH_MULTIPLIERS = (1.4, 1.4, 1.0)  # kx, ky, kz for health (ISO 2631-1 7.2.3; phonometry, Chrono GetAW_V)


def a_v(a_wx: float, a_wy: float, a_wz: float, *, k=COMFORT_MULTIPLIERS) -> float:
    """Vibration total value (vector sum of the axes), ISO 2631-1 Eq. (10).

    Parameters
    ----------
    a_wx, a_wy, a_wz : float
        Weighted r.m.s. accelerations of the three axes [m/s^2], >= 0 (Wd for x, y and Wk for z on a seat).
    k : tuple of 3 floats
        Axis multipliers (kx, ky, kz), >= 0: :data:`COMFORT_MULTIPLIERS` (1, 1, 1, the default) or
        :data:`HEALTH_MULTIPLIERS` (1.4, 1.4, 1).

    Returns
    -------
    float
        a_v = sqrt(kx^2 a_wx^2 + ky^2 a_wy^2 + kz^2 a_wz^2) [m/s^2].
    """
    values = [nonnegative(name, v, "m/s^2") for name, v in (("a_wx", a_wx), ("a_wy", a_wy), ("a_wz", a_wz))]
    try:
        multipliers = tuple(k)
    except TypeError:
        raise ParameterError(f"k must be three multipliers (kx, ky, kz) >= 0, got {k!r}") from None
    if len(multipliers) != 3:
        raise ParameterError(f"k must be three multipliers (kx, ky, kz) >= 0, got {k!r}")
    gains = [nonnegative(name, v) for name, v in zip(("kx", "ky", "kz"), multipliers)]
    return float(math.sqrt(sum((g * v) ** 2 for g, v in zip(gains, values))))


def running_rms(signal, fs: float, weighting: str | None = "k", *, tau: float = 1.0,
                method: str = "linear") -> np.ndarray:
    """Running r.m.s. of the weighted acceleration, ISO 2631-1 Eqs. (2) and (3).

    Parameters
    ----------
    signal : array_like
        (nt,) acceleration [m/s^2] sampled at ``fs``.
    fs : float
        Sampling rate [Hz]; >= 250 when a weighting is applied.
    weighting : str or None
        Weighting name, or None when ``signal`` is already weighted.
    tau : float
        Integration time [s], > 0 and at least one sample; ISO 2631-1 recommends 1 s for the MTVV.
    method : str
        "linear" (Eq. 2) or "exponential" (Eq. 3).

    Returns
    -------
    numpy.ndarray
        (nt,) running r.m.s. a_w(t0) [m/s^2] at every sample time t0. Before the record starts the signal counts
        as zero, so the linear value ramps up over the first ``tau``.

    Notes
    -----
    Linear: a_w(t0) = [ (1/tau) integral_{t0-tau}^{t0} a_w(t)^2 dt ]^(1/2), the integral as the sum over the last
    round(tau fs) samples divided by fs. Exponential: a_w(t0) = [ (1/tau) integral_{-inf}^{t0} a_w(t)^2
    exp((t - t0)/tau) dt ]^(1/2), computed exactly for a signal held between samples:
    m_k = alpha m_{k-1} + (1 - alpha) a_k^2 with alpha = exp(-1/(tau fs)). After a steady signal stops, the linear
    value falls to 10 % at 0.99 tau and the exponential one at 2 ln(10) tau = 4.61 tau (ISO 8041-1 Tables 10-11).
    """
    x, rate = _weighted_series(signal, fs, weighting)
    window = positive("tau", tau, "s")
    one_of("method", method, ("linear", "exponential"))
    n = round(window * rate)
    if n < 1:
        raise ParameterError(f"tau must be at least one sample (1/fs = {1.0 / rate:g} s), got {tau!r}")
    square = x * x
    if method == "linear":
        total = np.concatenate([[0.0], np.cumsum(square)])
        ms = (total[1:] - total[np.maximum(np.arange(1, x.size + 1) - n, 0)]) / n
    else:
        alpha = math.exp(-1.0 / (window * rate))
        ms = scipy.signal.lfilter([1.0 - alpha], [1.0, -alpha], square)
    return np.sqrt(np.maximum(ms, 0.0))


def mtvv(signal, fs: float, weighting: str | None = "k", *, tau: float = 1.0, method: str = "linear",
         skip: float = 0.0) -> float:
    """Maximum transient vibration value, ISO 2631-1 Eq. (4): the largest running r.m.s.

    Parameters
    ----------
    signal, fs, weighting, tau, method
        As for :func:`running_rms`.
    skip : float
        Time [s]; only running values at t0 >= skip count (the filter's transient).

    Returns
    -------
    float
        MTVV = max_{t0 >= skip} a_w(t0) [m/s^2].
    """
    values = running_rms(signal, fs, weighting, tau=tau, method=method)
    return float(np.max(values[_start(skip, float(fs), values.size):]))


def vdv(signal, fs: float, weighting: str | None = "k", *, skip: float = 0.0) -> float:
    """Fourth-power vibration dose value, ISO 2631-1 Eq. (5).

    Parameters
    ----------
    signal, fs, weighting, skip
        As for :func:`a_w`.

    Returns
    -------
    float
        VDV = [ integral_0^T a_w(t)^4 dt ]^(1/4) [m/s^1.75], the integral as sum(a^4)/fs over t >= skip.
        A sine of amplitude A over whole periods gives A (3T/8)^(1/4).
    """
    x, rate = _weighted_series(signal, fs, weighting)
    x = x[_start(skip, rate, x.size):]
    return float((np.sum(x**4) / rate) ** 0.25)


def crest_factor(signal, fs: float, weighting: str | None = "k", *, skip: float = 0.0) -> float:
    """Crest factor max|a_w(t)| / a_w (ISO 2631-1 6.2.1; the basic r.m.s. method suffices for <= 9).

    Parameters
    ----------
    signal, fs, weighting, skip
        As for :func:`a_w`.

    Returns
    -------
    float
        Peak over r.m.s. of the weighted signal for t >= skip [dimensionless]; sqrt(2) for a sine.

    Raises
    ------
    ParameterError
        If the weighted signal is identically zero (the ratio is undefined).
    """
    x, rate = _weighted_series(signal, fs, weighting)
    x = x[_start(skip, rate, x.size):]
    rms = math.sqrt(float(np.mean(x * x)))
    if rms == 0.0:
        raise ParameterError("signal must not be identically zero after weighting and skip: the crest factor "
                             "max|a_w| / a_w is undefined")
    return float(np.max(np.abs(x)) / rms)


# ISO 2631-1 Annex C.2.3 (public transport), refs/iso.md 2.2: (reaction, lower, upper) a_w or a_v [m/s^2]. The
# ranges overlap in the standard; "extremely uncomfortable" is "greater than 2 m/s^2".
COMFORT_REACTIONS = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)


def comfort_reactions(value: float) -> tuple[str, ...]:
    """Every likely reaction ISO 2631-1 Annex C.2.3 lists for a weighted r.m.s. value (the ranges overlap).

    Parameters
    ----------
    value : float
        a_w or a_v [m/s^2], >= 0.

    Returns
    -------
    tuple of str
        The reactions whose range holds ``value``, mildest first: "not uncomfortable" for a < 0.315; the closed
        ranges 0.315-0.63, 0.5-1.0, 0.8-1.6 and 1.25-2.5 for "a little", "fairly", plain and "very uncomfortable"; and
        "extremely uncomfortable" for a > 2.
    """
    a = nonnegative("a_w", value, "m/s^2")
    found = []
    for label, low, high in COMFORT_REACTIONS:
        if label == "not uncomfortable":
            inside = a < high
        elif math.isinf(high):
            inside = a > low
        else:
            inside = low <= a <= high
        if inside:
            found.append(label)
    return tuple(found)


def comfort_class(value: float) -> str:
    """One comfort class for a weighted r.m.s. value: the most severe reaction ISO 2631-1 Annex C.2.3 lists for it.

    Parameters
    ----------
    value : float
        a_w or a_v [m/s^2], >= 0.

    Returns
    -------
    str
        The last of :func:`comfort_reactions`. This project convention gives disjoint classes whose boundaries are
        the standard's lower range limits: not uncomfortable < 0.315 <= a little < 0.5 <= fairly < 0.8 <=
        uncomfortable < 1.25 <= very <= 2.0 < extremely uncomfortable. (Codes that use the upper limits,
        0.315/0.63/1.0/1.6/2.5, put "extremely" above 2.5 m/s^2, which the standard places at 2.)
    """
    return comfort_reactions(value)[-1]


# --- suspension, tire and actuator metrics ---------------------------------------------------------------------------


def _per_corner(name: str, value, unit: str) -> np.ndarray:
    return array(name, value, unit, ndims=(1, 2), nonempty=True)


def _result(values: np.ndarray, like: np.ndarray):
    """A float for a 1-D input, else the per-column array."""
    return float(values) if like.ndim == 1 else np.asarray(values, dtype=float)


def _limits(name: str, value, like: np.ndarray) -> np.ndarray | float:
    """A positive limit [m]: a scalar, or one per column of ``like``."""
    if np.ndim(value) == 0:
        return positive(name, value, "m")
    x = array(name, value, "m", ndims=(1,), nonempty=True)
    columns = like.shape[1] if like.ndim == 2 else 1
    if x.shape != (columns,) or np.any(x <= 0.0):
        raise ParameterError(f"{name} must be a number > 0 m or one per corner (shape ({columns},)), got {value!r}")
    return x


def _same_shape(name: str, x: np.ndarray, other_name: str, other: np.ndarray) -> None:
    if x.shape != other.shape:
        raise ParameterError(f"{name} must have the shape of {other_name} {other.shape}, got {x.shape}")


def travel_rms(travel):
    """R.m.s. suspension travel.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m], + in extension.

    Returns
    -------
    float or numpy.ndarray
        sqrt(mean(travel^2)) [m], per corner for 2-D input.
    """
    x = _per_corner("travel", travel, "m")
    return _result(np.sqrt(np.mean(x * x, axis=0)), x)


def travel_use(travel, limit):
    """Fraction of the available suspension travel used: max |travel| / limit.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m].
    limit : float or array_like
        Available travel from equilibrium [m], > 0; one value, or one per corner.

    Returns
    -------
    float or numpy.ndarray
        max_t |travel(t)| / limit [dimensionless]; 1 means the limit was reached.
    """
    x = _per_corner("travel", travel, "m")
    return _result(np.max(np.abs(x), axis=0) / _limits("limit", limit, x), x)


def _entries(beyond: np.ndarray) -> np.ndarray:
    """Number of runs of True along the first axis (a run that starts at sample 0 counts)."""
    starts = beyond[1:] & ~beyond[:-1]
    return beyond[0].astype(int) + starts.sum(axis=0)


def bump_stop_engagements(travel, *, compression: float | None = None, rebound: float | None = None):
    """Number of entries beyond the compression and/or rebound limits.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m], + in extension (compression is negative).
    compression : float or array_like, optional
        Compression travel to the bump stop [m], > 0 (engaged while travel < -compression); one per corner allowed.
    rebound : float or array_like, optional
        Extension travel to the rebound stop [m], > 0 (engaged while travel > rebound).

    Returns
    -------
    int or numpy.ndarray
        Count of entries: each run of consecutive samples beyond a limit counts once (a run already under way at
        the first sample counts too). Compression and rebound entries are added.
    """
    x = _per_corner("travel", travel, "m")
    if compression is None and rebound is None:
        raise ParameterError("bump_stop_engagements needs compression and/or rebound (travel limits > 0 m)")
    count = np.zeros(x.shape[1:], dtype=int)
    if compression is not None:
        count = count + _entries(x < -_limits("compression", compression, x))
    if rebound is not None:
        count = count + _entries(x > _limits("rebound", rebound, x))
    return int(count) if x.ndim == 1 else count


def dynamic_tire_load(tire_force, static_tire_force):
    """R.m.s. dynamic tire load relative to the static load.

    Parameters
    ----------
    tire_force : array_like
        (nt,) or (nt, nc) total tire force, static load included [N].
    static_tire_force : float or array_like
        Static tire load [N], > 0; one per corner for 2-D input.

    Returns
    -------
    float or numpy.ndarray
        sqrt(mean((F - F_static)^2)) / F_static [dimensionless]; 1 means the r.m.s. swing equals the static load.
    """
    force = _per_corner("tire_force", tire_force, "N")
    static = np.atleast_1d(array("static_tire_force", static_tire_force, "N", ndims=(0, 1), nonempty=True))
    columns = force.shape[1] if force.ndim == 2 else 1
    if static.shape != (columns,) or np.any(static <= 0.0):
        raise ParameterError(f"static_tire_force must be > 0 N with one value per corner (shape ({columns},)), "
                             f"got {static_tire_force!r}")
    if force.ndim == 1:
        static = static[0]
    return _result(np.sqrt(np.mean((force - static) ** 2, axis=0)) / static, force)


def separation_fraction(in_contact):
    """Fraction of the samples in which the tire has left the road.

    Parameters
    ----------
    in_contact : array_like of bool
        (nt,) or (nt, nc) whether each tire touches the road (0/1 integers are accepted), sampled uniformly.

    Returns
    -------
    float or numpy.ndarray
        Time fraction out of contact, mean(~in_contact) [dimensionless, 0-1].
    """
    c = np.asarray(in_contact)
    if c.ndim not in (1, 2) or c.shape[0] == 0 or c.size == 0:
        raise ParameterError(f"in_contact must be a non-empty 1-D or 2-D boolean array, got shape {c.shape}")
    if c.dtype != bool:
        if not (np.issubdtype(c.dtype, np.number) and np.all((c == 0) | (c == 1))):
            raise ParameterError(f"in_contact must be a boolean array (True while the tire touches the road), "
                                 f"got dtype {c.dtype} with values other than 0 and 1")
        c = c.astype(bool)
    return _result(np.mean(~c, axis=0), c)


_POWER_PARTS = ("net", "positive", "absorbed")


def actuator_power(force, rate) -> np.ndarray:
    """Instantaneous mechanical power of the suspension actuators.

    Parameters
    ----------
    force : array_like
        (nt,) or (nt, nc) actuator force [N], + in extension.
    rate : array_like
        Suspension travel rate [m/s], + in extension, same shape.

    Returns
    -------
    numpy.ndarray
        P(t) = F(t) v(t) [W]: > 0 while the actuator does work on the vehicle, < 0 while it absorbs energy (a
        passive damper, F = -c v, has P = -c v^2 <= 0).
    """
    f = _per_corner("force", force, "N")
    v = _per_corner("rate", rate, "m/s")
    _same_shape("rate", v, "force", f)
    return f * v


def _power_part(power: np.ndarray, part: str) -> np.ndarray:
    one_of("part", part, _POWER_PARTS)
    if part == "positive":
        return np.maximum(power, 0.0)
    if part == "absorbed":
        return np.maximum(-power, 0.0)
    return power


def mean_power(force, rate, *, part: str = "positive"):
    """Mean actuator power.

    Parameters
    ----------
    force, rate : array_like
        As for :func:`actuator_power`.
    part : str
        "positive": mean(max(P, 0)), the power the actuator must supply [W]; "absorbed": mean(max(-P, 0)), the
        power it takes out of the vehicle [W]; "net": mean(P) [W].

    Returns
    -------
    float or numpy.ndarray
        Mean power [W], per corner for 2-D input.
    """
    power = actuator_power(force, rate)
    return _result(np.mean(_power_part(power, part), axis=0), power)


def actuator_energy(force, rate, fs: float, *, part: str = "positive"):
    """Actuator energy over the record: the integral of the chosen part of P = F v.

    Parameters
    ----------
    force, rate : array_like
        As for :func:`actuator_power`.
    fs : float
        Sampling rate [Hz], > 0.
    part : str
        "positive", "absorbed" or "net", as for :func:`mean_power`.

    Returns
    -------
    float or numpy.ndarray
        E = integral P_part dt [J], as sum(P_part)/fs (= mean power x record length nt/fs).
    """
    power = actuator_power(force, rate)
    return _result(np.sum(_power_part(power, part), axis=0) / _sampling_rate(fs), power)


# --- one-call summary ------------------------------------------------------------------------------------------------


def _trajectory_rate(time: np.ndarray) -> float:
    """fs [Hz] of a uniformly sampled, increasing time vector; raise otherwise."""
    if time.size < 2:
        raise ParameterError(f"trajectory.t must hold at least 2 samples [s], got {time.size}")
    step = np.diff(time)
    dt = (time[-1] - time[0]) / (time.size - 1)
    if dt <= 0.0 or np.max(np.abs(step - dt)) > 1e-6 * dt:
        raise ParameterError("trajectory.t must be increasing and uniformly sampled [s]; got steps from "
                             f"{step.min():g} to {step.max():g} s")
    return 1.0 / dt


def _suffixes(corners, nc: int) -> list[str]:
    """Key suffixes ``_<name>``; no suffix for a single unnamed corner, ``_<index>`` when names are missing."""
    names = [str(c) for c in corners] if corners is not None else []
    if len(names) == nc and len(set(names)) == nc and (all(names) or nc == 1):
        return [f"_{n}" if n else "" for n in names]
    return [f"_{j}" for j in range(nc)] if nc > 1 else [""]


def _field(trajectory, name: str, unit: str, shape: tuple) -> np.ndarray:
    """A per-corner trajectory field of the given shape, finite (``in_contact`` is only shape-checked)."""
    value = getattr(trajectory, name)
    if name == "in_contact":
        x = np.asarray(value)
    else:
        x = array(f"trajectory.{name}", value, unit, ndims=(1, 2), nonempty=True)
    if x.shape != shape:
        raise ParameterError(f"trajectory.{name} must have shape {shape} (samples, corners), got {x.shape}")
    return x


def ride_metrics(trajectory, *, travel_limit=None, compression_limit=None, rebound_limit=None,
                 weighting: str = "k", skip: float = 0.0) -> dict[str, float]:
    """All ride metrics of a simulated run, as one flat dict of floats.

    Parameters
    ----------
    trajectory : object
        A :class:`~vv_mujoco.sim.Trajectory` or any object with ``t`` (nt,) [s, uniform, fs >= 250 Hz],
        ``body_accel`` (nt,) [m/s^2], ``suspension_travel`` (nt, nc) [m, + extension], ``tire_force`` (nt, nc) [N],
        ``static_tire_force`` (nc,) [N], ``in_contact`` (nt, nc) bool, ``actuator_force`` (nt, nc) [N], and
        optionally ``corners`` (names) and ``suspension_rate`` or ``travel_rate`` (nt, nc) [m/s]; without a rate
        it is the central difference of the travel (:func:`numpy.gradient`).
    travel_limit : float or array_like, optional
        Available travel [m], > 0 (one value or one per corner), for ``travel_use``.
    compression_limit, rebound_limit : float or array_like, optional
        Bump-stop and rebound-stop travel [m], > 0, for ``bump_compression`` and ``bump_rebound``.
    weighting : str
        Weighting of ``body_accel`` (default "k", vertical).
    skip : float
        Time [s] discarded from the start of every record (after weighting), e.g. the settling of the filter.

    Returns
    -------
    dict
        ``a_w``, ``mtvv`` (linear, tau = 1 s) [m/s^2], ``vdv`` [m/s^1.75], ``crest_factor``, and per corner (key
        suffixed ``_<corner>`` when the corner has a name): ``travel_rms`` [m], ``travel_use``,
        ``dynamic_tire_load``, ``separation_fraction``, ``bump_compression``, ``bump_rebound`` (counts),
        ``actuator_power_net``, ``actuator_power_positive``, ``actuator_power_absorbed`` [W] and
        ``actuator_energy_positive`` [J]. Limit-dependent keys appear only when the limit is given; the crest
        factor is NaN for an identically zero acceleration.
    """
    time = array("trajectory.t", trajectory.t, "s", ndims=(1,), nonempty=True)
    fs = _trajectory_rate(time)
    nt = time.size
    accel = _field(trajectory, "body_accel", "m/s^2", (nt,))
    travel = array("trajectory.suspension_travel", trajectory.suspension_travel, "m", ndims=(2,), nonempty=True)
    if travel.shape[0] != nt:
        raise ParameterError(f"trajectory.suspension_travel must have {nt} rows (one per time), got {travel.shape}")
    shape = travel.shape
    tire, force = _field(trajectory, "tire_force", "N", shape), _field(trajectory, "actuator_force", "N", shape)
    contact = _field(trajectory, "in_contact", "", shape)
    rate_name = next((n for n in ("suspension_rate", "travel_rate") if getattr(trajectory, n, None) is not None), None)
    rate = _field(trajectory, rate_name, "m/s", shape) if rate_name else np.gradient(travel, 1.0 / fs, axis=0)
    i0 = _start(skip, fs, nt)

    aw = weighted(accel, fs, weighting)[i0:]
    rms = float(np.sqrt(np.mean(aw * aw)))
    out = {"a_w": rms, "mtvv": mtvv(aw, fs, None), "vdv": vdv(aw, fs, None),
           "crest_factor": float(np.max(np.abs(aw)) / rms) if rms > 0.0 else math.nan}

    travel, tire, force, contact, rate = travel[i0:], tire[i0:], force[i0:], contact[i0:], rate[i0:]
    per_corner = {
        "travel_rms": travel_rms(travel),
        "dynamic_tire_load": dynamic_tire_load(tire, trajectory.static_tire_force),
        "separation_fraction": separation_fraction(contact),
    }
    if travel_limit is not None:
        per_corner["travel_use"] = travel_use(travel, travel_limit)
    if compression_limit is not None:
        per_corner["bump_compression"] = bump_stop_engagements(travel, compression=compression_limit)
    if rebound_limit is not None:
        per_corner["bump_rebound"] = bump_stop_engagements(travel, rebound=rebound_limit)
    for part in _POWER_PARTS:
        per_corner[f"actuator_power_{part}"] = mean_power(force, rate, part=part)
    per_corner["actuator_energy_positive"] = actuator_energy(force, rate, fs, part="positive")

    suffixes = _suffixes(getattr(trajectory, "corners", None), shape[1])
    for key, values in per_corner.items():
        for j, suffix in enumerate(suffixes):
            out[f"{key}{suffix}"] = float(values[j])
    return out
