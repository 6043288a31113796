"""The observation of a suspension environment: the signals of ``observation.signals``, scaled and clipped.

The Observation Space table of :mod:`vv_mujoco.envs.suspension` lists each signal with its unit and scale.
:class:`Observation` declares the sensor signals it needs (columns of the environment's signal map), names every
entry (``names``) with its unit and scale (``units``), and assembles a batch of observations, one row per car.
"""

from __future__ import annotations

import numpy as np

from ..params import GRAVITY, element

__all__ = ["SCALE", "Observation"]

SCALE = {"body_accel": 0.2, "body_vel": 2.0, "travel_rate": 2.0, "wheel_accel": 0.02, "weighted_accel": 0.2,
         "speed": 1.0 / 30.0, "action": 1.0, "position": 20.0, "velocity": 2.0, "road": 20.0}
"""Scale of each observed signal (the observation is ``scale x value``, clipped); ``travel`` is scaled by
``1 / limits.bump_stop``."""

_SENSED = {"body_accel": ("m/s^2", GRAVITY), "body_vel": ("m/s", 0.0), "travel_rate": ("m/s", 0.0),
           "wheel_accel": ("m/s^2", GRAVITY)}  # unit and offset (the accelerometers read gravity too)


class Observation:
    """The observation layout of a spec on a plant, and its assembly.

    Parameters
    ----------
    config : EnvConfig
        The validated spec.
    signals : SignalMap
        The environment's signal map; the observation adds its sensor columns to it.
    plant : Plant
        The car (with ``measurements``).
    filter_normal : (order, order) float or None
        The input-normal transformation of the Wk filter's state (``weighted_accel``), None without the filter.

    Attributes
    ----------
    names, units : tuple
        Every entry's name, and its ``(unit, scale)``.
    size : int
        Number of entries.
    """

    def __init__(self, config, signals, plant, filter_normal=None):
        spec, x_stop = config.observation, config.limits.bump_stop
        self.clip = spec.clip
        names, units, parts = [], [], []
        for signal in spec.signals:
            start = len(names)
            if signal in _SENSED or signal == "travel":
                if signal == "travel":
                    columns = signals.add("obs_travel", plant.s_length, 1.0 / x_stop, "length_eq")
                    unit, scale = "m", 1.0 / x_stop
                else:
                    unit, offset = _SENSED[signal]
                    scale = SCALE[signal]
                    columns = signals.add(f"obs_{signal}", plant.measured[signal], scale, offset)
                names += [element(signal, c) for c in plant.corners]
                units += [(unit, scale)] * plant.nc
                parts.append(("sensed", slice(start, len(names)), columns))
            elif signal == "weighted_accel":
                order = filter_normal.shape[0]
                names += [f"weighted_accel_state{i}" for i in range(order)]
                units += [("-", SCALE["weighted_accel"])] * order
                parts.append(("filter", slice(start, len(names)), np.ascontiguousarray(
                    (filter_normal * SCALE["weighted_accel"]).T)))
            elif signal == "speed":
                names.append("speed")
                units.append(("m/s", SCALE["speed"]))
                parts.append(("speed", slice(start, len(names)), None))
            elif signal == "action":
                names += [element("action", c) for c in plant.corners]
                units += [("-", 1.0)] * plant.nc
                parts.append(("action", slice(start, len(names)), None))
            else:  # state: the twin's coordinates and rates from equilibrium, and the road under each corner
                rad = ("pitch", "roll")
                names += list(plant.coordinates) + [f"{q}_rate" for q in plant.coordinates]
                units += [("rad" if q in rad else "m", SCALE["position"]) for q in plant.coordinates]
                units += [("rad/s" if q in rad else "m/s", SCALE["velocity"]) for q in plant.coordinates]
                nq = len(plant.coordinates)
                index = np.concatenate([1 + plant.coord_q, 1 + plant.model.nq + plant.coord_v])
                scale = np.concatenate([np.full(nq, SCALE["position"]), np.full(nq, SCALE["velocity"])])
                parts.append(("state", slice(start, len(names)), (index, scale)))
                start = len(names)
                names += [element("road", c) for c in plant.corners]
                units += [("m", SCALE["road"])] * plant.nc
                parts.append(("road", slice(start, len(names)), None))
        if spec.preview_points:
            start = len(names)
            for c in plant.corners:
                names += [element(f"preview{j}", c) for j in range(1, spec.preview_points + 1)]
            units += [("m", SCALE["road"])] * (len(names) - start)
            parts.append(("preview", slice(start, len(names)), None))
        self.names, self.units, self.size, self._parts = tuple(names), tuple(units), len(names), _merged(parts)

    def offsets(self, plant) -> np.ndarray:
        """The state part's offsets: the twin's coordinates at equilibrium and zero rates, (2 nq,)."""
        nq = len(plant.coordinates)
        return np.concatenate([plant.q_eq[plant.coord_q], np.zeros(nq)])

    def build(self, out: np.ndarray, cars, raw: np.ndarray, Z: np.ndarray, state: np.ndarray, offsets: np.ndarray,
              **inputs) -> None:
        """Write the observations of the cars ``cars`` (a slice or indices of ``out``'s rows) into ``out`` (n, size)
        float32.

        Parameters
        ----------
        raw : (m, size) float
            A work buffer.
        Z : (m, ncolumns) float
            The signal map's row at the last physics step of the control period, per car.
        state : (m, nstate) float
            The state at the control instant; ``offsets`` (m, 2 nq) its equilibrium (:meth:`offsets`).
        **inputs
            ``speed`` (m,) [m/s], ``action`` (m, nc), ``filter`` (m, order) the Wk filter's state, ``road`` (m, nc)
            the road under each corner [m] and ``preview`` (m, nc x points) the heights ahead [m] (what the spec's
            signals use).
        """
        for kind, where, extra in self._parts:
            if kind == "sensed":
                raw[:, where] = Z[:, extra]
            elif kind == "filter":
                raw[:, where] = np.matmul(inputs["filter"][:, None, :], extra)[:, 0]  # per car: bits independent of n
            elif kind == "speed":
                raw[:, where] = inputs["speed"][:, None] * SCALE["speed"]
            elif kind == "action":
                raw[:, where] = inputs["action"]
            elif kind == "state":
                index, scale = extra
                raw[:, where] = (state[:, index] - offsets) * scale
            else:  # road, preview
                raw[:, where] = inputs[kind] * SCALE["road"]
        np.minimum(np.maximum(raw, -self.clip, out=raw), self.clip, out=raw)
        out[cars] = raw


def _merged(parts: list) -> list:
    """Consecutive sensed parts whose signal columns follow each other, as one part (one copy per observation)."""
    out = []
    for part in parts:
        last = out[-1] if out else None
        if (last and last[0] == part[0] == "sensed" and last[1].stop == part[1].start
                and last[2].stop == part[2].start):
            out[-1] = ("sensed", slice(last[1].start, part[1].stop), slice(last[2].start, part[2].stop))
        else:
            out.append(part)
    return out
