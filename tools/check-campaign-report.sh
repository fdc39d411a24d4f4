#!/usr/bin/env bash
# Renders a railcosim campaign report.html in headless Chromium and checks that it loads without
# errors, shows its plots and fits the page: the rendered DOM must have the title and at least
# MIN_PLOTS <svg class="plot"> charts, the page must need no script and load no resource,
# Chromium must log no JavaScript or resource-loading error, and nothing may be wider than the
# window (1000 px).
# The width is measured by tools/lib/measure-page.sh (a copy of the page with a measuring script),
# which also writes a full-page screenshot next to the report (report.png).
# Usage: tools/check-campaign-report.sh REPORT_HTML [MIN_PLOTS]   (MIN_PLOTS default 2: the
# per-point class and drop charts every report has)   Exit: 0 ok, 1 check failed, 2 usage/no chromium
set -euo pipefail
report="${1:-}"
min_plots="${2:-2}"
if [[ -z "$report" || ! -f "$report" || ! "$min_plots" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 REPORT_HTML [MIN_PLOTS]" >&2; exit 2
fi
browser="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$browser" ]]; then echo "check-campaign-report: chromium not found" >&2; exit 2; fi
report="$(cd "$(dirname "$report")" && pwd)/$(basename "$report")"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
width=1000
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --user-data-dir="$profile" --enable-logging=stderr --v=0)
dom="$profile/dom.html"
log="$profile/chromium.log"
timeout 120 "$browser" "${flags[@]}" --window-size="$width,1000" --dump-dom "file://$report" >"$dom" 2>"$log" || {
  echo "check-campaign-report: chromium failed to load $report" >&2; tail -20 "$log" >&2; exit 1; }

# The width, the elements that stick out and the files referred to, measured by a copy with a
# script (tools/lib/measure-page.sh); it also writes the screenshot.
measured="$profile/measured.txt"
bash "$(dirname "$0")/lib/measure-page.sh" --screenshot "${report%.html}.png" "$report" "$width" >"$measured" || {
  echo "check-campaign-report: could not measure $report" >&2; exit 1; }
attr() { sed -n "s/^$1=//p" "$measured" | head -1; }

fail=0
check() {  # check DESCRIPTION COUNT MIN
  if (( $2 < $3 )); then echo "check-campaign-report: FAIL: $1 ($2 < $3)" >&2; fail=1; else echo "check-campaign-report: ok: $1 ($2)"; fi
}
count() { grep -o "$1" "$dom" | wc -l; }
check "rendered page has a title" "$(count '<title>railcosim campaign report: ')" 1
check "plots rendered as SVG" "$(count '<svg class="plot"')" "$min_plots"
check "tables" "$(count '<table[ >]')" 1
if grep -qi '<script' "$dom"; then
  echo "check-campaign-report: FAIL: the page has a script (it must need none)" >&2; fail=1
else
  echo "check-campaign-report: ok: no script"
fi
if [[ "$(attr fits)" == yes ]]; then
  echo "check-campaign-report: ok: fits a ${width} px window (scroll width $(attr scroll_width))"
else
  echo "check-campaign-report: FAIL: wider than the ${width} px window: scroll width $(attr scroll_width)," \
       "window $(attr window_width), sticking out: $(attr wide)" >&2
  fail=1
fi
# Self-contained: no element refers to another file (images, styles, frames) and no CSS url().
if [[ -z "$(attr resources)" ]] && ! grep -q 'url(' "$dom"; then
  echo "check-campaign-report: ok: no external resource"
else
  echo "check-campaign-report: FAIL: the page refers to other files: $(attr resources) $(grep -o 'url([^)]*)' "$dom" | head -3)" >&2
  fail=1
fi
if grep -Eiq 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log"; then
  echo "check-campaign-report: FAIL: chromium logged errors:" >&2
  grep -Ei 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log" >&2
  fail=1
fi
echo "check-campaign-report: screenshot ${report%.html}.png"
exit "$fail"
