#!/usr/bin/env bash
# Every path-valued option and argument of every subcommand (and live --external) given as ''
# is a usage error at parsing: exit 2, a message naming the option and what was expected, nothing
# written. Before, run --figures '', live --keys '' or --external '' and params --update '' went
# on without the option (exit 0), run --out '' and campaign --out '' failed as runs (exit 1,
# naming no option). Usage: cli_empty_values_check.sh RAILCOSIM SOURCE_DIR
set -uo pipefail
R="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1
P="$SRC/scenarios/paper/no-attack.yaml"
printf 'base: %s\ngrid:\n  attacks[0].end: [31]\n' "$SRC/scenarios/paper/attack-train3.yaml" >c.yaml
fail=0
# check NAME EXPECTED_TEXT ARGS...: exit 2, EXPECTED_TEXT in the output, and the folder left empty.
check() {
  local name=$1 text=$2
  shift 2
  timeout 60 "$R" "$@" >out 2>&1
  local status=$?
  if [[ $status != 2 ]]; then echo "FAIL: $name: exit $status, expected 2"; head -5 out; fail=1
  elif ! grep -qF -- "$text" out; then echo "FAIL: $name: '$text' not in:"; head -5 out; fail=1
  else echo "ok: $name"; fi
  local left
  left=$(ls -A | grep -vx -e c.yaml -e out)
  [[ -z "$left" ]] || { echo "FAIL: $name wrote $left"; fail=1; rm -rf $left; }
}
folder="an empty value; expected a folder path"
file="an empty value; expected a file path"
check "run SCENARIO ''" "SCENARIO: $file" run '' --out r
check "run --out ''" "--out: $folder" run "$P" --out ''
check "run --figures ''" "--figures: $folder" run "$P" --set simulation.duration=1 --out r --figures ''
check "validate SCENARIO ''" "SCENARIO: $file" validate ''
check "gains SCENARIO ''" "SCENARIO: $file" gains ''
check "report DIR ''" "DIR: $folder" report ''
check "report --figures ''" "--figures: $folder" report r --figures ''
check "campaign CAMPAIGN ''" "CAMPAIGN: $file" campaign '' --out c
check "campaign --out ''" "--out: $folder" campaign c.yaml --out ''
check "merge OUT ''" "OUT: $folder" merge '' c
check "merge DIR ''" "DIR: $folder" merge m ''
check "params --update ''" "--update: $file" params --update ''
check "live SCENARIO ''" "SCENARIO: $file" live '' --out r
check "live --out ''" "--out: $folder" live "$P" --out ''
check "live --keys ''" "--keys: $file" live "$P" --duration 0.5 --out r --keys ''
check "live --external ''" "--external: an empty value; expected a follower number" live "$P" --duration 0.5 --out r --external ''
exit $fail
