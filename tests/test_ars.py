"""Augmented random search: a model-free linear policy learns most of the LQ task's analytic optimum; runs
reproduce bit for bit; saved policies load and refuse another observation."""

import numpy as np
import pytest

import vv_mujoco as vv  # noqa: F401  (registers the environments)
from vv_mujoco import ParameterError
from vv_mujoco.envs.ars import ARS, LinearPolicy, train_ars
from vv_mujoco.envs.policies import as_policy

QC_LQ = "vv_mujoco/QuarterCarActiveLQ-v0"
SHORT = {"timing": {"episode_seconds": 0.5}}


@pytest.mark.slow
def test_ars_reaches_most_of_the_optimal_improvement_on_held_out_roads():
    """Asserts 40 iterations of ARS (5 s episodes, about 20 s) on the quarter-car LQ task give a linear policy whose
    measured cost on three held-out class C roads at 20 m/s reaches >= 80 % of the improvement over the passive car
    that the twin's LQR (`LQR.expected_cost`, the analytic optimum) achieves; the policy never saw the twin."""
    from vv_mujoco.envs.benchmark import score

    policy, history = train_ars(QC_LQ, ARS(iterations=40), seed=0, overrides={"timing": {"episode_seconds": 5.0}})
    assert len(history["road_seed"]) == 40 and max(history["road_seed"]) < vv.envs.TRAIN_ROAD_SEEDS
    rows = score(QC_LQ, {"ars": policy}, seeds=3, classes=["C"], speeds=[20.0])
    ars = next(r for r in rows if r.policy == "ars")
    assert ars.fraction >= 0.8, ars


def test_the_same_seed_gives_the_same_policy_bit_for_bit_on_any_thread_count():
    """Asserts two searches with the same seed (one on the calling thread, one on two workers) give identical
    weights and training roads, and another seed gives other weights."""
    runs = [train_ars(QC_LQ, ARS(iterations=2, directions=2, top=1), seed=s, overrides=SHORT, nthread=t)
            for s, t in ((3, 0), (3, 2), (4, 0))]
    assert np.array_equal(runs[0][0].weights, runs[1][0].weights)
    assert runs[0][1]["road_seed"] == runs[1][1]["road_seed"]
    assert not np.array_equal(runs[0][0].weights, runs[2][0].weights)


def test_the_zero_policy_drives_the_passive_car():
    """Asserts the policy W = 0 (where the search starts) returns, on the same road, exactly the passive car's
    return (zero force at every step)."""
    import gymnasium as gym

    from vv_mujoco.envs.policies import make_policy, run_episode

    env = gym.make(QC_LQ, overrides=SHORT)
    names = env.unwrapped.observation_names
    zero = LinearPolicy(np.zeros((1, len(names))), names)
    got = [run_episode(env, p, options={"road_seed": 7})[0]["episode_metrics"]["reward"]
           for p in (zero, make_policy("passive", env))]
    assert got[0] == got[1] and got[0] < 0.0


def test_a_saved_policy_loads_as_the_same_policy_and_refuses_another_observation(tmp_path):
    """Asserts save/load keeps weights, names and id, `as_policy` loads a .npz, and the policy refuses to drive an
    environment whose observation differs (the full car's)."""
    import gymnasium as gym

    env = gym.make(QC_LQ, overrides=SHORT)
    names = env.unwrapped.observation_names
    size = len(names)
    mean, std = np.full(size, 0.1), np.linspace(0.5, 2.0, size)
    policy = LinearPolicy(np.arange(size, dtype=float)[None] / 10.0, names, QC_LQ, mean=mean, std=std)
    path = policy.save(tmp_path / "policy.npz")
    loaded = as_policy(str(path), env)
    assert np.array_equal(loaded.weights, policy.weights) and loaded.observation_names == list(names)
    assert np.array_equal(loaded.mean, mean) and np.array_equal(loaded.std, std) and loaded.env_id == QC_LQ
    obs = np.linspace(-1.0, 1.0, size)
    expected = np.clip(sum(policy.weights[0, j] * (obs[j] - 0.1) / std[j] for j in range(size)), -1, 1)
    assert loaded.act(obs) == pytest.approx([expected], rel=1e-6)
    other = gym.make("vv_mujoco/FullCarActiveLQ-v0", overrides=SHORT)
    obs, _ = other.reset(seed=0)
    with pytest.raises(ParameterError, match="observation"):
        loaded.step(other, obs)
    (tmp_path / "bad.npz").write_bytes(b"not a policy")
    with pytest.raises(ParameterError, match="not a linear policy"):
        LinearPolicy.load(tmp_path / "bad.npz")


def test_a_policy_refuses_a_normalization_that_is_not_positive():
    """Asserts a zero observation std raises ParameterError naming the field and its unit."""
    with pytest.raises(ParameterError, match=r"std must be > 0 \[observation units\]"):
        LinearPolicy(np.zeros((1, 2)), ["a", "b"], std=[1.0, 0.0])


def test_the_speed_schedule_is_linear_in_the_state_with_gains_affine_in_the_speed(tmp_path):
    """Asserts the speed-scheduled policy acts ``(W0 + s W1) x`` (x the normalized observation without its speed
    entry, s the normalized speed), computed here term by term: at the mean state it commands no force at any
    speed (no constant term, unlike the plain policy's weight on the speed entry), and save/load keeps the
    schedule."""
    import gymnasium as gym

    names = gym.make(QC_LQ, overrides=SHORT).unwrapped.observation_names
    size, v = len(names), list(names).index("speed")
    mean, std = np.linspace(-0.2, 0.3, size), np.linspace(0.5, 2.0, size)
    weights = np.linspace(-0.3, 0.4, 2 * (size - 1))[None]
    policy = LinearPolicy(weights, names, QC_LQ, mean=mean, std=std, schedule="speed")
    rest = [j for j in range(size) if j != v]
    for speed in (10.0, 20.0, 30.0):
        obs = mean + np.linspace(0.1, -0.1, size)
        obs[v] = speed
        s = (speed - mean[v]) / std[v]
        x = [(obs[j] - mean[j]) / std[j] for j in rest]
        expected = sum((weights[0, i] + s * weights[0, i + size - 1]) * x[i] for i in range(size - 1))
        assert policy.act(obs) == pytest.approx([np.clip(expected, -1, 1)], rel=1e-6)
        still = mean.copy()
        still[v] = speed
        assert policy.act(still)[0] == 0.0
    loaded = LinearPolicy.load(policy.save(tmp_path / "scheduled.npz"))
    assert loaded.schedule == "speed" and np.array_equal(loaded.weights, weights)
    plain = LinearPolicy(np.ones((1, size)), names, mean=mean, std=std)
    still = mean.copy()
    still[v] = 10.0
    assert plain.act(still)[0] != 0.0


def test_a_speed_scheduled_search_reproduces_and_starts_from_the_passive_car():
    """Asserts the scheduled search gives weights of the scheduled shape, the same ones for the same seed, and
    that ``W = 0`` scheduled is exactly the passive car."""
    import gymnasium as gym

    from vv_mujoco.envs.policies import make_policy, run_episode

    settings = ARS(iterations=2, directions=2, top=1, schedule="speed")
    runs = [train_ars(QC_LQ, settings, seed=3, overrides=SHORT, nthread=t)[0] for t in (0, 2)]
    size = len(runs[0].observation_names)
    assert runs[0].weights.shape == (1, 2 * (size - 1)) and np.array_equal(runs[0].weights, runs[1].weights)
    env = gym.make(QC_LQ, overrides=SHORT)
    zero = LinearPolicy(np.zeros_like(runs[0].weights), runs[0].observation_names, schedule="speed")
    got = [run_episode(env, p, options={"road_seed": 7})[0]["episode_metrics"]["reward"]
           for p in (zero, make_policy("passive", env))]
    assert got[0] == got[1]


def test_a_speed_schedule_needs_a_speed_in_the_observation():
    """Asserts a schedule other than None or "speed", or the speed schedule on an observation without a speed
    entry, raises ParameterError naming the field and the allowed values."""
    with pytest.raises(ParameterError, match=r"ARS\.schedule must be one of \(None, 'speed'\)"):
        ARS(schedule="time")
    with pytest.raises(ParameterError, match="needs an observation entry 'speed'"):
        train_ars("vv_mujoco/QuarterCarActive-v0", ARS(iterations=1, directions=1, top=1, schedule="speed"),
                  overrides=SHORT)


@pytest.mark.parametrize("field, value, match", [
    ("top", 17, r"ARS\.top must lie in \[1, directions = 16\]"),
    ("directions", 0, r"ARS\.directions must be an int >= 1"),
    ("noise", -0.1, r"ARS\.noise must be a finite number > 0 \[action per observation unit\]"),
    ("step", float("nan"), r"ARS\.step must be"),
])
def test_bad_settings_name_the_field_and_range(field, value, match):
    """Asserts each invalid ARS setting raises ParameterError naming the field, the range and the unit."""
    with pytest.raises(ParameterError, match=match):
        ARS(**{field: value})
