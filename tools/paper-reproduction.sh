#!/usr/bin/env bash
# Regenerates the table of docs/paper-reproduction.md ("Reproduction with the certified gains,
# both information models"): runs scenarios/campaigns/paper-reproduction.yaml into OUT with
# `railcosim campaign ... -j 2` (a rerun on the same OUT resumes and runs nothing; a folder that
# is not a campaign folder, or one of another campaign file, is refused by the campaign command),
# then prints the markdown table, one row per (case, information model), to stdout. The
# campaign's own progress and result lines go to stderr.
# The table is read from OUT/campaign.sqlite with python3's sqlite3 module (standard library; no
# sqlite3 command-line tool needed). It holds no wall time: the same table on every run.
# Usage: tools/paper-reproduction.sh OUT [RAILCOSIM]   (RAILCOSIM default: build/release/tools/railcosim,
# else build/ci/tools/railcosim)   Exit: 0 ok, else the failing command's status (2: usage).
set -euo pipefail
out="${1:-}"
[[ -n "$out" ]] || { echo "usage: tools/paper-reproduction.sh OUT [RAILCOSIM]" >&2; exit 2; }
# OUT and RAILCOSIM relative to where the script was called, before moving to the repository.
[[ "$out" == /* ]] || out="$PWD/$out"
bin="${2:-}"
[[ -z "$bin" || "$bin" == /* ]] || bin="$PWD/$bin"
cd "$(dirname "$0")/.."
if [[ -z "$bin" ]]; then
  for b in build/release/tools/railcosim build/ci/tools/railcosim; do [[ -x "$b" ]] && { bin="$b"; break; }; done
fi
[[ -n "$bin" && -x "$bin" ]] || { echo "paper-reproduction: no railcosim binary; build first (README) or pass RAILCOSIM" >&2; exit 2; }
command -v python3 >/dev/null || { echo "paper-reproduction: python3 not found (its standard sqlite3 module reads the results)" >&2; exit 2; }

"$bin" campaign scenarios/campaigns/paper-reproduction.yaml --out "$out" -j 2 >&2

python3 - "$out/campaign.sqlite" <<'PY'
import json, sqlite3, sys

# The zip index of the campaign file's cases (point = grid index * 7 + zip index).
CASES = ["no attack, DOB", "no attack, no DOB", "fixed threshold", "h = 10 ms",
         "attack on train 3", "continuous operation", "continuous operation + 3 attacks"]

def g(x):  # 3 significant digits
    return "–" if x is None else f"{x:.3g}"

db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
planned = int(db.execute("SELECT value FROM meta WHERE key = 'planned_runs'").fetchone()[0])
if planned != 2 * len(CASES):
    sys.exit(f"paper-reproduction: the campaign plans {planned} runs, this script knows {2 * len(CASES)} cases")
runs = db.execute('SELECT run_id, point, "controller.information", status, outcome, position_deviation_m, '
                  'attacks <> \'[]\' FROM runs ORDER BY run_id').fetchall()
print("| case | information | status (outcome) | final max \\|position error\\| (m) | peak \\|position error\\| (m) "
      "| packets sent (state samples): all (trains 1 / 2 / 3) | discarded share: mean (lowest train) | min inter-event (s) "
      "| false alarms | detection delays (s) | attempts under attack: all (trains 1 / 2 / 3) | min spacing (m) "
      "| deviation from the golden run (m) | peak demanded accel. (m/s²) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for run_id, point, info, status, outcome, deviation, attacked in sorted(runs, key=lambda r: (r[1] % len(CASES), r[1])):
    t = db.execute("SELECT train, final_abs_position_error_m, peak_abs_position_error_m, packets_sent, "
                   "suppressed_ratio, min_inter_event_s, false_alarms, detection_delays_s, "
                   "attempts_under_attack, min_spacing_m, peak_abs_acceleration_demand_mps2 "
                   "FROM trains WHERE run_id = ? ORDER BY train", (run_id,)).fetchall()
    st = status + (f" ({outcome})" if outcome and outcome != "non_effective" else "")
    if not t:
        print(f"| {point % len(CASES) + 1} {CASES[point % len(CASES)]} | {info} | {st} |" + " |" * 11)
        continue
    def col(i): return [r[i] for r in t if r[i] is not None]
    delays = []
    for r in t:
        d = json.loads(r[7]) if r[7] else []
        if d:
            delays.append(f"train {r[0]}: " + ", ".join(g(x) for x in d))
    case = f"{point % len(CASES) + 1} {CASES[point % len(CASES)]}"
    print("| " + " | ".join([
        case, info, st,
        g(max(col(1))), g(max(col(2))),
        f"{sum(col(3))} ({' / '.join(str(x) for x in col(3))})",
        f"{100 * sum(col(4)) / len(col(4)):.2f} % ({100 * min(col(4)):.2f} %)",
        g(min(col(5))), str(sum(col(6))),
        "; ".join(delays) if delays else "–", f"{sum(col(8))} ({' / '.join(str(x) for x in col(8))})",
        f"{min(col(9)):.1f}", g(deviation) if attacked else "–", f"{max(col(10)):.1f}"]) + " |")
PY
