"""Closed forms for white road velocity (Jazar & Marzbani 2024, §8.4, §9): its intensity, the road that has it,
and the variances of the quarter car and the 1/8 car's travel under it.

A road with ``Gd(n) = Gd(n0) (n/n0)^-2`` (ISO 8608's w = 2) seen at speed v has a white velocity, one-sided PSD
``G_v = 4 pi^2 n0^2 Gd(n0) v`` [(m/s)^2/Hz], i.e. ``E[y'(t) y'(t + tau)] = q delta(tau)`` with the intensity
``q = G_v / 2 = 2 pi^2 n0^2 Gd(n0) v`` [m^2/s].

References
----------
M. Gobbi and G. Mastinu (2001), "Analytical description and optimization of the dynamic behaviour of passively
suspended road vehicles", J. Sound Vib. 245(3), 457-481 (re-derived here from the Lyapunov equation); ISO 8608:2016.
"""

from __future__ import annotations

import numpy as np

from .._checks import ParameterError, positive
from ..roads import RoadPSD, check_psd
from .families import OneEighthFamily, QuarterCarFamily

__all__ = ["ACCEL", "TRAVEL", "white_velocity_intensity", "white_velocity_road",
           "quarter_car_white_variances", "one_eighth_white_travel_variance"]

ACCEL = "body_accel"
TRAVEL = "suspension_travel"


def white_velocity_intensity(road: RoadPSD, speed: float) -> float:
    """Intensity ``q`` [m^2/s] of the white road velocity of a w = 2 road at ``speed``.

    .. math:: q = 2 \\pi^2 n_0^2 G_d(n_0) v, \\qquad E[\\dot y(t) \\dot y(t+\\tau)] = q\\,\\delta(\\tau),

    i.e. half the one-sided velocity PSD ``G_v = (2 pi f)^2 Gd(f/v)/v = 4 pi^2 n0^2 Gd(n0) v`` [(m/s)^2/Hz].

    Parameters
    ----------
    road : RoadPSD
        Road with waviness ``w = 2`` (band limits are ignored here).
    speed : float
        Speed [m/s], > 0.

    References
    ----------
    ISO 8608:2016 (w = 2); Jazar & Marzbani (2024), §8.4.
    """
    speed = positive("speed", speed, "m/s")
    check_psd(road)
    if road.w != 2.0:
        raise ParameterError(f"the road velocity is white only for waviness w = 2, got w = {road.w!r}")
    return 2.0 * np.pi**2 * road.n0**2 * road.gd_n0 * speed


def white_velocity_road(velocity_psd: float, speed: float, *, f_min: float | None = None,
                        f_max: float | None = None) -> RoadPSD:
    """The road whose velocity seen at ``speed`` is white with one-sided PSD ``velocity_psd``, optionally band-limited.

    Parameters
    ----------
    velocity_psd : float
        One-sided road-velocity PSD ``G_v`` [(m/s)^2/Hz], > 0.
    speed : float
        Speed [m/s], > 0, at which the band limits below apply.
    f_min, f_max : float, optional
        Temporal band limits [Hz] (``f_max`` is required for the 1/8 car's acceleration).

    Returns
    -------
    RoadPSD
        ``Gd(n0) = G_v / (4 pi^2 n0^2 v)`` with w = 2, n0 = 0.1 cycle/m and the band ``[f_min, f_max] / v``.
    """
    velocity_psd = positive("velocity_psd", velocity_psd, "(m/s)^2/Hz")
    speed = positive("speed", speed, "m/s")
    n_min = None if f_min is None else positive("f_min", f_min, "Hz") / speed
    n_max = None if f_max is None else positive("f_max", f_max, "Hz") / speed
    n0 = 0.1
    return RoadPSD(velocity_psd / (4.0 * np.pi**2 * n0**2 * speed), 2.0, n0, n_min, n_max)


def quarter_car_white_variances(ms, mu, ks, cs, kt, intensity) -> dict:
    """Closed-form variances of the quarter car (``ct = 0``) for white road velocity of intensity ``q``.

    Parameters
    ----------
    ms, mu : float
        Sprung and unsprung mass [kg], > 0.
    ks, cs : float or array_like
        Suspension stiffness [N/m] and damping [N s/m], > 0 (broadcast).
    kt : float
        Tire stiffness [N/m], > 0.
    intensity : float
        ``q`` [m^2/s] of :func:`white_velocity_intensity`, > 0.

    Returns
    -------
    dict
        ``body_accel`` [(m/s^2)^2], ``suspension_travel`` [m^2], ``tire_force`` [N^2] (dynamic part) and
        ``tire_deflection`` [m^2]:

        .. math:: \\sigma_{\\ddot x_s}^2 = \\frac{q}{2 m_s^2}\\Bigl(k_t c_s + \\frac{k_s^2 (m_s + m_u)}{c_s}\\Bigr),
                  \\qquad \\sigma_{z}^2 = \\frac{q (m_s + m_u)}{2 c_s},

        .. math:: \\sigma_{F}^2 = \\frac{q}{2 c_s m_s^2}\\Bigl(k_t c_s^2 (m_s + m_u)^2 + k_s^2 (m_s + m_u)^3
                  - 2 k_s k_t m_s m_u (m_s + m_u) + k_t^2 m_s^2 m_u\\Bigr).

    Notes
    -----
    The travel variance does not depend on ``ks`` or ``kt``. For a fixed ``ks`` the acceleration is least at
    ``cs* = ks sqrt((ms + mu)/kt)``. Derived from the Lyapunov equation of the state (travel, tire deflection,
    body and wheel velocity) driven by the white road velocity; the acceleration and travel forms are those of
    Gobbi & Mastinu (2001).

    References
    ----------
    Jazar & Marzbani (2024), §9 (quarter car, eq. 5.14 with ``c_u = 0``); Gobbi & Mastinu (2001), J. Sound Vib.
    245(3), 457-481.
    """
    ms, mu, kt = (positive(n, v, u) for n, v, u in (("ms", ms, "kg"), ("mu", mu, "kg"), ("kt", kt, "N/m")))
    q = positive("intensity", intensity, "m^2/s")
    ks, cs = QuarterCarFamily(ms, mu, kt).arrays(ks, cs)
    if (cs <= 0).any():
        raise ParameterError("cs must be > 0 N s/m: without damping the white-velocity variances are unbounded")
    m = ms + mu
    force = q / (2 * cs * ms**2) * (kt * cs**2 * m**2 + ks**2 * m**3 - 2 * ks * kt * ms * mu * m + kt**2 * ms**2 * mu)
    return {ACCEL: q / (2 * ms**2) * (kt * cs + ks**2 * m / cs), TRAVEL: q * m / (2 * cs), "tire_force": force,
            "tire_deflection": force / kt**2}


def one_eighth_white_travel_variance(zeta, wn, intensity) -> np.ndarray:
    """Travel variance [m^2] of the 1/8 car for white road velocity: ``q / (4 zeta wn)``.

    From ``Z / Y' = -s / (s^2 + 2 zeta wn s + wn^2)``, whose squared H2 norm is ``1 / (4 zeta wn)``. The absolute
    acceleration has no such bound (see the module notes); it needs a band-limited road.

    Parameters
    ----------
    zeta : float or array_like
        Damping ratio [-], > 0.
    wn : float or array_like
        Natural frequency [rad/s], > 0.
    intensity : float
        ``q`` [m^2/s], > 0.

    References
    ----------
    Jazar & Marzbani (2024), §8.4.
    """
    wn, zeta = OneEighthFamily().arrays(wn, zeta)
    if (zeta <= 0).any():
        raise ParameterError("zeta must be > 0: the undamped travel variance is unbounded")
    return positive("intensity", intensity, "m^2/s") / (4.0 * zeta * wn)
