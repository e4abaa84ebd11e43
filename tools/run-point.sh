#!/usr/bin/env bash
# Run one point of a sweep as an independent job: line LINE (1-based, comments not
# counted) of DIR/points.txt, written by tools/sweep.py points DIR.  For a job
# scheduler, e.g. SLURM: sbatch --array=1-16 --wrap "bash tools/run-point.sh DIR \$SLURM_ARRAY_TASK_ID"
#   NP=ranks (default 1); the prepared agglomerate named in the points (-var bed) must exist.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=$1; line=$2; NP=${NP:-1}
# shellcheck disable=SC1091
. "$here/tools/lammps-env.sh"
# shellcheck disable=SC1090
if [ -f "$LAMMPS_ENV" ]; then . "$LAMMPS_ENV"; fi
LMP=${CAPILLARY_LMP:-${LMP:-lmp}}
PLUGIN=${CAPILLARY_PLUGIN:-$PLUGIN_BUILD/capillaryplugin.so}
spec=$(grep -v '^#' "$dir/points.txt" | sed -n "${line}p")
[ -n "$spec" ] || { echo "run-point: no line $line in $dir/points.txt" >&2; exit 1; }
name=${spec%% *}; vars=${spec#* }
out=$(cd "$dir" && pwd)/$name
mkdir -p "$out"
cmd=("$LMP" -in in.shear -var plugin "$PLUGIN" -log "$out/log.lammps")
[ "$NP" -gt 1 ] && cmd=(mpirun --allow-run-as-root --oversubscribe -np "$NP" "${cmd[@]}")
cd "$here/examples/agglomerate-shear"
# shellcheck disable=SC2086
OMP_NUM_THREADS=1 "${cmd[@]}" $vars > "$out/screen" 2>&1 || { tail -20 "$out/screen"; exit 1; }
echo "run-point: $name done ($out)"
