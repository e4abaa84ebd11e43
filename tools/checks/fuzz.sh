#!/usr/bin/env bash
# Run N seeded random mutations of valid decks (tests/decks/test_fuzz.py) against the
# plugin built for LAMMPS_VERSION (default 2026): each must end in a clean ERROR or a
# finite run.  Half the cases mutate the study's deck, half a film-volume deck with
# migration, the tallies and the other keywords added since (formation, initial, model).
# Prints the counts of each outcome, in all and per deck.  Each case runs serially with
# OMP_NUM_THREADS=1 and stops after CAPILLARY_FUZZ_TIMEOUT seconds (default 60: a hang).
#   bash tools/checks/fuzz.sh [N=2000] [SEED=20261213]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
cd "$here/tests/decks"
CAPILLARY_FUZZ_CASES=${1:-2000} CAPILLARY_FUZZ_SEED=${2:-20261213} CAPILLARY_LMP="$LMP" \
  CAPILLARY_PLUGIN="$PLUGIN_BUILD/capillaryplugin.so" /usr/bin/python3 -m unittest -v test_fuzz 2>&1 |
  grep -E "^fuzz:|^case|Error|OK|FAILED"
