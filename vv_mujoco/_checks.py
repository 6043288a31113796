"""Input checks shared by every public constructor and function.

Each check raises :class:`ParameterError` (a ``ValueError``) whose message names the field, the value,
the allowed range and the unit, e.g. ``"ks must be a finite number > 0 N/m, got -20000.0"``; :func:`array` names the
first bad entry, e.g. ``"z[1] must be a finite number m, got nan"``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

__all__ = ["ParameterError", "finite", "positive", "nonnegative", "in_range", "one_of", "integer", "array", "interval",
           "writable_path"]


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


def integer(name: str, value, low: int, high: float, unit: str = "") -> int:
    """Return ``value`` as an int; raise unless it is an integer in ``[low, high]``."""
    x = in_range(name, value, low, high, unit)
    if x != int(x):
        raise ParameterError(f"{name} must be an integer in [{low}, {high}] {unit}, got {value!r}".rstrip())
    return int(x)


def interval(name: str, bounds, unit: str = "") -> tuple[float, float]:
    """Return ``bounds`` as ``(low, high)`` floats; raise unless both are > 0 and ``low < high``."""
    low, high = (positive(f"{name} bound", b, unit) for b in bounds)
    if high <= low:
        raise ParameterError(f"{name} bounds must be increasing, got {bounds!r} {unit}")
    return low, high


def _shape_phrase(ndims, nonempty: bool) -> str:
    """``"an array"``, ``"a 1-D array"``, ``"a non-empty 1-D or 2-D array"``, ``"a number or 1-D array"``."""
    if ndims is None:
        shape = "array"
    else:
        kinds = [{0: "number"}.get(n, f"{n}-D") for n in ndims]
        shape = " or ".join(kinds) + ("" if kinds == ["number"] else " array")
    if nonempty:
        return "a non-empty " + shape
    return ("an " if shape.startswith("array") else "a ") + shape


def array(name: str, value, unit: str = "", *, ndims: tuple[int, ...] | None = None, low: float | None = None,
          strict: bool = False, nonempty: bool = False) -> np.ndarray:
    """Return ``value`` as a float array; raise unless every entry is a finite real number in range.

    Parameters
    ----------
    name : str
        Field name for the message.
    value : array_like
        Real numbers (integer or float dtype; booleans, strings and complex values are refused).
    unit : str
        Unit for the message, e.g. ``"m/s^2"``.
    ndims : tuple of int, optional
        Allowed numbers of dimensions (``(1,)``, ``(1, 2)``, ``(0, 1)`` for a number or one per corner); any when
        None.
    low : float, optional
        Lower bound of every entry: ``>= low``, or ``> low`` when ``strict``.
    nonempty : bool
        Refuse an array without entries.

    Returns
    -------
    numpy.ndarray
        The float array (not a copy when ``value`` already is one).

    Raises
    ------
    ParameterError
        ``"{name} must be a 1-D array of finite numbers >= 0 m, got shape (2, 2)"`` for a wrong type or shape, or
        ``"{name}[3] must be a finite number >= 0 m, got -1.0"`` naming the first bad entry.
    """
    rule = "" if low is None else f"{'>' if strict else '>='} {low:g}"
    tail = " ".join(part for part in (rule, unit) if part)
    whole = f"{name} must be {_shape_phrase(ndims, nonempty)} of finite numbers{' ' + tail if tail else ''}"
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{whole}, got {value!r}") from None
    if raw.dtype.kind == "c":
        raise ParameterError(f"{whole}, got a complex array")
    if raw.dtype.kind not in "iuf":
        raise ParameterError(f"{whole}, got {value!r}")
    if (ndims is not None and raw.ndim not in ndims) or (nonempty and raw.size == 0):
        raise ParameterError(f"{whole}, got shape {raw.shape}")
    x = raw.astype(float, copy=False)
    bad = ~np.isfinite(x)
    if low is not None:
        with np.errstate(invalid="ignore"):
            bad |= (x <= low) if strict else (x < low)
    if bad.any():
        index = tuple(int(i[0]) for i in np.nonzero(np.atleast_1d(bad)))
        where = "" if raw.ndim == 0 else f"[{', '.join(map(str, index))}]"
        entry = float(np.atleast_1d(x)[index])
        raise ParameterError(f"{name}{where} must be a finite number{' ' + tail if tail else ''}, got {entry!r}")
    return x
