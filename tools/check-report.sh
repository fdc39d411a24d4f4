#!/usr/bin/env bash
# Renders a railcosim report.html in headless Chromium and checks that it loads without errors,
# shows its plots and fits the page: the rendered DOM must hold SVG plots with their series, bar
# charts and tables; every plot and bar chart (<svg class="plot">, <svg class="bars">) must have an x and a y axis label
# (<text class="xlabel">, <text class="ylabel">) with a unit in square brackets ("time t [s]",
# "[m/s]", "[-]"), and shade the attack intervals when the run had any; nothing may be wider than
# a 1000 px window; Chromium must log no JavaScript or resource-loading error. A full-page
# screenshot is written next to the report (report.png) and must be a PNG.
# The measurements come from tools/lib/measure-page.sh (a copy of the page with a measuring script).
# Usage: tools/check-report.sh REPORT_HTML        Exit: 0 ok, 1 check failed, 2 usage/no chromium
set -euo pipefail
report="${1:-}"
if [[ -z "$report" || ! -f "$report" ]]; then echo "usage: $0 REPORT_HTML" >&2; exit 2; fi
browser="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$browser" ]]; then echo "check-report: chromium not found" >&2; exit 2; fi
report="$(cd "$(dirname "$report")" && pwd)/$(basename "$report")"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
width=1000
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --user-data-dir="$profile" --enable-logging=stderr --v=0)
dom="$profile/dom.html"
log="$profile/chromium.log"
timeout 120 "$browser" "${flags[@]}" --window-size="$width,1000" --dump-dom "file://$report" >"$dom" 2>"$log" || {
  echo "check-report: chromium failed to load $report" >&2; tail -20 "$log" >&2; exit 1; }

# Per plot, in the rendered DOM: its axis labels and their units, its shaded intervals. A plot
# is named by its id (else its position, plot 1, 2, ...).
probe="$profile/plots.js"
cat >"$probe" <<'EOF'
var unlabelled = [], unshaded = [], plots = document.querySelectorAll("svg.plot");
document.querySelectorAll("svg.plot, svg.bars").forEach(function (svg, i) {
  var id = svg.id || "chart " + (i + 1), why = [];
  ["xlabel", "ylabel"].forEach(function (axis) {
    var label = svg.querySelector("text." + axis);
    if (!label) why.push("no " + axis);
    else if (!/\[[^\[\]]+\]/.test(label.textContent)) why.push(axis + " \"" + label.textContent.trim() + "\" has no [unit]");
  });
  if (why.length) unlabelled.push(id + " (" + why.join(", ") + ")");
});
plots.forEach(function (svg, i) {
  if (!svg.querySelector(".attack, .failure")) unshaded.push(svg.id || "plot " + (i + 1));
});
put("plots", plots.length);
put("unlabelled", unlabelled.join("; "));
put("unshaded", unshaded.join(" "));
EOF
png="${report%.html}.png"
measured="$profile/measured.txt"
bash "$(dirname "$0")/lib/measure-page.sh" --probe "$probe" --screenshot "$png" "$report" "$width" >"$measured" || {
  echo "check-report: could not measure $report" >&2; exit 1; }
attr() { sed -n "s/^$1=//p" "$measured" | head -1; }

fail=0
check() {  # check DESCRIPTION COUNT MIN
  if (( $2 < $3 )); then echo "check-report: FAIL: $1 ($2 < $3)" >&2; fail=1; else echo "check-report: ok: $1 ($2)"; fi
}
ok() { echo "check-report: ok: $1"; }
bad() { echo "check-report: FAIL: $1" >&2; fail=1; }
count() { grep -o "$1" "$dom" | wc -l; }
plots="$(count '<svg class="plot"')"
check "rendered page has a title" "$(count '<title>railcosim report')" 1
check "time plots rendered as SVG" "$plots" 1
check "plotted series (at least one per plot)" "$(count 'class="series"')" "$plots"
check "bar charts rendered" "$(count '<svg class="bars"')" 1
check "tables" "$(count '<table[ >]')" 1
if [[ -z "$(attr unlabelled)" ]]; then ok "every plot has x and y axis labels with a [unit] ($(attr plots) plots)"
else bad "plots without x and y axis labels with a [unit]: $(attr unlabelled)"; fi
if grep -q '"class": "interruption"\|"class": "maintenance"' "$(dirname "$report")/summary.json" 2>/dev/null; then
  if [[ -z "$(attr unshaded)" ]]; then ok "shaded attack intervals in every plot"
  else bad "plots without shaded attack intervals: $(attr unshaded)"; fi
fi
if [[ "$(attr fits)" == yes ]]; then ok "fits a ${width} px window (scroll width $(attr scroll_width))"
else bad "wider than the ${width} px window: scroll width $(attr scroll_width), window $(attr window_width), sticking out: $(attr wide)"; fi
if [[ -s "$png" && "$(head -c 4 "$png" | tail -c 3)" == PNG ]]; then
  ok "screenshot $png ($(wc -c <"$png") bytes; the page is $(attr height) px high)"
else bad "no screenshot written to $png"; fi
if grep -Eiq 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log"; then
  echo "check-report: FAIL: chromium logged errors:" >&2
  grep -Ei 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log" >&2
  fail=1
fi
exit "$fail"
