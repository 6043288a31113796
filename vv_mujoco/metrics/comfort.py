"""ISO 2631-1 comfort values of a weighted acceleration: a_w, the vibration total value a_v, the running r.m.s., MTVV,
VDV, the crest factor and the likely comfort reactions.

Signals are sampled uniformly at ``fs`` [Hz]. Each metric takes the raw acceleration [m/s^2] and a weighting name
(filtered with :func:`~vv_mujoco.metrics.weighting.weighting_sos`), or ``weighting=None`` for a signal that is
already weighted.

References
----------
ISO 2631-1:1997, clause 6: Eq. (1) (a_w), Eqs. (2)-(3) (running r.m.s.), Eq. (4) (MTVV), Eq. (5) (VDV),
6.2.1 (crest factor), Eq. (10) and 7.2.3, 8.2.3 (vibration total value and its axis multipliers); Annex C.2.3
(comfort reactions in public transport).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from .._checks import ParameterError, array, nonnegative, one_of, positive
from .weighting import MIN_FILTER_FS, sampling_rate, weighting_sos

__all__ = ["COMFORT_MULTIPLIERS", "COMFORT_REACTIONS", "HEALTH_MULTIPLIERS", "a_v", "a_w", "comfort_class",
           "comfort_reactions", "crest_factor", "first_sample", "mtvv", "running_rms", "vdv"]


def first_sample(skip, fs: float, n: int) -> int:
    """Index of the first of ``n`` samples at ``fs`` [Hz] with t >= ``skip`` [s]; raise unless one remains."""
    seconds = nonnegative("skip", skip, "s")
    i0 = math.ceil(seconds * fs - 1e-9)
    if i0 >= n:
        raise ParameterError(f"skip must be >= 0 s and shorter than the record ({n / fs:g} s), got {skip!r}")
    return i0


def _weighted_series(signal, fs, weighting) -> tuple[np.ndarray, float]:
    """The 1-D weighted acceleration a_w(t) and fs; ``weighting=None`` takes ``signal`` as already weighted."""
    x = array("signal", signal, "m/s^2", ndims=(1,), nonempty=True)
    if weighting is None:
        return x, sampling_rate(fs)
    rate = sampling_rate(fs, MIN_FILTER_FS)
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
    x = x[first_sample(skip, rate, x.size):]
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
    return float(np.max(values[first_sample(skip, float(fs), values.size):]))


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
    x = x[first_sample(skip, rate, x.size):]
    return float((np.sum(np.square(np.square(x))) / rate) ** 0.25)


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
    x = x[first_sample(skip, rate, x.size):]
    rms = math.sqrt(float(np.mean(x * x)))
    if rms == 0.0:
        raise ParameterError("signal must not be identically zero after weighting and skip: the crest factor "
                             "max|a_w| / a_w is undefined")
    return float(np.max(np.abs(x)) / rms)


# ISO 2631-1:1997 Annex C.2.3 (public transport): (reaction, lower, upper) a_w or a_v [m/s^2]. The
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
