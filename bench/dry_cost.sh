#!/usr/bin/env bash
# Cost of granular/capillary on a dry deck (liquid keywords given, no atom wet)
# against pair granular and gran/hooke/history on the same deck, in one run.
# Interleaved repetitions; prints the median loop times and their ratios.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
. "$CACHE/lammps.env"
reps=${REPS:-5}; steps=${STEPS:-2000}; edge=${EDGE:-16}
tmp=$(mktemp -d)
declare -A t
for r in $(seq "$reps"); do
  for s in granular capillary gran_hooke; do
    (cd "$tmp" && OMP_NUM_THREADS=1 "$LMP" -in "$here/bench/in.dry" -var style $s -var steps "$steps" \
       -var edge "$edge" -var plugin "$here/build/capillaryplugin.so" -log none -screen $s.$r.out >/dev/null)
    t[$s]="${t[$s]:-} $(grep 'Loop time' "$tmp/$s.$r.out" | awk '{print $4}')"
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
g=$(echo ${t[granular]} | median); c=$(echo ${t[capillary]} | median); h=$(echo ${t[gran_hooke]} | median)
natoms=$((edge*edge*edge))
echo "dry deck: $natoms atoms, $steps steps, 1 rank, median of $reps interleaved runs"
printf "  pair granular            %8.3f s\n" "$g"
printf "  granular/capillary (dry) %8.3f s   ratio to granular %.3f\n" "$c" "$(awk -v a="$c" -v b="$g" 'BEGIN{print a/b}')"
printf "  gran/hooke/history       %8.3f s   ratio to granular %.3f\n" "$h" "$(awk -v a="$h" -v b="$g" 'BEGIN{print a/b}')"
rm -rf "$tmp"
