#!/usr/bin/env bash
# The test command: build LAMMPS (cached), the plugin, a LAMMPS with CAPILLARY
# compiled in (cached), then run every test with ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps-env.sh"
echo "== LAMMPS $LAMMPS_VERSION and the plugin"
bash "$here/tools/build.sh"
echo "== LAMMPS with CAPILLARY compiled in"
lmp_in=$(bash "$here/tools/build-compiled-in.sh" | tail -1)
cmake -S "$here" -B "$PLUGIN_BUILD" -D CAPILLARY_COMPILED_IN_LMP="$lmp_in" > /dev/null
echo "== tests"
cd "$PLUGIN_BUILD" && ctest --output-on-failure -j "$(nproc)" ${CTEST_ARGS:-}
