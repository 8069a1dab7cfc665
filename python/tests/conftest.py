"""Shared paths for the Python suite. Every test reads only files of the
repository (resources/, tests/fixtures/, guest-models/out/) and writes
into pytest's temporary folders."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
VEHICLE_A = REPO / "resources/vehicles/case_a_compact_fastback_84kwh.yaml"
WLTC = REPO / "resources/testcases/wltc_class3b.yaml"
GUEST_FIXTURES = REPO / "guest-models/out/fixtures"


@pytest.fixture
def in_repo(monkeypatch):
    """Runs the test with the repository as the current folder, as a user
    in a clone types `vehron run resources/...`."""
    monkeypatch.chdir(REPO)
    return REPO


@pytest.fixture(scope="session")
def cli():
    """The `vehron` binary the Python package is compared with. Set by
    scripts/python-test.sh; missing is a failure, not a skip."""
    path = os.environ.get("VEHRON_BIN") or str(REPO / "target/debug/vehron")
    if not os.access(path, os.X_OK):
        pytest.fail("the vehron binary is not at {} (build it with `cargo build`, or set VEHRON_BIN)".format(path))
    return path


@pytest.fixture(scope="session")
def guest_fixture():
    """A test component of guest-models/out/fixtures (built by
    scripts/test.sh); missing is a failure."""

    def find(name):
        p = GUEST_FIXTURES / name
        if not p.is_file():
            pytest.fail("{} is missing: run `bash scripts/test.sh` (it builds the guest fixtures)".format(p))
        return p

    return find
