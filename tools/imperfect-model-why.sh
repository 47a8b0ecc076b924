#!/usr/bin/env bash
# Why MCDS (--preset robot) falls when the world's physical parameters are
# not its model's (docs/results/imperfect.md, "Model error: why and what
# helps"): for each case, TRIALS runs of mcplan-run --diagnose (MCDS with
# --preset robot, gap terrain, horizon 3 s, budget 30 s; run k walks
# --terrain-seed k --seed k), the success count, the one-cycle prediction
# error of the body (RMS) and the mean fall time. Cases: every parameter
# scaled (--model-error F), one parameter alone (--model-error-only K, the
# same draw for it), and the planner given the world's parameters
# (--model-known: a perfect identification). One CSV row per case to
# docs/figures/imperfect-model-why.csv. --model-id 0: the planner on the nominal
# model (the preset would identify it).
#   bash tools/imperfect-model-why.sh [BUILD]     (TRIALS=20)
set -eu
b=${1:-build}
n=${TRIALS:-20}
out=${OUT:-docs/figures/imperfect-model-why.csv}
names=("" "body mass" "pitch inertia" "leg length stiffness" "leg length damping"
       "leg angle stiffness" "leg angle damping" "ground stiffness" "ground damping" "friction")
cases=("none|" "model 10 %|--model-error 0.1" "model 20 %|--model-error 0.2")
for k in 1 2 3 4 5 6 7 8 9; do cases+=("20 %: ${names[$k]} alone|--model-error 0.2 --model-error-only $k"); done
cases+=("model 10 % + told the world's parameters|--model-error 0.1 --model-known"
        "model 20 % + told the world's parameters|--model-error 0.2 --model-known"
        "model 10 % + identified online|--model-error 0.1 --model-id 16 --model-id-sigma 0.002"
        "model 20 % + identified online|--model-error 0.2 --model-id 16 --model-id-sigma 0.002")
# Resumable: the cases already in the CSV are kept, not run again.
if [ -s "$out" ]; then cp "$out" "$out.tmp"; else
  echo "case,flags,trials,successes,pred_x_rms,pred_z_rms,pred_pitch_rms,pred_vx_rms,fell_at_mean,command" > "$out.tmp"
fi
for c in "${cases[@]}"; do
  name=${c%%|*}
  flags=${c#*|}
  if grep -q "^$name," "$out.tmp"; then continue; fi
  # The nominal planner unless the case identifies (the preset would).
  case $flags in *--model-id*) base="" ;; *) base="--model-id 0" ;; esac
  ok=0 px=0 pz=0 pp=0 pv=0 fsum=0 nf=0
  for k in $(seq 1 "$n"); do
    # shellcheck disable=SC2086
    j=$(nice -n 19 "$b/mcplan-run" --planner mcds --preset robot $base --terrain gaps \
        --terrain-seed "$k" --seed "$k" --json --diagnose $flags)
    v() { printf '%s' "$j" | tr ',{}' '\n\n\n' | sed -n "s/^ *\"$1\": //p" | head -1; }
    if [ "$(v success)" = true ]; then ok=$((ok + 1)); else
      fsum=$(awk -v a="$fsum" -v b="$(v fell_at)" 'BEGIN{print a + b}'); nf=$((nf + 1)); fi
    px=$(awk -v a="$px" -v b="$(v pred_x_rms)" 'BEGIN{print a + b * b}')
    pz=$(awk -v a="$pz" -v b="$(v pred_z_rms)" 'BEGIN{print a + b * b}')
    pp=$(awk -v a="$pp" -v b="$(v pred_pitch_rms)" 'BEGIN{print a + b * b}')
    pv=$(awk -v a="$pv" -v b="$(v pred_vx_rms)" 'BEGIN{print a + b * b}')
  done
  awk -v name="$name" -v flags="$flags" -v n="$n" -v ok="$ok" -v px="$px" -v pz="$pz" \
      -v pp="$pp" -v pv="$pv" -v fs="$fsum" -v nf="$nf" \
      -v cmd="mcplan-run --planner mcds --preset robot $base --terrain gaps --terrain-seed K --seed K --json --diagnose $flags" \
      'BEGIN { printf "%s,%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%s,%s\n", name, flags, n, ok,
               sqrt(px / n), sqrt(pz / n), sqrt(pp / n), sqrt(pv / n),
               nf ? sprintf("%.1f", fs / nf) : "", cmd }' >> "$out.tmp"
  echo "imperfect-model-why: $name: $ok/$n" >&2
done
mv "$out.tmp" "$out"
