#!/usr/bin/env python3
# copy-with-other-version.py RAILCOSIM COPY: COPY is RAILCOSIM with its version string (as
# `railcosim --version` prints it) replaced by another of the same length, for the
# output-identity test: two builds of one source that differ only in their version.
import os, subprocess, sys
src, dst = sys.argv[1], sys.argv[2]
version = subprocess.run([src, "--version"], capture_output=True, text=True, check=True).stdout.split()[1]
other = "".join("0123456789abcdef"[(int(c, 16) + 1) % 16] if c in "0123456789abcdef" else c for c in version)
data = open(src, "rb").read()
if data.count(version.encode()) == 0 or other == version:
    sys.exit(f"copy-with-other-version.py: cannot change the version {version!r}")
with open(dst, "wb") as f:
    f.write(data.replace(version.encode(), other.encode()))
os.chmod(dst, 0o755)
check = subprocess.run([dst, "--version"], capture_output=True, text=True, check=True).stdout.split()[1]
if check != other:
    sys.exit(f"copy-with-other-version.py: the copy says {check!r}, not {other!r}")
