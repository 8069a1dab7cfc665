#!/usr/bin/env bash
# Builds and runs the four fuzz targets of fuzz/ (config_loader,
# drive_cycle, motor_map, component_signature) for SECONDS each, on stable Rust, without a
# sanitizer. Exits non-zero if any target crashes (panics), times out or
# runs out of memory; the input is left in fuzz/artifacts/<target>/.
#
#   scripts/fuzz.sh 60
#
# Uses `cargo fuzz` (cargo install cargo-fuzz) when it is on PATH, else
# builds the same instrumented binaries with plain cargo and RUSTFLAGS.
# Seeds come from tests/fixtures, tests/bad_input, resources/ and
# fuzz/seeds and fuzz/regressions; the growing corpus is fuzz/corpus/<target> (ignored by git).
set -euo pipefail

SECONDS_EACH="${1:-60}"
case "$SECONDS_EACH" in ''|*[!0-9]*) echo "usage: $0 SECONDS" >&2; exit 2;; esac

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FUZZ="$ROOT/fuzz"
TARGETS=(config_loader drive_cycle motor_map component_signature)
HOST="$(rustc -vV | sed -n 's/^host: //p')"
LOGS="$FUZZ/logs"
mkdir -p "$LOGS"

if [ "${VEHRON_FUZZ_MANUAL:-0}" != 1 ] && cargo fuzz --version >/dev/null 2>&1; then
    MODE=cargo-fuzz
    echo "building with $(cargo fuzz --version) (--sanitizer none)" >&2
    (cd "$FUZZ" && cargo fuzz build --sanitizer none -O)
    BIN_DIR="$FUZZ/target/$HOST/release"
else
    MODE=manual
    echo "cargo-fuzz not found: building with cargo build --release and sancov RUSTFLAGS" >&2
    # --target keeps the instrumentation off build scripts and proc macros.
    (cd "$FUZZ" && RUSTFLAGS="-Cpasses=sancov-module \
        -Cllvm-args=-sanitizer-coverage-level=4 \
        -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
        -Cllvm-args=-sanitizer-coverage-pc-table \
        -Cllvm-args=-sanitizer-coverage-trace-compares \
        --cfg fuzzing -Cdebug-assertions -Coverflow-checks" \
        cargo build --release --locked --target "$HOST" --target-dir target/manual)
    BIN_DIR="$FUZZ/target/manual/$HOST/release"
fi

SEEDS="$(mktemp -d)"
trap 'rm -rf "$SEEDS"' EXIT
seed() { # seed TARGET FILE...
    local dir="$SEEDS/$1"; shift
    mkdir -p "$dir"
    local f
    for f in "$@"; do
        [ -f "$f" ] && cp "$f" "$dir/$(echo "$f" | sed "s|$ROOT/||; s|/|__|g")"
    done
    return 0
}
shopt -s nullglob
seed config_loader "$ROOT"/tests/fixtures/*.yaml "$ROOT"/resources/vehicles/*.yaml "$ROOT"/resources/testcases/*.yaml \
    "$ROOT"/tests/bad_input/*/*.yaml "$FUZZ"/seeds/config_loader/* "$FUZZ"/regressions/config_loader/*
seed drive_cycle "$ROOT"/resources/drive_cycles/*.csv "$ROOT"/tests/bad_input/*/cycle.csv "$FUZZ"/seeds/drive_cycle/* "$FUZZ"/regressions/drive_cycle/*
seed motor_map "$ROOT"/tests/bad_input/*/map.csv "$FUZZ"/seeds/motor_map/* "$FUZZ"/regressions/motor_map/*
seed component_signature "$ROOT"/resources/models/rint_c_battery.wasm "$FUZZ"/seeds/component_signature/* "$FUZZ"/regressions/component_signature/*

failed=()
for t in "${TARGETS[@]}"; do
    mkdir -p "$FUZZ/corpus/$t" "$FUZZ/artifacts/$t"
    log="$LOGS/$t.log"
    echo "== $t: ${SECONDS_EACH} s ($MODE)" >&2
    set +e
    "$BIN_DIR/$t" "$FUZZ/corpus/$t" "$SEEDS/$t" \
        -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$FUZZ/artifacts/$t/" >"$log" 2>&1
    rc=$?
    set -e
    runs="$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 || true)"
    if [ "$rc" -ne 0 ]; then
        echo "$t: FAILED (exit $rc); last lines of $log:" >&2
        tail -40 "$log" >&2
        ls -1 "$FUZZ/artifacts/$t" >&2 || true
        failed+=("$t")
    else
        echo "$t: ok, ${runs:-? runs}, no crash" >&2
    fi
done

if [ "${#failed[@]}" -ne 0 ]; then
    echo "fuzzing found crashes in: ${failed[*]} (inputs in fuzz/artifacts/)" >&2
    exit 1
fi
echo "all ${#TARGETS[@]} targets ran ${SECONDS_EACH} s each without a crash" >&2
