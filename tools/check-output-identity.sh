#!/bin/sh
# check-output-identity.sh: do two railcosim binaries write the same files? Every scenario given
# (default: scenarios/paper/*.yaml and scenarios/what-if/*.yaml) is run by each with
# `railcosim run SCENARIO --out DIR --force` into the same temporary path, one after the other,
# and every file of the two folders is compared byte for byte. What differs between builds by
# design is masked first: the version (summary.json "railcosim_version", "railcosim <commit>" in
# the reports), summary.json "wall_time_s" and the binary's path in summary.json "command_line".
# results.mat holds the wall time in binary form and is not compared (none is written by default).
#
#   tools/check-output-identity.sh --base OLD_BINARY --new NEW_BINARY [SCENARIO.yaml ...]
#
# Prints one line per scenario and a total; exits 1 if any file differs or is missing on one
# side, or if a run fails (a scenario that both binaries refuse alike counts as the same), 2 on a
# usage error. Nothing outside its temporary folder is written.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
base="" new=""
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base=$2; shift 2 ;;
    --new) new=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    --*) echo "check-output-identity.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
. "$(dirname "$0")/lib/two-binaries.sh"
require_two_binaries check-output-identity.sh "$base" "$new"
[ $# -gt 0 ] || set -- "$here"/scenarios/paper/*.yaml "$here"/scenarios/what-if/*.yaml
exec python3 - "$base" "$new" "$@" <<'EOF'
import json, os, re, shutil, subprocess, sys, tempfile
base, new, scenarios = sys.argv[1], sys.argv[2], sys.argv[3:]
work = tempfile.mkdtemp(prefix="output-identity-")
VERSION = re.compile(rb'("railcosim_version": ")[^"]*(")|(railcosim )[0-9a-f]{7,40}(-dirty)?')
WALL = re.compile(rb'("wall_time_s": )[-0-9.eE+a-z]+')

def masked(data, binary):
    data = VERSION.sub(lambda m: (m.group(1) + b"VERSION" + m.group(2)) if m.group(1) else m.group(3) + b"VERSION", data)
    data = WALL.sub(rb"\1WALL", data)
    return data.replace(json.dumps(binary).encode(), b'"BINARY"')

def run(binary, scenario, keep):
    out = os.path.join(work, "run")  # the same path for both: it is written into the files
    res = subprocess.run([binary, "run", scenario, "--out", out, "--force"], capture_output=True)
    shutil.rmtree(keep, ignore_errors=True)
    if os.path.isdir(out):
        os.rename(out, keep)
    return res

files = differing = failures = 0
try:
    for scenario in scenarios:
        name = os.path.splitext(os.path.basename(scenario))[0]
        b_dir, n_dir = os.path.join(work, "base"), os.path.join(work, "new")
        rb, rn = run(base, scenario, b_dir), run(new, scenario, n_dir)
        if rb.returncode != 0 or rn.returncode != 0:
            same = rb.returncode == rn.returncode and rb.stderr == rn.stderr
            print(f"{name}: {'both refuse it alike' if same else 'a run failed'} "
                  f"(base {rb.returncode}, new {rn.returncode})")
            if not same:
                failures += 1
                sys.stderr.write(rn.stderr.decode(errors="replace") + rb.stderr.decode(errors="replace"))
            continue
        names = sorted(set(os.listdir(b_dir)) | set(os.listdir(n_dir)))
        bad = []
        for f in names:
            if f == "results.mat":
                continue
            pb, pn = os.path.join(b_dir, f), os.path.join(n_dir, f)
            files += 1
            if not (os.path.isfile(pb) and os.path.isfile(pn)):
                bad.append(f + " (only in " + ("new" if os.path.isfile(pn) else "base") + ")")
                continue
            with open(pb, "rb") as a, open(pn, "rb") as b:
                da, db = a.read(), b.read()
            if da != db and masked(da, base) != masked(db, new):
                bad.append(f)
        differing += len(bad)
        print(f"{name}: {len(names)} files, " + ("identical" if not bad else "DIFFERENT: " + ", ".join(bad)))
finally:
    shutil.rmtree(work, ignore_errors=True)
print(f"{len(scenarios)} scenarios, {files} files compared, {differing} differing, {failures} failed runs")
sys.exit(1 if differing or failures else 0)
EOF
