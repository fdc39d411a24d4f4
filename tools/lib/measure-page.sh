#!/usr/bin/env bash
# Measures an HTML page as headless Chromium lays it out in a window WIDTH px wide, for the report
# checks (tools/check-report.sh, tools/check-campaign-report.sh). --dump-dom cannot measure, so the
# page is loaded as a copy with a small script appended before </body> that measures and writes
# its findings into the DOM, which is then dumped and read back.
# Prints one NAME=VALUE line per finding:
#   fits          yes | no: nothing is wider than the window (the page's scroll width, and every
#                 element outside a scrolling box: such a box may be wider by design)
#   scroll_width  the page's scroll width, px      window_width  the window's inner width, px
#   wide          up to 10 elements sticking out (the outermost: not those inside one that does), each
#                 as tag#id or tag.class under "the heading before it", and its right edge:
#                 'svg#position_error to 1060 px; table under "Packets per train" to 1250 px'
#   height        the page's scroll height, px
#   resources     up to 10 files the page loads or refers to (images, styles, frames; none for a
#                 self-contained page)
# plus what --probe adds. With --screenshot, also writes a PNG of the whole page (up to 16000 px
# high) after the measurement; the caller checks it.
# Usage: tools/lib/measure-page.sh [--probe JS_FILE] [--screenshot PNG] PAGE_HTML WIDTH
#   JS_FILE: a JavaScript fragment run after the measurement in the same function: it reports
#   with put(NAME, VALUE) (the value on one line) and sees w (window width) and b (<body>).
# Exit: 0 measured, 1 Chromium could not load the page, 2 usage or no Chromium.
set -euo pipefail
extra="" png=""
while [[ $# -gt 2 ]]; do
  case "$1" in
    --probe) extra="$(cat "$2")"; shift 2 ;;
    --screenshot) png="$2"; shift 2 ;;
    *) break ;;
  esac
done
page="${1:-}" width="${2:-}"
if [[ $# -ne 2 || ! -f "$page" || ! "$width" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 [--probe JS_FILE] [--screenshot PNG] PAGE_HTML WIDTH" >&2; exit 2
fi
browser="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$browser" ]]; then echo "measure-page: chromium not found" >&2; exit 2; fi
page="$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --user-data-dir="$work/profile" --enable-logging=stderr --v=0)

# The findings go into a <pre id="railcosim-probe"> appended after the measurement (so that it
# does not change what is measured), one NAME=VALUE per line.
probe='<script>(function(){var w=window.innerWidth,d=document.documentElement,b=document.body,bad=[],lines=[];
function put(k,v){lines.push(k+"="+String(v).replace(/[\r\n]+/g," "));}
function clipped(e){for(var p=e.parentElement;p&&p!==b;p=p.parentElement){var o=getComputedStyle(p).overflowX;
if(o==="auto"||o==="scroll"||o==="hidden")return true;}return false;}
function sticks(e){return e.getBoundingClientRect().right>w+0.5&&!clipped(e);}
function heading(e){var t="";document.querySelectorAll("h1,h2,h3,h4").forEach(function(h){
if(h.compareDocumentPosition(e)&Node.DOCUMENT_POSITION_FOLLOWING)t=h.textContent;});return t.trim().slice(0,40);}
function name(e){var n=e.tagName.toLowerCase(),c=e.getAttribute("class"),h=heading(e);if(e.id)return n+"#"+e.id;
return n+(c?"."+c.split(/\s+/)[0]:"")+(h?" under \""+h+"\"":"");}
document.querySelectorAll("body *").forEach(function(e){if(bad.length<10&&sticks(e)&&(e.parentElement===b||!sticks(e.parentElement)))
bad.push(name(e)+" to "+Math.round(e.getBoundingClientRect().right)+" px");});
put("fits",d.scrollWidth<=w&&bad.length===0?"yes":"no");put("scroll_width",d.scrollWidth);put("window_width",w);
put("wide",bad.join("; "));put("height",d.scrollHeight);
var refs=performance.getEntriesByType("resource").map(function(r){return r.name;});
document.querySelectorAll("[src],[srcset],link[href],object,embed,iframe,image,use").forEach(function(e){
var h=e.getAttribute("href")||e.getAttribute("xlink:href")||"";if(e.tagName.toLowerCase()!=="use"||h.charAt(0)!=="#")
refs.push(e.tagName.toLowerCase()+":"+(e.getAttribute("src")||e.getAttribute("data")||h));});
put("resources",refs.slice(0,10).join(" "));
'"$extra"'
var pre=document.createElement("pre");pre.id="railcosim-probe";pre.textContent="\n"+lines.join("\n")+"\n";
b.appendChild(pre);})();</script>'
measure="$work/measure.html"
# ENVIRON, not awk -v: -v would interpret the backslashes of the script.
if grep -q '</body>' "$page"; then
  PROBE="$probe" awk '{ i = index($0, "</body>"); if (i && !done) { $0 = substr($0, 1, i - 1) ENVIRON["PROBE"] substr($0, i); done = 1 } print }' \
    "$page" >"$measure"
else
  { cat "$page"; printf '%s\n' "$probe"; } >"$measure"
fi
measured="$work/measured.html"
timeout 120 "$browser" "${flags[@]}" --window-size="$width,1000" --dump-dom "file://$measure" >"$measured" 2>"$work/log" || {
  echo "measure-page: chromium failed to load the measuring copy of $page" >&2; tail -20 "$work/log" >&2; exit 1; }
findings="$(awk '/<pre id="railcosim-probe">/ { on = 1; next } on && /<\/pre>/ { exit } on && $0 != ""' "$measured" |
            sed 's/&lt;/</g; s/&gt;/>/g; s/&quot;/"/g; s/&nbsp;/ /g; s/&amp;/\&/g')"
if [[ -z "$findings" ]]; then
  echo "measure-page: the measuring script of $page did not run" >&2; tail -20 "$work/log" >&2; exit 1
fi
printf '%s\n' "$findings"

if [[ -n "$png" ]]; then
  height="$(sed -n 's/^height=//p' <<<"$findings")"
  [[ "$height" =~ ^[0-9]+$ ]] || height=3000
  (( height > 16000 )) && height=16000
  rm -f "$png"
  timeout 120 "$browser" "${flags[@]}" --window-size="$width,$((height + 20))" --screenshot="$png" \
    "file://$page" >/dev/null 2>>"$work/log" || true
fi
exit 0
