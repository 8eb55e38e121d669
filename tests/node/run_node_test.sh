#!/bin/sh
# run_node_test.sh FILE: runs one test file of tests/node with Node's test runner, against the
# client libraries that scripts/install-deps.sh installs there (npm ci from package-lock.json).
# Exit 77 (CTest: skipped) only when node itself is missing.
set -u
dir=$(cd "$(dirname "$0")" && pwd)
if ! command -v node >/dev/null 2>&1; then
  echo "node is not installed: the tests against the Foxglove and MCAP client libraries are" \
       "skipped (scripts/install-deps.sh installs nodejs and npm)"
  exit 77
fi
if [ ! -d "$dir/node_modules/@mcap/core" ] || [ ! -d "$dir/node_modules/@foxglove/ws-protocol" ]; then
  echo "the Node client libraries are missing: run scripts/install-deps.sh" \
       "(it runs 'npm ci' in tests/node)"
  exit 1
fi
exec node --test "$dir/$1"
