#!/bin/bash
# DDS-Security on the split demo (launch_cfg/demo.yaml, the counter on `source`, the checker on
# `sink`), with the files of scripts/make-security.sh made into the test's own folder:
#   1. both hosts secured: the checker receives all 200 counts in order;
#   2. a sink without security beside a secured source receives nothing (cannot read);
#   3. a source without security beside a secured sink delivers nothing (cannot write);
#   4. the two hosts swapped (the counter on `sink`, whose permissions only let it subscribe to
#      /demo/count, the checker on `source`, which may only publish it): Fast DDS refuses both
#      endpoints, so access control follows the graph and not only the certificate.
# Every participant is restricted to loopback, each run has a DDS domain of its own.
#   security_test.sh ENGRAIS_HOST SOURCE_DIR WORK_DIR
set -u
host_bin=$1
src=$2
work=$3
# shellcheck source=../support/dds_processes.sh
source "$src/tests/support/dds_processes.sh"

rm -rf "$work"
mkdir -p "$work"
bash "$src/scripts/make-security.sh" "$src/launch_cfg/demo.yaml" "$work/sec" "$host_bin" ||
  fail "make-security.sh"
for f in ca.cert.pem governance.p7s source.cert.pem source.key.pem source.permissions.p7s \
  sink.cert.pem sink.key.pem sink.permissions.p7s; do
  [ -s "$work/sec/$f" ] || fail "make-security.sh made no $f"
done
grep -q "<topic>rt/demo/count</topic>" "$work/sec/source.permissions.xml" || fail "permissions"

take_domain

# graph NAME SECURE [SWAPPED]: the demo on this test's domain, with or without security.
graph() {
  {
    echo "extends: $src/launch_cfg/demo.yaml"
    echo "graph: {domain_id: $domain, loopback_only: true}"
    [ "$2" = secure ] && echo "security: {directory: $work/sec}"
    echo "parameters: {checker: {timeout: $3}}"
    [ "${4:-}" = swapped ] && echo "place: {counter: sink, checker: source}"
  } >"$work/$1.yaml"
}

# run SOURCE_GRAPH SINK_GRAPH [swapped]: the checker's host first, then the counter's; returns
# the checker's exit code.
run() {
  local sink_host=sink source_host=source
  [ "${3:-}" = swapped ] && sink_host=source source_host=sink
  env -u ENGRAIS_DDS_SECURITY ENGRAIS_DDS_REQUIRE_LOOPBACK=1 "$host_bin" --graph "$work/$2.yaml" \
    --host "$sink_host" >"$work/$2.sink.log" 2>&1 &
  local checker=$!
  pids+=($checker)
  env -u ENGRAIS_DDS_SECURITY ENGRAIS_DDS_REQUIRE_LOOPBACK=1 "$host_bin" --graph "$work/$1.yaml" \
    --host "$source_host" >"$work/$1.source.log" 2>&1 &
  local counter=$!
  pids+=($counter)
  wait "$checker"
  local status=$?
  kill -TERM "$counter" 2>/dev/null
  wait "$counter" 2>/dev/null
  return $status
}

graph secure secure 20
graph plain plain 5
graph secure_short secure 5
graph swapped secure 5 swapped

run secure secure || fail "secured split demo: the checker failed"
grep -q "OK: received 200 of 200" "$work/secure.sink.log" || fail "secured: not every count"
grep -q "DDS-Security on: identity 'sink'" "$work/secure.sink.log" || fail "sink not secured"
echo "ok   both secured: 200 of 200 in order"

run secure_short plain && fail "an unsecured sink read a secured source"
grep -q "with 0 of 200 messages" "$work/plain.sink.log" || fail "unsecured sink: $(tail -n 2 "$work/plain.sink.log")"
echo "ok   unsecured reader: 0 of 200"

run plain secure_short && fail "a secured sink took counts from an unsecured source"
grep -q "with 0 of 200 messages" "$work/secure_short.sink.log" || fail "unsecured source"
echo "ok   unsecured writer: 0 of 200 delivered"

# Fast DDS refuses to create the endpoints that the permissions do not grant.
run swapped swapped swapped && fail "hosts used topics their permissions do not grant"
grep -q "cannot create a writer for /demo/count" "$work/swapped.source.log" ||
  fail "the counter on 'sink' could create its writer"
grep -q "cannot create a reader for /demo/count" "$work/swapped.sink.log" ||
  fail "the checker on 'source' could create its reader"
echo "ok   swapped hosts: neither a writer on 'sink' nor a reader on 'source' is allowed"
# A security folder without this host's files is bad input, named.
mkdir -p "$work/empty"
printf 'extends: %s\nsecurity: {directory: %s}\n' "$src/launch_cfg/demo.yaml" "$work/empty" \
  >"$work/missing.yaml"
"$host_bin" --graph "$work/missing.yaml" --host sink >"$work/missing.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "a missing security file: exit $status, not 2"
grep -q "ca.cert.pem does not exist" "$work/missing.log" || fail "missing file not named"
echo "ok   a folder without the files: exit 2, '$(head -c 120 "$work/missing.log")'"
echo PASS
