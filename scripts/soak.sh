#!/bin/sh
# Soak: one long simulated drive (engrais-sim, the shipped simulation graph) with the process's
# resident memory sampled as it runs; prints every sample (wall s, simulated s, RSS kB) and the
# first and last, so that growth shows, and the graph's queues (engrais-sim --queue-report: the
# executor's queued deliveries with their peak and slots, its timers, DDS history depths) at the
# first report after the start and at the end. The field is written here: ROWS rows 1.5 m apart and
# LENGTH m long, a crop every 0.3 m, driven lane after lane; 29 lanes of 100 m take longer than
# 2 h, so the run ends at SIM_SECONDS and its FAILURE line then says only that lanes were left.
# Not in CTest: a 2 h drive takes minutes of CPU.
#   scripts/soak.sh [SIM_SECONDS] [SAMPLE_SECONDS]     (defaults: 7200 and 5)
# Environment: ENGRAIS_BIN (default build/release/bin), ROWS (30), LENGTH (100), QUEUE_EVERY
# (simulated seconds between queue reports, 60), OUT (a temporary folder, removed at the end
# unless given).
set -eu
bin=${ENGRAIS_BIN:-build/release/bin}
sim_seconds=${1:-7200}
sample=${2:-5}
rows=${ROWS:-30}
length=${LENGTH:-100}
queue_every=${QUEUE_EVERY:-60}
for v in "$sim_seconds" "$sample" "$rows" "$length" "$queue_every"; do
  case "$v" in '' | *[!0-9]*) echo "soak.sh: whole numbers expected, got '$v'" >&2; exit 2 ;; esac
done
[ "$sample" -ge 1 ] || { echo "soak.sh: SAMPLE_SECONDS must be at least 1" >&2; exit 2; }
[ "$queue_every" -ge 1 ] || { echo "soak.sh: QUEUE_EVERY must be at least 1" >&2; exit 2; }
[ "$rows" -ge 2 ] || { echo "soak.sh: ROWS must be at least 2" >&2; exit 2; }
[ -x "$bin/engrais-sim" ] || { echo "no $bin/engrais-sim: build first (or set ENGRAIS_BIN)" >&2; exit 2; }
if [ -n "${OUT:-}" ]; then
  out=$OUT
  mkdir -p "$out"
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
field="$out/soak_field.csv"
awk -v rows="$rows" -v len="$length" 'BEGIN {
  print "x,y,kind,radius"
  for (r = 0; r < rows; ++r)
    for (x = 0; x <= len + 1e-9; x += 0.3) printf "%.2f,%.2f,crop,0.02\n", x, -0.75 + 1.5 * r
}' > "$field"
lanes=$((rows - 1))
nice -n 10 "$bin/engrais-sim" --field "$field" --lanes "$lanes" --max-time "$sim_seconds" -v \
  --queue-report "$queue_every" --out "$out/run" > "$out/log.txt" 2>&1 &
pid=$!
start=$(date +%s)
echo "wall_s sim_s rss_kB"
first=""
last=""
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  # The log's last time stamp ("[   123.450000] ...") is how far the virtual clock has got.
  simt=$(grep -o '^\[ *[0-9.]*\]' "$out/log.txt" 2>/dev/null | tail -1 | tr -d '[] ' || true)
  if [ -n "$rss" ]; then
    line="$(($(date +%s) - start)) ${simt:-0} $rss"
    echo "$line"
    # The first sample once the graph runs (before, the process is still loading).
    [ -n "$first" ] || [ "${simt:-0}" = 0 ] || first=$line
    last=$line
  fi
  sleep "$sample"
done
rc=0
wait "$pid" || rc=$?
echo "first sample: $first"
echo "last sample:  $last"
# The report at t = 0 is before any message; the second is the first of the running graph.
echo "queues after ${queue_every} s: $(grep ' queues: ' "$out/log.txt" | sed -n 2p | sed 's/^.* queues: //')"
grep -E 'queues at end' "$out/log.txt" || true
grep -E 'SUCCESS|FAILURE|lanes driven' "$out/log.txt" || true
echo "engrais-sim exit code $rc"
exit "$rc"
