#!/bin/bash
# `whirl transient --magnet-table`: the seed-001 magnet bearings from their
# force tables (default) against the direct evaluation (--magnet-table off,
# the independent reference) over a short run pushed off centre; the
# tables' reported error bound; square rings (not axisymmetric) stay
# direct with a warning; bad values exit 2.
# Usage: magnet_table.sh WHIRL_BINARY REPO_ROOT
. "$(dirname "$0")/lib.sh" "$@"
MODEL=$ROOT/models/seed001_magnetic_rotor.yaml

run "$WHIRL" transient "$MODEL" --t-end 10ms --magnet-table bogus
check "--magnet-table bogus exits 2" $([ $rc -eq 2 ]; echo $?)
echo "$err" | grep -q "expected off or a tolerance" ; check "bad value explained" $?
run "$WHIRL" transient "$MODEL" --t-end 10ms --magnet-table 1e-12
check "--magnet-table 1e-12 exits 2" $([ $rc -eq 2 ]; echo $?)

# 40 ms pushed 0.5 mm at the hub at 314 rad/s (one third of a bounce period)
common=(--t-end 40ms --dt-out 1ms --speed0 314rad/s --offset 3:x:5e-4 --probe 2,3,4 --rayleigh-beta 10us)
run "$WHIRL" transient "$MODEL" "${common[@]}" --out "$tmp/tab"
check "table run exits 0" $rc
n_tab=$(echo "$err" | grep -c "magnet bearing from a .* table.*bound 1.0e-06")
check "both bearings tabulated with the default bound ($n_tab)" $([ "$n_tab" -eq 2 ]; echo $?)
run "$WHIRL" transient "$MODEL" "${common[@]}" --magnet-table off --out "$tmp/dir"
check "direct run exits 0" $rc
echo "$err" | grep -q "table" ; check "no table with off" $([ $? -ne 0 ]; echo $?)
# last sample: x of the bearing nodes and the hub, table vs direct, within
# 1e-5 of the 0.5 mm push (force error <= 1e-6 of the envelope's force moves
# the orbit by ~5e-10 m, integration at rtol 1e-6 by as much: 10 x both)
last_tab=$(tail -n 1 "$tmp/tab/transient.csv")
last_dir=$(tail -n 1 "$tmp/dir/transient.csv")
awk -v a="$last_tab" -v b="$last_dir" 'BEGIN {
  n = split(a, x, ","); split(b, y, ","); worst = 0;
  for (p = 0; p < 3; p++) for (d = 0; d < 2; d++) { k = 4 + 6 * p + d; e = x[k] - y[k]; if (e < 0) e = -e; if (e > worst) worst = e }
  printf "  table vs direct after 40 ms: max |dx|, |dy| = %.3g m (bound 5e-9 m)\n", worst;
  exit !(worst <= 5e-9) }'
check "table run follows the direct run" $?

# square rings: no axisymmetric table, direct with a warning
sed 's/offset: 0.001}/offset: 0.001, ring_model: square}/' "$MODEL" >"$tmp/square.yaml"
run "$WHIRL" transient "$tmp/square.yaml" --t-end 2ms --dt-out 1ms --rayleigh-beta 10us
check "square rings run exits 0" $rc
n_dir=$(echo "$err" | grep -c "warning: magnet bearing evaluated directly")
check "square rings warned ($n_dir)" $([ "$n_dir" -eq 2 ]; echo $?)

echo "magnet_table.sh: $n_pass passed, $n_fail failed"
[ "$n_fail" -eq 0 ]
