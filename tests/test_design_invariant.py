"""Tests of vv_mujoco.design.invariant: natural and invariant frequencies of the quarter car (book §9.4).

References: LinearModel's eigen-analysis and FRFs, closed forms derived by hand in the docstrings below, and MuJoCo
sine dwells in batched rollouts (vv_mujoco.validate.check_frf) across dampings from 0.1x to 10x the nominal.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import vv_mujoco as vv
from conftest import QUARTER_CARS
from design_support import sine_dwell
from vv_mujoco.design import invariant_frequencies, natural_frequencies
from vv_mujoco.design.invariant import INVARIANT_OUTPUTS, family_magnitude

UNDAMPED_TIRES = {name: car for name, car in QUARTER_CARS.items() if car.ct == 0}


def _with_cs(car, cs):
    return dataclasses.replace(car, cs=cs)


@pytest.mark.parametrize("name", list(UNDAMPED_TIRES))
def test_natural_frequencies_equal_the_eigen_analysis(name):
    """Asserts body and wheel frequencies equal LinearModel's undamped eigenvalues, the locked frequency the
    eigenfrequency of one mass ms + mu on the tire (a 1/8 car), and the Gillespie approximations their formulas."""
    car = UNDAMPED_TIRES[name]
    f = natural_frequencies(car)
    body, wheel = vv.LinearModel(car).natural_frequencies()
    assert f["body_hz"] == pytest.approx(body, rel=1e-12) and f["wheel_hz"] == pytest.approx(wheel, rel=1e-12)
    (locked,) = vv.LinearModel(vv.OneEighthCar(m=car.ms + car.mu, k=car.kt, c=0.0)).natural_frequencies()
    assert f["locked_hz"] == pytest.approx(locked, rel=1e-12)
    assert f["ride_hz"] == pytest.approx(np.sqrt(car.ks * car.kt / (car.ks + car.kt) / car.ms) / (2 * np.pi), rel=1e-14)
    assert f["wheel_hop_hz"] == pytest.approx(np.sqrt((car.ks + car.kt) / car.mu) / (2 * np.pi), rel=1e-14)


def test_body_invariant_points_have_the_closed_forms():
    """Asserts the body-acceleration invariant frequencies are sqrt(kt/mu), where |Xs/Y| = mu/ms, and the roots of
    ms mu w^4 - (ms kt + 2 (ms + mu) ks) w^2 + 2 ks kt = 0, and the travel's is sqrt(kt/(ms + mu))."""
    car = vv.presets.passenger_quarter_car()
    ms, mu, ks, kt = car.ms, car.mu, car.ks, car.kt
    roots = np.sort(np.roots([ms * mu, -(ms * kt + 2 * (ms + mu) * ks), 2 * ks * kt]).real)
    expected = np.sort(np.sqrt(np.concatenate([roots, [kt / mu]]))) / (2 * np.pi)
    points = invariant_frequencies(car, "body_disp")
    assert [p.freq_hz for p in points] == pytest.approx(expected, rel=1e-10)
    hub = min(points, key=lambda p: abs(p.freq_hz - np.sqrt(kt / mu) / (2 * np.pi)))
    assert hub.magnitude == pytest.approx(mu / ms, rel=1e-10)
    accel = invariant_frequencies(car, "body_accel")
    assert [p.magnitude for p in accel] == pytest.approx([p.magnitude * (2 * np.pi * p.freq_hz) ** 2 for p in points],
                                                         rel=1e-12)
    travel = invariant_frequencies(car, "suspension_travel")
    assert len(travel) == 1 and travel[0].kind == "locked"
    assert travel[0].freq_hz == pytest.approx(np.sqrt(kt / (ms + mu)) / (2 * np.pi), rel=1e-10)


@pytest.mark.parametrize("name", list(UNDAMPED_TIRES))
@pytest.mark.parametrize("output", INVARIANT_OUTPUTS)
def test_invariant_magnitudes_do_not_depend_on_the_damping(name, output):
    """Asserts |H| from LinearModel.frf at every predicted point is the predicted value, to 1e-8, for cs from 0 to
    the largest damping the vehicle bounds accept (0.99 x MAX_DAMPING_RATIO against the spring and the reduced
    mass), and that 2 % off the point the same dampings spread |H| by more than 1 %."""
    car = UNDAMPED_TIRES[name]
    points = invariant_frequencies(car, output)
    assert points
    reduced = car.ms * car.mu / (car.ms + car.mu)
    cs_max = 0.99 * vv.bounds.MAX_DAMPING_RATIO * 2 * np.sqrt(car.ks * reduced)
    factors = [0.0, 0.01, 0.1, 0.5, 1.0, 2.0, 10.0, cs_max / car.cs]
    for p in points:
        values = np.array([abs(vv.LinearModel(_with_cs(car, f * car.cs)).frf([p.freq_hz], output)[0])
                           for f in factors])
        assert np.abs(values / p.magnitude - 1).max() < 1e-8, (output, p)
        off = np.array([abs(vv.LinearModel(_with_cs(car, f * car.cs)).frf([1.02 * p.freq_hz], output)[0])
                        for f in factors[1:]])
        assert off.max() / off.min() - 1 > 0.01


def test_tire_damping_and_other_models_are_refused():
    """Asserts a damped tire, a non-quarter-car model and an unknown output raise ParameterError by name."""
    with pytest.raises(vv.ParameterError, match="ct = 0"):
        invariant_frequencies(vv.presets.bus_quarter_car())
    with pytest.raises(vv.ParameterError, match="QuarterCar"):
        invariant_frequencies(vv.presets.one_eighth_car())
    with pytest.raises(vv.ParameterError, match="output must be one of"):
        invariant_frequencies(vv.presets.passenger_quarter_car(), "pitch_accel")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["passenger", "mathworks"])
def test_mujoco_frfs_cross_at_the_invariant_points(name):
    """Asserts MuJoCo sine dwells (batched rollouts, 0.1 ms step) at each predicted point give |H| of body
    acceleration, travel and tire force varying by at most 1 % across dampings 0.1x, 0.3x, 1x, 3x and 10x the
    nominal, and within 1 % of the predicted value; every wheel stays on the road."""
    car = QUARTER_CARS[name]
    outputs = ("body_accel", "suspension_travel", "tire_force")
    points = {out: invariant_frequencies(car, out) for out in outputs}
    freqs = sorted({p.freq_hz for pts in points.values() for p in pts})
    factors = (0.1, 0.3, 1.0, 3.0, 10.0)
    # The step: MuJoCo's implicit damping errs to first order in cs dt / mu; at 10 x cs and the default 0.25 ms the
    # body point measures 1.4 % high, at 0.1 ms 0.6 %.
    measured = {f: sine_dwell(_with_cs(car, f * car.cs), freqs, outputs, amplitude=2e-4, duration=4.0, fit_from=0.5,
                              timestep=1e-4) for f in factors}
    worst = 0.0
    for out, pts in points.items():
        for p in pts:
            i = freqs.index(p.freq_hz)
            values = np.array([abs(measured[f][out][i]) for f in factors])
            spread = values.max() / values.min() - 1
            worst = max(worst, spread)
            assert spread <= 0.01, (out, p.freq_hz, values)
            assert np.abs(values / p.magnitude - 1).max() <= 0.01, (out, p.freq_hz, values, p.magnitude)
    print(f"{name}: worst spread of MuJoCo |H| at the invariant points over 0.1x-10x cs: {100 * worst:.3f} %")


@pytest.mark.parametrize("name", list(UNDAMPED_TIRES))
def test_damping_family_equals_the_twin_and_its_locked_limit_the_one_mass_car(name):
    """Asserts the bilinear family |H(cs)| equals LinearModel's FRF at 0-10x the nominal damping (rtol 1e-9) for
    every output, and its ``cs = inf`` member the closed form of the locked car, one mass ms + mu on the tire:
    ``|X_s/Y| = kt / |kt - (ms + mu) w^2|``, times w^2 for the acceleration."""
    car = UNDAMPED_TIRES[name]
    f = np.geomspace(0.3, 30.0, 200)
    for output in INVARIANT_OUTPUTS:
        for factor in (0.0, 0.1, 1.0, 10.0):
            twin = np.abs(vv.LinearModel(_with_cs(car, car.cs * factor)).frf(f, output))
            np.testing.assert_allclose(family_magnitude(car, output, f, car.cs * factor), twin, rtol=1e-9)
    w = 2 * np.pi * f
    locked = car.kt / np.abs(car.kt - (car.ms + car.mu) * w**2)
    np.testing.assert_allclose(family_magnitude(car, "body_disp", f, np.inf), locked, rtol=1e-12)
    np.testing.assert_allclose(family_magnitude(car, "body_accel", f, np.inf), locked * w**2, rtol=1e-12)
    np.testing.assert_allclose(family_magnitude(car, "suspension_travel", f, np.inf), 0.0, atol=0.0)
