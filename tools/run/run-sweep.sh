#!/usr/bin/env bash
# Run the points of a sweep that are not finished yet, JOBS at a time (default 2), each
# as an independent serial job (tools/run/run-point.sh).  Resumable: a finished point has
# DIR/pNN/done and is skipped, so the same command continues a sweep that was stopped
# (kill it, or run out of time) from the points file.  A finished point's series.dat is
# compressed to series.dat.gz (what tools/analysis/sweep.py analyse reads, and what is committed).
# With CHECKPOINT=N (steps) a point that is stopped continues from its last checkpoint
# when the runner is started again (tools/run/run-point.sh); MAXSTEPS=M stops each point
# after M steps of one invocation.
# Paths in the points are relative to DIR (tools/run/run-point.sh resolves them there), so a
# clone elsewhere runs the same points from any current directory.
# A point with DIR/NAME/stopped (a line saying why) ended before its end and cannot be
# continued (its checkpoints are gone): it is skipped too, and analysed as far as it ran
# (tools/analysis/collapse.py); delete that file to run the point again from the start.
# Run one runner per DIR at a time; KEEP_CLAIMS=1 adds workers to a runner that is
# already going (its claims are kept, so the new workers take other points).
# COMMIT=1 commits each finished point (NAME/done, series.dat.gz, profile.dat) as it
# finishes, alone in its own commit (DIR in a git clone): work staged meanwhile stays
# staged, outside it.
#   bash tools/run/run-sweep.sh DIR [JOBS]
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
dir=$(cd "$1" && pwd); jobs=${2:-2}
claims="$dir/.claims"
[ "${KEEP_CLAIMS:-0}" = 1 ] || rm -rf "$claims"    # claims of a runner that was stopped
mkdir -p "$claims"
n=$(grep -vc '^#' "$dir/points.txt")
commit_point() {
  local name=$1 try files=("$1/done" "$1/series.dat.gz")
  [ -f "$dir/$name/profile.dat" ] && files+=("$name/profile.dat")
  for try in 1 2 3 4 5 6; do
    # 'commit -- paths' takes those paths only; a failure is most likely the other
    # worker's commit holding the index lock: wait and try again
    if (cd "$dir" && git add -- "${files[@]}" &&
        git commit -q -m "$(basename "$dir"): $name done in $(cat "$dir/$name/done") s (tools/run/run-sweep.sh)" \
          -- "${files[@]}"); then
      echo "run-sweep: $name committed"; return 0
    fi
    sleep $((try * 2))
  done
  echo "run-sweep: $name: the commit failed (its files are in $dir/$name)"
}
worker() {
  local line name
  for line in $(seq 1 "$n"); do
    name=$(grep -v '^#' "$dir/points.txt" | sed -n "${line}p" | cut -d' ' -f1)
    [ -f "$dir/$name/done" ] || [ -f "$dir/$name/stopped" ] && continue
    mkdir "$claims/$name" 2>/dev/null || continue      # another worker has it
    t0=$(date +%s)
    bash "$here/tools/run/run-point.sh" "$dir" "$line" > "$claims/$name/out" 2>&1
    rc=$?
    # wall seconds of every invocation of a point that was stopped and continued
    # (a point that stopped before LAMMPS started, a missing bed, has no folder)
    if [ -d "$dir/$name" ]; then
      prev=$(cat "$dir/$name/elapsed" 2>/dev/null || echo 0)
      echo "$(( prev + $(date +%s) - t0 ))" > "$dir/$name/elapsed"
    fi
    if [ "$rc" = 0 ]; then
      gzip -f "$dir/$name/series.dat"
      mv "$dir/$name/elapsed" "$dir/$name/done"
      echo "run-sweep: $name done in $(cat "$dir/$name/done") s"
      [ "${COMMIT:-0}" = 1 ] && commit_point "$name"
    elif [ "$rc" = 3 ]; then
      echo "run-sweep: $name stopped, resumable: $(tail -1 "$claims/$name/out")"
    else
      echo "run-sweep: $name FAILED (see $dir/$name/screen)"; cat "$claims/$name/out"
    fi
  done
}
for _ in $(seq 1 "$jobs"); do worker & sleep 1; done
wait
left=0; stopped=0
for name in $(grep -v '^#' "$dir/points.txt" | cut -d' ' -f1); do
  if [ -f "$dir/$name/done" ]; then :
  elif [ -f "$dir/$name/stopped" ]; then stopped=$((stopped + 1))
  else left=$((left + 1)); fi
done
echo "run-sweep: $left of $n points not finished, $stopped stopped before their end"
