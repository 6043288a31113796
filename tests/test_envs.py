"""Gymnasium environments: the registry from envs/*.toml, API conformance, determinism, exact agreement with the
Simulator, the LQR cost against its analytic value, episode end, spec validation and rendering."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.envs import ENTRY_POINT, SpecError, available_specs, load_spec, registered_ids
from vv_mujoco.envs.policies import ZeroOrderHold, make_policy, run_episode
from vv_mujoco.envs.suspension import REWARD_TERMS, SuspensionEnv
from vv_mujoco.metrics import ride_metrics

IDS = registered_ids()
LINEAR_ROAD = {"road": {"classes": ["B"], "speed": 20.0, "events": []}}  # no lift-off, no bump-stop strike


def test_every_shipped_spec_is_registered_and_valid():
    """Asserts every spec file of envs/ validates and is registered under vv_mujoco/ with the env entry point."""
    assert len(available_specs()) == len(IDS) >= 6
    for name in available_specs():
        config = load_spec(name)
        assert config.id.startswith("vv_mujoco/") and config.id in gym.registry
        assert gym.spec(config.id).entry_point == ENTRY_POINT
    kinds = {(type(load_spec(n).vehicle.make()).__name__, load_spec(n).actuator.type) for n in available_specs()}
    assert {("QuarterCar", "active"), ("QuarterCar", "semi_active"), ("BicycleCar", "active"), ("HalfCar", "active"),
            ("FullCar", "active")} <= kinds
    assert any(load_spec(n).observation.preview_points > 0 for n in available_specs())


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_and_sb3_check_env_pass_without_warnings(env_id):
    """Asserts gymnasium's and stable-baselines3's check_env raise no error and no warning."""
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped)
        sb3_check_env(gym.make(env_id), warn=True)


def test_action_rate_cost_is_the_squared_change_of_the_action():
    """Asserts the action-rate term is -w mean_c (a - a_prev)^2, starting from a = 0 at reset, for both step paths
    (an action, and a physical force through step_command)."""
    env = vv.make_env("vv_mujoco/QuarterCarActive-v0", overrides={"reward": {"action_rate": 2.0}})
    env.reset(seed=0)
    limit = env.unwrapped.config.actuator.force_limit
    for action, expected in ((0.25, 2.0 * 0.25**2), (0.25, 0.0), (-0.5, 2.0 * 0.75**2)):
        info = env.step(np.array([action], dtype=np.float32))[4]
        assert info["reward_action_rate"] == pytest.approx(-expected, rel=1e-6)
    info = env.unwrapped.step_command([0.5 * limit])[4]
    assert info["reward_action_rate"] == pytest.approx(-2.0, rel=1e-12)


@pytest.mark.parametrize("make", [gym.make, vv.make_env])
def test_an_overridden_episode_length_is_the_length_of_the_episode(make):
    """Asserts an episode of a registered id made with ``timing.episode_seconds`` overridden to 15 s runs its
    1500 control steps at 100 Hz and ends there with its metrics (a time limit registered at the spec's 10 s would
    truncate it after 1000), and a 5 s override ends after 500."""
    for seconds in (15.0, 5.0):
        env = make("vv_mujoco/QuarterCarActive-v0", overrides={"timing": {"episode_seconds": seconds}})
        env.reset(seed=0)
        steps, done, info = 0, False, {}
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(1, dtype=np.float32))
            steps += 1
            done = terminated or truncated
        assert steps == round(100 * seconds) and truncated and not terminated
        assert info["episode_metrics"]["steps"] == steps


@pytest.mark.parametrize("env_id", IDS)
def test_thousand_random_steps_stay_in_the_observation_space(env_id):
    """Asserts 1000 random steps give finite float32 observations inside the space, finite rewards equal to the sum
    of the info terms, and truncation exactly at the episode length."""
    env = gym.make(env_id)
    env.action_space.seed(0)
    obs, info = env.reset(seed=0)
    assert {"road_class", "speed", "road_seed"} <= set(info)
    steps = 0
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
        assert obs.dtype == np.float32 and env.observation_space.contains(obs)
        assert np.isfinite(reward)
        assert reward == sum(info[f"reward_{t}"] for t in REWARD_TERMS)
        if terminated or truncated:
            assert "episode_metrics" in info and np.isfinite(info["episode_metrics"]["reward"])
            assert truncated == (steps == env.unwrapped.max_episode_steps)
            obs, info = env.reset()
            steps = 0


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_gives_identical_trajectories(env_id):
    """Asserts two environments with the same seed and actions give bit-identical observations, rewards and infos,
    and a different seed a different road."""
    def rollout(seed):
        env = gym.make(env_id)
        env.action_space.seed(seed)
        out = [env.reset(seed=seed)[0]]
        for _ in range(150):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            out.append((obs, reward, terminated, truncated, {k: v for k, v in info.items()}))
        return out

    a, b, c = rollout(7), rollout(7), rollout(8)
    assert np.array_equal(a[0], b[0])
    for x, y in zip(a[1:], b[1:]):
        assert np.array_equal(x[0], y[0]) and x[1:4] == y[1:4] and x[4] == y[4]
    assert any(not np.array_equal(x[0], z[0]) for x, z in zip(a[1:], c[1:]))


@pytest.mark.parametrize("env_id", IDS)
def test_env_pickles_mid_episode_and_continues_identically(env_id):
    """Asserts a pickled environment (mid-episode) continues exactly like the original."""
    env = gym.make(env_id)
    env.reset(seed=3)
    actions = np.random.default_rng(0).uniform(-1, 1, (60, env.action_space.shape[0])).astype(np.float32)
    for a in actions[:30]:
        env.step(a)
    clone = pickle.loads(pickle.dumps(env))
    for a in actions[30:]:
        o1, r1, *_ = env.step(a)
        o2, r2, *_ = clone.step(a)
        assert np.array_equal(o1, o2) and r1 == r2


def test_gymnasium_make_vec_and_sb3_make_vec_env_step():
    """Asserts gymnasium.make_vec (sync) and SB3's make_vec_env build and step batches of the environment."""
    from stable_baselines3.common.env_util import make_vec_env

    venv = gym.make_vec("vv_mujoco/QuarterCarActive-v0", num_envs=2, vectorization_mode="sync")
    obs, _ = venv.reset(seed=0)
    obs, reward, terminated, truncated, info = venv.step(venv.action_space.sample())
    assert obs.shape == (2, 14) and reward.shape == (2,) and "reward_comfort" in info
    venv.close()
    senv = make_vec_env("vv_mujoco/FullCarActive-v0", n_envs=2, seed=0)
    obs = senv.reset()
    obs, reward, done, info = senv.step(np.zeros((2, 4), dtype=np.float32))
    assert obs.shape == (2, 32) and len(info) == 2
    senv.close()


def _simulator_for(env):
    base = env.unwrapped
    return vv.Simulator(base.vehicle, base.road, base.speed, timestep=base.physics_dt)


@pytest.mark.parametrize("env_id", ["vv_mujoco/QuarterCarActive-v0", "vv_mujoco/FullCarActive-v0",
                                    "vv_mujoco/QuarterCarSemiActive-v0"])
def test_passive_episode_reproduces_simulator_run_metrics_exactly(env_id):
    """Asserts a passive episode (zero force, or the damping cs) has exactly the ride metrics of Simulator.run on
    the same road, speed and timestep, and a bit-identical trajectory."""
    env = gym.make(env_id)
    info, _ = run_episode(env, make_policy("passive", env), seed=11)
    base = env.unwrapped
    reference = _simulator_for(env).run(base.max_episode_steps * base.dt)
    assert info["episode_metrics"] | ride_metrics(reference, travel_limit=0.08) == info["episode_metrics"]
    assert np.array_equal(base.trajectory().suspension_travel, reference.suspension_travel)


@pytest.mark.parametrize("env_id", ["vv_mujoco/QuarterCarActive-v0", "vv_mujoco/BicycleCarActive-v0",
                                    "vv_mujoco/FullCarActive-v0"])
def test_skyhook_episode_reproduces_simulator_run_with_zero_order_hold_exactly(env_id):
    """Asserts a skyhook episode equals Simulator.run with the same controller held over each control period (and
    clipped to the force limit): identical metrics and a bit-identical trajectory."""
    env = gym.make(env_id)
    policy = make_policy("skyhook", env)
    info, _ = run_episode(env, policy, seed=5)
    base = env.unwrapped
    held = ZeroOrderHold(policy.controller, base.frame_skip, clip=base.config.actuator.force_limit)
    reference = _simulator_for(env).run(base.max_episode_steps * base.dt, controller=held)
    expected = ride_metrics(reference, travel_limit=0.08)
    assert {k: info["episode_metrics"][k] for k in expected} == expected
    assert np.array_equal(base.trajectory().actuator_force, reference.actuator_force)
    assert np.abs(reference.actuator_force).max() > 10.0  # the controller did act


def test_lqr_average_cost_matches_the_analytic_lqr_cost(measure):
    """Asserts the LQR policy's mean cost over 60 s episodes on a class B road at 20 m/s (no lift-off) is within
    2 % of LQR.expected_cost (Riccati gain, spectral Lyapunov-equivalent integral over the same ISO band). The
    residual is the 100 Hz zero-order hold and the 1 ms integration (about +1 % here)."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0", overrides={**LINEAR_ROAD, "timing": {"episode_seconds": 60.0},
                                                                "actuator": {"force_limit": 1e5}})
    base = env.unwrapped
    policy = make_policy("lqr", env)
    lqr = policy.controller
    costs = []
    for seed in (0, 1):
        info, _ = run_episode(env, policy, seed=seed)
        assert info["episode_metrics"]["separation_fraction"] == 0.0 and info["episode_metrics"]["travel_use"] < 1
        tr = base.trajectory()
        keep = tr.t >= 2.0  # the start transient of the road's first slope
        series = {"body_accel": tr.body_accel, "suspension_travel": tr.suspension_travel[:, 0],
                  "tire_deflection": (tr.tire_force[:, 0] - tr.static_tire_force[0]) / base.vehicle.kt,
                  "force": tr.actuator_force[:, 0]}
        costs.append(sum(lqr.term_weights[k] * np.mean(v[keep] ** 2) for k, v in series.items()))
    expected = lqr.expected_cost(vv.RoadPSD.iso8608("B", n_min=0.011, n_max=2.83), 20.0)
    measure("LQR mean cost in the env vs LQR.expected_cost, rel. error", abs(np.mean(costs) / expected - 1.0), 0.02,
            costs)
    assert lqr.expected_cost(vv.RoadPSD.iso8608("B", n_min=0.011, n_max=2.83), 20.0, passive=True) > expected


LQ_IDS = [i for i in IDS if "ActiveLQ" in i]  # the lq tasks; without preview, their optimum is the LQR
FULL_STATE_LQ_IDS = [i for i in LQ_IDS if "Preview" not in i and "Measured" not in i]


@pytest.mark.parametrize("env_id", LQ_IDS)
def test_lq_reward_is_the_lqr_cost_of_the_record_per_physics_step(env_id):
    """Asserts that on every lq task each step's reward is minus the mean over its physics steps of the LQR's cost
    ``w_a a^2 + w_p pitch''^2 + w_r roll''^2 + sum_c (w_s x_c^2 + w_t d_c^2 + w_u F_c^2)``, rebuilt from the
    episode's record (the Simulator's Trajectory fields; d = dynamic tire force / kt) with the spec's weights, under
    small random actions (rtol 1e-9)."""
    env = gym.make(env_id)
    base = env.unwrapped
    rng = np.random.default_rng(0)
    env.reset(seed=5)
    rewards = [env.step(rng.uniform(-0.05, 0.05, env.action_space.shape).astype(np.float32))[1] for _ in range(150)]
    w, tr = base.config.reward.lq, base.trajectory()
    kt = np.array([c.kt for c in base.vehicle.layout().corners])
    dofs = base.vehicle.layout().dofs
    cost = (w["body_accel"] * tr.body_accel**2 + w["pitch_accel"] * tr.pitch_accel**2 * ("pitch" in dofs)
            + w["roll_accel"] * tr.roll_accel**2 * ("roll" in dofs)
            + (w["suspension_travel"] * tr.suspension_travel**2
               + w["tire_deflection"] * ((tr.tire_force - tr.static_tire_force) / kt)**2
               + w["force"] * tr.actuator_force**2).sum(axis=1))
    np.testing.assert_allclose(rewards, -cost.reshape(len(rewards), -1).mean(axis=1), rtol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("env_id", FULL_STATE_LQ_IDS)
def test_lq_task_costs_meet_the_analytic_passive_cost_and_the_lqr_reaches_its_optimum(env_id, measure):
    """Asserts, over four 60 s episodes on class B at 20 m/s (the first 2 s left out): the passive car's mean cost
    per step is within 1 % of the analytic passive cost (envs.optimum.lq_optimum, passive=True: the twin's spectral
    cost), and the LQR policy's cost, relative to the passive car's on the same roads, achieves at least 85 % of the
    improvement the analytic optimum LQR.expected_cost promises, and no more than 102 % of it. The LQR is optimal
    for continuous control; the environment holds its force for 10 ms, which costs the last few percent."""
    from vv_mujoco.envs.optimum import lq_optimum

    env = gym.make(env_id, overrides={**LINEAR_ROAD, "timing": {"episode_seconds": 60.0}})
    costs = {}
    for name in ("passive", "lqr"):
        policy = make_policy(name, env)
        costs[name] = []
        for seed in range(4):
            obs, _ = env.reset(seed=seed)
            rewards = []
            for _ in range(env.unwrapped.max_episode_steps):
                obs, reward, terminated, truncated, _ = policy.step(env, obs)
                rewards.append(reward)
            costs[name].append(-np.mean(rewards[200:]))
    config = env.unwrapped.config
    passive, optimum = lq_optimum(config, "B", 20.0, passive=True), lq_optimum(config, "B", 20.0)
    measure("lq tasks: passive mean cost vs the analytic cost, rel. error", abs(np.mean(costs["passive"]) / passive
                                                                               - 1), 0.01)
    reached = (1 - np.mean(costs["lqr"]) / np.mean(costs["passive"])) / (1 - optimum / passive)
    measure("lq tasks: 1 - LQR's fraction of the optimal improvement", 1 - reached, 0.15)
    assert reached <= 1.02


@pytest.mark.slow
def test_preview_lq_task_the_preview_lqr_beats_the_lqr_and_reaches_most_of_the_preview_optimum(measure):
    """Asserts on QuarterCarActiveLQPreview-v0 (two 30 s episodes, class B, 20 m/s): the preview_lqr policy's mean cost
    is below the lqr policy's on the same roads, and reaches at least 75 % of the improvement over the passive car
    that the preview optimum (PreviewLQR.expected_cost, 1 m ahead) promises. The preview's feedforward varies faster
    than the LQR's feedback, so the 10 ms hold of the force costs it more (about 80 % reached, against 93-96 % for the
    LQR on its task)."""
    from vv_mujoco.envs.optimum import lq_optimum

    env = gym.make("vv_mujoco/QuarterCarActiveLQPreview-v0", overrides={**LINEAR_ROAD, "timing": {"episode_seconds":
                                                                                                 30.0}})
    costs = {}
    for name in ("passive", "lqr", "preview_lqr"):
        policy = make_policy(name, env)
        rewards = []
        for seed in range(2):
            obs, _ = env.reset(seed=seed)
            for k in range(env.unwrapped.max_episode_steps):
                obs, reward, *_ = policy.step(env, obs)
                rewards.append(reward) if k >= 200 else None
        costs[name] = -np.mean(rewards)
    config = env.unwrapped.config
    passive, optimum = lq_optimum(config, "B", 20.0, passive=True), lq_optimum(config, "B", 20.0)
    assert costs["preview_lqr"] < costs["lqr"]
    reached = (1 - costs["preview_lqr"] / costs["passive"]) / (1 - optimum / passive)
    measure("lq preview task: 1 - preview LQR's fraction of the optimal improvement", 1 - reached, 0.25)


def test_comfort_reward_is_the_episode_a_w_of_the_metrics():
    """Asserts the comfort terms of an episode sum to -steps x a_w^2, a_w from metrics.ride_metrics (the same Wk
    filter at the physics rate, from rest), and the weighted_accel observation is that filter's state."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0")
    env.reset(seed=9)
    env.action_space.seed(9)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += info["reward_comfort"]
        if terminated or truncated:
            break
    a_w = info["episode_metrics"]["a_w"]
    assert total == pytest.approx(-info["episode_metrics"]["steps"] * a_w**2, rel=1e-9)
    # the observed filter state is in input-normal coordinates, so its squared norm is x' P^-1 x for the state x of
    # any realization of the Wk filter after the episode's CG acceleration, P that realization's Gramian for a unit
    # white input. Here: scipy's sosfilt from rest, whose state is the transposed direct form II of each section.
    import scipy.linalg
    import scipy.signal

    base = env.unwrapped
    names = base.observation_names
    state = obs[names.index("weighted_accel_state0"):names.index("weighted_accel_state7") + 1] / 0.2
    sos = vv.metrics.weighting_sos(1.0 / base.physics_dt, "k")
    _, final = scipy.signal.sosfilt(sos, base.trajectory().body_accel, zi=np.zeros((sos.shape[0], 2)))
    A, B = np.zeros((0, 0)), np.zeros((0, 1))
    C, D = np.zeros((1, 0)), np.ones((1, 1))  # the cascade so far: y = C x + D u
    for b0, b1, b2, _, a1, a2 in sos:  # one section of transposed direct form II, fed the cascade's output
        As, Bs, Cs = np.array([[-a1, 1.0], [-a2, 0.0]]), np.array([[b1 - a1 * b0], [b2 - a2 * b0]]), np.array([[1.0, 0]])
        A = np.block([[A, np.zeros((A.shape[0], 2))], [Bs @ C, As]])
        B = np.vstack([B, Bs @ D])
        C, D = np.hstack([b0 * C, Cs]), b0 * D
    gramian = scipy.linalg.solve_discrete_lyapunov(A, B @ B.T)
    x = final.ravel()
    # the observation is float32 (relative rounding 6e-8 per entry; 1e-7 measured on the squared norm)
    assert float(state @ state) == pytest.approx(float(x @ np.linalg.solve(gramian, x)), rel=1e-6)


@pytest.mark.parametrize("env_id", ["vv_mujoco/QuarterCarActive-v0", "vv_mujoco/QuarterCarSemiActive-v0"])
def test_relative_to_passive_reward_subtracts_a_separate_passive_episode_on_the_same_road(env_id):
    """Asserts the wrapped reward plus the reward of a separately run passive episode on the same road (seed,
    class and speed) is the plain reward at every step, observations and episode metrics are the plain env's,
    and zero active force earns exactly 0."""
    from vv_mujoco.envs.wrappers import RelativeToPassive

    plain, wrapped = gym.make(env_id), RelativeToPassive(gym.make(env_id))
    _, info = wrapped.reset(seed=4)
    _, ref_info = plain.reset(seed=4)
    assert info == ref_info
    passive = _episode_rewards(gym.make(env_id), make_policy("passive", plain), info["road_seed"])
    wrapped.action_space.seed(4)
    for k in range(plain.unwrapped.max_episode_steps):
        action = wrapped.action_space.sample()
        obs, reward, terminated, truncated, info = wrapped.step(action)
        ref_obs, ref_reward, *_, ref_info = plain.step(action)
        assert reward + passive[k] == pytest.approx(ref_reward, rel=1e-12, abs=1e-12)
        assert info["reward_passive"] == passive[k] and np.array_equal(obs, ref_obs)
    assert truncated and info["episode_metrics"] == ref_info["episode_metrics"]
    if wrapped.unwrapped.active:  # zero force is the passive car
        wrapped.reset(seed=5)
        assert all(wrapped.step(np.zeros(1, np.float32))[1] == 0.0 for _ in range(200))


def test_relative_to_passive_rejects_vehicle_randomization():
    """Asserts the wrapper refuses a spec whose vehicle changes per episode, naming the field."""
    from vv_mujoco.envs.wrappers import RelativeToPassive

    env = gym.make("vv_mujoco/QuarterCarActive-v0", overrides={"vehicle": {"randomize": {"ms": 0.1}}})
    with pytest.raises(vv.ParameterError, match="vehicle.randomize"):
        RelativeToPassive(env)


def _episode_rewards(env, policy, road_seed) -> list:
    rewards, obs = [], None
    env.reset(options={"road_seed": road_seed})
    while True:
        obs, reward, terminated, truncated, _ = policy.step(env, obs)
        rewards.append(reward)
        if terminated or truncated:
            return rewards


def test_semi_active_constant_damping_equals_a_car_with_that_damper():
    """Asserts commanding a constant damping c gives the trajectory of the same car with cs = c (the damper law is
    applied at every physics step), to round-off."""
    env = gym.make("vv_mujoco/QuarterCarSemiActive-v0", overrides=LINEAR_ROAD)
    env.reset(seed=2)
    base = env.unwrapped
    for _ in range(300):
        env.unwrapped.step_command([2500.0])
    import dataclasses

    car = dataclasses.replace(base.vehicle, cs=2500.0)
    reference = vv.Simulator(car, base.road, base.speed, timestep=base.physics_dt).run(3.0)
    np.testing.assert_allclose(base.trajectory().body_accel, reference.body_accel, rtol=0, atol=1e-9)


def test_active_force_and_action_mapping():
    """Asserts action 1 commands +force_limit (3 kN), actions are clipped, and a first-order lag follows
    1 - exp(-t/tau) within 1e-9 (MuJoCo filterexact)."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0", overrides=LINEAR_ROAD)
    env.reset(seed=0)
    env.step(np.array([3.0], dtype=np.float32))
    assert np.all(env.unwrapped.trajectory().actuator_force == 3000.0)
    lag = gym.make("vv_mujoco/QuarterCarActiveLag-v0", overrides=LINEAR_ROAD)
    lag.reset(seed=0)
    for _ in range(5):
        obs, *_ = lag.step(np.array([1.0], dtype=np.float32))
    force = lag.unwrapped.trajectory().actuator_force[:, 0]
    t = np.arange(force.size) * 1e-3
    np.testing.assert_allclose(force, 3000.0 * -np.expm1(-t / 0.02), rtol=0, atol=1e-9)
    assert obs[-1] == 1.0  # the previous action is observed


def test_preview_observation_is_the_road_ahead_of_the_wheel():
    """Asserts the preview entries are the road heights 0.25-2 m ahead of the wheel relative to the road under it
    (scaled by 20)."""
    env = gym.make("vv_mujoco/QuarterCarActivePreview-v0")
    obs, _ = env.reset(seed=4)
    for _ in range(50):
        obs, *_ = env.step(np.zeros(1, dtype=np.float32))
    base = env.unwrapped
    s = base.speed * 50 * base.dt
    ahead = s + 0.25 * np.arange(1, 9)
    expected = 20.0 * (base.road(ahead) - base.road(s))
    np.testing.assert_allclose(obs[-8:], expected, rtol=1e-5, atol=1e-6)
    assert base.observation_names[-1] == "preview8"


def test_full_state_observation_option():
    """Asserts observation.signals = ["state"] gives the twin's coordinates, rates and road heights at the control
    instant (scaled), zero at the start."""
    env = gym.make("vv_mujoco/FullCarActive-v0", overrides={"observation": {"signals": ["state"]}})
    obs, _ = env.reset(seed=0)
    base = env.unwrapped
    assert obs.shape == (2 * 7 + 4,) and np.abs(obs).max() < 1e-9
    for _ in range(20):
        obs, *_ = env.step(np.zeros(4, dtype=np.float32))
    state = base.vehicle_state()
    np.testing.assert_allclose(obs[:7], 20 * state.q, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(obs[7:14], 2 * state.qdot, rtol=1e-5, atol=1e-6)


def test_bump_stop_strike_terminates_with_the_remaining_steps_penalty():
    """Asserts a travel beyond limits.bump_stop terminates the episode with penalty x (1 + steps left)."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0", overrides={**LINEAR_ROAD, "limits": {"bump_stop": 0.02,
                                                                                         "terminate": True}})
    env.reset(seed=0)
    for k in range(1, 1001):
        obs, reward, terminated, truncated, info = env.step(np.array([1.0], dtype=np.float32))
        if terminated:
            break
    assert terminated and not truncated and info["bump_stop_strike"] and info["travel_max"] > 0.02
    assert info["reward_penalty"] == -10.0 * (1 + 1000 - k)
    assert info["episode_metrics"]["bump_stop_strikes"] == 1
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.step(np.zeros(1, dtype=np.float32))


def test_diverging_simulation_terminates_with_a_finite_observation():
    """Asserts a blow-up (a NaN injected into the state the next step starts from; MuJoCo warns and resets) ends
    the episode as diverged with the last finite observation, a finite reward and the termination penalty."""
    env = gym.make("vv_mujoco/QuarterCarActive-v0")
    env.reset(seed=0)
    base = env.unwrapped
    for _ in range(10):
        last, *_ = env.step(np.zeros(1, dtype=np.float32))
    base.cars.state(0)[1:3] = np.nan  # a view of the record the next period starts from
    obs, reward, terminated, truncated, info = env.step(np.zeros(1, dtype=np.float32))
    assert terminated and info["diverged"] and info["episode_metrics"]["diverged"]
    assert np.array_equal(obs, last) and np.isfinite(obs).all()
    assert reward == -10.0 * (1 + 1000 - 11)


def test_user_spec_file_and_vehicle_randomization(tmp_path):
    """Asserts vv.make_env builds an env from a user's TOML file, and vehicle randomization is seeded: the same
    seed gives the same car, another seed another car, each within the spec's range."""
    path = tmp_path / "my_env.toml"
    path.write_text('id = "mine/Bus-v0"\n[vehicle]\npreset = "bus_quarter_car"\nrandomize = { ms = 0.2 }\n'
                    '[actuator]\nforce_limit = 5000.0\n[timing]\nepisode_seconds = 2.0\n')
    env = vv.make_env(str(path))
    assert env.unwrapped.max_episode_steps == 200
    masses = []
    for seed in (1, 1, 2):
        env.reset(seed=seed)
        masses.append(env.unwrapped.vehicle.ms)
    assert masses[0] == masses[1] != masses[2] and all(2000 <= m <= 3000 for m in masses)
    obs, *_ = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize("table, match", [
    ({"vehicle": {"preset": "no_such_car"}}, r"vehicle.preset must be one of"),
    ({"road": {"classes": ["Z"]}}, r"road.classes\[0\] must be one of"),
    ({"road": {"speed": 0.0}}, r"road.speed must be a number in \(0"),
    ({"road": {"speed": [30.0, 10.0]}}, r"road.speed must be a \[low, high\] range"),
    ({"observation": {"signals": ["body_acel"]}}, r"did you mean 'body_accel'"),
    ({"timing": {"control_hz": 300}}, r"timing.control_hz must divide physics_hz = 1000"),
    ({"timing": {"episode_seconds": 0.005}}, r"timing.episode_seconds must be a whole number"),
    ({"actuator": {"type": "semi_active", "c_min": 100.0}}, r"actuator.c_max is required"),
    ({"actuator": {"type": "semi_active", "c_min": 10.0, "c_max": 5.0}}, r"actuator.c_max must be > c_min"),
    ({"actuator": {"force_limit": -1.0}}, r"actuator.force_limit must be a number in \(0"),
    ({"reward": {"tire_lod": 1.0}}, r"reward.tire_lod is not a known key.*did you mean 'tire_load'"),
    ({"limits": {"bump_stop": 0.0}}, r"limits.bump_stop must be"),
    ({"road": {"events": [{"type": "Bump", "height": 0.1}]}}, r"road.events\[0\].type must be one of"),
    ({"road": {"events": [{"type": "Pothole", "height": 0.1}]}}, r"road.events\[0\].height does not apply"),
    ({"road": {"events": [{"type": "CosineBump", "height": 0.1, "start": -1.0}]}}, r"road.events\[0\].start must be"),
    ({"road": {"events": [{"type": "Step", "height": [-0.01, 0.02]}]}},
     r"road.events\[0\].height must be non-zero and of one sign"),
    ({"vehicle": {"stops": {"compression": 0.08, "rebound": 0.08}}}, r"vehicle.stops.ratio is required"),
    ({"vehicle": {"stops": {"compression": 0.08, "rebound": 0.08, "ratio": 10.0, "k3": 1.0}}},
     r"vehicle.stops.k3 is not a known key"),
    ({"vehicle": {"stops": {"compression": 0.08, "rebound": 0.3, "ratio": 10.0}}},
     r"vehicle.stops gives an invalid vehicle: BumpStops.rebound must be in \(0, 0.18"),
    ({"vehicle": {"randomize": {"ks": 0.2}, "stops": {"compression": 0.08, "rebound": 0.08, "ratio": 1.1}}},
     r"vehicle.stops.ratio must be a number in \[1.2, 10000\]"),
    ({"extra": 1}, r"extra is not a known key"),
    ({"reward": {"kind": "quadratic"}}, r"reward.kind must be one of \['ride', 'lq'\]"),
    ({"reward": {"lq": {"force": 1.0}}}, r"reward.lq applies to kind = 'lq'"),
    ({"reward": {"kind": "lq", "travel": 1.0}}, r"reward.travel applies to kind = 'ride'"),
    ({"reward": {"kind": "lq", "weighting": "Wk"}}, r"reward.weighting must be 'none' with kind = 'lq'"),
    ({"reward": {"kind": "lq", "lq": {"travel": 1.0}}}, r"reward.lq.travel is not a known key"),
    ({"reward": {"kind": "lq", "lq": {"force": -1.0}}}, r"reward.lq.force must be a number in \[0, 1e\+12\]"),
    ({"reward": {"kind": "lq"}, "actuator": {"type": "semi_active", "c_min": 100.0, "c_max": 3000.0}},
     r"reward.kind 'lq' needs type = 'active'"),
    ({"reward": {"kind": "lq", "lq": {k: 0.0 for k in vv.control.DEFAULT_LQR_WEIGHTS}}}, r"reward.lq needs a weight > 0"),
    ({"vehicle": {"preset": "jazar_full_car"}, "reward": {"kind": "lq", "lq": {"force": 0.0}}},
     r"reward.lq has no LQR on this vehicle: .*give 'force' a weight > 0"),
])
def test_spec_errors_name_the_field_and_the_allowed_range(table, match):
    """Asserts malformed specs raise SpecError naming the field and what is allowed."""
    raw = {"id": "test/Bad-v0", "vehicle": {"preset": "passenger_quarter_car"}}
    for key, value in table.items():
        raw[key] = {**raw.get(key, {}), **value} if isinstance(value, dict) else value
    with pytest.raises(SpecError, match=match):
        load_spec(raw)


def test_unknown_spec_names_the_shipped_ones():
    """Asserts an unknown spec name raises FileNotFoundError with the shipped names and a close match."""
    with pytest.raises(FileNotFoundError, match="Did you mean 'quarter_car_active'"):
        load_spec("quarter_car_activ")


def test_check_env_passes_with_rendering(offscreen_gl):
    """Asserts gymnasium's check_env (which then renders too) passes without warnings in rgb_array mode."""
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make("vv_mujoco/HalfCarActive-v0", render_mode="rgb_array", width=160, height=120).unwrapped)


@pytest.mark.parametrize("env_id", ["vv_mujoco/QuarterCarActive-v0", "vv_mujoco/FullCarActive-v0"])
def test_rgb_frames_are_nonempty_and_change_as_the_car_moves(env_id, offscreen_gl):
    """Asserts render_mode='rgb_array' gives (height, width, 3) uint8 frames with the road drawn, changing as the car
    drives."""
    env = gym.make(env_id, render_mode="rgb_array", width=240, height=180)
    env.reset(seed=1)
    frames = [env.render()]
    for _ in range(4):
        for _ in range(10):
            env.step(env.action_space.sample())
        frames.append(env.render())
    env.close()
    assert frames[0].shape == (180, 240, 3) and frames[0].dtype == np.uint8
    assert all(f.std() > 5 for f in frames)
    assert min(np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames, frames[1:])) > 0.05


def test_env_class_rejects_a_bad_render_mode_and_reset_options():
    """Asserts a bad render_mode or reset option raises ParameterError naming what is allowed."""
    with pytest.raises(vv.ParameterError, match="render_mode"):
        SuspensionEnv("quarter_car_active", render_mode="human")
    env = SuspensionEnv("quarter_car_active")
    with pytest.raises(vv.ParameterError, match="reset options"):
        env.reset(options={"sped": 3})


@pytest.mark.parametrize("env_id", IDS)
def test_out_of_range_reset_options_and_commands_are_refused_on_every_id(env_id):
    """Asserts, on every registered id, that a speed beyond the spec's range (1e6 m/s, which would allocate
    gigabytes of road), a negative speed, an unknown ISO class and an unknown option raise ParameterError naming
    the option and its range, that a non-finite step_command is refused, and that the env then still resets and
    steps (unwrapped: gymnasium's own checker wrapper does not recover from a refused first reset)."""
    env = gym.make(env_id).unwrapped
    for options, match in (({"speed": 1e6}, r"options\['speed'\] must be a number in \(0, \d+\] m/s"),
                           ({"speed": -1.0}, r"options\['speed'\]"), ({"road_class": "Z"}, r"ISO 8608 class"),
                           ({"bogus": 1}, r"reset options must be among")):
        with pytest.raises(vv.ParameterError, match=match):
            env.reset(seed=0, options=options)
    env.reset(seed=0)
    with pytest.raises(vv.ParameterError, match="finite"):
        env.step_command(np.full(env.action_space.shape, np.nan))
    obs, reward, *_ = env.step(np.zeros(env.action_space.shape, np.float32))
    assert np.isfinite(obs).all() and np.isfinite(reward)
    env.close()


@pytest.mark.slow
def test_benchmark_scores_the_lqr_near_the_optimum_and_above_the_tuned_skyhook():
    """Asserts envs.benchmark.score on QuarterCarActiveLQ-v0 (class C, 20 m/s, three held-out 20 s roads): the passive
    car scores exactly 0; the LQR, optimal among linear state feedbacks, scores above the tuned skyhook (a linear
    state feedback too) and reaches 85-105 % of the optimal improvement; the clipped-optimal semi-active damper
    scores between the passive car and the LQR it clips (Tseng & Hrovat 2015); every linear baseline's measured
    cost is within 5 % of the twin's expected cost for its gain (one realization of 18 s per road)."""
    from vv_mujoco.envs.benchmark import score

    rows = {r.policy: r for r in score("vv_mujoco/QuarterCarActiveLQ-v0", seeds=3, episode_seconds=20.0,
                                       classes=["C"], speeds=[20.0])}
    assert rows["passive"].fraction == 0.0
    assert rows["lqr"].fraction > rows["skyhook"].fraction
    assert 0.85 <= rows["lqr"].fraction <= 1.05
    assert 0.0 < rows["clipped_optimal"].fraction < rows["lqr"].fraction
    for name in ("passive", "skyhook", "hybrid", "groundhook", "lqr"):
        assert rows[name].cost == pytest.approx(rows[name].expected, rel=0.05), name


def test_a_nonlinear_suite_is_the_book_stops_and_the_clipped_force_on_a_simulator_car_built_by_hand():
    """Asserts the rough suite's quarter car is the passenger quarter car with bump stops 8 cm either way at slope
    10 ks (Jazar & Marzbani 2024, eq. 3.3) and a force limit of 0.8 ms g: an LQR episode (class E, 20 m/s) equals,
    bit for bit, Simulator.run of that car built here with vv.BumpStops, under the LQR held over each control
    period and clipped at that limit; on that road the stops are struck and the force reaches its limit. The events
    suite's road is the class B realization plus its events, the step a ramp to 3 cm over 0.2 m at 100 m."""
    from vv_mujoco.envs.benchmark import SUITES
    from vv_mujoco.envs.episodes import make_road

    with gym.make("vv_mujoco/QuarterCarActiveLQ-v0") as probe:
        config = probe.unwrapped.config
    env = gym.make("vv_mujoco/QuarterCarActiveLQ-v0", overrides=SUITES["rough"].overrides(config))
    policy = make_policy("lqr", env)
    env.reset(seed=0, options={"road_class": "E", "speed": 20.0, "road_seed": 1_000_000})
    for _ in range(env.unwrapped.max_episode_steps):
        policy.step(env, None)
    base = env.unwrapped
    car = vv.presets.passenger_quarter_car()
    limit = base.config.actuator.force_limit
    assert limit == pytest.approx(0.8 * car.ms * 9.81, rel=1e-12)
    built = vv.QuarterCar(car.ms, car.mu, car.ks, car.cs, car.kt, stops=vv.BumpStops(0.08, 0.08, 10 * car.ks))
    held = ZeroOrderHold(policy.controller, base.frame_skip, clip=limit)
    with warnings.catch_warnings():  # the wheel flies on this road: the comparison is bit for bit, not of accuracy
        warnings.simplefilter("ignore", RuntimeWarning)
        reference = vv.Simulator(built, base.road, base.speed, timestep=base.physics_dt).run(
            base.max_episode_steps * base.dt, controller=held)
    assert np.array_equal(base.trajectory().suspension_travel, reference.suspension_travel)
    assert np.array_equal(base.trajectory().actuator_force, reference.actuator_force)
    assert np.abs(reference.actuator_force).max() == pytest.approx(limit, rel=1e-12)
    assert np.abs(reference.suspension_travel).max() > 0.08
    events = load_spec("quarter_car_active_lq", overrides=SUITES["events"].overrides(config))
    plain = load_spec("quarter_car_active_lq", overrides={"timing": {"episode_seconds": 15.0}})
    x = np.linspace(95.0, 105.0, 201)
    step = make_road(events, base.plant.layout, "B", 10.0, 7)(x) - make_road(plain, base.plant.layout, "B", 10.0, 7)(x)
    assert np.allclose(step, 0.03 * np.clip((x - 100.0) / 0.2, 0.0, 1.0), atol=1e-12)


@pytest.mark.slow
def test_the_nonlinear_suites_strike_the_stops_and_lift_wheels_off_where_the_linear_one_does_not():
    """Asserts on held-out roads (envs.benchmark.score, 2 roads each) for the passive quarter car: no stop strike
    and no lift-off on the linear suite at class B and 10 m/s; stop strikes on the events suite at 10 m/s; lift-off
    (ride_metrics' separation share > 1 %) and strikes on the rough suite at class E and 20 m/s. The clipped LQR
    stays below the limit 0.8 ms g in r.m.s. and lowers the cost there, and no optimum is claimed (NaN)."""
    from vv_mujoco.envs.benchmark import score

    task = "vv_mujoco/QuarterCarActiveLQ-v0"

    def rows(suite, classes, speed):
        return {r.policy: r for r in score(task, suite=suite, seeds=2, classes=classes, speeds=[speed])}

    linear, events, rough = rows("linear", ["B"], 10.0), rows("events", None, 10.0), rows("rough", ["E"], 20.0)
    assert linear["passive"].strikes == 0 and linear["passive"].separation == 0
    assert events["passive"].strikes > 0 and events["passive"].travel_use > 1.0
    assert rough["passive"].separation > 0.01 and rough["passive"].strikes > 0
    car = vv.presets.passenger_quarter_car()
    assert 0 < rough["lqr"].force_rms < 0.8 * car.ms * 9.81 and rough["lqr"].improvement > 0
    assert np.isnan([rough["lqr"].fraction, rough["lqr"].optimum, rough["lqr"].expected]).all()


def test_semi_active_skyhook_policy_lowers_the_body_acceleration():
    """Asserts make_policy("skyhook") on the semi-active environment (a continuous skyhook damper within the spec's
    [c_min, c_max]) lowers the Wk-weighted body acceleration by more than 15 % against the passive damper on the
    same 30 s class C road at 20 m/s, and raises the dynamic tire load (Karnopp's skyhook trade-off)."""
    metrics = {}
    for name in ("passive", "skyhook"):
        env = gym.make("vv_mujoco/QuarterCarSemiActive-v0", overrides={
            "road": {"classes": ["C"], "speed": 20.0, "events": []}, "timing": {"episode_seconds": 30.0}})
        info, _ = run_episode(env, make_policy(name, env), seed=3)
        metrics[name] = info["episode_metrics"]
    assert metrics["skyhook"]["a_w"] < 0.85 * metrics["passive"]["a_w"]
    assert metrics["skyhook"]["dynamic_tire_load"] > metrics["passive"]["dynamic_tire_load"]


def test_a_policy_whose_episode_ends_before_the_scored_part_gets_nan_not_a_crash():
    """Asserts envs.benchmark.score keeps going when a policy's episodes end within SKIP_SECONDS (here after one
    step): that policy's cost and ride metrics are NaN, and the baselines' rows are scored as usual."""
    from vv_mujoco.envs.benchmark import METRICS, score

    class Quits:
        def step(self, env, obs):
            obs, reward, _, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
            return obs, reward, True, truncated, info

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the mean of no rewards
        rows = {r.policy: r for r in score("vv_mujoco/QuarterCarActiveLQ-v0", {"quits": Quits()}, seeds=2,
                                           episode_seconds=3.0, classes=["B"], speeds=[10.0])}
    assert np.isnan([rows["quits"].cost, *(getattr(rows["quits"], k) for k in METRICS)]).all()
    assert np.isfinite([rows["lqr"].cost, *(getattr(rows["lqr"], k) for k in METRICS)]).all()


@pytest.mark.slow
def test_the_linear_suite_warns_where_the_wheels_lift_off():
    """Asserts envs.benchmark.score on the full car's linear suite at class C and 20 m/s (2 held-out roads) warns
    that the passive car's wheels lift off there, so the fraction is against an optimum assuming a linear task; the
    row's separation share is what ride_metrics measured (> 0)."""
    from vv_mujoco.envs.benchmark import score

    with pytest.warns(RuntimeWarning, match="wheels lift off"):
        rows = score("vv_mujoco/FullCarActiveLQ-v0", seeds=2, classes=["C"], speeds=[20.0])
    assert next(r for r in rows if r.policy == "passive").separation > 0.0


@pytest.mark.parametrize("kwargs, match", [
    (dict(seeds=1), r"seeds must be an int >= 2"),
    (dict(episode_seconds=1.0), r"episode_seconds must exceed SKIP_SECONDS"),
    (dict(classes=["E"]), r"classes must be a non-empty subset of the suite's \['B', 'C'\]"),
    (dict(suite="bumpy"), r"suite must be one of"),
])
def test_benchmark_refuses_bad_settings(kwargs, match):
    """Asserts envs.benchmark.score names the setting it refuses and what is allowed."""
    from vv_mujoco.envs.benchmark import score

    with pytest.raises(vv.ParameterError, match=match):
        score("vv_mujoco/QuarterCarActiveLQ-v0", **kwargs)


@pytest.mark.parametrize("override, field", [({"actuator": {"lag": 0.02}}, "actuator.lag"),
                                             ({"limits": {"penalty": 10.0}}, "limits.penalty"),
                                             ({"vehicle": {"randomize": {"ms": 0.1}}}, "vehicle.randomize"),
                                             ({"vehicle": {"stops": {"compression": 0.08, "rebound": 0.08,
                                                                     "ratio": 10.0}}}, "vehicle.stops")])
def test_lq_optimum_refuses_a_task_that_is_not_the_linear_one(override, field):
    """Asserts lq_optimum names the spec field that makes the task other than the linear one it is the optimum of,
    and accepts a registered id."""
    from vv_mujoco.envs.optimum import lq_optimum

    assert lq_optimum("vv_mujoco/QuarterCarActiveLQ-v0", "C", 20.0) > 0
    with pytest.raises(vv.ParameterError, match=rf"{field} = .* makes it another"):
        lq_optimum(load_spec("quarter_car_active_lq", overrides=override), "C", 20.0)


def test_preview_lqr_policy_is_refused_where_it_cannot_apply():
    """Asserts make_policy('preview_lqr') refuses a task without road preview and a multi-corner car, and unknown
    policy options, naming them."""
    for env_id in ("vv_mujoco/QuarterCarActiveLQ-v0", "vv_mujoco/FullCarActiveLQ-v0"):
        with pytest.raises(vv.ParameterError, match=r"policy 'preview_lqr' needs a one-corner car"):
            make_policy("preview_lqr", gym.make(env_id))
    with pytest.raises(vv.ParameterError, match=r"policy 'skyhook' takes the options \['c_sky'\], got \['csky'\]"):
        make_policy("skyhook", gym.make("vv_mujoco/QuarterCarActive-v0"), csky=5.0)
