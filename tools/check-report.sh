#!/usr/bin/env bash
# Renders a railcosim report.html in headless Chromium and checks that it loads without errors and
# shows its plots: the rendered DOM must hold the SVG plots (with shaded attack intervals when the
# run had attacks), the drop bar charts and tables, and Chromium must log no JavaScript or
# resource-loading error. A screenshot is written next to the report (report.png).
# Usage: tools/check-report.sh REPORT_HTML        Exit: 0 ok, 1 check failed, 2 usage/no chromium
set -euo pipefail
report="${1:-}"
if [[ -z "$report" || ! -f "$report" ]]; then echo "usage: $0 REPORT_HTML" >&2; exit 2; fi
browser="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$browser" ]]; then echo "check-report: chromium not found" >&2; exit 2; fi
report="$(cd "$(dirname "$report")" && pwd)/$(basename "$report")"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --user-data-dir="$profile" --enable-logging=stderr --v=0)
dom="$profile/dom.html"
log="$profile/chromium.log"
timeout 120 "$browser" "${flags[@]}" --dump-dom "file://$report" >"$dom" 2>"$log" || {
  echo "check-report: chromium failed to load $report" >&2; tail -20 "$log" >&2; exit 1; }
timeout 120 "$browser" "${flags[@]}" --window-size=1000,3000 --screenshot="${report%.html}.png" "file://$report" \
  >/dev/null 2>>"$log" || true

fail=0
check() {  # check DESCRIPTION COUNT MIN
  if (( $2 < $3 )); then echo "check-report: FAIL: $1 ($2 < $3)" >&2; fail=1; else echo "check-report: ok: $1 ($2)"; fi
}
count() { grep -o "$1" "$dom" | wc -l; }
check "rendered page has a title" "$(count '<title>railcosim report')" 1
check "time plots rendered as SVG" "$(count '<svg class="plot"')" 8
check "drop bar charts rendered" "$(count '<svg class="bars"')" 4
check "plotted series" "$(count 'class="series"')" 8
check "tables" "$(count '<table[ >]')" 4
if grep -q '"class": "interruption"\|"class": "maintenance"' "$(dirname "$report")/summary.json" 2>/dev/null; then
  check "shaded attack intervals" "$(count 'class="attack"')" 8
fi
if grep -Eiq 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log"; then
  echo "check-report: FAIL: chromium logged errors:" >&2
  grep -Ei 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log" >&2
  fail=1
fi
exit "$fail"
