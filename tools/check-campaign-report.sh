#!/usr/bin/env bash
# Renders a railcosim campaign report.html in headless Chromium and checks that it loads without
# errors, shows its plots and fits the page: the rendered DOM must have the title and at least
# MIN_PLOTS <svg class="plot"> charts, the page must need no script and load no resource,
# Chromium must log no JavaScript or resource-loading error, and nothing may be wider than the
# window (1000 px).
# --dump-dom cannot measure, so the width is measured on a copy of the page with a small script
# appended that writes the measurement into the DOM (data-fits on <body>). A full-page screenshot
# is written next to the report (report.png).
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

# The measuring copy: the page's width against the window's, and the elements that stick out
# (outside any scrolling box, which may be wider than the page by design).
measure="$profile/measure.html"
probe='<script>(function(){var w=window.innerWidth,d=document.documentElement,b=document.body,bad=[];
function clipped(e){for(var p=e.parentElement;p&&p!==b;p=p.parentElement){var o=getComputedStyle(p).overflowX;
if(o==="auto"||o==="scroll"||o==="hidden")return true;}return false;}
document.querySelectorAll("body *").forEach(function(e){var r=e.getBoundingClientRect();
if(r.right>w+0.5&&!clipped(e)&&bad.length<10)bad.push(e.tagName.toLowerCase()+(e.id?"#"+e.id:""));});
b.setAttribute("data-fits",d.scrollWidth<=w&&bad.length===0?"yes":"no");b.setAttribute("data-scroll-width",d.scrollWidth);
b.setAttribute("data-window-width",w);b.setAttribute("data-height",d.scrollHeight);b.setAttribute("data-wide",bad.join(" "));
var refs=performance.getEntriesByType("resource").map(function(r){return r.name;});
document.querySelectorAll("[src],[srcset],link[href],object,embed,iframe,image,use").forEach(function(e){
var h=e.getAttribute("href")||e.getAttribute("xlink:href")||"";if(e.tagName.toLowerCase()!=="use"||h.charAt(0)!=="#")
refs.push(e.tagName.toLowerCase()+":"+(e.getAttribute("src")||e.getAttribute("data")||h));});
b.setAttribute("data-resources",refs.slice(0,10).join(" "));})();</script>'
if grep -q '</body>' "$report"; then
  awk -v probe="$probe" '{ i = index($0, "</body>"); if (i && !done) { $0 = substr($0, 1, i - 1) probe substr($0, i); done = 1 } print }' \
    "$report" >"$measure"
else
  { cat "$report"; printf '%s\n' "$probe"; } >"$measure"
fi
measured="$profile/measured.html"
timeout 120 "$browser" "${flags[@]}" --window-size="$width,1000" --dump-dom "file://$measure" >"$measured" 2>>"$profile/measure.log" || {
  echo "check-campaign-report: chromium failed to load the measuring copy" >&2; exit 1; }
attr() { grep -o "$1=\"[^\"]*\"" "$measured" | head -1 | sed 's/^[^"]*"//; s/"$//'; }
height="$(attr data-height)"
[[ "$height" =~ ^[0-9]+$ ]] || height=3000
(( height > 16000 )) && height=16000
timeout 120 "$browser" "${flags[@]}" --window-size="$width,$((height + 20))" --screenshot="${report%.html}.png" \
  "file://$report" >/dev/null 2>>"$log" || true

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
if [[ "$(attr data-fits)" == yes ]]; then
  echo "check-campaign-report: ok: fits a ${width} px window (scroll width $(attr data-scroll-width))"
else
  echo "check-campaign-report: FAIL: wider than the ${width} px window: scroll width $(attr data-scroll-width)," \
       "window $(attr data-window-width), sticking out: $(attr data-wide)" >&2
  fail=1
fi
# Self-contained: no element refers to another file (images, styles, frames) and no CSS url().
if [[ -z "$(attr data-resources)" ]] && ! grep -q 'url(' "$dom"; then
  echo "check-campaign-report: ok: no external resource"
else
  echo "check-campaign-report: FAIL: the page refers to other files: $(attr data-resources) $(grep -o 'url([^)]*)' "$dom" | head -3)" >&2
  fail=1
fi
if grep -Eiq 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log"; then
  echo "check-campaign-report: FAIL: chromium logged errors:" >&2
  grep -Ei 'Uncaught|ERR_FILE_NOT_FOUND|Failed to load resource|SyntaxError' "$log" >&2
  fail=1
fi
echo "check-campaign-report: screenshot ${report%.html}.png"
exit "$fail"
