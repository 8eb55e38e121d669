#!/bin/bash
# Interop with Cyclone DDS, as a ROS 2 tool on rmw_cyclonedds would see the robot:
#   1. the simulation with every component on one host, /front/scan and /nav/state marked
#      `observe` (so on DDS although nothing outside reads them in the graph): a Cyclone reader
#      decodes LaserScan_ and NavState_ from engrais-host;
#      and an automatic DriveMode written on rt/teleop/mode, which no host of the graph
#      publishes, is acknowledged by the FSM's reader;
#   2. a Cyclone writer feeds rt/demo/count to the demo's checker, which must get all 200 counts
#      in order.
# Cyclone is held to loopback by its configuration, Fast DDS by loopback_only and
# ENGRAIS_DDS_REQUIRE_LOOPBACK; each run has a DDS domain of its own.
#   cyclone_test.sh ENGRAIS_HOST CYCLONE_INTEROP SOURCE_DIR WORK_DIR
set -u
host_bin=$1
cyclone=$2
src=$3
work=$4
# shellcheck source=../support/dds_processes.sh
source "$src/tests/support/dds_processes.sh"

rm -rf "$work"
mkdir -p "$work/out"
take_domain

export CYCLONEDDS_URI="file://$src/tests/interop/cyclone_loopback.xml"
export ENGRAIS_DDS_REQUIRE_LOOPBACK=1
unset ENGRAIS_DDS_SECURITY ROS_DISCOVERY_SERVER

cat >"$work/observed.yaml" <<EOF
extends: $src/launch_cfg/sim.yaml
graph: {domain_id: $domain, loopback_only: true}
hosts: [robot]
place: {field: robot, referee: robot, filter_front: robot, filter_back: robot, findlines_front: robot,
        findlines_back: robot, selector: robot, fuzzy: robot, fsm: robot, obstacles: robot}
topics:
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5,
                observe: true}
  /nav/state: {type: engrais_msgs/msg/NavState, depth: 10, observe: true}
parameters:
  field: {field: $src/tests/composition/data/short_field.csv}
  referee: {output_dir: $work/out}
EOF

"$cyclone" read "$domain" 40 3 25 >"$work/cyclone_read.log" 2>&1 &
reader=$!
pids+=($reader)
"$host_bin" --graph "$work/observed.yaml" --host robot --duration 30 >"$work/robot.log" 2>&1 &
pids+=($!)
wait "$reader" || fail "the Cyclone reader did not decode enough"
grep -q "exporting /front/scan" "$work/robot.log" || fail "/front/scan not exported"
grep -q "exporting /nav/state" "$work/robot.log" || fail "/nav/state not exported"
grep -q "^scan: frame_id sick_front_link, .* 360 ranges" "$work/cyclone_read.log" ||
  fail "scan fields not as the simulated lidar sends them"
# NavState_Constants: INITIAL = 0, FORWARD = 4.
grep -qE "^state: (0|4), " "$work/cyclone_read.log" || fail "no state decoded"
cat "$work/cyclone_read.log" | sed 's/^/  /' | head -n 8
echo "ok   Cyclone decoded rt/front/scan and rt/nav/state from engrais-host"
# /teleop/mode has a subscriber (the FSM's resume port) and no publisher in the graph: it is read
# from DDS, so an operator's tool can write it.
"$cyclone" mode "$domain" 1 15 >"$work/cyclone_mode.log" 2>&1 || fail "no reader of rt/teleop/mode"
grep -q "mode 1 written, acknowledged" "$work/cyclone_mode.log" || fail "mode not acknowledged"
"$cyclone" mode "$domain" 2 1 >>"$work/cyclone_mode.log" 2>&1
[ $? = 2 ] || fail "a mode other than 0 or 1 is not bad input"
echo "ok   engrais-host read an automatic DriveMode on rt/teleop/mode from Cyclone"

cat >"$work/demo.yaml" <<EOF
extends: $src/launch_cfg/demo.yaml
graph: {domain_id: $domain, loopback_only: true}
parameters: {checker: {timeout: 25}}
EOF
"$host_bin" --graph "$work/demo.yaml" --host sink >"$work/sink.log" 2>&1 &
sink=$!
pids+=($sink)
"$cyclone" write "$domain" 200 20 >"$work/cyclone_write.log" 2>&1 &
pids+=($!)
wait "$sink" || fail "the checker did not get the Cyclone counts"
grep -q "OK: received 200 of 200" "$work/sink.log" || fail "checker"
echo "ok   engrais-host's checker received 200 of 200 counts from a Cyclone writer"
echo PASS
