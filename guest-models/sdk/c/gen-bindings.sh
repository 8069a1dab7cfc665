#!/usr/bin/env bash
# Regenerates the C SDK's committed bindings, gen/<world>/, from the frozen
# WIT wit/since_v0.2.0 with wit-bindgen-c 0.60.0 (the release train of the
# guest-models workspace: wit-component 0.254, wasmtime 48) through the
# small generator in bindgen/. It writes only inside this folder.
#
#   guest-models/sdk/c/gen-bindings.sh           rewrite gen/
#   guest-models/sdk/c/gen-bindings.sh --check   regenerate into a temporary
#                                                folder; fail if gen/ differs
#
# Needs cargo (crates.io); building a C model does not.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
WIT="$HERE/../../../wit/since_v0.2.0"
TARGET=${CARGO_TARGET_DIR:-$HERE/bindgen/target}

cargo build --quiet --release --locked \
    --manifest-path "$HERE/bindgen/Cargo.toml" --target-dir "$TARGET"
BIN="$TARGET/release/vehron-c-bindgen"

case "${1:-}" in
    "")
        rm -rf "$HERE/gen"
        "$BIN" "$WIT" "$HERE/gen"
        ;;
    --check)
        TMP=$(mktemp -d)
        trap 'rm -rf "$TMP"' EXIT
        "$BIN" "$WIT" "$TMP/gen" >/dev/null
        if ! diff -r "$TMP/gen" "$HERE/gen" >/dev/null; then
            echo "error: guest-models/sdk/c/gen/ is out of date with wit/since_v0.2.0" >&2
            echo "hint: run guest-models/sdk/c/gen-bindings.sh and commit gen/" >&2
            exit 1
        fi
        echo "guest-models/sdk/c/gen/ is up to date with wit/since_v0.2.0"
        ;;
    *)
        echo "usage: $0 [--check]" >&2
        exit 2
        ;;
esac
