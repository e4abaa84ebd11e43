#!/usr/bin/env bash
# Where the shear stage's time goes, by function: perf samples of one piece of the reduced
# scene's shear (1 rank, the decks' defaults or the options given), grouped into the parts
# of the step (LAMMPS's contact model, the bridge engine, neighbour lists, integration,
# communication, the averaging fixes, the rest), each as a share of the samples.
#   STRAIN=0.03 [SIZE=reduced] bash bench/scene_perf.sh [deck options, e.g. -var wallcap 0]
# Needs perf (linux-perf) and a kernel that allows it (perf_event_paranoid <= 1, or root).
set -euo pipefail
. "$(dirname "$0")/scene_lib.sh"
strain=${STRAIN:-0.03}
prepare_scene
d="$BENCH_DIR/run.perf"
mkdir -p "$d"
ln -sf "$BENCH_DIR/agg.restart" "$d/agg.restart"
(cd "$scene_dir" && perf record -F 499 -o "$d/perf.data" -- "$LMP" -in in.shear -var plugin "$plugin" \
   -var size "$SIZE" -var out "$d" -var ndump 1 -var nprof 1 -var images 0 -var strain "$strain" \
   -var I_target 0.035 -var gamma_s 0.1 -var Mevery 1000 "$@" -log "$d/log.lammps" > "$d/screen" 2>&1) \
  || { tail -20 "$d/screen"; exit 1; }
perf report -i "$d/perf.data" --no-children --sort symbol --stdio 2> /dev/null \
  | /usr/bin/python3 "$(dirname "$0")/perf_groups.py"
echo "LAMMPS's own breakdown (Pair Neigh Comm Modify Other %, CPU): $(breakdown "$d/log.lammps")"
