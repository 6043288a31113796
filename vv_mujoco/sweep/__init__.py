"""Parameter studies at scale: vehicle grids and Monte Carlo over ISO 8608 roads, seeds, speeds and controllers.

A :class:`Study` names what to run; :func:`run` runs it in chunks on worker threads of this process (each chunk's
passive runs in one batched ``mujoco.rollout``) or on a Ray cluster, stores each finished chunk as Parquet (so an
interrupted sweep resumes where it stopped), and returns a tidy table (pandas) of ride metrics per run. The table
is the same on every backend, for any number of workers, bit for bit.

>>> import vv_mujoco as vv
>>> car = vv.presets.passenger_quarter_car()
>>> study = vv.sweep.Study(vv.sweep.grid(car, cs=[600.0, 1200.0, 2400.0]), road_classes=["C"], road_seeds=[0],
...                        speeds=[20.0], duration=4.0, skip=1.0)
>>> table = vv.sweep.run(study, progress=False)
>>> table[["cs", "a_w"]].shape
(3, 2)

The ``sweep`` extra installs pandas and pyarrow, the ``ray`` extra Ray.
"""

from .execute import road_of, run_chunk
from .runner import BACKENDS, run
from .study import Run, Study, Variant, grid, monte_carlo

__all__ = ["Study", "Variant", "Run", "grid", "monte_carlo", "run", "run_chunk", "road_of", "BACKENDS"]
