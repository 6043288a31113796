"""The simulator: determinism, batched rollouts, the controller path, the active force sign, divergence."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
import scipy.signal

import vv_mujoco as vv

BUMP = vv.roads.CosineBump(0.03, 1.0, start=1.0)


def test_same_inputs_give_bit_identical_runs():
    """Asserts that two runs of the same simulation are identical bit for bit."""
    a = vv.Simulator(vv.presets.passenger_quarter_car(), BUMP, 10.0).run(1.0)
    b = vv.Simulator(vv.presets.passenger_quarter_car(), BUMP, 10.0).run(1.0)
    for field in ("body_accel", "suspension_travel", "tire_force"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))


def test_batched_rollout_equals_single_runs():
    """Asserts that run_batch over parameter sets and roads reproduces single runs exactly."""
    cars = [vv.presets.passenger_quarter_car(), vv.presets.mathworks_quarter_car()]
    roads = [BUMP, vv.roads.CosineBump(0.02, 0.5, start=0.5)]
    sim = vv.Simulator(cars[0], BUMP, 10.0)
    batch = sim.run_batch(1.0, vehicles=cars, roads=roads)
    for car, road, traj in zip(cars, roads, batch):
        single = vv.Simulator(car, road, 10.0).run(1.0)
        np.testing.assert_array_equal(traj.body_accel, single.body_accel)
        np.testing.assert_array_equal(traj.tire_force, single.tire_force)


def test_zero_controller_matches_open_loop_rollout():
    """Asserts that the Python stepping loop with zero force reproduces the rollout path exactly."""
    sim = vv.Simulator(vv.presets.passenger_quarter_car(), BUMP, 10.0)
    open_loop = sim.run(1.0)
    closed = sim.run(1.0, controller=lambda t, state: np.zeros(1))
    np.testing.assert_array_equal(open_loop.body_accel, closed.body_accel)
    np.testing.assert_array_equal(open_loop.suspension_travel, closed.suspension_travel)


def test_positive_active_force_lifts_the_body_and_pushes_the_wheel_down():
    """Asserts the sign convention: a constant +F extends the suspension by F/ks and lifts the body by F/ks."""
    qc = vv.presets.passenger_quarter_car()
    force = 500.0
    traj = vv.Simulator(qc, lambda x: 0 * x, 10.0).run(20.0, controller=lambda t, s: np.array([force]))
    # Static response to a force pair +F on the body, -F on the wheel: travel F/ks, wheel 0, body F/ks.
    assert traj.suspension_travel[-1, 0] == pytest.approx(force / qc.ks, rel=1e-3)
    assert traj.body_disp[-1] == pytest.approx(force / qc.ks, rel=1e-3)
    assert traj.actuator_force[-1, 0] == pytest.approx(force)


def test_controller_sees_current_state():
    """Asserts the controller's state matches the trajectory at the same sample time."""
    seen = []
    sim = vv.Simulator(vv.presets.passenger_quarter_car(), BUMP, 10.0)

    def record(t, state):
        seen.append((t, state.body_disp, state.travel[0], state.body_vel))
        return np.zeros(1)

    traj = sim.run(0.5, controller=record)
    t, disp, travel, vel = map(np.array, zip(*seen))
    np.testing.assert_allclose(t, traj.t, atol=1e-12)
    np.testing.assert_array_equal(disp, traj.body_disp)
    np.testing.assert_allclose(travel, traj.suspension_travel[:, 0], atol=1e-15)
    np.testing.assert_array_equal(vel, traj.body_vel)


@pytest.mark.parametrize("timestep", [0.1, 0.3])
def test_divergence_is_reported_not_returned(timestep):
    """Asserts that an unstable timestep is warned about when the simulator is built, and raises SimulationError
    (runaway state, or MuJoCo's bad-acceleration reset) instead of returning NaN or a silently reset state."""
    with pytest.warns(RuntimeWarning, match="does not resolve the vehicle's fastest mode"):
        sim = vv.Simulator(vv.presets.passenger_quarter_car(), BUMP, 10.0, timestep=timestep)
    with pytest.raises(vv.SimulationError, match="diverged"):
        sim.run(50.0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(speed=0.0), r"speed must be a finite number > 0 m/s"),
    (dict(speed=float("nan")), r"speed must be"),
    (dict(road="bumpy"), r"road must be a callable"),
    (dict(road=(BUMP,)), r"road as a sequence must be \(left, right\)"),
    (dict(timestep=-1e-3), r"timestep must be a finite number > 0 s"),
])
def test_bad_simulator_inputs_raise(kwargs, match):
    """Asserts that invalid speed, road or timestep raise a ParameterError naming the field."""
    args = {"vehicle": vv.presets.passenger_quarter_car(), "road": BUMP, "speed": 10.0, **kwargs}
    with pytest.raises(vv.ParameterError, match=match):
        vv.Simulator(**args)


def test_a_timestep_that_misses_the_fastest_mode_is_warned_and_the_suggested_one_is_accurate():
    """Asserts a 1.6 kHz 1/8 car (m = 1 kg, k = 1e8 N/m, undamped) at the default 0.25 ms step warns, naming the
    timestep and a fitting one; that the warning is deserved (on a 2 mm x 1 m cosine bump at 10 m/s, too gentle to
    lift it off, the heave is off the exact linear response, ``scipy.signal.lsim`` of ``x'' = (k/m)(y - x)`` on a
    1 us grid, by more than 10 % of its peak); and that at the suggested step the run warns no more and is within
    1 % of the reference's peak."""
    car = vv.OneEighthCar(m=1.0, k=1e8, c=0.0)
    bump = vv.roads.CosineBump(0.002, 1.0, start=2.0)
    with pytest.warns(RuntimeWarning, match=r"timestep = 0.00025 s does not resolve") as record:
        coarse = vv.Simulator(car, bump, 10.0).run(0.5)
    suggested = float(str(record[0].message).rsplit("timestep <= ", 1)[1].split(" s")[0])
    grid = np.arange(0.0, 0.5 + 1e-9, 1e-6)
    w2 = car.k / car.m
    exact = scipy.signal.lsim(([w2], [1.0, 0.0, w2]), bump(10.0 * grid), grid)[1]

    def peak_error(traj):
        heave = np.interp(traj.t, grid, exact)
        return np.abs(traj.body_disp - heave).max() / np.abs(heave).max()

    assert peak_error(coarse) > 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        fine = vv.Simulator(car, bump, 10.0, timestep=suggested).run(0.5)
    assert peak_error(fine) <= 0.01


PRESETS = (vv.presets.one_eighth_car, vv.presets.passenger_quarter_car, vv.presets.bus_quarter_car,
           vv.presets.jazar_bicycle_car, vv.presets.jazar_half_car, vv.presets.jazar_full_car)


@pytest.mark.slow
@pytest.mark.parametrize("make", PRESETS, ids=lambda make: make.__name__)
def test_presets_run_silently_at_their_default_step_and_within_2_percent_of_dt_over_8(make):
    """Asserts a preset at its default timestep runs silently on a 5 cm x 1 m cosine bump at 10 m/s (the step-size
    guard before the run, the flight check after it), and that its body displacement, body acceleration, travel and
    dynamic tire force stay within 2 % of their peaks of the same run at dt/8 (compared at the coarse run's
    times)."""
    bump = vv.roads.CosineBump(0.05, 1.0, start=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        sim = vv.Simulator(make(), bump, 10.0)
        coarse = sim.run(1.5)
        fine = vv.Simulator(make(), bump, 10.0, timestep=sim.timestep / 8).run(1.5)
    for name in ("body_disp", "body_accel", "suspension_travel", "tire_force"):
        x, y = np.asarray(getattr(coarse, name)), np.asarray(getattr(fine, name))[::8]
        if name == "tire_force":
            x, y = x - coarse.static_tire_force, y - fine.static_tire_force
        assert np.abs(x - y).max() <= 0.02 * np.abs(y).max(), name


def test_runs_at_the_environments_step_warn_and_the_environments_do_not():
    """Asserts that at 1 ms, the environments' physics step, a Simulator warns for every preset but the 1/8 car
    (their |lambda| dt of 0.04-0.07 exceeds RESOLVED_STEP), while an environment's plant of the same vehicle at the
    same step is silent (COARSE_STEP, the environments' documented guard)."""
    from vv_mujoco.plant import COARSE_STEP, RESOLVED_STEP, Plant

    for make in PRESETS[1:]:
        with pytest.warns(RuntimeWarning, match="does not resolve"):
            vv.Simulator(make(), BUMP, 10.0, timestep=1e-3)
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            plant = Plant(make(), timestep=1e-3, resolved_step=COARSE_STEP)
        assert RESOLVED_STEP < plant.fastest * 1e-3 <= COARSE_STEP
    for env_id in ("vv_mujoco/QuarterCarActive-v0", "vv_mujoco/FullCarActive-v0"):
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            gym.make(env_id).close()


def test_a_long_flight_is_warned_after_the_run_and_the_finer_step_it_names_lands_accurately():
    """Asserts an overdamped quarter car that flies 0.3 s off a 5 cm x 1 m cosine bump at 10 m/s passes the guard
    before the run (|lambda| dt = 0.014) and warns after it; that the warning is deserved (the dynamic tire force is
    off the unilateral-tire ``solve_ivp`` reference by more than 2 % of its peak, at the landing), also at dt/2;
    and that at the timestep it names for comparison (dt/4) the run is silent and within 2 %."""
    from vv_mujoco.plant import RESOLVED_STEP
    from vv_mujoco.reference import reference_response

    car = vv.QuarterCar(63.8, 63.8, 3430.0, 1900.0, 248e3)
    bump = vv.roads.CosineBump(0.05, 1.0, start=2.0)

    def tire_error(traj):
        exact = reference_response(car, bump, 10.0, traj.t).output("tire_force")
        return np.abs(traj.tire_force[:, 0] - traj.static_tire_force[0] - exact).max() / np.abs(exact).max()

    sim = vv.Simulator(car, bump, 10.0)
    assert sim.plant.fastest * sim.timestep <= RESOLVED_STEP
    with pytest.warns(RuntimeWarning, match=r"a wheel flew 0.3\d* s") as record:
        coarse = sim.run(1.5)
    assert tire_error(coarse) > 0.02
    with pytest.warns(RuntimeWarning, match=r"a wheel flew"):
        half = vv.Simulator(car, bump, 10.0, timestep=sim.timestep / 2).run(1.5)
    assert tire_error(half) > 0.02
    finer = float(str(record[0].message).rsplit("timestep = ", 1)[1].split(" s")[0])
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        fine = vv.Simulator(car, bump, 10.0, timestep=finer).run(1.5)
    assert tire_error(fine) <= 0.02


def test_closed_loop_runs_of_one_simulator_from_two_threads_equal_sequential_runs():
    """Asserts two closed-loop runs (different skyhook gains) on one Simulator, started together from two threads,
    give records bit-identical to the same runs one after the other (each run steps MuJoCo data of its own)."""
    import threading

    sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.05, 1.0, start=1.0), speed=10.0)

    def skyhook(gain):
        return lambda t, state: [-gain * state.body_vel]

    gains = (1500.0, 4000.0)
    sequential = [sim.run(1.0, skyhook(g)) for g in gains]
    results = [None, None]
    start = threading.Barrier(2)

    def work(i):
        start.wait()
        results[i] = sim.run(1.0, skyhook(gains[i]))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, sequential):
        np.testing.assert_array_equal(got.body_accel, want.body_accel)
        np.testing.assert_array_equal(got.tire_force, want.tire_force)
    assert not np.array_equal(sequential[0].body_accel, sequential[1].body_accel)


def _joined(chunks, name):
    return np.concatenate([getattr(c, name) for c in chunks])


@pytest.mark.parametrize("case", ["full car, point tire", "quarter car, contact", "quarter car, skyhook"])
def test_streamed_chunks_join_to_the_whole_run_and_their_metrics_equal_its_metrics(case):
    """Asserts the chunks of Simulator.stream, joined, are bit-identical to Simulator.run's record with the point
    tire (open and closed loop) and within 1e-9 of each field's peak in contact mode, their times continue to 1e-9 s,
    and RideMetricsStream over the chunks equals ride_metrics of the whole record to 1e-9 (a_w, vdv, crest factor,
    unweighted acceleration r.m.s., travel r.m.s. and use, dynamic tire load, separation)."""
    tracks = vv.RoadPSD.iso8608("C").sample(160.0, 0.05, seed=3, tracks=0.5)
    controller, tire, car = None, "point", vv.presets.passenger_quarter_car()
    if case.startswith("full car"):
        car = vv.presets.jazar_full_car()
    elif case.endswith("contact"):
        tire = "contact"
    else:
        controller = lambda t, state: [-2500.0 * state.body_vel]  # noqa: E731
    sim = vv.Simulator(car, tracks, 20.0, tire=tire)
    whole = sim.run(6.0, controller)
    chunks = list(sim.stream(6.0, controller, chunk=1.3))
    assert len(chunks) == 5 and chunks[-1].t.size < chunks[0].t.size
    for name in ("body_accel", "body_disp", "suspension_travel", "tire_force", "wheel_disp", "in_contact"):
        want = getattr(whole, name)
        if tire == "point" or name == "in_contact":
            np.testing.assert_array_equal(_joined(chunks, name), want, err_msg=name)
        else:
            np.testing.assert_allclose(_joined(chunks, name), want, rtol=0, atol=1e-9 * np.abs(want).max(),
                                       err_msg=name)
    np.testing.assert_allclose(_joined(chunks, "t"), whole.t, rtol=0, atol=1e-9)
    stream = vv.metrics.RideMetricsStream(1 / sim.timestep, skip=1.0, travel_limit=0.1)
    for chunk in chunks:
        stream.update(chunk)
    reference = vv.metrics.ride_metrics(whole, skip=1.0, travel_limit=0.1)
    streamed = stream.result()
    assert len(streamed) == 4 + 4 * len(whole.corners)
    for key, value in streamed.items():
        assert value == pytest.approx(reference[key], rel=1e-9, abs=1e-15), key


def test_a_streamed_run_holds_one_chunk_in_memory():
    """Asserts the peak traced allocation of a 60 s quarter-car run streamed in 1 s chunks is under a tenth of the
    same run recorded whole (tracemalloc; numpy reports its buffers to it)."""
    import tracemalloc

    sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.RoadPSD.iso8608("C").sample(1300.0, 0.05, seed=1), 20.0)

    def peak(work):
        tracemalloc.start()
        try:
            work()
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()

    stream = vv.metrics.RideMetricsStream(1 / sim.timestep)
    streamed = peak(lambda: [stream.update(chunk) for chunk in sim.stream(60.0, chunk=1.0)])
    whole = peak(lambda: sim.run(60.0))
    assert streamed < 0.1 * whole, (streamed, whole)
    with pytest.raises(vv.ParameterError, match=r"chunk must be .* s"):
        sim.stream(60.0, chunk=0.0)  # refused at the call, before any chunk is asked for
