#!/usr/bin/env bash
# Make the beds of the bridge-volume sweep (not committed: their MD5s are, VB/agg.restart.md5):
# the reduced scene's bed and walls once (in.bed, in.walls at 2 ranks, the recipe of
# ../fixed-time/README.md, whose bed this is), then the probe stage at each bridge volume
# V_b / V(d_min sphere) = VBF into VB/agg.restart (VB = vb1e-3, vb5e-3, vb2.5e-2, vb1e-1).
# Each member gets WETF V_b of liquid before its initial bridges form, enough for all of
# them at every V_b: in.probe's -var liqcheck 1 prints the least free liquid left on one
# member, which must stay at or above 2/3 V_b (the largest share of a bridge a member pays;
# the script stops otherwise).  vb5e-3 is the bed of ../fixed-time and ../collapse
# (V_b = 5e-3, wetf 12, the defaults): its thermo rows are those of the same stages there.
#   bash examples/agglomerate-shear/sweeps/vbridge/make_beds.sh      (about 3 min on 2 cores)
# With PAPER="1e-3 2.5e-2" (V_b values) it makes, instead, the paper-size beds of the pairs the
# issue asks to rerun at paper size: the probe stage at each such V_b on ../paper's walls
# (../paper/walls.data, made by ../paper/make_bed.sh) into paper-vbX/agg.restart, one rank, as
# ../paper/make_bed.sh runs its own probe stage (same wetf 12, same liquid check).
#   PAPER="1e-3 2.5e-2" bash examples/agglomerate-shear/sweeps/vbridge/make_beds.sh   (about 1 min each)
set -euo pipefail
here=$(cd "$(dirname "$0")/../../../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
export OMP_NUM_THREADS=1
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
MPIRUN=${MPIRUN:-mpirun --allow-run-as-root --oversubscribe}
dir=$(cd "$(dirname "$0")" && pwd)
cd "$here/examples/agglomerate-shear"
# the liquid check of one probe log: stop if a member was left with under 2/3 V_b
check_least() {
  local vbf=$1 log=$2 least
  least=$(sed -n 's/^STAGE wet: least free liquid on one member after the initial bridges \([0-9.]*\) V_b.*/\1/p' "$log")
  echo "make_beds: V_b = $vbf V(d_min sphere): $(grep -h '^STAGE wet: [0-9]* wet' "$log"); least free liquid $least V_b"
  awk -v x="$least" 'BEGIN { exit !(x >= 2.0 / 3.0) }' \
    || { echo "make_beds: V_b = $vbf: a member has $least V_b left, below 2/3 V_b: raise its wetf"; exit 1; }
}
# the probe stage into OUT at V_b = VBF with wetf WETF at SIZE, launched by the words after
# (mpirun ..., or none for one rank), its paths made relative, its liquid checked
run_probe() {
  local out=$1 vbf=$2 wetf=$3 size=$4
  shift 4
  "$@" "$LMP" -in in.probe -var plugin "$PLUGIN" -var size "$size" -var out "$out" \
    -var Vbf "$vbf" -var wetf "$wetf" -var liqcheck 1 -log "$out/log.probe" > "$out/screen.probe" 2>&1 \
    || { tail -20 "$out/screen.probe"; exit 1; }
  sed -i "s|$here/||g" "$out/log.probe"
  check_least "$vbf" "$out/log.probe"
}
if [ -n "${PAPER:-}" ]; then
  walls=$dir/../paper/walls.data
  [ -f "$walls" ] || { echo "make_beds: $walls is missing: run ../paper/make_bed.sh first"; exit 1; }
  for vbf in $PAPER; do
    out=$dir/paper-vb$vbf
    mkdir -p "$out"
    ln -sf ../../paper/walls.data "$out/walls.data"
    run_probe "$out" "$vbf" 12 paper
    md5sum "$out/agg.restart" | sed "s| .*/\(paper-vb[^/]*/agg.restart\)$|  \1|" | tee "$out/agg.restart.md5"
  done
  exit 0
fi
mkdir -p "$dir/bed"
for st in bed walls; do
  if [ "$st" = bed ] && [ -f "$dir/bed/walls.data" ]; then break; fi
  $MPIRUN -np 2 "$LMP" -in in.$st -var plugin "$PLUGIN" -var size reduced -var out "$dir/bed" \
    -log "$dir/bed/log.$st" > "$dir/bed/screen.$st" 2>&1 || { tail -20 "$dir/bed/screen.$st"; exit 1; }
  sed -i "s|$here/||g" "$dir/bed/log.$st"     # paths relative to the repository in the logs
  echo "make_beds: in.$st: $(grep -h '^STAGE' "$dir/bed/log.$st" | tail -1)"
done
# V_b / V(d_min sphere) and the liquid each member gets before its bridges form (V_b units)
for pair in 1e-3:12 5e-3:12 2.5e-2:12 1e-1:12; do
  vbf=${pair%%:*}; wetf=${pair##*:}
  out=$dir/vb$vbf
  mkdir -p "$out"
  ln -sf ../bed/walls.data "$out/walls.data"
  # shellcheck disable=SC2086
  run_probe "$out" "$vbf" "$wetf" reduced $MPIRUN -np 2
  md5sum "$out/agg.restart" | sed "s| .*/\(vb[^/]*/agg.restart\)$|  \1|"
done
