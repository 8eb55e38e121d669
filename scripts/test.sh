#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole test suite with CTest.
# Usage: scripts/test.sh [preset]   (release, debug, asan, tsan; default release)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
bash scripts/build.sh "$preset"
ctest --preset "$preset"
