#!/bin/sh
# mount_check.sh OUT FIELD SEED [engrais-sim options...]: one simulated drive, recorded, and what
# the row selector's online mount check said on it (engrais-calibrate --check-mounts replays the
# graph's selector over the recording). Run from the repository root, after a release build.
set -e
out=$1
field=$2
seed=$3
shift 3
mkdir -p "$out"
build/release/bin/engrais-sim --field "$field" --seed "$seed" --out "$out" "$@" \
    --record "$out/rec.mcap" --topics /front/lines,/back/lines,/wheels/left/status,/wheels/right/status
build/release/bin/engrais-calibrate --recording "$out/rec.mcap" --check-mounts
