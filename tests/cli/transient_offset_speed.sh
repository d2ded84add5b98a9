#!/bin/bash
# `whirl transient --offset` on a rotor carried by oil films
# (tests/models/rigid_rotor_journals.yaml: rigid body midway between two short
# journal bearings, W = m g / 2 = 98.1 N each): the push is computed about the
# operating point at the initial speed (the films have no stiffness at rest,
# where --offset used to fail).  The first CSV row is checked against closed
# forms evaluated here in awk: the static eccentricity ratio ε from Ocvirk's
# short-bearing Sommerfeld relation S (L/D)² = (1-ε²)²/(π ε √(π²(1-ε²)+16ε²)),
# S = (R/c)² μ (ω/2π) / (W/(L D)), at the attitude tan ψ = π √(1-ε²)/(4ε)
# ahead of the load (-y) in the spin sense: (x, y) = ε c (sin ψ, -cos ψ); the
# x push moves y by d_y/d_x = -a_vu/a_vv of the short-bearing stiffness
# coefficients (Childs 1993, §3; Friswell et al. 2010, ch. 5; see
# tests/unit/test_transient_offset_speed.c).
# Usage: transient_offset_speed.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
# closed-form start "x y" for spin speed $1 [rad/s] and an x push $2 [m]
start() {
  awk -v w="$1" -v p="$2" 'BEGIN {
    pi = atan2(0, -1); m = 20; g = 9.81; D = 0.05; L = 0.02; c = 5e-5; mu = 0.02
    W = m * g / 2; R = D / 2; S = (R / c)^2 * mu * (w / (2 * pi)) / (W / (L * D)); LD = L / D
    lo = 1e-9; hi = 1 - 1e-12
    for (i = 0; i < 200; i++) {
      e = (lo + hi) / 2; s2 = 1 - e * e
      if (s2 * s2 / (pi * e * sqrt(pi * pi * s2 + 16 * e * e)) / (LD * LD) > S) lo = e; else hi = e
    }
    e = (lo + hi) / 2; s2 = 1 - e * e; q = sqrt(s2); pi2 = pi * pi
    psi = atan2(pi * q, 4 * e)
    h0 = 1 / (pi2 * s2 + 16 * e * e)^1.5
    avu = -h0 * pi * (pi2 * s2 * (1 + 2 * e * e) + 32 * e * e * (1 + e * e)) / (e * q)
    avv = h0 * 4 * (pi2 * (1 + 2 * e * e) + 32 * e * e * (1 + e * e) / s2)
    printf "%.15e %.15e %.6f\n", e * c * sin(psi) + p, -e * c * cos(psi) - p * avu / avv, e
  }'
}
model="$ROOT/tests/models/rigid_rotor_journals.yaml"

# at the model's operating speed (100 rad/s), pushed 5 um in x at the centre
run "$WHIRL" transient "$model" --t-end 20ms --dt-out 0.1ms --offset 2:x:5e-6 --probe 2 --out "$tmp/a" --quiet
check "offset on journal bearings at the operating speed exits 0 (rc $rc: $err)" $rc
row=$(sed -n 2p "$tmp/a/transient.csv" 2>/dev/null)
read -r xr yr er <<<"$(start 100 5e-6)"
x0=$(echo "$row" | cut -d, -f4)
y0=$(echo "$row" | cut -d, -f5)
near "$x0" "$xr" 1e-13 ; check "start x = static (eps $er) + push at 100 rad/s: $x0 vs $xr" $?
near "$y0" "$yr" 1e-13 ; check "start y = static + cross-coupled push at 100 rad/s: $y0 vs $yr" $?

# --speed0 overrides the model's speed, for the push as for the start
run "$WHIRL" transient "$model" --t-end 20ms --dt-out 0.1ms --speed0 250rad/s --offset 2:x:5e-6 --probe 2 \
  --out "$tmp/b" --quiet
check "offset at --speed0 250rad/s exits 0 (rc $rc: $err)" $rc
row=$(sed -n 2p "$tmp/b/transient.csv" 2>/dev/null)
read -r xr yr er <<<"$(start 250 5e-6)"
x0=$(echo "$row" | cut -d, -f4)
y0=$(echo "$row" | cut -d, -f5)
near "$x0" "$xr" 1e-13 ; check "start x at 250 rad/s (eps $er): $x0 vs $xr" $?
near "$y0" "$yr" 1e-13 ; check "start y at 250 rad/s: $y0 vs $yr" $?

# at rest the films carry nothing: refused with the reason, nothing written
run "$WHIRL" transient "$model" --t-end 20ms --speed0 0rad/s --offset 2:x:5e-6 --out "$tmp/c" --quiet
[ "$rc" -eq 1 ] ; check "offset at rest exits 1 (rc $rc)" $?
echo "$err" | grep -q "no static operating point at 0 rad/s" ; check "at rest: says there is no operating point ($err)" $?
[ ! -e "$tmp/c/transient.csv" ] ; check "at rest: nothing written" $?

echo "transient_offset_speed: $n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
