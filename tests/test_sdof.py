"""Tests of vv_mujoco.sdof against Example 66, direct integration of m x'' + c x' + k x = f, and known identities."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from vv_mujoco._checks import ParameterError
from vv_mujoco.sdof import (
    DAMPING_CLASSES,
    TRANSMISSIBILITY_KINDS,
    damping_class,
    free_response,
    log_decrement,
    step_metrics,
    step_response,
    transmissibility,
)

MASS = 1.5  # [kg]; any value, the closed forms depend on zeta and wn only
IVP = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-13}


def _oscillator(zeta, wn, force=lambda t: 0.0):
    """Return the right-hand side of m x'' + c x' + k x = force(t) in the state (x, x')."""
    k = MASS * wn**2
    c = 2.0 * zeta * MASS * wn

    def rhs(t, state):
        x, v = state
        return [v, (force(t) - c * v - k * x) / MASS]

    return rhs


# --- Example 66 -----------------------------------------------------------------------------------------------------


def test_step_metrics_reproduce_example_66():
    """Asserts that zeta = 0.3, wn = 1 rad/s gives Example 66's printed values to every printed digit."""
    metrics = step_metrics(0.3, 1.0)
    # Jazar & Marzbani (2024), Example 66, eqs. 6.588-6.590 (values as printed, F = 1).
    printed = {"rise_time": 1.966, "peak_time": 3.2933, "peak": 1.3723, "overshoot": 0.3723, "settling_time": 13.333}
    for name, value in printed.items():
        last_digit = 10.0 ** -len(str(value).split(".")[1])
        assert abs(metrics[name] - value) <= 0.5 * last_digit, name


# --- free response ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.0, 0.3, 1.0, 2.0, -0.1, -1.0, -1.5, 1.0 - 1e-12, 1.0 + 1e-12, -1.0 - 1e-12])
def test_free_response_matches_direct_integration(zeta):
    """Asserts that free_response equals solve_ivp of m x'' + c x' + k x = 0 to 1e-7 relative, in every regime."""
    wn, x0, v0 = 2.5, 0.03, -0.4
    t = np.linspace(0.0, 3.0, 301)
    ref = solve_ivp(_oscillator(zeta, wn), (0.0, t[-1]), [x0, v0], t_eval=t, **IVP).y[0]
    scale = abs(x0) + abs(v0) / wn
    assert np.all(np.abs(free_response(t, zeta, wn, x0, v0) - ref) <= 1e-7 * (np.abs(ref) + scale))


@pytest.mark.parametrize(
    ("zeta", "name"),
    [
        (0.0, "undamped"),
        (0.3, "underdamped"),
        (1.0, "critically damped"),
        (1.0 + 1e-12, "overdamped"),
        (5.0, "overdamped"),
        (-1e-9, "oscillatory unstable"),
        (-0.5, "oscillatory unstable"),
        (-1.0, "monotonically unstable"),
        (-3.0, "monotonically unstable"),
    ],
)
def test_damping_class_follows_example_40(zeta, name):
    """Asserts that damping_class names the regimes of Example 40, with zeta = -1 counted as monotonically unstable."""
    assert damping_class(zeta) == name
    assert name in DAMPING_CLASSES


# --- step response ---------------------------------------------------------------------------------------------------


def _step_simulation(zeta, wn, t_end, **options):
    """Simulate m x'' + c x' + k x = F from rest; return the solution with x normalized by F/k at evaluation."""
    force = 3.0  # [N]
    static = force / (MASS * wn**2)
    solution = solve_ivp(_oscillator(zeta, wn, lambda t: force), (0.0, t_end), [0.0, 0.0], **IVP, **options)
    return solution, static


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7, 1.0, 2.0])
def test_step_response_matches_direct_integration(zeta):
    """Asserts that step_response equals solve_ivp of m x'' + c x' + k x = F from rest, to 1e-8 of F/k."""
    wn = 5.0
    t = np.linspace(0.0, 4.0, 401)
    solution, static = _step_simulation(zeta, wn, t[-1], t_eval=t)
    np.testing.assert_allclose(step_response(t, zeta, wn), solution.y[0] / static, rtol=0.0, atol=1e-8)


def test_step_response_is_zero_before_the_step():
    """Asserts that the response is exactly 0 for t <= 0, where the step force of eq. 6.562 is still zero."""
    assert np.all(step_response([-2.0, -1e-3, 0.0], 0.3, 1.0) == 0.0)


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7])
def test_rise_and_peak_match_simulated_events(zeta):
    """Asserts that rise_time is the first crossing of F/k and peak_time, peak the first simulated maximum."""
    wn = 5.0
    metrics = step_metrics(zeta, wn)
    force = 3.0
    static = force / (MASS * wn**2)

    def crossing(t, state):
        return state[0] - static

    def turning(t, state):
        return state[1]

    crossing.direction = 1.0
    turning.direction = -1.0
    solution = solve_ivp(
        _oscillator(zeta, wn, lambda t: force), (0.0, 1.2 * metrics["peak_time"]), [0.0, 0.0],
        events=[crossing, turning], **IVP,
    )
    assert solution.t_events[0][0] == pytest.approx(metrics["rise_time"], rel=1e-8)
    assert solution.t_events[1][0] == pytest.approx(metrics["peak_time"], rel=1e-8)
    assert solution.y_events[1][0][0] / static == pytest.approx(metrics["peak"], rel=1e-9)
    assert solution.y_events[1][0][0] / static - 1.0 == pytest.approx(metrics["overshoot"], rel=1e-8)


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.6])
def test_settling_time_is_where_the_envelope_reaches_e_minus_4(zeta):
    """Asserts that the simulated error |x/(F/k) - 1| stays below e^-4/sqrt(1-zeta^2) after t_s and reaches it in
    the half damped period before t_s, i.e. t_s is four envelope time constants (eq. 6.585)."""
    wn = 2.0
    metrics = step_metrics(zeta, wn)
    half_period = math.pi / (wn * math.sqrt(1.0 - zeta**2))  # the error touches its envelope once per half period
    t = np.linspace(metrics["settling_time"] - half_period, metrics["settling_time"] + 6.0 * half_period, 8001)
    solution, static = _step_simulation(zeta, wn, t[-1], t_eval=t)
    error = np.abs(solution.y[0] / static - 1.0)
    band = math.exp(-4.0) / math.sqrt(1.0 - zeta**2)
    after = t >= metrics["settling_time"]
    assert error[after].max() <= band * (1.0 + 1e-6)
    assert error[~after].max() >= band * (1.0 - 1e-4)  # sampled maximum: 8001 points, error below 1e-4 relative


@pytest.mark.parametrize("zeta", [1.0, 1.5, 4.0])
def test_step_without_overshoot_rises_monotonically_below_one(zeta):
    """Asserts that for zeta >= 1 the simulated response rises monotonically and stays below F/k, as the documented
    rise_time = peak_time = inf, peak = 1, overshoot = 0 state."""
    wn = 2.0
    metrics = step_metrics(zeta, wn)
    t = np.linspace(0.0, 3.0 * metrics["settling_time"], 3001)
    solution, static = _step_simulation(zeta, wn, t[-1], t_eval=t)
    assert np.all(np.diff(solution.y[0]) > 0.0)
    assert np.all(solution.y[0] < static)
    assert (metrics["rise_time"], metrics["peak_time"], metrics["peak"], metrics["overshoot"]) == (
        math.inf, math.inf, 1.0, 0.0)


def test_critical_settling_time_leaves_five_e_minus_4():
    """Asserts that at zeta = 1 the simulated error at t_s = 4/wn is (1 + 4) e^-4, from x/(F/k) = 1 - e^-wt(1 + wt)."""
    wn = 2.0
    t_s = step_metrics(1.0, wn)["settling_time"]
    assert t_s == pytest.approx(4.0 / wn, rel=1e-15)
    solution, static = _step_simulation(1.0, wn, t_s, t_eval=[t_s])
    assert 1.0 - solution.y[0][-1] / static == pytest.approx(5.0 * math.exp(-4.0), rel=1e-8)


@pytest.mark.parametrize("zeta", [1.5, 3.0])
def test_overdamped_settling_time_is_four_dominant_time_constants(zeta):
    """Asserts that the simulated error of an overdamped step decays at the rate 4/t_s around t_s."""
    wn = 2.0
    t_s = step_metrics(zeta, wn)["settling_time"]
    solution, static = _step_simulation(zeta, wn, t_s, t_eval=[0.5 * t_s, t_s])
    error = 1.0 - solution.y[0] / static
    assert math.log(error[0] / error[1]) / (0.5 * t_s) == pytest.approx(4.0 / t_s, rel=1e-5)


# --- logarithmic decrement -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.6, -0.1])
def test_log_decrement_matches_simulated_peaks(zeta):
    """Asserts that ln(X_n / X_(n+1)) of successive simulated maxima equals log_decrement, exact for any damping."""
    wn = 3.0

    def turning(t, state):
        return state[1]

    turning.direction = -1.0
    solution = solve_ivp(_oscillator(zeta, wn), (0.0, 8.0), [0.0, 1.0], events=turning, **IVP)
    peaks = solution.y_events[0][:, 0]
    np.testing.assert_allclose(np.log(peaks[:-1] / peaks[1:]), log_decrement(zeta), rtol=1e-7)


def test_log_decrement_differs_from_the_book_approximation():
    """Asserts the exact 1.9760 at zeta = 0.3 against the book's eq. 2.6 approximation 2 pi zeta = 1.8850."""
    # Jazar & Marzbani (2024), eq. 2.6 (p. 20) gives the small-damping form delta = 2 pi zeta; exact is 2 pi zeta /
    # sqrt(1 - zeta^2), per full period.
    assert round(log_decrement(0.3), 4) == 1.9760
    assert round(2.0 * math.pi * 0.3, 4) == 1.8850


# --- frequency response ----------------------------------------------------------------------------------------------


@given(st.floats(min_value=0.0, max_value=50.0))
def test_base_transmissibility_is_one_at_root_two(zeta):
    """Asserts that |X/Y| = 1 at r = sqrt(2) for every damping ratio (the invariant point of base excitation)."""
    assert abs(transmissibility(math.sqrt(2.0), zeta, "base")) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.5, 0.7])
def test_forced_peak_location_and_height(zeta):
    """Asserts that max |X/(F/k)| lies at r = sqrt(1 - 2 zeta^2) with height 1/(2 zeta sqrt(1 - zeta^2))."""
    search = minimize_scalar(
        lambda r: -abs(transmissibility(r, zeta, "forced")), bounds=(0.0, 1.0), method="bounded",
        options={"xatol": 1e-12},
    )
    assert search.x == pytest.approx(math.sqrt(1.0 - 2.0 * zeta**2), abs=1e-6)
    assert -search.fun == pytest.approx(1.0 / (2.0 * zeta * math.sqrt(1.0 - zeta**2)), rel=1e-10)


def _base_motion(amplitude, omega):
    """Return y(t) and y'(t) of the base motion y = amplitude sin(omega t)."""
    return (lambda t: amplitude * math.sin(omega * t)), (lambda t: amplitude * omega * math.cos(omega * t))


def _one_mass_dwell(kind, zeta, wn, omega):
    """Simulate one sine dwell of the single-mass system of ``kind``; return (rhs, output(t, state), input scale)."""
    k = MASS * wn**2
    c = 2.0 * zeta * MASS * wn
    if kind in ("forced", "eccentric"):
        amplitude = 0.7 if kind == "forced" else 0.01 * omega**2  # F [N], or m_e e omega^2 with m_e e = 0.01 kg m
        scale = 0.7 / k if kind == "forced" else 0.01 / MASS
        return _oscillator(zeta, wn, lambda t: amplitude * math.sin(omega * t)), (lambda t, s: s[0]), scale
    y, dy = _base_motion(0.02, omega)

    def rhs(t, s):
        return [s[1], -(c * (s[1] - dy(t)) + k * (s[0] - y(t))) / MASS]

    outputs = {
        "base": (lambda t, s: s[0], 0.02),
        "base_relative": (lambda t, s: s[0] - y(t), 0.02),
        "base_accel": (lambda t, s: rhs(t, s)[1], wn**2 * 0.02),
    }
    return rhs, *outputs[kind]


def _fit_phasor(t, signal, omega):
    """Fit signal = a sin(omega t) + b cos(omega t) by least squares; return the phasor a + i b."""
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t)])
    (a, b), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return a + 1j * b


def _settled_window(decay_rate, omega):
    """Return evaluation times of three forcing periods after the transient has decayed by e^-30."""
    start = 30.0 / decay_rate
    return np.linspace(start, start + 3.0 * 2.0 * math.pi / omega, 601)


@pytest.mark.parametrize(("zeta", "r"), [(0.1, 0.7), (0.35, 1.8)])
@pytest.mark.parametrize("kind", ["forced", "base", "base_relative", "base_accel", "eccentric"])
def test_transmissibility_matches_sine_dwell(kind, zeta, r):
    """Asserts that the amplitude and phase fitted to a settled simulated sine dwell equal transmissibility."""
    wn = 2.0 * math.pi
    omega = r * wn
    rhs, output, scale = _one_mass_dwell(kind, zeta, wn, omega)
    t = _settled_window(zeta * wn, omega)
    solution = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0], t_eval=t, **IVP)
    signal = np.array([output(ti, si) for ti, si in zip(t, solution.y.T)])
    measured = _fit_phasor(t, signal, omega) / scale
    assert measured == pytest.approx(transmissibility(r, zeta, kind), rel=1e-6)


@pytest.mark.parametrize(("zeta", "r", "mass_ratio"), [(0.1, 0.7, 0.4), (0.1, 1.18, 0.4), (0.35, 1.8, 2.5)])
def test_eccentric_base_matches_two_mass_simulation(zeta, r, mass_ratio):
    """Asserts that the relative motion z = x - y of the two-mass system of eqs. 5.184-5.185 (free base m_b carrying
    the unbalance m_e e) equals transmissibility(..., "eccentric_base") times m_e e / (m + m_b)."""
    wn = 2.0 * math.pi
    omega = r * wn
    k = MASS * wn**2
    c = 2.0 * zeta * MASS * wn
    base_mass = MASS / mass_ratio
    unbalance = 0.01  # m_e e [kg m]

    def rhs(t, s):
        x, v, y, w = s
        spring = c * (v - w) + k * (x - y)
        return [v, -spring / MASS, w, (spring - unbalance * omega**2 * math.sin(omega * t)) / base_mass]

    drift = unbalance * omega / (MASS + base_mass)  # start with zero mean momentum so the pair does not drift away
    t = _settled_window(zeta * wn * (1.0 + mass_ratio), omega)  # z decays at c/(2 mu) = zeta wn (1 + m/m_b)
    solution = solve_ivp(rhs, (0.0, t[-1]), [0.0, drift, 0.0, drift], t_eval=t, **IVP)
    measured = _fit_phasor(t, solution.y[0] - solution.y[2], omega) / (unbalance / (MASS + base_mass))
    assert measured == pytest.approx(transmissibility(r, zeta, "eccentric_base", mass_ratio=mass_ratio), rel=1e-6)


def test_eccentric_base_on_an_immovable_base_is_eccentric():
    """Asserts that mass_ratio = m/m_b = 0 (infinitely heavy base) reduces eccentric_base to the eccentric response."""
    r = np.linspace(0.0, 3.0, 31)
    np.testing.assert_allclose(
        transmissibility(r, 0.2, "eccentric_base", mass_ratio=0.0), transmissibility(r, 0.2, "eccentric"), rtol=1e-15
    )


def test_transmissibility_keeps_the_shape_of_r():
    """Asserts that transmissibility is vectorized: a (2, 3) array of ratios gives a (2, 3) complex array."""
    response = transmissibility(np.ones((2, 3)), 0.2, "base")
    assert response.shape == (2, 3)
    assert np.iscomplexobj(response)


# --- input validation ------------------------------------------------------------------------------------------------


def test_unknown_kind_lists_the_allowed_kinds():
    """Asserts that an unknown kind raises ParameterError naming 'kind' and every allowed kind."""
    with pytest.raises(ParameterError, match="^kind ") as caught:
        transmissibility(1.0, 0.1, "road")
    assert all(name in str(caught.value) for name in TRANSMISSIBILITY_KINDS)


@pytest.mark.parametrize(
    ("kind", "mass_ratio", "match"),
    [("eccentric_base", None, "^mass_ratio .*required"), ("forced", 0.5, "^mass_ratio applies only")],
)
def test_mass_ratio_only_with_eccentric_base(kind, mass_ratio, match):
    """Asserts that mass_ratio is required by 'eccentric_base' and refused by the other kinds."""
    with pytest.raises(ParameterError, match=match):
        transmissibility(1.0, 0.1, kind, mass_ratio=mass_ratio)


_NOT_A_NUMBER = st.sampled_from([math.nan, math.inf, -math.inf, None, "abc", True, [0.1, 0.2], 1j])
_NOT_AN_ARRAY = st.sampled_from([math.nan, math.inf, [0.1, math.nan], [0.2, -math.inf], None, "abc", [True], 1j])
_NON_POSITIVE = st.floats(max_value=0.0)
_NEGATIVE = st.floats(max_value=0.0, exclude_max=True)

_FREE = {"t": [0.0, 1.0], "zeta": 0.3, "wn": 2.0, "x0": 0.1, "v0": 0.0}
_STEP = {"t": [0.0, 1.0], "zeta": 0.3, "wn": 2.0}
_FORCED = {"r": [0.5, 1.0], "zeta": 0.2, "kind": "forced"}
_ECCENTRIC_BASE = {"r": [0.5, 1.0], "zeta": 0.2, "kind": "eccentric_base", "mass_ratio": 0.5}
_UNKNOWN_KIND = st.text().filter(lambda kind: kind not in TRANSMISSIBILITY_KINDS)
_OUTSIDE_UNIT_INTERVAL = st.floats(min_value=1.0) | st.floats(max_value=-1.0)

# (function, valid keyword arguments, field, strategy of invalid values for that field)
_INVALID = [
    (free_response, _FREE, "t", _NOT_AN_ARRAY | _NEGATIVE),
    (free_response, _FREE, "zeta", _NOT_A_NUMBER),
    (free_response, _FREE, "wn", _NOT_A_NUMBER | _NON_POSITIVE),
    (free_response, _FREE, "x0", _NOT_A_NUMBER),
    (free_response, _FREE, "v0", _NOT_A_NUMBER),
    (step_response, _STEP, "t", _NOT_AN_ARRAY),
    (step_response, _STEP, "zeta", _NOT_A_NUMBER),
    (step_response, _STEP, "wn", _NOT_A_NUMBER | _NON_POSITIVE),
    (step_metrics, {"zeta": 0.3, "wn": 2.0}, "zeta", _NOT_A_NUMBER | _NON_POSITIVE),
    (step_metrics, {"zeta": 0.3, "wn": 2.0}, "wn", _NOT_A_NUMBER | _NON_POSITIVE),
    (transmissibility, _FORCED, "r", _NOT_AN_ARRAY | _NEGATIVE),
    (transmissibility, _FORCED, "zeta", _NOT_A_NUMBER | _NEGATIVE),
    (transmissibility, _FORCED, "kind", _NOT_A_NUMBER | _UNKNOWN_KIND),
    (transmissibility, _ECCENTRIC_BASE, "mass_ratio", _NOT_A_NUMBER | _NEGATIVE),
    (log_decrement, {"zeta": 0.3}, "zeta", _NOT_A_NUMBER | _OUTSIDE_UNIT_INTERVAL),
    (damping_class, {"zeta": 0.3}, "zeta", _NOT_A_NUMBER),
]


@settings(max_examples=300, deadline=None)
@given(data=st.data())
def test_invalid_inputs_raise_parameter_error_naming_the_field(data):
    """Asserts that NaN, inf, non-numbers and out-of-range values raise ParameterError whose message starts with the
    offending field's name."""
    function, arguments, field, invalid = data.draw(st.sampled_from(_INVALID), label="case")
    value = data.draw(invalid, label=field)
    with pytest.raises(ParameterError, match=rf"^{field}(\[[\d, ]+\])? "):
        function(**{**arguments, field: value})


def test_module_does_not_import_mujoco():
    """Asserts that importing vv_mujoco.sdof in a fresh interpreter leaves mujoco unimported."""
    code = "import sys, vv_mujoco.sdof; sys.exit('mujoco' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0
