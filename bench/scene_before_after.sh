#!/usr/bin/env bash
# The study's scene (in.shear, wet, tracked) with two builds of the plugin, interleaved:
# this tree's and OLD's, on NP ranks (default 2).  Prints each loop time, the ratio of the
# medians, LAMMPS's timing breakdown of each build's median run, and the projected full
# study run (SPEC 4: the paper-size scene, 3 s of shear at the deck's time step; see
# projection() in scene_lib.sh).  SIZE=reduced (3 700 spheres, default) or paper (20 578).
# POINT: deck variables of the point sheared (default: the deck's, I = 0.12, gamma_s =
# 0.07 N/m); POINT=p1 is sweeps/size-effect's paper-size run (I = 0.035, gamma_s = 0.1,
# samples every 2 500 steps).
#   OLD=/path/to/old/capillaryplugin.so [SIZE=paper] [REPS=3] [STRAIN=1.0] [NP=2] \
#     [POINT="-var I_target 0.035 ..."|p1] bash bench/scene_before_after.sh
set -euo pipefail
. "$(dirname "$0")/scene_lib.sh"
: "${OLD:?OLD=the path of another build of capillaryplugin.so}"
reps=${REPS:-3}; strain=${STRAIN:-1.0}; np=${NP:-2}
point=${POINT:-}
[ "$point" = p1 ] && point="-var I_target 0.035 -var gamma_s 0.1 -var Mevery 2500"
prepare_scene
new=(); old=(); newc=(); oldc=()
# shellcheck disable=SC2086
for r in $(seq "$reps"); do
  read -r s n a _ c < <(shear_piece "$np" "new$r" -var strain "$strain" -var track 1 $point)
  new+=("$s"); newc+=("$c"); echo "this tree  rep $r: loop $s s (CPU $c s per rank), $n steps, $a atoms"
  read -r s n a _ c < <(plugin=$OLD shear_piece "$np" "old$r" -var strain "$strain" -var track 1 $point)
  old+=("$s"); oldc+=("$c"); echo "OLD        rep $r: loop $s s (CPU $c s per rank), $n steps, $a atoms"
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
mn=$(median "${new[@]}"); mo=$(median "${old[@]}")
awk -v a="$mo" -v b="$mn" -v n="$np" -v s="$SIZE" \
  'BEGIN {printf "%s scene, %d ranks: median loop OLD %.3f s, this tree %.3f s: %.2fx faster\n", s, n, a, b, a/b}'
mnc=$(median "${newc[@]}"); moc=$(median "${oldc[@]}")
awk -v a="$moc" -v b="$mnc" \
  'BEGIN {printf "  by the loops CPU time per rank: OLD %.3f s, this tree %.3f s: %.2fx faster\n", a, b, a/b}'
# the breakdown of the run nearest each median
nearest() {  # nearest TAG MEDIAN TIMES...: the rep whose time is closest to the median
  local tag=$1 m=$2; shift 2
  local best=1 k=1 d bd=1e30
  for t in "$@"; do
    d=$(awk -v a="$t" -v b="$m" 'BEGIN {x = a - b; print (x < 0) ? -x : x}')
    if awk -v a="$d" -v b="$bd" 'BEGIN {exit !(a < b)}'; then bd=$d; best=$k; fi
    k=$((k + 1))
  done
  echo "$BENCH_DIR/run.$tag$best/log.lammps"
}
ln=$(nearest new "$mn" "${new[@]}"); lo=$(nearest old "$mo" "${old[@]}")
echo "seconds (average over ranks)   Pair   Neigh    Comm  Output  Modify   Other"
echo "OLD                       $(sections "$lo")"
echo "this tree                 $(sections "$ln")"
dt=$(timestep_of "$ln")
ho=$(projection "$mo" "$n" "$dt"); hn=$(projection "$mn" "$n" "$dt")
hoc=$(projection "$moc" "$n" "$dt"); hnc=$(projection "$mnc" "$n" "$dt")
if [ "$SIZE" = paper ]; then
  echo "projected full study run (paper size, ${PROJECT_SECONDS} s at dt = $dt s, $np ranks, at this point and strain): OLD $ho h, this tree $hn h (from the CPU time: OLD $hoc h, this tree $hnc h)"
else
  echo "the $SIZE scene's ${PROJECT_SECONDS} s at dt = $dt s would take OLD $ho h, this tree $hn h on $np ranks (from the CPU time: $hoc h, $hnc h); the study's full run is the paper size (SIZE=paper)"
fi
echo "load: $(uptime)"
