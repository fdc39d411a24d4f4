#!/bin/bash
# A run folder's scenario.yaml is the scenario that ran, seed included: `railcosim run S ARGS...`
# (ARGS with --seed, --set ...) and then `railcosim run` of a copy of its scenario.yaml elsewhere
# must write the same files (summary.json apart from its wall time, command line and scenario
# hash: the file differs), and scenario.yaml must say `seed: EXPECTED_SEED`.
# Usage: cli_seed_rerun_check.sh WORK_DIR EXPECTED_SEED railcosim SCENARIO ARGS...
set -u
work=$1 expected_seed=$2 railcosim=$3 scenario=$4
shift 4
rm -rf "$work" && mkdir -p "$work" || exit 1
fail=0
"$railcosim" run "$scenario" --out "$work/first" --no-report "$@" > "$work/first.out" 2>&1 ||
  { echo "the first run failed:"; cat "$work/first.out"; exit 1; }
grep -qx "  seed: $expected_seed" "$work/first/scenario.yaml" ||
  { echo "scenario.yaml does not say seed: $expected_seed:"; grep -n seed "$work/first/scenario.yaml"; fail=1; }
grep -qx "  \"seed\": $expected_seed," "$work/first/summary.json" ||
  { echo "summary.json does not say seed $expected_seed:"; grep -n '"seed"' "$work/first/summary.json"; fail=1; }
cp "$work/first/scenario.yaml" "$work/copy.yaml"
"$railcosim" run "$work/copy.yaml" --out "$work/again" --no-report > "$work/again.out" 2>&1 ||
  { echo "the rerun of scenario.yaml failed:"; cat "$work/again.out"; exit 1; }
for f in timeseries.csv packets.csv events.csv scenario.yaml; do
  cmp -s "$work/first/$f" "$work/again/$f" || { echo "$f differs between the run and the rerun of its scenario.yaml"; fail=1; }
done
masked() { grep -v '"wall_time_s"\|"scenario"\|"scenario_sha256"' "$1" | sed '/"command_line"/,/\]/d'; }
diff <(masked "$work/first/summary.json") <(masked "$work/again/summary.json") > "$work/summary.diff" ||
  { echo "summary.json differs between the run and the rerun:"; head -20 "$work/summary.diff"; fail=1; }
exit $fail
