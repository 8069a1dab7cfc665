"""Bad input becomes a located exception with the command's message;
a failing model and an unwritable package have their own classes."""

import pytest
import vehron

from conftest import VEHICLE_A, WLTC

BAD_MASS = VEHICLE_A.read_text().replace("mass_kg: 1925.0", "mass_kg: -1925.0")


def test_a_negative_mass_is_refused_at_its_line(in_repo):
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(BAD_MASS, WLTC)
    err = e.value
    line, text = next((i, l) for i, l in enumerate(BAD_MASS.splitlines(), 1) if "mass_kg: -1925.0" in l)
    assert err.file == "<vehicle text>"
    assert err.line == line
    assert err.column == text.index("-1925.0") + 1
    assert err.yaml_path == "vehicle.mass_kg"
    assert "mass_kg" in str(err) and str(line) in str(err)
    assert err.diagnostics and err.diagnostics[0]["yaml_path"] == "vehicle.mass_kg"
    assert isinstance(err, vehron.VehronError)


def test_every_finding_of_a_file_is_listed():
    v = vehron.example("case_a_compact_fastback_84kwh")
    v["vehicle"]["mass_kg"] = -1
    v["motor"]["base_efficiency"] = 1.5
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(v, "wltc_class3b")
    paths = {d["yaml_path"] for d in e.value.diagnostics if d["severity"] == "error"}
    assert {"vehicle.mass_kg", "motor.base_efficiency"} <= paths
    assert e.value.file == "<vehicle dict>"


def test_a_type_mismatch_in_a_dict_names_its_path():
    v = vehron.example("case_a_compact_fastback_84kwh")
    v["battery"]["capacity_kwh"] = "lots"
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(v, "wltc_class3b")
    assert e.value.yaml_path == "battery.capacity_kwh"
    assert e.value.hint is None or isinstance(e.value.hint, str)


def test_values_python_cannot_write_as_yaml_are_refused():
    v = vehron.example("case_a_compact_fastback_84kwh")
    v["battery"]["capacity_kwh"] = float("nan")
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(v, "wltc_class3b")
    assert "battery.capacity_kwh" in str(e.value)
    v["battery"]["capacity_kwh"] = object()
    with pytest.raises(vehron.ConfigError):
        vehron.run(v, "wltc_class3b")
    with pytest.raises(vehron.ConfigError):
        vehron.run(42, "wltc_class3b")


def test_a_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(tmp_path / "nope.yaml", WLTC)
    assert "nope.yaml" in str(e.value)


def test_a_testcase_given_as_vehicle_says_so():
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(WLTC, WLTC)
    assert "testcase" in str(e.value)


def test_a_file_outside_the_root_is_refused(tmp_path):
    with pytest.raises(vehron.ConfigError) as e:
        vehron.run(VEHICLE_A, WLTC, root=tmp_path)
    assert "root" in str(e.value)


def test_a_model_that_fails_mid_run_is_a_model_error(guest_fixture, in_repo):
    v = vehron.example("case_a_compact_fastback_84kwh")
    v["battery"] = dict(v["battery"], model="wasm", wasm_file=str(guest_fixture("battery_nan_current.wasm").relative_to(in_repo)))
    with pytest.raises(vehron.ModelError) as e:
        vehron.run(v, "wltc_class3b")
    assert "battery" in str(e.value)


def test_an_unwritable_package_folder_is_an_output_error(tmp_path):
    run = vehron.run("case_d_city_hatchback_52kwh", "flat_highway_100kmh_25km")
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(vehron.OutputError) as e:
        run.write_package(blocker)
    assert str(blocker) in str(e.value)
    assert blocker.read_text() == "not a folder"


def test_a_bad_sweep_is_refused_before_any_case_runs(tmp_path):
    spec = {"sweep": {"name": "bad", "vehicles": ["case_a_compact_fastback_84kwh"], "testcases": ["wltc_class3b"], "parameters": {"battery.capacity_kwhh": [60, 70]}}}
    with pytest.raises(vehron.ConfigError) as e:
        vehron.sweep(spec, output=tmp_path / "s")
    assert "capacity_kwh" in str(e.value)
    assert not (tmp_path / "s" / "results.csv").exists()
