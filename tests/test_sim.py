"""The simulator: determinism, batched rollouts, the controller path, the active force sign, divergence."""

import warnings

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


@pytest.mark.parametrize("timestep", [None, 1e-3])
def test_presets_resolve_their_modes_at_the_default_and_the_environments_step(timestep):
    """Asserts no preset vehicle warns about its timestep at the default step or at the environments' 1 ms."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        for make in (vv.presets.one_eighth_car, vv.presets.passenger_quarter_car, vv.presets.bus_quarter_car,
                     vv.presets.jazar_bicycle_car, vv.presets.jazar_half_car, vv.presets.jazar_full_car):
            vv.Simulator(make(), vv.roads.CosineBump(0.01, 1.0), 10.0, timestep=timestep)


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
    travel r.m.s. and use, dynamic tire load, separation)."""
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
    assert len(streamed) == 3 + 4 * len(whole.corners)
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
