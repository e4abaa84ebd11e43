#!/usr/bin/env bash
# Cost of the bridges when every atom is wet (bench/in.dry -var wet 1: about 10^4 bridges
# on 4096 beads), measured side by side in one run:
#   1. ns per bridge per step = (t_wet - t_dry) / (mean bridges x steps), and the wet/dry
#      ratio, 1 rank, for granular/capillary against pair granular and for
#      gran/hooke/history/capillary against gran/hooke/history (and, with OLD=path to
#      another build of the plugin, for that build too: before/after);
#   2. the 2-rank speed-up of the all-wet run on 8000 beads (t_1 / t_2), of the same beads
#      dry (LAMMPS's own part), and of the difference (the liquid model's part);
#   3. the set-up (the initial bridges, logged by the pair style) against the number of
#      wet beads, SETUP_EDGES (default 22 47 100: 1.06e4, 1.04e5, 1.0e6 beads), with the
#      fitted exponent of t = a N^b;
#   4. the liquid choices of issue 24 side by side with the default (volume 2e-11): the
#      bridge volume from the films (volume film 0.1: the same 2e-11 from films of 1e-10),
#      migration at rupture (volume 2e-11 max 4e-11 migration bridges 0.5), the energy
#      tallies (pair_style ... tally yes) and all three; ns per bridge-step over the dry
#      deck and the ratio of each to the default (CHOICES=0 skips them).
# Interleaved repetitions, medians.  REPS=5 STEPS=2000 EDGE=16 by default; LAMMPS_VERSION
# picks the LAMMPS (default 2026).
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
reps=${REPS:-5}; steps=${STEPS:-2000}; edge=${EDGE:-16}
setup_edges=${SETUP_EDGES:-22 47 100}
old=${OLD:-}
choices=${CHOICES:-1}
tmp=$(mktemp -d)
# the liquid choices (section 4): key, pair_coeff volume words, tally
choice_keys=(cfilm cmig ctally call)
declare -A choice_vol=([cfilm]="volume film 0.1" [cmig]="volume 2e-11 max 4e-11 migration bridges 0.5"
                       [ctally]="volume 2e-11" [call]="volume film 0.1 max 4e-11 migration bridges 0.5")
declare -A choice_tally=([cfilm]=no [cmig]=no [ctally]=yes [call]=yes)
deck=$here/bench/in.dry
declare -A t nb

run1() {  # run1 KEY NP style plugin edge steps [more -var NAME VALUE ...]
  local key=$1 np=$2 st=$3 pl=$4 e=$5 s=$6 out
  out=$tmp/$key.$RANDOM.out
  local cmd=("$LMP" -in "$deck" -var style "$st" -var wet 1 -var plugin "$pl" -var edge "$e"
             -var steps "$s" -var thermo 100 "${@:7}" -log none -screen "$out")
  [ "$np" -gt 1 ] && cmd=(mpirun --allow-run-as-root --oversubscribe -np "$np" "${cmd[@]}")
  (cd "$tmp" && "${cmd[@]}" > /dev/null)
  t[$key]="${t[$key]:-} $(grep 'Loop time' "$out" | awk '{print $4}')"
  # mean bridge count over the thermo lines (every 100 steps)
  nb[$key]=$(awk '/^ *Step/{on=1; next} /^Loop time/{on=0} on && NF==3 {s+=$3; n++} END{if (n) printf "%.1f", s/n; else print 0}' "$out")
}

for r in $(seq "$reps"); do
  run1 dry 1 granular "$plugin" "$edge" "$steps"
  run1 wet 1 capillary "$plugin" "$edge" "$steps"
  run1 hdry 1 gran_hooke "$plugin" "$edge" "$steps"
  run1 hwet 1 hooke_capillary "$plugin" "$edge" "$steps"
  [ -n "$old" ] && run1 oldwet 1 capillary "$old" "$edge" "$steps"
  if [ "$choices" = 1 ]; then
    for k in "${choice_keys[@]}"; do
      run1 "$k" 1 capillary "$plugin" "$edge" "$steps" -var volume "${choice_vol[$k]}" -var tally "${choice_tally[$k]}"
    done
  fi
  run1 wet20n1 1 capillary "$plugin" 20 "$((steps / 2))"
  run1 wet20n2 2 capillary "$plugin" 20 "$((steps / 2))"
  run1 dry20n1 1 granular "$plugin" 20 "$((steps / 2))"
  run1 dry20n2 2 granular "$plugin" 20 "$((steps / 2))"
done
med() { echo "${t[$1]}" | median; }
nsper() { awk -v w="$1" -v d="$2" -v b="$3" -v s="$steps" 'BEGIN{printf "%.1f", (w-d)/(b*s)*1e9}'; }
echo "all-wet deck (bench/in.dry -var wet 1): $((edge*edge*edge)) beads, $steps steps, 1 rank, LAMMPS $LAMMPS_VERSION_STRING; median of $reps interleaved runs"
printf "  %-36s %8s %10s %14s %8s\n" "style" "time (s)" "bridges" "ns/bridge-step" "wet/dry"
printf "  %-36s %8.3f\n" "pair granular (dry reference)" "$(med dry)"
printf "  %-36s %8.3f %10s %14s %8s\n" "granular/capillary" "$(med wet)" "${nb[wet]}" \
  "$(nsper "$(med wet)" "$(med dry)" "${nb[wet]}")" "$(ratio "$(med wet)" "$(med dry)")"
if [ -n "$old" ]; then
  printf "  %-36s %8.3f %10s %14s %8s\n" "granular/capillary, OLD build" "$(med oldwet)" "${nb[oldwet]}" \
    "$(nsper "$(med oldwet)" "$(med dry)" "${nb[oldwet]}")" "$(ratio "$(med oldwet)" "$(med dry)")"
  echo "  OLD / new (wet): $(ratio "$(med oldwet)" "$(med wet)")   OLD = $old"
fi
printf "  %-36s %8.3f\n" "gran/hooke/history (dry reference)" "$(med hdry)"
printf "  %-36s %8.3f %10s %14s %8s\n" "gran/hooke/history/capillary" "$(med hwet)" "${nb[hwet]}" \
  "$(nsper "$(med hwet)" "$(med hdry)" "${nb[hwet]}")" "$(ratio "$(med hwet)" "$(med hdry)")"
echo "  granular/capillary / gran/hooke/history/capillary (wet): $(ratio "$(med wet)" "$(med hwet)")"
if [ "$choices" = 1 ]; then
  echo "liquid choices (issue 24), the same deck and run, 1 rank:"
  printf "  %-58s %8s %10s %14s %12s\n" "pair_coeff words / pair_style" "time (s)" "bridges" "ns/bridge-step" "/ default"
  printf "  %-58s %8.3f %10s %14s %12s\n" "volume 2e-11 (default)" "$(med wet)" "${nb[wet]}" \
    "$(nsper "$(med wet)" "$(med dry)" "${nb[wet]}")" "1.000"
  for k in "${choice_keys[@]}"; do
    label="${choice_vol[$k]}"; [ "${choice_tally[$k]}" = yes ] && label="$label, tally yes"
    printf "  %-58s %8.3f %10s %14s %12s\n" "$label" "$(med "$k")" "${nb[$k]}" \
      "$(nsper "$(med "$k")" "$(med dry)" "${nb[$k]}")" "$(ratio "$(med "$k")" "$(med wet)")"
  done
  echo "  (/ default: loop time over that of the default; the liquid model's own part is"
  echo "   ns/bridge-step, each over the same dry deck)"
fi
echo "2 ranks against 1, 8000 beads, $((steps / 2)) steps:"
echo "  wet (granular/capillary): t1 $(med wet20n1) s, t2 $(med wet20n2) s, speed-up $(ratio "$(med wet20n1)" "$(med wet20n2)")"
echo "  dry (pair granular, the same beads): t1 $(med dry20n1) s, t2 $(med dry20n2) s, speed-up $(ratio "$(med dry20n1)" "$(med dry20n2)")"
echo "  the liquid model's part (wet - dry): speed-up $(awk -v a="$(med wet20n1)" -v b="$(med wet20n2)" -v c="$(med dry20n1)" -v d="$(med dry20n2)" 'BEGIN{printf "%.2f", (a-c)/(b-d)}')"

echo "set-up: the initial bridges of an all-wet lattice (run 0, 1 rank)"
printf "  %10s %12s %12s\n" "beads" "bridges" "time (s)"
fit=""
for e in $setup_edges; do
  out=$tmp/setup.$e.out
  (cd "$tmp" && "$LMP" -in "$deck" -var style capillary -var wet 1 -var plugin "$plugin" \
     -var edge "$e" -var steps 0 -log none -screen "$out" > /dev/null)
  line=$(grep "initial bridges between wet atoms" "$out")
  nbr=$(echo "$line" | awk '{print $3}'); ts=$(echo "$line" | sed -E 's/.*found in ([0-9.eE+-]+) s.*/\1/')
  printf "  %10d %12d %12s\n" "$((e*e*e))" "$nbr" "$ts"
  fit="$fit $((e*e*e)):$ts"
  if [ -n "$old" ] && [ "$e" -le 47 ]; then
    (cd "$tmp" && /usr/bin/time -f "%e" -o "$tmp/oldsetup.$e" "$LMP" -in "$deck" -var style capillary \
       -var wet 1 -var plugin "$old" -var edge "$e" -var steps 0 -log none -screen none > /dev/null)
    (cd "$tmp" && /usr/bin/time -f "%e" -o "$tmp/drysetup.$e" "$LMP" -in "$deck" -var style capillary \
       -var wet 0 -var plugin "$old" -var edge "$e" -var steps 0 -log none -screen none > /dev/null)
    echo "             OLD build: run 0 wet $(cat "$tmp/oldsetup.$e") s against dry $(cat "$tmp/drysetup.$e") s (whole process)"
  fi
done
echo "$fit" | tr ' ' '\n' | grep . | awk -F: '{x=log($1); y=log($2); sx+=x; sy+=y; sxx+=x*x; sxy+=x*y; n++}
  END{b=(n*sxy-sx*sy)/(n*sxx-sx*sx); printf "  fitted exponent b of t = a N^b: %.2f (%d sizes)\n", b, n}'
rm -rf "$tmp"
