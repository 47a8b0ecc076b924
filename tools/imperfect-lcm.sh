#!/usr/bin/env bash
# make imperfect-lcm: the imperfect world over LCM in real time (not
# lockstep). mcplan-sim --robot (the world: portable states and measured
# maps only) with every world-side error on, and mcplan-planner --preset
# robot running the robot-side estimation (src/runtime/estimate.c, told
# the world's errors as its noise model: the same error flags, which the
# daemon does not inject), as two processes in a private network namespace
# (tools/lcm-netns.sh), one run of IMPERFECT_LCM_DURATION (60) s a part:
#   biped2d        gap terrain; the map re-measured before every state with
#                  2 cm error, the state estimate 1 cm / 0.05 m/s, the model
#                  10 % off, action noise 0.015 m/s; MCDS horizon 3 s,
#                  budget 30 s
#   cassie         the barrier course; the boxes re-measured with 2 cm error
#                  (the floor exact), the same state and model errors (no
#                  action noise: the biped's noise model); MCDS horizon
#                  4.5 s, budget 30 s
#   biped2d-exact, cassie-exact   the same runs without any error (controls)
#   biped2d-paper, cassie-paper   the errors against the paper's MCDS (no
#                  preset: --preset paper, same horizon and budget)
#   biped2d-model, biped2d-state (and their -paper)   one error alone: the
#                  model 10 % off (the preset identifies it: --model-id), or
#                  the state estimate 1 cm / 0.05 m/s (the preset's contact
#                  base and Kalman filter)
# Reports success, the planner's deadline misses, the world's action misses
# and what the daemon's estimator did. Not part of make test. Resumable: a
# run already in the CSV (same part, seed, duration and errors) is not run
# again; delete its row to run it again. A CSV of an older layout is kept
# as imperfect-lcm-v1.csv (the runs before the daemon estimated).
#   tools/imperfect-lcm.sh [BUILD] [PART...]   (default parts: biped2d cassie)
#   IMPERFECT_LCM_SEEDS ("1": terrain seed = seed), IMPERFECT_LCM_DURATION,
#   IMPERFECT_LCM_THREADS (planner threads; the cores), IMPERFECT_LCM_OUT
#   (the CSV: docs/figures/imperfect-lcm.csv), IMPERFECT_LCM_PLANNER_FLAGS
#   (more flags for the planner, e.g. "--deadline-ms 230": in the command
#   column, not in the key: give such runs their own CSV).
# Real time: the machine's load decides how much the planner searches in a
# cycle, so the load average at the start and the nice level are written
# with each row.
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-build}
shift || true
parts=${*:-biped2d cassie}
# Namespace, $tmp, cleanup of $planner, json (tools/lib-lcm.sh).
lcm_args=("$B" $parts)
lcm_name=imperfect-lcm
lcm_tmp=/tmp/mcplan-imperfect-lcm
planner=
. "$here/lib-lcm.sh"
csv=${IMPERFECT_LCM_OUT:-docs/figures/imperfect-lcm.csv}
seeds=${IMPERFECT_LCM_SEEDS:-1}
dur=${IMPERFECT_LCM_DURATION:-60}
thr=${IMPERFECT_LCM_THREADS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
mkdir -p "$(dirname "$csv")"
header="part,domain,terrain,seed,duration,terrain_error,terrain_fresh,state_error_pos,state_error_vel,model_error,noise,success,fell_at,distance,cycles,actions_received,action_misses,overruns,planner_planned,planner_deadline_misses,planner_wall_ms_max,sim_seconds_per_cycle_mean,terrain_maps,state_estimates,estimates_refused,planner_rejected_domain,planner_rejected_value,estimator,est_cycles,est_refused,est_base_fixes,est_velocity_fixes,est_kalman_updates,est_map_fixes,est_id_updates,planner_preset_flags,load_average,nice,threads,started_utc,commit,command"
# An older layout (before the daemon estimated): kept beside, not mixed.
if [ -s "$csv" ] && [ "$(head -1 "$csv")" != "$header" ]; then
  mv "$csv" "${csv%.csv}-v1.csv"
  echo "imperfect-lcm: $csv had another layout; kept as ${csv%.csv}-v1.csv"
fi
[ -s "$csv" ] || echo "$header" >"$csv"
commit=$(git -C "$here/.." rev-parse --short HEAD 2>/dev/null || echo unknown)

# run PART SEED: one real-time run of a part.
run() {
  local part=$1 seed=$2 world plan errors
  case "$part" in
    biped2d|biped2d-exact|biped2d-paper|biped2d-model|biped2d-model-paper|biped2d-state|biped2d-state-paper)
      world="--domain biped2d --terrain gaps --terrain-seed $seed --seed $seed"
      plan="--preset robot --planner mcds --horizon 3 --budget 30 --threads $thr"
      errors="--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1 --noise 0.015" ;;
    cassie|cassie-exact|cassie-paper)
      world="--domain cassie --terrain course --terrain-seed $seed --seed $seed"
      plan="--preset robot --planner mcds --horizon 4.5 --budget 30 --threads $thr"
      errors="--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1" ;;
    *) echo "imperfect-lcm: unknown part '$part' (biped2d, cassie, their -exact and -paper;" \
            "biped2d-model, biped2d-state and their -paper)" >&2
       return 2 ;;
  esac
  case "$part" in
    *-model|*-model-paper) errors="--model-error 0.1" ;;
    *-state|*-state-paper) errors="--state-error-pos 0.01 --state-error-vel 0.05" ;;
  esac
  case "$part" in
    *-exact) errors= ;;
    *-paper) plan="--preset paper --planner mcds ${plan#*--planner mcds }" ;;
  esac
  local te=0 tf=0 sp=0 sv=0 me=0 no=0
  [ -n "$errors" ] && { te=${errors#*--terrain-error }; te=${te%% *}; tf=1
    sp=${errors#*--state-error-pos }; sp=${sp%% *}; sv=${errors#*--state-error-vel }; sv=${sv%% *}
    me=${errors#*--model-error }; me=${me%% *}; }
  case "$errors" in *--noise*) no=${errors#*--noise }; no=${no%% *} ;; esac
  key="$part,$(echo "$world" | cut -d' ' -f2),$(echo "$world" | cut -d' ' -f4),$seed,$dur,$te,$tf,$sp,$sv,$me,$no,"
  if grep -q "^$key" "$csv"; then
    echo "  $part seed $seed: in $csv already"
    return 0
  fi
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  local started; started=$(date -u +%Y-%m-%dT%H:%M:%SZ)
  local niceness; niceness=$(nice)
  # The planner is told the errors (its estimator's noise model; the preset
  # expands by them as in mcplan-run); it injects none.
  local more=${IMPERFECT_LCM_PLANNER_FLAGS:-}
  local pcmd="mcplan-planner $world $plan${errors:+ $errors}${more:+ $more}"
  local scmd="mcplan-sim --robot $world --planner mcds${errors:+ $errors} --duration $dur"
  echo "  $part seed $seed (load $load, nice $niceness): $pcmd & $scmd"
  "$B/mcplan-planner" $world $plan $errors $more --json >"$tmp/p.json" 2>"$tmp/p.err" &
  planner=$!
  for _ in $(seq 200); do grep -q listening "$tmp/p.err" 2>/dev/null && break; sleep 0.05; done
  "$B/mcplan-sim" --robot $world --planner mcds $errors --duration "$dur" --json \
    >"$tmp/s.json" 2>"$tmp/s.err"
  local rc=$?
  kill -TERM "$planner"; wait "$planner"
  planner=
  if [ "$rc" != 0 ] || [ ! -s "$tmp/s.json" ] || [ ! -s "$tmp/p.json" ]; then
    echo "imperfect-lcm: run failed ($rc): $scmd" >&2
    cat "$tmp/s.err" "$tmp/p.err" >&2
    return 1
  fi
  local s=$tmp/s.json p=$tmp/p.json
  local row
  row="$key$(json "$s" success),$(json "$s" fell_at),$(json "$s" distance),$(json "$s" cycles)"
  row="$row,$(json "$s" actions_received),$(json "$s" action_misses),$(json "$s" overruns)"
  row="$row,$(json "$p" planned),$(json "$p" deadline_misses),$(json "$p" wall_ms_max)"
  row="$row,$(json "$s" sim_seconds_per_cycle_mean),$(json "$s" terrain_maps)"
  row="$row,$(json "$s" state_estimates),$(json "$s" estimates_refused)"
  row="$row,$(json "$p" rejected_domain),$(json "$p" rejected_value)"
  row="$row,$(json "$p" estimator),$(json "$p" est_cycles),$(json "$p" est_refused)"
  row="$row,$(json "$p" est_base_fixes),$(json "$p" est_velocity_fixes),$(json "$p" est_kalman_updates)"
  row="$row,$(json "$p" est_map_fixes),$(json "$p" est_id_updates),\"$(json "$p" preset_flags)\""
  row="$row,$load,$niceness,$thr,$started,$commit,\"$pcmd & $scmd\""
  echo "$row" >>"$csv"
  echo "    success $(json "$s" success), fell at $(json "$s" fell_at), $(json "$s" cycles) cycles," \
       "$(json "$s" distance) m; deadline misses $(json "$p" deadline_misses) of" \
       "$(json "$p" planned) planned; action misses $(json "$s" action_misses);" \
       "$(json "$s" sim_seconds_per_cycle_mean) simulated s a cycle;" \
       "estimator $(json "$p" estimator): $(json "$p" est_base_fixes) base fixes," \
       "$(json "$p" est_kalman_updates) Kalman updates, $(json "$p" est_map_fixes) map fixes;" \
       "preset: $(json "$p" preset_flags)"
}

echo "imperfect-lcm: $parts, seeds $seeds, $dur s each, real time; rows in $csv"
status=0
for part in $parts; do
  for seed in $seeds; do run "$part" "$seed" || status=1; done
done
exit $status
