"""Road profiles: ISO 8608 random roads, discrete events, measured profiles, and their analysis.

This module is pure numpy/scipy (it never imports mujoco). Everything is in SI units: distances and heights
in [m], spatial frequency ``n`` in [cycle/m], displacement PSDs in [m^3] (= m^2 per cycle/m).

Contents
--------
- :class:`RoadPSD`: the ISO 8608 displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w`` and random-phase synthesis.
- :class:`Profile`: a sampled, piecewise-linear road surface (one or two wheel tracks).
- Events (:class:`CosineBump`, :class:`HalfSineBump`, :class:`SpeedHump`, :class:`Pothole`, :class:`Step`,
  :class:`Ramp`, :class:`Sine`, :class:`SweptSine`): exact height functions ``z(x)`` with exact ``slope(x)``.
- Composition and sampling: :func:`compose`, :func:`sampled`, :func:`taper`, :func:`envelope`.
- Measured data: :func:`load_profile`.
- Analysis: :func:`welch_psd`, :func:`iri`, :func:`iso8608_class`, :func:`coherence_model`.

References
----------
ISO 8608:2016, *Mechanical vibration - Road surface profiles - Reporting of measured data*.
Sayers, M. W. (1995), "On the calculation of International Roughness Index from longitudinal road profile",
Transportation Research Record 1501, 1-12; ASTM E1926 (the Golden Car).
Kamash, K. M. A. & Robson, J. D. (1978), "The application of isotropy in road surface modelling",
J. Sound Vib. 57(1), 89-100.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from types import MappingProxyType

import numpy as np
import scipy.signal
import scipy.special

from vv_mujoco._checks import ParameterError, array, finite, in_range, integer, one_of, positive

__all__ = [
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "IRI_SPEED",
    "RoadPSD",
    "Profile",
    "CosineBump",
    "HalfSineBump",
    "SpeedHump",
    "Pothole",
    "Step",
    "Ramp",
    "Sine",
    "SweptSine",
    "Composite",
    "coherence_model",
    "track_ratio",
    "compose",
    "sampled",
    "taper",
    "envelope",
    "load_profile",
    "welch_psd",
    "iri",
    "iso8608_class",
]

ISO8608_CLASSES: Mapping[str, float] = MappingProxyType(
    {letter: 16e-6 * 4.0**k for k, letter in enumerate("ABCDEFGH")}
)
"""Geometric-mean ``Gd(n0)`` [m^3] of the ISO 8608 classes A-H (w = 2, n0 = 0.1 cycle/m).

Each class spans [mean/2, mean*2); A has no lower bound and H no upper bound (ISO 8608:2016 Table C.2, as
quoted by independent implementations).
These are the class *means*; 32e-6, 128e-6, ... are class boundaries.
"""

ISO8608_BAND: tuple[float, float] = (0.011, 2.83)
"""Standard spatial-frequency band [cycle/m] used for ISO 8608 classification and synthesis (90.9 m to 0.35 m)."""

IRI_SPEED: float = 80.0 / 3.6
"""Golden Car reference speed [m/s] (80 km/h)."""

_N0 = 0.1  # ISO 8608 reference spatial frequency [cycle/m]
_TRACK_CHOICES = ("identical", "independent")
_RHO = "(cross-spectral ratio rho, dimensionless)"
_GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}  # [1/s^2], [1/s^2], [1/s], [-]
_IRI_BASE = 0.25  # moving-average base (tyre footprint) [m]
_IRI_LEAD = 11.0  # initialisation length (0.5 s at 80 km/h) [m]
_UNIFORM_RTOL = 1e-4  # relative spacing jitter accepted as a uniform grid


# --- small helpers ---------------------------------------------------------------------------------------------------


def _output(x, y: np.ndarray):
    """Return ``y`` as a float when ``x`` was a scalar, else as an array of x's shape."""
    return float(y) if np.ndim(x) == 0 else y


def _query(name: str, x, unit: str = "m") -> np.ndarray:
    """Return query points ``x`` as a float array; raise ParameterError naming the first non-finite one."""
    return array(name, x, unit)


def _frozen(name: str, value, unit: str) -> np.ndarray:
    """Return ``value`` as a read-only copy, a 1-D float array of finite numbers; raise ParameterError naming it."""
    arr = array(name, value, unit, ndims=(1,)).copy()
    arr.setflags(write=False)
    return arr


def _rng(seed) -> np.random.Generator:
    """Return a Generator from an int seed >= 0 or a Generator (passed through)."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(f"seed must be an int >= 0 or a numpy.random.Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def _uniform_step(profile: Profile, purpose: str) -> float:
    """Return the grid step dx [m] of ``profile``; raise ParameterError if the grid is not uniform."""
    steps = np.diff(profile.x)
    dx = (profile.x[-1] - profile.x[0]) / steps.size
    if np.max(np.abs(steps - dx)) > _UNIFORM_RTOL * dx:
        raise ParameterError(
            f"profile.x must be uniformly spaced for {purpose} (steps from {steps.min()} to {steps.max()} m); "
            "resample explicitly with sampled(profile, x)"
        )
    return float(dx)


def _set(obj, **values) -> None:
    """Assign validated field values on a frozen dataclass instance."""
    for name, value in values.items():
        object.__setattr__(obj, name, value)


# --- ISO 8608 PSD and synthesis --------------------------------------------------------------------------------------


def coherence_model(n, *, track_width: float = 1.5, w: float = 2.0):
    """Cross-spectral ratio rho(n) of two parallel wheel tracks on an isotropic road.

    For an isotropic surface whose single-track PSD is ``Gd(n) ~ n^-w``, the cross-spectral density of two
    parallel tracks a distance ``B`` apart is real, and its ratio to ``Gd(n)`` is the Matern function

    .. math::

        \\rho(n) = \\frac{S_{LR}(n)}{G_d(n)} = \\frac{2^{1-\\nu}}{\\Gamma(\\nu)} x^{\\nu} K_{\\nu}(x),
        \\qquad \\nu = w/2, \\quad x = 2\\pi n B,

    with ``K_nu`` the modified Bessel function of the second kind; for w = 2 it is ``rho = x K_1(x)``. The ordinary
    coherence is ``rho^2``. Pass this function (or a ``functools.partial`` of it) as ``tracks`` to
    :meth:`RoadPSD.sample`.

    Parameters
    ----------
    n : float or array_like
        Spatial frequency [cycle/m]; the sign is ignored.
    track_width : float, optional
        Distance between the two wheel tracks [m]; default 1.5 m (a passenger car).
    w : float, optional
        Waviness of the road PSD [-]; default 2.

    Returns
    -------
    float or ndarray
        rho(n) in [0, 1]; 1 at n = 0, falling to 0 for wavelengths much shorter than the track width.

    Notes
    -----
    Derivation: the isotropic 2-D spectrum is ``S2(k) ~ |k|^-(w+1)``, the track spectra are integrals of it over
    the transverse wavenumber ``k2``, and the cross-spectrum carries ``cos(k2 B)`` (Basset's integral).
    We use this physical model rather than the ``gamma = ctf^2/(ctf^2 + n^2)`` (ctf = 0.01 cycle/m) of the public
    MATLAB ``road_profile.m`` (herbertmartinsgomes/Road-Profile-Generation-by-ISO-8608): that script gives the
    *independent* part the power fraction gamma, so its cross-spectral ratio is ``sqrt(1 - gamma)``, lowest
    (0.74 at 0.011 cycle/m) at the longest wavelengths, where real tracks agree most, and it has no track width.

    References
    ----------
    Kamash & Robson (1978), J. Sound Vib. 57(1), 89-100 (isotropic road-surface model and its coherence).

    Examples
    --------
    >>> round(coherence_model(0.0), 6)
    1.0
    >>> round(coherence_model(0.1, track_width=1.5), 4)
    0.6264
    """
    bw = positive("track_width", track_width, "m")
    nu = positive("w", w, "(dimensionless)") / 2.0
    x = 2.0 * np.pi * np.abs(_query("n", n, "cycle/m")) * bw
    with np.errstate(invalid="ignore"):  # 0 * inf at x = 0, replaced by the limit 1
        rho = 2.0 ** (1.0 - nu) / scipy.special.gamma(nu) * x**nu * scipy.special.kv(nu, x)
    return _output(n, np.where(x > 0.0, rho, 1.0))


@dataclass(frozen=True)
class RoadPSD:
    """One-sided displacement PSD of a road, ``Gd(n) = gd_n0 (n/n0)^-w``, optionally band-limited.

    Parameters
    ----------
    gd_n0 : float
        ``Gd(n0)``, the PSD at the reference frequency [m^3]; > 0.
    w : float, optional
        Waviness exponent [-]; > 0, default 2 (ISO 8608).
    n0 : float, optional
        Reference spatial frequency [cycle/m]; > 0, default 0.1.
    n_min, n_max : float or None, optional
        Band limits [cycle/m]; ``Gd`` is zero outside ``[n_min, n_max]``. ``None`` means unbounded.

    Notes
    -----
    .. math:: G_d(n) = G_d(n_0) (n/n_0)^{-w},  \\qquad n_{min} \\le n \\le n_{max}

    The fitted PSD form of ISO 8608:2016; the class table is :data:`ISO8608_CLASSES`.

    Examples
    --------
    >>> psd = RoadPSD.iso8608("C", n_min=0.011, n_max=2.83)
    >>> psd.gd_n0
    0.000256
    >>> psd.psd(0.2)
    6.4e-05
    """

    gd_n0: float
    w: float = 2.0
    n0: float = _N0
    n_min: float | None = None
    n_max: float | None = None

    def __post_init__(self):
        _set(
            self,
            gd_n0=positive("gd_n0", self.gd_n0, "m^3"),
            w=positive("w", self.w, "(dimensionless)"),
            n0=positive("n0", self.n0, "cycle/m"),
        )
        if self.n_min is not None:
            _set(self, n_min=positive("n_min", self.n_min, "cycle/m"))
        if self.n_max is not None:
            _set(self, n_max=positive("n_max", self.n_max, "cycle/m"))
        if self.n_min is not None and self.n_max is not None and self.n_max <= self.n_min:
            raise ParameterError(f"n_max must be > n_min = {self.n_min} cycle/m, got {self.n_max!r}")

    @classmethod
    def iso8608(cls, road_class: str, *, n_min: float | None = None, n_max: float | None = None) -> RoadPSD:
        """Return the PSD of an ISO 8608 class at its geometric-mean ``Gd(n0)`` (w = 2, n0 = 0.1 cycle/m).

        Parameters
        ----------
        road_class : str
            Class letter "A" to "H" (case-insensitive).
        n_min, n_max : float or None, optional
            Band limits [cycle/m], passed to :class:`RoadPSD`.

        Returns
        -------
        RoadPSD
        """
        letter = road_class.upper() if isinstance(road_class, str) else road_class
        one_of("road_class", letter, ISO8608_CLASSES)
        return cls(ISO8608_CLASSES[letter], 2.0, _N0, n_min, n_max)

    def _power_law(self, n: np.ndarray) -> np.ndarray:
        """Return ``gd_n0 (n/n0)^-w`` for n > 0 (no band limits)."""
        return self.gd_n0 * (n / self.n0) ** (-self.w)

    def psd(self, n):
        """Displacement PSD ``Gd(n)`` [m^3] at spatial frequency ``n`` [cycle/m].

        Zero for ``n <= 0`` and outside ``[n_min, n_max]`` where those are set.
        """
        nq = _query("n", n, "cycle/m")
        inside = nq > 0.0
        if self.n_min is not None:
            inside &= nq >= self.n_min
        if self.n_max is not None:
            inside &= nq <= self.n_max
        out = np.zeros_like(nq)
        out[inside] = self._power_law(nq[inside])
        return _output(n, out)

    def temporal_psd(self, freq_hz, speed: float):
        """One-sided PSD of road height seen in time at constant speed [m^2/Hz].

        .. math:: G_z(f) = G_d(f/v) / v

        Parameters
        ----------
        freq_hz : float or array_like
            Temporal frequency [Hz].
        speed : float
            Vehicle speed v [m/s]; > 0.
        """
        v = positive("speed", speed, "m/s")
        return _output(freq_hz, np.asarray(self.psd(_query("freq_hz", freq_hz, "Hz") / v)) / v)

    def variance(self) -> float:
        """Height variance over the band, ``sigma^2 = integral of Gd(n) dn from n_min to n_max`` [m^2].

        .. math::

            \\sigma^2 = G_d(n_0) n_0^w \\frac{n_{min}^{1-w} - n_{max}^{1-w}}{w - 1}
            \\quad (w \\ne 1), \\qquad G_d(n_0) n_0 \\ln(n_{max}/n_{min}) \\quad (w = 1)

        An unset limit is 0 (n_min) or infinity (n_max); raises ParameterError when the integral then diverges
        (n_min unset with w >= 1, n_max unset with w <= 1).
        """
        e = 1.0 - self.w
        if self.n_min is None and e <= 0.0:
            raise ParameterError(
                f"n_min must be set (> 0 cycle/m): the variance diverges at n -> 0 for w = {self.w}"
            )
        if self.n_max is None and e >= 0.0:
            raise ParameterError(
                f"n_max must be set (> 0 cycle/m): the variance diverges at n -> inf for w = {self.w}"
            )
        scale = self.gd_n0 * self.n0**self.w
        if self.n_min is None:
            return scale * self.n_max**e / e
        if self.n_max is None:
            return scale * self.n_min**e / -e
        log_ratio = math.log(self.n_max / self.n_min)
        if e == 0.0:
            return scale * log_ratio
        return scale * self.n_min**e * math.expm1(e * log_ratio) / e

    def sample(self, length: float, dx: float, seed, *, tracks=None, n_min=None, n_max=None) -> Profile:
        """Random road profile by random-phase sinusoid synthesis.

        .. math::

            h(x) = \\sum_i \\sqrt{2 G_d(n_i) \\Delta n} \\cos(2\\pi n_i x + \\varphi_i),
            \\qquad n_i = i\\,\\Delta n, \\quad \\Delta n = 1/\\text{length}

        with ``phi_i`` independent and uniform on [0, 2 pi), evaluated by an inverse real FFT. Every harmonic
        completes whole periods over ``length``, so the profile is periodic: ``z[-1] == z[0]`` and the samples
        without the last one tile seamlessly.

        Parameters
        ----------
        length : float
            Record length [m]; an integer multiple of ``dx``.
        dx : float
            Grid step [m]; the profile has ``length/dx + 1`` points from x = 0 to x = length.
        seed : int or numpy.random.Generator
            Randomness source; the same int gives bit-identical output.
        tracks : None, "identical", "independent", float or callable, optional
            ``None`` gives one track. Otherwise a right track is made per harmonic as
            ``rho(n) * left + sqrt(1 - rho(n)^2) * independent``, so ``S_RR = S_LL`` and the cross-spectrum is real,
            ``S_LR(n) = rho(n) Gd(n)``. ``rho`` is this cross-spectral ratio (the ordinary coherence is
            ``rho^2``): "identical" is rho = 1, "independent" rho = 0, a float is a constant rho in [0, 1], a
            callable ``rho(n)`` maps spatial frequency [cycle/m] to [0, 1] (e.g. :func:`coherence_model`).
            The left track does not depend on ``tracks``.
        n_min, n_max : float, optional
            Band [cycle/m] overriding the PSD's own limits (the power law is used inside it).

        Returns
        -------
        Profile

        Notes
        -----
        The band is ``[n_min, n_max]`` (the arguments, else the PSD's limits, else ``1/length`` and
        ``1/(2 dx)``), intersected with the harmonics the grid carries, ``1/length <= n_i <= 1/(2 dx)``. The
        realised variance over one period is exactly ``sum Gd(n_i) dn`` over that band, a midpoint sum of
        :meth:`variance` (about ``dn/(2 n_min)`` above it for w = 2). The phases of harmonic i do not depend on
        the band, and the right track's phases are drawn after the left track's.

        References
        ----------
        Agostinacchio et al. (2014); Loprencipe & Zoccali (2017), J. Mod. Transport. 25:24-33,
        https://doi.org/10.1007/s40534-017-0122-1 (the same sum with ``Gd(n0) = 4^k 10^-6 / 2``).
        """
        length = positive("length", length, "m")
        dx = positive("dx", dx, "m")
        count = round(length / dx)
        if count < 2 or abs(count * dx - length) > 1e-9 * length:
            raise ParameterError(f"length must be an integer multiple (>= 2) of dx = {dx} m, got {length!r}")
        rng = _rng(seed)
        n = np.arange(1, count // 2 + 1) / length
        amplitude = self._band_amplitudes(n, length, dx, n_min, n_max)
        rho = track_ratio(tracks, n)
        spectrum = 0.5 * count * amplitude * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, n.size))
        left = _synthesise(spectrum, count)
        if rho is None:
            return Profile(dx * np.arange(count + 1), left)
        independent = 0.5 * count * amplitude * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, n.size))
        right = _synthesise(rho * spectrum + np.sqrt(1.0 - rho**2) * independent, count)
        return Profile(dx * np.arange(count + 1), left, right)

    def _band_amplitudes(self, n, length, dx, n_min, n_max) -> np.ndarray:
        """Return the harmonic amplitudes sqrt(2 Gd(n_i) dn) [m], zero outside the synthesis band."""
        low = positive("n_min", n_min, "cycle/m") if n_min is not None else self.n_min
        high = positive("n_max", n_max, "cycle/m") if n_max is not None else self.n_max
        low = 1.0 / length if low is None else low
        high = 0.5 / dx if high is None else high
        if high <= low:
            raise ParameterError(f"n_max must be > n_min = {low} cycle/m, got {high!r}")
        inside = (n >= low * (1.0 - 1e-12)) & (n <= high * (1.0 + 1e-12))
        if not inside.any():
            raise ParameterError(
                f"no harmonic i/length lies in [{low}, {high}] cycle/m; the grid carries "
                f"[{1.0 / length}, {0.5 / dx}] cycle/m (length = {length} m, dx = {dx} m)"
            )
        amplitude = np.zeros_like(n)
        amplitude[inside] = np.sqrt(2.0 * self._power_law(n[inside]) / length)
        return amplitude


def track_ratio(tracks, n) -> np.ndarray | None:
    """Cross-spectral ratio ``rho(n) = S_LR(n) / Gd(n)`` of the right wheel track to the left one.

    Parameters
    ----------
    tracks : None, "identical", "independent", float or callable
        ``None``: a single track (no right track of its own; None is returned). "identical" is rho = 1,
        "independent" rho = 0, a float a constant rho in [0, 1], a callable ``rho(n)`` maps spatial frequency
        [cycle/m] to [0, 1] (e.g. :func:`coherence_model`). The ordinary coherence is ``rho^2``.
    n : float or array_like
        Spatial frequencies [cycle/m].

    Returns
    -------
    numpy.ndarray or None
        rho at each ``n`` [dimensionless], the shape of ``n``.
    """
    if tracks is None:
        return None
    n = np.asarray(n, dtype=float)
    if isinstance(tracks, str):
        return np.full_like(n, 1.0 if one_of("tracks", tracks, _TRACK_CHOICES) == "identical" else 0.0)
    if callable(tracks):
        try:
            rho = np.broadcast_to(np.asarray(tracks(n), dtype=float), n.shape)
        except (TypeError, ValueError):
            raise ParameterError(f"tracks(n) must return rho for each of the {n.size} harmonics n [cycle/m]") from None
        bad = np.flatnonzero(~((rho >= 0.0) & (rho <= 1.0)))
        if bad.size:
            in_range(f"tracks(n) at n = {n[bad[0]]} cycle/m", float(rho[bad[0]]), 0.0, 1.0, _RHO)
        return rho
    if isinstance(tracks, bool) or not isinstance(tracks, (int, float, np.integer, np.floating)):
        raise ParameterError(
            f"tracks must be None, 'identical', 'independent', a number in [0, 1] or a callable rho(n), got {tracks!r}"
        )
    return np.full_like(n, in_range("tracks", tracks, 0.0, 1.0, _RHO))


def _synthesise(spectrum: np.ndarray, count: int) -> np.ndarray:
    """Return ``sum_i |S_i| (2/count) cos(2 pi i k/count + arg S_i)`` at k = 0..count (periodic end point).

    ``spectrum`` holds bins 1..count//2. irfft halves the real Nyquist bin relative to a full cosine, so it is
    doubled to keep the amplitude of every harmonic equal to ``2 |S_i| / count``.
    """
    full = np.concatenate(([0.0], spectrum))
    if count % 2 == 0:
        full[-1] *= 2.0
    z = np.fft.irfft(full, n=count)
    return np.append(z, z[0])


# --- Profile ---------------------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Profile:
    """A sampled road surface: heights ``z`` (left track) and optionally ``z_right`` at positions ``x``.

    The surface between samples is the linear interpolant. Before ``x[0]`` the surface is flat at ``z[0]``
    (vehicles start on level ground before the profile); beyond ``x[-1]`` it is undefined and evaluation raises
    ParameterError (never extrapolated). Arrays are copied and stored read-only.

    Profiles compare by identity (value equality of arrays is ambiguous).

    Parameters
    ----------
    x : array_like
        Positions along the road [m]; 1-D, finite, strictly increasing, at least 2 points.
    z : array_like
        Left-track heights [m]; same length as ``x``.
    z_right : array_like or None, optional
        Right-track heights [m]; same length as ``x``.

    Examples
    --------
    >>> p = Profile([0.0, 1.0, 2.0], [0.0, 0.1, 0.0])
    >>> p(0.5), p.slope(1.5), p(-3.0)
    (0.05, -0.1, 0.0)
    """

    x: np.ndarray
    z: np.ndarray
    z_right: np.ndarray | None = None

    def __post_init__(self):
        x = _frozen("x", self.x, "m")
        if x.size < 2:
            raise ParameterError(f"x must have at least 2 points m, got {x.size}")
        steps = np.diff(x)
        bad = np.flatnonzero(steps <= 0.0)
        if bad.size:
            i = bad[0]
            positive(f"x[{i + 1}] - x[{i}] (x must be strictly increasing)", float(steps[i]), "m")
        _set(self, x=x, z=self._track("z", self.z, x.size))
        if self.z_right is not None:
            _set(self, z_right=self._track("z_right", self.z_right, x.size))

    @staticmethod
    def _track(name: str, value, size: int) -> np.ndarray:
        """Validate one height track against the number of positions."""
        arr = _frozen(name, value, "m")
        if arr.size != size:
            raise ParameterError(f"{name} must have the same length as x ({size} points), got {arr.size}")
        return arr

    @property
    def length(self) -> float:
        """Length covered by the samples, ``x[-1] - x[0]`` [m]."""
        return float(self.x[-1] - self.x[0])

    @property
    def n_tracks(self) -> int:
        """Number of wheel tracks (1 or 2)."""
        return 1 if self.z_right is None else 2

    def track(self, i: int) -> Profile:
        """Single-track profile of track ``i`` (0 left, 1 right); a single-track profile returns itself."""
        one_of("track", i, (0, 1))
        if self.z_right is None:
            return self
        return Profile(self.x, self.z if i == 0 else self.z_right)

    def _within(self, x) -> np.ndarray:
        """Return query points as an array; raise ParameterError for any beyond x[-1] (no extrapolation)."""
        xq = _query("x", x)
        if xq.size and xq.max() > self.x[-1]:
            end = float(self.x[-1])
            in_range("x", float(xq.max()), -math.inf, end, "m (the profile ends there; no extrapolation)")
        return xq

    @cached_property
    def _segment_slopes(self) -> np.ndarray:
        return np.diff(self.z) / np.diff(self.x)

    def __call__(self, x):
        """Left-track height [m] at ``x`` [m] by linear interpolation (``z[0]`` before ``x[0]``)."""
        return _output(x, np.interp(self._within(x), self.x, self.z))

    def slope(self, x):
        """Slope dz/dx [m/m] of the left track at ``x`` [m] (right-continuous at samples; 0 before ``x[0]``)."""
        k = np.minimum(np.searchsorted(self.x, self._within(x), side="right") - 1, self.x.size - 2)
        return _output(x, np.where(k >= 0, self._segment_slopes[np.maximum(k, 0)], 0.0))


# --- discrete events -------------------------------------------------------------------------------------------------


def _window(x, start: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the local coordinate u = x - start [m] and the mask 0 <= u < length (half-open, right-continuous)."""
    u = _query("x", x) - start
    return u, (u >= 0.0) & (u < length)


class _Bump:
    """Shared evaluation of a bump-like event ``z = A f(u/L)`` for 0 <= u = x - start < L, else 0.

    Subclasses are frozen dataclasses with fields ``length`` and ``start`` and the amplitude field named in
    ``_AMPLITUDE``; they define the unit shape ``f(s)`` and its derivative ``df/ds`` on s in [0, 1].
    """

    _AMPLITUDE = "height"
    _SIGN = 1.0

    def __post_init__(self):
        amplitude = self._AMPLITUDE
        _set(
            self,
            **{amplitude: positive(amplitude, getattr(self, amplitude), "m")},
            length=positive("length", self.length, "m"),
            start=finite("start", self.start, "m"),
        )

    def _amplitude(self) -> float:
        return self._SIGN * getattr(self, self._AMPLITUDE)

    def __call__(self, x):
        """Height z [m] at ``x`` [m]."""
        u, inside = _window(x, self.start, self.length)
        return _output(x, np.where(inside, self._amplitude() * self._shape(u / self.length), 0.0))

    def slope(self, x):
        """Exact slope dz/dx = (A/L) f'(u/L) [m/m] at ``x`` [m]; 0 outside [start, start + L)."""
        u, inside = _window(x, self.start, self.length)
        return _output(x, np.where(inside, self._amplitude() / self.length * self._shape_slope(u / self.length), 0.0))


def _haversine(s):
    return 0.5 * (1.0 - np.cos(2.0 * np.pi * s))


def _haversine_slope(s):
    return np.pi * np.sin(2.0 * np.pi * s)


@dataclass(frozen=True)
class CosineBump(_Bump):
    """Haversine bump, ``z = h/2 (1 - cos(2 pi (x - start)/L))`` on [start, start + L], else 0.

    Parameters
    ----------
    height : float
        Bump height h [m]; > 0.
    length : float
        Bump length L [m]; > 0.
    start : float, optional
        Position of the leading edge [m].

    Notes
    -----
    Smooth in height and slope; excitation frequency about v/L at speed v (iso.md section 1.5).
    """

    height: float
    length: float
    start: float = 0.0

    _shape = staticmethod(_haversine)
    _shape_slope = staticmethod(_haversine_slope)


@dataclass(frozen=True)
class HalfSineBump(_Bump):
    """Half-sine bump, ``z = h sin(pi (x - start)/L)`` on [start, start + L], else 0.

    Parameters
    ----------
    height : float
        Bump height h [m]; > 0.
    length : float
        Bump length L [m]; > 0.
    start : float, optional
        Position of the leading edge [m].

    Notes
    -----
    The slope jumps from 0 to ``pi h/L`` at the leading edge and from ``-pi h/L`` to 0 at the trailing edge
    (iso.md section 1.5).
    """

    height: float
    length: float
    start: float = 0.0

    @staticmethod
    def _shape(s):
        return np.sin(np.pi * s)

    @staticmethod
    def _shape_slope(s):
        return np.pi * np.cos(np.pi * s)


@dataclass(frozen=True)
class SpeedHump(_Bump):
    """Parabolic traffic-calming hump, ``z = 4 h u (L - u)/L^2`` for 0 <= u = x - start <= L, else 0.

    Parameters
    ----------
    height : float, optional
        Hump height h [m]; default 0.089 m (3.5 in).
    length : float, optional
        Hump length L [m]; default 3.66 m (12 ft).
    start : float, optional
        Position of the leading edge [m].

    Notes
    -----
    ITE traffic-calming humps are 12-14 ft long and 3-4 in high, with parabolic, circular or sinusoidal
    shapes; the default is the 3.5 in x 12 ft hump (85th-percentile crossing speed 19 mph)
    (http://www.ite.org/traffic/hump.asp, via iso.md section 1.5). Use :class:`CosineBump` for the sinusoidal
    shape.
    """

    height: float = 0.089
    length: float = 3.66
    start: float = 0.0

    @staticmethod
    def _shape(s):
        return 4.0 * s * (1.0 - s)

    @staticmethod
    def _shape_slope(s):
        return 4.0 * (1.0 - 2.0 * s)


@dataclass(frozen=True)
class Pothole(_Bump):
    """Cosine dip, ``z = -d/2 (1 - cos(2 pi (x - start)/L))`` on [start, start + L], else 0.

    Parameters
    ----------
    depth : float
        Depth d [m]; > 0.
    length : float
        Length L [m]; > 0.
    start : float, optional
        Position of the leading edge [m].
    """

    depth: float
    length: float
    start: float = 0.0

    _AMPLITUDE = "depth"
    _SIGN = -1.0
    _shape = staticmethod(_haversine)
    _shape_slope = staticmethod(_haversine_slope)


@dataclass(frozen=True)
class Step:
    """Ramped step: 0 before ``start``, rising linearly to ``height`` over ``ramp_length``, then ``height``.

    Parameters
    ----------
    height : float
        Step height [m]; negative for a step down, non-zero.
    start : float, optional
        Position where the ramp begins [m].
    ramp_length : float, optional
        Length of the ramp [m]; > 0 so that the slope ``height/ramp_length`` is finite. Default 0.05 m, short
        against the 0.25 m tyre footprint, so the input is step-like for body and wheel modes.
    """

    height: float
    start: float = 0.0
    ramp_length: float = 0.05

    def __post_init__(self):
        height = finite("height", self.height, "m")
        if height == 0.0:
            raise ParameterError(f"height must be a finite non-zero number m, got {self.height!r}")
        _set(
            self,
            height=height,
            start=finite("start", self.start, "m"),
            ramp_length=positive("ramp_length", self.ramp_length, "m"),
        )

    def __call__(self, x):
        u = _query("x", x) - self.start
        return _output(x, self.height * np.clip(u / self.ramp_length, 0.0, 1.0))

    def slope(self, x):
        """Exact slope ``height/ramp_length`` on [start, start + ramp_length), else 0 [m/m]."""
        _, inside = _window(x, self.start, self.ramp_length)
        return _output(x, np.where(inside, self.height / self.ramp_length, 0.0))


@dataclass(frozen=True, init=False)
class Ramp:
    """Constant grade: 0 before ``start``, ``slope (x - start)`` after it, held after ``length`` if set.

    Parameters
    ----------
    slope : float
        Grade [m/m] (0.05 is a 5 % climb); stored as ``grade`` so that ``slope(x)`` stays the slope method of
        every event.
    start : float, optional
        Position where the grade begins [m].
    length : float or None, optional
        Length of the graded section [m]; ``None`` (default) means the grade continues indefinitely.
    """

    grade: float
    start: float
    length: float | None

    def __init__(self, slope: float, start: float = 0.0, length: float | None = None):
        _set(
            self,
            grade=finite("slope", slope, "m/m"),
            start=finite("start", start, "m"),
            length=None if length is None else positive("length", length, "m"),
        )

    def _run(self) -> float:
        return math.inf if self.length is None else self.length

    def __call__(self, x):
        u = _query("x", x) - self.start
        return _output(x, self.grade * np.clip(u, 0.0, self._run()))

    def slope(self, x):
        """Exact slope [m/m]: the grade on [start, start + length), else 0."""
        _, inside = _window(x, self.start, self._run())
        return _output(x, np.where(inside, self.grade, 0.0))


@dataclass(frozen=True)
class Sine:
    """Sinusoidal road, ``z = a sin(2 pi x/lambda + phase)`` for all x.

    Parameters
    ----------
    amplitude : float
        Amplitude a [m]; > 0.
    wavelength : float
        Wavelength lambda [m]; > 0 (spatial frequency 1/lambda cycle/m).
    phase : float, optional
        Phase at x = 0 [rad].
    """

    amplitude: float
    wavelength: float
    phase: float = 0.0

    def __post_init__(self):
        _set(
            self,
            amplitude=positive("amplitude", self.amplitude, "m"),
            wavelength=positive("wavelength", self.wavelength, "m"),
            phase=finite("phase", self.phase, "rad"),
        )

    def __call__(self, x):
        return _output(x, self.amplitude * np.sin(2.0 * np.pi * _query("x", x) / self.wavelength + self.phase))

    def slope(self, x):
        """Exact slope ``(2 pi a/lambda) cos(2 pi x/lambda + phase)`` [m/m]."""
        k = 2.0 * np.pi / self.wavelength
        return _output(x, self.amplitude * k * np.cos(k * _query("x", x) + self.phase))


@dataclass(frozen=True)
class SweptSine:
    """Linear sweep in spatial frequency, for frequency-response tests.

    .. math::

        z(x) = a \\sin\\theta(x), \\quad \\theta(x) = 2\\pi\\left(n_s x + \\frac{(n_e - n_s) x^2}{2 L}\\right),
        \\qquad 0 \\le x \\le L,

    so the instantaneous spatial frequency ``theta'/(2 pi)`` runs linearly from ``n_start`` to ``n_end``; zero
    outside [0, L]. The height is continuous at x = 0 and jumps to 0 at x = L unless ``sin theta(L) = 0``
    (use :func:`taper` on a sampled sweep to fade it).

    Parameters
    ----------
    amplitude : float
        Amplitude a [m]; > 0.
    n_start, n_end : float
        Spatial frequencies at x = 0 and x = L [cycle/m]; > 0.
    length : float
        Sweep length L [m]; > 0.
    """

    amplitude: float
    n_start: float
    n_end: float
    length: float

    def __post_init__(self):
        _set(
            self,
            amplitude=positive("amplitude", self.amplitude, "m"),
            n_start=positive("n_start", self.n_start, "cycle/m"),
            n_end=positive("n_end", self.n_end, "cycle/m"),
            length=positive("length", self.length, "m"),
        )

    def frequency(self, x):
        """Instantaneous spatial frequency ``n_start + (n_end - n_start) x/L`` [cycle/m] at ``x`` [m]."""
        return _output(x, self.n_start + (self.n_end - self.n_start) * _query("x", x) / self.length)

    def _phase(self, u: np.ndarray) -> np.ndarray:
        """theta(u) [rad]."""
        return 2.0 * np.pi * (self.n_start * u + 0.5 * (self.n_end - self.n_start) * u**2 / self.length)

    def __call__(self, x):
        u, inside = _window(x, 0.0, self.length)
        return _output(x, np.where(inside | (u == self.length), self.amplitude * np.sin(self._phase(u)), 0.0))

    def slope(self, x):
        """Exact slope ``2 pi a n(x) cos theta(x)`` on [0, L), else 0 [m/m]."""
        u, inside = _window(x, 0.0, self.length)
        gain = 2.0 * np.pi * self.amplitude * np.asarray(self.frequency(u))
        return _output(x, np.where(inside, gain * np.cos(self._phase(u)), 0.0))


# --- composition, sampling, filters ----------------------------------------------------------------------------------


def _road_function(name: str, f, *, slope: bool):
    """Return ``f``; raise ParameterError unless it is callable (and has a ``slope(x)`` method if ``slope``)."""
    if not callable(f) or (slope and not callable(getattr(f, "slope", None))):
        need = " with a slope(x) method" if slope else ""
        raise ParameterError(f"{name} must be a road function z(x) [m]{need}, got {f!r}")
    return f


@dataclass(frozen=True)
class Composite:
    """Sum of road functions, ``z(x) = sum_k part_k(x)``, with the exact slope ``sum_k part_k.slope(x)``.

    Made by :func:`compose` when the base is not a :class:`Profile`; sample it with :func:`sampled`.

    Parameters
    ----------
    parts : tuple of callables
        Road functions ``z(x)`` [m], each with a ``slope(x)`` method [m/m].
    """

    parts: tuple

    def __post_init__(self):
        _set(self, parts=tuple(self.parts))
        if not self.parts:
            raise ParameterError("parts must hold at least one road function z(x) [m], got none")
        for i, part in enumerate(self.parts):
            _road_function(f"parts[{i}]", part, slope=True)

    def __call__(self, x):
        return _output(x, sum(np.asarray(part(x), dtype=float) for part in self.parts))

    def slope(self, x):
        """Exact slope, the sum of the parts' slopes [m/m]."""
        return _output(x, sum(np.asarray(part.slope(x), dtype=float) for part in self.parts))


def compose(base, *events):
    """Place events on a base road: ``z(x) = base(x) + sum_k event_k(x)``.

    Parameters
    ----------
    base : Profile or callable
        The base road. A :class:`Profile` (e.g. a random road) keeps its grid and its tracks.
    *events : callable
        Road functions ``z(x)`` [m] such as :class:`CosineBump`; they span the road width (added to every track).

    Returns
    -------
    Profile or Composite
        For a Profile base, a Profile on the base's grid: the events are sampled at ``base.x``, so sample the base
        more finely first (:func:`sampled`) to keep features shorter than its step. Otherwise a
        :class:`Composite` with exact height and slope.

    Examples
    --------
    >>> road = compose(Step(0.05, start=1.0), CosineBump(0.1, 2.0, start=3.0))
    >>> round(road(4.0), 12), road.slope(0.5)
    (0.15, 0.0)
    """
    exact = not isinstance(base, Profile)
    if exact:
        _road_function("base", base, slope=True)
    for i, event in enumerate(events):
        _road_function(f"events[{i}]", event, slope=exact)
    if exact:
        return Composite((base, *events))
    bumps = sum((np.asarray(event(base.x), dtype=float) for event in events), np.zeros_like(base.x))
    right = None if base.z_right is None else base.z_right + bumps
    return Profile(base.x, base.z + bumps, right)


def sampled(f, x) -> Profile:
    """Sample a road function (or resample a Profile) at positions ``x`` [m]; the only resampling in this module.

    Parameters
    ----------
    f : callable
        Road function ``z(x)`` [m]; a two-track :class:`Profile` is sampled on both tracks.
    x : array_like
        Sample positions [m]; 1-D, finite, strictly increasing, at least 2 points.

    Returns
    -------
    Profile
    """
    xs = Profile(x, np.zeros(np.size(x))).x  # validates x as Profile positions
    if isinstance(f, Profile) and f.n_tracks == 2:
        return Profile(xs, f(xs), f.track(1)(xs))
    return Profile(xs, _road_function("f", f, slope=False)(xs))


def taper(profile: Profile, length: float) -> Profile:
    """Fade both ends of a profile to zero height with a cosine (Tukey) taper.

    .. math:: z_t(x) = z(x) \\cdot \\tfrac12 \\left(1 - \\cos(\\pi u/\\ell)\\right) \\text{ for } u < \\ell, \\quad
              u = \\min(x - x_0, x_{end} - x)

    Parameters
    ----------
    profile : Profile
        Road to taper (every track).
    length : float
        Taper length at each end [m]; in (0, profile.length/2].

    Returns
    -------
    Profile
        Same grid; heights are 0 at both ends, so the flat lead-in before ``x[0]`` is level with the road.
    """
    ell = positive("length", length, "m")
    in_range("length", ell, 0.0, 0.5 * profile.length, "m (half the profile)")
    u = np.minimum(profile.x - profile.x[0], profile.x[-1] - profile.x)
    weight = np.where(u < ell, 0.5 * (1.0 - np.cos(np.pi * u / ell)), 1.0)
    right = None if profile.z_right is None else profile.z_right * weight
    return Profile(profile.x, profile.z * weight, right)


def _running_integral(x: np.ndarray, z: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Exact integral of the piecewise-linear z from x[0] to each q in [x[0], x[-1]] [m^2]."""
    knots = np.concatenate(([0.0], np.cumsum(0.5 * (z[1:] + z[:-1]) * np.diff(x))))
    k = np.clip(np.searchsorted(x, q, side="right") - 1, 0, x.size - 2)
    d = q - x[k]
    return knots[k] + z[k] * d + 0.5 * (z[k + 1] - z[k]) / (x[k + 1] - x[k]) * d**2


def _moving_average(x: np.ndarray, z: np.ndarray, length: float) -> np.ndarray:
    """Centred moving average of the piecewise-linear z over ``length``; the window shrinks symmetrically at ends."""
    half = np.minimum(0.5 * length, np.minimum(x - x[0], x[-1] - x))
    base = z[0]
    upper = _running_integral(x, z - base, x + half)
    lower = _running_integral(x, z - base, x - half)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(half > 0.0, (upper - lower) / (2.0 * half), z - base)
    return mean + base


def envelope(profile: Profile, length: float) -> Profile:
    """Tyre enveloping filter: the centred moving average of the surface over a contact length.

    .. math:: z_e(x) = \\frac{1}{2h} \\int_{x-h}^{x+h} z(s)\\, ds, \\qquad h = \\min(\\ell/2,\\ x - x_0,\\ x_{end} - x)

    The integral is exact for the piecewise-linear surface, so non-uniform grids are fine. Within ``length/2`` of
    either end the window shrinks symmetrically (no extrapolation), so the end samples are unchanged. For a
    sinusoid of wavelength lambda the gain is ``sin(pi l/lambda)/(pi l/lambda)``.

    Parameters
    ----------
    profile : Profile
        Road to filter (every track).
    length : float
        Contact (footprint) length l [m]; > 0.

    Returns
    -------
    Profile
        Same grid as ``profile``.
    """
    ell = positive("length", length, "m")
    right = None if profile.z_right is None else _moving_average(profile.x, profile.z_right, ell)
    return Profile(profile.x, _moving_average(profile.x, profile.z, ell), right)


# --- measured profiles -----------------------------------------------------------------------------------------------


def _read_csv(path: str) -> np.ndarray:
    """Read numeric rows from a CSV/whitespace file; leading non-numeric lines and '#' lines are headers."""
    rows: list[list[float]] = []
    with open(path, encoding="utf-8") as handle:
        for lineno, line in enumerate(handle, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            delimiter = "," if "," in text else (";" if ";" in text else None)
            try:
                values = [float(field) for field in text.split(delimiter)]
            except ValueError:
                if rows:
                    raise ParameterError(f"{path}, line {lineno}: expected numbers, got {text!r}") from None
                continue
            if rows and len(values) != len(rows[0]):
                raise ParameterError(
                    f"{path}, line {lineno}: expected {len(rows[0])} columns like the first data row, "
                    f"got {len(values)}"
                )
            rows.append(values)
    if not rows:
        raise ParameterError(f"{path}: no numeric rows (expected columns distance, height[, right height])")
    return np.array(rows)


def load_profile(path, *, dx: float | None = None) -> Profile:
    """Load a measured profile from CSV or NPY.

    Parameters
    ----------
    path : str or os.PathLike
        ``.npy`` (a 2-D array) or a text file (comma, semicolon or whitespace separated) with columns
        distance [m], height [m] and optionally right-track height [m]. Text files may start with header
        lines; lines starting with ``#`` are ignored.
    dx : float, optional
        Resample onto the uniform grid ``x[0] + k dx`` [m] (linear interpolation, through :func:`sampled`).
        Without it the samples are returned as they are: never resampled silently.

    Returns
    -------
    Profile

    Raises
    ------
    ParameterError
        NaN or infinite values, non-increasing distance, fewer than 2 points, or a wrong number of columns;
        the message names the file and the field (x = distance, z = height, z_right = right height).
    """
    step = None if dx is None else positive("dx", dx, "m")
    name = os.fspath(path)
    data = np.load(name, allow_pickle=False) if name.lower().endswith(".npy") else _read_csv(name)
    if data.ndim != 2 or data.shape[1] not in (2, 3):
        raise ParameterError(f"{name}: expected columns distance, height[, right height], got shape {data.shape}")
    try:
        profile = Profile(data[:, 0], data[:, 1], data[:, 2] if data.shape[1] == 3 else None)
    except ParameterError as err:
        raise ParameterError(f"{name}: {err} (x = distance, z = height, z_right = right height)") from None
    if step is None:
        return profile
    count = math.floor(profile.length / step + 1e-9)
    if count < 1:
        raise ParameterError(f"dx must be <= the profile length {profile.length} m, got {dx!r}")
    return sampled(profile, profile.x[0] + step * np.arange(count + 1))


# --- analysis --------------------------------------------------------------------------------------------------------


def welch_psd(profile: Profile, *, nperseg: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One-sided displacement PSD of the left track by Welch's method (Hann window, 50 % overlap).

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road; use ``profile.track(1)`` for the right track.
    nperseg : int, optional
        Segment length [samples], in [8, len(x)]; default ``max(256, len(x)//8)`` (at most len(x)), i.e. about
        15 averages of 1/8 of the record.

    Returns
    -------
    n : ndarray
        Spatial frequency [cycle/m], from 0 to 1/(2 dx).
    G : ndarray
        PSD [m^3] (m^2 per cycle/m), comparable with :meth:`RoadPSD.psd`.
    """
    dx = _uniform_step(profile, "welch_psd")
    count = profile.x.size
    if nperseg is None:
        nperseg = min(count, max(256, count // 8))
    else:
        nperseg = integer("nperseg", nperseg, 8, count, "samples")
    return scipy.signal.welch(profile.z, fs=1.0 / dx, nperseg=nperseg)


def _golden_car_response(slope: np.ndarray, dt: float, state0: np.ndarray) -> np.ndarray:
    """Suspension-stroke output ``zu' - zs'`` of the Golden Car after each input sample.

    Exact (zero-order-hold) discretisation ``X <- expm(A dt) X + A^-1 (expm(A dt) - I) B s_i``, evaluated in the
    modal coordinates of A: with ``A = W diag(lam) W^-1`` each mode obeys the first-order recursion
    ``q <- exp(lam dt) q + expm1(lam dt)/lam (W^-1 B) s_i``, run by ``scipy.signal.lfilter``.
    """
    k1, k2, c, mu = (_GOLDEN_CAR[key] for key in ("k1", "k2", "c", "mu"))
    a = np.array(
        [[0.0, 1.0, 0.0, 0.0], [-k2, -c, k2, c], [0.0, 0.0, 0.0, 1.0], [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]]
    )
    b = np.array([0.0, 0.0, 0.0, k1 / mu])
    lam, modes = np.linalg.eig(a)
    gain = np.linalg.solve(modes, b) * np.expm1(lam * dt) / lam
    q0 = np.linalg.solve(modes, state0)
    weight = modes[2] - modes[0]
    pole = np.exp(lam * dt)
    drive = slope.astype(complex)
    out = np.zeros(slope.size)
    for j in range(lam.size):
        q, _ = scipy.signal.lfilter([gain[j]], [1.0, -pole[j]], drive, zi=[pole[j] * q0[j]])
        out += (weight[j] * q).real
    return out


def iri(profile: Profile) -> float:
    """International Roughness Index of the left track [m/km] by the Golden Car (ASTM E1926; Sayers 1995).

    Procedure:

    1. Smoothed slope input ``s_i = (z_{i+b} - z_i)/(b dx)``, ``b = max(1, nint(0.25/dx))``: the 0.25 m
       moving average (tyre footprint) and the conversion to slope in one step.
    2. Initial state ``X = [s0, 0, s0, 0]``, ``s0`` the mean slope over the first 11 m (0.5 s at 80 km/h).
    3. Quarter car at 80 km/h, normalised by the sprung mass: K1 = kt/ms = 653 1/s^2, K2 = ks/ms = 63.3 1/s^2,
       C = cs/ms = 6.0 1/s, U = mu/ms = 0.15; state ``[zs', zs'', zu', zu'']`` in slope units,

       .. math::

           \\dot X = \\begin{bmatrix} 0&1&0&0\\\\ -K_2&-C&K_2&C\\\\ 0&0&0&1\\\\
           K_2/U & C/U & -(K_1+K_2)/U & -C/U \\end{bmatrix} X + \\begin{bmatrix}0\\\\0\\\\0\\\\K_1/U\\end{bmatrix} s,

       stepped exactly over ``dt = dx/v`` with ``expm(A dt)`` (input held over each step).
    4. ``IRI = 1000 mean_i |zu' - zs'|`` (average rectified suspension slope), in m/km.

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road, longer than the 0.25 m base; use ``profile.track(1)`` for the right track.

    Returns
    -------
    float
        IRI [m/km] (= mm/m) over the whole profile.

    References
    ----------
    Sayers (1995), TRR 1501; ASTM E1926; World Bank Technical Papers 45/46 (1986).
    """
    dx = _uniform_step(profile, "iri")
    z = profile.z
    base = max(1, math.floor(_IRI_BASE / dx + 0.5))  # rounds half up, like Sayers' FORTRAN NINT
    if z.size <= base:
        raise ParameterError(f"profile.length must exceed the IRI base {_IRI_BASE} m, got {profile.length} m")
    lead = min(math.floor(_IRI_LEAD / dx + 0.5), z.size - 1)
    s0 = (z[lead] - z[0]) / (lead * dx)
    slope = (z[base:] - z[:-base]) / (base * dx)
    stroke = _golden_car_response(slope, dx / IRI_SPEED, np.array([s0, 0.0, s0, 0.0]))
    return 1000.0 * float(np.mean(np.abs(stroke)))


def _iso_class(gd_n0: float) -> str:
    """Return the ISO 8608 letter whose range [mean/2, 2 mean) holds ``gd_n0`` [m^3] (A open below, H above)."""
    for letter, mean in ISO8608_CLASSES.items():
        if gd_n0 < 2.0 * mean:
            return letter
    return "H"


def iso8608_class(profile: Profile) -> tuple[str, float]:
    """ISO 8608 class of a profile from a w = 2 fit of its Welch PSD.

    The Welch estimate (:func:`welch_psd`) gives per-bin values ``G_i (n_i/n0)^2``; they are averaged in
    1/3-octave bands about ``n0 2^(k/3)``, and the least-squares fit of ``log Gd(n0)`` with slope fixed at
    -2 over those bands is their mean log:

    .. math:: \\log \\hat G_d(n_0) = \\frac{1}{K}\\sum_{k} \\log \\Big\\langle G_i (n_i/n_0)^2 \\Big\\rangle_{k}

    over the standard band 0.011-2.83 cycle/m, cut to what the record resolves (from 4 Welch bins up to the
    Nyquist frequency). The class is the one whose range [mean/2, 2 mean) holds the estimate.

    Parameters
    ----------
    profile : Profile
        Uniformly sampled road (left track).

    Returns
    -------
    letter : str
        "A" to "H".
    gd_n0 : float
        Fitted ``Gd(n0)`` [m^3].
    """
    n, g = welch_psd(profile)
    inside = (n >= max(ISO8608_BAND[0], 4.0 * n[1])) & (n <= min(ISO8608_BAND[1], n[-1]))
    if not inside.any():
        raise ParameterError(
            f"profile resolves no part of {ISO8608_BAND} cycle/m (it resolves {4.0 * n[1]}-{n[-1]} cycle/m); "
            "use a longer or finer record"
        )
    scaled = g[inside] * (n[inside] / _N0) ** 2
    band = np.round(3.0 * np.log2(n[inside] / _N0)).astype(int)
    _, index = np.unique(band, return_inverse=True)
    band_mean = np.bincount(index, weights=scaled) / np.bincount(index)
    gd_n0 = float(np.exp(np.mean(np.log(band_mean))))
    return _iso_class(gd_n0), gd_n0
