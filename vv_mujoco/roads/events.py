"""Discrete road events: bumps, humps, potholes, steps, ramps, sines and sweeps as exact height functions ``z(x)``
[m] over distance ``x`` [m], each with its exact ``slope(x)`` [m/m], and their sum.

References
----------
Speed humps: Institute of Transportation Engineers (ITE), traffic-calming guidance on speed humps,
http://www.ite.org/traffic/hump.asp (12-14 ft long, 3-4 in high; parabolic, circular or sinusoidal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import ParameterError, array, bounded, finite
from ..bounds import MAX_GRADE, MAX_ROAD_HEIGHT, ROAD_LENGTH_RANGE
from ._common import assign, road_function, scalar_like
from .profiles import Profile
from .spectra import spatial_frequency

__all__ = ["CosineBump", "HalfSineBump", "SpeedHump", "Pothole", "Step", "Ramp", "Sine", "SweptSine", "Composite",
           "compose"]


def _height(name: str, value) -> float:
    """A road-event height or amplitude [m]: > 0 and at most :data:`~vv_mujoco.bounds.MAX_ROAD_HEIGHT`."""
    return bounded(name, value, "m", MAX_ROAD_HEIGHT, source="vv_mujoco.bounds.MAX_ROAD_HEIGHT")


def _length(name: str, value) -> float:
    """A road-event length or wavelength [m] within :data:`~vv_mujoco.bounds.ROAD_LENGTH_RANGE`."""
    low, high = ROAD_LENGTH_RANGE
    return bounded(name, value, "m", high, low=low, what="a length", source="vv_mujoco.bounds.ROAD_LENGTH_RANGE")


def _grade(value) -> float:
    """A road grade [m/m] of magnitude at most :data:`~vv_mujoco.bounds.MAX_GRADE`."""
    x = finite("slope", value, "m/m")
    if abs(x) > MAX_GRADE:
        raise ParameterError(f"slope must be a grade in [-{MAX_GRADE:g}, {MAX_GRADE:g}] m/m (vv_mujoco.bounds."
                             f"MAX_GRADE), got {x:.6g}")
    return x


def _window(x, start: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the local coordinate u = x - start [m] and the mask 0 <= u < length (half-open, right-continuous)."""
    u = array("x", x, "m") - start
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
        assign(
            self,
            **{amplitude: _height(amplitude, getattr(self, amplitude))},
            length=_length("length", self.length),
            start=finite("start", self.start, "m"),
        )

    def _amplitude(self) -> float:
        return self._SIGN * getattr(self, self._AMPLITUDE)

    def __call__(self, x):
        """Height z [m] at ``x`` [m]."""
        u, inside = _window(x, self.start, self.length)
        with np.errstate(over="ignore", invalid="ignore"):  # the shape far outside the window, masked out
            return scalar_like(x, np.where(inside, self._amplitude() * self._shape(u / self.length), 0.0))

    def slope(self, x):
        """Exact slope dz/dx = (A/L) f'(u/L) [m/m] at ``x`` [m]; 0 outside [start, start + L)."""
        u, inside = _window(x, self.start, self.length)
        gain = self._amplitude() / self.length
        with np.errstate(over="ignore", invalid="ignore"):
            return scalar_like(x, np.where(inside, gain * self._shape_slope(u / self.length), 0.0))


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
    Smooth in height and slope; excitation frequency about v/L at speed v.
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
    The slope jumps from 0 to ``pi h/L`` at the leading edge and from ``-pi h/L`` to 0 at the trailing edge, so the
    road rate seen by a tire at speed v jumps by ``pi h v/L`` there.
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
    (Institute of Transportation Engineers, http://www.ite.org/traffic/hump.asp). Use :class:`CosineBump` for the
    sinusoidal shape.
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
        _height("height", abs(height))
        assign(
            self,
            height=height,
            start=finite("start", self.start, "m"),
            ramp_length=_length("ramp_length", self.ramp_length),
        )

    def __call__(self, x):
        u = array("x", x, "m") - self.start
        return scalar_like(x, self.height * np.clip(u / self.ramp_length, 0.0, 1.0))

    def slope(self, x):
        """Exact slope ``height/ramp_length`` on [start, start + ramp_length), else 0 [m/m]."""
        _, inside = _window(x, self.start, self.ramp_length)
        return scalar_like(x, np.where(inside, self.height / self.ramp_length, 0.0))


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
        assign(
            self,
            grade=_grade(slope),
            start=finite("start", start, "m"),
            length=None if length is None else _length("length", length),
        )

    def _run(self) -> float:
        return math.inf if self.length is None else self.length

    def __call__(self, x):
        u = array("x", x, "m") - self.start
        return scalar_like(x, self.grade * np.clip(u, 0.0, self._run()))

    def slope(self, x):
        """Exact slope [m/m]: the grade on [start, start + length), else 0."""
        _, inside = _window(x, self.start, self._run())
        return scalar_like(x, np.where(inside, self.grade, 0.0))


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
        assign(
            self,
            amplitude=_height("amplitude", self.amplitude),
            wavelength=_length("wavelength", self.wavelength),
            phase=finite("phase", self.phase, "rad"),
        )

    def __call__(self, x):
        phase = 2.0 * np.pi * array("x", x, "m") / self.wavelength + self.phase
        return scalar_like(x, self.amplitude * np.sin(phase))

    def slope(self, x):
        """Exact slope ``(2 pi a/lambda) cos(2 pi x/lambda + phase)`` [m/m]."""
        k = 2.0 * np.pi / self.wavelength
        return scalar_like(x, self.amplitude * k * np.cos(k * array("x", x, "m") + self.phase))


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
        assign(
            self,
            amplitude=_height("amplitude", self.amplitude),
            n_start=spatial_frequency("n_start", self.n_start),
            n_end=spatial_frequency("n_end", self.n_end),
            length=_length("length", self.length),
        )

    def frequency(self, x):
        """Instantaneous spatial frequency ``n_start + (n_end - n_start) x/L`` [cycle/m] at ``x`` [m]."""
        return scalar_like(x, self.n_start + (self.n_end - self.n_start) * array("x", x, "m") / self.length)

    def _phase(self, u: np.ndarray) -> np.ndarray:
        """theta(u) [rad]."""
        return 2.0 * np.pi * (self.n_start * u + 0.5 * (self.n_end - self.n_start) * u**2 / self.length)

    def __call__(self, x):
        u, inside = _window(x, 0.0, self.length)
        return scalar_like(x, np.where(inside | (u == self.length), self.amplitude * np.sin(self._phase(u)), 0.0))

    def slope(self, x):
        """Exact slope ``2 pi a n(x) cos theta(x)`` on [0, L), else 0 [m/m]."""
        u, inside = _window(x, 0.0, self.length)
        gain = 2.0 * np.pi * self.amplitude * np.asarray(self.frequency(u))
        return scalar_like(x, np.where(inside, gain * np.cos(self._phase(u)), 0.0))

# --- composition -----------------------------------------------------------------------------------------------------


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
        assign(self, parts=tuple(self.parts))
        if not self.parts:
            raise ParameterError("parts must hold at least one road function z(x) [m], got none")
        for i, part in enumerate(self.parts):
            road_function(f"parts[{i}]", part, slope=True)

    def __call__(self, x):
        return scalar_like(x, sum(np.asarray(part(x), dtype=float) for part in self.parts))

    def slope(self, x):
        """Exact slope, the sum of the parts' slopes [m/m]."""
        return scalar_like(x, sum(np.asarray(part.slope(x), dtype=float) for part in self.parts))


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
        road_function("base", base, slope=True)
    for i, event in enumerate(events):
        road_function(f"events[{i}]", event, slope=exact)
    if exact:
        return Composite((base, *events))
    bumps = sum((np.asarray(event(base.x), dtype=float) for event in events), np.zeros_like(base.x))
    right = None if base.z_right is None else base.z_right + bumps
    return Profile(base.x, base.z + bumps, right)
