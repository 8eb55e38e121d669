# Sourced by the DDS process tests (tests/composition/security_test.sh, tests/interop/
# cyclone_test.sh) after setting `work`: the processes they start (append each pid to `pids`)
# are stopped whatever happens, `fail` prints the logs of $work, and `take_domain` sets `domain`
# to a DDS domain of this run's own, held by a lock on a file named after it as the integration
# tests do, so that concurrent tests never share one.
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log; do echo "--- $f (last 15 lines)"; tail -n 15 "$f"; done
  exit 1
}
take_domain() {
  domain=0
  for d in $(seq 20 232); do
    exec 9>"/tmp/engrais_dds_domain_$d.lock"
    if flock -n 9; then domain=$d; break; fi
  done
  [ "$domain" -gt 0 ] || fail "no free DDS domain"
}
