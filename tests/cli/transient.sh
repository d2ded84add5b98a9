#!/bin/bash
# `whirl transient`: a short spin-down of a Jeffcott-like rigid rotor, the
# files it writes (atomically, nothing left on failure), the closed-form
# spin-down in the CSV, events and exit codes, bad options (exit 2).
# Usage: transient.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"

# A Jeffcott rotor with polar inertia: 2 kg, 1 MN/m, Jp 0.01 kg m^2, light
# damping; without unbalance (whose reaction torque would make the spin-down
# differ from the closed form), and the same with an unbalance.
cat >"$tmp/rotor.yaml" <<'YAML'
whirl: 1
title: "Jeffcott rotor with a disk"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 2.0, Jt: 0.006, Jp: 0.01}
bearings:
  - {node: 1, kxx: 1.0e6, kyy: 1.0e6, cxx: 20, cyy: 20, kzz: 4.0e6, ktt: 2000}
YAML
{ cat "$tmp/rotor.yaml"; printf 'unbalance:\n  - {node: 1, me: 1.0e-5}\n'; } >"$tmp/unbalanced.yaml"

run "$WHIRL" help transient
check "help transient exits 0" $rc
echo "$out" | grep -q "^usage: whirl transient" ; check "help shows usage" $?
echo "$out" | grep -q -- "--t-end" ; check "help lists --t-end" $?

# Spin-down 100 rad/s, constant 0.01 N m for 0.5 s: Ω(t) = 100 - t (Jp 0.01).
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 500ms --dt-out 1ms --speed0 100rad/s --torque const:0.01 \
  --offset 1:x:1e-4 --out "$tmp/res" --svg "$tmp/plots/run.svg" --quiet
check "spin-down exits 0 (rc $rc: $err)" $rc
[ -s "$tmp/res/transient.csv" ] && [ -s "$tmp/res/summary.json" ] && [ -s "$tmp/res/spectrogram.csv" ]
check "transient.csv, summary.json, spectrogram.csv written" $?
[ -z "$(ls "$tmp/res" | grep tmp)" ] ; check "no temporary files left" $?
for p in run run_orbit run_speed run_spectrogram; do
  [ -s "$tmp/plots/$p.svg" ] ; check "plot $p.svg written" $?
done
head -1 "$tmp/res/transient.csv" | grep -q '^t \[s\],phi \[rad\],speed \[rad/s\],n1_x \[m\],n1_y \[m\]'
check "CSV header names the columns with units" $?
rows=$(($(wc -l <"$tmp/res/transient.csv") - 1))
[ "$rows" -eq 501 ] ; check "501 samples at 1 ms over 0.5 s (got $rows)" $?
last=$(tail -1 "$tmp/res/transient.csv")
t_end=$(echo "$last" | cut -d, -f1)
w_end=$(echo "$last" | cut -d, -f3)
near "$t_end" 0.5 1e-12 ; check "last sample at t_end ($t_end)" $?
near "$w_end" 99.5 1e-6 ; check "speed 100 - T t / Jp = 99.5 rad/s at 0.5 s (got $w_end)" $?
x0=$(sed -n 2p "$tmp/res/transient.csv" | cut -d, -f4)
near "$x0" 1e-4 1e-12 ; check "initial offset 1e-4 m at node 1 (got $x0)" $?
grep -q '"kind":[[:space:]]*"none"' "$tmp/res/summary.json" ; check "summary: no event" $?
steps=$(json_field steps 1 <"$tmp/res/summary.json")
[ -n "$steps" ] && [ "$steps" -gt 0 ] ; check "summary has IDA steps ($steps)" $?
echo "$out" | grep -q "IDA: .* steps, .* residual evals, .* Jacobian evals" ; check "statistics printed" $?

# Same run again: same bytes (determinism of CSV and JSON).
cp "$tmp/res/transient.csv" "$tmp/first.csv"
cp "$tmp/res/summary.json" "$tmp/first.json"
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 500ms --dt-out 1ms --speed0 100rad/s --torque const:0.01 \
  --offset 1:x:1e-4 --out "$tmp/res" --quiet
cmp -s "$tmp/first.csv" "$tmp/res/transient.csv" && cmp -s "$tmp/first.json" "$tmp/res/summary.json"
check "a second run writes the same bytes" $?

# The rotor stops: 0.1 rad/s under 0.01 N m stops at Ω0 Jp / T = 0.1 s; exit 0, event in the summary.
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 1s --speed0 0.1rad/s --torque const:0.01 --out "$tmp/stop" --quiet
check "stopping rotor exits 0 (rc $rc)" $rc
grep -q '"kind":[[:space:]]*"stop_speed"' "$tmp/stop/summary.json" ; check "stop-speed event recorded" $?
t_stop=$(json_field t_s 1 <"$tmp/stop/summary.json")
near "$t_stop" 0.1 1e-7 ; check "stops at Ω0 Jp / T = 0.1 s (got $t_stop)" $?

# Constant speed on a model without polar inertia; --linear on a linear model is a note.
run "$WHIRL" transient "$ROOT/models/jeffcott.yaml" --t-end 20ms --speed0 3000rpm --constant-speed --linear
check "jeffcott at constant speed exits 0 (rc $rc)" $rc
echo "$err" | grep -q "linear already" ; check "--linear on a linear model says so" $?
run "$WHIRL" transient "$ROOT/models/jeffcott.yaml" --t-end 20ms --speed0 3000rpm --out "$tmp/nojp"
[ $rc -eq 1 ] ; check "free spin without polar inertia exits 1 (rc $rc)" $?
echo "$err" | grep -q "polar inertia" ; check "message names the polar inertia" $?
[ ! -e "$tmp/nojp" ] ; check "failed run writes nothing" $?
run "$WHIRL" transient "$tmp/unbalanced.yaml" --t-end 20ms --speed0 500rad/s --method klu --rtol 1e-7 \
  --offset all:y:1mm --quiet
check "unbalance, KLU, rtol and all: offset accepted (rc $rc)" $rc
echo "$out" | grep -q "KLU linear solver" ; check "KLU reported" $?

# Bad command lines: exit 2.
for args in "--t-end 300" "--speed0 100rad/s" "--t-end -1s" "--t-end 1s --dt-out 5" "--t-end 1s --torque friction:1" \
  "--t-end 1s --torque const:abc" "--t-end 1s --offset 1:q:1e-3" "--t-end 1s --offset 1:x" "--t-end 1s --method lu" \
  "--t-end 1s --rtol 0" "--t-end 1s --max-order 7" "--t-end 1s --speed0 100" "--t-end 1s --bogus" \
  "--t-end 1s --rayleigh-beta 1"; do
  run "$WHIRL" transient "$tmp/rotor.yaml" $args
  [ $rc -eq 2 ] ; check "bad options '$args' exit 2 (got $rc)" $?
done
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 300
echo "$err" | grep -q "no unit" ; check "bare time: 'no unit' message" $?
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 1s --offset 9:x:1e-4
[ $rc -eq 1 ] ; check "offset at an unknown node exits 1 (got $rc)" $?
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 1s --torque speed-table:"$tmp/missing.csv"
[ $rc -eq 1 ] ; check "missing torque table exits 1 (got $rc)" $?

# A speed table: viscous drag c Ω as a table gives the exponential decay.
printf 'speed [rad/s], torque [N m]\n0, 0\n200, 0.2\n' >"$tmp/drag.csv"
run "$WHIRL" transient "$tmp/rotor.yaml" --t-end 10ms --dt-out 1ms --speed0 100rad/s \
  --torque speed-table:"$tmp/drag.csv" --out "$tmp/tab" --quiet
check "speed table accepted (rc $rc)" $rc
w_end=$(tail -1 "$tmp/tab/transient.csv" | cut -d, -f3)
ref=$(awk 'BEGIN { printf "%.9f", 100 * exp(-0.001 * 0.01 / 0.01) }')
near "$w_end" "$ref" 1e-4 ; check "tabulated drag: Ω = 100 e^{-ct/Jp} (got $w_end, want $ref)" $?

# Contact on the seed-001 magnet bearings (1.25 mm radial gap): exit 3,
# the event with the bearing's file:line:col, results up to it written.
seed="$ROOT/models/seed001_magnetic_rotor.yaml"
if [ -f "$seed" ]; then
  run "$WHIRL" transient "$seed" --t-end 300ms --speed0 100rad/s --offset 3:x:1.2mm --rayleigh-beta 10us --probe 4 \
    --out "$tmp/contact" --quiet
  [ $rc -eq 3 ] ; check "contact event exits 3 (got $rc)" $?
  echo "$err" | grep -q "seed001_magnetic_rotor.yaml:[0-9]*:[0-9]*: warning: stopped by magnet ring contact" \
    ; check "contact warning with file:line:col" $?
  grep -q '"kind":[[:space:]]*"element"' "$tmp/contact/summary.json" ; check "contact event in the summary" $?
  [ -s "$tmp/contact/transient.csv" ] ; check "results up to the contact written" $?
fi

echo "$n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
