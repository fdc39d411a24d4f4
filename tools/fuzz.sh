#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset `fuzz`: clang, ASan + UBSan) and runs each for
# SECONDS (default 60) from its seed corpus in test/fuzz/corpus/<target>/. The corpus is copied
# to a temporary working corpus, so the repository is never modified; new inputs are discarded
# unless FUZZ_KEEP=DIR is set (the working corpora and logs are then left in DIR).
# Usage: tools/fuzz.sh [SECONDS] [TARGET...]   (default: every target)
# Exits 1 if any target crashed, leaked, timed out (> 10 s on one input) or ran out of memory
# (> 2 GiB), printing the saved input; reproduce with build/fuzz/test/fuzz/<target> <input>.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds="${1:-60}"
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(fuzz_scenario_loader fuzz_message_codec fuzz_run_folder)
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: tools/fuzz.sh [SECONDS] [TARGET...]" >&2; exit 2; }

bash tools/install-deps.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

# Largest input per target: a scenario or a CSV/JSON file of up to 64 KiB; a message is at most
# 75 bytes, a little more lets the fuzzer try trailing bytes.
max_len() { case "$1" in fuzz_message_codec) echo 128;; *) echo 65536;; esac; }

work="${FUZZ_KEEP:-$(mktemp -d /tmp/railcosim-fuzz.XXXXXX)}"
mkdir -p "$work"
[[ -n "${FUZZ_KEEP:-}" ]] || trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=1"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:+$UBSAN_OPTIONS:}print_stacktrace=1:halt_on_error=1"

failed=0
for t in "${targets[@]}"; do
  bin="$root/build/fuzz/test/fuzz/$t"
  [[ -x "$bin" ]] || { echo "fuzz: no target $t" >&2; exit 2; }
  mkdir -p "$work/$t/corpus" "$work/$t/artifacts" "$work/$t/cwd"
  cp -r "$root/test/fuzz/corpus/$t/." "$work/$t/corpus/"
  args=(-max_total_time="$seconds" -max_len="$(max_len "$t")" -rss_limit_mb=2048 -timeout=10
        -print_final_stats=1 -artifact_prefix="$work/$t/artifacts/")
  [[ -f "$root/test/fuzz/$t.dict" ]] && args+=(-dict="$root/test/fuzz/$t.dict")
  echo "== $t: ${seconds} s, seed corpus $(ls "$root/test/fuzz/corpus/$t" | wc -l) files"
  rc=0
  # An empty working directory: nothing the target might resolve relative to it exists.
  (cd "$work/$t/cwd" && "$bin" "${args[@]}" "$work/$t/corpus") >"$work/$t/log" 2>&1 || rc=$?
  grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' "$work/$t/log" | sed "s/^/  /" || true
  found=$(find "$work/$t/artifacts" -type f | sort)
  if [[ $rc -ne 0 || -n "$found" ]]; then
    failed=1
    echo "fuzz: $t FAILED (exit $rc); last lines of its log:" >&2
    tail -n 60 "$work/$t/log" >&2
    if [[ -n "$found" ]]; then
      keep="$root/build/fuzz/artifacts/$t"
      mkdir -p "$keep"
      cp $found "$keep/"
      for f in $found; do echo "fuzz: crashing input: $keep/$(basename "$f")" >&2; done
    fi
  fi
done
[[ $failed -eq 0 ]] && echo "fuzz: ${#targets[@]} targets, ${seconds} s each, no crash"
exit $failed
