# Sourced by the side-by-side scripts (tools/bench/paper-case.sh, start-up.sh,
# scale-side-by-side.sh, tools/check-output-identity.sh) before they read their arguments.

# need_value NAME OPTION ARGC: exits 2 unless the option has a value after it (ARGC: "$#" there).
need_value() {
  [ "$3" -ge 2 ] || { echo "$1: $2 needs a value (see --help)" >&2; exit 2; }
}

# require_two_binaries NAME BASE NEW: exits 2 with a message unless both binaries are given and
# are executable files named by a path (a bare name would be looked up in PATH by the runner).
require_two_binaries() {
  if [ -z "$2" ] || [ -z "$3" ]; then
    echo "$1: --base BINARY and --new BINARY are required (see --help)" >&2
    exit 2
  fi
  for b in "$2" "$3"; do
    case "$b" in
      */*) ;;
      *) echo "$1: '$b': give the binary as a path (./$b)" >&2; exit 2 ;;
    esac
    { [ -f "$b" ] && [ -x "$b" ]; } || { echo "$1: '$b' is not an executable file" >&2; exit 2; }
  done
}
