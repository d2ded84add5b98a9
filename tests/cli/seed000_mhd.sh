#!/bin/bash
# Seed 000 (rigid rotor in a magneto-hydrodynamic bearing) from model files:
# the linear checks of ../shared/reference/seed-000-mhd-rotor.md by the
# transient against closed forms, the whirl-out of the direct reading of
# eq. 28 (unstable root, wall-contact event, exit 3), the dimensional twin
# against the dimensionless model after scaling, and the squeeze-film reading's
# forced response against the linear closed form.  Expected values are computed
# here from the formulas (python3, cmath), never taken from whirl's output.
# Usage: seed000_mhd.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"

# ---- 1. free response of the linear part (gamma = 1500, alpha = 70) from x(0) = 9.9e-6
# r = x + i y obeys r'' + i alpha r' + gamma r = 0: r = A e^{i w1 t} + B e^{-i w2 t},
# A + B = x0, w1 A = w2 B -> A = x0 w2 / (w1 + w2) = 8.26887e-6, B = 1.63113e-6; the seed prints
# 8.2686044e-6, 1.6313956e-6, 3.2e-5 (A) and 1.6e-4 (B) off these exact values (the reference note:
# "reproduces the chapter's coefficients to about 3e-5").  Bound of the transient: 100 x its
# governing tolerance per period of the fastest component (docs/transient.md); here the absolute
# one, atol_q = 1e-12 m, is larger than rtol |x| (1e-10 x 1e-5 m).
run "$WHIRL" transient "$ROOT/models/seed000_linear.yaml" --t-end 2s --dt-out 1ms --offset 1:x:9.9e-6 \
  --constant-speed --rtol 1e-10 --out "$tmp/free" --quiet
check "free response runs ($err)" $rc
python3 - "$tmp/free/transient.csv" <<'PY'
import csv, math, sys
g, a, x0, rtol = 1500.0, 70.0, 9.9e-6, 1e-10
w1 = (math.sqrt(a * a + 4 * g) - a) / 2; w2 = w1 + a
A = x0 * w2 / (w1 + w2); B = x0 - A
assert abs(w1 - 17.2015) < 5e-5 and abs(w2 - 87.2015) < 5e-5
print("A = %.8e (seed 8.2686044e-6), B = %.8e (seed 1.6313956e-6)" % (A, B))
assert abs(A / 8.2686044e-6 - 1) < 5e-5 and abs(B - 1.6313956e-6) < 5e-5 * x0, (A, B)
rows = [list(map(float, r[:5])) for r in list(csv.reader(open(sys.argv[1])))[1:]]
T = rows[-1][0]
err = max(max(abs(x - (A * math.cos(w1 * t) + B * math.cos(w2 * t))),
              abs(y - (A * math.sin(w1 * t) - B * math.sin(w2 * t)))) for t, _, _, x, y in rows)
bound = 100 * max(rtol * x0, 1e-12) * (T * w2 / (2 * math.pi))
print("free response: max error %.3g m, bound %.3g m" % (err, bound))
assert err <= bound, (err, bound)
PY
check "free response vs A cos w1 t + B cos w2 t" $?

# ---- 2. forced undamped response F sin(Omega t) (F = 0.005, Omega = 10, tau0 = -pi/2)
# Particular: [[g - W^2, -i W a], [i W a, g - W^2]] [X, Y] = [0, F] (x = Im X e^{iWt}, y = Im Y e^{iWt});
# from rest, plus the free solution that cancels r_p(0), r_p'(0).  The transient is compared with
# the whole closed form, and X, Y are also fitted from it (least squares on cos/sin at W, w1, w2).
run "$WHIRL" transient "$ROOT/tests/models/seed000_linear_forced.yaml" --t-end 5s --dt-out 1ms \
  --constant-speed --rtol 1e-10 --out "$tmp/forced" --quiet
check "forced response runs ($err)" $rc
python3 - "$tmp/forced/transient.csv" <<'PY'
import cmath, csv, math, sys
g, a, F, W, rtol = 1500.0, 70.0, 0.005, 10.0, 1e-10
w1 = (math.sqrt(a * a + 4 * g) - a) / 2; w2 = w1 + a
det = (g - W * W) ** 2 - (W * a) ** 2
X = 1j * W * a * F / det; Y = (g - W * W) * F / det
assert abs(abs(X) - 2.38095e-6) < 5e-12 and abs(Y - 4.7619e-6) < 5e-11, (X, Y)  # seed, 6 and 5 digits
# r_p = x_p + i y_p with x_p = |X| cos Wt, y_p = Y sin Wt
xp = lambda t: abs(X) * math.cos(W * t); yp = lambda t: Y * math.sin(W * t)
r0 = complex(xp(0), yp(0)); v0 = complex(0, Y * W)          # r_p(0), r_p'(0)
# homogeneous r_h = P e^{i w1 t} + S e^{-i w2 t} with r_h(0) = -r0, r_h'(0) = -v0
P = (-v0 - 1j * w2 * r0) / (1j * (w1 + w2)); S = -r0 - P
rows = [list(map(float, r[:5])) for r in list(csv.reader(open(sys.argv[1])))[1:]]
T = rows[-1][0]
err = 0.0
for t, _, _, x, y in rows:
    r = complex(xp(t), yp(t)) + P * cmath.exp(1j * w1 * t) + S * cmath.exp(-1j * w2 * t)
    err = max(err, abs(x - r.real), abs(y - r.imag))
scale = abs(Y) + abs(P) + abs(S)
bound = 100 * max(rtol * scale, 1e-12) * (T * w2 / (2 * math.pi))  # atol_q = 1e-12 m governs
print("forced response: max error %.3g m, bound %.3g m" % (err, bound))
assert err <= bound, (err, bound)
# least-squares fit of x and y on {cos, sin} at W, w1, w2 (normal equations, Gaussian elimination)
def fit(col):
    fs = [W, w1, w2]
    basis = lambda t: [f(w * t) for w in fs for f in (math.cos, math.sin)]
    n = 6; N = [[0.0] * n for _ in range(n)]; b = [0.0] * n
    for row in rows:
        phi = basis(row[0])
        for i in range(n):
            b[i] += phi[i] * row[col]
            for j in range(n): N[i][j] += phi[i] * phi[j]
    for i in range(n):
        p = max(range(i, n), key=lambda k: abs(N[k][i])); N[i], N[p] = N[p], N[i]; b[i], b[p] = b[p], b[i]
        for k in range(i + 1, n):
            f = N[k][i] / N[i][i]
            for j in range(i, n): N[k][j] -= f * N[i][j]
            b[k] -= f * b[i]
    c = [0.0] * n
    for i in reversed(range(n)): c[i] = (b[i] - sum(N[i][j] * c[j] for j in range(i + 1, n))) / N[i][i]
    return c
cx, cy = fit(3), fit(4)
print("fitted X = %.6e (cos), Y = %.6e (sin); seed 2.38095e-6, 4.7619e-6" % (cx[0], cy[1]))
assert abs(cx[0] - 2.38095e-6) < 5e-12 + bound and abs(cx[1]) < bound  # seed digits + transient error
assert abs(cy[1] - 4.7619e-6) < 5e-11 + bound and abs(cy[0]) < bound
PY
check "forced response vs the closed form and the seed's X, Y" $?

# ---- 3. the direct reading of eq. 28 at Fig. 5: unstable centre, whirl-out, contact event
# At the centre the film (K = 2C, C = 0.2) adds damping pi C and cross stiffness pi C / 2;
# with k = eta gamma_m = 0.05: roots of l^2 + pi C l + k -/+ i pi C / 2 = 0.
M="$ROOT/models/seed000_mhd_rotor.yaml"
run "$WHIRL" modal "$M" --json --quiet
check "modal of the direct reading exits 0 ($err)" $rc
echo "$out" > "$tmp/modal.json"
python3 - "$tmp/modal.json" <<'PY'
import cmath, json, math, sys
d = json.load(open(sys.argv[1]))
C, k = 0.2, 1e-4 * 500
c, kc = math.pi * C, math.pi * C / 2
roots = []
for sgn in (1, -1):
    s = cmath.sqrt(c * c - 4 * (k - sgn * 1j * kc))
    roots += [(-c + s) / 2, (-c - s) / 2]
expect = sorted((r for r in roots if r.imag > 0), key=lambda r: r.real)
got = sorted((complex(m["eig_re"], m["eig_im"]) for m in d["modes"] if m["type"] == "lateral"), key=lambda r: r.real)
print("expected", expect, "got", got)
assert len(got) == 2
# 1e-7: at the centre the film's column g/eps is taken at eps = 1e-7 (docs/fluid-film.md)
for e, g in zip(expect, got): assert abs(g - e) <= 1e-7 * abs(e), (g, e)
assert got[-1].real > 0.1  # the forward half-frequency whirl root: +0.1140
assert kc * kc / (c * c) > k  # stable only for k > (kc / c)^2 = 1/4
PY
check "direct reading: linearised roots vs the closed form, one unstable" $?
run "$WHIRL" transient "$M" --t-end 200s --dt-out 20ms --constant-speed --offset 1:x:1e-8,1:y:1e-8 \
  --out "$tmp/direct" --quiet
check "direct reading stops at the wall: exit 3 (got $rc)" $([ $rc -eq 3 ]; echo $?)
echo "$err" | grep -q "journal contact: eps reached eps_max" 
check "contact event message names eps_max (whirl_event.what fits)" $?
python3 - "$tmp/direct/transient.csv" <<'PY'
import csv, math, sys
rows = [list(map(float, r[:5])) for r in list(csv.reader(open(sys.argv[1])))[1:]]
t, x, y = rows[-1][0], rows[-1][3], rows[-1][4]
print("contact at tau = %.4g, eps = %.6f" % (t, math.hypot(x, y)))
assert 20 < t < 200 and abs(math.hypot(x, y) - 0.95) < 1e-6
PY
check "direct reading: eccentricity 0.95 at the event, long before tau = 200" $?

# ---- 4. dimensional twin (1 kg, c = 100 um, omega = 300 rad/s): x(t) = c X(tau), t = tau / omega.
# Started from X = Y = 1e-2 so that the SI run's absolute tolerances (1e-12 m = 1e-8 c, 1e-9 m/s)
# stay below 1e-6 of the motion; bound 1e-4 of the largest |X| over tau <= 60 (the whirl-out growth).
run "$WHIRL" transient "$M" --t-end 90s --dt-out 50ms --constant-speed --offset 1:x:1e-2,1:y:1e-2 \
  --rtol 1e-9 --out "$tmp/dimless" --quiet
check "dimensionless run stops at contact (rc $rc)" $([ $rc -eq 3 ]; echo $?)
run "$WHIRL" transient "$ROOT/tests/models/seed000_mhd_rotor_si.yaml" --t-end 300ms \
  --dt-out 166.66666666666667us --constant-speed --offset 1:x:1e-6,1:y:1e-6 --rtol 1e-9 --out "$tmp/si" --quiet
check "SI run stops at contact (rc $rc)" $([ $rc -eq 3 ]; echo $?)
python3 - "$tmp/dimless/transient.csv" "$tmp/si/transient.csv" <<'PY'
import csv, sys
rd = lambda p: [list(map(float, r[:5])) for r in list(csv.reader(open(p)))[1:]]
a, b = rd(sys.argv[1]), rd(sys.argv[2])
c, w = 1e-4, 300.0
assert abs(a[-1][0] - b[-1][0] * w) <= 1e-4 * a[-1][0], (a[-1][0], b[-1][0] * w)  # contact time
amp = err = 0.0
for ra, rb in zip(a, b):
    if ra[0] > 60: break
    assert abs(rb[0] * w - ra[0]) < 1e-9 * max(1.0, ra[0])
    amp = max(amp, abs(ra[3]), abs(ra[4]))
    err = max(err, abs(rb[3] / c - ra[3]), abs(rb[4] / c - ra[4]))
print("twin: max |X| %.4g, max |x/c - X| %.3g (%.3g of it); contact tau %.6g vs %.6g" % (amp, err, err / amp, a[-1][0], b[-1][0] * w))
assert amp > 0.5 and err <= 1e-4 * amp
PY
check "SI twin = dimensionless model after scaling" $?

# ---- 5. the squeeze-film reading (no spin in the film): stable, forced response = linear closed form
# |Y| = Q / |k - w^2 + i pi C w| with k = eta gamma_m + (1 - eta) kz (Bouc-Wen's initial slope);
# the hysteresis (|z| <= kz |y|, so O(kz / |k - w^2|) = 8e-5) and the squeeze term's
# (pi/2 + asin eps) = (pi/2)(1 + 2 eps/pi + ...): the damping varies by up to 2 eps/pi = 1.3e-3 at
# eps = 2e-3, which moves |Y| by at most (pi C w)^2/|k - w^2 + i pi C w|^2 (0.37) of that: 1e-3.
S="$ROOT/models/seed000_mhd_rotor_squeeze.yaml"
run "$WHIRL" modal "$S" --json --quiet
echo "$out" > "$tmp/modal_s.json"
python3 - "$tmp/modal_s.json" <<'PY'
import json, math, sys
# no spin: l^2 + pi C l + k = 0, both roots real (overdamped), each a pair of x / y modes
d = json.load(open(sys.argv[1]))
C, k = 0.2, 1e-4 * 500
c = math.pi * C
expect = sorted([(-c + math.sqrt(c * c - 4 * k)) / 2, (-c - math.sqrt(c * c - 4 * k)) / 2] * 2)
got = sorted(m["eig_re"] for m in d["modes"] if m["type"] == "lateral")
print("squeeze reading: real roots", got, "expected", expect)
assert len(got) == 4 and all(abs(g - e) <= 1e-7 * abs(e) for g, e in zip(got, expect))
PY
check "squeeze reading: stable, overdamped centre vs the closed form" $?
run "$WHIRL" transient "$S" --t-end 200s --dt-out 20ms --constant-speed --offset 1:x:1e-8,1:y:1e-8 \
  --rtol 1e-8 --out "$tmp/sq" --quiet
check "squeeze reading runs to the end ($err)" $rc
python3 - "$tmp/sq/transient.csv" <<'PY'
import csv, math, sys
rows = [list(map(float, r[:5])) for r in list(csv.reader(open(sys.argv[1])))[1:]]
ys = [r[4] for r in rows if r[0] >= 200 * 2 / 3]
A = (max(ys) - min(ys)) / 2
C, eta, gm, kz, Q, w = 0.2, 1e-4, 500.0, 5.5e-5, 0.00177, 0.87
k = eta * gm + (1 - eta) * kz
Y = Q / abs(complex(k - w * w, math.pi * C * w))
print("squeeze reading: A_y = %.6g, linear closed form %.6g (rel %.2g)" % (A, Y, A / Y - 1))
assert abs(A / Y - 1) < 1e-3
PY
check "squeeze reading: forced amplitude vs the linear closed form" $?

echo "seed000_mhd: $n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
