#!/usr/bin/env bash
# The README's Slurm job array on a real, private, single-node Slurm:
#   tools/slurm_test.sh [BUILD_DIR]     (default build/, where it finds apfsim)
#
# Installs nothing (tools/setup.sh adds slurm-wlm and munge). Writes a
# slurm.conf for this machine under a temporary directory, starts its own
# munged, slurmctld and slurmd on localhost (free ports, every state, spool,
# log and pid path in the temporary directory), submits tools/slurm_batch.sh
# (the script the README shows) as a 4-task array over a small two-world
# batch, waits for it with a bounded timeout, merges the shards with
# `apfsim merge` and checks that the merged report.md equals the unsharded
# batch's byte for byte. Every daemon it started is stopped by pid
# (slurmd, slurmctld, munged, in that order) whatever happens.
#
# Exit codes: 0 pass, 1 fail, 77 skipped (Slurm or munge not installed:
# ctest reports the test as skipped).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$repo/build}" 2> /dev/null && pwd)" || { echo "slurm_test.sh: no build directory ${1:-$repo/build}" >&2; exit 1; }
apfsim="$build/apfsim"
[ -x "$apfsim" ] || { echo "slurm_test.sh: $apfsim not found (build first)" >&2; exit 1; }
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  if ! command -v "$tool" > /dev/null; then
    echo "slurm_test.sh: SKIPPED: $tool not found (install slurm-wlm and munge: tools/setup.sh)"
    exit 77
  fi
done

tmp="$(mktemp -d /tmp/apfsim-slurm.XXXXXX)"
chmod 755 "$tmp"
pids=()  # started daemons, stopped in reverse order of start
stop_daemons() {
  local i pid
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid="${pids[i]}"
    kill "$pid" 2> /dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  pids=()
}
cleanup() {
  local rc=$?
  stop_daemons
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    echo "slurm_test.sh: failed; logs:" >&2
    tail -n 20 "$tmp"/log/*.log "$tmp"/out/*.out 2> /dev/null >&2 || true
  fi
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# A free TCP port on localhost (nothing answers on it).
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 40000))
    if ! (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null; then echo "$p"; return; fi
  done
  echo "slurm_test.sh: no free port found" >&2
  return 1
}

mkdir -p "$tmp"/{munge,log,state,spool,run,out}
chmod 755 "$tmp/munge"
host="$(hostname -s)"
ctld_port="$(free_port)"
slurmd_port="$(free_port)"
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port="$(free_port)"; done

# munge: a private key and socket.
mungekey --create --keyfile="$tmp/munge/munge.key" > /dev/null
chmod 600 "$tmp/munge/munge.key"
munged --force --foreground --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" \
  > "$tmp/log/munged.stdout.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$tmp/munge/munge.socket" ] && break; sleep 0.05; done
[ -S "$tmp/munge/munge.socket" ] || { echo "slurm_test.sh: munged did not start" >&2; exit 1; }

cat > "$tmp/slurm.conf" << EOF
ClusterName=apfsimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" > "$tmp/log/slurmctld.stdout.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$tmp/log/slurmd.stdout.log" 2>&1 &
pids+=($!)
idle=""
for _ in $(seq 300); do
  idle="$(sinfo -h -n "$host" -o %t 2> /dev/null || true)"
  [ "$idle" = "idle" ] && break
  sleep 0.1
done
[ "$idle" = "idle" ] || { echo "slurm_test.sh: the node did not become idle (state '$idle')" >&2; exit 1; }
echo "slurm_test.sh: private Slurm up ($(slurmctld -V), node $host idle, ports $ctld_port/$slurmd_port)"

# The batch: two worlds (random_forest seeds 1-2), two methods = 4 runs, in 4 array tasks.
export APFSIM="$apfsim"
export SCENARIOS="$repo/scenarios/random_forest.yaml"
export METHODS="modified,conventional"
export SEEDS="1-2"
export OUT="$tmp/batch"
job="$(sbatch --parsable --array=1-4 --cpus-per-task=1 --chdir="$repo" --output="$tmp/out/task-%a.out" \
  --export=ALL "$repo/tools/slurm_batch.sh")"
job="${job%%;*}"
echo "slurm_test.sh: submitted job array $job (4 tasks)"
start=$SECONDS
while [ -n "$(squeue -h -j "$job" 2> /dev/null)" ]; do
  if [ $((SECONDS - start)) -gt 600 ]; then
    echo "slurm_test.sh: job $job still queued or running after 600 s" >&2
    exit 1
  fi
  sleep 0.5
done
echo "slurm_test.sh: job array done in $((SECONDS - start)) s"
for k in 1 2 3 4; do
  [ -f "$OUT/shard-$k/report.md" ] || { echo "slurm_test.sh: task $k wrote no $OUT/shard-$k/report.md" >&2; exit 1; }
done
stop_daemons

"$apfsim" merge "$OUT"/shard-* --out "$tmp/merged" --quiet
"$apfsim" batch $SCENARIOS --methods "$METHODS" --seeds "$SEEDS" --jobs 2 --quiet --out "$tmp/unsharded"
if ! cmp -s "$tmp/merged/report.md" "$tmp/unsharded/report.md"; then
  echo "slurm_test.sh: the merged report.md differs from the unsharded batch's:" >&2
  diff "$tmp/merged/report.md" "$tmp/unsharded/report.md" >&2 || true
  exit 1
fi
runs="$(find "$OUT" -name summary.json | wc -l)"
echo "slurm_test.sh: PASS: $runs runs over 4 array tasks; the merged report.md equals the unsharded batch's byte for byte"
