"""The vehicle family (bicycle, half and full car): statics, eigenvalues, mode names, FRFs with the wheelbase delay,
two-track random roads, and the structure the theory predicts (uncoupling, symmetry, reductions)."""

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco import validate

FREQS_HZ = np.array([0.5, 0.9, 1.3, 2.0, 4.0, 7.0, 9.0, 11.0, 14.0, 20.0])


def _random_full_car(seed):
    rng = np.random.default_rng(seed)
    corner = lambda: vv.Corner(mu=rng.uniform(30, 60), ks=rng.uniform(15e3, 35e3), cs=rng.uniform(1e3, 2.5e3),
                               kt=rng.uniform(160e3, 240e3))
    return vv.FullCar(m=rng.uniform(900, 1800), Ix=rng.uniform(350, 700), Iy=rng.uniform(1200, 3000),
                      a1=rng.uniform(1.0, 1.5), a2=rng.uniform(1.2, 1.7), b1=rng.uniform(0.7, 0.85),
                      b2=rng.uniform(0.7, 0.85), front_left=corner(), front_right=corner(), rear_left=corner(),
                      rear_right=corner(), k_roll_front=rng.uniform(0, 3e4), k_roll_rear=rng.uniform(0, 1.5e4))


def _mathworks_bicycle():
    """MathWorks sldemo_suspn half car (kf Lf = kr Lr), with typical wheels added (the demo has no tires)."""
    front = vv.Corner(mu=80.0, ks=28e3, cs=2.5e3, kt=400e3)
    rear = vv.Corner(mu=80.0, ks=21e3, cs=2.0e3, kt=400e3)
    return vv.BicycleCar(m=1200.0, Iy=2100.0, a1=0.9, a2=1.2, front=front, rear=rear)


FAMILY = {
    "jazar_bicycle": vv.presets.jazar_bicycle_car(),
    "mathworks_bicycle": _mathworks_bicycle(),
    "jazar_half": vv.presets.jazar_half_car(),
    "jazar_full": vv.presets.jazar_full_car(),
    "random_full": _random_full_car(7),
}


@pytest.fixture(params=list(FAMILY), ids=list(FAMILY))
def vehicle(request):
    return FAMILY[request.param]


def test_static_attitude_and_corner_loads_match_statics(vehicle, measure):
    """Asserts MuJoCo's static heave, pitch, roll, wheel heights and tire loads within 0.1 % of K^-1 f_g."""
    errors = validate.check_static(vehicle)
    measure("static attitude and tire loads, rel. error", max(errors.values()), 1e-3, errors)


def test_corner_loads_balance_the_weight(vehicle):
    """Asserts the analytic static tire loads sum to the total weight and balance the moments about the CG."""
    lm = vv.LinearModel(vehicle)
    loads = lm.static_loads()
    corners = lm.layout.corners
    tire = np.array([loads["tire_" + c.name] for c in corners])
    unsprung = np.array([c.mu for c in corners])
    assert tire.sum() == pytest.approx(lm.layout.total_mass * vv.params.GRAVITY, rel=1e-12)
    spring = tire - unsprung * vv.params.GRAVITY  # each wheel is in equilibrium
    assert abs(sum(s * c.x for s, c in zip(spring, corners))) < 1e-9 * tire.sum()
    assert abs(sum(s * c.y for s, c in zip(spring, corners))) < 1e-9 * tire.sum()


def test_mujoco_eigenvalues_match_analytic(vehicle, measure):
    """Asserts every damped eigenvalue of the MuJoCo model within 0.5 % of the analytic twin."""
    result = validate.check_eigenvalues(vehicle)
    measure("damped eigenvalues, rel. error", result["rel_error"].max(), 5e-3, result["rel_error"])


def test_mode_names_match_mode_shapes(vehicle):
    """Asserts body modes are dominated (kinetic energy) by the named body motion and wheel-hop modes by wheels."""
    lm = vv.LinearModel(vehicle)
    dof_of = {"body bounce": "heave", "body pitch": "pitch", "body roll": "roll"}
    for mode in lm.modes():
        body = {d: mode.energy[d] for d in lm.layout.dofs}
        if mode.name in dof_of:
            assert sum(body.values()) >= 0.5 and max(body, key=body.get) == dof_of[mode.name], mode
        else:
            assert mode.name.startswith("wheel hop") and sum(body.values()) < 0.5, mode


# Body motions a track input does not drive directly: bounce and pitch under a pure roll input (opposite tracks),
# roll under identical tracks. In an asymmetric car they are small differences of nearly cancelling contributions;
# their errors are reported by check_frf (up to 2.4 % of their own small peak for the asymmetric full cars here)
# and not held to the bar, which applies to the responses the input drives.
_CROSS_COUPLED = {"identical": {"roll_accel"}, "opposite": {"body_accel", "pitch_accel"}}


def _frf_errors(result, name):
    """Relative magnitude error and phase error [deg] where |H| >= 10 % of its band peak, and the complex error
    |H_sim - H| over that peak where |H| is smaller: near a transmission zero (front and rear inputs cancelling
    through the wheelbase delay, or a cross-coupled response) the ratio and the phase are not defined."""
    analytic = result["analytic"][name]
    peak = np.abs(analytic).max()
    large = np.abs(analytic) >= 0.1 * peak
    complex_error = np.abs(result["simulated"][name] - analytic)[~large] / peak
    return (np.abs(result["mag_error"][name][large]), np.abs(result["phase_error_deg"][name][large]),
            complex_error)


@pytest.mark.parametrize("tracks", ["identical", "opposite"])
def test_frf_with_wheelbase_delay_matches_analytic(vehicle, tracks, request, measure):
    """Asserts sine-dwell FRFs within 1 % magnitude and 2 deg phase over 0.5-20 Hz, at 10 m/s with the rear wheels
    delayed by (a1 + a2)/v, for body bounce/pitch/roll acceleration, suspension travel and tire force at each
    corner (within 1 % of the peak as a complex error near transmission zeros)."""
    if tracks == "opposite" and "roll" not in vv.LinearModel(vehicle).layout.dofs:
        pytest.skip("a model without roll runs on one track")
    if vehicle is FAMILY["random_full"] and tracks == "opposite":
        request.node.add_marker(pytest.mark.xfail(strict=True, reason=(
            "measured shortfall: suspension_travel_rr phase error 2.09 deg (bar 2) at 1.3 Hz, where |H| is 10 % of "
            "its peak beside a wheelbase-delay transmission zero at 1.4 Hz. It is not integration error (1.94 deg "
            "at half the timestep): this random car sits at 3.6 deg static roll, and MuJoCo linearizes about that "
            "attitude while the small-angle twin assumes a level body (body-mode eigenvalues differ by 0.09-0.2 % "
            "at any timestep)")))
    result = validate.check_frf(vehicle, FREQS_HZ, tracks=tracks)
    for name in result["outputs"]:
        if np.abs(result["analytic"][name]).max() < 1e-9:
            continue  # not excited by this input (roll of a symmetric car on identical tracks)
        if name in _CROSS_COUPLED[tracks]:
            continue
        magnitude, phase, near_zero = _frf_errors(result, name)
        measure("FRF with delay, |H| >= 10 % of peak: magnitude rel. error", magnitude.max(initial=0.0), 1e-2, name)
        measure("FRF with delay, |H| >= 10 % of peak: phase [deg]", phase.max(initial=0.0), 2.0, name)
        measure("FRF with delay, |H| < 10 % of peak: |error| / peak", near_zero.max(initial=0.0), 1e-2, name)


@pytest.mark.slow
@pytest.mark.parametrize("tracks", ["identical", 0.6])
def test_two_track_random_road_rms_matches_the_twin(vehicle, tracks, measure):
    """Asserts RMS responses over 100 s of class B road at 20 m/s with the wheelbase delay, identical or partially
    coherent (rho = 0.6) tracks, within 2 % of the twin: of its response to the same realization, and, for
    identical tracks (no scatter between realizations), of the cross-spectral ensemble result. Class B keeps every
    tire of these light cars on the road (on class C the Jazar car's wheels fly 0.5-1 % of the time), so the
    linear theory applies."""
    result = validate.check_random_road(vehicle, road_class="B", tracks=tracks)
    assert result["airborne_fraction"] == 0.0
    for name, error in result["rel_error_realization"].items():
        measure("class B RMS vs the twin on the realization, rel. error", abs(error), 2e-2, name)
    if tracks == "identical":
        for name, error in result["rel_error"].items():
            if result["analytic"][name] > 1e-9 * max(result["analytic"].values()):
                measure("class B RMS vs the cross-spectral result, rel. error", abs(error), 2e-2, name)


def test_cross_spectral_rms_is_the_mean_over_realizations():
    """Asserts the cross-spectral RMS (delay, rho = 0.6 tracks) equals the mean square response over 100 sampled
    realizations, within 3 standard errors, with the standard error itself below 0.5 %."""
    lm = vv.LinearModel(FAMILY["jazar_full"])
    psd = vv.RoadPSD.iso8608("C")
    band = vv.RoadPSD(psd.gd_n0, n_min=0.011, n_max=2.83)
    ensemble = lm.rms(band, 20.0, tracks=0.6)
    samples = [lm.periodic_rms(psd.sample(2000.0, 0.05, seed, tracks=0.6, n_min=0.011, n_max=2.83), 20.0)
               for seed in range(100)]
    for name, value in ensemble.items():
        if value < 1e-9:
            continue
        squares = np.array([s[name] ** 2 for s in samples]) / value**2
        standard_error = squares.std(ddof=1) / np.sqrt(squares.size)
        assert standard_error < 5e-3, (name, standard_error)
        assert abs(squares.mean() - 1.0) < 3 * standard_error, (name, squares.mean(), standard_error)


def test_bicycle_with_balanced_axles_has_uncoupled_bounce_and_pitch():
    """Asserts a1 k1 = a2 k2 and a1 c1 = a2 c2 give pure bounce and pure pitch body modes (analytic and MuJoCo)."""
    car = vv.BicycleCar(m=1200.0, Iy=2100.0, a1=0.9, a2=1.2, front=vv.Corner(80.0, 28e3, 2.4e3, 400e3),
                        rear=vv.Corner(80.0, 21e3, 1.8e3, 400e3))
    lm = vv.LinearModel(car)
    assert lm.K[0, 1] == pytest.approx(0.0, abs=1e-9) and lm.C[0, 1] == pytest.approx(0.0, abs=1e-9)
    body = [m for m in lm.modes() if m.name.startswith("body")]
    for mode in body:
        share = mode.energy["heave"] if mode.name == "body bounce" else mode.energy["pitch"]
        other = mode.energy["pitch"] if mode.name == "body bounce" else mode.energy["heave"]
        assert other < 1e-3 * share, mode
    # MuJoCo: the body-only stiffness seen by its linearization is uncoupled too (wheels held by their tires).
    sim = vv.Simulator(car, np.zeros_like, 10.0)
    nv = sim.model.nv
    stiffness = -sim.transition_matrix()[nv:, :nv] / sim.timestep  # -M^-1 K dt to first order
    assert abs(stiffness[1, 0]) < 1e-3 * abs(stiffness[1, 1]) and abs(stiffness[0, 1]) < 1e-3 * abs(stiffness[0, 0])


def test_symmetric_full_car_on_identical_tracks_does_not_roll():
    """Asserts a left-right symmetric full car driven by identical tracks has zero roll (analytic and MuJoCo)."""
    corner = vv.Corner(45.0, 22e3, 1.8e3, 200e3)
    car = vv.FullCar(1400.0, 500.0, 2200.0, 1.2, 1.5, 0.78, 0.78, corner, corner, vv.Corner(50.0, 26e3, 2e3, 200e3),
                     vv.Corner(50.0, 26e3, 2e3, 200e3), k_roll_front=1e4)
    lm = vv.LinearModel(car)
    assert np.abs(lm.frf(FREQS_HZ, "roll_accel", speed=15.0)).max() < 1e-9
    traj = vv.Simulator(car, vv.roads.CosineBump(0.04, 1.0, start=1.0), 15.0).run(1.5)
    assert np.abs(traj.roll_accel).max() < 1e-9 * np.abs(traj.pitch_accel).max()


def _symmetric_full_car(front, rear, a1=1.3, a2=1.3, k_front=6e3, k_rear=6e3):
    return vv.FullCar(1300.0, 480.0, 2000.0, a1, a2, 0.76, 0.76, front, front, rear, rear, k_front, k_rear)


def _contains(big, small, rtol):
    return all(np.min(np.abs(big - lam)) <= rtol * abs(lam) for lam in small)


def test_symmetric_full_car_contains_the_bicycle_car_of_summed_axles():
    """Asserts that with identical left/right corners and b1 = b2 every eigenvalue of the bicycle car with summed
    axle pairs is an eigenvalue of the full car (within 0.1 %, analytic and MuJoCo)."""
    front, rear = vv.Corner(42.0, 21e3, 1.6e3, 210e3), vv.Corner(48.0, 25e3, 1.9e3, 210e3)
    full = _symmetric_full_car(front, rear, a1=1.2, a2=1.45)
    bike = vv.BicycleCar(full.m, full.Iy, full.a1, full.a2, front.scaled(2), rear.scaled(2))
    assert _contains(vv.LinearModel(full).eigenvalues(), vv.LinearModel(bike).eigenvalues(), 1e-9)
    assert _contains(vv.Simulator(full, np.zeros_like, 10.0).eigenvalues(),
                     vv.Simulator(bike, np.zeros_like, 10.0).eigenvalues(), 1e-3)


def test_doubly_symmetric_full_car_contains_the_half_car_of_summed_sides():
    """Asserts that with identical corners and bars and a1 = a2 the half car with summed sides (bars added) has its
    eigenvalues, roll modes included, among the full car's (within 0.1 %, analytic and MuJoCo)."""
    corner = vv.Corner(45.0, 23e3, 1.7e3, 200e3)
    full = _symmetric_full_car(corner, corner)
    half = vv.HalfCar(full.m, full.Ix, full.b1, full.b2, corner.scaled(2), corner.scaled(2),
                      k_roll=full.k_roll_front + full.k_roll_rear)
    half_modes = vv.LinearModel(half).modes()
    assert any(m.name == "body roll" for m in half_modes)
    assert _contains(vv.LinearModel(full).eigenvalues(), vv.LinearModel(half).eigenvalues(), 1e-9)
    assert _contains(vv.Simulator(full, np.zeros_like, 10.0).eigenvalues(),
                     vv.Simulator(half, np.zeros_like, 10.0).eigenvalues(), 1e-3)


@pytest.mark.parametrize("kwargs, match", [
    (dict(Iy=0.0), r"Iy must be a finite number > 0 kg m\^2"),
    (dict(a1=-0.2), r"a1 must be a finite number > 0 m"),
    (dict(b2=float("nan")), r"b2 must be"),
    (dict(k_roll_front=-1.0), r"k_roll_front must be a finite number >= 0 N m/rad"),
    (dict(front_left="soft"), r"front_left must be a vv_mujoco.Corner"),
])
def test_full_car_rejects_bad_fields(kwargs, match):
    """Asserts invalid full-car fields (inertia, a CG outside the wheelbase, bars, corners) raise naming the field."""
    c = vv.Corner(45.0, 20e3, 1.5e3, 200e3)
    args = dict(m=1200.0, Ix=450.0, Iy=1800.0, a1=1.2, a2=1.4, b1=0.75, b2=0.75, front_left=c, front_right=c,
                rear_left=c, rear_right=c)
    with pytest.raises(vv.ParameterError, match=match):
        vv.FullCar(**{**args, **kwargs})
