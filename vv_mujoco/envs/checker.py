"""The validation helpers of the environment specs: each check names the file, the dotted field and what is allowed.

This module imports neither MuJoCo nor Gymnasium.
"""

from __future__ import annotations

import difflib
import math

from .._checks import ParameterError

__all__ = ["SpecError", "Checker"]


class SpecError(ParameterError):
    """An environment spec is malformed: the message names the file, the field and what is allowed."""


class Checker:
    """Validation helpers that prefix every message with the file and the dotted field name."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, message: str):
        raise SpecError(f"{self.source}: {field} {message}")

    def keys(self, field: str, table, allowed) -> None:
        if not isinstance(table, dict):
            self.fail(field, f"must be a table, got {table!r}")
        for key in table:
            if key not in allowed:
                guess = difflib.get_close_matches(key, sorted(allowed), n=1)
                hint = f"; did you mean {guess[0]!r}?" if guess else ""
                where = f"{field}.{key}" if field else key
                self.fail(where, f"is not a known key (allowed: {sorted(allowed)}){hint}")

    def number(self, field, value, low=-math.inf, high=math.inf, unit="", *, low_open=False, integer=False):
        rule = f"in {'(' if low_open else '['}{low:g}, {high:g}]" if math.isfinite(high) else (
            f"{'>' if low_open else '>='} {low:g}")
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if ok and integer:
            ok = float(value) == int(value)
        if ok:
            ok = (value > low if low_open else value >= low) and value <= high
        if not ok:
            kind = "an integer" if integer else "a number"
            self.fail(field, f"must be {kind} {rule} {unit}, got {value!r}".rstrip())
        return int(value) if integer else float(value)

    def choice(self, field, value, allowed):
        if value not in allowed:
            guess = difflib.get_close_matches(str(value), [str(a) for a in allowed], n=1)
            hint = f"; did you mean {guess[0]!r}?" if guess else ""
            self.fail(field, f"must be one of {list(allowed)}, got {value!r}{hint}")
        return value

    def boolean(self, field, value):
        if not isinstance(value, bool):
            self.fail(field, f"must be true or false, got {value!r}")
        return value

    def span(self, field, value, low=-math.inf, high=math.inf, unit="", *, low_open=False):
        """A value or a ``[low, high]`` range, returned as a ``(low, high)`` tuple."""
        if isinstance(value, (list, tuple)):
            if len(value) != 2:
                self.fail(field, f"must be a number or a [low, high] range {unit}, got {value!r}".rstrip())
            a = self.number(f"{field}[0]", value[0], low, high, unit, low_open=low_open)
            b = self.number(f"{field}[1]", value[1], low, high, unit, low_open=low_open)
            if b < a:
                self.fail(field, f"must be a [low, high] range with high >= low {unit}, got {value!r}".rstrip())
            return (a, b)
        x = self.number(field, value, low, high, unit, low_open=low_open)
        return (x, x)
