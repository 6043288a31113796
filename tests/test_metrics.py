"""Tests of vv_mujoco.metrics against the standards' printed tables, closed forms and hand-made arrays.

References are typed in here with their source; none is computed by the module under test. The analog weighting
formula used as a dense reference (``_iso_formula``) is written out again below, in ISO's ratio form, from
ISO 2631-1:1997 Annex A (identical to ISO 8041-1:2017 Formulae 1-5).
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.signal

from vv_mujoco._checks import ParameterError
from vv_mujoco.metrics.weighting import ChunkFilter
from vv_mujoco.metrics import (
    COMFORT_MULTIPLIERS,
    HEALTH_MULTIPLIERS,
    a_v,
    a_w,
    actuator_energy,
    actuator_power,
    bump_stop_engagements,
    comfort_class,
    comfort_reactions,
    crest_factor,
    dynamic_tire_load,
    mean_power,
    mtvv,
    ride_metrics,
    running_rms,
    separation_fraction,
    travel_rms,
    travel_use,
    vdv,
    weighted,
    weighting_magnitude,
    weighting_response,
    weighting_sos,
)

# --- reference data --------------------------------------------------------------------------------------------------

# ISO 8041-1:2017 Annex B, Tables B.8 (Wk), B.3 (Wd), B.5 (Wf): design-goal factors at the exact one-third-octave
# centres 10^(n/10) Hz, 4 significant figures. Transcribed from jmrplens/phonometry
# tests/reference_data/vibration.py (ISO8041_1_ANNEX_B_FACTORS, "cross-validated against the printed dB column").
ANNEX_B = {
    "k": dict(zip(range(-10, 27), (
        0.03121, 0.04931, 0.07756, 0.1207, 0.1832, 0.2644, 0.3504, 0.4188, 0.4588, 0.4767, 0.4825, 0.4846, 0.4935,
        0.5308, 0.6335, 0.8071, 0.9648, 1.039, 1.054, 1.037, 0.9884, 0.8989, 0.7743, 0.6373, 0.5103, 0.4031, 0.316,
        0.2451, 0.1857, 0.1339, 0.08873, 0.05311, 0.02922, 0.01528, 0.007795, 0.003935, 0.001978))),
    "d": dict(zip(range(-10, 27), (
        0.06242, 0.09867, 0.1553, 0.242, 0.3682, 0.533, 0.7097, 0.854, 0.9443, 0.9914, 1.011, 1.007, 0.9707, 0.8913,
        0.7733, 0.6398, 0.5143, 0.4081, 0.3226, 0.255, 0.2017, 0.1597, 0.1266, 0.1004, 0.07958, 0.06299, 0.04965,
        0.03872, 0.02946, 0.0213, 0.01414, 0.008478, 0.004668, 0.002442, 0.001246, 0.0006293, 0.0003164))),
    "f": dict(zip(range(-17, 4), (
        0.02407, 0.03803, 0.06021, 0.09619, 0.1575, 0.2675, 0.4537, 0.6951, 0.9, 1.004, 0.9928, 0.8501, 0.6149,
        0.3884, 0.2225, 0.1157, 0.05434, 0.02352, 0.009705, 0.003916, 0.001566))),
}
# Spot rows of the same Annex B (Tables B.1 Wb, B.2 Wc, B.4 We, B.7 Wj), same source.
ANNEX_B_OTHERS = {
    "b": {-10: 0.02494, 0: 0.3853, 8: 1.054, 20: 0.1154, 26: 0.002591},
    "c": {-10: 0.06238, 0: 0.991, 8: 0.9739, 20: 0.05665},
    "e": {-10: 0.06252, 0: 0.8798, 9: 0.1263, 20: 0.007071},
    "j": {-10: 0.03099, 0: 0.4844, 8: 0.947, 9: 1.016, 20: 0.7075, 26: 0.06297},
}
# ISO 2631-1:1997 Table 3, Wk x 1000 at the NOMINAL band frequencies 0.5-80 Hz, 3 significant figures, as
# transcribed identically in several public codes (code-search hits 34140750077, 70254740123, 39683989109; repositories
# not named). The 1997 table evaluates the formula at the nominal frequencies, not at 10^(n/10).
ISO2631_TABLE3_WK = {
    0.5: 418, 0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531, 2.5: 631, 3.15: 804, 4.0: 967,
    5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 12.5: 902, 16.0: 768, 20.0: 636, 25.0: 513, 31.5: 405, 40.0: 314,
    50.0: 246, 63.0: 186, 80.0: 132,
}
# Weighting factors of the ISO 2631-1 Annex A formulae, evaluated independently of the package at the exact
# one-third-octave centres 10^(n/10) Hz (n in the key), 3 significant figures (they agree with the ISO 8041-1
# Annex B values listed under the nominal labels, e.g. 1.054 for Wk at 6.3 Hz).
EXACT_CENTRE_FACTORS = {
    "k": {-3: 0.419, 0: 0.482, 3: 0.531, 6: 0.965, 7: 1.039, 8: 1.054, 9: 1.037, 10: 0.988, 11: 0.899, 12: 0.774,
          13: 0.637, 15: 0.403, 17: 0.245, 19: 0.134},
    "d": {-3: 0.854, 0: 1.011, 1: 1.007, 3: 0.891, 6: 0.514, 9: 0.255, 12: 0.127},
}
# ISO 2631-1 Table A.1 parameters: f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K; inf collapses a stage.
INF = math.inf
ISO_PARAMETERS = {
    "k": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "d": (0.4, 100.0, 2.0, 2.0, 0.63, INF, 0.0, INF, 0.0, 1.0),
    "f": (0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0),
}


def _iso_formula(f, name):
    """|H| written out from ISO 2631-1 Annex A, stage by stage in the standard's own form."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, k = ISO_PARAMETERS[name]
    s = 2j * np.pi * np.asarray(f, dtype=float)

    def w(fi):
        return 2.0 * np.pi * fi

    q1 = q2 = 1.0 / math.sqrt(2.0)
    hh = 1.0 / (1.0 + w(f1) / (q1 * s) + (w(f1) / s) ** 2)
    hl = 1.0 / (1.0 + s / (q2 * w(f2)) + (s / w(f2)) ** 2)
    ht = k * (1.0 + (0.0 if f3 == INF else s / w(f3))) / (1.0 + s / (q4 * w(f4)) + (s / w(f4)) ** 2)
    hs = 1.0 if f5 == INF else ((1.0 + s / (q5 * w(f5)) + (s / w(f5)) ** 2)
                                / (1.0 + s / (q6 * w(f6)) + (s / w(f6)) ** 2) * (w(f5) / w(f6)) ** 2)
    return np.abs(hh * hl * ht * hs)


def _centre(n):
    return 10.0 ** (n / 10.0)


def _sine(freq_hz, amplitude, fs, duration):
    t = np.arange(round(duration * fs)) / fs
    return amplitude * np.sin(2.0 * np.pi * freq_hz * t)


# --- analog weighting ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["k", "d", "f"])
def test_weighting_magnitude_matches_iso8041_annex_b_table(name):
    """Asserts that |W| at every Annex B band centre equals the printed factor within 0.5 %."""
    bands = ANNEX_B[name]
    f = np.array([_centre(n) for n in bands])
    error = np.abs(weighting_magnitude(f, name) / np.array(list(bands.values())) - 1.0)
    assert error.max() < 0.005, f"worst {error.max():.2%} at {f[error.argmax()]:.4g} Hz"


@pytest.mark.parametrize("name", sorted(ANNEX_B_OTHERS))
def test_other_weightings_match_iso8041_annex_b_rows(name):
    """Asserts that Wb, Wc, We and Wj equal their Annex B spot rows within 0.5 %."""
    for n, factor in ANNEX_B_OTHERS[name].items():
        assert weighting_magnitude(_centre(n), name) == pytest.approx(factor, rel=0.005), n


def test_wk_matches_iso2631_table3_at_nominal_frequencies():
    """Asserts that |Wk| at the nominal frequencies equals ISO 2631-1:1997 Table 3 within 0.5 %."""
    f = np.array(list(ISO2631_TABLE3_WK))
    table = np.array(list(ISO2631_TABLE3_WK.values())) / 1000.0
    assert np.abs(weighting_magnitude(f, "k") / table - 1.0).max() < 0.005


@pytest.mark.parametrize("name", ["k", "d"])
def test_weighting_magnitude_matches_factors_at_exact_centres(name):
    """Asserts that |W| equals the independently evaluated factors within 0.5 % at 10^(n/10) Hz."""
    for n, factor in EXACT_CENTRE_FACTORS[name].items():
        assert weighting_magnitude(_centre(n), name) == pytest.approx(factor, rel=0.005), n


def test_weighting_names_accept_the_w_prefix_and_give_the_same_response():
    """Asserts that "Wk", "wk" and "k" name the same weighting."""
    f = np.geomspace(0.1, 100.0, 7)
    assert np.array_equal(weighting_response(f, "Wk"), weighting_response(f, "k"))
    assert np.array_equal(weighting_magnitude(f, "wd"), weighting_magnitude(f, "d"))


# --- digital filters -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "band"), [("k", (0.5, 80.0)), ("d", (0.5, 80.0)), ("f", (0.02, 2.0))])
@pytest.mark.parametrize("fs", [250.0, 1000.0, 4000.0])
def test_digital_filter_response_matches_analog_formula(name, band, fs):
    """Asserts that sosfreqz of the filter equals the ISO formula's |W| within 1 % over the band (fs = 250 Hz-4 kHz)."""
    f = np.geomspace(*band, 500)
    _, h = scipy.signal.sosfreqz(weighting_sos(fs, name), worN=f, fs=fs)
    error = np.abs(np.abs(h) / _iso_formula(f, name) - 1.0)
    assert error.max() < 0.01, f"worst {error.max():.2%} at {f[error.argmax()]:.3g} Hz"


@pytest.mark.parametrize("name", ["k", "d", "f"])
def test_digital_filter_matches_annex_b_table_at_1khz(name):
    """Asserts that the 1 kHz filter's gain at each Annex B centre in 0.5-80 Hz (Wf: all) is within 1 % of the table."""
    bands = {n: v for n, v in ANNEX_B[name].items() if name == "f" or 0.5 <= _centre(n) <= 80.0}
    f = np.array([_centre(n) for n in bands])
    _, h = scipy.signal.sosfreqz(weighting_sos(1000.0, name), worN=f, fs=1000.0)
    assert np.abs(np.abs(h) / np.array(list(bands.values())) - 1.0).max() < 0.01


@pytest.mark.parametrize("name", ["k", "d", "f", "c", "e", "j", "b"])
@pytest.mark.parametrize("fs", [250.0, 1000.0, 20000.0])
def test_digital_filter_is_stable_and_blocks_dc(name, fs):
    """Asserts that every pole lies inside the unit circle and the DC gain is zero (the high-pass zeros at z = 1)."""
    sos = weighting_sos(fs, name)
    for section in sos:
        assert np.all(np.abs(np.roots(section[3:])) < 1.0)
    _, h0 = scipy.signal.sosfreqz(sos, worN=[0.0], fs=fs)
    assert abs(h0[0]) < 1e-12


@pytest.mark.parametrize(("name", "n"), [("k", -3), ("k", 0), ("k", 4), ("k", 8), ("k", 12), ("k", 16), ("k", 19),
                                         ("d", -3), ("d", 0), ("d", 6), ("d", 12), ("d", 19)])
def test_a_w_of_sine_equals_rms_times_annex_b_factor(name, n):
    """Asserts that a_w of A sin(2 pi f t) at fs = 1 kHz equals A/sqrt(2) |W(f)| (Annex B) within 1 % after 8 s."""
    amplitude, f = 1.7, _centre(n)
    value = a_w(_sine(f, amplitude, 1000.0, 20.0), 1000.0, name, skip=8.0)
    assert value == pytest.approx(amplitude / math.sqrt(2.0) * ANNEX_B[name][n], rel=0.01)


def test_weighted_filters_each_column_of_a_2d_signal():
    """Asserts that weighted() on an (nt, 2) array equals weighted() of each column."""
    fs = 500.0
    x = np.stack([_sine(3.0, 1.0, fs, 4.0), _sine(20.0, 0.5, fs, 4.0)], axis=1)
    both = weighted(x, fs, "k")
    assert np.allclose(both[:, 0], weighted(x[:, 0], fs, "k"))
    assert np.allclose(both[:, 1], weighted(x[:, 1], fs, "k"))


@pytest.mark.parametrize("steps", [1, 10, 16])
def test_chunk_filter_steps_like_sosfilt_from_rest(steps):
    """Asserts that ChunkFilter, advanced ``steps`` samples per matrix product, gives scipy.signal.sosfilt's output
    of the same Wk filter from rest, to 1e-10 of the output scale (the block matrix holds powers of the filter's
    state matrix, whose rounding reaches a few 1e-12)."""
    sos = weighting_sos(4000.0, "k")
    chunk = ChunkFilter(sos, steps)
    u = np.random.default_rng(3).standard_normal(160 * steps)
    state, out = np.zeros(chunk.order), []
    for block in u.reshape(-1, steps):
        y = chunk.matrix @ np.concatenate([block, state])
        out.append(y[:steps])
        state = y[steps:]
    expected = scipy.signal.sosfilt(sos, u)
    np.testing.assert_allclose(np.concatenate(out), expected, rtol=0, atol=1e-10 * np.abs(expected).max())


# --- comfort metrics -------------------------------------------------------------------------------------------------


def test_vdv_of_sine_equals_closed_form():
    """Asserts that VDV of A sin over whole periods equals A (3T/8)^(1/4), from integral sin^4 = 3T/8."""
    amplitude, duration = 1.3, 4.0
    value = vdv(_sine(5.0, amplitude, 1000.0, duration), 1000.0, None)
    assert value == pytest.approx(amplitude * (3.0 * duration / 8.0) ** 0.25, rel=1e-9)


def test_weighted_vdv_of_sine_equals_closed_form_times_table_factor():
    """Asserts that VDV of an 8 Hz sine with Wk is A |Wk(8)| (3T/8)^(1/4) (ISO 2631-1 Table 3: 1.036) within 1 %."""
    amplitude, fs = 2.0, 1000.0
    value = vdv(_sine(8.0, amplitude, fs, 18.0), fs, "k", skip=8.0)
    assert value == pytest.approx(amplitude * 1.036 * (3.0 * 10.0 / 8.0) ** 0.25, rel=0.01)


@pytest.mark.parametrize("method", ["linear", "exponential"])
def test_mtvv_of_steady_sine_equals_weighted_rms(method):
    """Asserts that MTVV (tau = 1 s) of a steady 8 Hz sine equals A/sqrt(2) |Wk(8 Hz)| (Table 3: 1.036) within 1 %."""
    amplitude, fs = 0.9, 1000.0
    value = mtvv(_sine(8.0, amplitude, fs, 15.0), fs, "k", method=method, skip=8.0)
    assert value == pytest.approx(amplitude / math.sqrt(2.0) * 1.036, rel=0.01)


def test_burst_metrics_match_closed_forms():
    """Asserts the closed forms of a 1 s sine burst in a 10 s record: a_w, MTVV, VDV and crest factor."""
    fs, amplitude, record = 1000.0, 2.0, 10.0
    x = np.zeros(round(record * fs))
    x[2000:3000] = _sine(10.0, amplitude, fs, 1.0)  # 100 samples per period: the peaks are sampled
    assert a_w(x, fs, None) == pytest.approx(amplitude / math.sqrt(2.0) / math.sqrt(record), rel=1e-9)
    assert mtvv(x, fs, None) == pytest.approx(amplitude / math.sqrt(2.0), rel=1e-9)
    assert vdv(x, fs, None) == pytest.approx(amplitude * (3.0 / 8.0) ** 0.25, rel=1e-9)
    assert crest_factor(x, fs, None) == pytest.approx(math.sqrt(2.0 * record), rel=1e-6)


def test_crest_factor_of_sine_is_root_two():
    """Asserts that a sine has crest factor sqrt(2): exactly when sampled at its peaks, within 0.1 % after Wk."""
    fs = 1000.0
    assert crest_factor(_sine(10.0, 3.0, fs, 2.0), fs, None) == pytest.approx(math.sqrt(2.0), rel=1e-9)
    assert crest_factor(_sine(6.3, 3.0, fs, 16.0), fs, "k", skip=8.0) == pytest.approx(math.sqrt(2.0), rel=1e-3)


def test_linear_running_rms_equals_direct_window_average():
    """Asserts that the linear running r.m.s. equals sqrt(sum of the last tau*fs squares / (tau*fs)) at each sample."""
    rng = np.random.default_rng(7)
    fs, tau = 250.0, 0.2
    x = rng.normal(size=400)
    n = round(tau * fs)
    direct = [math.sqrt(np.sum(x[max(0, i - n + 1):i + 1] ** 2) / n) for i in range(x.size)]
    assert np.allclose(running_rms(x, fs, None, tau=tau), direct, rtol=1e-10)


@pytest.mark.parametrize(
    ("method", "tau", "printed", "tolerance"),
    [  # ISO 8041-1:2017 Table 10 (linear) and Table 11 (exponential), via phonometry reference_data/vibration.py
        ("linear", 0.125, 0.124, 0.005), ("linear", 1.0, 0.99, 0.05), ("linear", 8.0, 7.92, 0.2),
        ("exponential", 0.125, 0.58, 0.03), ("exponential", 1.0, 4.61, 0.25), ("exponential", 8.0, 36.8, 2.0),
    ],
)
def test_running_rms_decay_time_matches_iso8041(method, tau, printed, tolerance):
    """Asserts the time for the running r.m.s. to fall to 10 % after a steady sine stops (ISO 8041-1 Tables 10, 11)."""
    fs, on, off = 1000.0, max(10.0, 10.0 * tau), 2.0 + 6.0 * tau
    x = np.concatenate([_sine(40.0, 1.0, fs, on), np.zeros(round(off * fs))])
    r = running_rms(x, fs, None, tau=tau, method=method)
    stop = round(on * fs)
    below = np.nonzero(r[stop:] < 0.1 / math.sqrt(2.0))[0]
    assert below.size and abs(below[0] / fs - printed) <= tolerance


def test_vector_sum_uses_axis_multipliers():
    """Asserts that a_v = sqrt(sum (k a)^2) with comfort (1, 1, 1) and health (1.4, 1.4, 1) multipliers."""
    assert COMFORT_MULTIPLIERS == (1.0, 1.0, 1.0) and HEALTH_MULTIPLIERS == (1.4, 1.4, 1.0)
    assert a_v(0.3, 0.4, 1.2) == pytest.approx(1.3, rel=1e-12)
    assert a_v(0.3, 0.4, 1.2, k=HEALTH_MULTIPLIERS) == pytest.approx(math.sqrt(0.42**2 + 0.56**2 + 1.2**2), rel=1e-12)


# ISO 2631-1:1997 Annex C.2.3, typed in: the standard's overlapping ranges [m/s^2].
ANNEX_C = [("not uncomfortable", None, 0.315), ("a little uncomfortable", 0.315, 0.63),
           ("fairly uncomfortable", 0.5, 1.0), ("uncomfortable", 0.8, 1.6), ("very uncomfortable", 1.25, 2.5),
           ("extremely uncomfortable", 2.0, None)]


def test_comfort_reactions_are_exactly_the_annex_c_ranges_holding_the_value():
    """Asserts that comfort_reactions lists every Annex C reaction whose range holds a_w, and no other."""
    for value in np.round(np.arange(0.0, 3.2, 0.005), 3):
        expected = tuple(label for label, low, high in ANNEX_C
                         if (low is None and value < high) or (high is None and value > low)
                         or (low is not None and high is not None and low <= value <= high))
        assert comfort_reactions(value) == expected, value


@pytest.mark.parametrize(("value", "expected"), [
    (0.0, ("not uncomfortable",)), (0.3149, ("not uncomfortable",)), (0.315, ("a little uncomfortable",)),
    (0.55, ("a little uncomfortable", "fairly uncomfortable")), (2.0, ("very uncomfortable",)),
    (2.01, ("very uncomfortable", "extremely uncomfortable")), (2.6, ("extremely uncomfortable",)),
])
def test_comfort_reactions_at_boundaries(value, expected):
    """Asserts the Annex C reactions at and around the boundaries: < 0.315 not, > 2 (not 2.5) extremely."""
    assert comfort_reactions(value) == expected


@pytest.mark.parametrize(("value", "expected"), [
    (0.2, "not uncomfortable"), (0.3149, "not uncomfortable"), (0.315, "a little uncomfortable"),
    (0.499, "a little uncomfortable"), (0.5, "fairly uncomfortable"), (0.8, "uncomfortable"),
    (1.249, "uncomfortable"), (1.25, "very uncomfortable"), (2.0, "very uncomfortable"),
    (2.0001, "extremely uncomfortable"), (5.0, "extremely uncomfortable"),
])
def test_comfort_class_is_the_most_severe_annex_c_reaction(value, expected):
    """Asserts the disjoint classes at the standard's lower range limits 0.315, 0.5, 0.8, 1.25 and > 2 m/s^2."""
    assert comfort_class(value) == expected


# --- suspension, tire and actuator metrics ---------------------------------------------------------------------------

TRAVEL = np.array([[0.01, -0.02], [-0.03, 0.0], [0.02, 0.04], [0.0, -0.01]])  # [m]


def test_travel_rms_and_use_on_hand_made_travel():
    """Asserts r.m.s. travel and max|travel|/limit per corner for a 4-sample record."""
    assert np.allclose(travel_rms(TRAVEL), [math.sqrt(14e-4 / 4), math.sqrt(21e-4 / 4)], rtol=1e-12)
    assert np.allclose(travel_use(TRAVEL, 0.05), [0.6, 0.8], rtol=1e-12)
    assert np.allclose(travel_use(TRAVEL, [0.03, 0.08]), [1.0, 0.5], rtol=1e-12)
    assert travel_use(TRAVEL[:, 0], 0.06) == pytest.approx(0.5, rel=1e-12)


def test_bump_stop_engagements_count_entries_not_samples():
    """Asserts that each run beyond a limit counts once, the limit itself is not beyond, and compression is -travel."""
    travel = np.array([0.0, -0.03, -0.05, -0.04, -0.06, -0.06, 0.0, 0.05, 0.07, 0.06, 0.02])
    assert bump_stop_engagements(travel, compression=0.04) == 2  # samples 2 and 4-5; -0.04 is at, not beyond
    assert bump_stop_engagements(travel, rebound=0.06) == 1  # sample 8; 0.06 at sample 9 is not beyond
    assert bump_stop_engagements(travel, compression=0.04, rebound=0.06) == 3
    assert bump_stop_engagements(np.array([-0.05, -0.05, 0.0, -0.05]), compression=0.04) == 2  # starts engaged
    two = np.stack([travel, -travel], axis=1)
    assert list(bump_stop_engagements(two, compression=0.04)) == [2, 1]


def test_dynamic_tire_load_is_rms_about_static_over_static():
    """Asserts RMS(F - F_static)/F_static per corner on hand-made forces."""
    force = np.array([[3300.0, 2500.0], [2700.0, 3000.0], [3300.0, 2500.0], [2700.0, 2000.0]])
    assert np.allclose(dynamic_tire_load(force, [3000.0, 2500.0]), [0.1, math.sqrt(0.5 * 500.0**2) / 2500.0])
    assert dynamic_tire_load(force[:, 0], 3000.0) == pytest.approx(0.1, rel=1e-12)


def test_separation_fraction_counts_samples_out_of_contact():
    """Asserts the fraction of samples with in_contact False, per corner; 0/1 integers are accepted."""
    contact = np.array([[True, True], [False, True], [False, True], [True, False]])
    assert np.allclose(separation_fraction(contact), [0.5, 0.25])
    assert separation_fraction([1, 0, 1, 1, 1]) == pytest.approx(0.2)


def test_actuator_power_parts_and_energy():
    """Asserts P = F v and its net, positive and absorbed means and energies on a hand-made record."""
    force, rate, fs = np.array([100.0, -100.0, 50.0, 0.0]), np.array([0.1, 0.2, -0.2, 0.3]), 100.0
    assert np.allclose(actuator_power(force, rate), [10.0, -20.0, -10.0, 0.0])
    assert mean_power(force, rate, part="net") == pytest.approx(-5.0)
    assert mean_power(force, rate) == pytest.approx(2.5)  # positive part, the default
    assert mean_power(force, rate, part="absorbed") == pytest.approx(7.5)
    assert actuator_energy(force, rate, fs) == pytest.approx(0.1)
    assert actuator_energy(force, rate, fs, part="absorbed") == pytest.approx(0.3)
    assert actuator_energy(force, rate, fs, part="net") == pytest.approx(-0.2)


# --- ride_metrics ----------------------------------------------------------------------------------------------------


def _record(fs=1000.0, duration=14.0, amplitude=1.5, rate=True):
    """Two corners "fl", "fr": an 8 Hz body sine, 1 Hz travel 20 mm, a damper-like actuator F = 800 v."""
    t = np.arange(round(duration * fs)) / fs
    travel = np.stack([0.02 * np.sin(2 * np.pi * t), np.where(np.sin(2 * np.pi * 0.5 * t) > 0.99, -0.05, 0.0)], axis=1)
    travel_rate = np.stack([0.02 * 2 * np.pi * np.cos(2 * np.pi * t), np.zeros_like(t)], axis=1)
    static = np.array([3000.0, 2500.0])
    tire = static + np.stack([300.0 * np.sin(2 * np.pi * 2 * t), np.zeros_like(t)], axis=1)
    contact = np.ones((t.size, 2), dtype=bool)
    contact[: t.size // 4, 1] = False
    record = SimpleNamespace(t=t, corners=("fl", "fr"), body_accel=amplitude * np.sin(2 * np.pi * 8.0 * t),
                             suspension_travel=travel, tire_force=tire, static_tire_force=static,
                             in_contact=contact, actuator_force=-800.0 * travel_rate)
    if rate:
        record.suspension_rate = travel_rate
    return record


def test_ride_metrics_reproduces_closed_forms_per_corner():
    """Asserts ride_metrics' values on a hand-made two-corner record with known answers."""
    skip = 8.0
    m = ride_metrics(_record(), travel_limit=0.04, compression_limit=0.04, rebound_limit=0.03, skip=skip)
    assert all(isinstance(v, float) for v in m.values())
    wk8 = 1.036  # ISO 2631-1 Table 3, 8 Hz
    assert m["a_w"] == pytest.approx(1.5 / math.sqrt(2) * wk8, rel=0.01)
    assert m["mtvv"] == pytest.approx(1.5 / math.sqrt(2) * wk8, rel=0.01)
    assert m["vdv"] == pytest.approx(1.5 * wk8 * (3 * 6.0 / 8) ** 0.25, rel=0.01)
    assert m["crest_factor"] == pytest.approx(math.sqrt(2), rel=1e-3)
    assert m["accel_rms"] == pytest.approx(1.5 / math.sqrt(2), rel=1e-6)  # unweighted: 8 Hz sine, whole periods
    assert m["travel_rms_fl"] == pytest.approx(0.02 / math.sqrt(2), rel=1e-6)
    assert m["travel_use_fl"] == pytest.approx(0.5, rel=1e-6) and m["travel_use_fr"] == pytest.approx(1.25)
    assert m["dynamic_tire_load_fl"] == pytest.approx(300 / math.sqrt(2) / 3000, rel=1e-6)
    assert m["dynamic_tire_load_fr"] == 0.0
    assert m["separation_fraction_fl"] == 0.0 and m["separation_fraction_fr"] == 0.0  # lift-off ends at 3.5 s < skip
    assert m["bump_compression_fr"] == 3.0  # one dip per 2 s period of the 0.5 Hz gate in 8-14 s
    assert m["bump_compression_fl"] == 0.0 and m["bump_rebound_fl"] == 0.0 and m["bump_rebound_fr"] == 0.0
    absorbed = 800.0 * (0.02 * 2 * np.pi) ** 2 / 2  # mean of c v^2 for v = V cos
    assert m["actuator_power_absorbed_fl"] == pytest.approx(absorbed, rel=1e-6)
    assert m["actuator_power_net_fl"] == pytest.approx(-absorbed, rel=1e-6)
    assert m["actuator_power_positive_fl"] == 0.0 and m["actuator_energy_positive_fl"] == 0.0


def test_ride_metrics_differentiates_travel_without_a_rate():
    """Asserts that without suspension_rate the power comes from the travel's central difference (within 1e-4)."""
    m = ride_metrics(_record(rate=False), skip=8.0)
    assert m["actuator_power_absorbed_fl"] == pytest.approx(800.0 * (0.02 * 2 * np.pi) ** 2 / 2, rel=1e-4)


def test_ride_metrics_keys_of_one_unnamed_corner_have_no_suffix():
    """Asserts a single corner named "" gives plain keys, and limit keys appear only when a limit is given."""
    r = _record(duration=3.0)
    for name in ("suspension_travel", "tire_force", "in_contact", "actuator_force", "suspension_rate"):
        setattr(r, name, getattr(r, name)[:, :1])
    r.static_tire_force, r.corners = r.static_tire_force[:1], ("",)
    m = ride_metrics(r)
    assert {"a_w", "travel_rms", "dynamic_tire_load", "separation_fraction", "actuator_power_net",
            "actuator_energy_positive"} <= set(m)
    assert not any(k.startswith(("travel_use", "bump_")) for k in m)


def test_ride_metrics_accepts_a_simulator_trajectory():
    """Asserts that vv_mujoco.sim.Trajectory's field names are the ones ride_metrics reads."""
    pytest.importorskip("mujoco")
    from vv_mujoco.sim import Trajectory

    r = _record(duration=3.0, rate=False)
    nt = r.t.size
    zeros = np.zeros(nt)
    trajectory = Trajectory(t=r.t, corners=r.corners, body_disp=zeros, body_vel=zeros, body_accel=r.body_accel,
                            pitch=zeros, pitch_accel=zeros, roll=zeros, roll_accel=zeros,
                            wheel_disp=np.zeros((nt, 2)), suspension_travel=r.suspension_travel,
                            tire_force=r.tire_force, static_tire_force=r.static_tire_force,
                            in_contact=r.in_contact, actuator_force=r.actuator_force, road=np.zeros((nt, 2)))
    assert ride_metrics(trajectory)["travel_rms_fl"] == pytest.approx(0.02 / math.sqrt(2), rel=1e-3)


# --- bad input -------------------------------------------------------------------------------------------------------

SIGNAL = _sine(5.0, 1.0, 1000.0, 2.0)
BAD_INPUT = [
    (lambda: weighting_magnitude(1.0, "x"), "weighting must be one of ['b', 'c', 'd', 'e', 'f', 'j', 'k']"),
    (lambda: weighting_sos(1000.0, "w"), "weighting must be one of"),
    (lambda: weighting_magnitude(0.0, "k"), "freq_hz must be a finite number > 0 Hz, got 0.0"),
    (lambda: weighting_sos(200.0, "k"), "fs must be a finite number >= 250 Hz for the digital weighting filters, got 200"),
    (lambda: weighting_sos(math.nan, "k"), "fs must be a finite number > 0 Hz"),
    (lambda: a_w(SIGNAL, 200.0), "fs must be a finite number >= 250 Hz"),
    (lambda: a_w([0.1, math.nan, 0.2], 1000.0), "signal[1] must be a finite number m/s^2, got nan"),
    (lambda: vdv([], 1000.0, None), "signal must be a non-empty 1-D array of finite numbers m/s^2, got shape (0,)"),
    (lambda: a_w(np.ones((3, 3)), 1000.0), "signal must be a non-empty 1-D array"),
    (lambda: weighted("abc", 1000.0), "signal must be a non-empty 1-D or 2-D array"),
    (lambda: a_w(SIGNAL, 1000.0, skip=5.0), "skip must be >= 0 s and shorter than the record (2 s), got 5.0"),
    (lambda: mtvv(SIGNAL, 1000.0, skip=-1.0), "skip must be a finite number >= 0 s, got -1.0"),
    (lambda: running_rms(SIGNAL, 1000.0, tau=0.0), "tau must be a finite number > 0 s, got 0.0"),
    (lambda: running_rms(SIGNAL, 1000.0, tau=1e-4), "tau must be at least one sample (1/fs = 0.001 s)"),
    (lambda: running_rms(SIGNAL, 1000.0, method="peak"), "method must be one of ['exponential', 'linear']"),
    (lambda: crest_factor(np.zeros(10), 1000.0, None), "must not be identically zero"),
    (lambda: comfort_class(-0.1), "a_w must be a finite number >= 0 m/s^2, got -0.1"),
    (lambda: comfort_reactions(math.inf), "a_w must be a finite number >= 0 m/s^2"),
    (lambda: a_v(0.1, 0.2, 0.3, k=(1.0, 1.0)), "k must be three multipliers (kx, ky, kz) >= 0"),
    (lambda: a_v(0.1, -0.2, 0.3), "a_wy must be a finite number >= 0 m/s^2"),
    (lambda: travel_use(TRAVEL, 0.0), "limit must be a finite number > 0 m, got 0.0"),
    (lambda: travel_use(TRAVEL, [0.1, 0.1, 0.1]), "limit must be a number > 0 m or one per corner (shape (2,))"),
    (lambda: bump_stop_engagements(TRAVEL), "needs compression and/or rebound"),
    (lambda: bump_stop_engagements(TRAVEL, rebound=-0.01), "rebound must be a finite number > 0 m"),
    (lambda: dynamic_tire_load(np.ones((4, 2)), [3000.0, 0.0]), "static_tire_force must be > 0 N with one value per"),
    (lambda: separation_fraction([0, 2, 1]), "in_contact must be a boolean array"),
    (lambda: separation_fraction([]), "in_contact must be a non-empty 1-D or 2-D boolean array"),
    (lambda: actuator_power(np.ones(4), np.ones(3)), "rate must have the shape of force (4,), got (3,)"),
    (lambda: mean_power(np.ones(4), np.ones(4), part="all"), "part must be one of ['absorbed', 'net', 'positive']"),
    (lambda: actuator_energy(np.ones(4), np.ones(4), 0.0), "fs must be a finite number > 0 Hz"),
]


@pytest.mark.parametrize(("call", "message"), BAD_INPUT, ids=[m[:40] for _, m in BAD_INPUT])
def test_bad_input_raises_parameter_error_naming_the_field(call, message):
    """Asserts that bad input raises ParameterError (a ValueError) with a message naming field and allowed range."""
    with pytest.raises(ParameterError, match=re.escape(message)):
        call()


def test_ride_metrics_rejects_non_uniform_and_slow_sampling():
    """Asserts that ride_metrics refuses a non-uniform time vector and fs < 250 Hz."""
    r = _record(duration=2.0)
    r.t = r.t.copy()
    r.t[5] += 1e-4
    with pytest.raises(ParameterError, match="trajectory.t must be increasing and uniformly sampled"):
        ride_metrics(r)
    slow = _record(fs=200.0, duration=2.0)
    with pytest.raises(ParameterError, match="fs must be a finite number >= 250 Hz"):
        ride_metrics(slow)
    bad = _record(duration=2.0)
    bad.tire_force = bad.tire_force[:, :1]
    with pytest.raises(ParameterError, match=re.escape("trajectory.tire_force must have shape (2000, 2)")):
        ride_metrics(bad)


def test_parameter_error_is_a_value_error():
    """Asserts that callers catching ValueError also catch the metrics' errors."""
    with pytest.raises(ValueError):
        weighting_sos(100.0)


def test_metrics_module_does_not_import_mujoco():
    """Asserts that importing vv_mujoco.metrics leaves mujoco out of sys.modules."""
    code = "import sys, vv_mujoco.metrics; assert 'mujoco' not in sys.modules, 'mujoco imported'"
    subprocess.run([sys.executable, "-c", code], check=True)
