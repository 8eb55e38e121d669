#!/bin/bash
# How long two engrais-host processes take to find each other: over N repetitions, the time
# from starting both hosts of the split demo (launch_cfg/demo.yaml, the checker on `sink`
# expecting one count, the counter on `source`) until the checker has received its first count,
# which it can only do once its reader has matched the counter's writer. The time is the
# checker's own log stamp of that first count less the moment this script started the two
# processes, so it includes starting them (reading the graph, creating the participant).
# Modes, each run N times in turn:
#   simple   simple discovery: unicast to the peers (127.0.0.1 on loopback; the graph's
#            discovery_peers in namespaces)
#   server   a Fast DDS discovery server (fast-discovery-server), started once before the runs
#            as on the robot, where it runs before the boards
#   secure   simple discovery as above with DDS-Security on both hosts (scripts/make-security.sh)
# As root with `ip` each host has a network namespace of its own (veth pairs to a bridge,
# multicast off, tests/support/netns.sh), the server a third one; otherwise everything is on
# loopback. Prints p50 and p99 (linear between ranks) per mode, and the median time until the
# checker's host had created its reader (the part of the figure that is starting the process);
# not a test.
# A host that does not end cleanly (the counter's, stopped with SIGTERM once the checker has its
# count) is counted as aborted.
#   scripts/match_time.sh [-n N] [--loopback] [--modes simple,server,secure] [ENGRAIS_HOST]
#                         [FAST_DISCOVERY_SERVER]
set -u
here=$(cd "$(dirname "$0")" && pwd)
src=$(dirname "$here")
reps=20
mode=auto
modes="simple server secure"
while [ $# -gt 0 ]; do
  case "$1" in
    -n) reps=$2; shift 2 ;;
    --loopback) mode=loopback; shift ;;
    --modes) modes=${2//,/ }; shift 2 ;;
    -h | --help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "match_time.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
host_bin=${1:-$src/build/release/bin/engrais-host}
server_bin=${2:-$(command -v fast-discovery-server)}
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "match_time.sh: -n needs a positive count" >&2; exit 2; }
[ -x "$host_bin" ] || { echo "match_time.sh: no engrais-host at '$host_bin'" >&2; exit 2; }
[ -x "$server_bin" ] || { echo "match_time.sh: no fast-discovery-server" >&2; exit 2; }

# shellcheck source=../tests/support/netns.sh
source "$src/tests/support/netns.sh"
work=$(mktemp -d /tmp/engrais-match-time.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  wait 2>/dev/null
  netns_remove
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
unset ENGRAIS_DDS_SECURITY ROS_DISCOVERY_SERVER ENGRAIS_DDS_LOOPBACK ENGRAIS_DDS_INTERFACE

[ "$mode" = auto ] && { netns_usable && mode=netns || mode=loopback; }
subnet=10.213.81
declare -A address=([sink]=1 [source]=2 [server]=3)
if [ "$mode" = netns ]; then
  netns_create "engmt$$" "$subnet" sink=1 source=2 server=3 || { echo "cannot create namespaces" >&2; exit 1; }
  server_ip=$subnet.3
  port=11811
  peers="discovery_peers: [$subnet.1, $subnet.2]"
  on() { echo "ip netns exec engmt$$-$1 env ENGRAIS_DDS_INTERFACE=$subnet.${address[$1]}"; }
else
  server_ip=127.0.0.1
  port=$((17500 + $$ % 400))
  peers="loopback_only: true"
  on() { echo "env ENGRAIS_DDS_LOOPBACK=1"; }
fi
domain=$((30 + $$ % 150))
bash "$src/scripts/make-security.sh" "$src/launch_cfg/demo.yaml" "$work/sec" "$host_bin" \
  >"$work/make-security.log" 2>&1 || { cat "$work/make-security.log"; exit 1; }
for m in simple server secure; do
  {
    echo "extends: $src/launch_cfg/demo.yaml"
    case $m in
      simple) echo "graph: {domain_id: $domain, $peers}" ;;
      server) echo "graph: {domain_id: $domain, discovery_server: \"$server_ip:$port\"$([ "$mode" = loopback ] && echo ", loopback_only: true")}" ;;
      secure) echo "graph: {domain_id: $domain, $peers}"; echo "security: {directory: $work/sec}" ;;
    esac
    echo "parameters: {checker: {expected: 1, timeout: 20}, counter: {count: 100000, period: 0.01}}"
  } >"$work/$m.yaml"
done

# shellcheck disable=SC2046
$(if [ "$mode" = netns ]; then echo ip netns exec "engmt$$-server"; fi) \
  "$server_bin" -i 0 -l "$server_ip" -p "$port" >"$work/server.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "Server is running" "$work/server.log" && break; sleep 0.1; done
grep -q "Server is running" "$work/server.log" || { cat "$work/server.log"; exit 1; }

# one MODE REP: milliseconds from starting both hosts to the checker's first count.
one() {
  local log="$work/$1.$2.sink.log" start sink source
  start=$(date +%s.%N)
  # shellcheck disable=SC2046
  $(on sink) "$host_bin" --graph "$work/$1.yaml" --host sink >"$log" 2>&1 &
  sink=$!
  # shellcheck disable=SC2046
  $(on source) "$host_bin" --graph "$work/$1.yaml" --host source >"$work/$1.$2.source.log" 2>&1 &
  source=$!
  pids+=("$sink" "$source")
  wait "$sink"
  kill -TERM "$source" 2>/dev/null
  wait "$source" 2>/dev/null
  local source_status=$?
  [ "$source_status" = 0 ] || echo "$1 run $2: the counter's host ended with $source_status" >>"$work/aborted"
  local stamp up
  stamp=$(grep "OK: received 1 of 1" "$log" | sed 's/^\[ *\([0-9.]*\)\].*/\1/')
  up=$(grep -m 1 "importing /demo/count" "$log" | sed 's/^\[ *\([0-9.]*\)\].*/\1/')
  [ -n "$stamp" ] && [ -n "$up" ] || { echo "FAILED"; return; }
  awk -v a="$start" -v b="$stamp" -v u="$up" 'BEGIN { printf "%.1f %.1f\n", (b - a) * 1000, (u - a) * 1000 }'
}

echo "mode: $mode, $reps runs of each"
for m in $modes; do
  for r in $(seq "$reps"); do one "$m" "$r"; done >"$work/$m.ms"
  python3 - "$m" "$work/$m.ms" <<'EOF'
import sys
name, path = sys.argv[1], sys.argv[2]
lines = [l.split() for l in open(path)]
failed = sum(1 for l in lines if l == ["FAILED"])
runs = [tuple(map(float, l)) for l in lines if l != ["FAILED"]]
def q(values, p):
    v = sorted(values)
    if not v:
        return float("nan")
    at = p * (len(v) - 1)
    lo = int(at)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (at - lo)
first = [r[0] for r in runs]
up = [r[1] for r in runs]
print("%-7s %3d runs, %d failed: first sample p50 %7.1f ms, p99 %7.1f ms, min %7.1f, max %7.1f;"
      " reader created p50 %6.1f ms" % (name, len(runs), failed, q(first, 0.5), q(first, 0.99),
      min(first, default=float("nan")), max(first, default=float("nan")), q(up, 0.5)))
EOF
done
if [ -s "$work/aborted" ]; then
  echo "hosts that did not end cleanly: $(wc -l <"$work/aborted")"
  cat "$work/aborted"
else
  echo "every host ended cleanly"
fi
