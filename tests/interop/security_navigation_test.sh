#!/bin/bash
# An unauthenticated participant against the secured navigation graph: the split simulation
# (launch_cfg/sim_split.yaml: field, rasp4, rasp3, central, each its own engrais-host) with
# DDS-Security on every host (scripts/make-security.sh into the test's folder), and a Cyclone DDS
# participant without security (cyclone_interop intrude) that reads rt/front/scan and writes
# rt/wheels/command (frame_id "intruder") for a few seconds while the robot drives:
#   1. secured: the intruder receives no scan, and the field host, which subscribes to the
#      wheel commands and records them, holds none of the intruder's, while the secured hosts
#      do exchange scans and wheel commands (their hop counts when they stop);
#   2. the same graph and intruder without security (the control that makes 1 mean something):
#      the intruder reads scans and its commands reach the field host's recording.
# Every participant is on loopback (loopback_only, ENGRAIS_DDS_REQUIRE_LOOPBACK; Cyclone by its
# configuration file), the run has a DDS domain of its own. About 25 s.
#   security_navigation_test.sh ENGRAIS_HOST CYCLONE_INTEROP SOURCE_DIR WORK_DIR
set -u
host_bin=$1
cyclone=$2
src=$3
work=$4
# shellcheck source=../support/dds_processes.sh
source "$src/tests/support/dds_processes.sh"
intrude_seconds=6

rm -rf "$work"
mkdir -p "$work"
take_domain

export CYCLONEDDS_URI="file://$src/tests/interop/cyclone_loopback.xml"
unset ENGRAIS_DDS_SECURITY ROS_DISCOVERY_SERVER ENGRAIS_DDS_INTERFACE

# graph NAME [secure]: the split simulation on the short field, on this test's domain.
graph() {
  mkdir -p "$work/$1/out"
  {
    echo "extends: $src/launch_cfg/sim_split.yaml"
    echo "graph: {domain_id: $domain, loopback_only: true}"
    echo "parameters:"
    echo "  field: {field: $src/tests/composition/data/short_field.csv}"
    echo "  referee: {output_dir: $work/$1/out}"
    [ "${2:-}" = secure ] && echo "security: {directory: $work/sec}"
  } >"$work/$1.yaml"
}
graph secure secure
graph plain
bash "$src/scripts/make-security.sh" "$work/secure.yaml" "$work/sec" "$host_bin" \
  >"$work/make-security.log" 2>&1 || fail "make-security.sh: $(cat "$work/make-security.log")"

# run NAME: the four hosts (the field host recording /wheels/command), then the intruder once
# navigation drives, then every host stopped with SIGTERM so that each logs its hop counts.
run() {
  local name=$1 h
  local -a hosts=()
  for h in central rasp4 rasp3 field; do
    local record=()
    [ "$h" = field ] && record=(--record "$work/$name/wheels.mcap" --topics /wheels/command)
    ENGRAIS_DDS_REQUIRE_LOOPBACK=1 "$host_bin" --graph "$work/$name.yaml" --host "$h" \
      "${record[@]}" >"$work/$name.$h.log" 2>&1 &
    pids+=($!)
    hosts+=($!)
  done
  # Bounded: 200 x 0.1 s for the secured handshakes on a loaded machine.
  for _ in $(seq 200); do grep -q -- "-> Forward" "$work/$name.central.log" && break; sleep 0.1; done
  grep -q -- "-> Forward" "$work/$name.central.log" || fail "$name: navigation never drove"
  "$cyclone" intrude "$domain" "$intrude_seconds" >"$work/$name.intruder.log" 2>&1 ||
    fail "$name: the intruder failed"
  for h in "${hosts[@]}"; do kill -TERM "$h" 2>/dev/null; done
  for h in "${hosts[@]}"; do wait "$h"; done
}

# hops LOG TOPIC: the samples a host imported on TOPIC, from the hop delay it logs when it stops.
hops() {
  grep -o "hop delay of $2 .*: [0-9]* samples" "$1" | grep -o "[0-9]* samples" |
    grep -o "[0-9]*" || echo 0
}

run secure
for h in central rasp4 rasp3 field; do
  grep -q "DDS-Security on: identity '$h'" "$work/secure.$h.log" || fail "$h not secured"
done
cat "$work/secure.intruder.log"
grep -q "^received 0 scans; wrote [1-9][0-9]* wheel commands; at most 0 readers matched" \
  "$work/secure.intruder.log" || fail "secured: the intruder read scans or matched a reader"
[ -s "$work/secure/wheels.mcap" ] || fail "secured: the field host recorded nothing"
# The recording holds each command's CDR, where a frame_id is its plain bytes.
intruded=$(grep -c -a intruder "$work/secure/wheels.mcap")
[ "$intruded" = 0 ] || fail "secured: the intruder's wheel commands reached the field host"
scans=$(hops "$work/secure.rasp4.log" /front/scan)
commands=$(hops "$work/secure.field.log" /wheels/command)
[ "$scans" -gt 0 ] || fail "secured: rasp4 imported no /front/scan"
[ "$commands" -gt 0 ] || fail "secured: the field host imported no /wheels/command"
echo "ok   secured: the intruder read 0 scans and drove nothing; rasp4 took $scans scans," \
  "the field host $commands wheel commands, none of them the intruder's"

run plain
cat "$work/plain.intruder.log"
grep -q "^received [1-9][0-9]* scans; wrote [1-9][0-9]* wheel commands; at most [1-9]" \
  "$work/plain.intruder.log" || fail "without security the intruder read no scan (the test proves nothing)"
intruded=$(grep -c -a intruder "$work/plain/wheels.mcap")
[ "$intruded" -gt 0 ] ||
  fail "without security the intruder's commands did not reach the field host (the test proves nothing)"
echo "ok   without security the same intruder reads the scans and its commands reach the wheels"
echo PASS
