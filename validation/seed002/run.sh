#!/bin/bash
# Regenerate the seed-002 validation (validation/seed002/README.md).
#   validation/seed002/run.sh [--full] [--out DIR] [--whirl BINARY]
# Default (fast): 17 values of A over 0 .. 8e-4 m (step 5e-5 m), 4 s runs
# (229 excitation periods), the first half discarded.  --full: 81 values
# (step 1e-5 m), 20 s runs.  Runs under `nice -n 10` on 2 OpenMP threads.
# Writes into DIR (default validation/seed002/out, not committed): one
# directory per sweep (sweep.json, sweep.csv, bifurcation.svg, poincare_N.svg,
# phase_N.svg, spectrum_N.svg at A = 3e-4, 5e-4, 7e-4 m), timings.txt, the
# long-run checks (longrun.txt, long_k1e6_j1/), the modal half-speed whirl
# (whirl_modes.txt), summary.txt and the figures (fig/, copied to
# validation/seed002/fig/ for the README).
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
WHIRL=${WHIRL:-$ROOT/build/whirl}
OUT=$HERE/out
N=17
TEND=4s
LONG=40s
while [ $# -gt 0 ]; do
  case $1 in
    --full) N=81; TEND=20s; LONG=200s ;;
    --out) OUT=$2; shift ;;
    --whirl) WHIRL=$2; shift ;;
    *) echo "usage: $0 [--full] [--out DIR] [--whirl BINARY]" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$WHIRL" ] || { echo "run.sh: no whirl binary at $WHIRL (build first, or --whirl)" >&2; exit 1; }
mkdir -p "$OUT/models"
CORR=$ROOT/models/seed002_journal_sleeves.yaml
PRINTED=$ROOT/models/seed002_printed.yaml
: > "$OUT/timings.txt"
echo "# sweep  A values  run length  wall time [s]" >> "$OUT/timings.txt"

sweep() { # name model probe [extra options...]
  local name=$1 model=$2 probe=$3; shift 3
  local t0 t1
  t0=$(date +%s.%N)
  nice -n 10 "$WHIRL" sweep "$model" --param base_motion.y=0:8e-4:$N --t-end $TEND --discard 0.5 \
    --probe "$probe" --at 3e-4,5e-4,7e-4 --threads 2 --out "$OUT/$name" --quiet "$@" \
    2> "$OUT/$name.log" || { cat "$OUT/$name.log" >&2; return 1; }
  t1=$(date +%s.%N)
  printf "%-24s %4d  %6s  %8.1f\n" "$name" $N $TEND "$(echo "$t1 - $t0" | bc)" >> "$OUT/timings.txt"
  echo "$name: $(head -c 300 "$OUT/$name.log")"
}

# corrected model: k = 1e10, 1e8, 1e6 N/m; a = 0.5, 0.4, 0.2 l; journal 1
# (and journal 2 for the asymmetric cases)
for k in 1e10 1e8 1e6; do
  for a in 0.5 0.4 0.2; do
    m=$OUT/models/corr_k${k}_a$a.yaml
    python3 "$HERE/case.py" "$CORR" "$m" --k $k --a $a
    sweep corr_k${k}_a${a}_j1 "$m" 1:r
    [ $a = 0.5 ] || sweep corr_k${k}_a${a}_j2 "$m" 2:r
  done
done

# printed variant (k = 1e10; a = 0.5, 0.4 l).  With gravity and Q it has no
# static equilibrium (whirl static refuses; README.md), so it is run unloaded
# (the paper's equations with Q = 0) from a relative offset of the journals
# eps0 = 0.1 (rotor 1e-6 m in x): the exact centre is a non-smooth point of the
# printed force (attitude from the absolute position), where IDA cannot start.
"$WHIRL" static "$PRINTED" > "$OUT/printed_static.txt" 2>&1 || true
for a in 0.5 0.4; do
  m=$OUT/models/printed_k1e10_a$a.yaml
  python3 "$HERE/case.py" "$PRINTED" "$m" --k 1e10 --a $a --unloaded
  sweep printed_k1e10_a${a}_j1 "$m" 1:r --offset 3:x:1e-6
done

# half-speed whirl: modal eigenvalue at each mounting (a = 0.5 l)
: > "$OUT/whirl_modes.txt"
for k in 1e10 1e8 1e6; do
  "$WHIRL" modal "$OUT/models/corr_k${k}_a0.5.yaml" --modes 14 --json 2>/dev/null |
    python3 -c "
import json, sys
d = json.load(sys.stdin)
for m in d['modes']:
    if m['type'] == 'lateral' and abs(m['wn_rad_s'] - 180) < 5:
        print('k = $k N/m: half-speed whirl %.7f rad/s, Re(lambda) = %.4e 1/s, time constant %.0f s'
              % (m['eig_im'], m['eig_re'], -1 / m['eig_re']))
        break" >> "$OUT/whirl_modes.txt"
done

# long run at A = 5e-4 m, k = 1e10 N/m, a = 0.5 l, every section kept: the
# alternating part of the Poincaré points is the free half-speed whirl,
# decaying at the modal rate (whirl_modes.txt)
m=$OUT/models/corr_k1e10_a0.5.yaml
t0=$(date +%s.%N)
nice -n 10 "$WHIRL" sweep "$m" --param base_motion.y=5e-4:5e-4:1 --t-end $LONG --discard 0 --probe 1:r \
  --threads 1 --out "$OUT/longrun" --quiet 2> "$OUT/longrun.log"
t1=$(date +%s.%N)
printf "%-24s %4s  %6s  %8.1f\n" longrun_A5e-4 1 $LONG "$(echo "$t1 - $t0" | bc)" >> "$OUT/timings.txt"
python3 "$HERE/post.py" longrun "$OUT/longrun/sweep.json" > "$OUT/longrun.txt"
# soft mounting: the lightly damped rigid-body modes on the mount (86, 129,
# 146 rad/s, zeta ~ 0.01) are still ringing in the kept half of a 4 s run;
# a 24 s run at A = 5e-4 m shows the spread of D dying out
nice -n 10 "$WHIRL" sweep "$OUT/models/corr_k1e6_a0.5.yaml" --param base_motion.y=5e-4:5e-4:1 --t-end 24s \
  --discard 0.5 --probe 1:r --threads 1 --out "$OUT/long_k1e6_j1" --quiet 2>> "$OUT/longrun.log"
python3 "$HERE/post.py" summary "$OUT" > "$OUT/summary.txt"
python3 "$HERE/plot.py" "$OUT" "$OUT/fig"
cat "$OUT/whirl_modes.txt" "$OUT/longrun.txt" "$OUT/summary.txt" "$OUT/timings.txt"
