"""Tests of vv_mujoco.design.rms and families: RMS optimization of the 1/8 car and the quarter car (book §8.4, §9).

References: the analytic twin LinearModel (its own FRFs, Lyapunov and spectral RMS, written independently of the
design module), a sympy-free closed-form check of the white-velocity variances, random designs evaluated by
LinearModel, and brute-force MuJoCo grids (batched rollouts over periodic random roads, and the sweep's random
roads).
"""

from __future__ import annotations

import numpy as np
import pytest

import vv_mujoco as vv
from design_support import PeriodicRoad, steady_rms
from vv_mujoco.design import (OneEighthFamily, QuarterCarFamily, comfort_optimal_damping, design_chart,
                              design_curve, grid_design_curve, quarter_car_white_variances, simulated_design_chart,
                              white_velocity_intensity, white_velocity_road)
from vv_mujoco.design.rms import DesignChart, rms
from vv_mujoco.design.white import one_eighth_white_travel_variance

SPEED = 20.0  # [m/s]
ISO_C = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
WHITE_C = vv.RoadPSD(ISO_C.gd_n0)  # white road velocity at the class C level, no band limits
PASSENGER = QuarterCarFamily(375.0, 45.0, 200e3)


def _lm_rms(vehicle, road, outputs=("body_accel", "suspension_travel")):
    return vv.LinearModel(vehicle).rms(road, SPEED, outputs=list(outputs))


# --- families ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("ct", [0.0, 150.0])
def test_quarter_car_family_frfs_equal_the_linear_model(ct):
    """Asserts every quarter-car family FRF equals LinearModel.frf of the same car to 1e-10, with and without tire
    damping."""
    family = QuarterCarFamily(320.0, 40.0, 180e3, ct)
    f = np.geomspace(0.1, 60.0, 200)
    for ks, cs in [(22e3, 1.8e3), (15e3, 300.0), (40e3, 6e3)]:
        lm = vv.LinearModel(family.vehicle(ks, cs))
        for name in family.outputs:
            expected = lm.frf(f, name)
            got = family.frf(f, ks, cs, name)
            assert np.abs(got - expected).max() <= 1e-10 * np.abs(expected).max(), name
            gain = family.power_gains(f, ks, cs, [name])[name]
            assert np.abs(gain - np.abs(expected) ** 2).max() <= 1e-10 * (np.abs(expected) ** 2).max(), name


def test_one_eighth_family_frfs_equal_the_linear_model():
    """Asserts the 1/8-car family FRFs (in zeta, wn) equal LinearModel.frf of OneEighthCar(m, m wn^2, 2 zeta m wn)."""
    family = OneEighthFamily(250.0)
    f = np.geomspace(0.05, 80.0, 200)
    for wn, zeta in [(7.0, 0.3), (4.0, 0.05), (9.0, 1.6)]:
        lm = vv.LinearModel(family.vehicle(wn, zeta))
        for name in family.outputs:
            expected = lm.frf(f, name)
            assert np.abs(family.frf(f, wn, zeta, name) - expected).max() <= 1e-10 * np.abs(expected).max()
            gain = family.power_gains(f, wn, zeta, [name])[name]
            assert np.abs(gain - np.abs(expected) ** 2).max() <= 1e-10 * (np.abs(expected) ** 2).max()


# --- RMS values -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("car", [vv.presets.passenger_quarter_car(), vv.presets.mathworks_quarter_car(),
                                 vv.QuarterCar(420.0, 55.0, 31e3, 700.0, 240e3)],
                         ids=["passenger", "mathworks", "soft"])
def test_white_velocity_closed_forms_equal_the_lyapunov_solution(car):
    """Asserts the closed-form white-velocity variances (accel, travel, tire force) equal LinearModel's Lyapunov
    RMS to 1e-10, and that the travel does not depend on ks or kt."""
    q = white_velocity_intensity(WHITE_C, SPEED)
    assert q == pytest.approx(2 * np.pi**2 * 0.1**2 * ISO_C.gd_n0 * SPEED, rel=1e-15)
    variances = quarter_car_white_variances(car.ms, car.mu, car.ks, car.cs, car.kt, q)
    expected = vv.LinearModel(car).rms(WHITE_C, SPEED, outputs=["body_accel", "suspension_travel", "tire_force"],
                                       method="lyapunov")
    for name, value in expected.items():
        assert np.sqrt(variances[name]) == pytest.approx(value, rel=1e-10), name
    other = quarter_car_white_variances(car.ms, car.mu, 3 * car.ks, car.cs, 0.5 * car.kt, q)
    assert other["suspension_travel"] == pytest.approx(variances["suspension_travel"], rel=1e-15)


def test_one_eighth_white_travel_variance_equals_lyapunov():
    """Asserts q / (4 zeta wn) equals LinearModel's Lyapunov travel RMS of the 1/8 car to 1e-10."""
    q = white_velocity_intensity(WHITE_C, SPEED)
    for wn, zeta in [(7.0, 0.3), (5.0, 0.9)]:
        car = OneEighthFamily(300.0).vehicle(wn, zeta)
        expected = vv.LinearModel(car).rms(WHITE_C, SPEED, outputs=["suspension_travel"], method="lyapunov")
        assert np.sqrt(one_eighth_white_travel_variance(zeta, wn, q)) == pytest.approx(
            expected["suspension_travel"], rel=1e-10)


@pytest.mark.parametrize("road", [ISO_C, vv.RoadPSD(ISO_C.gd_n0, 2.5, n_min=0.02, n_max=2.0),
                                  vv.RoadPSD(ISO_C.gd_n0, n_min=0.005, n_max=3.0)], ids=["iso_C", "w2.5", "white_band"])
def test_spectral_rms_equals_the_linear_model_on_band_limited_roads(road):
    """Asserts the design module's vectorized spectral RMS equals LinearModel.rms (its own spectral integration)
    to 1e-6, for both families and designs from light to heavy damping."""
    designs = {PASSENGER: [(20e3, 1.5e3), (12e3, 250.0), (35e3, 7e3)],
               OneEighthFamily(375.0): [(6.9, 0.2), (5.0, 0.06), (9.4, 1.4)]}
    for family, pairs in designs.items():
        got = rms(family, [p[0] for p in pairs], [p[1] for p in pairs], road, SPEED)
        for i, (k, c) in enumerate(pairs):
            expected = _lm_rms(family.vehicle(k, c), road)
            for name in ("body_accel", "suspension_travel"):
                assert got[name][i] == pytest.approx(expected[name], rel=1e-6), (family, k, c, name)


def test_spectral_rms_with_only_an_upper_band_limit_equals_adaptive_quadrature():
    """Asserts the RMS on a road with only n_max (white velocity up to 60 Hz) equals scipy.integrate.quad of
    |H|^2 G over [0, 60 Hz] to 1e-9: nothing is added beyond the band edge."""
    from scipy.integrate import quad

    road = vv.RoadPSD(ISO_C.gd_n0, n_max=3.0)
    family = OneEighthFamily()
    for name, (fam, k, c) in {"body_accel": (PASSENGER, 20e3, 1.5e3), "suspension_travel": (family, 7.0, 0.25)}.items():
        density = lambda f: abs(fam.frf([f], k, c, name)[0]) ** 2 * road.temporal_psd(f, SPEED)  # noqa: E731
        edges = [1e-7, 0.5, 1.0, 1.1, 1.2, 2.0, 5.0, 10.0, 11.0, 11.3, 12.0, 20.0, 40.0, 60.0]
        variance = sum(quad(density, a, b, limit=200, epsabs=0, epsrel=1e-12)[0] for a, b in zip(edges, edges[1:]))
        assert float(rms(fam, k, c, road, SPEED, outputs=(name,))[name]) == pytest.approx(np.sqrt(variance), rel=1e-9)


def test_one_eighth_acceleration_needs_a_band_limit_and_grows_with_it():
    """Asserts the 1/8 car's acceleration RMS on white road velocity is refused without an upper band limit, and
    that with one its variance grows by 8 q zeta^2 wn^2 df per added band df (the damper feedthrough)."""
    family = OneEighthFamily()
    with pytest.raises(vv.ParameterError, match="unbounded"):
        rms(family, 7.0, 0.3, WHITE_C, SPEED)
    with pytest.raises(vv.ParameterError, match="n_max"):
        rms(family, 7.0, 0.3, vv.RoadPSD(ISO_C.gd_n0, n_min=0.01), SPEED)
    velocity_psd = 4 * np.pi**2 * 0.01 * ISO_C.gd_n0 * SPEED
    q = velocity_psd / 2
    a = [float(rms(family, 7.0, 0.3, white_velocity_road(velocity_psd, SPEED, f_max=f), SPEED)["body_accel"]) ** 2
         for f in (400.0, 800.0)]
    assert (a[1] - a[0]) == pytest.approx(8 * q * (0.3 * 7.0) ** 2 * 400.0, rel=2e-3)  # 1/f tails: ~1e-3


# --- optimum ----------------------------------------------------------------------------------------------------


def test_comfort_optimal_damping_matches_the_closed_form_and_a_scalar_search():
    """Asserts the per-spring least-acceleration damping equals ks sqrt((ms + mu)/kt) for white road velocity (on
    the spectral path) and, for the 1/8 car on ISO class C, the minimum found by scipy on LinearModel.rms."""
    from scipy.optimize import minimize_scalar

    springs = np.array([14e3, 20e3, 30e3])
    nearly_white = vv.RoadPSD(ISO_C.gd_n0, n_max=2000.0)  # forces the spectral path; the cut-off adds < 1e-8
    got = comfort_optimal_damping(PASSENGER, springs, nearly_white, SPEED, (100.0, 1e4))
    assert got["damping"] == pytest.approx(springs * np.sqrt(420.0 / 200e3), rel=1e-5)
    closed = comfort_optimal_damping(PASSENGER, springs, WHITE_C, SPEED, (100.0, 1e4))
    assert closed["damping"] == pytest.approx(springs * np.sqrt(420.0 / 200e3), rel=1e-14)
    family = OneEighthFamily(375.0)
    got8 = comfort_optimal_damping(family, [5.0, 8.0], ISO_C, SPEED, (0.02, 2.0))
    for wn, zeta in zip([5.0, 8.0], got8["damping"]):
        accel = lambda z: _lm_rms(family.vehicle(wn, np.exp(z)), ISO_C, ["body_accel"])["body_accel"]  # noqa: E731
        best = minimize_scalar(accel, bounds=(np.log(0.02), np.log(2.0)), method="bounded",
                               options={"xatol": 1e-7})
        assert zeta == pytest.approx(np.exp(best.x), rel=1e-4)


def test_design_curve_of_the_white_quarter_car_equals_the_closed_form_on_the_spectral_path():
    """Asserts the numerically solved design curve (spectral RMS, grid, PCHIP and polish) reproduces the closed-form
    curve: softest spring, cs = max(cs*, q (ms + mu)/(2 s^2)), accel to 1e-5."""
    nearly_white = vv.RoadPSD(ISO_C.gd_n0, n_max=2000.0)
    budgets = np.geomspace(6.5e-3, 0.03, 9)
    numeric = design_curve(PASSENGER, nearly_white, SPEED, (12e3, 35e3), (300.0, 6000.0), budgets, grid=(21, 61))
    closed = design_curve(PASSENGER, WHITE_C, SPEED, (12e3, 35e3), (300.0, 6000.0), budgets)
    q = white_velocity_intensity(WHITE_C, SPEED)
    assert closed.extra["closed_form"]
    assert np.all(closed.spring == 12e3) and np.allclose(numeric.spring, 12e3, rtol=1e-12)
    expected_c = np.maximum(q * 420.0 / (2 * budgets**2), 12e3 * np.sqrt(420.0 / 200e3))
    assert closed.damping == pytest.approx(expected_c, rel=1e-12)
    assert numeric.damping == pytest.approx(expected_c, rel=1e-5)
    assert numeric.accel == pytest.approx(closed.accel, rel=1e-5)
    assert np.array_equal(numeric.binding, closed.binding) and numeric.binding[:5].all() and not numeric.binding[-1]


@pytest.mark.parametrize("family, box, road", [
    (PASSENGER, ((12e3, 35e3), (300.0, 6000.0)), ISO_C),
    (OneEighthFamily(375.0), ((5.0, 9.5), (0.05, 1.0)), ISO_C),
    (PASSENGER, ((8e3, 80e3), (200.0, 8000.0)), vv.RoadPSD(ISO_C.gd_n0, 3.0, n_min=0.011, n_max=2.83)),
], ids=["quarter_iso", "one_eighth_iso", "quarter_w3"])
def test_no_random_design_beats_the_design_curve(family, box, road):
    """Asserts that 80 random designs of the box, evaluated by LinearModel.rms, never have less acceleration than
    the design curve at any budget they meet, and that a binding optimum's travel equals its budget (LinearModel)."""
    rng = np.random.default_rng(7)
    budgets = np.geomspace(6e-3, 0.03, 8)
    curve = design_curve(family, road, SPEED, *box, budgets)
    springs = np.exp(rng.uniform(*np.log(box[0]), 80))
    dampings = np.exp(rng.uniform(*np.log(box[1]), 80))
    samples = [_lm_rms(family.vehicle(k, c), road) for k, c in zip(springs, dampings)]
    for b, s in enumerate(budgets):
        feasible = [r["body_accel"] for r in samples if r["suspension_travel"] <= s]
        if np.isfinite(curve.accel[b]):
            assert all(a >= curve.accel[b] * (1 - 1e-6) for a in feasible), s
            check = _lm_rms(family.vehicle(curve.spring[b], curve.damping[b]), road)
            assert check["body_accel"] == pytest.approx(curve.accel[b], rel=1e-6)
            if curve.binding[b]:
                assert check["suspension_travel"] == pytest.approx(s, rel=1e-6)
        else:
            assert not feasible
    if road.w == 3.0:  # a rough long-wave road: stiffer springs pay at small travel budgets
        assert curve.spring[0] > 1.2 * box[0][0] and curve.spring[-1] == pytest.approx(box[0][0])


def test_grid_design_curve_picks_the_least_acceleration_within_each_budget():
    """Asserts grid_design_curve on a hand-made 2 x 3 chart returns the expected grid points and binding flags."""
    chart = DesignChart(PASSENGER, np.array([1e4, 2e4]), np.array([500.0, 1000.0, 2000.0]),
                        accel=np.array([[1.0, 1.2, 1.5], [1.1, 1.3, 1.6]]),
                        travel=np.array([[0.020, 0.015, 0.010], [0.018, 0.014, 0.009]]))
    curve = grid_design_curve(chart, [0.025, 0.019, 0.0145, 0.0095, 0.005])
    assert list(curve.accel[:4]) == [1.0, 1.1, 1.3, 1.6] and np.isnan(curve.accel[4])
    assert list(curve.spring[:4]) == [1e4, 2e4, 2e4, 2e4] and list(curve.damping[:4]) == [500, 500, 1000, 2000]
    assert list(curve.binding) == [False, True, True, True, False]


@pytest.mark.parametrize("call, match", [
    (lambda: rms(PASSENGER, -1.0, 1e3, ISO_C, SPEED), "ks must be finite numbers > 0 N/m"),
    (lambda: rms(PASSENGER, 2e4, 1e3, ISO_C, 0.0), "speed"),
    (lambda: rms(PASSENGER, 2e4, 1e3, "C", SPEED), "road must be a vv_mujoco.RoadPSD"),
    (lambda: rms(PASSENGER, 2e4, 0.0, ISO_C, SPEED), "cs must be > 0"),
    (lambda: rms(PASSENGER, 2e4, 1e3, ISO_C, SPEED, outputs=("pitch",)), "output must be one of"),
    (lambda: rms(PASSENGER, 2e4, 1e3, ISO_C, SPEED, method="closed_form"), "white-velocity road"),
    (lambda: QuarterCarFamily(375.0, 0.0, 2e5), "mu must be a finite number > 0 kg"),
    (lambda: design_curve(PASSENGER, ISO_C, SPEED, (3e4, 1e4), (300.0, 6e3)), "ks bounds must be increasing"),
    (lambda: design_chart(PASSENGER, [2e4], [np.nan], ISO_C, SPEED), "cs must be finite numbers"),
    (lambda: white_velocity_intensity(vv.RoadPSD(1e-4, 2.5), SPEED), "w = 2"),
    (lambda: white_velocity_road(-1.0, SPEED), "velocity_psd"),
])
def test_bad_inputs_are_refused_by_name(call, match):
    """Asserts each bad input raises ParameterError naming the field and its rule."""
    with pytest.raises(vv.ParameterError, match=match):
        call()


# --- MuJoCo brute force -----------------------------------------------------------------------------------------

WINDOW = 2.0  # [s] transient fit
LEVEL = 16e-6  # [m^3] ISO class A level: no design's wheel or body leaves the road

# family, springs, dampings, road period [s]. A realization's harmonics are 1/T apart, so its variance is a Riemann
# sum of the spectral integral, off by about exp(-sigma T) for the least decay rate sigma of the grid (0.50 /s for
# the 1/8 car, 0.60 /s for the quarter car): below 0.1 % with these periods. Each grid brackets the comfort optima.
BRUTE_FORCE = {
    "one_eighth": (OneEighthFamily(375.0), 2 * np.pi * np.array([0.8, 1.0, 1.25]),
                   np.array([0.1, 0.135, 0.18, 0.245, 0.33]), 14.0),
    "quarter_car": (PASSENGER, np.array([14e3, 20e3, 28e3]), np.array([450.0, 640.0, 900.0, 1270.0, 1800.0]), 12.0),
}


def _roads(family_name, period):
    """The two road spectra of a family and their periodic realizations over ``period`` seconds (seeded)."""
    velocity_psd = 4 * np.pi**2 * 0.01 * LEVEL * SPEED
    if family_name == "one_eighth":
        white = white_velocity_road(velocity_psd, SPEED, f_max=25.0)  # the 1/8 car needs the explicit band limit
        white_profile = white.sample(SPEED * period, 0.01, seed=3)
    else:
        white = vv.RoadPSD(LEVEL)  # unbounded: the closed forms; the realization stops at 100 Hz (1e-4 of the RMS)
        white_profile = white.sample(SPEED * period, 0.005, seed=3, n_max=100.0 / SPEED)
    iso = vv.RoadPSD.iso8608("A", n_min=0.011, n_max=2.83)
    return {"white": (white, white_profile), "iso": (iso, iso.sample(SPEED * period, 0.01, seed=4))}


def _budgets(chart):
    """Travel budgets between the grid's travels (at least 2 % from every one) where the budget binds."""
    values = np.sort(chart.travel.ravel())
    mids = np.sqrt(values[1:] * values[:-1])
    clear = [s for s in mids if np.min(np.abs(values / s - 1)) > 0.02 and s < chart.travel[np.unravel_index(
        np.argmin(chart.accel), chart.accel.shape)]]
    return np.array(clear)


@pytest.mark.slow
@pytest.mark.parametrize("family_name", list(BRUTE_FORCE))
def test_design_curve_and_optimal_damping_agree_with_a_mujoco_grid(family_name):
    """Asserts, on white road velocity and on ISO 8608 (class A level, 20 m/s), that a brute-force MuJoCo grid
    (batched rollouts over periodic random roads) picks, for every spring, the least-acceleration damping within one
    grid step of the analytic comfort optimum, and for every travel budget the same grid design as the analytic grid,
    no better than the analytic continuous optimum, and within one grid step of it where that optimum is on the
    softest spring with its damping inside the range; MuJoCo RMS within 0.5 % of the analytic RMS at every grid
    point."""
    family, springs, dampings, period = BRUTE_FORCE[family_name]
    roads = _roads(family_name, period)
    designs = [(k, c) for k in springs for c in dampings]
    vehicles = [family.vehicle(k, c) for k, c in designs]
    eigenvalues = [vv.LinearModel(v).eigenvalues() for v in vehicles]
    sim = vv.Simulator(vehicles[0], PeriodicRoad(roads["white"][1]), SPEED)
    trajectories = sim.run_batch(period + WINDOW, vehicles=vehicles * 2,
                                 roads=[PeriodicRoad(roads[r][1]) for r in ("white", "iso") for _ in vehicles])
    step_c, step_k = np.log(dampings[1] / dampings[0]), np.log(springs[1] / springs[0])
    for r, name in enumerate(("white", "iso")):
        road = roads[name][0]
        runs = trajectories[r * len(designs):(r + 1) * len(designs)]
        assert all(tr.in_contact.all() for tr in runs)
        measured = {out: np.array([steady_rms(tr.t, tr.output(out), period, lam, WINDOW)
                                   for tr, lam in zip(runs, eigenvalues)]).reshape(springs.size, dampings.size)
                    for out in ("body_accel", "suspension_travel")}
        mujoco_chart = DesignChart(family, springs, dampings, measured["body_accel"], measured["suspension_travel"])
        analytic_chart = design_chart(family, springs, dampings, road, SPEED)
        errors = [np.abs(getattr(mujoco_chart, k) / getattr(analytic_chart, k) - 1).max() for k in ("accel", "travel")]
        print(f"{family_name} {name}: MuJoCo RMS vs analytic, worst accel {errors[0]:.2e}, travel {errors[1]:.2e}")
        assert max(errors) < 5e-3
        comfort = comfort_optimal_damping(family, springs, road, SPEED, (dampings[0], dampings[-1]))
        best = dampings[np.argmin(mujoco_chart.accel, axis=1)]
        assert np.all(np.abs(np.log(best / comfort["damping"])) <= step_c * 1.0001), (name, best, comfort["damping"])
        budgets = _budgets(analytic_chart)
        grid_mj = grid_design_curve(mujoco_chart, budgets)
        grid_an = grid_design_curve(analytic_chart, budgets)
        curve = design_curve(family, road, SPEED, (springs[0], springs[-1]), (dampings[0], dampings[-1]), budgets)
        assert np.array_equal(grid_mj.spring, grid_an.spring) and np.array_equal(grid_mj.damping, grid_an.damping)
        assert np.all(grid_mj.accel >= curve.accel * (1 - 5e-3))  # no grid design beats the continuous optimum
        # Where the optimum lies on the softest spring with its damping inside the box (the w = 2 front), the grid's
        # optimum is its neighbour. At the smallest budgets the damping range runs out and the optimum moves to
        # stiffer springs off the grid's rows; the nearest feasible grid design can then lie several steps away.
        inside = curve.binding & (curve.damping < dampings[-1] * (1 - 1e-9)) & np.isclose(curve.spring, springs[0])
        assert inside.sum() >= 3
        assert np.all(np.abs(np.log(grid_mj.damping / curve.damping))[inside] <= step_c * 1.0001)
        assert np.all(np.abs(np.log(grid_mj.spring / curve.spring))[inside] <= step_k * 1.0001)


@pytest.mark.slow
def test_the_simulated_design_chart_lies_on_the_analytic_chart(measure):
    """Asserts that simulated_design_chart (a vv.sweep of MuJoCo runs over four realizations of ISO 8608 class C at
    20 m/s, 60 s each, the same roads for every design) gives the RMS body acceleration and travel of design_chart
    on the same band within 2 % (the random-road bar of the validation) at every design of a 3 x 5 grid that spans
    dampings from zeta 0.07 to 0.39, and for every spring the analytic grid's least-acceleration damping."""
    family, springs, dampings, _ = BRUTE_FORCE["quarter_car"]
    band = vv.roads.ISO8608_BAND
    simulated = simulated_design_chart(family, springs, dampings, "C", SPEED, seeds=range(4), duration=60.0,
                                       skip=5.0)
    analytic = design_chart(family, springs, dampings, vv.RoadPSD.iso8608("C", n_min=band[0], n_max=band[1]), SPEED)
    for key in ("accel", "travel"):
        error = np.abs(getattr(simulated, key) / getattr(analytic, key) - 1)
        measure(f"simulated design chart RMS {key} vs analytic, rel. error", error.max(), 2e-2,
                f"worst at ks {springs[np.unravel_index(error.argmax(), error.shape)[0]]:g} N/m")
    np.testing.assert_array_equal(np.argmin(simulated.accel, axis=1), np.argmin(analytic.accel, axis=1))
