#!/bin/sh
# paper-case.sh: the paper case (scenarios/paper/no-attack.yaml: h = 1 ms, 100 s, no attack) run
# by two railcosim binaries side by side, alternately, N times each (issue 12, point 3).
#
#   tools/bench/paper-case.sh --base OLD_BINARY --new NEW_BINARY [--runs 7] [--scenario FILE]
#                             [--base-scenario FILE] [--label-base NAME] [--label-new NAME]
#
# Each run is `railcosim run SCENARIO -o DIR --force` with the default outputs (CSV files, report);
# the script times the whole process (wall clock, fork to exit) and reads the simulation's own
# wall_time_s from DIR/summary.json. Rounds alternate base, new, base, new, ... so that a change
# of machine load hits both alike. Output, JSON lines on stdout:
#   {"binary":"base",...,"runs":7,"sim_wall_s_median":...,"process_wall_s_median":...,
#    "sim_wall_s":[...],"process_wall_s":[...]}
#   {"binary":"new",...}
#   {"bench":"paper-case","sim_speedup":base/new,"process_speedup":base/new,...}
# (speed-ups are ratios of medians). --base-scenario runs the base binary on another copy of the
# scenario (an older commit's own file); by default both run the same file.
# A base build of an older commit, e.g. 192cfef:
#   git worktree add --detach /tmp/base 192cfef
#   cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release -DRAILCOSIM_BUILD_TESTS=OFF
#   cmake --build /tmp/base/build -j2 --target railcosim
set -eu
. "$(dirname "$0")/../lib/two-binaries.sh"
here=$(cd "$(dirname "$0")/../.." && pwd)
base="" new="" runs=7 scenario="$here/scenarios/paper/no-attack.yaml" base_scenario=""
label_base=base label_new=new
while [ $# -gt 0 ]; do
  case "$1" in --base|--new|--runs|--scenario|--base-scenario|--label-base|--label-new) need_value paper-case.sh "$1" $# ;; esac
  case "$1" in
    --base) base=$2; shift 2 ;;
    --new) new=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --base-scenario) base_scenario=$2; shift 2 ;;
    --label-base) label_base=$2; shift 2 ;;
    --label-new) label_new=$2; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "paper-case.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
require_two_binaries paper-case.sh "$base" "$new"
[ -n "$base_scenario" ] || base_scenario=$scenario
exec python3 - "$base" "$new" "$runs" "$scenario" "$base_scenario" "$label_base" "$label_new" <<'EOF'
import json, os, shutil, statistics, subprocess, sys, tempfile, time
base, new, runs, scenario, base_scenario, label_base, label_new = sys.argv[1:]
runs = int(runs)
work = tempfile.mkdtemp(prefix="paper-case-")
entries = [(label_base, base, base_scenario), (label_new, new, scenario)]
sim = {label: [] for label, _, _ in entries}
proc = {label: [] for label, _, _ in entries}
try:
    for r in range(runs):
        for label, binary, scen in entries:
            out = os.path.join(work, label)
            t0 = time.perf_counter()
            res = subprocess.run([binary, "run", scen, "-o", out, "--force"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            t1 = time.perf_counter()
            if res.returncode != 0:
                sys.exit(f"paper-case.sh: {binary} failed ({res.returncode}): {res.stderr.decode()[-500:]}")
            with open(os.path.join(out, "summary.json")) as f:
                sim[label].append(json.load(f)["wall_time_s"])
            proc[label].append(t1 - t0)
            print(f"round {r + 1}/{runs} {label}: sim {sim[label][-1]:.4f} s, process {t1 - t0:.4f} s",
                  file=sys.stderr)
finally:
    shutil.rmtree(work, ignore_errors=True)
med = {}
for label, binary, scen in entries:
    med[label] = (statistics.median(sim[label]), statistics.median(proc[label]))
    print(json.dumps({"binary": label, "path": binary, "scenario": scen, "runs": runs,
                      "sim_wall_s_median": round(med[label][0], 6),
                      "process_wall_s_median": round(med[label][1], 6),
                      "sim_wall_s": [round(x, 6) for x in sim[label]],
                      "process_wall_s": [round(x, 6) for x in proc[label]]}))
print(json.dumps({"bench": "paper-case", "base": label_base, "new": label_new, "runs": runs,
                  "sim_speedup": round(med[label_base][0] / med[label_new][0], 3),
                  "process_speedup": round(med[label_base][1] / med[label_new][1], 3)}))
EOF
