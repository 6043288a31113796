"""Sampled road profiles: :class:`Profile` (one or two wheel tracks, piecewise linear), resampling, tapering, the
tyre enveloping filter, and measured profiles from CSV or NPY files.

Distances and heights in [m].
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._checks import ParameterError, array, in_range, one_of, positive, shown
from ._common import assign, road_function, scalar_like

__all__ = ["Profile", "sampled", "taper", "envelope", "load_profile", "MAX_PROFILE_POINTS"]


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
        assign(self, x=x, z=self._track("z", self.z, x))
        if self.z_right is not None:
            assign(self, z_right=self._track("z_right", self.z_right, x))

    @staticmethod
    def _track(name: str, value, x: np.ndarray) -> np.ndarray:
        """Validate one height track against the positions: same length, and a finite slope on every segment."""
        arr = _frozen(name, value, "m")
        if arr.size != x.size:
            raise ParameterError(f"{name} must have the same length as x ({x.size} points), got {arr.size}")
        with np.errstate(over="ignore", invalid="ignore"):
            steep = np.flatnonzero(~np.isfinite(np.diff(arr) / np.diff(x)))
        if steep.size:
            i = int(steep[0])
            raise ParameterError(f"{name}[{i + 1}] - {name}[{i}] must give a finite slope over x[{i + 1}] - x[{i}] = "
                                 f"{x[i + 1] - x[i]:.3g} m, got {arr[i + 1] - arr[i]:.3g} m (a slope beyond float64)")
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

MAX_PROFILE_POINTS = 10**7
"""Largest number of samples :func:`load_profile` resamples onto with ``dx`` (80 MB per track)."""

_COLUMNS = "distance [m], height [m][, right height [m]]"
_FIELDS = ("x", "z", "z_right")
_NAMES = {"x": "distance", "z": "height", "z_right": "right height"}
_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf|infinity)", re.IGNORECASE)
_DECIMAL_COMMA = re.compile(r"[+-]?\d+,\d+")


def _decode(path: str, raw: bytes) -> str:
    """The text of a profile file: UTF-8 (a byte-order mark is dropped), UTF-16 with its byte-order mark (Excel's
    "Unicode text"), else Latin-1 (an accented header from a Windows export; numbers are ASCII in every encoding)."""
    if raw.startswith(b"\x93NUMPY"):
        raise ParameterError(f"{path}: this is a NumPy .npy file; give it the .npy extension")
    if raw.startswith(b"PK\x03\x04"):
        raise ParameterError(f"{path}: this is a zip archive (an .npz or a spreadsheet); save it as .npz or as CSV")
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return raw.decode("utf-16")
        except UnicodeDecodeError as error:
            raise ParameterError(f"{path}: starts with a UTF-16 byte-order mark but is not UTF-16 text ({error.reason} "
                                 f"at byte {error.start})") from None
    if b"\x00" in raw:
        line = raw[: raw.index(b"\x00")].count(b"\n") + 1
        raise ParameterError(f"{path}, line {line}: a NUL byte; expected a text file of columns {_COLUMNS}")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return raw.decode("latin-1")


def _fields(text: str) -> tuple[list[str], str]:
    """Split a line into stripped fields and name its separator: ';' if present, else ',', else tab, else runs of
    whitespace. Trailing empty fields (a trailing separator) are dropped; surrounding double quotes are removed."""
    for separator, name in ((";", "semicolon"), (",", "comma"), ("\t", "tab")):
        if separator in text:
            parts = text.split(separator)
            break
    else:
        parts, name = text.split(), "whitespace"
    parts = [p.strip() for p in parts]
    while parts and parts[-1] == "":
        parts.pop()
    parts = [p[1:-1].strip() if len(p) >= 2 and p[0] == p[-1] == '"' else p for p in parts]
    return parts, name


def _read_text(path: str) -> tuple[np.ndarray, list[int]]:
    """Numeric rows of a text profile and the 1-based line number of each (see :func:`load_profile`)."""
    with open(path, "rb") as handle:
        text = _decode(path, handle.read())
    rows: list[list[float]] = []
    lines: list[int] = []
    for lineno, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        fields, separator = _fields(line)
        numeric = [bool(_NUMBER.fullmatch(f)) for f in fields]
        if all(numeric):
            if rows and len(fields) != len(rows[0]):
                raise ParameterError(f"{path}, line {lineno}: expected {len(rows[0])} columns like the first data row "
                                     f"(line {lines[0]}), got {len(fields)}: {line!r}")
            rows.append([float(f) for f in fields])
            lines.append(lineno)
            continue
        comma = next((f for f in fields if _DECIMAL_COMMA.fullmatch(f)), None)
        if comma is not None:
            raise ParameterError(f"{path}, line {lineno}: {comma!r} has a decimal comma; expected decimal points "
                                 f"(columns {_COLUMNS}, {separator}-separated)")
        if not any(numeric) and not rows:
            continue  # a header or units row before the data
        if not any(numeric):
            raise ParameterError(f"{path}, line {lineno}: expected numbers (columns {_COLUMNS}) after the data began "
                                 f"on line {lines[0]}, got {line!r}")
        bad = numeric.index(False)
        shown_field = fields[bad] if fields[bad] else "an empty field"
        raise ParameterError(f"{path}, line {lineno}: expected numbers in every column ({_COLUMNS}), got "
                             f"{shown_field!r} in column {bad + 1} of {line!r} (a row with text and numbers is "
                             "neither a header nor data)")
    if not rows:
        raise ParameterError(f"{path}: no numeric rows (expected columns {_COLUMNS}; header, units, blank and '#' "
                             "lines are skipped)")
    return np.array(rows), lines


def _numeric(path: str, name: str, value) -> np.ndarray:
    """An array read from a NumPy file as floats, refused (naming the path and the array) unless it holds real
    numbers: integer or floating dtypes only."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise ParameterError(f"{path}: {name} must hold real numbers (integer or float dtype), got dtype {arr.dtype}")
    return arr.astype(float)


def _read_npy(path: str) -> tuple[np.ndarray, None]:
    """A 2-D (n, 2 or 3) array, or a structured array with fields x, z[, z_right], from an .npy file."""
    try:
        data = np.load(path, allow_pickle=False)
    except Exception as error:  # corrupt header or data, an object array (needs pickle), a truncated file
        raise ParameterError(f"{path}: not a readable .npy array of numbers ({type(error).__name__}: "
                             f"{error})") from None
    if data.dtype.names is not None:
        return _columns_from(path, {n: data[n] for n in data.dtype.names}, "fields"), None
    return _numeric(path, "the array", data), None


def _read_npz(path: str) -> tuple[np.ndarray, None]:
    """Arrays x, z[, z_right] from an .npz archive, or its only array as the 2-D columns of :func:`_read_npy`."""
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {key: archive[key] for key in archive.files}
    except Exception as error:
        raise ParameterError(f"{path}: not a readable .npz archive of number arrays ({type(error).__name__}: "
                             f"{error})") from None
    if len(arrays) == 1 and not set(arrays) & set(_FIELDS):
        (key, value), = arrays.items()
        return _numeric(path, f"array {key!r}", value), None
    return _columns_from(path, arrays, "keys"), None


def _columns_from(path: str, arrays: dict, kind: str) -> np.ndarray:
    """Stack named 1-D arrays x, z[, z_right] into columns; refuse other names, naming the ones found."""
    names = set(arrays)
    if not {"x", "z"} <= names or not names <= set(_FIELDS):
        raise ParameterError(f"{path}: expected the {kind} 'x' (distance [m]), 'z' (height [m]) and optionally "
                             f"'z_right' (right height [m]), got {kind} {sorted(names)}")
    columns = [_numeric(path, f"{kind[:-1]} {n!r}", arrays[n]) for n in _FIELDS if n in arrays]
    for n, column in zip(_FIELDS, columns):
        if column.ndim != 1 or column.size != columns[0].size:
            raise ParameterError(f"{path}: {kind[:-1]} {n!r} must be 1-D with as many entries as 'x' "
                                 f"({columns[0].size}), got shape {column.shape}")
    return np.column_stack(columns)


def _check_rows(path: str, data: np.ndarray, lines) -> None:
    """Every value finite and the distance strictly increasing, naming the line (text) or the row (NumPy)."""
    where = (lambda i: f"line {lines[i]}") if lines is not None else (lambda i: f"row {i}")
    finite = np.isfinite(data)
    if not finite.all():
        i, j = (int(k[0]) for k in np.nonzero(~finite))
        raise ParameterError(f"{path}, {where(i)}: {_NAMES[_FIELDS[j]]} ({_FIELDS[j]}[{i}]) must be a finite number "
                             f"m, got {float(data[i, j])!r}")
    steps = np.diff(data[:, 0])
    bad = np.flatnonzero(~(steps > 0.0))
    if bad.size:
        i = int(bad[0]) + 1
        raise ParameterError(f"{path}, {where(i)}: distance (x[{i}]) must be greater than {float(data[i - 1, 0])!r} "
                             f"m on {where(i - 1)} (x must be strictly increasing), got {float(data[i, 0])!r}")


def load_profile(path, *, dx: float | None = None) -> Profile:
    """Load a measured profile from a text file (CSV, TXT, ...), an ``.npy`` array or an ``.npz`` archive.

    Parameters
    ----------
    path : str or os.PathLike
        The file. By extension:

        * ``.npy``: a 2-D array of 2 or 3 columns, distance [m], height [m] and optionally right-track height [m];
          or a structured array with the fields ``x``, ``z`` and optionally ``z_right``. Integer or float dtypes
          only (object arrays are refused, never unpickled).
        * ``.npz``: the arrays ``x``, ``z`` and optionally ``z_right`` (any other key is refused, so a misspelt
          ``z_right`` cannot silently drop a track), or a single 2-D array of columns as for ``.npy``.
        * anything else: text with the same 2 or 3 columns. Encodings: UTF-8 with or without a byte-order mark,
          UTF-16 with its byte-order mark, else Latin-1 (an accented header from a Windows export). Separators:
          ``;``, ``,``, tab or whitespace (``;`` first, then ``,``, then tab, per line). Numbers use decimal points
          (``1.5``, ``-2e-3``, ``nan`` and ``inf`` parse and are then refused); a decimal comma is refused by line.
          ``#`` starts a comment to the end of its line; blank lines are skipped; a trailing separator is ignored;
          fields may be in double quotes. Rows before the first numeric row whose fields are all text are headers
          (a column-name row, a units row such as ``m,m``) and are skipped. A row of numbers is always data, never
          a header; a row mixing text and numbers is an error naming its line, and so is a text row after the data.
    dx : float, optional
        Resample onto the uniform grid ``x[0] + k dx`` [m] (linear interpolation, through :func:`sampled`), at most
        :data:`MAX_PROFILE_POINTS` points. Without it the samples are returned as they are (a non-uniform grid
        stays non-uniform): never resampled silently.

    Returns
    -------
    Profile

    Raises
    ------
    ParameterError
        Every problem of the file, naming the path and, for text, the 1-based line number (for NumPy files, the
        0-based row) and what was expected: an undecodable or binary file, a mixed or misplaced text row, a decimal
        comma, a wrong number of columns, NaN or infinite values, a distance that does not increase, fewer than 2
        rows, an object, boolean or complex array, unknown ``.npz`` keys or structured fields.
    OSError
        When the file cannot be opened (``FileNotFoundError`` names the path).
    """
    step = None if dx is None else positive("dx", dx, "m")
    if not isinstance(path, (str, os.PathLike)):
        raise ParameterError(f"path must be a file path (str or os.PathLike), got {shown(path)}")
    name = os.fspath(path)
    suffix = os.path.splitext(name)[1].lower()
    reader = {".npy": _read_npy, ".npz": _read_npz}.get(suffix, _read_text)
    data, lines = reader(name)
    if data.ndim != 2 or data.shape[1] not in (2, 3):
        raise ParameterError(f"{name}: expected columns {_COLUMNS}, got an array of shape {data.shape}")
    if data.shape[0] < 2:
        raise ParameterError(f"{name}: expected at least 2 points (data rows), got {data.shape[0]}")
    _check_rows(name, data, lines)
    profile = Profile(data[:, 0], data[:, 1], data[:, 2] if data.shape[1] == 3 else None)
    if step is None:
        return profile
    count = math.floor(profile.length / step + 1e-9)
    if count < 1:
        raise ParameterError(f"dx must be <= the profile length {profile.length} m, got {dx!r}")
    if count + 1 > MAX_PROFILE_POINTS:
        raise ParameterError(f"dx must be >= {profile.length / (MAX_PROFILE_POINTS - 1):.6g} m: at most "
                             f"{MAX_PROFILE_POINTS} points over the profile's {profile.length:g} m, got {dx!r}")
    return sampled(profile, profile.x[0] + step * np.arange(count + 1))
