"""Training smoke tests: scripts/train.py on stable-baselines3 saves a policy that `vv-mujoco rollout` plays back."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from vv_mujoco import cli

ROOT = Path(__file__).resolve().parent.parent


def _train_script():
    spec = importlib.util.spec_from_file_location("vv_train", ROOT / "scripts" / "train.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_sac_smoke_training_saves_a_policy_that_rollout_plays_back(tmp_path, capsys):
    """Asserts 3000 SAC steps on the quarter car write the model, evaluations on held-out roads, checkpoints and a
    passive comparison, and that `vv-mujoco rollout PATH.zip` runs the saved policy in the env it was trained in
    (the recorded override of the control rate: 2 s are 100 steps at 50 Hz) and prints its metrics."""
    out = tmp_path / "sac"
    args = ["vv_mujoco/QuarterCarActive-v0", "--algo", "sac", "--steps", "3000", "--eval-freq", "1500",
            "--eval-episodes", "1", "--checkpoint-freq", "1500", "--compare", "1", "--out", str(out),
            "--override", "timing.control_hz=50"]
    assert _train_script().main(args) == 0
    record = json.loads((out / "train.json").read_text())
    assert record["algo"] == "sac" and record["settings"]["train_freq"] == 4
    assert record["settings"]["policy_kwargs"]["net_arch"] == {"pi": [64, 64], "qf": [64, 64]}
    keys = {"passive", "learned", "change_percent", "roads_better"}
    assert set(record["comparison"]) == keys and set(record["comparison_best"]) == keys  # final and best model
    assert set(record["comparison"]["roads_better"].values()) <= {0, 1}  # of the one comparison road
    assert (out / "model.zip").is_file() and (out / "evaluations.npz").is_file()
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["model_1500_steps.zip", "model_3000_steps.zip"]
    evaluations = np.load(out / "evaluations.npz")
    assert list(evaluations["timesteps"]) == [1500, 3000]
    metrics = tmp_path / "metrics.json"
    assert cli.main(["rollout", "vv_mujoco/QuarterCarActive-v0", "--policy", str(out / "model.zip"),
                     "--seconds", "2", "--json", str(metrics)]) == 0
    played = json.loads(metrics.read_text())
    assert record["overrides"] == {"timing": {"control_hz": 50}}
    assert played["steps"] == 100 and np.isfinite(played["a_w"]) and "a_w" in capsys.readouterr().out


def test_ars_training_saves_a_linear_policy_that_rollout_plays_back(tmp_path):
    """Asserts `--algo ars` turns `--steps` into iterations of 32 one-second episodes at 50 Hz (32000 steps: 20),
    evaluates every `--eval-freq` steps on held-out roads, compares with the passive car, writes model.npz with the
    settings and overrides in train.json, and that `vv-mujoco rollout PATH.npz` plays the policy back in that
    environment."""
    out = tmp_path / "ars"
    args = ["vv_mujoco/QuarterCarActiveLQ-v0", "--algo", "ars", "--steps", "32000", "--eval-freq", "16000",
            "--eval-episodes", "1", "--compare", "1", "--out", str(out), "--override", "timing.episode_seconds=1",
            "--override", "timing.control_hz=50", "--hyper", "noise=0.05"]
    assert _train_script().main(args) == 0
    record = json.loads((out / "train.json").read_text())
    assert record["algo"] == "ars" and record["steps"] == 32000 and record["n_envs"] == 32
    assert record["settings"] == {"iterations": 20, "directions": 16, "top": 8, "noise": 0.05, "step": 0.002,
                                  "schedule": None}
    assert set(record["comparison"]) == {"passive", "learned", "change_percent", "roads_better"}
    assert list(np.load(out / "evaluations.npz")["timesteps"]) == [16000, 32000]
    metrics = tmp_path / "metrics.json"
    assert cli.main(["rollout", "vv_mujoco/QuarterCarActiveLQ-v0", "--policy", str(out / "model.npz"),
                     "--seconds", "2", "--json", str(metrics)]) == 0
    assert json.loads(metrics.read_text())["steps"] == 100  # 2 s at the recorded 50 Hz


def test_suite_training_takes_the_suites_conditions_with_overrides_over_them():
    """Asserts `--suite rough` trains on the rough suite's classes D-E at 10-20 m/s with the book's stops (8 cm,
    slope 10 ks) and the force limit 0.8 ms g of the passenger quarter car (375 kg), and that an `--override` of
    the same table replaces only its own entry."""
    import vv_mujoco as vv

    got = _train_script().suite_overrides("vv_mujoco/QuarterCarActiveLQ-v0", "rough",
                                          {"road": {"classes": ["E"]}})
    assert got["road"] == {"classes": ["E"], "speed": [10.0, 20.0]}
    assert got["vehicle"]["stops"] == {"compression": 0.08, "rebound": 0.08, "ratio": 10.0}
    ms = vv.presets.passenger_quarter_car().ms
    assert got["actuator"]["force_limit"] == pytest.approx(0.8 * ms * 9.81, rel=1e-3)
    assert _train_script().suite_overrides("vv_mujoco/QuarterCarActiveLQ-v0", None, {"a": {"b": 1}}) == {"a": {"b": 1}}


def test_ars_rejects_an_unknown_setting(tmp_path, capsys):
    """Asserts an ARS `--hyper` that is not a field of vv_mujoco.envs.ars.ARS exits 2 naming the problem."""
    args = ["vv_mujoco/QuarterCarActiveLQ-v0", "--algo", "ars", "--steps", "1000", "--hyper", "batch=3",
            "--out", str(tmp_path / "x")]
    assert _train_script().main(args) == 2
    assert "batch" in capsys.readouterr().err


@pytest.mark.slow
def test_ppo_saves_vecnormalize_statistics_with_the_model(tmp_path):
    """Asserts PPO trains with VecNormalize and saves its statistics beside the final model, the best model and
    each checkpoint (the statistics of that moment), that `load_sb3` pairs each model with its own, and that
    rollout loads both."""
    out = tmp_path / "ppo"
    args = ["vv_mujoco/QuarterCarActive-v0", "--algo", "ppo", "--steps", "4096", "--eval-freq", "2048",
            "--eval-episodes", "1", "--checkpoint-freq", "2048", "--compare", "0", "--out", str(out)]
    assert _train_script().main(args) == 0
    assert (out / "vecnormalize.pkl").is_file() and (out / "best_vecnormalize.pkl").is_file()
    from vv_mujoco.envs.policies import load_sb3

    model, norm = load_sb3(out / "model.zip")
    assert norm is not None and norm.obs_rms.mean.shape == (14,)
    for saved in (out / "best_model.zip", out / "checkpoints" / "model_2048_steps.zip"):
        _, own = load_sb3(saved)
        assert own is not None and not np.array_equal(own.obs_rms.mean, norm.obs_rms.mean)
    assert cli.main(["rollout", "vv_mujoco/QuarterCarActive-v0", "--policy", str(out / "model.zip"),
                     "--seconds", "1"]) == 0


def test_train_script_rejects_an_unknown_environment(capsys):
    """Asserts an unknown id exits 2 and lists the registered vv_mujoco ids."""
    assert _train_script().main(["vv_mujoco/NoSuchCar-v0", "--steps", "10"]) == 2
    assert "vv_mujoco/QuarterCarActive-v0" in capsys.readouterr().err


def test_overrides_become_spec_tables_with_json_values():
    """Asserts `--override TABLE.KEY=VALUE` parses JSON values (strings stay strings) into nested spec overrides,
    and a malformed item stops with a message naming it."""
    parse = _train_script().parse_overrides
    got = parse(["reward.tire_load=30", 'observation.signals=["state","action"]', "vehicle.preset=bus_quarter_car"])
    assert got == {"reward": {"tire_load": 30}, "observation": {"signals": ["state", "action"]},
                   "vehicle": {"preset": "bus_quarter_car"}}
    with pytest.raises(SystemExit, match="tire_load"):
        parse(["tire_load=30"])


def test_hyper_settings_reach_the_algorithm_and_unknown_names_exit_2(tmp_path, capsys):
    """Asserts `--hyper KEY=VALUE` parses JSON values into algorithm keyword arguments, and a name the algorithm
    does not take exits 2 naming it."""
    train = _train_script()
    assert train.parse_hyper(["learning_rate=3e-4", "target_policy_noise=0.05"]) == {
        "learning_rate": 3e-4, "target_policy_noise": 0.05}
    assert train.main(["vv_mujoco/QuarterCarActive-v0", "--algo", "td3", "--steps", "10", "--compare", "0",
                       "--hyper", "no_such_setting=1", "--out", str(tmp_path)]) == 2
    assert "no_such_setting" in capsys.readouterr().err


@pytest.mark.parametrize("algo", ["sac", "td3", "ppo"])
def test_start_passive_makes_the_untrained_policy_command_zero_force(algo):
    """Asserts `--start-passive` zeroes the output layer: before any update the deterministic action is 0 (the
    passive car) on every observation, and TD3's target actor agrees."""
    import gymnasium as gym
    import stable_baselines3 as sb3
    import torch

    env = gym.make("vv_mujoco/QuarterCarActive-v0")
    model = getattr(sb3, algo.upper())("MlpPolicy", env, seed=0, device="cpu")
    _train_script().start_passive(model)
    obs = np.stack([env.reset(seed=s)[0] for s in range(3)] + [env.observation_space.sample() for _ in range(3)])
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_array_equal(action, 0.0)
    if algo == "td3":
        with torch.no_grad():
            assert not model.actor_target(torch.as_tensor(obs)).any()
