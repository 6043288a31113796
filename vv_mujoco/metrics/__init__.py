"""Ride metrics: ISO 2631-1 frequency weightings and comfort values, and the suspension, tire and actuator metrics
of a simulated ride.

Pure numpy/scipy (never imports MuJoCo). Units are SI: accelerations [m/s^2], frequencies [Hz], times [s],
travel [m], forces [N], power [W], energy [J].

* :mod:`~vv_mujoco.metrics.weighting`: the ISO 2631-1 weightings (:data:`WEIGHTINGS`), their analog response
  (:func:`weighting_response`, :func:`weighting_magnitude`), the digital filter (:func:`weighting_sos`, fs >= 250
  Hz), filtering a record (:func:`weighted`) and stepping the filter by blocks
  (:class:`~vv_mujoco.metrics.weighting.ChunkFilter`).
* :mod:`~vv_mujoco.metrics.comfort`: the ISO 2631-1 clause 6 values :func:`a_w`, :func:`a_v`, :func:`running_rms`,
  :func:`mtvv`, :func:`vdv`, :func:`crest_factor`, and the Annex C comfort reactions (:func:`comfort_reactions`,
  :func:`comfort_class`).
* :mod:`~vv_mujoco.metrics.vehicle`: :func:`travel_rms`, :func:`travel_use`, :func:`bump_stop_engagements`,
  :func:`dynamic_tire_load`, :func:`separation_fraction`, :func:`actuator_power`, :func:`mean_power`,
  :func:`actuator_energy`, and the one-call summary :func:`ride_metrics` of a :class:`~vv_mujoco.sim.Trajectory`.
* :mod:`~vv_mujoco.metrics.stream`: :class:`RideMetricsStream`, the sample-mean metrics of a run that arrives in
  chunks (:meth:`vv_mujoco.Simulator.stream`), in memory of one chunk.

References
----------
ISO 2631-1:1997, *Mechanical vibration and shock - Evaluation of human exposure to whole-body vibration*, Annex A
(weightings), clause 6 (Eqs. 1-5, 10), Annex C.2.3 (comfort reactions); ISO 8041-1:2017 Table 3 and Annex B.
"""

from .comfort import (COMFORT_MULTIPLIERS, COMFORT_REACTIONS, HEALTH_MULTIPLIERS, a_v, a_w, comfort_class,
                      comfort_reactions, crest_factor, mtvv, running_rms, vdv)
from .vehicle import (METRIC_UNITS, actuator_energy, actuator_power, bump_stop_engagements, dynamic_tire_load,
                      mean_power, metric_unit, ride_metrics, separation_fraction, travel_rms, travel_use)
from .stream import RideMetricsStream
from .weighting import (MIN_FILTER_FS, WEIGHTINGS, Weighting, weighted, weighting_magnitude, weighting_response,
                        weighting_sos)

__all__ = [
    "METRIC_UNITS",
    "RideMetricsStream",
    "metric_unit",
    "COMFORT_MULTIPLIERS",
    "COMFORT_REACTIONS",
    "HEALTH_MULTIPLIERS",
    "MIN_FILTER_FS",
    "WEIGHTINGS",
    "Weighting",
    "a_v",
    "a_w",
    "actuator_energy",
    "actuator_power",
    "bump_stop_engagements",
    "comfort_class",
    "comfort_reactions",
    "crest_factor",
    "dynamic_tire_load",
    "mean_power",
    "mtvv",
    "ride_metrics",
    "running_rms",
    "separation_fraction",
    "travel_rms",
    "travel_use",
    "vdv",
    "weighted",
    "weighting_magnitude",
    "weighting_response",
    "weighting_sos",
]
