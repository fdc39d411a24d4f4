#!/usr/bin/env bash
# The campaign commands as a user meets them: exit statuses and messages, dry run, report rebuild,
# merge of shards, and the same rows under `mpirun -np 2|3 ... --mpi` as at -j 1 (when mpirun is
# installed), MPI's module opened for --mpi only. Usage: cli_campaign.sh RAILCOSIM SOURCE_DIR
# [HAVE_MPI] (1 when CMake built librailcosim_mpi.so: then it must be next to RAILCOSIM).
set -uo pipefail
R="$1"
SRC="$2"
HAVE_MPI="${3:-0}"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail=0
expect() {  # expect DESCRIPTION EXPECTED_STATUS ACTUAL_STATUS
  if [[ "$2" != "$3" ]]; then echo "FAIL: $1: exit $3, expected $2"; fail=1; else echo "ok: $1"; fi
}
contains() {  # contains DESCRIPTION FILE TEXT
  if grep -qF -- "$3" "$2"; then echo "ok: $1"; else echo "FAIL: $1: '$3' not in:"; cat "$2"; fail=1; fi
}
# Every row of every table of a campaign database but the wall times, in a fixed order.
dump() {
  sqlite3 "$1/campaign.sqlite" <<'SQL'
.mode list
SELECT 'meta', key, value FROM meta WHERE key <> 'railcosim_version' ORDER BY key;
SELECT 'run', run_id, point, sample, seed, "attacks[0].end", status, error, outcome, severe_reason, golden_id,
       position_deviation_m, velocity_deviation_mps FROM runs ORDER BY run_id;
SELECT 'train', * FROM trains ORDER BY run_id, train;
SELECT 'attack', * FROM attacks ORDER BY run_id, idx;
SELECT 'packet', * FROM packets ORDER BY run_id, sender IS NULL, sender, kind, cause, link;
SELECT 'golden', golden_id, seed, status, error, min_spacing_m, peak_abs_position_error_m FROM goldens ORDER BY golden_id;
SQL
}
same_rows() {  # same_rows DESCRIPTION DIR_A DIR_B
  if ! command -v sqlite3 >/dev/null; then echo "skip: $1 (sqlite3 not installed)"; return; fi
  if diff <(dump "$2") <(dump "$3") >"$T/rows.diff"; then echo "ok: $1 ($(dump "$2" | wc -l) rows)"
  else echo "FAIL: $1"; head -20 "$T/rows.diff"; fail=1; fi
}
# runs.csv without its wall-time column (the one field that may differ).
strip_wall() { awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="wall_time_s") w=i} {s=""; for(i=1;i<=NF;i++) if(i!=w) s=s (s==""?"":",") $i; print s}' "$1"; }

cat >"$T/c.yaml" <<YAML
name: cli
base: $SRC/scenarios/paper/attack-train3.yaml
grid:
  simulation.duration: [35]
  simulation.sampling_period: [0.01]
  attacks[0].end: [31, 33, 34]
replicates: 2
YAML

"$R" campaign "$T/c.yaml" --out "$T/x" --dry-run >"$T/out" 2>&1; expect "dry run" 0 $?
contains "dry run counts the runs" "$T/out" "6 run(s)"
[[ -e "$T/x" ]] && { echo "FAIL: dry run wrote $T/x"; fail=1; }

printf 'base: %s\ngrid:\n  amets.rho_maxx: [0.2]\n' "$SRC/scenarios/paper/attack-train3.yaml" >"$T/bad.yaml"
"$R" campaign "$T/bad.yaml" --out "$T/bad" >"$T/out" 2>&1; expect "bad key path" 2 $?
contains "bad key path: file:line:col" "$T/out" "bad.yaml:3:"
[[ -e "$T/bad" ]] && { echo "FAIL: a refused campaign wrote $T/bad"; fail=1; }

# A swept simulation.seed was read and ignored (every run on the campaign's seed): refused at the key.
printf 'base: %s\ngrid:\n  simulation.seed: [1, 2, 3]\n' "$SRC/scenarios/paper/attack-train3.yaml" >"$T/seed.yaml"
"$R" campaign "$T/seed.yaml" --out "$T/seed" >"$T/out" 2>&1; expect "swept simulation.seed" 2 $?
contains "swept simulation.seed: at the key, pointing to seeds" "$T/out" \
  "seed.yaml:3:3: error: grid.simulation.seed cannot be swept: a campaign gives each run its seed itself"
contains "swept simulation.seed: names seeds and replicates" "$T/out" "expected the seeds as seeds: [1, 2, 3] (or replicates: 3"
[[ -e "$T/seed" ]] && { echo "FAIL: a refused campaign wrote $T/seed"; fail=1; }

"$R" campaign "$T/c.yaml" --out "$T/j1" -j 1 >"$T/out" 2>&1; expect "campaign -j 1" 0 $?
contains "result line" "$T/out" "6 of 6 runs recorded"
for f in campaign.sqlite runs.csv summary.json report.html; do
  [[ -s "$T/j1/$f" ]] || { echo "FAIL: $f missing"; fail=1; }
done
contains "plain progress lines off a terminal" "$T/out" "railcosim: 6/6 runs recorded"

"$R" campaign "$T/c.yaml" --out "$T/j1" -j 2 >"$T/out" 2>&1; expect "rerun resumes" 0 $?
contains "rerun runs nothing" "$T/out" "(0 now, 6 before)"
# A campaign, and then report, leave the folder's entries as they found them: the files report
# rewrites, nothing more (SQLite's read-only access to a WAL database left campaign.sqlite-shm and
# -wal behind).
same_entries() {  # same_entries DESCRIPTION BEFORE AFTER
  if cmp -s "$2" "$3"; then echo "ok: $1"; else echo "FAIL: $1: $(diff "$2" "$3" | tr '\n' ' ')"; fail=1; fi
}
printf '.lock\ncampaign.sqlite\nreport.html\nruns.csv\nsummary.json\n' >"$T/listing.expected"
ls -A "$T/j1" | LC_ALL=C sort >"$T/listing.before"
same_entries "a campaign leaves its folder without SQLite's side files" "$T/listing.expected" "$T/listing.before"
"$R" report "$T/j1" >"$T/out" 2>&1; expect "report of a campaign folder" 0 $?
ls -A "$T/j1" | LC_ALL=C sort >"$T/listing.after"
same_entries "report leaves the folder's entries as it found them" "$T/listing.before" "$T/listing.after"

mkdir -p "$T/mine" && echo precious >"$T/mine/notes.txt"
"$R" campaign "$T/c.yaml" --out "$T/mine" >"$T/out" 2>&1; expect "not a campaign folder" 3 $?
contains "says why" "$T/out" "is not a campaign folder"
contains "notes kept" "$T/mine/notes.txt" "precious"

# A campaign.sqlite that is not a campaign database, or a damaged one: campaign says the folder is
# not a campaign folder (exit 3), report that it is damaged (exit 2); both name the file.
mkdir -p "$T/junk" && head -c 30000 /dev/urandom >"$T/junk/campaign.sqlite"
"$R" campaign "$T/c.yaml" --out "$T/junk" >"$T/out" 2>&1; expect "a damaged campaign.sqlite: campaign" 3 $?
contains "names the file" "$T/out" "$T/junk/campaign.sqlite: error: not a campaign database, or a damaged one"
"$R" report "$T/junk" >"$T/out" 2>&1; expect "a damaged campaign.sqlite: report" 2 $?
contains "names the file" "$T/out" "$T/junk/campaign.sqlite: error:"

# An empty campaign.sqlite: a campaign killed as it started if nothing else is there (started
# again), someone's file in someone's folder otherwise (refused, exit 3, nothing touched).
mkdir -p "$T/empty0" && : >"$T/empty0/campaign.sqlite" && echo precious >"$T/empty0/notes.txt"
"$R" campaign "$T/c.yaml" --out "$T/empty0" >"$T/out" 2>&1; expect "an empty campaign.sqlite beside a user's file" 3 $?
contains "says why" "$T/out" "railcosim: $T/empty0 is not a campaign folder: $T/empty0/campaign.sqlite is empty (0 bytes) and $T/empty0 holds notes.txt too"
[[ "$(ls -A "$T/empty0" | tr '\n' ' ')" == "campaign.sqlite notes.txt " && ! -s "$T/empty0/campaign.sqlite" ]] || {
  echo "FAIL: the refused folder changed: $(ls -A "$T/empty0")"; fail=1; }
"$R" report "$T/empty0" >"$T/out" 2>&1; expect "report of an empty campaign.sqlite" 2 $?
contains "report says it is empty" "$T/out" "$T/empty0/campaign.sqlite: error: not a campaign database, or a damaged one (it is empty"
mkdir -p "$T/empty1" && : >"$T/empty1/campaign.sqlite" && : >"$T/empty1/.lock"
"$R" campaign "$T/c.yaml" --out "$T/empty1" >"$T/out" 2>&1; expect "an empty campaign.sqlite as a killed start leaves it" 0 $?
contains "starts the campaign" "$T/out" "6 of 6 runs recorded (6 now, 0 before)"

echo "# changed" >>"$T/c.yaml"
"$R" campaign "$T/c.yaml" --out "$T/j1" >"$T/out" 2>&1; expect "changed campaign refused" 2 $?
contains "says it changed" "$T/out" "changed"
sed -i '$d' "$T/c.yaml"

"$R" campaign "$T/c.yaml" --out "$T/s1" --shard 1/2 >/dev/null 2>&1; expect "shard 1/2" 0 $?
"$R" campaign "$T/c.yaml" --out "$T/s2" --shard 2/2 >/dev/null 2>&1; expect "shard 2/2" 0 $?
"$R" campaign "$T/c.yaml" --out "$T/s3" --shard 3/2 >"$T/out" 2>&1; expect "bad shard" 2 $?
# An empty --shard '' is a malformed one too (it ran the whole campaign, as if no --shard was given).
for shard in "1/ 2" "+1/2" "1/2/3" "0/2" "/8" ""; do
  "$R" campaign "$T/c.yaml" --out "$T/s3" --shard "$shard" >"$T/out" 2>&1; expect "malformed shard '$shard'" 2 $?
  contains "says what a shard is" "$T/out" "railcosim: --shard '$shard': expected i/n, two whole numbers in decimal digits only"
done
[[ -e "$T/s3" ]] && { echo "FAIL: a refused shard wrote $T/s3"; fail=1; }
ls -A "$T/s1" "$T/s2" >"$T/listing.before"
"$R" merge "$T/m" "$T/s1" "$T/s2" >"$T/out" 2>&1; expect "merge" 0 $?
contains "merge counts" "$T/out" "6 of 6 runs"
ls -A "$T/s1" "$T/s2" >"$T/listing.after"
same_entries "merge leaves its inputs' entries as it found them" "$T/listing.before" "$T/listing.after"
ls -A "$T/m" | LC_ALL=C sort >"$T/listing.after"
printf '.lock\ncampaign.sqlite\nreport.html\nruns.csv\nsummary.json\n' >"$T/listing.expected"
same_entries "merge writes OUT without SQLite's side files, its .lock as a campaign's" "$T/listing.expected" "$T/listing.after"
cmp -s "$T/j1/summary.json" "$T/m/summary.json" || { echo "FAIL: merged summary.json differs"; fail=1; }
diff <(strip_wall "$T/j1/runs.csv") <(strip_wall "$T/m/runs.csv") >/dev/null || { echo "FAIL: merged runs.csv differs"; fail=1; }

same_rows "merged shards: the same rows in every table as -j 1" "$T/j1" "$T/m"
"$R" campaign "$T/c.yaml" --out "$T/j2" -j 2 >/dev/null 2>&1; expect "campaign -j 2" 0 $?
same_rows "-j 2: the same rows in every table as -j 1" "$T/j1" "$T/j2"

# A swept number is an SQL number however it is written (34.0, 3.5e1, 36E0, 1e2), a quoted one a
# text: WHERE compares numbers (docs/campaigns.md, runs).
if command -v sqlite3 >/dev/null; then
  printf 'base: %s\ngrid:\n  simulation.sampling_period: [0.01]\n  attacks[0].end: [34.0, 3.5e1, 36E0, 37.5, 1e2, "34"]\n' \
    "$SRC/scenarios/paper/attack-train3.yaml" >"$T/ends.yaml"
  "$R" campaign "$T/ends.yaml" --out "$T/ends" -j 2 >"$T/out" 2>&1; expect "numbers written in any form (one quoted run fails)" 0 $?
  n=$(sqlite3 "$T/ends/campaign.sqlite" "SELECT count(*) FROM runs WHERE \"attacks[0].end\" > 36 AND typeof(\"attacks[0].end\") <> 'text'")
  [[ "$n" == 2 ]] && echo "ok: WHERE > 36 finds 37.5 and 1e2" || { echo "FAIL: WHERE > 36 finds $n numbers"; fail=1; }
  types=$(sqlite3 "$T/ends/campaign.sqlite" "SELECT group_concat(typeof(\"attacks[0].end\"), ',') FROM (SELECT * FROM runs ORDER BY run_id)")
  [[ "$types" == "real,real,real,real,real,text" ]] && echo "ok: numbers are REAL, the quoted \"34\" TEXT" || {
    echo "FAIL: stored types $types"; fail=1; }
fi

if command -v chromium >/dev/null; then
  bash "$SRC/tools/check-campaign-report.sh" "$T/j1/report.html" 5 >"$T/out" 2>&1; expect "the campaign's report in headless Chromium" 0 $?
  [[ $fail == 0 ]] || cat "$T/out"
fi

# merge never touches what is not its own, and brings kept run folders along.
mkdir -p "$T/m2.partial" && echo precious >"$T/m2.partial/thesis.tex"
"$R" merge "$T/m2" "$T/s1" "$T/s2" >/dev/null 2>&1; expect "merge next to a user's OUT.partial" 0 $?
contains "the user's OUT.partial is untouched" "$T/m2.partial/thesis.tex" "precious"
sed 's/^replicates: 2$/replicates: 2\nkeep: [timeseries]/' "$T/c.yaml" >"$T/k.yaml"
"$R" campaign "$T/k.yaml" --out "$T/k1" --shard 1/2 >/dev/null 2>&1; expect "kept shard 1/2" 0 $?
"$R" campaign "$T/k.yaml" --out "$T/k2" --shard 2/2 >/dev/null 2>&1; expect "kept shard 2/2" 0 $?
"$R" merge "$T/km" "$T/k1" "$T/k2" >/dev/null 2>&1; expect "merge of kept shards" 0 $?
n=$(ls "$T/km/runs" 2>/dev/null | wc -l)
[[ "$n" == 6 && -s "$T/km/runs/000002/timeseries.csv" ]] && echo "ok: merged folder holds the 6 kept runs" || {
  echo "FAIL: merged folder holds $n kept runs"; fail=1; }

# A run in two inputs must have the same kept folder in both, as it must have the same rows: one
# whose timeseries.csv differs is refused (exit 2), in either order, with nothing written (both
# merges exited 0 and gave different OUTs). Its summary.json's wall_time_s may differ (as the
# row's wall_time_s): that is the same run.
cp -r "$T/k1" "$T/k1mod" && echo "1,2,3" >>"$T/k1mod/runs/000001/timeseries.csv"
"$R" merge "$T/kd1" "$T/k1" "$T/k1mod" >"$T/out" 2>&1; expect "merge of shards whose kept folders of a run differ" 2 $?
contains "names the run, both folders and the file" "$T/out" \
  "railcosim: run 1 is kept in $T/k1/runs/000001 and in $T/k1mod/runs/000001 with different files (timeseries.csv differs)"
"$R" merge "$T/kd2" "$T/k1mod" "$T/k1" >"$T/out" 2>&1; expect "the same, the other way round" 2 $?
ls -a "$T" | grep -q '^\.\?kd[12]' && { echo "FAIL: a refused merge left $(ls -a "$T" | grep kd)"; fail=1; }
rm -rf "$T/k1mod" && cp -r "$T/k1" "$T/k1wall"
sed -i 's/^  "wall_time_s": [^,]*,$/  "wall_time_s": 12.5,/' "$T/k1wall/runs/000001/summary.json"
cmp -s "$T/k1/runs/000001/summary.json" "$T/k1wall/runs/000001/summary.json" && { echo "FAIL: wall time not changed"; fail=1; }
"$R" merge "$T/kw" "$T/k1" "$T/k1wall" >"$T/out" 2>&1; expect "merge of a run kept twice, its wall times apart" 0 $?

# A merge killed (kill -9) leaves its hidden .OUT.merge-XXXXXX next to OUT: the next merge into
# OUT removes it (it stayed forever) — only a folder of that exact name, with a .lock no process
# holds, and nothing in it but what merge writes. Others are named and left as they are.
for attempt in $(seq 1 50); do
  rm -rf "$T/kk"
  "$R" merge "$T/kk" "$T/k1" "$T/k2" >/dev/null 2>&1 & pid=$!
  while kill -0 $pid 2>/dev/null && ! compgen -G "$T/.kk.merge-*/runs" >/dev/null; do :; done
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  compgen -G "$T/.kk.merge-*" >/dev/null && break
done
killed=$(compgen -G "$T/.kk.merge-*")
[[ -n "$killed" && ! -e "$T/kk" ]] && echo "ok: a merge killed -9 left $killed" || { echo "FAIL: no merge killed in time"; fail=1; }
# Killed at the rename itself (strace makes renameat2 deliver SIGKILL; a loop like the one above
# hit that instant under load only): the folder is complete, with its .lock, and so removed too.
# It used to remove its .lock just before the rename, leaving a folder no later merge may remove.
if command -v strace >/dev/null && strace -qq -o /dev/null true 2>/dev/null; then
  rm -rf "$T/kr"
  (strace -f -qq -o /dev/null -e trace=renameat2 -e inject=renameat2:signal=KILL "$R" merge "$T/kr" "$T/k1" "$T/k2" >/dev/null 2>&1; exit $?) 2>/dev/null
  expect "a merge killed at its rename" 137 $?
  at_rename=$(compgen -G "$T/.kr.merge-*")
  [[ -n "$at_rename" && -e "$at_rename/report.html" && -e "$at_rename/.lock" && ! -e "$T/kr" ]] \
    && echo "ok: it left its complete folder with its .lock" || { echo "FAIL: no complete folder with a .lock left: $at_rename"; ls -A "$at_rename"; fail=1; }
  "$R" merge "$T/kr" "$T/k1" "$T/k2" >"$T/out" 2>&1; expect "merge after one killed at its rename" 0 $?
  contains "says it removed that folder" "$T/out" "removed: $at_rename (left by an interrupted merge into $T/kr)"
  [[ -e "$at_rename" ]] && { echo "FAIL: $at_rename still there"; fail=1; }
else
  echo "skip: a merge killed at its rename (strace not installed, or ptrace not allowed)"
fi
mkdir -p "$T/.kk.merge-EMPTY0" "$T/.kk.merge-NOTES0/runs/000001" "$T/.kk.merge-abc" "$T/.kk.merge-ABCDEF.old" \
  "$T/.kkx.merge-ABCDEF" "$T/elsewhere"
touch "$T/.kk.merge-NOTES0/.lock" "$T/.kk.merge-NOTES0/campaign.sqlite" && echo mine >"$T/.kk.merge-NOTES0/runs/000001/notes.txt"
echo mine >"$T/elsewhere/notes.txt" && ln -s "$T/elsewhere" "$T/.kk.merge-LINK00"
for d in abc ABCDEF.old; do touch "$T/.kk.merge-$d/.lock"; done && touch "$T/.kkx.merge-ABCDEF/.lock"
busy=""
if command -v flock >/dev/null; then
  mkdir -p "$T/.kk.merge-BUSY00" && touch "$T/.kk.merge-BUSY00/campaign.sqlite.tmp"
  bash -c 'exec 9>>"$1"; flock 9; exec sleep 30' _ "$T/.kk.merge-BUSY00/.lock" & holder=$!
  until ! flock -n "$T/.kk.merge-BUSY00/.lock" true; do sleep 0.05; done
  busy=1
fi
rm -rf "$T/kk"
"$R" merge "$T/kk" "$T/k1" "$T/k2" >"$T/out" 2>"$T/err"; expect "merge after a killed one" 0 $?
contains "says it removed the killed merge's folder" "$T/out" "removed: $killed (left by an interrupted merge into $T/kk)"
contains "and the empty one" "$T/out" "removed: $T/.kk.merge-EMPTY0 (left by an interrupted merge into $T/kk)"
[[ -e "$killed" || -e "$T/.kk.merge-EMPTY0" ]] && { echo "FAIL: $killed or .kk.merge-EMPTY0 still there"; fail=1; }
contains "names one holding a file merge does not write" "$T/err" \
  "railcosim: warning: $T/.kk.merge-NOTES0 is named like the folder of a merge into $T/kk but is left as it is: it holds runs/000001/notes.txt, which merge does not write"
contains "names a link" "$T/err" "$T/.kk.merge-LINK00 is named like the folder of a merge into $T/kk but is left as it is: it is not a folder"
contains "the file kept" "$T/.kk.merge-NOTES0/runs/000001/notes.txt" "mine"
contains "the link's folder kept" "$T/elsewhere/notes.txt" "mine"
[[ -L "$T/.kk.merge-LINK00" ]] || { echo "FAIL: the link .kk.merge-LINK00 removed"; fail=1; }
for d in .kk.merge-abc .kk.merge-ABCDEF.old .kkx.merge-ABCDEF; do  # not named like a merge's folder
  [[ -e "$T/$d/.lock" ]] || { echo "FAIL: $d touched"; fail=1; }
  grep -qF "$T/$d " "$T/out" "$T/err" && { echo "FAIL: $d named"; fail=1; }
done
if [[ -n "$busy" ]]; then
  contains "names one a merge still holds" "$T/err" \
    "$T/.kk.merge-BUSY00 is named like the folder of a merge into $T/kk but is left as it is: a merge still running holds its .lock"
  [[ -e "$T/.kk.merge-BUSY00/campaign.sqlite.tmp" ]] || { echo "FAIL: the busy folder was touched"; fail=1; }
  kill $holder; wait $holder 2>/dev/null
fi
same_rows "the merge after a killed one: the same rows as its shards' first merge" "$T/km" "$T/kk"

# A kept run folder belongs to its campaign (the database refers to it by place): `railcosim run`
# never replaces it, --force or not, nor writes a new one into the campaign's runs/.
cp "$T/k1/runs/000001/timeseries.csv" "$T/kept.before"
"$R" run "$SRC/scenarios/paper/attack-train3.yaml" --set simulation.duration=35 --out "$T/k1/runs/000001" --force >"$T/out" 2>&1
expect "run --force on a campaign's kept run folder" 3 $?
contains "says whose it is" "$T/out" "railcosim: $T/k1/runs/000001 is the folder of run 1 of the campaign in $T/k1"
cmp -s "$T/k1/runs/000001/timeseries.csv" "$T/kept.before" || { echo "FAIL: run replaced a kept run folder"; fail=1; }
"$R" run "$SRC/scenarios/paper/attack-train3.yaml" --set simulation.duration=35 --out "$T/k1/runs/000099" >"$T/out" 2>&1
expect "run into a campaign's runs/" 3 $?
[[ -e "$T/k1/runs/000099" ]] && { echo "FAIL: run wrote into a campaign's runs/"; fail=1; }

# Every run failing is an exit 1 (some failing is a result, exit 0).
sed 's/  attacks\[0\].end: \[31, 33, 34\]/  attacks[0].end: [25, 26]/' "$T/c.yaml" >"$T/allbad.yaml"
"$R" campaign "$T/allbad.yaml" --out "$T/allbad" >"$T/out" 2>&1; expect "every run failed" 1 $?
contains "says so" "$T/out" "every run failed"

# report rewrites the files the campaign writing DIR rewrites: refused while another process holds DIR/.lock.
if command -v flock >/dev/null; then
  bash -c 'exec 9>>"$1"; flock 9; exec sleep 30' _ "$T/j1/.lock" & holder=$!  # the lock dies with the sleep
  until ! flock -n "$T/j1/.lock" true; do sleep 0.05; done
  cp "$T/j1/summary.json" "$T/summary.before"
  "$R" report "$T/j1" >"$T/out" 2>&1; expect "report of a campaign folder in use" 3 $?
  contains "says it is in use" "$T/out" "another railcosim process is writing $T/j1"
  cmp -s "$T/j1/summary.json" "$T/summary.before" || { echo "FAIL: report rewrote a folder in use"; fail=1; }
  kill $holder; wait $holder 2>/dev/null
  # merge reads its shards: not one whose campaign still runs (its runs would be missing from OUT),
  # and not into an OUT that a campaign is writing.
  bash -c 'exec 9>>"$1"; flock 9; exec sleep 30' _ "$T/s2/.lock" & holder=$!
  until ! flock -n "$T/s2/.lock" true; do sleep 0.05; done
  "$R" merge "$T/m3" "$T/s1" "$T/s2" >"$T/out" 2>&1; expect "merge of a shard still running" 3 $?
  contains "names the shard" "$T/out" "railcosim: another railcosim process is writing $T/s2 ($T/s2/.lock is locked); merge it when it has finished"
  ls -a "$T" | grep -q 'm3' && { echo "FAIL: a refused merge left $(ls -a "$T" | grep m3)"; fail=1; }
  "$R" merge "$T/s2" "$T/s1" >"$T/out" 2>&1; expect "merge into a campaign folder in use" 3 $?
  contains "says OUT is in use" "$T/out" "railcosim: another railcosim process is using $T/s2 ($T/s2/.lock is locked); merge writes a new folder"
  kill $holder; wait $holder 2>/dev/null
  # Readers share: a merge holds its shards' .lock shared (here: another merge), so a second merge
  # of the same shards goes on, while a campaign cannot start on one meanwhile.
  bash -c 'exec 9<"$1"; flock -s 9; exec sleep 30' _ "$T/s2/.lock" & holder=$!
  until ! flock -n "$T/s2/.lock" true; do sleep 0.05; done
  "$R" merge "$T/m3" "$T/s1" "$T/s2" >"$T/out" 2>&1; expect "merge of a shard another merge reads" 0 $?
  "$R" campaign "$T/c.yaml" --out "$T/s2" --shard 2/2 >"$T/out" 2>&1; expect "campaign on a shard a reader holds" 3 $?
  # An OUT that a merge reads is in use as well (a shared probe took it for a folder that merely exists).
  "$R" merge "$T/s2" "$T/s1" >"$T/out" 2>&1; expect "merge into a campaign folder a reader holds" 3 $?
  contains "says OUT is in use" "$T/out" "railcosim: another railcosim process is using $T/s2 ($T/s2/.lock is locked); merge writes a new folder"
  kill $holder; wait $holder 2>/dev/null
fi

# runs.csv is written like every kept file: a write that fails is the write error's message and
# exit 1 (here its temporary name is taken by a folder), at the end of a campaign as in report;
# the runs.csv before stays.
cp "$T/j1/runs.csv" "$T/runs.before" && mkdir "$T/j1/runs.csv.tmp"
"$R" report "$T/j1" >"$T/out" 2>&1; expect "report: runs.csv cannot be written" 1 $?
contains "names runs.csv and why" "$T/out" "railcosim: cannot create $T/j1/runs.csv.tmp: Is a directory"
"$R" campaign "$T/c.yaml" --out "$T/j1" >"$T/out" 2>&1; expect "campaign: runs.csv cannot be written" 1 $?
contains "names runs.csv and why" "$T/out" "railcosim: cannot create $T/j1/runs.csv.tmp: Is a directory"
cmp -s "$T/j1/runs.csv" "$T/runs.before" || { echo "FAIL: runs.csv changed"; fail=1; }
rmdir "$T/j1/runs.csv.tmp"

rm "$T/j1/report.html"
"$R" report "$T/j1" >"$T/out" 2>&1; expect "report rebuilds a campaign folder" 0 $?
[[ -s "$T/j1/report.html" ]] || { echo "FAIL: report.html not rebuilt"; fail=1; }

if command -v mpirun >/dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"  # OpenMPI's own allocations at exit
  timeout 300 mpirun -np 2 "$R" campaign "$T/c.yaml" --out "$T/mpi" --mpi >"$T/out" 2>&1; expect "mpirun -np 2 --mpi" 0 $?
  cmp -s "$T/j1/summary.json" "$T/mpi/summary.json" || { echo "FAIL: MPI summary.json differs"; cat "$T/out"; fail=1; }
  diff <(strip_wall "$T/j1/runs.csv") <(strip_wall "$T/mpi/runs.csv") || { echo "FAIL: MPI runs.csv differs"; fail=1; }
  same_rows "mpirun -np 2 --mpi: the same rows in every table as -j 1" "$T/j1" "$T/mpi"
  timeout 120 mpirun -np 2 "$R" campaign "$T/bad.yaml" --out "$T/mpibad" --mpi >"$T/out" 2>&1; expect "mpirun: a bad campaign file exits 2 on every rank" 2 $?
  timeout 120 mpirun -np 2 "$R" campaign "$T/c.yaml" --out "$T/mine" --mpi >"$T/out" 2>&1; expect "mpirun: a folder refused exits 3" 3 $?
  contains "mpirun: notes kept" "$T/mine/notes.txt" "precious"
  timeout 300 mpirun -np 3 "$R" campaign "$T/c.yaml" --out "$T/mpi3" --mpi >"$T/out" 2>&1; expect "mpirun -np 3 --mpi" 0 $?
  same_rows "mpirun -np 3 --mpi: the same rows in every table as -j 1" "$T/j1" "$T/mpi3"
else
  echo "skip: mpirun not installed"
fi
# MPI is in librailcosim_mpi.so next to railcosim, opened for --mpi only: no process loads libmpi
# at start-up, and a railcosim without the module next to it says which file it could not load.
module="$(dirname "$R")/librailcosim_mpi.so"
if [[ -e "$module" ]]; then
  ldd "$R" >"$T/ldd" 2>&1
  if grep -q 'libmpi' "$T/ldd"; then echo "FAIL: railcosim loads MPI at start-up:"; grep libmpi "$T/ldd"; fail=1
  else echo "ok: railcosim does not load MPI at start-up"; fi
  mkdir -p "$T/alone" && cp "$R" "$T/alone/railcosim"
  "$T/alone/railcosim" campaign "$T/c.yaml" --out "$T/alone/out" --mpi >"$T/out" 2>&1; expect "--mpi without the module" 2 $?
  contains "--mpi without the module names it" "$T/out" "railcosim: --mpi: cannot load $T/alone/librailcosim_mpi.so: "
  [[ -e "$T/alone/out" ]] && { echo "FAIL: --mpi without the module wrote $T/alone/out"; fail=1; }
elif [[ "$HAVE_MPI" == 1 ]]; then
  echo "FAIL: built with MPI but $module is absent"; fail=1
else
  echo "skip: built without MPI ($module absent)"
fi
exit $fail
