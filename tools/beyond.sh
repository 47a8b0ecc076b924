#!/bin/bash
# The "Beyond the paper" figure (README.md): MCDS's discrepancy generators
# (uniform, hazard, learned) without and with --reuse against the budget,
# from a results CSV of mcplan-experiment (docs/figures/beyond-fig4.csv).
# Usage: tools/beyond.sh RESULTS.csv OUTDIR   (BUILD=build by default)
set -euo pipefail
in=${1:?results CSV}; out=${2:?output dir}
BUILD=${BUILD:-build}
command -v gnuplot >/dev/null || { echo "beyond: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
mkdir -p "$out"
"$BUILD/mcplan-experiment" --report "$in" --summary "$out/beyond-summary.csv" \
    --summary-md "$out/beyond-summary.md" > "$out/beyond-summary.txt"
# One data file per configuration label: budget, rate, lo, hi, vel, lo, hi.
for lab in mcds mcds/hazard mcds/learned mcds+reuse mcds/hazard+reuse mcds/learned+reuse; do
  f="$out/beyond_$(echo "$lab" | tr '/+' '__').dat"
  awk -F, -v lab="$lab" 'NR > 1 && $3 == lab {
      v = ($15 == "") ? "NaN" : $15; lo = ($16 == "") ? "NaN" : $16; hi = ($17 == "") ? "NaN" : $17
      print $5, $11, $12, $13, v, lo, hi }' "$out/beyond-summary.csv" | sort -g > "$f"
done
trials=$(awk -F, 'NR > 1 { if ($9 > m) m = $9 } END { print m }' "$out/beyond-summary.csv")
if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then png=pngcairo; else png=png; fi
for t in svg "$png"; do
  ext=$([ "$t" = svg ] && echo svg || echo png)
  gnuplot -e "dir='$out'; term='$t'; ext='$ext'; trials='$trials'" tools/beyond.gp
done
echo "beyond: $out/beyond.svg, $out/beyond.png, $out/beyond-summary.md"
