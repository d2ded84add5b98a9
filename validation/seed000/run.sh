#!/bin/bash
# Regenerates validation/seed000: the tests, the four chaos maps (direct and squeeze-film
# readings of eq. 28 in the (eta, Q) plane at the Fig. 4a parameters and the (w, Q) plane at
# the Fig. 5 parameters), the map figures and the chaotic/periodic pair.
#   validation/seed000/run.sh [--full] [BUILD_DIR]    (default BUILD_DIR build-s000)
# Default: 31 x 31 maps (~2 min on one core); --full: the chapter's 121 x 121 (712 CPU-s, 28 min
# wall on a 2-core machine at load ~7; its CSVs are stored gzipped). Then run_ir.sh (the 1:2
# internal resonance, ~1 min).
set -eu
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
N=31
[ "${1:-}" = "--full" ] && { N=121; shift; }
B=$(cd "$ROOT" && realpath "${1:-build-s000}")
W="$B/whirl"
OUT="$ROOT/validation/seed000/figures"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
bash "$ROOT/tests/cli/seed000_mhd.sh" "$W" "$ROOT"
LIBS=$(sed -e 's/.* -o whirl //' "$B/CMakeFiles/whirl_cli.dir/link.txt" | sed "s|libwhirl.a|$B/libwhirl.a|")
cc -O2 -std=c11 -D_GNU_SOURCE -I"$ROOT/include" "$ROOT/validation/seed000/seed000_figs.c" -o "$TMP/figs" $LIBS
# Fig. 4a parameters (C = 0.03: mu = C / 48; alpha_m = 0.001, gamma_m = 450) from the Fig. 5 files
for r in direct squeeze; do
  f="$ROOT/models/seed000_mhd_rotor.yaml"; [ $r = squeeze ] && f="$ROOT/models/seed000_mhd_rotor_squeeze.yaml"
  sed -e 's/viscosity: 4.1666666666666667e-3/viscosity: 6.25e-4/' -e 's/kp: 500, kd: 0.0/kp: 450, kd: 0.001/' \
      -e 's/Fig. 5 parameters/Fig. 4a parameters/' "$f" > "$TMP/fig4a_$r.yaml"
  grep -q "kp: 450, kd: 0.001" "$TMP/fig4a_$r.yaml"
  cp "$f" "$TMP/fig5_$r.yaml"
done
COMMON="--kind chaos --t-end 200s --discard 0.6666666666666666 --kappa 0.3333333333333333
        --offset 1:x:1e-8,1:y:1e-8 --samples 64 --quiet"
for r in direct squeeze; do
  nice -n 10 "$W" sweep "$TMP/fig4a_$r.yaml" --param "magnetic_controls[0].eta=1e-7:0.0017:$N" \
    --param2 "harmonic_loads[0].fy=0.00125:0.00185:$N" $COMMON --out "$TMP/etaQ_$r"
  nice -n 10 "$W" sweep "$TMP/fig5_$r.yaml" --param "frequency=0.25:1.2:$N" \
    --param2 "harmonic_loads[0].fy=0.0015:0.0022:$N" $COMMON --out "$TMP/wQ_$r"
  cp "$TMP/etaQ_$r/sweep.csv" "$OUT/etaQ_${r}_${N}x${N}.csv"
  cp "$TMP/wQ_$r/sweep.csv" "$OUT/wQ_${r}_${N}x${N}.csv"
  [ $N -gt 31 ] && gzip -9nf "$OUT/etaQ_${r}_${N}x${N}.csv" "$OUT/wQ_${r}_${N}x${N}.csv"
  "$TMP/figs" map "$TMP/etaQ_$r/sweep.csv" "eta (elastic weight)" "$OUT/map_etaQ_$r.png" "(eta, Q), Fig. 4a, $r reading"
  "$TMP/figs" map "$TMP/wQ_$r/sweep.csv" "w [spin]" "$OUT/map_wQ_$r.png" "(w, Q), Fig. 5, $r reading"
done
mv "$OUT/map_etaQ_squeeze.png" "$OUT/map_etaQ_sq.png"; mv "$OUT/map_wQ_squeeze.png" "$OUT/map_wQ_sq.png"
"$TMP/figs" pair "$ROOT/models/seed000_mhd_rotor_squeeze.yaml" 0.87 0.00177 "$OUT/pair_chaotic_sq.png" "squeeze reading"
"$TMP/figs" pair "$ROOT/models/seed000_mhd_rotor_squeeze.yaml" 1.2 0.0017 "$OUT/pair_periodic_sq.png" "squeeze reading"
"$TMP/figs" pair "$ROOT/models/seed000_mhd_rotor.yaml" 0.87 0.00177 "$OUT/pair_chaotic_direct.png" "direct reading"
echo "validation/seed000: figures and maps (${N} x ${N}) in $OUT"
bash "$ROOT/validation/seed000/run_ir.sh" "$B"
