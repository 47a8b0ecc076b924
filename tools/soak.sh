#!/usr/bin/env bash
# An hour of walking (docs/faults.md, "Soak"): the planar biped over LCM in
# real time for SOAK_MINUTES (60), the world looping its course
# (mcplan-sim --repeat 0: the same 60 m gap course again and again, a new
# run id each lap), the planner killed with -9 and restarted every
# SOAK_RESTART_S (300) s, a CPU hog on every core for SOAK_HOG_S (60) s
# every SOAK_HOG_EVERY_S (900) s (a part no longer than that: one hog in
# its middle), SOAK_DROP (0.05) of the messages lost on
# both sides (--fault-drop) throughout; then Cassie the same way for
# SOAK_CASSIE_MINUTES (15) on its course. Every SOAK_SAMPLE_S (10) s the
# resident memory and open file descriptors of both processes are sampled.
#   tools/soak.sh [BUILD] [biped|cassie ...]      (make soak; not make test)
# Writes, per part P: docs/figures/soak-P-samples.csv (time, RSS, fds),
# soak-P-cycles.csv (each planned cycle's wall time), soak-P-events.csv
# (restarts, hogs), soak-P-summary.csv and soak-P.png (gnuplot: RSS and
# cycle time against time); SOAK_OUT overrides the folder. Exit 1 when a
# check fails: a crash, memory growing after the first minute of a
# process, file descriptors growing.
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-build}
shift || true
parts=${*:-biped cassie}
# Namespace, $tmp, check, and every process in $pids killed (-9) at the
# end (tools/lib-lcm.sh).
lcm_args=("$B" $parts)
lcm_name=soak
lcm_tmp=/tmp/mcplan-soak
lcm_signal=KILL
. "$here/lib-lcm.sh"
out=${SOAK_OUT:-docs/figures}
mkdir -p "$out"
restart_s=${SOAK_RESTART_S:-300}
hog_every=${SOAK_HOG_EVERY_S:-900}
hog_s=${SOAK_HOG_S:-60}
drop=${SOAK_DROP:-0.05}
sample_s=${SOAK_SAMPLE_S:-10}
# Both processes lock their memory (--mlock): every page resident from the
# start, so what the samples see growing is memory allocated, not a
# library's buffer touched deeper the first time (LCM's receive ring
# restarts at its beginning whenever it empties, so it only reaches
# further pages when messages pile up: under the CPU hog). SOAK_MLOCK=0:
# pageable, as before.
mlock=--mlock
[ "${SOAK_MLOCK:-1}" = 0 ] && mlock=
now() { date +%s.%N; }
# Stamped lines: "SECONDS-SINCE-START LINE".
stamp() { perl -MTime::HiRes=time -ne 'BEGIN { $| = 1; $t0 = shift } printf "%.3f %s", time - $t0, $_' "$1"; }
rss_kb() { sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\).*/\1/p' "/proc/$1/status" 2>/dev/null; }
fds() { ls "/proc/$1/fd" 2>/dev/null | wc -l; }

soak() {
  local part=$1 minutes=$2 world=$3 plan=$4 lap=$5
  local t0 ; t0=$(now)
  local end=$(( ${minutes%.*} * 60 ))
  [ "$minutes" != "${minutes%.*}" ] && end=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')
  local samples=$out/soak-$part-samples.csv cycles=$out/soak-$part-cycles.csv
  local events=$out/soak-$part-events.csv summary=$out/soak-$part-summary.csv
  echo "t_s,planner_rss_kb,world_rss_kb,planner_fds,world_fds,planner_pid" >"$samples"
  echo "t_s,event" >"$events"
  : >"$tmp/$part-planner.log"
  echo "$part: $minutes min, $world $plan, drop $drop both sides, planner restarted every ${restart_s} s, hog ${hog_s} s every ${hog_every} s"
  # Each process's stderr goes through a FIFO to a stamping reader, so $!
  # is the process itself.
  local incarnation=0
  start_p() {
    incarnation=$((incarnation + 1))
    local fifo=$tmp/$part-planner-$incarnation.fifo
    mkfifo "$fifo"
    stamp "$t0" <"$fifo" >>"$tmp/$part-planner.log" &
    pids+=("$!")
    # One planner id for every incarnation (a supervisor restarting "the"
    # planner): the world takes the new process back at once.
    "$B/mcplan-planner" $world $plan --planner-id 1 $mlock --fault-drop "$drop" --fault-seed "$incarnation" --verbose \
      2>"$fifo" >/dev/null &
    planner=$!
    pids+=("$planner")
  }
  start_p
  mkfifo "$tmp/$part-world.fifo"
  stamp "$t0" <"$tmp/$part-world.fifo" >"$tmp/$part-world.log" &
  pids+=("$!")
  "$B/mcplan-sim" $world --repeat 0 --duration "$lap" $mlock --fault-drop "$drop" --fault-seed 7 \
    --json --verbose 2>"$tmp/$part-world.fifo" >"$tmp/$part-world.json" &
  local world_pid=$!
  pids+=("$world_pid")
  # A part no longer than one hog period (Cassie's 15 min against 900 s)
  # gets its one hog in its middle: every part is soaked under a hog.
  local first_hog=$hog_every
  [ "$first_hog" -ge "$end" ] && first_hog=$((end / 2))
  local next_sample=0 next_restart=$restart_s next_hog=$first_hog hog_until=-1 t crashed=0
  local restarts=0 hogs=0
  while :; do
    t=$(awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%d", a - b }')
    [ "$t" -ge "$end" ] && break
    if ! kill -0 "$world_pid" 2>/dev/null; then echo "  the world died at $t s"; crashed=1; break; fi
    if [ -n "$planner" ] && ! kill -0 "$planner" 2>/dev/null; then
      echo "  the planner died on its own at $t s"; echo "$t,planner crashed" >>"$events"; crashed=1
      start_p
    fi
    if [ "$t" -ge "$next_sample" ]; then
      echo "$t,$(rss_kb "$planner"),$(rss_kb "$world_pid"),$(fds "$planner"),$(fds "$world_pid"),$planner" >>"$samples"
      next_sample=$((next_sample + sample_s))
    fi
    if [ "$t" -ge "$next_restart" ]; then
      kill -9 "$planner" 2>/dev/null; wait "$planner" 2>/dev/null
      echo "$t,planner killed and restarted" >>"$events"
      restarts=$((restarts + 1))
      start_p
      next_restart=$((next_restart + restart_s))
    fi
    if [ "$t" -ge "$next_hog" ]; then
      local c
      for c in $(seq 0 $(($(nproc) - 1))); do
        timeout "$hog_s" taskset -c "$c" bash -c 'while :; do :; done' &
        pids+=("$!")
      done
      echo "$t,cpu hog on every core for $hog_s s" >>"$events"
      hogs=$((hogs + 1))
      next_hog=$((next_hog + hog_every))
    fi
    sleep 1
  done
  kill -TERM "$world_pid"; wait "$world_pid"
  local wrc=$?
  [ -n "$planner" ] && kill -TERM "$planner" 2>/dev/null
  wait 2>/dev/null
  # Each planned cycle: time, cycle, wall ms, late.
  echo "t_s,cycle,wall_ms,late" >"$cycles"
  sed -n 's/^\([0-9.]*\) cycle \([0-9]*\): .*, \([0-9.]*\) ms\( LATE\)\{0,1\}$/\1,\2,\3,\4/p' \
    "$tmp/$part-planner.log" | sed 's/, LATE$/,1/; s/,$/,0/' >>"$cycles"
  local laps world_cycles world_misses falls planned late
  laps=$(grep -c '^{' "$tmp/$part-world.json")
  world_cycles=$(sed -n 's/.*"cycles": \([0-9]*\).*/\1/p' "$tmp/$part-world.json" | awk '{ s += $1 } END { print s + 0 }')
  world_misses=$(sed -n 's/.*"action_misses": \([0-9]*\).*/\1/p' "$tmp/$part-world.json" | awk '{ s += $1 } END { print s + 0 }')
  falls=$(grep -c '"success": false' "$tmp/$part-world.json")
  planned=$(($(wc -l <"$cycles") - 1))
  late=$(awk -F, 'NR > 1 && $4 == 1 { n++ } END { print n + 0 }' "$cycles")
  # Misses within 10 s after each restart (the world's MISS lines).
  local around
  around=$(awk -F, 'NR == FNR { if (FNR > 1 && $2 ~ /restarted/) r[++n] = $1; next }
    / \(MISS/ { t = $1 + 0; for (i = 1; i <= n; i++) if (t >= r[i] && t < r[i] + 10) m[i]++ }
    END { for (i = 1; i <= n; i++) printf "%s%d", (i > 1 ? " " : ""), m[i] + 0; print "" }' \
    "$events" "$tmp/$part-world.log")
  # Memory after each process's first minute: the world's from 60 s on;
  # each planner's from 60 s after its start, against its own value then.
  local wgrowth pgrowth fdgrowth
  wgrowth=$(awk -F, 'NR > 1 && $1 >= 60 && $3 != "" { if (base == "") base = $3; if ($3 - base > g) g = $3 - base } END { print g + 0 }' "$samples")
  pgrowth=$(awk -F, 'NR > 1 && $2 != "" { if ($6 != pid) { pid = $6; t0 = $1; base = "" }
      if ($1 - t0 >= 60) { if (base == "") base = $2; if ($2 - base > g) g = $2 - base } } END { print g + 0 }' "$samples")
  fdgrowth=$(awk -F, 'NR > 1 && $4 != "" { if ($6 != pid) { pid = $6; p0 = $4 } if (w0 == "") w0 = $5
      if ($4 - p0 > g) g = $4 - p0; if ($5 - w0 > g) g = $5 - w0 } END { print g + 0 }' "$samples")
  local wmax pmax
  wmax=$(awk -F, 'NR > 1 && $3 > m { m = $3 } END { print m + 0 }' "$samples")
  pmax=$(awk -F, 'NR > 1 && $2 > m { m = $2 } END { print m + 0 }' "$samples")
  echo "part,minutes,laps,falls,world_cycles,world_action_misses,planned_cycles,planner_deadline_misses,restarts,hogs,misses_10s_after_each_restart,world_rss_max_kb,planner_rss_max_kb,world_rss_growth_after_1min_kb,planner_rss_growth_after_1min_kb,fd_growth,crashed,world_exit" >"$summary"
  echo "$part,$minutes,$laps,$falls,$world_cycles,$world_misses,$planned,$late,$restarts,$hogs,$around,$wmax,$pmax,$wgrowth,$pgrowth,$fdgrowth,$crashed,$wrc" >>"$summary"
  echo "  $laps laps ($falls falls), $world_cycles world cycles, $world_misses action misses; $planned planned cycles, $late deadline misses"
  echo "  misses in the 10 s after each of the $restarts restarts: $around; $hogs hogs"
  echo "  RSS max: world $wmax kB, planner $pmax kB; growth after the first minute: world $wgrowth kB, planner $pgrowth kB; fd growth $fdgrowth"
  check "$part: nothing crashed (the world exited 0 at the end)" [ "$crashed" = 0 -a "$wrc" = 0 ]
  check "$part: the world's memory flat after its first minute" [ "$wgrowth" = 0 ]
  check "$part: each planner's memory flat after its first minute" [ "$pgrowth" = 0 ]
  check "$part: no file descriptors leaked" [ "$fdgrowth" = 0 ]
  # 5 % lost each way: 90 % of the round trips get through on average.
  check "$part: the planner answered (at least 80 % of the world's cycles got an action)" \
    [ $((world_misses * 5)) -le "$world_cycles" ]
  gnuplot -e "samples='$samples'; cycles='$cycles'; events='$events'; out='$out/soak-$part.png'; title='$part: $minutes min, planner restarted every $restart_s s, CPU hog every $hog_every s, $drop loss'" \
    "$here/soak.gp" || { echo "  gnuplot failed"; fail=1; }
}

for part in $parts; do
  case "$part" in
    biped) soak biped "${SOAK_MINUTES:-60}" "--domain biped2d --terrain gaps --terrain-seed 7 --seed 7" \
             "--planner mcds" 60 ;;
    cassie) soak cassie "${SOAK_CASSIE_MINUTES:-15}" "--domain cassie --terrain course --terrain-seed 3 --seed 3" \
              "--planner mcds --horizon 4.5" 30 ;;
    *) echo "unknown part '$part'" >&2; exit 2 ;;
  esac
done
exit $fail
