#!/usr/bin/env bash
# Set up the selected LAMMPS (cached; LAMMPS_VERSION=2026|2025|2021) and build the plugin
# against it in build/ (build-<version>/ for versions other than the default).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
bash "$here/tools/lammps/setup-lammps.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
echo "[build] plugin against $LAMMPS_SOURCE_DIR ($LAMMPS_VERSION_STRING) in $PLUGIN_BUILD"
cmake -S "$here" -B "$PLUGIN_BUILD" -D LAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR" \
  -D LAMMPS_BINARY="$LMP" ${CAPILLARY_CMAKE_ARGS:-} > "$PLUGIN_BUILD.cmake.log" 2>&1 \
  || { cat "$PLUGIN_BUILD.cmake.log"; exit 1; }
cmake --build "$PLUGIN_BUILD" -j "$(capillary_cores)" 2>&1 | grep -E "error|warning|Built target" || true
[ -f "$PLUGIN_BUILD/capillaryplugin.so" ] || { echo "[build] plugin build failed"; exit 1; }
echo "[build] ready: $PLUGIN_BUILD/capillaryplugin.so"
