#!/bin/bash
# CLI check of `--set`: railcosim CMD ARGS... must exit with EXPECTED_STATUS, print EXPECTED_TEXT
# (a fixed string) on stdout or stderr, and, when OUT_DIR is given, leave OUT_DIR absent.
# Usage: cli_set_check.sh EXPECTED_STATUS EXPECTED_TEXT OUT_DIR|- railcosim ARGS...
set -u
expected_status=$1 expected_text=$2 out_dir=$3
shift 3
[ "$out_dir" != "-" ] && rm -rf "$out_dir"
output=$("$@" 2>&1)
status=$?
fail=0
if [ "$status" -ne "$expected_status" ]; then echo "exit status $status, expected $expected_status"; fail=1; fi
if ! grep -qF -- "$expected_text" <<<"$output"; then echo "output lacks: $expected_text"; fail=1; fi
if [ "$out_dir" != "-" ] && [ "$expected_status" -ne 0 ] && [ -e "$out_dir" ]; then echo "$out_dir was written"; fail=1; fi
[ $fail -ne 0 ] && echo "output was: $output"
exit $fail
