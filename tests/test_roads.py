"""Tests of vv_mujoco.roads against ISO 8608 closed forms, the Golden Car transfer function and direct numerics."""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
import scipy.special
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from vv_mujoco._checks import ParameterError
from vv_mujoco.roads import (
    ISO8608_BAND,
    ISO8608_CLASSES,
    Composite,
    CosineBump,
    HalfSineBump,
    Pothole,
    Profile,
    Ramp,
    RoadPSD,
    Sine,
    SpeedHump,
    Step,
    SweptSine,
    coherence_model,
    compose,
    envelope,
    iri,
    iso8608_class,
    load_profile,
    sampled,
    taper,
    welch_psd,
)

# ISO 8608:2016 Table C.2 geometric means of Gd(n0) [m^3], w = 2, n0 = 0.1 cycle/m.
ISO_MEANS = {
    "A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6, "F": 16384e-6, "G": 65536e-6, "H": 262144e-6
}
N0 = 0.1  # [cycle/m]
BAND = (0.011, 2.83)  # ISO 8608 standard band [cycle/m]

# Golden Car (Sayers 1995; ASTM E1926), normalised by the sprung mass, at 80 km/h.
K1, K2, C, U, V_IRI = 653.0, 63.3, 6.0, 0.15, 80.0 / 3.6


def _golden_car_gain(n):
    """|H(n)| from slope input u to stroke slope (zu' - zs') of the Golden Car at 80 km/h.

    Solves  zs'' = K2 (zu - zs) + C (zu' - zs'),  U zu'' = -K2 (zu - zs) - C (zu' - zs') + K1 (u - zu)
    at s = j 2 pi n v as a 2x2 complex system per frequency.
    """
    gains = []
    for s in 2j * np.pi * np.atleast_1d(n) * V_IRI:
        m = np.array([[s * s + C * s + K2, -(C * s + K2)], [-(C * s + K2), U * s * s + C * s + K2 + K1]])
        zs, zu = np.linalg.solve(m, np.array([0.0, K1]))
        gains.append(abs(zu - zs))
    return np.array(gains)


def _band_ratios(n, estimate, target, low, high, bands_per_octave):
    """Ratios of bin-averaged estimate to bin-averaged target in fractional-octave bands about n0 2^(k/b)."""
    inside = (n >= low) & (n <= high)
    k = np.round(bands_per_octave * np.log2(n[inside] / N0))
    return np.array([estimate[inside][k == b].mean() / target[inside][k == b].mean() for b in np.unique(k)])


def test_roads_never_imports_mujoco():
    """Asserts that importing vv_mujoco.roads pulls in neither mujoco nor any of its submodules."""
    code = "import sys, vv_mujoco.roads; sys.exit(any(m.split('.')[0] == 'mujoco' for m in sys.modules))"
    root = pathlib.Path(__file__).resolve().parents[1]
    assert subprocess.run([sys.executable, "-c", code], cwd=root, check=False).returncode == 0


# --- ISO 8608 class table and PSD ------------------------------------------------------------------------------------


def test_class_table_holds_geometric_means_not_upper_bounds():
    """Asserts that A-H map to 16e-6 * 4^k m^3 (the means), and iso8608 is case-insensitive with w = 2, n0 = 0.1."""
    assert dict(ISO8608_CLASSES) == ISO_MEANS
    assert ISO8608_BAND == BAND
    for letter, mean in ISO_MEANS.items():
        psd = RoadPSD.iso8608(letter.lower(), n_min=0.02, n_max=3.0)
        assert (psd.gd_n0, psd.w, psd.n0, psd.n_min, psd.n_max) == (mean, 2.0, 0.1, 0.02, 3.0)


def test_psd_is_power_law_inside_band_and_zero_outside():
    """Asserts that Gd(n) = Gd(n0)(n/n0)^-w in [n_min, n_max], 0 outside and for n <= 0, and scalars stay scalars."""
    psd = RoadPSD(3e-4, w=2.5, n0=0.2, n_min=0.05, n_max=2.0)
    n = np.array([-1.0, 0.0, 0.04, 0.05, 0.2, 1.0, 2.0, 2.1])
    expected = [3e-4 * (v / 0.2) ** -2.5 if 0.05 <= v <= 2.0 else 0.0 for v in n]
    np.testing.assert_allclose(psd.psd(n), expected, rtol=1e-14)
    assert isinstance(psd.psd(0.2), float) and psd.psd(0.2) == pytest.approx(3e-4, rel=1e-15)
    assert RoadPSD(1e-4).psd(np.array([[0.1, 0.2]])).shape == (1, 2)


def test_temporal_psd_integrates_to_spatial_variance():
    """Asserts that G_z(f) = Gd(f/v)/v: its integral over f = n v equals the analytic band variance."""
    psd = RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    v = 20.0
    assert psd.temporal_psd(2.0, v) == pytest.approx(256e-6 / v, rel=1e-14)  # f = 2 Hz is n = n0 at 20 m/s
    integral, _ = quad(lambda f: psd.temporal_psd(f, v), 0.011 * v, 2.83 * v, points=[0.1 * v], limit=200)
    assert integral == pytest.approx(256e-6 * N0**2 * (1 / 0.011 - 1 / 2.83), rel=1e-8)


@pytest.mark.parametrize("w", [0.5, 1.0, 1.0 + 1e-9, 1.5, 2.0, 3.0])
def test_variance_matches_numerical_integral(w):
    """Asserts that variance() equals quad of Gd over the band for any w, including w = 1 and next to it."""
    psd = RoadPSD(2e-4, w=w, n0=0.1, n_min=0.01, n_max=5.0)
    reference, _ = quad(lambda n: 2e-4 * (n / 0.1) ** -w, 0.01, 5.0, points=[0.1, 1.0], limit=200)
    assert psd.variance() == pytest.approx(reference, rel=1e-9)


def test_variance_with_one_open_limit_uses_convergent_closed_form():
    """Asserts the open-band closed forms: w = 2 with n_max unset, w = 0.5 with n_min unset."""
    assert RoadPSD(1e-4, n_min=0.05).variance() == pytest.approx(1e-4 * N0**2 / 0.05, rel=1e-14)
    assert RoadPSD(1e-4, w=0.5, n_max=4.0).variance() == pytest.approx(1e-4 * N0**0.5 * 4.0**0.5 / 0.5, rel=1e-14)


@pytest.mark.parametrize(
    ("psd", "match"),
    [
        (RoadPSD(1e-4), "n_min"),
        (RoadPSD(1e-4, n_max=3.0), "n_min"),
        (RoadPSD(1e-4, w=1.0, n_min=0.01), "n_max"),
        (RoadPSD(1e-4, w=0.7, n_min=0.01), "n_max"),
    ],
)
def test_divergent_variance_raises_naming_the_missing_limit(psd, match):
    """Asserts that an unbounded band whose variance diverges raises ParameterError naming the missing limit."""
    with pytest.raises(ParameterError, match=match):
        psd.variance()


# --- synthesis -------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("letter", list(ISO_MEANS))
def test_generated_iso_profile_matches_target_psd_and_variance(letter):
    """Asserts that each class has 1/3-octave Welch/target ratios within 10 % and variance within 5 % of theory.

    Record: 3 seeds x 20 km at dx = 0.1 m, Welch segments of 1000 m (0.011 cycle/m is bin 11). Bins within two
    Welch bins of the band edges are left out: the Hann main lobe (+-2 bins) straddles the PSD's cut-off there.
    """
    gd = ISO_MEANS[letter]
    psd = RoadPSD.iso8608(letter, n_min=BAND[0], n_max=BAND[1])
    seeds = [10 * "ABCDEFGH".index(letter) + i for i in range(3)]
    spectra, variances = [], []
    for seed in seeds:
        profile = psd.sample(20000.0, 0.1, seed)
        n, g = welch_psd(profile, nperseg=10000)
        spectra.append(g)
        variances.append(np.var(profile.z[:-1]))  # one period (z[-1] repeats z[0])
    df = n[1]
    target = gd * (np.maximum(n, df) / N0) ** -2.0
    ratios = _band_ratios(n, np.mean(spectra, axis=0), target, BAND[0] + 2 * df, BAND[1] - 2 * df, 3)
    assert ratios.size == 24
    assert np.max(np.abs(ratios - 1.0)) < 0.10, ratios
    analytic = gd * N0**2 * (1.0 / BAND[0] - 1.0 / BAND[1])  # integral of gd (N0/n)^2 over the band, w = 2
    assert np.max(np.abs(np.array(variances) / analytic - 1.0)) < 0.05


def test_harmonic_amplitudes_are_sqrt_two_gd_dn_on_whole_periods():
    """Asserts that the one-period FFT shows amplitude sqrt(2 Gd(n_i)/L) at every in-band harmonic i/L, else 0."""
    length, dx = 400.0, 0.25
    psd = RoadPSD(5e-4, n_min=0.05, n_max=1.5)
    z = psd.sample(length, dx, 4).z
    assert z[-1] == z[0]
    count = z.size - 1
    amplitude = 2.0 * np.abs(np.fft.rfft(z[:-1]))[1:-1] / count  # bins 1 .. count/2 - 1 (Nyquist is outside)
    n = np.arange(1, count // 2) / length
    expected = np.where((n >= 0.05 - 1e-12) & (n <= 1.5 + 1e-12), np.sqrt(2.0 * 5e-4 * (n / N0) ** -2.0 / length), 0.0)
    np.testing.assert_allclose(amplitude, expected, rtol=1e-9, atol=1e-15)
    assert np.count_nonzero(expected) == 1.5 * length - 0.05 * length + 1


def test_default_band_runs_from_one_over_length_to_nyquist():
    """Asserts that without band limits the harmonics span 1/L .. 1/(2 dx), Nyquist included."""
    length, dx = 100.0, 0.5
    z = RoadPSD(1e-4).sample(length, dx, 0).z[:-1]
    spectrum = np.abs(np.fft.rfft(z))
    assert spectrum[0] < 1e-12 * spectrum[1]
    assert spectrum[1] == pytest.approx(z.size / 2 * math.sqrt(2 * 1e-4 * (0.01 / N0) ** -2 / length), rel=1e-9)
    assert spectrum[-1] > 0.0  # Nyquist harmonic 1/(2 dx) = 1 cycle/m present


def test_explicit_band_overrides_psd_band():
    """Asserts that sample(n_min=, n_max=) replaces the PSD's own limits."""
    psd = RoadPSD(1e-4, n_min=0.5, n_max=1.0)
    z = psd.sample(200.0, 0.1, 1, n_min=0.1, n_max=0.2).z[:-1]
    spectrum = np.abs(np.fft.rfft(z))
    n = np.fft.rfftfreq(z.size, 0.1)
    assert np.all(spectrum[(n < 0.1 - 1e-9) | (n > 0.2 + 1e-9)] < 1e-12)
    assert np.all(spectrum[(n >= 0.1 - 1e-9) & (n <= 0.2 + 1e-9)] > 0)


def test_same_seed_is_bit_identical_and_different_seeds_differ():
    """Asserts bit-identical output for equal seeds (int or Generator) and different output for other seeds."""
    psd = RoadPSD.iso8608("D", n_min=0.011, n_max=2.83)
    a = psd.sample(500.0, 0.05, 123, tracks=0.6)
    b = psd.sample(500.0, 0.05, 123, tracks=0.6)
    c = psd.sample(500.0, 0.05, np.random.default_rng(123), tracks=0.6)
    d = psd.sample(500.0, 0.05, 124, tracks=0.6)
    for track in ("x", "z", "z_right"):
        assert np.array_equal(getattr(a, track), getattr(b, track))
        assert np.array_equal(getattr(a, track), getattr(c, track))
    assert not np.any(a.z[1:-1] == d.z[1:-1])
    assert not np.array_equal(a.z_right, d.z_right)


def test_left_track_does_not_depend_on_tracks_option():
    """Asserts that adding a right track leaves the left track bit-identical, and "identical" copies it."""
    psd = RoadPSD.iso8608("B", n_min=0.011, n_max=2.83)
    single = psd.sample(300.0, 0.1, 9)
    assert single.n_tracks == 1 and single.z_right is None
    for tracks in ("independent", 0.3, coherence_model, "identical"):
        assert np.array_equal(psd.sample(300.0, 0.1, 9, tracks=tracks).z, single.z)
    assert np.array_equal(psd.sample(300.0, 0.1, 9, tracks="identical").z_right, single.z)


@pytest.mark.parametrize(
    "tracks",
    ["independent", 0.5, 0.9, "identical", coherence_model],
    ids=["independent", "0.5", "0.9", "identical", "coherence_model"],
)
def test_right_track_cross_spectrum_ratio_matches_rho(tracks):
    """Asserts octave-band Re S_LR / sqrt(S_LL S_RR) within 0.05 of rho, and S_RR within 10 % of S_LL.

    3 seeds x 55 km at dx = 0.1 m: the lowest octave (0.011-0.022 cycle/m) then holds ~1700 harmonics, so the
    sampling error of the ratio is about 1/sqrt(2 x 1700) = 0.017 (0.05 is 3 sigma).
    """
    psd = RoadPSD.iso8608("D", n_min=BAND[0], n_max=BAND[1])
    s_ll = s_rr = s_lr = 0.0
    for seed in range(3):
        p = psd.sample(55000.0, 0.1, seed, tracks=tracks)
        n, g_ll = scipy.signal.welch(p.z, fs=10.0, nperseg=10000)
        _, g_rr = scipy.signal.welch(p.z_right, fs=10.0, nperseg=10000)
        _, g_lr = scipy.signal.csd(p.z, p.z_right, fs=10.0, nperseg=10000)
        s_ll, s_rr, s_lr = s_ll + g_ll, s_rr + g_rr, s_lr + g_lr
    df = n[1]
    if callable(tracks):  # Kamash & Robson (1978), w = 2: rho = x K1(x) with x = 2 pi n B, B = 1.5 m
        x = 2 * np.pi * np.maximum(n, df) * 1.5
        rho = x * scipy.special.k1(x)
    else:
        rho = np.full(n.shape, {"independent": 0.0, "identical": 1.0}.get(tracks, tracks))
    ratio = s_lr.real / np.sqrt(s_ll * s_rr)
    edges = np.append(BAND[0] * 2.0 ** np.arange(8), BAND[1])
    for low, high in zip(edges[:-1], edges[1:]):
        m = (n >= max(low, BAND[0] + 2 * df)) & (n < min(high, BAND[1] - 2 * df))
        assert abs(ratio[m].mean() - rho[m].mean()) < 0.05, (low, high)
        assert abs(s_rr[m].mean() / s_ll[m].mean() - 1.0) < 0.10, (low, high)


def test_coherence_model_matches_isotropic_surface_integral():
    """Asserts rho(n) equals the ratio of cross to auto integrals of the isotropic 2-D spectrum |k|^-(w+1)."""
    for w in (2.0, 2.6):
        for n in (0.01, 0.1, 0.4, 1.0):
            bw = 1.6
            x = 2 * np.pi * n * bw  # transverse wavenumber k2 = 2 pi n u, so S2 ~ (1 + u^2)^-(w+1)/2

            def s2(u, w=w):
                return (1.0 + u * u) ** (-(w + 1) / 2)

            # QAWO to u = 1e4; the tail beyond is below 1/(2 u^2) = 5e-9 of the auto integral.
            cross, _ = quad(s2, 0.0, 1e4, weight="cos", wvar=x, limit=5000, epsabs=1e-13)
            auto, _ = quad(s2, 0.0, np.inf, epsabs=1e-13, epsrel=1e-12)
            assert coherence_model(n, track_width=bw, w=w) == pytest.approx(cross / auto, rel=1e-8)
    assert coherence_model(0.0) == 1.0
    assert np.all(np.diff(coherence_model(np.linspace(0.0, 3.0, 50))) <= 0.0)


# --- Profile ---------------------------------------------------------------------------------------------------------


def test_profile_interpolates_with_flat_lead_in_and_no_extrapolation():
    """Asserts linear interpolation, z[0] before x[0], right-continuous slopes, and an error beyond x[-1]."""
    p = Profile([0.0, 1.0, 3.0], [0.0, 0.2, -0.2])
    np.testing.assert_allclose(p([-5.0, 0.0, 0.5, 1.0, 2.0, 3.0]), [0.0, 0.0, 0.1, 0.2, 0.0, -0.2], atol=1e-15)
    np.testing.assert_allclose(p.slope([-1.0, 0.0, 0.5, 1.0, 2.0, 3.0]), [0.0, 0.2, 0.2, -0.2, -0.2, -0.2])
    assert isinstance(p(0.5), float) and isinstance(p.slope(0.5), float)
    assert p.length == 3.0 and p.n_tracks == 1 and p.track(0) is p and p.track(1) is p
    with pytest.raises(ParameterError, match=r"x must be .*3\.0"):
        p(3.0 + 1e-9)
    with pytest.raises(ParameterError, match="x"):
        p.slope([1.0, 4.0])


def test_profile_arrays_are_read_only_copies_and_tracks_split():
    """Asserts stored arrays are read-only copies and track(i) splits a two-track profile."""
    x, z, zr = np.array([0.0, 1.0]), np.array([1.0, 2.0]), np.array([3.0, 4.0])
    p = Profile(x, z, zr)
    z[0] = 99.0
    assert p.z[0] == 1.0
    with pytest.raises(ValueError):
        p.z[0] = 5.0
    assert p.n_tracks == 2
    assert np.array_equal(p.track(1).z, zr) and p.track(1).n_tracks == 1
    assert np.array_equal(p.track(0).z, [1.0, 2.0]) and p(0.5) == 1.5


# --- events ----------------------------------------------------------------------------------------------------------

EVENTS = [
    CosineBump(0.08, 2.0, start=1.0),
    HalfSineBump(0.05, 0.6, start=-0.3),
    SpeedHump(),
    Pothole(0.04, 0.5, start=2.0),
    Step(-0.03, start=0.5, ramp_length=0.2),
    Ramp(0.04, start=1.0, length=3.0),
    Ramp(-0.02),
    Sine(0.01, 1.7, phase=0.4),
    SweptSine(0.01, 0.2, 2.0, 6.0),
]


@pytest.mark.parametrize("event", EVENTS, ids=lambda e: type(e).__name__)
def test_event_slope_is_derivative_of_height(event):
    """Asserts slope(x) equals the central difference of z(x) at 400 points away from the shape's kinks."""
    x = np.linspace(-1.0, 7.0, 401)
    kinks = np.array([getattr(event, "start", 0.0)])
    kinks = np.append(kinks, kinks + [getattr(event, a, 0.0) or 0.0 for a in ("length", "ramp_length")])
    x = x[np.min(np.abs(x[:, None] - kinks[None, :]), axis=1) > 1e-3]
    h = 1e-6
    numeric = (event(x + h) - event(x - h)) / (2 * h)
    np.testing.assert_allclose(event.slope(x), numeric, rtol=1e-6, atol=1e-8)


def test_event_shapes_match_closed_forms():
    """Asserts heights of each event at known points (peaks, edges, plateaus) from their defining formulas."""
    assert CosineBump(0.08, 2.0, start=1.0)([0.9, 1.0, 1.5, 2.0, 3.0, 3.1]) == pytest.approx([0, 0, 0.04, 0.08, 0, 0])
    assert HalfSineBump(0.05, 0.6)(0.3) == pytest.approx(0.05)
    assert HalfSineBump(0.05, 0.6).slope(0.0) == pytest.approx(math.pi * 0.05 / 0.6)
    hump = SpeedHump()  # ITE 3.5 in x 12 ft (http://www.ite.org/traffic/hump.asp)
    assert (hump.height, hump.length) == (0.089, 3.66) and hump(1.83) == pytest.approx(0.089) and hump(3.66) == 0.0
    assert Pothole(0.04, 0.5, start=2.0)(2.25) == pytest.approx(-0.04)
    step = Step(0.1, start=1.0, ramp_length=0.2)
    assert step([0.0, 1.1, 1.2, 50.0]) == pytest.approx([0.0, 0.05, 0.1, 0.1])
    assert step.slope(1.1) == pytest.approx(0.5)
    assert Ramp(0.05, start=2.0, length=4.0)([1.0, 4.0, 10.0]) == pytest.approx([0.0, 0.1, 0.2])
    assert Ramp(0.05)(100.0) == pytest.approx(5.0) and Ramp(slope=0.05).grade == 0.05
    assert Sine(0.01, 2.0)(0.5) == pytest.approx(0.01)


def test_swept_sine_sweeps_linearly_in_spatial_frequency():
    """Asserts zero crossings number 2 * integral of n dx = L (n_start + n_end), and n_start = n_end is a Sine."""
    sweep = SweptSine(0.01, 0.1, 1.0, 100.0)
    x = np.linspace(0.0, 100.0, 200001)[1:-1]
    crossings = np.count_nonzero(np.diff(np.sign(sweep(x))) != 0)
    assert crossings == 109  # theta(x) = k pi for k = 1 .. 109 inside (0, L); theta(L) = 110 pi
    assert sweep.frequency(50.0) == pytest.approx(0.55)
    flat = SweptSine(0.01, 0.5, 0.5, 10.0)
    x = np.linspace(0.0, 9.99, 500)
    np.testing.assert_allclose(flat(x), Sine(0.01, 2.0)(x), atol=1e-15)
    assert flat(10.5) == 0.0 and flat(-0.1) == 0.0


# --- composition, taper, envelope ------------------------------------------------------------------------------------


def test_compose_adds_events_to_every_track_and_sums_callables():
    """Asserts compose(Profile, *events) adds events on its grid, and compose(callables) sums heights and slopes."""
    x = np.linspace(0.0, 10.0, 1001)
    base = Profile(x, 0.01 * np.sin(x), -0.01 * np.sin(x))
    bump, step = CosineBump(0.1, 2.0, start=4.0), Step(0.02, start=7.0)
    road = compose(base, bump, step)
    np.testing.assert_allclose(road.z, base.z + bump(x) + step(x), rtol=0, atol=1e-15)
    np.testing.assert_allclose(road.z_right, base.z_right + bump(x) + step(x), rtol=0, atol=1e-15)
    exact = compose(Sine(0.01, 3.0), bump, step)
    q = np.array([1.0, 5.0, 7.01, 9.0])
    np.testing.assert_allclose(exact(q), Sine(0.01, 3.0)(q) + bump(q) + step(q), atol=1e-15)
    np.testing.assert_allclose(exact.slope(q), Sine(0.01, 3.0).slope(q) + bump.slope(q) + step.slope(q), atol=1e-15)


def test_sampled_evaluates_function_and_keeps_both_tracks():
    """Asserts sampled(f, x) holds f(x) exactly, and resampling a two-track profile interpolates both tracks."""
    x = np.linspace(0.0, 3.0, 31)
    p = sampled(CosineBump(0.1, 2.0, start=0.5), x)
    np.testing.assert_array_equal(p.z, CosineBump(0.1, 2.0, start=0.5)(x))
    two = Profile([0.0, 2.0], [0.0, 2.0], [0.0, -2.0])
    re = sampled(two, [0.0, 0.5, 2.0])
    np.testing.assert_allclose(re.z, [0.0, 0.5, 2.0])
    np.testing.assert_allclose(re.z_right, [0.0, -0.5, -2.0])


def test_taper_fades_ends_with_half_cosine():
    """Asserts zero ends, weight 1/2 at mid-taper, unchanged middle, on both tracks."""
    x = np.linspace(0.0, 100.0, 1001)
    p = taper(Profile(x, np.ones_like(x), 2 * np.ones_like(x)), 10.0)
    assert p.z[0] == 0.0 and p.z[-1] == pytest.approx(0.0, abs=1e-15)
    assert p(5.0) == pytest.approx(0.5) and p(95.0) == pytest.approx(0.5) and p(50.0) == 1.0
    assert p.track(1)(5.0) == pytest.approx(1.0)


def test_envelope_gain_of_sine_is_sinc_of_contact_length():
    """Asserts the moving average over l scales a sine of wavelength lambda by sin(pi l/lambda)/(pi l/lambda)."""
    x = np.linspace(0.0, 20.0, 20001)
    profile = sampled(Sine(0.01, 1.0), x)
    env = envelope(profile, 0.25)
    interior = (x > 0.2) & (x < 19.8)
    np.testing.assert_allclose(env.z[interior], np.sinc(0.25) * profile.z[interior], atol=1e-7)
    assert env.z[0] == profile.z[0] and env.z[-1] == pytest.approx(profile.z[-1], abs=1e-15)
    flat = envelope(Profile([0.0, 0.3, 1.0, 1.1], [2.0, 2.0, 2.0, 2.0]), 0.5)
    np.testing.assert_allclose(flat.z, 2.0, rtol=1e-14)


# --- measured profiles -----------------------------------------------------------------------------------------------


def test_load_profile_reads_csv_with_header_and_npy(tmp_path):
    """Asserts CSV (header, comment, 2 or 3 columns, commas or whitespace) and NPY load exactly, unresampled."""
    csv = tmp_path / "road.csv"
    csv.write_text("# survey 12\ndistance_m,height_m\n0.0,0.001\n0.3,0.002\n1.0,-0.001\n")
    p = load_profile(csv)
    np.testing.assert_array_equal(p.x, [0.0, 0.3, 1.0])
    np.testing.assert_array_equal(p.z, [0.001, 0.002, -0.001])
    txt = tmp_path / "road.txt"
    txt.write_text("x zl zr\n0 1 2\n1 3 4\n")
    two = load_profile(txt)
    assert two.n_tracks == 2 and np.array_equal(two.z_right, [2.0, 4.0])
    npy = tmp_path / "road.npy"
    np.save(npy, np.array([[0.0, 0.5], [2.0, 0.7]]))
    assert np.array_equal(load_profile(npy).z, [0.5, 0.7])


def test_load_profile_resamples_only_when_dx_is_given(tmp_path):
    """Asserts dx= gives the grid x0 + k dx by linear interpolation; without it the samples are untouched."""
    csv = tmp_path / "road.csv"
    csv.write_text("0.0,0.0\n0.3,0.3\n1.0,-0.4\n")
    p = load_profile(csv, dx=0.5)
    np.testing.assert_allclose(p.x, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(p.z, [0.0, 0.1, -0.4])
    assert load_profile(csv).x.size == 3


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("0,0\n1,nan\n2,0\n", r"road\.csv, line 2: height \(z\[1\]\) must be a finite number"),
        ("0,0\n1,0\n1,0\n", r"road\.csv, line 3: distance \(x\[2\]\) must be greater than 1\.0 m on line 2"),
        ("d,h\n0,0\n", "at least 2 points"),
        ("0,0,0\n1,0\n", "line 2: expected 3 columns"),
        ("0,0\nbad,row\n", "line 2: expected numbers"),
        ("0,0,0,0\n1,0,0,0\n", "expected columns distance"),
        ("0,0\n1,,2\n", "line 2"),
        ("only,a,header\n", "no numeric rows"),
        ("0,0,0\n1,0,inf\n", r"z_right\[1\]"),
    ],
)
def test_load_profile_rejects_bad_files(tmp_path, text, match):
    """Asserts NaN, non-increasing distance, too few points and ragged columns raise with file and field named."""
    csv = tmp_path / "road.csv"
    csv.write_text(text)
    with pytest.raises(ParameterError, match=match):
        load_profile(csv)


# --- analysis --------------------------------------------------------------------------------------------------------


def test_welch_psd_of_sine_integrates_to_its_mean_square():
    """Asserts the Welch PSD of a sine peaks at 1/lambda [cycle/m] and integrates to a^2/2 [m^2] (Parseval)."""
    profile = sampled(Sine(0.02, 2.5), np.arange(0.0, 2000.0, 0.05))
    n, g = welch_psd(profile)
    assert n[np.argmax(g)] == pytest.approx(0.4, abs=n[1])
    assert np.sum(g) * n[1] == pytest.approx(0.02**2 / 2, rel=0.01)


def test_iri_of_flat_and_constant_grade_roads_is_zero():
    """Asserts IRI = 0 on a flat road and (by the 11 m initialisation) on a constant 3 % grade."""
    x = np.arange(0.0, 200.0, 0.05)
    assert iri(Profile(x, np.zeros_like(x))) == 0.0
    assert iri(sampled(Ramp(0.03, start=-1.0), x)) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("wavelength", [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0])
def test_iri_of_sine_equals_steady_state_response(wavelength):
    """Asserts IRI(sine) = 1000 (2/pi) |H(n)| S, the rectified mean of the Golden Car's steady response.

    S is the slope amplitude seen by the car: 2 pi n a, times sinc(n B) for the B = 0.25 m moving-average slope and
    sinc(n dx) for holding each slope over its step (both part of the ASTM E1926 algorithm). 5 km at dx = 0.01 m:
    the 11 m initialisation transient (time constant ~0.4 s = 9 m) biases the mean by < 0.3 %, and |y| is sampled
    at >= 50 points per period (< 0.15 %); hence rtol = 0.5 %.
    """
    a, dx = 0.005, 0.01
    x = np.arange(round(5000.0 / dx) + 1) * dx
    n = 1.0 / wavelength
    slope_amplitude = a * 2 * np.pi * n * np.sinc(n * 0.25) * np.sinc(n * dx)
    expected = 1000.0 * 2.0 / np.pi * _golden_car_gain(n)[0] * slope_amplitude
    assert iri(sampled(Sine(a, wavelength), x)) == pytest.approx(expected, rel=5e-3)


def test_iri_equals_direct_expm_state_transition_loop():
    """Asserts iri() equals a plain loop X <- ST X + PR s with ST = expm(A dt), PR = A^-1 (ST - I) B (ASTM E1926)."""
    profile = RoadPSD.iso8608("D", n_min=0.011, n_max=2.83).sample(150.0, 0.05, 3)
    a = np.array([[0, 1, 0, 0], [-K2, -C, K2, C], [0, 0, 0, 1], [K2 / U, C / U, -(K1 + K2) / U, -C / U]])
    b = np.array([0, 0, 0, K1 / U])
    st_matrix = scipy.linalg.expm(a * 0.05 / V_IRI)
    pr = np.linalg.solve(a, (st_matrix - np.eye(4)) @ b)
    z, base, lead = profile.z, 5, 220  # 0.25 m and 11 m at dx = 0.05 m
    s0 = (z[lead] - z[0]) / (lead * 0.05)
    state, total = np.array([s0, 0.0, s0, 0.0]), 0.0
    for s in (z[base:] - z[:-base]) / (base * 0.05):
        state = st_matrix @ state + pr * s
        total += abs(state[2] - state[0])
    assert iri(profile) == pytest.approx(1000.0 * total / (z.size - base), rel=1e-9)


@pytest.mark.parametrize("letter", ["B", "C", "E"])
def test_iri_of_iso_road_matches_gaussian_random_vibration_estimate(letter):
    """Asserts mean IRI over 4 seeds of 2 km equals 1000 sqrt(2/pi) sigma_y within 2 %.

    sigma_y^2 = integral over the band of |H(n)|^2 sinc^2(n B) sinc^2(n dx) Gv, with the white slope PSD
    Gv = (2 pi n)^2 Gd(n) = 4 pi^2 n0^2 Gd(n0) of an ISO 8608 w = 2 road, and mean|y| = sqrt(2/pi) sigma_y for
    Gaussian y.
    So IRI = c sqrt(Gd(n0)); for class C (256e-6 m^3) this derivation gives 8.7 m/km. The 2 % covers the 11 m
    transient over 2 km (< 0.5 %) and seed spread (0.35 % measured).
    """
    gd, dx = ISO_MEANS[letter], 0.05
    slope_psd = 4 * np.pi**2 * N0**2 * gd

    def integrand(n):
        return _golden_car_gain(n)[0] ** 2 * np.sinc(n * 0.25) ** 2 * np.sinc(n * dx) ** 2 * slope_psd

    variance, _ = quad(integrand, BAND[0], BAND[1], points=[0.05, 0.46], limit=400)
    expected = 1000.0 * math.sqrt(2.0 / math.pi) * math.sqrt(variance)
    psd = RoadPSD.iso8608(letter, n_min=BAND[0], n_max=BAND[1])
    measured = np.mean([iri(psd.sample(2000.0, dx, seed)) for seed in range(4)])
    assert measured == pytest.approx(expected, rel=0.02)
    if letter == "C":
        assert 8.5 < expected < 8.9


@pytest.mark.parametrize("letter", list(ISO_MEANS))
def test_iso8608_class_recovers_generated_class(letter):
    """Asserts iso8608_class returns the generating class and Gd(n0) within 10 % (3 seeds, 2 km, dx = 0.05 m)."""
    psd = RoadPSD.iso8608(letter, n_min=BAND[0], n_max=BAND[1])
    for seed in range(3):
        found, gd = iso8608_class(psd.sample(2000.0, 0.05, seed))
        assert found == letter and gd == pytest.approx(ISO_MEANS[letter], rel=0.10)


@pytest.mark.parametrize("lower, upper", list(zip("ABCDEFG", "BCDEFGH")))
def test_iso8608_class_uses_bounds_at_twice_the_mean(lower, upper):
    """Asserts that 0.8 and 1.25 times the boundary 2 x mean(lower) classify as lower and upper respectively."""
    boundary = 2.0 * ISO_MEANS[lower]
    assert boundary == ISO_MEANS[upper] / 2.0
    below = RoadPSD(0.8 * boundary, n_min=BAND[0], n_max=BAND[1]).sample(2000.0, 0.05, 5)
    above = RoadPSD(1.25 * boundary, n_min=BAND[0], n_max=BAND[1]).sample(2000.0, 0.05, 5)
    assert iso8608_class(below)[0] == lower and iso8608_class(above)[0] == upper


# --- input validation ------------------------------------------------------------------------------------------------

_GOOD = Profile([0.0, 1.0, 2.0], [0.0, 0.0, 0.0])
_UNEVEN = Profile([0.0, 1.0, 3.0], [0.0, 0.0, 0.0])
_HUNDRED = Profile(np.arange(100.0), np.zeros(100))

BAD_INPUTS = [
    (lambda: RoadPSD(-1e-4), r"gd_n0 must be a finite number > 0 m\^3, got -0.0001"),
    (lambda: RoadPSD(0.0), "gd_n0"),
    (lambda: RoadPSD(1e-4, w=0.0), r"w must be a finite number > 0 \(dimensionless\), got 0.0"),
    (lambda: RoadPSD(1e-4, w=math.inf), "w must"),
    (lambda: RoadPSD(1e-4, n0=-0.1), "n0 must be a finite number > 0 cycle/m"),
    (lambda: RoadPSD(1e-4, n_min=0.0), "n_min must be a finite number > 0 cycle/m"),
    (lambda: RoadPSD(1e-4, n_min=1.0, n_max=0.5), "n_max must be > n_min = 1.0 cycle/m"),
    (lambda: RoadPSD.iso8608("Z"), r"road_class must be one of \['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'\]"),
    (lambda: RoadPSD.iso8608(3), "road_class must be one of"),
    (lambda: RoadPSD(1e-4).temporal_psd(1.0, 0.0), "speed must be a finite number > 0 m/s"),
    (lambda: RoadPSD(1e-4).sample(-1.0, 0.1, 0), "length must be a finite number > 0 m"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.0, 0), "dx must be a finite number > 0 m"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.3, 0), "length must be an integer multiple"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 1.5), "seed must be an int >= 0 or a numpy.random.Generator"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, -1), "seed must be an int >= 0"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, None), "seed"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, tracks=1.5), r"tracks must be a finite number in \[0.0, 1.0\]"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, tracks="same"), "tracks must be one of"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, tracks=[0.5]), "tracks must be None, 'identical'"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, tracks=lambda n: 2.0), r"tracks\(n\) at n = "),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, n_min=-1.0), "n_min must be a finite number > 0"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, n_min=6.0), "n_max must be > n_min"),
    (lambda: RoadPSD(1e-4).sample(10.0, 0.1, 0, n_min=0.01, n_max=0.05), "no harmonic"),
    (lambda: Profile([0.0], [0.0]), "x must have at least 2 points"),
    (lambda: Profile([[0.0, 1.0]], [0.0, 1.0]), r"x must be a 1-D array of finite numbers m, got shape \(1, 2\)"),
    (lambda: Profile([0.0, 1.0], [0.0]), r"z must have the same length as x \(2 points\), got 1"),
    (lambda: Profile([0.0, 1.0], [0.0, 1.0], [0.0]), "z_right must have the same length as x"),
    (lambda: Profile([0.0, 1.0], [0.0, math.nan]), r"z\[1\] must be a finite number +m, got nan"),
    (lambda: Profile([0.0, 2.0, 1.0], [0.0, 0.0, 0.0]), r"x\[2\] - x\[1\] \(x must be strictly increasing\)"),
    (lambda: Profile(["a", "b"], [0.0, 0.0]), "x must be a 1-D array of finite numbers m"),
    (lambda: Profile([0.0, 1j], [0.0, 0.0]), "x must be a 1-D array of finite numbers m, got a complex array"),
    (lambda: _GOOD(2.5), r"x must be a finite number in \[-inf, 2.0\] m"),
    (lambda: _GOOD([0.0, math.nan]), r"x\[1\] must be a finite number +m"),
    (lambda: _GOOD.track(2), r"track must be one of \[0, 1\]"),
    (lambda: CosineBump(0.0, 1.0), "height must be a finite number > 0 m"),
    (lambda: HalfSineBump(0.1, -1.0), "length must be a finite number > 0 m"),
    (lambda: SpeedHump(start=math.nan), "start must be a finite number +m"),
    (lambda: Pothole(-0.1, 1.0), "depth must be a finite number > 0 m"),
    (lambda: Step(0.0), "height must be a finite non-zero number m"),
    (lambda: Step(0.1, ramp_length=0.0), "ramp_length must be a finite number > 0 m"),
    (lambda: Ramp(math.nan), "slope must be a finite number +m/m"),
    (lambda: Ramp(0.1, length=0.0), "length must be a finite number > 0 m"),
    (lambda: Sine(0.1, 0.0), "wavelength must be a finite number > 0 m"),
    (lambda: Sine(0.1, 1.0, phase=math.inf), "phase must be a finite number +rad"),
    (lambda: SweptSine(0.1, 0.0, 1.0, 10.0), "n_start must be a finite number > 0 cycle/m"),
    (lambda: SweptSine(0.1, 0.1, 1.0, -10.0), "length must be a finite number > 0 m"),
    (lambda: compose(Sine(0.1, 1.0), 3.0), r"events\[0\] must be a road function z\(x\) \[m\] with a slope"),
    (lambda: compose(_GOOD, 3.0), r"events\[0\] must be a road function z\(x\) \[m\], got 3.0"),
    (lambda: compose(lambda x: x, Sine(0.1, 1.0)), r"base must be a road function .* slope\(x\)"),
    (lambda: Composite(()), "parts must hold at least one"),
    (lambda: sampled(3.0, [0.0, 1.0]), "f must be a road function"),
    (lambda: sampled(Sine(0.1, 1.0), [1.0, 0.0]), r"x\[1\] - x\[0\]"),
    (lambda: taper(_GOOD, 1.5), r"length must be a finite number in \[0.0, 1.0\] m"),
    (lambda: envelope(_GOOD, 0.0), "length must be a finite number > 0 m"),
    (lambda: welch_psd(_HUNDRED, nperseg=2), r"nperseg must be a finite number in \[8, 100\] samples"),
    (lambda: welch_psd(_HUNDRED, nperseg=20.5), "nperseg must be an integer"),
    (lambda: welch_psd(_UNEVEN), "profile.x must be uniformly spaced for welch_psd"),
    (lambda: iri(_UNEVEN), "profile.x must be uniformly spaced for iri"),
    (lambda: iri(Profile([0.0, 0.1], [0.0, 0.0])), "profile.length must exceed the IRI base 0.25 m"),
    (lambda: iso8608_class(sampled(Sine(0.01, 1.0), np.arange(0.0, 2.0, 0.5))), "resolves no part"),
    (lambda: coherence_model(0.1, track_width=0.0), "track_width must be a finite number > 0 m"),
    (lambda: load_profile("road.csv", dx=-1.0), "dx must be a finite number > 0 m"),
]


@pytest.mark.parametrize(("make", "match"), BAD_INPUTS, ids=[m for _, m in BAD_INPUTS])
def test_bad_inputs_raise_parameter_error_naming_field(make, match):
    """Asserts each invalid input raises ParameterError whose message names the field, its range and unit."""
    with pytest.raises(ParameterError, match=match):
        make()


_INVALID_NUMBER = st.one_of(
    st.floats(max_value=0.0),
    st.sampled_from([math.nan, math.inf, -math.inf, "abc", "", [1.0], True]),
)


@settings(max_examples=200, deadline=None)
@given(field=st.sampled_from(["gd_n0", "w", "n0", "n_min", "n_max"]), value=_INVALID_NUMBER)
def test_road_psd_rejects_random_invalid_values(field, value):
    """Asserts RoadPSD raises ParameterError naming the field for any non-positive, non-finite or non-numeric value."""
    kwargs = {"gd_n0": 1e-4, field: value}
    with pytest.raises(ParameterError, match=f"^{field} must"):
        RoadPSD(**kwargs)


@settings(max_examples=200, deadline=None)
@given(
    steps=st.lists(st.floats(1e-3, 10.0), min_size=1, max_size=30),
    defect=st.sampled_from(["x_nan", "z_nan", "z_right_inf", "x_order", "z_length", "z_right_length"]),
    where=st.integers(0, 1000),
)
def test_profile_rejects_random_invalid_arrays(steps, defect, where):
    """Asserts Profile raises ParameterError naming x, z or z_right for NaN/inf, disorder or a length mismatch."""
    x = np.concatenate(([0.0], np.cumsum(steps)))
    z, z_right = np.zeros_like(x), np.zeros_like(x)
    i = where % x.size
    field = defect.rsplit("_", 1)[0]
    if defect == "x_nan":
        x[i] = math.nan
    elif defect == "z_nan":
        z[i] = math.nan
    elif defect == "z_right_inf":
        z_right[i] = -math.inf
    elif defect == "x_order":
        j = max(i, 1)
        x[j] = x[j - 1] - 1.0
    elif defect == "z_length":
        z = z[:-1]
    else:
        z_right = np.append(z_right, 0.0)
    with pytest.raises(ParameterError, match=rf"^{field}(\[| must)"):
        Profile(x, z, z_right)
