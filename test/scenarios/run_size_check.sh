#!/bin/bash
# The run-size estimate against real runs: `railcosim validate ARGS` prints, per output file,
# "NAME ROWS rows ~EXPECTED (<= BOUND)"; `railcosim run ARGS` writes the files. Each file's real
# size must be within a factor FACTOR of EXPECTED (both ways) and never above BOUND.
# Usage: run_size_check.sh FACTOR OUT_DIR railcosim SCENARIO ARGS...
set -u
factor=$1 out=$2 railcosim=$3
shift 3
rm -rf "$out"
estimate=$("$railcosim" validate "$@") || { echo "validate failed: $estimate"; exit 1; }
"$railcosim" run "$@" --no-report --out "$out" >/dev/null || { echo "run failed"; exit 1; }
to_bytes() {  # "457 kB" -> bytes
  awk -v n="$1" -v u="$2" 'BEGIN { m["B"]=1; m["kB"]=1e3; m["MB"]=1e6; m["GB"]=1e9; m["TB"]=1e12; printf "%.0f", n*m[u] }'
}
fail=0 checked=0
for f in timeseries.csv packets.csv events.csv packets.pcap results.mat; do
  line=$(grep -o "$f [0-9.e+]* rows ~[0-9.e+]* [kMGT]*B (<= [0-9.e+]* [kMGT]*B)" <<<"$estimate") || continue
  read -r _ _ _ exp_n exp_u bound_n bound_u <<<"${line//[~()<=]/ }"
  expected=$(to_bytes "$exp_n" "$exp_u") bound=$(to_bytes "$bound_n" "${bound_u}")
  real=$(stat -c %s "$out/$f")
  checked=$((checked + 1))
  echo "$f: real $real, expected $expected, bound $bound"
  if ! awk -v r="$real" -v e="$expected" -v b="$bound" -v k="$factor" 'BEGIN { exit !(r <= k*e && e <= k*r && r <= b) }'; then
    echo "  $f outside the documented factor $factor or above its bound"; fail=1
  fi
done
want=3
grep -q 'outputs.pcap=true' <<<"$*" && want=$((want + 1))
grep -q 'outputs.mat=true' <<<"$*" && want=$((want + 1))
[ "$checked" -eq "$want" ] || { echo "$checked files estimated, expected $want: $estimate"; fail=1; }
rm -rf "$out"
exit $fail
