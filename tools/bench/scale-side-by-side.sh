#!/bin/sh
# scale-side-by-side.sh: the scale benchmark (issue 12, point 2) run by two scale_benchmark
# binaries side by side, alternately, R rounds each, so that the machine's swings (other load, a
# shared L3) hit both alike; with --control the base binary runs a second time in every round,
# under the label "base-again": its ratio to "base" is the noise floor of the comparison.
#
#   tools/bench/scale-side-by-side.sh --base OLD --new NEW [--trains 1000,2000,4000,8000,10000]
#                                     [--duration 60] [--rounds 5] [--control] [-- ARGS...]
#
# Every run is `BINARY --trains N,... --duration S ARGS` (ARGS default: --estimate-prediction
# nominal, as the issue's figures: closed_loop diverges at ~1400 s), one child process per N
# (scale_benchmark's own). Output, JSON lines on stdout, medians over the rounds:
#   {"binary":"base","path":...,"rounds":R,"cpu_us_per_train_s":{"1000":..,...},
#    "ratio":{"2000":t(2000)/t(1000),...},"per_doubling":{...},"cpu_realtime_factor":{...},
#    "peak_rss_kib":{...},"rss_kib_per_train":slope,"rss_fixed_mib":intercept}
#   {"binary":"new",...}   {"binary":"base-again",...}   (with --control)
#   {"bench":"scale-side-by-side","speedup":{"N":base/new,...},"control":{"N":base/base-again}}
# ratio is the cost per train at N over that at the N before; per_doubling the same per doubling
# of N, ratio^(1 / log2(N / N_before)) (the goal: <= 1.15; from 8000 to 10^4 trains, a quarter
# more, a ratio of 1.046 is 1.15 per doubling). cpu_realtime_factor is simulated time over CPU
# time for all N trains (scale_benchmark's field of that name). The RSS fit is least squares
# over N. Progress goes to stderr.
set -eu
. "$(dirname "$0")/../lib/two-binaries.sh"
base="" new="" trains="1000,2000,4000,8000,10000" duration=60 rounds=5 control=0
while [ $# -gt 0 ]; do
  case "$1" in --base|--new|--trains|--duration|--rounds) need_value scale-side-by-side.sh "$1" $# ;; esac
  case "$1" in
    --base) base=$2; shift 2 ;;
    --new) new=$2; shift 2 ;;
    --trains) trains=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --control) control=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "scale-side-by-side.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
require_two_binaries scale-side-by-side.sh "$base" "$new"
case "$rounds" in ''|*[!0-9]*|0) echo "scale-side-by-side.sh: --rounds must be a positive integer" >&2; exit 2 ;; esac
[ $# -gt 0 ] || set -- --estimate-prediction nominal
exec python3 - "$base" "$new" "$trains" "$duration" "$rounds" "$control" "$@" <<'EOF'
import json, math, statistics, subprocess, sys
base, new, trains, duration, rounds, control = sys.argv[1:7]
extra = sys.argv[7:]
rounds, control = int(rounds), control == "1"
entries = [("base", base), ("new", new)] + ([("base-again", base)] if control else [])
runs = {label: {} for label, _ in entries}  # label -> N -> [json lines]
for r in range(rounds):
    for label, binary in entries:
        cmd = [binary, "--trains", trains, "--duration", duration] + extra
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            sys.exit(f"scale-side-by-side.sh: {' '.join(cmd)} failed ({res.returncode}): {res.stderr.strip()}")
        for line in res.stdout.splitlines():
            d = json.loads(line)
            if d.get("diverged"):
                print(f"scale-side-by-side.sh: warning: {label} N={d['trains']} diverged at "
                      f"{d.get('diverged_at_s')} s: its cost is not that of N trains", file=sys.stderr)
            runs[label].setdefault(d["trains"], []).append(d)
        costs = " ".join(f"{n}:{v[-1]['cpu_us_per_train_s']:.3f}" for n, v in sorted(runs[label].items()))
        print(f"round {r + 1}/{rounds} {label}: cpu us/train/s {costs}", file=sys.stderr)

def median(label, n, key):
    return statistics.median(d[key] for d in runs[label][n])

summary = {}
for label, binary in entries:
    ns = sorted(runs[label])
    cost = {n: median(label, n, "cpu_us_per_train_s") for n in ns}
    rss = {n: median(label, n, "peak_rss_kib") for n in ns}
    out = {"binary": label, "path": binary, "rounds": rounds, "duration_s": float(duration),
           "cpu_us_per_train_s": {str(n): round(cost[n], 4) for n in ns},
           "ratio": {str(b): round(cost[b] / cost[a], 3) for a, b in zip(ns, ns[1:])},
           "per_doubling": {str(b): round((cost[b] / cost[a]) ** (1 / math.log2(b / a)), 3)
                            for a, b in zip(ns, ns[1:]) if b != a},
           "cpu_realtime_factor": {str(n): round(1e6 / (cost[n] * n), 1) for n in ns},
           "peak_rss_kib": {str(n): rss[n] for n in ns}}
    if len(ns) > 1:
        mn, mr = sum(ns) / len(ns), sum(rss.values()) / len(ns)
        slope = sum((n - mn) * (rss[n] - mr) for n in ns) / sum((n - mn) ** 2 for n in ns)
        out["rss_kib_per_train"] = round(slope, 3)
        out["rss_fixed_mib"] = round((mr - slope * mn) / 1024, 2)
    summary[label] = cost
    print(json.dumps(out))
ns = sorted(summary["base"])
final = {"bench": "scale-side-by-side", "rounds": rounds,
         "speedup": {str(n): round(summary["base"][n] / summary["new"][n], 3) for n in ns}}
if control:
    final["control"] = {str(n): round(summary["base"][n] / summary["base-again"][n], 3) for n in ns}
print(json.dumps(final))
EOF
