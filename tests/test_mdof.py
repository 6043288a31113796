"""Tests of vv_mujoco.mdof: generic n-DOF systems from M, C, K (book §5.4-5.5, Examples 26/30/38/39, §6.2, §6.4).

References: the closed-form frequencies of a uniform chain, the one-DOF closed forms of vv_mujoco.sdof, solve_ivp,
LinearModel (its own matrices, eigenvalues and FRFs), and the proportional-damping identities.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vv_mujoco as vv
from vv_mujoco.mdof import MDOF, chain
from vv_mujoco.sdof import free_response

IVP = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-14}


def _random_system(seed, n=3):
    """A random passive 3-DOF system with non-proportional damping."""
    rng = np.random.default_rng(seed)
    masses = rng.uniform(1.0, 5.0, n)
    return chain(masses, rng.uniform(1e3, 5e3, n + 1), rng.uniform(5.0, 40.0, n + 1)), masses


def test_chain_matrices_follow_example_38():
    """Asserts chain() builds the tridiagonal K and C of eqs. 5.54 and 5.253-5.264 (free or fixed last mass)."""
    k1, k2, k3, k4 = 1.0, 2.0, 3.0, 4.0
    fixed = chain([1.0, 2.0, 3.0], [k1, k2, k3, k4], [0.1, 0.2, 0.3, 0.4])
    assert np.array_equal(fixed.K, [[k1 + k2, -k2, 0], [-k2, k2 + k3, -k3], [0, -k3, k3 + k4]])
    assert np.allclose(fixed.C, [[0.3, -0.2, 0], [-0.2, 0.5, -0.3], [0, -0.3, 0.7]], rtol=1e-15)
    free = chain([1.0, 2.0], [k1, k2])
    assert np.array_equal(free.K, [[k1 + k2, -k2], [-k2, k2]]) and np.array_equal(free.M, np.diag([1.0, 2.0]))


@pytest.mark.parametrize("n", [1, 4, 9])
def test_uniform_chain_frequencies_have_the_closed_form(n):
    """Asserts a chain of n equal masses between two walls has w_j = 2 sqrt(k/m) sin(j pi / (2 (n + 1)))."""
    m, k = 2.5, 4e3
    system = chain([m] * n, [k] * (n + 1))
    expected = 2 * np.sqrt(k / m) * np.sin(np.arange(1, n + 1) * np.pi / (2 * (n + 1))) / (2 * np.pi)
    assert system.natural_frequencies() == pytest.approx(expected, rel=1e-12)


def test_modes_are_mass_orthonormal_and_diagonalize_k():
    """Asserts U^T M U = I and U^T K U = diag(w^2) (Example 39: symmetric matrices, orthogonal modes)."""
    system, _ = _random_system(1, 5)
    modes = system.modes()
    U = modes.shapes
    assert np.allclose(U.T @ system.M @ U, np.eye(5), atol=1e-12)
    assert np.allclose(U.T @ system.K @ U, np.diag(modes.omega**2), rtol=1e-10, atol=1e-8)


def test_proportional_damping_is_detected_and_gives_the_rayleigh_ratios():
    """Asserts C = a M + b K is proportional with modal ratios a/(2 w) + b w/2, and a random C is not."""
    system, _ = _random_system(2)
    a, b = 0.8, 2e-3
    rayleigh = MDOF(system.M, a * system.M + b * system.K, system.K)
    assert rayleigh.is_proportional() and not system.is_proportional()
    w = rayleigh.modes().omega
    assert rayleigh.modes().damping_ratio == pytest.approx(a / (2 * w) + b * w / 2, rel=1e-10)
    lam = rayleigh.damped_modes()
    assert lam.damping_ratio == pytest.approx(np.sort(a / (2 * w) + b * w / 2)[np.argsort(np.argsort(lam.freq_hz))],
                                              rel=1e-8)


def test_one_dof_free_response_equals_the_closed_form():
    """Asserts a 1-DOF MDOF's free response equals sdof.free_response to 1e-10 (underdamped and overdamped)."""
    t = np.linspace(0.0, 4.0, 401)
    for c in (30.0, 900.0):
        system = MDOF([[2.0]], [[c]], [[5e3]])
        zeta = c / (2 * np.sqrt(5e3 * 2.0))
        got = system.free_response(t, [0.01], [0.2])[:, 0]
        assert np.abs(got - free_response(t, zeta, 50.0, 0.01, 0.2)).max() < 1e-10 * 0.02


def test_free_and_forced_responses_equal_direct_integration():
    """Asserts the free response (matrix exponential) and the first-order-hold forced response of a random 3-DOF
    system with non-proportional damping equal solve_ivp (the force interpolated linearly) to 1e-8 of the peak."""
    system, _ = _random_system(3)
    Minv = np.linalg.inv(system.M)
    t = np.linspace(0.0, 2.0, 2001)
    q0, v0 = np.array([0.01, -0.02, 0.005]), np.array([0.0, 0.3, -0.1])

    def rhs(force):
        return lambda s, x: np.concatenate([x[3:], Minv @ (force(s) - system.C @ x[3:] - system.K @ x[:3])])
    free = solve_ivp(rhs(lambda s: np.zeros(3)), (0, 2), np.concatenate([q0, v0]), t_eval=t, **IVP).y[:3].T
    t = t[::5]
    free = free[::5]
    assert np.abs(system.free_response(t, q0, v0) - free).max() < 1e-8 * np.abs(free).max()
    t = t[t <= 1.0]
    samples = np.column_stack([40 * np.sin(9 * t), 15 * t, np.where(t > 0.7, 25.0, 0.0)])
    force = lambda s: np.array([np.interp(s, t, samples[:, j]) for j in range(3)])  # noqa: E731
    forced = solve_ivp(rhs(force), (0, 1), np.concatenate([q0, v0]), t_eval=t, max_step=5e-3, **IVP).y[:3].T
    assert np.abs(system.forced_response(t, samples, q0, v0) - forced).max() < 1e-8 * np.abs(forced).max()


def test_quarter_car_matrices_give_the_linear_model_eigenvalues_and_road_frf():
    """Asserts MDOF built from a quarter car's M, C, K gives LinearModel's damped eigenvalues and, with the tire
    as base input, its body and wheel FRFs (1e-10)."""
    car = vv.QuarterCar(320.0, 40.0, 22e3, 1.8e3, 180e3, ct=150.0)
    lm = vv.LinearModel(car)
    system = MDOF(lm.M, lm.C, lm.K, coordinates=lm.coordinates)
    lam = system.damped_modes().eigenvalues
    expected = lm.eigenvalues()
    expected = expected[expected.imag >= 0]
    assert np.sort_complex(lam) == pytest.approx(np.sort_complex(expected), rel=1e-10)
    f = np.geomspace(0.3, 40.0, 60)
    H = system.base_frf(f, lm.Kr[:, 0], lm.Cr[:, 0])
    assert np.abs(H[:, 0] - lm.frf(f, "body_disp")).max() < 1e-10 * np.abs(H[:, 0]).max()
    assert np.abs(H[:, 1] - lm.frf(f, "wheel_disp")).max() < 1e-10 * np.abs(H[:, 1]).max()
    force = system.frf(f, [1.0, 0.0])
    assert force == pytest.approx(system.frf(f)[:, :, 0], rel=1e-12)


@pytest.mark.parametrize("call, match", [
    (lambda: MDOF([[1.0, 0.0], [0.0, 0.0]], None, np.eye(2)), "M must be positive definite"),
    (lambda: MDOF(np.eye(2), None, [[1.0, 2.0], [0.0, 1.0]]), "K must be symmetric"),
    (lambda: MDOF(np.eye(2), -np.eye(2), np.eye(2)), "C must be positive semi-definite"),
    (lambda: MDOF(np.eye(2), None, np.eye(3)), r"K must have shape \(2, 2\)"),
    (lambda: MDOF(np.eye(2), None, np.eye(2), coordinates=("a",)), "coordinates must name 2"),
    (lambda: chain([1.0, -1.0], [1.0, 1.0]), "masses"),
    (lambda: MDOF(np.eye(2), None, np.eye(2)).forced_response([0.0, 0.1, 0.3], np.zeros((3, 2))), "uniformly"),
    (lambda: MDOF(np.eye(2), None, np.eye(2)).free_response([0.0, 1.0], [1.0], [0.0, 0.0]), "q0 must be 2"),
])
def test_bad_matrices_and_inputs_are_refused(call, match):
    """Asserts bad matrices and inputs raise ParameterError naming the problem."""
    with pytest.raises(vv.ParameterError, match=match):
        call()
