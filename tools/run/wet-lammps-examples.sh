#!/usr/bin/env bash
# LAMMPS's own pour decks made wet as a new user would (issue 23, defect 0): the dry pair
# style swapped for ours with the liquid words, fix property/atom d_liquid and fix
# capillary/wet added, the bridge count and the liquid balance on the thermo line.  Each
# runs unchanged otherwise, on 1 and 2 ranks; the script prints, per run, the bridges at
# the end of the pour run and at the next set-up, and the total liquid against what was
# added.  The decks are read from a LAMMPS source tree (the upstream tarball's examples/,
# which tools/lammps/setup-lammps.sh does not unpack):
#   LAMMPS_EXAMPLES=/path/to/lammps/examples bash tools/run/wet-lammps-examples.sh
# e.g. from the tarball apt-get source fetched:
#   tar xzf lammps_20260704+dfsg.orig.tar.gz examples/pour examples/granular
# Decks: examples/pour/in.pour (3 000 spheres, lj), examples/pour/in.pour.2d (2D, 1 000),
# examples/granular/in.pour.drum (two pours, fix balance shift, wall/gran/region, a JKR
# type, delete_atoms with ID compression straight after the pour; 4 Feb 2025 and later).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
ex=${LAMMPS_EXAMPLES:?set LAMMPS_EXAMPLES to a LAMMPS examples/ folder}
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
out=${OUT:-$(mktemp -d /tmp/wet-examples.XXXX)}
mkdir -p "$out"
export OMP_NUM_THREADS=1
obs='variable nb equal f_CAPILLARY_BRIDGES[1]\nvariable tot equal f_CAPILLARY_BRIDGES[8]\nvariable added equal f_CAPILLARY_BRIDGES[11]'
liq="plugin load $PLUGIN\nfix liq all property/atom d_liquid ghost yes"

wet_pour() {    # 3D chute pour: gran/hooke/history -> gran/hooke/history/capillary
  sed -e "s|^pair_style.*gran/hooke/history \(.*\)$|$liq\npair_style gran/hooke/history/capillary \1|" \
      -e 's|^pair_coeff.*|pair_coeff * * capillary 0.5 0 volume 0.01|' \
      -e "s|^fix\s*ins all pour.*|&\nfix wet all capillary/wet 0.05\n$obs|" \
      -e 's|^thermo_style.*|thermo_style custom step atoms ke v_nb v_tot v_added|' "$ex/pour/in.pour"
}
wet_pour2d() {  # 2D pour: gran/hertz/history has no capillary twin; gran/hooke/history/capillary, same constants
  sed -e "s|^pair_style.*|$liq\npair_style gran/hooke/history/capillary 4000.0 NULL 100.0 NULL 0.5 0|" \
      -e 's|^pair_coeff.*|pair_coeff * * capillary 0.5 0 volume 0.01|' \
      -e "s|^fix\s*3 all enforce2d|&\nfix wet all capillary/wet 0.05\n$obs|" \
      -e 's|^thermo_style.*|thermo_style custom step atoms ke v_nb v_tot v_added|' \
      -e 's|^run\s*25000|run 25000\nrun 5000|' "$ex/pour/in.pour.2d"
}
wet_drum() {    # pair granular -> granular/capillary, liquid words on both pair_coeff lines
  sed -e "s|^pair_style\s*granular\s*$|$liq\npair_style granular/capillary|" \
      -e 's|^\(pair_coeff .*\)$|\1 capillary 0.5 0 volume 0.01|' \
      -e "s|^fix\s*ins2 all pour.*|&\nfix wet all capillary/wet 0.05\n$obs|" \
      -e 's|^thermo_style.*|thermo_style custom step atoms ke v_theta v_nb v_tot v_added|' \
      "$ex/granular/in.pour.drum"
}

run_one() {     # run_one NAME NP
  local name=$1 np=$2 d=$out/$1.$2 t0
  mkdir -p "$d"
  "wet_${name}" > "$d/in.deck"
  t0=$(date +%s)
  (cd "$d" && mpirun --allow-run-as-root --oversubscribe -np "$np" "$LMP" -in in.deck \
     -log log.lammps > screen 2>&1) || { echo "$name, $np rank(s): FAILED"; grep -m1 ERROR "$d/screen"; return 1; }
  # the last thermo row of each run and the first of the next: bridges, liquid, added
  awk -v name="$name" -v np="$np" -v s="$(( $(date +%s) - t0 ))" '
    /^ +Step/ { hdr = 1; first = 1; run++; next }
    /^Loop time/ { hdr = 0; printf "%s, %d rank(s), run %d ends: %s bridges, liquid %s of %s added\n", name, np, run, nb, tot, add; next }
    hdr && NF >= 5 && $1 ~ /^[0-9]+$/ {
      nb = $(NF-2); tot = $(NF-1); add = $NF
      if (first && run > 1) printf "%s, %d rank(s), run %d starts: %s bridges\n", name, np, run, nb
      first = 0 }
    END { printf "%s, %d rank(s): %d s\n", name, np, s }' "$d/log.lammps"
}

status=0
for name in pour pour2d drum; do
  case $name in pour) f=$ex/pour/in.pour ;; pour2d) f=$ex/pour/in.pour.2d ;; drum) f=$ex/granular/in.pour.drum ;; esac
  [ -f "$f" ] || { echo "$name: $f not in this LAMMPS, skipped"; continue; }
  for np in 1 2; do run_one "$name" "$np" || status=1; done
done
echo "decks and logs in $out"
exit $status
