#!/usr/bin/env bash
# Build a LAMMPS with CAPILLARY compiled in, for LAMMPS installations without the
# PLUGIN package.  Recipe (what this script does):
#   1. copy a LAMMPS tree (src/, cmake/, and lib/ if it has one) to a scratch place;
#   2. copy src/PAIR_CAPILLARY/*.cpp *.h except the plugin entry point into its src/
#      (LAMMPS's CMake globs src/*.cpp and registers every *Style() in src/*.h);
#   3. configure with PKG_GRANULAR=on and build.
# Usage: tools/lammps/build-compiled-in.sh [LAMMPS_TREE]
#   (default: the tree of LAMMPS_VERSION=2026|2025|2021, fetched by tools/lammps/setup-lammps.sh)
# Prints the path of the lmp binary on its last line.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
JOBS=${JOBS:-$(capillary_cores)}
tree=${1:-}
if [ -z "$tree" ]; then
  bash "$here/tools/lammps/setup-lammps.sh" >&2
  # shellcheck disable=SC1091
  . "$LAMMPS_ENV"
  tree=$LAMMPS_SOURCE_DIR
fi
[ -f "$tree/src/lammps.h" ] || { echo "no LAMMPS tree at $tree" >&2; exit 1; }

srcs=$(ls "$here"/src/PAIR_CAPILLARY/*.cpp "$here"/src/PAIR_CAPILLARY/*.h | grep -v capillaryplugin)
# one build directory per LAMMPS tree, rebuilt incrementally when our sources change
key=$(echo "$tree" | md5sum | cut -c1-10)
work="$CACHE/compiled-in-$key"
if [ ! -f "$work/.copied" ]; then
  echo "[compiled-in] copying $tree to $work" >&2
  rm -rf "$work"; mkdir -p "$work"
  cp -r "$tree/src" "$tree/cmake" "$work/"
  if [ -d "$tree/lib" ]; then cp -r "$tree/lib" "$work/"; fi
  touch "$work/.copied"
fi
# our files in its src/: copied only when changed (so make rebuilds only those);
# files of ours that no longer exist are removed
changed=0
for f in $srcs; do
  cmp -s "$f" "$work/src/$(basename "$f")" || { cp "$f" "$work/src/"; changed=1; }
done
if [ -f "$work/ours.txt" ]; then
  for f in $(cat "$work/ours.txt"); do
    [ -f "$here/src/PAIR_CAPILLARY/$f" ] || { rm -f "$work/src/$f"; changed=1; }
  done
fi
for f in $srcs; do basename "$f"; done > "$work/ours.txt"
if [ -x "$work/build/lmp" ] && [ "$changed" = 0 ]; then
  echo "[compiled-in] reusing $work/build/lmp" >&2
  echo "$work/build/lmp"; exit 0
fi
echo "[compiled-in] building LAMMPS with CAPILLARY compiled in ($work; 3-7 min the first time)" >&2
cmake -S "$work/cmake" -B "$work/build" -D CMAKE_BUILD_TYPE=Release -D BUILD_MPI=on \
  -D BUILD_OMP=on -D PKG_GRANULAR=on -D LAMMPS_EXCEPTIONS=on -D BUILD_TOOLS=off -D WITH_PNG=off -D WITH_JPEG=off \
  -D WITH_FFMPEG=off > "$work/cmake.log" 2>&1 || { tail -30 "$work/cmake.log" >&2; exit 1; }
cmake --build "$work/build" -j "$JOBS" > "$work/build.log" 2>&1 || { tail -40 "$work/build.log" >&2; exit 1; }
# (to a file: 'lmp -h | grep -q' would end lmp with SIGPIPE, failing under pipefail)
"$work/build/lmp" -h > "$work/help.txt" 2>&1 || true
grep -q "granular/capillary" "$work/help.txt" || { echo "style missing in build" >&2; exit 1; }
echo "$work/build/lmp"
