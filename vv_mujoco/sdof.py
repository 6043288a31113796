"""Closed-form responses of the one-degree-of-freedom oscillator m x'' + c x' + k x = f.

Every function works with the natural frequency ``wn = sqrt(k/m)`` [rad/s] and the damping ratio
``zeta = c / (2 sqrt(k m))`` (Jazar & Marzbani (2024), eqs. 6.3-6.5), so the same formulas serve any (m, c, k).

* :func:`damping_class` and :func:`free_response`: free vibration in each damping regime, including negative damping
  (ch. 6, eqs. 6.1-6.47 and 6.198-6.211).
* :func:`step_response` and :func:`step_metrics`: response to a suddenly applied constant force and the rise time,
  peak time, peak, overshoot and settling time of Example 66 (section 6.3, eqs. 6.562-6.590).
* :func:`transmissibility`: steady-state complex frequency responses for forced, base, eccentric and eccentric-base
  excitation. The book's chapter 7 is not in the available text, so these are the standard results, with the
  eccentric-base case built on the book's eq. 5.191.
* :func:`log_decrement`: the exact logarithmic decrement per period (the book's eq. 2.6 gives only the small-damping
  approximation ``2 pi zeta``).

This module uses only numpy; it never imports MuJoCo.

References
----------
R. N. Jazar and H. Marzbani, *Vehicle Vibrations: Linear and Nonlinear Analysis, Optimization, and Design*,
Springer, 2024.
"""

from __future__ import annotations

import math

import numpy as np

from ._checks import ParameterError, array, finite, in_range, nonnegative, one_of, positive

__all__ = [
    "DAMPING_CLASSES",
    "TRANSMISSIBILITY_KINDS",
    "damping_class",
    "free_response",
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

_DIMENSIONLESS = "(dimensionless)"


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
    zeta = finite("zeta", zeta, _DIMENSIONLESS)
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


def _free(t: np.ndarray, zeta: float, wn: float, x0: float, v0: float) -> np.ndarray:
    """Free response x(t) [m] with no input checks (see :func:`free_response`)."""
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
    zeta = finite("zeta", zeta, _DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    x0 = finite("x0", x0, "m")
    v0 = finite("v0", v0, "m/s")
    return _free(t, zeta, wn, x0, v0)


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
    zeta = finite("zeta", zeta, _DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    return 1.0 - _free(np.maximum(t, 0.0), zeta, wn, 1.0, 0.0)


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
    zeta = positive("zeta", zeta, _DIMENSIONLESS)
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
    return nonnegative("mass_ratio", mass_ratio, _DIMENSIONLESS)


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
    r = array("r", r, _DIMENSIONLESS, low=0.0)
    zeta = nonnegative("zeta", zeta, _DIMENSIONLESS)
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
    zeta = in_range("zeta", zeta, -1.0, 1.0, _DIMENSIONLESS, closed=False)
    return 2.0 * math.pi * zeta / math.sqrt((1.0 - zeta) * (1.0 + zeta))


# ------------------------------------------------------------------------------------------------------------------
# Additions for the analysis and design tools (issue 16): Coulomb friction, ramp and polynomial inputs, the exact
# settling time and the identification of zeta and wn from a measured step response.
# ------------------------------------------------------------------------------------------------------------------

__all__ += ["coulomb_stops", "coulomb_free_response", "polynomial_response", "ramp_response", "settling_time",
            "identify_step"]


def _coulomb_segments(wn: float, x0: float, friction_disp: float, v0: float) -> list[tuple[float, float, float, float]]:
    """Half-cycle segments ``(t_start, x_start, v_start, x_centre)`` of the dry-friction oscillator until rest.

    The last entry is the rest state, with ``x_centre = nan``.
    """
    d = friction_disp
    segments = []
    t, x, v = 0.0, x0, v0
    for _ in range(1_000_000):
        if v == 0.0 and abs(x) <= d:
            segments.append((t, x, 0.0, math.nan))
            return segments
        direction = math.copysign(1.0, v) if v != 0.0 else -math.copysign(1.0, x)
        centre = -direction * d
        amplitude = math.hypot(x - centre, v / wn)
        phase = math.atan2(v / wn, x - centre)
        duration = (phase if direction > 0 else math.pi + phase) / wn
        segments.append((t, x, v, centre))
        t, x, v = t + duration, centre + direction * amplitude, 0.0
    raise ParameterError("friction_disp is too small against the amplitude: more than 1e6 half cycles")


def coulomb_stops(wn: float, x0: float, friction_disp: float, v0: float = 0.0) -> dict:
    """Stop times and positions of the 1-DOF oscillator with Coulomb friction, ``m x'' + k x = -mu N sgn(x')``.

    Parameters
    ----------
    wn : float
        Natural frequency ``sqrt(k/m)`` [rad/s], > 0.
    x0 : float
        Initial displacement from the spring's free position [m].
    friction_disp : float
        Friction force over stiffness, ``d = mu N / k`` [m], > 0: the half-width of the band in which the mass can
        stay at rest.
    v0 : float
        Initial velocity [m/s] (default 0, the book's case).

    Returns
    -------
    dict
        ``times`` [s] and ``positions`` [m]: the stops (zero velocity) after each half cycle, the last being final
        rest; ``rest`` [m], the final position (``|rest| <= d``); ``rest_time`` [s]; ``half_cycles``, the number of
        moving half cycles; ``band`` = ``(-d, d)`` [m].

    Notes
    -----
    While the mass moves in one direction the friction is constant, so each half cycle is a cosine about
    ``-d sgn(x')`` (eqs. 6.233-6.246). From rest at ``x0 > d`` the stops come every ``pi/wn`` at
    ``x_i = (-1)^i (x0 - 2 i d)`` (eq. 6.251): the amplitude falls by ``2 d`` per half cycle, ``4 d`` per cycle
    (eq. 6.247). The mass stays at the first stop where ``k |x_s| <= mu N`` (eq. 6.253). (The book's recurrence
    eq. 6.252, ``x_{i+1} = -x_i + 2 mu N/k``, holds as printed for ``x_i > 0``; in general
    ``|x_{i+1}| = |x_i| - 2 d``.) With ``v0 != 0`` the first segment starts from ``(x0, v0)`` about
    ``-d sgn(v0)``.

    References
    ----------
    Jazar & Marzbani (2024), §6.1.5 "Coulomb Friction Damping", eqs. 6.231-6.253.
    """
    wn = positive("wn", wn, "rad/s")
    x0 = finite("x0", x0, "m")
    d = positive("friction_disp", friction_disp, "m")
    v0 = finite("v0", v0, "m/s")
    segments = _coulomb_segments(wn, x0, d, v0)
    stops = segments[1:]
    return {"times": np.array([seg[0] for seg in stops]), "positions": np.array([seg[1] for seg in stops]),
            "rest": float(segments[-1][1]), "rest_time": float(segments[-1][0]), "half_cycles": len(segments) - 1,
            "band": (-d, d)}


def coulomb_free_response(t, wn: float, x0: float, friction_disp: float, v0: float = 0.0) -> np.ndarray:
    """Free response x(t) [m] of the 1-DOF oscillator with Coulomb friction (see :func:`coulomb_stops`).

    .. math:: x(t) = x_c + (x_s - x_c)\\cos\\omega_n (t - t_s) + \\frac{v_s}{\\omega_n}\\sin\\omega_n (t - t_s),
              \\qquad x_c = -d\\,\\mathrm{sgn}\\,\\dot x,

    on each half cycle from its start ``(t_s, x_s, v_s)``; from rest at ``x0 > d`` this is
    ``x = (x0 - (2i - 1) d) cos wn t - (-1)^i d`` on the i-th half cycle (eq. 6.249), and ``x`` stays at its last
    stop once ``|x| <= d``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    wn, x0, friction_disp, v0 :
        As in :func:`coulomb_stops`.

    Returns
    -------
    numpy.ndarray
        Displacement [m], the shape of ``t``.

    References
    ----------
    Jazar & Marzbani (2024), eqs. 6.231-6.253.
    """
    t = _finite_array("t", t, "s", low=0.0)
    wn = positive("wn", wn, "rad/s")
    d = positive("friction_disp", friction_disp, "m")
    segments = _coulomb_segments(wn, finite("x0", x0, "m"), d, finite("v0", v0, "m/s"))
    starts = np.array([s[0] for s in segments])
    index = np.searchsorted(starts, t, side="right") - 1
    out = np.empty_like(t)
    for i, (ts, xs, vs, centre) in enumerate(segments):
        here = index == i
        if math.isnan(centre):
            out[here] = xs
        else:
            tau = wn * (t[here] - ts)
            out[here] = centre + (xs - centre) * np.cos(tau) + vs / wn * np.sin(tau)
    return out


def _polynomial_coefficients(name: str, coefficients) -> np.ndarray:
    b = np.atleast_1d(np.asarray(coefficients))
    if b.ndim != 1 or b.size == 0 or b.dtype.kind not in "iuf" or not np.isfinite(b.astype(float)).all():
        raise ParameterError(f"{name} must be one or more finite numbers [m/s^j], got {coefficients!r}")
    return b.astype(float)


def polynomial_response(t, zeta: float, wn: float, coefficients, x0: float = 0.0, v0: float = 0.0) -> np.ndarray:
    """Response to a polynomial force, ``x'' + 2 zeta wn x' + wn^2 x = wn^2 sum_j b_j t^j`` (Example 67).

    The force is given as ``f(t)/k = sum_j b_j t^j`` (``b_0 = F/k`` is a step of :func:`step_response`, ``b_1`` a
    ramp), applied from t = 0 to the system starting at ``(x0, v0)``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    zeta : float
        Damping ratio [-], any finite value.
    wn : float
        Natural frequency [rad/s], > 0.
    coefficients : array_like
        ``b_0, b_1, ..., b_n`` of ``f/k`` [m/s^j].
    x0, v0 : float
        Initial displacement [m] and velocity [m/s] (default rest).

    Returns
    -------
    numpy.ndarray
        Displacement [m], the shape of ``t``.

    Notes
    -----
    The particular solution is a polynomial of the same degree (§6.3, the table of particular solutions),
    ``x_p = sum_j c_j t^j`` with ``c_n = b_n`` and, from the top down,

    .. math:: c_j = b_j - \\frac{2\\zeta (j+1)}{\\omega_n} c_{j+1} - \\frac{(j+2)(j+1)}{\\omega_n^2} c_{j+2};

    the free response of :func:`free_response` from ``(x0 - c_0, v0 - c_1)`` is added. For a unit ramp
    (``b = [0, 1]``) this is the classical ``x = t - 2 zeta/wn + ...``, with the steady lag ``2 zeta / wn``.

    References
    ----------
    Jazar & Marzbani (2024), §6.3 (eqs. 6.508-6.514) and Example 67 "Response to a polynomial and ramp input" (the
    text breaks off at its start; the method is the book's undetermined coefficients of §6.3).
    """
    t = _finite_array("t", t, "s", low=0.0)
    zeta = finite("zeta", zeta, _DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    b = _polynomial_coefficients("coefficients", coefficients)
    c = np.zeros(b.size + 2)
    for j in range(b.size - 1, -1, -1):
        c[j] = b[j] - 2.0 * zeta * (j + 1) / wn * c[j + 1] - (j + 2) * (j + 1) / wn**2 * c[j + 2]
    c = c[: b.size]
    c1 = c[1] if c.size > 1 else 0.0
    homogeneous = _free(t, zeta, wn, finite("x0", x0, "m") - c[0], finite("v0", v0, "m/s") - c1)
    return np.polynomial.polynomial.polyval(t, c) + homogeneous


def ramp_response(t, zeta: float, wn: float) -> np.ndarray:
    """Response to the unit ramp ``f(t)/k = t`` [m/s x s] from rest: :func:`polynomial_response` with ``b = [0, 1]``.

    For 0 < zeta < 1 this is
    ``x = t - 2 zeta/wn + e^{-zeta wn t} ((2 zeta/wn) cos wd t + ((2 zeta^2 - 1)/wd) sin wd t)``.

    Parameters
    ----------
    t : array_like
        Times [s], >= 0.
    zeta : float
        Damping ratio [-].
    wn : float
        Natural frequency [rad/s], > 0.

    References
    ----------
    Jazar & Marzbani (2024), §6.3 and Example 67.
    """
    return polynomial_response(t, zeta, wn, [0.0, 1.0])


def settling_time(zeta: float, wn: float, band: float = 0.02) -> float:
    """Exact settling time [s] of the step response: the last time ``|x/(F/k) - 1|`` equals ``band``.

    Parameters
    ----------
    zeta : float
        Damping ratio [-], > 0 (an undamped response never settles).
    wn : float
        Natural frequency [rad/s], > 0.
    band : float
        Half-width of the band as a fraction of the final value, in (0, 1) (default 0.02, the 2 % band).

    Returns
    -------
    float
        ``t_s`` [s]. Beside the book's rule ``4/(zeta wn)`` (eq. 6.585, :func:`step_metrics`) and the envelope
        estimate ``-ln(band sqrt(1 - zeta^2))/(zeta wn)`` (eq. 6.586), this is the time the response itself leaves
        the band for the last time (Example 66, zeta = 0.3, wn = 1 rad/s: 11.230 s, against 13.333 and 13.197 s).

    Notes
    -----
    For 0 < zeta < 1 the extremes of ``x - 1`` are at ``t_k = k pi / wd`` with ``|x - 1| = exp(-zeta wn t_k)``; the
    last one outside the band, ``k*``, is followed by the crossing of the band before the next zero of ``x - 1``,
    found by Brent's method (``k* = 0``: on the initial rise). For zeta >= 1 the response rises monotonically and
    ``1 - x = band`` has one root.

    References
    ----------
    Jazar & Marzbani (2024), §6.3, eqs. 6.585-6.586 and Example 66.
    """
    from scipy.optimize import brentq

    zeta = positive("zeta", zeta, _DIMENSIONLESS)
    wn = positive("wn", wn, "rad/s")
    band = in_range("band", band, 0.0, 1.0, _DIMENSIONLESS, closed=False)
    gap = lambda t: abs(1.0 - _free(np.array([t]), zeta, wn, 1.0, 0.0)[0] - 1.0) - band  # noqa: E731
    if zeta >= 1.0:
        hi = 1.0 / wn
        while gap(hi) > 0:
            hi *= 2.0
        return float(brentq(gap, 0.0, hi, xtol=1e-14, rtol=1e-13))
    wd = wn * math.sqrt((1.0 - zeta) * (1.0 + zeta))
    sigma = zeta * wn
    k = max(0, math.ceil(math.log(1.0 / band) * wd / (sigma * math.pi)) - 1)
    while k > 0 and math.exp(-sigma * k * math.pi / wd) <= band:
        k -= 1
    while math.exp(-sigma * (k + 1) * math.pi / wd) > band:
        k += 1
    # x - 1 = -exp(-sigma t) sqrt(1 + (sigma/wd)^2) cos(wd t - psi): its zero after the extreme t_k = k pi/wd
    psi = math.atan2(sigma, wd)
    zero = (0.5 * math.pi + psi + k * math.pi) / wd
    return float(brentq(gap, k * math.pi / wd, zero, xtol=1e-14, rtol=1e-13))


def identify_step(t, x, *, final_value: float | None = None) -> dict:
    """Identify ``zeta`` and ``wn`` from a measured step response (the inverse of Example 66).

    Parameters
    ----------
    t : array_like
        Sample times [s], increasing, with the step applied at t = 0 to the system at rest.
    x : array_like
        Measured response [any unit, e.g. m], same length as ``t``.
    final_value : float, optional
        The final value ``F/k`` in the unit of ``x`` if known; otherwise it is identified too.

    Returns
    -------
    dict
        ``zeta`` [-], ``wn`` [rad/s], ``final_value`` (unit of x), the first-guess ``peak_time`` [s] and
        ``overshoot`` [-] read off the record, and ``residual`` (RMS misfit over the final value, [-]).

    Notes
    -----
    The first guess inverts eqs. 6.580-6.583: from the peak (largest sample refined by a parabola) ``t_P`` and the
    overshoot ``S = x_P / (F/k) - 1``,

    .. math:: \\zeta = \\frac{-\\ln S}{\\sqrt{\\pi^2 + \\ln^2 S}}, \\qquad
              \\omega_n = \\frac{\\pi}{t_P \\sqrt{1 - \\zeta^2}},

    ("measuring only two of the four characteristics ... would be enough to evaluate xi, wn", §6.3), with ``F/k``
    first taken as the mean of the last tenth of the record when not given. The whole record is then fitted by
    least squares to ``(F/k) step_response(t; zeta, wn)`` (:func:`step_response`, eq. 6.569), which uses every
    sample and does not need the response to have settled. A response without overshoot starts the fit at
    ``zeta = 1.5``.

    Raises
    ------
    ParameterError
        If the inputs are not finite, of different lengths, not increasing in time, or the record is flat.

    References
    ----------
    Jazar & Marzbani (2024), §6.3, eqs. 6.569 and 6.577-6.583, Example 66.
    """
    from scipy.optimize import least_squares

    t = _finite_array("t", t, "s", low=0.0)
    x = _finite_array("x", x, "")
    if t.ndim != 1 or t.shape != x.shape or t.size < 10 or (np.diff(t) <= 0).any():
        raise ParameterError("t and x must be 1-D records of the same length (>= 10 samples), t increasing [s]")
    tail = x[int(0.9 * x.size):].mean()
    xf = tail if final_value is None else finite("final_value", final_value, "")
    if xf == 0.0 or np.ptp(x) == 0.0:
        raise ParameterError("the record must rise to a non-zero final value")
    y = x / xf
    i = int(np.argmax(y))
    if 0 < i < y.size - 1 and y[i] > 1.0:
        y0, y1, y2 = y[i - 1], y[i], y[i + 1]
        curvature = y0 - 2 * y1 + y2
        peak = y1 - (y0 - y2) ** 2 / (8 * curvature) if curvature < 0 else y1
        shift = 0.5 * (y0 - y2) / curvature if curvature < 0 else 0.0
        peak_time = t[i] + shift * 0.5 * (t[i + 1] - t[i - 1])
        overshoot = peak - 1.0
        log_s = math.log(overshoot)
        zeta0 = -log_s / math.sqrt(math.pi**2 + log_s**2)
        wn0 = math.pi / (peak_time * math.sqrt(1.0 - zeta0**2))
    else:
        peak_time, overshoot = math.inf, 0.0
        t63 = float(np.interp(1.0 - math.exp(-1.0), np.maximum.accumulate(y), t))
        zeta0 = 1.5
        wn0 = 1.0 / (t63 * (zeta0 - math.sqrt(zeta0**2 - 1.0)))  # the slow pole's time constant is about t63

    def model(p):
        zeta, wn = p[0], p[1]
        scale = p[2] if final_value is None else xf
        return scale * (1.0 - _free(t, zeta, wn, 1.0, 0.0)) - x

    start = [zeta0, wn0] + ([xf] if final_value is None else [])
    lower = [1e-6, 1e-9 * wn0] + ([-np.inf] if final_value is None else [])
    fit = least_squares(model, start, bounds=(lower, np.inf), x_scale="jac", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    scale = fit.x[2] if final_value is None else xf
    return {"zeta": float(fit.x[0]), "wn": float(fit.x[1]), "final_value": float(scale), "peak_time": float(peak_time),
            "overshoot": float(overshoot), "residual": float(np.sqrt(np.mean(fit.fun**2)) / abs(scale))}
