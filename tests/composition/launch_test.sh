#!/bin/bash
# engrais-launch: bad input is exit 2 with a message; the demo graph's two hosts run as two
# processes with prefixed output, the checker gets every count, and SIGTERM stops them all.
# Every participant is held to loopback, on a DDS domain of its own.
#   launch_test.sh ENGRAIS_LAUNCH SOURCE_DIR WORK_DIR
set -u
launch=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
launcher=""
cleanup() {
  [ -n "$launcher" ] && kill -KILL "$launcher" 2>/dev/null
  wait 2>/dev/null
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  [ -f "$work/out.log" ] && tail -n 40 "$work/out.log"
  exit 1
}
expect_2() {
  local needle=$1
  shift
  "$launch" "$@" >"$work/bad.log" 2>&1
  local code=$?
  [ $code = 2 ] || fail "exit $code, not 2, for: $* ($(cat "$work/bad.log"))"
  grep -qF -- "$needle" "$work/bad.log" || fail "no '$needle' for: $*: $(cat "$work/bad.log")"
}
expect_2 "--graph is required"
expect_2 "unknown option '--hots'" --graph "$src/launch_cfg/demo.yaml" --hots sink
expect_2 "'tractor' is not a host of" --graph "$src/launch_cfg/demo.yaml" --hosts sink,tractor
expect_2 "cannot open graph file" --graph "$work/nowhere.yaml"
expect_2 "declares no hosts" --graph "$src/launch_cfg/sim.yaml"

for d in $(seq 20 232); do
  exec 9>"/tmp/engrais_dds_domain_$d.lock"
  if flock -n 9; then domain=$d; break; fi
done
[ -n "${domain:-}" ] || fail "no free DDS domain"
printf 'extends: %s/launch_cfg/demo.yaml\ngraph: {domain_id: %s}\n' "$src" "$domain" >"$work/demo.yaml"
env -u ROS_DISCOVERY_SERVER ENGRAIS_DDS_LOOPBACK=1 ENGRAIS_DDS_REQUIRE_LOOPBACK=1 \
  "$launch" --graph "$work/demo.yaml" --hosts sink,source >"$work/out.log" 2>&1 &
launcher=$!
for _ in $(seq 300); do
  grep -q "OK: received 200 of 200" "$work/out.log" && break
  sleep 0.1
done
grep -q "^\[sink  \] .*OK: received 200 of 200 messages in order" "$work/out.log" ||
  fail "the sink's prefixed result is missing"
grep -q "^\[source\] .*sent 200 messages" "$work/out.log" || fail "the source's line is missing"
grep -q "engrais-launch: sink ended (exit 0)" "$work/out.log" || sleep 1
kill -0 "$launcher" 2>/dev/null || fail "the launcher ended while the source still runs"
kill -TERM "$launcher"
for _ in $(seq 100); do kill -0 "$launcher" 2>/dev/null || break; sleep 0.1; done
kill -0 "$launcher" 2>/dev/null && fail "the launcher still runs 10 s after SIGTERM"
wait "$launcher"
code=$?
launcher=""
[ $code = 0 ] || fail "launcher exit $code after SIGTERM"
grep -q "engrais-launch: source ended (exit 0)" "$work/out.log" || fail "the source did not stop"
pgrep -f "$work/demo.yaml" >/dev/null && fail "a host outlived the launcher"
echo PASS
