"""Where a sweep's results go: one Parquet file per finished chunk beside the study's description, so a rerun of
the same study skips what is done (in memory when there is no folder)."""

from __future__ import annotations

import importlib.util
import json
import os
from pathlib import Path

from .._checks import ParameterError

__all__ = ["ChunkStore", "pandas"]

MANIFEST = "study.json"
"""The file of a sweep folder that names its study (:meth:`Study.describe <vv_mujoco.sweep.Study.describe>`) and
its chunk size."""


def pandas():
    """The pandas module, or a ParameterError naming the extra that installs it (and pyarrow, for Parquet)."""
    if importlib.util.find_spec("pandas") is None or importlib.util.find_spec("pyarrow") is None:
        raise ParameterError("vv.sweep needs pandas and pyarrow (Parquet): pip install 'vv_mujoco[sweep]'")
    import pandas

    return pandas


class ChunkStore:
    """The finished chunks of one study.

    Parameters
    ----------
    out : str, os.PathLike or None
        Folder of the sweep (created if missing), or None to keep the chunks in memory.
    description : dict
        The study's description with the chunk size (JSON types); a folder written by another study is refused.
    """

    def __init__(self, out, description: dict):
        self.out = None if out is None else Path(out)
        self.memory = {}
        if self.out is None:
            return
        if self.out.exists() and not self.out.is_dir():
            raise ParameterError(f"out must be a folder, got the file {str(self.out)!r}")
        self.out.mkdir(parents=True, exist_ok=True)
        manifest = self.out / MANIFEST
        if manifest.exists():
            if json.loads(manifest.read_text()) != description:
                raise ParameterError(f"{str(self.out)!r} holds the results of another study (or chunk size); "
                                     "pass a new out folder, or delete this one to start over")
        else:
            manifest.write_text(json.dumps(description, indent=1))

    def _path(self, index: int) -> Path:
        return self.out / f"chunk-{index:05d}.parquet"

    def done(self, count: int) -> set[int]:
        """Indices among ``range(count)`` of the chunks already stored."""
        if self.out is None:
            return set(self.memory)
        return {i for i in range(count) if self._path(i).exists()}

    def write(self, index: int, rows: list[dict]) -> None:
        """Store chunk ``index`` (written to a temporary file, then renamed: a killed sweep leaves no half chunk)."""
        table = pandas().DataFrame(rows)
        if self.out is None:
            self.memory[index] = table
            return
        part = self._path(index).with_suffix(".part")
        table.to_parquet(part, index=False)
        os.replace(part, self._path(index))

    def table(self, count: int):
        """Every stored chunk among ``range(count)`` as one table, ordered by run."""
        pd = pandas()
        parts = [self.memory[i] for i in sorted(self.memory)] if self.out is None else [
            pd.read_parquet(self._path(i)) for i in sorted(self.done(count))]
        return pd.concat(parts, ignore_index=True).sort_values("run", ignore_index=True)
