"""The native vector environments: car for car the bits of single environments (Gymnasium's SyncVectorEnv with
next-step autoreset, stable-baselines3's DummyVecEnv with same-step autoreset and the relative-to-passive reward),
and the single environment's contract on timing, action bounds and bad actions."""

import gymnasium as gym
import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.envs import registered_ids

IDS = registered_ids()


def _compare(a, b, where):
    for x, y in zip(a, b):
        assert np.array_equal(x, y), where


@pytest.mark.parametrize("env_id", ["vv_mujoco/QuarterCarActive-v0", "vv_mujoco/FullCarActive-v0",
                                    "vv_mujoco/QuarterCarSemiActive-v0", "vv_mujoco/QuarterCarActivePreview-v0",
                                    "vv_mujoco/FullCarActiveLQ-v0"])
def test_native_vector_env_is_bit_identical_to_a_sync_vector_env_across_autoresets(env_id):
    """Asserts make_vec(id, 3) gives the same observations, rewards, terminations, truncations and step infos as a
    SyncVectorEnv of three gym.make(id), bit for bit, over 1100 steps that cross an episode end (next-step
    autoreset), from the same seeds."""
    n = 3
    native = vv.make_vec(env_id, num_envs=n, nthread=2)
    sync = gym.vector.SyncVectorEnv([lambda: gym.make(env_id) for _ in range(n)])
    obs_a, info_a = native.reset(seed=11)
    obs_b, info_b = sync.reset(seed=11)
    assert np.array_equal(obs_a, obs_b) and info_a.keys() == info_b.keys()
    rng = np.random.default_rng(0)
    ended = 0
    for k in range(1100):
        actions = rng.uniform(-1.0, 1.0, native.action_space.shape).astype(np.float32)
        a, b = native.step(actions), sync.step(actions)
        _compare(a[:4], b[:4], k)
        assert set(a[4]) == set(b[4]), k
        for key in b[4]:
            if key != "episode_metrics":
                assert np.array_equal(a[4][key], b[4][key]), (k, key)
        ended += int(np.any(b[2] | b[3]))
    assert ended >= 1
    native.close()
    sync.close()


@pytest.mark.parametrize("relative", [False, True])
def test_native_sb3_vec_env_is_bit_identical_to_make_vec_env(relative):
    """Asserts NativeVecEnv gives what stable-baselines3's make_vec_env (a DummyVecEnv of Monitor-wrapped envs,
    with RelativeToPassive or without) gives for the same seed, bit for bit: observations, float32 rewards, dones,
    and the infos the learners read (TimeLimit.truncated, terminal_observation, the passive reward, the episode
    return), over 1100 steps that cross an episode end (same-step autoreset)."""
    from stable_baselines3.common.env_util import make_vec_env

    from vv_mujoco.envs.sb3 import NativeVecEnv
    from vv_mujoco.envs.wrappers import RelativeToPassive

    n, env_id = 2, "vv_mujoco/QuarterCarActive-v0"
    dummy = make_vec_env(env_id, n_envs=n, seed=5, wrapper_class=RelativeToPassive if relative else None)
    native = NativeVecEnv(env_id, n, relative_to_passive=relative)
    native.seed(5)
    assert np.array_equal(dummy.reset(), native.reset())
    rng = np.random.default_rng(1)
    done = 0
    for k in range(1100):
        actions = rng.uniform(-1.0, 1.0, (n, 1)).astype(np.float32)
        a, b = dummy.step(actions), native.step(actions)
        _compare(a[:3], b[:3], k)
        assert a[1].dtype == b[1].dtype == np.float32
        for info_a, info_b in zip(a[3], b[3]):
            for key in ("TimeLimit.truncated", "terminal_observation", "reward_passive", "reward_comfort"):
                assert (key in info_a) == (key in info_b), (k, key)
                assert key not in info_a or np.array_equal(info_a[key], info_b[key]), (k, key)
            assert ("episode" in info_a) == ("episode" in info_b)
            if "episode" in info_a:
                assert info_a["episode"]["r"] == info_b["episode"]["r"] and info_a["episode"]["l"] == \
                    info_b["episode"]["l"]
                done += 1
    assert done >= n
    native.close()
    dummy.close()


@pytest.mark.parametrize("env_id", IDS)
def test_dt_is_the_physics_timestep_times_the_frame_skip(env_id):
    """Asserts env.dt [s] is the model's timestep times the frame skip, and the control rate of the spec."""
    base = gym.make(env_id).unwrapped
    assert base.dt == pytest.approx(base.model.opt.timestep * base.frame_skip, rel=1e-12)
    assert base.dt == pytest.approx(1.0 / base.config.timing.control_hz, rel=1e-12)


@pytest.mark.parametrize("env_id", IDS)
def test_action_bounds_are_the_actuators_ctrlrange(env_id):
    """Asserts actions -1 and +1 command the ends of the actuators' ctrlrange (+-force_limit, or the damping range
    less cs), the same as the physical commands at those ends, and that an action beyond them is clipped."""
    env = gym.make(env_id)
    base = env.unwrapped
    act = base.config.actuator
    plant = base.plant
    ids = plant.active_u if act.active else plant.damper_u
    low, high = base.model.actuator_ctrlrange[ids].T
    assert base.model.actuator_ctrllimited[ids].all()
    if act.active:
        assert np.allclose(low, -act.force_limit) and np.allclose(high, act.force_limit)
    else:
        assert np.allclose(low, act.c_min - base.passive_damping) and np.allclose(high, act.c_max - base.passive_damping)
    ends = {1.0: (act.force_limit if act.active else act.c_max), -1.0: (-act.force_limit if act.active else act.c_min)}
    for action, command in ends.items():
        env.reset(seed=3)
        by_action = env.step(np.full(base.nc, action, dtype=np.float32))
        env.reset(seed=3)
        by_command = base.step_command(np.full(base.nc, command))
        np.testing.assert_allclose(by_action[0], by_command[0], rtol=1e-6, atol=1e-6)
        env.reset(seed=3)
        beyond = env.step(np.full(base.nc, 3.0 * action, dtype=np.float32))
        np.testing.assert_array_equal(beyond[0], by_action[0])


def re_shape(shape):
    return str(shape).replace("(", r"\(").replace(")", r"\)")


@pytest.mark.parametrize("shape", [(), (1,), (5,)])
def test_an_action_of_another_shape_is_refused_naming_the_shape(shape):
    """Asserts the full car (4 corners) refuses actions of shape (), (1,) and (5,) with ValueError naming the
    expected and the given shape, instead of broadcasting them."""
    env = gym.make("vv_mujoco/FullCarActive-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=rf"expected action shape \(4,\), got {re_shape(shape)}"):
        env.step(np.zeros(shape, dtype=np.float32))


@pytest.mark.parametrize("env_id", IDS)
def test_a_non_finite_action_is_refused_and_the_episode_goes_on_unchanged(env_id):
    """Asserts NaN and inf actions (and physical commands) raise ParameterError before MuJoCo sees them, and the
    episode then continues exactly as if they had not been sent."""
    env = gym.make(env_id).unwrapped
    zero = np.zeros(env.nc, dtype=np.float32)
    env.reset(seed=2)
    expected = [env.step(zero)[0] for _ in range(3)]
    env.reset(seed=2)
    got = []
    for _ in range(3):
        for bad in (np.nan, np.inf):
            with pytest.raises(vv.ParameterError, match="finite"):
                env.step(np.full(env.nc, bad, dtype=np.float32))
            with pytest.raises(vv.ParameterError, match="finite"):
                env.step_command(np.full(env.nc, bad))
        got.append(env.step(zero)[0])
    for a, b in zip(expected, got):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("options, match", [
    ({"speed": 1e6}, r"speed'\] must be a number in \(0, 100\] m/s"),
    ({"speed": -1.0}, r"speed"),
    ({"speed": True}, r"speed"),
    ({"road_class": "Z"}, r"road_class"),
    ({"road_seed": -3}, r"road_seed"),
    ({"sped": 3}, r"reset options must be among"),
])
def test_reset_options_out_of_range_are_refused_naming_the_range(options, match):
    """Asserts reset options outside their ranges raise ParameterError naming the option and the range (a speed of
    1e6 m/s would need a 1e7 m road)."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0").unwrapped
    with pytest.raises(vv.ParameterError, match=match):
        env.reset(options=options)
