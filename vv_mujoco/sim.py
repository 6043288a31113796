"""Simulation of the MJCF models over a road: single runs with an optional controller, and batched rollouts.

The vehicle does not translate in MuJoCo; the road moves under it (corner distances and tracks: see
:mod:`vv_mujoco.roads.input`). The road element of each corner is fed the road height and rate at the middle of each
step, ``t + dt/2``, which removes the half-step lag of a zero-order hold (measured in ``docs/road_feed.md``).
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass

import mujoco
import mujoco.rollout
import numpy as np

from ._checks import ParameterError, one_of, positive
from .elements import STIFF_SLOPE, MRDamper, SemiActiveDamper, stiff_laws
from .mjcf import MIN_FORCE_RANGE, ROAD_MASS, TIRE_MODES, build_model
from .roads.input import RoadInput, Speed, distances
from .params import GRAVITY, element

__all__ = ["Simulator", "Trajectory", "SimulationError", "VehicleState"]

_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
_SETTLE_STEP = 1e-3  # [m] largest Newton step of a tread settling onto its road
_DIVERGED = 1e3  # [m, rad, m/s] any displacement or velocity beyond this is a numerical blow-up


class SimulationError(RuntimeError):
    """The simulation diverged (non-finite or runaway state, or MuJoCo reset it after a bad acceleration)."""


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


class VehicleState:
    """What a controller sees at time t: a read-only view of the simulation state (SI units, from equilibrium).

    Attributes are numpy arrays over the corners unless noted: ``body_disp``, ``body_vel`` (floats, CG heave),
    ``travel`` and ``travel_rate`` (suspension, + extension), ``wheel_vel``, ``body_corner_vel``
    (``wheel_vel + travel_rate``), ``road`` and ``road_rate``; ``q`` and ``qdot``, the coordinates of the analytic
    twin in ``LinearModel.coordinates`` order (heave [m], pitch and roll [rad], wheel heights [m]) from equilibrium.
    """

    def __init__(self, plant: "_Plant", data: mujoco.MjData):
        self._plant, self._data = plant, data
        self.road = np.zeros(plant.nc)
        self.road_rate = np.zeros(plant.nc)

    @property
    def body_disp(self) -> float:
        return float(self._data.qpos[self._plant.heave_q] - self._plant.q_eq[self._plant.heave_q])

    @property
    def body_vel(self) -> float:
        return float(self._data.qvel[self._plant.heave_v])

    @property
    def q(self) -> np.ndarray:
        return self._data.qpos[self._plant.coord_q] - self._plant.q_eq[self._plant.coord_q]

    @property
    def qdot(self) -> np.ndarray:
        return self._data.qvel[self._plant.coord_v]

    @property
    def travel(self) -> np.ndarray:
        return self._plant.travel(self._data.qpos, self._data.ten_length, self.road)

    @property
    def travel_rate(self) -> np.ndarray:
        return self._plant.travel(self._data.qvel, self._data.ten_velocity, self.road_rate, rate=True)

    @property
    def wheel_vel(self) -> np.ndarray:
        return self._plant.wheel_vel(self._data.qvel, self.road_rate)

    @property
    def body_corner_vel(self) -> np.ndarray:
        return self.wheel_vel + self.travel_rate


class _Plant:
    """One compiled vehicle: model, element indices and the static equilibrium found by MuJoCo itself."""

    def __init__(self, vehicle, timestep: float, tire: str = "point", tracks=None):
        self.vehicle = vehicle
        self.tire = tire
        self.layout = vehicle.layout()
        self.model = build_model(vehicle, timestep=timestep, tire=tire, tracks=tracks)
        m = self.model
        corners = self.layout.corners
        _warn_stiff_laws(corners, float(m.opt.timestep))
        self.corners = self.layout.corner_names
        self.nc = len(corners)
        jnt = lambda name: m.joint(name)
        self.heave_q, self.heave_v = jnt("heave").qposadr[0], jnt("heave").dofadr[0]
        self.angle_q = {d: (jnt(d).qposadr[0] if d in self.layout.dofs else None) for d in ("pitch", "roll")}
        self.has_wheel = np.array([c.has_wheel for c in corners])
        self.wheel_q = np.array([jnt(element("wheel", c.name)).qposadr[0] if c.has_wheel else self.heave_q
                                 for c in corners])
        self.wheel_v = np.array([jnt(element("wheel", c.name)).dofadr[0] if c.has_wheel else self.heave_v
                                 for c in corners])
        coords = self.layout.coordinates
        self.coord_q = np.array([jnt(name).qposadr[0] for name in coords])  # LinearModel.coordinates order
        self.coord_v = np.array([jnt(name).dofadr[0] for name in coords])
        self.tendon = np.array([m.tendon(element("susp", c.name)).id if c.has_wheel else -1 for c in corners])
        self.tire_u = np.array([m.actuator(element("tire", c.name)).id for c in corners])
        self.active_u = np.array([m.actuator(element("active", c.name)).id for c in corners])
        eh = [c for c in corners if isinstance(c.semi_active, SemiActiveDamper)]
        self.damper_u = np.array([m.actuator(element("damper_cmd", c.name)).id for c in eh], int)
        self._eh = [(corners.index(c), c.semi_active) for c in eh]
        mr = [c for c in corners if isinstance(c.semi_active, MRDamper)]
        self.mr_u = np.array([m.actuator(element("damper_mr", c.name)).id for c in mr], int)
        self._mr = [(corners.index(c), c.semi_active) for c in mr]
        self.mr_range = m.actuator_forcerange[self.mr_u].copy()  # the yield forces at zero current
        self.tire_damping = np.array([c.ct for c in corners])
        self.rate_gain = self.tire_damping / np.array([c.kt for c in corners])  # ctrl = z_road + (ct/kt) z_road'
        sensor = lambda name: slice(m.sensor(name).adr[0], m.sensor(name).adr[0] + m.sensor(name).dim[0])
        self.s_accel = sensor("body_accel")
        self.s_angacc = sensor("body_angacc") if len(self.layout.dofs) > 1 else None
        self.s_tire = np.array([m.sensor(element("tire_force", c)).adr[0] for c in self.corners])
        self.s_active = np.array([m.sensor(element("active_force", c)).adr[0] for c in self.corners])
        self.s_length = np.array([m.sensor(element("susp_length", c.name)).adr[0] if c.has_wheel else -1
                                  for c in corners])
        contact = tire == "contact"
        names = self.corners if contact else ()
        self.tread_q = np.array([jnt(element("tread", c)).qposadr[0] for c in names], int)
        self.tread_v = np.array([jnt(element("tread", c)).dofadr[0] for c in names], int)
        self.road_z_v = np.array([jnt(element("road_z", c)).dofadr[0] for c in names], int)
        self.road_mocap = np.array([m.body(element("road", c)).mocapid[0] for c in names], int)
        road_q = [jnt(element("road_z", c)).qposadr[0] for c in names]
        self.vehicle_v = np.array([i for i in range(m.nv) if i not in self.road_z_v])  # dofs the road does not drive
        self.vehicle_q = np.array([i for i in range(m.nq) if i not in road_q])
        self.q_eq = self._equilibrium() if not contact else self._embed(_Plant(vehicle, timestep))
        tread = [m.body(element("tread", c)).id for c in names]
        tread_load = np.array([-m.actuator_biasprm[m.actuator(element("tread_load", c)).id, 0] for c in names])
        data = mujoco.MjData(m)
        data.qpos[:] = self.q_eq
        mujoco.mj_forward(m, data)
        self.length_eq = np.where(self.has_wheel, data.sensordata[self.s_length], 0.0)
        self.static_tire_force = data.sensordata[self.s_tire].copy()
        self.road_reaction = (self.static_tire_force + m.body_mass[tread] * GRAVITY + tread_load) if contact else 0.0
        self.initial_state = np.empty(mujoco.mj_stateSize(m, _STATE))
        mujoco.mj_getState(m, data, self.initial_state, _STATE)

    def _equilibrium(self, tol: float = 1e-11, max_iter: int = 50) -> np.ndarray:
        """Solve ``qacc(q, q' = 0) = 0`` by Newton's method on MuJoCo's own forward dynamics (roads at height 0).

        The Jacobian is a backward difference, so at the unloaded start the tires are probed in compression.
        """
        m, data = self.model, mujoco.MjData(self.model)
        q = np.zeros(m.nq)

        def qacc(qpos):
            data.qpos[:] = qpos
            mujoco.mj_forward(m, data)
            return data.qacc.copy()

        h = 1e-7
        for _ in range(max_iter):
            r = qacc(q)
            if np.abs(r).max() < tol:
                return q
            J = np.column_stack([(r - qacc(q - h * e)) / h for e in np.eye(m.nq)])
            q = q - np.linalg.solve(J, r)
        raise SimulationError(f"no static equilibrium found: residual acceleration {np.abs(r).max():.3g} m/s^2")

    def _embed(self, point: "_Plant") -> np.ndarray:
        """Contact-mode equilibrium: the point-mode one (same tire law) with treads and road surfaces at height 0."""
        q = np.zeros(self.model.nq)
        for j in range(point.model.njnt):
            name = point.model.joint(j).name
            q[self.model.joint(name).qposadr[0]] = point.q_eq[point.model.joint(j).qposadr[0]]
        return q

    def start_state(self, road_height: np.ndarray) -> np.ndarray:
        """The initial state on a road whose height under the corners is ``road_height`` [m] at t = 0.

        The vehicle starts in its static equilibrium over a level road at height 0 (so a road that starts elsewhere
        gives the same start transient in both tire modes); in contact mode each tread starts on its road.
        """
        state = self.initial_state.copy()
        if self.tire == "contact":
            state[1 + self.tread_q] = road_height
        return state

    def settle_treads(self, data: mujoco.MjData, tol: float = 1e-8, max_iter: int = 50) -> None:
        """Contact mode: move each tread to its contact equilibrium (the small penetration that carries its load).

        Newton's method on the treads' own accelerations from MuJoCo's forward dynamics with the road at rest,
        everything else held; the treads are independent, so the Jacobian is diagonal. Without it the first step
        would kick the treads.
        """
        q, v = self.tread_q, self.tread_v
        data.qvel[v] = 0.0
        h = 1e-7
        for _ in range(max_iter):
            mujoco.mj_forward(self.model, data)
            r = data.qacc[v].copy()
            if np.abs(r).max() < tol:
                return
            data.qpos[q] -= h
            mujoco.mj_forward(self.model, data)
            slope = (r - data.qacc[v]) / h
            data.qpos[q] += h - np.clip(r / slope, -_SETTLE_STEP, _SETTLE_STEP)
        raise SimulationError(f"treads found no contact equilibrium: residual {np.abs(r).max():.3g} m/s^2")

    def tire_controls(self, z: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Open-loop controls (nstep, nu) for road heights ``z`` [m] and rates ``rate`` [m/s] (nstep, nc).

        Point tire: the tire actuator's ctrl is ``z + (ct/kt) z'``, so its force is ``kt (z - z_w) + ct (z' - z_w')``
        (wheel coordinate ``z_w``; before the clamp that keeps a tire from pulling).
        In contact mode the tire control is the damper force, set at each step, so it stays 0 here; every other
        control (active force, damping command) is 0 as well.
        """
        ctrl = np.zeros((z.shape[0], self.model.nu))
        if self.tire == "point":
            ctrl[:, self.tire_u] = z + self.rate_gain * rate
        return ctrl

    def road_controls(self, s: np.ndarray, rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Contact mode: the applied forces (nstep, nv) and mocap positions (nstep, nmocap * 3) that move each road
        surface so that distance ``s`` [m] (nstep, nc) is under its corner, rising at ``rate`` [m/s].

        The surface body starts at ``rate[0]``; the force ``ROAD_MASS (rate_k - rate_{k-1}) / dt`` gives it
        ``rate_k`` through step k, and the mocap's z, ``-dt sum_{i<k} rate_i``, cancels the height it gains, so the
        surface itself stays in place while the contact sees its velocity. A constant force balances the static
        contact load on it (tire load, tread weight and down-force), so only the dynamic tire force acts on the
        surface's velocity: ``dF dt / ROAD_MASS``, below 1e-9 m/s per step.
        """
        dt = self.model.opt.timestep
        force = np.zeros((s.shape[0], self.model.nv))
        force[:, self.road_z_v] = ROAD_MASS * np.diff(rate, axis=0, prepend=rate[:1]) / dt + self.road_reaction
        mocap = np.zeros((s.shape[0], self.model.nmocap, 3))
        corners = self.layout.corners
        mocap[:, self.road_mocap, 0] = np.array([c.x for c in corners]) - s
        mocap[:, self.road_mocap, 1] = [c.y for c in corners]
        mocap[:, self.road_mocap, 2] = -dt * np.concatenate([np.zeros((1, self.nc)), np.cumsum(rate[:-1], axis=0)])
        return force, mocap.reshape(s.shape[0], -1)

    def contact_start(self, road_height: np.ndarray, mocap: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Contact mode: the start state with each tread settled on its road (mocap positions of the first step)
        and riding it at the road's first ``rate`` [m/s]."""
        data = mujoco.MjData(self.model)
        mujoco.mj_setState(self.model, data, self.start_state(road_height), _STATE)
        data.mocap_pos[:] = mocap.reshape(-1, 3)
        self.settle_treads(data)
        data.qvel[self.tread_v] = rate
        data.qvel[self.road_z_v] = rate
        state = np.empty(mujoco.mj_stateSize(self.model, _STATE))
        mujoco.mj_getState(self.model, data, state, _STATE)
        return state

    def travel(self, q, tendon_value, road, *, rate=False) -> np.ndarray:
        """Suspension travel (or its rate) from equilibrium, positive in extension."""
        out = np.empty(self.nc)
        w = self.has_wheel
        out[w] = tendon_value[self.tendon[w]] - (0.0 if rate else self.length_eq[w])
        offset = 0.0 if rate else self.q_eq[self.wheel_q[~w]]
        out[~w] = q[self.wheel_v[~w] if rate else self.wheel_q[~w]] - offset - road[~w]
        return out

    def apply_command(self, data: mujoco.MjData, currents) -> None:
        """Set the semi-active dampers for command currents [A] per corner (each clipped to ``[0, i_max]``): an EH
        damper's ``gamma I`` [N s/m] is its ``damper_cmd`` control, an MR damper's yield force ``F_y(I)`` [N] the force
        range of its ``damper_mr`` actuator (a model parameter; :meth:`reset_command` restores it)."""
        currents = np.broadcast_to(np.asarray(currents, dtype=float), (self.nc,))
        if self._eh:
            data.ctrl[self.damper_u] = [eh.damping(currents[j]) for j, eh in self._eh]
        for u, (j, mr) in zip(self.mr_u, self._mr):
            fy = max(float(mr.yield_force(currents[j])), MIN_FORCE_RANGE)
            self.model.actuator_forcerange[u] = (-fy, fy)

    def reset_command(self) -> None:
        """Restore the MR dampers' zero-current force ranges."""
        self.model.actuator_forcerange[self.mr_u] = self.mr_range

    def tire_damper(self, qvel, road_rate) -> np.ndarray:
        """Contact mode: the tire damper force ``ct (z_road' - z_wheel')`` [N], the tire actuators' controls."""
        return self.tire_damping * (road_rate - qvel[self.wheel_v])

    def wheel_vel(self, qvel, road_rate) -> np.ndarray:
        return np.where(self.has_wheel, qvel[self.wheel_v], road_rate)


def _warn_stiff_laws(corners, timestep: float) -> None:
    """Warn when a friction or MR pre-yield slope is too stiff for ``timestep`` (see :data:`elements.STIFF_SLOPE`)."""
    for c in corners:
        for name, ratio in stiff_laws(c, timestep):
            limit = STIFF_SLOPE * timestep / ratio
            warnings.warn(f"corner {c.name or 'quarter car'!r}: {name} x timestep / mu = {ratio:.3g} > {STIFF_SLOPE}; "
                          f"MuJoCo integrates this pre-yield slope to first order (errors of several %): use "
                          f"timestep <= {limit:.3g} s or a softer slope", RuntimeWarning, stacklevel=4)


def _tracks(road: RoadInput) -> tuple:
    """The distinct tracks of a road (one when both sides share it), for the contact mode's hfields."""
    return road.tracks[:1] if road.tracks[0] is road.tracks[1] else road.tracks


class Simulator:
    """Simulate a vehicle driving over a road at a constant or time-varying speed.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The parameter object.
    road : callable, Profile or (left, right)
        Road height [m] over distance [m]: a vectorized callable ``z(x)`` (both tracks), a
        :class:`~vv_mujoco.roads.Profile` (one or two tracks), or a pair of them (left, right). Corners with
        ``y < 0`` run on the right track.
    speed : float or callable
        Forward speed [m/s], > 0, or a vectorized ``v(t)`` [s -> m/s] >= 0 (accelerating, braking); the distance
        travelled is its integral, and each corner meets the road the front corners saw once the car has moved on
        by their distance behind the front axle.
    timestep : float
        Physics timestep [s] (default :func:`~vv_mujoco.mjcf.default_timestep`: 0.25 ms, 0.1 ms with friction or
        an MR damper).
    tire : {"point", "contact"}
        ``"point"``: the tire force acts from the road height under the contact point (fast, batchable).
        ``"contact"``: MuJoCo collision of a tread with an hfield built from each track (see :mod:`vv_mujoco.mjcf`);
        the road must then be :class:`~vv_mujoco.roads.Profile` tracks on uniform grids. Both modes run open loop
        in ``mujoco.rollout`` (contact mode with damped tires steps in Python: its tire damper is fed the wheel
        velocity at every step).

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.05, 1.0, start=2.0), speed=10.0)
    >>> traj = sim.run(1.0)
    >>> traj.body_accel.shape
    (4000,)
    """

    def __init__(self, vehicle, road, speed: float, *, timestep: float | None = None, tire: str = "point"):
        self.speed = Speed(speed)
        self.road = RoadInput(road)
        self.tire = one_of("tire", tire, set(TIRE_MODES))
        self.plant = _Plant(vehicle, timestep, tire, _tracks(self.road) if tire == "contact" else None)
        self.vehicle = vehicle
        self.model = self.plant.model
        self.data = mujoco.MjData(self.model)

    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)

    def _nstep(self, duration) -> int:
        return max(1, int(round(positive("duration", duration, "s") / self.timestep)))

    def road_inputs(self, plant: "_Plant", road: RoadInput, nstep: int, offset: float = 0.5):
        """Road height and rate under each corner at the times ``(k + offset) dt``, each (nstep, nc)."""
        return road.at(plant.layout, self.speed, (np.arange(nstep) + offset) * self.timestep)

    def run(self, duration: float, controller=None, *, command=None) -> Trajectory:
        """Simulate ``duration`` seconds from static equilibrium.

        Parameters
        ----------
        duration : float
            Simulated time [s], > 0.
        controller : callable, optional
            ``controller(t, state) -> forces`` with ``state`` a :class:`VehicleState` and ``forces`` the active
            suspension forces [N] per corner (+ extends the suspension). None runs the passive vehicle open loop
            in one ``mujoco.rollout`` call.
        command : callable, optional
            ``command(t, state) -> currents`` [A] per corner for the corners' semi-active dampers, I clipped to
            ``[0, i_max]``: an EH damper (:class:`~vv_mujoco.elements.SemiActiveDamper`) adds ``gamma I`` damping,
            an MR damper (:class:`~vv_mujoco.elements.MRDamper`) has the yield force ``F_y(I)``. Corners without
            one ignore their entry. Without a command the MR dampers run at zero current (natively, in
            ``mujoco.rollout``); with one, the run steps in Python.

        Raises
        ------
        SimulationError
            If the simulation diverges.
        """
        nstep = self._nstep(duration)
        run = self._inputs(self.plant, self.road, nstep)
        damped = self.tire == "contact" and (self.plant.tire_damping > 0).any()
        if controller is None and (damped or command is not None):
            zero = np.zeros(self.plant.nc)
            controller = lambda t, state: zero  # noqa: E731 - tire dampers and commands need the stepping loop
        if controller is None:
            states, sensors = self._rollout([self.plant], [run], 1)
            states, sensors = states[0], sensors[0]
        else:
            states, sensors = self._closed_loop(run, controller, command)
        return self.trajectory_from(self.plant, self.road, states, sensors, nstep)

    def _inputs(self, plant: "_Plant", road: RoadInput, nstep: int) -> dict:
        """Open-loop inputs of a run: road heights and rates, controls, and the start state; in contact mode also
        the road surfaces' applied forces and mocap positions (:meth:`_Plant.road_controls`)."""
        z, rate = self.road_inputs(plant, road, nstep)
        run = {"z": z, "rate": rate, "ctrl": plant.tire_controls(z, rate)}
        if plant.tire == "contact":
            s = distances(plant.layout, self.speed, np.arange(nstep) * self.timestep)
            run["qfrc"], run["mocap"] = plant.road_controls(s, rate)
            start = self.road_inputs(plant, road, 1, offset=0.0)[0][0]
            run["start"] = plant.contact_start(start, run["mocap"][0], rate[0])
        else:
            run["start"] = plant.initial_state
        return run

    def _closed_loop(self, run, controller, command=None):
        """Python stepping loop: ``mj_step1``, the controller on the current state, ``mj_step2``."""
        plant, m, d = self.plant, self.plant.model, self.data
        z, rate, ctrl = run["z"], run["rate"], run["ctrl"]
        nstep = ctrl.shape[0]
        mujoco.mj_setState(m, d, run["start"], _STATE)
        state = VehicleState(plant, d)
        states = np.empty((nstep, plant.initial_state.size))
        sensors = np.empty((nstep, m.nsensordata))
        contact = plant.tire == "contact"
        try:
            for k in range(nstep):
                if contact:
                    d.qfrc_applied[:] = run["qfrc"][k]
                    d.mocap_pos[:] = run["mocap"][k].reshape(-1, 3)
                mujoco.mj_step1(m, d)
                state.road, state.road_rate = z[k], rate[k]
                d.ctrl[:] = ctrl[k]
                if contact:
                    d.ctrl[plant.tire_u] = plant.tire_damper(d.qvel, rate[k])
                d.ctrl[plant.active_u] = controller(d.time, state)
                if command is not None:
                    plant.apply_command(d, command(d.time, state))
                mujoco.mj_step2(m, d)
                mujoco.mj_getState(m, d, states[k], _STATE)
                sensors[k] = d.sensordata
                if not np.isfinite(states[k]).all():
                    raise SimulationError(f"simulation diverged at t = {d.time:.6g} s (non-finite state)")
        finally:
            plant.reset_command()
        self._check_warnings([d])
        return states, sensors

    def _rollout(self, plants, runs, nthread):
        """Open-loop runs in one ``mujoco.rollout`` call (contact mode feeds the road forces and mocap too)."""
        spec = mujoco.mjtState.mjSTATE_CTRL
        if plants[0].tire == "contact":
            spec |= mujoco.mjtState.mjSTATE_QFRC_APPLIED | mujoco.mjtState.mjSTATE_MOCAP_POS
            control = np.stack([np.hstack([r["ctrl"], r["qfrc"], r["mocap"]]) for r in runs])
        else:
            control = np.stack([r["ctrl"] for r in runs])
        datas = [mujoco.MjData(plants[0].model) for _ in range(nthread)]
        states, sensors = mujoco.rollout.rollout([p.model for p in plants], datas,
                                                 np.stack([r["start"] for r in runs]), control,
                                                 control_spec=int(spec))
        self._check_warnings(datas)
        return states, sensors

    @staticmethod
    def _check_warnings(datas):
        for d in datas:
            bad = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
            if bad:
                raise SimulationError(f"simulation diverged: MuJoCo reported {bad} bad accelerations "
                                      f"(last at t = {d.warning[mujoco.mjtWarning.mjWARN_BADQACC].lastinfo})")

    def trajectory_from(self, plant, road, states, sensors, nstep) -> Trajectory:
        """The :class:`Trajectory` of ``nstep`` rollout records of ``plant`` on ``road`` (states after each step,
        sensors of each step).

        Sensors of step k describe the state before it, so they are paired with that state.

        Raises:
            SimulationError: If the record diverged.
        """
        m = plant.model
        nq, nv = m.nq, m.nv
        z_now = self.road_inputs(plant, road, nstep, offset=0.0)[0]
        prior = np.vstack([plant.initial_state[None], states[:-1]])
        qpos, qvel = prior[:, 1:1 + nq], prior[:, 1 + nq:1 + nq + nv]
        vehicle = np.concatenate([1 + plant.vehicle_q, 1 + nq + plant.vehicle_v])
        runaway = ~np.isfinite(states).all(axis=1) | (np.abs(states[:, vehicle]).max(axis=1) > _DIVERGED)
        if runaway.any():
            raise SimulationError(f"simulation diverged at t = {np.argmax(runaway) * self.timestep:.6g} s")
        dq = qpos - plant.q_eq
        travel = np.empty((nstep, plant.nc))
        w = plant.has_wheel
        travel[:, w] = sensors[:, plant.s_length[w]] - plant.length_eq[w]
        travel[:, ~w] = dq[:, plant.wheel_q[~w]] - z_now[:, ~w]
        angacc = sensors[:, plant.s_angacc] if plant.s_angacc is not None else np.zeros((nstep, 3))
        angle = {d: dq[:, q] if q is not None else np.zeros(nstep) for d, q in plant.angle_q.items()}
        accel = {d: angacc[:, axis] if plant.angle_q[d] is not None else np.zeros(nstep)
                 for d, axis in (("pitch", 1), ("roll", 0))}
        tire = sensors[:, plant.s_tire]
        return Trajectory(
            t=np.arange(nstep) * self.timestep, corners=plant.corners,
            body_disp=dq[:, plant.heave_q], body_vel=qvel[:, plant.heave_v],
            body_accel=sensors[:, plant.s_accel][:, 2] - GRAVITY,
            pitch=angle["pitch"], pitch_accel=accel["pitch"], roll=angle["roll"], roll_accel=accel["roll"],
            wheel_disp=dq[:, plant.wheel_q], suspension_travel=travel, tire_force=tire,
            static_tire_force=plant.static_tire_force, in_contact=tire > 0.0,
            actuator_force=sensors[:, plant.s_active], road=z_now)

    def run_batch(self, duration: float, *, vehicles=None, roads=None, nthread: int | None = None) -> list:
        """Simulate many parameter sets and/or road realizations, open loop, in one ``mujoco.rollout`` call.

        Both tire modes batch (contact mode compiles one model per road, and needs undamped tires).

        Parameters
        ----------
        duration : float
            Simulated time [s].
        vehicles : sequence, optional
            Parameter objects of the same model type as this simulator's vehicle (default: that vehicle).
        roads : sequence, optional
            Roads as accepted by :class:`Simulator` (default: this simulator's road).
        nthread : int, optional
            Worker threads (default: the number of CPUs).

        Returns
        -------
        list of Trajectory
            One per batch element; a length-1 sequence is broadcast against the other.
        """
        vehicles = [self.vehicle] if vehicles is None else list(vehicles)
        roads = [self.road] if roads is None else [RoadInput(r) for r in roads]
        nbatch = max(len(vehicles), len(roads))
        for name, items in (("vehicles", vehicles), ("roads", roads)):
            if len(items) not in (1, nbatch):
                raise ParameterError(f"{name} must have 1 or {nbatch} items, got {len(items)}")
        for v in vehicles:
            if type(v) is not type(self.vehicle):
                raise ParameterError(f"vehicles must all be {type(self.vehicle).__name__}, got {type(v).__name__}")
        vehicles = vehicles * nbatch if len(vehicles) == 1 else vehicles
        roads = roads * nbatch if len(roads) == 1 else roads
        cache = {}
        plants = [self._plant_for(v, r, cache) for v, r in zip(vehicles, roads)]
        if self.tire == "contact" and any((p.tire_damping > 0).any() for p in plants):
            raise ParameterError("run_batch in tire='contact' needs undamped tires (ct = 0; not the 1/8 car): the "
                                 "contact tire's damper is fed the wheel velocity at every step, in Python")
        nstep = self._nstep(duration)
        runs = [self._inputs(p, r, nstep) for p, r in zip(plants, roads)]
        nthread = nthread or os.cpu_count() or 1
        states, sensors = self._rollout(plants, runs, min(nthread, nbatch))
        return [self.trajectory_from(p, r, s, y, nstep) for p, r, s, y in zip(plants, roads, states, sensors)]

    def _plant_for(self, vehicle, road: RoadInput, cache: dict) -> "_Plant":
        """The compiled plant of a batch element (contact mode: one model per road, with its hfields)."""
        contact = self.tire == "contact"
        if vehicle is self.vehicle and (not contact or road is self.road):
            return self.plant
        key = (id(vehicle), id(road) if contact else None)
        if key not in cache:
            cache[key] = _Plant(vehicle, self.timestep, self.tire, _tracks(road) if contact else None)
        return cache[key]

    # ------------------------------------------------------------------------------------------------ analysis
    def static_state(self) -> dict:
        """Static equilibrium found by MuJoCo: coordinates from the unloaded geometry [m, rad] and tire loads [N]."""
        plant = self.plant
        out = {d: float(plant.q_eq[self.model.joint(d).qposadr[0]]) for d in plant.layout.dofs}
        for c in plant.layout.corners:
            if c.has_wheel:
                out[element("wheel", c.name)] = float(plant.q_eq[self.model.joint(element("wheel", c.name)).qposadr[0]])
        for j, c in enumerate(plant.corners):
            out[element("tire", c)] = float(plant.static_tire_force[j])
        return out

    def transition_matrix(self, eps: float = 1e-6) -> np.ndarray:
        """MuJoCo's one-step map ``A`` (``mjd_transitionFD``, centred differences) about static equilibrium.

        States are ``[qpos deviations (as MuJoCo tangent), qvel]``; to first order in dt the lower-left block is
        ``-M^-1 K dt``. In contact mode the tire damper control ``-ct z_wheel'`` (road at rest) is closed around
        ``A`` as the stepping loop applies it: ``A + B F``.
        """
        plant, m, d = self.plant, self.model, mujoco.MjData(self.model)
        mujoco.mj_setState(m, d, plant.initial_state, _STATE)
        n = 2 * m.nv + m.na
        A, B = np.zeros((n, n)), np.zeros((n, m.nu))
        mujoco.mjd_transitionFD(m, d, eps, True, A, B, None, None)
        if plant.tire == "contact":
            F = np.zeros((m.nu, n))
            F[plant.tire_u, m.nv + plant.wheel_v] = -plant.tire_damping
            A = A + B @ F
        return A

    def eigenvalues(self, eps: float = 1e-6) -> np.ndarray:
        """Continuous-time eigenvalues [rad/s] of MuJoCo's own linearization about static equilibrium.

        ``lambda = log(eig(A)) / dt`` with ``A`` from :meth:`transition_matrix`, restricted to the vehicle's degrees
        of freedom (in contact mode the road bodies are inputs, not states; the treads add fast real poles).
        Ordered by magnitude, then imaginary part.
        """
        keep = np.concatenate([self.plant.vehicle_v, self.model.nv + self.plant.vehicle_v])
        A = self.transition_matrix(eps)[np.ix_(keep, keep)]
        lam = np.log(np.linalg.eigvals(A).astype(complex)) / self.timestep
        return lam[np.lexsort((lam.imag, np.abs(lam)))]
