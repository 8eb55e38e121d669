#!/usr/bin/env bash
# Installs every Debian package Engrais needs to build, test and benchmark.
# Idempotent: when everything is present it only runs dpkg-query and exits in well under a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  libeigen3-dev libpcl-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfuzzylite-dev libboost-graph-dev libcli11-dev
  libboost-dev libjsoncpp-dev zlib1g-dev
  clang-14 libclang-rt-14-dev  # libFuzzer for scripts/fuzz.sh (the runtime is only recommended)
  clang-format-14  # scripts/check-format.sh, run by CI
  faketime  # test-only: a host with a skewed clock (tests/composition/split_navigation.sh)
  cyclonedds-dev cyclonedds-tools  # test-only: the Cyclone DDS interop test (tests/interop)
  openssl  # scripts/make-security.sh (DDS-Security certificates, signed governance/permissions)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Test-only: Node and npm for the tests against the Foxglove and MCAP client libraries. Checked by
# command, not by package, so a Node installed some other way is left alone.
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm client libraries of tests/node, exactly as locked; skipped when already installed.
node_dir="$(cd "$(dirname "$0")/.." && pwd)/tests/node"
if [ ! -f "$node_dir/node_modules/.package-lock.json" ] ||
   [ "$node_dir/package-lock.json" -nt "$node_dir/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in tests/node (test-only client libraries)"
  (cd "$node_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
