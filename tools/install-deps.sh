#!/usr/bin/env bash
# Installs exactly the Debian 12 packages railcosim needs to build, test and render reports.
# Idempotent and quiet: when everything is there it prints one line and touches nothing.
# Run as root (or with sudo available). Usage: tools/install-deps.sh [--no-optional]
#   --no-optional  skip ns-3 (comparison benchmark, link validation), Chromium (report check), tshark
set -euo pipefail

required=(
  g++ cmake make pkg-config           # toolchain
  libeigen3-dev                       # linear algebra, matrix exponential
  libboost-dev                        # Boost.Asio: campaign thread pool, live UDP endpoints
  libyaml-cpp-dev                     # scenario files
  libcli11-dev                        # the railcosim command line
  nlohmann-json3-dev                  # summary.json
  libssl-dev                          # SHA-256 of the scenario, live HMAC-SHA256 (OpenSSL libcrypto)
  python3                             # tools/examples/external_controller.py (live test), paper-reproduction.sh
  libsqlite3-dev sqlite3              # campaign results database (the CLI: tests compare databases)
  libpcap-dev                         # packets.pcap (outputs.pcap)
  libmatio-dev                        # results.mat (outputs.mat)
  libopenmpi-dev openmpi-bin          # campaigns across machines (mpirun ... --mpi)
  libgtest-dev libgmock-dev           # the test suite
  libsdp-dev liblapack-dev libblas-dev  # CSDP semidefinite solver for the LMI gains
  libgfortran-12-dev                  # libgfortran.a: the railcosim command links LAPACK statically (start-up)
  clang libclang-rt-14-dev            # libFuzzer + ASan/UBSan runtimes (tools/fuzz.sh, CI)
)
optional=(
  libns3-dev                          # ns-3 3.37: scheduler benchmark and link-model validation
  chromium                            # headless check of report.html
  librsvg2-bin                        # rsvg-convert: PDF and PNG of the report figures (report --figures)
  tshark                              # packets.pcap through tools/wireshark/railcosim.lua (a test)
  strace                              # a test kills `railcosim merge` at its rename (syscall fault injection)
)

packages=("${required[@]}")
if [[ "${1:-}" != "--no-optional" ]]; then packages+=("${optional[@]}"); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "install-deps: need root to install: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
