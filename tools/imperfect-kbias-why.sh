#!/usr/bin/env bash
# Is the Kalman filter's estimate biased by a model error, and do bias
# states (--state-kalman-bias) take it away? (docs/results/imperfect.md,
# "Bias states for a model error"). For each planner (the blind walker on
# flat ground for 15 s; MCDS --preset robot on gaps for 30 s), each model
# error (0, 5 %, 10 %; no identification, --model-id 0) and each QB, runs
# k = 1..TRIALS on --terrain-seed k --seed k with the state error 1 cm /
# 5 cm/s (the preset's --contact-base --state-kalman 0.3), one CSV row a
# run: walked, the estimate's mean error against the truth (its bias) and
# RMS by base coordinate (mcplan-run --diagnose: est_mean, est_rms).
#   bash tools/imperfect-kbias-why.sh [BUILD] [OUT]   (TRIALS=6, QBS="0 0.1")
set -eu
b=${1:-build}
out=${2:-docs/figures/imperfect-tuning-kbias-why.csv}
n=${TRIALS:-6}
qbs=${QBS:-0 0.1}
echo "planner,terrain,model_error,qb,run,success,fell_at,bias_x,bias_z,bias_pitch,bias_vx,bias_vz,bias_w,rms_x,rms_z,rms_pitch,rms_vx,rms_vz,rms_w" >"$out"
for pl in blind mcds; do
  if [ $pl = blind ]; then ter=flat dur=15; else ter=gaps dur=30; fi
  for me in 0 0.05 0.1; do
    for qb in $qbs; do
      for k in $(seq 1 "$n"); do
        j=$("$b"/mcplan-run --planner $pl --preset robot --terrain $ter --duration $dur \
          --terrain-seed "$k" --seed "$k" --state-error-pos 0.01 --state-error-vel 0.05 \
          --model-error $me --model-id 0 --state-kalman-bias $qb --diagnose --json)
        echo "$j" | awk -v pre="$pl,$ter,$me,$qb,$k" '{
          ok = match($0, /"success": true/) ? 1 : 0;
          f = "";
          if (match($0, /"fell_at": [0-9.e+-]+/)) f = substr($0, RSTART + 11, RLENGTH - 11);
          match($0, /"est_mean": \[[^]]*\]/); m = substr($0, RSTART + 13, RLENGTH - 14);
          match($0, /"est_rms": \[[^]]*\]/); r = substr($0, RSTART + 12, RLENGTH - 13);
          gsub(/ /, "", m); gsub(/ /, "", r);
          print pre "," ok "," f "," m "," r }' >>"$out"
      done
    done
  done
done
echo "wrote $out"
