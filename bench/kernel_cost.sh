#!/usr/bin/env bash
# The compiled contact kernel of granular/capillary (issue 32) on LAMMPS's own benchmark
# bench/in.chute (32 000 spheres down a 26 degree chute, newton off), dry, as LAMMPS ships
# it with only the pair style lines changed (and a plugin load):
#   granular     pair_style granular, pair_coeff * * hooke 200000.0 50.0 damping
#                mass_velocity tangential linear_history 57142.857142857145 0 0.5
#                (the shipped gran/hooke/history 200000.0 NULL 50.0 NULL 0.5 0: kt = 2/7 kn,
#                gamma_n m_eff normal damping, dampflag 0: no tangential damping, mu 0.5)
#   lammps       granular/capillary kernel lammps, same pair_coeff (LAMMPS's GranularModel)
#   kernel       granular/capillary (kernel auto: the compiled kernel where it covers)
#   gran_hooke   gran/hooke/history as shipped
# ROLLTWIST=1 adds the same contact with rolling and twisting resistance (granular_rt:
# pair granular, kernel_rt: granular/capillary), pair_coeff words + " rolling sds 20000
# 50 0.1 twisting marshall" (rolling stiffness a tenth of kn, the twisting spring from
# the tangential one, Marshall 2009).
# for each LAMMPS version of VERSIONS (default "2021 2026"; each set up with
# LAMMPS_VERSION=V bash tools/lammps/build.sh). Interleaved repetitions; prints median
# loop times and ratios side by side.  STEPS (default: the deck's 100) sets the run
# length, the one other change to the deck when given.
# INSTR=1: instructions instead of seconds (valgrind --tool=callgrind, STEPS default 20):
# the instructions of the contact pass (the pair's compute(), inclusive) of each style,
# which repeat exactly whatever else the machine does.
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
reps=${REPS:-5}
steps=${STEPS:-}
VERSIONS=${VERSIONS:-2021 2026}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
declare -A t lmp plug src
for v in $VERSIONS; do
  env_file="$CACHE/lammps-$v.env"
  [ -f "$env_file" ] || { echo "LAMMPS $v is not set up: LAMMPS_VERSION=$v bash tools/lammps/build.sh" >&2; exit 1; }
  lmp[$v]=$(sed -n 's/^LMP=//p' "$env_file")
  src[$v]=$(sed -n 's/^LAMMPS_SOURCE_DIR=//p' "$env_file")
  if [ "$v" = 2026 ]; then plug[$v]=$here/build/capillaryplugin.so; else plug[$v]=$here/build-$v/capillaryplugin.so; fi
  [ -f "${plug[$v]}" ] || { echo "no plugin ${plug[$v]}: build it first" >&2; exit 1; }
  mkdir -p "$tmp/$v"
  cp "${src[$v]}/bench/data.chute" "$tmp/$v/"
done
coeff='hooke 200000.0 50.0 damping mass_velocity tangential linear_history 57142.857142857145 0 0.5'
rt=' rolling sds 20000.0 50.0 0.1 twisting marshall'
styles="granular lammps kernel gran_hooke"
[ "${ROLLTWIST:-0}" = 1 ] && styles="$styles granular_rt kernel_rt"
# the deck of one style: LAMMPS's in.chute with its pair_style and pair_coeff lines replaced
deck() {    # version style
  local ps pc pre=""
  case $2 in
    granular) ps="pair_style granular"; pc="pair_coeff * * $coeff" ;;
    lammps) pre="plugin load ${plug[$1]}"; ps="pair_style granular\/capillary kernel lammps"; pc="pair_coeff * * $coeff" ;;
    kernel) pre="plugin load ${plug[$1]}"; ps="pair_style granular\/capillary"; pc="pair_coeff * * $coeff" ;;
    gran_hooke) ps=""; pc="" ;;
    granular_rt) ps="pair_style granular"; pc="pair_coeff * * $coeff$rt" ;;
    kernel_rt) pre="plugin load ${plug[$1]}"; ps="pair_style granular\/capillary"; pc="pair_coeff * * $coeff$rt" ;;
  esac
  local in="${src[$1]}/bench/in.chute"
  if [ -n "$ps" ]; then
    sed -e "s|^pair_style.*|$pre\n$ps|" -e "s|^pair_coeff.*|$pc|" "$in"
  else cat "$in"; fi | if [ -n "$steps" ]; then sed -e "s/^run.*/run $steps/"; else cat; fi
}
if [ "${INSTR:-0}" = 1 ] && [ -z "$steps" ]; then steps=20; fi
for v in $VERSIONS; do for s in $styles; do deck "$v" "$s" > "$tmp/$v/in.$s"; done; done
if [ "${INSTR:-0}" = 1 ]; then
  echo "bench/in.chute dry: 32000 atoms, $steps steps, newton off, 1 rank: instructions of the contact pass (callgrind, inclusive)"
  for v in $VERSIONS; do
    declare -A ir
    for s in $styles; do
      (cd "$tmp/$v" && valgrind --tool=callgrind --callgrind-out-file="cg.$s" "${lmp[$v]}" -in "in.$s" \
         -log none -screen "$s.cg.out" >/dev/null 2>&1)
      ir[$s]=$(callgrind_annotate --inclusive=yes "$tmp/$v/cg.$s" 2>/dev/null | \
        grep -E "PairGranularCapillary::kernel_(uniform|mixed)|PairGranular::compute\(|PairGranHookeHistory::compute\(" | \
        head -1 | awk '{gsub(",", "", $1); print $1}')
    done
    echo "LAMMPS $v"
    for s in $styles; do
      case $s in *_rt) base=granular_rt ;; *) base=granular ;; esac
      printf "  %-12s %14s   %s / this %s\n" "$s" "${ir[$s]}" "$base" "$(ratio "${ir[$base]}" "${ir[$s]}")"
    done
    unset ir
  done
  exit 0
fi
for r in $(seq "$reps"); do
  for v in $VERSIONS; do
    for s in $styles; do
      (cd "$tmp/$v" && OMP_NUM_THREADS=1 "${lmp[$v]}" -in "in.$s" -log none -screen "$s.$r.out" >/dev/null)
      grep -q "^Loop time" "$tmp/$v/$s.$r.out" || { echo "LAMMPS $v $s failed:"; tail "$tmp/$v/$s.$r.out"; exit 1; }
      t[$v.$s]="${t[$v.$s]:-} $(grep 'Loop time' "$tmp/$v/$s.$r.out" | awk '{print $4}')"
    done
  done
done
nsteps=$(grep -m1 "^run" "$tmp/${VERSIONS%% *}/in.kernel" | awk '{print $2}')
echo "bench/in.chute dry: 32000 atoms, $nsteps steps, newton off, 1 rank, median of $reps interleaved runs"
for v in $VERSIONS; do
  g=$(echo ${t[$v.granular]} | median); l=$(echo ${t[$v.lammps]} | median)
  k=$(echo ${t[$v.kernel]} | median); h=$(echo ${t[$v.gran_hooke]} | median)
  echo "LAMMPS $v  ($(grep -h -m1 "pair granular/capillary: " "$tmp/$v/kernel.1.out" | sed 's/pair granular\/capillary: //'))"
  printf "  %-38s %8.3f s\n" "pair granular" "$g"
  printf "  %-38s %8.3f s   granular / this %s\n" "granular/capillary kernel lammps" "$l" "$(ratio "$g" "$l")"
  printf "  %-38s %8.3f s   granular / this %s   kernel lammps / this %s\n" "granular/capillary (kernel auto)" "$k" "$(ratio "$g" "$k")" "$(ratio "$l" "$k")"
  printf "  %-38s %8.3f s   granular / this %s   this / kernel auto %s\n" "gran/hooke/history" "$h" "$(ratio "$g" "$h")" "$(ratio "$h" "$k")"
  if [ "${ROLLTWIST:-0}" = 1 ]; then
    grt=$(echo ${t[$v.granular_rt]} | median); krt=$(echo ${t[$v.kernel_rt]} | median)
    printf "  %-38s %8.3f s\n" "pair granular, rolling+twisting" "$grt"
    printf "  %-38s %8.3f s   granular_rt / this %s\n" "granular/capillary, rolling+twisting" "$krt" "$(ratio "$grt" "$krt")"
  fi
  echo "  pair section, rep 1: granular $(awk '/^Pair /{print $3; exit}' "$tmp/$v/granular.1.out") s, kernel auto $(awk '/^Pair /{print $3; exit}' "$tmp/$v/kernel.1.out") s, gran/hooke/history $(awk '/^Pair /{print $3; exit}' "$tmp/$v/gran_hooke.1.out") s"
done
