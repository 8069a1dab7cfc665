#!/usr/bin/env bash
# A real Slurm on this one machine, running what `vehron sweep emit slurm`
# writes; no mock. As root (re-runs itself with sudo otherwise):
#   bash scripts/slurm-test.sh              # the real sweep: VEHRON (default target/release/vehron)
#   bash scripts/slurm-test.sh --selftest   # the emitted driver with a stand-in program
# Installs Debian's slurm-wlm and munge when missing, starts munged,
# slurmctld and slurmd in the foreground of this script (no systemd, no
# cgroups: proctrack/linuxproc, task/none, no accounting), with a munge
# key, state, spool and logs under one temporary folder; waits for the
# node; submits the emitted driver for a small sweep (3 shards, then the
# merge) under a results folder whose name holds spaces, quotes, `$` and
# `%`; waits for the array and the merge (SLURM_TEST_TIMEOUT seconds,
# default 600); and checks that the merged tables equal a local
# single-machine run byte for byte. The daemons it started are stopped
# by pid on every exit; on failure their logs and the jobs' logs are
# printed and the folder is kept.
#
# The real mode needs `vehron sweep` and `vehron sweep merge`; the
# selftest needs only `vehron sweep emit` (the stand-in shards and merges
# a ten-line table the same way) and so checks the Slurm bring-up and the
# driver on their own.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

mode=real
case "${1:-}" in
  --selftest) mode=selftest ;;
  "") ;;
  *) echo "usage: bash scripts/slurm-test.sh [--selftest]" >&2; exit 2 ;;
esac

if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "error: slurm-test needs root (slurmd runs the jobs as root) and sudo is missing" >&2; exit 1; }
  exec sudo --preserve-env=VEHRON,SLURM_TEST_TIMEOUT,SLURM_TEST_PORT,PATH bash "$0" "$@"
fi

fail() { echo "error: $*" >&2; exit 1; }
step() { printf '\n== %s\n' "$*" >&2; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

VEHRON=${VEHRON:-target/release/vehron}
[ -x "$VEHRON" ] || fail "no vehron program at $VEHRON (build it: cargo build --release --bin vehron, or set VEHRON)"
VEHRON=$(cd "$(dirname "$VEHRON")" && pwd)/$(basename "$VEHRON")
"$VEHRON" sweep emit slurm --help >/dev/null 2>&1 || fail "$VEHRON has no \`sweep emit slurm\`"
if [ "$mode" = real ]; then
  "$VEHRON" sweep merge --help >/dev/null 2>&1 || fail "$VEHRON has no \`sweep merge\` (the run and merge forms of vehron sweep); --selftest checks Slurm without them"
fi

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  step "Debian packages: slurm-wlm munge"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >&2 \
    || { apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >&2; }
fi
for tool in slurmctld slurmd munged mungekey sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || fail "$tool is missing after installing slurm-wlm and munge"
done
echo "$(slurmctld -V), $(munged -V 2>&1 | head -n 1)" >&2

# munged insists that everyone can traverse to its socket and that its
# key is the owner's alone: a 755 root, a 700 key folder.
tmp=$(mktemp -d /tmp/vehron-slurm.XXXXXX)
chmod 755 "$tmp"
mkdir -p "$tmp/munge-key" "$tmp/munge-run" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge-key"
chmod 755 "$tmp/munge-run"

pids=()
ok=0
finish() {
  local code=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  if [ "$ok" = 1 ]; then
    rm -rf "$tmp"
  else
    echo "--- logs (kept in $tmp)" >&2
    for f in "$tmp"/log/* "${results:-/nonexistent}"/logs/*; do
      [ -f "$f" ] && { echo "--- $f" >&2; tail -n 40 "$f" >&2; }
    done
    [ "$code" -ne 0 ] || code=1
  fi
  exit "$code"
}
trap finish EXIT
trap 'exit 130' INT TERM

step "bring-up"
started=$(now)
node=$(hostname -s)
port=${SLURM_TEST_PORT:-6817}
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=vehrontest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge-run/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
mungekey --create --keyfile="$tmp/munge-key/munge.key" --force
munged -F --socket="$tmp/munge-run/munge.socket" --key-file="$tmp/munge-key/munge.key" \
  --pid-file="$tmp/munge-run/munged.pid" --seed-file="$tmp/munge-key/munged.seed" \
  --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge-run/munge.socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge-run/munge.socket" ] || fail "munged did not open its socket"
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
state=
for _ in $(seq 120); do
  state=$(sinfo -h -N -n "$node" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "node $node is not idle after 60 s (state: ${state:-none})"
bring_up_s=$(since "$started")
echo "bring-up: ${bring_up_s} s (slurmctld, slurmd and munged as pids ${pids[*]}, node $node idle)" >&2

# The study lives under a name a careless script would break on.
study="$tmp/st udy 'q' \"d\" \$x %a"
mkdir -p "$study/vehicles" "$study/testcases" "$study/drive_cycles"
results=$study/results
if [ "$mode" = real ]; then
  program=$VEHRON
  cp resources/vehicles/case_a_compact_fastback_84kwh.yaml "$study/vehicles/base.yaml"
  cp resources/testcases/wltc_class3b.yaml "$study/testcases/wltc.yaml"
  cp resources/drive_cycles/wltc_class3b.csv "$study/drive_cycles/"
  cat > "$study/sweep.yaml" <<'EOF'
sweep:
  name: slurm-test
  vehicles: [vehicles/base.yaml]
  testcases: [testcases/wltc.yaml]
  parameters:
    battery.capacity_kwh: [60, 70, 80]
    environment.ambient_temp_c: [-10, 25]
  combine: grid
  outputs: {packages: none, timeseries: false}
EOF
else
  # Shards and merges a ten-row table as `vehron sweep` does its own:
  # case c belongs to shard c mod N, the merge orders rows by case.
  program=$study/bin/standin
  mkdir -p "$study/bin"
  cat > "$program" <<'EOF'
#!/bin/bash
set -euo pipefail
[ "$1" = sweep ] || exit 64
shift
if [ "$1" = merge ]; then
  shift
  dirs=()
  while [ "$1" != --output ]; do dirs+=("$1"); shift; done
  mkdir -p -- "$2"
  { echo "case,spec_sha256"; for d in "${dirs[@]}"; do tail -n +2 "$d/results.csv"; done | sort -n; } > "$2/results.csv"
  exit 0
fi
spec=$1
shift
index=0 count=1
while [ $# -gt 0 ]; do
  case "$1" in
    --shard) index=${2%/*}; count=${2#*/}; shift 2 ;;
    --jobs) shift 2 ;;
    --output) out=$2; shift 2 ;;
    *) echo "stand-in: unknown argument $1" >&2; exit 64 ;;
  esac
done
hash=$(sha256sum < "$spec" | cut -c1-16)
mkdir -p -- "$out"
{ echo "case,spec_sha256"; for ((c = 0; c < 10; c++)); do if (( c % count == index )); then echo "$c,$hash"; fi; done; } > "$out/results.csv"
EOF
  chmod 755 "$program"
  # `sweep emit` checks the sweep, so it must be one that could run.
  cat > "$study/sweep.yaml" <<'EOF'
sweep:
  name: selftest
  vehicles: [case_d_city_hatchback_52kwh]
  testcases: [midc]
  parameters:
    vehicle.mass_kg: [1400, 1600, 1800]
EOF
fi

step "local single-machine run ($mode)"
"$program" sweep "$study/sweep.yaml" --output "$study/local" >&2
tables=()
for t in results.csv results.parquet; do [ -f "$study/local/$t" ] && tables+=("$t"); done
[ ${#tables[@]} -gt 0 ] || fail "the local run wrote no results.csv or results.parquet"

step "through Slurm: emit, submit, wait"
sweep_started=$(now)
"$VEHRON" sweep emit slurm "$study/sweep.yaml" --shards 3 --cpus-per-task 1 --time 10 \
  --vehron "$program" --results "$results" --output "$tmp/driver.sh"
submitted=$(bash "$tmp/driver.sh")
echo "$submitted" >&2
read -r array_job merge_job < <(sed -n 's/^shards: job array \([0-9]*\) .*merge: job \([0-9]*\),.*/\1 \2/p' <<<"$submitted") || true
[ -n "${array_job:-}" ] && [ -n "${merge_job:-}" ] || fail "cannot read the job ids from the driver's output"
deadline=$(( $(date +%s) + ${SLURM_TEST_TIMEOUT:-600} ))
while [ -n "$(squeue -h -j "$array_job,$merge_job" -o %i 2>/dev/null)" ]; do
  [ "$(date +%s)" -lt "$deadline" ] || { squeue -j "$array_job,$merge_job" >&2; fail "the jobs did not finish within ${SLURM_TEST_TIMEOUT:-600} s"; }
  sleep 0.5
done
sweep_s=$(since "$sweep_started")
states=$(scontrol -o show job "$array_job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' \n' ' ')
merge_state=$(scontrol -o show job "$merge_job" | grep -o 'JobState=[A-Z_]*')
echo "array:$states; merge: $merge_state" >&2
[ "$(scontrol -o show job "$array_job" | grep -c 'JobState=COMPLETED')" = 3 ] || fail "not every shard completed:$states"
[ "$merge_state" = JobState=COMPLETED ] || fail "the merge did not complete: $merge_state"
for i in 0 1 2; do [ -f "$results/logs/shard-$i.out" ] || fail "no log of shard $i in $results/logs"; done

step "merged tables against the local run"
for t in "${tables[@]}"; do
  cmp -- "$study/local/$t" "$results/merged/$t" || fail "$t through Slurm differs from the local run"
  echo "identical: $t ($(wc -c < "$study/local/$t") bytes)" >&2
done
ok=1
echo "slurm-test ($mode): passed; bring-up ${bring_up_s} s, emit + submit + 3 shards + merge ${sweep_s} s, total $(since "$started") s" >&2
