"""vehron.sweep: the engine of `vehron sweep`, results as a pyarrow Table."""

import pathlib
import subprocess

import pyarrow.parquet as pq
import vehron

from conftest import REPO

SPEC = REPO / "tests/fixtures/sweep/grid.yaml"


def test_a_sweep_file_gives_the_cli_tables(cli, tmp_path):
    s = vehron.sweep(SPEC, output=tmp_path / "py", jobs=2, root=REPO)
    assert (s.total, s.ok, s.failed) == (30, 30, 0)
    assert s.results.num_rows == 30
    subprocess.run([cli, "sweep", str(SPEC), "--root", str(REPO), "--output", str(tmp_path / "cli"), "--quiet"], check=True, capture_output=True)
    for table in ["results.csv", "results.parquet"]:
        assert (tmp_path / "py" / table).read_bytes() == (tmp_path / "cli" / table).read_bytes()
    assert s.results.equals(pq.read_table(tmp_path / "cli" / "results.parquet"))


def test_a_dict_sweep_in_a_temporary_folder():
    spec = {
        "sweep": {
            "name": "mass",
            "vehicles": ["case_d_city_hatchback_52kwh"],
            "testcases": ["flat_highway_100kmh_25km"],
            "parameters": {"vehicle.mass_kg": [1200, 1500, 1800]},
        }
    }
    s = vehron.sweep(spec)
    assert s.output is None
    df = s.to_pandas()
    assert len(df) == 3
    energy = df["energy_wh"].tolist()
    # more mass, more rolling resistance on the flat: energy rises
    assert energy[0] < energy[1] < energy[2]
    assert s.to_polars().height == 3
