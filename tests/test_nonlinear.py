"""Nonlinear suspension elements in MuJoCo against the independent solve_ivp reference (acceptance bars of the
nonlinearity/separation issue: 1 % RMS error and 2 % peak error on representative inputs)."""

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco import validate
from vv_mujoco.elements import BumpStops, Damper, MRDamper, SemiActiveDamper

BASE = dict(ms=375.0, mu=45.0, ks=20e3, cs=1.5e3, kt=200e3)
ELEMENTS = {
    "linear_stops": dict(stops=BumpStops(compression=0.04, rebound=0.04, k=200e3)),
    "progressive_stops": dict(stops=BumpStops(compression=0.04, rebound=0.05, k=100e3, k_rebound=150e3, k3=2e7)),
    "progressive_spring": dict(ks3=2e6),
    "asymmetric_damper": dict(damper=Damper(rebound_share=0.7)),
    "digressive_damper": dict(damper=Damper(rebound_share=0.7, knee=0.15, knee_ratio=0.35)),
    "quadratic_damper": dict(cs=800.0, damper=Damper(quadratic=2500.0)),
    "eh_semi_active": dict(cs=600.0, semi_active=SemiActiveDamper(gamma=1500.0, i_max=2.0)),
    "friction_damper": dict(damper=Damper(friction=150.0)),
    "eh_with_friction": dict(cs=600.0, damper=Damper(friction=100.0), semi_active=SemiActiveDamper(1500.0, 2.0)),
    "mr_semi_active": dict(cs=600.0, semi_active=MRDamper(alpha=400.0, i_max=2.0, yield_off=50.0)),
    "mr_fixed_current": dict(cs=600.0, semi_active=MRDamper(alpha=400.0, i_max=2.0, yield_off=300.0)),
    "everything": dict(ks3=1e6, stops=BumpStops(compression=0.04, rebound=0.04, k=200e3, k3=1e7),
                       damper=Damper(rebound_share=0.7, knee=0.3, knee_ratio=0.4, quadratic=100.0)),
}


COMMANDED = ("eh_semi_active", "eh_with_friction", "mr_semi_active")
"""Elements driven by :func:`_current`; ``mr_fixed_current`` runs at zero current, natively in ``mujoco.rollout``."""

def _current(t):
    """An open-loop semi-active command [A] sweeping the full range at 3 Hz."""
    return 1.0 + np.sin(2 * np.pi * 3.0 * t)


def _smooth_class_d(seed=5, n_min=0.05, n_max=1.5, count=24):
    """A class D road by random-phase synthesis, kept smooth (a sum of sines, not a sampled profile) so that both
    sides see the same road between samples: amplitudes sqrt(2 Gd(n) dn) over [n_min, n_max] cycle/m."""
    psd = vv.RoadPSD.iso8608("D")
    n = np.linspace(n_min, n_max, count)
    dn = n[1] - n[0]
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, count)
    return vv.roads.compose(*[vv.roads.Sine(float(np.sqrt(2 * psd.psd(ni) * dn)), 1.0 / ni, float(p))
                              for ni, p in zip(n, phase)])


INPUTS = {
    "bump_into_stops": (vv.roads.CosineBump(0.08, 1.0, start=2.0), 10.0, 1.5),
    "class_D_road": (_smooth_class_d(), 20.0, 2.0),
    "harmonic_sweep": (vv.roads.SweptSine(0.02, 0.05, 1.0, 80.0), 16.0, 2.5),
}
CASES = [(element, "bump_into_stops") for element in ELEMENTS] + [
    (element, road) for element in ("linear_stops", "digressive_damper", "eh_semi_active", "everything",
                                    "friction_damper", "mr_semi_active")
    for road in ("class_D_road", "harmonic_sweep")] + [("eh_with_friction", "harmonic_sweep")]


def _car(name):
    return vv.QuarterCar(**{**BASE, **ELEMENTS[name]})


@pytest.mark.slow
@pytest.mark.parametrize("element, road", CASES)
def test_element_matches_the_independent_reference(element, road, measure):
    """Asserts body acceleration, suspension travel and tire force within 1 % RMS error and 2 % peak error of
    solve_ivp: every element on a bump that reaches the stops, and the stops, the digressive damper, the commanded
    EH damper, friction, the commanded MR damper and all elements together on a class D road and on a harmonic
    sweep, and the EH damper with friction on the sweep."""
    profile, speed, duration = INPUTS[road]
    command = _current if element in COMMANDED else None
    result = validate.check_nonlinear(_car(element), profile, speed, duration, command=command)
    for output, error in result["errors"].items():
        measure("every element and input: RMS error / RMS of solve_ivp", error["rms_error"], 1e-2, output)
        measure("every element and input: peak error", abs(error["peak_error"]), 2e-2, output)


def test_bump_reaches_both_stops():
    """Asserts the representative bump engages the compression and the rebound stop in the reference."""
    profile, speed, duration = INPUTS["bump_into_stops"]
    result = validate.check_nonlinear(_car("linear_stops"), profile, speed, duration)
    kinds = {kind for _, _, kind in result["stop_events"]}
    assert kinds == {"compression", "rebound"}


def test_damper_law_is_the_documented_piecewise_law():
    """Asserts MuJoCo's clamped-actuator damper reproduces the law's values at bound/rebound speeds on either side
    of the knee: 30/70 split, 0.15 m/s knee, 0.35 slope ratio, against hand-computed forces."""
    import mujoco
    car = _car("digressive_damper")
    model = vv.build_model(car)
    data = mujoco.MjData(model)
    cb, cr = 0.6 * 1500.0, 1.4 * 1500.0
    expected = {-0.5: cb * (0.15 + 0.35 * 0.35), -0.1: cb * 0.1, 0.1: -cr * 0.1, 0.5: -cr * (0.15 + 0.35 * 0.35)}
    names = [model.actuator(i).name for i in range(model.nu) if model.actuator(i).name.startswith("damper_")
             and model.actuator(i).name != "damper_cmd"]
    for v, force in expected.items():
        data.qvel[:] = [v, 0.0]
        mujoco.mj_forward(model, data)
        assert sum(data.actuator_force[model.actuator(n).id] for n in names) == pytest.approx(force, rel=1e-12)


def test_stick_slip_laws_run_at_the_finer_default_timestep():
    """Asserts a vehicle with friction or an MR damper defaults to 0.1 ms, the others to 0.25 ms."""
    road = vv.roads.CosineBump(0.01, 1.0)
    assert vv.Simulator(_car("friction_damper"), road, 10.0).timestep == 1e-4
    assert vv.Simulator(_car("mr_semi_active"), road, 10.0).timestep == 1e-4
    assert vv.Simulator(_car("eh_semi_active"), road, 10.0).timestep == 2.5e-4


def test_friction_and_mr_forces_are_the_documented_bi_viscous_law():
    """Asserts MuJoCo's friction and MR actuators give -clip(c_pre v, -F, F) at speeds below and above the yield
    speed, the MR yield force set by the command current through the force range of a run's own model copy, and
    the plant's model untouched by a commanded run."""
    import mujoco
    car = vv.QuarterCar(**{**BASE, "damper": Damper(friction=150.0, friction_speed=0.02),
                           "semi_active": MRDamper(alpha=400.0, i_max=2.0, yield_off=50.0, preyield=1e4)})
    sim = vv.Simulator(car, vv.roads.CosineBump(0.01, 1.0), 10.0, timestep=2.5e-4)
    plant = sim.plant
    model = plant.command_model()
    data = mujoco.MjData(model)
    friction, mr = model.actuator("damper_friction").id, model.actuator("damper_mr").id
    for current, yield_mr in ((0.0, 50.0), (1.0, 450.0), (5.0, 850.0)):  # 5 A is clipped to i_max = 2 A
        plant.apply_command(model, data, [current])
        for v in (-0.5, -0.01, 0.004, 0.3):
            data.qvel[:] = [v, 0.0]  # travel rate = body velocity with the wheel at rest
            mujoco.mj_forward(model, data)
            assert data.actuator_force[friction] == pytest.approx(-np.clip(7500.0 * v, -150.0, 150.0), rel=1e-12)
            assert data.actuator_force[mr] == pytest.approx(-np.clip(1e4 * v, -yield_mr, yield_mr), rel=1e-12)
    sim.run(0.01, command=lambda t, state: [2.0])
    assert tuple(plant.model.actuator_forcerange[mr]) == (-50.0, 50.0)


def test_friction_loop_dissipates_four_f0_a():
    """Asserts a Coulomb damper's loop dissipates 4 F0 A per cycle (the rectangle's area) as the pre-yield speed goes
    to zero: within 0.1 % at v_f = 1e-4 A omega."""
    amplitude, frequency = 0.02, 1.5
    corner = vv.Corner(mu=45.0, ks=20e3, cs=0.0, kt=200e3,
                       damper=Damper(friction=200.0, friction_speed=1e-4 * amplitude * 2 * np.pi * frequency))
    x, force = vv.elements.hysteresis_loop(corner, amplitude, frequency, points=200001)
    assert vv.elements.loop_energy(x, force) == pytest.approx(4 * 200.0 * amplitude, rel=1e-3)


def test_stiff_preyield_slope_warns_with_the_timestep_to_use():
    """Asserts a pre-yield slope too stiff for the timestep warns, naming the field and a timestep that fits."""
    car = vv.QuarterCar(**{**BASE, "semi_active": MRDamper(alpha=400.0, i_max=2.0, preyield=5e4)})
    with pytest.warns(RuntimeWarning, match=r"MRDamper.preyield x timestep / mu = 0.278 > 0.1.*timestep <= 9e-05"):
        vv.Simulator(car, vv.roads.CosineBump(0.01, 1.0), 10.0, timestep=2.5e-4)


@pytest.mark.parametrize("kwargs, match", [
    (dict(friction=-1.0), "friction must be"), (dict(friction=10.0, friction_speed=0.0), "friction_speed must be"),
])
def test_bad_friction_raises(kwargs, match):
    with pytest.raises(vv.ParameterError, match=match):
        Damper(**kwargs)


@pytest.mark.parametrize("kwargs, match", [
    (dict(alpha=0.0, i_max=2.0), "alpha must be"), (dict(alpha=400.0, i_max=-1.0), "i_max must be"),
    (dict(alpha=400.0, i_max=2.0, yield_off=float("nan")), "yield_off"),
    (dict(alpha=400.0, i_max=2.0, preyield=0.0), "preyield must be"),
])
def test_bad_mr_dampers_raise(kwargs, match):
    with pytest.raises(vv.ParameterError, match=match):
        MRDamper(**kwargs)


@pytest.mark.parametrize("field, value, match", [
    ("stops", BumpStops(compression=0.05, rebound=0.3, k=2e5), r"rebound must be in \(0, 0.18"),
    ("stops", BumpStops(compression=0.05, rebound=0.05, k=1e4), r"k must be >= the suspension stiffness"),
])
def test_bad_elements_raise_naming_the_field(field, value, match):
    """Asserts a rebound stop beyond the static sag and a stop softer than the spring raise clear errors."""
    with pytest.raises(vv.ParameterError, match=match):
        vv.Simulator(vv.QuarterCar(**{**BASE, field: value}), vv.roads.CosineBump(0.05, 1.0), 10.0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(rebound_share=1.2), "rebound_share"), (dict(knee=-1.0), "knee"), (dict(knee_ratio=-0.5), "knee_ratio"),
])
def test_bad_damper_laws_raise(kwargs, match):
    with pytest.raises(vv.ParameterError, match=match):
        Damper(**kwargs)
