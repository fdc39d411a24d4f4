#!/usr/bin/env python3
# check-scale-side-by-side.py SCRIPT SCALE_BENCHMARK: runs tools/bench/scale-side-by-side.sh with
# the one benchmark as base and new (--control: three entries) on small platoon runs, and checks
# its summary against its own per-binary lines: the ratios, the figures per doubling, the CPU
# real-time factors and the speed-ups must follow from the medians it printed. Exit 1 on any
# mismatch (printed), 0 otherwise.
import json, math, subprocess, sys
script, bench = sys.argv[1], sys.argv[2]
trains = [100, 200, 250]  # 200 -> 250: a step that is not a doubling
res = subprocess.run(["sh", script, "--base", bench, "--new", bench, "--trains", ",".join(map(str, trains)),
                      "--duration", "2", "--rounds", "3", "--control"], capture_output=True, text=True)
if res.returncode != 0:
    sys.exit(f"scale-side-by-side.sh failed ({res.returncode}): {res.stderr}")
lines = [json.loads(l) for l in res.stdout.splitlines()]
errors = []
def check(ok, what):
    if not ok:
        errors.append(what)
check([l.get("binary") for l in lines[:3]] == ["base", "new", "base-again"], f"entries: {lines[:3]}")
check(lines[3].get("bench") == "scale-side-by-side" and lines[3].get("rounds") == 3, f"summary: {lines[3]}")
progress = [l for l in res.stderr.splitlines() if l.startswith("round ")]
check(len(progress) == 9, f"{len(progress)} progress lines, not 3 rounds x 3 entries")
cost = {}
for entry in lines[:3]:
    c = {int(n): v for n, v in entry["cpu_us_per_train_s"].items()}
    cost[entry["binary"]] = c
    check(sorted(c) == trains, f"{entry['binary']}: trains {sorted(c)}")
    for a, b in zip(trains, trains[1:]):
        r = entry["ratio"][str(b)]
        check(abs(r - c[b] / c[a]) <= 0.0005 + 1e-9, f"{entry['binary']} ratio {b}: {r} vs {c[b] / c[a]}")
        d = entry["per_doubling"][str(b)]
        want = (c[b] / c[a]) ** (1 / math.log2(b / a))
        check(abs(d - want) <= 0.0005 + 1e-9, f"{entry['binary']} per_doubling {b}: {d} vs {want}")
    for n in trains:
        rt = entry["cpu_realtime_factor"][str(n)]
        check(abs(rt - 1e6 / (c[n] * n)) <= 0.05 + 1e-9, f"{entry['binary']} realtime {n}: {rt}")
    rss = {int(n): v for n, v in entry["peak_rss_kib"].items()}
    mn, mr = sum(trains) / 3, sum(rss.values()) / 3
    slope = sum((n - mn) * (rss[n] - mr) for n in trains) / sum((n - mn) ** 2 for n in trains)
    check(abs(entry["rss_kib_per_train"] - slope) <= 0.0005 + 1e-9, f"{entry['binary']} rss slope")
for n in trains:
    s = lines[3]["speedup"][str(n)]
    check(abs(s - cost["base"][n] / cost["new"][n]) <= 0.0005 + 1e-9, f"speedup {n}: {s}")
    k = lines[3]["control"][str(n)]
    check(abs(k - cost["base"][n] / cost["base-again"][n]) <= 0.0005 + 1e-9, f"control {n}: {k}")
for e in errors:
    print("check-scale-side-by-side:", e)
sys.exit(1 if errors else 0)
