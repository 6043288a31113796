"""Throughput benchmark: Simulator.run vs a bare mj_step loop of the same model, batched vs single-thread rollout,
the contact (hfield) tire against the point tire, and the Gymnasium environments.

Every figure is a ratio against a baseline measured in the same process (these machines are noisy); absolute steps/s
are recorded beside them. Results go to ``results/benchmark.json`` (or ``--out``).

    python scripts/benchmark.py [--seconds 20] [--batch 32] [--out results/benchmark.json] [--envs-only]

Environment section (``envs``): ``gymnasium.utils.performance.benchmark_step`` on ``gymnasium.make(id)`` (wrappers,
``action_space.sample()`` and resets included) for the quarter and full car active envs at 100 Hz control with
1 kHz physics, beside bare loops of the same compiled model at the same frame skip (``mj_step(m, d, nstep=10)``,
``mj_step`` with the tire controls written every physics step, and one ``mujoco.rollout`` call per control period).
Vector section (``vector_envs``): the native vector env of 16 cars (``vv_mujoco.make_vec``, zero actions, resets
included) against one batched ``mujoco.rollout`` of the same 16 models over the same steps, and against the single
env.
Sweep section (``sweep``, ``--sweep``): :func:`vv_mujoco.sweep.run` of a quarter-car damping grid (threads backend,
roads, compilation, metrics and the table included) against one batched ``mujoco.rollout`` of the same compiled
models over the same road inputs, with 2 and 1 threads; and the Ray backend on a local Ray with 2 and 1 workers on
a study of about a minute of single-worker work.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import time

import mujoco
import numpy as np

import vv_mujoco as vv
from vv_mujoco._checks import writable_path


def _best_of(fn, repeats=3) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def bare_loop(sim: vv.Simulator, nstep: int) -> float:
    """Seconds for a plain Python loop writing the tire controls and calling mj_step ``nstep`` times."""
    m = sim.model
    d = mujoco.MjData(m)
    ctrl = sim.plant.tire_controls(*sim.road_inputs(sim.road, nstep))

    def run():
        mujoco.mj_setState(m, d, sim.plant.initial_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        for k in range(nstep):
            d.ctrl[:] = ctrl[k]
            mujoco.mj_step(m, d)

    return _best_of(run)


def bench_vehicle(name: str, vehicle, seconds: float, batch: int) -> dict:
    road = vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83).sample(1000.0, 0.05, 0, tracks=0.8)
    sim = vv.Simulator(vehicle, road, 20.0)
    nstep = int(round(seconds / sim.timestep))
    bare = bare_loop(sim, nstep)
    run = _best_of(lambda: sim.run(seconds))
    zero = np.zeros(len(sim.plant.corners))
    loop = _best_of(lambda: sim.run(seconds, controller=lambda t, state: zero))
    roads = [vv.RoadPSD.iso8608("C", n_min=0.011, n_max=2.83).sample(1000.0, 0.05, s, tracks=0.8)
             for s in range(batch)]
    contact_sim = vv.Simulator(vehicle, road, 20.0, tire="contact")
    contact = _best_of(lambda: contact_sim.run(seconds), repeats=2)
    short = seconds / 4
    single = _best_of(lambda: sim.run_batch(short, roads=roads, nthread=1), repeats=2)
    threaded = _best_of(lambda: sim.run_batch(short, roads=roads), repeats=2)
    return {
        "model": name, "timestep_s": sim.timestep, "steps": nstep,
        "bare_mj_step_steps_per_s": nstep / bare,
        "run_open_loop_steps_per_s": nstep / run,
        "run_open_loop_vs_bare": bare / run,
        "run_with_controller_steps_per_s": nstep / loop,
        "run_with_controller_vs_bare": bare / loop,
        "sim_seconds_per_wall_second": seconds / run,
        "contact_mode_sim_seconds_per_wall_second": seconds / contact,
        "contact_mode_vs_point_mode": run / contact,
        "batch": batch,
        "batched_speedup_vs_single_thread": single / threaded,
    }


def _per_second(fn, count: int, repeats: int = 3) -> float:
    return count / _best_of(fn, repeats)


def bench_env(env_id: str, seconds: float) -> dict:
    """Env steps/s of one registered environment and of bare loops of the same model at the same frame skip."""
    import gymnasium as gym
    from gymnasium.utils.performance import benchmark_step

    env = gym.make(env_id)
    base = env.unwrapped
    m, fs = base.model, base.frame_skip
    env.reset(seed=0)
    ctrl = base.cars.episode_controls(0).copy()
    nctl = base.max_episode_steps
    initial = base.plant.initial_state
    d = mujoco.MjData(m)
    state = mujoco.mjtState.mjSTATE_FULLPHYSICS

    def loop_with_ctrl():
        mujoco.mj_setState(m, d, initial, state)
        for k in range(nctl * fs):
            d.ctrl[:] = ctrl[k]
            mujoco.mj_step(m, d)

    def loop_nstep():
        mujoco.mj_setState(m, d, initial, state)
        for _ in range(nctl):
            mujoco.mj_step(m, d, fs)

    roll = mujoco.rollout.Rollout(nthread=0)
    states = np.empty((1, fs, initial.size))
    sensors = np.empty((1, fs, m.nsensordata))
    x0 = initial[None].copy()
    chunk = np.ascontiguousarray(ctrl[None, :fs])

    def rollout_per_period():
        for _ in range(nctl):
            roll.rollout([m], [d], x0, chunk, skip_checks=True, nstep=fs, state=states, sensordata=sensors)

    wrapped = benchmark_step(env, target_duration=seconds, seed=0)
    unwrapped_env = gym.make(env_id).unwrapped
    raw = benchmark_step(unwrapped_env, target_duration=seconds, seed=0)
    bare_nstep = _per_second(loop_nstep, nctl)
    return {
        "env_id": env_id, "frame_skip": fs, "physics_timestep_s": float(m.opt.timestep), "control_hz": 1.0 / base.dt,
        "benchmark_step_env_steps_per_s": wrapped,
        "benchmark_step_unwrapped_env_steps_per_s": raw,
        "bare_mj_step_loop_with_ctrl_env_steps_per_s": _per_second(loop_with_ctrl, nctl),
        "bare_mj_step_nstep_env_steps_per_s": bare_nstep,
        "rollout_per_control_period_env_steps_per_s": _per_second(rollout_per_period, nctl),
        "env_vs_bare_mj_step_nstep": wrapped / bare_nstep,
    }


def bench_vector(env_id: str, num_envs: int, seconds: float) -> dict:
    """Aggregate env steps/s of the native vector env of ``num_envs`` cars, against one batched ``mujoco.rollout``
    of the same models over the same steps (the cars' whole episodes in one call) and against the single env."""
    import gymnasium as gym

    envs = vv.make_vec(env_id, num_envs=num_envs)
    envs.reset(seed=0)
    cars = envs.cars
    nctl = cars.nctl
    actions = np.zeros(envs.action_space.shape, np.float32)

    def vector_steps():
        envs.reset(seed=0)
        for _ in range(nctl - 1):
            envs.step(actions)

    plant = cars.plants[0]
    control = np.stack([cars.episode_controls(i) for i in range(num_envs)])
    start = np.stack([plant.initial_state] * num_envs)
    states = np.empty((num_envs, cars.nstep, plant.initial_state.size))
    sensors = np.empty((num_envs, cars.nstep, plant.model.nsensordata))
    roll = mujoco.rollout.Rollout(nthread=cars.stepper.nthread)
    datas = [mujoco.MjData(plant.model) for _ in range(max(1, cars.stepper.nthread))]

    def bare_batched():
        roll.rollout([plant.model] * num_envs, datas, start, control, skip_checks=True, nstep=cars.nstep,
                     state=states, sensordata=sensors)

    single = gym.make(env_id).unwrapped
    single_actions = np.zeros(single.action_space.shape, np.float32)

    def single_steps():
        single.reset(seed=0)
        for _ in range(nctl - 1):
            single.step(single_actions)

    vector = _per_second(vector_steps, num_envs * (nctl - 1), repeats=2)
    bare = _per_second(bare_batched, num_envs * nctl, repeats=2)
    one = _per_second(single_steps, nctl - 1, repeats=2)
    envs.close()
    return {"env_id": env_id, "num_envs": num_envs, "nthread": cars.stepper.nthread,
            "vector_env_steps_per_s": vector, "bare_batched_rollout_env_steps_per_s": bare,
            "single_env_steps_per_s": one, "vector_vs_bare_batched_rollout": vector / bare,
            "vector_vs_single_env": vector / one}


def bench_envs(seconds: float) -> tuple[list, list]:
    ids = ("vv_mujoco/QuarterCarActive-v0", "vv_mujoco/FullCarActive-v0")
    return [bench_env(env_id, seconds) for env_id in ids], [bench_vector(env_id, 16, seconds) for env_id in ids]


def _machine() -> dict:
    return {"python": platform.python_version(), "mujoco": mujoco.__version__, "cpus": os.cpu_count(),
            "load_average_1min": os.getloadavg()[0]}


def _print_envs(envs, vectors) -> None:
    for r in envs:
        print(f"{r['env_id']:<32} benchmark_step {r['benchmark_step_env_steps_per_s']:8.0f} env steps/s "
              f"(unwrapped {r['benchmark_step_unwrapped_env_steps_per_s']:.0f}) | bare mj_step(nstep="
              f"{r['frame_skip']}) {r['bare_mj_step_nstep_env_steps_per_s']:.0f}: ratio "
              f"{r['env_vs_bare_mj_step_nstep']:.2f} | per-step ctrl loop "
              f"{r['bare_mj_step_loop_with_ctrl_env_steps_per_s']:.0f} | rollout per period "
              f"{r['rollout_per_control_period_env_steps_per_s']:.0f}")
    for r in vectors:
        print(f"{r['env_id']:<32} vector x{r['num_envs']} {r['vector_env_steps_per_s']:8.0f} env steps/s | bare batched "
              f"rollout {r['bare_batched_rollout_env_steps_per_s']:.0f}: ratio {r['vector_vs_bare_batched_rollout']:.2f}"
              f" | single env {r['single_env_steps_per_s']:.0f}: {r['vector_vs_single_env']:.2f}x")


def _sweep_study(variants: int, seeds: int, duration: float):
    car = vv.presets.passenger_quarter_car()
    return vv.sweep.Study(vv.sweep.grid(car, cs=np.linspace(600.0, 3000.0, variants)), road_classes=["C"],
                          road_seeds=range(seeds), speeds=[20.0], duration=duration, skip=2.0)


def bare_rollout(study, nthread: int) -> float:
    """Seconds of one batched ``mujoco.rollout`` of every run of ``study`` (models compiled, road inputs built and
    the output arrays allocated beforehand, untimed: the physics and the writing of its record, as ``rollout``
    does when it allocates its outputs)."""
    from vv_mujoco.plant import Plant, Stepper

    runs, plants, starts, controls = study.runs(), {}, [], []
    for r in runs:
        vehicle = study.vehicles[r.variant].vehicle
        plant = plants.setdefault(r.variant, Plant(vehicle))
        sim = vv.Simulator(vehicle, vv.sweep.road_of(study, r.road_class, r.road_seed), r.speed)
        controls.append(plant.tire_controls(*sim.road_inputs(sim.road, int(round(study.duration / sim.timestep)))))
        starts.append(plant.initial_state)
    batch = [plants[r.variant] for r in runs]
    stepper = Stepper(batch, nthread=nthread)
    control = np.ascontiguousarray(np.stack(controls))
    states = np.empty((len(runs), control.shape[1], stepper.state_size))
    sensors = np.empty((len(runs), control.shape[1], batch[0].model.nsensordata))
    start = time.perf_counter()
    stepper.advance(np.stack(starts), control, states, sensors)
    wall = time.perf_counter() - start
    stepper.close()
    return wall


def bench_sweep() -> dict:
    """The threads backend against the bare batched rollout, and Ray's scaling from one worker to two."""
    study = _sweep_study(4, 8, 20.0)
    out = {"threads_runs": len(study.runs()), "threads_sim_seconds_per_run": study.duration}
    times = {}
    for _ in range(3):  # interleaved, best of 3 each: this machine's speed drifts by tens of percent within minutes
        for threads in (2, 1):
            times.setdefault(("bare", threads), []).append(bare_rollout(study, threads))
            times.setdefault(("sweep", threads), []).append(
                _best_of(lambda: vv.sweep.run(study, workers=threads, progress=False), repeats=1))
    for threads in (2, 1):
        bare, sweep = min(times["bare", threads]), min(times["sweep", threads])
        out[f"bare_rollout_{threads}_threads_s"] = bare
        out[f"sweep_{threads}_threads_s"] = sweep
        out[f"sweep_vs_bare_{threads}_threads"] = bare / sweep
    out["sweep_2_vs_1_threads"] = out["sweep_1_threads_s"] / out["sweep_2_threads_s"]
    import ray

    big = _sweep_study(12, 8, 60.0)
    ray.init(num_cpus=2, include_dashboard=False, configure_logging=False)
    try:
        for workers in (1, 2):
            start = time.perf_counter()
            vv.sweep.run(big, backend="ray", workers=workers, progress=False)
            out[f"ray_{workers}_workers_s"] = time.perf_counter() - start
    finally:
        ray.shutdown()
    out["ray_runs"] = len(big.runs())
    out["ray_2_vs_1_workers"] = out["ray_1_workers_s"] / out["ray_2_workers_s"]
    return out


def _print_sweep(r: dict) -> None:
    print(f"sweep {r['threads_runs']} runs x {r['threads_sim_seconds_per_run']:g} s: vs bare batched rollout "
          f"{r['sweep_vs_bare_2_threads']:.3f} (2 threads), {r['sweep_vs_bare_1_threads']:.3f} (1 thread); 2 threads "
          f"{r['sweep_2_vs_1_threads']:.2f}x one | Ray {r['ray_runs']} runs: 1 worker {r['ray_1_workers_s']:.1f} s, "
          f"2 workers {r['ray_2_workers_s']:.1f} s: {r['ray_2_vs_1_workers']:.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    parser.add_argument("--batch", type=int, default=32, help="road realizations in the batched rollout")
    parser.add_argument("--out", default="results/benchmark.json")
    parser.add_argument("--env-seconds", type=float, default=5.0, help="duration of each benchmark_step run [s]")
    parser.add_argument("--envs-only", action="store_true",
                        help="only the environment section (the other sections are kept from --out if it exists)")
    parser.add_argument("--sweep", action="store_true",
                        help="only the sweep section (about 8 min; the other sections are kept from --out)")
    args = parser.parse_args()
    out = writable_path("--out", args.out)  # before any work
    previous = json.loads(out.read_text()) if out.is_file() else {}
    if args.sweep:
        sweep = bench_sweep()
        out.write_text(json.dumps({**previous, "sweep": sweep, "sweep_machine": _machine()}, indent=2))
        _print_sweep(sweep)
        return
    if args.envs_only:
        results = previous.get("results", [])
    else:
        models = {"quarter_car": vv.presets.passenger_quarter_car(), "full_car": vv.presets.jazar_full_car()}
        results = [bench_vehicle(name, v, args.seconds, args.batch) for name, v in models.items()]
    envs, vectors = bench_envs(args.env_seconds)
    report = {**previous, "machine": _machine(),
              "results": results,
              "envs": envs,
              "vector_envs": vectors,
              "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    out.write_text(json.dumps(report, indent=2))
    _print_envs(envs, vectors)
    for r in results:
        print(f"{r['model']:<12} bare {r['bare_mj_step_steps_per_s']:9.0f} steps/s | run {r['run_open_loop_vs_bare']:.2f}x"
              f" bare | run+controller {r['run_with_controller_vs_bare']:.2f}x | batched {r['batch']} x "
              f"{r['batched_speedup_vs_single_thread']:.2f}x single-thread | {r['sim_seconds_per_wall_second']:.0f}"
              f" sim-s/s | contact mode {r['contact_mode_sim_seconds_per_wall_second']:.1f} sim-s/s "
              f"({r['contact_mode_vs_point_mode']:.2f}x point)")
    print(f"peak RSS {report['peak_rss_mb']:.0f} MB -> {out}")


if __name__ == "__main__":
    main()
