"""Vehicles with some parameters changed: the one rule by which sweeps (:mod:`vv_mujoco.sweep`) and randomized
environments (``vehicle.randomize`` of an env spec) name and vary a parameter object's fields.

Pure Python (never imports MuJoCo). A changed vehicle is built anew, so every check of :mod:`vv_mujoco.params`
applies to it (a bad value is refused naming the field, its range and unit).
"""

from __future__ import annotations

from dataclasses import fields, replace

from ._checks import ParameterError
from .elements import BumpStops
from .params import Corner

__all__ = ["CORNER_FIELDS", "with_values", "with_stops"]

CORNER_FIELDS = ("mu", "ks", "cs", "kt", "ct", "ks3")
"""The scalar fields of a :class:`Corner` [kg, N/m, N s/m, N/m, N s/m, N/m^3], which :func:`with_values` sets on every
corner at once."""


def with_values(vehicle, values: dict, *, scale: bool = False):
    """``vehicle`` with some of its numeric fields replaced, validated as a new vehicle.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The base parameter object.
    values : dict
        New values (SI, in each field's unit), or factors with ``scale``, by field name: a scalar field of the
        vehicle (``"ms"``, ``"m"``, ``"Iy"``, ``"k_roll"``, ...), a corner field of :data:`CORNER_FIELDS` (every
        corner together), or ``"<corner>.<field>"`` for one corner (``"front.cs"``, ``"rear_left.ks"``).
    scale : bool
        Multiply the fields by the values instead of setting them.

    Raises
    ------
    ParameterError
        For a name the vehicle has no such field for, or a value the new vehicle refuses (naming the field, its
        range and unit).
    """
    corners = [f.name for f in fields(vehicle) if isinstance(getattr(vehicle, f.name), Corner)]
    scalars = [f.name for f in fields(vehicle) if isinstance(getattr(vehicle, f.name), (int, float))]
    top, per_corner = {}, {name: {} for name in corners}
    for key, value in values.items():
        corner, _, field = key.rpartition(".")
        if not corner and key in scalars:
            top[key] = value * getattr(vehicle, key) if scale else value
            continue
        targets = corners if not corner else [corner] if corner in corners else []
        if field not in CORNER_FIELDS or not targets:
            allowed = scalars + ([*CORNER_FIELDS, *(f"{c}.{f}" for c in corners[:1] for f in CORNER_FIELDS[:1])]
                                 if corners else [])
            raise ParameterError(f"{type(vehicle).__name__} has no field {key!r}; fields: {', '.join(allowed)}"
                                 + (", ... (<corner>.<field> for one corner)" if corners else ""))
        for name in targets:
            base = getattr(getattr(vehicle, name), field)
            per_corner[name][field] = value * base if scale else value
    for name, changed in per_corner.items():
        if changed:
            top[name] = replace(getattr(vehicle, name), **changed)
    return replace(vehicle, **top)


def with_stops(vehicle, compression: float, rebound: float, ratio: float):
    """``vehicle`` with the same bump stops at every corner (Jazar & Marzbani 2024, §3.3.2, eq. 3.3), validated as a
    new vehicle.

    Parameters
    ----------
    vehicle : QuarterCar, BicycleCar, HalfCar or FullCar
        The base parameter object (its stops, if any, are replaced).
    compression, rebound : float
        Travel from static equilibrium to the compression and the rebound stop [m] (:class:`BumpStops`).
    ratio : float
        Slope beyond either limit over the corner's suspension stiffness, ``k_r / k_s`` [-], >= 1 (the book's
        stoppers are 5-20 times ``k_s``).

    Raises
    ------
    ParameterError
        For a vehicle without corners, or stops the vehicle refuses (a rebound limit beyond the static spring
        compression, a slope out of range), naming the field, its range and unit.
    """
    def stops(ks: float) -> BumpStops:
        return BumpStops(compression, rebound, ratio * ks)

    if any(f.name == "stops" for f in fields(vehicle)):  # the quarter car is its own corner
        return replace(vehicle, stops=stops(vehicle.ks))
    corners = [f.name for f in fields(vehicle) if isinstance(getattr(vehicle, f.name), Corner)]
    if not corners:
        raise ParameterError(f"{type(vehicle).__name__} has no suspension corners to put bump stops on")
    return replace(vehicle, **{name: replace(getattr(vehicle, name), stops=stops(getattr(vehicle, name).ks))
                               for name in corners})
