#!/usr/bin/env bash
# Set up the reference LAMMPS (cached) and build the plugin in ./build.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
bash "$here/tools/setup-lammps.sh"
# shellcheck disable=SC1091
. "$CACHE/lammps.env"
echo "[build] plugin against $LAMMPS_SOURCE_DIR"
cmake -S "$here" -B "$here/build" -D LAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR" \
  -D LAMMPS_BINARY="$LMP" ${CAPILLARY_CMAKE_ARGS:-} > "$here/build.cmake.log" 2>&1 \
  || { cat "$here/build.cmake.log"; exit 1; }
cmake --build "$here/build" -j "$(nproc)" 2>&1 | grep -E "error|warning|Built target" || true
[ -f "$here/build/capillaryplugin.so" ] || { echo "[build] plugin build failed"; exit 1; }
echo "[build] ready: $here/build/capillaryplugin.so"
