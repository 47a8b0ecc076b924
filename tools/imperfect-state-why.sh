#!/usr/bin/env bash
# Why the planner falls under a state-estimate error (docs/results/imperfect.md,
# "State estimate error: why and what helps"): for each case, TRIALS runs of
# mcplan-run --diagnose (MCDS with the robot preset's planner settings, gap
# terrain, horizon 3 s, budget 30 s; run k walks --terrain-seed k --seed k,
# k = 1..TRIALS), the successes,
# the mean time walked, the one-cycle prediction error of the body (x, z,
# pitch, vx, RMS), how often a stance foot starts a cycle more than 5 mm off
# the planner's ground, and the estimate's own error against the truth (x, z,
# pitch, vx, vz, pitch rate, RMS). Cases split the error by coordinate
# (--state-error-axes, a diagnosis) and add the estimation options. The
# last column before the command, the planner's ground under the world's
# stance feet against the world's (RMS), came with --foot-fusion; the
# committed imperfect-state-why.csv predates it.
#   bash tools/imperfect-state-why.sh [BUILD] [OUT] [CASES-FILE]   (TRIALS=20)
# CASES-FILE: lines "name|flags" (default: the cases below). The committed
# CSV has the first eleven at TRIALS=20 and the last six at TRIALS=10.
set -eu
b=${1:-build}
out=${2:-docs/figures/imperfect-state-why.csv}
n=${TRIALS:-20}
E="--state-error-pos 0.01 --state-error-vel 0.05"
# The robot preset as it was before it took the estimator (what it still
# stands for without a state error), and the same without the ground fix.
R="--dgen learned --reuse --fall-tau 0.5 --ground-fix"
R0="--dgen learned --reuse --fall-tau 0.5"
cases=(
  "none|$R"
  "1 cm / 0.05 m/s|$R $E"
  "1 cm / 0.05 m/s without the ground fix|$R0 $E"
  "position only (1 cm and 0.01 rad)|$R --state-error-pos 0.01"
  "velocity only (0.05 m/s and rad/s)|$R --state-error-vel 0.05"
  "x only|$R $E --state-error-axes x"
  "z only|$R $E --state-error-axes z"
  "pitch only|$R $E --state-error-axes pitch"
  "vx only|$R $E --state-error-axes vx"
  "vz only|$R $E --state-error-axes vz"
  "pitch rate only|$R $E --state-error-axes w"
  "vx only at 0.025 m/s|$R --state-error-vel 0.025 --state-error-axes vx"
  "pitch only at 0.005 rad|$R --state-error-pos 0.005 --state-error-axes pitch"
  "+ contact base|$R $E --contact-base"
  "+ leg velocity|$R $E --leg-velocity"
  "+ Kalman 0.3|$R $E --state-kalman 0.3"
  "+ contact base + Kalman 0.3 (the robot preset)|$R $E --contact-base --state-kalman 0.3"
)
if [ $# -ge 3 ]; then mapfile -t cases < "$3"; fi
echo "case,flags,trials,successes,walked_mean_s,pred_x_rms,pred_z_rms,pred_pitch_rms,pred_vx_rms,contact_off_per_cycle,est_x_rms,est_z_rms,est_pitch_rms,est_vx_rms,est_vz_rms,est_w_rms,ground_err_rms,command" > "$out.tmp"
for c in "${cases[@]}"; do
  [ -z "$c" ] && continue
  name=${c%%|*}
  flags=${c#*|}
  acc=$(for k in $(seq 1 "$n"); do
    # shellcheck disable=SC2086
    nice -n 19 "$b/mcplan-run" --planner mcds --terrain gaps --horizon 3 \
      --budget 30 --terrain-seed "$k" --seed "$k" --json --diagnose $flags
  done | awk '
    function val(k,   r) { if (match($0, "\"" k "\": [^,}]*")) { r = substr($0, RSTART, RLENGTH); sub(/.*: /, "", r); return r } return 0 }
    { n++; ok += val("success") == "true"; dur += val("duration");
      px += val("pred_x_rms")^2; pz += val("pred_z_rms")^2; pp += val("pred_pitch_rms")^2; pv += val("pred_vx_rms")^2;
      off += val("contact_inside") + val("contact_above"); cyc += val("cycles");
      match($0, /"est_rms": \[[^]]*\]/); s = substr($0, RSTART + 12, RLENGTH - 13); m = split(s, e, ", ");
      for (i = 1; i <= 6; i++) es[i] += e[i]^2; ge += val("ground_err_rms")^2 }
    END { printf "%d,%d,%.2f,%.4f,%.4f,%.4f,%.4f,%.3f", n, ok, dur / n, sqrt(px / n), sqrt(pz / n), sqrt(pp / n), sqrt(pv / n), off / cyc;
          for (i = 1; i <= 6; i++) printf ",%.4f", sqrt(es[i] / n); printf ",%.4f", sqrt(ge / n) }')
  echo "$name,$flags,$acc,mcplan-run --planner mcds --terrain gaps --horizon 3 --budget 30 --terrain-seed K --seed K --json --diagnose $flags" >> "$out.tmp"
  echo "imperfect-state-why: $name: $acc" >&2
done
mv "$out.tmp" "$out"
