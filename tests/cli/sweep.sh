#!/bin/bash
# `whirl sweep`: bifurcation diagram of a base-excited linear oscillator
# against the closed-form steady state, chaos map files, serial vs OpenMP vs
# MPI (2 ranks on localhost) byte identity, resume after a stop, bad options.
# Usage: sweep.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
same() { # same NAME DIR1 DIR2: every result file equal
  local ok=0
  for f in sweep.json sweep.csv "$4"; do cmp -s "$2/$f" "$3/$f" || ok=1; done
  check "$1" $ok
}

M=$ROOT/tests/models/sweep_oscillator.yaml
CHAOS=(--kind chaos --param base_motion.y=0:8e-4:5 --param2 frequency=0.5:1.5:4 --t-end 90s
       --offset 1:x:1e-3,1:y:1e-3 --lyapunov 3 --quiet)

run "$WHIRL" help sweep
check "help sweep exits 0" $rc
echo "$out" | grep -q -- "--param2" ; check "help lists --param2" $?
"$WHIRL" --help | grep -q "sweep" ; check "sweep in the command list" $?

# Bifurcation: unit mass, k = 1, c = 0.1, base y = A sin(0.8 t).  Closed
# form Y = A (k + i c ν) / (k - m ν² + i c ν) = A (2.7218 - 0.0899i)... at
# the section ν t = 0 (mod 2π): y = Im(Y) = -0.0899 A... computed here by awk.
run "$WHIRL" sweep "$M" --param base_motion.y=0:8e-4:5 --t-end 400s --discard 0.8 --rtol 1e-9 --samples 8 \
  --out "$tmp/bif" --quiet
check "bifurcation exits 0" $rc
for f in sweep.json sweep.csv bifurcation.svg journal-0.txt; do
  [ -s "$tmp/bif/$f" ] ; check "bifurcation writes $f" $?
done
ls "$tmp/bif" | grep -q tmp ; check "no temporaries left" $((1 - $?))
# every section row of A = 8e-4 against the closed form (bound 100 rtol per
# period over 51 periods plus the decayed start, relative: 1e-5)
want=$(awk 'BEGIN { A = 8e-4; nu = 0.8; c = 0.1; nr = 1; ni = c * nu; dr = 1 - nu * nu; di = c * nu;
  den = dr * dr + di * di; yi = A * (ni * dr - nr * di) / den; yr = A * (nr * dr + ni * di) / den;
  printf "%.12e %.12e", yi, nu * yr }')
bad=$(awk -F, -v w="$want" 'BEGIN { split(w, a, " ") } NR > 1 && $1 == 0.0008 {
  n++; e = $5 - a[1]; if (e < 0) e = -e; f = $7 - a[2]; if (f < 0) f = -f;
  if (e > 1e-5 * 2.73 * 8e-4 || f > 1e-5 * 2.73 * 8e-4) b++ } END { print (n >= 10 ? b + 0 : "few") }' "$tmp/bif/sweep.csv")
[ "$bad" = "0" ] ; check "Poincaré points at A = 8e-4 equal the closed-form steady state ($bad off)" $?
# the same again gives the same bytes
run "$WHIRL" sweep "$M" --param base_motion.y=0:8e-4:5 --t-end 400s --discard 0.8 --rtol 1e-9 --samples 8 \
  --out "$tmp/bif2" --quiet
same "bifurcation rerun: same bytes" "$tmp/bif" "$tmp/bif2" bifurcation.svg

# Chaos map: serial (1 thread), OpenMP (2 threads), MPI (2 ranks), resumed
run "$WHIRL" sweep "$M" "${CHAOS[@]}" --threads 1 --out "$tmp/serial" --at 4e-4:1
check "chaos map exits 0" $rc
for f in chaos.svg amplitude.svg phase_0.svg poincare_0.svg spectrum_0.svg; do
  [ -s "$tmp/serial/$f" ] ; check "chaos writes $f" $?
done
grep -q '"chaotic":[[:space:]]*0' "$tmp/serial/sweep.json" ; check "linear oscillator: no chaotic point" $?
grep -q '"lyapunov":[[:space:]]*4' "$tmp/serial/sweep.json" ; check "4 Lyapunov exponents (every 3rd value)" $?
# λ = -ζ ω_n = -0.05 within ζ/S (the state norm of the free decay stays
# within e^{-ζ t} (1 ± ζ/2)); S = the 3 counted periods of 2π/0.5 = 37.7 s:
# 0.0013 (first point: A = 0, ν = 0.5, 7 periods in 90 s, 2/3 discarded)
lam=$(grep -o '"lyapunov_1_s":[[:space:]]*[-0-9.e]*' "$tmp/serial/sweep.json" | head -1 | sed 's/.*:[[:space:]]*//')
near "$lam" -0.05 0.0013 ; check "Lyapunov exponent $lam = -zeta w_n" $?
run "$WHIRL" sweep "$M" "${CHAOS[@]}" --threads 2 --out "$tmp/omp"
same "OpenMP (2 threads) = serial" "$tmp/serial" "$tmp/omp" chaos.svg

WHIRL_SWEEP_STOP_AFTER=7 "$WHIRL" sweep "$M" "${CHAOS[@]}" --threads 2 --out "$tmp/res" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] ; check "stopped run exits 1" $?
[ ! -e "$tmp/res/sweep.json" ] ; check "stopped run writes no results" $?
[ "$(wc -l <"$tmp/res/journal-0.txt")" -eq 8 ] ; check "journal: header + 7 points" $?
printf '12 1 0.0004' >>"$tmp/res/journal-0.txt" # a line cut by a kill
run "$WHIRL" sweep "$M" "${CHAOS[@]}" --threads 2 --out "$tmp/res" --resume
check "resume exits 0" $rc
echo "$out" | grep -q "13 computed now (7 from the journal)" ; check "resume computes only the rest" $?
same "resumed = uninterrupted" "$tmp/serial" "$tmp/res" chaos.svg
cmp -s "$tmp/serial/amplitude.svg" "$tmp/res/amplitude.svg" ; check "resumed amplitude map = uninterrupted" $?
run "$WHIRL" sweep "$M" --kind chaos --param base_motion.y=0:8e-4:6 --t-end 90s --out "$tmp/res" --resume
[ "$rc" -eq 1 ] && echo "$err" | grep -q "different sweep" ; check "resume refuses another sweep's journal" $?

if command -v mpirun >/dev/null 2>&1; then
  # Under the sanitizer build LeakSanitizer reports Open MPI's own
  # allocations (MCA plugins dlclose'd at exit, so no suppression can name
  # them); leaks of whirl's sweep code are checked by the serial runs above.
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    mpirun -n 2 --oversubscribe "$WHIRL" sweep "$M" "${CHAOS[@]}" --threads 1 --out "$tmp/mpi" \
    >"$tmp/out" 2>"$tmp/err"
  rc=$?
  check "mpirun -n 2 exits 0" $rc
  [ -s "$tmp/mpi/journal-1.txt" ] ; check "rank 1 computed points" $?
  same "MPI (2 ranks) = serial" "$tmp/serial" "$tmp/mpi" chaos.svg
  cmp -s "$tmp/serial/amplitude.svg" "$tmp/mpi/amplitude.svg" ; check "MPI amplitude map = serial" $?
else
  echo "skip: mpirun not found, MPI identity not tested"
fi

# bad input: exit 2 for the command line, 1 for the model; nothing written
run "$WHIRL" sweep "$M" --t-end 10s --out "$tmp/x"
[ "$rc" -eq 2 ] ; check "missing --param: exit 2" $?
run "$WHIRL" sweep "$M" --param base_motion.y=0:1 --t-end 10s --out "$tmp/x"
[ "$rc" -eq 2 ] && echo "$err" | grep -q "PATH=FROM:TO:N" ; check "malformed --param: exit 2" $?
run "$WHIRL" sweep "$M" --param base_motion.y=0:1e-4:3 --t-end 10 --out "$tmp/x"
[ "$rc" -eq 2 ] && echo "$err" | grep -q "no unit" ; check "--t-end without unit: exit 2" $?
run "$WHIRL" sweep "$M" --param base_motion.wobble=0:1e-4:3 --t-end 10s --out "$tmp/x"
[ "$rc" -eq 1 ] && echo "$err" | grep -q "wobble" ; check "unknown model path: exit 1 naming it" $?
run "$WHIRL" sweep "$M" --param masses[0].m=-1:1:3 --t-end 10s --out "$tmp/x"
[ "$rc" -eq 1 ] ; check "invalid model at a range end: exit 1" $?
run "$WHIRL" sweep "$M" --param base_motion.y=0:1e-4:3 --t-end 2s --out "$tmp/x"
[ "$rc" -eq 1 ] && echo "$err" | grep -q "period" ; check "run shorter than a period: exit 1" $?
[ ! -e "$tmp/x/sweep.json" ] ; check "failed runs write no results" $?
run "$WHIRL" sweep "$M" --param base_motion.y=0:1e-4:3 --t-end 10s --kind wobble --out "$tmp/x"
[ "$rc" -eq 2 ] ; check "bad --kind: exit 2" $?
run "$WHIRL" sweep "$M" --param base_motion.y=0:1e-4:3 --t-end 10s --probe 9 --out "$tmp/x"
[ "$rc" -eq 1 ] && echo "$err" | grep -q "no node" ; check "unknown probe node: exit 1" $?

echo "$n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
