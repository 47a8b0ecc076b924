#!/usr/bin/env bash
# Why the paper's MCDS falls when its model is wrong (docs/results/imperfect.md,
# "Why"): for each error alone, TRIALS runs of mcplan-run --diagnose (MCDS,
# gap terrain, horizon 3 s, budget 30 s; run k walks --terrain-seed k --seed
# k), the success count and the view's measurements: the one-cycle prediction
# error of the body (x, z, pitch, vx, RMS over the cycles), how often a stance
# foot starts a cycle more than 5 mm inside or above the planner's ground, and
# the largest such gap; then where the map's error matters (--exact-near: the
# map exact for platforms beginning within D m ahead) and which part of it
# (heights or edges, by the ground fix that corrects heights under the feet).
# One CSV row per case to docs/figures/imperfect-why.csv.
#   bash tools/imperfect-why.sh [BUILD]     (TRIALS=20)
set -eu
b=${1:-build}
n=${TRIALS:-20}
out=docs/figures/imperfect-why.csv
cases=(
  "none|"
  "terrain 1 cm|--terrain-error 0.01"
  "terrain 2 cm|--terrain-error 0.02"
  "terrain 2 cm + ground fix|--terrain-error 0.02 --ground-fix"
  "terrain 2 cm exact within 0.5 m|--terrain-error 0.02 --exact-near 0.5"
  "terrain 2 cm exact within 1 m|--terrain-error 0.02 --exact-near 1"
  "terrain 2 cm exact within 3 m|--terrain-error 0.02 --exact-near 3"
  "terrain 2 cm re-measured|--terrain-error 0.02 --terrain-error-fresh"
  "terrain 2 cm re-measured + fusion + ground fix|--terrain-error 0.02 --terrain-error-fresh --map-fusion --ground-fix"
  "state 1 cm|--state-error-pos 0.01"
  "state 0.05 m/s|--state-error-vel 0.05"
  "model 10 %|--model-error 0.1"
  "model 20 %|--model-error 0.2"
)
echo "case,flags,trials,successes,pred_x_rms,pred_z_rms,pred_pitch_rms,pred_vx_rms,contact_off_per_cycle,contact_gap_max_mean,height_fixes_per_trial,command" > "$out.tmp"
for c in "${cases[@]}"; do
  name=${c%%|*}
  flags=${c#*|}
  ok=0 px=0 pz=0 pp=0 pv=0 off=0 cyc=0 gap=0 fixes=0
  for k in $(seq 1 "$n"); do
    # shellcheck disable=SC2086
    j=$(nice -n 19 "$b/mcplan-run" --planner mcds --terrain gaps --terrain-seed "$k" --seed "$k" \
        --json --diagnose $flags)
    v() { printf '%s' "$j" | tr ',{}' '\n\n\n' | sed -n "s/^ *\"$1\": //p" | head -1; }
    [ "$(v success)" = true ] && ok=$((ok + 1))
    px=$(awk -v a="$px" -v b="$(v pred_x_rms)" 'BEGIN{print a + b * b}')
    pz=$(awk -v a="$pz" -v b="$(v pred_z_rms)" 'BEGIN{print a + b * b}')
    pp=$(awk -v a="$pp" -v b="$(v pred_pitch_rms)" 'BEGIN{print a + b * b}')
    pv=$(awk -v a="$pv" -v b="$(v pred_vx_rms)" 'BEGIN{print a + b * b}')
    off=$((off + $(v contact_inside) + $(v contact_above)))
    cyc=$((cyc + $(v cycles)))
    gap=$(awk -v a="$gap" -v b="$(v contact_gap_max)" 'BEGIN{print a + (b < 0 ? -b : b)}')
    fixes=$((fixes + $(v height_fixes)))
  done
  awk -v name="$name" -v flags="$flags" -v n="$n" -v ok="$ok" -v px="$px" -v pz="$pz" \
      -v pp="$pp" -v pv="$pv" -v off="$off" -v cyc="$cyc" -v gap="$gap" -v fixes="$fixes" \
      -v cmd="mcplan-run --planner mcds --terrain gaps --terrain-seed K --seed K --json --diagnose $flags" \
      'BEGIN { printf "%s,%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%.4f,%.1f,%s\n", name, flags, n, ok,
               sqrt(px / n), sqrt(pz / n), sqrt(pp / n), sqrt(pv / n), off / cyc, gap / n,
               fixes / n, cmd }' >> "$out.tmp"
  echo "imperfect-why: $name: $ok/$n" >&2
done
mv "$out.tmp" "$out"
column -s, -t < "$out" | cut -c1-160
