"""The vehicle bounds of :mod:`vv_mujoco.bounds` that need the assembled twin (no MuJoCo here): the natural
frequencies, their spread and the spread of the damped eigenvalues; every tire pressing on the road at rest; the
static deflections; the bump-stop limits. :class:`~vv_mujoco.linear.LinearModel` runs them on construction, so a
vehicle the twin cannot compute in float64 is refused with a :class:`~vv_mujoco.ParameterError` naming its fields.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ._checks import ParameterError
from .bounds import MAX_DAMPED_SPREAD, MAX_FREQUENCY, MAX_STATIC_DEFLECTION, RATIO_LIMIT
from .params import GRAVITY, element

__all__ = ["check_twin", "check_spectrum", "check_statics"]


def check_twin(twin) -> None:
    """Raise :class:`~vv_mujoco.ParameterError` unless the :class:`~vv_mujoco.LinearModel` ``twin`` is within the
    bounds of its spectrum (:func:`check_spectrum`) and of its statics (:func:`check_statics`)."""
    check_spectrum(twin)
    check_statics(twin)


def check_spectrum(twin) -> None:
    """The eigenvalue bounds of :mod:`vv_mujoco.bounds`: undamped natural frequencies positive, at most
    MAX_FREQUENCY and within a spread of RATIO_LIMIT; damped eigenvalue magnitudes within MAX_DAMPED_SPREAD."""
    with np.errstate(all="ignore"):
        omega2 = scipy.linalg.eigvalsh(twin.K, twin.M)
        lam = np.abs(np.linalg.eigvals(twin.first_order()[0]))
    if not (np.all(np.isfinite(omega2)) and omega2.min() > 0.0):
        raise ParameterError(f"the stiffness matrix K of this {type(twin.vehicle).__name__} is singular in float64 "
                             f"(natural frequencies^2 {omega2.min():.3g} to {omega2.max():.3g} rad^2/s^2); "
                             "see vv_mujoco.bounds for the ranges that keep it computable")
    freqs = np.sqrt(omega2) / (2 * np.pi)
    fields = ", ".join(f"{k} = {v:.6g}" for k, v in _scalar_fields(twin))
    if freqs.max() > MAX_FREQUENCY:
        raise ParameterError(f"the highest natural frequency must be <= {MAX_FREQUENCY:g} Hz (vv_mujoco.bounds."
                             f"MAX_FREQUENCY), got {freqs.max():.4g} Hz for {fields}")
    spread = freqs.max() / freqs.min()
    if spread > RATIO_LIMIT:
        raise ParameterError(f"the natural frequencies must span at most a ratio of {RATIO_LIMIT:g} "
                             f"(dimensionless, vv_mujoco.bounds.RATIO_LIMIT), got {freqs.min():.4g} to "
                             f"{freqs.max():.4g} Hz (a ratio of {spread:.3g}) for {fields}")
    if lam.min() <= 0.0 or lam.max() / lam.min() > MAX_DAMPED_SPREAD:
        raise ParameterError(f"the damped eigenvalue magnitudes must span at most a ratio of "
                             f"{MAX_DAMPED_SPREAD:g} (dimensionless, vv_mujoco.bounds.MAX_DAMPED_SPREAD), got "
                             f"{lam.min():.4g} to {lam.max():.4g} rad/s for {fields}")


def _scalar_fields(twin, corner: str | None = None):
    """``(name, value)`` of the vehicle's numeric fields for the messages: the top-level ones, and those of every
    corner (or of the corner whose field is ``corner``), as ``front_left.kt``."""
    out = []
    for name, value in vars(twin.vehicle).items():
        if isinstance(value, float):
            out.append((name, value))
        elif hasattr(value, "kt") and corner in (None, name):
            out += [(f"{name}.{k}", v) for k, v in vars(value).items() if isinstance(v, float)]
    return out


def _corner_fields(twin) -> list[str]:
    """The vehicle field of each layout corner, in layout order (``""`` for a vehicle whose corner fields are its
    own, the quarter and 1/8 cars)."""
    fields = [name for name, value in vars(twin.vehicle).items() if hasattr(value, "kt")]
    return fields if len(fields) == len(twin.layout.corners) else [""] * len(twin.layout.corners)


def check_statics(twin) -> None:
    """Every tire presses on the road at rest, with at least 1/RATIO_LIMIT of the mean corner load; every static
    deflection is at most MAX_STATIC_DEFLECTION; bump stops lie outside static equilibrium (the rebound limit
    within the spring's static compression)."""
    loads = twin.static_loads()
    weight = twin.layout.total_mass * GRAVITY
    mean = weight / len(twin.layout.corners)
    for c, field in zip(twin.layout.corners, _corner_fields(twin)):
        where = f"{field}: " if field else ""
        fields = ", ".join(f"{k} = {v:.6g}" for k, v in _scalar_fields(twin, field or None))
        tire = loads[element("tire", c.name)]
        if not tire >= mean / RATIO_LIMIT:
            raise ParameterError(f"{where}the static tire load must be >= {1 / RATIO_LIMIT:g} of the mean corner "
                                 f"load {mean:.6g} N (a tire cannot pull: vv_mujoco.bounds), got {tire:.6g} N "
                                 f"for {fields}")
        deflections = [("tire", "kt", tire / c.kt)]
        if c.has_wheel:
            deflections.append(("spring", "ks", loads[element("spring", c.name)] / c.ks))
        for kind, stiffness, value in deflections:
            if not abs(value) <= MAX_STATIC_DEFLECTION:
                raise ParameterError(f"{where}the static {kind} deflection (load / {field + '.' if field else ''}"
                                     f"{stiffness}) must be at most {MAX_STATIC_DEFLECTION:g} m (vv_mujoco.bounds."
                                     f"MAX_STATIC_DEFLECTION), got {value:.6g} m for {fields}")
        if c.stops is not None:
            try:
                c.stops.check(c.ks, loads[element("spring", c.name)] / c.ks)
            except ParameterError as error:
                raise ParameterError(f"{where.replace(': ', '.stops: ') if field else ''}{error}") from None
