#!/usr/bin/env bash
# Instantiates a Rust model template by hand, as `vehron model new` will:
# substitutes the placeholders, vendors the SDK (its wit/ as real files),
# then runs the template's host tests and builds the wasm module and the
# component. Used to prove the templates before the kit's `model new`
# exists; the kit's end-to-end test is the real check.
#
#   scripts/try-rust-template.sh SLOT NAME DEST    (DEST outside the repo)
# e.g. scripts/try-rust-template.sh battery my-battery /tmp/try/my-battery
# Set CARGO_TARGET_DIR to share a build cache between tries.
set -euo pipefail
slot=$1 name=$2 dest=$3
repo=$(cd "$(dirname "$0")/.." && pwd)
ident=${name//-/_}
world="$slot-model"
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$repo/Cargo.toml" | head -1)
[ -e "$dest" ] && { echo "error: $dest exists" >&2; exit 1; }
mkdir -p "$dest"
src="$repo/guest-models/templates/rust/$slot"
(cd "$src" && find . -type f) | while read -r f; do
    out="$dest/${f//\{\{ident\}\}/$ident}"
    mkdir -p "$(dirname "$out")"
    sed -e "s/{{name}}/$name/g" -e "s/{{ident}}/$ident/g" -e "s/{{vehron_version}}/$version/g" "$src/$f" > "$out"
done
mkdir -p "$dest/vendor"
cp -rL "$repo/guest-models/sdk/rust" "$dest/vendor/vehron-guest"
rm -rf "$dest/vendor/vehron-guest/target"
cd "$dest"
cargo test --locked
target=${CARGO_TARGET_DIR:-$dest/target}
cargo build --release --locked --target wasm32-unknown-unknown --target-dir "$target"
mkdir -p out
env -u CARGO_TARGET_DIR cargo run --release --locked --manifest-path "$repo/guest-models/Cargo.toml" -p vehron-guest-build -- \
    componentize --wit "$dest/vendor/vehron-guest/wit" --world "$world" --adapter none \
    "$target/wasm32-unknown-unknown/release/$ident.wasm" "$dest/out/$ident.wasm"
echo "component: $dest/out/$ident.wasm"
