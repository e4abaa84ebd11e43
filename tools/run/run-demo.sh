#!/usr/bin/env bash
# The main job: build everything if needed, check the bridge law on two particles, then
# run the reduced agglomerate-shear scene end to end (bed, walls, wet agglomerate, shear)
# and analyse it.  Results in examples/agglomerate-shear/out/ (and the two-particle
# check in examples/two-particle/out/).
#   NP=2 (MPI ranks; default: 2 if there are 2 cores), SIZE=reduced|paper|tiny,
#   EXTRA="-var gamma_s 0.1 -var I_target 0.05" (any deck variable),
#   OUT=out (results directory, relative to examples/agglomerate-shear)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
SIZE=${SIZE:-reduced}
EXTRA=${EXTRA:-}
OUT=${OUT:-out}
ncores=$(capillary_cores)
NP=${NP:-$(( ncores >= 2 ? 2 : 1 ))}
echo "== [1/7] LAMMPS and the plugin"
# the build on every core; OMP_NUM_THREADS=1 (one thread per MPI rank) only for the runs
bash "$here/tools/lammps/build.sh"
export OMP_NUM_THREADS=1
# shellcheck disable=SC1091
. "$LAMMPS_ENV"
run_lmp() {  # run_lmp NP deck logfile
  local np=$1 deck=$2 log=$3
  if [ "$np" -gt 1 ] && command -v mpirun > /dev/null; then
    mpirun --allow-run-as-root --oversubscribe -np "$np" "$LMP" -in "$deck" -log "$log" \
      -var plugin "$PLUGIN_BUILD/capillaryplugin.so" -var size "$SIZE" -var out "$OUT" $EXTRA
  else
    "$LMP" -in "$deck" -log "$log" \
      -var plugin "$PLUGIN_BUILD/capillaryplugin.so" -var size "$SIZE" -var out "$OUT" $EXTRA
  fi
}

two="$here/examples/two-particle/out"
mkdir -p "$two"
echo "== [2/7] two particles pulled apart through a water bridge (force law check)"
(cd "$two" && "$LMP" -in ../in.bridge -var plugin "$PLUGIN_BUILD/capillaryplugin.so" \
   -var liquids "$here/potentials/liquids.capillary" \
   -log log.lammps > screen.txt && /usr/bin/python3 ../plot_bridge.py bridge.dat bridge.png) \
   || { tail -20 "$two/screen.txt"; exit 1; }
echo "   $two/bridge.png"

cd "$here/examples/agglomerate-shear"
mkdir -p "$OUT"
stage() {  # stage N name deck
  local n=$1 name=$2 deck=$3 t0 t1 ms
  echo "== [$n/7] $name ($SIZE, $NP rank(s))"
  t0=$(date +%s%N)
  run_lmp "$NP" "$deck" "$OUT/log.${deck#in.}" > "$OUT/screen.${deck#in.}" 2>&1 \
    || { tail -30 "$OUT/screen.${deck#in.}"; exit 1; }
  t1=$(date +%s%N)
  grep -h "^STAGE" "$OUT/log.${deck#in.}" | sed 's/^/   /'
  ms=$(( (t1 - t0) / 1000000 ))
  printf "   %s: %d.%01d s\n" "$deck" $((ms / 1000)) $(((ms % 1000) / 100)) | tee -a "$OUT/timings.txt"
}
: > "$OUT/timings.txt"
stage 3 "bed: polydisperse spheres compacted isotropically to sigma_p" in.bed
stage 4 "rough walls, bed consolidated under sigma_p" in.walls
stage 5 "probe grown to N_agg particles, made wet" in.probe
stage 6 "shear: top wall at v under sigma_p" in.shear
echo "== [7/7] analysis"
/usr/bin/python3 "$here/tools/analysis/agg_analysis.py" "$OUT" | sed 's/^/   /'
echo "results in $here/examples/agglomerate-shear/$OUT/:"
echo "   series.dat (time series), profile.dat + profile.png (v_x(z)), measures.png (M vs strain),"
echo "   start.png end.png (snapshots), scene.dump (OVITO), summary.txt, timings.txt, log.*"
