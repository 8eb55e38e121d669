#!/bin/sh
# The installed layout works on its own: install into a scratch prefix, then run the installed
# programs, which must read the launch_cfg/ installed beside them (ENGRAIS_DATA_DIR unset).
# Usage: installed_layout.sh BUILD_DIR PREFIX
set -eu
build=$1
prefix=$2
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
unset ENGRAIS_DATA_DIR
data=$("$prefix/bin/engrais-host" --data-dir)
if [ "$data" != "$prefix/share/engrais" ]; then
  echo "installed engrais-host reads its data from '$data', expected '$prefix/share/engrais'"
  exit 1
fi
"$prefix/bin/engrais-host" --graph "$prefix/share/engrais/launch_cfg/sim.yaml" --check
"$prefix/bin/engrais-sim" --field engrais1 --max-time 3 --out "$prefix/run" >/dev/null
test -s "$prefix/run/summary.json"
# The launcher and the systemd units, which name the prefix they were installed to.
test -x "$prefix/bin/engrais-launch"
grep -q "^ExecStart=$prefix/bin/engrais-host --graph \${ENGRAIS_GRAPH} --host %i" \
  "$prefix/lib/systemd/system/engrais@.service"
grep -q "^Environment=ENGRAIS_GRAPH=$prefix/share/engrais/launch_cfg/robot.yaml" \
  "$prefix/lib/systemd/system/engrais@.service"
grep -q "^Restart=on-failure" "$prefix/lib/systemd/system/engrais@.service"
grep -q "^After=network-online.target" "$prefix/lib/systemd/system/engrais@.service"
grep -q "^ExecStart=.*fast-discovery-server -i 0 -l" \
  "$prefix/lib/systemd/system/engrais-discovery-server.service"
echo "installed layout OK: $prefix"
