"""Closed-form free, step and steady-state responses of ``m x'' + c x' + k x = f`` (Jazar & Marzbani (2024), ch. 6).

Uses only numpy; never imports MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError, array, finite, in_range, nonnegative, one_of, positive

__all__ = [
    "DAMPING_CLASSES",
    "TRANSMISSIBILITY_KINDS",
    "damping_class",
    "free_response",
    "free_motion",
    "step_response",
    "step_metrics",
    "transmissibility",
    "log_decrement",
]

DAMPING_CLASSES = (
    "undamped",
    "underdamped",
    "critically damped",
    "overdamped",
    "oscillatory unstable",
    "monotonically unstable",
)
"""The six damping regimes of Jazar & Marzbani (2024), Example 40, as returned by :func:`damping_class`."""

TRANSMISSIBILITY_KINDS = ("forced", "base", "base_relative", "base_accel", "eccentric", "eccentric_base")
"""The excitation kinds accepted by :func:`transmissibility`."""

DIMENSIONLESS = "(dimensionless)"
"""The unit phrase of the dimensionless parameters (damping ratio, frequency and mass ratios) in messages."""


def damping_class(zeta: float) -> str:
    """Name the damping regime of a damping ratio.

    Parameters
    ----------
    zeta : float
        Damping ratio [dimensionless], any finite value.

    Returns
    -------
    str
        One of :data:`DAMPING_CLASSES`: ``"undamped"`` (zeta = 0), ``"underdamped"`` (0 < zeta < 1),
        ``"critically damped"`` (zeta = 1), ``"overdamped"`` (zeta > 1), ``"oscillatory unstable"``
        (-1 < zeta < 0) or ``"monotonically unstable"`` (zeta <= -1).

    Notes
    -----
    The book lists six regimes and leaves zeta = -1 unassigned. Its repeated real root
    ``s = wn > 0`` gives a growing response without oscillation (the mirror of critical damping), so it is
    reported as ``"monotonically unstable"``.

    References
    ----------
    Jazar & Marzbani (2024), Example 40 (eqs. 6.48-6.58).
    """
    zeta = finite("zeta", zeta, DIMENSIONLESS)
    if zeta <= -1.0:
        return "monotonically unstable"
    if zeta < 0.0:
        return "oscillatory unstable"
    if zeta == 0.0:
        return "undamped"
    if zeta < 1.0:
        return "underdamped"
    if zeta == 1.0:
        return "critically damped"
    return "overdamped"


def _root_s1(zeta: float, wn: float) -> float:
    """Return s1 = (-zeta + sqrt(zeta^2 - 1)) wn [1/s], the real root of larger value for |zeta| > 1 (eq. 6.8).

    For zeta > 1 it is the slowly decaying root and is computed as -wn / (zeta + sqrt(zeta^2 - 1)) to avoid
    cancellation.
    """
    root = math.sqrt((zeta - 1.0) * (zeta + 1.0))
    if zeta > 0.0:
        return -wn / (zeta + root)
    return wn * (root - zeta)


def free_motion(t: np.ndarray, zeta: float, wn: float, x0: float, v0: float) -> np.ndarray:
    """Free response x(t) [m] of eqs. 6.1-6.47 without input checks, for callers that have checked already.

    Parameters
    ----------
    t : numpy.ndarray
        Times [s], >= 0.
    zeta : float
        Damping ratio [-], finite.
    wn : float
        Natural frequency [rad/s], > 0.
    x0, v0 : float
        Initial position [m] and velocity [m/s].

    Returns
    -------
    numpy.ndarray
        Positions [m]; :func:`free_response` is the checked form.
    """
    sigma = zeta * wn
    b = v0 + sigma * x0
    gap = (1.0 - zeta) * (1.0 + zeta)
    if gap > 0.0:
        wd = wn * math.sqrt(gap)
        return np.exp(-sigma * t) * (x0 * np.cos(wd * t) + b * np.sin(wd * t) / wd)
    if gap == 0.0:
        return np.exp(-sigma * t) * (x0 + b * t)
    beta = wn * math.sqrt(-gap)
    fade = np.expm1(-2.0 * beta * t)
    return np.exp(_root_s1(zeta, wn) * t) * (x0 * (1.0 + 0.5 * fade) - b * fade / (2.0 * beta))


def free_response(t, zeta: float, wn: float, x0: float, v0: float) -> np.ndarray:
    r"""Free vibration x(t) of x'' + 2 zeta wn x' + wn^2 x = 0 from x(0) = x0, x'(0) = v0.

    Parameters
    ----------
    t : array_like
        Times [s], finite and >= 0.
    zeta : float
        Damping ratio [dimensionless], any finite value (negative values are negative damping).
    wn : float
        Natural frequency [rad/s], > 0.
    x0 : float
        Initial displacement [m].
    v0 : float
        Initial velocity [m/s].

    Returns
    -------
    numpy.ndarray
        Displacement x(t) [m], same shape as ``t``.

    Notes
    -----
    With ``b = v0 + zeta wn x0`` the branches are

    * ``|zeta| < 1`` (underdamped, undamped, oscillatory unstable), ``wd = wn sqrt(1 - zeta^2)``:

      .. math:: x = e^{-\zeta\omega_n t}\left(x_0\cos\omega_d t + \frac{b}{\omega_d}\sin\omega_d t\right)

      eqs. 6.12, 6.15, 6.17; at zeta = 0 this is eqs. 6.23-6.27 with the corrected ``B = v0/wn``
      (the book prints ``v0/wd``).
    * ``zeta = +-1`` (critically damped, and its unstable mirror): ``x = e^{-zeta wn t} (x0 + b t)``, eq. 6.18.
    * ``|zeta| > 1`` (overdamped, monotonically unstable): eq. 6.47, ``x = X1 e^{s1 t} + X2 e^{s2 t}`` with
      ``s1,2 = (-zeta +- sqrt(zeta^2 - 1)) wn``, ``X1 = (v0 - s2 x0)/(s1 - s2)``, ``X2 = -(v0 - s1 x0)/(s1 - s2)``
      (eqs. 6.8-6.11, 6.19-6.22, and 6.198-6.211 for negative damping). It is evaluated as
      ``e^{s1 t} (X1 + X2 e^{-(s1 - s2) t})`` with ``expm1``, so it stays accurate as zeta approaches +-1 and has no
      intermediate overflow at large t. The garbled printed eq. 6.28 is not used.

    References
    ----------
    Jazar & Marzbani (2024), eqs. 6.12-6.27 and 6.47.
    """
    t = array("t", t, "s", low=0.0)
    zeta = finite("zeta", zeta, DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    x0 = finite("x0", x0, "m")
    v0 = finite("v0", v0, "m/s")
    return free_motion(t, zeta, wn, x0, v0)


def step_response(t, zeta: float, wn: float) -> np.ndarray:
    r"""Normalized response x(t)/(F/k) to a constant force F applied at t = 0 to the system at rest.

    Parameters
    ----------
    t : array_like
        Times [s], finite. The force is zero for t <= 0 (eq. 6.562), so the response there is 0.
    zeta : float
        Damping ratio [dimensionless], any finite value; the step metrics need zeta > 0.
    wn : float
        Natural frequency [rad/s], > 0.

    Returns
    -------
    numpy.ndarray
        x(t) / (F/k) [dimensionless], same shape as ``t``; it tends to 1 when zeta > 0.

    Notes
    -----
    The particular solution is ``F/k`` (eq. 6.564) and the homogeneous part cancels it at t = 0 with zero velocity,
    so ``x/(F/k) = 1 - x_free(t; x0 = 1, v0 = 0)`` with the free response of :func:`free_response`. For
    0 < zeta < 1 this is eq. 6.569,

    .. math:: \frac{x}{F/k} = 1 - e^{-\zeta\omega_n t}\left(\frac{\zeta}{\sqrt{1-\zeta^2}}\sin\omega_d t
              + \cos\omega_d t\right);

    the other regimes use the matching free-response branch (e.g. ``1 - e^{-wn t}(1 + wn t)`` at zeta = 1).

    References
    ----------
    Jazar & Marzbani (2024), eqs. 6.562-6.570.
    """
    t = array("t", t, "s")
    zeta = finite("zeta", zeta, DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    return 1.0 - free_motion(np.maximum(t, 0.0), zeta, wn, 1.0, 0.0)


def step_metrics(zeta: float, wn: float) -> dict[str, float]:
    """Rise time, peak time, peak, overshoot and settling time of the step response (Example 66).

    Parameters
    ----------
    zeta : float
        Damping ratio [dimensionless], > 0.
    wn : float
        Natural frequency [rad/s], > 0.

    Returns
    -------
    dict of str to float
        ``rise_time`` [s]
            First time the response reaches its final value F/k (eq. 6.577),
            ``t_r = (pi - arctan(sqrt(1 - zeta^2)/zeta)) / wd``. This is the definition that gives the book's
            1.966 s (not the 10-90 % rise time, which the book only mentions).
        ``peak_time`` [s]
            Time of the first and largest maximum, ``t_P = pi / wd`` (eq. 6.580).
        ``peak`` [dimensionless]
            ``x_P / (F/k) = 1 + exp(-zeta pi / sqrt(1 - zeta^2))`` (eq. 6.581).
        ``overshoot`` [dimensionless]
            ``S / (F/k) = (x_P - F/k) / (F/k) = exp(-zeta pi / sqrt(1 - zeta^2))`` (eqs. 6.582-6.583).
        ``settling_time`` [s]
            Four time constants of the slowest-decaying part of the response (eq. 6.585). For zeta < 1 this is the
            book's ``t_s = 4/(zeta wn)``, the time at which the envelope has decayed to ``e^{-4}`` (about 1.8 %)
            of its initial size; it is not the 2 % band time of eq. 6.586.

        For zeta >= 1 the response rises monotonically towards F/k and never reaches it, so ``rise_time`` and
        ``peak_time`` are ``inf``, ``peak`` is 1.0 (the supremum, approached as t -> inf) and ``overshoot`` is 0.0;
        these are also the limits of the formulas above as zeta -> 1 from below. ``settling_time`` is then
        ``-4/s1 = 4 (zeta + sqrt(zeta^2 - 1)) / wn``, with ``s1`` the root closer to zero, which equals
        ``4/(zeta wn)`` at zeta = 1 and so is continuous in zeta. Being a time-constant rule, it does not promise a
        band: at zeta = 1 the remaining error at ``t_s`` is ``5 e^{-4}``, about 9 %.

    Raises
    ------
    ParameterError
        If zeta or wn is not a finite number > 0.

    References
    ----------
    Jazar & Marzbani (2024), eqs. 6.574-6.590 and Example 66 (zeta = 0.3, wn = 1 rad/s: t_r = 1.966 s,
    t_P = 3.2933 s, x_P = 1.3723 F/k, S = 0.3723 F/k, t_s = 13.333 s).
    """
    zeta = positive("zeta", zeta, DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    if zeta >= 1.0:
        return {
            "rise_time": math.inf,
            "peak_time": math.inf,
            "peak": 1.0,
            "overshoot": 0.0,
            "settling_time": -4.0 / _root_s1(zeta, wn) if zeta > 1.0 else 4.0 / wn,
        }
    root = math.sqrt((1.0 - zeta) * (1.0 + zeta))
    wd = wn * root
    overshoot = math.exp(-zeta * math.pi / root)
    return {
        "rise_time": (math.pi - math.atan2(root, zeta)) / wd,
        "peak_time": math.pi / wd,
        "peak": 1.0 + overshoot,
        "overshoot": overshoot,
        "settling_time": 4.0 / (zeta * wn),
    }


def _mass_ratio(kind: str, mass_ratio) -> float:
    """Return the checked ``mass_ratio``, which ``"eccentric_base"`` needs and every other kind refuses."""
    if kind != "eccentric_base":
        if mass_ratio is not None:
            raise ParameterError(f"mass_ratio applies only to kind 'eccentric_base', got kind {kind!r}")
        return 0.0
    if mass_ratio is None:
        raise ParameterError("mass_ratio (m/m_b, dimensionless) is required for kind 'eccentric_base'")
    return nonnegative("mass_ratio", mass_ratio, DIMENSIONLESS)


def transmissibility(r, zeta: float, kind: str, *, mass_ratio: float | None = None) -> np.ndarray:
    """Steady-state complex frequency response of the one-DOF oscillator against the frequency ratio.

    Parameters
    ----------
    r : array_like
        Frequency ratio ``omega / wn`` [dimensionless], finite and >= 0, with ``wn = sqrt(k/m)``.
    zeta : float
        Damping ratio ``c / (2 sqrt(k m))`` [dimensionless], >= 0.
    kind : str
        One of :data:`TRANSMISSIBILITY_KINDS` (``D = 1 - r^2 + 2 i zeta r`` below):

        ``"forced"``
            ``m x'' + c x' + k x = F sin(omega t)``; returns ``X / (F/k) = 1 / D``.
        ``"base"``
            ``m x'' + c (x' - y') + k (x - y) = 0`` with ``y = Y sin(omega t)``; returns the absolute
            displacement ratio ``X / Y = (1 + 2 i zeta r) / D``.
        ``"base_relative"``
            Same system; returns ``Z / Y = r^2 / D`` for the relative motion ``z = x - y``.
        ``"base_accel"``
            Same system; returns the absolute acceleration ``X'' / (wn^2 Y) = -r^2 (1 + 2 i zeta r) / D``.
        ``"eccentric"``
            ``m x'' + c x' + k x = m_e e omega^2 sin(omega t)`` (eq. 5.181); returns ``X / (e m_e / m) = r^2 / D``.
        ``"eccentric_base"``
            A mass m on a free base of mass m_b that carries the rotating unbalance m_e e (eqs. 5.184-5.185);
            returns the relative motion ``Z / (m_e e / (m + m_b))`` with ``z = x - y``, the phase referred to the
            ``sin(omega t)`` of eq. 5.185. Dividing eq. 5.191 by m gives
            ``z'' / (1 + mass_ratio) + 2 zeta wn z' + wn^2 z = (m_e e / (m + m_b)) omega^2 sin(omega t)``, so the
            result is ``r^2 / (1 - r^2 / (1 + mass_ratio) + 2 i zeta r)``, with resonance near
            ``r = sqrt(1 + mass_ratio)``. Here zeta and wn still refer to m alone, not to the reduced mass.
    mass_ratio : float, optional
        ``m / m_b`` [dimensionless], >= 0. Required for ``"eccentric_base"`` and refused for every other kind.
        ``mass_ratio = 0`` (an immovable base) gives the ``"eccentric"`` response.

    Returns
    -------
    numpy.ndarray of complex
        Response ratio H, same shape as ``r``. The steady output to the input ``Im(U e^{i omega t})`` is
        ``Im(H U e^{i omega t})`` (and the same for ``Re``), so ``abs(H)`` is the amplitude ratio and
        ``np.angle(H)`` the phase lead [rad] of the output over the input (negative means lag). For the
        ``"base_accel"`` kind the sign of ``(i omega)^2`` is included in the phase. At an undamped resonance
        (zeta = 0) the value is not finite.

    Raises
    ------
    ParameterError
        If ``kind`` is unknown (the message lists the allowed kinds), if an input is out of range, or if
        ``mass_ratio`` is missing or not applicable.

    References
    ----------
    Standard results (the book's ch. 7 is missing from the available text); eccentric and eccentric-base models
    from Jazar & Marzbani (2024), eqs. 5.181 and 5.184-5.191.
    """
    kind = one_of("kind", kind, TRANSMISSIBILITY_KINDS)
    r = array("r", r, DIMENSIONLESS, low=0.0)
    zeta = nonnegative("zeta", zeta, DIMENSIONLESS)
    ratio = _mass_ratio(kind, mass_ratio)
    damping = 2j * zeta * r
    numerator = {
        "forced": np.ones_like(r),
        "base": 1.0 + damping,
        "base_relative": r**2,
        "base_accel": -(r**2) * (1.0 + damping),
        "eccentric": r**2,
        "eccentric_base": r**2,
    }[kind]
    with np.errstate(divide="ignore", invalid="ignore"):
        return numerator / (1.0 - r**2 / (1.0 + ratio) + damping)


def log_decrement(zeta: float) -> float:
    """Exact logarithmic decrement per period, ``ln(X_n / X_(n+1))`` for peaks one damped period apart.

    Parameters
    ----------
    zeta : float
        Damping ratio [dimensionless], in (-1, 1). Negative damping gives a negative decrement (growth).

    Returns
    -------
    float
        ``delta = 2 pi zeta / sqrt(1 - zeta^2)`` [dimensionless].

    Notes
    -----
    Successive maxima of the underdamped response (eq. 6.13) are one damped period ``2 pi / wd`` apart and shrink by
    ``exp(zeta wn 2 pi / wd)``, hence the formula. The book's eq. 2.6, ``delta = 2 pi zeta``, is its small-damping
    approximation (1.8850 against the exact 1.9760 at zeta = 0.3). The decrement between successive extremes half a
    period apart is half this value.

    References
    ----------
    Jazar & Marzbani (2024), eqs. 2.6-2.9 and 6.13.
    """
    zeta = in_range("zeta", zeta, -1.0, 1.0, DIMENSIONLESS, closed=False)
    return 2.0 * math.pi * zeta / math.sqrt((1.0 - zeta) * (1.0 + zeta))
