#!/usr/bin/env bash
# The wet pour into the rotating drum with each liquid choice, one after the other, and
# the figure of how the liquid spreads (spread.png).  From this directory:
#   bash run.sh                      # the plugin of ../../build, LAMMPS from $LMP or PATH
#   LMP=/path/to/lmp PLUGIN=/path/to/capillaryplugin.so bash run.sh
# About 30 s per choice on one core.
set -euo pipefail
cd "$(dirname "$0")"
lmp=${LMP:-lmp}
plugin=${PLUGIN:-../../build/capillaryplugin.so}
for choice in fixed film migration mercury; do
  "$lmp" -in in.pour-liquid -var plugin "$plugin" -var choice "$choice" -log "log.$choice" \
    -screen none
  grep -E "^choice|^liquid balance" "log.$choice"
done
/usr/bin/python3 plot_spread.py . spread.png
