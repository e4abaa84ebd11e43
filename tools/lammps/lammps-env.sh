# Sourced by the build, test, demo and bench scripts: which LAMMPS, where its cache is,
# and where the plugin is built for it.
#   LAMMPS_VERSION=2026 (default) | 2025 | 2021
#   CAPILLARY_CACHE (default ~/.cache/capillary)
# Sets CACHE, LAMMPS_VERSION, LAMMPS_ENV (the env file tools/lammps/setup-lammps.sh writes) and
# PLUGIN_BUILD (build/ for the default version, build-<version>/ for the others).
CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
LAMMPS_VERSION=${LAMMPS_VERSION:-2026}
export LAMMPS_VERSION
LAMMPS_ENV="$CACHE/lammps-$LAMMPS_VERSION.env"
_top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [ "$LAMMPS_VERSION" = 2026 ]; then PLUGIN_BUILD="$_top/build"; else PLUGIN_BUILD="$_top/build-$LAMMPS_VERSION"; fi
unset _top
# The cores for builds and ctest.  GNU nproc honours OMP_NUM_THREADS, which the scripts
# set to 1 for the LAMMPS runs (one thread per MPI rank): a build started after that ran
# with -j 1 (issue 33, defect 6).  Every script counts cores through this.
capillary_cores() { env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc; }
