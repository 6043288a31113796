"""Tests of vv_mujoco.design.absorber: Frahm's absorber, Den Hartog's tuning, absorber and seat matrices (book §9.5,
Example 37).

References: numerical root finding and differentiation on the FRFs of the 2-DOF matrices (MDOF receptance, a linear
solve independent of the closed-form FRF), Den Hartog's published fixed-point results, the book's printed matrices
(eqs. 5.245-5.247) and LinearModel.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

import vv_mujoco as vv
from vv_mujoco.design import (absorber_frf, absorber_system, den_hartog, quarter_car_with_absorber,
                              quarter_car_with_seat, tune_absorber)

MASS_RATIOS = [0.02, 0.1, 0.25]


def _matrix_frf(mu, f, zeta, g):
    """|X1 / X_st| from the MDOF receptance of m1 = 1, k1 = 1 with the absorber (w1 = 1)."""
    system = absorber_system(1.0, 1.0, mu, mu * f**2, 2.0 * zeta * mu)
    return np.abs(system.frf(np.atleast_1d(g) / (2 * np.pi), [1.0, 0.0])[:, 0])


@pytest.mark.parametrize("mu", MASS_RATIOS)
def test_closed_form_frf_equals_the_matrix_receptance(mu):
    """Asserts the closed-form X1/X_st equals the 2-DOF receptance of absorber_system (1e-10), for several tunings
    and dampings."""
    g = np.linspace(0.3, 2.0, 400)
    for f, zeta in [(1.0, 0.0), (0.9, 0.1), (1 / (1 + mu), 0.3)]:
        assert np.abs(absorber_frf(g, mu, f, zeta)) == pytest.approx(_matrix_frf(mu, f, zeta, g), rel=1e-10)


@pytest.mark.parametrize("mu", MASS_RATIOS)
def test_optimal_tuning_puts_both_fixed_points_at_den_hartogs_height(mu):
    """Asserts that at f = 1/(1 + mu) the frequencies where the undamped and the locked (zeta = 1e7) receptances
    cross are Den Hartog's fixed points and both lie at sqrt(1 + 2/mu) (found by brentq on the matrix FRFs)."""
    opt = den_hartog(mu)
    f = opt["freq_ratio"]
    gap = lambda g: _matrix_frf(mu, f, 0.0, g)[0] - _matrix_frf(mu, f, 1e7, g)[0]  # noqa: E731
    roots = []
    for guess in opt["fixed_points"]:
        lo, hi = guess * 0.97, guess * 1.03
        roots.append(brentq(gap, lo, hi, xtol=1e-14))
    assert roots == pytest.approx(opt["fixed_points"], rel=1e-9)
    heights = [_matrix_frf(mu, f, 0.0, g)[0] for g in roots]
    assert heights == pytest.approx([np.sqrt(1 + 2 / mu)] * 2, rel=1e-8)
    for zeta in (0.01, 0.1, 1.0):  # every damping passes through them
        assert _matrix_frf(mu, f, zeta, np.array(roots)) == pytest.approx(heights, rel=1e-7)


@pytest.mark.parametrize("mu", MASS_RATIOS)
def test_each_fixed_point_damping_makes_the_curve_flat_there(mu):
    """Asserts that zeta_fixed[i] gives a zero slope of |X1/X_st| at fixed point i (central differences on the
    matrix FRF, against the slope at 0.8 and 1.25 times it) and that zeta_opt is their root mean square."""
    opt = den_hartog(mu)
    f = opt["freq_ratio"]
    h = 1e-6
    slope = lambda z, g: (_matrix_frf(mu, f, z, g + h)[0] - _matrix_frf(mu, f, z, g - h)[0]) / (2 * h)  # noqa: E731
    for g, zeta in zip(opt["fixed_points"], opt["zeta_fixed"]):
        flat = abs(slope(zeta, g))
        assert flat < 1e-3 * min(abs(slope(0.8 * zeta, g)), abs(slope(1.25 * zeta, g)))
    assert opt["zeta"] == pytest.approx(np.sqrt(np.mean(opt["zeta_fixed"] ** 2)), rel=1e-12)
    assert opt["absorber_zeta"] == pytest.approx(opt["zeta"] * (1 + mu), rel=1e-12)


@pytest.mark.parametrize("mu", MASS_RATIOS)
def test_den_hartogs_optimum_nearly_minimizes_the_peak(mu):
    """Asserts the peak of |X1/X_st| at Den Hartog's tuning and damping lies at most 0.5 % above sqrt(1 + 2/mu) (no
    damping can go below the fixed points; measured 0.03-0.41 % for mu = 0.02-0.25) and at most 0.1 % above the
    numerically minimized peak (Den Hartog's damping averages the two flat-point values; it is not the minimax)."""
    opt = den_hartog(mu)
    f = opt["freq_ratio"]
    g = np.linspace(0.6, 1.5, 20001)
    peak = lambda z: _matrix_frf(mu, f, z, g).max()  # noqa: E731
    at_opt = peak(opt["zeta"])
    best = minimize_scalar(peak, bounds=(0.3 * opt["zeta"], 3 * opt["zeta"]), method="bounded", options={"xatol": 1e-6})
    assert opt["peak"] <= at_opt <= 1.005 * opt["peak"]
    assert best.fun >= opt["peak"] * (1 - 1e-9) and at_opt <= 1.001 * best.fun


def test_frahms_undamped_absorber_holds_the_primary_still():
    """Asserts an undamped absorber tuned to the forcing frequency gives X1 = 0 there (Frahm 1911)."""
    g = 1.13
    assert abs(absorber_frf(np.array([g]), 0.05, g, 0.0)[0]) < 1e-14
    assert _matrix_frf(0.05, g, 0.0, np.array([g]))[0] < 1e-12


def test_tuned_absorber_parameters_reproduce_the_equal_peaks():
    """Asserts tune_absorber gives m2 = mu m1, k2 = m2 (w1/(1 + mu))^2 and c = 2 zeta m2 w1, whose matrix FRF
    on a 375 kg, 20 kN/m primary has its fixed points at sqrt(1 + 2/mu) times the static deflection."""
    m1, k1, mu = 375.0, 20e3, 0.1
    tuned = tune_absorber(m1, k1, mu)
    w1 = np.sqrt(k1 / m1)
    assert tuned["mass"] == pytest.approx(mu * m1) and tuned["stiffness"] == pytest.approx(
        tuned["mass"] * (w1 / (1 + mu)) ** 2, rel=1e-14)
    assert tuned["damping"] == pytest.approx(2 * den_hartog(mu)["zeta"] * tuned["mass"] * w1, rel=1e-14)
    system = absorber_system(m1, k1, tuned["mass"], tuned["stiffness"], tuned["damping"])
    points = den_hartog(mu)["fixed_points"] * w1 / (2 * np.pi)
    x1 = np.abs(system.frf(points, [1.0, 0.0])[:, 0]) * k1
    assert x1 == pytest.approx([np.sqrt(1 + 2 / mu)] * 2, rel=1e-9)


def test_quarter_car_with_seat_has_the_matrices_of_example_37():
    """Asserts the seat model's [m], [c], [k] are the book's eqs. 5.245-5.247 and that a near-rigid seat makes it
    the quarter car with the driver added to the sprung mass (LinearModel eigenvalues, 1e-4)."""
    car = vv.QuarterCar(ms=375.0, mu=45.0, ks=20e3, cs=1.5e3, kt=200e3, ct=80.0)
    md, kd, cd = 75.0, 60e3, 900.0
    seat = quarter_car_with_seat(car, md, kd, cd)
    ku, ks, cu, cs = car.kt, car.ks, car.ct, car.cs
    assert np.array_equal(seat.system.M, np.diag([45.0, 375.0, md]))
    assert np.array_equal(seat.system.K, [[ku + ks, -ks, 0], [-ks, ks + kd, -kd], [0, -kd, kd]])
    assert np.array_equal(seat.system.C, [[cu + cs, -cs, 0], [-cs, cs + cd, -cd], [0, -cd, cd]])
    assert seat.system.coordinates == ("wheel", "body", "driver")
    assert np.array_equal(seat.kr, [ku, 0, 0]) and np.array_equal(seat.cr, [cu, 0, 0])
    rigid = quarter_car_with_seat(car, md, 1e12, 0.0)
    merged = vv.LinearModel(vv.QuarterCar(375.0 + md, 45.0, 20e3, 1.5e3, 200e3, ct=80.0)).eigenvalues()
    lam = rigid.system.damped_modes().eigenvalues
    slow = np.sort_complex(lam[np.abs(lam) < 1e4])
    assert slow == pytest.approx(np.sort_complex(merged[merged.imag >= 0]), rel=1e-4)


@pytest.mark.parametrize("attach", ["body", "wheel"])
def test_quarter_car_with_a_vanishing_absorber_is_the_quarter_car(attach):
    """Asserts the quarter car + absorber model with a 1e-9 kg absorber has LinearModel's road FRFs of body and
    wheel (1e-6), and that the absorber couples to the chosen mass only."""
    car = vv.presets.passenger_quarter_car()
    system = quarter_car_with_absorber(car, 1e-9, 1e-9 * 60.0**2, 1e-9, attach=attach)
    lm = vv.LinearModel(car)
    f = np.geomspace(0.5, 30.0, 40)
    H = system.road_frf(f)
    assert np.abs(H[:, 0] - lm.frf(f, "body_disp")).max() < 1e-6 * np.abs(H[:, 0]).max()
    assert np.abs(H[:, 1] - lm.frf(f, "wheel_disp")).max() < 1e-6 * np.abs(H[:, 1]).max()
    j = {"body": 0, "wheel": 1}[attach]
    assert system.system.K[j, 2] == pytest.approx(-1e-9 * 60.0**2) and system.system.K[1 - j, 2] == 0.0


@pytest.mark.parametrize("call, match", [
    (lambda: den_hartog(0.0), "mass_ratio"),
    (lambda: absorber_frf([1.0], 0.1, -1.0, 0.1), "tuning"),
    (lambda: absorber_system(1.0, 1.0, 0.1, 0.1, -1.0), "absorber_damping"),
    (lambda: quarter_car_with_absorber(vv.presets.passenger_quarter_car(), 1.0, 1.0, 1.0, attach="seat"),
     "attach must be one of"),
    (lambda: quarter_car_with_seat(vv.presets.one_eighth_car(), 75.0, 6e4, 900.0), "QuarterCar"),
])
def test_bad_absorber_inputs_are_refused_by_name(call, match):
    """Asserts bad absorber inputs raise ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=match):
        call()
