"""Running a study: its chunks in parallel on local threads or on Ray, stored as they finish, with a progress bar.

Both backends call the same :func:`~vv_mujoco.sweep.execute.run_chunk` on the same chunks, and every run is a
deterministic function of the study (its roads are drawn from their seeds), so the table does not depend on the
backend, the number of workers or on how often the sweep was interrupted and resumed.
"""

from __future__ import annotations

import os
import warnings
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

from .._checks import ParameterError, integer, one_of
from .execute import run_chunk
from .store import ChunkStore

__all__ = ["run", "BACKENDS"]

BACKENDS = ("threads", "ray")
"""Where the chunks run: ``"threads"``, worker threads of this process (MuJoCo's rollout releases the GIL);
``"ray"``, tasks of a Ray cluster (one CPU each)."""

DEFAULT_CHUNK = 8
"""Runs per chunk when the caller does not choose: a few seconds of work on this package's models."""


def run(study, *, out=None, backend: str = "threads", workers: int | None = None, chunk_size: int = DEFAULT_CHUNK,
        address: str | None = None, progress: bool = True):
    """Run every run of ``study`` that is not stored in ``out`` yet, and return the whole table.

    Parameters
    ----------
    study : Study
        What to run.
    out : str or os.PathLike, optional
        Folder for the results: ``study.json`` and one ``chunk-NNNNN.parquet`` per chunk, written as each
        finishes. A rerun with the same study and chunk size computes only the missing chunks (after a crash or
        a kill), and the same ``out`` with another study is refused. None keeps everything in memory.
    backend : {"threads", "ray"}
        ``"threads"``: ``workers`` threads of this process. ``"ray"``: Ray tasks, on the cluster at ``address``
        or, without one, on a local Ray (started here if none is running; ``ray.init`` defaults).
    workers : int, optional
        Chunks in flight at once, >= 1 (default: the CPUs of this machine, or of the Ray cluster).
    chunk_size : int
        Runs per chunk, >= 1: the unit of storage, resumption and parallel work.
    address : str, optional
        A Ray cluster's address (``"auto"`` on one of its nodes, ``"ray://head:10001"`` with the client); Ray
        backend only.
    progress : bool
        Show a progress bar of the runs (tqdm, when it is installed and the output is a terminal).

    Returns
    -------
    pandas.DataFrame
        One row per run, ordered by ``run`` (see :func:`~vv_mujoco.sweep.execute.run_chunk` for the columns).

    Warns
    -----
    RuntimeWarning
        Once, when some runs' accuracy is in doubt (a timestep that does not resolve the fastest mode, a wheel that
        flew too long): their rows say why in the ``warning`` column, and the runs themselves do not warn.
    """
    one_of("backend", backend, BACKENDS)
    chunk_size = integer("chunk_size", chunk_size, 1, float("inf"), "runs")
    if address is not None and backend != "ray":
        raise ParameterError("address is a Ray cluster's address: pass backend='ray' with it")
    runs = study.runs()
    chunks = [runs[i:i + chunk_size] for i in range(0, len(runs), chunk_size)]
    store = ChunkStore(out, {**study.describe(), "chunk_size": chunk_size})
    todo = [i for i in range(len(chunks)) if i not in store.done(len(chunks))]
    bar = _bar(len(runs), len(runs) - sum(len(chunks[i]) for i in todo), progress)
    try:
        with warnings.catch_warnings():  # each run's doubts go to its row; one warning sums them up below
            warnings.filterwarnings("ignore", category=RuntimeWarning, module="vv_mujoco")
            finished = _on_ray(study, chunks, todo, workers, address) if backend == "ray" else _on_threads(
                study, chunks, todo, workers)
            for index, rows in finished:
                store.write(index, rows)
                if bar is not None:
                    bar.update(len(rows))
    finally:
        if bar is not None:
            bar.close()
    table = store.table(len(chunks))
    doubtful = table[table.warning != ""]
    if len(doubtful):
        warnings.warn(f"{len(doubtful)} of {len(table)} runs may be off by more than the validation bars (their "
                      f"'warning' column), e.g. run {doubtful.run.iloc[0]}: {doubtful.warning.iloc[0]}",
                      RuntimeWarning, stacklevel=2)
    return table


def _workers(workers, available: int) -> int:
    return available if workers is None else integer("workers", workers, 1, float("inf"), "chunks in flight")


def _on_threads(study, chunks, todo, workers):
    """Yield ``(index, rows)`` of the chunks ``todo`` as worker threads finish them."""
    with ThreadPoolExecutor(_workers(workers, os.cpu_count() or 1)) as pool:
        pending = {pool.submit(run_chunk, study, chunks[i]): i for i in todo}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=pending.get):
                yield pending.pop(future), future.result()


def _on_ray(study, chunks, todo, workers, address):
    """Yield ``(index, rows)`` of the chunks ``todo`` as Ray tasks finish them, at most ``workers`` in flight."""
    try:
        import ray
    except ImportError:
        raise ParameterError("backend='ray' needs Ray: pip install 'vv_mujoco[ray]'") from None
    if not ray.is_initialized():
        ray.init(address=address, configure_logging=False)
    limit = _workers(workers, max(1, int(ray.cluster_resources().get("CPU", 1))))
    task = ray.remote(num_cpus=1)(_quiet_chunk)
    shared = ray.put(study)
    queue, pending = list(todo), {}
    while queue or pending:
        while queue and len(pending) < limit:
            i = queue.pop(0)
            pending[task.remote(shared, chunks[i])] = i
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            yield pending.pop(ref), ray.get(ref)


def _quiet_chunk(study, runs) -> list[dict]:
    """:func:`run_chunk` in a Ray worker process, its runs' doubts left to their rows."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=RuntimeWarning, module="vv_mujoco")
        return run_chunk(study, runs)


def _bar(total: int, initial: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # the bar is optional
        return None
    return tqdm(total=total, initial=initial, unit="run", desc="sweep", disable=None, leave=False)
