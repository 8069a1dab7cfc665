#!/usr/bin/env bash
# Build the rint-c core module (wasm32-wasi preview 1, reactor).
#
#   guest-models/c-rint/build.sh OUT_DIR [WIT_VERSION]     -> OUT_DIR/rint-c.core.wasm
#   guest-models/c-rint/build.sh FILE.wasm [WIT_VERSION]   -> FILE.wasm
#
# WIT_VERSION is 0.1.0 (default: rint.c with gen/) or 0.2.0 (rint_v0_2.c
# with gen/v0_2/); the physics (rint_model.h, rint_step.inc) is shared.
#
# Needs Debian's clang-16, lld-16, wasi-libc, libclang-rt-16-dev-wasm32.
# The bindings in gen/ are committed; regenerate them with gen-bindings.sh
# (needs cargo) when the WIT changes. Componentise the result with
#   vehron-guest-build componentize --wit wit/since_v0.1.0 \
#       --world battery-model --adapter none IN OUT
# (the module makes no WASI calls, so no adapter is needed; wasi-reactor
# gives the same bytes).
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: $0 OUT_DIR|FILE.wasm [0.1.0|0.2.0]" >&2
    exit 2
fi
case "${2:-0.1.0}" in
    0.1.0) GLUE=rint.c; GEN=gen ;;
    0.2.0) GLUE=rint_v0_2.c; GEN=gen/v0_2 ;;
    *) echo "error: no bindings for WIT version '$2' (have 0.1.0, 0.2.0)" >&2; exit 2 ;;
esac
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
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

# Deterministic, IEEE-exact build: no -g, no fast-math, no FMA contraction,
# source paths mapped away, symbols stripped at link time. -fno-math-errno
# only lets sqrt become the (exact) f64.sqrt instruction.
CFLAGS=(
    --target=wasm32-wasi
    -mexec-model=reactor
    -O2
    -std=c11
    -Wall -Wextra -Werror -Wno-unused-parameter
    -ffp-contract=off
    -fno-fast-math
    -fno-math-errno
    -ffile-prefix-map="$HERE"=.
    -fdebug-prefix-map="$HERE"=.
    -fmacro-prefix-map="$HERE"=.
    -fno-ident
    -I"$HERE/$GEN"
)
LDFLAGS=(
    -Wl,--strip-all
    -Wl,--no-export-dynamic
)

cd "$HERE"
# Relative source paths, so nothing of the checkout location is recorded.
export SOURCE_DATE_EPOCH=0
"$CC" "${CFLAGS[@]}" "${LDFLAGS[@]}" \
    "$GLUE" "$GEN/battery_model.c" "$GEN/battery_model_component_type.o" \
    -o "$OUTFILE"
echo "built $OUTFILE ($(wc -c < "$OUTFILE") bytes)"
