"""The Gymnasium suspension-control environment behind every spec in ``envs/``.

## Description

A vehicle of Jazar & Marzbani, *Vehicle Vibrations* (2024) - quarter car (ch. 5), bicycle car (ch. 10), half car
(ch. 11) or full car (ch. 12) - drives at a constant speed over a random ISO 8608 road (with optional bumps and
potholes), simulated by MuJoCo with the point tire of :mod:`vv_mujoco.mjcf`. The agent commands the suspension of
every corner: an ideal active force (``active_<corner>`` actuator, optionally through a first-order lag), or the
damping coefficient of a semi-active damper (``damper_cmd_<corner>`` actuator). The physics is exactly that of
:class:`vv_mujoco.Simulator` at the same timestep: the same model, start state (static equilibrium) and tire
controls per physics step (the road under each corner at mid-step; the rear corners see the front track delayed).

## Action Space

``Box(-1, 1, (n_corners,), float32)``, one entry per corner in the order of ``corners``:

| actuator | action a | command | unit |
|---|---|---|---|
| active | ``a`` | force ``a * force_limit`` (+ extends the suspension); with ``lag`` it is the set point of a first-order lag (MuJoCo ``filterexact`` dynamics) | N |
| semi_active | ``a`` | damping ``c = c_min + (a + 1)/2 (c_max - c_min)``, applied as ``damper_cmd`` ctrl ``c - cs`` so the total damper force is ``-c x travel rate`` at every physics step | N s/m |

Actions outside [-1, 1] are clipped. The action is held over the control period (zero-order hold).
:meth:`SuspensionEnv.step_command` takes the physical command (forces [N] or damping [N s/m], float64) instead.

## Observation Space

``Box(-clip, clip, (n,), float32)``: the signals of ``observation.signals`` in that order, each scaled and clipped
(:attr:`SuspensionEnv.observation_names` names every entry). Sensors are sampled at the last physics step of the
control period (one physics step, 1 ms at 1 kHz, before the control instant: a sampled measurement):

| signal | per | quantity (MJCF element) | unit | scale |
|---|---|---|---|---|
| ``body_accel`` | corner | vertical acceleration of the body above the wheel (``framelinacc`` at ``susp_top_<c>``), gravity removed | m/s^2 | 1/5 |
| ``body_vel`` | corner | vertical velocity of the body above the wheel (``framelinvel`` at ``susp_top_<c>``; what an integrated accelerometer gives) | m/s | 2 |
| ``travel`` | corner | suspension travel from equilibrium, + extension (``tendonpos`` of ``susp_<c>``) | m | 1/bump_stop |
| ``travel_rate`` | corner | suspension travel rate (``tendonvel`` of ``susp_<c>``) | m/s | 2 |
| ``wheel_accel`` | corner | vertical wheel acceleration (``framelinacc`` at ``susp_bottom_<c>``), gravity removed | m/s^2 | 1/50 |
| ``weighted_accel`` | - | state of the ISO 2631-1 Wk filter of the CG heave accelerometer (the reward's filter, 8 states in input-normal coordinates: unit covariance for a unit white input), so the comfort reward is Markov in the observation | - | 1/5 |
| ``speed`` | - | forward speed of the episode | m/s | 1/30 |
| ``action`` | corner | the previous (clipped) action | - | 1 |
| ``state`` | - | full state at the control instant: the twin's coordinates ``q`` from equilibrium (heave [m], pitch and roll [rad], wheels [m]), their rates, and the road height under each corner | m, rad, m/s, rad/s, m | 20, 20, 2, 2, 20 |
| preview | corner x point | road height ``preview_distance * j / preview_points`` ahead of each wheel (j = 1..points), relative to the road under it | m | 20 |

The preview block comes last when ``observation.preview_points > 0``.

## Rewards

Per control step, with ``<.>`` the mean over its physics steps and ``mean_c`` the mean over corners, the reward is
the sum of these terms (each in ``info`` as ``reward_<term>``, all <= 0):

| term | value |
|---|---|
| ``comfort`` | ``-w_body_accel <a_w^2>`` with ``a_w`` the ISO 2631-1 Wk-weighted CG heave acceleration [m/s^2] (the filter of :func:`vv_mujoco.metrics.weighting_sos` run at the physics rate, from rest at reset), or the raw one with ``weighting = "none"`` |
| ``pitch`` / ``roll`` | ``-w <pitch_accel^2>`` / ``-w <roll_accel^2>`` [rad/s^2] |
| ``travel`` | ``-w_travel mean_c <e^2>``, ``e = max(abs(x) - x_soft, 0) / (x_stop - x_soft)``: travel beyond ``travel_soft_limit`` relative to the room left to the bump stop (``x_soft = 0``: ``(x / x_stop)^2``) |
| ``tire_load`` | ``-w_tire_load mean_c <((F_tire - F_static) / F_static)^2>`` |
| ``force`` | ``-w_force mean_c <(F / force_limit)^2>`` (active only) |
| ``power`` | ``-w_power mean_c <abs(F v)> / (force_limit * 1 m/s)`` (active only) |
| ``action_rate`` | ``-w_action_rate mean_c (a - a_prev)^2``, the change of the action since the previous control step (a smoothness cost against chattering) |
| ``penalty`` | ``-penalty`` in a step where ``abs(travel) > limits.bump_stop`` at some physics step (a bump-stop strike); when the episode terminates (strike with ``limits.terminate``, or divergence) ``-penalty * (1 + steps left)``, as if the strike lasted to the episode's end, so ending an episode early never pays |

## Starting State

Static equilibrium over a level road at height 0 (found by MuJoCo, :class:`vv_mujoco.Simulator`): each random track
is shifted to height 0 at its start and is level before it, so the rough road begins under the front wheels and
the rear wheels meet it a wheelbase later.

## Info

Every step: ``reward_<term>`` for each reward term (their sum is the reward), ``accel_rms_step`` (r.m.s. of the
comfort signal over the step [m/s^2]), ``travel_max`` (largest abs(travel) of the step [m]), ``bump_stop_strike``
and ``diverged``. At episode end also ``episode_metrics`` (below). ``reset`` returns the episode's
``road_class``, ``speed`` and ``road_seed``.

## Episode End

Truncation after ``timing.episode_seconds`` (``max_episode_steps`` control steps). Termination on a bump-stop strike
when ``limits.terminate``, and always on divergence (a non-finite or runaway signal, or a MuJoCo bad position,
velocity or acceleration warning); the observation returned is then the last finite one. At episode end
``info["episode_metrics"]`` holds :func:`vv_mujoco.metrics.ride_metrics` of the whole episode at the physics rate
(travel use against the bump stop; omitted after a divergence), plus the episode's road class, speed, road seed,
steps, bump-stop strikes and return.

## Arguments

| argument | default | meaning |
|---|---|---|
| ``spec`` | ``"quarter_car_active"`` | spec file path, shipped spec name, dict or :class:`EnvConfig` |
| ``render_mode`` | None | ``"rgb_array"``: offscreen frames (set ``MUJOCO_GL=egl`` or ``osmesa`` before importing MuJoCo) |
| ``road_seeds`` | None | None: each episode draws its road seed from ``[0, TRAIN_ROAD_SEEDS)``; a sequence: episodes use these seeds in turn (held-out evaluation roads are seeds >= ``TRAIN_ROAD_SEEDS``) |
| ``overrides`` | None | spec tables merged before validation, e.g. ``{"road": {"classes": ["B"]}}`` |
| ``width``, ``height`` | 480, 360 | frame size [pixels] (at most 640 x 480) |
| ``camera`` | None | ``"chase"`` (cars with several corners) or ``"side"``; default chase if present |
| ``episode_metrics`` | True | compute ``info["episode_metrics"]`` at episode end |

Randomization: each episode's road seed comes from the seeded RNG (or ``road_seeds``); the road seed alone fixes the
road: its ISO 8608 class (drawn from ``road.classes``), speed (uniform in ``road.speed``), realization and events.
Vehicle factors (``vehicle.randomize``) come from the environment's RNG. ``reset(options=...)`` accepts
``road_seed`` (int), ``road_class``, ``speed`` [m/s] (overriding the seed's) and ``road`` (any road of
:class:`vv_mujoco.Simulator`, replacing the random one).

## Version History

* v0: initial version.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import gymnasium as gym
import mujoco
import mujoco.rollout
import numpy as np
from gymnasium import spaces

from .. import roads as _roads
from .._checks import ParameterError
from ..roads.input import RoadInput, Speed, distances
from ..metrics import ride_metrics, weighting_sos
from ..mjcf import build_spec
from ..params import GRAVITY, element
from ..sim import SimulationError, Simulator, VehicleState
from ._weighting import ChunkFilter
from .spec import TRAIN_ROAD_SEEDS, EnvConfig, load_spec

__all__ = ["SuspensionEnv", "REWARD_TERMS"]

REWARD_TERMS = ("comfort", "pitch", "roll", "travel", "tire_load", "force", "power", "action_rate", "penalty")
"""Names of the reward terms; ``info["reward_<term>"]`` holds each, and the reward is their sum in this order."""

_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
_CTRL = mujoco.mjtState.mjSTATE_CTRL.value
_BAD_STATE = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)
_DIVERGED = 1e12  # a sum of squared normalized signals beyond this (or a non-finite one) is a numerical blow-up
_SCALE = {"weighted_accel": 0.2, "body_accel": 0.2, "body_vel": 2.0, "travel_rate": 2.0, "wheel_accel": 0.02, "speed": 1.0 / 30.0,
          "action": 1.0, "position": 20.0, "velocity": 2.0, "road": 20.0}
_clip = np._core.umath.clip  # the clip ufunc without np.clip's Python wrapper (several us per call)
_ROAD_CLASSES = tuple("ABCDEFGH")
_CLASS_SPEED_STREAM = 1  # the road seed's second stream draws the class and the speed (the first, the road)
_ROAD_MARGIN = 2.0  # [m] road beyond the last distance any corner or preview point reaches


def _flat_road(x):
    """A level road at height 0 (placeholder before the first reset)."""
    return np.zeros_like(np.asarray(x, dtype=float))


class _UnitBox(spaces.Box):
    """A bounded float Box whose ``sample`` skips the generic unbounded-interval masks of ``Box.sample``.

    With scalar bounds it draws the same numbers as ``Box.sample`` (one uniform draw of the whole shape) in a
    fraction of the time; Gymnasium 1.x ``Box.sample`` costs ~30 us, about half a control step of this environment.
    """

    def __init__(self, low: float, high: float, shape: tuple, dtype=np.float32):
        super().__init__(low, high, shape, dtype)
        self._bounds = (float(low), float(high))

    def sample(self, mask=None, probability=None):
        if mask is not None or probability is not None:
            return super().sample(mask, probability)
        return self.np_random.uniform(self._bounds[0], self._bounds[1], self.shape).astype(self.dtype)


class _Plant:
    """The compiled model and indices of one vehicle: the Simulator's plant, with the environment's sensors added
    (and the actuator lag) in a model of identical physics."""

    def __init__(self, vehicle, config: EnvConfig):
        self.sim = Simulator(vehicle, _flat_road, 1.0, timestep=config.physics_dt)
        base = self.sim.plant
        self.base = base
        self.vehicle = vehicle
        self.layout = base.layout
        self.corners = base.corners
        self.nc = base.nc
        spec = build_spec(vehicle, timestep=config.physics_dt)
        for c in self.corners:
            spec.add_sensor(name=element("env_body_accel", c), type=mujoco.mjtSensor.mjSENS_FRAMELINACC,
                            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=element("susp_top", c))
            spec.add_sensor(name=element("env_body_vel", c), type=mujoco.mjtSensor.mjSENS_FRAMELINVEL,
                            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=element("susp_top", c))
            spec.add_sensor(name=element("env_travel_rate", c), type=mujoco.mjtSensor.mjSENS_TENDONVEL,
                            objtype=mujoco.mjtObj.mjOBJ_TENDON, objname=element("susp", c))
            spec.add_sensor(name=element("env_wheel_accel", c), type=mujoco.mjtSensor.mjSENS_FRAMELINACC,
                            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=element("susp_bottom", c))
        # a world-fixed site at x = 1 m: its framepos sensor is the constant 1 that carries the signal offsets
        spec.worldbody.add_site(name="env_unit", pos=[1.0, 0.0, 0.0])
        spec.add_sensor(name="env_unit", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE,
                        objname="env_unit")
        lag = config.actuator["lag"] or 0.0
        if lag > 0.0:
            for c in self.corners:
                act = spec.actuator(element("active", c))
                act.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
                act.dynprm[0] = lag
        self.model = spec.compile()
        m = self.model
        self.plant = copy.copy(base)  # the Simulator's plant with this model: same indices, equilibrium, loads
        self.plant.model = m
        data = mujoco.MjData(m)
        data.qpos[:] = base.q_eq
        mujoco.mj_forward(m, data)
        self.plant.initial_state = np.empty(mujoco.mj_stateSize(m, _STATE))
        mujoco.mj_getState(m, data, self.plant.initial_state, _STATE)
        adr = lambda name: int(m.sensor(name).adr[0])  # noqa: E731
        self.s_body_accel = np.array([adr(element("env_body_accel", c)) + 2 for c in self.corners])
        self.s_body_vel = np.array([adr(element("env_body_vel", c)) + 2 for c in self.corners])
        self.s_travel_rate = np.array([adr(element("env_travel_rate", c)) for c in self.corners])
        self.s_wheel_accel = np.array([adr(element("env_wheel_accel", c)) + 2 for c in self.corners])
        self.s_unit = adr("env_unit")
        self.s_length = base.s_length
        self.s_tire = base.s_tire
        self.s_active = base.s_active
        self.s_cg_accel = base.s_accel.start + 2
        self.s_angacc = base.s_angacc.start if base.s_angacc is not None else None
        self.length_eq = base.length_eq
        self.static_tire_force = base.static_tire_force
        self.active_u = base.active_u
        self.damper_u = np.array([m.actuator(element("damper_cmd", c)).id for c in self.corners])
        self.cs = np.array([c.cs for c in self.layout.corners])
        self.nsens = m.nsensordata
        self.nstate = self.plant.initial_state.size
        nq = m.nq
        self.state_q = 1 + base.coord_q
        self.state_v = 1 + nq + base.coord_v
        self.q_eq = base.q_eq[base.coord_q]
        self.coordinates = list(self.layout.coordinates)


def _columns(idx):
    """A basic-index slice equal to the integer array ``idx`` when it is an arithmetic progression, else ``idx``."""
    idx = np.asarray(idx, dtype=int)
    if idx.size == 1:
        return slice(int(idx[0]), int(idx[0]) + 1)
    step = int(idx[1] - idx[0])
    if step > 0 and np.all(np.diff(idx) == step):
        return slice(int(idx[0]), int(idx[-1]) + 1, step)
    return idx


class SuspensionEnv(gym.Env):
    __doc__ = __doc__

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, spec="quarter_car_active", *, render_mode: str | None = None, road_seeds=None,
                 overrides: dict | None = None, width: int = 480, height: int = 360, camera: str | None = None,
                 episode_metrics: bool = True):
        self.config = load_spec(spec, overrides=overrides)
        cfg = self.config
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ParameterError(f"render_mode must be None or one of {self.metadata['render_modes']}, "
                                 f"got {render_mode!r}")
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": cfg.timing["control_hz"]}
        self.width, self.height, self._camera = int(width), int(height), camera
        self.episode_metrics = bool(episode_metrics)
        if road_seeds is not None:
            road_seeds = [int(s) for s in road_seeds]
            if not road_seeds or min(road_seeds) < 0:
                raise ParameterError(f"road_seeds must be a non-empty sequence of ints >= 0, got {road_seeds!r}")
        self.road_seeds = road_seeds
        self._episode_count = 0
        self.frame_skip = cfg.frame_skip
        self.physics_dt = cfg.physics_dt
        self.dt = cfg.control_dt
        self.max_episode_steps = cfg.max_episode_steps
        self.active = cfg.actuator["type"] == "active"
        base = cfg.vehicle_factory()()
        if cfg.vehicle["params"]:
            base = dataclasses.replace(base, **cfg.vehicle["params"])
        self._base_vehicle = base
        self._roll = mujoco.rollout.Rollout(nthread=0)
        self._scene = None
        self._needs_reset = True
        self.road = None
        self.speed = None
        self._setup_plant(base)
        self.action_space = _UnitBox(-1.0, 1.0, (self.nc,), np.float32)
        clip = cfg.observation["clip"]
        self.observation_space = spaces.Box(-clip, clip, (self._nobs,), np.float32)

    # --------------------------------------------------------------------------------------------- construction
    def _setup_plant(self, vehicle) -> None:
        """Compile the vehicle and allocate the episode buffers and the per-step views into them."""
        cfg = self.config
        p = _Plant(vehicle, cfg)
        self._p = p
        self.vehicle = vehicle
        self.corners = p.corners
        self.nc = p.nc
        self.model = p.model
        self.data = mujoco.MjData(p.model)
        fs, nctl = self.frame_skip, self.max_episode_steps
        nstep = fs * nctl
        self._states = np.empty((1, nstep, p.nstate))
        self._sensors = np.empty((1, nstep, p.nsens))
        self._ctrl = np.zeros((1, nstep, p.model.nu))
        self._x0 = p.plant.initial_state[None].copy()
        if self.active:
            self._force_limit = cfg.actuator["force_limit"]
            self._cmd_gain, self._cmd_offset = self._force_limit, None
        else:
            c_min, c_max = cfg.actuator["c_min"], cfg.actuator["c_max"]
            self._c_min, self._c_max = c_min, c_max
            # ctrl of damper_cmd = c - cs with c = c_min + (a + 1)/2 (c_max - c_min)
            self._cmd_gain = 0.5 * (c_max - c_min)
            self._cmd_offset = c_min + 0.5 * (c_max - c_min) - p.cs
        self._build_maps()
        cols = _columns(p.active_u if self.active else p.damper_u)
        self._act_fancy = not isinstance(cols, slice)
        self._act_cols = cols
        self._a = np.zeros(self.nc)
        self._build_views()

    def _build_views(self) -> None:
        """Views into the episode buffers (rebuilt after unpickling, which would copy them apart)."""
        fs = self.frame_skip
        self._chunks = []
        for k in range(self.max_episode_steps):
            a, b = k * fs, (k + 1) * fs
            init = self._x0 if k == 0 else self._states[:, a - 1]
            ctrl = self._ctrl[:, a:b]
            act = None if self._act_fancy else ctrl[0, :, self._act_cols]
            self._chunks.append((init, ctrl, self._states[:, a:b], self._sensors[:, a:b], act,
                                 self._sensors[0, a:b], self._states[0, b - 1]))
        self._Zflat = self._Zsq.reshape(-1)
        self._ztravel_sq = self._Zsq[:, self._z_travel]
        self._zrow_obs = self._Z[-1, self._nz:]
        self._models, self._datas = [self.model], [self.data]
        self._warnings = tuple(self.data.warning[w] for w in _BAD_STATE)
        self._bad = sum(w.number for w in self._warnings)
        self._state_view = VehicleState(self._p.plant, self.data)

    def _build_maps(self) -> None:
        """The linear map from a control period's sensor rows to every signal of the reward and the observation.

        ``Z = S @ M`` (one row per physics step; the offsets ride on the constant sensor ``env_unit``). Columns:
        0 the CG heave acceleration [m/s^2]; ``travel / x_stop`` per corner; the relative dynamic tire load per
        corner; ``F / force_limit`` per corner (active); pitch and roll acceleration [rad/s^2] (when weighted); the
        travel rate per corner (power term); then the scaled sensor signals of the observation.
        """
        cfg, p, nc = self.config, self._p, self.nc
        rew, x_stop = cfg.reward, cfg.limits["bump_stop"]
        fs = self.frame_skip
        cols = [(p.s_cg_accel, 1.0, GRAVITY)]  # (sensor address, scale, offset): column = scale (s - offset)
        self._z_travel = slice(1, 1 + nc)
        cols += [(p.s_length[j], 1.0 / x_stop, p.length_eq[j]) for j in range(nc)]
        self._z_tire = slice(1 + nc, 1 + 2 * nc)
        cols += [(p.s_tire[j], 1.0 / p.static_tire_force[j], p.static_tire_force[j]) for j in range(nc)]
        z_force = None
        if self.active:
            z_force = slice(len(cols), len(cols) + nc)
            cols += [(p.s_active[j], 1.0 / cfg.actuator["force_limit"], 0.0) for j in range(nc)]
        z_angle = {}
        for name, axis in (("pitch", 1), ("roll", 0)):
            if rew[f"{name}_accel"] > 0 and name in p.layout.dofs:
                z_angle[name] = len(cols)
                cols.append((p.s_angacc + axis, 1.0, 0.0))
        self._z_force, self._z_rate = z_force, None
        if rew["power"] > 0:
            self._z_rate = slice(len(cols), len(cols) + nc)
            cols += [(p.s_travel_rate[j], 1.0, 0.0) for j in range(nc)]
        nz = len(cols)
        self._filter = None
        if rew["weighting"] == "Wk" or "weighted_accel" in cfg.observation["signals"]:
            self._filter = ChunkFilter(weighting_sos(1.0 / self.physics_dt, "k"), fs)
        obs_cols = self._build_observation(len(cols))
        cols += obs_cols
        n = len(cols)
        M = np.zeros((p.nsens, n))
        for i, (adr, scale, offset) in enumerate(cols):
            M[adr, i] += scale
            M[p.s_unit, i] -= scale * offset
        self._M, self._nz = M, nz
        self._Z = np.empty((fs, n))
        self._Zsq = np.empty((fs, n))
        # per-term weights of the squared columns; column T sums every square (NaN detection)
        nterm = len(REWARD_TERMS)
        term = {t: i for i, t in enumerate(REWARD_TERMS)}
        g = np.zeros((n, nterm))
        if rew["weighting"] == "none":
            g[0, term["comfort"]] = rew["body_accel"] / fs
        soft = rew["travel_soft_limit"] / x_stop
        self._soft = soft
        if soft == 0.0:
            g[self._z_travel, term["travel"]] = rew["travel"] / (nc * fs)
        g[self._z_tire, term["tire_load"]] = rew["tire_load"] / (nc * fs)
        if z_force is not None:
            g[z_force, term["force"]] = rew["force"] / (nc * fs)
        for name, col in z_angle.items():
            g[col, term[name]] = rew[f"{name}_accel"] / fs
        g[:, term["penalty"]] = 1.0
        self._G = np.ascontiguousarray(np.tile(g, (fs, 1)))  # rows of the flattened (fs, n) squares
        self._terms = np.empty(nterm)
        self._comfort_weighted = rew["weighting"] == "Wk"
        if self._filter is not None:
            self._fbuf = np.zeros(fs + self._filter.order)
            self._fout = np.empty_like(self._fbuf)
        self._w_comfort = rew["body_accel"] / fs
        self._w_travel_soft = rew["travel"] / (nc * fs) if soft > 0 else 0.0
        self._w_power = rew["power"] / (nc * fs) if self._z_rate is not None else 0.0
        self._w_rate = rew["action_rate"] / nc
        self._a_prev = np.zeros(nc)
        self._penalty = cfg.limits["penalty"]
        self._terminate_on_strike = cfg.limits["terminate"]
        self._x_stop = x_stop
        self._zrow0 = np.empty(n)

    def _build_observation(self, first: int) -> list:
        """Observation layout; returns the Z columns of its sensor signals (numbered from ``first``)."""
        cfg, p, nc = self.config, self._p, self.nc
        x_stop = cfg.limits["bump_stop"]
        names, units, cols, parts, sensor_pos = [], [], [], [], []
        pos = 0
        self._state_scale = None
        sensor_signals = {
            "body_accel": (p.s_body_accel, _SCALE["body_accel"], GRAVITY, "m/s^2"),
            "body_vel": (p.s_body_vel, _SCALE["body_vel"], 0.0, "m/s"),
            "travel": (p.s_length, 1.0 / x_stop, None, "m"),
            "travel_rate": (p.s_travel_rate, _SCALE["travel_rate"], 0.0, "m/s"),
            "wheel_accel": (p.s_wheel_accel, _SCALE["wheel_accel"], GRAVITY, "m/s^2"),
        }
        for signal in cfg.observation["signals"]:
            if signal in sensor_signals:
                adr, scale, offset, unit = sensor_signals[signal]
                for j, c in enumerate(self.corners):
                    cols.append((int(adr[j]), scale, p.length_eq[j] if offset is None else offset))
                    sensor_pos.append(pos)
                    names.append(element(signal, c))
                    units.append((unit, scale))
                    pos += 1
            elif signal == "weighted_accel":
                order = self._filter.order
                parts.append(("wfilter", slice(pos, pos + order)))
                names += [f"weighted_accel_state{i}" for i in range(order)]
                units += [("-", _SCALE["weighted_accel"])] * order
                self._wf_T = self._filter.input_normal * _SCALE["weighted_accel"]
                pos += order
            elif signal == "speed":
                parts.append(("speed", slice(pos, pos + 1)))
                names.append("speed")
                units.append(("m/s", _SCALE["speed"]))
                pos += 1
            elif signal == "action":
                parts.append(("action", slice(pos, pos + nc)))
                names += [element("action", c) for c in self.corners]
                units += [("-", 1.0)] * nc
                pos += nc
            elif signal == "state":
                nq = len(p.coordinates)
                parts.append(("state", slice(pos, pos + 2 * nq + nc)))
                for name in p.coordinates:
                    names.append(name)
                    units.append(("rad" if name in ("pitch", "roll") else "m", _SCALE["position"]))
                for name in p.coordinates:
                    names.append(f"{name}_rate")
                    units.append(("rad/s" if name in ("pitch", "roll") else "m/s", _SCALE["velocity"]))
                names += [element("road", c) for c in self.corners]
                units += [("m", _SCALE["road"])] * nc
                self._state_idx = np.concatenate([p.state_q, p.state_v])
                self._state_off = np.concatenate([p.q_eq, np.zeros(nq)])
                self._state_scale = np.concatenate([[_SCALE["position"]] * nq, [_SCALE["velocity"]] * nq])
                self._state_slice = slice(pos, pos + 2 * nq)
                self._road_slice = slice(pos + 2 * nq, pos + 2 * nq + nc)
                pos += 2 * nq + nc
        npv = cfg.observation["preview_points"]
        if npv:
            parts.append(("preview", slice(pos, pos + nc * npv)))
            for c in self.corners:
                for j in range(1, npv + 1):
                    names.append(element(f"preview{j}", c))
                    units.append(("m", _SCALE["road"]))
            pos += nc * npv
        self._nobs = pos
        self.observation_names = tuple(names)
        self.observation_units = tuple(units)
        self._obs_parts = parts
        self._obs_sensor_pos = _columns(sensor_pos) if sensor_pos else None
        self._obs_direct = not parts  # every entry a sensor signal, in order: the observation is a Z row
        self._obs_raw = np.zeros(pos)
        self._clip = cfg.observation["clip"]
        self._last_obs = np.zeros(pos, dtype=np.float32)
        return cols

    # --------------------------------------------------------------------------------------------- episodes
    def _draw_episode(self, options: dict):
        """Road seed, class, speed and vehicle factors of the next episode.

        The road seed comes from the environment's seeded RNG (or the ``road_seeds`` list, in turn); the road's
        class and speed are drawn from the road seed's own stream, so a road seed fixes the whole road (a held-out
        evaluation road is the same in every evaluation). Vehicle factors come from the environment's RNG.
        """
        cfg, rng = self.config, self.np_random
        road_cfg = cfg.road
        if self.road_seeds is None:
            road_seed = int(rng.integers(TRAIN_ROAD_SEEDS))
        else:
            road_seed = self.road_seeds[self._episode_count % len(self.road_seeds)]
        factors = {k: float(rng.uniform(1 - r, 1 + r)) for k, r in cfg.vehicle["randomize"].items()}
        road_seed = options.get("road_seed", road_seed)
        if isinstance(road_seed, bool) or not isinstance(road_seed, (int, np.integer)) or road_seed < 0:
            raise ParameterError(f"options['road_seed'] must be an int >= 0, got {road_seed!r}")
        road_seed = int(road_seed)
        draw = np.random.default_rng([road_seed, _CLASS_SPEED_STREAM])
        classes = road_cfg["classes"]
        road_class = classes[int(draw.integers(len(classes)))]
        low, high = road_cfg["speed"]
        speed = float(draw.uniform(low, high)) if high > low else low
        road_class = options.get("road_class", road_class)
        if road_class not in _ROAD_CLASSES:
            raise ParameterError(f"options['road_class'] must be an ISO 8608 class {list(_ROAD_CLASSES)}, "
                                 f"got {road_class!r}")
        speed = options.get("speed", speed)
        if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not (speed > 0 and math.isfinite(speed)):
            raise ParameterError(f"options['speed'] must be a finite number > 0 m/s, got {speed!r}")
        return road_class, float(speed), road_seed, factors

    def _randomized_vehicle(self, factors: dict):
        base = self._base_vehicle
        if not factors:
            return base
        corner_keys = {"mu", "ks", "cs", "kt", "ct"}
        top = {}
        for f in dataclasses.fields(base):
            value = getattr(base, f.name)
            if f.name in factors and isinstance(value, (int, float)):
                top[f.name] = value * factors[f.name]
            elif hasattr(value, "mu") and hasattr(value, "kt"):  # a Corner: scale its fields together
                scaled = {k: getattr(value, k) * factors[k] for k in corner_keys & factors.keys()}
                if scaled:
                    top[f.name] = dataclasses.replace(value, **scaled)
        return dataclasses.replace(base, **top)

    def _make_road(self, road_class: str, speed: float, road_seed: int):
        """The episode's road: an ISO 8608 realization (one or two tracks) with the spec's random events."""
        cfg = self.config
        road_cfg = cfg.road
        dx = road_cfg["dx"]
        reach = speed * cfg.timing["episode_seconds"] + cfg.observation["preview_distance"] + _ROAD_MARGIN
        count = max(2, int(math.ceil(reach / dx)))
        rng = np.random.default_rng(road_seed)
        psd = _roads.RoadPSD.iso8608(road_class)
        two_tracks = len({c.track for c in self._p.layout.corners}) > 1
        tracks = None
        if two_tracks:
            tracks = road_cfg["tracks"]
            if tracks == "coherence":
                width = float(np.ptp([c.y for c in self._p.layout.corners]))
                tracks = lambda n: _roads.coherence_model(n, track_width=width)  # noqa: E731
        lo, hi = road_cfg["band"]
        profile = psd.sample(count * dx, dx, rng, tracks=tracks, n_min=lo, n_max=hi)
        # level each track at its start, so the car starts in equilibrium on the road (no initial step)
        right = None if profile.z_right is None else profile.z_right - profile.z_right[0]
        profile = _roads.Profile(profile.x, profile.z - profile.z[0], right)
        events = []
        for ev in cfg.events:
            draw = lambda span: float(rng.uniform(*span)) if span[1] > span[0] else span[0]  # noqa: E731
            present = rng.uniform() < ev.probability
            amplitude, length, start = draw(ev.amplitude), draw(ev.length), draw(ev.start)
            if present:
                events.append(getattr(_roads, ev.type)(amplitude, length, start))
        if events:
            profile = _roads.compose(profile, *events)
        return profile

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode on a new road (class, speed and realization drawn from the seeded RNG).

        Args:
            seed: Seeds the environment's RNG (Gymnasium semantics).
            options: Optional ``road_class``, ``speed`` [m/s], ``road_seed`` and ``road`` (a road of
                :class:`vv_mujoco.Simulator` replacing the random one).

        Returns:
            ``(observation, info)``; ``info`` has ``road_class``, ``speed`` and ``road_seed``.
        """
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"road_class", "speed", "road_seed", "road"}
        if unknown:
            raise ParameterError(f"reset options must be among ['road', 'road_class', 'road_seed', 'speed'], got "
                                 f"{sorted(unknown)}")
        road_class, speed, road_seed, factors = self._draw_episode(options)
        self._episode_count += 1
        if factors:
            self._setup_plant(self._randomized_vehicle(factors))
        road = options["road"] if "road" in options else self._make_road(road_class, speed, road_seed)
        if "road" in options:
            road_class, road_seed = None, None
        self.road, self.speed = road, speed
        self._episode_info = {"road_class": road_class, "speed": speed, "road_seed": road_seed}
        p, fs, nctl = self._p, self.frame_skip, self.max_episode_steps
        sim = p.sim
        sim.road, sim.speed = RoadInput(road), Speed(speed)
        nstep = fs * nctl
        z, rate = sim.road_inputs(p.plant, sim.road, nstep)
        self._z_mid, self._rate_mid = z, rate
        self._ctrl[0] = p.plant.tire_controls(z, rate)
        t_ctl = np.arange(nctl + 1) * self.dt
        if self._state_scale is not None:
            self._z_now = sim.road.at(p.layout, sim.speed, t_ctl)[0] * _SCALE["road"]
        npv = self.config.observation["preview_points"]
        if npv:
            self._preview = self._preview_heights(sim, t_ctl, npv) * _SCALE["road"]
        mujoco.mj_setState(p.model, self.data, p.plant.initial_state, _STATE)
        self.data.ctrl[:] = self._ctrl[0, 0]
        mujoco.mj_forward(p.model, self.data)
        if self._filter is not None:
            self._fbuf[:] = 0.0
        self._k = 0
        self._a[:] = 0.0
        self._return = 0.0
        self._strikes = 0
        self._needs_reset = False
        self._scene_stale = True
        np.dot(self.data.sensordata, self._M, out=self._zrow0)
        obs = self._observe(self._zrow0[self._nz:], self._x0[0])
        self._last_obs = obs
        return obs.copy(), dict(self._episode_info)

    def _preview_heights(self, sim, t_ctl, npv) -> np.ndarray:
        """Road heights ahead of each corner relative to the road under it, (nctl + 1, nc * npv)."""
        layout = self._p.layout
        s = distances(layout, sim.speed, t_ctl)
        ahead = self.config.observation["preview_distance"] * np.arange(1, npv + 1) / npv
        out = np.empty((t_ctl.size, self.nc, npv))
        for j, c in enumerate(layout.corners):
            track = c.track
            here, _ = sim.road.sample(track, s[:, j])
            there, _ = sim.road.sample(track, s[:, j, None] + ahead[None, :])
            out[:, j, :] = there - here[:, None]
        return out.reshape(t_ctl.size, self.nc * npv)

    # --------------------------------------------------------------------------------------------- stepping
    def step(self, action):
        """Advance one control period with ``action`` in [-1, 1] per corner (clipped).

        Returns:
            ``(observation, reward, terminated, truncated, info)``; see the class docstring.
        """
        if self._needs_reset:
            raise gym.error.ResetNeeded("call reset() before step() (the episode has ended)")
        if self._w_rate:
            self._a_prev[:] = self._a
        a = _clip(action, -1.0, 1.0, out=self._a)
        chunk = self._chunks[self._k]
        if self._act_fancy:
            chunk[1][0, :, self._act_cols] = a * self._cmd_gain + (0.0 if self._cmd_offset is None
                                                                   else self._cmd_offset)
        else:
            act = chunk[4]
            np.multiply(a, self._cmd_gain, out=act)
            if self._cmd_offset is not None:
                act += self._cmd_offset
        return self._advance(chunk)

    def step_command(self, command):
        """Advance one control period with a physical command, bypassing the float32 action.

        Args:
            command: Active forces [N] per corner (clipped to +-force_limit), or semi-active damping coefficients
                [N s/m] per corner (clipped to [c_min, c_max]).

        Returns:
            As :meth:`step`.
        """
        if self._needs_reset:
            raise gym.error.ResetNeeded("call reset() before step() (the episode has ended)")
        u = np.array(command, dtype=np.float64).reshape(self.nc)
        self._a_prev[:] = self._a
        if self.active:
            u = np.clip(u, -self._force_limit, self._force_limit)
            self._a[:] = u / self._force_limit
            ctrl = u
        else:
            u = np.clip(u, self._c_min, self._c_max)
            self._a[:] = 2.0 * (u - self._c_min) / (self._c_max - self._c_min) - 1.0
            ctrl = u - self._p.cs
        chunk = self._chunks[self._k]
        chunk[1][0, :, self._act_cols] = ctrl
        return self._advance(chunk)

    def _advance(self, chunk):
        init, ctrl, states, sensors, _, S, last_state = chunk
        fs = self.frame_skip
        self._roll.rollout_.rollout(self._models, self._datas, fs, _CTRL, init, None, ctrl, states, sensors, None)
        self._k += 1
        Z, Zsq, terms = self._Z, self._Zsq, self._terms
        np.dot(S, self._M, out=Z)
        np.multiply(Z, Z, out=Zsq)
        np.dot(self._Zflat, self._G, out=terms)
        if self._filter is not None:
            fb, fout = self._fbuf, self._fout
            fb[:fs] = Z[:, 0]
            np.dot(self._filter.matrix, fb, out=fout)
            fb[fs:] = fout[fs:]
        if self._comfort_weighted:
            y = fout[:fs]
            accel_sq = float(np.dot(y, y))
            terms[0] = self._w_comfort * accel_sq
        else:
            accel_sq = float(Zsq[:, 0].sum())
        travel_sq = float(self._ztravel_sq.max())
        if self._soft > 0.0:
            e = np.maximum(np.abs(Z[:, self._z_travel]) - self._soft, 0.0) / (1.0 - self._soft)
            terms[3] = self._w_travel_soft * float(np.sum(e * e))
        if self._w_power:
            terms[6] = self._w_power * float(np.abs(Z[:, self._z_force] * Z[:, self._z_rate]).sum())
        c0, c1, c2, c3, c4, c5, c6, c7, everything = terms.tolist()
        if self._w_rate:
            da = self._a - self._a_prev
            c7 = self._w_rate * float(np.dot(da, da))
        w0, w1, w2 = self._warnings
        bad = w0.number + w1.number + w2.number
        diverged = not (everything < _DIVERGED) or bad != self._bad
        self._bad = bad
        strike = travel_sq > 1.0
        penalty = 0.0
        terminated = False
        if strike or diverged:
            terminated = diverged or self._terminate_on_strike
            self._strikes += 1
            penalty = self._penalty * (1 + self.max_episode_steps - self._k if terminated else 1)
        truncated = self._k >= self.max_episode_steps and not terminated
        if diverged:
            c0 = c1 = c2 = c3 = c4 = c5 = c6 = c7 = accel_sq = 0.0
            travel_sq = math.inf
            obs = self._last_obs
        else:
            obs = self._observe(self._zrow_obs, last_state)
            self._last_obs = obs
        info = {"reward_comfort": -c0, "reward_pitch": -c1, "reward_roll": -c2, "reward_travel": -c3,
                "reward_tire_load": -c4, "reward_force": -c5, "reward_power": -c6, "reward_action_rate": -c7,
                "reward_penalty": -penalty,
                "accel_rms_step": math.sqrt(accel_sq / fs), "travel_max": math.sqrt(travel_sq) * self._x_stop,
                "bump_stop_strike": strike, "diverged": diverged}
        reward = -c0 - c1 - c2 - c3 - c4 - c5 - c6 - c7 - penalty
        self._return += reward
        if terminated or truncated:
            self._needs_reset = True
            info["episode_metrics"] = self.episode_summary(diverged)
        return obs.copy() if diverged else obs, reward, terminated, truncated, info

    def _observe(self, zrow: np.ndarray, state_row: np.ndarray) -> np.ndarray:
        """A new scaled, clipped observation from the sensor signals ``zrow`` and the state at the control instant;
        the last finite observation if any entry is not finite."""
        out = np.empty(self._nobs, dtype=np.float32)
        if self._obs_direct:
            _clip(zrow, -self._clip, self._clip, out=out)
            return out
        raw = self._obs_raw
        if self._obs_sensor_pos is not None:
            raw[self._obs_sensor_pos] = zrow
        k = self._k
        for kind, sl in self._obs_parts:
            if kind == "speed":
                raw[sl] = self.speed * _SCALE["speed"]
            elif kind == "action":
                raw[sl] = self._a
            elif kind == "wfilter":
                np.dot(self._wf_T, self._fbuf[self.frame_skip:], out=raw[sl])
            elif kind == "state":
                raw[self._state_slice] = (state_row[self._state_idx] - self._state_off) * self._state_scale
                raw[self._road_slice] = self._z_now[k]
            else:
                raw[sl] = self._preview[k]
        if not np.isfinite(raw).all():
            return self._last_obs.copy()
        _clip(raw, -self._clip, self._clip, out=out)
        return out

    def episode_summary(self, diverged: bool = False) -> dict:
        """The episode so far: its road, steps, bump-stop strikes, return and, unless it diverged, its
        :func:`vv_mujoco.metrics.ride_metrics` (``info["episode_metrics"]`` at episode end)."""
        out = dict(self._episode_info)
        out.update(steps=self._k, bump_stop_strikes=self._strikes, diverged=bool(diverged), reward=self._return)
        if not self.episode_metrics or diverged:
            return out
        try:
            out.update(ride_metrics(self.trajectory(), travel_limit=self.config.limits["bump_stop"]))
        except (SimulationError, ParameterError):  # a diverged record has no meaningful metrics
            pass
        return out

    # --------------------------------------------------------------------------------------------- access
    def trajectory(self):
        """The current episode so far as a :class:`vv_mujoco.sim.Trajectory` at the physics rate.

        It is what :meth:`vv_mujoco.Simulator.run` records for the same road, speed, timestep and commands.

        Raises:
            SimulationError: If the record diverged.
        """
        n = self._k * self.frame_skip
        if n == 0:
            raise ParameterError("trajectory() needs at least one step after reset()")
        p = self._p
        return p.sim.trajectory_from(p.plant, p.sim.road, self._states[0, :n], self._sensors[0, :n], n)

    def vehicle_state(self) -> VehicleState:
        """A :class:`vv_mujoco.VehicleState` of the current state, as ``Simulator.run`` gives controllers.

        Its ``road`` and ``road_rate`` are the tire inputs of the next physics step (mid-step), like the
        Simulator's.
        """
        m, d = self.model, self.data
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        i = min(self._k * self.frame_skip, self._z_mid.shape[0] - 1)
        state = self._state_view
        state.road, state.road_rate = self._z_mid[i], self._rate_mid[i]
        return state

    @property
    def time(self) -> float:
        """Simulated time of the episode [s]."""
        return float(self.data.time)

    # --------------------------------------------------------------------------------------------- rendering
    def render(self):
        """An RGB frame (height, width, 3) uint8 of the current state, the road drawn as height fields."""
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode None; pass render_mode='rgb_array' to make()")
            return None
        if self.road is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        from ..render import RoadScene

        p = self._p
        if self._scene is None or self._scene_stale:
            if self._scene is not None:
                self._scene.close()
            reach = self.speed * self.config.timing["episode_seconds"] + _ROAD_MARGIN
            camera = self._camera or ("chase" if self.nc > 1 else "side")
            self._scene = RoadScene(p.vehicle, RoadInput(self.road), reach, timestep=self.physics_dt,
                                    width=self.width, height=self.height, camera=camera)
            self._scene_stale = False
        t = self._k * self.dt
        s = distances(p.layout, p.sim.speed, t)[0]
        road = p.sim.road.at(p.layout, p.sim.speed, t)[0][0]
        return self._scene.draw(p.plant, self.data.qpos, s, road)

    def close(self):
        if self._scene is not None:
            self._scene.close()
            self._scene = None

    # --------------------------------------------------------------------------------------------- pickling
    def __getstate__(self):
        state = self.__dict__.copy()
        for key in ("_roll", "_scene", "_warnings", "_models", "_datas", "_state_view", "_chunks", "_Zflat",
                    "_ztravel_sq", "_zrow_obs"):
            state.pop(key, None)
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._roll = mujoco.rollout.Rollout(nthread=0)
        self._scene = None
        self._build_views()
