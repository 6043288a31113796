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

The action maps linearly onto the actuators' ``ctrlrange`` (``+-force_limit``, or ``[c_min - cs, c_max - cs]``),
so the bounds come from the model; actions outside [-1, 1] are clipped. An action of another shape raises
``ValueError``, a non-finite one :class:`~vv_mujoco.ParameterError` (MuJoCo would zero every control, the road
input included, and go on). The action is held over the control period (zero-order hold).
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

With ``reward.kind = "lq"`` (the ``...ActiveLQ*-v0`` ids) the terms are instead those of the LQR's quadratic cost per
physics step, summed over the corners (:mod:`vv_mujoco.envs.reward`), and the task's optimum is known
(:func:`vv_mujoco.envs.optimum.lq_optimum`; :mod:`vv_mujoco.envs.benchmark` scores policies against it).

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
when ``limits.terminate``, and always on divergence (a non-finite state, one beyond
:data:`vv_mujoco.plant.DIVERGED` from equilibrium, or MuJoCo's reset after a bad position,
velocity or acceleration reset); the observation returned is then the last finite one. At episode end
``info["episode_metrics"]`` holds :func:`vv_mujoco.metrics.ride_metrics` of the whole episode at the physics rate
(travel use against the bump stop; omitted after a divergence), plus the episode's road class, speed, road seed,
steps, bump-stop strikes and return.

## Arguments

| argument | default | meaning |
|---|---|---|
| ``spec`` | ``"quarter_car_active"`` | spec file path, shipped spec name, dict or :class:`EnvConfig` |
| ``render_mode`` | None | ``"rgb_array"``: offscreen frames (without a display ``import vv_mujoco`` picks EGL or OSMesa) |
| ``road_seeds`` | None | None: each episode draws its road seed from ``[0, TRAIN_ROAD_SEEDS)``; a sequence: episodes use these seeds in turn (held-out evaluation roads are seeds >= ``TRAIN_ROAD_SEEDS``) |
| ``overrides`` | None | spec tables merged before validation, e.g. ``{"road": {"classes": ["B"]}}`` |
| ``width``, ``height`` | 480, 360 | frame size [pixels] (at most 640 x 480) |
| ``camera`` | None | ``"chase"`` (cars with several corners) or ``"side"``; default chase if present |
| ``episode_metrics`` | True | compute ``info["episode_metrics"]`` at episode end |

Randomization: each episode's road seed comes from the seeded RNG (or ``road_seeds``); the road seed alone fixes the
road: its ISO 8608 class (drawn from ``road.classes``), speed (uniform in ``road.speed``), realization and events.
Vehicle factors (``vehicle.randomize``) come from the environment's RNG. ``reset(options=...)`` accepts
``road_seed`` (int >= 0), ``road_class`` (A-H), ``speed`` [m/s] in (0, 100] (overriding the seed's) and ``road``
(any road of :class:`vv_mujoco.Simulator`, replacing the random one); anything else is refused, naming the range.

## Version History

* v0: initial version.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .._checks import ParameterError
from ..plant import VehicleState
from ..roads.input import RoadInput, Speed, distances
from .core import Cars
from .episodes import ROAD_MARGIN
from .reward import TERMS
from .spec import load_spec

__all__ = ["SuspensionEnv", "REWARD_TERMS", "UnitBox"]

REWARD_TERMS = TERMS
"""Names of the reward terms; ``info["reward_<term>"]`` holds each, and the reward is their sum."""


class UnitBox(spaces.Box):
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


_INFO_KEYS = tuple(f"reward_{name}" for name in TERMS)


def step_info(outcome: dict, values: dict, i: int) -> dict:
    """The info dict of car ``i`` (a row) of a :meth:`Cars.advance` outcome and its :meth:`Cars.step_values`."""
    info = dict(zip(_INFO_KEYS, (-outcome["terms"][i]).tolist()))
    info.update(accel_rms_step=float(values["accel_rms_step"][i]), travel_max=float(values["travel_max"][i]),
                bump_stop_strike=bool(outcome["strike"][i]), diverged=bool(outcome["diverged"][i]))
    return info


def check_action(action, shape: tuple) -> np.ndarray:
    """``action`` as a float array of ``shape``: ValueError for another shape, ParameterError unless finite."""
    a = np.asarray(action, dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"expected action shape {shape}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ParameterError(f"actions must be finite, got {a} (MuJoCo would zero every control, the road input "
                             "included, and go on)")
    return a


class SuspensionEnv(gym.Env):
    __doc__ = __doc__

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, spec="quarter_car_active", *, render_mode: str | None = None, road_seeds=None,
                 overrides: dict | None = None, width: int = 480, height: int = 360, camera: str | None = None,
                 episode_metrics: bool = True):
        self.config = cfg = load_spec(spec, overrides=overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ParameterError(f"render_mode must be None or one of {self.metadata['render_modes']}, "
                                 f"got {render_mode!r}")
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": cfg.timing.control_hz}
        self.width, self.height, self._camera = int(width), int(height), camera
        if road_seeds is not None:
            road_seeds = [int(s) for s in road_seeds]
            if not road_seeds or min(road_seeds) < 0:
                raise ParameterError(f"road_seeds must be a non-empty sequence of ints >= 0, got {road_seeds!r}")
        self.road_seeds = road_seeds
        self.cars = Cars(cfg, 1, episode_metrics=episode_metrics)
        self.frame_skip, self.physics_dt, self.dt = cfg.frame_skip, cfg.physics_dt, cfg.control_dt
        self.max_episode_steps = cfg.max_episode_steps
        self.active = cfg.actuator.active
        self.corners, self.nc = self.cars.corners, self.cars.nc
        self.observation_names = self.cars.observation.names
        self.observation_units = self.cars.observation.units
        self.action_space = UnitBox(-1.0, 1.0, (self.nc,), np.float32)
        self.observation_space = spaces.Box(-cfg.observation.clip, cfg.observation.clip, (self.cars.observation.size,),
                                            np.float32)
        self._episode_count = 0
        self._needs_reset = True
        self._scene = None
        self._view = self._road_input = None

    @property
    def plant(self):
        """The current episode's :class:`~vv_mujoco.plant.Plant` (a new one per episode with vehicle randomization)."""
        return self.cars.plants[0]

    @property
    def vehicle(self):
        """The current episode's parameter object."""
        return self.plant.vehicle

    @property
    def model(self):
        return self.plant.model

    @property
    def passive_damping(self) -> np.ndarray:
        """Each corner's passive damping ``cs`` [N s/m] (the semi-active command of the passive car)."""
        return np.array([c.cs if c.has_wheel else 0.0 for c in self.plant.layout.corners])

    @property
    def episode(self):
        """The current :class:`~vv_mujoco.envs.episodes.Episode` (road, speed, seed)."""
        return self.cars.episodes[0]

    @property
    def road(self):
        return None if self.episode is None else self.episode.road

    @property
    def speed(self):
        return None if self.episode is None else self.episode.speed

    @property
    def time(self) -> float:
        """Simulated time of the episode [s]."""
        return float(self.cars.k[0] * self.dt)

    # --------------------------------------------------------------------------------------------- episodes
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
        road_seed = None if self.road_seeds is None else self.road_seeds[self._episode_count % len(self.road_seeds)]
        obs, info = self.cars.reset(0, self.np_random, road_seed, options)
        self._episode_count += 1
        self._needs_reset = False
        self._close_scene()
        return obs.copy(), dict(info)

    def step(self, action):
        """Advance one control period with ``action`` in [-1, 1] per corner (clipped).

        Returns:
            ``(observation, reward, terminated, truncated, info)``; see the class docstring.

        Raises:
            ValueError: If the action's shape is not ``(n_corners,)``.
            ParameterError: If the action is not finite.
        """
        a = check_action(action, self.action_space.shape)
        return self._advance(self.cars.commands(a[None]))

    def step_command(self, command):
        """Advance one control period with a physical command, bypassing the float32 action.

        Args:
            command: Active forces [N] per corner (clipped to +-force_limit), or semi-active damping coefficients
                [N s/m] per corner (clipped to [c_min, c_max]).

        Returns:
            As :meth:`step`.
        """
        u = np.asarray(command, dtype=float)
        u = check_action(u if u.shape == (self.nc,) else np.broadcast_to(u, (self.nc,)), (self.nc,))
        return self._advance(self.cars.controls_of(u[None]))

    def _advance(self, controls):
        if self._needs_reset:
            raise gym.error.ResetNeeded("call reset() before step() (the episode has ended)")
        outcome = self.cars.advance(controls)
        info = step_info(outcome, self.cars.step_values(outcome), 0)
        reward = float(outcome["reward"][0])
        terminated, truncated = bool(outcome["terminated"][0]), bool(outcome["truncated"][0])
        if terminated or truncated:
            self._needs_reset = True
            info["episode_metrics"] = self.cars.summary(0, bool(outcome["diverged"][0]))
        return self.cars.obs[0].copy(), reward, terminated, truncated, info

    def episode_summary(self, diverged: bool = False) -> dict:
        """The episode so far: its road, steps, bump-stop strikes, return and, unless it diverged, its
        :func:`vv_mujoco.metrics.ride_metrics` (``info["episode_metrics"]`` at episode end)."""
        return self.cars.summary(0, diverged)

    # --------------------------------------------------------------------------------------------- access
    def trajectory(self):
        """The current episode so far as a :class:`vv_mujoco.trajectory.Trajectory` at the physics rate.

        It is what :meth:`vv_mujoco.Simulator.run` records for the same road, speed, timestep and commands.

        Raises:
            SimulationError: If the record diverged.
        """
        return self.cars.trajectory(0)

    def vehicle_state(self) -> VehicleState:
        """A :class:`vv_mujoco.VehicleState` of the current state, as ``Simulator.run`` gives controllers.

        Its ``road`` and ``road_rate`` are the tire inputs of the next physics step (mid-step), like the
        Simulator's.
        """
        plant, k = self.plant, int(self.cars.k[0])
        if self._view is None or self._view[0] is not plant:
            self._view = (plant, VehicleState(plant, plant.make_data()))
        view = self._view[1]
        plant.set_state(view.data, self.cars.state(0))
        i = min(k * self.frame_skip, self.cars.nstep - 1)
        t = (i + 0.5) * self.physics_dt
        if self._road_input is None or self._road_input[0] is not self.road:
            self._road_input = (self.road, RoadInput(self.road))  # once per episode: it validates the road
        z, rate = self._road_input[1].at(plant.layout, Speed(self.speed), t)
        view.road, view.road_rate = z[0], rate[0]
        return view

    # --------------------------------------------------------------------------------------------- rendering
    def render(self):
        """An RGB frame (height, width, 3) uint8 of the current state, the road drawn as height fields."""
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode None; pass render_mode='rgb_array' to make()")
            return None
        if self.episode is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        from ..render import RoadScene

        plant, k = self.plant, int(self.cars.k[0])
        if self._scene is None:
            reach = self.speed * self.config.timing.episode_seconds + ROAD_MARGIN
            camera = self._camera or ("chase" if self.nc > 1 else "side")
            self._scene = RoadScene(plant.vehicle, RoadInput(self.road), reach, timestep=self.physics_dt,
                                    width=self.width, height=self.height, camera=camera)
        qpos = self.cars.state(0)[1:1 + plant.model.nq]
        t = k * self.dt
        s = distances(plant.layout, Speed(self.speed), t)[0]
        road = RoadInput(self.road).at(plant.layout, Speed(self.speed), t)[0][0]
        return self._scene.draw(plant, qpos, s, road)

    def _close_scene(self):
        if self._scene is not None:
            self._scene.close()
            self._scene = None

    def close(self):
        self._close_scene()
        self.cars.close()

    # --------------------------------------------------------------------------------------------- pickling
    def __getstate__(self):
        state = self.__dict__.copy()
        state["_scene"] = state["_view"] = state["_road_input"] = None
        return state
