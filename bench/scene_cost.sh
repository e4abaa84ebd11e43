#!/usr/bin/env bash
# The reduced shear scene: the wet agglomerate against the same scene dry (no liquid
# terms in pair_coeff, no tracking), the speed-up on 2 MPI ranks against 1, and the
# throughput in atom-steps per second per core.  Interleaved repetitions, medians.
#   REPS=3 STRAIN=0.3 [OLD=other/capillaryplugin.so] bash bench/scene_cost.sh
# With OLD, the wet runs are also made with that build of the plugin (before/after).
set -euo pipefail
. "$(dirname "$0")/scene_lib.sh"
reps=${REPS:-3}; strain=${STRAIN:-0.3}
old=${OLD:-}
prepare_scene
cases="wet1 dry1 wet2 dry2"
[ -n "$old" ] && cases="$cases owet1 owet2"
declare -A t
for r in $(seq "$reps"); do
  for c in $cases; do
    np=${c: -1}
    case $c in
      wet*|owet*) args=(-var track 1) ;;
      dry*) args=(-var track 0 -var liquid 0) ;;
    esac
    if [ "${c:0:1}" = o ]; then
      read -r s n a _ < <(plugin=$old shear_piece "$np" "$c" -var strain "$strain" "${args[@]}")
    else
      read -r s n a _ < <(shear_piece "$np" "$c" -var strain "$strain" "${args[@]}")
    fi
    t[$c]="${t[$c]:-} $s"
  done
done
declare -A m
for c in $cases; do m[$c]=$(echo ${t[$c]} | median); done
rate() { awk -v s="$1" -v n="$n" -v a="$a" -v p="$2" 'BEGIN{printf "%.3g", a*n/s/p}'; }
echo "reduced scene, shear stage: $a atoms, $n steps, median of $reps interleaved runs"
printf "  wet (agglomerate, tracked), 1 rank  %8.3f s   %s atom-steps/s/core\n" "${m[wet1]}" "$(rate "${m[wet1]}" 1)"
printf "  dry (no liquid terms),      1 rank  %8.3f s   %s atom-steps/s/core\n" "${m[dry1]}" "$(rate "${m[dry1]}" 1)"
printf "  wet,                        2 ranks %8.3f s   %s atom-steps/s/core\n" "${m[wet2]}" "$(rate "${m[wet2]}" 2)"
printf "  dry,                        2 ranks %8.3f s   %s atom-steps/s/core\n" "${m[dry2]}" "$(rate "${m[dry2]}" 2)"
echo "  ratio wet / dry, 1 rank:        $(ratio "${m[wet1]}" "${m[dry1]}")"
echo "  ratio wet / dry, 2 ranks:       $(ratio "${m[wet2]}" "${m[dry2]}")"
echo "  speed-up 2 ranks / 1 rank, wet: $(ratio "${m[wet1]}" "${m[wet2]}")"
echo "  speed-up 2 ranks / 1 rank, dry: $(ratio "${m[dry1]}" "${m[dry2]}")"
if [ -n "$old" ]; then
  echo "  OLD build ($old):"
  printf "  wet, 1 rank %8.3f s (wet / dry %s), 2 ranks %8.3f s (wet / dry %s), speed-up %s\n" \
    "${m[owet1]}" "$(ratio "${m[owet1]}" "${m[dry1]}")" "${m[owet2]}" "$(ratio "${m[owet2]}" "${m[dry2]}")" \
    "$(ratio "${m[owet1]}" "${m[owet2]}")"
fi
