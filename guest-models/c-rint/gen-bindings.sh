#!/usr/bin/env bash
# Regenerate the committed C bindings from the WIT (gen/ from
# wit/since_v0.1.0, gen/v0_2/ from wit/since_v0.2.0), with
# wit-bindgen-c 0.60.0 (the release train of the guest-models workspace:
# wasm-tools 0.254, wasmtime 48) through the tiny generator in bindgen/.
#
#   gen-bindings.sh           rewrite gen/ and gen/v0_2/
#   gen-bindings.sh --check   regenerate into a temp dir; fail if either differs
#
# Needs cargo (crates.io); the C build itself (build.sh) does not.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
WITS="$HERE/../../wit"
WORLD=battery-model
# WIT folder -> bindings folder, one line per supported version.
VERSIONS=("since_v0.1.0 gen" "since_v0.2.0 gen/v0_2")
TARGET=${CARGO_TARGET_DIR:-$HERE/bindgen/target}

cargo build --quiet --release --locked \
    --manifest-path "$HERE/bindgen/Cargo.toml" --target-dir "$TARGET"
BIN="$TARGET/release/rint-c-bindgen"

case "${1:-}" in
    "")
        for v in "${VERSIONS[@]}"; do
            read -r wit dir <<<"$v"
            "$BIN" "$WITS/$wit" "$WORLD" "$HERE/$dir"
        done
        ;;
    --check)
        TMP=$(mktemp -d)
        trap 'rm -rf "$TMP"' EXIT
        for v in "${VERSIONS[@]}"; do
            read -r wit dir <<<"$v"
            "$BIN" "$WITS/$wit" "$WORLD" "$TMP/$dir" >/dev/null
            for f in "$TMP/$dir"/*; do
                if ! cmp -s "$f" "$HERE/$dir/$(basename "$f")"; then
                    echo "error: c-rint/$dir/ is out of date with wit/$wit; run c-rint/gen-bindings.sh" >&2
                    exit 1
                fi
            done
        done
        echo "c-rint/gen/ and gen/v0_2/ are up to date"
        ;;
    *)
        echo "usage: $0 [--check]" >&2
        exit 2
        ;;
esac
