# Shared by the benchmark scripts (sourced, not run): the cached LAMMPS, and the
# median and ratio of loop times.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
plugin=$PLUGIN_BUILD/capillaryplugin.so
export OMP_NUM_THREADS=1

median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.3f", a/b}'; }
