#!/usr/bin/env bash
# Fetch and build the reference LAMMPS (29Sep2021 update 2, Debian 12's source package)
# once, and cache it outside the clone.  Prints nothing but progress; on success the
# file $CAPILLARY_CACHE/lammps.env holds LAMMPS_SOURCE_DIR, LAMMPS_BUILD_DIR and LMP.
#
# Re-running is cheap: the build is reused while the source version and the option set
# (hashed into the build directory name) match.
set -euo pipefail

CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$CACHE"

log() { echo "[setup-lammps] $*"; }

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

# ---------------------------------------------------------------------------
# 1. Debian packages (only Debian's).
PKGS="cmake g++ make dpkg-dev openmpi-bin libopenmpi-dev libfftw3-dev libpng-dev zlib1g-dev
      googletest libgtest-dev python3-numpy python3-matplotlib"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done

# ---------------------------------------------------------------------------
# 2. A deb-src entry derived from the machine's own apt sources: every enabled
#    'deb' entry for this release gets a 'deb-src' twin.  No host is written here.
add_deb_src() {
  local codename out
  codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  out=/etc/apt/sources.list.d/capillary-deb-src.sources
  : > "$out.tmp"
  shopt -s nullglob
  for f in /etc/apt/sources.list.d/*.sources; do
    [ "$f" = "$out" ] && continue
    # deb822 stanzas: keep those of this release, turn 'deb' into 'deb-src'.
    awk -v cn="$codename" 'BEGIN{RS=""; ORS="\n\n"}
      /(^|\n)Types:[^\n]*deb/ && (cn=="" || $0 ~ ("Suites:[^\n]*" cn)) {
        gsub(/Types:[^\n]*/, "Types: deb-src"); print }' "$f" >> "$out.tmp"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    grep -E '^[[:space:]]*deb[[:space:]]' "$f" | { [ -n "$codename" ] && grep -E "[[:space:]]$codename([[:space:]]|-)" || cat; } |
      sed -E 's/^[[:space:]]*deb[[:space:]]/deb-src /' | while read -r line; do
        # one-line form -> deb822 so both kinds live in one file
        set -- $line; shift
        opts=""; if [[ "$1" == \[* ]]; then opts=$1; shift; fi
        uri=$1; suite=$2; shift 2
        printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: %s\n\n' "$uri" "$suite" "$*"
      done >> "$out.tmp"
  done
  shopt -u nullglob
  if [ -s "$out.tmp" ]; then as_root mv "$out.tmp" "$out"; else rm -f "$out.tmp"; fi
}

need_update=0
[ -n "$missing" ] && need_update=1
SRC_ROOT="$CACHE/src"
have_src() { compgen -G "$SRC_ROOT/lammps-*/src/version.h" >/dev/null; }
if ! have_src; then
  add_deb_src
  need_update=1
fi
if [ "$need_update" = 1 ]; then
  log "apt-get update"
  as_root apt-get update -qq || log "apt-get update reported errors; continuing"
fi
if [ -n "$missing" ]; then
  log "installing:$missing"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

# ---------------------------------------------------------------------------
# 3. The source tree.
if ! have_src; then
  log "apt-get source lammps"
  rm -rf "$SRC_ROOT"; mkdir -p "$SRC_ROOT"
  (cd "$SRC_ROOT" && apt-get source -qq lammps >/dev/null)
fi
have_src || { log "apt-get source lammps gave no tree"; exit 1; }
LAMMPS_SOURCE_DIR=$(dirname "$(dirname "$(compgen -G "$SRC_ROOT/lammps-*/src/version.h" | head -1)")")
VERSION=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$LAMMPS_SOURCE_DIR/src/version.h")
log "LAMMPS source: $LAMMPS_SOURCE_DIR ($VERSION)"

# ---------------------------------------------------------------------------
# 4. The build.  The option list is the cache key.
OPTS="-D CMAKE_BUILD_TYPE=Release -D BUILD_MPI=on -D BUILD_OMP=on -D BUILD_SHARED_LIBS=on
 -D LAMMPS_EXCEPTIONS=on -D PKG_GRANULAR=on -D PKG_PLUGIN=on -D PKG_KSPACE=on -D FFT=FFTW3
 -D WITH_PNG=on -D WITH_JPEG=off -D WITH_FFMPEG=off -D WITH_GZIP=on -D LAMMPS_SIZES=smallbig"
KEY=$(echo "$VERSION $OPTS" | md5sum | cut -c1-10)
BUILD="$CACHE/build-$KEY"
if [ ! -x "$BUILD/lmp" ] || [ ! -f "$BUILD/.capillary-ok" ]; then
  log "building LAMMPS in $BUILD (about 2-4 minutes on 2 cores)"
  mkdir -p "$BUILD"
  # shellcheck disable=SC2086
  cmake -S "$LAMMPS_SOURCE_DIR/cmake" -B "$BUILD" $OPTS > "$BUILD/cmake.log" 2>&1 \
    || { tail -30 "$BUILD/cmake.log"; exit 1; }
  cmake --build "$BUILD" -j "$JOBS" > "$BUILD/build.log" 2>&1 \
    || { tail -40 "$BUILD/build.log"; exit 1; }
  echo "lammps-smoke" | "$BUILD/lmp" -h >/dev/null
  touch "$BUILD/.capillary-ok"
else
  log "reusing cached LAMMPS build $BUILD"
fi

cat > "$CACHE/lammps.env" <<EOT
LAMMPS_SOURCE_DIR=$LAMMPS_SOURCE_DIR
LAMMPS_BUILD_DIR=$BUILD
LAMMPS_VERSION="$VERSION"
LMP=$BUILD/lmp
EOT
log "ready: $BUILD/lmp"
