"""Train a stable-baselines3 agent (SAC, TD3 or PPO), or a linear policy by augmented random search (ARS), on any
registered vv_mujoco environment.

    python scripts/train.py vv_mujoco/QuarterCarActive-v0 --algo sac --steps 200000 --out runs/qc_sac
    python scripts/train.py vv_mujoco/QuarterCarActiveLQ-v0 --algo ars --steps 6400000 --out runs/qc_ars

Settings are chosen for a 2-core CPU machine: 64x64 networks, one torch thread, off-policy updates every 4 steps
(2 gradient steps each), PPO on 4 environments with VecNormalize (saved beside the model). The training cars run in
one batched rollout per step (``--vec native``, the default; ``--vec dummy``: stable-baselines3's DummyVecEnv of
single environments, the same numbers). Evaluation runs on
held-out road seeds (>= vv_mujoco.envs.TRAIN_ROAD_SEEDS, never drawn in training); checkpoints are saved every
``--checkpoint-freq`` steps; TensorBoard only with ``--tensorboard DIR``. ``--relative-to-passive`` trains on the
reward minus the passive car's on the same road (:class:`vv_mujoco.envs.wrappers.RelativeToPassive`);
``--start-passive`` zeroes the policy's output layer so that training starts from the passive car. At the end the
final and the best policy (chosen on the evaluation roads) are compared with the passive car on ``--compare``
further held-out roads (ISO 2631 a_w, r.m.s. travel, dynamic tire load), and everything is written to
``OUT/train.json``. Files in OUT: ``model.zip``, ``best_model.zip``, ``vecnormalize.pkl`` and
``best_vecnormalize.pkl`` (PPO), ``evaluations.npz``, ``checkpoints/``, ``train.json``.

``--algo ars`` (:func:`vv_mujoco.envs.ars.train_ars`, Mania et al. 2018) searches a linear policy of the
observation, ``2 N`` cars of the native vector env per iteration on one training road; ``--steps`` env steps make
``steps / (2 N max_episode_steps)`` iterations; ``--hyper`` sets the fields of :class:`vv_mujoco.envs.ars.ARS`
(``directions``, ``top``, ``noise``, ``step``, and ``schedule=speed`` for gains scheduled on the speed). Every
``--eval-freq`` steps the policy's mean return on the evaluation roads is printed and kept in ``evaluations.npz``;
the final policy (no selection) is saved as ``model.npz`` (a :class:`~vv_mujoco.envs.ars.LinearPolicy`, which
``vv-mujoco benchmark --policy`` takes) and compared with the passive car like the others.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ALGOS = ("sac", "td3", "ppo", "ars")


def _algo_settings(algo: str, args) -> dict:
    """Hyperparameters per algorithm: small networks and infrequent updates, fast on 2 CPU cores."""
    critic = [64, 64]
    std = {} if args.log_std_init is None or algo == "td3" else {"log_std_init": args.log_std_init}
    if algo == "ppo":
        return dict(policy_kwargs=dict(net_arch=dict(pi=args.net, vf=critic), **std), n_steps=1024, batch_size=256,
                    n_epochs=5, learning_rate=3e-4, gamma=args.gamma, gae_lambda=0.95, ent_coef=0.0, use_sde=args.sde)
    off_policy = dict(policy_kwargs=dict(net_arch=dict(pi=args.net, qf=critic)), batch_size=128, train_freq=4,
                      gradient_steps=2, learning_starts=2000, buffer_size=min(args.steps, 300_000), gamma=args.gamma)
    if algo == "sac":
        return dict(off_policy, policy_kwargs=dict(off_policy["policy_kwargs"], **std), learning_rate=3e-4,
                    tau=0.005, use_sde=args.sde)
    return dict(off_policy, learning_rate=1e-3)


def start_passive(model) -> None:
    """Zero the policy's output layer, so training starts from the passive car (action 0 everywhere).

    TD3's target actor is reset to the same weights; SAC keeps its exploration noise around the zero mean.
    """
    import torch

    policy = model.policy
    if hasattr(policy, "action_net"):
        layers = [policy.action_net]
    elif hasattr(model, "actor_target"):
        layers = [next(m for m in reversed(actor.mu) if isinstance(m, torch.nn.Linear))
                  for actor in (model.actor, model.actor_target)]
    else:
        layers = [model.actor.mu]
    with torch.no_grad():
        for layer in layers:
            layer.weight.zero_()
            layer.bias.zero_()


def _assignment(item: str, option: str, form: str) -> tuple[str, object]:
    """``"KEY=VALUE"`` -> (KEY, VALUE parsed as JSON, or the string itself)."""
    key, sep, value = item.partition("=")
    if not sep or not key:
        raise SystemExit(f"train.py: error: {option} needs {form}, got {item!r}")
    try:
        return key, json.loads(value)
    except json.JSONDecodeError:
        return key, value


def parse_overrides(items) -> dict:
    """``["reward.tire_load=40", "road.classes=[\"C\"]"]`` -> nested spec overrides (values parsed as JSON)."""
    out: dict = {}
    for item in items:
        key, value = _assignment(item, "--override", "TABLE.KEY=VALUE")
        table, _, name = key.partition(".")
        if not name:
            raise SystemExit(f"train.py: error: --override needs TABLE.KEY=VALUE, got {item!r}")
        out.setdefault(table, {})[name] = value
    return out


def parse_hyper(items) -> dict:
    """``["learning_rate=3e-4", "target_policy_noise=0.05"]`` -> keyword arguments of the SB3 algorithm."""
    return dict(_assignment(item, "--hyper", "KEY=VALUE") for item in items)


def held_out_seeds(count: int) -> list[int]:
    """Road seeds never drawn in training."""
    from vv_mujoco.envs import TRAIN_ROAD_SEEDS

    return [TRAIN_ROAD_SEEDS + i for i in range(count)]


def compare_with_passive(env_id: str, learned, seeds, env_kwargs=None) -> dict:
    """Mean ride metrics of the ``learned`` policy (an object with ``step(env, obs)``) and of the passive car on the
    same held-out roads, their change in percent, and on how many of the roads the learned policy is lower (better)
    in each metric."""
    import gymnasium as gym

    from vv_mujoco.envs.policies import make_policy, run_episode

    keys = ("a_w", "travel_rms", "dynamic_tire_load", "separation_fraction", "bump_stop_strikes", "reward")
    env = gym.make(env_id, **(env_kwargs or {}))
    results, per_road = {}, {}
    for name, policy in (("passive", make_policy("passive", env)), ("learned", learned)):
        rows = per_road[name] = []
        for seed in seeds:
            info, _ = run_episode(env, policy, seed=seed, options={"road_seed": seed})
            m = info["episode_metrics"]
            row = {}
            for key in keys:
                vals = [v for k, v in m.items() if k == key or (k.startswith(key + "_") and key != "a_w"
                                                                 and not k.startswith("a_w"))]
                row[key] = float(np.mean(vals)) if vals else float("nan")
            rows.append(row)
        results[name] = {key: float(np.mean([r[key] for r in rows])) for key in keys}
    env.close()
    ride = ("a_w", "travel_rms", "dynamic_tire_load")
    results["change_percent"] = {k: 100.0 * (results["learned"][k] / results["passive"][k] - 1.0)
                                 for k in ride if results["passive"][k]}
    results["roads_better"] = {k: sum(l[k] < p[k] for p, l in zip(per_road["passive"], per_road["learned"]))
                               for k in ride}
    return results


def _print_comparison(title: str, c: dict) -> None:
    print(f"{title:16}{'a_w [m/s2]':>12}{'travel [m]':>12}{'tire load':>12}")
    for name in ("passive", "learned"):
        r = c[name]
        print(f"{name:16}{r['a_w']:12.4f}{r['travel_rms']:12.5f}{r['dynamic_tire_load']:12.4f}")
    ch, better = c["change_percent"], c["roads_better"]
    print(f"{'change %':16}{ch['a_w']:12.1f}{ch['travel_rms']:12.1f}{ch['dynamic_tire_load']:12.1f}")
    print(f"{'roads better':16}{better['a_w']:12d}{better['travel_rms']:12d}{better['dynamic_tire_load']:12d}")


def suite_overrides(env_id: str, suite: str | None, overrides: dict) -> dict:
    """The spec overrides of ``--suite`` (a benchmark suite's events, bump stops, force limit, road classes and
    speeds: :meth:`vv_mujoco.envs.benchmark.Suite.training_overrides`) with the ``--override`` entries over them."""
    if suite is None:
        return overrides
    import gymnasium as gym

    from vv_mujoco.envs.benchmark import SUITES

    with gym.make(env_id, disable_env_checker=True) as probe:
        out = SUITES[suite].training_overrides(probe.unwrapped.config)
    for table, entries in overrides.items():
        out.setdefault(table, {}).update(entries)
    return out


def train_linear(args, out: Path, argv, overrides: dict) -> int:
    """``--algo ars``: a linear policy by augmented random search; writes ``model.npz``, ``evaluations.npz`` and
    ``train.json`` (with the comparison against the passive car on held-out roads)."""
    from dataclasses import asdict

    import gymnasium as gym

    from vv_mujoco import ParameterError
    from vv_mujoco.envs.ars import ARS, train_ars
    from vv_mujoco.envs.policies import run_episode

    probe = gym.make(args.env_id, overrides=overrides, disable_env_checker=True)
    length = probe.unwrapped.max_episode_steps
    probe.close()
    try:
        hyper = parse_hyper(args.hyper)
        directions = int(hyper.get("directions", ARS.directions))
        settings = ARS(iterations=max(1, args.steps // (2 * directions * length)), **hyper)
    except (TypeError, ParameterError) as error:
        print(f"train.py: error: --hyper: {error}", file=sys.stderr)
        return 2
    per_iteration = 2 * settings.directions * length
    eval_env = gym.make(args.env_id, road_seeds=held_out_seeds(args.eval_episodes), overrides=overrides)
    every = max(1, args.eval_freq // per_iteration) if args.eval_freq > 0 else 0
    evaluations = {"timesteps": [], "results": []}

    def evaluate(iteration, policy):
        if every and (iteration + 1) % every == 0:
            returns = [run_episode(eval_env, policy)[0]["episode_metrics"]["reward"]
                       for _ in range(args.eval_episodes)]
            evaluations["timesteps"].append((iteration + 1) * per_iteration)
            evaluations["results"].append(returns)
            print(f"iteration {iteration + 1}/{settings.iterations}: mean return {np.mean(returns):.4g} on "
                  f"{args.eval_episodes} evaluation roads", flush=True)

    start = time.perf_counter()
    policy, _ = train_ars(args.env_id, settings, seed=args.seed, overrides=overrides, callback=evaluate)
    wall = time.perf_counter() - start
    eval_env.close()
    policy.save(out / "model.npz")
    np.savez(out / "evaluations.npz", timesteps=np.array(evaluations["timesteps"]),
             results=np.array(evaluations["results"]))
    steps = settings.iterations * per_iteration
    record = {"env_id": args.env_id, "suite": args.suite, "overrides": overrides, "algo": "ars", "steps": steps,
              "seed": args.seed, "n_envs": 2 * settings.directions, "vec": "native", "settings": asdict(settings),
              "wall_seconds": wall, "steps_per_second": steps / wall,
              "command": "python scripts/train.py " + " ".join(argv if argv is not None else sys.argv[1:])}
    print(f"trained ars on {args.env_id} for {settings.iterations} iterations ({steps} steps) in {wall:.0f} s "
          f"({steps / wall:.0f} steps/s) -> {out / 'model.npz'}")
    if args.compare > 0:
        seeds = held_out_seeds(args.eval_episodes + args.compare)[args.eval_episodes:]
        record["comparison"] = compare_with_passive(args.env_id, policy, seeds, {"overrides": overrides})
        _print_comparison("comparison", record["comparison"])
    (out / "train.json").write_text(json.dumps(record, indent=2, default=str))
    return 0


def main(argv=None) -> int:
    from vv_mujoco.envs.benchmark import SUITES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("env_id", help="a registered id, e.g. vv_mujoco/QuarterCarActive-v0")
    parser.add_argument("--algo", choices=ALGOS, default="sac")
    parser.add_argument("--steps", type=int, default=100_000, help="environment steps of training")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None, help="output folder (default runs/<env>_<algo>_s<seed>)")
    parser.add_argument("--n-envs", type=int, default=None, help="parallel envs (default 1, PPO 4)")
    parser.add_argument("--vec", choices=("native", "dummy"), default="native",
                        help="native: the cars in one batched rollout per step (vv_mujoco.envs.sb3.NativeVecEnv); "
                             "dummy: stable-baselines3's DummyVecEnv of single envs (same numbers, slower)")
    parser.add_argument("--eval-freq", type=int, default=10_000, help="steps between evaluations (0: none)")
    parser.add_argument("--eval-episodes", type=int, default=5, help="held-out roads per evaluation")
    parser.add_argument("--checkpoint-freq", type=int, default=50_000, help="steps between checkpoints (0: none)")
    parser.add_argument("--compare", type=int, default=10, help="held-out roads for the final passive comparison")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--noise", type=float, default=0.05, help="TD3 Gaussian action noise (std, action units)")
    parser.add_argument("--gamma", type=float, default=0.99, help="discount factor")
    parser.add_argument("--net", type=int, nargs="*", default=[64, 64],
                        help="hidden layers of the policy (none: a linear policy); critics are 64x64")
    parser.add_argument("--start-passive", action="store_true",
                        help="zero the policy's output layer: training starts from the passive car")
    parser.add_argument("--log-std-init", type=float, default=None,
                        help="initial log standard deviation of the Gaussian policy (SAC, PPO; SB3's default if unset)")
    parser.add_argument("--relative-to-passive", action="store_true",
                        help="train on the reward minus the passive car's on the same road (lower variance, same "
                             "optimum; evaluations and comparisons use the plain reward)")
    parser.add_argument("--sde", action="store_true", help="state-dependent exploration (gSDE; SAC and PPO)")
    parser.add_argument("--suite", choices=sorted(SUITES), default=None,
                        help="train on a benchmark suite's conditions (vv_mujoco.envs.benchmark.SUITES: its events, "
                             "bump stops, force limit, road classes and speeds); --override entries apply over them")
    parser.add_argument("--override", action="append", default=[], metavar="TABLE.KEY=VALUE",
                        help="override a spec entry (JSON value), e.g. reward.tire_load=40; repeatable")
    parser.add_argument("--hyper", action="append", default=[], metavar="KEY=VALUE",
                        help="an SB3 algorithm argument (JSON value), e.g. learning_rate=3e-4; repeatable")
    parser.add_argument("--tensorboard", default=None, help="TensorBoard log folder (off by default)")
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=True,
                        help="a progress bar (tqdm + rich) while training; every evaluation prints a line either way")
    parser.add_argument("--verbose", type=int, default=0, help="stable-baselines3 verbosity of the algorithm")
    args = parser.parse_args(argv)
    from vv_mujoco import ParameterError
    from vv_mujoco._checks import writable_path

    out = Path(args.out or f"runs/{args.env_id.split('/')[-1]}_{args.algo}_s{args.seed}")
    try:
        writable_path("--out", out / "train.json")
    except ParameterError as error:
        print(f"train.py: error: {error}", file=sys.stderr)
        return 2

    import gymnasium as gym

    import vv_mujoco  # noqa: F401  (registers the environments)

    if args.env_id not in gym.registry:
        ids = sorted(i for i in gym.registry if i.startswith("vv_mujoco/"))
        print(f"train.py: error: unknown environment {args.env_id!r}; registered: {ids}", file=sys.stderr)
        return 2
    overrides = suite_overrides(args.env_id, args.suite, parse_overrides(args.override))
    if args.algo == "ars":
        return train_linear(args, out, argv, overrides)
    import torch
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import VecNormalize

    from vv_mujoco.envs.sb3 import NativeVecEnv
    from vv_mujoco.envs.wrappers import RelativeToPassive

    class SaveNormalization(BaseCallback):
        """Save the VecNormalize statistics beside ``best_model.zip`` whenever the evaluation finds a new best."""

        def __init__(self, path: Path):
            super().__init__()
            self.path = path

        def _on_step(self) -> bool:
            self.model.get_vec_normalize_env().save(str(self.path))
            return True

    torch.set_num_threads(max(1, args.threads))
    algo = args.algo
    n_envs = args.n_envs or (4 if algo == "ppo" else 1)
    normalize = algo == "ppo"
    if args.vec == "native":  # the same cars, seeds and infos as make_vec_env's DummyVecEnv, in one rollout a step
        env = NativeVecEnv(args.env_id, n_envs, overrides=overrides, relative_to_passive=args.relative_to_passive)
        env.seed(args.seed)
    else:
        env = make_vec_env(args.env_id, n_envs=n_envs, seed=args.seed, env_kwargs={"overrides": overrides},
                           wrapper_class=RelativeToPassive if args.relative_to_passive else None)
    eval_env = make_vec_env(args.env_id, n_envs=1, seed=args.seed + 1,
                            env_kwargs={"road_seeds": held_out_seeds(args.eval_episodes), "overrides": overrides})
    if normalize:
        env = VecNormalize(env, norm_obs=True, norm_reward=True, gamma=args.gamma)
        eval_env = VecNormalize(eval_env, norm_obs=True, norm_reward=False, training=False)
    settings = {**_algo_settings(algo, args), **parse_hyper(args.hyper)}
    cls = {"sac": SAC, "td3": TD3, "ppo": PPO}[algo]
    if algo == "td3":
        n_act = env.action_space.shape[0]
        settings["action_noise"] = NormalActionNoise(np.zeros(n_act), args.noise * np.ones(n_act))
    try:
        model = cls("MlpPolicy", env, seed=args.seed, device="cpu", verbose=args.verbose,
                    tensorboard_log=args.tensorboard, **settings)
    except TypeError as err:  # an unknown --hyper name
        print(f"train.py: error: {cls.__name__} rejected the settings {sorted(parse_hyper(args.hyper))}: {err}",
              file=sys.stderr)
        return 2
    if args.start_passive:
        start_passive(model)
    callbacks = []
    if args.eval_freq > 0:
        on_best = SaveNormalization(out / "best_vecnormalize.pkl") if normalize else None
        callbacks.append(EvalCallback(eval_env, n_eval_episodes=args.eval_episodes,
                                      eval_freq=max(1, args.eval_freq // n_envs), best_model_save_path=str(out),
                                      log_path=str(out), deterministic=True, verbose=max(1, args.verbose),
                                      callback_on_new_best=on_best))
    if args.checkpoint_freq > 0:
        callbacks.append(CheckpointCallback(save_freq=max(1, args.checkpoint_freq // n_envs),
                                            save_path=str(out / "checkpoints"), name_prefix="model",
                                            save_vecnormalize=normalize))
    start = time.perf_counter()
    model.learn(total_timesteps=args.steps, callback=callbacks, progress_bar=args.progress)
    wall = time.perf_counter() - start
    model.save(out / "model.zip")
    norm = None
    if normalize:
        env.save(str(out / "vecnormalize.pkl"))
        norm = env
    record = {"env_id": args.env_id, "suite": args.suite, "overrides": overrides, "algo": algo, "steps": args.steps,
              "seed": args.seed, "n_envs": n_envs, "vec": args.vec, "relative_to_passive": args.relative_to_passive,
              "settings": {k: v for k, v in settings.items() if k != "action_noise"}, "wall_seconds": wall,
              "steps_per_second": args.steps / wall, "torch_threads": args.threads,
              "command": "python scripts/train.py " + " ".join(argv if argv is not None else sys.argv[1:])}
    (out / "train.json").write_text(json.dumps(record, indent=2, default=str))
    print(f"trained {algo} on {args.env_id} for {args.steps} steps in {wall:.0f} s "
          f"({args.steps / wall:.0f} steps/s) -> {out / 'model.zip'}")
    if args.compare > 0:
        from vv_mujoco.envs.policies import SB3Policy, load_sb3

        seeds = held_out_seeds(args.eval_episodes + args.compare)[args.eval_episodes:]
        saved = {"comparison": (model, norm)}
        if (out / "best_model.zip").is_file():  # chosen on the evaluation roads, compared on the others
            saved["comparison_best"] = load_sb3(out / "best_model.zip")
        for key, (policy, stats) in saved.items():
            record[key] = compare_with_passive(args.env_id, SB3Policy(model=policy, norm=stats), seeds,
                                               {"overrides": overrides})
            _print_comparison(key, record[key])
        (out / "train.json").write_text(json.dumps(record, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
