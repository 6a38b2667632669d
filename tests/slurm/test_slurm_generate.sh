#!/bin/sh
# Integration test of scripts/slurm (issue 9): a real one-node Slurm cluster on this machine,
# without systemd, runs a 4-shard radar4d generate through scripts/slurm/submit_generate.sh; the
# merged Dataset4d must be byte-identical to one single-process radar4d generate.
#
#   sh tests/slurm/test_slurm_generate.sh BUILD_DIR SOURCE_DIR
#
# munged, slurmctld and slurmd run as this user (root in CI) with every file in a temporary
# folder and on free ports, so a system Slurm is neither needed nor touched; the daemons this
# script started are stopped by process id on every exit. Missing Slurm or munge binaries are a
# failure, not a skip: scripts/setup.sh installs them (slurm-wlm, munge).
# shellcheck disable=SC2317  # stop_pid, show_logs and cleanup run from the EXIT trap
set -u

if [ $# -ne 2 ]; then
  echo "usage: test_slurm_generate.sh BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build=$(cd "$1" && pwd) || exit 2
source_dir=$(cd "$2" && pwd) || exit 2
radar4d=$build/radar4d
PATH=$PATH:/usr/sbin:/sbin
export PATH
# Hermetic: no sbatch defaults or script settings from the caller (or from a Slurm job CI runs in).
for var in $(env | sed -n 's/^\(SBATCH_[A-Za-z0-9_]*\)=.*/\1/p; s/^\(SLURM_[A-Za-z0-9_]*\)=.*/\1/p; s/^\(RADAR4D_[A-Za-z0-9_]*\)=.*/\1/p'); do
  [ "$var" = RADAR4D_KEEP_SLURM_TMP ] || unset "$var"
done

say() { echo "slurm_generate: $*"; }
fail() {
  say "FAIL: $*"
  exit 1
}

[ -x "$radar4d" ] || fail "$radar4d is not built"
for tool in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$tool" >/dev/null 2>&1 || fail "$tool not found: install slurm-wlm and munge (scripts/setup.sh)"
done
command -v bash >/dev/null 2>&1 || fail "bash not found (scripts/slurm needs it)"

start=$(date +%s)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/radar4d-slurm.XXXXXX") || fail "mktemp"
chmod 711 "$tmp"  # munged wants its socket folder searchable by all
munged_pid=""
slurmctld_pid=""
slurmd_pid=""
jobs=""

stop_pid() {  # stop_pid NAME PID: SIGTERM, then SIGKILL after 10 s
  [ -n "$2" ] || return 0
  kill -0 "$2" 2>/dev/null || return 0
  kill -TERM "$2" 2>/dev/null
  i=0
  while kill -0 "$2" 2>/dev/null && [ "$i" -lt 100 ]; do
    sleep 0.1
    i=$((i + 1))
  done
  if kill -0 "$2" 2>/dev/null; then
    say "$1 (pid $2) ignored SIGTERM; SIGKILL"
    kill -KILL "$2" 2>/dev/null
  fi
  wait "$2" 2>/dev/null
  say "stopped $1 (pid $2)"
}

show_logs() {
  for log in "$tmp"/munged.out "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/logs/*; do
    [ -f "$log" ] || continue
    echo "----- $log (last 30 lines)"
    tail -n 30 "$log"
  done
}

cleanup() {
  status=$?
  trap - EXIT INT TERM
  if [ "$status" -ne 0 ]; then show_logs; fi
  if [ -n "$jobs" ] && [ -n "$slurmctld_pid" ] && kill -0 "$slurmctld_pid" 2>/dev/null; then
    # shellcheck disable=SC2086
    scancel $jobs 2>/dev/null
    i=0
    while [ -n "$(squeue -h -j "$(echo "$jobs" | tr ' ' ,)" -o %i 2>/dev/null)" ] && [ "$i" -lt 50 ]; do
      sleep 0.2
      i=$((i + 1))
    done
  fi
  stop_pid slurmd "$slurmd_pid"
  stop_pid slurmctld "$slurmctld_pid"
  stop_pid munged "$munged_pid"
  if [ -n "${RADAR4D_KEEP_SLURM_TMP:-}" ]; then
    say "kept $tmp"
  else
    rm -rf "$tmp"
  fi
  say "$( [ "$status" -eq 0 ] && echo PASS || echo FAIL ) in $(($(date +%s) - start)) s"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# --- munge: a fresh key, a private socket ------------------------------------------------------
if command -v mungekey >/dev/null 2>&1; then
  mungekey --create --keyfile="$tmp/munge.key" >/dev/null 2>&1 || fail "mungekey --create"
else
  dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null || fail "dd of the munge key"
fi
chmod 400 "$tmp/munge.key"
socket=$tmp/munge.socket
# --force: go on where munged would stop at a permission check of TMPDIR's ancestors (munged
# 0.5.15 runs as root without it, in a 0711 folder, but a TMPDIR on an odd mount may not pass).
munged --foreground --force --socket="$socket" --key-file="$tmp/munge.key" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" \
  >"$tmp/munged.out" 2>&1 &
munged_pid=$!
i=0
until munge -n -S "$socket" 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1; do
  kill -0 "$munged_pid" 2>/dev/null || { cat "$tmp/munged.out"; fail "munged exited"; }
  [ "$i" -lt 100 ] || fail "munged answers no credential after 10 s"
  sleep 0.1
  i=$((i + 1))
done
say "munged up (pid $munged_pid, socket $socket)"

# --- slurm.conf: one node, this machine ---------------------------------------------------------
ports=$(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1", 0)) for x in s]
print(*[x.getsockname()[1] for x in s])' 2>/dev/null) || ports="$((20000 + $$ % 20000)) $((40001 + $$ % 20000))"
# shellcheck disable=SC2086  # two port numbers
set -- $ports
ctld_port=$1
slurmd_port=$2
node=localhost
# The node's hardware as slurmd sees it (a node configured with more than it has is drained).
hardware=$(slurmd -C 2>/dev/null | head -n 1 | sed -e 's/^NodeName=[^ ]* *//' -e 's/ *RealMemory=[^ ]*//')
case $hardware in
  *CPUs=*) ;;
  *) hardware="CPUs=$(nproc)" ;;
esac
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/logs"
export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=radar4dtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 $hardware State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
say "slurm.conf: node $node ($hardware), ports $ctld_port/$slurmd_port, in $tmp"

slurmctld -D -i >"$tmp/slurmctld.out" 2>&1 &
slurmctld_pid=$!
slurmd -D -N "$node" >"$tmp/slurmd.out" 2>&1 &
slurmd_pid=$!
say "started slurmctld (pid $slurmctld_pid) and slurmd (pid $slurmd_pid)"

i=0
state=""
while :; do
  kill -0 "$slurmctld_pid" 2>/dev/null || { cat "$tmp/slurmctld.out"; fail "slurmctld exited"; }
  kill -0 "$slurmd_pid" 2>/dev/null || { cat "$tmp/slurmd.out"; fail "slurmd exited"; }
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  [ "$i" -lt 300 ] || fail "node $node not idle after 30 s (state: ${state:-none})"
  sleep 0.1
  i=$((i + 1))
done
say "node $node idle after $(($(date +%s) - start)) s"

# --- the sharded generate on Slurm ------------------------------------------------------------
scenes="$source_dir/scenes/yard_demo.yaml $source_dir/scenes/tent_dust_stand_clear.yaml"
set -- --frames 4 --threads 1
cd "$tmp" || fail "cd $tmp"
# submit SCRIPT ARGS...: runs scripts/slurm/SCRIPT, which prints the array job's id and the id of
# the job queued after it; sets first_job and second_job.
submit() {
  script=$1
  shift
  ids=$(RADAR4D="$radar4d" RADAR4D_SLURM_LOGS="$tmp/logs" bash "$source_dir/scripts/slurm/$script" "$@") ||
    fail "$script failed"
  # shellcheck disable=SC2086  # two job ids
  set -- $ids
  [ $# -eq 2 ] || fail "$script printed '$ids', not two job ids"
  first_job=$1
  second_job=$2
}
# shellcheck disable=SC2086
submit submit_generate.sh 4 "$tmp/slurm" $scenes -- "$@"
array_job=$first_job
merge_job=$second_job
jobs="$array_job $merge_job"
say "submitted array job $array_job (4 shards) and merge job $merge_job"

wait_for_jobs() {  # wait_for_jobs ID,ID: until squeue no longer lists them
  i=0
  while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
    kill -0 "$slurmctld_pid" 2>/dev/null || fail "slurmctld exited while the jobs ran"
    [ "$i" -lt 1800 ] || { squeue; fail "jobs not done after 180 s"; }
    sleep 0.1
    i=$((i + 1))
  done
  say "jobs done after $(($(date +%s) - start)) s"
}
wait_for_jobs "$array_job,$merge_job"

job_states() {  # job_states ID: "JobId State ExitCode" per job (array task)
  scontrol -o show job "$1" 2>/dev/null |
    sed -n 's/.*JobId=\([0-9]*\).*ArrayTaskId=\([0-9]*\).*JobState=\([A-Z_]*\).*ExitCode=\([0-9:]*\).*/\1_\2 \3 \4/p;
            /ArrayTaskId/!s/.*JobId=\([0-9]*\).*JobState=\([A-Z_]*\).*ExitCode=\([0-9:]*\).*/\1 \2 \3/p'
}
# expect_completed ARRAY_JOB TASKS LAST_JOB WHAT: every task of the array and the job after it
# COMPLETED with exit code 0.
expect_completed() {
  tasks=$(job_states "$1")
  echo "$tasks" | sed "s/^/  $4 task /"
  last=$(job_states "$3")
  echo "  job after it ${last:-(not known to slurmctld)}"
  [ "$(echo "$tasks" | grep -c ' COMPLETED 0:0$')" -eq "$2" ] ||
    fail "not every one of the $2 $4 tasks completed with exit code 0"
  case $last in
    *" COMPLETED 0:0") ;;
    *) fail "job $3 (after the $4 tasks) did not complete with exit code 0" ;;
  esac
}
expect_completed "$array_job" 4 "$merge_job" generate
for k in 1 2 3 4; do
  grep -q "task $k/4 " "$tmp/logs/generate-${array_job}_$k.out" 2>/dev/null || fail "no log of shard $k/4"
done
grep -q "radar4d-merge: job $merge_job" "$tmp/logs/merge-$merge_job.out" 2>/dev/null || fail "no log of the merge"

# --- the same dataset in one process ------------------------------------------------------------
# shellcheck disable=SC2086
"$radar4d" generate $scenes --frames 4 --threads 1 --out "$tmp/single" >"$tmp/single.log" 2>&1 ||
  { cat "$tmp/single.log"; fail "single-process radar4d generate failed"; }
[ -d "$tmp/slurm/Dataset4d" ] || fail "no $tmp/slurm/Dataset4d"
diff -r "$tmp/slurm/Dataset4d" "$tmp/single/Dataset4d" >"$tmp/diff.txt" 2>&1 ||
  { head -n 20 "$tmp/diff.txt"; fail "the Slurm dataset differs from the single-process one"; }
files=$(find "$tmp/slurm/Dataset4d" -type f | wc -l)
say "the merged Dataset4d of 4 Slurm shards equals the single-process one ($files files, diff -r)"

# --- a stress sweep on Slurm: one point per task, then the report ------------------------------
sweep="$tmp/two_points.yaml"
printf 'version: 1\nbase: %s\nframes: 6\nvary:\n  - key: people[0].position_m[0]\n    values: [6, 12]\n    label: distance_m\n' \
  "$source_dir/scenes/tent_dust_stand_clear.yaml" >"$sweep"
checkpoint="$source_dir/assets/models/default/model.ckpt"
submit submit_stress.sh 2 "$sweep" "$checkpoint" "$tmp/stress" -- --threads 1
stress_job=$first_job
report_job=$second_job
jobs="$jobs $stress_job $report_job"
say "submitted stress array job $stress_job (2 points) and report job $report_job"
wait_for_jobs "$stress_job,$report_job"
expect_completed "$stress_job" 2 "$report_job" stress
"$radar4d" stress "$sweep" --checkpoint "$checkpoint" --threads 1 --out "$tmp/stress-single" >"$tmp/stress-single.log" 2>&1 ||
  { cat "$tmp/stress-single.log"; fail "single-process radar4d stress failed"; }
python3 -c '
import json, sys
a, b = (json.load(open(f))["points"] for f in sys.argv[1:3])
assert len(a) == len(b) == 2, (len(a), len(b))
for p, q in zip(a, b):
    assert p["values"] == q["values"] and p["person"] == q["person"] and p["frames"] == q["frames"], (p, q)
' "$tmp/stress/report.json" "$tmp/stress-single/report.json" ||
  fail "the Slurm stress report differs from the single-process one"
say "the Slurm stress report (2 point tasks, then --report) equals the single-process one"
exit 0
