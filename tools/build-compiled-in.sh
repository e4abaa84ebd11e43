#!/usr/bin/env bash
# Build a LAMMPS with CAPILLARY compiled in, for LAMMPS installations without the
# PLUGIN package.  Recipe (what this script does):
#   1. copy a LAMMPS tree (src/, cmake/, lib/) to a scratch place;
#   2. copy src/PAIR_CAPILLARY/*.cpp *.h except the plugin entry point into its src/
#      (LAMMPS's CMake globs src/*.cpp and registers every *Style() in src/*.h);
#   3. configure with PKG_GRANULAR=on and build.
# Usage: tools/build-compiled-in.sh [LAMMPS_TREE]   (default: the reference tree)
# Prints the path of the lmp binary on its last line.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
JOBS=${JOBS:-$(nproc)}
tree=${1:-}
if [ -z "$tree" ]; then
  bash "$here/tools/setup-lammps.sh" >&2
  # shellcheck disable=SC1091
  . "$CACHE/lammps.env"
  tree=$LAMMPS_SOURCE_DIR
fi
[ -f "$tree/src/lammps.h" ] || { echo "no LAMMPS tree at $tree" >&2; exit 1; }

srcs=$(ls "$here"/src/PAIR_CAPILLARY/*.cpp "$here"/src/PAIR_CAPILLARY/*.h | grep -v capillaryplugin)
key=$( (echo "$tree"; cat $srcs) | md5sum | cut -c1-10)
work="$CACHE/compiled-in-$key"
if [ -x "$work/build/lmp" ]; then
  echo "[compiled-in] reusing $work/build/lmp" >&2
  echo "$work/build/lmp"; exit 0
fi
echo "[compiled-in] building LAMMPS with CAPILLARY compiled in ($work, ~2-4 min)" >&2
rm -rf "$CACHE"/compiled-in-*; mkdir -p "$work"
cp -r "$tree/src" "$tree/cmake" "$tree/lib" "$work/"
cp $srcs "$work/src/"
cmake -S "$work/cmake" -B "$work/build" -D CMAKE_BUILD_TYPE=Release -D BUILD_MPI=on \
  -D BUILD_OMP=on -D PKG_GRANULAR=on -D LAMMPS_EXCEPTIONS=on -D WITH_PNG=off -D WITH_JPEG=off \
  -D WITH_FFMPEG=off > "$work/cmake.log" 2>&1 || { tail -30 "$work/cmake.log" >&2; exit 1; }
cmake --build "$work/build" -j "$JOBS" > "$work/build.log" 2>&1 || { tail -40 "$work/build.log" >&2; exit 1; }
# (to a file: 'lmp -h | grep -q' would end lmp with SIGPIPE, failing under pipefail)
"$work/build/lmp" -h > "$work/help.txt" 2>&1 || true
grep -q "granular/capillary" "$work/help.txt" || { echo "style missing in build" >&2; exit 1; }
echo "$work/build/lmp"
