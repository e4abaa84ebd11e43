#!/usr/bin/env bash
# Remake the paper-size bed (agg.restart of this folder, not committed): the stages in.bed,
# in.walls, in.probe at -var size paper, one rank each (in.bed draws its random sites with
# the per-processor generator, so the bed depends on the number of ranks), then compare
# the MD5 with agg.restart.md5 (the file the size-effect and collapse sweeps start from).
# The same MD5 needs the same LAMMPS (4 Jul 2026, the default build of tools/build.sh);
# a different LAMMPS gives a bed of the same recipe, not the same bits.
#   bash examples/agglomerate-shear/sweeps/paper/make_bed.sh      (about 3 min on a free core)
set -euo pipefail
here=$(cd "$(dirname "$0")/../../../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
export OMP_NUM_THREADS=1
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
dir=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-$dir}
mkdir -p "$out"
cd "$here/examples/agglomerate-shear"
for st in bed walls probe; do
  t0=$(date +%s)
  "$LMP" -in in.$st -var size paper -var plugin "$PLUGIN" -var out "$out" -log "$out/log.$st" \
    > "$out/screen.$st" 2>&1 || { tail -20 "$out/screen.$st"; exit 1; }
  echo "make_bed: in.$st $(( $(date +%s) - t0 )) s: $(grep -h '^STAGE' "$out/log.$st" | tail -1)"
done
want=$(cut -d' ' -f1 "$dir/agg.restart.md5")
got=$(md5sum "$out/agg.restart" | cut -d' ' -f1)
if [ "$want" = "$got" ]; then
  echo "make_bed: $out/agg.restart has the MD5 of agg.restart.md5 ($got)"
else
  echo "make_bed: $out/agg.restart MD5 $got differs from agg.restart.md5 ($want): another LAMMPS or plugin build?"
  exit 2
fi
