"""Ride metrics of a record that arrives in chunks (:meth:`vv_mujoco.Simulator.stream`), in memory of one chunk.

:class:`RideMetricsStream` keeps the running sums behind the sample means of :func:`~vv_mujoco.metrics.ride_metrics`
and the state of the ISO 2631-1 weighting filter across chunks, so fed the chunks of a run it gives the values
:func:`~vv_mujoco.metrics.ride_metrics` gives for the whole record (to rounding) for the keys below; the keys that
need the whole record or a moving window (``mtvv``, bump-stop entries, the actuator power of a differentiated
travel) are left to :func:`~vv_mujoco.metrics.ride_metrics` on a record that fits in memory.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from .._checks import ParameterError, array
from ..params import element
from .comfort import first_sample
from .vehicle import corner_labels, travel_use
from .weighting import MIN_FILTER_FS, sampling_rate, weighting_sos

__all__ = ["RideMetricsStream"]


class RideMetricsStream:
    """Accumulate ride metrics over consecutive records of one run.

    Parameters
    ----------
    fs : float
        Sampling rate of the records [Hz], >= 250 (``1 / Simulator.timestep``).
    weighting : str
        Weighting of ``body_accel`` (default "k", vertical; ISO 2631-1 Annex A).
    skip : float
        Time [s] discarded from the start of the run (after weighting), as in :func:`ride_metrics`.
    travel_limit : float or array_like, optional
        Available travel [m], > 0, for ``travel_use`` (peak |travel| / limit).

    Notes
    -----
    With ``N`` the samples kept and ``a_w(t)`` the weighted acceleration (the filter run from rest over the whole
    run): ``a_w = sqrt(sum a_w^2 / N)`` (ISO 2631-1 Eq. 1), ``vdv = (sum a_w^4 / fs)^(1/4)`` (Eq. 5),
    ``crest_factor = max |a_w| / a_w`` (6.2.1), ``accel_rms = sqrt(sum a^2 / N)`` of the unweighted acceleration,
    and per corner ``travel_rms = sqrt(sum x^2 / N)``,
    ``dynamic_tire_load = sqrt(sum (F - F_static)^2 / N) / F_static``, ``separation_fraction`` the share of
    samples out of contact and ``travel_use`` the peak |travel| over the limit.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.05, 1.0, start=1.0), 10.0)
    >>> stream = vv.metrics.RideMetricsStream(1 / sim.timestep)
    >>> for chunk in sim.stream(2.0, chunk=0.5):
    ...     stream.update(chunk)
    >>> whole = vv.metrics.ride_metrics(sim.run(2.0))
    >>> abs(stream.result()["a_w"] / whole["a_w"] - 1) < 1e-12
    True
    """

    def __init__(self, fs: float, *, weighting: str = "k", skip: float = 0.0, travel_limit=None):
        self.fs = sampling_rate(fs, MIN_FILTER_FS)
        self.sos = weighting_sos(self.fs, weighting)
        self.skip = first_sample(skip, self.fs, math.inf)
        self.travel_limit = travel_limit
        self._zi = np.zeros((self.sos.shape[0], 2))
        self._seen = 0
        self._sums = None

    def update(self, trajectory) -> None:
        """Add the next record of the run: a :class:`~vv_mujoco.sim.Trajectory` (or any object with ``t``,
        ``body_accel``, ``suspension_travel``, ``tire_force``, ``static_tire_force``, ``in_contact`` and
        optionally ``corners``) sampled at ``fs``."""
        accel = array("trajectory.body_accel", trajectory.body_accel, "m/s^2", ndims=(1,), nonempty=True)
        travel = array("trajectory.suspension_travel", trajectory.suspension_travel, "m", ndims=(2,))
        tire = array("trajectory.tire_force", trajectory.tire_force, "N", ndims=(2,))
        contact = np.asarray(trajectory.in_contact, dtype=bool)
        if not travel.shape == tire.shape == contact.shape or travel.shape[0] != accel.size:
            raise ParameterError(f"trajectory fields must share (samples, corners): body_accel {accel.shape}, "
                                 f"suspension_travel {travel.shape}, tire_force {tire.shape}, in_contact "
                                 f"{contact.shape}")
        weighted, self._zi = scipy.signal.sosfilt(self.sos, accel, zi=self._zi)
        i0 = max(0, self.skip - self._seen)
        self._seen += accel.size
        if i0 >= accel.size:
            return
        aw, accel, travel, contact = weighted[i0:], accel[i0:], travel[i0:], contact[i0:]
        static = np.asarray(trajectory.static_tire_force, dtype=float)
        dynamic = tire[i0:] - static
        if self._sums is None:
            self._sums = {"n": 0, "aw2": 0.0, "aw4": 0.0, "a2": 0.0, "peak": 0.0, "travel2": 0.0, "dynamic2": 0.0,
                          "airborne": 0, "travel_peak": 0.0, "static": static,
                          "labels": corner_labels(getattr(trajectory, "corners", None), travel.shape[1])}
        s = self._sums
        s["n"] += aw.size
        s["aw2"] += float(np.sum(aw * aw))
        s["aw4"] += float(np.sum(np.square(np.square(aw))))
        s["a2"] += float(np.sum(accel * accel))
        s["peak"] = max(s["peak"], float(np.max(np.abs(aw))))
        s["travel2"] = s["travel2"] + np.sum(travel * travel, axis=0)
        s["dynamic2"] = s["dynamic2"] + np.sum(dynamic * dynamic, axis=0)
        s["airborne"] = s["airborne"] + np.sum(~contact, axis=0)
        s["travel_peak"] = np.maximum(s["travel_peak"], np.max(np.abs(travel), axis=0))

    def result(self) -> dict[str, float]:
        """The metrics so far: ``a_w`` [m/s^2], ``vdv`` [m/s^1.75], ``crest_factor``, ``accel_rms`` [m/s^2], and per
        corner (keys suffixed ``_<corner>``) ``travel_rms`` [m], ``dynamic_tire_load``, ``separation_fraction``
        and, with a travel limit, ``travel_use``; the crest factor is NaN for an identically zero acceleration."""
        s = self._sums
        if s is None:
            raise ParameterError(f"no samples after skip yet ({self._seen} seen, {self.skip} skipped): update "
                                 "with the run's records first")
        n = s["n"]
        rms = math.sqrt(s["aw2"] / n)
        out = {"a_w": rms, "vdv": (s["aw4"] / self.fs) ** 0.25,
               "crest_factor": s["peak"] / rms if rms > 0.0 else math.nan, "accel_rms": math.sqrt(s["a2"] / n)}
        per_corner = {"travel_rms": np.sqrt(s["travel2"] / n),
                      "dynamic_tire_load": np.sqrt(s["dynamic2"] / n) / s["static"],
                      "separation_fraction": s["airborne"] / n}
        if self.travel_limit is not None:
            per_corner["travel_use"] = travel_use(s["travel_peak"][None, :], self.travel_limit)
        for key, values in per_corner.items():
            for j, label in enumerate(s["labels"]):
                out[element(key, label)] = float(np.atleast_1d(values)[j])
        return out
