"""Tests of vv_mujoco.design.springs: spring and damper calculators (book ch. 1 and 4).

References: independent routes to each rate (the coil as an unwound torsion bar, leaf springs as cantilevers whose
tip deflection is integrated numerically by the unit-load method), the book's stated ratios (halved coil x2, halved
leaf x8, quarter-elliptic 1/16), a direct equilibrium solve for Example 14, and the exact wave solution of a
massive spring (and its discretization by vv_mujoco.mdof) for Example 15.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import vv_mujoco as vv
from vv_mujoco.design.springs import (SPRING_STEEL_E, SPRING_STEEL_G, cantilever_leaf_rate, coil_spring_rate,
                                      dynamic_stiffness, effective_mass, parallel, quarter_elliptic_leaf_rate,
                                      semi_elliptic_leaf_rate, series, torsion_bar_rate, unequal_length_preload)
from vv_mujoco.mdof import chain


def _tip_rate(length, width_at, thickness, E=SPRING_STEEL_E):
    """Tip rate F/delta of a cantilever of width ``width_at(x)`` (x from the loaded tip), by the unit-load method:
    delta = int_0^L M m / (E I) dx with M = F x, m = x, I = b(x) t^3 / 12."""
    flexibility, _ = quad(lambda x: x * x / (E * width_at(x) * thickness**3 / 12.0), 0.0, length, epsabs=0,
                          epsrel=1e-12)
    return 1.0 / flexibility


def test_coil_rate_equals_the_unwound_wire_as_a_torsion_bar():
    """Asserts G d^4 / (8 n D^3) (eq. 1.5) equals the torsion-bar rate (eq. 1.23) of the wire, length pi D n, seen
    through the lever D/2, and that half the coils double the rate (eq. 1.11) while the two halves in series give
    the whole (eq. 1.12)."""
    d, D, n = 0.012, 0.1, 8.0
    k = coil_spring_rate(d, D, n)
    assert k == pytest.approx(torsion_bar_rate(d, np.pi * D * n) / (D / 2) ** 2, rel=1e-14)
    assert k == pytest.approx(SPRING_STEEL_G * d**4 / (8 * n * D**3), rel=1e-15)
    half = coil_spring_rate(d, D, n / 2)
    assert half == pytest.approx(2 * k, rel=1e-15) and series(half, half) == pytest.approx(k, rel=1e-15)


@pytest.mark.parametrize("leaves, full", [(1, 1), (4, 4), (6, 2), (9, 1)])
def test_leaf_spring_rate_equals_two_integrated_cantilevers(leaves, full):
    """Asserts the semi-elliptic rate 2F/x of eq. 1.17 equals twice the parallel tip rates of a uniform cantilever of
    the full-length leaves and a triangular (constant-stress) cantilever of the graduated ones, each integrated
    numerically (unit-load method)."""
    L, b, t = 0.6, 0.06, 0.008
    rate = _tip_rate(L, lambda x: full * b, t)
    if leaves > full:
        rate = parallel(rate, _tip_rate(L, lambda x: (leaves - full) * b * x / L, t))
    assert semi_elliptic_leaf_rate(L, b, t, leaves=leaves, full_length_leaves=full) == pytest.approx(2 * rate,
                                                                                                      rel=1e-10)


def test_leaf_spring_ratios_of_chapter_1():
    """Asserts a cantilever of half the length is 8 times stiffer (eq. 1.15), one leaf gives E b t^3 / (2 L^3)
    (twice the printed eq. 1.16, which is F/x), and a quarter-elliptic spring of the same overall length has 1/16
    of the semi-elliptic rate (Example 7)."""
    L, b, t = 0.6, 0.06, 0.008
    I = b * t**3 / 12  # noqa: E741
    assert cantilever_leaf_rate(L / 2, I) == pytest.approx(8 * cantilever_leaf_rate(L, I), rel=1e-14)
    single = semi_elliptic_leaf_rate(L, b, t)
    assert single == pytest.approx(SPRING_STEEL_E * b * t**3 / (2 * L**3), rel=1e-14)
    assert single == pytest.approx(2 * cantilever_leaf_rate(L, I), rel=1e-14)
    assert quarter_elliptic_leaf_rate(2 * L, b, t) == pytest.approx(single / 16, rel=1e-14)


def test_tube_rate_is_the_solid_bar_minus_its_core():
    """Asserts the tube rate of eq. 1.28 equals the solid bar of the outer diameter minus the solid bar of the
    inner one (eq. 1.23) and G J / l with J = pi d^4 / 32 (eqs. 1.19, 1.22)."""
    do, di, length = 0.03, 0.022, 1.1
    tube = torsion_bar_rate(do, length, inner_diameter=di)
    assert tube == pytest.approx(torsion_bar_rate(do, length) - torsion_bar_rate(di, length), rel=1e-13)
    assert torsion_bar_rate(do, length) == pytest.approx(SPRING_STEEL_G * np.pi * do**4 / 32 / length, rel=1e-15)


def test_series_and_parallel_rates_and_dynamic_stiffness():
    """Asserts series rates are below every member and parallel rates their sum (Examples 11-13), and the Maxwell
    element's dynamic stiffness is the series sum of the impedances k and i w c, tending to i w c at low and to k at
    high frequency."""
    rates = (3e4, 2e4, 1e4)
    assert series(*rates) == pytest.approx(1 / (1 / 3e4 + 1 / 2e4 + 1 / 1e4), rel=1e-15) and series(*rates) < 1e4
    assert parallel(*rates) == 6e4
    f = np.array([1e-9, 1.0, 1e9])
    k, c = 5e5, 2e3
    maxwell = dynamic_stiffness(k, c, f, arrangement="series")
    iwc = 2j * np.pi * f * c
    assert maxwell == pytest.approx(1 / (1 / k + 1 / iwc), rel=1e-12)
    assert maxwell[0] == pytest.approx(iwc[0], rel=1e-6) and maxwell[-1] == pytest.approx(k, rel=1e-5)
    assert dynamic_stiffness(k, c, f) == pytest.approx(k + iwc, rel=1e-15)


def test_unequal_length_preloads_equal_a_direct_equilibrium_solve():
    """Asserts Example 14's deflections, preload and rate equal those of a direct solve: assembled length y with
    k1 (L + d0 - y) = k2 (y - L), and the net force after a further displacement x, -(k1 + k2) x."""
    k1, k2, d0, L = 3e4, 5e4, 0.012, 0.3
    y = np.linalg.solve([[k1 + k2]], [k1 * (L + d0) + k2 * L])[0]
    result = unequal_length_preload(k1, k2, d0)
    assert result["delta1"] == pytest.approx(L + d0 - y, rel=1e-12)
    assert result["delta2"] == pytest.approx(y - L, rel=1e-12)
    assert result["preload"] == pytest.approx(k1 * (L + d0 - y), rel=1e-12) == k2 * (y - L)
    x = 1e-3
    net = k1 * (L + d0 - (y + x)) - k2 * ((y + x) - L)
    assert -net / x == pytest.approx(result["rate"], rel=1e-9)


@pytest.mark.parametrize("ratio", [0.05, 0.2, 0.5])
def test_effective_mass_frequency_against_the_wave_solution(ratio):
    """Asserts sqrt(k / (m + m_s/3)) (eq. 4.44) is within (m_s/m)^2 / 80 of the exact frequency of a mass on a
    uniform massive spring, beta tan beta = m_s/m (the Rayleigh error is (m_s/m)^2/90 to leading order), and that
    a 100-mass chain (vv_mujoco.mdof) reproduces that exact frequency to 1e-5."""
    m, k = 10.0, 4e4
    ms = ratio * m
    beta = brentq(lambda b: b * np.tan(b) - ratio, 1e-9, np.pi / 2 - 1e-12, xtol=1e-15)
    exact = beta * np.sqrt(k / ms)
    rayleigh = np.sqrt(k / effective_mass(m, ms))
    assert 0 < rayleigh / exact - 1 <= ratio**2 / 80
    n = 100  # consistent (trapezoidal) lumping: the chain's frequency errs by O((beta/n)^2 / 12) < 4e-6
    masses = np.full(n, ms / n)
    masses[-1] = ms / (2 * n) + m
    discrete = chain(masses, np.full(n, k * n)).modes().omega[0]
    assert discrete == pytest.approx(exact, rel=1e-5)


@pytest.mark.parametrize("call, match", [
    (lambda: coil_spring_rate(0.02, 0.01, 8), "coil_diameter must be > wire_diameter"),
    (lambda: coil_spring_rate(0.012, 0.1, 0), "active_coils"),
    (lambda: semi_elliptic_leaf_rate(0.6, 0.06, 0.008, leaves=2, full_length_leaves=3), "full_length_leaves"),
    (lambda: semi_elliptic_leaf_rate(0.6, 0.06, 0.008, leaves=2.5), "leaves must be a whole number"),
    (lambda: torsion_bar_rate(0.02, 1.0, inner_diameter=0.02), "inner_diameter"),
    (lambda: series(), "at least one rate"),
    (lambda: parallel(1.0, -2.0), r"rates\[1\]"),
    (lambda: dynamic_stiffness(1.0, 1.0, [1.0], arrangement="diagonal"), "arrangement"),
    (lambda: unequal_length_preload(1.0, 1.0, -0.1), "offset"),
    (lambda: effective_mass(0.0, 0.0), "mass \\+ spring_mass"),
])
def test_bad_calculator_inputs_are_refused_by_name(call, match):
    """Asserts bad calculator inputs raise ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=match):
        call()
