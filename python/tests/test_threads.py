"""Runs on several Python threads: the GIL is released while the engine
runs, and every result equals the same run made alone."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import vehron

CASES = [("case_a_compact_fastback_84kwh", "wltc_class3b"), ("case_d_city_hatchback_52kwh", "midc"), ("case_a_wasm_ecm_heat_pump", "wltc_class3b_cold_minus7c")]


def test_parallel_runs_equal_sequential_runs():
    alone = [vehron.run(v, t).summary for v, t in CASES]
    with ThreadPoolExecutor(max_workers=3) as pool:
        together = list(pool.map(lambda c: vehron.run(*c).summary, CASES * 2))
    assert together == alone * 2


def test_python_threads_go_on_while_the_engine_runs():
    # A range test drives WLTC until the pack is empty: a long run.
    gaps = []
    stop = threading.Event()

    def ticker():
        last = time.perf_counter()
        while not stop.is_set():
            time.sleep(0.001)
            now = time.perf_counter()
            gaps.append(now - last)
            last = now

    t = threading.Thread(target=ticker)
    t.start()
    start = time.perf_counter()
    vehron.run("case_d_city_hatchback_52kwh", "wltc_class3b_range")
    took = time.perf_counter() - start
    stop.set()
    t.join()
    # Held, the GIL would stall the ticker for the whole run.
    assert took > 0.04, "the range run is too short to tell ({:.3f} s)".format(took)
    assert max(gaps) < took / 2
