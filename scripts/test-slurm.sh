#!/usr/bin/env bash
# The Slurm path on a real single-node Slurm (Debian's slurm-wlm and munge):
#   1. installs slurm-wlm and munge if missing (apt-get; needs root or sudo),
#   2. starts munged, slurmctld and slurmd on this machine, loopback only,
#      every file (key, sockets, state, logs) in one temporary folder, the
#      controller ports chosen free,
#   3. submits a small campaign as a 4-task job array of
#      scripts/slurm-campaign.sh, requeues one task (scontrol requeue) once
#      it has committed rows, so that it restarts with --resume,
#   4. runs `imcpitch merge` as a job that depends on the array (afterok),
#   5. compares the merged runs.csv with the unsharded campaign, byte for
#      byte, and checks that the requeued task resumed rather than restarted.
# Everything it started is stopped (by pid) and its folder removed on exit;
# each wait is bounded (the whole test takes about a minute).
#
#   scripts/test-slurm.sh                # uses target/release/imcpitch (built if missing)
#   IMCPITCH_BIN=/path/imcpitch scripts/test-slurm.sh
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

say() { echo "== test-slurm: $*"; }
fail() { echo "test-slurm: FAILED: $*" >&2; exit 1; }

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || fail "needs root (or sudo) to install and run slurmd"
  sudo="sudo"
fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge"
  timeout 120 $sudo apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive timeout 240 apt-get install -y -qq slurm-wlm munge >/dev/null
fi

bin="${IMCPITCH_BIN:-$repo/target/release/imcpitch}"
if [ ! -x "$bin" ]; then
  say "building $bin"
  timeout 1800 cargo build --release --quiet
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

work=$(mktemp -d "${TMPDIR:-/tmp}/imcpitch-slurm.XXXXXX")
chmod 755 "$work"
export SLURM_CONF="$work/slurm.conf"
cleanup() {
  set +e
  if [ -f "$work/slurmctld.pid" ]; then
    timeout 10 scancel --quiet --user="$(id -un)" 2>/dev/null
  fi
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    if [ -f "$work/$f" ]; then
      pid=$(cat "$work/$f")
      $sudo kill "$pid" 2>/dev/null
      for _ in $(seq 50); do $sudo kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      $sudo kill -9 "$pid" 2>/dev/null
    fi
  done
  if [ "${KEEP_SLURM_TEST:-}" = 1 ]; then echo "kept $work"; else $sudo rm -rf "$work"; fi
}
trap cleanup EXIT

# A free TCP port on the loopback (the kernel picks it; without python3, a
# random high port).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])' 2>/dev/null \
    || shuf -i 20000-60000 -n 1
}

say "starting munged"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/jobs"
chmod 700 "$work/munge"
$sudo mungekey --create --keyfile="$work/munge/munge.key"
$sudo chmod 600 "$work/munge/munge.key"
$sudo munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/seed"
$sudo chmod 755 "$work/munge"

host=$(hostname -s)
cpus=$(nproc)
cat >"$SLURM_CONF" <<EOF
ClusterName=imcpitchci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
KillWait=5
NodeName=ci0 NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=ci0 Default=YES MaxTime=INFINITE State=UP
EOF

say "starting slurmctld and slurmd ($cpus CPUs)"
$sudo env SLURM_CONF="$SLURM_CONF" slurmctld -i
$sudo env SLURM_CONF="$SLURM_CONF" slurmd -N ci0
for i in $(seq 60); do
  if sinfo -h -N -o "%t" 2>/dev/null | grep -q '^idle'; then break; fi
  [ "$i" -lt 60 ] || { tail -20 "$work/slurmctld.log" "$work/slurmd.log"; fail "the node never became idle"; }
  sleep 1
done

# A small campaign: 48 runs of the real autopilot on the linear plant with
# the nonlinear margins measured (a few seconds per shard in release).
spec="$work/jobs/slurm-ci.toml"
cat >"$spec" <<'EOF'
name = "slurm-ci"
seed = 13
sampling = "grid"
schemes = ["imc-i", "imc-s"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
delay_s = { min = 0.04, max = 0.1, points = 12 }
noise_q_rad_s = { values = [0.0, 0.002] }
[margins]
enabled = true
probe_duration_s = 5.0
gain_iterations = 4
delay_iterations = 4
frequency_points = 3
EOF

say "unsharded reference"
timeout 600 "$bin" campaign "$spec" --out "$work/unsharded" --no-progress --threads "$cpus" >/dev/null

say "submitting the 4-task array"
cd "$work/jobs"
export IMCPITCH_BIN="$bin"
array=$(sbatch --parsable --array=0-3 --time=00:10:00 --export=ALL "$repo/scripts/slurm-campaign.sh" "$spec")
array=${array%%;*}
say "array job $array"

# Requeue task 1 once it is running and has committed at least one row.
partial="$work/jobs/results/campaign-slurm-ci/shard-1-of-4/runs.partial.csv"
requeued=""
for i in $(seq 600); do
  state=$(squeue -h -j "${array}_1" -o "%T" 2>/dev/null || true)
  rows=0
  [ -f "$partial" ] && rows=$(wc -l <"$partial")
  if [ "$state" = RUNNING ] && [ "$rows" -ge 2 ]; then
    scontrol requeue "${array}_1"
    requeued=yes
    say "requeued task 1 with $((rows - 1)) rows committed"
    break
  fi
  if [ -z "$state" ] || [ "$i" -eq 600 ]; then
    squeue -j "$array" -o "%i %T %r" 2>/dev/null
    cat slurm-*.out 2>/dev/null
    fail "task 1 was never caught running (state ${state:-gone}, $rows lines)"
  fi
  sleep 0.1
done
[ -n "$requeued" ] || fail "task 1 was not requeued"
# Slurm holds a requeued job for two minutes (BeginTime): release it now.
for i in $(seq 50); do
  if squeue -h -j "${array}_1" -o "%T %r" 2>/dev/null | grep -q "PENDING"; then
    scontrol update jobid="${array}_1" StartTime=now
    break
  fi
  sleep 0.2
done

say "merge as a dependent job"
shards=$(for k in 0 1 2 3; do printf '%s ' "$work/jobs/results/campaign-slurm-ci/shard-$k-of-4"; done)
merge=$(sbatch --parsable --time=00:05:00 --dependency="afterok:$array" --output="$work/jobs/merge.out" \
  --wrap "exec '$bin' merge $shards --out '$work/jobs/results/campaign-slurm-ci'")
merge=${merge%%;*}

for i in $(seq 300); do
  left=$(squeue -h -j "$array,$merge" 2>/dev/null | wc -l)
  [ "$left" -eq 0 ] && break
  [ "$i" -lt 300 ] || { squeue; cat slurm-*.out; fail "jobs still queued after 300 s"; }
  sleep 1
done

merged="$work/jobs/results/campaign-slurm-ci/runs.csv"
[ -s "$merged" ] || { cat slurm-*.out merge.out 2>/dev/null; fail "the merge job wrote no runs.csv"; }
cmp "$merged" "$work/unsharded/runs.csv" || fail "the merged runs.csv differs from the unsharded one"
grep -q "resumed)" "slurm-${array}_1.out" || { cat "slurm-${array}_1.out"; fail "task 1 did not resume"; }
restarts=$(scontrol show job "${array}_1" 2>/dev/null | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p' || true)
say "task 1: $(grep -o '[0-9]* resumed' "slurm-${array}_1.out" | head -1) after ${restarts:-1} requeue"
say "OK: the merged Slurm array equals the unsharded campaign ($(($(wc -l <"$merged") - 1)) runs)"
