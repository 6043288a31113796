"""Parameter sweeps: the table against the linear theory and against direct runs, the same table on every backend,
resumption after a kill, and bad input refused."""

import signal
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pandas as pd
import pytest

import vv_mujoco as vv
from vv_mujoco.variants import with_values

CAR = vv.presets.passenger_quarter_car()
BAND = vv.roads.ISO8608_BAND


def small_study(**kw):
    base = dict(vehicles=vv.sweep.grid(CAR, cs=[900.0, 1800.0]), road_classes=["C", "D"], road_seeds=[0, 1],
                speeds=[15.0], duration=2.0, skip=0.5)
    return vv.sweep.Study(**{**base, **kw})


def test_travel_and_tire_load_match_the_twin_over_a_damping_grid(measure):
    """Asserts that the swept quarter car's r.m.s. travel and dynamic tire force over class C at 20 m/s, averaged
    over two road seeds, are within 2 % of LinearModel.rms over the same band (the random-road bar of the
    validation) for dampings from soft to stiff."""
    study = vv.sweep.Study(vv.sweep.grid(CAR, cs=[800.0, 1600.0, 3200.0]), road_classes=["C"], road_seeds=[0, 1],
                           speeds=[20.0], duration=60.0, skip=5.0)
    table = vv.sweep.run(study, progress=False)
    psd = vv.RoadPSD.iso8608("C", n_min=BAND[0], n_max=BAND[1])
    for cs, rows in table.groupby("cs"):
        car = with_values(CAR, {"cs": cs})
        twin = vv.LinearModel(car)
        rms = twin.rms(psd, 20.0, outputs=["suspension_travel", "tire_force"])
        static = twin.static_loads()["tire"]
        measure("sweep travel r.m.s. vs twin, rel. error", abs(rows.travel_rms.mean() / rms["suspension_travel"] - 1),
                2e-2, cs)
        tire = rows.dynamic_tire_load.mean() * static / rms["tire_force"]
        measure("sweep dynamic tire force r.m.s. vs twin, rel. error", abs(tire - 1), 2e-2, cs)


def test_a_row_is_the_metrics_of_a_direct_run_bit_for_bit():
    """Asserts that every row of a sweep (batched, passive and controlled) equals ride_metrics of a Simulator.run of
    the same vehicle, road and controller."""
    skyhook = vv.control.Skyhook(2500.0)
    study = small_study(controllers={"passive": None, "skyhook": lambda car, speed: skyhook})
    table = vv.sweep.run(study, progress=False)
    for row in table.itertuples():
        car = with_values(CAR, {"cs": row.cs})
        road = vv.sweep.road_of(study, row.road_class, row.road_seed)
        traj = vv.Simulator(car, road, row.speed).run(study.duration, None if row.controller == "passive" else skyhook)
        expected = vv.metrics.ride_metrics(traj, skip=study.skip)
        assert {k: getattr(row, k) for k in expected} == expected, row


def test_the_table_does_not_depend_on_workers_or_chunks():
    """Asserts bit-identical tables from one worker, two workers and another chunk size."""
    study = small_study()
    one = vv.sweep.run(study, workers=1, chunk_size=3, progress=False)
    two = vv.sweep.run(study, workers=2, chunk_size=2, progress=False)
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert list(one.run) == list(range(8)) and (one.error == "").all()


@pytest.mark.slow
def test_ray_backend_gives_the_local_table():
    """Asserts that a local Ray (2 CPUs) gives the threads backend's table bit for bit."""
    ray = pytest.importorskip("ray")
    study = small_study()
    local = vv.sweep.run(study, progress=False)
    ray.init(num_cpus=2, include_dashboard=False, configure_logging=False)
    try:
        remote = vv.sweep.run(study, backend="ray", chunk_size=3, progress=False)
    finally:
        ray.shutdown()
    pd.testing.assert_frame_equal(local, remote, check_exact=True)


_KILLED_SWEEP = textwrap.dedent("""
    import sys
    import vv_mujoco as vv
    study = vv.sweep.Study(vv.sweep.grid(vv.presets.passenger_quarter_car(), cs=[700.0, 1100.0, 1500.0, 1900.0]),
                           road_classes=["C"], road_seeds=[0, 1, 2], speeds=[20.0], duration=3.0)
    vv.sweep.run(study, out=sys.argv[1], workers=1, chunk_size=1, progress=False)
""")


def test_a_killed_sweep_resumes_with_only_the_missing_chunks(tmp_path):
    """Asserts that after SIGKILL midway a rerun leaves the finished chunk files untouched, computes the others, and
    returns the table of an uninterrupted sweep."""
    out = tmp_path / "sweep"
    child = subprocess.Popen([sys.executable, "-c", _KILLED_SWEEP, str(out)])
    deadline = time.monotonic() + 300
    while len(list(out.glob("chunk-*.parquet"))) < 3 and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.05)
    child.send_signal(signal.SIGKILL)
    child.wait()
    finished = {p.name: p.stat().st_mtime_ns for p in out.glob("chunk-*.parquet")}
    assert 3 <= len(finished) < 12, finished
    study = vv.sweep.Study(vv.sweep.grid(CAR, cs=[700.0, 1100.0, 1500.0, 1900.0]), road_classes=["C"],
                           road_seeds=[0, 1, 2], speeds=[20.0], duration=3.0)
    resumed = vv.sweep.run(study, out=out, chunk_size=1, progress=False)
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("chunk-*.parquet") if p.name in finished} == finished
    assert len(list(out.glob("chunk-*.parquet"))) == 12
    pd.testing.assert_frame_equal(resumed, vv.sweep.run(study, progress=False), check_exact=True)


def test_a_folder_of_another_study_is_refused(tmp_path):
    """Asserts that a sweep folder is only resumed by the study (and chunk size) that wrote it."""
    vv.sweep.run(small_study(road_classes=["C"], road_seeds=[0]), out=tmp_path, progress=False)
    with pytest.raises(vv.ParameterError, match="another study"):
        vv.sweep.run(small_study(road_classes=["C"], road_seeds=[1]), out=tmp_path, progress=False)
    with pytest.raises(vv.ParameterError, match="another study"):
        vv.sweep.run(small_study(road_classes=["C"], road_seeds=[0]), out=tmp_path, chunk_size=3, progress=False)


def test_a_diverging_run_gives_its_error_and_keeps_the_others():
    """Asserts that a controller driving the car out of the physical range gives NaN metrics with the simulator's
    error, while the passive runs of the same sweep are complete."""
    study = small_study(road_classes=["C"], road_seeds=[0],
                        controllers={"passive": None, "wild": lambda car, speed: lambda t, state: 1e9})
    table = vv.sweep.run(study, progress=False)
    wild, passive = table[table.controller == "wild"], table[table.controller == "passive"]
    assert wild.a_w.isna().all() and wild.error.str.contains("diverged").all()
    assert np.isfinite(passive.a_w).all() and (passive.error == "").all()


def _longest_flight(in_contact: np.ndarray, dt: float) -> float:
    """The longest stretch of False in any column of ``in_contact`` [s]."""
    longest = 0
    for column in in_contact.T:
        run = 0
        for touching in column:
            run = 0 if touching else run + 1
            longest = max(longest, run)
    return longest * dt


def test_runs_the_step_size_guard_doubts_say_so_in_their_row():
    """Asserts that a row's warning names a long flight exactly when sigma |lambda|_max dt T > 0.05 (T the longest
    flight of the run, counted here from its contact record; sigma, |lambda| from the twin's eigenvalues) and an
    unresolved mode exactly when |lambda|_max dt > 0.02, with both cases present on a rough road; the row's warning
    is what a direct run of the same car and road warns; the sweep itself warns once, counting them."""
    study = vv.sweep.Study(vv.sweep.grid(CAR, cs=[400.0, 1600.0, 6400.0]), road_classes=["E"], road_seeds=[0, 1],
                           speeds=[30.0], duration=10.0)
    with pytest.warns(RuntimeWarning) as record:
        table = vv.sweep.run(study, progress=False)
    doubtful = (table.warning != "").sum()
    assert [str(w.message).split(" runs may")[0] for w in record] == [f"{doubtful} of {len(table)}"]
    flags = {"flew": [], "unresolved": []}
    for row in table.itertuples():
        car = with_values(CAR, {"cs": row.cs})
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sim = vv.Simulator(car, vv.sweep.road_of(study, row.road_class, row.road_seed), row.speed)
            traj = sim.run(study.duration)
        assert row.warning == "; ".join(str(w.message) for w in caught)
        eig = vv.LinearModel(car).eigenvalues()
        fastest, decay, dt = np.abs(eig).max(), np.abs(eig.real).max(), sim.timestep
        flew = decay * fastest * dt * _longest_flight(traj.in_contact, dt) > 0.05
        unresolved = fastest * dt > 0.02
        assert ("a wheel flew" in row.warning) == flew and ("does not resolve" in row.warning) == unresolved, row
        flags["flew"].append(flew)
        flags["unresolved"].append(unresolved)
    assert all(any(f) and not all(f) for f in flags.values()), flags


def test_monte_carlo_draws_factors_within_the_spread_reproducibly():
    """Asserts that Monte Carlo vehicles carry their drawn factors (field = nominal x factor, on every corner of a
    full car), inside [1 - r, 1 + r], the same for the same seed."""
    car = vv.presets.jazar_full_car()
    draws = vv.sweep.monte_carlo(car, 50, {"cs": 0.2, "m": 0.05}, seed=3)
    factors = np.array([[v.labels["cs_factor"], v.labels["m_factor"]] for v in draws])
    assert (np.abs(factors - 1) <= [0.2, 0.05]).all() and factors.std(axis=0).min() > 0.01
    for v in draws:
        assert v.vehicle.m == car.m * v.labels["m_factor"]
        assert v.vehicle.rear_right.cs == car.rear_right.cs * v.labels["cs_factor"]
    again = vv.sweep.monte_carlo(car, 50, {"cs": 0.2, "m": 0.05}, seed=3)
    assert [dict(v.labels) for v in again] == [dict(v.labels) for v in draws]


def test_two_track_roads_follow_the_coherence_of_the_track_width():
    """Asserts that a full car's sweep road has two tracks whose cross-spectral ratio is the isotropic model of its
    track width: equal long waves (rho -> 1), nearly independent short waves."""
    car = vv.presets.jazar_full_car()
    study = vv.sweep.Study(car, road_classes=["C"], road_seeds=[0], speeds=[20.0], duration=100.0)
    road = vv.sweep.road_of(study, "C", 0)
    assert road.z_right is not None and road.z[0] == road.z_right[0] == 0.0
    left, right = (np.fft.rfft(z[:-1]) for z in (road.z, road.z_right))
    n = np.arange(left.size) / road.length
    long, short = (n > 0) & (n < 0.02), (n > 1.0) & (n < 2.0)
    corr = lambda band: np.real(np.vdot(left[band], right[band])) / np.linalg.norm(left[band]) / np.linalg.norm(
        right[band])  # noqa: E731
    assert corr(long) > 0.95 and abs(corr(short)) < 0.1


@pytest.mark.parametrize("kwargs, message", [
    (dict(road_classes=["Z"]), "road_classes must be ISO 8608 classes"),
    (dict(road_seeds=[-1]), "road_seeds"),
    (dict(speeds=[0.0]), "speeds must be a finite number > 0 m/s"),
    (dict(duration=1.0, skip=1.0), r"skip must be in \[0, duration"),
    (dict(controllers={"x": 3}), "controllers"),
    (dict(vehicles=[CAR]), "sequence of Variant"),
])
def test_bad_studies_are_refused_with_the_field(kwargs, message):
    """Asserts that a bad study field raises ParameterError naming it, its range and unit."""
    with pytest.raises(vv.ParameterError, match=message):
        small_study(**kwargs)


def test_bad_grids_and_run_options_are_refused():
    """Asserts clear errors for an unknown field, a value the vehicle refuses, and bad run options."""
    with pytest.raises(vv.ParameterError, match="QuarterCar has no field 'c'; fields: ms, mu"):
        vv.sweep.grid(CAR, c=[1.0])
    with pytest.raises(vv.ParameterError, match="cs must be a finite number >= 0 N s/m"):
        vv.sweep.grid(CAR, cs=[1000.0, -5.0])
    with pytest.raises(vv.ParameterError, match="backend must be one of"):
        vv.sweep.run(small_study(), backend="dask")
    with pytest.raises(vv.ParameterError, match="chunk_size"):
        vv.sweep.run(small_study(), chunk_size=0)
    with pytest.raises(vv.ParameterError, match="backend='ray'"):
        vv.sweep.run(small_study(), address="auto")
    with pytest.raises(vv.ParameterError, match="out must be a folder"):
        vv.sweep.run(small_study(), out=__file__)


@pytest.mark.parametrize("module", ["vv_mujoco.sweep", "vv_mujoco.sweep.study"])
def test_the_docstring_examples_run_as_written(module):
    """Asserts that the examples of the sweep's docstrings print what they show."""
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
