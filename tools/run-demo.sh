#!/usr/bin/env bash
# The main job: build everything if needed, run the two-particle bridge example,
# and leave its data, log and plot in examples/two-particle/out/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
echo "== [1/3] LAMMPS and the plugin"
bash "$here/tools/build.sh"
# shellcheck disable=SC1091
. "$CACHE/lammps.env"
out="$here/examples/two-particle/out"
mkdir -p "$out"
echo "== [2/3] two particles pulled apart through a water bridge"
(cd "$out" && OMP_NUM_THREADS=1 "$LMP" -in ../in.bridge -var plugin "$here/build/capillaryplugin.so" \
   -log log.lammps > screen.txt) || { tail -20 "$out/screen.txt"; exit 1; }
echo "== [3/3] force against gap"
(cd "$out" && /usr/bin/python3 ../plot_bridge.py bridge.dat bridge.png)
echo "results: $out/bridge.dat, $out/bridge.png, $out/log.lammps"
