#!/usr/bin/env bash
# Remake the paper-size bed (agg.restart of this folder, not committed): the stages in.bed,
# in.walls, in.probe at -var size paper, one rank each (in.bed draws its random sites with
# the per-processor generator, so the bed depends on the number of ranks), then check it
# two ways:
#  - the physics: every thermo row of the three new logs equals the committed log's row
#    (log.bed, log.walls, log.probe of this folder), the same to the last printed digit;
#  - the bytes: the MD5 of agg.restart against agg.restart.md5. The restart also holds the
#    plugin's own settings, so a plugin whose restart format changed writes other bytes for
#    the same bed (agg.restart.md5 names the commit of each MD5 it lists).
# Same thermo rows need the same LAMMPS (4 Jul 2026, the default build of tools/lammps/build.sh);
# a different LAMMPS gives a bed of the same recipe, not the same numbers (exit 2).
# The new logs and screens go to OUT/rerun/ (the committed logs stay as they are).
#   bash examples/agglomerate-shear/sweeps/paper/make_bed.sh      (about 3 min on a free core)
set -euo pipefail
here=$(cd "$(dirname "$0")/../../../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
export OMP_NUM_THREADS=1
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
dir=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-$dir}
mkdir -p "$out/rerun"
cd "$here/examples/agglomerate-shear"
thermo_rows() { grep -E '^ +[0-9]+ +[-0-9.e+ ]+$' "$1" || true; }
same=1
for st in bed walls probe; do
  t0=$(date +%s)
  "$LMP" -in in.$st -var size paper -var plugin "$PLUGIN" -var out "$out" \
    -log "$out/rerun/log.$st" > "$out/rerun/screen.$st" 2>&1 \
    || { tail -20 "$out/rerun/screen.$st"; exit 1; }
  echo "make_bed: in.$st $(( $(date +%s) - t0 )) s: $(grep -h '^STAGE' "$out/rerun/log.$st" | tail -1)"
  if [ "$(thermo_rows "$out/rerun/log.$st")" = "$(thermo_rows "$dir/log.$st")" ]; then
    echo "make_bed: in.$st: its $(thermo_rows "$dir/log.$st" | wc -l) thermo rows equal log.$st's"
  else
    echo "make_bed: in.$st: thermo rows differ from log.$st (diff $out/rerun/log.$st $dir/log.$st)"
    same=0
  fi
done
got=$(md5sum "$out/agg.restart" | cut -d' ' -f1)
if grep -v '^#' "$dir/agg.restart.md5" | cut -d' ' -f1 | grep -qx "$got"; then
  echo "make_bed: $out/agg.restart has an MD5 of agg.restart.md5 ($got)"
else
  echo "make_bed: $out/agg.restart MD5 $got is not in agg.restart.md5 (another plugin build's restart format?)"
fi
[ "$same" = 1 ] || { echo "make_bed: not the bed of the committed logs: another LAMMPS?"; exit 2; }
