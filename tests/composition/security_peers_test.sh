#!/bin/bash
# A secured split graph without a discovery server: Fast DDS 2.9 cannot secure one, so
#   1. a secured host given a discovery server (the graph's, as robot.yaml has) is refused with
#      exit code 2 and the reason, rather than running and finding nobody;
#   2. the split demo with DDS-Security, its two hosts in network namespaces of their own (veth
#      and a bridge, multicast off, each participant held to its address by
#      ENGRAIS_DDS_INTERFACE), finds its peer by the graph's discovery_peers: 200 of 200 counts;
#   3. the same without discovery_peers finds nobody (0 of 200): the peers are what it found by.
# Parts 2 and 3 need root and `ip` (else the test ends as skipped after part 1). About 15 s.
#   security_peers_test.sh ENGRAIS_HOST SOURCE_DIR WORK_DIR
set -u
host_bin=$1
src=$2
work=$3
# shellcheck source=../support/dds_processes.sh
source "$src/tests/support/dds_processes.sh"
# shellcheck source=../support/netns.sh
source "$src/tests/support/netns.sh"
trap 'cleanup; netns_remove' EXIT
unset ENGRAIS_DDS_SECURITY ROS_DISCOVERY_SERVER ENGRAIS_DDS_LOOPBACK ENGRAIS_DDS_INTERFACE

rm -rf "$work"
mkdir -p "$work"
bash "$src/scripts/make-security.sh" "$src/launch_cfg/demo.yaml" "$work/sec" "$host_bin" \
  >"$work/make-security.log" 2>&1 || fail "make-security.sh: $(cat "$work/make-security.log")"
take_domain
subnet=10.213.79
declare -A address=([sink]=1 [source]=2)

# graph NAME TIMEOUT [PEERS|server]: the secured demo on this test's domain.
graph() {
  {
    echo "extends: $src/launch_cfg/demo.yaml"
    echo "security: {directory: $work/sec}"
    echo "parameters: {checker: {timeout: $2}}"
    case "${3:-}" in
      server) echo "graph: {domain_id: $domain, loopback_only: true, discovery_server: 127.0.0.1:$((17000 + domain))}" ;;
      "") echo "graph: {domain_id: $domain}" ;;
      *) echo "graph: {domain_id: $domain, discovery_peers: [$3]}" ;;
    esac
  } >"$work/$1.yaml"
}

graph server 5 server
ENGRAIS_DDS_REQUIRE_LOOPBACK=1 "$host_bin" --graph "$work/server.yaml" --host sink \
  >"$work/server.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "a secured host with a discovery server: exit $status, not 2"
grep -q "Fast DDS 2.9 cannot secure a discovery server" "$work/server.log" ||
  fail "the refusal does not say why"
echo "ok   a secured host with a discovery server: exit 2, '$(grep -o "DDS-Security with.*server;" "$work/server.log")'"

if ! netns_usable; then
  echo "SKIP: the namespaced runs need root and ip"
  exit 77
fi
netns_create "engpeer$$" "$subnet" sink=1 source=2 || fail "cannot create the namespaces"

# run GRAPH: the checker's host, then the counter's, each in its namespace; the checker's status.
run() {
  local h pid checker=""
  for h in sink source; do
    ip netns exec "engpeer$$-$h" env ENGRAIS_DDS_INTERFACE="$subnet.${address[$h]}" \
      "$host_bin" --graph "$work/$1.yaml" --host "$h" >"$work/$1.$h.log" 2>&1 &
    pid=$!
    pids+=("$pid")
    [ -z "$checker" ] && checker=$pid
  done
  wait "$checker"
  local status=$?
  kill -TERM "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  return $status
}

graph peers 20 "$subnet.1, $subnet.2"
run peers || fail "secured, by discovery_peers across namespaces: the checker failed"
grep -q "OK: received 200 of 200" "$work/peers.sink.log" || fail "not every count"
grep -q "DDS-Security on: identity 'sink'" "$work/peers.sink.log" || fail "sink not secured"
grep -q "interface only: UDPv4 on $subnet.1" "$work/peers.sink.log" || fail "sink not held to its address"
grep -q "simple discovery also by unicast to $subnet.1 $subnet.2" "$work/peers.sink.log" ||
  fail "sink did not take the peers"
echo "ok   secured across namespaces by discovery_peers: 200 of 200"

graph alone 5
run alone && fail "hosts without peers or multicast found each other"
grep -q "with 0 of 200 messages" "$work/alone.sink.log" || fail "without peers: $(tail -n 2 "$work/alone.sink.log")"
echo "ok   the same without discovery_peers: 0 of 200"
echo PASS
