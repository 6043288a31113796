"""Controllers (vv_mujoco.control) against independent references: the invariant point of Hedrick & Butsuen, the
textbook quarter-car LQR, closed-loop FRFs assembled here from M, C, K, the Lyapunov/Riccati cost identities, the
twin's RMS, and MuJoCo runs over sine and ISO 8608 roads.
"""

import dataclasses
import timeit
import warnings

import numpy as np
import pytest
import scipy.linalg
from conftest import QUARTER_CARS

import vv_mujoco as vv
from vv_mujoco.control import (LQR, ClippedOptimal, Groundhook, Hybrid, Passive, PreviewLQR, Skyhook,
                               performance_envelope, tuned_hook)

CARS = {k: QUARTER_CARS[k] for k in ("passenger", "mathworks")}
WEIGHTS = {"body_accel": 1.0, "suspension_travel": 1e4, "tire_deflection": 1e5, "force": 1e-8}
ISO_C = vv.RoadPSD.iso8608("C")


class Periodic:
    """A periodic profile (``z[-1] == z[0]``) repeated without end, with its exact slope."""

    def __init__(self, profile):
        self.profile, self.length = profile, profile.length

    def __call__(self, x):
        return self.profile(np.mod(x, self.length))

    def slope(self, x):
        return self.profile.slope(np.mod(x, self.length))


def steady_amplitude(t, y, freq_hz, periods):
    """Complex amplitude Y of ``Re(Y exp(i w t))`` fitted (with a constant) over the last whole ``periods``."""
    keep = t >= t[-1] - periods / freq_hz + 1e-9
    w = 2 * np.pi * freq_hz
    X = np.column_stack([np.cos(w * t[keep]), np.sin(w * t[keep]), np.ones(keep.sum())])
    coef, *_ = np.linalg.lstsq(X, y[keep], rcond=None)
    return coef[0] - 1j * coef[1]


def textbook_quarter_car(car, w_travel, w_tire, w_u):
    """Hrovat's quarter-car LQR (Hrovat 1997, Automatica 33(10):1781-1817) on the textbook state
    x = [zs - zu, zs', zu - zr, zu'] of Jazar & Marzbani (2024), eqs. 3.15-3.16, with the white road rate as the
    disturbance, solved here."""
    ms, mu, ks, c, kt = car.ms, car.mu, car.ks, car.cs, car.kt
    A = np.array([[0, 1, 0, -1], [-ks / ms, -c / ms, 0, c / ms], [0, 0, 0, 1], [ks / mu, c / mu, -kt / mu, -c / mu]])
    Bu = np.array([[0], [1 / ms], [0], [-1 / mu]])
    Bw = np.array([0.0, 0.0, -1.0, 0.0])
    Ca = np.array([[-ks / ms, -c / ms, 0, c / ms]])
    Q = Ca.T @ Ca + np.diag([w_travel, 0, w_tire, 0])
    R = np.array([[1 / ms**2 + w_u]])
    N = Ca.T / ms
    P = scipy.linalg.solve_continuous_are(A, Bu, Q, R, s=N)
    return A, Bu, Bw, Q, R, N, P, np.linalg.solve(R, Bu.T @ P + N.T)


# --------------------------------------------------------------------------------------------- invariant point
@pytest.mark.parametrize("car_name", list(CARS))
@pytest.mark.parametrize("controller_name", ["passive", "skyhook", "lqr"])
def test_body_acceleration_at_wheel_hop_equals_kt_over_ms_whatever_the_controller(car_name, controller_name):
    """Asserts the Hedrick-Butsuen invariant point in MuJoCo: at w1 = sqrt(kt/mu) the steady body acceleration per
    unit road amplitude is kt/ms within 2 % for the passive car, ideal skyhook and LQR (tire always in contact)."""
    car = CARS[car_name]
    controller = {"passive": Passive(), "skyhook": Skyhook(3000.0), "lqr": LQR(car, WEIGHTS)}[controller_name]
    f1 = np.sqrt(car.kt / car.mu) / (2 * np.pi)
    amplitude, speed, periods = 1e-3, 10.0, 20
    sim = vv.Simulator(car, vv.roads.Sine(amplitude, speed / f1), speed)
    traj = sim.run(5.0 + periods / f1, controller=controller)
    assert traj.in_contact.all()
    gain = abs(steady_amplitude(traj.t, traj.body_accel, f1, periods)) / amplitude
    assert gain == pytest.approx(car.kt / car.ms, rel=2e-2)


# ------------------------------------------------------------------------------------------------------- LQR
@pytest.mark.parametrize("car_name", list(CARS))
def test_lqr_gain_equals_textbook_quarter_car_riccati_solution(car_name):
    """Asserts the quarter-car gain equals Hrovat's formulation solved independently (after the change of state
    x = T xi), the package's P solves its Riccati equation (residual < 1e-9) and A - BK is stable."""
    car = CARS[car_name]
    lqr = LQR(car, WEIGHTS)
    *_, K_ref = textbook_quarter_car(car, WEIGHTS["suspension_travel"], WEIGHTS["tire_deflection"], WEIGHTS["force"])
    # xi = [zs - zr, zu - zr, zs', zu']  ->  x = [zs - zu, zs', zu - zr, zu']
    T = np.array([[1, -1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)
    np.testing.assert_allclose(lqr.gain, K_ref @ T, rtol=1e-8, atol=1e-8 * np.abs(K_ref).max())
    assert lqr.states == ("rel_heave", "rel_wheel", "heave_rate", "wheel_rate")
    assert lqr.riccati_residual() < 1e-9
    assert lqr.closed_loop_eigenvalues().real.max() < 0
    np.testing.assert_array_equal(lqr.road_gain, 0.0)


@pytest.mark.parametrize("car_name", list(CARS))
def test_lqr_expected_cost_is_the_riccati_value_and_beats_passive_and_perturbed_gains(car_name):
    """Asserts J_opt = q Bw^T P Bw (the LQG value, from the textbook Riccati solution) equals the Lyapunov
    expected cost to 1e-9, the passive car costs more, and so does any nearby gain (local optimality)."""
    car = CARS[car_name]
    lqr = LQR(car, WEIGHTS)
    A, Bu, Bw, Q, R, N, P, K = textbook_quarter_car(car, WEIGHTS["suspension_travel"], WEIGHTS["tire_deflection"],
                                                   WEIGHTS["force"])
    q = 2 * np.pi**2 * ISO_C.n0**2 * ISO_C.gd_n0 * 20.0  # two-sided intensity of the white road velocity [m^2/s]
    J = lqr.expected_cost(ISO_C, 20.0)
    assert J == pytest.approx(q * Bw @ P @ Bw, rel=1e-9)
    assert J < lqr.expected_cost(ISO_C, 20.0, passive=True)

    def cost(gain):  # J = trace(P_x Qbar) on the textbook model, for u = -gain x
        Acl = A - Bu @ gain
        X = scipy.linalg.solve_continuous_lyapunov(Acl, -q * np.outer(Bw, Bw))
        Qbar = Q - N @ gain - gain.T @ N.T + gain.T @ R @ gain
        return np.trace(X @ Qbar)

    assert cost(K) == pytest.approx(J, rel=1e-9)
    rng = np.random.default_rng(0)
    for _ in range(5):
        assert cost(K * (1 + 0.05 * rng.standard_normal(K.shape))) > J


@pytest.mark.parametrize("vehicle, tracks", [
    (CARS["passenger"], "identical"),
    (vv.presets.jazar_full_car(), "identical"),
    (vv.presets.jazar_full_car(), 0.5),
    (vv.presets.jazar_half_car(), "independent"),
])
def test_passive_expected_cost_matches_linear_model_rms(vehicle, tracks):
    """Asserts the open-loop mean squares of every cost term equal LinearModel.rms^2 to 1e-6 (Lyapunov for one
    undelayed input, spectral with the wheelbase delay and the track coherence otherwise), on a band-limited road."""
    lqr = LQR(vehicle)
    road = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    mean_squares = lqr.expected_mean_squares(road, 20.0, passive=True, tracks=tracks)
    outputs = [n for n in lqr.terms if not n.startswith("force")]
    rms = vv.LinearModel(vehicle).rms(road, 20.0, tracks=tracks, outputs=outputs)
    for name in outputs:
        assert mean_squares[name] == pytest.approx(rms[name] ** 2, rel=1e-6), name


def test_lyapunov_and_spectral_expected_costs_agree():
    """Asserts both methods give the same closed-loop and open-loop mean squares (1e-6) for the quarter car on the
    unbounded ISO 8608 road (the spectral one with its power-law tails)."""
    lqr = LQR(CARS["passenger"], WEIGHTS)
    for passive in (False, True):
        a = lqr.expected_mean_squares(ISO_C, 20.0, passive=passive, method="lyapunov")
        b = lqr.expected_mean_squares(ISO_C, 20.0, passive=passive, method="spectral")
        for name in a:
            assert b[name] == pytest.approx(a[name], rel=1e-6, abs=1e-30), name


def test_lqr_cost_over_an_iso_road_in_mujoco_matches_expected_cost():
    """Asserts the time-averaged cost of the MuJoCo closed loop (and of the passive car) over a class C road at
    20 m/s matches expected_cost within 2 %, each term within 3 %.

    The road is one 500 m period of RoadPSD.sample (harmonics 1/500 to 50 cycle/m, i.e. 0.04-1000 Hz) repeated
    without end; the cost is averaged over exactly one period after 5 s of settling. The sampler fixes each
    harmonic's amplitude (random phases only), so for a linear loop the mean square over one period does not depend
    on the seed at all (realization scatter zero; measured identical to 1e-6 across seeds): what remains is the
    band (the tire-deflection spectrum falls only as f^-2) and the time step.
    """
    car = CARS["passenger"]
    lqr = LQR(car, WEIGHTS)
    length, speed, settle = 500.0, 20.0, 5.0
    sim = vv.Simulator(car, Periodic(ISO_C.sample(length, 0.01, seed=0)), speed)
    for controller in (lqr, None):
        traj = sim.run(settle + length / speed, controller=controller)
        keep = traj.t >= settle - 1e-9
        assert traj.in_contact[keep].all()
        measured = {"body_accel": np.mean(traj.body_accel[keep] ** 2),
                    "suspension_travel": np.mean(traj.suspension_travel[keep, 0] ** 2),
                    "tire_deflection": np.mean((traj.output("tire_force")[keep] / car.kt) ** 2),
                    "force": np.mean(traj.actuator_force[keep, 0] ** 2)}
        expected = lqr.expected_mean_squares(ISO_C, speed, passive=controller is None)
        cost = sum(lqr.term_weights[n] * value for n, value in measured.items())
        assert cost == pytest.approx(lqr.expected_cost(ISO_C, speed, passive=controller is None), rel=2e-2)
        for name, value in measured.items():
            assert value == pytest.approx(expected[name], rel=3e-2, abs=1e-12), name


# ----------------------------------------------------------------------------------------------------- preview LQR
def delay_line_optimum(lqr, tau, dt, q):
    """Optimal average cost of the LQR's plant, discretized at ``dt`` (zero-order hold on the force and on the road
    rate, exact), when the road rates of the next ``tau / dt`` intervals are known: the discrete Riccati solution of
    the plant augmented with those rates as a delay line (Tomizuka 1976), the new rate entering its end as white
    noise of variance ``q / dt``; the cost rate sampled at the start of each interval."""
    A, B, Bw, Q, R, N = lqr.A, lqr.B, lqr.Bw, lqr.Q, lqr.R, lqr.N
    nx, nu, n = A.shape[0], B.shape[1], int(round(tau / dt))
    M = np.zeros((nx + nu + 1, nx + nu + 1))
    M[:nx, :nx], M[:nx, nx:nx + nu], M[:nx, nx + nu:] = A, B, Bw
    E = scipy.linalg.expm(M * dt)
    na = nx + n
    Aa, Ba, G = np.zeros((na, na)), np.zeros((na, nu)), np.zeros((na, 1))
    Aa[:nx, :nx], Ba[:nx] = E[:nx, :nx], E[:nx, nx:nx + nu]
    if n:
        Aa[:nx, nx:nx + 1] = E[:nx, nx + nu:]
        Aa[nx:na - 1, nx + 1:] = np.eye(n - 1)
        G[-1, 0] = 1.0
    else:
        G[:nx] = E[:nx, nx + nu:]
    Qa, Sa = np.zeros((na, na)), np.zeros((na, nu))
    Qa[:nx, :nx], Sa[:nx] = Q * dt, N * dt
    P = scipy.linalg.solve_discrete_are(Aa, Ba, Qa, R * dt, s=Sa)
    return (G.T @ P @ G).item() * q / dt**2


@pytest.mark.parametrize("preview", [0.0, 0.5, 1.0, 2.0])
def test_preview_lqr_cost_is_the_optimum_of_the_delay_line_riccati_solution(preview):
    """Asserts PreviewLQR.white_road_cost (the closed form J(0) - q (P B_w)^T W(tau) P B_w) equals the optimal cost of
    the independent discrete design with the previewed road rates as a delay-line state, extrapolated to dt -> 0
    from 0.5 ms and 0.25 ms (Richardson, first order), within 2e-4: the continuous law is the optimal one."""
    car, speed = CARS["passenger"], 20.0
    ctrl = PreviewLQR(car, WEIGHTS, preview=preview, speed=speed)
    q = 2 * np.pi**2 * ISO_C.n0**2 * ISO_C.gd_n0 * speed
    coarse, fine = (delay_line_optimum(ctrl, preview / speed, dt, q) for dt in (0.5e-3, 0.25e-3))
    assert 2 * fine - coarse == pytest.approx(ctrl.white_road_cost(ISO_C), rel=2e-4)


def test_preview_lqr_spectral_cost_equals_the_closed_form_and_zero_preview_is_the_lqr():
    """Asserts the expected cost integrated over the preview loop's spectrum equals the time-domain closed form on a
    white road rate (rtol 1e-7) at 0-4 m of preview, falls with the preview, and at zero preview equals LQR's gain and
    LQR.expected_cost (rtol 1e-12) on a band-limited road too."""
    car, speed = CARS["passenger"], 20.0
    costs = []
    for preview in (0.0, 0.25, 1.0, 4.0):
        ctrl = PreviewLQR(car, WEIGHTS, preview=preview, speed=speed)
        costs.append(ctrl.expected_cost(ISO_C, speed))
        assert costs[-1] == pytest.approx(ctrl.white_road_cost(ISO_C), rel=1e-7)
    assert np.all(np.diff(costs) < 0)
    blind, lqr = PreviewLQR(car, WEIGHTS, preview=0.0, speed=speed), LQR(car, WEIGHTS)
    np.testing.assert_array_equal(blind.gain, lqr.gain)
    band = vv.RoadPSD.iso8608("B", n_min=0.011, n_max=2.83)
    assert blind.expected_cost(band, speed) == pytest.approx(lqr.expected_cost(band, speed), rel=1e-12)


@pytest.mark.slow
def test_preview_lqr_in_mujoco_meets_its_expected_cost_and_the_predicted_gain_over_the_lqr(measure):
    """Asserts MuJoCo closed loops on one 500 m period of a class C road at 20 m/s (as the LQR test above): the
    preview controller's time-averaged cost (1 m ahead, 50 ms) is within 2 % of its expected cost, and its ratio to
    the LQR's cost on the same road is within 1 % of the ratio of their expected costs (about 0.80)."""
    car, length, speed, settle = CARS["passenger"], 500.0, 20.0, 5.0
    road = Periodic(ISO_C.sample(length, 0.01, seed=0))
    sim = vv.Simulator(car, road, speed)
    measured = {}
    for name, ctrl in (("lqr", LQR(car, WEIGHTS)), ("preview", PreviewLQR(car, WEIGHTS, preview=1.0, speed=speed,
                                                                           road=road))):
        traj = sim.run(settle + length / speed, controller=ctrl)
        keep = traj.t >= settle - 1e-9
        assert traj.in_contact[keep].all()
        series = {"body_accel": traj.body_accel, "suspension_travel": traj.suspension_travel[:, 0],
                  "tire_deflection": traj.output("tire_force") / car.kt, "force": traj.actuator_force[:, 0]}
        measured[name] = sum(ctrl.term_weights[n] * np.mean(v[keep] ** 2) for n, v in series.items())
    preview = PreviewLQR(car, WEIGHTS, preview=1.0, speed=speed)
    expected = preview.expected_cost(ISO_C, speed)
    measure("preview LQR cost in MuJoCo vs PreviewLQR.expected_cost, rel. error", abs(measured["preview"] / expected
                                                                                      - 1), 0.02)
    predicted = expected / LQR(car, WEIGHTS).expected_cost(ISO_C, speed)
    measure("preview LQR / LQR cost in MuJoCo vs expected ratio, rel. error",
            abs(measured["preview"] / measured["lqr"] / predicted - 1), 0.01, predicted)


@pytest.mark.parametrize("alpha", [1.0, 0.5, 0.0])
def test_hook_velocity_gain_is_the_quarter_car_hook_law(alpha):
    """Asserts Hybrid.velocity_gain of the quarter car is the hook law on (z_s', z_u'): u = -G (alpha z_s' - (1 -
    alpha) z_u'), i.e. K_v = [alpha G, -(1 - alpha) G] (Goncalves & Ahmadian 2003)."""
    gain = 1500.0
    K = Hybrid(alpha, gain, vehicle=CARS["passenger"]).velocity_gain()
    np.testing.assert_allclose(K, [[alpha * gain, -(1 - alpha) * gain]], rtol=1e-15, atol=1e-12)


@pytest.mark.parametrize("car_name", list(CARS))
def test_tuned_hooks_are_local_optima_and_no_better_than_the_lqr(car_name):
    """Asserts the tuned skyhook, groundhook and 50/50 hybrid of each quarter car cost no more on class C at 20 m/s
    (the LQR's cost evaluated with the hook's gain) than the same hook at 0.8x and 1.25x its gain within the searched
    range, and no less than the LQR: no linear state feedback beats the Riccati optimum."""
    car = CARS[car_name]
    lqr = LQR(car, WEIGHTS)

    def cost(hook):
        return lqr.expected_cost(ISO_C, 20.0, gain=np.hstack([np.zeros((1, 2)), hook.velocity_gain()]))

    for alpha in (1.0, 0.5, 0.0):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a groundhook may end at the lowest gain (tested below)
            hook = tuned_hook(car, alpha, ISO_C, 20.0, weights=WEIGHTS)
        best = cost(hook)
        for factor in (0.8, 1.25):
            if 10.0 <= factor * hook.gain[0] <= 1e6:  # within the searched range (its lower end for the groundhook)
                assert best <= cost(Hybrid(alpha, factor * hook.gain, vehicle=car)) * (1 + 1e-9)
        assert best >= lqr.expected_cost(ISO_C, 20.0)


def test_a_tuned_hook_at_the_end_of_its_range_warns_and_no_stable_gain_raises():
    """Asserts the passenger car's groundhook, whose cost falls toward zero gain, warns that it sits at the lowest gain
    searched; and that a groundhook range with no stable gain on the Golden Car (1 kg body: a 1e5-1e6 N s/m
    groundhook lifts it unstably) raises instead of returning an unstable hook."""
    with pytest.warns(RuntimeWarning, match=r"sits at the end 10 N s/m of gain_bounds"):
        tuned_hook(CARS["passenger"], 0.0, ISO_C, 20.0, weights=WEIGHTS)
    with pytest.raises(vv.ParameterError, match=r"no hook gain in gain_bounds = \[100000, 1e\+06\] N s/m"):
        tuned_hook(vv.presets.golden_car(), 0.0, ISO_C, 20.0, gain_bounds=(1e5, 1e6))


@pytest.mark.slow
def test_tuned_skyhook_cost_in_mujoco_matches_its_expected_cost(measure):
    """Asserts the MuJoCo closed loop of the tuned skyhook over one 500 m period of a class C road at 20 m/s (as the
    LQR test above) has a time-averaged cost within 2 % of the cost the twin predicts for its gain."""
    car, length, speed, settle = CARS["passenger"], 500.0, 20.0, 5.0
    lqr = LQR(car, WEIGHTS)
    hook = tuned_hook(car, 1.0, ISO_C, speed, weights=WEIGHTS)
    traj = vv.Simulator(car, Periodic(ISO_C.sample(length, 0.01, seed=0)), speed).run(settle + length / speed,
                                                                                        controller=hook)
    keep = traj.t >= settle - 1e-9
    series = {"body_accel": traj.body_accel, "suspension_travel": traj.suspension_travel[:, 0],
              "tire_deflection": traj.output("tire_force") / car.kt, "force": traj.actuator_force[:, 0]}
    measured = sum(lqr.term_weights[n] * np.mean(v[keep] ** 2) for n, v in series.items())
    expected = lqr.expected_cost(ISO_C, speed, gain=np.hstack([np.zeros((1, 2)), hook.velocity_gain()]))
    measure("tuned skyhook cost in MuJoCo vs its expected cost, rel. error", abs(measured / expected - 1), 0.02)


def test_full_car_lqr_is_stabilizing_with_the_optimal_warp_feedforward():
    """Asserts for the full car: Riccati residual < 1e-9, a stable closed loop, a road feedforward equal to the
    small-discount LQR with the road heights as states (to 1e-4), a lower expected cost than passive on delayed
    tracks, and a MuJoCo run over two bumps whose state decays to rest."""
    car = vv.presets.jazar_full_car()
    lqr = LQR(car)
    assert lqr.gain.shape == (4, 14) and lqr.riccati_residual() < 1e-9
    assert lqr.closed_loop_eigenvalues().real.max() < 0
    # the augmented problem [xi, r], r constant, discounted by alpha -> 0: its r columns are the feedforward
    nx, nc, alpha = lqr.A.shape[0], lqr.nc, 1e-6
    AX = scipy.linalg.block_diag(lqr.A - alpha * np.eye(nx), -alpha * np.eye(nc))
    BX = np.vstack([lqr.B, np.zeros((nc, nc))])
    design = lqr.design  # outputs y = C xi + D_u u + D_r r of the weighted terms
    W = np.diag([lqr.term_weights[n] for n in design.outputs])
    CX = np.hstack([design.C, design.Dr])
    PX = scipy.linalg.solve_continuous_are(AX, BX, CX.T @ W @ CX, lqr.R, s=CX.T @ W @ design.Du)
    KX = np.linalg.solve(lqr.R, BX.T @ PX + (CX.T @ W @ design.Du).T)
    np.testing.assert_allclose(KX[:, nx:], lqr.road_gain, atol=1e-4 * np.abs(lqr.road_gain).max())
    np.testing.assert_allclose(KX[:, :nx], lqr.gain, atol=1e-4 * np.abs(lqr.gain).max())
    for tracks in ("identical", 0.5):
        assert lqr.expected_cost(ISO_C, 20.0, tracks=tracks) < lqr.expected_cost(ISO_C, 20.0, tracks=tracks,
                                                                                  passive=True)
    bumps = (vv.roads.CosineBump(0.02, 1.0, start=1.0), vv.roads.CosineBump(0.01, 1.0, start=2.0))
    traj = vv.Simulator(car, bumps, 10.0).run(4.0, controller=lqr)
    assert np.abs(traj.suspension_travel[-1]).max() < 1e-2 * np.abs(traj.suspension_travel).max()


@pytest.mark.parametrize("vehicle", [vv.presets.jazar_bicycle_car(), vv.presets.jazar_half_car(),
                                     vv.presets.one_eighth_car()], ids=["bicycle", "half", "one_eighth"])
def test_lqr_designs_for_the_other_models_are_stabilizing_and_beat_passive(vehicle):
    """Asserts for the bicycle, half and 1/8 car: Riccati residual < 1e-9, a stable closed loop, no road feedforward
    (two corners or one can be followed rigidly) and a lower expected cost than passive on a band-limited road."""
    lqr = LQR(vehicle)
    assert lqr.riccati_residual() < 1e-9 and lqr.closed_loop_eigenvalues().real.max() < 0
    np.testing.assert_array_equal(lqr.road_gain, 0.0)
    road = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    assert lqr.expected_cost(road, 20.0) < lqr.expected_cost(road, 20.0, passive=True)


# ----------------------------------------------------------------------------------------------------- skyhook
def closed_loop_frf(lm, freqs_hz, c_sky, output):
    """Body acceleration or displacement per unit road from (M, C + c_sky a e_body^T, K), built here.

    The skyhook force -c_sky zs' is made by the suspension actuator, so it acts on the body (+) and, as a reaction,
    on the wheel (-): the column a = [1, -1] of the quarter car (a = [1] for the 1/8 car, whose actuator bears on the
    road).
    """
    nq = lm.M.shape[0]
    e = np.eye(nq)[0]
    a = np.array([1.0, -1.0]) if nq == 2 else np.array([1.0])
    out = []
    for f in freqs_hz:
        w = 2 * np.pi * f
        Z = lm.K - w**2 * lm.M + 1j * w * (lm.C + c_sky * np.outer(a, e))
        z = np.linalg.solve(Z, lm.Kr[:, 0] + 1j * w * lm.Cr[:, 0])[0]
        out.append(-(w**2) * z if output == "body_accel" else z)
    return np.array(out)


@pytest.mark.parametrize("vehicle, freqs_hz", [
    (CARS["passenger"], (1.0, 3.0, 10.0)),
    (vv.presets.one_eighth_car(), (0.8, 2.0)),
], ids=["quarter_car", "one_eighth_car"])
def test_ideal_skyhook_steady_response_matches_closed_loop_frf(vehicle, freqs_hz):
    """Asserts MuJoCo's steady body acceleration (quarter car) or displacement (1/8 car) under u = -c_sky zs' matches
    the closed-loop FRF of (M, C + c_sky a e_body^T, K) within 2 % in magnitude and 2 degrees in phase."""
    c_sky, amplitude, speed, periods = 3000.0, 1e-3, 10.0, 4
    lm = vv.LinearModel(vehicle)
    output = "body_accel" if isinstance(vehicle, vv.QuarterCar) else "body_disp"
    analytic = closed_loop_frf(lm, freqs_hz, c_sky, output)
    for f, H in zip(freqs_hz, analytic):
        traj = vv.Simulator(vehicle, vv.roads.Sine(amplitude, speed / f), speed).run(5.0 + periods / f,
                                                                                     controller=Skyhook(c_sky))
        assert traj.in_contact.all()
        simulated = steady_amplitude(traj.t, traj.output(output), f, periods) / (-1j * amplitude)  # road Y sin(wt)
        assert abs(simulated) == pytest.approx(abs(H), rel=2e-2), f
        assert abs(np.degrees(np.angle(simulated / H))) < 2.0, f


def test_skyhook_from_the_twin_kinematics_matches_the_state_velocities():
    """Asserts a full-car skyhook/groundhook built with vehicle= (velocities mapped from qdot) gives the same forces
    as one reading body_corner_vel and wheel_vel (within 1e-3 of the peak; the spatial tendons are nonlinear in the
    body angles)."""
    car = vv.presets.jazar_full_car()
    pairs = [(Skyhook(2000.0, vehicle=car), Skyhook(2000.0)), (Groundhook(1500.0, vehicle=car), Groundhook(1500.0)),
             (Hybrid(0.3, 1800.0, vehicle=car), Hybrid(0.3, 1800.0))]
    seen = []

    def record(t, state):
        seen.append([np.concatenate([a(t, state), b(t, state)]) for a, b in pairs])
        return pairs[0][0](t, state)

    bumps = (vv.roads.CosineBump(0.03, 1.0, start=1.0), vv.roads.CosineBump(0.02, 1.0, start=1.5))
    vv.Simulator(car, bumps, 10.0).run(2.0, controller=record)
    forces = np.array(seen)  # (nt, pair, 8)
    for k in range(len(pairs)):
        mapped, direct = forces[:, k, :4], forces[:, k, 4:]
        assert np.abs(mapped - direct).max() < 1e-3 * np.abs(direct).max()


# ------------------------------------------------------------------------------------------------- semi-active
SEMI = {
    "sky_on_off": lambda car: Skyhook(2500.0, mode="on_off", vehicle=car, c_min=300.0, c_max=4000.0),
    "sky_continuous": lambda car: Skyhook(2500.0, mode="continuous", vehicle=car, c_min=300.0, c_max=4000.0),
    "ground_continuous": lambda car: Groundhook(2500.0, mode="continuous", vehicle=car, c_min=300.0, c_max=4000.0),
    "hybrid_on_off": lambda car: Hybrid(0.7, 2500.0, mode="on_off", vehicle=car, c_min=300.0, c_max=4000.0),
    "hybrid_continuous": lambda car: Hybrid(0.7, 2500.0, mode="continuous", vehicle=car, c_min=300.0, c_max=4000.0),
    "clipped_optimal": lambda car: ClippedOptimal(LQR(car, WEIGHTS), car, 300.0, 4000.0),
}


@pytest.mark.parametrize("name", list(SEMI))
def test_semi_active_damping_stays_in_range_and_the_damper_only_dissipates(name):
    """Asserts over 4 s of class C road at 20 m/s: c(t) in [c_min, c_max] (on-off: only the two bounds, both used;
    continuous and clipped optimal: c_max and interior values used), and the total damper force -cs v_r + u applied
    by MuJoCo equals -c v_r (1e-9) and is dissipative, F v_r <= 0."""
    car = CARS["passenger"]
    controller = SEMI[name](car)
    log = []

    def record(t, state):
        log.append((controller.damping(t, state)[0], state.travel_rate[0]))
        return controller(t, state)

    traj = vv.Simulator(car, ISO_C.sample(100.0, 0.01, seed=3), 20.0).run(4.0, controller=record)
    c, v_r = np.array(log).T
    assert c.min() >= 300.0 and c.max() <= 4000.0
    assert (c == 4000.0).any()  # the clip is exercised
    if name.endswith("on_off"):
        assert (c == 300.0).any() and set(np.unique(c)) == {300.0, 4000.0}
    else:
        assert ((c > 300.0) & (c < 4000.0)).any()
    force = -car.cs * v_r + traj.actuator_force[:, 0]
    np.testing.assert_allclose(force, -c * v_r, atol=1e-9 * np.abs(force).max())
    assert (force * v_r).max() <= 0.0


def test_clipped_optimal_gives_the_lqr_force_where_a_damper_can_and_the_nearest_damper_force_elsewhere():
    """Asserts over 4 s of class C road at 20 m/s, at every step: the suspension force applied by MuJoCo,
    -cs v_r + u, is the force of the damper range [300, 4000] N s/m closest to the LQR's wanted force
    f* = u_LQR - cs v_r (a brute-force search over 4001 coefficients, to 1e-9 of the force scale); it equals f*
    wherever f* is dissipative and inside the range, which happens at a share of the steps and not at all of them;
    and the clipped-optimal car lies between the passive car and the LQR in the LQR's own cost (Tseng & Hrovat 2015:
    semi-active between passive and active), over 20 s."""
    car = CARS["passenger"]
    lqr = LQR(car, WEIGHTS)
    controller = ClippedOptimal(lqr, car, 300.0, 4000.0)
    log = []

    def record(t, state):
        log.append((lqr(t, state)[0] - car.cs * state.travel_rate[0], state.travel_rate[0]))
        return controller(t, state)

    road = ISO_C.sample(500.0, 0.01, seed=3)
    traj = vv.Simulator(car, road, 20.0).run(4.0, controller=record)
    wanted, v_r = np.array(log).T
    force = -car.cs * v_r + traj.actuator_force[:, 0]
    grid = -np.linspace(300.0, 4000.0, 4001)[None, :] * v_r[:, None]
    nearest = np.abs(grid - wanted[:, None]).min(axis=1)
    scale = np.abs(wanted).max()
    assert (np.abs(force - wanted) <= nearest + 1e-9 * scale).all()
    followed = np.abs(force - wanted) <= 1e-9 * scale
    assert 0.05 < followed.mean() < 0.95
    costs = {}
    for name, ctrl in (("passive", None), ("clipped", controller), ("lqr", lqr)):
        run = vv.Simulator(car, road, 20.0).run(20.0, controller=ctrl)
        costs[name] = sum(np.mean(run.output(out) ** 2) * w for out, w in (
            ("body_accel", 1.0), ("suspension_travel", 1e4))) + 1e5 * np.mean(
            ((run.tire_force[:, 0] - run.static_tire_force[0]) / car.kt) ** 2) + 1e-8 * np.mean(
            run.actuator_force[:, 0] ** 2)
    assert costs["lqr"] < costs["clipped"] < costs["passive"]


def test_performance_envelope_lq_points_hold_the_passive_travel_and_beat_it_in_their_own_cost():
    """Asserts on the passenger quarter car, class C at 20 m/s over the ISO band: the passive curve at the car's own
    cs is LinearModel.rms (1e-9; the twin's RMS, another path than the LQR's); every LQ and preview-LQ point has the
    passive travel (1e-8) and, in its own cost a^2 + w_t d^2 + w_u F^2 (d the tire deflection), is no worse than
    the passive car of that travel (which is a linear feedback too), and the preview point no worse than the LQ
    point of the same weights (the LQ controller is a feasible preview controller); the LQ curve trades comfort for
    road holding monotonically."""
    car = CARS["passenger"]
    road = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    curves = performance_envelope(car, road, 20.0, weights=WEIGHTS, preview=1.0, points=5, damping=(0.5, 2.0))
    passive = curves["passive"]
    twin = vv.LinearModel(car).rms(road, 20.0, outputs=["body_accel", "suspension_travel", "tire_force"])
    static = vv.LinearModel(car).static_loads()["tire"]
    middle = int(np.argmin(np.abs(passive.parameter - car.cs)))
    assert passive.parameter[middle] == pytest.approx(car.cs, rel=1e-12)
    assert passive.accel_rms[middle] == pytest.approx(twin["body_accel"], rel=1e-9)
    assert passive.travel_rms[middle] == pytest.approx(twin["suspension_travel"], rel=1e-9)
    assert passive.tire_load[middle] == pytest.approx(twin["tire_force"] / static, rel=1e-9)

    def cost(curve, w_t):
        d = curve.tire_load * static / car.kt
        return curve.accel_rms**2 + w_t * d**2 + WEIGHTS["force"] * curve.force_rms**2

    lq, preview = curves["lq"], curves["preview_lq"]
    for curve in (lq, preview):
        assert np.isfinite(curve.accel_rms).all()
        np.testing.assert_allclose(curve.travel_rms, twin["suspension_travel"], rtol=1e-8)
    w_t = lq.parameter
    d_passive = twin["tire_force"] / car.kt
    assert (cost(lq, w_t) <= twin["body_accel"]**2 + w_t * d_passive**2).all()
    assert (cost(preview, w_t) <= cost(lq, w_t) * (1 + 1e-9)).all()
    assert (np.diff(lq.accel_rms) > 0).all() and (np.diff(lq.tire_load) < 0).all()


@pytest.mark.parametrize("mode", ["on_off", "continuous"])
def test_semi_active_with_fixed_damping_reproduces_the_passive_car_with_that_damper(mode):
    """Asserts c_min = c_max = c0 drives MuJoCo like the passive car with cs = c0 (within 1 % of the peak over a
    bump: the actuator is explicit, the tendon damper implicit, an O(dt (c0 - cs)/mu) difference)."""
    car, c0 = CARS["passenger"], 2500.0
    bump = vv.roads.CosineBump(0.03, 1.0, start=1.0)
    reference = vv.Simulator(dataclasses.replace(car, cs=c0), bump, 10.0).run(2.0)
    controller = Skyhook(1000.0, mode=mode, vehicle=car, c_min=c0, c_max=c0)
    traj = vv.Simulator(car, bump, 10.0).run(2.0, controller=controller)
    for name in ("body_accel", "suspension_travel", "tire_force"):
        a, b = traj.output(name), reference.output(name)
        assert np.abs(a - b).max() < 1e-2 * np.abs(b).max(), name


# ----------------------------------------------------------------------------------------------- conventions
class FakeState:
    q = np.array([0.01, 0.002])
    qdot = np.array([0.1, -0.3])
    road = np.array([0.001])
    road_rate = np.array([0.02])
    travel_rate = np.array([0.4])
    wheel_vel = np.array([-0.3])
    body_corner_vel = np.array([0.1])


def test_ideal_hook_forces_follow_the_sign_convention():
    """Asserts u = -c_sky v_b, u = +c_gnd v_w and the hybrid blend, with u > 0 extending the suspension."""
    s = FakeState()
    assert Skyhook(2000.0)(0.0, s)[0] == pytest.approx(-2000.0 * 0.1)
    assert Groundhook(1500.0)(0.0, s)[0] == pytest.approx(1500.0 * -0.3)
    assert Hybrid(0.25, 1000.0)(0.0, s)[0] == pytest.approx(-1000.0 * (0.25 * 0.1 - 0.75 * -0.3))
    np.testing.assert_array_equal(Passive()(0.0, s), [0.0])


def test_on_off_skyhook_switches_on_the_sign_of_vb_times_vr():
    """Asserts Karnopp's rule c = c_max iff v_b (v_b - v_w) > 0 (groundhook: -v_w (v_b - v_w) > 0), and the clipped
    continuous law."""
    car = CARS["passenger"]
    on_off = Skyhook(2000.0, mode="on_off", vehicle=car, c_min=100.0, c_max=5000.0)
    continuous = Skyhook(2000.0, mode="continuous", vehicle=car, c_min=100.0, c_max=5000.0)
    for vs, vu in [(0.1, -0.3), (0.1, 0.3), (-0.1, 0.3), (-0.1, -0.3), (0.5, 0.49)]:
        s = FakeState()
        s.qdot = np.array([vs, vu])
        expected = 5000.0 if vs * (vs - vu) > 0 else 100.0
        assert on_off.damping(0.0, s)[0] == expected
        c = continuous.damping(0.0, s)[0]
        assert c == pytest.approx(np.clip(2000.0 * vs / (vs - vu), 100.0, 5000.0) if vs * (vs - vu) > 0 else 100.0)
        assert on_off(0.0, s)[0] == pytest.approx(-(expected - car.cs) * (vs - vu))
        ground = Groundhook(2000.0, mode="on_off", vehicle=car, c_min=100.0, c_max=5000.0)
        assert ground.damping(0.0, s)[0] == (5000.0 if -vu * (vs - vu) > 0 else 100.0)


def test_controller_calls_take_microseconds():
    """Asserts a quarter-car call (LQR, semi-active skyhook) costs < 50 us on a prepared state (a few us measured;
    the bound is loose against machine load)."""
    car = CARS["passenger"]
    s = FakeState()
    for controller in (LQR(car, WEIGHTS), Hybrid(0.5, 2000.0, mode="continuous", vehicle=car, c_min=300.0,
                                                 c_max=4000.0), Skyhook(2000.0)):
        per_call = min(timeit.repeat(lambda c=controller: c(0.0, s), number=2000, repeat=5)) / 2000
        assert per_call < 50e-6, (controller, per_call)


@pytest.mark.parametrize("make, match", [
    (lambda car: Skyhook(-1.0), r"c_sky must be a finite number >= 0 N s/m"),
    (lambda car: Groundhook(float("nan")), r"c_gnd must be a finite number"),
    (lambda car: Hybrid(1.5, 1000.0), r"alpha must be a finite number in \[0.0, 1.0\]"),
    (lambda car: Hybrid(-0.1, 1000.0), r"alpha must be a finite number in \[0.0, 1.0\]"),
    (lambda car: Skyhook(1000.0, mode="sometimes"), r"mode must be one of \['active', 'continuous', 'on_off'\]"),
    (lambda car: Skyhook(1000.0, mode="on_off", vehicle=car, c_min=5000.0, c_max=1000.0), r"c_max must be >= c_min"),
    (lambda car: Skyhook(1000.0, mode="on_off", vehicle=car, c_min=-1.0, c_max=1000.0), r"c_min must be a finite"),
    (lambda car: Skyhook(1000.0, mode="on_off", c_min=100.0, c_max=1000.0), r"vehicle must be given"),
    (lambda car: Skyhook(1000.0, mode="continuous", vehicle=car), r"c_min and c_max .* must be given"),
    (lambda car: Skyhook(1000.0, c_min=100.0, c_max=1000.0), r"c_min and c_max apply to the semi-active modes"),
    (lambda car: Skyhook([1.0, 2.0], vehicle=car), r"c_sky must be a scalar or have one value per corner \(1\)"),
    (lambda car: LQR(car, {"body_accel": -1.0}), r"weights\['body_accel'\] must be a finite number >= 0"),
    (lambda car: LQR(car, {"body_acceleration": 1.0}), r"weights key must be one of"),
    (lambda car: LQR(vv.presets.jazar_full_car(), {"body_accel": 1.0, "force": 0.0}),
     r"R = D\^T W D \+ W_u is singular"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(ISO_C, -1.0), r"speed must be a finite number > 0 m/s"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(vv.RoadPSD.iso8608("C", n_max=2.0), 20.0, method="lyapunov"),
     r"method 'lyapunov' needs"),
    (lambda car: LQR(vv.presets.one_eighth_car()).expected_cost(ISO_C, 20.0),
     r"variance of body_accel is unbounded"),
    (lambda car: Skyhook(1000.0).damping(0.0, FakeState()), r"damping\(\) is defined for the semi-active modes"),
    (lambda car: PreviewLQR(vv.presets.jazar_bicycle_car(), preview=1.0, speed=20.0), r"one-corner car"),
    (lambda car: PreviewLQR(dataclasses.replace(car, ct=100.0), {"body_accel": 1.0, "tire_force": 1e-6}, preview=1.0,
                            speed=20.0), r"not the tire force of a damped tire"),
    (lambda car: PreviewLQR(vv.presets.one_eighth_car(), preview=1.0, speed=20.0), r"1/8 car's body acceleration"),
    (lambda car: PreviewLQR(car, preview=-1.0, speed=20.0), r"preview must be a finite number >= 0 m"),
    (lambda car: PreviewLQR(car, preview=1.0, speed=0.0), r"speed must be a finite number > 0 m/s"),
    (lambda car: PreviewLQR(car, preview=1.0, speed=20.0, points=1), r"points must be an int >= 2"),
    (lambda car: PreviewLQR(car, preview=1.0, speed=20.0).expected_cost(ISO_C, 10.0), r"the design speed 20 m/s"),
    (lambda car: PreviewLQR(car, preview=1.0, speed=20.0)(0.0, FakeState()), r"built without a road"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(ISO_C, 20.0, gain=np.zeros((1, 3))), r"gain must have shape \(1, 4\)"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(ISO_C, 20.0, gain="skyhook"), r"gain must be a 2-D array"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(ISO_C, 20.0, gain=[[np.nan, 0, 0, 0]]), r"gain\[0, 0\] must be"),
    (lambda car: LQR(car, WEIGHTS).expected_cost(ISO_C, 20.0, gain=np.zeros((1, 4)), passive=True),
     r"either passive=True or a gain"),
    (lambda car: Skyhook(1000.0).velocity_gain(), r"velocity_gain\(\) needs the active mode and a vehicle"),
    (lambda car: tuned_hook(car, 1.0, ISO_C, 20.0, gain_bounds=(10.0, 1.0)), r"gain_bounds bounds must be increasing"),
    (lambda car: tuned_hook(car, 1.0, ISO_C, 20.0, gain_bounds=5), r"gain_bounds must be a \(low, high\) pair"),
    (lambda car: tuned_hook(car, 1.0, "C", 20.0), r"road must be a vv_mujoco.RoadPSD"),
    (lambda car: tuned_hook(car, 1.0, ISO_C, -20.0), r"speed must be a finite number > 0 m/s"),
    (lambda car: tuned_hook(vv.presets.one_eighth_car(), 1.0, ISO_C, 20.0), r"a vehicle with wheels"),
])
def test_bad_controller_inputs_raise_parameter_error(make, match):
    """Asserts invalid gains, alpha, modes, damping ranges, weights and roads raise ParameterError naming them."""
    with pytest.raises(vv.ParameterError, match=match):
        make(CARS["passenger"])
