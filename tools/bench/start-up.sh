#!/bin/sh
# start-up.sh: the start-up cost of two railcosim binaries, side by side: `railcosim --version`
# (parse the command line, print, exit: nearly all of it is the dynamic loader's work) run
# alternately by each, N times (issue 12, point 3: fewer shared libraries at start-up).
#
#   tools/bench/start-up.sh --base OLD_BINARY --new NEW_BINARY [--runs 50] [-- ARGS...]
#
# ARGS (default --version) replace the command line. Each process is timed from spawn to exit
# (wall clock) and by its own CPU time (user + system, from wait4), the latter less disturbed by
# other load on the machine. `libraries` is the line count of `ldd BINARY` (what the loader maps
# at start-up, the vDSO and the loader included). Output, JSON lines on stdout:
#   {"binary":"base","path":...,"libraries":32,"runs":50,"wall_s_median":...,"cpu_s_median":...}
#   {"binary":"new",...}
#   {"bench":"start-up","wall_speedup":base/new,"cpu_speedup":base/new}   (ratios of medians)
set -eu
. "$(dirname "$0")/../lib/two-binaries.sh"
base="" new="" runs=50
while [ $# -gt 0 ]; do
  case "$1" in --base|--new|--runs) need_value start-up.sh "$1" $# ;; esac
  case "$1" in
    --base) base=$2; shift 2 ;;
    --new) new=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "start-up.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
require_two_binaries start-up.sh "$base" "$new"
[ $# -gt 0 ] || set -- --version
exec python3 - "$base" "$new" "$runs" "$@" <<'PY'
import json, os, statistics, subprocess, sys, time
base, new, runs = sys.argv[1:4]
args = sys.argv[4:]
runs = int(runs)
entries = [("base", base), ("new", new)]
wall = {label: [] for label, _ in entries}
cpu = {label: [] for label, _ in entries}
devnull = os.open(os.devnull, os.O_WRONLY)
for r in range(runs):
    for label, binary in entries:
        t0 = time.perf_counter()
        pid = os.posix_spawn(binary, [binary] + args, os.environ,
                             file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1)])
        _, status, usage = os.wait4(pid, 0)
        t1 = time.perf_counter()
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"start-up.sh: {binary} {' '.join(args)} exited {os.waitstatus_to_exitcode(status)}")
        wall[label].append(t1 - t0)
        cpu[label].append(usage.ru_utime + usage.ru_stime)
med = {}
for label, binary in entries:
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True).stdout
    med[label] = (statistics.median(wall[label]), statistics.median(cpu[label]))
    print(json.dumps({"binary": label, "path": binary, "args": args,
                      "libraries": len(ldd.strip().splitlines()), "runs": runs,
                      "wall_s_median": round(med[label][0], 6), "cpu_s_median": round(med[label][1], 6),
                      "wall_s_min": round(min(wall[label]), 6), "cpu_s_min": round(min(cpu[label]), 6)}))
print(json.dumps({"bench": "start-up", "runs": runs, "args": args,
                  "wall_speedup": round(med["base"][0] / med["new"][0], 3),
                  "cpu_speedup": round(med["base"][1] / med["new"][1], 3) if med["new"][1] > 0 else None}))
PY
