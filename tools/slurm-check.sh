#!/usr/bin/env bash
# make slurm-check: brings up a real single-node Slurm cluster on this
# machine (root only) in a scratch directory, runs tools/slurm-sweep.sh on
# it and checks the results against a local run:
#   1. a sweep as an array of 4 shards plus the merge job: merged == one local
#      mcplan-experiment run of the same sweep (all but the wall-clock columns);
#   2. the same sweep with one shard cancelled (scancel) after it wrote rows:
#      the merge is cancelled with it, the resubmission runs only that shard,
#      keeps its rows and completes the sweep with no row lost or duplicated;
#   3. the figures pipeline (tools/slurm-figures.sh, as `make figures SLURM=1`)
#      at toy size: the same results as tools/figures.sh / figure5.sh locally,
#      and the pictures drawn by the merge jobs.
# Every daemon it started (munged, slurmctld, slurmd) is stopped by its pid
# when it ends, also on failure or Ctrl-C, and so is any process left in the
# scratch directory (a job step). It fails, saying why, where Slurm cannot
# run: not root, packages missing, no free ports.
#   BUILD=build (the programs under test); MCPLAN_SLURM_PORT=16817 (first
#   port tried); MCPLAN_SLURM_TRIALS=8 (trials a point of sweeps 1 and 2);
#   MCPLAN_SLURM_KEEP=1 keeps the scratch directory.
set -euo pipefail
me=slurm-check
say() { echo "$me: $*"; }
fail() { echo "$me: FAIL: $*" >&2; exit 1; }
cannot() { echo "$me: FAIL: cannot run a Slurm cluster here: $*" >&2; exit 1; }

root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
case $build in /*) ;; *) build=$root/$build ;; esac
exe=$build/mcplan-experiment
# A check run inside a real Slurm job must not talk to that cluster.
for v in $(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN)_' || true); do unset "$v"; done

[ "$(id -u)" = 0 ] || cannot "it needs root (slurmd runs as root to start jobs); run as root"
for c in munged mungekey munge unmunge slurmctld slurmd sbatch squeue sinfo scancel scontrol ss flock; do
  command -v "$c" >/dev/null || cannot "$c not found: install slurm-wlm and munge (bash tools/install-deps.sh)"
done
[ -x "$exe" ] || fail "$exe not built (make)"
command -v gnuplot >/dev/null || cannot "gnuplot not found (bash tools/install-deps.sh)"

host=$(hostname -s)
ncpu=$(nproc)
# Two free TCP ports (slurmctld, slurmd); a few pairs are tried so that two
# checks (two checkouts) can run at once. A lock keeps two checks from
# choosing the same pair: held from the choice until the daemons listen.
port_used() { ss -Htln "sport = :$1" | grep -q .; }
exec 9>"${TMPDIR:-/tmp}/mcplan-slurm-check.lock"
flock -w 120 9 || cannot "another slurm-check has held ${TMPDIR:-/tmp}/mcplan-slurm-check.lock for 2 minutes"
base=${MCPLAN_SLURM_PORT:-16817}
port=""
for ((p = base; p < base + 100; p += 10)); do
  if ! port_used "$p" && ! port_used $((p + 1)); then port=$p; break; fi
done
[ -n "$port" ] || cannot "TCP ports $base-$((base + 100)) are taken (set MCPLAN_SLURM_PORT to a free pair)"

S=$(mktemp -d "${TMPDIR:-/tmp}/mcplan-slurm.XXXXXX")
# munged insists on execute permission for all along the socket's path.
chmod 755 "$S"
mkdir -p "$S/run" "$S/munge" "$S/state" "$S/spool" "$S/log" "$S/tmp"
chmod 700 "$S/munge"
daemons=() # "name pid"
t_start=$(date +%s)

# Processes whose working directory or an open file is in the scratch
# directory: job steps and jobs of this cluster, never anybody else's.
leftovers() {
  local d p
  for d in /proc/[0-9]*; do
    p=${d#/proc/}
    [ "$p" = $$ ] || [ "$p" = "$BASHPID" ] && continue
    if [[ $(readlink "$d/cwd" 2>/dev/null) == "$S"* ]] ||
       ls -l "$d/fd" 2>/dev/null | grep -qF -- "-> $S/"; then
      echo "$p"
    fi
  done
}
alive() { kill -0 "$1" 2>/dev/null; }
stop_pid() { # pid: TERM, then KILL after 10 s
  local i
  alive "$1" || return 0
  kill -TERM "$1" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do alive "$1" || return 0; sleep 0.1; done
  kill -KILL "$1" 2>/dev/null || true
  sleep 0.2
}
cleanup() {
  local rc=$? d p left i
  set +e
  trap - EXIT INT TERM
  if [ ${#daemons[@]} -gt 0 ]; then
    # Jobs first, while slurmctld can still cancel them.
    scancel --quiet --user=root 2>/dev/null
    for ((i = 0; i < 100; i++)); do
      squeue -h -o %i 2>/dev/null | grep -q . || break
      sleep 0.2
    done
    # Stop in reverse order of start: slurmd, slurmctld, munged.
    for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do
      d=${daemons[$i]}
      stop_pid "${d#* }"
    done
    for d in "${daemons[@]}"; do
      if alive "${d#* }"; then echo "$me: ${d% *} (pid ${d#* }) did not stop" >&2; rc=1; fi
    done
  fi
  left=$(leftovers)
  for p in $left; do
    echo "$me: stopping leftover pid $p: $(tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null)" >&2
    stop_pid "$p"
  done
  left=$(leftovers)
  if [ -n "$left" ]; then echo "$me: processes still in $S: $left" >&2; rc=1; fi
  if [ "$rc" != 0 ]; then
    for f in "$S"/log/*.log "$S"/log/munged.out; do
      [ -f "$f" ] && { echo "--- $f (last lines)" >&2; tail -n 15 "$f" >&2; }
    done
    echo "$me: scratch directory kept: $S" >&2
  elif [ "${MCPLAN_SLURM_KEEP:-0}" = 1 ]; then
    echo "$me: scratch directory kept: $S"
  else
    rm -rf "$S"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "$me: interrupted" >&2; exit 130' INT TERM

need_alive() {
  local d
  for d in "${daemons[@]}"; do
    alive "${d#* }" || fail "${d% *} (pid ${d#* }) died; its log is in $S/log"
  done
}
start() { # name logfile command... : in the background, in the scratch dir
  local name=$1 log=$2
  shift 2
  (cd "$S" && exec "$@" >"$log" 2>&1 </dev/null 9>&-) &
  daemons+=("$name $!")
}

# --- munge ----------------------------------------------------------------
mungekey --create --keyfile="$S/munge/munge.key" >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$S/munge/munge.key" bs=1 count=1024 status=none
chmod 600 "$S/munge/munge.key"
sock=$S/run/munge.sock
start munged "$S/log/munged.out" munged --foreground --socket="$sock" \
  --key-file="$S/munge/munge.key" --pid-file="$S/run/munged.pid" \
  --log-file="$S/log/munged.log" --seed-file="$S/munge/munged.seed"
for ((i = 0; i < 50; i++)); do
  munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 && break
  need_alive
  sleep 0.1
done
munge -n -S "$sock" | unmunge -S "$sock" >/dev/null || fail "munged does not answer on $sock"

# --- slurm ----------------------------------------------------------------
# This host with the CPUs slurmd finds (its memory left out: not scheduled).
node=$(slurmd -C | head -n 1 | sed -e 's/ RealMemory=[0-9]*//' -e "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/" \
       -e "s/ CPUs=[0-9]*/ CPUs=$ncpu/")
cat >"$S/slurm.conf" <<EOF
# A single-node cluster for tools/slurm-check.sh (scratch; removed after).
ClusterName=mcplan-check
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
TmpFS=$S/tmp
SlurmctldPidFile=$S/run/slurmctld.pid
SlurmdPidFile=$S/run/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1
KillWait=5
MinJobAge=600
$node State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$S/slurm.conf
start slurmctld "$S/log/slurmctld.out" slurmctld -D -f "$SLURM_CONF"
start slurmd "$S/log/slurmd.out" slurmd -D -f "$SLURM_CONF" -N "$host"
state=""
for ((i = 0; i < 300; i++)); do
  need_alive
  state=$(sinfo -h -N -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
[ "$state" = idle ] || fail "node $host is '${state:-not known}' after 30 s, not idle"
flock -u 9
exec 9>&-
say "cluster up in $S: $host, $ncpu CPUs, ports $port/$((port + 1)), daemons ${daemons[*]}"
sinfo

# --- helpers --------------------------------------------------------------
wait_queue() { # seconds: until no job is left in the queue
  local i
  for ((i = 0; i < $1 * 5; i++)); do
    need_alive
    squeue -h -o %i | grep -q . || return 0
    sleep 0.2
  done
  squeue >&2
  fail "jobs still in the queue after $1 s"
}
# A results file without its wall-clock columns (found by name).
strip() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^wall_/ }
           { s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s (s == "" ? "" : ",") $i; print s }' "$1"
}
same() { # local merged what
  [ -f "$2" ] || fail "$3: $2 was not written"
  if ! diff <(strip "$1") <(strip "$2") >"$S/diff" 2>&1; then
    head -n 20 "$S/diff" >&2
    fail "$3: $2 differs from the local run $1"
  fi
  say "ok: $3: $(($(wc -l <"$2") - 1)) rows, equal to the local run but for the wall-clock columns"
}
rows() { echo $(($(wc -l <"$1") - 1)); }
sweep() { BUILD=$build SWEEP_POLL=0.5 bash "$root/tools/slurm-sweep.sh" "$@"; }
job_state() { scontrol -o show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }

# 10 configurations x 8 trials, 2-3 CPU seconds a shard (a sanitizer build,
# several times slower, passes fewer: tests/test_slurm.c).
trials=${MCPLAN_SLURM_TRIALS:-8}
[[ $trials =~ ^[0-9]+$ ]] && [ "$trials" -ge 3 ] || fail "MCPLAN_SLURM_TRIALS: expected 3 or more, got '$trials'"
grid=(--planner blind,uct,mcds --horizon 0.6,1.2 --budget 30 --noise 0,0.1
      --duration 4 --trials "$trials" --seed 7)
opts=(-n 4 --partition check --time 00:05:00 --merge-time 00:05:00)

# --- 1. a sweep: 4 shards and the merge ----------------------------------
t=$(date +%s)
"$exe" "${grid[@]}" --quiet -j "$ncpu" --out "$S/local.csv" >/dev/null
say "local run: $(rows "$S/local.csv") trials in $(($(date +%s) - t)) s"
t=$(date +%s)
sweep -d "$S/sweep1" --name check1 --wait "${opts[@]}" -- "${grid[@]}" | tee "$S/sweep1.out" ||
  fail "1: slurm-sweep.sh --wait did not end well"
wait_queue 10
grep -q '^job ' "$S/sweep1/merged.done" 2>/dev/null || fail "1: the merge job did not finish (logs in $S/sweep1/logs)"
same "$S/local.csv" "$S/sweep1/results.csv" "1: 4 shards + merge"
for f in summary.csv summary.md summary.txt; do
  [ -s "$S/sweep1/$f" ] || fail "1: the merge job wrote no $f"
done
n=$(ls "$S"/sweep1/logs/check1-shards-*.out | wc -l)
[ "$n" = 4 ] || fail "1: $n shard logs, expected 4"
say "ok: 1: array of 4 shards and the merge job in $(($(date +%s) - t)) s"
sweep -d "$S/sweep1" --name check1 "${opts[@]}" -- "${grid[@]}" >"$S/again.out"
grep -q 'nothing to submit' "$S/again.out" || fail "1: a finished sweep was submitted again: $(cat "$S/again.out")"
say "ok: 1: resubmitting a finished sweep submits nothing"
rc=0
sweep -d "$S/sweep1" --name check1 "${opts[@]}" -- "${grid[@]}" --cp 2 >"$S/other.out" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q 'holds another sweep' "$S/other.out" || fail "1: another grid into the same directory was not refused (exit $rc)"
say "ok: 1: another sweep into the same directory is refused (exit 2)"

# --- 2. a shard cancelled mid-run, then resubmitted -----------------------
t=$(date +%s)
d2=$S/sweep2
sweep -d "$d2" --name check2 "${opts[@]}" -- "${grid[@]}" | tee "$S/sweep2.out"
array=$(sed -n 's/.*job array \([0-9]*\):.*/\1/p' "$S/sweep2.out")
merge=$(sed -n 's/.*merge job \([0-9]*\) .*/\1/p' "$S/sweep2.out")
[ -n "$array" ] && [ -n "$merge" ] || fail "2: no job ids in the output of slurm-sweep.sh"
rc=0
sweep -d "$d2" --name check2 "${opts[@]}" -- "${grid[@]}" >"$S/twice.out" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q 'still in the queue' "$S/twice.out" || fail "2: a second submission while the first is queued was not refused (exit $rc)"
say "ok: 2: submitting again while the jobs are queued is refused (exit 2)"
victim=$d2/shards/shard-2.csv
for ((i = 0; i < 1200; i++)); do
  [ -f "$victim" ] && [ "$(wc -l <"$victim")" -ge 4 ] && break
  [ -f "$d2/shards/shard-2.done" ] && break
  sleep 0.05
done
[ -f "$d2/shards/shard-2.done" ] && fail "2: shard 2 finished before it could be cancelled (make its trials longer)"
[ -f "$victim" ] && [ "$(wc -l <"$victim")" -ge 4 ] || fail "2: shard 2 wrote no rows in 60 s"
scancel "${array}_1"
wait_queue 120
# The rows it wrote (its whole lines) must survive, verbatim, wall-clock
# columns and all: they are not run again.
if [ -n "$(tail -c 1 "$victim")" ]; then sed -n '2,$p' "$victim" | sed '$d'; else sed -n '2,$p' "$victim"; fi >"$S/kept.csv"
kept=$(wc -l <"$S/kept.csv")
[ "$kept" -ge 3 ] || fail "2: shard 2 has $kept whole rows after the scancel, expected 3 or more"
[ -f "$d2/shards/shard-2.done" ] && fail "2: shard 2 ran to its end despite scancel"
cut_rows=$kept
# And the end of a write cut short (a full disk, a lost node): half a row
# without its newline, which the resumed shard must drop and run again.
tail -n 1 "$victim" | head -c 30 >>"$victim"
st=$(job_state "${array}_1")
[ "$st" = CANCELLED ] || fail "2: task ${array}_1 is $st, not CANCELLED"
st=$(job_state "$merge")
[ "$st" = CANCELLED ] || fail "2: merge job $merge is $st after a shard was cancelled, not CANCELLED"
[ -f "$d2/results.csv" ] && fail "2: a results file was merged from an incomplete sweep"
sweep -d "$d2" --status | tee "$S/status.out"
grep -q '3 of 4 shards done' "$S/status.out" || fail "2: --status does not show 3 of 4 shards done"
say "ok: 2: task ${array}_1 cancelled with $kept rows written, merge job $merge cancelled with it; a torn half row appended"
sweep -d "$d2" --name check2 "${opts[@]}" -- "${grid[@]}" | tee "$S/resubmit.out"
grep -q 'shards 2 of 4 (tasks 1)' "$S/resubmit.out" || fail "2: the resubmission did not run shard 2 alone"
wait_queue 120
same "$S/local.csv" "$d2/results.csv" "2: after the resubmission"
[ "$(rows "$victim")" -gt "$cut_rows" ] || fail "2: the resubmitted shard ran no trial"
grep -vxFf "$d2/results.csv" "$S/kept.csv" >"$S/lost.csv" || true
[ -s "$S/lost.csv" ] && fail "2: rows written before the scancel were run again or lost: $(head -n 3 "$S/lost.csv")"
dups=$(cut -d, -f1-9 "$d2/results.csv" | sort | uniq -d | wc -l)
[ "$dups" = 0 ] || fail "2: $dups (configuration, trial) keys appear twice"
say "ok: 2: resubmitted shard 2 only; its $kept earlier rows kept verbatim, $(($(rows "$victim") - cut_rows)) trials added, none lost or duplicated ($(($(date +%s) - t)) s)"

# --- 3. the figures, as make figures SLURM=1 -------------------------------
t=$(date +%s)
toy=(FIG_TRIALS=2 FIG_DURATION=1.5 FIG_HORIZONS=0.6,1.2 FIG_BUDGET=6 FIG_BUDGETS=3,6
     FIG_HORIZON=0.6 FIG_NOISE=0.05 FIG_SEED=3
     FIG5_TRIALS=2 FIG5_DURATION=1.5 FIG5_HORIZONS=1.5 FIG5_BUDGET=3)
env "${toy[@]}" FIG_OUT="$S/figlocal" FIG_JOBS="$ncpu" BUILD="$build" bash "$root/tools/figures.sh" 2>/dev/null
env "${toy[@]}" FIG_OUT="$S/figlocal" FIG_JOBS="$ncpu" BUILD="$build" bash "$root/tools/figure5.sh" 2>/dev/null
env "${toy[@]}" FIG_OUT="$S/fig" FIG_SHARDS=4 FIG5_SHARDS=4 SWEEP_PARTITION=check SWEEP_TIME=00:05:00 \
  BUILD="$build" bash "$root/tools/slurm-figures.sh" | tee "$S/figures.out"
wait_queue 120
same "$S/figlocal/results.csv" "$S/fig/results.csv" "3: Figures 3 and 4 via Slurm"
same "$S/figlocal/cassie-results.csv" "$S/fig/cassie-results.csv" "3: Figure 5 via Slurm"
for f in fig3.png fig3.svg fig4.png fig4.svg fig5.png fig5.svg figures.md figure5.md; do
  [ -s "$S/fig/$f" ] || fail "3: the merge jobs drew no $f"
done
say "ok: 3: make figures SLURM=1 at toy size: same results, fig3/4/5 drawn by the merge jobs ($(($(date +%s) - t)) s)"

say "all passed in $(($(date +%s) - t_start)) s; stopping the cluster"
