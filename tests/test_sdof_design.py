"""Tests of the chapter-6 additions to vv_mujoco.sdof: Coulomb friction, ramp and polynomial inputs, the exact
settling time and step identification (book §6.1.5, §6.3, Examples 66 and 67).

References: the book's printed formulas (eqs. 6.243-6.253, Example 66), solve_ivp (with stick-slip events for
friction), the classical ramp response, a dense evaluation of the closed-form step response, and MuJoCo runs (the
package's regularized friction damper; a step force on the 1/8 car).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vv_mujoco as vv
from vv_mujoco.mdof import expm
from vv_mujoco.sdof import (coulomb_free_response, coulomb_stops, identify_step, polynomial_response, ramp_response,
                            settling_time, step_metrics, step_response)

IVP = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-14}


# --- Coulomb friction -------------------------------------------------------------------------------------------


def _stick_slip(wn, x0, d, v0, t_end):
    """x'' + wn^2 x = -wn^2 d sgn(x') by solve_ivp, restarting at every stop; returns stops and a dense solution."""
    t, x, v = 0.0, x0, v0
    stops, pieces = [], []
    while t < t_end:
        if v == 0.0 and abs(x) <= d:
            pieces.append((t, t_end, lambda s, x=x: np.full_like(s, x)))
            break
        sign = np.sign(v) if v != 0.0 else -np.sign(x)
        event = lambda s, y: y[1]  # noqa: E731
        event.terminal, event.direction = True, -sign
        sol = solve_ivp(lambda s, y: [y[1], -wn**2 * (y[0] + sign * d)], (t, t_end), [x, v], events=event,
                        dense_output=True, **IVP)
        pieces.append((t, sol.t[-1], lambda s, sol=sol: sol.sol(s)[0]))
        if sol.status != 1:
            break
        t, x, v = sol.t_events[0][0], sol.y_events[0][0][0], 0.0
        stops.append((t, x))
    return stops, pieces


def _evaluate(pieces, t):
    out = np.empty_like(t)
    for a, b, f in pieces:
        m = (t >= a) & (t <= b)
        out[m] = f(t[m])
    return out


def test_coulomb_stops_follow_the_books_formulas():
    """Asserts from rest at x0 > d the stops come every pi/wn at x_i = (-1)^i (x0 - 2 i d) (eqs. 6.243, 6.247,
    6.248, 6.251), the amplitude falls by 4 d per cycle, and the mass rests at the first |x_s| <= d (eq. 6.253)."""
    wn, x0, d = 3.0, 0.1, 0.012
    stops = coulomb_stops(wn, x0, d)
    i = np.arange(1, stops["half_cycles"] + 1)
    assert stops["times"] == pytest.approx(i * np.pi / wn, rel=1e-14)
    assert stops["positions"] == pytest.approx((-1.0) ** i * (x0 - 2 * i * d), rel=1e-12)
    assert stops["positions"][0] == pytest.approx(-x0 + 2 * d) and stops["positions"][1] == pytest.approx(x0 - 4 * d)
    assert stops["positions"][2] == pytest.approx(-x0 + 6 * d)
    assert abs(stops["rest"]) <= d < abs(stops["positions"][-2]) and stops["half_cycles"] == math.ceil((x0 / d - 1) / 2)
    assert coulomb_stops(wn, 0.5 * d, d)["half_cycles"] == 0  # inside the band it never moves


@pytest.mark.parametrize("x0, v0", [(0.1, 0.0), (-0.07, 0.4), (0.004, -0.3)])
def test_coulomb_free_response_equals_stick_slip_integration(x0, v0):
    """Asserts the piecewise closed form (eqs. 6.241-6.250) equals solve_ivp with stick-slip events to 1e-8 of d,
    stop for stop, also from a moving start."""
    wn, d = 3.0, 0.012
    stops, pieces = _stick_slip(wn, x0, d, v0, 12.0)
    closed = coulomb_stops(wn, x0, d, v0)
    assert closed["times"] == pytest.approx([s[0] for s in stops], abs=1e-9)
    assert closed["positions"] == pytest.approx([s[1] for s in stops], abs=1e-9 * d)
    t = np.linspace(0.0, 12.0, 3001)
    assert np.abs(coulomb_free_response(t, wn, x0, d, v0) - _evaluate(pieces, t)).max() < 1e-8 * d


def test_mujoco_regularized_friction_follows_the_coulomb_closed_form():
    """Asserts a MuJoCo quarter car on a near-rigid tire with only a friction damper (vv.Damper(friction=F0),
    regularized below vf = 1 mm/s), released from a slowly applied active force, stops where and when the closed
    form from the release state predicts: positions within sum_j 2 vf^2 / a_j (a_j the acceleration at reversal j:
    the regularization acts only there) plus the tire's deflection under the suspension force, times within
    sum_j 2 vf / a_j, and it rests inside |x| <= d."""
    ms, mu, ks, kt, F0, vf = 100.0, 200.0, 4000.0, 4e7, 40.0, 1e-3  # kt: the stiffest tire the bounds accept (1e4 ks)
    d, wn = F0 / ks, np.sqrt(ks / ms)
    car = vv.QuarterCar(ms, mu, ks, 0.0, kt, damper=vv.Damper(friction=F0, friction_speed=vf))
    ramp, release = 0.9, 1.0  # [s]
    force = lambda t, state: np.array([-ks * 0.06 * min(t / ramp, 1.0) if t < release else 0.0])  # noqa: E731
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sim = vv.Simulator(car, lambda x: np.zeros_like(np.asarray(x, dtype=float)), 10.0)
    # the friction slope must suit the timestep (no stiff-law warning); the step-size guard does warn, about the
    # near-rigid tire's 447 rad/s wheel hop, which this release barely excites
    assert not [w for w in caught if "pre-yield slope" in str(w.message)]
    assert [w for w in caught if "does not resolve" in str(w.message)]
    trajectory = sim.run(release + 2.5, controller=force)
    assert trajectory.in_contact.all()
    x, dt = trajectory.suspension_travel[:, 0], sim.timestep
    k = int(round(release / dt))
    x1, v1 = x[k], (x[k + 1] - x[k - 1]) / (2 * dt)
    predicted = coulomb_stops(wn, x1, d, v1)
    rate = np.diff(x)
    turning = np.flatnonzero(np.diff(np.sign(rate[k:])) != 0) + k + 1
    found = [turning[np.argmin(np.abs(trajectory.t[turning] - (release + tp)))] for tp in predicted["times"]]
    # The regularized law departs from Coulomb's only while |v| < vf: for about 2 vf / a around each reversal, where
    # the acceleration is a = wn^2 (|x_j| - d); the mass moves at most 2 vf^2 / a meanwhile.
    accel = wn**2 * (np.abs(np.concatenate([[x1], predicted["positions"][:-1]])) - d)
    window = np.cumsum(2 * vf / accel)
    # The tire is stiff, not rigid (kt = 1e4 ks, the bounds' limit): the travel differs from the rigid-base coordinate
    # of the closed form by the wheel's deflection under the suspension force, at most (ks |x| + F0) / kt, at the
    # release state the prediction starts from and at each stop.
    compliance = (ks * abs(x1) + F0) / kt + (ks * np.abs(predicted["positions"]) + F0) / kt
    assert np.all(np.abs(x[found] - predicted["positions"]) <= np.cumsum(2 * vf**2 / accel) + compliance), x[found]
    assert np.all(np.abs(trajectory.t[found] - release - predicted["times"]) <= window + 2 * dt)
    assert abs(x[found[-1]]) <= d
    print(f"Coulomb in MuJoCo: stop position errors / d {np.abs(x[found] - predicted['positions']) / d}, bars / d "
          f"{np.cumsum(2 * vf**2 / accel) / d}")


# --- ramp and polynomial inputs ---------------------------------------------------------------------------------


def test_ramp_response_equals_the_classical_formula():
    """Asserts the unit-ramp response equals t - 2 zeta/wn + e^{-zeta wn t}((2 zeta/wn) cos wd t +
    ((2 zeta^2 - 1)/wd) sin wd t) (underdamped), with the steady lag 2 zeta/wn."""
    zeta, wn = 0.3, 2.0
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 15.0, 301)
    expected = t - 2 * zeta / wn + np.exp(-zeta * wn * t) * (2 * zeta / wn * np.cos(wd * t)
                                                             + (2 * zeta**2 - 1) / wd * np.sin(wd * t))
    assert np.abs(ramp_response(t, zeta, wn) - expected).max() < 1e-13 * t.max()
    assert ramp_response([60.0], zeta, wn)[0] == pytest.approx(60.0 - 2 * zeta / wn, rel=1e-12)


@pytest.mark.parametrize("zeta", [0.0, 0.3, 1.0, 2.5, -0.05])
def test_polynomial_response_equals_direct_integration(zeta):
    """Asserts the response to f/k = b0 + b1 t + b2 t^2 + b3 t^3 from a non-zero start equals solve_ivp in every
    damping regime (Example 67's method), and b = [1] is the step response."""
    wn, b, x0, v0 = 1.7, [0.2, -0.1, 0.03, -0.002], 0.05, -0.3
    forcing = lambda t: wn**2 * np.polyval(b[::-1], t)  # noqa: E731
    t = np.linspace(0.0, 8.0, 401)
    ref = solve_ivp(lambda s, y: [y[1], forcing(s) - 2 * zeta * wn * y[1] - wn**2 * y[0]], (0, 8.0), [x0, v0],
                    t_eval=t, **IVP).y[0]
    assert np.abs(polynomial_response(t, zeta, wn, b, x0, v0) - ref).max() < 1e-8 * np.abs(ref).max()
    assert polynomial_response(t, zeta, wn, [1.0]) == pytest.approx(step_response(t, zeta, wn), abs=1e-14)


# --- settling time ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.69, 0.8, 1.0, 1.8])
@pytest.mark.parametrize("band", [0.02, 0.05])
def test_settling_time_is_the_last_exit_from_the_band(zeta, band):
    """Asserts the exact settling time is the last time the closed-form step response leaves the band, found on a
    dense grid (to its spacing)."""
    wn = 2.0
    ts = settling_time(zeta, wn, band)
    t = np.linspace(0.0, 3.1 * ts, 600001)
    outside = np.flatnonzero(np.abs(step_response(t, zeta, wn) - 1.0) > band)
    assert t[outside[-1]] <= ts <= t[outside[-1] + 1]


def test_settling_time_of_example_66_beside_the_books_rules():
    """Asserts Example 66 (zeta = 0.3, wn = 1 rad/s) settles into 2 % at 11.230 s, earlier than the book's
    4/(zeta wn) = 13.333 s (eq. 6.585) and the envelope estimate 13.197 s (eq. 6.586)."""
    zeta, wn = 0.3, 1.0
    exact = settling_time(zeta, wn)
    assert exact == pytest.approx(11.2300815, abs=1e-6)
    assert step_metrics(zeta, wn)["settling_time"] == pytest.approx(13.333, abs=5e-4)
    envelope = -np.log(0.02 * np.sqrt(1 - zeta**2)) / (zeta * wn)
    assert envelope == pytest.approx(13.197, abs=5e-4) and exact < envelope


# --- identification -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7, 1.6])
def test_identify_step_recovers_zeta_and_wn_from_the_closed_form(zeta):
    """Asserts zeta, wn and F/k are recovered to 1e-7 from a sampled closed-form step response, with the final value
    unknown, in the underdamped and overdamped regimes."""
    wn, final = 3.7, 0.021
    t = np.linspace(0.0, 12.0 / (zeta * wn) if zeta < 1 else 40.0 / wn, 4001)
    result = identify_step(t, final * step_response(t, zeta, wn))
    assert result["zeta"] == pytest.approx(zeta, rel=1e-7) and result["wn"] == pytest.approx(wn, rel=1e-7)
    assert result["final_value"] == pytest.approx(final, rel=1e-7)


def test_identify_step_inverts_example_66():
    """Asserts the first guess from Example 66's peak time and overshoot (t_P = 3.2933 s, S = 0.3723) is zeta = 0.3
    and wn = 1 rad/s to the printed digits."""
    t = np.linspace(0.0, 40.0, 40001)
    result = identify_step(t, step_response(t, 0.3, 1.0), final_value=1.0)
    assert result["peak_time"] == pytest.approx(3.2933, abs=5e-5) and result["overshoot"] == pytest.approx(0.3723,
                                                                                                           abs=5e-5)
    assert result["zeta"] == pytest.approx(0.3, rel=1e-9) and result["wn"] == pytest.approx(1.0, rel=1e-9)


def test_identify_step_recovers_a_mujoco_one_eighth_car():
    """Asserts a step force on a MuJoCo 1/8 car (fn = 1.2 Hz, zeta = 0.3; the active force from t = 0) gives back
    zeta and wn within 0.1 % and the static deflection F/k within 0.1 %."""
    m, wn, zeta, force = 375.0, 2 * np.pi * 1.2, 0.3, 500.0
    car = vv.OneEighthCar(m=m, k=m * wn**2, c=2 * zeta * m * wn)
    sim = vv.Simulator(car, lambda x: np.zeros_like(np.asarray(x, dtype=float)), 10.0)
    trajectory = sim.run(4.0, controller=lambda t, state: np.array([force]))
    result = identify_step(trajectory.t, trajectory.body_disp)
    assert result["zeta"] == pytest.approx(zeta, rel=1e-3) and result["wn"] == pytest.approx(wn, rel=1e-3)
    assert result["final_value"] == pytest.approx(force / car.k, rel=1e-3)
    print(f"step identification from MuJoCo: zeta {result['zeta'] / zeta - 1:+.2e}, wn {result['wn'] / wn - 1:+.2e}, "
          f"F/k {result['final_value'] / (force / car.k) - 1:+.2e}")


def test_expm_equals_the_eigen_decomposition():
    """Asserts mdof.expm of a stack of damped state matrices equals V diag(e^lambda) V^-1 to 1e-12."""
    rng = np.random.default_rng(5)
    stack = np.array([vv.mdof.chain(rng.uniform(1, 3, 3), rng.uniform(1e2, 1e3, 4), rng.uniform(1, 9, 4))
                      .state_matrix() * 0.37 for _ in range(4)])
    for a, e in zip(stack, expm(stack)):
        lam, V = np.linalg.eig(a)
        assert np.abs(e - (V @ np.diag(np.exp(lam)) @ np.linalg.inv(V)).real).max() < 1e-12 * np.abs(e).max()


@pytest.mark.parametrize("call, match", [
    (lambda: coulomb_stops(2.0, 0.1, 0.0), "friction_disp"),
    (lambda: coulomb_free_response([-1.0], 2.0, 0.1, 0.01), r"t\[0\] must be a finite number >= 0 s"),
    (lambda: polynomial_response([0.0], 0.3, 1.0, []), "coefficients"),
    (lambda: settling_time(0.0, 1.0), "zeta"),
    (lambda: settling_time(0.3, 1.0, band=1.5), "band"),
    (lambda: identify_step([0.0, 1.0], [0.0, 1.0]), "same length"),
    (lambda: identify_step(np.linspace(0, 1, 20), np.zeros(20)), "non-zero final value"),
])
def test_bad_inputs_to_the_additions_are_refused(call, match):
    """Asserts bad inputs raise ParameterError naming the field."""
    with pytest.raises(vv.ParameterError, match=match):
        call()
