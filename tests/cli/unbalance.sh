#!/bin/bash
# `whirl unbalance`: JSON shape, amplitude convention labels, closed-form
# Jeffcott values through the command line, bad input, atomic plot files.
# Usage: unbalance.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
# first number of a JSON array field: "amp_x": [0.1, ...] (cJSON puts arrays on one line)
json_first() { grep -o "\"$1\":[[:space:]]*\[[-0-9.eE+]*" | head -1 | sed 's/.*\[//'; }
rel_near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; exit !(d <= t) }'; }

J="$ROOT/tests/models/jeffcott_damped.yaml"
T="$ROOT/models/two_disk_rotor.yaml"

run "$WHIRL" help unbalance
check "help unbalance" $rc
echo "$out" | grep -q "^usage: whirl unbalance" ; check "help shows usage" $?

# Jeffcott at 3000 rpm through the CLI: |X| = me W^2 / sqrt((k - m W^2)^2 + (c W)^2), lag = atan2(cW, k - mW^2)
run "$WHIRL" unbalance "$J" --speeds 3000rpm --json
check "unbalance --json exits 0" $rc
expect=$(awk 'BEGIN { w = 3000 * 3.14159265358979 / 30; m = 2; k = 1e6; c = 141.4213562; me = 1e-4;
                      printf "%.15g", me * w * w / sqrt((k - m * w * w)^2 + (c * w)^2) }')
lag=$(awk 'BEGIN { w = 3000 * 3.14159265358979 / 30; printf "%.15g", atan2(141.4213562 * w, 1e6 - 2 * w * w) * 45 / atan2(1, 1) }')
ax=$(echo "$out" | json_first amp_x)
rel_near "$ax" "$expect" 1e-9 ; check "Jeffcott amp_x $ax = closed form $expect" $?
ay=$(echo "$out" | json_first amp_y)
rel_near "$ay" "$expect" 1e-9 ; check "Jeffcott amp_y = amp_x (circular orbit)" $?
px=$(echo "$out" | json_first phase_x)
near "$px" "$lag" 1e-6 ; check "Jeffcott phase lag $px = atan2(cW, k - mW^2) = $lag deg" $?
mj=$(echo "$out" | json_first major); mn=$(echo "$out" | json_first minor)
rel_near "$mn" "$mj" 1e-9 ; check "major = minor for the isotropic rotor" $?
echo "$out" | grep -q '"whirl":[[:space:]]*\[[[:space:]]*"forward"' ; check "forward whirl" $?

# JSON shape: the documented keys, amplitude convention named
run "$WHIRL" unbalance "$J" --speeds 0:12000rpm:1201 --operating 3000rpm:3600rpm --json --quiet
check "sweep with --operating exits 0" $rc
for key in speeds_rad_s amplitude probes node amp_x phase_x amp_y phase_y major minor peaks probe speed_rad_s amp af sm_required_pct sm_actual_pct verdict; do
  echo "$out" | grep -q "\"$key\":" ; check "JSON has \"$key\"" $?
done
echo "$out" | grep -q '"amplitude":[[:space:]]*"0-pk"' ; check "JSON says 0-pk" $?
# one peak at sqrt(k/m)/sqrt(1 - 2 zeta^2) = 6769.30 rpm with the exact half-power AF 9.899622
# (test_response_peaks.c); 10 rpm steps are h/Γ = 0.03 of the half-bandwidth Γ = 338 rpm, so
# the parabolic vertex and crossings are good to ~1e-5 relative: tolerances 0.1 rpm and 1e-4
sp=$(echo "$out" | json_field speed_rpm 1)
expect_sp=$(awk 'BEGIN { printf "%.10g", sqrt(1e6 / 2) / sqrt(1 - 2 * 0.05^2) * 30 / 3.14159265358979 }')
near "$sp" "$expect_sp" 0.1 ; check "peak at $expect_sp rpm (got $sp)" $?
af=$(echo "$out" | json_field af 1)
rel_near "$af" 9.899622 1e-4 ; check "AF 9.8996 (got $af)" $?
echo "$out" | grep -q '"verdict":[[:space:]]*"pass"' ; check "peak far above the operating range passes" $?
# SM actual = 100 (6769.4 - 3600) / 3600 = 88.04 %
sm=$(echo "$out" | json_field sm_actual_pct 1)
near "$sm" 88.04 0.05 ; check "SM actual 88.04 % (got $sm)" $?

run "$WHIRL" unbalance "$J" --speeds 3000rpm --json --amplitude pk-pk
echo "$out" | grep -q '"amplitude":[[:space:]]*"pk-pk"' ; check "JSON says pk-pk" $?
a2=$(echo "$out" | json_first amp_x)
rel_near "$a2" "$(awk -v e="$expect" 'BEGIN { printf "%.15g", 2 * e }')" 1e-9 ; check "pk-pk = 2 x 0-pk" $?

# the table says 0-pk in its header; CSV headers carry the convention
run "$WHIRL" unbalance "$T" --speeds 0:6000rpm:121 --csv "$tmp/resp.csv" --quiet
check "table run exits 0" $rc
echo "$out" | grep -q "0-pk" ; check "table names 0-pk" $?
head -1 "$tmp/resp.csv" | grep -q "node3_amp_x_m_0pk" ; check "CSV header names the convention ($(head -1 "$tmp/resp.csv" | cut -c1-60))" $?
[ "$(grep -c . "$tmp/resp.csv")" -ge 122 ] ; check "CSV has a row per speed" $?

# bad probe node: exit 1, message names the node and the file, nothing written
run "$WHIRL" unbalance "$J" --speeds 0:3000rpm:11 --probe 99 --svg "$tmp/bad.svg"
[ $rc -eq 1 ] ; check "bad probe node exits 1 (got $rc)" $?
echo "$err" | grep -q "no node with id 99" ; check "bad probe message ($err)" $?
[ ! -e "$tmp/bad.svg" ] ; check "nothing written on a bad probe" $?
run "$WHIRL" unbalance "$J" --speeds 0:3000rpm:11 --probe x
[ $rc -eq 2 ] ; check "malformed --probe is a usage error" $?
run "$WHIRL" unbalance "$J" --speeds 0:3000:11
[ $rc -eq 2 ] ; check "speeds without unit: exit 2" $?
run "$WHIRL" unbalance "$J"
[ $rc -eq 2 ] ; check "--speeds required" $?
run "$WHIRL" unbalance "$J" --speeds 0:3000rpm:11 --amplitude rms
[ $rc -eq 2 ] ; check "--amplitude rms refused" $?
run "$WHIRL" unbalance "$ROOT/models/seed000_linear.yaml" --speeds 0:3000rpm:11
if grep -q "^unbalance:" "$ROOT/models/seed000_linear.yaml"; then check "seed000 has unbalance" 0;
else [ $rc -eq 1 ] && echo "$err" | grep -q "no unbalance" ; check "model without unbalance: exit 1 with message" $?; fi

# plots: written whole (temporary + rename), all four with --shape-at, none left half-written
run "$WHIRL" unbalance "$T" --speeds 0:6000rpm:121 --probe 3,5 --shape-at 3000rpm --operating 3000rpm:3600rpm \
    --svg "$tmp/plots/bode.svg" --png "$tmp/plots/bode.png" --json --quiet
check "plots exit 0" $rc
for f in bode bode_polar bode_orbit bode_shape; do
  head -c 200 "$tmp/plots/$f.svg" | grep -q "<svg" ; check "$f.svg is SVG" $?
  head -c 8 "$tmp/plots/$f.png" | grep -q "PNG" ; check "$f.png is PNG" $?
done
[ -z "$(ls -a "$tmp/plots" | grep tmp)" ] ; check "no temporary files left" $?
echo "$out" | grep -q '"shape":' ; check "--shape-at adds the shape to the JSON" $?
echo "$out" | grep -q '"moment_n_m":' ; check "shape has bending moments" $?
# unwritable plot path: exit 1, no file
: >"$tmp/plainfile"
run "$WHIRL" unbalance "$J" --speeds 0:3000rpm:11 --svg "$tmp/plainfile/x.svg"
[ $rc -eq 1 ] ; check "unwritable --svg exits 1 (got $rc)" $?

# whirl balance: ISO 21940-11 U_per = 1000 G m / Omega; G2.5, 100 kg, 3000 rpm -> 2500 * 100 / 314.159 = 795.77 g mm;
# API 684 Level I U = 6350 W / N; 50 kg at 10000 rpm -> 31.75 g mm
run "$WHIRL" balance --grade G2.5 --mass 100kg --speed 3000rpm --journal-load 50 --mcs 10000rpm --json
check "balance exits 0" $rc
u=$(echo "$out" | json_field u_per_g_mm 1)
rel_near "$u" 795.7747154594767 1e-12 ; check "ISO 21940 U_per 795.77 g mm (got $u)" $?
u=$(echo "$out" | json_field u_g_mm 1)
rel_near "$u" 31.75 1e-12 ; check "API 684 U 31.75 g mm (got $u)" $?
run "$WHIRL" balance "$J" --grade G6.3 --speed 3000rpm
check "balance with the model's mass exits 0" $rc
echo "$out" | grep -q "rotor mass 2 kg" ; check "mass taken from the model (2 kg)" $?
run "$WHIRL" balance --grade X --mass 1 --speed 3000rpm
[ $rc -eq 2 ] ; check "bad grade: exit 2" $?
run "$WHIRL" balance --grade G2.5 --speed 3000rpm
[ $rc -eq 2 ] ; check "no mass and no model: exit 2" $?

echo "$n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
