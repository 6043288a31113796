"""ISO 8608 road spectra: the displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w``, its classes, the coherence of two
wheel tracks, and random-phase synthesis of road profiles.

Distances in [m], spatial frequency ``n`` in [cycle/m], displacement PSDs in [m^3] (m^2 per cycle/m).

References
----------
ISO 8608:2016, *Mechanical vibration - Road surface profiles - Reporting of measured data*: the fitted PSD
``Gd(n) = Gd(n0) (n/n0)^-w`` with n0 = 0.1 cycle/m and w = 2, and the road classes of Annex C, Table C.2.
Kamash, K. M. A. & Robson, J. D. (1978), "The application of isotropy in road surface modelling",
J. Sound Vib. 57(1), 89-100.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.special

from .._checks import ParameterError, array, bounded, in_range, is_number, one_of, positive, shown
from ..bounds import MAX_ROAD_PSD, MAX_WAVINESS, SPATIAL_FREQUENCY_RANGE
from ._common import assign, scalar_like
from .profiles import Profile

__all__ = ["ISO8608_BAND", "ISO8608_CLASSES", "ISO8608_N0", "RoadPSD", "check_psd", "coherence_model", "track_model",
           "spatial_frequency", "track_ratio"]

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

ISO8608_N0: float = 0.1
"""ISO 8608 reference spatial frequency n0 [cycle/m]."""

_TRACK_CHOICES = ("identical", "independent")
_RHO = "(cross-spectral ratio rho, dimensionless)"


def spatial_frequency(name: str, value) -> float:
    """Return ``value`` as a spatial frequency [cycle/m]; raise unless it is within
    :data:`vv_mujoco.bounds.SPATIAL_FREQUENCY_RANGE`."""
    low, high = SPATIAL_FREQUENCY_RANGE
    return bounded(name, value, "cycle/m", high, low=low, what="a spatial frequency",
                   source="vv_mujoco.bounds.SPATIAL_FREQUENCY_RANGE")


def _rng(seed) -> np.random.Generator:
    """Return a Generator from an int seed >= 0 or a Generator (passed through)."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(f"seed must be an int >= 0 or a numpy.random.Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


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
    x = 2.0 * np.pi * np.abs(array("n", n, "cycle/m")) * bw
    with np.errstate(invalid="ignore"):  # 0 * inf at x = 0, replaced by the limit 1
        rho = 2.0 ** (1.0 - nu) / scipy.special.gamma(nu) * x**nu * scipy.special.kv(nu, x)
    return scalar_like(n, np.where(x > 0.0, rho, 1.0))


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
    n0: float = ISO8608_N0
    n_min: float | None = None
    n_max: float | None = None

    def __post_init__(self):
        assign(
            self,
            gd_n0=bounded("gd_n0", self.gd_n0, "m^3", MAX_ROAD_PSD),
            w=bounded("w", self.w, "(dimensionless)", MAX_WAVINESS),
            n0=spatial_frequency("n0", self.n0),
        )
        if self.n_min is not None:
            assign(self, n_min=spatial_frequency("n_min", self.n_min))
        if self.n_max is not None:
            assign(self, n_max=spatial_frequency("n_max", self.n_max))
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
        return cls(ISO8608_CLASSES[letter], 2.0, ISO8608_N0, n_min, n_max)

    def _power_law(self, n: np.ndarray) -> np.ndarray:
        """Return ``gd_n0 (n/n0)^-w`` for n > 0 (no band limits)."""
        return self.gd_n0 * (n / self.n0) ** (-self.w)

    def psd(self, n):
        """Displacement PSD ``Gd(n)`` [m^3] at spatial frequency ``n`` [cycle/m].

        Zero for ``n <= 0`` and outside ``[n_min, n_max]`` where those are set.
        """
        nq = array("n", n, "cycle/m")
        inside = nq > 0.0
        if self.n_min is not None:
            inside &= nq >= self.n_min
        if self.n_max is not None:
            inside &= nq <= self.n_max
        out = np.zeros_like(nq)
        out[inside] = self._power_law(nq[inside])
        return scalar_like(n, out)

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
        return scalar_like(freq_hz, np.asarray(self.psd(array("freq_hz", freq_hz, "Hz") / v)) / v)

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
            callable ``rho(n)`` maps spatial frequency [cycle/m] to [0, 1] (e.g. :func:`coherence_model`). A
            constant rho < 1 keeps the longest waves partly independent too, so on long records the two tracks
            drift apart (0.62 m at x = 0 in a 72 km class C pair, rho = 0.5, seed 0); :func:`coherence_model`, which
            tends to 1 at long wavelengths, is the physical choice for two wheel tracks.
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
        low = spatial_frequency("n_min", n_min) if n_min is not None else self.n_min
        high = spatial_frequency("n_max", n_max) if n_max is not None else self.n_max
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


def check_psd(road) -> RoadPSD:
    """Return ``road``; raise :class:`~vv_mujoco.ParameterError` unless it is a :class:`RoadPSD`."""
    if not isinstance(road, RoadPSD):
        raise ParameterError(f"road must be a vv_mujoco.RoadPSD (e.g. RoadPSD.iso8608('C')), got {shown(road)}")
    return road


def track_model(tracks, layout):
    """The right track relative to the left on a vehicle, as ``tracks`` of :meth:`RoadPSD.sample` and the expected
    costs of :class:`~vv_mujoco.control.LQR` take it.

    Parameters
    ----------
    tracks : "identical", "independent", "coherence", float or callable
        The right track's model (as :meth:`RoadPSD.sample` takes it); ``"coherence"`` is the isotropic-road
        :func:`coherence_model` of the layout's track width [m] (the largest lateral distance between corners).
    layout : Layout
        The vehicle's layout (:meth:`QuarterCar.layout <vv_mujoco.QuarterCar.layout>`, ...).

    Returns
    -------
    None for a vehicle on one track, else ``tracks`` (the coherence model bound to the track width).
    """
    if len(set(layout.tracks)) == 1:
        return None
    if tracks == "coherence":
        width = float(np.ptp([c.y for c in layout.corners]))
        return functools.partial(coherence_model, track_width=width)
    return tracks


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
    n = array("n", n, "cycle/m")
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
    if not is_number(tracks):
        raise ParameterError(
            f"tracks must be None, 'identical', 'independent', a number in [0, 1] or a callable rho(n), "
            f"got {shown(tracks)}"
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
