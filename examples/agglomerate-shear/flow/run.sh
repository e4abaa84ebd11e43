#!/usr/bin/env bash
# The flow study of issue 22: why the velocity profile is S-shaped.  Each run is one shear
# stage (in.shear) with one candidate changed; RUNS below lists them (name, prepared bed,
# deck variables).  Finished runs (runs/NAME/done) are skipped, so the same command
# continues the study.  One LAMMPS process at a time, 1 rank (NP=2 for 2).
#   bash examples/agglomerate-shear/flow/run.sh [NAME ...]    # default: every run of RUNS
#   bash examples/agglomerate-shear/flow/run.sh --list
# Beds (beds/NAME/agg.restart, not committed) are made on first use from the stages
# in.bed, in.walls, in.probe (the reduced bed of the sweeps, 2 ranks; its MD5 is the
# fixed-time sweep's); runs/NAME/ keeps series.dat.gz, profile.dat, log.lammps, done.
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
export OMP_NUM_THREADS=1
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
NP=${NP:-1}
ex=$here/examples/agglomerate-shear
fl=$ex/flow
# the sweeps' soft contacts (k_n = 1e5 N/m at 0.91 of its critical step)
SOFT="-var kn 1e5 -var kt 8e4 -var gn 0.253 -var gt 0.253 -var dt 1.8e-6 -var images 0 -var Mevery 1000 -var ndump 1"
XI4="-var gamma_s 0.2139042435"      # xi = 4 with the nominal <d> = 1.5 dmin
XI1="-var gamma_s 0.0534760609"      # xi = 1

# name | bed | deck variables (strain 1 is the transient; profiles are read from strain 1)
RUNS=$(cat <<'EOF'
wet_I0.08|reduced|$SOFT $XI4 -var I_target 0.08 -var strain 6
dry_I0.08|reduced|$SOFT -var liquid 0 -var I_target 0.08 -var strain 6
wet_I0.08_ramp0|reduced|$SOFT $XI4 -var I_target 0.08 -var strain 6 -var ramp 0
dry_I0.08_ramp0|reduced|$SOFT -var liquid 0 -var I_target 0.08 -var strain 6 -var ramp 0
wet_I0.08_wallgn|reduced|$SOFT $XI4 -var I_target 0.08 -var strain 6 -var wallgn 0.5
dry_I0.08_wallgn|reduced|$SOFT -var liquid 0 -var I_target 0.08 -var strain 6 -var wallgn 0.5
wet_I0.08_s0.8|reduced_s0.8|$SOFT $XI4 -var I_target 0.08 -var strain 6
dry_I0.08_s0.8|reduced_s0.8|$SOFT -var liquid 0 -var I_target 0.08 -var strain 6
wet_I0.08_d0.5|reduced_d0.5|$SOFT $XI4 -var I_target 0.08 -var strain 6
dry_I0.08_d0.5|reduced_d0.5|$SOFT -var liquid 0 -var I_target 0.08 -var strain 6
wet_I0.08_press|run:wet_I0.08|$SOFT $XI4 -var I_target 0.08 -var strain 4 -var ramp 0
wet_I0.08_fixed|run:wet_I0.08|$SOFT $XI4 -var I_target 0.08 -var strain 4 -var ramp 0 -var plate fixed
dry_I0.08_press|run:dry_I0.08|$SOFT -var liquid 0 -var I_target 0.08 -var strain 4 -var ramp 0
dry_I0.08_fixed|run:dry_I0.08|$SOFT -var liquid 0 -var I_target 0.08 -var strain 4 -var ramp 0 -var plate fixed
wet_I0.08_xi1|reduced|$SOFT $XI1 -var I_target 0.08 -var strain 6
dry_I0.2|reduced|$SOFT -var liquid 0 -var I_target 0.2 -var strain 8
wet_I0.2|reduced|$SOFT $XI4 -var I_target 0.2 -var strain 8
dry_I0.02|reduced|$SOFT -var liquid 0 -var I_target 0.02 -var strain 4
wet_I0.02|reduced|$SOFT $XI4 -var I_target 0.02 -var strain 4
dry_I0.005|reduced|$SOFT -var liquid 0 -var I_target 0.005 -var strain 3
wet_I0.005|reduced|$SOFT $XI4 -var I_target 0.005 -var strain 3
dry_I0.001|reduced|$SOFT -var liquid 0 -var I_target 0.001 -var strain 2
paper_wet_I0.08|paper|$SOFT $XI4 -var size paper -var I_target 0.08 -var strain 4
paper_dry_I0.08|paper|$SOFT -var liquid 0 -var size paper -var I_target 0.08 -var strain 4
EOF
)

# LAMMPS reads its input as it runs: the runs use a copy of the decks taken at the start,
# so that editing the decks does not change a run that is going
decks=$(mktemp -d "${TMPDIR:-/tmp}/flow-decks.XXXXXX")
trap 'rm -rf "$decks"' EXIT
cp "$ex"/in.* "$ex"/*.in "$decks"/

lmp_np() {  # lmp_np NP args...
  local np=$1; shift
  if [ "$np" -gt 1 ]; then mpirun --allow-run-as-root --oversubscribe -np "$np" "$LMP" "$@"
  else "$LMP" "$@"; fi
}

make_bed() {  # make_bed NAME: beds/NAME/agg.restart
  local name=$1 d=$fl/beds/$1 size=reduced walls=() src=""
  [ -f "$d/agg.restart" ] && return 0
  case $name in
    reduced) ;;
    reduced_s0.8) src=reduced; walls=(-var wallspacing 0.8) ;;
    reduced_d0.5) src=reduced; walls=(-var walldepth 0.5) ;;
    paper) size=paper ;;
    *) echo "flow/run.sh: unknown bed $name" >&2; exit 1 ;;
  esac
  mkdir -p "$d"
  cd "$decks"
  if [ -n "$src" ]; then
    make_bed "$src"; cd "$decks"
    cp "$fl/beds/$src/bed.data" "$d/bed.data"
  else
    # the sweeps' beds: the reduced one on 2 ranks (the demo's), the paper one on 1
    local np=2; [ "$size" = paper ] && np=1
    lmp_np "$np" -in in.bed -var size "$size" -var plugin "$PLUGIN" -var out "$d" -log "$d/log.bed" > "$d/screen.bed"
  fi
  local np=2; [ "$size" = paper ] && np=1
  lmp_np "$np" -in in.walls -var size "$size" -var plugin "$PLUGIN" -var out "$d" "${walls[@]}" -log "$d/log.walls" > "$d/screen.walls"
  lmp_np "$np" -in in.probe -var size "$size" -var plugin "$PLUGIN" -var out "$d" -log "$d/log.probe" > "$d/screen.probe"
  # a bed made from another's bed.data has no log.bed: grep's status 2 must not end the script
  { grep -h '^STAGE' "$d"/log.bed "$d"/log.walls "$d"/log.probe 2>/dev/null || true; } | sed "s/^/  [$name] /"
}

run_one() {  # run_one NAME BED VARS
  local name=$1 bed=$2 vars=$3 d=$fl/runs/$1 restart
  [ -f "$d/done" ] && { echo "flow: $name done"; return 0; }
  if [[ $bed == run:* ]]; then           # continue the steady end state of another run
    local from=${bed#run:}
    run_named "$from"
    restart=$fl/runs/$from/shear.restart
  else
    make_bed "$bed"
    restart=$fl/beds/$bed/agg.restart
  fi
  mkdir -p "$d"
  cd "$decks"
  local t0; t0=$(date +%s)
  # shellcheck disable=SC2086
  eval lmp_np "$NP" -in in.shear -var plugin "$PLUGIN" -var bed "$restart" -var out "$d" \
    $vars -log "$d/log.lammps" > "$d/screen" 2>&1 || { tail -20 "$d/screen"; exit 1; }
  grep -q '^STAGE shear done' "$d/log.lammps" || { tail -20 "$d/screen"; exit 1; }
  gzip -f "$d/series.dat"
  rm -f "$d/scene.dump"
  echo "$(( $(date +%s) - t0 ))" > "$d/done"
  echo "flow: $name done in $(cat "$d/done") s"
}

run_named() {
  local line name bed vars
  line=$(printf '%s\n' "$RUNS" | awk -F'|' -v n="$1" '$1 == n')
  [ -n "$line" ] || { echo "flow/run.sh: no run $1" >&2; exit 1; }
  IFS='|' read -r name bed vars <<< "$line"
  run_one "$name" "$bed" "$vars"
}

if [ "${1:-}" = --list ]; then printf '%s\n' "$RUNS" | cut -d'|' -f1,2; exit 0; fi
names=("$@")
[ ${#names[@]} -gt 0 ] || mapfile -t names < <(printf '%s\n' "$RUNS" | cut -d'|' -f1)
for n in "${names[@]}"; do run_named "$n"; done
