"""The analytic twin against closed forms: quarter-car transfer functions, natural frequencies, statics, invariant
points, the 1/8 car's one-DOF formulas, and the two RMS paths against each other and against quadrature."""

import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import quad

import vv_mujoco as vv
from vv_mujoco.params import GRAVITY


def _quarter_car_tf(qc, freqs_hz):
    """Closed-form quarter-car transfer functions from road displacement: the Laplace transform of Jazar & Marzbani
    (2024), eqs. 3.15-3.16 with u_a = 0, plus a tire damper ct in parallel with kt."""
    s = 2j * np.pi * np.asarray(freqs_hz)
    ms, mu, ks, cs, kt, ct = qc.ms, qc.mu, qc.ks, qc.cs, qc.kt, qc.ct
    body = ms * s**2 + cs * s + ks
    wheel = mu * s**2 + (cs + ct) * s + ks + kt
    det = body * wheel - (cs * s + ks) ** 2
    zu = (kt + ct * s) * body / det
    zs = (cs * s + ks) * zu / body
    return {"body_accel": s**2 * zs, "suspension_travel": zs - zu, "tire_deflection": 1 - zu,
            "tire_force": (kt + ct * s) * (1 - zu), "body_disp": zs, "wheel_disp": zu}


def test_quarter_car_frf_matches_closed_form(quarter_car):
    """Asserts that every quarter-car FRF equals the closed-form transfer function to 1e-10."""
    f = np.geomspace(0.1, 50, 200)
    lm = vv.LinearModel(quarter_car)
    for name, expected in _quarter_car_tf(quarter_car, f).items():
        np.testing.assert_allclose(lm.frf(f, name), expected, rtol=1e-10, atol=1e-14)


def test_quarter_car_natural_frequencies_solve_the_characteristic_quartic(quarter_car):
    """Asserts that the undamped frequencies are the roots of w^4 - ((1+e) ws^2 + wu^2) w^2 + ws^2 wu^2 = 0."""
    q = quarter_car
    e, ws2, wu2 = q.ms / q.mu, q.ks / q.ms, q.kt / q.mu
    roots = np.sort(np.sqrt(np.roots([1, -((1 + e) * ws2 + wu2), ws2 * wu2]).real)) / (2 * np.pi)
    np.testing.assert_allclose(vv.LinearModel(q).natural_frequencies(), roots, rtol=1e-12)


def test_quarter_car_statics_match_weights_over_stiffness(quarter_car):
    """Asserts static suspension deflection ms g/ks and tire deflection (ms+mu) g/kt, and the tire load."""
    q = quarter_car
    lm = vv.LinearModel(q)
    zs, zu = lm.static_state()
    assert zs - zu == pytest.approx(-q.ms * GRAVITY / q.ks, rel=1e-12)
    assert zu == pytest.approx(-(q.ms + q.mu) * GRAVITY / q.kt, rel=1e-12)
    assert lm.static_loads()["tire"] == pytest.approx((q.ms + q.mu) * GRAVITY, rel=1e-12)


@pytest.mark.parametrize("cs", [300.0, 1500.0, 6000.0])
def test_invariant_points_do_not_depend_on_damping(cs):
    """Asserts the Hedrick-Butsuen invariants: |a_s/z_r| = kt/ms at sqrt(kt/mu), |travel/z_r| = (ms+mu)/ms at
    sqrt(kt/(ms+mu)), for any suspension damping."""
    q = vv.QuarterCar(ms=300, mu=60, ks=16e3, cs=cs, kt=190e3)
    lm = vv.LinearModel(q)
    f1 = np.sqrt(q.kt / q.mu) / (2 * np.pi)
    f2 = np.sqrt(q.kt / (q.ms + q.mu)) / (2 * np.pi)
    assert abs(lm.frf([f1], "body_accel")[0]) == pytest.approx(q.kt / q.ms, rel=1e-10)
    assert abs(lm.frf([f2], "suspension_travel")[0]) == pytest.approx((q.ms + q.mu) / q.ms, rel=1e-10)


def test_one_eighth_car_matches_one_dof_closed_forms(one_eighth_car):
    """Asserts the 1/8 car's eigenvalues are -zeta wn +- i wd and its FRFs the base transmissibilities."""
    c = one_eighth_car
    wn, zeta = np.sqrt(c.k / c.m), c.c / (2 * np.sqrt(c.k * c.m))
    lm = vv.LinearModel(c)
    expected = -zeta * wn + np.array([-1j, 1j]) * wn * np.sqrt(1 - zeta**2)
    np.testing.assert_allclose(lm.eigenvalues(), expected, rtol=1e-12)
    r = np.linspace(0.1, 5, 50)
    f = r * wn / (2 * np.pi)
    np.testing.assert_allclose(lm.frf(f, "body_disp"), vv.transmissibility(r, zeta, "base"), rtol=1e-10)
    np.testing.assert_allclose(lm.frf(f, "suspension_travel"), vv.transmissibility(r, zeta, "base_relative"),
                               rtol=1e-10)


def test_lyapunov_and_spectral_rms_agree(quarter_car):
    """Asserts that the Lyapunov path (white road velocity) and spectral integration give the same RMS."""
    lm = vv.LinearModel(quarter_car)
    road = vv.RoadPSD.iso8608("C")
    outputs = ["body_accel", "suspension_travel", "tire_deflection"] + ([] if quarter_car.ct else ["tire_force"])
    lyap = lm.rms(road, 20.0, method="lyapunov", outputs=outputs)
    spec = lm.rms(road, 20.0, method="spectral", outputs=outputs)
    for name in outputs:
        assert spec[name] == pytest.approx(lyap[name], rel=1e-6)


def test_band_limited_rms_matches_quadrature_of_the_closed_form():
    """Asserts RMS over a band-limited ISO road equals adaptive quadrature of |H|^2 G(f) of the closed forms."""
    q = vv.presets.passenger_quarter_car()
    road = vv.RoadPSD(256e-6, n_min=0.011, n_max=2.83)
    v = 20.0
    got = vv.LinearModel(q).rms(road, v)
    for name in ("body_accel", "suspension_travel", "tire_force"):
        density = lambda f: abs(_quarter_car_tf(q, [f])[name][0]) ** 2 * road.gd_n0 * (f / v / 0.1) ** -2 / v
        variance, _ = quad(density, 0.011 * v, 2.83 * v, limit=500, points=[1.1, 11.0])
        assert got[name] == pytest.approx(np.sqrt(variance), rel=1e-5)


def test_unbounded_acceleration_variance_is_refused():
    """Asserts that the 1/8 car's acceleration RMS on a road without band limits raises (it diverges)."""
    lm = vv.LinearModel(vv.presets.one_eighth_car())
    with pytest.raises(vv.ParameterError, match="unbounded"):
        lm.rms(vv.RoadPSD.iso8608("C"), 20.0)


def test_one_eighth_car_band_limited_rms_matches_quadrature_of_the_one_dof_closed_forms(one_eighth_car):
    """Asserts the 1/8 car's body acceleration and travel RMS on a band-limited ISO road equal adaptive quadrature of
    the one-DOF base-excitation closed forms against G(f) = Gd(f/v) / v, to 1e-5: absolute acceleration
    -w^2 (k + i c w) / D and relative motion m w^2 / D per unit road, D = k - m w^2 + i c w (the book's
    transmissibilities X/Y and Z/Y times the road)."""
    c = one_eighth_car
    road = vv.RoadPSD(256e-6, n_min=0.011, n_max=2.83)
    v = 20.0
    got = vv.LinearModel(c).rms(road, v, outputs=["body_accel", "suspension_travel"])

    def closed(f):
        w = 2 * np.pi * f
        d = c.k - c.m * w**2 + 1j * c.c * w
        return {"body_accel": -(w**2) * (c.k + 1j * c.c * w) / d, "suspension_travel": c.m * w**2 / d}

    fn = np.sqrt(c.k / c.m) / (2 * np.pi)
    for name in ("body_accel", "suspension_travel"):
        density = lambda f: abs(closed(f)[name]) ** 2 * road.gd_n0 * (f / v / 0.1) ** -2 / v
        variance, _ = quad(density, 0.011 * v, 2.83 * v, limit=500, points=[fn])
        assert got[name] == pytest.approx(np.sqrt(variance), rel=1e-5), name


def test_delayed_two_axle_rms_matches_quadrature_of_the_delayed_corner_frfs():
    """Asserts the bicycle car's RMS on a band-limited road, the rear wheel seeing the front road tau = (a1 + a2)/v
    later, equals adaptive quadrature of |H_front + H_rear exp(-i 2 pi f tau)|^2 G(f) built here from the one-corner
    FRFs, to 1e-5 (this checks the delay and the cross-spectrum of the random-response integral)."""
    car = vv.presets.jazar_bicycle_car()
    lm = vv.LinearModel(car)
    road = vv.RoadPSD(256e-6, n_min=0.011, n_max=2.83)
    v = 20.0
    tau = (car.a1 + car.a2) / v
    outputs = ["body_accel", "pitch_accel", "suspension_travel_rear", "tire_force_front"]
    got = lm.rms(road, v, outputs=outputs)
    modes = list(lm.natural_frequencies())
    for name in outputs:
        def density(f):
            delay = np.exp(-2j * np.pi * f * tau)
            h = lm.frf([f], name, corner="front")[0] + lm.frf([f], name, corner="rear")[0] * delay
            return abs(h) ** 2 * road.gd_n0 * (f / v / 0.1) ** -2 / v

        variance, _ = quad(density, 0.011 * v, 2.83 * v, limit=1000, points=modes)
        assert got[name] == pytest.approx(np.sqrt(variance), rel=1e-5), name


def test_state_space_reproduces_the_frf(quarter_car):
    """Asserts that C (sI - A)^-1 B + D of state_space() equals frf() for the road inputs."""
    lm = vv.LinearModel(quarter_car)
    ss = lm.state_space()
    f = np.array([0.7, 3.0, 12.0])
    for k, fk in enumerate(f):
        s = 2j * np.pi * fk
        G = ss.C @ np.linalg.solve(s * np.eye(ss.A.shape[0]) - ss.A, ss.B) + ss.D
        road = G[:, ss.inputs.index("road")] + (s * G[:, ss.inputs.index("road_rate")] if quarter_car.ct else 0)
        for i, name in enumerate(ss.outputs):
            assert road[i] == pytest.approx(lm.frf([fk], name)[0], rel=1e-9, abs=1e-12)


def test_modes_are_named_by_their_dominant_motion(quarter_car):
    """Asserts the quarter car has a body-bounce mode dominated by the body and a wheel-hop mode by the wheel."""
    modes = vv.LinearModel(quarter_car).modes()
    assert [m.name for m in modes] == ["body bounce", "wheel hop"]
    assert modes[0].energy["heave"] > 0.9 and modes[1].energy["wheel"] > 0.9


def test_analytic_modules_never_import_mujoco():
    """Asserts that importing the package and using the twin loads no MuJoCo module."""
    code = ("import sys, vv_mujoco as vv; vv.LinearModel(vv.presets.passenger_quarter_car()).modes(); "
            "import vv_mujoco.reference, vv_mujoco.response, vv_mujoco.plots, vv_mujoco.roads.input; "
            "import vv_mujoco.variants; "
            "assert not any(m.startswith('mujoco') for m in sys.modules), "
            "sorted(m for m in sys.modules if m.startswith('mujoco'))")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_two_track_rms_with_partial_coherence_converges_at_low_frequency():
    """Asserts the partially coherent (rho = 0.5) full-car RMS on class C equals the band-limited integral as the
    lower band edge goes to zero (the low-frequency tail converges and is not flagged as unbounded)."""
    lm = vv.LinearModel(vv.presets.jazar_full_car())
    full = lm.rms(vv.RoadPSD.iso8608("C"), 20.0, tracks=0.5)["suspension_travel_fl"]
    narrow = lm.rms(vv.RoadPSD(vv.RoadPSD.iso8608("C").gd_n0, n_min=1e-4, n_max=10.0), 20.0,
                    tracks=0.5)["suspension_travel_fl"]
    assert full == pytest.approx(narrow, rel=1e-3)
