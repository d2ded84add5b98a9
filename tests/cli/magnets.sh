#!/bin/bash
# `whirl magnets` on the seed-001 rotor against the thesis's table
# (../shared/reference/seed-001-magnetic-rotor.md): at 1 mm stator offset,
# same-direction rings, Br = 1.2 T, the thesis (square "prismatic" rings of
# equal volume and height) gives 21.7 N / kr 8159 / kz -1.63e4 for 4+4 rings
# and 21.2 N / 7707 / -1.54e4 for 2+2 (printed as dF/dx: signs flipped here,
# whirl's K = -dF/du).  The square-ring model is the thesis's method and must
# agree to 1 % (the thesis prints 3-4 digits); the circular model is the more
# faithful one and comes out 2-6 % lower, as the reference note reports.
# Usage: magnets.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
MODEL="$ROOT/models/seed001_magnetic_rotor.yaml"
# rel A B TOL: |A - B| <= TOL |B|
rel() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; exit !(d <= t * b) }'; }

sq=$("$WHIRL" magnets "$MODEL" --ring-model square --json --quiet)
check "magnets --json exits 0" $?
# bearing 1 = lower (4+4 rings), bearing 2 = upper (2+2)
for spec in "1 21.7 8159 -16300" "2 21.2 7707 -15400"; do
  set -- $spec
  fz=$(echo "$sq" | json_field fz_n "$1"); kr=$(echo "$sq" | json_field krr_n_per_m "$1"); kz=$(echo "$sq" | json_field kzz_n_per_m "$1")
  rel "$fz" "$2" 0.01 ; check "square bearing $1: fz $fz N vs thesis $2 N" $?
  rel "$kr" "$3" 0.01 ; check "square bearing $1: krr $kr N/m vs thesis $3 N/m" $?
  rel "$kz" "$4" 0.01 ; check "square bearing $1: kzz $kz N/m vs thesis $4 N/m" $?
done
ci=$("$WHIRL" magnets "$MODEL" --json --quiet)
for spec in "1 8159" "2 7707"; do
  set -- $spec
  kr=$(echo "$ci" | json_field krr_n_per_m "$1"); kz=$(echo "$ci" | json_field kzz_n_per_m "$1")
  awk -v k="$kr" -v t="$2" 'BEGIN { r = k / t; exit !(r > 0.93 && r < 0.99) }' ; check "circular bearing $1: krr $kr 1-7 % below thesis $2" $?
  awk -v kr="$kr" -v kz="$kz" 'BEGIN { d = kz + 2 * kr; if (d < 0) d = -d; exit !(d < 1e-6 * kr) }' ; check "circular bearing $1: kzz = -2 krr (Earnshaw, axisymmetric)" $?
done
echo "$ci" | grep -q '"stiffness_convention"' ; check "JSON states the stiffness convention" $?
"$WHIRL" magnets "$MODEL" --ring-model hexagonal >/dev/null 2>&1
[ $? -eq 2 ] ; check "unknown ring model is a usage error" $?
"$WHIRL" magnets "$ROOT/models/jeffcott.yaml" >/dev/null 2>&1
[ $? -eq 1 ] ; check "model without magnet bearings: exit 1" $?

# ---- tilt stiffness at the operating point --------------------------------
# The coupling -dFx/dθy (tilted-stack face quadrature) and -dTy/dx (contour
# model torque under translation) are computed by two independent methods and
# must agree (symmetry of a conservative stiffness); at the centred position
# the 2+2 value is 88.5 N (validation/seed001/magnets.md, from the contour model).
for b in 1 2; do
  kxt=$(echo "$ci" | json_field k_x_ty_n_per_rad "$b"); ktx=$(echo "$ci" | json_field k_ty_x_n "$b")
  rel "$kxt" "$ktx" 1e-6 ; check "bearing $b: k_x,ty $kxt = k_ty,x $ktx (two methods)" $?
  ktt=$(echo "$ci" | json_field ktt_n_m_per_rad "$b")
  awk -v k="$ktt" 'BEGIN { exit !(k < 0) }' ; check "bearing $b: tilt about the stack centre is destabilising (ktt $ktt < 0)" $?
done
echo "$sq" | grep -q '"ktt_n_m_per_rad":[[:space:]]*null' ; check "square model: ktt is null (tilt needs the circular model)" $?

# ---- sweeps ----------------------------------------------------------------
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# square model about the nominal geometry: dz = 0 is the thesis's 1 mm layout
"$WHIRL" magnets "$MODEL" --ring-model square --sweep z:-1mm:1mm:21 --about nominal --bearing 2 --csv "$TMP/z.csv" --quiet >/dev/null
check "sweep --csv exits 0" $?
head -1 "$TMP/z.csv" | grep -q 'fz \[N\].*kzz \[N/m\].*ty \[N m\]\|fz \[N\],ty \[N m\],kxx \[N/m\]' ; check "CSV header carries units" $?
row=$(awk -F, 'NR > 1 && $6 + 0 == 0' "$TMP/z.csv")
fz=$(echo "$row" | cut -d, -f11); kxx=$(echo "$row" | cut -d, -f13); kzz=$(echo "$row" | cut -d, -f15)
rel "$fz" 21.2 0.01 ; check "sweep dz=0 (square, 2+2): fz $fz vs thesis 21.2 N" $?
rel "$kxx" 7707 0.01 ; check "sweep dz=0: kxx $kxx vs thesis 7707 N/m" $?
rel "$kzz" -15400 0.01 ; check "sweep dz=0: kzz $kzz vs thesis -1.54e4 N/m" $?
# kzz column vs central differences of the fz column (h = 0.1 mm: O(h^2) ~ 1 %)
awk -F, 'NR > 1 { s[NR] = $6; f[NR] = $11; k[NR] = $15; n = NR }
  END { bad = 0; for (i = 3; i < n; i++) { d = -(f[i+1] - f[i-1]) / (s[i+1] - s[i-1]); e = d - k[i]; if (e < 0) e = -e;
        if (e > 0.02 * (k[i] < 0 ? -k[i] : k[i]) + 50) bad++ } exit bad }' "$TMP/z.csv"
check "sweep: kzz = -dfz/dz of the fz column (central differences)" $?
# circular, centred: fz odd in dz (z-reflection of identical stacks), Earnshaw at every point
"$WHIRL" magnets "$MODEL" --sweep z:-10mm:10mm:201 --about centred --csv "$TMP/zc.csv" --svg "$TMP/zc.svg" --quiet >/dev/null
check "sweep z:-10mm:10mm:201 --svg exits 0" $?
grep -q '<svg' "$TMP/zc.svg" ; check "sweep SVG written" $?
awk -F, 'NR > 1 { key = $1 ":" sprintf("%.6f", $6 * 1e3); fz[key] = $11; b[NR] = $1; s[NR] = $6; n = NR;
                  tr = $13 + $14 + $15; if (tr < 0) tr = -tr; sc = ($15 < 0 ? -$15 : $15); if (tr > 1e-6 * sc + 1e-6) bad++ }
  END { for (i = 2; i <= n; i++) { m = b[i] ":" sprintf("%.6f", -s[i] * 1e3 + 0); if (!(m in fz)) { bad++; continue }
          d = fz[b[i] ":" sprintf("%.6f", s[i] * 1e3)] + fz[m]; if (d < 0) d = -d; if (d > 1e-9) bad++ } exit bad + 0 }' "$TMP/zc.csv"
check "centred sweep: fz(-dz) = -fz(dz) and kxx + kyy + kzz = 0 at all 402 points" $?
# two axes: one SVG each; radial force odd, axial force even in dx
"$WHIRL" magnets "$MODEL" --sweep r:-1mm:1mm:11,t:-20mrad:20mrad:5 --bearing 2 --svg "$TMP/s.svg" --json --quiet > "$TMP/s.json"
check "sweep r,t --json exits 0" $?
[ -s "$TMP/s_r.svg" ] && [ -s "$TMP/s_t.svg" ] ; check "two axes: FILE_r.svg and FILE_t.svg" $?
python3 - "$TMP/s.json" "$(echo "$ci" | json_field k_x_ty_n_per_rad 2)" "$(echo "$ci" | json_field ktt_n_m_per_rad 2)" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); kxt = float(sys.argv[2]); ktt = float(sys.argv[3])
r = [s for s in d["sweeps"] if s["axis"] == "r"][0]["points"]; t = [s for s in d["sweeps"] if s["axis"] == "t"][0]["points"]
ok = all(abs(r[i]["fx_n"] + r[-1 - i]["fx_n"]) < 1e-9 * abs(r[0]["fx_n"]) and abs(r[i]["fz_n"] - r[-1 - i]["fz_n"]) < 1e-9 * abs(r[0]["fz_n"]) for i in range(len(r)))
ok = ok and all(abs(t[i]["ty_n_m"] + t[-1 - i]["ty_n_m"]) < 1e-8 * abs(t[0]["ty_n_m"]) for i in range(len(t)))
# -dFx/dθy from the tilt sweep's Fx column (5-point stencil, h = 10 mrad) vs the operating-point coupling
h = t[1]["s_rad"] - t[0]["s_rad"]; f = [p["fx_n"] for p in t]
d1 = -(f[0] - 8 * f[1] + 8 * f[3] - f[4]) / (12 * h)
ok = ok and abs(d1 - kxt) < 1e-3 * abs(kxt) and abs(t[2]["ktt_n_m_per_rad"] - ktt) < 1e-6 * abs(ktt)
sys.exit(0 if ok else 1)
PY
check "radial sweep: fx odd, fz even; tilt sweep: ty odd, -dFx/dθ and ktt at 0 match the operating-point report" $?

# ---- work areas: the thesis's Table 4.4.3.1 (square model = its method) ------
"$WHIRL" magnets "$MODEL" --work-area --bearing 1 --rings 1..4 --pattern both --ring-model square --csv "$TMP/w.csv" --quiet >/dev/null
check "work-area --csv exits 0" $?
# rings pattern from to [mm]: every thesis range whose limits the square model
# reproduces (3 same ends at 3.222 mm, not 3.24: reported in validation/seed001/magnets.md)
for spec in "1 same -1.45 0" "2 same -2.35 0" "4 same -3.88 0" "2 alternating -1.24 0" "2 alternating 3.94 10" \
            "3 alternating -5.87 -4.85" "3 alternating -1.13 0" "3 alternating 3.40 4.85" \
            "4 alternating -5.37 -4.33" "4 alternating -1.09 0"; do
  set -- $spec
  awk -F, -v n="$1" -v p="$2" -v a="$3" -v b="$4" 'NR > 1 && $2 == n && $3 == p {
      da = $5 * 1e3 - a; db = $6 * 1e3 - b; if (da < 0) da = -da; if (db < 0) db = -db; if (da <= 0.01 && db <= 0.01) hit = 1 }
    END { exit !hit }' "$TMP/w.csv"
  check "work area $1 rings $2: $3..$4 mm within 0.01 mm" $?
done
# Table 4.5.1: the thesis put the stator 1 mm below the rotor, where 2+2 (4+4) rings carry 21.2 (21.7) N
for spec in "2 21.2" "4 21.7"; do
  set -- $spec
  best=$("$WHIRL" magnets "$MODEL" --work-area --bearing 1 --rings "$1" --pattern same --ring-model square --load "$2" --csv - --quiet |
         awk -F, 'NR > 1 && $5 * 1e3 < -0.5 { print $7 * 1e3 }')
  awk -v x="$best" 'BEGIN { d = x + 1.0; if (d < 0) d = -d; exit !(x != "" && d <= 0.01) }' ; check "$1+$1 rings, --load $2 N: stator at $best mm (thesis -1 mm)" $?
done
"$WHIRL" magnets "$MODEL" --work-area --bearing 2 --json --quiet | grep -q '"best_point"' ; check "work-area --json" $?

# ---- bad options: exit 2, nothing written ------------------------------------
for bad in "--sweep z:1mm:-1mm:5" "--sweep z:-1mm:1mm:1" "--sweep q:-1mm:1mm:5" "--sweep z:-1:1:5" "--sweep z:-1furlong:1mm:5" \
           "--sweep z:-1mm:1mm:5,z:0:1mm:3" "--sweep t:-1mrad:1mrad:3 --ring-model square" "--svg $TMP/x.svg" "--load 10" \
           "--work-area --rings 0" "--work-area --rings 3..2" "--work-area --pattern mixed" "--work-area --load -1" \
           "--work-area --range 1mm:-1mm" "--work-area --step 0" "--work-area --sweep z:0:1mm:3" "--bearing 3" \
           "--about nominal" "--sweep z:0:1mm:3 --about sideways" "--csv $TMP/x.csv"; do
  "$WHIRL" magnets "$MODEL" $bad --quiet >/dev/null 2>"$TMP/err"
  [ $? -eq 2 ] && [ -s "$TMP/err" ] ; check "bad option '$bad': exit 2 with a message" $?
done
[ ! -e "$TMP/x.svg" ] && [ ! -e "$TMP/x.csv" ] ; check "bad options write no file" $?
"$WHIRL" magnets "$MODEL" --sweep z:-1mm:1mm:3 --svg /proc/nonexistent/x.svg --quiet >/dev/null 2>&1
[ $? -eq 1 ] ; check "unwritable SVG path: exit 1" $?
# a radial sweep into contact (gap 1.25 mm) is an analysis error with the position
"$WHIRL" magnets "$MODEL" --sweep r:0:2mm:3 --bearing 2 --csv "$TMP/c.csv" --quiet >/dev/null 2>"$TMP/err"
[ $? -eq 1 ] && grep -q 'r = 1 mm\|r = 2 mm' "$TMP/err" && [ ! -e "$TMP/c.csv" ] ; check "sweep into ring contact: exit 1, says where, no CSV" $?

echo "$n_pass passed, $n_fail failed"
[ $n_fail -eq 0 ]
