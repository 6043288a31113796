"""Tests of vv_mujoco.design.flat_ride: flat ride tuning of the bicycle car (book ch. 13).

References: LinearModel's matrices, Gillespie's closed-form bounce and pitch frequencies, the rigid-body kinematics
of the centre of percussion, solve_ivp of the twin with the bump inputs, and MuJoCo speed sweeps.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp, trapezoid

import vv_mujoco as vv
from vv_mujoco.design import (catch_up_speed, catch_up_time, coupling, dynamic_index, flat_ride_speed, olley_criteria,
                              residual_pitch, ride_frequencies, simulated_residual_pitch, uncoupled_rear_rate)


def _olley_car(f_front=1.0, f_rear=1.2, zeta=0.25, m=1200.0, a1=1.2, a2=1.5, index=1.0):
    """A bicycle car with given front and rear ride frequencies [Hz], damping ratio and dynamic index."""
    L = a1 + a2

    def corner(f, mass, mu=40.0, kt=200e3):
        K = mass * (2 * np.pi * f) ** 2  # ride rate
        return vv.Corner(mu, K * kt / (kt - K), 2 * zeta * np.sqrt(K * mass), kt)

    return vv.BicycleCar(m, index * m * a1 * a2, a1, a2, corner(f_front, m * a2 / L), corner(f_rear, m * a1 / L))


def test_coupling_is_the_off_diagonal_of_the_twin_and_vanishes_when_balanced():
    """Asserts a2 k2 - a1 k1 and a2 c2 - a1 c1 equal LinearModel's K and C heave-pitch terms, and the rear rate of
    uncoupled_rear_rate zeroes them (§13.1)."""
    car = vv.presets.jazar_bicycle_car()
    lm = vv.LinearModel(car)
    c = coupling(car)
    assert c["stiffness"] == pytest.approx(lm.K[0, 1], rel=1e-14) and c["damping"] == pytest.approx(lm.C[0, 1])
    rear = vv.Corner(car.rear.mu, uncoupled_rear_rate(car.a1, car.a2, car.front.ks),
                     uncoupled_rear_rate(car.a1, car.a2, car.front.cs), car.rear.kt)
    balanced = vv.BicycleCar(car.m, car.Iy, car.a1, car.a2, car.front, rear)
    lm = vv.LinearModel(balanced)
    assert abs(lm.K[0, 1]) < 1e-9 * lm.K[0, 0] and abs(lm.C[0, 1]) < 1e-9 * lm.C[0, 0]
    assert coupling(balanced)["spring_centre"] == pytest.approx(0.0, abs=1e-12)


def test_unit_dynamic_index_makes_each_axle_the_others_centre_of_percussion():
    """Asserts that at Iy = m a1 a2 (DI = 1) a force at the rear axle leaves the front body point unaccelerated
    (LinearModel's mass matrix and body-point kinematics), and not at DI = 0.8."""
    for index, zero in ((1.0, True), (0.8, False)):
        car = _olley_car(index=index)
        assert dynamic_index(car) == pytest.approx(index, rel=1e-14)
        M = vv.LinearModel(car).M[:2, :2]
        front, rear = np.array([1.0, -car.a1]), np.array([1.0, car.a2])  # body points z - x theta
        response = front @ np.linalg.solve(M, rear)
        assert (abs(response) < 1e-15 / car.m) == zero


def test_ride_frequencies_have_gillespies_closed_form():
    """Asserts the bounce and pitch frequencies of the pitch-plane model on ride rates equal Gillespie's
    w^2 = (alpha + gamma)/2 +- sqrt((alpha - gamma)^2/4 + beta^2/k^2), and the axle frequencies sqrt(K/M)."""
    car = vv.presets.jazar_bicycle_car()
    f = ride_frequencies(car)
    kf = car.front.ks * car.front.kt / (car.front.ks + car.front.kt)
    kr = car.rear.ks * car.rear.kt / (car.rear.ks + car.rear.kt)
    M, b, c, k2 = car.m, car.a1, car.a2, car.Iy / car.m
    alpha, beta, gamma = (kf + kr) / M, (kr * c - kf * b) / M, (kf * b**2 + kr * c**2) / (M * k2)
    root = np.sqrt((alpha - gamma) ** 2 / 4 + beta**2 / k2)
    w = np.sqrt([(alpha + gamma) / 2 - root, (alpha + gamma) / 2 + root]) / (2 * np.pi)
    assert sorted([f["bounce_hz"], f["pitch_hz"]]) == pytest.approx(w, rel=1e-12)
    L = b + c
    assert f["front_hz"] == pytest.approx(np.sqrt(kf / (M * c / L)) / (2 * np.pi), rel=1e-14)
    assert f["rear_hz"] == pytest.approx(np.sqrt(kr / (M * b / L)) / (2 * np.pi), rel=1e-14)
    olley = ride_frequencies(_olley_car())
    assert (olley["bounce_hz"], olley["pitch_hz"]) == pytest.approx((1.0, 1.2), rel=1e-12)  # DI = 1: the axles


def test_olley_criteria_judge_each_rule():
    """Asserts Olley's rules pass for a car with a 31 % softer front ride rate, bounce and pitch at 0.95 and 1.28 Hz,
    and fail one by one for a car with equal axles, and for one with 1.5 Hz frequencies."""
    good = olley_criteria(_olley_car(0.95, 1.28), roll_hz=1.05)
    assert [r["met"] for r in good] == [True, True, True, True, None]
    assert good[0]["value"] == pytest.approx((0.95 / 1.28) ** 2 * 1.5 / 1.2, rel=1e-12)  # Kf/Kr = (ff/fr)^2 Mf/Mr
    flat = olley_criteria(_olley_car(1.1, 1.1, a1=1.35, a2=1.35))
    assert [r["met"] for r in flat] == [False, False, True, True]
    stiff = olley_criteria(_olley_car(1.5, 1.8))
    assert stiff[3]["met"] is False and stiff[3]["value"] == pytest.approx(1.8, rel=1e-9)


def test_catch_up_time_puts_front_and_rear_in_phase():
    """Asserts the rear oscillation, started a delay later at the higher frequency, has the front's phase at the
    catch-up time, and catch_up_speed's delay gives the catch-up after the requested front cycles."""
    ff, fr, delay = 1.0, 1.25, 0.12
    tc = catch_up_time(ff, fr, delay)
    assert 2 * np.pi * ff * tc == pytest.approx(2 * np.pi * fr * (tc - delay), rel=1e-14)
    v = catch_up_speed(ff, fr, 2.7, cycles=0.5)
    assert catch_up_time(ff, fr, 2.7 / v) * ff == pytest.approx(0.5, rel=1e-14)
    with pytest.raises(vv.ParameterError, match="f_rear must be > f_front"):
        catch_up_time(1.2, 1.0, 0.1)


def _reference_ratio(car, speed, length=0.5):
    """Residual pitch ratio by solve_ivp of the twin's state space driven by the two bump inputs."""
    lm = vv.LinearModel(car)
    ss = lm.state_space()
    names = list(ss.inputs)
    L = car.a1 + car.a2
    omega = 2 * np.pi * speed / length
    bump_time = length / speed

    def inputs(t):
        u = np.zeros(len(names))
        for corner, start in (("front", 0.0), ("rear", L / speed)):
            tau = t - start
            if 0 <= tau <= bump_time:
                u[names.index(f"road_{corner}")] = 0.5 * (1 - np.cos(omega * tau))
        return u
    t_rear = L / speed + bump_time
    end = t_rear + 14.0
    pre = solve_ivp(lambda t, x: ss.A @ x + ss.B @ inputs(t), (0, t_rear), np.zeros(len(ss.A)), method="DOP853",
                    rtol=1e-11, atol=1e-14, max_step=bump_time / 20)
    t = np.linspace(t_rear, end, 140001)
    post = solve_ivp(lambda t, x: ss.A @ x, (t_rear, end), pre.y[:, -1], t_eval=t, method="DOP853", rtol=1e-11,
                     atol=1e-16)
    states = list(ss.states)
    pitch = post.y[states.index("pitch")] * L / 2
    heave = post.y[states.index("heave")]
    return np.sqrt(trapezoid(pitch**2, t) / trapezoid(heave**2, t))


def test_residual_pitch_equals_direct_integration_of_the_twin():
    """Asserts the exact residual pitch ratio (matrix exponentials and Lyapunov Gramians) equals solve_ivp of the
    twin with the two bump inputs, integrated over 14 s after the rear impact, to 1e-6 (two cars, three speeds)."""
    for car in (_olley_car(), vv.presets.jazar_bicycle_car()):
        for speed in (8.0, 20.0, 45.0):
            assert residual_pitch(car, [speed])[0] == pytest.approx(_reference_ratio(car, speed), rel=1e-6)


def test_flat_ride_speed_is_the_least_residual_pitch():
    """Asserts the refined flat-ride speed has less residual pitch than 1 % slower and faster, and lies inside the
    sweep's best bracket; the catch-up at it comes within the first front cycle."""
    sweep = flat_ride_speed(_olley_car())
    best = residual_pitch(_olley_car(), [sweep.speed * 0.99, sweep.speed, sweep.speed * 1.01])
    assert best[1] < best[0] and best[1] < best[2] and best[1] == pytest.approx(sweep.ratio_min, rel=1e-12)
    assert sweep.ratio_min <= sweep.ratio.min() and 0 < sweep.catch_up_cycles < 1


CARS = {"olley": _olley_car(), "jazar": vv.presets.jazar_bicycle_car()}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CARS))
def test_simulated_pitch_is_least_at_the_predicted_flat_ride_speed(name):
    """Asserts, for two cars, that the MuJoCo residual pitch after a 2 cm x 0.5 m bump over a 9-speed sweep
    (0.625-1.6 x the predicted flat-ride speed, 12.5 % steps) is least at the sweep speed nearest the predicted one,
    that its parabola-refined minimum is within 2 % of it, and that the simulated ratios equal the exact twin's
    within 0.5 % at every speed."""
    car = CARS[name]
    predicted = flat_ride_speed(car).speed
    speeds = predicted * np.geomspace(1 / 1.6, 1.6, 9)
    simulated = simulated_residual_pitch(car, speeds, bump_length=0.5, height=0.02)
    twin = residual_pitch(car, speeds, bump_length=0.5)
    assert np.abs(simulated.ratio / twin - 1).max() < 5e-3
    assert np.argmin(simulated.ratio) == np.argmin(np.abs(np.log(speeds / predicted)))
    assert simulated.speed == pytest.approx(predicted, rel=0.02)
    print(f"{name}: predicted flat-ride speed {predicted:.3f} m/s, MuJoCo sweep minimum {simulated.speed:.3f} m/s, "
          f"worst ratio error {np.abs(simulated.ratio / twin - 1).max():.2e}")


def _with_damper(car, damper):
    corner = lambda c: vv.Corner(c.mu, c.ks, c.cs, c.kt, damper=damper)  # noqa: E731
    return vv.BicycleCar(car.m, car.Iy, car.a1, car.a2, corner(car.front), corner(car.rear))


@pytest.mark.slow
def test_a_nonlinear_damper_moves_the_simulated_flat_ride_speed():
    """Asserts the MuJoCo residual pitch of the Olley car with its dampers as a symmetric vv.Damper law (the
    nonlinear-element path with a linear law) equals the exact twin within 0.5 %, and that an asymmetric (30/70)
    digressive damper (knee 0.1 m/s, slope ratio 0.4) of the same mean coefficient moves the flat-ride speed up by
    more than 10 % (book §13.3)."""
    car = CARS["olley"]
    predicted = flat_ride_speed(car).speed
    speeds = predicted * np.geomspace(1 / 1.6, 1.6, 9)
    symmetric = simulated_residual_pitch(_with_damper(car, vv.Damper()), speeds[3:6])
    assert np.abs(symmetric.ratio / residual_pitch(car, speeds[3:6]) - 1).max() < 5e-3
    asymmetric = simulated_residual_pitch(_with_damper(car, vv.Damper(rebound_share=0.7, knee=0.1, knee_ratio=0.4)),
                                          speeds)
    assert asymmetric.speed > 1.1 * predicted
    print(f"flat-ride speed: linear twin {predicted:.2f} m/s, 30/70 digressive damper (MuJoCo) {asymmetric.speed:.2f} "
          "m/s")
