#!/bin/bash
# Seed 000, the 1:2 internal resonance with whirl's own film (validation/seed000/README.md):
# models/seed000_internal_resonance.yaml (long pi-film bearing, C = 1e-3, static load
# Q0 = 0.0038, PD control kp = 0.0046505073043, kd = 1e-3, set point at the equilibrium).
#  1. the static equilibrium against the closed-form long-bearing load capacity, computed
#     here: |f(eps)| = Q0 with f_r = -K eps^2/((2+eps^2)(1-eps^2)), f_t = (pi K/2) eps/
#     ((2+eps^2) sqrt(1-eps^2)), K = 2 C, spin 1; attitude atan2(f_t, -f_r) from the load.
#  2. whirl modal: damped frequencies 1:2 (kp was tuned for it by seed000_ir.c tune from the
#     film's analytic Jacobian and LAPACK) to 1e-6.
#  3. whirl transient, forced at W = omega2: below the threshold (Fy = 8e-5) no motion at W/2
#     and the y amplitude at W of the linear system, 4.28864e-3; above it (Fy = 1.5e-4) the
#     saturation: the x amplitude at W held at the multiple-scales 2.33021e-3 (its linear
#     value would be 3.2920e-3), and mode 1 at W/2 grown to the predicted a1y = 0.0421928.
#     Predictions: seed000_ir predict (first-order averaging with the film's quadratic terms
#     at the equilibrium, independent of the transient).  Bounds: 1e-3 (linear, 100 x rtol
#     over ~300 periods plus the 1e-4 rest of the start), 3 % on the saturated amplitude and
#     10 % on a1 (the next order of the expansion: a1 / (1 - eps0) = 0.44 here, measured
#     +1.5 % and +4.2 %).
# Usage: seed000_ir.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
M="$ROOT/models/seed000_internal_resonance.yaml"

"$WHIRL" static "$M" --json > "$tmp/static.json" 2> "$tmp/err"
check "static runs ($(cat "$tmp/err"))" $?
python3 - "$tmp/static.json" <<'PY'
import json, math, sys
C, Q0 = 1e-3, 0.0038
K = 2 * C
def f(e):
    fr = -K * e * e / ((2 + e * e) * (1 - e * e)); ft = 0.5 * math.pi * K * e / ((2 + e * e) * math.sqrt(1 - e * e))
    return fr, ft
lo, hi = 0.0, 0.999
for _ in range(200):
    mid = 0.5 * (lo + hi)
    if math.hypot(*f(mid)) < Q0: lo = mid
    else: hi = mid
e = 0.5 * (lo + hi); fr, ft = f(e)
phi = -math.pi / 2 + math.atan2(ft, -fr)
x, y = e * math.cos(phi), e * math.sin(phi)
d = json.load(open(sys.argv[1]))
node = d["nodes"][0]
ux, uy = node["ux_m"], node["uy_m"]
print("equilibrium closed form (%.12f, %.12f) eps %.10f, whirl static (%.12f, %.12f)" % (x, y, e, ux, uy))
assert abs(ux - x) < 1e-9 and abs(uy - y) < 1e-9
PY
check "static equilibrium vs the closed-form load capacity" $?

"$WHIRL" modal "$M" 2> /dev/null > "$tmp/modal.txt"
check "modal runs" $?
python3 - "$tmp/modal.txt" <<'PY'
import sys, math
rows = [l.split() for l in open(sys.argv[1]) if l.split() and l.split()[0] in ("1", "2")]
f1, f2 = float(rows[0][1]), float(rows[1][1])
print("modal: %.6g Hz, %.6g Hz, ratio %.8f (seed000_ir: 0.09458712822, 0.1891742564 rad/s)" % (f1, f2, f2 / f1))
assert abs(f2 / f1 - 2) < 1e-4          # the table's 5 digits
assert abs(2 * math.pi * f1 / 0.09458712822 - 1) < 1e-4 and abs(2 * math.pi * f2 / 0.1891742564 - 1) < 1e-4
PY
check "damped frequencies 1:2" $?

for F in 8e-5 1.5e-4; do
  sed "s/fy: 1.5e-4, freq/fy: $F, freq/" "$M" > "$tmp/m_$F.yaml"
  "$WHIRL" transient "$tmp/m_$F.yaml" --t-end 60000s --dt-out 0.5s --constant-speed --offset all:x:1e-3 \
    --rtol 1e-8 --out "$tmp/r_$F" --quiet > /dev/null 2> "$tmp/err"
  check "transient Fy = $F runs ($(cat "$tmp/err"))" $?
  python3 "$ROOT/validation/seed000/ir_post.py" "$tmp/r_$F/transient.csv" 0.1891742564 10000 \
    0.54544717880457982 -0.71541629966582754 > "$tmp/amp_$F.txt"
  check "harmonic amplitudes Fy = $F" $?
done
python3 - "$tmp/amp_8e-5.txt" "$tmp/amp_1.5e-4.txt" <<'PY'
import sys
lo = list(map(float, open(sys.argv[1]).read().split())); hi = list(map(float, open(sys.argv[2]).read().split()))
# t0 t1 a1x a1y a2x a2y mean_x mean_y
print("Fy 8e-5: a1y %.3g, Ay_W %.6g (linear 4.28864e-3)" % (lo[3], lo[5]))
print("Fy 1.5e-4: Ax_W %.6g (saturated 2.33021e-3, linear 3.2920e-3), a1y %.6g (0.0421928)" % (hi[4], hi[3]))
assert lo[3] < 1e-4 and lo[2] < 1e-4
assert abs(lo[5] / 4.28864e-3 - 1) < 1e-3
assert abs(hi[4] / 2.33021e-3 - 1) < 0.03
assert abs(hi[3] / 0.0421928 - 1) < 0.10
PY
check "below threshold linear, above it saturated (multiple scales)" $?
echo "seed000_ir: $n_pass passed, $n_fail failed"
[ $n_fail -eq 0 ]
