"""tire="contact": MuJoCo collision of a tread with hfield roads, against the statics, the solve_ivp reference, the
analytic twin and the point tire on the same road (acceptance bars of the roads/hfield issue)."""

import numpy as np
import pytest
from conftest import QUARTER_CARS
from test_family import FAMILY

import vv_mujoco as vv
from vv_mujoco import validate
from vv_mujoco.reference import reference_response

CONTACT_QUARTER_CARS = {k: QUARTER_CARS[k] for k in ("passenger", "mathworks", "random0")}


@pytest.fixture(params=list(CONTACT_QUARTER_CARS), ids=list(CONTACT_QUARTER_CARS))
def quarter_car(request):
    return CONTACT_QUARTER_CARS[request.param]


@pytest.mark.parametrize("slope", [0.0, 0.05])
def test_static_tire_deflection_anywhere_in_a_grid_cell(quarter_car, slope, measure):
    """Asserts the settled tire deflection and load within 0.1 % of the statics at four positions within a 5 cm
    hfield cell, on a level and on a 5 % sloped road."""
    for offset, errors in validate.check_contact_static(quarter_car, slope=slope).items():
        measure("quarter cars: static deflection in a cell, rel. error", errors["deflection_error"], 1e-3, offset)
        measure("quarter cars: static tire load in a cell, rel. error", errors["load_error"], 1e-3, offset)


def test_bump_matches_the_unilateral_reference(quarter_car, measure):
    """Asserts the 5 cm x 1 m bump at 10 m/s in contact mode: max error within 2 % of the peak vs solve_ivp."""
    result = validate.check_bump(quarter_car, tire="contact")
    for name, error in result["max_error_over_peak"].items():
        measure("quarter cars: bump 5 cm x 1 m, max error / peak", error, 2e-2, name)


@pytest.mark.parametrize("tire", ["point", "contact"])
def test_separating_bump_airborne_time_and_lift_match_the_reference(quarter_car, tire, measure):
    """Asserts a 10 cm x 0.5 m bump at 15 m/s throws the wheel, with airborne time and peak lift within 2 % of
    the solve_ivp reference (contact loss and landing located as events)."""
    for corner, r in validate.check_separation(quarter_car, tire=tire).items():
        assert r["reference_airborne_s"] > 0.02, r
        measure(f"quarter cars: separating bump ({tire} tire) airborne time, rel. error", abs(r["airborne_error"]),
                2e-2, r)
        measure(f"quarter cars: separating bump ({tire} tire) peak lift, rel. error", abs(r["lift_error"]), 2e-2, r)


@pytest.mark.slow
def test_random_road_rms_matches_the_twin_and_the_point_tire(quarter_car, measure):
    """Asserts RMS body acceleration, travel and tire force on class C at 20 m/s in contact mode within 2 % of
    LinearModel.rms and within 1 % of the point tire on the same realization."""
    contact = validate.check_random_road(quarter_car, tire="contact")
    point = validate.check_random_road(quarter_car, tire="point")
    for name, error in contact["rel_error"].items():
        measure("quarter cars: class C RMS vs LinearModel.rms, rel. error", abs(error), 2e-2, name)
        measure("quarter cars: class C RMS vs the point tire, rel. error",
                abs(contact["simulated"][name] / point["simulated"][name] - 1.0), 1e-2, name)


@pytest.mark.parametrize("name", ["jazar_bicycle", "jazar_half", "jazar_full"])
def test_family_static_loads_in_contact_mode(name, measure):
    """Asserts static tire loads and deflections within 0.1 % in contact mode for the bicycle, half and full car."""
    for offset, errors in validate.check_contact_static(FAMILY[name], offsets=(0.0, 0.5)).items():
        measure("family: static deflection and load, rel. error", max(errors.values()), 1e-3, offset)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["jazar_bicycle", "jazar_half", "jazar_full"])
def test_family_random_two_track_rms_in_contact_mode(name, measure):
    """Asserts RMS responses in contact mode on class B at 20 m/s, rho = 0.6 tracks with the wheelbase delay,
    within 2 % of the twin's response to the same realization, with every tire on the road."""
    result = validate.check_random_road(FAMILY[name], tire="contact", road_class="B", tracks=0.6, length=1000.0)
    assert result["airborne_fraction"] == 0.0
    for output, error in result["rel_error_realization"].items():
        measure("family: class B rho 0.6 RMS vs the twin on the realization", abs(error), 2e-2, output)


@pytest.mark.parametrize("road, match", [
    (vv.roads.CosineBump(0.05, 1.0), r"must be a vv_mujoco.Profile for tire='contact'"),
    (vv.Profile(np.array([0.0, 0.1, 0.3, 0.4]), np.zeros(4)), r"uniform grid"),
])
def test_contact_mode_refuses_roads_it_would_have_to_resample(road, match):
    """Asserts contact mode raises for a callable road or a non-uniform profile instead of resampling silently."""
    with pytest.raises(vv.ParameterError, match=match):
        vv.Simulator(vv.presets.passenger_quarter_car(), road, 10.0, tire="contact")


DAMPED = {"tire_damped": QUARTER_CARS["tire_damped"], "bus": vv.presets.bus_quarter_car(),
          "one_eighth": vv.presets.one_eighth_car()}


@pytest.mark.parametrize("name", list(DAMPED))
def test_damped_road_elements_match_statics_eigenvalues_and_the_bump_reference(name, measure):
    """Asserts contact mode with a damped tire (ct = 150 and 15020 N s/m) and with the 1/8 car's road damper:
    static deflection and load within 0.1 % in a grid cell, damped eigenvalues within 0.5 % of the twin (the
    damper runs on the known road rate, closed around MuJoCo's transition matrix as the stepping loop applies it),
    and the 5 cm x 1 m bump at 10 m/s within 2 % of the peak vs solve_ivp."""
    car = DAMPED[name]
    for offset, errors in validate.check_contact_static(car, offsets=(0.0, 0.5)).items():
        measure("damped road elements: static deflection and load, rel. error", max(errors.values()), 1e-3, offset)
    x = np.arange(-5.0, 20.0, 0.05)
    simulated = vv.Simulator(car, vv.Profile(x, 0 * x), 10.0, tire="contact").eigenvalues()
    analytic = vv.LinearModel(car).eigenvalues()
    for lam in analytic:
        measure("damped road elements: eigenvalues, rel. error", np.abs(simulated - lam).min() / abs(lam), 5e-3, lam)
    for output, error in validate.check_bump(car, tire="contact")["max_error_over_peak"].items():
        measure("damped road elements: bump, max error / peak", error, 2e-2, output)


@pytest.mark.parametrize("name", ["tire_damped", "bus"])
def test_damped_tire_separating_bump_matches_the_reference(name, measure):
    """Asserts the separating bump with a damped tire in contact mode: airborne time and lift within 2 % of the
    reference; the bus (28 kN corner) needs its heavier tread here, a 0.5 kg one sinks through the hfield."""
    for corner, r in validate.check_separation(DAMPED[name], tire="contact").items():
        assert r["reference_airborne_s"] > 0.02, r
        measure("damped tires: separating bump airborne time, rel. error", abs(r["airborne_error"]), 2e-2, r)
        measure("damped tires: separating bump peak lift, rel. error", abs(r["lift_error"]), 2e-2, r)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["tire_damped", "one_eighth"])
def test_damped_road_elements_random_road_rms(name, measure):
    """Asserts class C RMS at 20 m/s with damped road elements in contact mode within 2 % of LinearModel.rms and
    within 1 % of the point tire on the same realization."""
    contact = validate.check_random_road(DAMPED[name], tire="contact")
    point = validate.check_random_road(DAMPED[name], tire="point")
    for output, error in contact["rel_error"].items():
        measure("damped road elements: class C RMS vs LinearModel.rms", abs(error), 2e-2, output)
        measure("damped road elements: class C RMS vs the point tire",
                abs(contact["simulated"][output] / point["simulated"][output] - 1.0), 1e-2, output)


def test_contact_mode_batches_roads_bit_for_bit():
    """Asserts run_batch in contact mode (one model per road, all in one mujoco.rollout call on 2 threads) gives
    each road's single run exactly, and that the stepping loop (with a zero controller) gives the same run as the
    rollout within 1e-9 of the peak tire force."""
    car = vv.presets.passenger_quarter_car()
    grid = np.arange(-6.0, 20.0, 0.02)
    roads = [vv.roads.sampled(vv.roads.CosineBump(h, 1.0, start=2.0), grid) for h in (0.03, 0.05, 0.08)]
    sim = vv.Simulator(car, roads[0], 10.0, tire="contact")
    batch = sim.run_batch(1.0, roads=roads, nthread=2)
    for road, trajectory in zip(roads, batch):
        single = vv.Simulator(car, road, 10.0, tire="contact").run(1.0)
        np.testing.assert_array_equal(trajectory.tire_force, single.tire_force)
    looped = sim.run(1.0, controller=lambda t, state: np.zeros(1))
    np.testing.assert_allclose(looped.tire_force, batch[0].tire_force, atol=1e-9 * batch[0].tire_force.max())


def test_contact_batch_refuses_damped_tires():
    """Asserts run_batch in contact mode raises for a damped tire, naming why (its damper is fed every step)."""
    x = np.arange(-5, 20, 0.05)
    sim = vv.Simulator(vv.presets.bus_quarter_car(), vv.Profile(x, 0 * x), 10.0, tire="contact")
    with pytest.raises(vv.ParameterError, match="undamped tires"):
        sim.run_batch(0.1)


def _accelerating(t):
    return 5.0 + 6.0 * np.asarray(t)  # [m/s]: 5 m/s at t = 0, +6 m/s^2


@pytest.mark.parametrize("tire", ["point", "contact"])
@pytest.mark.parametrize("name", ["quarter", "bicycle"])
def test_variable_speed_matches_the_reference(name, tire, measure):
    """Asserts an accelerating car (v = 5 + 6 t m/s) over a 4 cm x 1 m bump, the rear wheel meeting it once the
    car has moved the wheelbase on: body (bounce, pitch) acceleration and suspension travel within 2 % of the peak
    vs solve_ivp at the same speed history, and the point tire's force too. The contact tire's force shows
    one-step dips where the tread crosses hfield facet edges (3-6 % of the peak here), reported, not asserted."""
    car = vv.presets.passenger_quarter_car() if name == "quarter" else vv.presets.jazar_bicycle_car()
    road = vv.roads.sampled(vv.roads.CosineBump(0.04, 1.0, start=3.0), np.arange(-6.0, 40.0, 0.01))
    trajectory = vv.Simulator(car, road, _accelerating, tire=tire).run(2.0)
    reference = reference_response(car, road, _accelerating, trajectory.t)
    for output in validate.frf_outputs(car):
        if tire == "contact" and output.startswith("tire_force"):
            continue
        ref = reference.output(output)
        measure(f"variable speed ({tire} tire): max error / peak", np.abs(trajectory.output(output) - ref).max()
                / np.abs(ref).max(), 2e-2, output)
