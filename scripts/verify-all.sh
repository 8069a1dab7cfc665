#!/usr/bin/env bash
# Every packaged vehicle × testcase: run it with BIN into a temporary
# folder, then `BIN verify` the package (manifest check, rerun from the
# package's own inputs, byte comparison). Prints one line per pair and a
# count; exits non-zero, naming the pairs, if any run or verify fails.
#   bash scripts/verify-all.sh target/release/vehron
set -euo pipefail
bin=${1:?usage: verify-all.sh PATH/TO/vehron}
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
[ -x "$bin" ] || { echo "verify-all: $bin is not an executable" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_CACHE_HOME="$work/cache"
source "$(dirname "$0")/examples.sh"
mapfile -t vehicles < <(packaged_names "$bin" vehicles)
mapfile -t testcases < <(packaged_names "$bin" testcases)
[ "${#vehicles[@]}" -gt 0 ] && [ "${#testcases[@]}" -gt 0 ] || { echo "verify-all: no examples listed by $bin" >&2; exit 2; }
ok=0
failed=()
for v in "${vehicles[@]}"; do
  for t in "${testcases[@]}"; do
    out="$work/out"
    if ! pkg=$(cd "$work" && "$bin" run-example "$v" "$t" --quiet --output "$out" 2>"$work/err"); then
      echo "RUN FAILED  $v × $t: $(head -c 400 "$work/err")"; failed+=("$v × $t (run)")
    elif "$bin" verify "$pkg" 2>"$work/err"; then
      echo "verified    $v × $t"; ok=$((ok + 1))
    else
      echo "NOT VERIFIED (exit $?)  $v × $t:"; sed 's/^/    /' "$work/err"; failed+=("$v × $t (verify)")
    fi
    rm -rf "$out"
  done
done
total=$(( ${#vehicles[@]} * ${#testcases[@]} ))
echo "verify-all: $ok of $total packages verified"
if [ "${#failed[@]}" -gt 0 ]; then
  printf 'FAILED: %s\n' "${failed[@]}" >&2
  exit 1
fi
