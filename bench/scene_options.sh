#!/usr/bin/env bash
# What the shear stage spends its time on, option by option: pieces of the reduced scene's
# shear (in.shear, wet agglomerate tracked, the study's contacts) with one deck option
# changed at a time, interleaved repetitions, medians; the ratio of each to the decks'
# defaults on the same number of ranks, LAMMPS's timing breakdown of each, and a check
# that the option leaves the physics as it is (the series of a short run against the
# defaults').  None of these options changes a force.
#   REPS=3 STRAIN=0.03 [SIZE=reduced|paper] [CASES="base1 newtonoff1 ..."] bash bench/scene_options.sh
# Cases: NAME = option + rank count (1 or 2):
#   main      the decks of the main branch (before these options; REF=git-ref to change)
#   base      the decks' defaults (newton on, liquid keywords on every pair, wall-wall pairs
#             excluded, profile sampled every 10 steps, LAMMPS's processor grid)
#   newtonoff newton off (what the preparation stages use)
#   wallcap0  no liquid keywords on wall pairs: the ghost cut-off is the contacts', not the
#             bridge reach of a wall sphere
#   wallpairs wall-wall pairs kept in the neighbour list
#   prof100   the velocity profile sampled every 100 steps (default 10)
#   gridx     2 ranks split along x (2 1 1; the default splits z)
#   best      wallcap0 + prof100 (and the default newton on)
#   v2021     the defaults on LAMMPS 29 Sep 2021 (its pair granular): LAMMPS_VERSION=2021
#             bash tools/lammps/build.sh first.  2021 cannot read a restart of 2026, so it runs on
#             the same recipe's bed prepared by 2021 (bench/out-2021/): the cost compares,
#             the series does not (the physics check skips it)
set -euo pipefail
. "$(dirname "$0")/scene_lib.sh"
reps=${REPS:-3}; strain=${STRAIN:-0.03}
cases=${CASES:-"main1 base1 newtonoff1 wallcap01 wallpairs1 prof1001 best1 v20211 base2 newtonoff2 wallcap02 gridx2 best2 main2"}
POINT=(-var I_target 0.035 -var gamma_s 0.1 -var Mevery 1000)
prepare_scene

opts() {  # the deck variables of a case (without its rank count)
  case ${1%?} in
    base) ;;
    newtonoff) echo "-var newton off" ;;
    wallcap0) echo "-var wallcap 0" ;;
    wallpairs) echo "-var wallpairs 1" ;;
    prof100) echo "-var profevery 100" ;;
    gridx) echo "-var px 2 -var py 1 -var pz 1" ;;
    best) echo "-var wallcap 0 -var profevery 100" ;;
    v2021|main) ;;
    *) echo "scene_options: unknown case $1" >&2; exit 1 ;;
  esac
}

lmp2021=$(sed -n 's/^LMP=//p' "$CACHE/lammps-2021.env" 2>/dev/null || true)
# the decks as they are now and as on REF, copied (LAMMPS reads its input as it runs)
refdecks=$(mktemp -d); curdecks=$(mktemp -d)
trap 'rm -rf "$refdecks" "$curdecks"' EXIT
for f in in.shear walls.in params.in; do
  git -C "$here" show "${REF:-main}:examples/agglomerate-shear/$f" > "$refdecks/$f"
  cp "$scene_dir/$f" "$curdecks/$f"
done
scene_dir=$curdecks
piece() {  # piece NP TAG CASE args...: shear_piece, on LAMMPS 2021 for the v2021 cases
  local np=$1 tag=$2 c=$3; shift 3
  if [ "${c%?}" = main ]; then
    scene_dir=$refdecks shear_piece "$np" "$tag" "$@"
  elif [ "${c%?}" = v2021 ]; then
    BENCH_DIR=$BENCH_DIR-2021 LMP=$lmp2021 plugin=$here/build-2021/capillaryplugin.so \
      shear_piece "$np" "$tag" "$@"
  else
    shear_piece "$np" "$tag" "$@"
  fi
}

if [[ " $cases " == *" v2021"* ]]; then
  [ -x "$lmp2021" ] || { echo "scene_options: LAMMPS 2021 is not set up" >&2; exit 1; }
  BENCH_DIR=$BENCH_DIR-2021 LMP=$lmp2021 plugin=$here/build-2021/capillaryplugin.so \
    scene_dir=$here/examples/agglomerate-shear prepare_scene
fi

declare -A t bd
for r in $(seq "$reps"); do
  for c in $cases; do
    np=${c: -1}
    # shellcheck disable=SC2046
    read -r s n a _ < <(piece "$np" "opt.$c" "$c" -var strain "$strain" "${POINT[@]}" $(opts "$c"))
    t[$c]="${t[$c]:-} $s"
    log=$BENCH_DIR/run.opt.$c/log.lammps
    [ "${c%?}" = v2021 ] && log=$BENCH_DIR-2021/run.opt.$c/log.lammps
    bd[$c]=$(breakdown "$log")
  done
done

echo "$SIZE scene, shear stage at I = 0.035, xi = 1.87 (k_n = 1e6, dt = 7e-7 s): $a atoms, $n steps, median of $reps interleaved runs"
printf "%-10s %5s %9s %12s %8s | %s\n" case ranks "loop (s)" "us/atom-step" "ratio" "Pair Neigh Comm Modify Other % (last rep), CPU %"
for c in $cases; do
  np=${c: -1}
  m=$(echo ${t[$c]} | median)
  base=$(echo ${t[base$np]:-$m} | median)
  us=$(awk -v s="$m" -v n="$n" -v a="$a" 'BEGIN{printf "%.4f", s/(n*a)*1e6}')
  printf "%-10s %5s %9.3f %12s %8s | %s\n" "${c%?}" "$np" "$m" "$us" "$(ratio "$m" "$base")" "${bd[$c]}"
done

# physics: a short run of every option against the defaults, series compared row by row
echo "series of 500 steps (sampled every 50) against the defaults on the same ranks: largest relative difference"
for c in $cases; do
  np=${c: -1}
  [ "${c%?}" = v2021 ] && continue
  piece "$np" "phys.$c" "$c" -var strain 0.0024 "${POINT[@]}" -var Mevery 50 $(opts "$c") > /dev/null
done
for c in $cases; do
  np=${c: -1}
  if [ "${c%?}" = v2021 ]; then echo "  ${c}          another bed (2021 cannot read the 2026 restart): not compared"; continue; fi
  /usr/bin/python3 - "$BENCH_DIR/run.phys.base$np/series.dat" "$BENCH_DIR/run.phys.$c/series.dat" "$c" <<'EOF'
import sys
import numpy as np
a, b = (np.loadtxt(p, comments="#", ndmin=2) for p in sys.argv[1:3])
k = min(len(a), len(b))
a, b = a[:k], b[:k]
scale = np.maximum(np.abs(a).max(axis=0), 1e-300)
d = np.abs(a - b).max(axis=0) / scale
print(f"  {sys.argv[3]:<12} rows {k}: max over columns {d.max():.2e}"
      + ("  (identical)" if d.max() == 0 else ""))
EOF
done
