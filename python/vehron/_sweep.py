"""``vehron.sweep``: a study of many cases, results as a pyarrow Table."""

import os
import shutil
import tempfile

from . import _vehron
from ._run import _require, _to_pandas, _to_polars


class Sweep:
    """The outcome of :func:`sweep`: counts and the results table.

    ``results`` is a ``pyarrow.Table`` with one row per case (case id,
    the swept values, every summary figure and energy-budget term,
    status and error), the table ``results.parquet`` holds.
    """

    __slots__ = ("results", "output", "total", "ok", "failed", "resumed", "warnings")

    def __init__(self, results, core, output):
        self.results = results
        self.output = output
        self.total = core.total
        self.ok = core.ok
        self.failed = core.failed
        self.resumed = core.resumed
        self.warnings = list(core.warnings)

    def to_pandas(self):
        """The results as a ``pandas.DataFrame``."""
        return _to_pandas(self.results)

    def to_polars(self):
        """The results as a ``polars.DataFrame``."""
        return _to_polars(self.results)

    def __repr__(self):
        return "<vehron.Sweep {} cases: {} ok, {} failed>".format(self.total, self.ok, self.failed)


def sweep(spec, *, output=None, jobs=0, root=None, shard=None):
    """Runs a sweep (a sweep file path, or a dict with a ``sweep:`` key)
    on ``jobs`` threads (0: every core) with the engine of ``vehron
    sweep``, and returns a :class:`Sweep` whose ``results`` is a
    ``pyarrow.Table``.

    With ``output``, the sweep's folder (journal, ``results.csv``,
    ``results.parquet``, ``sweep.json``) is kept there, and a sweep
    rerun into the same folder resumes; without it a temporary folder is
    used and removed. ``shard="I/N"`` runs the I-th of N shards. Failed
    cases do not raise: their rows say ``failed`` and give the error.
    """
    pq = _require("pyarrow.parquet", "arrow")
    spec = os.fspath(spec) if isinstance(spec, os.PathLike) else spec
    kept = output is not None
    folder = os.fspath(output) if kept else tempfile.mkdtemp(prefix="vehron-sweep-")
    try:
        core = _vehron.sweep(spec, folder, jobs=jobs, root=None if root is None else os.fspath(root), shard=shard)
        # read fully into memory, so the temporary folder can go
        table = pq.read_table(os.path.join(os.fspath(core.output), "results.parquet"), memory_map=False)
        return Sweep(table, core, os.fspath(core.output) if kept else None)
    finally:
        if not kept:
            shutil.rmtree(folder, ignore_errors=True)
