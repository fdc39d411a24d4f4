#!/bin/sh
# check-output-identity.sh: do two railcosim binaries write the same files? Every scenario given
# (default: scenarios/paper/*.yaml and scenarios/what-if/*.yaml) is run by each with
# `railcosim run SCENARIO --out DIR --force` into the same temporary path, one after the other,
# and every file of the two folders is compared byte for byte. What differs between builds by
# design is masked first: the version (summary.json "railcosim_version", "railcosim <version>" in
# the marker and the reports), summary.json "wall_time_s" and the first word of its
# "command_line" (the binary's path, or the one a wrapper script execs).
# results.mat holds the wall time in binary form and is not compared (none is written by default).
#
#   tools/check-output-identity.sh --base OLD_BINARY --new NEW_BINARY [SCENARIO.yaml ...]
#
# Prints one line per scenario and a total; exits 1 if any file differs or is missing on one
# side, if a run fails, or if a scenario could not be compared (both binaries refuse it: then
# nothing was checked), 2 on a usage error (also a scenario file that does not exist). Nothing
# outside its temporary folder is written; the folder is removed also on SIGINT and SIGTERM.
set -eu
. "$(dirname "$0")/lib/two-binaries.sh"
here=$(cd "$(dirname "$0")/.." && pwd)
base="" new=""
while [ $# -gt 0 ]; do
  case "$1" in --base|--new) need_value check-output-identity.sh "$1" $# ;; esac
  case "$1" in
    --base) base=$2; shift 2 ;;
    --new) new=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    --*) echo "check-output-identity.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
require_two_binaries check-output-identity.sh "$base" "$new"
[ $# -gt 0 ] || set -- "$here"/scenarios/paper/*.yaml "$here"/scenarios/what-if/*.yaml
for a in "$@"; do
  case "$a" in
    -*) echo "check-output-identity.sh: options come before the scenarios ('$a')" >&2; exit 2 ;;
  esac
  [ -f "$a" ] || { echo "check-output-identity.sh: no scenario file '$a'" >&2; exit 2; }
done
exec python3 - "$base" "$new" "$@" <<'EOF'
import os, re, shutil, signal, subprocess, sys, tempfile
base, new, scenarios = sys.argv[1], sys.argv[2], sys.argv[3:]
work = tempfile.mkdtemp(prefix="output-identity-")
signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # through the finally below
# What differs between two builds by design: the version (summary.json, and "railcosim <version>"
# in the marker and the reports: a `git describe` of a commit or a tag, so a word with a digit),
# the simulation's wall time, and argv[0] (the binary, or what a wrapper execs) in command_line.
MASKS = [
    (re.compile(rb'("railcosim_version": ")[^"]*"'), rb'\1VERSION"'),
    (re.compile(rb'(railcosim )(?=[0-9A-Za-z._+-]*[0-9])[0-9A-Za-z][0-9A-Za-z._+-]*'), rb'\1VERSION'),
    (re.compile(rb'("wall_time_s": )[^,\n}]*'), rb'\1WALL'),
    (re.compile(rb'("command_line": \[\s*)"(?:[^"\\]|\\.)*"'), rb'\1"BINARY"'),
]

def masked(data):
    for pattern, replacement in MASKS:
        data = pattern.sub(replacement, data)
    return data

def run(binary, scenario, keep):
    out = os.path.join(work, "run")  # the same path for both: it is written into the files
    res = subprocess.run([binary, "run", scenario, "--out", out, "--force"], capture_output=True)
    shutil.rmtree(keep, ignore_errors=True)
    if os.path.isdir(out):
        os.rename(out, keep)
    return res

files = differing = failures = uncompared = 0
try:
    for scenario in scenarios:
        name = os.path.splitext(os.path.basename(scenario))[0]
        b_dir, n_dir = os.path.join(work, "base"), os.path.join(work, "new")
        rb, rn = run(base, scenario, b_dir), run(new, scenario, n_dir)
        if rb.returncode != 0 or rn.returncode != 0:
            if rb.returncode == rn.returncode and rb.stderr == rn.stderr:
                print(f"{name}: both refuse it alike (exit {rb.returncode}): not compared")
                uncompared += 1
            else:
                print(f"{name}: a run failed (base exit {rb.returncode}, new exit {rn.returncode})")
                failures += 1
                sys.stderr.write(rb.stderr.decode(errors="replace") + rn.stderr.decode(errors="replace"))
            continue
        names = sorted((set(os.listdir(b_dir)) | set(os.listdir(n_dir))) - {"results.mat"})
        bad = []
        for f in names:
            pb, pn = os.path.join(b_dir, f), os.path.join(n_dir, f)
            files += 1
            if not (os.path.isfile(pb) and os.path.isfile(pn)):
                bad.append(f + " (only in " + ("new" if os.path.isfile(pn) else "base") + ")")
                continue
            with open(pb, "rb") as a, open(pn, "rb") as b:
                da, db = a.read(), b.read()
            if da != db and masked(da) != masked(db):
                bad.append(f)
        differing += len(bad)
        print(f"{name}: {len(names)} files, " + ("identical" if not bad else "DIFFERENT: " + ", ".join(bad)))
except KeyboardInterrupt:
    sys.exit(130)
finally:
    shutil.rmtree(work, ignore_errors=True)
print(f"{len(scenarios)} scenarios, {files} files compared, {differing} differing, "
      f"{failures} failed runs, {uncompared} not compared")
sys.exit(1 if differing or failures or uncompared or files == 0 else 0)
EOF
