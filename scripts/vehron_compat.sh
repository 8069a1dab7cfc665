#!/usr/bin/env bash
# Compatibility with VEHRON 0.2.2's own sample files, which live outside
# this repository (they are AGPL, so they are never copied in):
#   bash scripts/vehron_compat.sh [FOLDER]
# FOLDER defaults to ../shared/reference/vehron-v0.2.2-examples next to the
# clone. Every vehicle and testcase must validate, every vehicle x testcase
# pair must run, the sedan at 100 km/h must give VEHRON's net energy to
# 0.5 %, and the external (.py) battery must be refused with exit 2.
# Outside CI a missing folder is skipped with a note; with CI=true it fails.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
ex="${1:-$root/../shared/reference/vehron-v0.2.2-examples}"

if [ ! -d "$ex" ]; then
  if [ "${CI:-}" = true ]; then
    echo "vehron_compat: VEHRON's sample files are missing at $ex; CI must provide them (set the folder or pass it as the first argument)" >&2
    exit 1
  fi
  echo "vehron_compat: skipped: no VEHRON sample files at $ex (CI=true makes this an error)" >&2
  exit 0
fi

# The debug binary: the test suite has just built it, and these runs are short.
cargo build --locked --bin vehron >&2
bin="$root/target/debug/vehron"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
fail() { echo "FAILED: $*" >&2; status=1; }

vehicles=(bev_car_sedan.yaml bev_reference_ioniq6.yaml)
testcases=(flat_highway_100kmh.yaml city_wltp_class3.yaml wltp_class3b_standard.yaml custom_drive_cycle_testcase.yaml)
for f in "${vehicles[@]}" "${testcases[@]}"; do
  if "$bin" validate "$ex/$f" >"$work/out" 2>&1; then echo "validates: $f"; else cat "$work/out" >&2; fail "validate $f"; fi
done
for v in "${vehicles[@]}"; do
  for t in "${testcases[@]}"; do
    if (cd "$work" && "$bin" run --vehicle "$ex/$v" --testcase "$ex/$t" --quiet --output cases) 2>"$work/err"; then
      echo "runs: $v x $t"
    else
      cat "$work/err" >&2; fail "run $v x $t"
    fi
  done
done
# VEHRON 0.2.2's own figure for its sedan at 100 km/h (behaviour notes §10:
# net 4835.34 Wh); ours must agree to 0.5 %.
(cd "$work" && "$bin" run --vehicle "$ex/bev_car_sedan.yaml" --testcase "$ex/flat_highway_100kmh.yaml" --json --quiet --output cases) >"$work/sedan.json"
net=$(sed -n 's/^  "energy_wh": \([-0-9.e+]*\),$/\1/p' "$work/sedan.json")
if awk -v x="$net" 'BEGIN { d = (x - 4835.34) / 4835.34; exit !(x != "" && d < 0.005 && d > -0.005) }'; then
  echo "agrees with VEHRON: sedan x flat_highway_100kmh net $net Wh (VEHRON 4835.34 Wh)"
else
  fail "sedan x flat_highway_100kmh net energy '$net' Wh is not within 0.5 % of VEHRON's 4835.34 Wh"
fi
set +e
"$bin" validate "$ex/external_battery_vehicle.yaml" >"$work/out" 2>&1
rc=$?
set -e
if [ "$rc" -eq 2 ] && grep -q "not a WebAssembly component" "$work/out"; then
  echo "refused with exit 2: external_battery_vehicle.yaml"
else
  cat "$work/out" >&2; fail "external_battery_vehicle.yaml gave exit $rc, expected 2 with the WebAssembly hint"
fi
exit $status
