#!/usr/bin/env bash
# The test command: build LAMMPS (cached), the plugin, a LAMMPS with CAPILLARY
# compiled in (cached), then run every test with ctest.
#   CAPILLARY_COMPILED_IN=0: no compiled-in LAMMPS (a second LAMMPS build); its test
#   deck.compiled_in then skips.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
echo "== LAMMPS $LAMMPS_VERSION and the plugin"
bash "$here/tools/lammps/build.sh"
lmp_in=""
if [ "${CAPILLARY_COMPILED_IN:-1}" != 0 ]; then
  echo "== LAMMPS with CAPILLARY compiled in"
  lmp_in=$(bash "$here/tools/lammps/build-compiled-in.sh" | tail -1)
fi
cmake -S "$here" -B "$PLUGIN_BUILD" -D CAPILLARY_COMPILED_IN_LMP="$lmp_in" > /dev/null
echo "== tests"
cd "$PLUGIN_BUILD" && ctest --output-on-failure -j "$(capillary_cores)" ${CTEST_ARGS:-}
