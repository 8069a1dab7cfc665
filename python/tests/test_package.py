"""write_package writes the CLI's package byte for byte (but for the
manifest's wall-clock `created`)."""

import json
import pathlib
import subprocess

import vehron

VEHICLE = "resources/vehicles/case_a_compact_fastback_84kwh.yaml"
TESTCASE = "resources/testcases/wltc_class3b.yaml"


def files(root):
    return sorted(p.relative_to(root).as_posix() for p in pathlib.Path(root).rglob("*") if p.is_file())


def test_write_package_equals_the_cli_package(cli, tmp_path, in_repo):
    out = subprocess.run([cli, "run", VEHICLE, TESTCASE, "--quiet", "--output", str(tmp_path / "cli")], check=True, capture_output=True, text=True)
    from_cli = pathlib.Path(out.stdout.strip().splitlines()[-1])
    from_py = pathlib.Path(vehron.run(VEHICLE, TESTCASE).write_package(tmp_path / "py"))
    assert from_cli.name == from_py.name
    assert files(from_cli) == files(from_py)
    differ = [f for f in files(from_cli) if f != "manifest.json" and (from_cli / f).read_bytes() != (from_py / f).read_bytes()]
    assert differ == []
    m_cli = json.loads((from_cli / "manifest.json").read_text())
    m_py = json.loads((from_py / "manifest.json").read_text())
    m_cli.pop("created")
    m_py.pop("created")
    assert m_cli == m_py


def test_the_package_verifies_with_the_cli(cli, tmp_path):
    pkg = vehron.run("case_a_compact_fastback_84kwh", "midc").write_package(tmp_path)
    subprocess.run([cli, "verify", pkg], check=True, capture_output=True)
