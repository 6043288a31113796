"""The road seen by each corner: speed, tracks, delays and slopes (shared by the simulator and the ODE reference).

At time t the corner j stands at road distance ``s_j(t) = S(t) - (x_front - x_j)`` with ``S(t) = int_0^t v dt``:
the front corners start at distance 0 and each other corner meets the same road once the car has moved on by
``x_front - x_j`` (after ``(x_front - x_j) / v`` at constant speed). Corners with ``y < 0`` run on the right track,
all others on the left one. The road under a corner rises at ``v(t) dz/dx``.
"""

from __future__ import annotations

import numpy as np

from scipy.integrate import cumulative_simpson

from .._checks import ParameterError, positive

__all__ = ["RoadInput", "Speed", "as_speed", "distances"]

_SLOPE_STEP = 1e-4  # [m] central-difference step for roads that have no exact slope() method
_SPEED_GRID = 1e-4  # [s] grid of the distance table of a time-varying speed (Simpson; linear between nodes)


class Speed:
    """Forward speed: a constant [m/s] > 0, or a vectorized callable ``v(t)`` [s -> m/s] >= 0.

    ``distance(t)`` is ``v t`` for a constant, else ``int_0^t v`` from a cumulative-Simpson table on a
    :data:`_SPEED_GRID` grid, extended as later times are asked for.
    """

    def __init__(self, speed):
        self.profile = speed if callable(speed) else None
        self.constant = None if self.profile else positive("speed", speed, "m/s")
        self._table = (np.zeros(1), np.zeros(1))

    def __call__(self, t) -> np.ndarray:
        """Speed [m/s] at times ``t`` [s]."""
        t = np.asarray(t, dtype=float)
        if self.constant is not None:
            return np.full_like(t, self.constant)
        v = np.asarray(self.profile(t), dtype=float) * np.ones_like(t)
        if not np.all(np.isfinite(v)) or np.any(v < 0):
            raise ParameterError("speed(t) must return finite speeds >= 0 m/s")
        return v

    def distance(self, t) -> np.ndarray:
        """Distance travelled [m] at times ``t`` [s] >= 0."""
        t = np.asarray(t, dtype=float)
        if self.constant is not None:
            return self.constant * t
        grid, table = self._table
        if t.size and t.max() > grid[-1]:
            grid = np.arange(0.0, t.max() + 2 * _SPEED_GRID, _SPEED_GRID)
            table = cumulative_simpson(self(grid), x=grid, initial=0.0)
            self._table = (grid, table)
        return np.interp(t, grid, table)


def as_speed(speed) -> Speed:
    """``speed`` itself if it is a :class:`Speed` (keeping its distance table), else ``Speed(speed)``."""
    return speed if isinstance(speed, Speed) else Speed(speed)


def distances(layout, speed, t) -> np.ndarray:
    """Road distance [m] under every corner of ``layout`` at times ``t`` [s]: ``S(t) - (x_front - x_j)``, (nt, nc)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    return as_speed(speed).distance(t)[:, None] - np.array(layout.setbacks)[None, :]


class RoadInput:
    """Road height and slope per track, from a callable ``z(x)``, a two-track Profile, or a (left, right) pair."""

    def __init__(self, road):
        if isinstance(road, RoadInput):
            self.tracks = road.tracks
            return
        if isinstance(road, (tuple, list)):
            if len(road) != 2:
                raise ParameterError(f"road as a sequence must be (left, right), got {len(road)} items")
            self.tracks = tuple(road)
        elif hasattr(road, "track") and getattr(road, "n_tracks", 1) == 2:
            self.tracks = (road.track(0), road.track(1))
        elif callable(road):
            self.tracks = (road, road)
        else:
            raise ParameterError(f"road must be a callable z(x), a vv_mujoco.Profile or a (left, right) pair, "
                                 f"got {type(road).__name__}")
        for track in self.tracks:
            if not callable(track):
                raise ParameterError(f"each road track must be callable z(x) [m -> m], got {type(track).__name__}")

    def sample(self, track: int, s):
        """Height [m] and slope [-] of ``track`` at distances ``s`` [m]."""
        f = self.tracks[track]
        s = np.asarray(s, dtype=float)
        z = np.asarray(f(s), dtype=float)
        if hasattr(f, "slope"):
            slope = np.asarray(f.slope(s), dtype=float)
        else:
            slope = (np.asarray(f(s + _SLOPE_STEP), dtype=float) - np.asarray(f(s - _SLOPE_STEP), dtype=float)) / (
                2 * _SLOPE_STEP)
        if z.shape != s.shape or not np.all(np.isfinite(z)) or not np.all(np.isfinite(slope)):
            raise ParameterError("road must return finite heights [m] of the same shape as its input distances")
        return z, slope

    def at(self, layout, speed, t):
        """Road height [m] and rate [m/s] under every corner of ``layout`` at times ``t`` [s], each (nt, nc)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        s = distances(layout, speed, t)
        v = as_speed(speed)(t)
        z, rate = np.empty_like(s), np.empty_like(s)
        for j, c in enumerate(layout.corners):
            z[:, j], slope = self.sample(c.track, s[:, j])
            rate[:, j] = v * slope
        return z, rate
