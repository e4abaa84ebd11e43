#!/usr/bin/env bash
# Cost of granular/capillary on a dry deck (liquid keywords given, no atom wet) against
# pair granular and gran/hooke/history on the same deck, for each LAMMPS version in
# VERSIONS (default "2021 2026"; each must be set up: LAMMPS_VERSION=V bash tools/lammps/build.sh).
# Interleaved repetitions (every version and style once per repetition); prints the
# median loop times and their ratios, within a version and between versions.
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
reps=${REPS:-5}; steps=${STEPS:-2000}; edge=${EDGE:-16}
VERSIONS=${VERSIONS:-2021 2026}
tmp=$(mktemp -d)
declare -A t lmp plug
for v in $VERSIONS; do
  env_file="$CACHE/lammps-$v.env"
  [ -f "$env_file" ] || { echo "LAMMPS $v is not set up: LAMMPS_VERSION=$v bash tools/lammps/build.sh" >&2; exit 1; }
  lmp[$v]=$(sed -n 's/^LMP=//p' "$env_file")
  if [ "$v" = 2026 ]; then plug[$v]=$here/build/capillaryplugin.so; else plug[$v]=$here/build-$v/capillaryplugin.so; fi
done
for r in $(seq "$reps"); do
  for v in $VERSIONS; do
    for s in granular capillary gran_hooke; do
      (cd "$tmp" && OMP_NUM_THREADS=1 "${lmp[$v]}" -in "$here/bench/in.dry" -var style $s \
         -var steps "$steps" -var edge "$edge" -var plugin "${plug[$v]}" -log none \
         -screen $v.$s.$r.out >/dev/null)
      t[$v.$s]="${t[$v.$s]:-} $(grep 'Loop time' "$tmp/$v.$s.$r.out" | awk '{print $4}')"
    done
  done
done
natoms=$((edge*edge*edge))
echo "dry deck: $natoms atoms, $steps steps, 1 rank, median of $reps interleaved runs"
first=""
for v in $VERSIONS; do
  g=$(echo ${t[$v.granular]} | median); c=$(echo ${t[$v.capillary]} | median)
  h=$(echo ${t[$v.gran_hooke]} | median)
  echo "LAMMPS $v"
  printf "  pair granular            %8.3f s\n" "$g"
  printf "  granular/capillary (dry) %8.3f s   ratio to granular %s\n" "$c" "$(ratio "$c" "$g")"
  printf "  gran/hooke/history       %8.3f s   ratio to granular %s (granular / gran/hooke: %s)\n" \
    "$h" "$(ratio "$h" "$g")" "$(ratio "$g" "$h")"
  if [ -z "$first" ]; then first=$v; g0=$g; c0=$c; h0=$h
  else
    echo "  $v / $first: pair granular $(ratio "$g" "$g0"), granular/capillary $(ratio "$c" "$c0"), gran/hooke/history $(ratio "$h" "$h0")"
  fi
done
rm -rf "$tmp"
