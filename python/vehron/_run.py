"""``vehron.run`` and the ``Run`` it returns."""

import os

from . import _vehron


class Run:
    """A finished run: its summary, warnings, models and time series.

    ``summary`` is the dict a case package's ``summary.json`` holds;
    ``timeseries`` is a ``pyarrow.Table`` with the columns of
    ``timeseries.csv`` (units in the field metadata), built once on first
    use from the engine's arrays without copying them.
    """

    __slots__ = ("_core", "_summary", "_table")

    def __init__(self, core):
        self._core = core
        self._summary = None
        self._table = None

    @property
    def summary(self):
        """``summary.json`` as a dict (the same keys, in the same order)."""
        if self._summary is None:
            self._summary = self._core.summary()
        return self._summary

    @property
    def energy_budget(self):
        """The energy budget, Wh: `summary["energy_breakdown_wh"]`, every term of the battery's books."""
        return self.summary["energy_breakdown_wh"]

    @property
    def models(self):
        """The models that ran (slot, name, version, sha256, signer, rate)."""
        return self.summary["models"]

    @property
    def warnings(self):
        """The loaders' located warnings, then the run's own notes."""
        return self._core.warnings()

    @property
    def package(self):
        """The case package folder written by ``output=``, else ``None``."""
        p = self._core.package
        return None if p is None else os.fspath(p)

    @property
    def timeseries(self):
        """The time series as a ``pyarrow.Table`` (needs pyarrow)."""
        if self._table is None:
            pa = _require("pyarrow", "arrow")
            self._table = pa.Table.from_batches([self._core.timeseries_batch()])
        return self._table

    def to_pandas(self):
        """The time series as a ``pandas.DataFrame`` (needs pandas)."""
        return _to_pandas(self.timeseries)

    def to_polars(self):
        """The time series as a ``polars.DataFrame`` (needs polars)."""
        return _to_polars(self.timeseries)

    def write_package(self, parent):
        """Writes the case package ``vehron run`` would write under
        ``parent`` (created when missing) and returns its folder. An
        existing package is never replaced: the name takes the next
        free ``_NNN``. The case is run again for it (runs are
        deterministic), its rows streamed into the package."""
        return os.fspath(self._core.write_package(os.fspath(parent)))

    def __len__(self):
        return self._core.rows()

    def __repr__(self):
        s = self.summary
        return "<vehron.Run {!r} on {!r}: {} rows, {:.3f} kWh/100 km>".format(s["vehicle_name"], s["testcase_name"], len(self), s["kwh_per_100km"])


def run(vehicle, testcase, *, output=None, root=None):
    """Runs a vehicle against a testcase and returns a :class:`Run`.

    ``vehicle`` and ``testcase`` are each a path, YAML text (a ``str``
    with a line break), a dict, or the name of a packaged example.
    Relative file references in text and dicts resolve against ``root``
    (default: the current folder); files a configuration references must
    lie under the root. With ``output``, the case package is written
    under that folder as ``vehron run --output`` would.

    The GIL is released while the engine runs. Raises
    :class:`ConfigError` for bad input (with ``file``, ``line``,
    ``column``, ``yaml_path`` and ``hint``), :class:`ModelError` when a
    model fails, :class:`OutputError` when the package cannot be written.
    """
    return Run(
        _vehron.run(
            _path_or_value(vehicle),
            _path_or_value(testcase),
            output=None if output is None else os.fspath(output),
            root=None if root is None else os.fspath(root),
        )
    )


def _path_or_value(x):
    return os.fspath(x) if isinstance(x, os.PathLike) else x


def _require(module, extra):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            "{} is needed for this; install it with `pip install {}` "
            "(or `pip install vehron[{}]`)".format(module, module, extra)
        ) from e


def _to_pandas(table):
    """A pyarrow Table as pandas, saying how to install pandas if missing."""
    _require("pandas", "pandas")
    return table.to_pandas()


def _to_polars(table):
    """A pyarrow Table as polars (no copy for most columns)."""
    return _require("polars", "polars").from_arrow(table)
