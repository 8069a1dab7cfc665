#!/usr/bin/env bash
# Builds the rint-c core module (wasm32-wasi preview 1, reactor) for
# vehron:models@0.2.0, on the C SDK in ../sdk/c (vehron_sdk.c and the
# committed battery-world bindings in ../sdk/c/gen/battery_model/).
#
#   guest-models/c-rint/build.sh OUT_DIR     -> OUT_DIR/rint-c.core.wasm
#   guest-models/c-rint/build.sh FILE.wasm   -> FILE.wasm
#
# Needs Debian's clang-16, lld-16, wasi-libc, libclang-rt-16-dev-wasm32.
# The flags are those `vehron model build` uses for a C project
# (runtime/author/src/build/c.rs). Componentise the result with
#   vehron-guest-build componentize --wit wit/since_v0.2.0 \
#       --world battery-model --adapter none IN OUT
# (the module makes no WASI calls, so it needs no adapter).
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 OUT_DIR|FILE.wasm" >&2
    exit 2
fi
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd) # guest-models/
# OUT_DIR -> OUT_DIR/rint-c.core.wasm; a path ending in .wasm is the file
# itself (what vehron-guest-build's {core} passes).
case "$1" in
    *.wasm) mkdir -p "$(dirname "$1")"; OUTFILE="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")" ;;
    *) mkdir -p "$1"; OUTFILE="$(cd "$1" && pwd)/rint-c.core.wasm" ;;
esac

APT="apt-get update && apt-get install -y clang-16 lld-16 wasi-libc libclang-rt-16-dev-wasm32"
missing() {
    echo "error: $1" >&2
    echo "install the C toolchain with:" >&2
    echo "    $APT" >&2
    exit 1
}
CC=${CC_WASM:-clang-16}
command -v "$CC" >/dev/null 2>&1 || missing "$CC not found"
command -v wasm-ld-16 >/dev/null 2>&1 || missing "wasm-ld-16 (package lld-16) not found"
[ -f /usr/lib/wasm32-wasi/crt1-reactor.o ] && [ -f /usr/lib/wasm32-wasi/libc.a ] \
    || missing "wasi-libc not found (/usr/lib/wasm32-wasi/libc.a)"
RT=$("$CC" --target=wasm32-wasi -print-libgcc-file-name 2>/dev/null || true)
[ -n "$RT" ] && [ -f "$RT" ] || missing "clang runtime for wasm32 not found (${RT:-?})"

SDK=sdk/c
GEN=$SDK/gen/battery_model
# Deterministic, IEEE-exact build: no -g, no fast-math, no FMA contraction,
# source paths mapped away, symbols stripped at link time. -fno-math-errno
# only lets sqrt become the (exact) f64.sqrt instruction.
FLAGS=(
    --target=wasm32-wasi
    -mexec-model=reactor
    -O2
    -std=c11
    -Wall -Wextra -Werror -Wno-unused-parameter
    -ffp-contract=off
    -fno-fast-math
    -fno-math-errno
    -ffile-prefix-map="$ROOT"=.
    -fdebug-prefix-map="$ROOT"=.
    -fmacro-prefix-map="$ROOT"=.
    -fno-ident
    -I"$SDK"
    -I"$GEN"
    -Wl,--strip-all
    -Wl,--no-export-dynamic
)

cd "$ROOT"
# Relative source paths, so nothing of the checkout location is recorded.
export SOURCE_DATE_EPOCH=0
"$CC" "${FLAGS[@]}" \
    c-rint/rint.c "$SDK/vehron_sdk.c" "$GEN/battery_model.c" "$GEN/battery_model_component_type.o" \
    -o "$OUTFILE"
echo "built $OUTFILE ($(wc -c < "$OUTFILE") bytes)"
