"""Spring and damper calculators of chapters 1 and 4 (Jazar & Marzbani 2024).

* :func:`coil_spring_rate` (eq. 1.5), :func:`cantilever_leaf_rate` (eq. 1.14), :func:`semi_elliptic_leaf_rate`
  (eqs. 1.16-1.17), :func:`quarter_elliptic_leaf_rate` (§1.2), :func:`torsion_bar_rate` (eqs. 1.23, 1.28);
* :func:`series` and :func:`parallel` for springs and dampers (eqs. 4.29-4.36) and :func:`dynamic_stiffness` of a
  spring and a damper in parallel (Kelvin-Voigt) or in series (Maxwell, e.g. a damper on a rubber top mount);
* :func:`unequal_length_preload`: two parallel springs of different free lengths (Example 14, eqs. 4.37-4.42);
* :func:`effective_mass`: a spring's own mass in a 1-DOF model, ``m + m_s/3`` (Example 15, eq. 4.44).

Material defaults of Example 2 (carbon spring steel): ``G = 80 GPa``, ``E = 210 GPa``
(:data:`SPRING_STEEL_G`, :data:`SPRING_STEEL_E`).

References
----------
Jazar & Marzbani (2024), ch. 1 "Springs" and ch. 4 "Mechanical Vibrations Modeling", §4.1.2-4.1.3.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError, nonnegative, positive

__all__ = ["SPRING_STEEL_G", "SPRING_STEEL_E", "coil_spring_rate", "cantilever_leaf_rate", "semi_elliptic_leaf_rate",
           "quarter_elliptic_leaf_rate", "torsion_bar_rate", "series", "parallel", "dynamic_stiffness",
           "unequal_length_preload", "effective_mass"]

SPRING_STEEL_G = 80e9
"""Shear modulus of carbon spring steel [Pa] (Jazar & Marzbani 2024, Example 2: 80 kN/mm^2)."""
SPRING_STEEL_E = 210e9
"""Young's modulus of carbon spring steel [Pa] (Jazar & Marzbani 2024, Example 2: 210 kN/mm^2)."""


def coil_spring_rate(wire_diameter: float, coil_diameter: float, active_coils: float, *,
                     shear_modulus: float = SPRING_STEEL_G) -> float:
    """Rate of a helical coil spring [N/m], ``k = G d^4 / (8 n D^3)`` (eq. 1.5).

    Parameters
    ----------
    wire_diameter : float
        Wire diameter d [m], > 0.
    coil_diameter : float
        Mean coil diameter D [m], > d.
    active_coils : float
        Number of active coils n [-], > 0.
    shear_modulus : float
        G [Pa], > 0 (default spring steel, 80 GPa).

    Notes
    -----
    The wire is a torsion bar of length ``pi D n`` twisted by ``F D/2``; eq. 1.5 neglects direct shear and the
    wire's curvature (Wahl's corrections). The book's eqs. 1.2 and 1.7 carry an extra ``p/l = 1/n`` factor (a
    misprint); eq. 1.5 is implemented. Halving the coils doubles the rate (eq. 1.11).

    References
    ----------
    Jazar & Marzbani (2024), §1.1, eqs. 1.4-1.5, 1.11.
    """
    d = positive("wire_diameter", wire_diameter, "m")
    D = positive("coil_diameter", coil_diameter, "m")
    if D <= d:
        raise ParameterError(f"coil_diameter must be > wire_diameter = {d} m, got {coil_diameter!r} m")
    n = positive("active_coils", active_coils, "(dimensionless)")
    return positive("shear_modulus", shear_modulus, "Pa") * d**4 / (8.0 * n * D**3)


def cantilever_leaf_rate(length: float, second_moment: float, *, youngs_modulus: float = SPRING_STEEL_E) -> float:
    """Tip rate of a cantilever leaf [N/m], ``k = 3 E I / l^3`` (eq. 1.14).

    Parameters
    ----------
    length : float
        Cantilever length l [m], > 0.
    second_moment : float
        Second moment of area I [m^4], > 0 (``b t^3 / 12`` for a rectangular leaf).
    youngs_modulus : float
        E [Pa], > 0 (default spring steel, 210 GPa).

    References
    ----------
    Jazar & Marzbani (2024), §1.2, eqs. 1.14-1.15 (cutting the length in half multiplies the rate by 8).
    """
    length = positive("length", length, "m")
    return 3.0 * positive("youngs_modulus", youngs_modulus, "Pa") * positive("second_moment", second_moment,
                                                                             "m^4") / length**3


def semi_elliptic_leaf_rate(half_length: float, width: float, thickness: float, *, leaves: int = 1,
                            full_length_leaves: int | None = None, youngs_modulus: float = SPRING_STEEL_E) -> float:
    """Rate ``2F/x`` of a semi-elliptic leaf spring [N/m] (load 2F at the centre, F at each eye).

    .. math:: k = \\frac{2F}{x} = \\left(2 + \\frac{n'}{n}\\right) \\frac{E n b t^3}{6 L^3}
              = \\frac{(2 n + n') E b t^3}{6 L^3}

    Parameters
    ----------
    half_length : float
        Half length L of the longest leaf (centre to eye) [m], > 0.
    width : float
        Leaf width b [m], > 0.
    thickness : float
        Leaf thickness t [m], > 0.
    leaves : int
        Number of leaves n, >= 1.
    full_length_leaves : int, optional
        Leaves running to the eyes, n' with ``1 <= n' <= n`` (default all: ``n' = n``); the others are graduated.
    youngs_modulus : float
        E [Pa], > 0 (default 210 GPa).

    Notes
    -----
    Each half is a cantilever loaded by F at its eye. Full-length leaves of uniform section give ``F/x = 3 E I/L^3``
    each, graduated leaves act as a triangular (constant-stress) cantilever with twice the flexibility, hence
    ``3 n' + 2 (n - n') = 2 n + n'`` (eq. 1.17). For one leaf, ``k = E b t^3 / (2 L^3)``: the book's eq. 1.16 prints
    ``E b t^3 / (4 L^3)``, which is ``F/x``, half of the ``2F/x`` it is labelled with; eq. 1.17 and the quarter-
    elliptic ratio of 1/16 (:func:`quarter_elliptic_leaf_rate`) agree with ``2F/x``, which is implemented.

    References
    ----------
    Jazar & Marzbani (2024), §1.2, eqs. 1.16-1.17.
    """
    L = positive("half_length", half_length, "m")
    b = positive("width", width, "m")
    t = positive("thickness", thickness, "m")
    n = _count("leaves", leaves, 1)
    full = n if full_length_leaves is None else _count("full_length_leaves", full_length_leaves, 1)
    if full > n:
        raise ParameterError(f"full_length_leaves must be in [1, leaves = {n}], got {full_length_leaves!r}")
    return (2 * n + full) * positive("youngs_modulus", youngs_modulus, "Pa") * b * t**3 / (6.0 * L**3)


def quarter_elliptic_leaf_rate(length: float, width: float, thickness: float, *,
                               youngs_modulus: float = SPRING_STEEL_E) -> float:
    """Rate of a quarter-elliptic (cantilever) leaf spring [N/m], ``3 E I / l^3`` with ``I = b t^3/12``.

    For the same overall length ``l = 2 L`` it is 1/16 of the semi-elliptic rate (§1.2).

    Parameters
    ----------
    length : float
        Cantilever length l [m], > 0.
    width, thickness : float
        Leaf width b and thickness t [m], > 0.
    youngs_modulus : float
        E [Pa], > 0 (default 210 GPa).

    References
    ----------
    Jazar & Marzbani (2024), §1.2 (Example 7) and eq. 1.14.
    """
    I = positive("width", width, "m") * positive("thickness", thickness, "m") ** 3 / 12.0  # noqa: E741
    return cantilever_leaf_rate(length, I, youngs_modulus=youngs_modulus)


def torsion_bar_rate(diameter: float, length: float, *, inner_diameter: float = 0.0,
                     shear_modulus: float = SPRING_STEEL_G) -> float:
    """Torsional rate of a solid or tubular bar [N m/rad], ``k = pi G (d_o^4 - d_i^4) / (32 l)`` (eqs. 1.23, 1.28).

    Parameters
    ----------
    diameter : float
        Outer diameter d_o [m], > 0.
    length : float
        Active length l [m], > 0.
    inner_diameter : float
        Inner diameter d_i [m], 0 <= d_i < d_o (default 0: solid bar).
    shear_modulus : float
        G [Pa], > 0 (default 80 GPa).

    References
    ----------
    Jazar & Marzbani (2024), §1.3, eqs. 1.19-1.23 and Example 9 (eqs. 1.27-1.28).
    """
    d = positive("diameter", diameter, "m")
    di = nonnegative("inner_diameter", inner_diameter, "m")
    if di >= d:
        raise ParameterError(f"inner_diameter must be in [0, diameter = {d}) m, got {inner_diameter!r}")
    return math.pi * positive("shear_modulus", shear_modulus, "Pa") * (d**4 - di**4) / (
        32.0 * positive("length", length, "m"))


def _count(name, value, low):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ParameterError(f"{name} must be a whole number >= {low}, got {value!r}")
    return int(value)


def _rates(rates, unit):
    if len(rates) < 1:
        raise ParameterError("give at least one rate")
    return [positive(f"rates[{i}]", r, unit) for i, r in enumerate(rates)]


def series(*rates: float) -> float:
    """Equivalent rate of springs (or dampers) in series: ``1/k_e = sum 1/k_i`` (eqs. 4.29, 4.32).

    Parameters
    ----------
    *rates : float
        Stiffnesses [N/m] (or damping coefficients [N s/m]), each > 0.

    References
    ----------
    Jazar & Marzbani (2024), Examples 11-12, eqs. 4.26-4.32 (``k_e`` is smaller than every ``k_i``); Example 3,
    eq. 1.12 (two half coils in series make the whole coil).
    """
    return 1.0 / sum(1.0 / r for r in _rates(rates, "N/m or N s/m"))


def parallel(*rates: float) -> float:
    """Equivalent rate of springs (or dampers) in parallel: ``k_e = sum k_i`` (eqs. 4.34, 4.36).

    Parameters
    ----------
    *rates : float
        Stiffnesses [N/m] (or damping coefficients [N s/m]), each > 0.

    References
    ----------
    Jazar & Marzbani (2024), Example 13, eqs. 4.33-4.36.
    """
    return float(sum(_rates(rates, "N/m or N s/m")))


def dynamic_stiffness(k: float, c: float, freq_hz, *, arrangement: str = "parallel") -> np.ndarray:
    """Complex dynamic stiffness ``F/X`` [N/m] of a spring ``k`` and a damper ``c`` at frequencies ``freq_hz``.

    ``"parallel"`` (Kelvin-Voigt): ``k + i w c``; ``"series"`` (Maxwell): ``(k i w c) / (k + i w c)``, the
    reciprocal sum of eq. 4.29 applied to the element impedances ``k`` and ``i w c``.

    Parameters
    ----------
    k : float
        Stiffness [N/m], > 0.
    c : float
        Damping coefficient [N s/m], > 0.
    freq_hz : array_like
        Frequencies [Hz], >= 0.
    arrangement : {"parallel", "series"}

    References
    ----------
    Jazar & Marzbani (2024), §4.1.2-4.1.3 (eqs. 4.11, 4.29-4.36).
    """
    k, c = positive("k", k, "N/m"), positive("c", c, "N s/m")
    f = np.asarray(freq_hz, dtype=float)
    if not (np.isfinite(f).all() and (f >= 0).all()):
        raise ParameterError("freq_hz must be finite numbers >= 0 Hz")
    iwc = 2j * np.pi * f * c
    if arrangement == "parallel":
        return k + iwc
    if arrangement == "series":
        return k * iwc / (k + iwc)
    raise ParameterError(f"arrangement must be one of ['parallel', 'series'], got {arrangement!r}")


def unequal_length_preload(k1: float, k2: float, offset: float) -> dict:
    """Two parallel springs whose free lengths differ by ``offset``, assembled to one length (Example 14).

    Spring 1 is the longer one: at assembly it is compressed by ``delta1`` and spring 2 stretched by ``delta2``
    with ``delta1 + delta2 = delta0`` and ``k1 delta1 = k2 delta2`` (eqs. 4.37-4.39):

    .. math:: \\delta_1 = \\frac{\\delta_0}{1 + k_1/k_2}, \\qquad \\delta_2 = \\frac{\\delta_0}{k_2/k_1 + 1}.

    Parameters
    ----------
    k1, k2 : float
        Rates of the longer and the shorter spring [N/m], > 0.
    offset : float
        Difference of free lengths ``delta0`` [m], >= 0.

    Returns
    -------
    dict
        ``delta1``, ``delta2`` [m]; ``preload`` [N], the internal force ``k1 delta1 = k2 delta2``;
        ``rate`` [N/m], the rate about the assembled position, ``k1 + k2`` (eq. 4.42: the preloads cancel).

    References
    ----------
    Jazar & Marzbani (2024), Example 14, eqs. 4.37-4.42.
    """
    k1, k2 = positive("k1", k1, "N/m"), positive("k2", k2, "N/m")
    d0 = nonnegative("offset", offset, "m")
    d1 = d0 / (1.0 + k1 / k2)
    d2 = d0 / (k2 / k1 + 1.0)
    return {"delta1": d1, "delta2": d2, "preload": k1 * d1, "rate": k1 + k2}


def effective_mass(mass: float, spring_mass: float) -> float:
    """Mass of a 1-DOF model of a mass on a spring that has its own mass: ``m_e = m + m_s/3`` [kg] (eq. 4.44).

    The spring's kinetic energy with a linear velocity profile along it, ``(1/2)(m_s/3) x'^2``, adds a third of
    its mass (Rayleigh). The natural frequency ``sqrt(k/m_e)`` then errs by about ``(m_s/m)^2/90`` (relative)
    against the exact wave solution ``beta tan beta = m_s/m``, ``w = beta sqrt(k/m_s)``.

    Parameters
    ----------
    mass : float
        Attached mass m [kg], >= 0.
    spring_mass : float
        Spring mass m_s [kg], >= 0 (their sum > 0).

    References
    ----------
    Jazar & Marzbani (2024), Example 15, eqs. 4.43-4.45.
    """
    m, ms = nonnegative("mass", mass, "kg"), nonnegative("spring_mass", spring_mass, "kg")
    if m + ms <= 0:
        raise ParameterError("mass + spring_mass must be > 0 kg")
    return m + ms / 3.0

