"""Augmented random search (ARS) of a linear policy, on the native vector environment.

Mania, Guy & Recht (2018), "Simple random search of static linear policies is competitive for reinforcement
learning", NeurIPS 31, Algorithm 2 (V2-t): a linear policy ``a = clip(W (o - mu) / sigma, -1, 1)`` of the
observation ``o``, normalized by the mean ``mu`` and standard deviation ``sigma`` of every observation seen in
training so far, is perturbed along ``N`` random directions ``delta_k`` (standard normal matrices) both ways, and
updated by

.. math::  W \\leftarrow W + \\frac{\\alpha}{b\\,\\sigma_R} \\sum_{k \\in \\mathrm{top}\\,b}
           \\left[r(W + \\nu\\delta_k) - r(W - \\nu\\delta_k)\\right] \\delta_k

over the ``b`` directions with the largest ``max(r+, r-)``, with ``r`` an episode's return and ``sigma_R`` the
standard deviation of the ``2 b`` returns used; ``mu`` and ``sigma`` are updated after each iteration with the
observations of its episodes (starting from one episode of the passive car). One iteration is one episode of
``2 N`` cars of :func:`vv_mujoco.make_vec`, all on the same training road (common random numbers): an episode's
return scales with the road's class and speed over more than a decade, and on one road the differences
``r+ - r-`` carry none of that. The policy learns from the returns alone (model-free); no twin or gradient is used.

A linear policy can be optimal on the full-state ``lq`` tasks (``reward.kind = "lq"``): their optimum, the LQR of
the twin, is linear in the state their observation holds and the same at every speed. With preview it is not: the
optimum's gains on the heights ahead change with the speed, which one linear policy cannot follow. The speed
schedule (``ARS.schedule = "speed"``) makes the gains an affine function of the speed instead, the classical gain
schedule on a measured variable: with ``x`` the normalized observation without its speed entry and ``s`` the
normalized speed,

.. math::  a = \mathrm{clip}\left(W_0 x + s\,W_1 x, -1, 1\right), \qquad W = [W_0\;W_1],

which at any one speed is a linear policy of the state with no constant term (the plain policy's weight on the
speed entry acts as one: a constant force wherever the speed is not the training mean).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import ParameterError, writable_path
from .spec import TRAIN_ROAD_SEEDS

__all__ = ["ARS", "LinearPolicy", "train_ars"]


@dataclass(frozen=True)
class ARS:
    """Settings of :func:`train_ars` (Mania et al. 2018, Algorithm 2).

    Attributes
    ----------
    iterations : int
        Updates of the policy, >= 1; each is one episode of ``2 * directions`` cars.
    directions : int
        Random directions ``N`` per iteration, >= 1.
    top : int
        Directions ``b`` used in the update, 1 <= top <= directions.
    noise : float
        Perturbation size ``nu`` [action per observation unit], > 0.
    step : float
        Step size ``alpha`` [action per observation unit], > 0.
    schedule : {None, "speed"}
        None: the plain linear policy of the whole observation; ``"speed"``: gains scheduled on the speed (module
        docstring), for observations with a ``speed`` entry.
    """

    iterations: int = 200
    directions: int = 16
    top: int = 8
    noise: float = 0.002
    step: float = 0.002
    schedule: str | None = None

    def __post_init__(self):
        for name in ("iterations", "directions", "top"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ParameterError(f"ARS.{name} must be an int >= 1, got {value!r}")
        if self.top > self.directions:
            raise ParameterError(f"ARS.top must lie in [1, directions = {self.directions}], got {self.top}")
        for name in ("noise", "step"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ParameterError(f"ARS.{name} must be a finite number > 0 [action per observation unit], "
                                     f"got {value!r}")
        _check_schedule("ARS.schedule", self.schedule)


SCHEDULES = (None, "speed")


def _check_schedule(field: str, schedule) -> None:
    if schedule not in SCHEDULES:
        raise ParameterError(f"{field} must be one of {SCHEDULES}, got {schedule!r}")


def _speed_index(names: list, schedule) -> int | None:
    """The position of the scheduling speed in the observation ``names`` (None without a schedule)."""
    _check_schedule("schedule", schedule)
    if schedule is None:
        return None
    if "speed" not in names:
        raise ParameterError(f"schedule='speed' needs an observation entry 'speed', the observation is {names}")
    return names.index("speed")


class LinearPolicy:
    """The deterministic linear policy ``a = clip(W (o - mean) / std, -1, 1)`` of an environment's observation, or
    with ``schedule="speed"`` its gain schedule on the speed (module docstring).

    Parameters
    ----------
    weights : array_like, shape (n_actions, n_features)
        ``W`` [action per normalized observation unit]; ``n_features`` is ``n_observations``, or with the speed
        schedule ``2 (n_observations - 1)`` (``[W_0 W_1]``, each over the observation without its speed entry).
    observation_names : sequence of str
        The observation entries the policy reads (the environment's ``observation_names``); checked against each
        environment the policy drives.
    env_id : str, optional
        The environment the policy was trained on (recorded, not checked).
    mean, std : array_like, shape (n_observations,), optional
        The observation's normalization [observation units] (default 0 and 1); ``std`` > 0.
    schedule : {None, "speed"}
        The gain schedule; ``"speed"`` needs an observation entry named ``speed``.
    """

    def __init__(self, weights, observation_names, env_id: str | None = None, *, mean=None, std=None,
                 schedule: str | None = None):
        self.weights = np.array(weights, dtype=float)
        self.observation_names = [str(n) for n in observation_names]
        self.env_id = env_id
        self.schedule = schedule
        self.speed_index = _speed_index(self.observation_names, schedule)
        size = len(self.observation_names)
        features = _feature_count(size, self.speed_index)
        if self.weights.ndim != 2 or self.weights.shape[1] != features:
            raise ParameterError(f"weights must have shape (n_actions, {features}) for {size} observation names and "
                                 f"schedule={schedule!r}, got {self.weights.shape}")
        self.mean = np.zeros(size) if mean is None else np.array(mean, dtype=float)
        self.std = np.ones(size) if std is None else np.array(std, dtype=float)
        if self.mean.shape != (size,) or self.std.shape != (size,):
            raise ParameterError(f"mean and std must have shape ({size},), got {self.mean.shape} and {self.std.shape}")
        if not (np.isfinite(self.weights).all() and np.isfinite(self.mean).all() and np.isfinite(self.std).all()):
            raise ParameterError("weights, mean and std must be finite")
        if not (self.std > 0.0).all():
            raise ParameterError(f"std must be > 0 [observation units], got {self.std}")
        self.name = f"linear({env_id})" if env_id else "linear"

    def act(self, obs) -> np.ndarray:
        """Actions (float32) of one observation (n_observations,) or a batch (n, n_observations)."""
        x = _features(np.asarray(obs, dtype=float) - self.mean, self.std, self.speed_index) / self.scale
        return np.clip(x @ self.weights.T, -1.0, 1.0).astype(np.float32)

    @property
    def scale(self) -> np.ndarray:
        """The normalization of each feature, (n_features,) [observation units]: ``std``, or with the speed
        schedule ``std`` without its speed entry, twice."""
        return _feature_scale(self.std, self.speed_index)

    def step(self, env, obs):
        """One control step of ``env`` (the policy interface of :mod:`vv_mujoco.envs.policies`)."""
        names = env.unwrapped.observation_names
        if list(names) != self.observation_names:
            raise ParameterError(f"this policy reads the observation {self.observation_names}, the environment "
                                 f"gives {list(names)}")
        return env.step(self.act(obs))

    def save(self, path) -> Path:
        """Write the policy to ``path`` (.npz: the weights and a JSON header); returns the path."""
        path = writable_path("path", path)
        header = json.dumps({"observation_names": self.observation_names, "env_id": self.env_id,
                             "schedule": self.schedule})
        with open(path, "wb") as handle:
            np.savez(handle, weights=self.weights, mean=self.mean, std=self.std, header=np.array(header))
        return path

    @classmethod
    def load(cls, path) -> "LinearPolicy":
        """A policy written by :meth:`save`."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"saved policy {str(path)!r} does not exist")
        try:
            with np.load(path, allow_pickle=False) as data:
                header, arrays = json.loads(str(data["header"])), {k: data[k] for k in ("weights", "mean", "std")}
        except (ValueError, KeyError, OSError) as error:
            raise ParameterError(f"{path} is not a linear policy saved by LinearPolicy.save ({error})") from None
        return cls(arrays["weights"], header["observation_names"], header.get("env_id"), mean=arrays["mean"],
                   std=arrays["std"], schedule=header.get("schedule"))


def _features(centered: np.ndarray, std: np.ndarray, speed_index: int | None) -> np.ndarray:
    """The policy's features of centered observations ``o - mean`` (..., n) before their normalization: the
    observations themselves, or with the speed schedule ``[d, s d]`` with ``d`` the centered observation without
    its speed entry and ``s = (v - mean_v) / std_v`` the normalized speed, (..., 2 (n - 1))."""
    if speed_index is None:
        return centered
    s = centered[..., speed_index:speed_index + 1] / std[speed_index]
    d = np.delete(centered, speed_index, axis=-1)
    return np.concatenate([d, s * d], axis=-1)


def _feature_count(size: int, speed_index: int | None) -> int:
    """How many features :func:`_features` makes of an observation of ``size`` entries."""
    return size if speed_index is None else 2 * (size - 1)


def _feature_scale(std: np.ndarray, speed_index: int | None) -> np.ndarray:
    """The normalization of :func:`_features`, (n_features,) [observation units]."""
    if speed_index is None:
        return std
    rest = np.delete(std, speed_index)
    return np.concatenate([rest, rest])


def train_ars(spec, settings: ARS = ARS(), *, seed: int = 0, overrides: dict | None = None,
              nthread: int | None = None, callback=None) -> tuple[LinearPolicy, dict]:
    """Train a :class:`LinearPolicy` by augmented random search (module docstring) from ``W = 0`` (the passive car).

    Parameters
    ----------
    spec : str, path, dict or EnvConfig
        The environment (a registered id or a spec, as :func:`vv_mujoco.make_vec` takes).
    settings : ARS
        The search's settings.
    seed : int
        Seeds the directions and the training roads (seeds below ``TRAIN_ROAD_SEEDS``); the same seed gives the same
        policy, bit for bit.
    overrides : dict, optional
        Spec tables merged before validation.
    nthread : int, optional
        Rollout threads (default: the CPUs); the result does not depend on it.
    callback : callable, optional
        ``callback(iteration, policy)`` after each update; a return of False stops the search.

    Returns
    -------
    (LinearPolicy, dict)
        The policy, and the history: per iteration the training road seed and the mean return of the ``2 N``
        candidates (``road_seed``, ``mean_return``).
    """
    from . import make_vec

    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(f"seed must be an int >= 0, got {seed!r}")
    n = settings.directions
    envs = make_vec(spec, 2 * n, nthread=nthread, overrides=overrides, episode_metrics=False)
    names = list(envs.observation_names)
    env_id = envs.config.id
    size = len(names)
    mean, std = np.zeros(size), np.ones(size)
    moments = np.zeros((3, size))  # count, sum and sum of squares of the observations seen
    rng = np.random.default_rng(seed)
    history = {"road_seed": [], "mean_return": []}
    try:
        speed_index = _speed_index(names, settings.schedule)
        weights = np.zeros(envs.single_action_space.shape + (_feature_count(size, speed_index),))
        # the statistics start from one episode of the passive car (W = 0), so the first updates already see
        # normalized observations
        _episode_returns(envs, np.zeros((2 * n,) + weights.shape), mean, std, speed_index,
                         int(rng.integers(0, TRAIN_ROAD_SEEDS)), moments)
        mean, std = _normalization(moments)
        for iteration in range(settings.iterations):
            deltas = rng.standard_normal((n,) + weights.shape)
            candidates = np.concatenate([weights + settings.noise * deltas, weights - settings.noise * deltas])
            road_seed = int(rng.integers(0, TRAIN_ROAD_SEEDS))
            returns = _episode_returns(envs, candidates / _feature_scale(std, speed_index), mean, std, speed_index,
                                       road_seed, moments)
            plus, minus = returns[:n], returns[n:]
            best = np.argsort(-np.maximum(plus, minus), kind="stable")[:settings.top]
            sigma = np.concatenate([plus[best], minus[best]]).std()
            if sigma > 0.0:
                weights = weights + settings.step / (settings.top * sigma) * np.tensordot(plus[best] - minus[best],
                                                                                          deltas[best], axes=1)
            mean, std = _normalization(moments)
            history["road_seed"].append(road_seed)
            history["mean_return"].append(float(returns.mean()))
            if callback is not None and callback(iteration, LinearPolicy(
                    weights, names, env_id, mean=mean, std=std, schedule=settings.schedule)) is False:
                break
    finally:
        envs.close()
    return LinearPolicy(weights, names, env_id, mean=mean, std=std, schedule=settings.schedule), history


def _normalization(moments: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and standard deviation from the count, sum and sum of squares; 1 where an entry never varied."""
    count, total, squares = moments
    mean = total / count
    std = np.sqrt(np.maximum(squares / count - mean ** 2, 0.0))
    return mean, np.where(std > 1e-8 * np.maximum(np.abs(mean), 1.0), std, 1.0)


def _episode_returns(envs, gains: np.ndarray, mean: np.ndarray, std: np.ndarray, speed_index: int | None,
                     road_seed: int, moments: np.ndarray) -> np.ndarray:
    """Each car's return over one episode on road ``road_seed``, car i acting ``clip(gains[i] f(o - mean))`` with
    ``f`` the :func:`_features` (the speed normalized by ``std``); adds the observations of the episode to
    ``moments`` (count, sum, sum of squares)."""
    obs, _ = envs.reset(options={"road_seed": road_seed})
    total = np.zeros(envs.num_envs)
    done = np.zeros(envs.num_envs, dtype=bool)
    while not done.all():  # every car ends at the same step unless one terminates early
        live = obs[~done]
        moments[0] += live.shape[0]
        moments[1] += live.sum(axis=0, dtype=float)
        moments[2] += np.square(live, dtype=float).sum(axis=0)
        centered = _features(obs - mean, std, speed_index)
        actions = np.clip(np.einsum("nij,nj->ni", gains, centered), -1.0, 1.0).astype(np.float32)
        obs, reward, terminated, truncated, _ = envs.step(actions)
        total += np.where(done, 0.0, reward)
        done |= terminated | truncated
    return total
