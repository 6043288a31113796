"""Suspension, tire and actuator metrics of a simulated ride, and the one-call summary :func:`ride_metrics`.

Per-corner arrays have one row per sample and one column per corner. Sign convention (as in :mod:`vv_mujoco.params`):
suspension travel and actuator force are positive in extension, so compression is negative travel.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError, array, one_of, positive
from ..params import element
from .comfort import first_sample, mtvv, vdv
from .weighting import sampling_rate, weighted

__all__ = ["METRIC_UNITS", "actuator_energy", "actuator_power", "bump_stop_engagements", "dynamic_tire_load",
           "mean_power", "metric_unit", "ride_metrics", "separation_fraction", "travel_rms", "travel_use"]


def _per_corner(name: str, value, unit: str) -> np.ndarray:
    return array(name, value, unit, ndims=(1, 2), nonempty=True)


def _result(values: np.ndarray, like: np.ndarray):
    """A float for a 1-D input, else the per-column array."""
    return float(values) if like.ndim == 1 else np.asarray(values, dtype=float)


def _limits(name: str, value, like: np.ndarray) -> np.ndarray | float:
    """A positive limit [m]: a scalar, or one per column of ``like``."""
    if np.ndim(value) == 0:
        return positive(name, value, "m")
    x = array(name, value, "m", ndims=(1,), nonempty=True)
    columns = like.shape[1] if like.ndim == 2 else 1
    if x.shape != (columns,) or np.any(x <= 0.0):
        raise ParameterError(f"{name} must be a number > 0 m or one per corner (shape ({columns},)), got {value!r}")
    return x


def _same_shape(name: str, x: np.ndarray, other_name: str, other: np.ndarray) -> None:
    if x.shape != other.shape:
        raise ParameterError(f"{name} must have the shape of {other_name} {other.shape}, got {x.shape}")


def travel_rms(travel):
    """R.m.s. suspension travel.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m], + in extension.

    Returns
    -------
    float or numpy.ndarray
        sqrt(mean(travel^2)) [m], per corner for 2-D input.
    """
    x = _per_corner("travel", travel, "m")
    return _result(np.sqrt(np.mean(x * x, axis=0)), x)


def travel_use(travel, limit):
    """Fraction of the available suspension travel used: max |travel| / limit.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m].
    limit : float or array_like
        Available travel from equilibrium [m], > 0; one value, or one per corner.

    Returns
    -------
    float or numpy.ndarray
        max_t |travel(t)| / limit [dimensionless]; 1 means the limit was reached.
    """
    x = _per_corner("travel", travel, "m")
    return _result(np.max(np.abs(x), axis=0) / _limits("limit", limit, x), x)


def _entries(beyond: np.ndarray) -> np.ndarray:
    """Number of runs of True along the first axis (a run that starts at sample 0 counts)."""
    starts = beyond[1:] & ~beyond[:-1]
    return beyond[0].astype(int) + starts.sum(axis=0)


def bump_stop_engagements(travel, *, compression: float | None = None, rebound: float | None = None):
    """Number of entries beyond the compression and/or rebound limits.

    Parameters
    ----------
    travel : array_like
        (nt,) or (nt, nc) suspension travel from equilibrium [m], + in extension (compression is negative).
    compression : float or array_like, optional
        Compression travel to the bump stop [m], > 0 (engaged while travel < -compression); one per corner allowed.
    rebound : float or array_like, optional
        Extension travel to the rebound stop [m], > 0 (engaged while travel > rebound).

    Returns
    -------
    int or numpy.ndarray
        Count of entries: each run of consecutive samples beyond a limit counts once (a run already under way at
        the first sample counts too). Compression and rebound entries are added.
    """
    x = _per_corner("travel", travel, "m")
    if compression is None and rebound is None:
        raise ParameterError("bump_stop_engagements needs compression and/or rebound (travel limits > 0 m)")
    count = np.zeros(x.shape[1:], dtype=int)
    if compression is not None:
        count = count + _entries(x < -_limits("compression", compression, x))
    if rebound is not None:
        count = count + _entries(x > _limits("rebound", rebound, x))
    return int(count) if x.ndim == 1 else count


def dynamic_tire_load(tire_force, static_tire_force):
    """R.m.s. dynamic tire load relative to the static load.

    Parameters
    ----------
    tire_force : array_like
        (nt,) or (nt, nc) total tire force, static load included [N].
    static_tire_force : float or array_like
        Static tire load [N], > 0; one per corner for 2-D input.

    Returns
    -------
    float or numpy.ndarray
        sqrt(mean((F - F_static)^2)) / F_static [dimensionless]; 1 means the r.m.s. swing equals the static load.
    """
    force = _per_corner("tire_force", tire_force, "N")
    static = np.atleast_1d(array("static_tire_force", static_tire_force, "N", ndims=(0, 1), nonempty=True))
    columns = force.shape[1] if force.ndim == 2 else 1
    if static.shape != (columns,) or np.any(static <= 0.0):
        raise ParameterError(f"static_tire_force must be > 0 N with one value per corner (shape ({columns},)), "
                             f"got {static_tire_force!r}")
    if force.ndim == 1:
        static = static[0]
    return _result(np.sqrt(np.mean((force - static) ** 2, axis=0)) / static, force)


def separation_fraction(in_contact):
    """Fraction of the samples in which the tire has left the road.

    Parameters
    ----------
    in_contact : array_like of bool
        (nt,) or (nt, nc) whether each tire touches the road (0/1 integers are accepted), sampled uniformly.

    Returns
    -------
    float or numpy.ndarray
        Time fraction out of contact, mean(~in_contact) [dimensionless, 0-1].
    """
    c = np.asarray(in_contact)
    if c.ndim not in (1, 2) or c.shape[0] == 0 or c.size == 0:
        raise ParameterError(f"in_contact must be a non-empty 1-D or 2-D boolean array, got shape {c.shape}")
    if c.dtype != bool:
        if not (np.issubdtype(c.dtype, np.number) and np.all((c == 0) | (c == 1))):
            raise ParameterError(f"in_contact must be a boolean array (True while the tire touches the road), "
                                 f"got dtype {c.dtype} with values other than 0 and 1")
        c = c.astype(bool)
    return _result(np.mean(~c, axis=0), c)


_POWER_PARTS = ("net", "positive", "absorbed")


def actuator_power(force, rate) -> np.ndarray:
    """Instantaneous mechanical power of the suspension actuators.

    Parameters
    ----------
    force : array_like
        (nt,) or (nt, nc) actuator force [N], + in extension.
    rate : array_like
        Suspension travel rate [m/s], + in extension, same shape.

    Returns
    -------
    numpy.ndarray
        P(t) = F(t) v(t) [W]: > 0 while the actuator does work on the vehicle, < 0 while it absorbs energy (a
        passive damper, F = -c v, has P = -c v^2 <= 0).
    """
    f = _per_corner("force", force, "N")
    v = _per_corner("rate", rate, "m/s")
    _same_shape("rate", v, "force", f)
    return f * v


def _power_part(power: np.ndarray, part: str) -> np.ndarray:
    one_of("part", part, _POWER_PARTS)
    if part == "positive":
        return np.maximum(power, 0.0)
    if part == "absorbed":
        return np.maximum(-power, 0.0)
    return power


def mean_power(force, rate, *, part: str = "positive"):
    """Mean actuator power.

    Parameters
    ----------
    force, rate : array_like
        As for :func:`actuator_power`.
    part : str
        "positive": mean(max(P, 0)), the power the actuator must supply [W]; "absorbed": mean(max(-P, 0)), the
        power it takes out of the vehicle [W]; "net": mean(P) [W].

    Returns
    -------
    float or numpy.ndarray
        Mean power [W], per corner for 2-D input.
    """
    power = actuator_power(force, rate)
    return _result(np.mean(_power_part(power, part), axis=0), power)


def actuator_energy(force, rate, fs: float, *, part: str = "positive"):
    """Actuator energy over the record: the integral of the chosen part of P = F v.

    Parameters
    ----------
    force, rate : array_like
        As for :func:`actuator_power`.
    fs : float
        Sampling rate [Hz], > 0.
    part : str
        "positive", "absorbed" or "net", as for :func:`mean_power`.

    Returns
    -------
    float or numpy.ndarray
        E = integral P_part dt [J], as sum(P_part)/fs (= mean power x record length nt/fs).
    """
    power = actuator_power(force, rate)
    return _result(np.sum(_power_part(power, part), axis=0) / sampling_rate(fs), power)


# --- one-call summary ------------------------------------------------------------------------------------------------


def _trajectory_rate(time: np.ndarray) -> float:
    """fs [Hz] of a uniformly sampled, increasing time vector; raise otherwise."""
    if time.size < 2:
        raise ParameterError(f"trajectory.t must hold at least 2 samples [s], got {time.size}")
    step = np.diff(time)
    dt = (time[-1] - time[0]) / (time.size - 1)
    if dt <= 0.0 or np.max(np.abs(step - dt)) > 1e-6 * dt:
        raise ParameterError("trajectory.t must be increasing and uniformly sampled [s]; got steps from "
                             f"{step.min():g} to {step.max():g} s")
    return 1.0 / dt


def corner_labels(corners, nc: int) -> list[str]:
    """The corner names for the metric keys (:func:`~vv_mujoco.params.element`); their indices when names are
    missing or repeated, and ``""`` (no suffix) for a single unnamed corner."""
    names = [str(c) for c in corners] if corners is not None else []
    if len(names) == nc and len(set(names)) == nc and (all(names) or nc == 1):
        return names
    return [str(j) for j in range(nc)] if nc > 1 else [""]


def _field(trajectory, name: str, unit: str, shape: tuple) -> np.ndarray:
    """A per-corner trajectory field of the given shape, finite (``in_contact`` is only shape-checked)."""
    value = getattr(trajectory, name)
    if name == "in_contact":
        x = np.asarray(value)
    else:
        x = array(f"trajectory.{name}", value, unit, ndims=(1, 2), nonempty=True)
    if x.shape != shape:
        raise ParameterError(f"trajectory.{name} must have shape {shape} (samples, corners), got {x.shape}")
    return x


METRIC_UNITS = {"a_w": "m/s^2", "mtvv": "m/s^2", "vdv": "m/s^1.75", "crest_factor": "-", "travel_rms": "m",
                "travel_use": "- (peak / limit)", "dynamic_tire_load": "- (r.m.s. / static)",
                "separation_fraction": "- (time share)", "bump_compression": "strikes", "bump_rebound": "strikes",
                "actuator_power_net": "W", "actuator_power_positive": "W", "actuator_power_absorbed": "W",
                "actuator_energy_positive": "J"}
"""Unit of each key of :func:`ride_metrics` (per-corner keys without their ``_<corner>`` suffix)."""


def metric_unit(key: str) -> str:
    """The unit of a :func:`ride_metrics` key, per-corner suffix and all (``"travel_rms_fl"`` -> ``"m"``); ``""`` for
    a key that is not a ride metric."""
    for base in sorted(METRIC_UNITS, key=len, reverse=True):
        if key == base or key.startswith(base + "_"):
            return METRIC_UNITS[base]
    return ""


def ride_metrics(trajectory, *, travel_limit=None, compression_limit=None, rebound_limit=None,
                 weighting: str = "k", skip: float = 0.0) -> dict[str, float]:
    """All ride metrics of a simulated run, as one flat dict of floats.

    Parameters
    ----------
    trajectory : object
        A :class:`~vv_mujoco.sim.Trajectory` or any object with ``t`` (nt,) [s, uniform, fs >= 250 Hz],
        ``body_accel`` (nt,) [m/s^2], ``suspension_travel`` (nt, nc) [m, + extension], ``tire_force`` (nt, nc) [N],
        ``static_tire_force`` (nc,) [N], ``in_contact`` (nt, nc) bool, ``actuator_force`` (nt, nc) [N], and
        optionally ``corners`` (names) and ``suspension_rate`` or ``travel_rate`` (nt, nc) [m/s]; without a rate
        it is the central difference of the travel (:func:`numpy.gradient`).
    travel_limit : float or array_like, optional
        Available travel [m], > 0 (one value or one per corner), for ``travel_use``.
    compression_limit, rebound_limit : float or array_like, optional
        Bump-stop and rebound-stop travel [m], > 0, for ``bump_compression`` and ``bump_rebound``.
    weighting : str
        Weighting of ``body_accel`` (default "k", vertical).
    skip : float
        Time [s] discarded from the start of every record (after weighting), e.g. the settling of the filter.

    Returns
    -------
    dict
        ``a_w``, ``mtvv`` (linear, tau = 1 s) [m/s^2], ``vdv`` [m/s^1.75], ``crest_factor``, ``accel_rms`` (the
        unweighted body acceleration's r.m.s. [m/s^2], the measure of the book's design charts, §8.4), and per
        corner (key suffixed ``_<corner>`` when the corner has a name): ``travel_rms`` [m], ``travel_use``,
        ``dynamic_tire_load``, ``separation_fraction``, ``bump_compression``, ``bump_rebound`` (counts),
        ``actuator_power_net``, ``actuator_power_positive``, ``actuator_power_absorbed`` [W] and
        ``actuator_energy_positive`` [J]. Limit-dependent keys appear only when the limit is given; the crest
        factor is NaN for an identically zero acceleration.
    """
    time = array("trajectory.t", trajectory.t, "s", ndims=(1,), nonempty=True)
    fs = _trajectory_rate(time)
    nt = time.size
    accel = _field(trajectory, "body_accel", "m/s^2", (nt,))
    travel = array("trajectory.suspension_travel", trajectory.suspension_travel, "m", ndims=(2,), nonempty=True)
    if travel.shape[0] != nt:
        raise ParameterError(f"trajectory.suspension_travel must have {nt} rows (one per time), got {travel.shape}")
    shape = travel.shape
    tire, force = _field(trajectory, "tire_force", "N", shape), _field(trajectory, "actuator_force", "N", shape)
    contact = _field(trajectory, "in_contact", "", shape)
    rate_name = next((n for n in ("suspension_rate", "travel_rate") if getattr(trajectory, n, None) is not None), None)
    rate = _field(trajectory, rate_name, "m/s", shape) if rate_name else np.gradient(travel, 1.0 / fs, axis=0)
    i0 = first_sample(skip, fs, nt)

    aw = weighted(accel, fs, weighting)[i0:]
    rms = float(np.sqrt(np.mean(aw * aw)))
    out = {"a_w": rms, "mtvv": mtvv(aw, fs, None), "vdv": vdv(aw, fs, None),
           "crest_factor": float(np.max(np.abs(aw)) / rms) if rms > 0.0 else math.nan,
           "accel_rms": float(np.sqrt(np.mean(accel[i0:] ** 2)))}

    travel, tire, force, contact, rate = travel[i0:], tire[i0:], force[i0:], contact[i0:], rate[i0:]
    per_corner = {
        "travel_rms": travel_rms(travel),
        "dynamic_tire_load": dynamic_tire_load(tire, trajectory.static_tire_force),
        "separation_fraction": separation_fraction(contact),
    }
    if travel_limit is not None:
        per_corner["travel_use"] = travel_use(travel, travel_limit)
    if compression_limit is not None:
        per_corner["bump_compression"] = bump_stop_engagements(travel, compression=compression_limit)
    if rebound_limit is not None:
        per_corner["bump_rebound"] = bump_stop_engagements(travel, rebound=rebound_limit)
    for part in _POWER_PARTS:
        per_corner[f"actuator_power_{part}"] = mean_power(force, rate, part=part)
    per_corner["actuator_energy_positive"] = actuator_energy(force, rate, fs, part="positive")

    labels = corner_labels(getattr(trajectory, "corners", None), shape[1])
    for key, values in per_corner.items():
        for j, label in enumerate(labels):
            out[element(key, label)] = float(values[j])
    return out
