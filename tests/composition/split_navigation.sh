#!/bin/bash
# The navigation graph split as on the robot (launch_cfg/sim_split.yaml: the simulated field, rasp4,
# rasp3 and central), one engrais-host process per host, on the steady clock over Fast DDS with a
# discovery server on central. The robot must drive its first lane and the headland turn into the
# next one with no crop crushed, judged from the simulator's truth (summary.json and the true
# trajectory the field host writes when the run ends).
#
# As root with `ip` available, each host runs in a network namespace of its own, joined by veth
# pairs to a bridge that lives in one more namespace, with multicast off on every link; each
# participant is held to its namespace's address (ENGRAIS_DDS_INTERFACE) and the discovery server
# listens in central's namespace. No interface is created outside these namespaces, so no packet
# of the test reaches this machine's own network stack, and the trap removes them whatever
# happens. Otherwise the hosts run as separate processes restricted to loopback.
#
# With `outage=SECONDS[@STATE]` (network namespaces only), central's link is cut for that long
# 1 s after the FSM enters STATE (Forward): the wheels must stop, and the mission go on by itself
# (with Forward, the run ends at the lane's end and the truth must show the robot stopped in it).
#
# With `secure`, every host runs with DDS-Security (scripts/make-security.sh on the graph) without
# the discovery server, which Fast DDS 2.9 cannot secure: in the namespaces the hosts find each
# other by the graph's discovery_peers (the four addresses), on loopback by themselves.
#
# With `skew`, rasp4's clock runs 2 s behind the others and rasp3's 2 s ahead (libfaketime): the
# run must pass all the same, and central must warn about both clocks with the offsets measured.
#
#   split_navigation.sh ENGRAIS_HOST FAST_DISCOVERY_SERVER SOURCE_DIR WORK_DIR [auto|netns|loopback]
#                       [skew|secure|outage=SECONDS[@STATE]]
set -u
host_bin=$1
server_bin=$2
src=$3
work=$4
mode=${5:-auto}
variant=${6:-}
skew=""
secure=""
paused=""
outage=""
case "$variant" in
  "" | plain) ;;
  skew) skew=skew ;;
  secure) secure=secure ;;
  operator=*) paused=${variant#operator=} ;;
  outage=*)
    outage=${variant#outage=}
    outage_after=Forward
    case "$outage" in *@*) outage_after=${outage#*@}; outage=${outage%@*} ;; esac
    ;;
  *) echo "unknown variant '$variant' (skew, secure or outage=SECONDS)"; exit 2 ;;
esac
declare -A clock_of=([field]="" [rasp4]="" [rasp3]="" [central]="")
if [ "$skew" = skew ]; then
  # The library itself rather than the faketime program, which would stand between this script
  # and the host as a parent process. Only the real-time clock is moved, as a board without a
  # real-time clock or NTP has it wrong.
  faketime_lib=$(ls /usr/lib/*/faketime/libfaketimeMT.so.1 2>/dev/null | head -n 1)
  [ -n "$faketime_lib" ] || { echo "SKIP: libfaketime is not installed"; exit 77; }
  clock_of[rasp4]="LD_PRELOAD=$faketime_lib FAKETIME=-2s FAKETIME_DONT_FAKE_MONOTONIC=1"
  clock_of[rasp3]="LD_PRELOAD=$faketime_lib FAKETIME=+2s FAKETIME_DONT_FAKE_MONOTONIC=1"
fi

hosts=(central rasp4 rasp3 field)  # started in this order: the field, which moves, last
declare -A address=([field]=1 [rasp4]=2 [rasp3]=3 [central]=4)
subnet=10.213.77
port=11811
id="eng$$"
namespaces=()
pids=()

# Alive and not a zombie waiting to be reaped (kill -0 succeeds on one).
alive() { [ -e "/proc/$1" ] && ! grep -q '^State:.*Z' "/proc/$1/status" 2>/dev/null; }

cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for _ in $(seq 50); do
    living=0
    for pid in "${pids[@]}"; do alive "$pid" && living=1; done
    [ $living = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
  wait 2>/dev/null
  for ns in "${namespaces[@]}"; do ip netns delete "$ns" 2>/dev/null; done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "FAIL: $*"
  for h in "${hosts[@]}"; do
    [ -f "$work/$h.log" ] && { echo "--- $h.log (last 40 lines)"; tail -n 40 "$work/$h.log"; }
  done
  exit 1
}

[ -n "$paused" ] && mode=loopback
if [ "$mode" = auto ]; then
  mode=loopback
  if [ "$(id -u)" = 0 ] && command -v ip >/dev/null && ip netns add "$id-probe" 2>/dev/null; then
    ip netns delete "$id-probe"
    mode=netns
  fi
fi
echo "mode: $mode"
if [ -n "$outage" ] && [ "$mode" != netns ]; then
  echo "SKIP: a link outage is cut in network namespaces (needs root and ip)"
  exit 77
fi

rm -rf "$work"
mkdir -p "$work/out"

# Not domain 0 in the namespaces either: the discovery server's own data port is domain 0's, and
# central's participant, on the same address, would take the same port and hear nothing.
domain=1
if [ "$mode" = netns ]; then
  # The hub holds the bridge; each host's namespace holds its end of a veth pair, eth0.
  hub="$id-hub"
  ip netns add "$hub" || fail "cannot create namespace $hub"
  namespaces+=("$hub")
  ip -n "$hub" link add br0 type bridge || fail "cannot create the bridge"
  ip -n "$hub" link set br0 multicast off up
  for h in "${hosts[@]}"; do
    ns="$id-$h"
    ip netns add "$ns" || fail "cannot create namespace $ns"
    namespaces+=("$ns")
    ip -n "$hub" link add "p$h" type veth peer name eth0 netns "$ns" || fail "veth for $h"
    ip -n "$hub" link set "p$h" master br0 multicast off up
    ip -n "$ns" addr add "$subnet.${address[$h]}/24" dev eth0
    ip -n "$ns" link set eth0 multicast off up
    ip -n "$ns" link set lo up
  done
  server_ip="$subnet.${address[central]}"
  in_ns() { ns_cmd=(ip netns exec "$id-$1"); }
  peers=""
  [ -n "$secure" ] && peers=", discovery_peers: [$subnet.1, $subnet.2, $subnet.3, $subnet.4]"
  dds_env() { echo "ENGRAIS_DDS_INTERFACE=$subnet.${address[$1]}"; }
else
  # A domain of its own, held by a lock as the integration tests do, and a port derived from it.
  for d in $(seq 20 232); do
    exec 9>"/tmp/engrais_dds_domain_$d.lock"
    if flock -n 9; then domain=$d; break; fi
  done
  [ "$domain" -gt 1 ] || fail "no free DDS domain"
  port=$((17000 + domain))
  server_ip=127.0.0.1
  in_ns() { ns_cmd=(); }
  peers=""
  dds_env() { echo "ENGRAIS_DDS_LOOPBACK=1 ENGRAIS_DDS_REQUIRE_LOOPBACK=1"; }
fi

# The split simulation as shipped, on a short field: two lanes of 1.5 m rows 0.9 m apart; the run
# ends once navigation has turned into the second lane (it then drives it backward). With an
# outage in the lane it ends at the lane's end, where the turn begins.
end_states="[Backward, End, Lost]"
lane_outage=""
if [ -n "$outage" ] && [ "$outage_after" = Forward ]; then
  end_states="[LeftTurnBegin, End, Lost]"
  lane_outage=$outage
fi
cat >"$work/graph.yaml" <<EOF
extends: $src/launch_cfg/sim_split.yaml
graph: {domain_id: $domain$peers}
parameters:
  field: {field: $src/tests/composition/data/short_field.csv}
  referee: {output_dir: $work/out, lanes: 1, end_states: $end_states}
  fsm: {fsm: {lanes: 2}}
EOF
if [ -n "$secure" ]; then
  echo "security: {directory: $work/sec}" >>"$work/graph.yaml"
  bash "$src/scripts/make-security.sh" "$work/graph.yaml" "$work/sec" "$host_bin" ||
    fail "make-security.sh"
fi

# Each process is started as one simple command, so that $! is its own pid (ip netns exec and env
# exec what they run): the signals below reach it, and nothing outlives the trap.
discovery=(--discovery-server "$server_ip:$port")
if [ -n "$secure$paused" ]; then
  discovery=()
else
  in_ns central
  "${ns_cmd[@]}" "$server_bin" -i 0 -l "$server_ip" -p "$port" >"$work/server.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do grep -q "Server is running" "$work/server.log" && break; sleep 0.1; done
  grep -q "Server is running" "$work/server.log" || fail "discovery server: $(cat "$work/server.log")"
fi

start=$(date +%s.%N)
declare -A pid_of
for h in "${hosts[@]}"; do
  # shellcheck disable=SC2046
  in_ns "$h"
  "${ns_cmd[@]}" env -u ROS_DISCOVERY_SERVER -u ENGRAIS_DDS_LOOPBACK -u ENGRAIS_DDS_INTERFACE \
    -u ENGRAIS_DDS_REQUIRE_LOOPBACK $(dds_env "$h") ${clock_of[$h]} "$host_bin" --graph "$work/graph.yaml" \
    --host "$h" "${discovery[@]}" >"$work/$h.log" 2>&1 &
  pid_of[$h]=$!
  pids+=($!)
done

if [ -n "$paused" ]; then
  # Both lidar boards stopped (SIGSTOP) for $paused s, 1 s into the first lane: central's line
  # sets are silent past operator_resume_after, so the robot must wait, then go on when an
  # operator's automatic-mode command comes from a Cyclone DDS participant (a ROS 2 tool).
  [ -x "${CYCLONE_INTEROP:-}" ] || fail "operator= needs CYCLONE_INTEROP (tests/interop)"
  (
    for _ in $(seq 600); do grep -q -- "-> Forward" "$work/central.log" && break; sleep 0.1; done
    sleep 1
    kill -STOP "${pid_of[rasp4]}" "${pid_of[rasp3]}"
    echo "paused $(date +%s.%N)"
    sleep "$paused"
    kill -CONT "${pid_of[rasp4]}" "${pid_of[rasp3]}"
    echo "continued $(date +%s.%N)"
    sleep 5
    echo "operator $(date +%s.%N)"
    CYCLONEDDS_URI="file://$src/tests/interop/cyclone_loopback.xml" "$CYCLONE_INTEROP" mode "$domain" 1 20
  ) >"$work/operator.log" 2>&1 &
  pids+=($!)
fi
if [ -n "$outage" ]; then
  # Central's link goes down on the bridge 1 s after the FSM enters $outage_after, for $outage s.
  (
    for _ in $(seq 600); do grep -q -- "-> $outage_after" "$work/central.log" && break; sleep 0.1; done
    sleep 1
    echo "down $(date +%s.%N)"
    ip -n "$hub" link set "pcentral" down
    sleep "$outage"
    ip -n "$hub" link set "pcentral" up
    echo "up $(date +%s.%N)"
  ) >"$work/outage.log" 2>&1 &
  pids+=($!)
fi

# The field host ends the run by itself; 120 s is twice what the run takes.
field_status=timeout
deadline=$(($(date +%s) + 120))
while [ "$(date +%s)" -lt "$deadline" ]; do
  if ! alive "${pid_of[field]}"; then
    wait "${pid_of[field]}"
    field_status=$?
    break
  fi
  for h in central rasp4 rasp3; do
    alive "${pid_of[$h]}" || fail "host $h ended during the run"
  done
  sleep 0.1
done
end=$(date +%s.%N)
[ "$field_status" = 0 ] || fail "field host: $field_status"
echo "run: $(awk "BEGIN {printf \"%.1f\", $end - $start}") s wall"

for h in central rasp4 rasp3; do
  alive "${pid_of[$h]}" || fail "host $h ended before it was stopped"
done

summary="$work/out/summary.json"
[ -f "$summary" ] || fail "no summary.json"
cat "$summary"
python3 - "$summary" "$work/out/trajectory.csv" "$lane_outage" <<'EOF' || fail "the run does not pass"
import csv, json, sys
s = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
outage = float(sys.argv[3]) if sys.argv[3] else None
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
check(s["crops_crushed"] == 0, "no crop crushed (%d)" % s["crops_crushed"])
check(s["lanes"][0], "the first lane driven end to end")
if outage is None:
    check(s["notes"]["final_state"] == "Backward",
          "turned into the next lane (%s)" % s["notes"]["final_state"])
    last = rows[-1]
    y = float(last["y"])
    check(0.7 < y < 1.1, "the true pose ends in the second lane, centre y = 0.9 (y = %.3f)" % y)
else:
    check(s["notes"]["final_state"] == "LeftTurnBegin",
          "went on to the lane's end and began the turn (%s)" % s["notes"]["final_state"])
    # The wheels stopped in the lane for the outage (less the half second before the simulated
    # wheels stop, and some slack): the longest stretch without 1 cm of true motion, in the rows.
    longest, ref = 0.0, None
    for r in rows:
        t, x, y = float(r["t"]), float(r["x"]), float(r["y"])
        if ref and abs(x - ref[1]) < 0.01 and abs(y - ref[2]) < 0.01 and 0.1 < x < 1.4:
            longest = max(longest, t - ref[0])
        else:
            ref = (t, x, y)
    check(longest >= outage - 1.0,
          "stopped in the lane for %.2f s of the %.1f s outage" % (longest, outage))
sys.exit(0 if ok else 1)
EOF

if [ "$mode" = netns ]; then
  # Every engrais host a host discovered announced addresses of the test's subnet only (the
  # discovery server answers central, in its own namespace, on 127.0.0.1).
  for h in central rasp4 rasp3 field; do
    grep "discovered participant 'engrais/" "$work/$h.log" | grep -o "UDPv4:\[[0-9.]*\]" |
      sort -u | grep -v "UDPv4:\[$subnet\." && fail "$h discovered a locator outside $subnet.0/24"
    [ "$(grep -c "discovered participant 'engrais/" "$work/$h.log")" -ge 1 ] ||
      fail "$h discovered no host"
  done
  grep -q "interface only: UDPv4 on $subnet.4" "$work/central.log" || fail "central not restricted"
fi
if [ -n "$outage" ]; then
  grep -q "no wheel command for .*the wheels stop" "$work/field.log" || fail "the wheels never stopped"
  # A cut shorter than a second may end before the FSM's lidar_silence_timeout (0.5 s) does.
  if awk "BEGIN {exit !($outage >= 1)}"; then
    grep -q "line sets again" "$work/central.log" || fail "central did not see line sets return"
  fi
fi
if [ -n "$paused" ]; then
  grep -q "stopped until the operator resumes" "$work/central.log" || fail "central did not wait"
  grep -q "resumed by the operator" "$work/central.log" || fail "the operator did not resume it"
fi
if [ -n "$secure" ]; then
  for h in central rasp4 rasp3 field; do
    grep -q "DDS-Security on: identity '$h'" "$work/$h.log" || fail "$h not secured"
  done
fi
if [ "$skew" = skew ]; then
  # Central measured both boards' clocks and said so with the offset.
  grep -E "WARN  dds: the clock of 'engrais/[^']*/rasp4' is (1\.9|2\.0)[0-9]* s behind" \
    "$work/central.log" || fail "central did not warn about rasp4's clock"
  grep -E "WARN  dds: the clock of 'engrais/[^']*/rasp3' is (1\.9|2\.0)[0-9]* s ahead of" \
    "$work/central.log" || fail "central did not warn about rasp3's clock"
fi
# Each split host stops cleanly on SIGTERM (a shell starts background jobs with SIGINT ignored).
for h in central rasp4 rasp3; do kill -TERM "${pid_of[$h]}"; done
for h in central rasp4 rasp3; do
  for _ in $(seq 100); do alive "${pid_of[$h]}" || break; sleep 0.1; done
  alive "${pid_of[$h]}" && fail "host $h still running 10 s after SIGTERM"
  wait "${pid_of[$h]}"
  status=$?
  [ "$status" = 0 ] || fail "host $h after SIGTERM: exit $status"
done
# The hops' latency as each host measured it (writer's source stamp to reception; one kernel
# clock for every namespace): figures to read, not to test.
grep -h "hop delay of" "$work"/*.log | sed 's/.*hop delay of/hop delay of/'
echo "PASS ($mode)"
