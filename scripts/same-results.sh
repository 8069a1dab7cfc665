#!/usr/bin/env bash
# Do two builds give the same results, byte for byte? Every packaged
# vehicle × testcase, then every vehicle × testcase in
# scripts/same-results/ (paths the packaged pairs do not take: charging,
# a conditioned lumped pack, a derated motor on the components regen path,
# a full pack, odd rate divisors, grade, distance and SoC stops), is run
# with OLD_BIN and with NEW_BIN and their summary.json and timeseries.csv
# compared with `cmp`; then each sweep
# file given (default: the sweep fixtures that run) is swept with both and
# the results.csv compared. For a change that must not move any result
# (an engine speed-up, a refactor): any difference fails.
#   bash scripts/same-results.sh OLD_BIN NEW_BIN [SWEEP.yaml ...]
set -euo pipefail
abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
old=$(abs "${1:?usage: same-results.sh OLD_BIN NEW_BIN [SWEEP.yaml ...]}")
new=$(abs "${2:?usage: same-results.sh OLD_BIN NEW_BIN [SWEEP.yaml ...]}")
shift 2
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "same-results: $b is not an executable" >&2; exit 2; }
done
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "$#" -eq 0 ]; then
  set -- "$here"/tests/fixtures/sweep/{grid,two_of_each,lhs,zip,cycles,lanes}.yaml
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_CACHE_HOME="$work/cache"
source "$(dirname "$0")/examples.sh"
mapfile -t vehicles < <(packaged_names "$old" vehicles)
mapfile -t testcases < <(packaged_names "$old" testcases)
[ "${#vehicles[@]}" -gt 0 ] && [ "${#testcases[@]}" -gt 0 ] || { echo "same-results: no examples listed by $old" >&2; exit 2; }
same=0
differ=()
# compare NAME CMD...: runs CMD (with BIN for the binary, OUT for the
# output folder) with both builds and compares what they wrote.
compare() {
  local name=$1; shift
  for side in old new; do
    bin=$old; [ "$side" = new ] && bin=$new
    # A run that fails must fail the same way: its exit code and
    # message are compared like the files.
    (cd "$work" && BIN=$bin OUT="$work/$side" eval "$*" >"$work/$side.out" 2>"$work/$side.err"; echo "exit $?" >>"$work/$side.err") || true
  done
  pair_ok=1
  for f in summary.json timeseries.csv; do
    a=$(find "$work/old" -name "$f" | head -1)
    b=$(find "$work/new" -name "$f" | head -1)
    if [ -z "$a" ] || [ -z "$b" ] || ! cmp -s "$a" "$b"; then pair_ok=0; fi
  done
  cmp -s "$work/old.err" "$work/new.err" || pair_ok=0
  if [ "$pair_ok" = 1 ]; then
    echo "same     $name"; same=$((same + 1))
  else
    echo "DIFFERS  $name"; differ+=("$name")
  fi
  rm -rf "$work/old" "$work/new"
}
for v in "${vehicles[@]}"; do
  for t in "${testcases[@]}"; do
    compare "$v × $t" '"$BIN" run-example "'"$v"'" "'"$t"'" --quiet --output "$OUT"'
  done
done
extra=0
for v in "$here"/scripts/same-results/vehicles/*.yaml; do
  for t in "$here"/scripts/same-results/testcases/*.yaml; do
    compare "$(basename "$v" .yaml) × $(basename "$t" .yaml)" '"$BIN" run --root "'"$here"'" "'"$v"'" "'"$t"'" --quiet --output "$OUT"'
    extra=$((extra + 1))
  done
done
pairs=$(( ${#vehicles[@]} * ${#testcases[@]} + extra ))
echo "same-results: $same of $pairs pairs identical (summary.json, timeseries.csv; $extra of them from scripts/same-results/)"
for spec in "$@"; do
  for side in old new; do
    bin=$old; [ "$side" = new ] && bin=$new
    "$bin" sweep "$spec" --root "$here" --quiet --jobs 2 --output "$work/sweep-$side" >/dev/null 2>"$work/sweep-$side.err" || echo "exit $?" >>"$work/sweep-$side.err"
  done
  name=$(basename "$spec")
  if cmp -s "$work/sweep-old/results.csv" "$work/sweep-new/results.csv" && cmp -s "$work/sweep-old.err" "$work/sweep-new.err"; then
    echo "same     sweep $name ($(($(wc -l <"$work/sweep-new/results.csv") - 1)) cases)"
  else
    echo "DIFFERS  sweep $name"; differ+=("sweep $name")
  fi
  rm -rf "$work/sweep-old" "$work/sweep-new"
done
if [ "${#differ[@]}" -gt 0 ]; then
  printf 'DIFFERENT: %s\n' "${differ[@]}" >&2
  exit 1
fi
