"""Python benchmark of issue 14's figures; prints a Markdown table that
docs/performance.md quotes. Run from the repository root:

    target/python-venv/bin/python python/bench/bench.py

- `import vehron` in a fresh interpreter, minus the interpreter's own start;
- `vehron.run` on the bench sedan × WLTC class 3b at dt 0.1 s (18 000
  steps), from the call to a Run whose pyarrow time series is built,
  against the same load, run and Arrow columns timed inside Rust (and
  against the run with its rows only, without the columns).
"""

import statistics
import subprocess
import sys
import time

import vehron

VEHICLE = "tests/fixtures/bench_sedan.yaml"
TESTCASE = "tests/fixtures/bench_wltc.yaml"
ROOT = "."
REPEATS = 41


def interpreter_ms(code, n=21):
    times = []
    for _ in range(n):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def python_run_s():
    start = time.perf_counter()
    run = vehron.run(VEHICLE, TESTCASE, root=ROOT)
    table = run.timeseries
    took = time.perf_counter() - start
    assert table.num_rows == 18000
    return took


def main():
    import pyarrow  # noqa: F401  (imported once, before timing: its import is not a run's cost)

    python_run_s()  # warm: page cache, allocator
    py = statistics.median(python_run_s() for _ in range(REPEATS))
    rust_rows = statistics.median(vehron._vehron._time_rust_run(VEHICLE, TESTCASE, REPEATS, root=ROOT))
    rust = statistics.median(vehron._vehron._time_rust_run(VEHICLE, TESTCASE, REPEATS, root=ROOT, columns=True))
    bare = interpreter_ms("pass")
    imp = interpreter_ms("import vehron")
    print("| Python (`import vehron`, WLTC class 3b at dt 0.1 s, 18 000 steps) | median |")
    print("|---|---|")
    print("| `import vehron` (fresh interpreter, minus its own {:.1f} ms start) | {:.1f} ms |".format(bare, imp - bare))
    print("| Rust: load + run, rows in memory | {:.2} ms |".format(rust_rows * 1e3))
    print("| Rust: load + run + the Arrow columns (in memory) | {:.2} ms |".format(rust * 1e3))
    print("| `vehron.run(...)` + `.timeseries` (pyarrow.Table built) | {:.2} ms |".format(py * 1e3))
    print("| Python / Rust with in-memory columns (goal ≤ 1.3×) | {:.2}× |".format(py / rust))
    print("| Python / Rust with rows only | {:.2}× |".format(py / rust_rows))


if __name__ == "__main__":
    main()
