#!/bin/bash
# Command-line behaviour of `whirl`: exit codes, error format, JSON shape,
# atomic outputs.  Usage: cli_basics.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"

run "$WHIRL" --version
check "--version exits 0" $rc
echo "$out" | grep -q '^whirl [0-9]' ; check "--version prints the version" $?

for c in check modal static; do
  run "$WHIRL" help $c; check "help $c" $rc
  echo "$out" | grep -q "^usage: whirl $c" ; check "help $c shows usage" $?
done

# Seed 000 linear part: 17.2015 rad/s (= 2.737738 Hz) forward first.
run "$WHIRL" modal "$ROOT/models/seed000_linear.yaml" --json --modes 3
check "modal --json exits 0" $rc
f1=$(echo "$out" | json_field freq_hz 1)
near "$f1" 2.7377 0.0001 ; check "seed000 first mode 17.2015 rad/s (got $f1 Hz)" $?
echo "$out" | grep -q '"speed_rad_s":[[:space:]]*0' ; check "JSON has speed_rad_s" $?
[ "$(echo "$out" | grep -c '"freq_hz"')" -eq 3 ] ; check "--modes 3 gives 3 modes" $?
echo "$out" | grep -q '"whirl":[[:space:]]*"forward"' ; check "whirl field present" $?

# Speeds need a unit; units convert: 50Hz = 3000rpm = 314.159 rad/s.
run "$WHIRL" modal "$ROOT/models/jeffcott.yaml" --speed 3000
[ $rc -eq 2 ] ; check "bare speed is a usage error (exit 2, got $rc)" $?
echo "$err" | grep -q "no unit" ; check "bare speed message" $?
for s in 50Hz 3000rpm 314.159265358979rad/s; do
  run "$WHIRL" modal "$ROOT/models/jeffcott.yaml" --speed "$s" --json
  sp=$(echo "$out" | json_field speed_rad_s 1)
  near "$sp" 314.159265 0.00001 ; check "speed $s -> $sp rad/s" $?
done
run "$WHIRL" modal "$ROOT/models/jeffcott.yaml" --bogus
[ $rc -eq 2 ] ; check "unknown option exit 2" $?
run "$WHIRL" modal "$ROOT/models/jeffcott.yaml" --modes 0
[ $rc -eq 2 ] ; check "--modes 0 rejected" $?

# Model errors: file:line:col, exit 1, nothing written.
cat >"$tmp/bad.yaml" <<'YAML'
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 2.0}
bearings:
  - {node: 1, kxxx: 1.0e6}
YAML
run "$WHIRL" modal "$tmp/bad.yaml" --out "$tmp/res"
[ $rc -eq 1 ] ; check "bad model exit 1 (got $rc)" $?
echo "$err" | grep -q "^$tmp/bad.yaml:7:[0-9]*: .*kxxx" ; check "error has file:line:col ($err)" $?
echo "$err" | grep -q "did you mean 'kxx'" ; check "did-you-mean suggestion" $?
[ ! -e "$tmp/res" ] ; check "failed run writes nothing" $?
run "$WHIRL" check "$tmp/does-not-exist.yaml"
[ $rc -eq 1 ] ; check "missing file exit 1" $?
echo "$err" | grep -q "does-not-exist.yaml" ; check "missing file named" $?

# --out writes whole files, no temporaries left behind.
run "$WHIRL" modal "$ROOT/models/two_disk_rotor.yaml" --speed 3000rpm --out "$tmp/res" --quiet
check "modal --out exits 0" $rc
[ -s "$tmp/res/modal.json" ] && [ -s "$tmp/res/shapes.json" ] ; check "modal.json and shapes.json written" $?
[ -z "$(ls "$tmp/res" | grep tmp)" ] ; check "no temporary files left" $?
: >"$tmp/plainfile"
run "$WHIRL" modal "$ROOT/models/jeffcott.yaml" --out "$tmp/plainfile/sub"
[ $rc -eq 1 ] ; check "unwritable --out exit 1" $?

# Static: the flagship sags under gravity; a rotor free axially under an axial load is refused.
run "$WHIRL" static "$ROOT/models/two_disk_rotor.yaml" --json
check "static exits 0" $rc
cat >"$tmp/freez.yaml" <<'YAML'
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 2.0}
bearings:
  - {node: 1, kxx: 1.0e6, kyy: 1.0e6}
loads:
  - {node: 1, fz: 10}
YAML
run "$WHIRL" static "$tmp/freez.yaml"
[ $rc -eq 1 ] ; check "axially free rotor under axial load: exit 1" $?
echo "$err" | grep -qi "free in z" ; check "message names the free direction ($err)" $?

echo "$n_pass passed, $n_fail failed"
[ $n_fail -eq 0 ]
