"""Tests of vv_mujoco.design.time_response: bump responses and peak-acceleration design (book §8.5).

References: solve_ivp of the equations of motion over vv_mujoco.roads.CosineBump (written here from the book's
equations, independent of the module's augmented matrix exponential) and a brute-force MuJoCo grid.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vv_mujoco as vv
from vv_mujoco.design import OneEighthFamily, QuarterCarFamily, bump_design_chart, bump_design_curve, bump_response
from vv_mujoco.design.rms import grid_design_curve

IVP = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-13}
HEIGHT, LENGTH, SPEED = 0.02, 2.5, 5.0  # [m], [m], [m/s]: a 2 Hz haversine, between body and wheel modes


def _reference(family, k, c, t):
    """Body acceleration and travel over the bump by solve_ivp of m x'' = ... (the bump starts at t = 0)."""
    bump = vv.roads.CosineBump(HEIGHT, LENGTH)
    road = lambda s: (bump(SPEED * s), SPEED * bump.slope(SPEED * s))  # noqa: E731
    if isinstance(family, OneEighthFamily):
        def rhs(s, x):
            y, yd = road(s)
            return [x[1], -2 * c * k * (x[1] - yd) - k**2 * (x[0] - y)]
        sol = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, max_step=0.02, **IVP)
        y, yd = road(t)
        return -2 * c * k * (sol.y[1] - yd) - k**2 * (sol.y[0] - y), sol.y[0] - y
    ms, mu, kt = family.ms, family.mu, family.kt

    def rhs(s, x):
        y, _ = road(s)
        fs = k * (x[0] - x[1]) + c * (x[2] - x[3])
        return [x[2], x[3], -fs / ms, (fs - kt * (x[1] - y)) / mu]
    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(4), t_eval=t, max_step=0.01, **IVP)
    accel = -(k * (sol.y[0] - sol.y[1]) + c * (sol.y[2] - sol.y[3])) / ms
    return accel, sol.y[0] - sol.y[1]


@pytest.mark.parametrize("family, designs", [
    (OneEighthFamily(375.0), [(6.3, 0.25), (8.0, 0.9), (5.0, 0.05)]),
    (QuarterCarFamily(375.0, 45.0, 200e3), [(20e3, 1.5e3), (14e3, 400.0), (35e3, 6e3)]),
], ids=["one_eighth", "quarter_car"])
def test_bump_response_equals_direct_integration(family, designs):
    """Asserts the exact (matrix-exponential) bump responses and their parabola-refined peaks equal solve_ivp of
    the book's equations to 1e-6 of the peak."""
    springs, dampings = np.array(designs).T
    response = bump_response(family, springs, dampings, HEIGHT, LENGTH, SPEED)
    for i, (k, c) in enumerate(designs):
        accel, travel = _reference(family, k, c, response.t)
        fine = bump_response(family, k, c, HEIGHT, LENGTH, SPEED, steps_per_bump=2000)
        for got, ref, peak, fine_peak in ((response.accel[i], accel, response.peak_accel[i], fine.peak_accel[0]),
                                          (response.travel[i], travel, response.peak_travel[i], fine.peak_travel[0])):
            assert np.abs(got - ref).max() <= 1e-6 * np.abs(ref).max()
            assert peak == pytest.approx(np.abs(ref).max(), rel=1e-4)  # the reference grid's own sampling
            assert peak == pytest.approx(fine_peak, rel=1e-6)  # parabola refinement vs a 10x finer record


def test_bump_design_curve_is_the_best_of_its_grid():
    """Asserts bump_design_curve returns, per peak-travel budget, the least peak acceleration of every design of its
    fine grid that meets the budget (computed here by brute force on the same chart)."""
    family = OneEighthFamily(375.0)
    budgets = np.geomspace(0.012, 0.03, 7)
    curve = bump_design_curve(family, (5.0, 9.0), (0.05, 1.0), HEIGHT, LENGTH, SPEED, budgets, grid=(9, 17))
    chart = curve.extra["chart"]
    for b, s in enumerate(budgets):
        ok = chart.travel <= s
        if ok.any():
            assert curve.accel[b] == chart.accel[ok].min() and curve.travel[b] <= s
        else:
            assert np.isnan(curve.accel[b])
    assert np.all(np.diff(curve.accel[np.isfinite(curve.accel)]) <= 0)


@pytest.mark.parametrize("call, match", [
    (lambda: bump_response(OneEighthFamily(), 6.0, 0.3, -0.02, LENGTH, SPEED), "height"),
    (lambda: bump_response(OneEighthFamily(), 6.0, 0.3, HEIGHT, 0.0, SPEED), "length"),
    (lambda: bump_response(OneEighthFamily(), 6.0, -0.3, HEIGHT, LENGTH, SPEED), "zeta must be finite numbers >= 0"),
    (lambda: bump_design_curve(OneEighthFamily(), (5.0, 9.0), (0.0, 1.0), HEIGHT, LENGTH, SPEED), "zeta bound"),
    (lambda: bump_response(OneEighthFamily(), 6.0, 0.3, HEIGHT, LENGTH, SPEED, steps_per_bump=1.5), "steps_per_bump"),
])
def test_bad_bump_inputs_are_refused_by_name(call, match):
    """Asserts bad bump inputs raise ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=match):
        call()


@pytest.mark.slow
def test_bump_design_agrees_with_a_mujoco_grid():
    """Asserts a brute-force MuJoCo grid of 1/8 cars over the bump gives the analytic peaks within 0.5 %, the same
    grid design curve as the analytic grid, per spring the least-peak-acceleration damping within one grid step of
    the fine-grid analytic optimum, and the fine-grid optimum of each binding budget within one grid step of the
    MuJoCo grid's choice where it lies on the softest spring inside the damping range."""
    family = OneEighthFamily(375.0)
    springs = 2 * np.pi * np.array([0.95, 1.1, 1.25])
    dampings = np.array([0.08, 0.12, 0.18, 0.27, 0.4, 0.6])
    start = 0.5  # [m] the bump's start ahead of the car
    vehicles = [family.vehicle(k, c) for k in springs for c in dampings]
    duration = start / SPEED + LENGTH / SPEED + 2.0 / 0.95
    runs = vv.Simulator(vehicles[0], vv.roads.CosineBump(HEIGHT, LENGTH, start=start), SPEED).run_batch(
        duration, vehicles=vehicles)
    assert all(tr.in_contact.all() for tr in runs)
    peaks = {name: np.array([np.abs(tr.output(name)).max() for tr in runs]).reshape(springs.size, dampings.size)
             for name in ("body_accel", "suspension_travel")}
    analytic = bump_design_chart(family, springs, dampings, HEIGHT, LENGTH, SPEED)
    errors = [np.abs(peaks[k] / getattr(analytic, a) - 1).max() for k, a in (("body_accel", "accel"),
                                                                              ("suspension_travel", "travel"))]
    print(f"bump grid: MuJoCo peaks vs analytic, worst accel {errors[0]:.2e}, travel {errors[1]:.2e}")
    assert max(errors) < 5e-3
    mujoco = type(analytic)(family, springs, dampings, peaks["body_accel"], peaks["suspension_travel"], "peak")
    fine = bump_design_chart(family, springs, np.geomspace(0.03, 1.5, 200), HEIGHT, LENGTH, SPEED)
    optimum = fine.dampings[np.argmin(fine.accel, axis=1)]
    step = np.log(dampings[1] / dampings[0])
    best = dampings[np.argmin(mujoco.accel, axis=1)]
    assert np.all(np.abs(np.log(best / optimum)) <= step * 1.0001), (best, optimum)
    values = np.sort(analytic.travel.ravel())
    budgets = np.array([s for s in np.sqrt(values[1:] * values[:-1]) if np.min(np.abs(values / s - 1)) > 0.02])
    grid_mj, grid_an = grid_design_curve(mujoco, budgets), grid_design_curve(analytic, budgets)
    assert np.array_equal(grid_mj.spring, grid_an.spring) and np.array_equal(grid_mj.damping, grid_an.damping)
    curve = bump_design_curve(family, (springs[0], springs[-1]), (dampings[0], dampings[-1]), HEIGHT, LENGTH, SPEED,
                              budgets, grid=(21, 81))
    assert np.all(grid_mj.accel >= curve.accel * (1 - 5e-3))
    inside = curve.binding & np.isclose(curve.spring, springs[0]) & (curve.damping < dampings[-1])
    assert inside.sum() >= 3
    assert np.all(np.abs(np.log(grid_mj.damping / curve.damping))[inside] <= step * 1.0001)
    assert np.all(grid_mj.spring[inside] == springs[0])
