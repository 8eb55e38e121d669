#!/bin/sh
# Writes docs/parameters.md from the components' parameter schemas (engrais-host --describe-all
# --markdown). With --check it writes nothing and fails when the committed file differs, which
# CTest runs so that the reference cannot go stale.
#   scripts/gen-parameters.sh [--check] [path/to/engrais-host]
set -eu
check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi
root=$(cd "$(dirname "$0")/.." && pwd)
host=${1:-$root/build/release/bin/engrais-host}
reference=$root/docs/parameters.md
generated=$(mktemp)
trap 'rm -f "$generated"' EXIT
"$host" --describe-all --markdown > "$generated"
if [ "$check" -eq 1 ]; then
  if ! diff -u "$reference" "$generated"; then
    echo "docs/parameters.md is not what engrais-host --describe-all --markdown prints:"
    echo "run scripts/gen-parameters.sh and commit the result"
    exit 1
  fi
  echo "docs/parameters.md is current"
else
  cp "$generated" "$reference"
  echo "wrote $reference"
fi
