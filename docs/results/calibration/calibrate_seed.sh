#!/bin/bash
# usage: calibrate_seed.sh SEED  -> records engrais1 with perturbed mounts, calibrates, prints truth and estimate
set -u
B=${B:-build/release/bin}
S=$1
D=${W:-out/calibration}/s$S
mkdir -p $D
nice -n 10 $B/engrais-sim --field engrais1 --seed $S --overlay launch_cfg/overlays/mount_error.yaml --out $D/rec -v \
  --record $D/rec.mcap --topics /front/lines,/back/lines,/wheels/left/status,/wheels/right/status \
  > $D/rec.out 2> $D/rec.err
grep -o "true lidar mounts.*" $D/rec.err > $D/truth.txt
nice -n 10 $B/engrais-calibrate --recording $D/rec.mcap --overlay $D/cal.yaml > $D/cal.out 2> $D/cal.err
echo "rc=$?" >> $D/cal.out
