"""Tire-road separation (Jazar & Marzbani 2024, ch. 14): the analytic limit, the simulated onset, repeated
separation under a harmonic road vs solve_ivp, and the tire-force identity that holds for any suspension."""

import mujoco
import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.elements import BumpStops, Damper
from vv_mujoco.reference import reference_response
from vv_mujoco.separation import separation_onset

CAR = vv.presets.passenger_quarter_car()


def test_separation_limit_is_the_static_load_over_the_tire_deflection_frf():
    """Asserts Y_sep(f) = (ms + mu) g / (kt |H_td|) with H_td from the closed-form quarter-car transfer function
    (Jazar & Marzbani 2024, eqs. 3.15-3.16 transformed; the wheel separates once the dynamic tire force reaches the
    static load, ch. 14.2.2), to 1e-12."""
    f = np.geomspace(0.5, 30.0, 40)
    ms, mu, ks, cs, kt = CAR.ms, CAR.mu, CAR.ks, CAR.cs, CAR.kt
    s = 2j * np.pi * f
    delta = ms * mu * s**4 + cs * (ms + mu) * s**3 + (ks * (ms + mu) + kt * ms) * s**2 + cs * kt * s + ks * kt
    h_td = -(s**2 * (ms * mu * s**2 + cs * (ms + mu) * s + ks * (ms + mu))) / delta
    expected = (ms + mu) * vv.params.GRAVITY / (kt * np.abs(h_td))
    np.testing.assert_allclose(vv.LinearModel(CAR).separation_limit(f), expected, rtol=1e-12)


@pytest.mark.slow
def test_simulated_onset_matches_the_analytic_limit(measure):
    """Asserts the smallest amplitude whose steady harmonic response lifts the wheel (0.5 % amplitude grid) lies
    within 2 % of Y_sep(f) at 10 frequencies from 1 to 25 Hz."""
    result = separation_onset(CAR, np.geomspace(1.0, 25.0, 10))
    measure("simulated onset / Y_sep(f), 1-25 Hz: |ratio - 1|", np.abs(result["ratio"] - 1.0).max(), 2e-2,
            result["ratio"])


@pytest.mark.parametrize("ratio", [1.3, 2.0])
def test_repeated_harmonic_separation_matches_the_reference(ratio, measure):
    """Asserts, at wheel hop and 1.3 and 2 times the separation limit, the airborne time and peak lift over the
    last second within 2 % of solve_ivp (contact loss and landing as events)."""
    f = np.sqrt(CAR.kt / CAR.mu) / (2 * np.pi)
    road = vv.roads.Sine(float(ratio * vv.LinearModel(CAR).separation_limit([f])[0]), 20.0 / f)
    trajectory = vv.Simulator(CAR, road, 20.0).run(3.0)
    reference = reference_response(CAR, road, 20.0, trajectory.t)
    window = trajectory.t >= 2.0
    air = (~trajectory.in_contact[window, 0]).sum() * (trajectory.t[1] - trajectory.t[0])
    events = np.array([t for t, _, _ in reference.contact_events])
    kinds = [k for _, _, k in reference.contact_events]
    ref_air = sum(min(max(b, 2.0), 3.0) - min(max(a, 2.0), 3.0) for a, b, k in zip(events, list(events[1:]) + [3.0],
                                                                                       kinds) if k == "lift-off")
    deflection = trajectory.static_tire_force[0] / CAR.kt
    lift = (trajectory.wheel_disp[window, 0] - trajectory.road[window, 0]).max() - deflection
    ref_lift = (reference.output("wheel_disp") - reference.road[:, 0])[window].max() - deflection
    assert ref_air > 0.1
    measure("harmonic road at wheel hop: airborne time, rel. error", abs(air / ref_air - 1.0), 2e-2, ratio)
    measure("harmonic road at wheel hop: peak lift, rel. error", abs(lift / ref_lift - 1.0), 2e-2, ratio)


def test_tire_force_identity_holds_for_any_suspension():
    """Asserts, with stops, an asymmetric digressive damper, a random active force and a bump that throws the
    wheel, F_tire = ms (zs'' + g) + mu (zu'' + g) at every step to 1e-6 of the static load, and that contact is
    lost exactly when ms zs'' + mu zu'' < -(ms + mu) g (accelerations of each step from the recorded positions).

    Run with MuJoCo's Euler integrator. With implicitfast the step's sum misses the identity by up to 0.55 % of the
    tire force (117 N at 21 kN here): MuJoCo 4.0.1 keeps only the diagonal of the implicit damping derivative of a
    tendon that spans two kinematic trees (body and wheel; ``D_rownnz`` is 1 per row), so the damper's implicit
    update is not internal."""
    car = vv.QuarterCar(375.0, 45.0, 20e3, 1.5e3, 200e3, stops=BumpStops(0.04, 0.04, 150e3),
                        damper=Damper(rebound_share=0.7, knee=0.2, knee_ratio=0.4))
    rng = np.random.default_rng(0)
    pushes = rng.uniform(-800.0, 800.0, 10000)
    sim = vv.Simulator(car, vv.roads.CosineBump(0.1, 0.5, start=2.0), 15.0)
    sim.plant.model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    trajectory = sim.run(1.0, controller=lambda t, state: pushes[round(t / sim.timestep)])
    dt, g = sim.timestep, vv.params.GRAVITY
    accel = lambda x: (x[2:] - 2 * x[1:-1] + x[:-2]) / dt**2  # noqa: E731 - step k's acceleration
    total = car.ms * (accel(trajectory.body_disp) + g) + car.mu * (accel(trajectory.wheel_disp[:, 0]) + g)
    load = trajectory.static_tire_force[0]
    np.testing.assert_allclose(trajectory.tire_force[1:-1, 0], total, atol=1e-6 * load)
    assert (~trajectory.in_contact).any()
    clear = np.abs(total) > 1e-6 * load
    np.testing.assert_array_equal(trajectory.in_contact[1:-1, 0][clear], total[clear] > 0)


@pytest.mark.parametrize("name", ["bicycle", "half", "full"])
def test_which_wheel_lifts_and_when_matches_the_reference(name, measure):
    """Asserts a 10 cm x 0.5 m bump at 15 m/s under the left (or only) track: the same sequence of lift-offs and
    landings per wheel as solve_ivp, each within 0.5 ms, and each wheel's airborne time within 2 %."""
    car = {"bicycle": vv.presets.jazar_bicycle_car(), "half": vv.presets.jazar_half_car(),
           "full": vv.presets.jazar_full_car()}[name]
    bump = vv.roads.CosineBump(0.1, 0.5, start=2.0)
    road = bump if name == "bicycle" else (bump, lambda x: 0.0 * np.asarray(x))
    trajectory = vv.Simulator(car, road, 15.0).run(1.5)
    reference = reference_response(car, road, 15.0, trajectory.t)
    simulated, expected = trajectory.contact_events, reference.contact_events
    assert len(expected) >= 4
    assert [e[1:] for e in simulated] == [e[1:] for e in expected]
    for (t_sim, corner, kind), (t_ref, _, _) in zip(simulated, expected):
        measure("family: lift-off and landing times vs solve_ivp [s]", abs(t_sim - t_ref), 5e-4, (corner, kind))
    for corner in trajectory.corners:
        times = [t for t, c, _ in expected if c == corner]
        ref_air = sum(b - a for a, b in zip(times[::2], times[1::2]))
        if ref_air:
            column = trajectory.corners.index(corner)
            air = (~trajectory.in_contact[:, column]).sum() * (trajectory.t[1] - trajectory.t[0])
            measure("family: airborne time per wheel, rel. error", abs(air / ref_air - 1.0), 2e-2, corner)


def test_separation_and_hysteresis_commands_write_their_plots(tmp_path, capsys):
    """Asserts `vv-mujoco separation` prints the analytic limit per frequency and writes the map, and
    `vv-mujoco hysteresis` prints pi c omega A^2 for a symmetric linear damper (eq. 4.13) and writes the loops."""
    from vv_mujoco.cli import main

    assert main(["separation", "--nf", "3", "--nr", "5", "--plot", str(tmp_path / "sep.png")]) == 0
    limit = vv.LinearModel(CAR).separation_limit(np.geomspace(1.0, 25.0, 3))
    out = capsys.readouterr().out
    for value in limit:
        assert f"{1e3 * value:11.3f}" in out
    assert (tmp_path / "sep.png").stat().st_size > 10_000
    assert main(["hysteresis", "--rebound-share", "0.5", "--freqs", "2", "--plot", str(tmp_path / "h.png")]) == 0
    energy = np.pi * 1500.0 * 2 * np.pi * 2.0 * 0.03**2
    assert f"{energy:10.4g} J/cycle" in capsys.readouterr().out
    assert (tmp_path / "h.png").stat().st_size > 10_000
