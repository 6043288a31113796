"""Input checks shared by every public constructor.

Each check raises :class:`ParameterError` (a ``ValueError``) whose message names the field, the value,
the allowed range and the unit, e.g. ``"ks must be a finite number > 0 N/m, got -20000.0"``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

__all__ = ["ParameterError", "finite", "positive", "nonnegative", "in_range", "one_of", "writable_path"]


class ParameterError(ValueError):
    """A public parameter is outside its allowed range (subclass of ``ValueError``)."""


def _number(name: str, value, unit: str, rule: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a finite number {rule} {unit}, got {value!r}".rstrip()) from None
    if isinstance(value, bool) or not math.isfinite(x):
        raise ParameterError(f"{name} must be a finite number {rule} {unit}, got {value!r}".rstrip())
    return x


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; raise if it is not a finite real number."""
    return _number(name, value, unit, "")


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; raise unless it is finite and > 0."""
    x = _number(name, value, unit, "> 0")
    if x <= 0.0:
        raise ParameterError(f"{name} must be a finite number > 0 {unit}, got {value!r}".rstrip())
    return x


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; raise unless it is finite and >= 0."""
    x = _number(name, value, unit, ">= 0")
    if x < 0.0:
        raise ParameterError(f"{name} must be a finite number >= 0 {unit}, got {value!r}".rstrip())
    return x


def in_range(name: str, value, low: float, high: float, unit: str = "", *, closed: bool = True) -> float:
    """Return ``value`` as a float; raise unless ``low <= value <= high`` (``<`` when ``closed`` is False)."""
    brackets = ("[", "]") if closed else ("(", ")")
    rule = f"in {brackets[0]}{low}, {high}{brackets[1]}"
    x = _number(name, value, unit, rule)
    inside = low <= x <= high if closed else low < x < high
    if not inside:
        raise ParameterError(f"{name} must be a finite number {rule} {unit}, got {value!r}".rstrip())
    return x


def one_of(name: str, value, allowed) -> str:
    """Return ``value``; raise unless it is one of ``allowed`` (listed in the message)."""
    if value not in allowed:
        raise ParameterError(f"{name} must be one of {sorted(allowed)}, got {value!r}")
    return value


def writable_path(name: str, path) -> Path:
    """Return ``path`` as a Path whose folder exists (created if missing) and can be written; raise before any work
    is done if it cannot (naming the option ``name`` and the reason)."""
    target = Path(path)
    if target.is_dir():
        raise ParameterError(f"{name} must be a file path, got the folder {str(target)!r}")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ParameterError(f"{name}: cannot create the folder of {str(target)!r}: {error}") from None
    if not os.access(target.parent, os.W_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise ParameterError(f"{name}: {str(target)!r} is not writable")
    return target
