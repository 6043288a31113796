"""Helpers shared by the road modules (package-internal): scalar-or-array results, frozen-dataclass fields and the
road-function check."""

from __future__ import annotations

import numpy as np

from .._checks import ParameterError

__all__ = ["assign", "road_function", "scalar_like"]


def scalar_like(x, y: np.ndarray):
    """Return ``y`` as a float when the query ``x`` was a scalar, else as the array of x's shape."""
    return float(y) if np.ndim(x) == 0 else y


def assign(obj, **values) -> None:
    """Assign validated field values on a frozen dataclass instance."""
    for name, value in values.items():
        object.__setattr__(obj, name, value)


def road_function(name: str, f, *, slope: bool):
    """Return ``f``; raise ParameterError unless it is callable (and has a ``slope(x)`` method if ``slope``)."""
    if not callable(f) or (slope and not callable(getattr(f, "slope", None))):
        need = " with a slope(x) method" if slope else ""
        raise ParameterError(f"{name} must be a road function z(x) [m]{need}, got {f!r}")
    return f
