"""MuJoCo models against their analytic twins and the solve_ivp reference (the acceptance bars of the foundation).

Tolerances are the acceptance bars; the session prints the worst measured value of each check beside its bar.
"""

import numpy as np
import pytest
from conftest import ONE_EIGHTH_CARS, QUARTER_CARS

from vv_mujoco import validate

VEHICLES = {**{f"qc_{k}": v for k, v in QUARTER_CARS.items()}, **{f"oec_{k}": v for k, v in ONE_EIGHTH_CARS.items()}}

FREQS_HZ = np.array([0.5, 0.8, 1.0, 1.3, 2.0, 3.5, 5.0, 8.0, 10.0, 11.0, 12.5, 15.0, 20.0])


@pytest.fixture(params=list(VEHICLES), ids=list(VEHICLES))
def vehicle(request):
    return VEHICLES[request.param]


def test_static_equilibrium_matches_statics(vehicle, measure):
    """Asserts MuJoCo's static deflections and tire loads are within 0.1 % of m g / k (the bar)."""
    errors = validate.check_static(vehicle)
    measure("static deflection and tire load, rel. error", max(errors.values()), 1e-3, errors)


def test_mujoco_eigenvalues_match_analytic(vehicle, measure):
    """Asserts every damped eigenvalue of MuJoCo's linearization is within 0.5 % of the analytic one."""
    result = validate.check_eigenvalues(vehicle)
    measure("damped eigenvalues, rel. error", result["rel_error"].max(), 5e-3, result)


def test_sine_dwell_frf_matches_analytic(vehicle, measure):
    """Asserts simulated FRF magnitude within 1 % and phase within 2 degrees over 0.5-20 Hz for body acceleration,
    suspension travel and tire force."""
    result = validate.check_frf(vehicle, FREQS_HZ)
    for name in result["outputs"]:
        measure("FRF magnitude 0.5-20 Hz, rel. error", np.abs(result["mag_error"][name]).max(), 1e-2, name)
        measure("FRF phase 0.5-20 Hz, error [deg]", np.abs(result["phase_error_deg"][name]).max(), 2.0, name)


def test_bump_response_matches_solve_ivp(vehicle, measure):
    """Asserts the 5 cm x 1 m cosine bump at 10 m/s: max error within 2 % of the peak vs solve_ivp with unilateral
    tires, for body acceleration, suspension travel and tire force (the wheel may leave the road)."""
    result = validate.check_bump(vehicle)
    for name, error in result["max_error_over_peak"].items():
        measure("bump 5 cm x 1 m at 10 m/s, max error / peak", error, 2e-2, name)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_random_road_rms_matches_analytic(vehicle, seed, measure):
    """Asserts RMS body acceleration, suspension travel and dynamic tire force over 100 s of class C road at 20 m/s
    within 2 % of LinearModel.rms on the same band."""
    result = validate.check_random_road(vehicle, seed=seed)
    for name, error in result["rel_error"].items():
        measure("class C at 20 m/s, RMS vs LinearModel.rms, rel. error", abs(error), 2e-2, name)
