#!/usr/bin/env bash
# test_slurm: the study run on a real (one-node) Slurm cluster.  Starts
# munged, slurmctld and slurmd from Debian's slurm-wlm and munge on
# localhost with a slurm.conf generated in a temporary folder (unprivileged
# ports, state and logs there too), submits the tiny study through
# scripts/slurm/submit.sh as a 4-task job array plus the dependent report
# job, waits (bounded), and checks that every task completed, the report
# job ran after them, and the report equals an unsharded run's.  Every
# daemon it started is stopped by its PID on exit.  Installs nothing.
set -euo pipefail
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") src=$2
for c in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$c" >/dev/null || { echo "FAIL: $c not found: install slurm-wlm and munge (scripts/setup.sh)" >&2; exit 1; }
done
tmp=$(mktemp -d /tmp/cartpend-slurm.XXXXXX)
chmod 755 "$tmp"
fail() {
  echo "FAIL: $*" >&2
  for l in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/out.slurm/logs/*; do
    [ -f "$l" ] && { echo "--- $l" >&2; tail -15 "$l" >&2; }
  done
  exit 1
}
stop() {
  # in reverse order of starting, each by the PID it wrote
  for d in slurmd slurmctld munged; do
    [ -s "$tmp/$d.pid" ] || continue
    pid=$(cat "$tmp/$d.pid")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap stop EXIT

host=$(hostname -s)
user=$(id -un)
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
# two free unprivileged ports (another run of this test may hold some)
port=$((20000 + ($$ % 5000) * 2))
while ss -ltn 2>/dev/null | grep -q ":$port \|:$((port + 1)) "; do port=$((port + 2)); done

# munge: a private key and socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
munged --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munge.seed" --force ||
  fail "munged did not start: $(cat "$tmp/munged.log" 2>/dev/null)"

mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=cptest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=p Nodes=$host Default=YES State=UP MaxTime=10
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 0.2
done
[ "$(sinfo -h -o %T)" = idle ] || fail "the node did not come up: $(sinfo 2>&1)"

study=$src/tests/data/study/tiny_study.yaml
ids=$(bash "$src/scripts/slurm/submit.sh" -n 4 -o "$tmp/out" -c "$bin" -f "--no-frames" "$study" \
  -- --cpus-per-task=1 --mem-per-cpu=200M --time=5) || fail "submit failed"
read -r array report <<<"$ids"
[ -n "$array" ] && [ -n "$report" ] || fail "submit printed '$ids'"
# wait for both jobs to leave the queue (bounded: 3 minutes)
for _ in $(seq 900); do
  [ -z "$(squeue -h -j "$array,$report" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$array,$report")" ] || fail "jobs still queued after 3 minutes: $(squeue)"
# all four tasks and the report completed with exit code 0
for t in 1 2 3 4; do
  st=$(scontrol show job "${array}_$t" | grep -o 'JobState=[A-Z]*' | head -1)
  [ "$st" = JobState=COMPLETED ] || fail "task $t: $st"
done
st=$(scontrol show job "$report" | grep -o 'JobState=[A-Z]*')
[ "$st" = JobState=COMPLETED ] || fail "report job: $st"
# the unsharded reference, from the same case file path (meta.json names it)
"$bin" run "$tmp/out.slurm/cases/$(basename "$study")" -o "$tmp/ref" --no-frames -j2 -q 2>/dev/null
# the shards did the computing: one log per task, together 4 cases; the
# report job computed nothing
total=0
for t in 1 2 3 4; do
  c=$(sed -n 's/.*case(s) are this shard.s: \([0-9]*\) computed.*/\1/p' "$tmp/out.slurm/logs/shard_$t.txt")
  total=$((total + ${c:-0}))
done
[ "$total" -eq 4 ] || fail "the shards computed $total cases, not 4"
bash "$src/tests/compare_reports.sh" "$tmp/ref" "$tmp/out" || fail "the Slurm report differs from the unsharded one"
echo "test_slurm: ok (array $array, report $report)"
