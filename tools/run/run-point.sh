#!/usr/bin/env bash
# Run one point of a sweep as an independent job: line LINE (1-based, comments not
# counted) of DIR/points.txt, written by tools/analysis/sweep.py points DIR.  For a job
# scheduler, e.g. SLURM: sbatch --array=1-16 --wrap "bash tools/run/run-point.sh DIR \$SLURM_ARRAY_TASK_ID"
#   NP=ranks (default 1); the prepared agglomerate named in the points (-var bed) must exist.
#   CHECKPOINT=N: a restart every N steps (in.shear's -var checkpoint), so that a point
#     that was stopped (killed, out of time) continues from its newest complete
#     checkpoint when it is run again, instead of from the start;
#   MAXSTEPS=M: stop after M steps of this invocation (a batch time limit), resumable.
#   DRYRUN=1: print the LAMMPS command line (paths resolved) and exit, running nothing.
# Paths in the points (-var bed, -var out) that are not absolute are relative to DIR, as
# sweep.py writes them: they are resolved there, whatever the current directory.
# Exit status: 0 finished, 3 stopped and resumable, 1 failed.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
dir=$1; line=$2; NP=${NP:-1}
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
if [ -f "$LAMMPS_ENV" ]; then . "$LAMMPS_ENV"; fi
LMP=${CAPILLARY_LMP:-${LMP:-lmp}}
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
# absolute: LAMMPS runs in the point's own copy of the decks (below)
case $PLUGIN in /*) ;; *) PLUGIN=$PWD/$PLUGIN ;; esac
spec=$(grep -v '^#' "$dir/points.txt" | sed -n "${line}p")
[ -n "$spec" ] || { echo "run-point: no line $line in $dir/points.txt" >&2; exit 1; }
name=${spec%% *}; vars=${spec#* }
sweepdir=$(cd "$dir" && pwd)
# the path variables (sweep.py PATH_VARS) resolved against the sweep's folder
read -r -a words <<< "$vars"
bed=""
for ((k = 0; k + 2 < ${#words[@]}; k++)); do
  if [ "${words[k]}" = -var ] && { [ "${words[k+1]}" = bed ] || [ "${words[k+1]}" = out ]; } \
     && [ "${words[k+2]:0:1}" != / ]; then
    words[k+2]=$sweepdir/${words[k+2]}
  fi
  [ "${words[k]}" = -var ] && [ "${words[k+1]}" = bed ] && bed=${words[k+2]}
done
vars="${words[*]}"
out=$sweepdir/$name
if [ "${DRYRUN:-0}" = 1 ]; then
  echo "run-point: $name: $LMP -in in.shear -var plugin $PLUGIN $vars (in $out/.deck, a copy of $here/examples/agglomerate-shear's decks)"
  exit 0
fi
# the prepared bed must exist (beds are not committed: the sweep's README says how each
# is made); say so before LAMMPS starts, not in a LAMMPS ERROR per point
if [ -n "$bed" ] && [ ! -f "$bed" ]; then
  echo "run-point: $name: the bed $bed does not exist; make it first (see $dir/README.md)" >&2
  exit 1
fi
mkdir -p "$out"
load=1
[[ " $vars " == *" -var load 0 "* ]] && load=0

# the step of a checkpoint, if LAMMPS reads it whole (a checkpoint being written when
# the run was killed is cut short and does not read)
restart_step() {
  printf '%s\n' 'if "${load} == 1" then "plugin load ${plugin}"' 'read_restart ${file}' \
    'print "CHECKPOINT_STEP $(step)"' > "$out/.check.in"
  local o
  o=$(OMP_NUM_THREADS=1 "$LMP" -in "$out/.check.in" -var load "$load" -var plugin "$PLUGIN" \
      -var file "$1" -log none 2>&1) || return 1
  printf '%s\n' "$o" | sed -n 's/^CHECKPOINT_STEP \([0-9]*\)$/\1/p' | tail -1
}

resume=0; log=$out/log.lammps
best=""; bstep=-1
for f in "$out"/checkpoint.a.restart "$out"/checkpoint.b.restart "$out"/checkpoint.c.restart; do
  [ -f "$f" ] || continue
  st=$(restart_step "$f") || continue
  [ -n "$st" ] && [ "$st" -gt "$bstep" ] && { best=$f; bstep=$st; }
done
if [ -n "$best" ]; then
  ln -sf "$(basename "$best")" "$out/resume.restart"
  resume=1; log=$out/log.$bstep.lammps
  echo "run-point: $name continues from step $bstep ($(basename "$best"))"
fi
# LAMMPS reads its input a line at a time while it runs, so a deck edited during a sweep
# would change (or break) the points that are running: each invocation runs a private
# copy of the scene's decks, taken when it starts, in DIR/NAME/.deck
scene=$here/examples/agglomerate-shear
rm -rf "$out/.deck.new"; mkdir "$out/.deck.new"
cp "$scene"/in.* "$scene"/*.in "$out/.deck.new/"
rm -rf "$out/.deck"; mv "$out/.deck.new" "$out/.deck"
cmd=("$LMP" -in in.shear -var plugin "$PLUGIN" -log "$log")
[ "$NP" -gt 1 ] && cmd=(mpirun --allow-run-as-root --oversubscribe -np "$NP" "${cmd[@]}")
cd "$out/.deck"
screen=$out/screen; [ "$resume" = 1 ] && screen=$out/screen.$bstep
# shellcheck disable=SC2086
OMP_NUM_THREADS=1 "${cmd[@]}" $vars -var resume "$resume" -var checkpoint "${CHECKPOINT:-0}" \
  -var maxsteps "${MAXSTEPS:-0}" > "$screen" 2>&1 || { tail -20 "$screen"; exit 1; }
if grep -q '^STAGE shear stopped' "$log"; then
  echo "run-point: $name $(grep '^STAGE shear stopped' "$log" | tail -1 | cut -c7-)"
  exit 3
fi
grep -q '^STAGE shear done' "$log" || { tail -20 "$screen"; exit 1; }
if [ "$resume" = 1 ]; then
  python3 "$here/tools/analysis/join_parts.py" "$out"
fi
rm -rf "$out"/checkpoint.[abc].restart "$out/resume.restart" "$out/.check.in" "$out/.deck"
echo "run-point: $name done ($out)"
