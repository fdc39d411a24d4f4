#!/usr/bin/env bash
# Regenerates the paper's figure set: runs every scenarios/paper/*.yaml and writes its figures
# (railcosim report --figures: SVG, and PDF/PNG with rsvg-convert) into OUT/NAME/, the run folders
# into OUT/runs/NAME/. Which file is which paper figure: docs/outputs.md, "Figure files".
# Usage: tools/paper-figures.sh OUT [RAILCOSIM]   (RAILCOSIM default: build/release/tools/railcosim,
# else build/ci/tools/railcosim)   Exit: 0 ok, else the first failing command's status.
set -euo pipefail
out="${1:-}"
[[ -n "$out" ]] || { echo "usage: tools/paper-figures.sh OUT [RAILCOSIM]" >&2; exit 2; }
# OUT and RAILCOSIM relative to where the script was called, before moving to the repository.
mkdir -p "$out/runs"
out="$(cd "$out" && pwd)"
bin="${2:-}"
[[ -z "$bin" || "$bin" == /* ]] || bin="$PWD/$bin"
cd "$(dirname "$0")/.."
if [[ -z "$bin" ]]; then
  for b in build/release/tools/railcosim build/ci/tools/railcosim; do [[ -x "$b" ]] && { bin="$b"; break; }; done
fi
[[ -n "$bin" && -x "$bin" ]] || { echo "paper-figures: no railcosim binary; build first (README) or pass RAILCOSIM" >&2; exit 2; }
for scenario in scenarios/paper/*.yaml; do
  name="$(basename "$scenario" .yaml)"
  # --force replaces only a run folder railcosim wrote; report --figures only a figures folder.
  "$bin" run "$scenario" --out "$out/runs/$name" --force --no-report >/dev/null
  "$bin" report "$out/runs/$name" --figures "$out/$name" >/dev/null
  echo "paper-figures: $out/$name/ ($(ls "$out/$name" | grep -c '\.svg$') figures from $scenario)"
done
