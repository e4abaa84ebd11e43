# Shared by the scene benchmarks (sourced, not run).  Prepares the reduced scene's
# agglomerate once (stages bed, walls, probe into $BENCH_DIR) and runs pieces of its
# shear stage; loop times are read from the log of the shear run itself.
# shellcheck disable=SC1091
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BENCH_DIR=${BENCH_DIR:-$here/bench/out}
SIZE=${SIZE:-reduced}
scene_dir=$here/examples/agglomerate-shear

lmp_np() {  # lmp_np NP args...
  local np=$1; shift
  if [ "$np" -gt 1 ]; then
    mpirun --allow-run-as-root --oversubscribe -np "$np" "$LMP" "$@"
  else
    "$LMP" "$@"
  fi
}

prepare_scene() {  # the prepared agglomerate, made once (2 ranks)
  mkdir -p "$BENCH_DIR"
  [ -f "$BENCH_DIR/agg.restart" ] && return 0
  echo "[bench] preparing the $SIZE scene in $BENCH_DIR (bed, walls, probe)"
  for deck in in.bed in.walls in.probe; do
    (cd "$scene_dir" && lmp_np 2 -in $deck -var plugin "$plugin" -var size "$SIZE" \
       -var out "$BENCH_DIR" -log "$BENCH_DIR/log.${deck#in.}" > "$BENCH_DIR/screen.${deck#in.}" 2>&1) \
      || { tail -20 "$BENCH_DIR/screen.${deck#in.}"; exit 1; }
  done
}

# shear_piece NP TAG args...: a short piece of the shear stage; echoes
# "loop_seconds steps atoms modify_seconds" (modify = time in fixes, LAMMPS's breakdown)
shear_piece() {
  local np=$1 tag=$2; shift 2
  local d="$BENCH_DIR/run.$tag"
  mkdir -p "$d"
  ln -sf "$BENCH_DIR/agg.restart" "$d/agg.restart"
  (cd "$scene_dir" && lmp_np "$np" -in in.shear -var plugin "$plugin" -var size "$SIZE" \
     -var out "$d" -var ndump 1 -var nprof 1 -var images 0 "$@" -log "$d/log.lammps" \
     > "$d/screen" 2>&1) || { tail -20 "$d/screen"; exit 1; }
  # the longest run of the log is the shear run
  awk '/^Loop time/ {loop=$4; n=$9; a=$12} /^Modify / && n >= best {best=n; out=loop" "n" "a" "$3}
       END {print out}' "$d/log.lammps"
}


# breakdown LOG: LAMMPS's timing breakdown of the longest run in LOG, "%total" of Pair,
# Neigh, Comm, Modify, Other and the CPU use, one line
breakdown() {
  awk '/^Loop time/ {n=$9; rec=""; cpu=""}
       /% CPU use/ {cpu=$1}
       /^(Pair|Neigh|Comm|Modify|Other) *\|/ {rec=rec sprintf(" %5.1f", $NF)}
       /^Other *\|/ && n >= best {best=n; out=rec "  CPU " cpu}
       END {print out}' "$1"
}
