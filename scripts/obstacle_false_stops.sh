#!/bin/sh
# Obstacle stops on the four paper fields, which hold no obstacle: every stop counted is a false
# stop (weeds or crops taken for an obstacle). One engrais-sim run per field, algorithm and seed;
# prints each run's count and the total.
#   scripts/obstacle_false_stops.sh [SEEDS] [ALGORITHMS]     (defaults: 3 and rgop)
#   scripts/obstacle_false_stops.sh 5 rgop,rgoppn,pearl
set -eu
bin=${ENGRAIS_BIN:-build/release/bin}
seeds=${1:-3}
algorithms=${2:-rgop}
case "$seeds" in '' | *[!0-9]*) echo "SEEDS must be a whole number, got '$seeds'" >&2; exit 2 ;; esac
[ -x "$bin/engrais-sim" ] || { echo "no $bin/engrais-sim: build first (or set ENGRAIS_BIN)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
total=0
runs=0
failed=0
for algorithm in $(echo "$algorithms" | tr ',' ' '); do
  for field in engrais1 engrais2 engrais3 engrais4; do
    seed=1
    while [ "$seed" -le "$seeds" ]; do
      dir="$out/$algorithm-$field-$seed"
      nice -n 10 "$bin/engrais-sim" --field "$field" --algorithm "$algorithm" --seed "$seed" \
        --out "$dir" >/dev/null 2>&1 || { echo "engrais-sim failed: $field $algorithm $seed" >&2; exit 1; }
      stops=$(sed -n 's/.*"obstacle_stops": \([0-9.e+]*\).*/\1/p' "$dir/summary.json")
      success=$(sed -n 's/.*"success": \([a-z]*\).*/\1/p' "$dir/summary.json")
      stops=${stops%.*}
      echo "$field $algorithm seed $seed: $stops obstacle stops, success $success"
      total=$((total + stops))
      runs=$((runs + 1))
      [ "$success" = true ] || failed=$((failed + 1))
      seed=$((seed + 1))
    done
  done
done
echo "false stops: $total over $runs runs ($failed runs failed)"
