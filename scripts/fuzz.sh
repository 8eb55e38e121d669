#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`, clang-14, build/fuzz) and runs each for SECONDS
# (default 60), one after the other, on a scratch corpus seeded from fuzz/corpus/<target>.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: cola_b ezwheel graph field_csv)
# Without clang-14 it says so and exits 0, so that CI on a machine without it stays green.
# New inputs the fuzzer finds stay in build/fuzz/corpus/<target> and the whole output in
# build/fuzz/<target>.log; a crash leaves its input as build/fuzz/crash-* and the script exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(cola_b ezwheel graph field_csv)
if ! command -v clang++-14 >/dev/null; then
  echo "fuzz: clang++-14 not found (apt-get install clang-14 libclang-rt-14-dev); skipped"
  exit 0
fi
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
status=0
for t in "${targets[@]}"; do
  work="build/fuzz/corpus/$t"
  mkdir -p "$work"
  echo "fuzz: $t for $seconds s"
  log="build/fuzz/$t.log"
  if ! (cd build/fuzz && ASAN_OPTIONS=detect_leaks=1 "bin/fuzz_$t" -max_total_time="$seconds" \
          -print_final_stats=1 "corpus/$t" "../../fuzz/corpus/$t") >"$log" 2>&1; then
    status=1
    tail -n 40 "$log"
  fi
  # The last coverage line (cov: edges, ft: features) and the execution count.
  grep -E "^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE|INITED)" "$log" | tail -n 1 || true
  grep -E "^stat::number_of_executed_units" "$log" || true
done
exit "$status"
