#!/bin/bash
# Seed 000 in dimensionless units from a model file (tests/models/seed000_journal_pd.yaml):
# a journal in a long pi-film bearing plus a PD magnetic control, at the
# model's operating speed.  `whirl static` finds the centre (no load) and
# `whirl modal` linearises both elements there.  Expected eigenvalues: the
# roots of lambda^2 + (kd + pi C) lambda + (kp -/+ i pi C / 2) = 0 (the film
# at the centre: damping pi K / 2, cross stiffness pi K omega / 4, K = 2 C;
# derivation in the model file), computed here.  Usage: seed000_model.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
M="$ROOT/tests/models/seed000_journal_pd.yaml"

run "$WHIRL" static "$M" --json --quiet
check "static exits 0 ($err)" $rc
run "$WHIRL" modal "$M" --json --quiet
check "modal exits 0 ($err)" $rc
echo "$out" > "$tmp/modal.json"
python3 - "$tmp/modal.json" <<'PY'
import cmath, json, math, sys
d = json.load(open(sys.argv[1]))
C, kp, kd = 0.03, 450.0, 0.001
c, kc = kd + math.pi * C, math.pi * C / 2
roots = []
for sgn in (1, -1):
    s = cmath.sqrt(c * c - 4 * (kp - sgn * 1j * kc))
    roots += [(-c + s) / 2, (-c - s) / 2]
expect = sorted((r for r in roots if r.imag > 0), key=lambda r: r.real)
got = sorted((complex(m["eig_re"], m["eig_im"]) for m in d["modes"] if m["type"] == "lateral"), key=lambda r: r.real)
print("expected", expect, "got", got)
assert len(got) == 2
for e, g in zip(expect, got):
    assert abs(g - e) <= 1e-9 * abs(e), (g, e)
assert abs(d["speed_rad_s"] - 1.0) < 1e-15  # the model's operating speed
PY
check "modal eigenvalues vs the closed form" $?
# --speed overrides the operating speed (the film then linearised at 2 rad/s)
run "$WHIRL" modal "$M" --speed 2rad/s --quiet
check "modal --speed exits 0 ($err)" $rc
echo "$out" | grep -q "at 2 rad/s" ; check "modal at --speed" $?

echo "seed000_model: $n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
