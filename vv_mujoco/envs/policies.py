"""Policies for the suspension environments: model-based controllers of :mod:`vv_mujoco.control` and saved
stable-baselines3 models, behind one interface, plus the zero-order hold that makes a :class:`vv_mujoco.Simulator`
run see a controller exactly as an environment does.

A policy is an object with ``step(env, obs)``, which advances the environment one control step and returns what
``env.step`` returns; :func:`run_episode` runs one. Model-based controllers read the exact
:meth:`SuspensionEnv.vehicle_state <vv_mujoco.envs.suspension.SuspensionEnv.vehicle_state>` and command physical
forces or damping through ``step_command`` (float64, no action quantization); learned policies map observations to
actions.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .._checks import ParameterError

__all__ = ["ZeroOrderHold", "ControllerPolicy", "SB3Policy", "make_policy", "as_policy", "run_episode",
           "MODEL_POLICIES", "DEFAULT_SKYHOOK", "SEMI_ACTIVE_RANGE", "PreviewPolicy", "load_sb3", "training_overrides"]

MODEL_POLICIES = ("passive", "skyhook", "lqr", "preview_lqr", "clipped_optimal")
"""Names of the model-based policies of :func:`make_policy`."""

SEMI_ACTIVE_RANGE = (0.2, 2.7)
"""Damping range of the ``clipped_optimal`` policy on an active environment, over each corner's passive ``cs`` [-]
(300-4050 N s/m on the passenger quarter car, about the range of ``QuarterCarSemiActive-v0``)."""

DEFAULT_SKYHOOK = 8.0
"""Skyhook damping per unit of the sprung mass over each corner [N s/m per kg] (3 kN s/m for the 375 kg passenger
quarter car, about critical damping of its body mode)."""


class ZeroOrderHold:
    """Hold a controller's output for ``every`` calls: what an environment does at its control rate.

    :class:`vv_mujoco.Simulator` calls its controller at every physics step; wrapped, the controller is evaluated
    at steps 0, every, 2 every, ... and its output held in between, so a Simulator run with the environment's
    timestep reproduces an environment episode exactly.

    Parameters
    ----------
    controller : callable
        ``controller(t, state) -> forces``.
    every : int
        Physics steps per control period (the environment's ``frame_skip``), >= 1.
    clip : float, optional
        Clip the held force to +-clip [N] (the environment's ``force_limit``).
    """

    def __init__(self, controller, every: int, *, clip: float | None = None):
        if not isinstance(every, (int, np.integer)) or every < 1:
            raise ParameterError(f"every must be an int >= 1 (physics steps per control period), got {every!r}")
        self.controller, self.every, self.clip = controller, int(every), clip
        self._calls, self._held = 0, None

    def __call__(self, t, state):
        if self._calls % self.every == 0:
            u = np.asarray(self.controller(t, state), dtype=float)
            self._held = np.clip(u, -self.clip, self.clip) if self.clip is not None else u
        self._calls += 1
        return self._held


def _sprung_share(vehicle) -> np.ndarray:
    """Sprung mass carried by each corner [kg] (static spring loads over g)."""
    from ..linear import LinearModel
    from ..params import element
    from ..params import GRAVITY

    lm = LinearModel(vehicle)
    loads = lm.static_loads()
    return np.array([loads[element("spring", c)] / GRAVITY for c in lm.layout.corner_names])


class ControllerPolicy:
    """A controller of :mod:`vv_mujoco.control` driving an environment through ``step_command``.

    Active environments get the controller's forces [N]; semi-active ones its ``damping(t, state)`` [N s/m].
    """

    def __init__(self, controller, name: str = "controller"):
        self.controller, self.name = controller, name

    def command(self, env, obs):
        base = env.unwrapped
        state = base.vehicle_state()
        if base.active:
            return np.asarray(self.controller(base.time, state), dtype=float)
        if not hasattr(self.controller, "damping"):
            raise ParameterError(f"policy {self.name!r} has no damping(t, state) for a semi-active environment")
        return np.asarray(self.controller.damping(base.time, state), dtype=float)

    def step(self, env, obs):
        return env.unwrapped.step_command(self.command(env, obs))


class PreviewPolicy(ControllerPolicy):
    """:class:`vv_mujoco.control.PreviewLQR` over the environment's ``observation.preview_distance``, rebuilt for each
    episode's speed and road: it looks ahead on the episode's road over the window the preview observation covers
    (at :data:`~vv_mujoco.control.PREVIEW_POINTS` heights). One-corner cars (the quarter car)."""

    def __init__(self, weights=None):
        super().__init__(None, "preview_lqr")
        self.weights, self._episode = weights, None

    def command(self, env, obs):
        from ..control import PreviewLQR

        base = env.unwrapped
        if self._episode is not base.episode:
            self.controller = PreviewLQR(base.vehicle, self.weights, preview=base.config.observation.preview_distance,
                                         speed=base.speed, road=base.road)
            self._episode = base.episode
        return super().command(env, obs)


class _Passive:
    """Zero active force, or the passive damping ``cs`` of a semi-active damper."""

    def __init__(self, env):
        self.cs = env.unwrapped.passive_damping

    def __call__(self, t, state):
        return np.zeros(self.cs.size)

    def damping(self, t, state):
        return self.cs


def make_policy(name: str, env, **options):
    """A model-based policy for ``env``: one of :data:`MODEL_POLICIES`.

    ``skyhook``: :class:`vv_mujoco.control.Skyhook`, ``c_sky`` (default :data:`DEFAULT_SKYHOOK` x sprung mass per
    corner) in active mode, or the continuous semi-active mode within the environment's damping range. ``lqr``:
    :class:`vv_mujoco.control.LQR` with ``weights`` (default: the ``[reward.lq]`` weights of an ``lq`` reward, else
    :data:`vv_mujoco.control.DEFAULT_LQR_WEIGHTS`), active environments only. ``preview_lqr``: the same weights in
    :class:`vv_mujoco.control.PreviewLQR` over the spec's preview distance (:class:`PreviewPolicy`).
    ``clipped_optimal``: :class:`vv_mujoco.control.ClippedOptimal` following that LQR, within ``c_min`` and ``c_max``
    [N s/m] (default: the semi-active environment's range, or :data:`SEMI_ACTIVE_RANGE` times each corner's ``cs``
    on an active one).
    """
    from .. import control

    base = env.unwrapped
    vehicle = base.vehicle
    if name == "passive":
        return ControllerPolicy(_Passive(env), name)
    if name == "skyhook":
        _known_options(name, options, {"c_sky"})
        c_sky = options.get("c_sky", DEFAULT_SKYHOOK * _sprung_share(vehicle))
        if base.active:
            return ControllerPolicy(control.Skyhook(c_sky, vehicle=vehicle), name)
        act = base.config.actuator
        return ControllerPolicy(control.Skyhook(c_sky, mode="continuous", vehicle=vehicle, c_min=act.c_min,
                                                c_max=act.c_max), name)
    if name in ("lqr", "preview_lqr", "clipped_optimal"):
        _known_options(name, options, {"weights"} | ({"c_min", "c_max"} if name == "clipped_optimal" else set()))
        reward = base.config.reward
        weights = options.get("weights")
        if weights is None and reward.kind == "lq":
            weights = reward.lq
        if name == "clipped_optimal":
            act, cs = base.config.actuator, np.array([c.cs for c in vehicle.layout().corners])
            low, high = (act.c_min, act.c_max) if not base.active else (SEMI_ACTIVE_RANGE[0] * cs,
                                                                       SEMI_ACTIVE_RANGE[1] * cs)
            return ControllerPolicy(control.ClippedOptimal(control.LQR(vehicle, weights), vehicle,
                                                           options.get("c_min", low), options.get("c_max", high)), name)
        if not base.active:
            raise ParameterError(f"policy {name!r} needs an active actuator; this environment is semi-active")
        if name == "preview_lqr":
            if not base.config.observation.preview_points or base.nc != 1:
                raise ParameterError("policy 'preview_lqr' needs a one-corner car whose observation previews the road "
                                     f"(observation.preview_points > 0); {base.config.id} has {base.nc} corner(s) and "
                                     f"{base.config.observation.preview_points} preview points")
            return PreviewPolicy(weights)
        return ControllerPolicy(control.LQR(vehicle, weights), name)
    raise ParameterError(f"policy must be one of {list(MODEL_POLICIES)} or a path to a saved model (.zip), "
                         f"got {name!r}")


def _known_options(name: str, options: dict, known: set) -> None:
    unknown = sorted(set(options) - known)
    if unknown:
        raise ParameterError(f"policy {name!r} takes the options {sorted(known)}, got {unknown}")


def training_overrides(spec: str) -> dict:
    """The spec overrides a saved model was trained with (``overrides`` in the ``train.json`` beside it written by
    ``scripts/train.py``); empty for a model-based policy name or a model without that record."""
    import json

    meta = Path(spec).parent / "train.json"
    if spec in MODEL_POLICIES or not meta.is_file():
        return {}
    return json.loads(meta.read_text()).get("overrides") or {}


def _vecnormalize_files(path: Path) -> list[Path]:
    """Where the VecNormalize statistics of a saved model may be, most specific first: ``best_model.zip`` ->
    ``best_vecnormalize.pkl``; a checkpoint ``model_1000_steps.zip`` -> ``model_vecnormalize_1000_steps.pkl``
    (stable-baselines3's CheckpointCallback); then ``vecnormalize.pkl`` in the same folder."""
    stem = path.stem
    checkpoint = re.fullmatch(r"(.+)_(\d+)_steps", stem)
    own = (f"{checkpoint[1]}_vecnormalize_{checkpoint[2]}_steps.pkl" if checkpoint
           else stem.removesuffix("_model") + "_vecnormalize.pkl")
    return [path.parent / own, path.parent / "vecnormalize.pkl"]


def load_sb3(path):
    """Load a stable-baselines3 model saved by ``scripts/train.py`` and the VecNormalize statistics beside it.

    Returns ``(model, obs_rms_normalizer or None)``; the algorithm is read from ``train.json`` beside the zip, or
    tried in turn (SAC, TD3, PPO).
    """
    import json

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"saved model {str(path)!r} does not exist")
    try:
        import stable_baselines3 as sb3
    except ImportError as error:
        raise ParameterError("loading a saved policy needs stable-baselines3: pip install 'vv_mujoco[rl]'") from error
    algos = {"sac": sb3.SAC, "td3": sb3.TD3, "ppo": sb3.PPO}
    meta_file = path.parent / "train.json"
    order = list(algos)
    if meta_file.is_file():
        algo = json.loads(meta_file.read_text()).get("algo")
        if algo in algos:
            order = [algo]
    model, error = None, None
    for algo in order:
        try:
            model = algos[algo].load(str(path), device="cpu")
            break
        except Exception as exc:  # a zip of another algorithm
            error = exc
    if model is None:
        raise ParameterError(f"{path} is not a SAC, TD3 or PPO model saved by stable-baselines3 ({error})")
    norm = None
    for candidate in _vecnormalize_files(path):
        if candidate.is_file():
            import pickle

            with open(candidate, "rb") as handle:
                norm = pickle.load(handle)
            break
    return model, norm


class SB3Policy:
    """A stable-baselines3 policy, deterministic, with its VecNormalize observation statistics if any.

    ``SB3Policy(path)`` loads a saved model (:func:`load_sb3`); ``SB3Policy(model=..., norm=...)`` wraps one in memory.
    """

    def __init__(self, path=None, *, model=None, norm=None):
        if (path is None) == (model is None):
            raise ParameterError("SB3Policy takes either a saved model's path or a model, not both or neither")
        self.model, self.norm = load_sb3(path) if path is not None else (model, norm)
        self.name = str(path) if path is not None else type(model).__name__

    def step(self, env, obs):
        x = obs if self.norm is None else self.norm.normalize_obs(obs[None])[0]
        action, _ = self.model.predict(x, deterministic=True)
        return env.step(action)


def as_policy(spec: str, env):
    """A policy from a name of :data:`MODEL_POLICIES`, a path to a saved stable-baselines3 model (.zip) or to a
    :class:`~vv_mujoco.envs.ars.LinearPolicy` (.npz)."""
    if spec in MODEL_POLICIES:
        return make_policy(spec, env)
    if Path(spec).suffix == ".npz":
        from .ars import LinearPolicy

        return LinearPolicy.load(spec)
    return SB3Policy(spec)


def run_episode(env, policy, *, seed=None, options=None, steps: int | None = None, render_every: int = 0,
                progress=None):
    """Run one episode (or ``steps`` control steps) of ``policy`` and return ``(info, frames)``.

    ``info`` is the last step's info (``episode_metrics`` when the episode ended); ``frames`` holds
    ``env.render()`` every ``render_every`` steps (none when 0). ``progress(n)`` is called after every step.
    """
    obs, _ = env.reset(seed=seed, options=options)
    frames = []
    if render_every:
        frames.append(env.render())
    limit = steps if steps is not None else env.unwrapped.max_episode_steps
    info = {}
    for k in range(limit):
        obs, reward, terminated, truncated, info = policy.step(env, obs)
        if render_every and (k + 1) % render_every == 0:
            frames.append(env.render())
        if progress is not None:
            progress(1)
        if terminated or truncated:
            break
    if "episode_metrics" not in info:
        info = dict(info)
        info["episode_metrics"] = env.unwrapped.episode_summary()
    return info, frames
