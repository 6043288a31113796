"""Simulation of the MJCF models over a road: single runs with an optional controller, and batched rollouts.

The vehicle does not translate in MuJoCo; the road moves under it (corner distances and tracks: see
:mod:`vv_mujoco.roads.input`). The road element of each corner is fed the road height and rate at the middle of each
step, ``t + dt/2``, which removes the half-step lag of a zero-order hold (measured in ``docs/road_feed.md``). The
model, its indices, the road input and the stepping belong to :class:`vv_mujoco.plant.Plant`; this module drives it.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np

from ._checks import ParameterError, one_of, positive
from .mjcf import TIRE_MODES
from .params import element
from .plant import STATE, Plant, SimulationError, Stepper, VehicleState
from .roads.input import RoadInput, Speed, distances
from .trajectory import Trajectory

__all__ = ["Simulator", "Trajectory", "SimulationError", "VehicleState"]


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
        Physics timestep [s] (default :func:`~vv_mujoco.mjcf.default_timestep`: 0.25 ms; 0.1 ms with friction or
        an MR damper; 0.125 ms with a heavily damped tire).
    tire : {"point", "contact"}
        ``"point"``: the tire force acts from the road height under the contact point (fast, batchable).
        ``"contact"``: MuJoCo collision of a tread with an hfield built from each track (see :mod:`vv_mujoco.mjcf`);
        the road must then be :class:`~vv_mujoco.roads.Profile` tracks on uniform grids. Both modes run open loop
        in ``mujoco.rollout`` (contact mode with damped tires steps in Python: its tire damper is fed the wheel
        velocity at every step).

    Every run uses MuJoCo data of its own, so one Simulator can run from several threads at once.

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
        self.plant = Plant(vehicle, timestep=timestep, tire=tire, tracks=_tracks(self.road) if tire == "contact"
                           else None)
        self.vehicle = vehicle
        self.model = self.plant.model

    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return self.plant.timestep

    def _nstep(self, duration) -> int:
        return max(1, int(round(positive("duration", duration, "s") / self.timestep)))

    def road_inputs(self, road: RoadInput, nstep: int, offset: float = 0.5, layout=None, first: int = 0):
        """Road height and rate under each corner at the times ``(k + offset) dt``, ``k = first .. first + nstep -
        1``, each (nstep, nc)."""
        k = first + np.arange(nstep)
        return road.at(layout or self.plant.layout, self.speed, (k + offset) * self.timestep)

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
        ParameterError
            If a controller returns a non-finite force or a command a non-finite current.
        """
        return self._segment(self._nstep(duration), 0, None, controller, command)[0]

    def stream(self, duration: float, controller=None, *, command=None, chunk: float = 10.0):
        """Simulate ``duration`` seconds from static equilibrium in chunks, in memory bounded by the chunk.

        The same run as :meth:`run`, cut into consecutive records of ``chunk`` seconds (the last one shorter):
        each chunk starts from the full physics state the previous one ended in, so the chunks joined are the
        record :meth:`run` returns (bit for bit with the point tire; in contact mode to about 1e-12 relative, the
        road surfaces' running heights being summed per chunk and MuJoCo's contact warm start not carried).
        Memory holds one chunk's road inputs and record whatever the duration;
        :class:`vv_mujoco.metrics.RideMetricsStream` measures the chunks as they come.

        Parameters
        ----------
        duration : float
            Simulated time [s], > 0.
        controller, command : callable, optional
            As in :meth:`run`.
        chunk : float
            Simulated time per record [s], > 0 (at least one step).

        Returns
        -------
        iterator of Trajectory
            One record per chunk, each ``t`` continuing the previous one's; the chunks are simulated as the
            iterator is advanced (``duration`` and ``chunk`` are checked at the call).

        Raises
        ------
        SimulationError
            If the simulation diverges (raised in the chunk where it does).
        """
        nstep = self._nstep(duration)
        per_chunk = self._nstep(positive("chunk", chunk, "s"))  # both checked here, not at the first chunk
        return self._chunks(nstep, per_chunk, controller, command)

    def _chunks(self, nstep: int, per_chunk: int, controller, command):
        carry = None
        for first in range(0, nstep, per_chunk):
            traj, carry = self._segment(min(per_chunk, nstep - first), first, carry, controller, command)
            yield traj

    def _segment(self, nstep: int, first: int, carry, controller, command):
        """Steps ``first .. first + nstep - 1`` of the run, continuing ``carry`` (None: from the run's start): the
        Trajectory, and the carry the next part continues from."""
        run = self._inputs(self.plant, self.road, nstep, first, carry)
        damped = self.tire == "contact" and (self.plant.tire_damping > 0).any()
        if controller is None and not damped and command is None:
            states, sensors = self._rollout([self.plant], [run], 0)
            states, sensors = states[0], sensors[0]
        else:
            states, sensors = self._closed_loop(run, controller, command)
        traj, airborne = self.plant.check_flights(self.plant.trajectory(run["start"], states, sensors, run["z_now"]),
                                                  None if carry is None else carry["airborne"])
        carry = {"start": states[-1].copy(), "rate": run["rate"][-1].copy(), "airborne": airborne}
        if "sunk" in run:
            carry["sunk"] = run["sunk"] - self.timestep * run["rate"].sum(axis=0)
        return traj, carry

    def _inputs(self, plant: Plant, road: RoadInput, nstep: int, first: int = 0, carry=None) -> dict:
        """Open-loop inputs of steps ``first .. first + nstep - 1``: road heights and rates (mid-step, and at the
        start of each step), the control vectors of :class:`Stepper` and the start state: the run's (the
        equilibrium, in contact mode with the treads settled on the road), or that of ``carry``, the earlier part
        of the run this one continues (its last state and road rate, and in contact mode the mocap z reached)."""
        z, rate = self.road_inputs(road, nstep, layout=plant.layout, first=first)
        z_now = self.road_inputs(road, nstep, offset=0.0, layout=plant.layout, first=first)[0]
        run = {"z": z, "rate": rate, "z_now": z_now, "control": plant.tire_controls(z, rate)}
        if plant.tire == "contact":
            s = distances(plant.layout, self.speed, (first + np.arange(nstep)) * self.timestep)
            run["sunk"] = np.zeros(plant.nc) if carry is None else carry["sunk"]
            qfrc, mocap = plant.road_controls(s, rate, rate_before=None if carry is None else carry["rate"],
                                              sunk=run["sunk"])
            run["control"] = np.hstack([run["control"], qfrc, mocap])
            run["start"] = plant.contact_start(z_now[0], mocap[0], rate[0]) if carry is None else carry["start"]
        else:
            run["start"] = plant.initial_state if carry is None else carry["start"]
        return run

    def _closed_loop(self, run, controller, command=None):
        """Python stepping loop on data of its own: ``mj_step1``, the controller on the current state, ``mj_step2``.

        Every control is checked finite before MuJoCo sees it (MuJoCo would zero them all, the road input
        included, and go on).
        """
        plant = self.plant
        m = plant.command_model() if command is not None else plant.model
        d = plant.make_data(m)
        mujoco.mj_setState(m, d, run["start"], STATE)
        z, rate, control = run["z"], run["rate"], run["control"]
        nu, nstep = m.nu, control.shape[0]
        state = VehicleState(plant, d)
        states = np.empty((nstep, plant.initial_state.size))
        sensors = np.empty((nstep, m.nsensordata))
        contact = plant.tire == "contact"
        for k in range(nstep):
            if contact:
                d.qfrc_applied[:] = control[k, nu:nu + m.nv]
                d.mocap_pos[:] = control[k, nu + m.nv:].reshape(-1, 3)
            mujoco.mj_step1(m, d)
            state.road, state.road_rate = z[k], rate[k]
            d.ctrl[:] = control[k, :nu]
            if contact:
                d.ctrl[plant.tire_u] = plant.tire_damper(d.qvel, rate[k])
            if controller is not None:
                d.ctrl[plant.active_u] = _finite_forces(controller(d.time, state), plant.nc, d.time)
            if command is not None:
                plant.apply_command(m, d, command(d.time, state))
            mujoco.mj_step2(m, d)
            mujoco.mj_getState(m, d, states[k], STATE)
            sensors[k] = d.sensordata
            if not np.isfinite(states[k]).all():
                break  # plant.trajectory reports where
        return states, sensors

    def _rollout(self, plants, runs, nthread):
        """Open-loop runs in one ``mujoco.rollout`` call (contact mode feeds the road forces and mocap too)."""
        stepper = Stepper(plants, nthread=nthread)
        try:
            nstep = runs[0]["control"].shape[0]
            states = np.empty((len(runs), nstep, stepper.state_size))
            sensors = np.empty((len(runs), nstep, plants[0].model.nsensordata))
            stepper.advance(np.stack([r["start"] for r in runs]), np.stack([r["control"] for r in runs]), states,
                            sensors)
        finally:
            stepper.close()
        return states, sensors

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
        nthread = min(nthread or os.cpu_count() or 1, nbatch)
        states, sensors = self._rollout(plants, runs, nthread)
        out = []
        for p, r, s, y in zip(plants, runs, states, sensors):
            out.append(p.check_flights(p.trajectory(r["start"], s, y, r["z_now"]))[0])
        return out

    def _plant_for(self, vehicle, road: RoadInput, cache: dict) -> Plant:
        """The compiled plant of a batch element (contact mode: one model per road, with its hfields)."""
        contact = self.tire == "contact"
        if vehicle is self.vehicle and (not contact or road is self.road):
            return self.plant
        key = (id(vehicle), id(road) if contact else None)
        if key not in cache:
            cache[key] = Plant(vehicle, timestep=self.timestep, tire=self.tire,
                               tracks=_tracks(road) if contact else None)
        return cache[key]

    # ------------------------------------------------------------------------------------------------ analysis
    def static_state(self) -> dict:
        """Static equilibrium found by MuJoCo: coordinates from the unloaded geometry [m, rad] and tire loads [N]."""
        plant = self.plant
        out = {name: float(plant.q_eq[q]) for name, q in zip(plant.coordinates, plant.coord_q)}
        out.update({element("tire", c): float(f) for c, f in zip(plant.corners, plant.static_tire_force)})
        return out

    def transition_matrix(self, eps: float = 1e-6) -> np.ndarray:
        """MuJoCo's one-step map ``A`` (``mjd_transitionFD``, centred differences) about static equilibrium.

        States are ``[qpos deviations (as MuJoCo tangent), qvel]``; to first order in dt the lower-left block is
        ``-M^-1 K dt``. In contact mode the tire damper control ``-ct z_wheel'`` (road at rest) is closed around
        ``A`` as the stepping loop applies it: ``A + B F``.
        """
        plant, m = self.plant, self.model
        d = plant.make_data()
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


def _finite_forces(forces, nc: int, time: float) -> np.ndarray:
    """A controller's forces [N] as (nc,) float, refused (naming the time) unless finite."""
    u = np.asarray(forces, dtype=float)
    if u.shape != (nc,):  # a scalar or one value for every corner (broadcast_to costs microseconds per step)
        u = np.broadcast_to(u, (nc,))
    if not np.isfinite(u).all():
        raise ParameterError(f"the controller returned non-finite forces {u} N at t = {time:.6g} s (MuJoCo would "
                             "zero every control, the road input included)")
    return u
