#!/usr/bin/env bash
# The Python package's tests, run by scripts/test.sh after the Rust suite
# (which builds target/debug/vehron, the binary the tests compare with):
#   1. `pip install ./python` (the README's command) into a virtual
#      environment with pytest, pyarrow, pandas and polars from PyPI;
#   2. pytest python/tests;
#   3. `maturin build --release`, then the built wheel into a new virtual
#      environment with no Rust toolchain on PATH and no pyarrow, run from
#      a folder outside the clone.
# maturin builds in the workspace's target/ (python/ is a workspace
# member), so the release dependencies are compiled once. A missing tool
# or package fails the run; nothing is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
step() { printf '\n== %s\n' "$*" >&2; }

venv=target/python-venv
step "Python test environment ($venv)"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip >&2
"$venv/bin/python" -m pip install --quiet "maturin>=1.9,<2" "pytest>=7" pyarrow pandas polars >&2

step "pip install ./python"
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps ./python >&2

step "pytest python/tests"
VEHRON_BIN="$PWD/target/debug/vehron" "$venv/bin/python" -m pytest python/tests -q -p no:cacheprovider

step "maturin build --release: the abi3 wheel"
rm -rf target/wheels
"$venv/bin/maturin" build --release --locked --manifest-path python/Cargo.toml --out target/wheels >&2
wheel=$(ls target/wheels/vehron-*-abi3-*.whl)
echo "built $wheel" >&2

step "the wheel in a fresh environment, without Rust or pyarrow"
fresh=$(mktemp -d)
trap 'rm -rf "$fresh"' EXIT
python3 -m venv "$fresh/venv"
# Only the system's folders on PATH: no cargo, rustc or maturin.
env -i HOME="$fresh" PATH=/usr/bin:/bin "$fresh/venv/bin/python" -m pip install --quiet --no-index "$wheel" >&2
cat > "$fresh/check.py" <<'PY'
import shutil, vehron
assert shutil.which("cargo") is None and shutil.which("rustc") is None, "a Rust toolchain is visible"
run = vehron.run("case_a_compact_fastback_84kwh", "wltc_class3b")
s = run.summary
assert s["steps"] == 18000 and 12.0 < s["kwh_per_100km"] < 15.0, s["kwh_per_100km"]
try:
    run.timeseries
except ImportError as e:
    assert "pip install pyarrow" in str(e), e
else:
    raise AssertionError("pyarrow is not installed here, yet .timeseries worked")
print("wheel ok: vehron", vehron.__version__, "case A on WLTC 3b:", round(s["kwh_per_100km"], 3), "kWh/100 km")
PY
(cd "$fresh" && env -i HOME="$fresh" PATH=/usr/bin:/bin "$fresh/venv/bin/python" check.py)
