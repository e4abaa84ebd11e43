# Shared by the scene benchmarks (sourced, not run).  Prepares the reduced scene's
# agglomerate once (stages bed, walls, probe into $BENCH_DIR) and runs pieces of its
# shear stage; loop times are read from the log of the shear run itself.
# shellcheck disable=SC1091
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
SIZE=${SIZE:-reduced}
# each size prepares its own agglomerate: bench/out (reduced), bench/out-paper, bench/out-tiny
if [ "$SIZE" = reduced ]; then BENCH_DIR=${BENCH_DIR:-$here/bench/out}; else BENCH_DIR=${BENCH_DIR:-$here/bench/out-$SIZE}; fi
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
# "loop_seconds steps atoms modify_seconds cpu_seconds" (modify = time in fixes, LAMMPS's
# breakdown; cpu = the loop time times LAMMPS's "% CPU use", the CPU time of the loop per
# rank, which a busy machine inflates less than the wall clock)
shear_piece() {
  local np=$1 tag=$2; shift 2
  local d="$BENCH_DIR/run.$tag"
  mkdir -p "$d"
  ln -sf "$BENCH_DIR/agg.restart" "$d/agg.restart"
  (cd "$scene_dir" && lmp_np "$np" -in in.shear -var plugin "$plugin" -var size "$SIZE" \
     -var out "$d" -var ndump 1 -var nprof 1 -var images 0 "$@" -log "$d/log.lammps" \
     > "$d/screen" 2>&1) || { tail -20 "$d/screen"; exit 1; }
  # the longest run of the log is the shear run
  awk '/^Loop time/ {loop=$4; n=$9; a=$12} /% CPU use/ {cpu=loop*$1/100}
       /^Modify / && n >= best {best=n; out=loop" "n" "a" "$3" "cpu}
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

# sections LOG: LAMMPS's timing breakdown of the longest run in LOG, the average seconds
# over ranks of Pair Neigh Comm Output Modify Other, one line
sections() {
  awk '/^Loop time/ {n=$9; rec=""}
       /^(Pair|Neigh|Comm|Output|Modify) *\|/ {rec=rec sprintf(" %7.3f", $5)}
       /^Other *\|/ {rec=rec sprintf(" %7.3f", $4); if (n >= best) {best=n; out=rec}}
       END {print out}' "$1"
}

# timestep LOG: the time step of the shear run (the last 'timestep' command of LOG)
timestep_of() { awk '$1 == "timestep" {dt=$2} END {print dt}' "$1"; }

# projection LOOP STEPS DT: the study's full run from one measured piece.  The study's
# run (SPEC 4) is the paper-size scene sheared for 3 s of physical time, so ceil(3 s / dt)
# steps (4.29e6 at its 7e-7 s); the piece's wall time per step times that many steps, in
# hours.  Holds for the point (I, xi) and the stretch of strain the piece ran, on its ranks
PROJECT_SECONDS=${PROJECT_SECONDS:-3}
projection() {
  awk -v s="$1" -v n="$2" -v dt="$3" -v T="$PROJECT_SECONDS" \
    'BEGIN {N = int(T / dt + 0.999999); printf "%.2f", s / n * N / 3600}'
}
