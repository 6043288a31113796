"""Frahm's vibration absorber with Den Hartog's optimal tuning, and the matrices of absorber and seat models.

An absorber of mass ``m2 = mu m1`` on a spring ``k2`` and damper ``c`` is attached to a primary mass ``m1`` on a
spring ``k1`` driven by a harmonic force. With ``w1 = sqrt(k1/m1)``, ``g = w/w1``, ``f = w2/w1``
(``w2 = sqrt(k2/m2)``) and Den Hartog's damping ratio ``zeta = c / (2 m2 w1)``, the primary's response is

.. math:: \\frac{X_1}{X_{st}} = \\frac{f^2 - g^2 + 2 i \\zeta g}
          {(1 + \\mu f^2 - g^2 + 2 i \\zeta \\mu g)(f^2 - g^2 + 2 i \\zeta g) - \\mu (f^2 + 2 i \\zeta g)^2},
          \\qquad X_{st} = F / k_1 .

Every curve of the family ``zeta in [0, inf)`` passes through two fixed points. Den Hartog's tuning
``f = 1/(1 + mu)`` makes them equally high, ``|X1/X_st| = sqrt(1 + 2/mu)``, at
``g^2 = (1 -+ sqrt(mu/(2 + mu)))/(1 + mu)``; the damping that makes the curve flat at the lower (upper) point is
``zeta^2 = mu (3 -+ sqrt(mu/(mu + 2))) / (8 (1 + mu)^3)``, and their mean square is the optimum
``zeta_opt = sqrt(3 mu / (8 (1 + mu)^3))`` (equivalently ``c/(2 m2 w2) = sqrt(3 mu / (8 (1 + mu)))``).

The undamped absorber tuned to the forcing (``w2 = w``, Frahm) holds the primary still, ``X1 = 0``.

:func:`absorber_system`, :func:`quarter_car_with_absorber` and :func:`quarter_car_with_seat` return the M, C, K
of body + absorber, quarter car + absorber and quarter car + seat (Example 37) as :class:`vv_mujoco.mdof.MDOF`
objects with their force or road input vectors, for analysis and for cross-checks against a MuJoCo model.

References
----------
Jazar & Marzbani (2024), §9.5 "Frahm Theory of Vibration Absorber" (text not in the available seed) and Example 37
(quarter car with a driver's seat, eqs. 5.244-5.252). J. P. Den Hartog (1956), *Mechanical Vibrations*, 4th ed.,
McGraw-Hill, §3.3 (Dover reprint 1985); J. E. Brock (1946), "A note on the damped vibration absorber", J. Appl.
Mech. 13, A284; H. Frahm (1911), US Patent 989,958.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import ParameterError, nonnegative, one_of, positive
from ..mdof import MDOF
from ..params import QuarterCar

__all__ = ["den_hartog", "tune_absorber", "absorber_frf", "absorber_system", "RoadInputSystem",
           "quarter_car_with_absorber", "quarter_car_with_seat"]


def den_hartog(mass_ratio: float) -> dict:
    """Den Hartog's optimal absorber for an undamped, force-excited primary system.

    Parameters
    ----------
    mass_ratio : float
        ``mu = m2 / m1`` [-], > 0.

    Returns
    -------
    dict
        ``freq_ratio``: ``f = w2/w1 = 1/(1 + mu)``; ``zeta``: ``c/(2 m2 w1) = sqrt(3 mu/(8 (1 + mu)^3))``;
        ``absorber_zeta``: ``c/(2 m2 w2) = sqrt(3 mu/(8 (1 + mu)))``; ``peak``: the fixed-point height
        ``sqrt(1 + 2/mu)`` of ``|X1/X_st|``; ``fixed_points``: the two ``g = w/w1`` of the fixed points (lower,
        upper); ``zeta_fixed``: the dampings that make the curve flat at each of them,
        ``sqrt(mu (3 -+ sqrt(mu/(mu + 2))) / (8 (1 + mu)^3))`` (their root mean square is ``zeta``).

    References
    ----------
    Den Hartog (1956), §3.3; Brock (1946); Jazar & Marzbani (2024), §9.5.
    """
    mu = positive("mass_ratio", mass_ratio, "(dimensionless)")
    root = np.sqrt(mu / (2.0 + mu))
    g2 = np.array([1.0 - root, 1.0 + root]) / (1.0 + mu)
    zeta_fixed = np.sqrt(mu * (3.0 + np.array([-1.0, 1.0]) * np.sqrt(mu / (mu + 2.0))) / (8.0 * (1.0 + mu) ** 3))
    return {"freq_ratio": 1.0 / (1.0 + mu), "zeta": float(np.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3))),
            "absorber_zeta": float(np.sqrt(3.0 * mu / (8.0 * (1.0 + mu)))), "peak": float(np.sqrt(1.0 + 2.0 / mu)),
            "fixed_points": np.sqrt(g2), "zeta_fixed": zeta_fixed}


def tune_absorber(primary_mass: float, primary_stiffness: float, mass_ratio: float) -> dict:
    """Absorber mass [kg], stiffness [N/m] and damping [N s/m] of Den Hartog's optimum for a primary ``(m1, k1)``.

    ``m2 = mu m1``, ``k2 = m2 (f w1)^2``, ``c = 2 zeta m2 w1`` with :func:`den_hartog`.

    Parameters
    ----------
    primary_mass : float
        m1 [kg], > 0.
    primary_stiffness : float
        k1 [N/m], > 0.
    mass_ratio : float
        mu [-], > 0.
    """
    m1 = positive("primary_mass", primary_mass, "kg")
    k1 = positive("primary_stiffness", primary_stiffness, "N/m")
    opt = den_hartog(mass_ratio)
    w1 = np.sqrt(k1 / m1)
    m2 = mass_ratio * m1
    return {"mass": m2, "stiffness": m2 * (opt["freq_ratio"] * w1) ** 2, "damping": 2.0 * opt["zeta"] * m2 * w1}


def absorber_frf(freq_ratio, mass_ratio: float, tuning: float, zeta: float) -> np.ndarray:
    """Complex primary response ``X1 / X_st`` of the absorbed system (module docstring formula).

    Parameters
    ----------
    freq_ratio : array_like
        ``g = w / w1`` [-], >= 0.
    mass_ratio : float
        ``mu = m2/m1`` [-], > 0.
    tuning : float
        ``f = w2 / w1`` [-], > 0.
    zeta : float
        ``c / (2 m2 w1)`` [-], >= 0.

    Returns
    -------
    numpy.ndarray of complex
        ``X1 / (F/k1)``; the steady primary motion under ``Re(F e^{i w t})`` is ``Re((X1/X_st) (F/k1) e^{i w t})``.

    References
    ----------
    Den Hartog (1956), §3.3; Jazar & Marzbani (2024), §9.5.
    """
    g = np.asarray(freq_ratio, dtype=float)
    if not (np.isfinite(g).all() and (g >= 0).all()):
        raise ParameterError("freq_ratio must be finite numbers >= 0 (dimensionless)")
    mu = positive("mass_ratio", mass_ratio, "(dimensionless)")
    f = positive("tuning", tuning, "(dimensionless)")
    z = nonnegative("zeta", zeta, "(dimensionless)")
    d = 2j * z * g
    numerator = f**2 - g**2 + d
    return numerator / ((1.0 + mu * f**2 - g**2 + mu * d) * numerator - mu * (f**2 + d) ** 2)


def absorber_system(primary_mass: float, primary_stiffness: float, absorber_mass: float, absorber_stiffness: float,
                    absorber_damping: float, *, primary_damping: float = 0.0) -> MDOF:
    """M, C, K of a primary mass on a spring with an absorber: coordinates ``("primary", "absorber")``.

    ``M = diag(m1, m2)``, ``K = [[k1 + k2, -k2], [-k2, k2]]``, ``C = [[c1 + c, -c], [-c, c]]``; the force acts on
    the primary, ``f = [F, 0]``.

    Parameters
    ----------
    primary_mass, primary_stiffness : float
        m1 [kg], k1 [N/m], > 0.
    absorber_mass, absorber_stiffness : float
        m2 [kg], k2 [N/m], > 0.
    absorber_damping : float
        c [N s/m], >= 0.
    primary_damping : float
        c1 [N s/m], >= 0 (default 0).

    References
    ----------
    Jazar & Marzbani (2024), §9.5 and eqs. 5.253-5.255 (the 2-DOF chain); Den Hartog (1956), §3.3.
    """
    m1, k1 = positive("primary_mass", primary_mass, "kg"), positive("primary_stiffness", primary_stiffness, "N/m")
    m2, k2 = positive("absorber_mass", absorber_mass, "kg"), positive("absorber_stiffness", absorber_stiffness, "N/m")
    c = nonnegative("absorber_damping", absorber_damping, "N s/m")
    c1 = nonnegative("primary_damping", primary_damping, "N s/m")
    return MDOF(np.diag([m1, m2]), [[c1 + c, -c], [-c, c]], [[k1 + k2, -k2], [-k2, k2]],
                coordinates=("primary", "absorber"))


@dataclass(frozen=True)
class RoadInputSystem:
    """A linear system driven by the road through its tire: ``M q'' + C q' + K q = kr y + cr y'``.

    Attributes
    ----------
    system : MDOF
        The matrices and named coordinates.
    kr : (n,) road stiffness input [N/m]; cr : (n,) road damping input [N s/m].
    """

    system: MDOF
    kr: np.ndarray
    cr: np.ndarray

    def road_frf(self, freq_hz) -> np.ndarray:
        """Coordinate responses per metre of road, ``(nf, n)`` complex (order of ``system.coordinates``)."""
        return self.system.base_frf(freq_hz, self.kr, self.cr)


def _check_car(car) -> QuarterCar:
    if not isinstance(car, QuarterCar):
        raise ParameterError(f"car must be a vv_mujoco.QuarterCar, got {type(car).__name__}")
    return car


def quarter_car_with_absorber(car, absorber_mass: float, absorber_stiffness: float, absorber_damping: float, *,
                              attach: str = "body") -> RoadInputSystem:
    """The quarter car with an absorber on the body or the wheel: coordinates ``("body", "wheel", "absorber")``.

    Displacements from static equilibrium, z up. The absorber spring-damper acts between the absorber mass and the
    ``attach`` mass; the tire is the road input, ``kr = [0, kt, 0]``, ``cr = [0, ct, 0]``.

    Parameters
    ----------
    car : QuarterCar
        The linear quarter car (nonlinear elements are not represented).
    absorber_mass, absorber_stiffness : float
        [kg], [N/m], > 0.
    absorber_damping : float
        [N s/m], >= 0.
    attach : {"body", "wheel"}

    References
    ----------
    Jazar & Marzbani (2024), §9.5 and eq. 5.14.
    """
    car = _check_car(car)
    ma, ka = positive("absorber_mass", absorber_mass, "kg"), positive("absorber_stiffness", absorber_stiffness, "N/m")
    ca = nonnegative("absorber_damping", absorber_damping, "N s/m")
    j = {"body": 0, "wheel": 1}[one_of("attach", attach, {"body", "wheel"})]

    def matrix(ks, kt, k_abs):
        out = np.zeros((3, 3))
        out[:2, :2] = [[ks, -ks], [-ks, ks + kt]]
        for a, b in ((j, j), (2, 2)):
            out[a, b] += k_abs
        out[j, 2] -= k_abs
        out[2, j] -= k_abs
        return out

    system = MDOF(np.diag([car.ms, car.mu, ma]), matrix(car.cs, car.ct, ca), matrix(car.ks, car.kt, ka),
                  coordinates=("body", "wheel", "absorber"))
    return RoadInputSystem(system, np.array([0.0, car.kt, 0.0]), np.array([0.0, car.ct, 0.0]))


def quarter_car_with_seat(car, seat_mass: float, seat_stiffness: float, seat_damping: float) -> RoadInputSystem:
    """The quarter car with a driver's seat (Example 37): coordinates ``("wheel", "body", "driver")``.

    .. math:: [m] = \\mathrm{diag}(m_u, m_s, m_d), \\quad
              [k] = \\begin{bmatrix} k_u + k_s & -k_s & 0 \\\\ -k_s & k_s + k_d & -k_d \\\\ 0 & -k_d & k_d
              \\end{bmatrix}, \\quad [c] \\text{ alike with } c_u, c_s, c_d,

    with the road input ``kr = [k_u, 0, 0]``, ``cr = [c_u, 0, 0]`` (``k_u = kt``, ``c_u = ct`` of the car).

    Parameters
    ----------
    car : QuarterCar
    seat_mass : float
        Driver and seat cushion mass m_d [kg], > 0.
    seat_stiffness : float
        k_d [N/m], > 0.
    seat_damping : float
        c_d [N s/m], >= 0.

    References
    ----------
    Jazar & Marzbani (2024), Example 37, eqs. 5.244-5.252.
    """
    car = _check_car(car)
    md, kd = positive("seat_mass", seat_mass, "kg"), positive("seat_stiffness", seat_stiffness, "N/m")
    cd = nonnegative("seat_damping", seat_damping, "N s/m")

    def matrix(ku, ks, k_seat):
        return np.array([[ku + ks, -ks, 0.0], [-ks, ks + k_seat, -k_seat], [0.0, -k_seat, k_seat]])

    system = MDOF(np.diag([car.mu, car.ms, md]), matrix(car.ct, car.cs, cd), matrix(car.kt, car.ks, kd),
                  coordinates=("wheel", "body", "driver"))
    return RoadInputSystem(system, np.array([car.kt, 0.0, 0.0]), np.array([car.ct, 0.0, 0.0]))
