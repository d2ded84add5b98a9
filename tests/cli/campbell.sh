#!/bin/bash
# `whirl campbell`: JSON shape, speed ranges, exit codes, atomic plot and CSV
# outputs.  Usage: campbell.sh WHIRL_BINARY REPO_ROOT
#
# Expected numbers come from the closed forms in the comments (the physics is
# tested in tests/unit/test_campbell.c); here the command line is tested.
. "$(dirname "$0")/lib.sh" "$@"
# py EXPR: evaluate a Python expression with the JSON on stdin bound to d
py() { python3 -c "import json,sys; d=json.load(sys.stdin); print($1)"; }

# Jeffcott rotor (models/jeffcott.yaml): 2 kg on 1 MN/m, sqrt(k/m) = 707.107
# rad/s = 6752.37 rpm = 112.5395 Hz at every speed; 1X meets it there, 2X at half.
J="$ROOT/models/jeffcott.yaml"
run "$WHIRL" help campbell
check "help campbell" $rc
echo "$out" | grep -q "^usage: whirl campbell" ; check "help shows usage" $?

run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --modes 2 --json --quiet
check "campbell --json exits 0 ($err)" $rc
[ "$(echo "$out" | py 'sorted(d.keys())')" = "['critical_speeds', 'crossings', 'inserted', 'modes', 'speeds_rad_s', 'stats', 'veerings']" ]
check "top-level keys" $?
[ "$(echo "$out" | py 'len(d["modes"])')" = 2 ] ; check "two branches" $?
[ "$(echo "$out" | py 'all(len(m[k]) == len(d["speeds_rad_s"]) for m in d["modes"] for k in ("freq_hz","logdec","zeta","whirl","type"))')" = True ]
check "per-speed arrays as long as speeds_rad_s" $?
[ "$(echo "$out" | py 'sorted(m["whirl"][5] for m in d["modes"])')" = "['backward', 'forward']" ]
check "one forward, one backward branch" $?
f=$(echo "$out" | py 'd["modes"][0]["freq_hz"][7]')
near "$f" 112.5395 0.0001 ; check "branch at sqrt(k/m)/2pi = 112.5395 Hz (got $f)" $?
[ "$(echo "$out" | py 'len(d["critical_speeds"])')" = 1 ] ; check "one forward critical speed" $?
cs=$(echo "$out" | py 'd["critical_speeds"][0]["speed_rpm"]')
near "$cs" 6752.372 0.001 ; check "critical speed 6752.372 rpm (got $cs)" $?
[ "$(echo "$out" | py 'sorted(d["critical_speeds"][0].keys())')" = "['freq_hz', 'mode', 'order', 'outside_bearing_data', 'speed_rad_s', 'speed_rpm', 'type', 'whirl']" ]
check "critical speed keys" $?
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --modes 2 --json --backward --orders 1,2 --quiet
[ "$(echo "$out" | py 'len(d["critical_speeds"])')" = 4 ] ; check "--backward --orders 1,2: four critical speeds" $?
o2=$(echo "$out" | py 'sorted(c["speed_rpm"] for c in d["critical_speeds"] if c["order"] == 2)[0]')
near "$o2" 3376.186 0.001 ; check "2X critical at 3376.186 rpm (got $o2)" $?

# the list form, units on every entry
run "$WHIRL" campbell "$J" --speeds 1000rpm,50Hz,400rad/s --modes 2 --json --quiet
check "speed list exits 0" $rc
sp=$(echo "$out" | py 'd["speeds_rad_s"][1]')
near "$sp" 314.159265 0.00001 ; check "50Hz = 314.159 rad/s (got $sp)" $?

# bad command lines: exit 2, nothing run
for bad in "--speeds 0:12000:25" "--speeds 12000:0rpm:25" "--speeds 0:12000rpm:1" "--speeds 0:12000rpm:x" \
           "--speeds 2000rpm,1000rpm" "--speeds abc" "--modes 0 --speeds 0:100rpm:3" "--speeds 0:100rpm:3 --orders 1,-2" \
           "--speeds 0:100rpm:3 --filter-type bending" "--speeds 0:100rpm:3 --color rainbow" \
           "--speeds 0:100rpm:3 --fmax 500" "--speeds 0:100rpm:3 --svg $tmp/x.png" ""; do
  run "$WHIRL" campbell "$J" $bad
  [ $rc -eq 2 ] ; check "'$bad' is a usage error (exit 2, got $rc)" $?
done
[ ! -e "$tmp/x.png" ] ; check "rejected command line writes nothing" $?

# veering model (tests/models/campbell_rigid_veering.yaml): reported, with keys
V="$ROOT/tests/models/campbell_rigid_veering.yaml"
run "$WHIRL" campbell "$V" --speeds 0:3000rpm:61 --modes 4 --json --quiet
check "veering model exits 0" $rc
[ "$(echo "$out" | py 'len(d["veerings"])')" = 1 ] ; check "one veering" $?
[ "$(echo "$out" | py 'sorted(d["veerings"][0].keys())')" = "['freq_hz', 'gap_hz', 'mac_cross', 'mac_self', 'modes', 'speed_hi_rad_s', 'speed_lo_rad_s', 'speed_rad_s', 'speed_rpm']" ]
check "veering keys" $?
[ "$(echo "$out" | py 'sum(d["inserted"]) > 0')" = True ] ; check "speeds inserted" $?

# outputs: --svg, --png, --csv written whole; no temporaries; a failing run writes nothing
run "$WHIRL" campbell "$V" --speeds 0:3000rpm:31 --modes 4 --svg "$tmp/plots/c.svg" --png "$tmp/plots/c.png" --csv "$tmp/plots/c.csv" --quiet
check "plots exit 0 ($err)" $rc
[ -s "$tmp/plots/c.svg" ] && head -c 200 "$tmp/plots/c.svg" | grep -q "<svg" ; check "SVG written" $?
[ -s "$tmp/plots/c.png" ] && [ "$(head -c 4 "$tmp/plots/c.png" | tail -c 3)" = "PNG" ] ; check "PNG written" $?
[ "$(head -1 "$tmp/plots/c.csv" | cut -d, -f1-4)" = "speed_rad_s,speed_rpm,inserted,m0_freq_hz" ] ; check "CSV header" $?
[ "$(wc -l <"$tmp/plots/c.csv")" -ge 32 ] ; check "CSV one row per speed" $?
[ -z "$(ls "$tmp/plots" | grep -v '^c\.\(svg\|png\|csv\)$')" ] ; check "no temporary files left" $?
: >"$tmp/plainfile"
run "$WHIRL" campbell "$V" --speeds 0:3000rpm:5 --modes 4 --svg "$tmp/plainfile/c.svg" --quiet
[ $rc -eq 1 ] ; check "unwritable --svg exit 1 (got $rc)" $?
cat >"$tmp/bad.yaml" <<'YAML'
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: -2.0}
YAML
run "$WHIRL" campbell "$tmp/bad.yaml" --speeds 0:3000rpm:5 --svg "$tmp/bad.svg"
[ $rc -eq 1 ] ; check "bad model exit 1 (got $rc)" $?
echo "$err" | grep -q "^$tmp/bad.yaml:5:" ; check "error has file:line ($err)" $?
[ ! -e "$tmp/bad.svg" ] ; check "failed run writes no plot" $?

# filters: type and frequency
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:5 --modes 3 --json --filter-type axial --quiet
[ "$(echo "$out" | py '[m["branch_type"] for m in d["modes"]]')" = "['axial']" ] ; check "--filter-type axial" $?
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:5 --modes 3 --json --fmax 150Hz --quiet
[ "$(echo "$out" | py 'len(d["modes"])')" = 2 ] ; check "--fmax 150Hz drops the 225 Hz axial branch" $?

# table output names the critical speed
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --modes 2 --quiet
echo "$out" | grep -q "6752.37 rpm" ; check "table lists the critical speed" $?

# --solver: the reduced basis on the Jeffcott rotor (3 live DOFs, x, y, z: the
# anchors span the space) gives the same branches and critical speed; the
# stats say which solver ran.
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --modes 2 --json --quiet --solver reduced
check "campbell --solver reduced exits 0 ($err)" $rc
[ "$(echo "$out" | py 'd["stats"]["solver"]')" = reduced ] ; check "stats.solver reduced" $?
[ "$(echo "$out" | py 'd["stats"]["full_solves"] < 25 and d["stats"]["reduced_solves"] > 0')" = True ]
check "reduced solves counted" $?
f=$(echo "$out" | py 'd["modes"][0]["freq_hz"][7]')
near "$f" 112.5395 0.0001 ; check "reduced: branch at 112.5395 Hz (got $f)" $?
c=$(echo "$out" | py 'd["critical_speeds"][0]["speed_rpm"]')
near "$c" 6752.37 0.01 ; check "reduced: critical speed 6752.37 rpm (got $c)" $?
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --modes 2 --json --quiet --solver full
[ "$(echo "$out" | py 'd["stats"]["solver"]')" = full ] ; check "stats.solver full" $?
run "$WHIRL" campbell "$J" --speeds 0:12000rpm:25 --solver fast
[ $rc -eq 2 ] ; check "--solver fast is a usage error (exit 2, got $rc)" $?

# The text table of an undamped model (seed 001: no damping in the Campbell
# model) prints its round-off log decrements (|delta| ~ 1e-14) as 0.0000, as
# whirl modal does, not as -6e-15
run "$WHIRL" campbell "$ROOT/models/seed001_magnetic_rotor.yaml" --speeds 0:3000rpm:11 --modes 4 --quiet
bad=$(echo "$out" | awk '$2 == "lateral" || $2 == "axial" { if ($5 !~ /^[0-9]+\.[0-9][0-9][0-9][0-9]$/) print $5 }')
[ $rc -eq 0 ] && [ -z "$bad" ] && echo "$out" | grep -q "min logdec" ; check "undamped min logdec printed as 0.0000 (got '$bad')" $?

echo "$n_pass passed, $n_fail failed"
[ $n_fail -eq 0 ]
