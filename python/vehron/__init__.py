"""VEHRON: battery-electric vehicle energy and thermal simulation.

The engine of the ``vehron`` command, in-process::

    import vehron
    run = vehron.run("case_a_compact_fastback_84kwh", "wltc_class3b")
    run.summary["energy_budget"]            # the summary.json of a case package
    df = run.to_pandas()                    # the time series, one row per step

A vehicle or testcase is a path, YAML text, a dict (``vehron.example(name)``
gives an editable one) or the name of a packaged example. Nothing here
imports pyarrow, pandas or polars until a table is asked for.
"""

from ._vehron import (  # noqa: F401  (re-exported)
    ConfigError,
    ModelError,
    OutputError,
    VehronError,
    __version__,
    example,
    inspect_model,
    list_examples,
)
from ._run import Run, run
from ._sweep import Sweep, sweep

__all__ = [
    "run",
    "Run",
    "sweep",
    "Sweep",
    "list_examples",
    "example",
    "inspect_model",
    "VehronError",
    "ConfigError",
    "ModelError",
    "OutputError",
    "__version__",
]
