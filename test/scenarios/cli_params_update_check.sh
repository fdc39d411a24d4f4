#!/bin/bash
# `railcosim params --update FILE` (tools/railcosim/main.cpp do_params): the document is written
# whole and renamed, so that a write that fails leaves it as it was (it was cut at the file size
# limit and reported "tables updated", exit 0); a symbolic link stays one and the mode is kept;
# markers it cannot honour are errors with LINE:COL, and nothing is written. The mode is set on
# the temporary file before the rename (it was set on the document after it: a failure then left
# the document replaced, with the default mode).
# Usage: cli_params_update_check.sh RAILCOSIM DOCS_SCENARIOS_MD WORK_DIR NO_CHMOD
set -u
railcosim=$1 doc=$2 work=$3 no_chmod=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail=0
check() { if ! eval "$1"; then echo "FAILED: $2"; fail=1; fi; }
# A stale table: one default changed (the tables are what --update rewrites).
sed 's/^| `rho_max` | – | `0.3` |/| `rho_max` | – | `0.9` |/' "$doc" > stale.md
check '! cmp -s stale.md "$doc"' "the stale copy differs from the doc"
cp stale.md before.md

# 1. A file size limit below the document's size: exit 1, the document untouched, no temporary.
out=$(bash -c "ulimit -f 8; '$railcosim' params --update stale.md" 2>&1); status=$?
check '[ $status -eq 1 ]' "size limit: exit $status, expected 1 ($out)"
check 'grep -qF "stale.md" <<<"$out"' "size limit: the message names the file ($out)"
check 'cmp -s stale.md before.md' "size limit: the document was changed ($(wc -c < stale.md) bytes)"
check '[ -z "$(ls -A | grep -v -e "^stale.md$" -e "^before.md$")" ]' "size limit: files left: $(ls -A)"

# 2. Through a symbolic link, mode 0640: updated to the doc, still a link, mode kept.
chmod 640 stale.md
ln -s stale.md link.md
out=$("$railcosim" params --update link.md 2>&1); status=$?
check '[ $status -eq 0 ]' "update: exit $status ($out)"
check 'grep -qF "link.md: tables updated" <<<"$out"' "update: says so ($out)"
check '[ -L link.md ]' "update: link.md is no longer a symbolic link"
check 'cmp -s stale.md "$doc"' "update: the tables are not the doc's"
check '[ "$(stat -c %a stale.md)" = 640 ]' "update: mode $(stat -c %a stale.md), expected 640"

# 2b. Mode changes by path refused (chmod, fchmodat): the mode is set through the open
# temporary, so the update goes through with it.
cp before.md stale.md && chmod 640 stale.md
out=$("$no_chmod" "$railcosim" params --update stale.md 2>&1); status=$?
if [ $status -eq 77 ]; then echo "skip: no seccomp here ($out)"; else
  check '[ $status -eq 0 ]' "chmod refused: exit $status, expected 0 ($out)"
  check 'cmp -s stale.md "$doc"' "chmod refused: the tables are not the doc's"
  check '[ "$(stat -c %a stale.md)" = 640 ]' "chmod refused: mode $(stat -c %a stale.md), expected 640"
  # Every mode change refused (fchmod too): exit 1 naming the file, the document as it was.
  cp before.md stale.md && chmod 640 stale.md
  out=$("$no_chmod" --fd-too "$railcosim" params --update stale.md 2>&1); status=$?
  check '[ $status -eq 1 ]' "fchmod refused: exit $status, expected 1 ($out)"
  check 'grep -qF "cannot set the mode of $(pwd -P)/stale.md.tmp: Operation not permitted" <<<"$out"' \
    "fchmod refused: the message names the file and why ($out)"
  check 'cmp -s stale.md before.md' "fchmod refused: the document was changed"
  check '[ "$(stat -c %a stale.md)" = 640 ]' "fchmod refused: mode $(stat -c %a stale.md), expected 640"
  check '[ ! -e stale.md.tmp ]' "fchmod refused: stale.md.tmp left"
fi

# 3. Markers it cannot honour: exit 2 with LINE:COL, nothing written.
printf 'intro\n\n<!-- params:nosuch -->\nx\n<!-- /params:nosuch -->\n' > unknown.md
cp unknown.md unknown.before
out=$("$railcosim" params --update unknown.md 2>&1); status=$?
check '[ $status -eq 2 ]' "unknown section: exit $status ($out)"
check 'grep -qF "unknown.md:3:1: unknown params section '"'"'nosuch'"'"'; expected one of: simulation," <<<"$out"' \
  "unknown section: message ($out)"
check 'cmp -s unknown.md unknown.before' "unknown section: the file was changed"
printf 'text\n  <!-- params:amets -->\nold\n' > open.md
out=$("$railcosim" params --update open.md 2>&1); status=$?
check '[ $status -eq 2 ]' "unclosed: exit $status ($out)"
check 'grep -qF "open.md:2:3: <!-- params:amets --> is never closed; expected <!-- /params:amets -->" <<<"$out"' \
  "unclosed: message ($out)"
printf 'no tables here\n' > none.md
out=$("$railcosim" params --update none.md 2>&1); status=$?
check '[ $status -eq 2 ]' "no marker: exit $status ($out)"
check 'grep -qF "none.md:1:1: no <!-- params:SECTION --> marker" <<<"$out"' "no marker: message ($out)"
exit $fail
