#!/bin/bash
# Seed 002 model files (models/seed002_journal_sleeves.yaml, the corrected
# long-bearing model, and models/seed002_printed.yaml, the paper's printed
# forces) against independent numbers.  Usage: seed002_model.sh WHIRL REPO_ROOT
#  1. Static eccentricity of each journal relative to its sleeve vs the long
#     bearing's load capacity (Sommerfeld, Gümbel π-film; reference note
#     fluid-film.md): W = K ω ε sqrt(π²(1-ε²) + 4ε²) / (2 (2+ε²)(1-ε²)),
#     K ω = 12 μ R³ L ω / Δ² = 12 μ R L ω / δ² = 1.378e9 N, inverted here by
#     bisection; the bearing loads from the lever rule; sleeve sag (W + m_s g)/k.
#  2. Modes at soft mounting (k = 1e6 N/m, no mount damping): the film is a
#     near-rigid link (stiffness ~1e14 N/m), so the rotor + sleeves are a rigid
#     body on 2k: bounce sqrt(2k/(m + 2 m_s)), conical Jt ω² ∓ Jp Ω ω = 2k (l/2)²
#     with Jt = I2 + 2 m_s (l/2)²; and the film's neutral half-speed whirl at
#     Ω/2 (at the centre the π-film force is -C (v - (Ω/2) J d), which vanishes
#     for forward whirl at Ω/2), slowly decaying (reference note).
#  3. Sweeps with the journal (a rigid-link slave) as probe, an offset at the
#     rigid-body master, and a 2 s run at A = 6e-4 m (failed at t = 0 with
#     h = hmin before the sweep's step floor followed the excitation period).
#  4. Film rupture: the printed variant throws the journal against the sleeve
#     (outward wedge force): an event, not NaN; the corrected model at the
#     largest A, stiff mounting, stays at ε ~ 1e-5 (exit 0, no event).
. "$(dirname "$0")/lib.sh" "$@"
M="$ROOT/models/seed002_journal_sleeves.yaml"
P="$ROOT/models/seed002_printed.yaml"
CASE="$ROOT/validation/seed002/case.py"

# 1. static eccentricity, symmetric (a = 0.5 l) and asymmetric (a = 0.2 l)
python3 "$CASE" "$M" "$tmp/a02.yaml" --k 1e10 --a 0.2
for a in 0.5 0.2; do
  model=$M
  [ $a = 0.2 ] && model=$tmp/a02.yaml
  run "$WHIRL" static "$model" --json --quiet
  check "static a = $a exits 0 ($err)" $rc
  echo "$out" > "$tmp/static.json"
  python3 - "$tmp/static.json" $a <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1])); a = float(sys.argv[2])
u = {n["label"]: (n["ux_m"], n["uy_m"]) for n in d["nodes"]}
mu, R, L, c, w, g, l = 0.319, 0.1, 0.1, 1e-5, 360.0, 9.81, 1.0
m, ms, Q, k = 246.615, 10.8511, 2419.29, 1e10
Kw = 12 * mu * R**3 * L * w / c**2
assert abs(Kw - 12 * mu * R * L * w / (c / R) ** 2) < 1e-6 * Kw
print("force scale 12 mu R L omega / delta^2 = %.6g N (the reference note's 1.4e8 N is 10x too small)" % Kw)
def W(e):  # long-bearing pi-film load capacity
    return Kw * e * math.sqrt(math.pi**2 * (1 - e * e) + 4 * e * e) / (2 * (2 + e * e) * (1 - e * e))
def eps_of(load):
    lo, hi = 0.0, 0.999
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if W(mid) < load else (lo, mid)
    return 0.5 * (lo + hi)
loads = {1: m * g / 2 + Q * (l - a) / l, 2: m * g / 2 + Q * a / l}
for j, s in ((1, 11), (2, 12)):
    e_want = eps_of(loads[j])
    dx, dy = u[j][0] - u[s][0], u[j][1] - u[s][1]
    # attitude ~90 deg: the journal sits beside the load line (+x, the
    # spin sense from -y); the along-load part eps c cos(psi) ~ 1e-17 m is
    # below the resolution of the absolute positions (~2.5e-7 m)
    e_got = dx / c
    rel = abs(e_got - e_want) / e_want
    print("journal %d: load %.2f N, eps %.9e (closed form %.9e), rel. error %.2e" % (j, loads[j], e_got, e_want, rel))
    assert rel < 1e-6, rel
    assert abs(dy) < 1e-3 * abs(dx), (dx, dy)
    sag = -(loads[j] + ms * g) / k
    assert abs(u[s][1] - sag) < 1e-9 * abs(sag), (u[s][1], sag)
PY
  check "static eccentricity a = $a vs the long-bearing closed form" $?
done

# 2. modes at k = 1e6 N/m, no mount damping
python3 "$CASE" "$M" "$tmp/k1e6.yaml" --k 1e6 --a 0.5 --eta 0
run "$WHIRL" modal "$tmp/k1e6.yaml" --modes 8 --json --quiet
check "modal k = 1e6 exits 0 ($err)" $rc
echo "$out" > "$tmp/modal.json"
python3 - "$tmp/modal.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
lat = sorted((mo for mo in d["modes"] if mo["type"] == "lateral"), key=lambda mo: mo["eig_im"])
m, ms, I1, I2, k, l, W = 246.615, 10.8511, 1.23308, 21.1678, 1e6, 1.0, 360.0
bounce = math.sqrt(2 * k / (m + 2 * ms))
Jt, kt = I2 + 2 * ms * (l / 2) ** 2, 2 * k * (l / 2) ** 2
root = math.sqrt((I1 * W) ** 2 + 4 * Jt * kt)
back, fwd = (root - I1 * W) / (2 * Jt), (root + I1 * W) / (2 * Jt)
expect = [(bounce, 1e-6), (bounce, 1e-6), (back, 1e-6), (fwd, 1e-6), (W / 2, 1e-5), (W / 2, 1e-5)]
got = [mo["eig_im"] for mo in lat[:6]]
print("expected", [e for e, _ in expect], "got", got)
for (e, tol), g in zip(expect, got):
    assert abs(g - e) <= tol * e, (g, e)
assert lat[2]["whirl"] == "backward" and lat[3]["whirl"] == "forward"
for mo in lat[4:6]:
    assert mo["whirl"] == "forward"
    assert -1e-3 < mo["eig_re"] < 0, mo["eig_re"]  # stable, time constant > 1000 s
    print("half-speed whirl: Re(lambda) = %.4e 1/s (time constant %.0f s)" % (mo["eig_re"], -1 / mo["eig_re"]))
PY
check "modes at soft mounting vs the rigid-body closed forms, half-speed whirl" $?

# 3. sweep: probe at a slave, offset at the master, long-span start
run "$WHIRL" sweep "$M" --param base_motion.y=6e-4:6e-4:1 --t-end 2s --probe 1:r --threads 1 --out "$tmp/sw" --quiet
check "sweep A = 6e-4, probe at journal 1 (a slave), 2 s: exit 0 ($err)" $rc
python3 - "$tmp/sw/sweep.json" <<'PY'
import json, math, sys
p = json.load(open(sys.argv[1]))["points"][0]
assert p["status"] == "ok", p["status"]
D = [math.hypot(s[0], s[1]) for s in p["poincare"]]
assert len(D) == 58 and all(math.isfinite(x) for x in D)
# period 1: the section points agree to far below the clearance (1e-5 m)
assert max(D) - min(D) < 1e-3 * 1e-5, max(D) - min(D)
PY
check "sweep point ok, 58 finite section points (114 periods, half kept), spread << clearance" $?

# 4. film rupture in the printed variant (unloaded: it has no static equilibrium under load)
run "$WHIRL" static "$P" --quiet
[ $rc -ne 0 ]; check "printed variant under load: no static equilibrium (refused)" $?
python3 "$CASE" "$P" "$tmp/pr.yaml" --k 1e10 --a 0.5 --unloaded
run "$WHIRL" sweep "$tmp/pr.yaml" --param base_motion.y=5e-4:5e-4:1 --t-end 0.5s --probe 1:r --offset 3:x:1e-6 \
  --threads 1 --out "$tmp/swp" --quiet
check "printed sweep exits 0 with the event recorded ($err)" $rc
python3 - "$tmp/swp/sweep.json" "$tmp/swp/sweep.csv" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))["points"][0]
print("printed: status", p["status"], "t_stop", p["t_stop_s"])
assert p["status"] == "event" and 0 < p["t_stop_s"] < 0.5
assert "nan" not in open(sys.argv[1]).read().lower().replace('"nan"', "")
PY
check "printed variant: film-rupture event, no NaN" $?
python3 "$CASE" "$M" "$tmp/a8.yaml" --k 1e10 --a 0.5
sed -i 's/base_motion: {y: 5.0e-4/base_motion: {y: 8.0e-4/' "$tmp/a8.yaml"
run "$WHIRL" transient "$tmp/a8.yaml" --t-end 0.2s --dt-out 0.1ms --constant-speed --probe 1,11 --out "$tmp/tr" --quiet
check "corrected model, A = 8e-4 m, k = 1e10: exit 0, no event ($err)" $rc
python3 - "$tmp/tr/transient.csv" <<'PY'
import csv, math, sys
r = csv.reader(open(sys.argv[1])); h = next(r); ix = {k: i for i, k in enumerate(h)}
e = max(math.hypot(float(x[ix["n1_x [m]"]]) - float(x[ix["n11_x [m]"]]),
                   float(x[ix["n1_y [m]"]]) - float(x[ix["n11_y [m]"]])) / 1e-5 for x in r)
print("corrected, A = 8e-4 m: largest eps %.3e" % e)
assert e < 1e-3
PY
check "corrected model stays far from rupture (eps << 0.95)" $?

# 5. whirl transient over a long span: its default step floor is relative to
#    the output interval (it was 1e-12 of the span, 2e-11 s for 20 s, above
#    the films' initial layer on the sleeves: failed at t = 0)
run "$WHIRL" transient "$M" --t-end 20s --dt-out 20ms --out "$tmp/tr20" --quiet
check "whirl transient runs 20 s of the corrected model (exit 0)" $rc

echo "seed002_model: $n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
