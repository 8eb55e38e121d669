#!/usr/bin/env bash
# The main job: installs what is missing, builds, and drives the simulated robot through a field.
# Usage: scripts/quickstart.sh [engrais-sim options]   (default: --field engrais1 --algorithm rgop)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
if [ -x build/release/bin/engrais-sim ]; then
  args=("$@")
  [ ${#args[@]} -gt 0 ] || args=(--field engrais1 --algorithm rgop --seed 1 --out out/quickstart)
  exec build/release/bin/engrais-sim "${args[@]}"
fi
exec build/release/bin/engrais-host --graph launch_cfg/demo.yaml
