"""The cars of a suspension environment: N episodes of one spec, advanced together on one :class:`Stepper`.

:class:`Cars` holds everything per car that the physics and the bookkeeping of an episode need: the plant (one
model per car when the spec randomizes the vehicle), the episode's tire controls per physics step (the road under
each corner at mid-step, the rear corners seeing the front track delayed: exactly what
:class:`vv_mujoco.Simulator` feeds), the physics-rate record of states and sensors, the Wk filter's state, the
control-instant road heights and preview. A control step of all the cars is one ``mujoco.rollout`` call, then a
few batched matrix products map the period's sensor rows to every reward and observation signal. The single
environment (:class:`~vv_mujoco.envs.suspension.SuspensionEnv`) is one car; the native vector environments are
many; each car's arithmetic does not depend on the others, so N cars give, car for car, the bits of N single
environments with the same seeds.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import ParameterError
from ..metrics import ride_metrics
from ..metrics.weighting import ChunkFilter, weighting_sos
from ..plant import COARSE_STEP, DIVERGED, Plant, SimulationError, Stepper
from ..roads.input import RoadInput, Speed, distances
from .episodes import draw_episode, randomized_vehicle
from .observation import Observation
from .reward import TERMS, Reward

__all__ = ["Cars", "SignalMap"]


class SignalMap:
    """A linear map from a control period's sensor rows to named signal columns, per car:
    ``Z[step, column] = scale * (sensordata[step, address] - offset)`` (``Z = S @ M + b``).

    Columns are added with :meth:`add`; a scale or an offset is a number, or the name of a per-corner attribute of
    the car's plant (``"length_eq"``, ``"static_tire_force"``; ``"1/static_tire_force"`` its reciprocal), so a
    randomized car gets its own. :meth:`matrices` gives ``M`` and ``b`` for one plant.
    """

    def __init__(self):
        self._columns = []

    @property
    def ncolumns(self) -> int:
        return len(self._columns)

    def add(self, name: str, addresses, scale, offset) -> slice:
        """Add one column per sensor address (per corner); returns the slice of the new columns."""
        first = len(self._columns)
        for i, address in enumerate(np.atleast_1d(addresses)):
            self._columns.append((name, int(address), i, scale, offset))
        return slice(first, len(self._columns))

    @staticmethod
    def _value(plant: Plant, value, i: int) -> float:
        if not isinstance(value, str):
            return float(value)
        reciprocal = value.startswith("1/")
        x = float(getattr(plant, value.removeprefix("1/"))[i])
        return 1.0 / x if reciprocal else x

    def matrices(self, plant: Plant) -> tuple[np.ndarray, np.ndarray]:
        """``M`` (nsensordata, ncolumns) and ``b`` (ncolumns,) for ``plant``."""
        M = np.zeros((plant.model.nsensordata, self.ncolumns))
        b = np.zeros(self.ncolumns)
        for j, (_, address, i, scale, offset) in enumerate(self._columns):
            s = self._value(plant, scale, i)
            M[address, j] = s
            b[j] = -s * self._value(plant, offset, i)
        return M, b


class Cars:
    """N cars of one spec, each in its own episode, advanced together.

    Parameters
    ----------
    config : EnvConfig
        The validated spec.
    n : int
        Number of cars.
    nthread : int
        Worker threads of the rollout (0: the calling thread).
    episode_metrics : bool
        Compute :func:`vv_mujoco.metrics.ride_metrics` of an episode at its end.
    """

    def __init__(self, config, n: int, *, nthread: int = 0, episode_metrics: bool = True):
        self.config, self.n, self.episode_metrics = config, int(n), bool(episode_metrics)
        self.fs, self.nctl = config.frame_skip, config.max_episode_steps
        self.nstep = self.fs * self.nctl
        self.dt, self.physics_dt = config.control_dt, config.physics_dt
        self.active = config.actuator.active
        self.base_vehicle = config.vehicle.make()
        plant = self._plant(self.base_vehicle)
        self.plants = [plant] * self.n
        self.layout, self.corners, self.nc = plant.layout, plant.corners, plant.nc
        self.signals = SignalMap()
        self.reward = Reward(config, self.signals, plant)
        wk = config.reward.weighting == "Wk" or "weighted_accel" in config.observation.signals
        self.filter = ChunkFilter(weighting_sos(1.0 / self.physics_dt, "k"), self.fs) if wk else None
        self.observation = Observation(config, self.signals, plant, self.filter.input_normal if wk else None)
        self.reward.bind(self.signals.ncolumns)
        self.act_u = plant.active_u if self.active else plant.damper_u
        self.stepper = Stepper(self.plants, nthread=nthread)
        self._allocate()
        for i in range(self.n):
            self._bind(i, plant)

    def _plant(self, vehicle) -> Plant:
        act = self.config.actuator
        damping = (act.c_min, act.c_max) if not act.active else None
        return Plant(vehicle, timestep=self.physics_dt, measurements=True, lag=act.lag or 0.0,
                     force_limit=act.force_limit, damping_range=damping, resolved_step=COARSE_STEP)

    def _allocate(self) -> None:
        n, nc, plant = self.n, self.nc, self.plants[0]
        nu, nstate, nsens = plant.model.nu, plant.initial_state.size, plant.model.nsensordata
        # period-major records, (control step, car, physics step of the period, ...): a period of all the cars is one
        # contiguous block, which the rollout reads and writes in place
        self.control = np.zeros((self.nctl, n, self.fs, nu))
        self.states = np.empty((self.nctl, n, self.fs, nstate))
        self.sensors = np.empty((self.nctl, n, self.fs, nsens))
        self.start = np.empty((n, nstate))
        self.x0 = np.empty((n, nstate))
        self.chunk = (np.empty((n, self.fs, nu)), np.empty((n, self.fs, nstate)), np.empty((n, self.fs, nsens)))
        self.M = np.empty((n, nsens, self.signals.ncolumns))
        self.b = np.empty((n, self.signals.ncolumns))
        self.obs_offsets = np.empty((n, 2 * len(plant.coordinates)))
        self.q_eq = np.empty((n, plant.model.nq))
        self.low, self.high, self.cs = np.empty((n, nc)), np.empty((n, nc)), np.empty((n, nc))
        self.gain, self.offset = np.empty((n, nc)), np.empty((n, nc))  # action -> control: the ctrlrange
        self.k = np.zeros(n, dtype=int)
        self.action = np.zeros((n, nc))
        self.previous = np.zeros((n, nc))
        order = self.filter.order if self.filter is not None else 0
        self.fbuf = np.zeros((n, self.fs + order))
        self.road_now = np.zeros((n, self.nctl + 1, nc))
        npv = self.config.observation.preview_points
        self.preview = np.zeros((n, self.nctl + 1, nc * npv))
        self.speed = np.zeros(n)
        self.episodes = [None] * n
        self.returns = np.zeros(n)
        self.strikes = np.zeros(n, dtype=int)
        self.obs = np.zeros((n, self.observation.size), dtype=np.float32)
        ncol = self.signals.ncolumns
        self.work = {"Z": np.empty((n, self.fs, ncol)), "Zsq": np.empty((n, self.fs, ncol)),
                     "fout": np.empty((n, 1, self.fs + order)), "terms": np.empty((n, 1, len(TERMS))),
                     "raw": np.empty((n, self.observation.size)), "clip": np.empty(n * nc).reshape(n, nc)}
        self.b3 = self.b[:, None, :]
        self.reference = np.zeros((n, plant.model.nq + plant.model.nv))  # equilibrium positions, zero velocities
        self.FT = np.ascontiguousarray(self.filter.matrix.T) if self.filter is not None else None
        self.act_cols = _columns(self.act_u)

    def _bind(self, i: int, plant: Plant) -> None:
        """Make ``plant`` car ``i``'s (its model in the stepper, its signal maps and equilibrium)."""
        self.plants[i] = plant
        self.stepper.models[i] = plant.model
        self.M[i], self.b[i] = self.signals.matrices(plant)
        self.obs_offsets[i] = self.observation.offsets(plant)
        self.q_eq[i] = plant.q_eq
        self.reference[i, :plant.model.nq] = plant.q_eq
        self.low[i], self.high[i] = plant.model.actuator_ctrlrange[self.act_u].T
        self.gain[i], self.offset[i] = 0.5 * (self.high[i] - self.low[i]), 0.5 * (self.high[i] + self.low[i])
        self.cs[i] = 0.0 if self.active else [c.cs for c in plant.layout.corners]

    # --------------------------------------------------------------------------------------------------- reset
    def reset(self, i: int, rng: np.random.Generator, road_seed: int | None, options: dict | None):
        """Start car ``i``'s next episode (:func:`~vv_mujoco.envs.episodes.draw_episode`); returns its observation
        (a float32 row of :attr:`obs`) and the episode's info."""
        episode = draw_episode(self.config, self.layout, rng, road_seed, options)
        if episode.factors:
            self._bind(i, self._plant(randomized_vehicle(self.base_vehicle, episode.factors)))
        plant = self.plants[i]
        road, speed = RoadInput(episode.road), Speed(episode.speed)
        t_mid = (np.arange(self.nstep) + 0.5) * self.physics_dt
        z, rate = road.at(plant.layout, speed, t_mid)
        self.control[:, i] = plant.tire_controls(z, rate).reshape(self.nctl, self.fs, -1)
        t_ctl = np.arange(self.nctl + 1) * self.dt
        self.road_now[i] = road.at(plant.layout, speed, t_ctl)[0]
        npv = self.config.observation.preview_points
        if npv:
            self.preview[i] = _preview(road, plant.layout, speed, t_ctl, self.config.observation.preview_distance, npv)
        self.episodes[i] = episode
        self.speed[i] = episode.speed
        self.start[i] = plant.initial_state
        self.k[i] = 0
        self.action[i] = 0.0
        self.previous[i] = 0.0
        self.fbuf[i] = 0.0
        self.returns[i] = 0.0
        self.strikes[i] = 0
        sensors = plant.sensors_at(plant.initial_state, self.control[0, i, 0, :plant.model.nu])
        self._observe(slice(i, i + 1), np.matmul(sensors[None, None], self.M[i:i + 1])[:, 0] + self.b[i:i + 1],
                      plant.initial_state[None], self.work)
        return self.obs[i], episode.info

    # --------------------------------------------------------------------------------------------------- step
    def commands(self, actions: np.ndarray, cars: np.ndarray | None = None) -> np.ndarray:
        """Controls (m, nc) of actions (m, nc) in [-1, 1] (clipped), mapped linearly onto the actuators'
        ``ctrlrange``: forces [N], or damping controls ``c - cs`` [N s/m]. Records the actions (observation,
        action-rate term) of the cars ``cars`` (default all)."""
        if cars is None:
            if self.reward.w_rate:
                np.copyto(self.previous, self.action)
            np.minimum(np.maximum(actions, -1.0, out=self.action), 1.0, out=self.action)
            out = np.multiply(self.action, self.gain, out=self.work["clip"])
            return np.add(out, self.offset, out=out)
        self.previous[cars] = self.action[cars]
        self.action[cars] = np.clip(actions, -1.0, 1.0)
        return self.action[cars] * self.gain[cars] + self.offset[cars]

    def controls_of(self, command: np.ndarray, cars: np.ndarray | None = None) -> np.ndarray:
        """Controls (m, nc) of physical commands (m, nc): forces [N] (active) or each corner's total damping [N s/m]
        (semi-active, applied as ``c - cs``), clipped to the ``ctrlrange``; records the actions they amount to."""
        cars = slice(None) if cars is None else cars
        ctrl = np.clip(command - self.cs[cars], self.low[cars], self.high[cars])
        self.previous[cars] = self.action[cars]
        self.action[cars] = (ctrl - self.offset[cars]) / self.gain[cars]
        return ctrl

    def advance(self, commands: np.ndarray, cars: np.ndarray | None = None) -> dict:
        """Advance the cars ``cars`` (default all) one control period under ``commands`` (one row per car stepped;
        from :meth:`commands`, or forces [N] and damping controls set directly) and return the period's outcome,
        one entry per car stepped: ``terms`` (m, len(TERMS)) costs, ``reward`` (minus their sum, left to right),
        ``accel_rms`` [m/s^2], ``travel_max`` [m], ``strike``, ``diverged``, ``terminated``, ``truncated``
        (bool). Observations are in :attr:`obs`.

        Cars at the same control step (the usual case: every car, or a single one) step through slices of the
        episode records; others through an index of each car's own step. The arithmetic is the same either way.
        """
        together = cars is None or (len(cars) == self.n and (self.k == self.k[0]).all())
        sel = slice(None) if together else np.asarray(cars)
        m = self.n if together else sel.size
        x0, sensors, states = self._step(commands, sel, together)
        work = {key: buffer[:m] for key, buffer in self.work.items()} if m < self.n else self.work
        Z = np.matmul(sensors, self.M if together else self.M[sel], out=work["Z"])
        Z += self.b3 if together else self.b3[sel]
        weighted = None
        fs = self.fs
        if self.filter is not None:
            fbuf = self.fbuf if together else self.fbuf[sel]
            fbuf[:, :fs] = Z[:, :, self.reward.cg.start]
            out = np.matmul(fbuf[:, None, :], self.FT, out=work["fout"])[:, 0]  # per car: bits independent of n
            fbuf[:, fs:] = out[:, fs:]
            if not together:
                self.fbuf[sel] = fbuf
            weighted = out[:, :fs]
        rate = self.action[sel] - self.previous[sel] if self.reward.w_rate else None
        terms, accel_sq, travel_sq = self.reward.terms(Z, weighted, rate, work)
        strike = travel_sq > 1.0
        diverged = self._diverged(x0, states[:, -1], self.reference if together else self.reference[sel])
        k = self.k if together else self.k[sel]
        terminate = diverged
        if (strike | diverged).any():
            terminate = diverged | (strike & self.config.limits.terminate)
            penalty = self.reward.index["penalty"]
            terms[:, penalty] = np.where(strike | diverged, self.reward.penalty * np.where(terminate, 1 + self.nctl - k,
                                                                                             1), 0.0)
            terms[np.ix_(diverged, self.reward.costs)] = 0.0
            accel_sq[diverged], travel_sq[diverged] = 0.0, math.inf
            self.strikes[sel] += strike | diverged
            live = ~diverged
            self._observe(np.arange(self.n)[sel][live], Z[live, -1], states[live, -1], work)
        else:
            self._observe(sel, Z[:, -1], states[:, -1], work)
        reward = np.cumsum(np.negative(terms), axis=1)[:, -1]  # left to right: the sum of the negated terms
        self.returns[sel] += reward
        return {"terms": terms, "reward": reward, "accel_sq": accel_sq, "travel_sq": travel_sq, "strike": strike,
                "diverged": diverged, "terminated": terminate, "truncated": (k >= self.nctl) & ~terminate}

    def step_values(self, outcome: dict) -> dict:
        """The per-step info values of an :meth:`advance` outcome: r.m.s. of the comfort signal over the period
        (``accel_rms_step`` [m/s^2]) and the largest travel (``travel_max`` [m]), per car stepped."""
        return {"accel_rms_step": np.sqrt(outcome["accel_sq"] / self.fs),
                "travel_max": np.sqrt(outcome["travel_sq"]) * self.reward.x_stop}

    def _step(self, commands: np.ndarray, sel, together: bool):
        """The rollout of one control period of the cars ``sel``: its start states, and the period's sensors and
        states (written into the episode records)."""
        if together:
            k = int(self.k[0])
            x0 = self.start if k == 0 else self.x0
            if k:
                np.copyto(x0, self.states[k - 1, :, -1])
            ctrl, states, sensors = self.control[k], self.states[k], self.sensors[k]
            ctrl[:, :, self.act_cols] = commands[:, None, :]
            self.stepper.advance(x0, ctrl, states, sensors)
        else:
            m = sel.size
            ctrl, states, sensors = (buffer[:m] for buffer in self.chunk)
            k = self.k[sel]
            ctrl[:] = self.control[k, sel]
            ctrl[:, :, self.act_u] = commands[:, None, :]
            x0 = self.start[sel]
            running = k > 0
            x0[running] = self.states[k[running] - 1, sel[running], -1]
            self.stepper.advance(x0, ctrl, states, sensors, sel)
            self.control[k, sel], self.states[k, sel], self.sensors[k, sel] = ctrl, states, sensors
        self.k[sel] += 1
        return x0, sensors, states

    def _diverged(self, x0: np.ndarray, last: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """Per car, from the period's start and last states: not finite, a displacement or velocity beyond DIVERGED
        from equilibrium (``reference``: positions at equilibrium, zero velocities), or a state MuJoCo reset after a
        bad position, velocity or acceleration (its time fell behind: a reset sets it to 0, and nothing brings a
        blow-up back within range in one period)."""
        away = np.abs(last[:, 1:1 + reference.shape[1]] - reference).max(axis=1)
        return ~(away <= DIVERGED) | (last[:, 0] < x0[:, 0] + (self.fs - 0.5) * self.physics_dt)

    def _observe(self, cars, Z: np.ndarray, state: np.ndarray, work: dict) -> None:
        """Write the observations of ``cars`` (a slice or indices) from the period's last signal row and state."""
        rows = np.arange(self.n)[cars]  # paired with each car's own step (a slice beside an index would broadcast)
        k = self.k[rows]
        self.observation.build(self.obs, cars, work["raw"][:Z.shape[0]], Z, state, self.obs_offsets[cars],
                               speed=self.speed[cars], action=self.action[cars], road=self.road_now[rows, k],
                               preview=self.preview[rows, k],
                               filter=self.fbuf[cars, self.fs:] if self.filter is not None else None)

    # --------------------------------------------------------------------------------------------------- records
    def trajectory(self, i: int):
        """Car ``i``'s episode so far as a :class:`~vv_mujoco.trajectory.Trajectory` at the physics rate: what
        :meth:`vv_mujoco.Simulator.run` records for the same road, speed, timestep and commands."""
        n = int(self.k[i]) * self.fs
        if n == 0:
            raise ParameterError("trajectory() needs at least one step after reset()")
        plant, k = self.plants[i], int(self.k[i])
        road = RoadInput(self.episodes[i].road).at(plant.layout, Speed(self.speed[i]), np.arange(n) * self.physics_dt)
        return plant.trajectory(self.start[i], self.states[:k, i].reshape(n, -1), self.sensors[:k, i].reshape(n, -1),
                                road[0])

    def state(self, i: int) -> np.ndarray:
        """Car ``i``'s state at its current control instant (MuJoCo's full physics state)."""
        k = int(self.k[i])
        return self.states[k - 1, i, -1] if k else self.start[i]

    def episode_controls(self, i: int) -> np.ndarray:
        """Car ``i``'s controls of every physics step of its episode, (nstep, nu): the tire inputs and the commands
        applied so far."""
        return self.control[:, i].reshape(self.nstep, -1)

    def summary(self, i: int, diverged: bool = False) -> dict:
        """Car ``i``'s episode so far: road, steps, bump-stop strikes, return and, unless it diverged, its ride
        metrics (travel use against the bump stop)."""
        out = dict(self.episodes[i].info)
        out.update(steps=int(self.k[i]), bump_stop_strikes=int(self.strikes[i]), diverged=bool(diverged),
                   reward=float(self.returns[i]))
        if self.episode_metrics and not diverged and self.k[i] > 0:
            try:
                out.update(ride_metrics(self.trajectory(i), travel_limit=self.config.limits.bump_stop))
            except (SimulationError, ParameterError):  # a diverged record has no meaningful metrics
                pass
        return out

    def close(self) -> None:
        self.stepper.close()


def _columns(index: np.ndarray):
    """A slice equal to the index array ``index`` when it is an arithmetic progression (a view, not a copy), else
    ``index``."""
    index = np.asarray(index, dtype=int)
    step = int(index[1] - index[0]) if index.size > 1 else 1
    if step > 0 and np.array_equal(index, index[0] + step * np.arange(index.size)):
        return slice(int(index[0]), int(index[-1]) + 1, step)
    return index


def _preview(road: RoadInput, layout, speed: Speed, t_ctl: np.ndarray, distance: float, points: int) -> np.ndarray:
    """Road heights ahead of each corner relative to the road under it, (nctl + 1, nc * points) [m]."""
    s = distances(layout, speed, t_ctl)
    ahead = distance * np.arange(1, points + 1) / points
    out = np.empty((t_ctl.size, len(layout.corners), points))
    for j, c in enumerate(layout.corners):
        here, _ = road.sample(c.track, s[:, j])
        there, _ = road.sample(c.track, s[:, j, None] + ahead[None, :])
        out[:, j, :] = there - here[:, None]
    return out.reshape(t_ctl.size, -1)
