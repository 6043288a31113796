"""Gymnasium environments for suspension control, declared by the TOML spec files of ``envs/``.

``import vv_mujoco`` registers one Gymnasium id per shipped spec file, in the namespace ``vv_mujoco/``
(``gymnasium.make("vv_mujoco/QuarterCarActive-v0")``); :func:`make_env` makes an environment from a user's own spec.
The environment class is :class:`vv_mujoco.envs.suspension.SuspensionEnv` (documented there: spaces, rewards,
episode end); the spec format is documented in :mod:`vv_mujoco.envs.spec`. :func:`make_vec` makes the native vector
environment (:mod:`vv_mujoco.envs.vector`: N cars in one batched rollout per step), and
:class:`vv_mujoco.envs.sb3.NativeVecEnv` is the same cars as a stable-baselines3 ``VecEnv``.

Importing this package imports neither MuJoCo nor Gymnasium (registration uses string entry points).
"""

from __future__ import annotations

from .spec import (EnvConfig, SpecError, TRAIN_ROAD_SEEDS, available_specs, load_spec, read_spec, spec_dir,
                   spec_path)

__all__ = ["ENTRY_POINT", "EnvConfig", "SpecError", "TRAIN_ROAD_SEEDS", "available_specs", "load_spec", "make_env",
           "make_vec", "register_envs", "registered_ids", "spec_dir", "spec_path"]

ENTRY_POINT = "vv_mujoco.envs.suspension:SuspensionEnv"
"""Gymnasium entry point of every registered id."""

_REGISTERED: dict[str, str] = {}


def register_envs() -> list[str]:
    """Register one Gymnasium id per shipped spec file (idempotent); return the ids.

    Only the ``id`` is read here; the full validation runs when an env is made (the test suite validates every
    shipped spec). No time limit is registered: the environment ends its own episodes at its spec's
    ``timing.episode_seconds``, which ``overrides`` may change (a registered ``TimeLimit`` would not follow it and
    cut such episodes short, before their end-of-episode metrics); ``gymnasium.make(id, max_episode_steps=N)``
    still adds one.

    Raises
    ------
    SpecError
        If two spec files declare the same id.
    """
    import gymnasium

    ids = []
    seen: dict[str, str] = {}
    for name in available_specs():
        raw, source = read_spec(name)
        env_id = raw.get("id")
        if not isinstance(env_id, str):
            raise SpecError(f"{source}: id is required: a Gymnasium id such as 'vv_mujoco/QuarterCarActive-v0'")
        if env_id in seen:
            raise SpecError(f"{source}: id {env_id!r} is already declared by {seen[env_id]}")
        seen[env_id] = source
        ids.append(env_id)
        if _REGISTERED.get(env_id) == name and env_id in gymnasium.registry:
            continue
        gymnasium.register(id=env_id, entry_point=ENTRY_POINT, kwargs={"spec": name})
        _REGISTERED[env_id] = name
    return ids


def registered_ids() -> list[str]:
    """The ids registered from the shipped specs, sorted."""
    return sorted(_REGISTERED)


def make_env(spec, **kwargs):
    """Make an environment from a spec, wrapped like ``gymnasium.make`` (order and API checks; the environment
    ends its episodes itself, see :func:`register_envs`).

    Parameters
    ----------
    spec : str, os.PathLike or dict
        A path to a user's TOML spec, the stem of a shipped spec (``"quarter_car_active"``), a registered id
        (``"vv_mujoco/QuarterCarActive-v0"``), or a parsed table.
    **kwargs
        Arguments of :class:`~vv_mujoco.envs.suspension.SuspensionEnv` (``render_mode``, ``road_seeds``,
        ``overrides``, ...).

    Returns
    -------
    gymnasium.Env

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> env = vv.make_env("quarter_car_active")
    >>> obs, info = env.reset(seed=0)
    """
    import gymnasium
    from gymnasium.envs.registration import EnvSpec

    if isinstance(spec, str) and spec in gymnasium.registry:
        return gymnasium.make(spec, **kwargs)
    if isinstance(spec, str) and spec.startswith("vv_mujoco/"):
        import difflib

        guess = difflib.get_close_matches(spec, registered_ids(), n=1)
        hint = f" Did you mean {guess[0]!r}?" if guess else ""
        raise SpecError(f"environment id {spec!r} is not registered; registered ids: {registered_ids()}.{hint}")
    config = load_spec(spec, overrides=kwargs.get("overrides"))
    source = spec if isinstance(spec, dict) else str(spec)
    env_spec = EnvSpec(id=config.id, entry_point=ENTRY_POINT, kwargs={"spec": source})
    return gymnasium.make(env_spec, **kwargs)


def make_vec(spec, num_envs: int, **kwargs):
    """A native vector environment: ``num_envs`` cars of a spec advanced by one ``mujoco.rollout`` call per step.

    Parameters
    ----------
    spec : str, os.PathLike or dict
        A registered id, a shipped spec name, a path to a TOML spec, or a parsed table.
    num_envs : int
        Number of cars.
    **kwargs
        Arguments of :class:`~vv_mujoco.envs.vector.SuspensionVectorEnv` (``nthread``, ``road_seeds``,
        ``overrides``, ``episode_metrics``).

    Returns
    -------
    gymnasium.vector.VectorEnv
        With Gymnasium 1.x next-step autoreset; car i matches a single environment seeded ``seed + i``.

    Examples
    --------
    >>> import vv_mujoco as vv
    >>> envs = vv.make_vec("vv_mujoco/QuarterCarActive-v0", num_envs=4)
    >>> obs, infos = envs.reset(seed=0)
    >>> obs.shape
    (4, 14)
    """
    import gymnasium

    from .vector import SuspensionVectorEnv

    if isinstance(spec, str) and spec in gymnasium.registry:
        spec = gymnasium.registry[spec].kwargs["spec"]
    return SuspensionVectorEnv(spec, num_envs, **kwargs)
