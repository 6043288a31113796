"""Input checks shared by every public constructor and function: one scalar rule, one array rule.

Each check raises :class:`ParameterError` (a ``ValueError``) whose message names the field, the value,
the allowed range and the unit, e.g. ``"ks must be a finite number > 0 N/m, got -20000.0"``; :func:`array` names the
first bad entry, e.g. ``"z[1] must be a finite number m, got nan"``.

The scalar rule (:func:`number`, behind :func:`finite`, :func:`positive`, :func:`nonnegative`, :func:`in_range` and
:func:`integer`): a public number is a Python ``int`` or ``float``, a numpy integer or floating scalar, or a 0-d
array of one; it is returned as a Python float. Refused, always with a ParameterError naming the field: ``bool``
and ``numpy.bool_`` (``True`` is not 1.0 here), strings (``"100"`` as well as ``"abc"``), None, containers and
arrays of any other shape, complex numbers, NaN and infinities (unless a check allows infinity), and ints too large
for a float (``10**400``). The array rule (:func:`array`) is the same per entry: integer or floating dtypes only, so
boolean, string, complex and object arrays are refused, and so is a list or tuple holding a bool.
"""

from __future__ import annotations

import math
import os
import reprlib
from pathlib import Path

import numpy as np

__all__ = ["ParameterError", "number", "is_number", "finite", "positive", "nonnegative", "in_range", "one_of",
           "integer", "array", "interval", "bounded", "writable_path", "shown"]


class ParameterError(ValueError):
    """A public parameter is outside its allowed range (subclass of ``ValueError``)."""


_REAL = (int, float, np.integer, np.floating)
_TEXT = (str, bytes, np.str_, np.bytes_)
_REPR = reprlib.Repr()
_REPR.maxstring, _REPR.maxother, _REPR.maxlist, _REPR.maxtuple, _REPR.maxlong = 40, 40, 6, 6, 40


def shown(value) -> str:
    """A short, safe text of ``value`` for a message: a bounded repr (an int of thousands of digits, a long list or
    an object whose repr fails are shown by their size or type), plus what kind of non-number it is."""
    if isinstance(value, (bool, np.bool_)):
        return f"{value!r} (a bool, not a number)"
    if isinstance(value, int) and value.bit_length() > 1000:  # float's range ends at 1024 bits
        return f"an int of {value.bit_length()} bits (too large for a float)"
    try:
        text = _REPR.repr(value)
    except Exception:  # a repr that fails (an int too long to print inside a list) or any odd object
        text = f"a {type(value).__name__}"
    if isinstance(value, _TEXT):
        return f"{text} (text, not a number)"
    if value is None or isinstance(value, (complex, np.complexfloating)):
        return text
    if isinstance(value, _REAL + (np.ndarray, list, tuple, dict)):
        return text
    kind = type(value).__name__
    return f"{text} ({'an' if kind[:1].lower() in 'aeiou' else 'a'} {kind})"


def _rule_text(name: str, rule: str, unit: str, *, allow_inf: bool = False) -> str:
    kind = "a number" if allow_inf else "a finite number"
    tail = " ".join(part for part in (rule, unit) if part)
    return f"{name} must be {kind}{' ' + tail if tail else ''}{' (or inf)' if allow_inf else ''}"


def number(name: str, value, unit: str = "", rule: str = "", *, allow_inf: bool = False) -> float:
    """The scalar rule: return ``value`` as a float, or raise a ParameterError naming ``name``, ``rule`` and ``unit``.

    Accepted: ``int``, ``float``, numpy integer and floating scalars, and 0-d arrays of those. Refused: bools
    (Python and numpy), strings (numeric or not), None, containers, arrays of any other shape, complex numbers,
    NaN, infinities (unless ``allow_inf``, for a field whose infinity means "none", like a knee speed) and ints too
    large for a float. ``rule`` is only the text of the message (the range is checked by the callers).
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _REAL):
        raise ParameterError(f"{_rule_text(name, rule, unit, allow_inf=allow_inf)}, got {shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ParameterError(f"{_rule_text(name, rule, unit, allow_inf=allow_inf)}, got {shown(value)}") from None
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise ParameterError(f"{_rule_text(name, rule, unit, allow_inf=allow_inf)}, got {shown(value)}")
    return x


def is_number(value) -> bool:
    """Whether ``value`` is of a type the scalar rule accepts (an int, a float, a numpy integer or floating scalar,
    or a 0-d array of one; not a bool), whatever its value."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return True
    return isinstance(value, _REAL) and not isinstance(value, (bool, np.bool_))


def _out_of_range(name: str, value, unit: str, rule: str, *, allow_inf: bool = False) -> ParameterError:
    return ParameterError(f"{_rule_text(name, rule, unit, allow_inf=allow_inf)}, got {shown(value)}")


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; raise unless it is a finite real number (:func:`number`)."""
    return number(name, value, unit)


def positive(name: str, value, unit: str = "", *, allow_inf: bool = False) -> float:
    """Return ``value`` as a float; raise unless it is a finite number > 0 (or inf, with ``allow_inf``)."""
    x = number(name, value, unit, "> 0", allow_inf=allow_inf)
    if not x > 0.0:
        raise _out_of_range(name, value, unit, "> 0", allow_inf=allow_inf)
    return x


def bounded(name: str, value, unit: str, high: float, *, low: float | None = None, what: str = "a finite number",
            source: str = "vv_mujoco.bounds") -> float:
    """Return ``value`` as a float; raise unless it is > 0 and within ``(0, high]`` or, with ``low``,
    ``[low, high]``; the message names ``what`` it must be and the ``source`` of the bounds."""
    x = positive(name, value, unit)
    if x > high or (low is not None and x < low):
        span = f"(0, {high:g}]" if low is None else f"[{low:g}, {high:g}]"
        raise ParameterError(f"{name} must be {what} in {span} {unit} ({source}), got {x:.6g} {unit}".replace(
            "  ", " "))
    return x


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; raise unless it is a finite number >= 0."""
    x = number(name, value, unit, ">= 0")
    if x < 0.0:
        raise _out_of_range(name, value, unit, ">= 0")
    return x


def in_range(name: str, value, low: float, high: float, unit: str = "", *, closed: bool = True) -> float:
    """Return ``value`` as a float; raise unless ``low <= value <= high`` (``<`` when ``closed`` is False)."""
    brackets = ("[", "]") if closed else ("(", ")")
    rule = f"in {brackets[0]}{low}, {high}{brackets[1]}"
    x = number(name, value, unit, rule)
    inside = low <= x <= high if closed else low < x < high
    if not inside:
        raise _out_of_range(name, value, unit, rule)
    return x


def one_of(name: str, value, allowed):
    """Return ``value``; raise unless it is one of ``allowed`` (listed in the message).

    A bool is never taken for a number (``True`` is not the choice 1), and an unhashable or array value is refused
    like any other value outside ``allowed``.
    """
    try:
        found = not (isinstance(value, (bool, np.bool_)) and not any(isinstance(a, bool) for a in allowed))
        found = found and value in allowed
    except (TypeError, ValueError):  # unhashable against a set, or an array compared elementwise
        found = False
    if not found:
        try:
            listed = sorted(allowed)
        except TypeError:
            listed = list(allowed)
        raise ParameterError(f"{name} must be one of {listed}, got {shown(value)}")
    return value


def writable_path(name: str, path) -> Path:
    """Return ``path`` as a Path whose folder exists (created if missing) and can be written; raise before any work
    is done if it cannot (naming the option ``name`` and the reason)."""
    if not isinstance(path, (str, os.PathLike)):
        raise ParameterError(f"{name} must be a file path (str or os.PathLike), got {shown(path)}")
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
    """Return ``value`` as an int; raise unless it is an integer in ``[low, high]`` (an int, a numpy integer or an
    integral float; the scalar rule of :func:`number` otherwise)."""
    rule = f"in [{low}, {high}]"
    x = number(name, value, unit, rule)
    exact = int(value) if isinstance(value, (int, np.integer)) else None
    if exact is None and not x.is_integer():
        raise ParameterError(f"{_rule_text(name, rule, unit).replace('a finite number', 'an integer')}, "
                             f"got {shown(value)}")
    exact = int(x) if exact is None else exact
    if not low <= exact <= high:
        raise _out_of_range(name, value, unit, rule)
    return exact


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
    if isinstance(value, _TEXT):
        raise ParameterError(f"{whole}, got {shown(value)}")
    try:
        raw = np.asarray(value)
    except Exception:  # ragged nesting, a failing __array__, an int too large for any dtype
        raise ParameterError(f"{whole}, got {shown(value)}") from None
    if raw.dtype.kind == "c":
        raise ParameterError(f"{whole}, got a complex array")
    if raw.dtype.kind == "b" or (raw.dtype.kind in "iuf" and _holds_bool(value)):
        raise ParameterError(f"{whole}, got {shown(value)} (bools, not numbers)")
    if raw.dtype.kind not in "iuf":
        raise ParameterError(f"{whole}, got {shown(value)}")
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


def _holds_bool(value) -> bool:
    """Whether a (nested) list or tuple holds a bool or numpy bool, which numpy would turn into 0.0 or 1.0."""
    if not isinstance(value, (list, tuple)):
        return False
    stack = [value]
    while stack:
        for item in stack.pop():
            if isinstance(item, (bool, np.bool_)):
                return True
            if isinstance(item, (list, tuple)):
                stack.append(item)
            elif isinstance(item, np.ndarray) and item.dtype.kind == "b":
                return True
    return False
