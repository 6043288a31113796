"""A simulated record: :class:`Trajectory`, what :class:`vv_mujoco.Simulator` runs and the environments' episodes
return (no MuJoCo here: records can be read, stored and measured anywhere)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import ParameterError
from .params import element

__all__ = ["Trajectory"]


@dataclass(frozen=True)
class Trajectory:
    """A simulated record. Arrays have one row per sample time; per-corner arrays one column per corner.

    Attributes
    ----------
    t : (nt,) time [s].
    corners : names of the corners, in column order.
    body_disp, body_vel, body_accel : (nt,) heave of the CG from static equilibrium [m], [m/s], [m/s^2].
    pitch, pitch_accel, roll, roll_accel : (nt,) body angles from equilibrium [rad] and their accelerations
        [rad/s^2]; zero for models without that degree of freedom.
    wheel_disp : (nt, nc) wheel heights from equilibrium [m] (the body corner for the 1/8 car).
    suspension_travel : (nt, nc) suspension deflection from equilibrium, positive in extension [m].
    tire_force : (nt, nc) total tire force, static load included, >= 0 [N].
    static_tire_force : (nc,) static tire load [N].
    in_contact : (nt, nc) whether the tire touches the road.
    actuator_force : (nt, nc) active suspension force, positive in extension [N].
    road : (nt, nc) road height under each corner [m].
    notes : why the record may miss the validation bars, each also warned when the run was made: the plant's notes
        (a timestep that does not resolve the fastest mode, a stiff friction or MR slope) and a wheel's flight too
        long for the timestep; empty when nothing.
    """

    t: np.ndarray
    corners: tuple
    body_disp: np.ndarray
    body_vel: np.ndarray
    body_accel: np.ndarray
    pitch: np.ndarray
    pitch_accel: np.ndarray
    roll: np.ndarray
    roll_accel: np.ndarray
    wheel_disp: np.ndarray
    suspension_travel: np.ndarray
    tire_force: np.ndarray
    static_tire_force: np.ndarray
    in_contact: np.ndarray
    actuator_force: np.ndarray
    road: np.ndarray
    notes: tuple = ()

    def output(self, name: str) -> np.ndarray:
        """The record of a :class:`LinearModel` output name, e.g. ``"suspension_travel_fl"`` or ``"body_accel"``.

        ``tire_force`` outputs are the dynamic part (total minus static load), as in the linear model.
        """
        for base in ("body_disp", "body_vel", "body_accel", "pitch_accel", "roll_accel", "pitch", "roll"):
            if name == base:
                return getattr(self, base)
        for base in ("wheel_disp", "suspension_travel", "tire_force"):
            for j, corner in enumerate(self.corners):
                if name == element(base, corner):
                    column = getattr(self, base)[:, j]
                    return column - self.static_tire_force[j] if base == "tire_force" else column
        raise ParameterError(f"output {name!r} is not recorded; recorded: body_disp, body_vel, body_accel, pitch, "
                             f"pitch_accel, roll, roll_accel, wheel_disp/suspension_travel/tire_force per corner")

    @property
    def contact_events(self) -> tuple:
        """Contact-loss and landing events ``(t, corner, "lift-off" | "landing")``, in time order; ``t`` [s] is the
        first record of the new state (resolution: one timestep)."""
        change = np.diff(self.in_contact.astype(np.int8), axis=0)
        k, j = np.nonzero(change)
        events = [(float(self.t[i + 1]), self.corners[c], "landing" if change[i, c] > 0 else "lift-off")
                  for i, c in zip(k, j)]
        return tuple(sorted(events))
