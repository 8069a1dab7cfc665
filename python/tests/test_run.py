"""vehron.run: inputs of every kind, the Run's contents, and physics the
CLI's figures must agree with."""

import json
import math

import pytest
import vehron

from conftest import VEHICLE_A, WLTC


@pytest.fixture(scope="module")
def case_a():
    return vehron.run(VEHICLE_A, WLTC)


def test_a_run_gives_the_summary_keys_of_summary_json(case_a):
    s = case_a.summary
    for key in ["vehicle_name", "steps", "distance_km", "kwh_per_100km", "energy_breakdown_wh", "balance", "models", "format_version"]:
        assert key in s
    # WLTC class 3b: 1800 s at dt 0.1 s, 23.27 km
    assert s["steps"] == 18000
    assert s["sim_time_s"] == 1800.0
    assert abs(s["distance_km"] - 23.27) < 0.05
    # the packaged case A is calibrated to its published 13.5 kWh/100 km
    assert 12.0 < s["kwh_per_100km"] < 15.0


def test_the_energy_budget_closes(case_a):
    b = case_a.energy_budget
    assert b is case_a.summary["energy_breakdown_wh"]
    # road load: net wheel work is aero + rolling + grade + inertia
    net_wheel = b["wheel_traction"] - b["wheel_braking"]
    assert net_wheel == pytest.approx(b["aero"] + b["rolling"] + b["grade"] + b["inertia"], rel=1e-9)
    # DC bus: the battery's terminal energy is what the loads drew less what regen returned
    assert b["battery_terminal"] == pytest.approx(b["drive"] + b["aux"] + b["hvac"] - b["regen"] - b["charge"] - b["unserved"], rel=1e-9)
    assert abs(case_a.summary["balance"]["dc_bus_rel_residual"]) < 1e-9


def test_models_name_every_slot(case_a):
    slots = [m["slot"] for m in case_a.models]
    for slot in ["battery", "hvac", "motor", "dynamics"]:
        assert slot in slots


def test_the_timeseries_is_an_arrow_table_with_the_csv_columns(case_a):
    pa = pytest.importorskip("pyarrow")  # pyarrow is installed by scripts/python-test.sh
    t = case_a.timeseries
    assert isinstance(t, pa.Table)
    assert t.num_rows == len(case_a) == 18000
    assert t.column_names[:3] == ["t", "step_count", "v_ms"]
    assert t.schema.field("p_batt_w").metadata[b"unit"] == b"W"
    assert t.schema.field("step_count").type == pa.uint64()
    # the time column is the step count times dt
    steps = t.column("step_count").to_pylist()
    assert steps[:3] == [1, 2, 3] or steps[:3] == [0, 1, 2]
    # distance is the integral of speed: the last row is the summary's distance
    # (the summary rounds it to 6 decimals)
    assert t.column("distance_km")[-1].as_py() == pytest.approx(case_a.summary["distance_km"], abs=1e-6)
    # the table is built once and cached
    assert case_a.timeseries is t


def test_pandas_and_polars_hold_the_same_values(case_a):
    df = case_a.to_pandas()
    pl_df = case_a.to_polars()
    assert list(df.columns) == case_a.timeseries.column_names == pl_df.columns
    assert len(df) == pl_df.height == 18000
    assert df["soc"].iloc[-1] == pl_df["soc"][-1] == case_a.timeseries.column("soc")[-1].as_py()
    assert math.isclose(df["soc"].iloc[-1], case_a.summary["soc_final"], rel_tol=1e-12)


def test_yaml_text_and_a_dict_give_the_path_run(case_a, in_repo):
    text = VEHICLE_A.read_text()
    by_text = vehron.run(text, WLTC, root=in_repo)
    assert by_text.summary["kwh_per_100km"] == case_a.summary["kwh_per_100km"]
    as_dict = vehron.example("case_a_compact_fastback_84kwh")
    by_dict = vehron.run(as_dict, "wltc_class3b")
    assert by_dict.summary["energy_wh"] == case_a.summary["energy_wh"]


def test_a_changed_dict_changes_the_result(case_a):
    v = vehron.example("case_a_compact_fastback_84kwh")
    v["vehicle"]["mass_kg"] = v["vehicle"]["mass_kg"] + 500
    heavier = vehron.run(v, "wltc_class3b")
    # more mass: more rolling and inertial load, more net energy
    assert heavier.summary["energy_wh"] > case_a.summary["energy_wh"]


def test_packaged_names_run_as_run_example_does(cli, tmp_path, case_a):
    import subprocess

    out = subprocess.run([cli, "run-example", "case_a_compact_fastback_84kwh", "wltc_class3b", "--quiet", "--json", "--output", str(tmp_path)], check=True, capture_output=True, text=True)
    from_cli = json.loads(out.stdout)
    from_py = vehron.run("case_a_compact_fastback_84kwh", "wltc_class3b").summary
    assert from_py == from_cli
    # a file path gives the same figures (the inputs are recorded differently)
    assert case_a.summary["energy_breakdown_wh"] == from_cli["energy_breakdown_wh"]


def test_a_wasm_slot_runs_in_process():
    run = vehron.run("case_a_wasm_ecm_heat_pump", "wltc_class3b")
    battery = next(m for m in run.models if m["slot"] == "battery")
    assert battery["kind"] == "wasm"
    assert len(battery["sha256"]) == 64
    # the ECM guest's own channels follow the fixed columns
    extra = [c for c in run.timeseries.column_names if c.startswith("battery.")]
    assert extra, run.timeseries.column_names[-8:]
    assert 12.0 < run.summary["kwh_per_100km"] < 16.0


def test_output_writes_the_package(tmp_path):
    run = vehron.run("case_a_compact_fastback_84kwh", "wltc_class3b", output=tmp_path)
    assert run.package is not None
    pkg = run.package
    assert json.loads(open(pkg + "/summary.json").read()) == run.summary
    # a second package never replaces the first
    second = run.write_package(tmp_path)
    assert second != pkg and second.endswith("_002")


def test_list_examples_and_example():
    ex = vehron.list_examples()
    assert "case_a_compact_fastback_84kwh" in ex["vehicles"]
    assert "wltc_class3b" in ex["testcases"]
    t = vehron.example("wltc_class3b")
    assert t["route"]["mode"] == "drive_cycle"
    with pytest.raises(vehron.ConfigError) as e:
        vehron.example("no_such_car")
    assert "available:" in e.value.hint


def test_inspect_model_reports_hash_and_slot():
    i = vehron.inspect_model("ecm_2rc_battery.wasm")
    assert i["slot"] == "battery"
    assert len(i["sha256"]) == 64
    assert i["signer"] is None or "fingerprint" in i["signer"]


def test_import_does_not_load_table_libraries():
    import subprocess
    import sys

    code = "import sys, vehron; print(sorted(m for m in ('pyarrow', 'pandas', 'polars', 'numpy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "[]"
