"""The plant: the one owner of a compiled vehicle model, its index maps, its road input and its stepping.

A :class:`Plant` compiles the MJCF model of a parameter object once (:func:`vv_mujoco.mjcf.build_model`) and
builds the analytic twin once (:class:`~vv_mujoco.linear.LinearModel`, for the static loads). It knows, by name,
where every coordinate, actuator and sensor of each corner lives; it turns road heights and rates into the controls
that feed the tires (and, in contact mode, into the forces and mocap positions that move the road surfaces); it
finds the static equilibrium on MuJoCo's own dynamics; and it turns a recorded run into a
:class:`~vv_mujoco.trajectory.Trajectory`. :class:`Stepper` advances one or many plants chunk by chunk, each chunk
one call of the public :func:`mujoco.rollout` API. :class:`~vv_mujoco.Simulator` and the Gymnasium environments
stand on these two; nothing else in vv_mujoco touches a MuJoCo model.

MuJoCo data are not shared between runs: :meth:`Plant.make_data` gives each run its own, so runs on one plant from
several threads do not interfere (a commanded MR damper changes force ranges, a model parameter, so such a run
uses a copy of the model: :meth:`Plant.command_model`).
"""

from __future__ import annotations

import copy
import dataclasses
import warnings

import mujoco
import mujoco.rollout
import numpy as np

from ._checks import ParameterError, one_of
from .elements import STIFF_SLOPE, MRDamper, SemiActiveDamper, stiff_laws
from .linear import LinearModel
from .mjcf import MEASUREMENT_SENSORS, MIN_FORCE_RANGE, ROAD_MASS, TIRE_MODES, build_model
from .params import GRAVITY, element
from .trajectory import Trajectory

__all__ = ["Plant", "Stepper", "VehicleState", "SimulationError", "STATE", "DIVERGED", "RESOLVED_STEP", "COARSE_STEP",
           "FLIGHT_LIMIT"]

STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
"""The state a plant's records hold: time, qpos, qvel, act, warmstart, ... (``mj_stateSize`` values)."""

DIVERGED = 1e3
"""A displacement from static equilibrium [m, rad] or a velocity [m/s, rad/s] beyond this is a numerical blow-up."""

_SETTLE_STEP = 1e-3  # [m] largest Newton step of a tread settling onto its road
_RESIDUAL = 1e-10  # equilibrium residual acceleration, relative to gravity

RESOLVED_STEP = 0.02
"""Largest ``|lambda|_max dt`` a run accepts silently [-] (the step-size guard of :class:`Plant`): ``lambda`` the
eigenvalues of the twin's state matrix (undamped frequencies and real damped poles alike). The integration error of
these damped models is first order in ``dt``, up to about ``2 |lambda| dt`` of a peak, so a 2 % bar needs
``|lambda| dt <= 0.02``; a wheel's flight adds :data:`FLIGHT_LIMIT`.
``python scripts/step_size_survey.py`` gives the counts, for random 1/8 and quarter cars within
:mod:`vv_mujoco.bounds`, each against the same run at ``dt/8``; the README lists them. The presets sit at 0.005-0.017
at their default timestep."""

COARSE_STEP = 0.1
"""The environments' guard on ``|lambda|_max dt`` [-]: their task is defined at their physics step (1 ms), where the
presets sit at 0.04-0.07 and a bump response is a few % of its peak away from the converged one (the survey's
``--presets`` rows); above 0.1 the fastest mode is not resolved at all (every surveyed set off by more than 2 %, up to
divergence)."""

FLIGHT_LIMIT = 0.05
"""Largest ``sigma |lambda| dt T`` a run accepts silently after a wheel flew for ``T`` seconds [-], ``sigma`` the
fastest decay rate ``max |Re lambda|`` and ``|lambda|`` the fastest mode of the twin: the lift-off velocity carries
the damping's first-order error (``sigma dt``), and a flight of ``|lambda| T`` radians of the fastest mode turns it
into a late or early landing. The overdamped quarter car of ``tests/test_sim.py`` sits at 0.15 after its 0.3 s
flight at 0.25 ms, and lands more than 2 % of the peak tire force off the ``solve_ivp`` reference, also at ``dt/2``
(0.073); at ``dt/4`` it is silent and within 2 %. ``scripts/step_size_survey.py`` counts the runs both checks let
through (the README's table)."""


class SimulationError(RuntimeError):
    """The simulation diverged (a non-finite or runaway state, or MuJoCo reset it after a bad acceleration)."""


class Plant:
    """One compiled vehicle: model, named indices, static equilibrium, road input and records.

    Parameters
    ----------
    vehicle : OneEighthCar, QuarterCar, BicycleCar, HalfCar or FullCar
        The parameter object.
    timestep : float, optional
        Physics timestep [s] (default :func:`vv_mujoco.mjcf.default_timestep`).
    tire : {"point", "contact"}
        Tire mode (:mod:`vv_mujoco.mjcf`).
    tracks : sequence of Profile, optional
        Contact mode: the road tracks, one hfield each.
    measurements : bool
        Add the sensors a car carries (:data:`vv_mujoco.mjcf.MEASUREMENT_SENSORS`), for the environments.
    lag : float
        Actuator lag time constant [s] of the active force (0: none).
    force_limit, damping_range : optional
        Control ranges of the active force [N] and of each corner's total damping [N s/m]
        (:func:`vv_mujoco.mjcf.build_model`).
    resolved_step : float
        The step-size guard's limit on ``|lambda|_max dt`` [-]: a larger value warns (default
        :data:`RESOLVED_STEP`; the environments use :data:`COARSE_STEP`).

    Attributes
    ----------
    vehicle, twin, layout, tire, model
        The parameter object, its :class:`~vv_mujoco.linear.LinearModel`, its layout, the tire mode and the
        compiled ``mujoco.MjModel``.
    corners : tuple of str
        Corner names, in the column order of every per-corner array.
    coordinates : tuple of str
        The twin's coordinates (``LinearModel.coordinates`` order); ``coord_q``, ``coord_v`` their qpos and qvel
        addresses.
    heave_q, heave_v, wheel_q, wheel_v : int, int, (nc,) int, (nc,) int
        Addresses of the body heave and of each corner's wheel (the body for the 1/8 car, which has no wheel).
    tire_u, active_u, damper_u : (nc,) int
        Actuator ids per corner: the tire (road element), the active force, the damping command.
    tire_stiffness, tire_damping : (nc,) float
        Each corner's tire rate kt [N/m] and damping ct [N s/m].
    s_accel, s_angacc : slice or None
        Sensor slices of the CG's linear acceleration (3) and angular acceleration (3, cars that pitch or roll).
    s_tire, s_active, s_length : (nc,) int
        Sensor addresses per corner: tire force [N], active force [N], suspension length [m] (-1 without a wheel).
    measured : dict
        With ``measurements``: the sensor addresses per corner of each signal of ``MEASUREMENT_SENSORS`` (the
        vertical component of the vector sensors).
    fastest, decay : float
        The twin's fastest mode ``|lambda|_max`` and fastest decay rate ``max |Re lambda|`` [1/s] (the step-size
        guard's measures).
    notes : tuple of str
        Why this timestep may miss the validation bars (an unresolved fastest mode, a stiff friction or MR slope),
        each also warned (RuntimeWarning) when the plant is built; empty when nothing.
    q_eq : (nq,) float
        Static equilibrium over a level road at height 0, found by Newton's method on MuJoCo's dynamics.
    static_tire_force, length_eq : (nc,) float
        Static tire loads [N] and suspension lengths [m] at equilibrium.
    initial_state : (nstate,) float
        The full physics state at equilibrium (:data:`STATE`).
    """

    def __init__(self, vehicle, *, timestep: float | None = None, tire: str = "point", tracks=None,
                 measurements: bool = False, lag: float = 0.0, force_limit: float | None = None,
                 damping_range=None, resolved_step: float = RESOLVED_STEP):
        self.vehicle = vehicle
        self.twin = LinearModel(vehicle)
        self.layout = self.twin.layout
        self.tire = one_of("tire", tire, set(TIRE_MODES))
        self.model = build_model(vehicle, timestep=timestep, tire=tire, tracks=tracks, measurements=measurements,
                                 lag=lag, force_limit=force_limit, damping_range=damping_range, twin=self.twin)
        eigenvalues = self.twin.eigenvalues()
        self.fastest = float(np.abs(eigenvalues).max())
        self.decay = float(np.abs(eigenvalues.real).max())
        self.notes = _timestep_notes(self.layout.corners, self.fastest, self.timestep, resolved_step)
        for note in self.notes:
            warnings.warn(note, RuntimeWarning, stacklevel=3)
        self._index()
        self.q_eq = self._equilibrium()
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.q_eq
        mujoco.mj_forward(self.model, data)
        self.length_eq = np.where(self.has_wheel, data.sensordata[self.s_length], 0.0)
        self.static_tire_force = data.sensordata[self.s_tire].copy()
        if self.tire == "contact":
            tread = [self.model.body(element("tread", c)).id for c in self.corners]
            self.road_reaction = self.static_tire_force + self.model.body_mass[tread] * GRAVITY + self.tread_load
        self.initial_state = np.empty(mujoco.mj_stateSize(self.model, STATE))
        mujoco.mj_getState(self.model, data, self.initial_state, STATE)

    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)

    @property
    def nc(self) -> int:
        """Number of corners."""
        return len(self.corners)

    def _index(self) -> None:
        m, layout = self.model, self.layout
        corners = layout.corners
        self.corners = layout.corner_names
        self.coordinates = layout.coordinates
        q = lambda name: int(m.joint(name).qposadr[0])  # noqa: E731
        v = lambda name: int(m.joint(name).dofadr[0])  # noqa: E731
        self.heave_q, self.heave_v = q("heave"), v("heave")
        self.angle_q = {d: (q(d) if d in layout.dofs else None) for d in ("pitch", "roll")}
        self.has_wheel = np.array([c.has_wheel for c in corners])
        wheels = [element("wheel", c.name) if c.has_wheel else "heave" for c in corners]
        self.wheel_q, self.wheel_v = np.array([q(w) for w in wheels]), np.array([v(w) for w in wheels])
        self.coord_q = np.array([q(name) for name in self.coordinates])
        self.coord_v = np.array([v(name) for name in self.coordinates])
        self.tendon = np.array([m.tendon(element("susp", c.name)).id if c.has_wheel else -1 for c in corners])
        actuator = lambda base: np.array([m.actuator(element(base, c)).id for c in self.corners])  # noqa: E731
        self.tire_u, self.active_u = actuator("tire"), actuator("active")
        self.damper_u = np.array([m.actuator(element("damper_cmd", c.name)).id if c.has_wheel else -1
                                  for c in corners])
        self.eh = [(j, c.semi_active) for j, c in enumerate(corners) if isinstance(c.semi_active, SemiActiveDamper)]
        self.mr = [(j, c.semi_active, m.actuator(element("damper_mr", c.name)).id)
                   for j, c in enumerate(corners) if isinstance(c.semi_active, MRDamper)]
        self.tire_damping = np.array([c.ct for c in corners])
        self.tire_stiffness = np.array([c.kt for c in corners])
        self.rate_gain = self.tire_damping / self.tire_stiffness  # ctrl = z_road + (ct/kt) z_road'
        self.s_accel = self.sensor_slice("body_accel")
        self.s_angacc = self.sensor_slice("body_angacc") if len(layout.dofs) > 1 else None
        self.s_tire = np.array([self.sensor(element("tire_force", c)) for c in self.corners])
        self.s_active = np.array([self.sensor(element("active_force", c)) for c in self.corners])
        self.s_length = np.array([self.sensor(element("susp_length", c.name)) if c.has_wheel else -1
                                  for c in corners])
        self.measured = {}
        if any(m.sensor(i).name.startswith("measured_") for i in range(m.nsensor)):
            axis = lambda signal: 0 if signal == "travel_rate" else 2  # noqa: E731 - z of the vector sensors
            self.measured = {signal: np.array([self.sensor(element(f"measured_{signal}", c)) + axis(signal)
                                               for c in self.corners]) for signal in MEASUREMENT_SENSORS}
        contact = self.corners if self.tire == "contact" else ()
        self.tread_q = np.array([q(element("tread", c)) for c in contact], int)
        self.tread_v = np.array([v(element("tread", c)) for c in contact], int)
        self.road_z_v = np.array([v(element("road_z", c)) for c in contact], int)
        self.road_mocap = np.array([m.body(element("road", c)).mocapid[0] for c in contact], int)
        self.tread_load = np.array([-m.actuator_biasprm[m.actuator(element("tread_load", c)).id, 0]
                                    for c in contact])
        road_q = {q(element("road_z", c)) for c in contact}
        # the dofs the road does not drive (the car's, and the treads'); the models have no free or ball joints
        self.vehicle_v = np.array([i for i in range(m.nv) if i not in set(self.road_z_v)])
        self.vehicle_q = np.array([i for i in range(m.nq) if i not in road_q])

    def sensor(self, name: str) -> int:
        """The sensordata address of the sensor ``name`` (its first component)."""
        return int(self.model.sensor(name).adr[0])

    def sensor_slice(self, name: str) -> slice:
        """The sensordata slice of every component of the sensor ``name``."""
        sensor = self.model.sensor(name)
        return slice(int(sensor.adr[0]), int(sensor.adr[0] + sensor.dim[0]))

    # ------------------------------------------------------------------------------------------------- statics
    def _equilibrium(self, max_iter: int = 50) -> np.ndarray:
        """Solve ``qacc(q, q' = 0) = 0`` for the car's coordinates by Newton's method on MuJoCo's own dynamics.

        Roads, and in contact mode the treads, stay at height 0: the tire law between wheel and tread is then the
        point tire's, and contacts act on the treads only. The Jacobian is a backward difference, so at the
        unloaded start the tires are probed in compression. Converged when the residual acceleration is below
        1e-10 g, or when a Newton step no longer changes any coordinate beyond rounding.
        """
        m, data = self.model, mujoco.MjData(self.model)
        free = np.setdiff1d(self.vehicle_q, self.tread_q)  # slide and hinge joints: qpos and qvel addresses agree
        q = np.zeros(m.nq)

        def residual(qpos):
            data.qpos[:] = qpos
            mujoco.mj_forward(m, data)
            return data.qacc[free].copy()

        h = 1e-7
        for _ in range(max_iter):
            r = residual(q)
            if np.abs(r).max() < _RESIDUAL * GRAVITY:
                return q
            J = np.column_stack([(r - residual(q - h * e)) / h for e in np.eye(m.nq)[free]])
            step = np.linalg.solve(J, r)
            q[free] -= step
            if np.abs(step).max() <= 1e-15 * max(1.0, np.abs(q).max()):
                return q
        raise SimulationError(f"no static equilibrium found: residual acceleration {np.abs(r).max():.3g} m/s^2 "
                              f"after {max_iter} Newton steps")

    def sensors_at(self, state: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        """The sensor values (nsensordata,) in ``state`` (a :data:`STATE` vector) under the controls ``ctrl`` (nu,)."""
        data = self.make_data()
        mujoco.mj_setState(self.model, data, state, STATE)
        data.ctrl[:] = ctrl
        mujoco.mj_forward(self.model, data)
        return data.sensordata.copy()

    def set_state(self, data: mujoco.MjData, state: np.ndarray) -> None:
        """Put ``data`` in ``state`` (a :data:`STATE` vector) with its positions and velocities propagated (tendon
        lengths and rates, site positions), as a controller reads them."""
        mujoco.mj_setState(self.model, data, state, STATE)
        mujoco.mj_fwdPosition(self.model, data)
        mujoco.mj_fwdVelocity(self.model, data)

    def make_data(self, model: mujoco.MjModel | None = None) -> mujoco.MjData:
        """A fresh ``MjData`` at static equilibrium, for one run."""
        data = mujoco.MjData(model or self.model)
        mujoco.mj_setState(model or self.model, data, self.initial_state, STATE)
        return data

    def command_model(self) -> mujoco.MjModel:
        """The model a run with semi-active commands steps: a private copy when an MR damper's force range (a model
        parameter) is set at every step, else the plant's own."""
        return copy.deepcopy(self.model) if self.mr else self.model

    def apply_command(self, model: mujoco.MjModel, data: mujoco.MjData, currents) -> None:
        """Set the semi-active dampers for command currents [A] per corner (each clipped to ``[0, i_max]``): an EH
        damper's ``gamma I`` [N s/m] is its ``damper_cmd`` control, an MR damper's yield force ``F_y(I)`` [N] the
        force range of its ``damper_mr`` actuator in ``model`` (a :meth:`command_model`)."""
        currents = np.broadcast_to(np.asarray(currents, dtype=float), (self.nc,))
        if not np.isfinite(currents).all():
            raise ParameterError(f"command currents must be finite [A], got {currents}")
        for j, eh in self.eh:
            data.ctrl[self.damper_u[j]] = eh.damping(currents[j])
        for j, mr, u in self.mr:
            fy = max(float(mr.yield_force(currents[j])), MIN_FORCE_RANGE)
            model.actuator_forcerange[u] = (-fy, fy)

    # --------------------------------------------------------------------------------------------- road input
    def tire_controls(self, z: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Open-loop controls (nstep, nu) for road heights ``z`` [m] and rates ``rate`` [m/s] (nstep, nc).

        Point tire: the tire actuator's ctrl is ``z + (ct/kt) z'``, so its force is ``kt (z - z_w) + ct (z' - z_w')``
        (wheel coordinate ``z_w``; before the clamp that keeps a tire from pulling). In contact mode the tire
        control is the damper force, set at each step, so it stays 0 here; every other control (active force,
        damping command) is 0 as well.
        """
        ctrl = np.zeros((z.shape[0], self.model.nu))
        if self.tire == "point":
            ctrl[:, self.tire_u] = z + self.rate_gain * rate
        return ctrl

    def tire_damper(self, qvel, road_rate) -> np.ndarray:
        """Contact mode: the tire damper force ``ct (z_road' - z_wheel')`` [N], the tire actuators' controls."""
        return self.tire_damping * (road_rate - qvel[self.wheel_v])

    def road_controls(self, s: np.ndarray, rate: np.ndarray, *, rate_before=None,
                      sunk=None) -> tuple[np.ndarray, np.ndarray]:
        """Contact mode: the applied forces (nstep, nv) and mocap positions (nstep, nmocap * 3) that move each road
        surface so that distance ``s`` [m] (nstep, nc) is under its corner, rising at ``rate`` [m/s].

        The surface body starts at ``rate[0]``; the force ``ROAD_MASS (rate_k - rate_{k-1}) / dt`` gives it
        ``rate_k`` through step k, and the mocap's z, ``-dt sum_{i<k} rate_i``, cancels the height it gains, so the
        surface itself stays in place while the contact sees its velocity. A constant force balances the static
        contact load on it (tire load, tread weight and down-force), so only the dynamic tire force acts on the
        surface's velocity: ``dF dt / ROAD_MASS``, below 1e-9 m/s per step. A later part of a run continues an
        earlier one with ``rate_before``, the rate of the step before ``s[0]`` (default ``rate[0]``), and ``sunk``
        [m], the mocap z before it, ``-dt sum rate_i`` over the earlier steps (default 0).
        """
        dt = self.timestep
        before = rate[:1] if rate_before is None else np.reshape(rate_before, (1, self.nc))
        force = np.zeros((s.shape[0], self.model.nv))
        force[:, self.road_z_v] = ROAD_MASS * np.diff(rate, axis=0, prepend=before) / dt + self.road_reaction
        mocap = np.zeros((s.shape[0], self.model.nmocap, 3))
        mocap[:, self.road_mocap, 0] = np.array([c.x for c in self.layout.corners]) - s
        mocap[:, self.road_mocap, 1] = [c.y for c in self.layout.corners]
        offset = np.zeros((1, self.nc)) if sunk is None else np.reshape(sunk, (1, self.nc))
        mocap[:, self.road_mocap, 2] = offset - dt * np.concatenate([np.zeros((1, self.nc)),
                                                                     np.cumsum(rate[:-1], axis=0)])
        return force, mocap.reshape(s.shape[0], -1)

    def contact_start(self, road_height: np.ndarray, mocap: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Contact mode: the start state with each tread settled on its road (mocap positions of the first step)
        and riding it at the road's first ``rate`` [m/s]; the car starts at its equilibrium over a level road at
        height 0, in both tire modes."""
        data = self.make_data()
        data.qpos[self.tread_q] = road_height
        data.mocap_pos[:] = mocap.reshape(-1, 3)
        self._settle_treads(data)
        data.qvel[self.tread_v] = rate
        data.qvel[self.road_z_v] = rate
        state = np.empty(self.initial_state.size)
        mujoco.mj_getState(self.model, data, state, STATE)
        return state

    def _settle_treads(self, data: mujoco.MjData, tol: float = 1e-8, max_iter: int = 50) -> None:
        """Move each tread to its contact equilibrium (the small penetration that carries its load): Newton's method
        on the treads' accelerations with the road at rest, everything else held; the treads are independent, so
        the Jacobian is diagonal. Without it the first step would kick the treads."""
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

    # ------------------------------------------------------------------------------------------------- records
    def trajectory(self, start: np.ndarray, states: np.ndarray, sensors: np.ndarray, road: np.ndarray) -> Trajectory:
        """The :class:`Trajectory` of a record: ``start`` the state before its first step, ``states`` (n, nstate)
        after each step, ``sensors`` (n, nsensordata) of each step, ``road`` (n, nc) the road height under each
        corner at the start of each step [m]. Sensors of step k describe the state before it, so they are paired
        with that state.

        Raises
        ------
        SimulationError
            If the record diverged (non-finite, or beyond :data:`DIVERGED` from equilibrium), at the simulated time
            of the first bad step.
        """
        n, m = states.shape[0], self.model
        self.check_record(start, states)
        prior = np.vstack([start[None], states[:-1]])
        qpos, qvel = prior[:, 1:1 + m.nq], prior[:, 1 + m.nq:1 + m.nq + m.nv]
        dq = qpos - self.q_eq
        travel = np.empty((n, self.nc))
        w = self.has_wheel
        travel[:, w] = sensors[:, self.s_length[w]] - self.length_eq[w]
        travel[:, ~w] = dq[:, self.wheel_q[~w]] - road[:, ~w]
        angacc = sensors[:, self.s_angacc] if self.s_angacc is not None else np.zeros((n, 3))
        angle = {d: dq[:, i] if i is not None else np.zeros(n) for d, i in self.angle_q.items()}
        accel = {d: angacc[:, axis] if self.angle_q[d] is not None else np.zeros(n)
                 for d, axis in (("pitch", 1), ("roll", 0))}
        tire = sensors[:, self.s_tire]
        return Trajectory(
            t=start[0] + np.arange(n) * self.timestep, corners=self.corners, body_disp=dq[:, self.heave_q],
            body_vel=qvel[:, self.heave_v],
            body_accel=sensors[:, self.s_accel][:, 2] - GRAVITY, pitch=angle["pitch"], pitch_accel=accel["pitch"],
            roll=angle["roll"], roll_accel=accel["roll"], wheel_disp=dq[:, self.wheel_q], suspension_travel=travel,
            tire_force=tire, static_tire_force=self.static_tire_force, in_contact=tire > 0.0,
            actuator_force=sensors[:, self.s_active], road=road)

    def check_record(self, start: np.ndarray, states: np.ndarray) -> None:
        """Raise :class:`SimulationError` at the first state that is not finite, lies beyond :data:`DIVERGED` from
        equilibrium, or was reset by MuJoCo after a bad acceleration (its time jumps back)."""
        m = self.model
        pos, vel = 1 + self.vehicle_q, 1 + m.nq + self.vehicle_v
        drift = np.abs(states[:, pos] - self.q_eq[self.vehicle_q]).max(axis=1, initial=0.0)
        speed = np.abs(states[:, vel]).max(axis=1, initial=0.0)
        bad = ~np.isfinite(states).all(axis=1) | ~(np.maximum(drift, speed) <= DIVERGED)
        time = np.concatenate([[start[0]], states[:, 0]])
        reset = np.diff(time) <= 0.0
        if bad.any() or reset.any():
            k = int(np.argmax(bad | reset))
            reason = "MuJoCo reset a bad acceleration" if reset[k] else "the state left the physical range"
            raise SimulationError(f"simulation diverged at t = {time[k]:.6g} s: {reason} (a displacement or velocity "
                                  f"beyond {DIVERGED:g} from equilibrium, or not finite)")

    def flight_note(self, in_contact: np.ndarray, airborne=None) -> tuple[np.ndarray, str]:
        """Whether a wheel flew too long for the timestep: ``sigma |lambda|_max dt T > FLIGHT_LIMIT``
        (:data:`FLIGHT_LIMIT`), ``T`` [s] a flight of the record ``in_contact`` (nt, nc).

        ``airborne`` (nc,) is each wheel's flight so far [steps] when the record continues an earlier one (a chunk
        of :meth:`vv_mujoco.Simulator.stream`). Returns ``(airborne at the record's end, note)``: the note says how
        far the landing may be off and what timestep to compare with, or is empty when the flights are short.
        """
        flying = np.zeros(self.nc, dtype=int) if airborne is None else np.array(airborne, dtype=int)
        longest = flying.copy()
        n = in_contact.shape[0]
        for j in range(self.nc):
            edges = np.flatnonzero(np.diff(np.concatenate([[0], (~in_contact[:, j]).astype(np.int8), [0]])))
            starts, ends = edges[::2], edges[1::2]
            lengths = ends - starts  # the airborne stretches [steps]
            if lengths.size and starts[0] == 0:
                lengths[0] += flying[j]
            longest[j] = max(longest[j], lengths.max(initial=0))
            flying[j] = lengths[-1] if lengths.size and ends[-1] == n else 0
        flight = float(longest.max(initial=0)) * self.timestep
        measure = self.decay * self.fastest * self.timestep * flight
        return flying, "" if measure <= FLIGHT_LIMIT else (
            f"a wheel flew {flight:.3g} s: sigma |lambda| dt T = {measure:.3g} > {FLIGHT_LIMIT:g} (vv_mujoco.plant."
            f"FLIGHT_LIMIT; sigma = {self.decay:.4g} 1/s, |lambda| = {self.fastest:.4g} 1/s, dt = {self.timestep:.3g}"
            f" s); the landing may be off by more than the validation bars: compare with a run at timestep = "
            f"{self.timestep / 4:.3g} s")

    def check_flights(self, trajectory, airborne=None):
        """:meth:`flight_note` of ``trajectory``'s contact record, warned (RuntimeWarning); returns ``(trajectory
        with the plant's :attr:`notes` and this note in its ``notes``, airborne at its end)``."""
        flying, note = self.flight_note(trajectory.in_contact, airborne)
        if note:
            warnings.warn(note, RuntimeWarning, stacklevel=3)
        notes = (*self.notes, *((note,) if note else ()))
        return (dataclasses.replace(trajectory, notes=notes) if notes else trajectory), flying


def _timestep_notes(corners, fastest: float, timestep: float, limit: float) -> tuple[str, ...]:
    """Why ``timestep`` may miss the validation bars: each friction or MR pre-yield slope too stiff for it (see
    :data:`elements.STIFF_SLOPE`), and the twin's fastest mode ``fastest`` [1/s] unresolved (``|lambda|_max dt >
    limit``)."""
    notes = [f"corner {c.name or 'quarter car'!r}: {name} x timestep / mu = {ratio:.3g} > {STIFF_SLOPE}; MuJoCo "
             f"integrates this pre-yield slope to first order (errors of several %): use timestep <= "
             f"{STIFF_SLOPE * timestep / ratio:.3g} s or a softer slope"
             for c in corners for name, ratio in stiff_laws(c, timestep)]
    if fastest * timestep > limit:
        notes.append(f"timestep = {timestep:.3g} s does not resolve the vehicle's fastest mode: |lambda| = "
                     f"{fastest:.4g} 1/s (the twin's eigenvalues), |lambda| dt = {fastest * timestep:.3g} > {limit:g};"
                     f" results may be off by more than the validation bars: use timestep <= "
                     f"{0.99 * limit / fastest:.3g} s (1 % below the limit, so the rounded value is within it)")
    return tuple(notes)


class Stepper:
    """Advance a batch of plants of one kind, chunk by chunk, each chunk one :func:`mujoco.rollout` call.

    Parameters
    ----------
    plants : sequence of Plant
        One plant per batch element (the same one repeated, or plants of one vehicle type and tire mode).
    nthread : int
        Worker threads of the rollout (0: the calling thread).

    The control vector of each physics step is the plant's controls, followed in contact mode by the applied forces
    (nv) and the mocap positions (nmocap x 3): :attr:`control_size` values, in :attr:`control_spec` order.
    """

    def __init__(self, plants, *, nthread: int = 0):
        self.plants = list(plants)
        self.nthread = int(nthread)
        self.models = [p.model for p in self.plants]
        model = self.models[0]
        self.datas = [mujoco.MjData(model) for _ in range(max(1, nthread))]
        self.control_spec = mujoco.mjtState.mjSTATE_CTRL.value
        if self.plants[0].tire == "contact":
            self.control_spec |= int(mujoco.mjtState.mjSTATE_QFRC_APPLIED) | int(mujoco.mjtState.mjSTATE_MOCAP_POS)
        self.control_size = mujoco.mj_stateSize(model, self.control_spec)
        self.state_size = self.plants[0].initial_state.size
        self._rollout = mujoco.rollout.Rollout(nthread=nthread)
        self._warnings = [d.warning[mujoco.mjtWarning.mjWARN_BADQACC] for d in self.datas]

    def advance(self, start: np.ndarray, control: np.ndarray, states: np.ndarray, sensors: np.ndarray,
                cars=None) -> None:
        """Step the batch elements ``cars`` (default all) from ``start`` (n, nstate) under ``control``
        (n, nstep, control_size), writing ``states`` (n, nstep, nstate) after each step and ``sensors``
        (n, nstep, nsensordata) of each step, n the number of elements stepped. Arrays must be C-contiguous float64
        of these shapes (not checked: this is the hot path)."""
        models = self.models if cars is None else [self.models[i] for i in cars]
        self._rollout.rollout(models, self.datas, start, control, control_spec=self.control_spec,
                              skip_checks=True, nstep=control.shape[1], state=states, sensordata=sensors)

    def bad_accelerations(self) -> int:
        """How many bad accelerations MuJoCo has reset (and warned about) in this stepper's data so far."""
        return sum(w.number for w in self._warnings)

    def close(self) -> None:
        """Stop the rollout's worker threads."""
        self._rollout.close()

    def __getstate__(self):
        state = self.__dict__.copy()
        for key in ("_rollout", "_warnings", "datas"):
            state.pop(key)
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.datas = [mujoco.MjData(self.models[0]) for _ in range(max(1, self.nthread))]
        self._rollout = mujoco.rollout.Rollout(nthread=self.nthread)
        self._warnings = [d.warning[mujoco.mjtWarning.mjWARN_BADQACC] for d in self.datas]


class VehicleState:
    """What a controller sees at time t: a read-only view of a run's state (SI units, from equilibrium).

    Attributes are numpy arrays over the corners unless noted: ``body_disp``, ``body_vel`` (floats, CG heave),
    ``travel`` and ``travel_rate`` (suspension, + extension), ``wheel_vel``, ``body_corner_vel``
    (``wheel_vel + travel_rate``), ``road`` and ``road_rate``; ``q`` and ``qdot``, the coordinates of the analytic
    twin in ``LinearModel.coordinates`` order (heave [m], pitch and roll [rad], wheel heights [m]) from equilibrium.
    """

    def __init__(self, plant: Plant, data: mujoco.MjData):
        self._plant, self._data = plant, data
        self.road = np.zeros(plant.nc)
        self.road_rate = np.zeros(plant.nc)

    @property
    def data(self) -> mujoco.MjData:
        """The MuJoCo data viewed (the run's own)."""
        return self._data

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
        return self._travel(self._data.qpos, self._data.ten_length, self.road, rate=False)

    @property
    def travel_rate(self) -> np.ndarray:
        return self._travel(self._data.qvel, self._data.ten_velocity, self.road_rate, rate=True)

    @property
    def wheel_vel(self) -> np.ndarray:
        p = self._plant
        return np.where(p.has_wheel, self._data.qvel[p.wheel_v], self.road_rate)

    @property
    def body_corner_vel(self) -> np.ndarray:
        return self.wheel_vel + self.travel_rate

    def _travel(self, q, tendon_value, road, *, rate: bool) -> np.ndarray:
        """Suspension travel (or its rate) from equilibrium, positive in extension; the 1/8 car's is its body
        above the road."""
        p = self._plant
        out = np.empty(p.nc)
        w = p.has_wheel
        out[w] = tendon_value[p.tendon[w]] - (0.0 if rate else p.length_eq[w])
        offset = 0.0 if rate else p.q_eq[p.wheel_q[~w]]
        out[~w] = q[p.wheel_v[~w] if rate else p.wheel_q[~w]] - offset - road[~w]
        return out
