"""Sampled road profiles: :class:`Profile` (one or two wheel tracks, piecewise linear), resampling, tapering, the
tyre enveloping filter, and measured profiles from CSV or NPY files.

Distances and heights in [m].
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._checks import ParameterError, array, in_range, one_of, positive
from ._common import assign, road_function, scalar_like

__all__ = ["Profile", "sampled", "taper", "envelope", "load_profile"]


def _frozen(name: str, value, unit: str) -> np.ndarray:
    """Return ``value`` as a read-only copy, a 1-D float array of finite numbers; raise ParameterError naming it."""
    arr = array(name, value, unit, ndims=(1,)).copy()
    arr.setflags(write=False)
    return arr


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
        assign(self, x=x, z=self._track("z", self.z, x.size))
        if self.z_right is not None:
            assign(self, z_right=self._track("z_right", self.z_right, x.size))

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
        xq = array("x", x, "m")
        if xq.size and xq.max() > self.x[-1]:
            end = float(self.x[-1])
            in_range("x", float(xq.max()), -math.inf, end, "m (the profile ends there; no extrapolation)")
        return xq

    @cached_property
    def _segment_slopes(self) -> np.ndarray:
        return np.diff(self.z) / np.diff(self.x)

    def __call__(self, x):
        """Left-track height [m] at ``x`` [m] by linear interpolation (``z[0]`` before ``x[0]``)."""
        return scalar_like(x, np.interp(self._within(x), self.x, self.z))

    def slope(self, x):
        """Slope dz/dx [m/m] of the left track at ``x`` [m] (right-continuous at samples; 0 before ``x[0]``)."""
        k = np.minimum(np.searchsorted(self.x, self._within(x), side="right") - 1, self.x.size - 2)
        return scalar_like(x, np.where(k >= 0, self._segment_slopes[np.maximum(k, 0)], 0.0))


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
    return Profile(xs, road_function("f", f, slope=False)(xs))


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
