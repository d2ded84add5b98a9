#!/bin/bash
# Seed 000, the 1:2 internal resonance with whirl's off-centre film (README.md section
# "The 1:2 internal resonance"): tunes kp for exact 1:2 (seed000_ir tune), integrates
# models/seed000_internal_resonance.yaml at 12 forcing amplitudes (whirl transient, T = 6e4,
# 1.2e5 at Fy = 1.2e-4 next to the threshold), takes the harmonic amplitudes at W/2 and W
# over the last 1e4 (ir_post.py) and plots them against the multiple-scales prediction.
#   validation/seed000/run_ir.sh [BUILD_DIR]       (~1 min on one core)
set -eu
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=$(cd "$ROOT" && realpath "${1:-build-s000}")
OUT="$ROOT/validation/seed000/figures"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
LIBS=$(sed -e 's/.* -o whirl //' "$B/CMakeFiles/whirl_cli.dir/link.txt" | sed "s|libwhirl.a|$B/libwhirl.a|")
cc -O2 -std=c11 -D_GNU_SOURCE -I"$ROOT/include" "$ROOT/validation/seed000/seed000_ir.c" -o "$TMP/ir" $LIBS
C=1e-3 Q0=0.0038 KD=1e-3 KP=0.0046505073043 W=0.1891742564
X0=0.54544717880457982 Y0=-0.71541629966582754
"$TMP/ir" tune $C $Q0 $KD
"$TMP/ir" predict $C $Q0 $KD $KP 2e-5 5e-5 8e-5 1e-4 1.1e-4 1.2e-4 1.3e-4 1.5e-4 1.75e-4 2e-4 2.5e-4 3e-4
M="$ROOT/models/seed000_internal_resonance.yaml"
: > "$TMP/data.txt"
for F in 2e-5 5e-5 8e-5 1e-4 1.1e-4 1.2e-4 1.3e-4 1.5e-4 1.75e-4 2e-4 2.5e-4 3e-4; do
  T=60000; [ $F = 1.2e-4 ] && T=120000
  sed "s/fy: 1.5e-4, freq/fy: $F, freq/" "$M" > "$TMP/m.yaml"
  grep -q "fy: $F, freq" "$TMP/m.yaml"
  # all:x: a rigid translation (a node offset pushes through the tangent at speed 0 in
  # older builds, where the film has no stiffness)
  nice -n 10 "$B/whirl" transient "$TMP/m.yaml" --t-end ${T}s --dt-out 0.5s --constant-speed \
    --offset all:x:1e-3 --rtol 1e-8 --out "$TMP/run" --quiet > /dev/null
  echo "$F $(python3 "$ROOT/validation/seed000/ir_post.py" "$TMP/run/transient.csv" $W 10000 $X0 $Y0)" | tee -a "$TMP/data.txt"
done
cp "$TMP/data.txt" "$OUT/ir_transients.txt"
"$TMP/ir" plot $C $Q0 $KD $KP "$TMP/data.txt" "$OUT/ir_saturation.png"
echo "validation/seed000: $OUT/ir_saturation.png, $OUT/ir_transients.txt"
