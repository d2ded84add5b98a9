#!/bin/bash
# `whirl run`: a model file's analyses: section runs each analysis exactly as
# its command line does (same output bytes as the direct commands), --only,
# --list, --dry-run, --keep-going, --quiet, exit statuses, and the errors:
# unknown command, duplicate name, misspelt option (file:line:col and a
# suggestion, from `whirl check` and `whirl run` alike, before anything
# runs), flag/value mix-ups, a value the command refuses.
# Usage: run.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
# The transient's stdout ends its solver line with the wall time; mask it.
nowall() { sed -E 's/; [0-9.e+-]+ s$/; WALL s/'; }

cd "$tmp" || exit 1
# The Jeffcott rotor of models/jeffcott.yaml with polar inertia and light
# damping (the transient needs Jp for its spin equation), and two analyses.
cat >rotor.yaml <<'YAML'
whirl: 1
title: "Jeffcott rotor with a disk"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 2.0, Jt: 0.006, Jp: 0.01}
bearings:
  - {node: 1, kxx: 1.0e6, kyy: 1.0e6, cxx: 20, cyy: 20, kzz: 4.0e6, ktt: 2000}
unbalance:
  - {node: 1, me: 1.0e-5}
YAML
cp rotor.yaml plain.yaml
cat >>rotor.yaml <<'YAML'
analyses:
  - command: modal
    options: {json: true, modes: 4, speed: 3000rpm}
  - name: spindown
    command: transient
    options:
      t-end: 100ms
      speed0: 100rad/s
      torque: "const:0.01"
      offset: 1:x:1e-4
      probe: [1]
      constant-speed: false
      out: out/spindown
YAML

run "$WHIRL" help run
check "help run exits 0" $rc
echo "$out" | grep -q "^usage: whirl run MODEL" ; check "help run shows usage" $?
echo "$out" | grep -q -- "--dry-run" ; check "help run lists --dry-run" $?
"$WHIRL" help | grep -q "^  run " ; check "whirl help lists run" $?

run "$WHIRL" check rotor.yaml
check "check accepts the analyses" $rc
echo "$out" | grep -q "; 2 analyses$" ; check "check counts the analyses" $?

run "$WHIRL" run rotor.yaml --list
check "--list exits 0" $rc
[ "$out" = "$(printf '%-24s %s\n%-24s %s' modal-1 modal spindown transient)" ] ; check "--list: default name, file order" $?
[ ! -e out ] ; check "--list runs nothing" $?

run "$WHIRL" run rotor.yaml --dry-run
check "--dry-run exits 0" $rc
want='whirl modal rotor.yaml --json --modes 4 --speed 3000rpm
whirl transient rotor.yaml --t-end 100ms --speed0 100rad/s --torque const:0.01 --offset 1:x:1e-4 --probe 1 --out out/spindown'
[ "$out" = "$want" ] ; check "--dry-run prints the command lines (false flag left out, list joined)" $?
[ ! -e out ] ; check "--dry-run runs nothing" $?
run "$WHIRL" run rotor.yaml --dry-run --quiet --only modal-1
[ "$out" = "whirl modal rotor.yaml --json --modes 4 --speed 3000rpm --quiet" ] ; check "--quiet passed to the command" $?

# The run against the same command lines typed directly.
run "$WHIRL" run rotor.yaml
check "run exits 0" $rc
cp "$tmp/.out" run.stdout
mv out run_out
echo "$err" | grep -q "^whirl run: \[1/2\] modal-1: whirl modal rotor.yaml" ; check "run announces each analysis on stderr" $?
"$WHIRL" modal rotor.yaml --json --modes 4 --speed 3000rpm >direct.stdout 2>/dev/null
"$WHIRL" transient rotor.yaml --t-end 100ms --speed0 100rad/s --torque const:0.01 --offset 1:x:1e-4 --probe 1 \
  --out out/spindown >>direct.stdout 2>/dev/null
check "direct commands exit 0" $?
cmp -s <(nowall <run.stdout) <(nowall <direct.stdout) ; check "stdout is the direct commands' stdout" $?
n_files=0
for f in out/spindown/*; do
  cmp -s "$f" "run_out/spindown/${f#out/spindown/}" || { echo "differs: $f"; n_files=-1000; }
  n_files=$((n_files + 1))
done
[ "$n_files" -ge 3 ] ; check "output files byte-identical to the direct transient ($n_files)" $?
rm -rf out run_out

run "$WHIRL" run rotor.yaml --only spindown --quiet
check "--only spindown exits 0" $rc
[ -s out/spindown/transient.csv ] && ! echo "$out" | grep -q freq_hz ; check "--only runs only the named analysis" $?
[ -z "$err" ] ; check "--quiet: nothing on stderr" $?
rm -rf out
run "$WHIRL" run rotor.yaml --only spindown,modal-1 --dry-run
[ "$(echo "$out" | cut -d' ' -f2 | tr '\n' ' ')" = "modal transient " ] ; check "--only keeps file order" $?
run "$WHIRL" run rotor.yaml --only spindwn
[ $rc -eq 2 ] && echo "$err" | grep -q "no analysis 'spindwn' (did you mean 'spindown'?)" ; check "--only unknown name: exit 2, suggestion" $?
run "$WHIRL" run rotor.yaml --only modal-1,
[ $rc -eq 2 ] ; check "--only empty name: exit 2" $?

run "$WHIRL" run plain.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "has no analyses" ; check "no analyses: exit 1" $?
run "$WHIRL" run plain.yaml --list
[ $rc -eq 0 ] && [ -z "$out" ] ; check "no analyses: --list prints nothing" $?

# A misspelt option: refused with its position before anything runs.
sed 's/      t-end: 100ms/      t-edn: 100ms/' rotor.yaml >typo.yaml
run "$WHIRL" check typo.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "^typo.yaml:17:7: analysis 'spindown': transient has no option 't-edn' (did you mean 't-end'?)" ; check "check: misspelt option at file:line:col with suggestion" $?
run "$WHIRL" run typo.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "^typo.yaml:17:7: .*did you mean 't-end'" && [ ! -e out ] && ! echo "$out" | grep -q freq_hz
check "run: misspelt option refused before the first analysis runs" $?
sed 's/json: true/json: "yes"/' rotor.yaml >flag.yaml
run "$WHIRL" check flag.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "^flag.yaml:13:21: .*option 'json' of modal is a flag: write 'json: true'" ; check "flag given a value" $?
sed 's|out: out/spindown|out: true|' rotor.yaml >val.yaml
run "$WHIRL" check val.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "^val.yaml:23:12: .*option 'out' of transient takes a value, got true" ; check "value option given true" $?

# Model-level rules (also in tests/bad/): unknown command, duplicate name.
sed 's/command: transient/command: transent/' rotor.yaml >cmd.yaml
run "$WHIRL" check cmd.yaml
[ $rc -eq 1 ] && echo "$err" | grep -q "^cmd.yaml:15:14: analysis #2: unknown command 'transent' (did you mean 'transient'?)" ; check "unknown command" $?
sed 's/name: spindown/name: modal-1/' rotor.yaml >dup.yaml
run "$WHIRL" run dup.yaml --list
[ $rc -eq 1 ] && echo "$err" | grep -q "^dup.yaml:14:11: analysis #2: duplicate name 'modal-1'" ; check "duplicate name (with a default name)" $?

# A value the command refuses: the command's message, then the analysis's
# position; its exit status (2) is run's; --keep-going runs the rest.
sed 's/t-end: 100ms/t-end: 100/' rotor.yaml | sed 's/^  - command: modal/  - name: first\n    command: transient\n    options: {t-end: 5, out: out\/x}\n  - command: modal/' >value.yaml
run "$WHIRL" run value.yaml
[ $rc -eq 2 ] && echo "$err" | grep -q "^whirl transient: --t-end '5': no unit" && echo "$err" | grep -q "^value.yaml:12:5: analysis 'first' (transient) failed with exit status 2" ; check "bad value: command's message and the analysis position, exit 2" $?
! echo "$out" | grep -q freq_hz ; check "the run stops at the first failure" $?
run "$WHIRL" run value.yaml --keep-going
[ $rc -eq 2 ] && echo "$out" | grep -q freq_hz && [ "$(echo "$err" | grep -c 'failed with exit status 2')" = 2 ] ; check "--keep-going: the rest runs, exit is the first failure's" $?
[ ! -e out ] ; check "refused analyses write nothing" $?

# The seed-001 model's own analyses: listed and checked.
run "$WHIRL" run "$ROOT/models/seed001_magnetic_rotor.yaml" --dry-run
[ $rc -eq 0 ] && [ -n "$out" ] ; check "seed001 model: its analyses dry-run" $?

echo "$n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
