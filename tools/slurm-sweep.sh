#!/usr/bin/env bash
# Runs an mcplan-experiment sweep on a Slurm cluster: a job array with one
# shard per task (task K-1 runs --shard K/N into its own CSV), then a merge
# job (afterok on the array) that merges the shards, writes the summary and
# runs an optional last command (drawing figures). Rerunning the same
# command after a failure (a node lost, a time limit, a scancel) submits
# only the shards that did not finish; each resumes its own file
# (--resume), so only the missing trials run. docs/experiments.md explains.
#
#   tools/slurm-sweep.sh -d DIR [options] [--grid 'FLAGS']... [-- FLAGS]
#
# Everything a job needs lives in DIR (on a file system every node sees):
#   DIR/sweep.conf         the sweep (grids, shards, program): a rerun must match
#   DIR/shard.sh, merge.sh the job scripts, as submitted
#   DIR/shards/shard-K.csv one results file per shard; shard-K.done when it ended well
#   DIR/logs/              one log per task and per merge job
#   DIR/jobs               the job ids submitted, one line per submission
#   DIR/results.csv        the merged results (--out), DIR/summary.csv/.md/.txt
set -euo pipefail

me=slurm-sweep
die() { echo "$me: $*" >&2; exit 2; }
usage() {
  cat <<'EOF'
usage: tools/slurm-sweep.sh -d DIR [options] [--grid 'FLAGS']... [-- FLAGS]
Submits an mcplan-experiment sweep as a Slurm job array (one shard per task)
and a merge job that runs once every shard has ended well. Run the same
command again after a failure: only unfinished shards are resubmitted, and
they resume their files, so only missing trials run.
  -d, --dir DIR         results directory, on a file system all nodes see (required)
  -n, --shards N        number of shards = array tasks (8)
  -p, --partition P     sbatch --partition for every job
  -t, --time T          time limit of each shard task (sbatch --time; default:
                        the partition's)
  -c, --cpus N          CPUs per shard task; the task runs -j N workers (1)
  -A, --account A       sbatch --account for every job
      --merge-time T    time limit of the merge job (00:30:00)
      --throttle M      at most M shard tasks running at once (--array=...%M)
      --out FILE        merged results (DIR/results.csv)
      --summary PREFIX  summary files PREFIX.csv, .md, .txt (DIR/summary)
      --then CMD        shell command the merge job runs last, in the checkout
                        ($SWEEP_COST: a sentence on the shards' wall time)
      --setup CMD       shell command every job runs first (module load ...)
      --sbatch ARG      one more sbatch argument for every job (repeatable)
      --name NAME       job name prefix (mcplan)
      --grid FLAGS      mcplan-experiment grid and run flags (repeatable: each
                        shard runs the grids in turn into its one file)
      --wait            wait until the merge job has ended; exit 0 if it wrote
                        the results
      --status          show what is done and queued; submit nothing
      --dry-run         show the sbatch commands; submit nothing
  -- FLAGS              the last grid (the rest of the command line)
The program is $BUILD/mcplan-experiment (BUILD=build), from this checkout.
Exit status: 0 submitted (or already complete), 1 submission or job failed,
2 bad input.
EOF
}

dir="" shards=8 partition="" ttime="" cpus=1 account="" merge_time=00:30:00
out="" summary="" then_cmd="" setup="" name=mcplan wait=0 status=0 dry=0 throttle=""
sbatch_extra=() grids=()
need() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1: expected a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    -d|--dir) need "$@"; dir=$2; shift 2 ;;
    -n|--shards) need "$@"; shards=$2; shift 2 ;;
    -p|--partition) need "$@"; partition=$2; shift 2 ;;
    -t|--time) need "$@"; ttime=$2; shift 2 ;;
    -c|--cpus) need "$@"; cpus=$2; shift 2 ;;
    -A|--account) need "$@"; account=$2; shift 2 ;;
    --merge-time) need "$@"; merge_time=$2; shift 2 ;;
    --throttle) need "$@"; throttle=$2; shift 2 ;;
    --out) need "$@"; out=$2; shift 2 ;;
    --summary) need "$@"; summary=$2; shift 2 ;;
    --then) need "$@"; then_cmd=$2; shift 2 ;;
    --setup) need "$@"; setup=$2; shift 2 ;;
    --sbatch) need "$@"; sbatch_extra+=("$2"); shift 2 ;;
    --sbatch=*) sbatch_extra+=("${1#--sbatch=}"); shift ;;
    --name) need "$@"; name=$2; shift 2 ;;
    --grid) need "$@"; read -ra w <<<"$2"; grids+=("$(printf '%q ' "${w[@]}")"); shift 2 ;;
    --wait) wait=1; shift ;;
    --status) status=1; shift ;;
    --dry-run) dry=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; [ $# -gt 0 ] && grids+=("$(printf '%q ' "$@")"); break ;;
    *) die "unknown option '$1' (--help lists them; grid flags go after --)" ;;
  esac
done
[ -n "$dir" ] || die "-d DIR is required (--help)"
[[ $shards =~ ^[1-9][0-9]*$ ]] && [ "$shards" -le 100000 ] || die "--shards: expected 1 to 100000, got '$shards'"
[[ $cpus =~ ^[1-9][0-9]*$ ]] && [ "$cpus" -le 256 ] || die "--cpus: expected 1 to 256, got '$cpus'"
[[ $name =~ ^[A-Za-z0-9_.-]+$ ]] || die "--name: letters, digits, _ . - only, got '$name'"
[ -z "$throttle" ] || [[ $throttle =~ ^[1-9][0-9]*$ ]] || die "--throttle: expected a count >= 1, got '$throttle'"

root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
case $build in /*) ;; *) build=$root/$build ;; esac
exe=$build/mcplan-experiment
mkdir -p "$dir" || die "cannot create $dir"
dir=$(cd "$dir" && pwd)
out=${out:-$dir/results.csv}
summary=${summary:-$dir/summary}
case $out in /*) ;; *) out=$PWD/$out ;; esac
case $summary in /*) ;; *) summary=$PWD/$summary ;; esac
conf=$dir/sweep.conf

# --- status ---------------------------------------------------------------
done_shards() { # -> the shard numbers that ended well, one a line
  local k
  for ((k = 1; k <= shards; k++)); do
    [ -f "$dir/shards/shard-$k.done" ] && [ -f "$dir/shards/shard-$k.csv" ] && echo "$k"
  done
  return 0
}
queued_jobs() { # -> the job ids of earlier submissions still in the queue
  [ -f "$dir/jobs" ] || return 0
  local id
  # One id at a time: squeue refuses a whole list if one id has expired.
  for id in $(awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^(array|merge)=[0-9]/) { sub(/^[a-z]+=/, "", $i); print $i } }' "$dir/jobs" | sort -un); do
    squeue -h -j "$id" -o '%i %T %r' 2>/dev/null || true
  done
}
if [ "$status" = 1 ]; then
  [ -f "$conf" ] || die "$dir holds no sweep (no sweep.conf)"
  shards=$(awk -F= '$1 == "shards" { print $2 }' "$conf")
  ndone=$(done_shards | wc -l)
  rows=0
  for f in "$dir"/shards/shard-*.csv; do
    [ -f "$f" ] && rows=$((rows + $(wc -l <"$f") - 1))
  done
  echo "$me: $dir: $ndone of $shards shards done, $rows trial rows in the shard files"
  if [ -f "$dir/merged.done" ]; then echo "$me: merged: $(cat "$dir/merged.done")"; fi
  q=$(queued_jobs)
  if [ -n "$q" ]; then echo "$me: in the queue:"; echo "$q"; fi
  exit 0
fi

# --- the sweep, checked before anything is submitted ----------------------
[ ${#grids[@]} -gt 0 ] || die "no grid: give mcplan-experiment flags after -- or with --grid"
[ -x "$exe" ] || die "$exe not built (make)"
for cmd in sbatch squeue; do
  [ "$dry" = 1 ] || command -v $cmd >/dev/null || die "$cmd not found: this is not a Slurm login node (or: module load slurm)"
done
norm=() words=()
for g in "${grids[@]}"; do
  # Each grid is kept quoted (printf %q), so this only splits it into words.
  eval "words=($g)"
  for w in "${words[@]}"; do
    case $w in
      --out|--out=*|--shard|--shard=*|--resume|-j|--jobs|--jobs=*|--summary|--summary=*|--summary-md|--summary-md=*|--merge|--report|--quiet)
        die "grid flag $w is set by $me (shards, files, workers); leave it out" ;;
    esac
  done
  # Bad flags fail here, on the login node, not hours later in the queue: a
  # slice of 10^6 runs no trial of any grid smaller than that.
  chk=$(mktemp)
  rm -f "$chk"
  if ! "$exe" "${words[@]}" --quiet --shard 1000000/1000000 --out "$chk" >/dev/null; then
    rm -f "$chk"
    die "mcplan-experiment refuses the grid: ${words[*]}"
  fi
  rm -f "$chk"
  norm+=("$(printf '%q ' "${words[@]}")")
done
newconf=$( {
  echo "# mcplan sweep (tools/slurm-sweep.sh); a resubmission must match"
  echo "shards=$shards"
  echo "exe=$exe"
  echo "out=$out"
  for g in "${norm[@]}"; do echo "grid=${g% }"; done
} )

if [ -f "$conf" ]; then
  if [ "$(cat "$conf")" != "$newconf" ]; then
    echo "$me: $dir holds another sweep:" >&2
    diff <(cat "$conf") <(echo "$newconf") >&2 || true
    die "use another --dir, or the same settings as before"
  fi
elif [ -e "$out" ]; then
  die "$out exists and is not this sweep's: move it away or choose --out"
fi

q=$( [ "$dry" = 1 ] || queued_jobs )
if [ -n "$q" ]; then
  echo "$me: jobs of an earlier submission are still in the queue:" >&2
  echo "$q" >&2
  die "wait for them, or scancel them, then run this again"
fi

missing=()
have=" $(done_shards | paste -sd' ' -) "
for ((k = 1; k <= shards; k++)); do
  [[ $have == *" $k "* ]] || missing+=("$k")
done
if [ ${#missing[@]} = 0 ] && [ -f "$dir/merged.done" ] && [ -f "$out" ]; then
  echo "$me: $dir: all $shards shards done and merged into $out; nothing to submit"
  exit 0
fi

# --- the job scripts ------------------------------------------------------
q_dir=$(printf '%q' "$dir")
q_exe=$(printf '%q' "$exe")
q_out=$(printf '%q' "$out")
q_sum=$(printf '%q' "$summary")
q_root=$(printf '%q' "$root")
shard_sh=$(cat <<EOF
#!/bin/bash
# One shard of an mcplan sweep (written by tools/slurm-sweep.sh): array task
# K-1 runs slice K of $shards of every grid into its own file, resuming it.
set -eo pipefail
$setup
set -u
dir=$q_dir
k=\$((SLURM_ARRAY_TASK_ID + 1))
csv=\$dir/shards/shard-\$k.csv
echo "shard \$k/$shards: job \${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID} on \$(hostname), \$(date -u +%FT%TZ)"
rm -f "\$dir/shards/shard-\$k.done"
t0=\$(date +%s)
$(for g in "${norm[@]}"; do
  echo "$q_exe ${g}--resume --shard \$k/$shards -j \${SLURM_CPUS_PER_TASK:-1} --out \"\$csv\" >/dev/null"
done)
echo "\${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID} \$(date -u +%FT%TZ) \$((\$(date +%s) - t0))" >"\$dir/shards/shard-\$k.done"
echo "shard \$k/$shards: done, \$((\$(wc -l <"\$csv") - 1)) rows in \$csv"
EOF
)
merge_sh=$(cat <<EOF
#!/bin/bash
# The merge job of an mcplan sweep (written by tools/slurm-sweep.sh): runs
# after every shard ended well; merges, summarises, then the --then command.
set -eo pipefail
$setup
set -u
dir=$q_dir
out=$q_out
sum=$q_sum
files=()
for ((k = 1; k <= $shards; k++)); do
  [ -f "\$dir/shards/shard-\$k.done" ] || { echo "merge: shard \$k has not finished (\$dir/shards/shard-\$k.done missing)" >&2; exit 1; }
  files+=("\$dir/shards/shard-\$k.csv")
done
rm -f "\$dir/merged.done"
tmp=\$out.merging.\$SLURM_JOB_ID
rm -f "\$tmp"
$q_exe --merge "\$tmp" "\${files[@]}" >/dev/null
mv -f "\$tmp" "\$out"
$q_exe --report "\$out" --summary "\$sum.csv" --summary-md "\$sum.md" >"\$sum.txt"
# What the sweep cost: the wall time of each shard's last run (resumed
# shards count only their last part), for the --then command.
SWEEP_COST=\$(cat "\$dir"/shards/shard-*.done | awk -v n=$shards '{ s += \$3; if (\$3 > m) m = \$3 }
  END { printf "On Slurm: %d shards, %d s of shard wall time in all, the longest %d s.", n, s, m }')
export SWEEP_COST
cd $q_root
$(printf '%s\n' "$then_cmd")
echo "job \$SLURM_JOB_ID \$(date -u +%FT%TZ): $shards shards, \$((\$(wc -l <"\$out") - 1)) rows in \$out. \$SWEEP_COST" >"\$dir/merged.done"
cat "\$sum.txt"
cat "\$dir/merged.done"
EOF
)

# --- submission -----------------------------------------------------------
ranges() { # sorted numbers -> "a-b,c" of the numbers minus one
  awk '{ n = $1 - 1; if (NR > 1 && n == last + 1) { last = n; next }
         if (NR > 1) s = s (first == last ? first : first "-" last) ","
         first = last = n }
       END { print s (first == last ? first : first "-" last) }'
}
common=()
[ -n "$partition" ] && common+=(--partition="$partition")
[ -n "$account" ] && common+=(--account="$account")
common+=("${sbatch_extra[@]}")

if [ "$dry" = 1 ]; then
  echo "$me: would write $dir/shard.sh and $dir/merge.sh:"
  echo "$shard_sh"; echo "$merge_sh"
fi
if [ "$dry" = 0 ]; then
  mkdir -p "$dir/shards" "$dir/logs"
  echo "$newconf" >"$conf"
  echo "$shard_sh" >"$dir/shard.sh"
  echo "$merge_sh" >"$dir/merge.sh"
  chmod +x "$dir/shard.sh" "$dir/merge.sh"
fi

run() { # sbatch ARGS... -> the job id on stdout
  if [ "$dry" = 1 ]; then echo "sbatch $*" >&2; echo DRYRUN; return 0; fi
  local id
  id=$(sbatch --parsable "$@") || { echo "$me: sbatch failed: sbatch $*" >&2; exit 1; }
  echo "${id%%;*}"
}
array=""
dep=()
if [ ${#missing[@]} -gt 0 ]; then
  list=$(printf '%s\n' "${missing[@]}" | ranges)
  args=(--job-name="$name-shards" --array="$list${throttle:+%$throttle}" --cpus-per-task="$cpus"
        --chdir="$root" --output="$dir/logs/%x-%A_%a.out" "${common[@]}")
  [ -n "$ttime" ] && args+=(--time="$ttime")
  array=$(run "${args[@]}" "$dir/shard.sh")
  dep=(--dependency=afterok:"$array" --kill-on-invalid-dep=yes)
  echo "$me: job array $array: shards $(printf '%s ' "${missing[@]}")of $shards (tasks $list)"
else
  echo "$me: every shard is done; submitting the merge only"
fi
merge=$(run --job-name="$name-merge" --cpus-per-task=1 --time="$merge_time" --chdir="$root" \
  --output="$dir/logs/%x-%j.out" "${dep[@]}" "${common[@]}" "$dir/merge.sh")
echo "$me: merge job $merge -> $out"
[ "$dry" = 1 ] && exit 0
echo "$(date -u +%FT%TZ) array=${array:--} tasks=${list:--} merge=$merge" >>"$dir/jobs"

[ "$wait" = 1 ] || exit 0
poll=${SWEEP_POLL:-10}
while squeue -h -j "$merge" -o %i 2>/dev/null | grep -q .; do sleep "$poll"; done
if grep -q "^job $merge " "$dir/merged.done" 2>/dev/null; then
  echo "$me: done: $(cat "$dir/merged.done")"
  exit 0
fi
echo "$me: merge job $merge ended without results (a shard failed or was cancelled?): see $dir/logs; run the same command again to resubmit what is missing" >&2
exit 1
