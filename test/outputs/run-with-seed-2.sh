#!/bin/sh
# A railcosim that always runs with seed 2 (the binary in $RAILCOSIM): the output-identity test's
# "new" side, whose files must then differ from the plain binary's.
exec "$RAILCOSIM" "$@" --seed 2
