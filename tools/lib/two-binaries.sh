# Sourced by the side-by-side scripts (tools/bench/paper-case.sh, start-up.sh,
# scale-side-by-side.sh, tools/check-output-identity.sh): NAME: the script's name for messages;
# BASE, NEW: the binaries given with --base and --new. Exits 2 with a message unless both are given
# and executable.
require_two_binaries() {
  if [ -z "$2" ] || [ -z "$3" ]; then
    echo "$1: --base BINARY and --new BINARY are required (see --help)" >&2
    exit 2
  fi
  for b in "$2" "$3"; do
    [ -x "$b" ] || { echo "$1: '$b' is not an executable" >&2; exit 2; }
  done
}
