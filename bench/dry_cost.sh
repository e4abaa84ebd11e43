#!/usr/bin/env bash
# Cost of granular/capillary on a dry deck (liquid keywords given, no atom wet)
# against pair granular and gran/hooke/history on the same deck, in one run.
# Interleaved repetitions; prints the median loop times and their ratios.
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
reps=${REPS:-5}; steps=${STEPS:-2000}; edge=${EDGE:-16}
tmp=$(mktemp -d)
declare -A t
for r in $(seq "$reps"); do
  for s in granular capillary gran_hooke; do
    (cd "$tmp" && OMP_NUM_THREADS=1 "$LMP" -in "$here/bench/in.dry" -var style $s -var steps "$steps" \
       -var edge "$edge" -var plugin "$plugin" -log none -screen $s.$r.out >/dev/null)
    t[$s]="${t[$s]:-} $(grep 'Loop time' "$tmp/$s.$r.out" | awk '{print $4}')"
  done
done
g=$(echo ${t[granular]} | median); c=$(echo ${t[capillary]} | median); h=$(echo ${t[gran_hooke]} | median)
natoms=$((edge*edge*edge))
echo "dry deck: $natoms atoms, $steps steps, 1 rank, median of $reps interleaved runs"
printf "  pair granular            %8.3f s\n" "$g"
printf "  granular/capillary (dry) %8.3f s   ratio to granular %s\n" "$c" "$(ratio "$c" "$g")"
printf "  gran/hooke/history       %8.3f s   ratio to granular %s\n" "$h" "$(ratio "$h" "$g")"
rm -rf "$tmp"
