#!/usr/bin/env bash
# Builds railcosim and runs the whole test suite, ending with CTest's summary.
# Usage: tools/test.sh [release|asan]   (default: release, with warnings as errors)
#   release  Release build in build/ci, -Wall -Wextra -Wpedantic -Werror
#   asan     Debug build in build/asan with AddressSanitizer + UndefinedBehaviorSanitizer
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-ci}"
[[ "$preset" == "release" ]] && preset=ci
case "$preset" in ci|asan) ;; *) echo "usage: tools/test.sh [release|asan]" >&2; exit 2;; esac

bash tools/install-deps.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --preset "$preset"
