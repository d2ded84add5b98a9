#!/usr/bin/env bash
# CLI test for `whirl report`: the HTML design-review page.
#   bash tests/cli/report.sh WHIRL ROOT
# Expected values are independent of the program: the two-disk rotor's mass
# by hand (rho pi r^2 L + the disks), the Jeffcott critical speed from
# sqrt(k/m), the API 684 margin from its formula.  The page is loaded in
# headless Chromium (Debian package `chromium`, skipped when missing): the
# DOM must hold every section, the log must show no script errors, and the
# screenshot must not be blank (a blank page is checked to fail that test).
set -u
WHIRL=${1:?usage: report.sh WHIRL ROOT}
ROOT=${2:?usage: report.sh WHIRL ROOT}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { if eval "$2"; then ok; else bad "$1"; fi; }

TWO=$ROOT/models/two_disk_rotor.yaml
JEFF=$ROOT/models/jeffcott.yaml
SEED0=$ROOT/models/seed000_linear.yaml
SEED1=$ROOT/models/seed001_magnetic_rotor.yaml

# ---- command line ----
"$WHIRL" report > /dev/null 2>&1
check "no model: exit 2" '[ $? -eq 2 ]'
"$WHIRL" report "$TWO" --out "$TMP/bad" --speeds 0:1000rpm:x > /dev/null 2> "$TMP/err"
check "bad --speeds: exit 2" '[ $? -eq 2 ]'
check "bad --speeds: message" 'grep -q -- "--speeds" "$TMP/err"'
check "bad --speeds: nothing written" '[ ! -e "$TMP/bad" ]'
"$WHIRL" report "$TMP/missing.yaml" --out "$TMP/miss" > /dev/null 2> "$TMP/err"
check "missing model: exit 1" '[ $? -eq 1 ]'
check "missing model: no page" '[ ! -e "$TMP/miss/report.html" ]'
"$WHIRL" help report | grep -q "report.html"
check "whirl help report" '[ $? -eq 0 ]'

# every subcommand has its help page
for c in $("$WHIRL" help | awk '/^commands:/ { on = 1; next } /^$/ { on = 0 } on && $1 != "help" { print $1 }'); do
  "$WHIRL" help "$c" > "$TMP/help" 2>&1
  check "whirl help $c" '[ $? -eq 0 ] && grep -q "^usage: whirl " "$TMP/help"'
done

# ---- two-disk rotor ----
"$WHIRL" report "$TWO" --out "$TMP/two" --operating 3000rpm:3600rpm --speeds 0:5400rpm:31 \
  --response-speeds 0:5400rpm:151 --quiet 2> "$TMP/err"
check "two-disk: exit 0" '[ $? -eq 0 ]'
H=$TMP/two/report.html
check "two-disk: page written" '[ -s "$H" ]'
check "two-disk: quiet" '[ ! -s "$TMP/err" ]'
for id in verdict summary rotor modes shapes campbell critical stability unbalance settings; do
  check "two-disk: section $id" 'grep -q "<section id=\"$id\">" "$H"'
done
check "two-disk: no magnets section without magnet bearings" '! grep -q "id=\"magnets\"" "$H"'
# self-contained: no links out, no scripts, every src= an embedded data URI
check "no http(s) references" '! grep -qiE "https?:" "$H"'
check "no scripts" '! grep -qi "<script" "$H"'
check "no external style sheets" '! grep -qiE "<link|@import|url\(" "$H"'
check "every src= is a data URI" '! grep -oE "src=\"[^\"]*" "$H" | grep -qv "^src=\"data:image/svg+xml;base64,"'
nimg=$(grep -o 'src="data:image/svg+xml;base64,' "$H" | wc -l)
check "figures embedded (mode shapes, Campbell, stability map, Bode: >= 9, got $nimg)" '[ "$nimg" -ge 9 ]'
check "rotor drawing inline" 'grep -q "aria-label=\"rotor drawing\"" "$H"'
# total mass by hand: steel shaft 50 mm x 1.5 m plus the two disks
mass=$(awk 'BEGIN { printf "%.4f", 7810 * 3.14159265358979 * 0.025^2 * 1.5 + 33.65 + 52.60 }')
got=$(grep -o 'total mass \[kg\]</th><td class="l">[0-9.]*' "$H" | sed 's/.*>//')
check "total mass $got = $mass kg by hand" 'awk -v a="$got" -v b="$mass" "BEGIN { exit !(a - b < 1e-3 && b - a < 1e-3) }"'
check "operating range from --operating" 'grep -q "3000 to 3600 rpm (--operating)" "$H"'
check "verdict shown" 'grep -qE "class=\"verdict (pass|fail|remark|na)\">(PASS|FAIL|PASS WITH REMARKS|INCOMPLETE)<" "$H"'
check "version in the page" 'grep -q "$("$WHIRL" --version | sed "s/whirl //")" "$H"'
# same input, same bytes
cp "$H" "$TMP/first.html"
"$WHIRL" report "$TWO" --out "$TMP/two" --operating 3000rpm:3600rpm --speeds 0:5400rpm:31 \
  --response-speeds 0:5400rpm:151 --quiet
check "deterministic page" 'cmp -s "$H" "$TMP/first.html"'
check "command line in the settings" 'grep -q "whirl report $TWO --out $TMP/two --speeds 0:5400rpm:31" "$H"'

# ---- Jeffcott: critical speed sqrt(k/m) and its API 684 margin ----
"$WHIRL" report "$JEFF" --out "$TMP/jeff" --operating 3000rpm:4000rpm --speeds 0:10000rpm:41 --quiet 2> /dev/null
check "Jeffcott: exit 0" '[ $? -eq 0 ]'
J=$TMP/jeff/report.html
crit=$(awk 'BEGIN { printf "%.1f", sqrt(1e6 / 2) * 30 / 3.14159265358979 }')   # 6752.5 rpm
row=$(sed -n '/<section id="critical">/,/<\/section>/p' "$J" | grep -o '<tr><td>[0-9.]*</td>' | head -1 | grep -o '[0-9.]*')
check "Jeffcott critical $row rpm = sqrt(k/m) = $crit rpm" 'awk -v a="$row" -v b="$crit" "BEGIN { exit !(a - b < 0.5 && b - a < 0.5) }"'
sm=$(awk -v c="$crit" 'BEGIN { printf "%.1f", 100 * (c - 4000) / 4000 }')      # 68.8 % above
check "Jeffcott margin above the range ${sm}%" 'sed -n "/<section id=\"critical\">/,/<\/section>/p" "$J" | grep -q "<td>$sm</td><td class=\"l pass\">pass</td>"'

# ---- seed 000: no unbalance, no speed range: sections skipped with the reason ----
"$WHIRL" report "$SEED0" --out "$TMP/s0" --quiet
check "seed000: exit 0" '[ $? -eq 0 ]'
S0=$TMP/s0/report.html
check "seed000: Campbell skipped with reason" 'grep -q "Campbell diagram was skipped: no speed range" "$S0"'
check "seed000: response skipped with reason" 'grep -q "unbalance response was skipped: the model has no unbalance" "$S0"'
check "seed000: verdict not judged / incomplete" 'grep -qE ">(NOT JUDGED|INCOMPLETE)<" "$S0"'
check "seed000: modal table present" 'grep -q "<section id=\"modes\">" "$S0"'

# ---- seed 001: magnet bearings (reduced sweeps) ----
"$WHIRL" report "$SEED1" --out "$TMP/s1" --speeds 0:1500rpm:16 --response-speeds 0:1500rpm:61 --quiet 2> /dev/null
check "seed001: exit 0" '[ $? -eq 0 ]'
S1=$TMP/s1/report.html
check "seed001: magnet section" 'grep -q "<section id=\"magnets\">" "$S1"'
check "seed001: linearisation noted" 'grep -q "linearised at the static operating point" "$S1"'

# ---- headless Chromium ----
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
PY=$(command -v python3 || true)
if [ -z "$CHROMIUM" ]; then
  echo "SKIP: chromium not installed (scripts/setup installs it): page-load and screenshot checks not run"
else
  chrome() { timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$TMP/profile" --enable-logging=stderr --v=0 "$@"; }
  chrome --dump-dom "file://$H" > "$TMP/dom.html" 2> "$TMP/chrome.log"
  check "chromium: dump-dom ran" '[ -s "$TMP/dom.html" ]'
  for id in verdict summary rotor modes shapes campbell critical stability unbalance settings; do
    check "chromium DOM: section $id" 'grep -q "id=\"$id\"" "$TMP/dom.html"'
  done
  check "chromium: no script errors" '! grep -qiE "Uncaught|CONSOLE\(" "$TMP/chrome.log"'
  check "chromium: no failed loads" '! grep -qiE "net::ERR|Failed to load" "$TMP/chrome.log"'
  chrome --screenshot="$TMP/shot.png" --window-size=1200,3000 "file://$H" > /dev/null 2>> "$TMP/chrome.log"
  check "chromium: screenshot written" '[ -s "$TMP/shot.png" ]'
  printf '<!DOCTYPE html><html><head><meta charset="utf-8"></head><body></body></html>\n' > "$TMP/blank.html"
  chrome --screenshot="$TMP/blank.png" --window-size=1200,3000 "file://$TMP/blank.html" > /dev/null 2>> "$TMP/chrome.log"
  if [ -z "$PY" ] || ! "$PY" -c 'import zlib' 2> /dev/null; then
    echo "SKIP: python3 with zlib missing: screenshot ink check not run"
  else
    # fraction of non-white samples of a PNG (8-bit RGB/RGBA, all five filters)
    cat > "$TMP/ink.py" << 'EOF'
import struct, sys, zlib
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n'
pos, idat = 8, b''
while pos < len(data):
    n, = struct.unpack('>I', data[pos:pos + 4]); typ = data[pos + 4:pos + 8]; body = data[pos + 8:pos + 8 + n]
    pos += 12 + n
    if typ == b'IHDR':
        w, h, depth, ctype = struct.unpack('>IIBB', body[:10])
        assert depth == 8 and ctype in (2, 6)
        bpp = 3 if ctype == 2 else 4
    elif typ == b'IDAT':
        idat += body
raw, stride = zlib.decompress(idat), w * bpp
prev, i, ink = bytearray(stride), 0, 0
dark = bytes(1 if v < 200 else 0 for v in range(256))
for y in range(h):
    f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride]); i += 1 + stride
    if f == 2:
        line = bytearray((a + b) & 255 for a, b in zip(line, prev))
    elif f:
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0; b = prev[x]; c = prev[x - bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            else:
                p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    ink += bytes(line).translate(dark).count(1)
    prev = line
print('%.5f' % (ink / float(w * h * bpp)))
EOF
    frac=$("$PY" "$TMP/ink.py" "$TMP/shot.png" 2> /dev/null || echo 0)
    blank=$("$PY" "$TMP/ink.py" "$TMP/blank.png" 2> /dev/null || echo 1)
    check "screenshot not blank (ink fraction $frac > 0.02)" 'awk -v f="$frac" "BEGIN { exit !(f > 0.02) }"'
    check "the ink check fails on a blank page ($blank <= 0.02)" 'awk -v f="$blank" "BEGIN { exit !(f <= 0.02) }"'
  fi
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
