#!/usr/bin/env bash
# Real Slurm (issue 15 item 1): munged and a single-node slurmctld + slurmd on
# localhost (slurm.conf in a temporary folder: CPUs=2, select/cons_tres,
# proctrack/linuxproc, no cgroups), bench/sweep.sbatch submitted as job arrays of
# every shape (plain 0-3, stepped 0-6:2, offset 3-6, throttled 0-5%2), each merged
# and compared byte for byte with the single-process sweep; then an array with a
# task cancelled (its runs missing in the merge, exit 1) and the same array
# resubmitted (resume: the merge complete and equal); a list array planned with
# sweep --plan (shard map) into the SQLite store.
# Exit 77 (CTest SKIP_RETURN_CODE) with the reason where Slurm cannot start: not
# root, slurm-wlm or munge not installed (apt-get install slurm-wlm munge), or the
# daemons do not come up.
# Usage: slurm_e2e.sh TRACTIONLAB SOURCE_DIR WORK_DIR
set -u
TL=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
W=$3
SKIP=77
skip() {
  echo "SKIP: $*"
  exit $SKIP
}
[ "$(id -u)" -eq 0 ] || skip "Slurm's daemons run as root here; run as root (CI does)"
for p in munged slurmctld slurmd sbatch squeue scontrol scancel; do
  command -v "$p" >/dev/null 2>&1 || skip "$p not installed (apt-get install slurm-wlm munge)"
done
rm -rf "$W"
mkdir -p "$W"/{etc,state,spool,log,munge,job}
W=$(cd "$W" && pwd)
chmod 700 "$W/munge"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pids=()
cleanup() {
  for f in "$W/slurmd.pid" "$W/slurmctld.pid" "$W/munge/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 0.5
}
trap cleanup EXIT

# munge, with its own key and socket.
dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$W/munge/munge.key"
SOCK="$W/munge/munge.socket"
munged --force --key-file="$W/munge/munge.key" --socket="$SOCK" --pid-file="$W/munge/munged.pid" \
  --log-file="$W/log/munged.log" --seed-file="$W/munge/munged.seed" >"$W/log/munged.out" 2>&1 ||
  skip "munged does not start: $(tail -3 "$W/log/munged.out" "$W/log/munged.log" 2>/dev/null | tr '\n' ' ')"

port=$((20000 + RANDOM % 20000))
cpus=$(nproc)
[ "$cpus" -gt 2 ] && cpus=2
export SLURM_CONF="$W/etc/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=tl-e2e
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
MaxArraySize=1001
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=e2e Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -c -i >"$W/log/slurmctld.out" 2>&1 || skip "slurmctld does not start: $(tail -5 "$W/log/slurmctld.log" 2>/dev/null | tr '\n' ' ')"
slurmd -N localhost >"$W/log/slurmd.out" 2>&1 || skip "slurmd does not start: $(tail -5 "$W/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
up=0
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1)
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.5
done
[ $up = 1 ] || skip "the Slurm node does not come up (state '$state'): $(tail -5 "$W/log/slurmd.log" "$W/log/slurmctld.log" 2>/dev/null | tr '\n' ' ')"
echo "slurm: slurmctld and slurmd up on localhost:$port ($cpus CPUs)"

PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
AXES=(--grid road.mu=0.3,0.6,0.9 --grid controller.model_error=0,0.5,1 --compare --set sim.duration=1 --set "expect={}")
cd "$W/job" || exit 1
"$TL" sweep "$PAPER" --out "$W/single" "${AXES[@]}" --no-plots --quiet -j2 || fail "single: exit $?"

submit() {  # submit OUT ARRAY [sbatch options...]: the job id
  local out=$1 array=$2
  shift 2
  TL="$TL" sbatch --parsable --array="$array" --cpus-per-task=1 --output="$W/log/%A_%a.log" "$@" \
    "$SRC/bench/sweep.sbatch" "$PAPER" --out "$out" "${AXES[@]}" | cut -d';' -f1
}
wait_job() {  # wait_job ID: until no task of it is queued (90 s at most)
  for _ in $(seq 180); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  fail "job $1 still queued after 90 s: $(squeue -j "$1" 2>&1 | tr '\n' ' ')"
  scancel "$1"
  return 1
}
check_merge() {  # check_merge NAME OUT
  if "$TL" merge "$2" --no-plots --quiet >"$W/log/merge-$1.log" 2>&1; then
    cmp -s "$W/single/sweep.csv" "$2/sweep.csv" || fail "$1: the merged sweep.csv differs from the single-process one"
  else
    fail "$1: merge exit $? ($(head -c 400 "$W/log/merge-$1.log"); task logs: $(cat "$W"/log/*_*.log 2>/dev/null | head -c 600))"
  fi
}

for shape in "plain 0-3" "stepped 0-6:2" "offset 3-6" "throttled 0-5%2"; do
  set -- $shape
  id=$(submit "$W/$1" "$2") || { fail "$1: sbatch failed"; continue; }
  wait_job "$id" && check_merge "$1" "$W/$1"
  echo "slurm: --array=$2 done"
done

# A list: refused by every task with the fix where Slurm reports it as no range
# (MIN 1, MAX 5, STEP 1, COUNT 3), else (STEP 2) it is the range 1-5:2 and works.
id=$(submit "$W/list" "1,3,5")
wait_job "$id"
if grep -q "not a range" "$W"/log/"${id}"_*.log 2>/dev/null; then
  for t in 1 3 5; do
    grep -q "the array's task ids are not a range MIN-MAX:STEP of COUNT tasks .*--shard I/3" "$W/log/${id}_$t.log" ||
      fail "list: task $t was not refused with the fix: $(cat "$W/log/${id}_$t.log")"
  done
  [ ! -d "$W/list/runs" ] || [ -z "$(ls "$W/list/runs")" ] || fail "list: a refused task ran runs"
  echo "slurm: --array=1,3,5 refused with the fix"
else
  check_merge list "$W/list"
  echo "slurm: --array=1,3,5 is reported as the range 1-5:2 and works"
fi

# A list planned first (sweep --plan writes the shard map), then submitted as that
# list with the SQLite store: every task takes its slice from the map.
"$TL" sweep "$PAPER" --out "$W/listplan" "${AXES[@]}" --store sqlite --plan 1,3,5 --quiet || fail "list plan: exit $?"
id=$(TL="$TL" sbatch --parsable --array=1,3,5 --cpus-per-task=1 --output="$W/log/%A_%a.log" \
  "$SRC/bench/sweep.sbatch" "$PAPER" --out "$W/listplan" "${AXES[@]}" --store sqlite | cut -d';' -f1) || fail "list plan: sbatch failed"
wait_job "$id" && check_merge listplan "$W/listplan"
[ "$(ls "$W"/listplan/store/*.sqlite 2>/dev/null | wc -l)" -eq 3 ] || fail "list plan: expected 3 shard databases"
echo "slurm: --array=1,3,5 planned (shard map), sqlite store: done"

# Resume: an array with one task cancelled before it starts; the merge misses its
# runs (exit 1); the same array resubmitted completes them.
id=$(submit "$W/resume" "0-3" --hold)
scancel "${id}_2"
scontrol release "$id"
wait_job "$id"
"$TL" merge "$W/resume" --no-plots --quiet >/dev/null 2>&1
[ $? -eq 1 ] || fail "resume: the merge with a cancelled task did not exit 1"
n_before=$(ls "$W"/resume/runs/*/summary.json 2>/dev/null | wc -l)
id=$(submit "$W/resume" "0-3")
wait_job "$id" && check_merge resume "$W/resume"
grep -h "already complete" "$W"/log/"${id}"_*.log >/dev/null 2>&1 || true
echo "slurm: resume: $n_before of 18 runs before the resubmission"

if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "slurm end to end: ok"
