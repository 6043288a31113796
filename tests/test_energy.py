"""Energy bookkeeping of the nonlinear damper models: free vibration in MuJoCo against the damper loop areas
(Jazar & Marzbani 2024, eq. 4.13 and ch. 2.3)."""

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.elements import Damper, SemiActiveDamper, damper_force, hysteresis_loop, loop_energy

CAR = vv.QuarterCar(375.0, 45.0, 20e3, 1.5e3, 200e3, ks3=5e5,
                    damper=Damper(rebound_share=0.7, knee=0.1, knee_ratio=0.4, quadratic=300.0))


def _free_vibration(car, lift=0.05, duration=3.0):
    """MuJoCo free vibration from the body lifted ``lift`` [m] above equilibrium on a flat road: the states'
    velocities (exact for the semi-implicit step, from consecutive positions) and energies."""
    sim = vv.Simulator(car, lambda x: 0.0 * np.asarray(x), 10.0)
    sim.plant.initial_state[1 + sim.plant.heave_q] += lift
    traj = sim.run(duration)
    dt = sim.timestep
    zs, zu = traj.body_disp, traj.wheel_disp[:, 0]
    vs, vu = np.diff(zs) / dt, np.diff(zu) / dt
    x, y = (zs - zu)[1:], zu[1:]
    energy = (0.5 * car.ms * vs**2 + 0.5 * car.mu * vu**2 + 0.5 * car.ks * x**2 + 0.25 * car.ks3 * x**4
              + 0.5 * car.kt * y**2)  # about equilibrium: the weights balance the static preloads
    return traj.t[1:], x, vs - vu, energy, dt


def test_free_vibration_energy_never_increases(measure):
    """Asserts, with a progressive spring and an asymmetric digressive quadratic damper, that the mechanical energy
    never rises by more than 1e-5 of its start value in a step (the semi-implicit step's bounded energy ripple,
    measured 6e-6) and falls over every 50 ms."""
    _, _, _, energy, dt = _free_vibration(CAR)
    measure("free vibration: largest energy rise in a step / E0", np.diff(energy).max() / energy[0], 1e-5)
    window = round(0.05 / dt)
    assert (np.diff(energy[::window]) < 0).all()


def test_energy_lost_per_cycle_equals_the_damper_loop_area(measure):
    """Asserts that over each body cycle the mechanical energy lost equals the damper's dissipation
    (closed integral of f dx along the simulated travel) within 1 %."""
    t, x, v, energy, dt = _free_vibration(CAR)
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 1e-3)) + 1
    assert peaks.size >= 2
    dissipated = -damper_force(CAR, v) * v * dt
    for a, b in zip(peaks[:-1], peaks[1:]):
        lost = energy[a] - energy[b]
        measure("energy lost per cycle vs damper dissipation, rel. error",
                abs(lost / dissipated[a + 1:b + 1].sum() - 1.0), 1e-2, (t[a], t[b]))


@pytest.mark.parametrize("frequency", [0.5, 1.5, 8.0])
def test_linear_damper_loop_area_is_pi_c_omega_a_squared(frequency):
    """Asserts the linear damper's hysteresis loop area equals pi c omega A^2 (eq. 4.13) within 1e-5, and the EH
    damper's at 1.5 A with c = c0 + gamma I."""
    corner = vv.Corner(45.0, 20e3, 1.5e3, 200e3, semi_active=SemiActiveDamper(gamma=800.0, i_max=2.0))
    for current, c in ((0.0, 1.5e3), (1.5, 1.5e3 + 800.0 * 1.5)):
        x, force = hysteresis_loop(corner, 0.02, frequency, current=current, points=4001)
        assert loop_energy(x, force) == pytest.approx(np.pi * c * 2 * np.pi * frequency * 0.02**2, rel=1e-5)


def test_asymmetric_loop_splits_its_area_by_the_rebound_share():
    """Asserts a 30/70 bound/rebound damper dissipates the same per cycle as the symmetric one of equal mean (the
    two half loops carry 30 % and 70 % of it)."""
    corner = vv.Corner(45.0, 20e3, 1.5e3, 200e3, damper=Damper(rebound_share=0.7))
    x, force = hysteresis_loop(corner, 0.03, 2.0, points=4001)
    total = loop_energy(x, force)
    assert total == pytest.approx(np.pi * 1.5e3 * 4 * np.pi * 0.03**2, rel=1e-5)
    rebound = force < 0
    half = -np.sum((0.5 * (force[1:] + force[:-1]) * np.diff(x))[rebound[1:] & rebound[:-1]])
    assert half / total == pytest.approx(0.7, abs=2e-3)
