# Shared preamble of the command-line tests, sourced by each script as
#   . "$(dirname "$0")/lib.sh" "$@"
# so every script still runs as `bash SCRIPT WHIRL ROOT` (tests/CMakeLists.txt
# passes the built whirl and the source tree).  Not a test itself (excluded
# from the glob there).
# Sets WHIRL, ROOT, a temporary directory $tmp removed on exit, the counters
# n_pass / n_fail, and the helpers below; each script ends with its own
# "N passed, M failed" line and exit status.
set -u
WHIRL=${1:?usage: bash SCRIPT WHIRL ROOT}
ROOT=${2:?usage: bash SCRIPT WHIRL ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
n_pass=0
# check NAME CONDITION-EXIT-STATUS
check() { if [ "$2" -eq 0 ]; then n_pass=$((n_pass + 1)); else echo "FAIL: $1"; n_fail=$((n_fail + 1)); fi; }
# run CMD...: exit status in $rc, stdout in $out, stderr in $err
run() { "$@" >"$tmp/.out" 2>"$tmp/.err"; rc=$?; out=$(cat "$tmp/.out"); err=$(cat "$tmp/.err"); }
# near A B TOL: |A - B| <= TOL
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
# json_field KEY N: the N-th numeric value of "KEY" on stdin
json_field() { grep -o "\"$1\":[[:space:]]*[-0-9.eE+]*" | sed -n "${2}p" | sed 's/.*:[[:space:]]*//'; }
