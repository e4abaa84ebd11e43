#!/usr/bin/env bash
# Where the shear stage's time goes: one piece of the scene's shear (in.shear, wet,
# tracked, the point of scene_options.sh unless POINT says otherwise) on NP ranks with
# LAMMPS's 'timer full' (its per-section breakdown, min/avg/max over ranks), and either
#   perf (default): perf samples of every rank grouped into the parts of the step
#     (perf_groups.py), each as a share of the samples; or
#   CALLGRIND=1: instructions of the time-stepping loop alone (valgrind callgrind on rank
#     0 of NP, collected inside Verlet::run), inclusive per part of the step and per fix
#     (scene_parts.py).  They repeat whatever else the machine does; MPI's waiting is
#     not in them (use NP=1 for a rank that never waits).
#   STRAIN=0.03 [SIZE=reduced|paper] [NP=1] [CALLGRIND=1] [POINT="-var ..."] \
#     [PLUGIN=other/capillaryplugin.so TAG=old] bash bench/scene_perf.sh [deck options, e.g. -var wallcap 0]
# perf needs linux-perf and perf_event_paranoid <= 1 (or root).
set -euo pipefail
. "$(dirname "$0")/scene_lib.sh"
strain=${STRAIN:-0.03}; np=${NP:-1}; cg=${CALLGRIND:-0}
point=${POINT:-"-var I_target 0.035 -var gamma_s 0.1 -var Mevery 1000"}
prepare_scene
plugin=${PLUGIN:-$plugin}
d="$BENCH_DIR/run.perf${TAG:-}"
rm -rf "$d"; mkdir -p "$d"
ln -sf "$BENCH_DIR/agg.restart" "$d/agg.restart"
# the decks, copied, with 'timer full' ahead of everything (no other change)
decks=$(mktemp -d)
trap 'rm -rf "$decks"' EXIT
cp "$scene_dir"/in.shear "$scene_dir"/walls.in "$decks/"
{ echo "timer full"; cat "$scene_dir/params.in"; } > "$decks/params.in"
args=(-in in.shear -var plugin "$plugin" -var size "$SIZE" -var out "$d" -var ndump 1
      -var nprof 1 -var images 0 -var strain "$strain")
# shellcheck disable=SC2206
args+=($point "$@" -log "$d/log.lammps")
mpi=()
[ "$np" -gt 1 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np "$np")
if [ "$cg" = 1 ]; then
  # every rank runs under valgrind (the ranks must keep pace), rank 0's file is read
  out="$d/callgrind.0"
  [ "$np" -gt 1 ] && out="$d/callgrind.%q{OMPI_COMM_WORLD_RANK}"
  (cd "$decks" && "${mpi[@]}" valgrind --tool=callgrind --collect-atstart=no \
     "--toggle-collect=LAMMPS_NS::Verlet::run(int)" --callgrind-out-file="$out" \
     "$LMP" "${args[@]}" > "$d/screen" 2>&1) || { tail -20 "$d/screen"; exit 1; }
  callgrind_annotate --inclusive=yes --threshold=100 "$d/callgrind.0" 2> /dev/null \
    | /usr/bin/python3 "$(dirname "$0")/scene_parts.py"
else
  (cd "$decks" && perf record -F 499 -o "$d/perf.data" -- "${mpi[@]}" "$LMP" "${args[@]}" \
     > "$d/screen" 2>&1) || { tail -20 "$d/screen"; exit 1; }
  perf report -i "$d/perf.data" --no-children --sort symbol --stdio 2> /dev/null \
    | /usr/bin/python3 "$(dirname "$0")/perf_groups.py"
fi
echo "LAMMPS's own breakdown of the shear run (timer full), $np ranks:"
awk '/^Loop time/ {n=$9; buf=""; on=1} on {buf=buf $0 "\n"}
     /^Other *\|/ {on=0; if (n >= best) {best=n; out=buf}} END {printf "%s", out}' "$d/log.lammps" \
  | grep -E "Loop time|CPU use|^Section|^-----|^(Pair|Neigh|Comm|Output|Modify|Other) "
