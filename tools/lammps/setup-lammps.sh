#!/usr/bin/env bash
# Fetch and build one of the supported LAMMPS versions from Debian's source packages,
# once, and cache it outside the clone.
#
#   LAMMPS_VERSION=2026 (default) | 2025 | 2021   bash tools/lammps/setup-lammps.sh
#
#   version  Debian suite        source package (pinned)          LAMMPS
#   2026     unstable (sid)      lammps=20260704+dfsg-2           4 Jul 2026
#   2025     13 (trixie)         lammps=20250204+dfsg.1-2         4 Feb 2025
#   2021     12 (bookworm)       lammps=20220106.git7586adbb6a+ds1-2   29 Sep 2021 update 2
#
# LAMMPS_DEBIAN_VERSION=... overrides the pin (for example when unstable has moved on).
#
# The deb-src entries are derived at run time from the machine's own apt sources (their
# URIs and keyrings, with the suite names above) and live in a private apt directory under
# the cache: the machine's apt configuration is not changed.  Only the upstream tarball
# (*.orig.tar.*) is used; it is checked against the SHA-256 of the Sources index, and only
# its src/, cmake/ and examples/plugins/ are unpacked.
#
# On success $CACHE/lammps-$LAMMPS_VERSION.env holds LAMMPS_SOURCE_DIR, LAMMPS_BUILD_DIR,
# LAMMPS_VERSION_STRING and LMP.  The build is reused while the source version and the
# option set (hashed into the build directory name) match.
set -euo pipefail

CACHE=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}
# every core, whatever OMP_NUM_THREADS says (nproc honours it; tools/lammps/lammps-env.sh
# capillary_cores, which this script does not source, counts the same way)
JOBS=${JOBS:-$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)}
V=${LAMMPS_VERSION:-2026}
mkdir -p "$CACHE"

log() { echo "[setup-lammps $V] $*"; }
die() { echo "[setup-lammps $V] ERROR: $*" >&2; exit 1; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

case "$V" in
  2026) SUITE=sid;      PIN=20260704+dfsg-2 ;;
  2025) SUITE=trixie;   PIN=20250204+dfsg.1-2 ;;
  2021) SUITE=bookworm; PIN=20220106.git7586adbb6a+ds1-2 ;;
  *) die "LAMMPS_VERSION=$V is not one of 2026, 2025, 2021" ;;
esac
PIN=${LAMMPS_DEBIAN_VERSION:-$PIN}

# ---------------------------------------------------------------------------
# 1. Debian packages (only Debian's).
PKGS="cmake g++ make xz-utils openmpi-bin libopenmpi-dev libfftw3-dev libpng-dev zlib1g-dev
      googletest libgtest-dev python3-numpy python3-matplotlib"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  log "installing:$missing"
  as_root apt-get update -qq || log "apt-get update reported errors; continuing"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

SRC="$CACHE/src-$PIN"
have_src() { [ -f "$SRC/src/version.h" ] && [ -f "$SRC/cmake/CMakeLists.txt" ]; }

# ---------------------------------------------------------------------------
# 2. A private apt directory whose deb-src entries are derived from the machine's own
#    'deb' entries: the same URIs and keyrings, the three suites above.  No host name is
#    written into this repository.
APT="$CACHE/apt"
aptopts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$APT/sources.list.d"
         -o "Dir::State::Lists=$APT/lists" -o "Dir::Cache=$APT/cache"
         -o "Dir::State::status=/var/lib/dpkg/status" -o "APT::Sandbox::User=root")

write_private_sources() {
  local out="$APT/sources.list.d/capillary.sources" codename
  codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  [ -n "$codename" ] || die "/etc/os-release names no VERSION_CODENAME"
  mkdir -p "$APT/sources.list.d" "$APT/lists/partial" "$APT/cache/archives/partial"
  shopt -s nullglob
  {
    # deb822 stanzas of Types deb whose Suites hold the release itself (not -security,
    # -updates or third-party suites): their URIs and Signed-By.
    for f in /etc/apt/sources.list.d/*.sources; do
      awk -v cn="$codename" 'BEGIN{RS=""; FS="\n"} {
        t=""; u=""; s=""; k=""; en=1
        for (i=1; i<=NF; i++) { l=$i; if (l ~ /^#/) continue
          if (l ~ /^Types:/) t=l
          else if (l ~ /^URIs:/) { sub(/^URIs:[ \t]*/, "", l); u=l }
          else if (l ~ /^Suites:/) { sub(/^Suites:[ \t]*/, "", l); s=" " l " " }
          else if (l ~ /^Signed-By:/) { sub(/^Signed-By:[ \t]*/, "", l); k=l }
          else if (l ~ /^Enabled:[ \t]*no/) en=0 }
        if (k ~ /^-/) k=""
        if (en && t ~ /[ \t]deb([ \t]|$)/ && index(s, " " cn " ")) {
          n=split(u, U, " "); for (j=1; j<=n; j++) print U[j] "|" k } }' "$f"
    done
    # one-line form: deb [options] URI suite components...
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      awk -v cn="$codename" '$1 == "deb" { i=2; k=""
          if ($2 ~ /^\[/) { while (i <= NF) { if ($i ~ /signed-by=/) { k=$i; sub(/.*signed-by=/, "", k); sub(/\]$/, "", k) }
                                              if ($i ~ /\]$/) { i++; break }; i++ } }
          if ($(i+1) == cn) print $i "|" k }' "$f"
    done
  } | sort -u | awk -F'|' '{ printf "Types: deb-src\nURIs: %s\nSuites: sid trixie bookworm\nComponents: main\n", $1
                             if ($2 != "") printf "Signed-By: %s\n", $2; printf "\n" }' > "$out.new"
  shopt -u nullglob
  [ -s "$out.new" ] || die "no '$codename' archive in the machine's apt sources to derive deb-src entries from"
  mv "$out.new" "$out"
}

# the Sources stanza of the pinned version (showsrc lists every suite's)
srcinfo() { apt-cache "${aptopts[@]}" showsrc lammps 2>/dev/null |
              awk -v v="$PIN" 'BEGIN{RS=""; ORS="\n\n"} index($0, "\nVersion: " v "\n") {print; exit}' || true; }

if ! have_src; then
  write_private_sources
  info=$(srcinfo)
  if [ -z "$info" ]; then
    log "apt-get update (private apt directory $APT)"
    apt-get "${aptopts[@]}" update -qq 2>&1 | grep -v '^W:' || true
    info=$(srcinfo)
  fi
  if [ -z "$info" ]; then
    avail=$(apt-cache "${aptopts[@]}" showsrc lammps 2>/dev/null | sed -n 's/^Version: //p' | paste -sd' ' -)
    die "the pinned source package lammps=$PIN ($SUITE) is not in the Sources index any more.
  Available: ${avail:-none}.  To build another one, set LAMMPS_DEBIAN_VERSION=<version>
  (untested by this project; the tests say what differs)."
  fi
  # the upstream tarball and its SHA-256, from the Sources index
  read -r sha size tarball < <(printf '%s\n' "$info" | awk '/^Checksums-Sha256:/{f=1; next} /^[^ ]/{f=0}
      f && $3 ~ /\.orig\.tar\./ {print $1, $2, $3; exit}')
  [ -n "${tarball:-}" ] || die "no .orig.tar.* listed for lammps=$PIN"
  DL="$CACHE/dl"; mkdir -p "$DL"
  if [ ! -f "$DL/$tarball" ] || ! echo "$sha  $DL/$tarball" | sha256sum -c --status; then
    log "apt-get source --download-only lammps=$PIN ($((size / 1000000)) MB)"
    # The .dsc or the Debian diff may answer 404 (seen for unstable): the exit code is not
    # trusted, the tarball and its hash are.
    (cd "$DL" && apt-get "${aptopts[@]}" source --download-only -qq "lammps=$PIN" > "$DL/apt-source.log" 2>&1) || true
  fi
  [ -f "$DL/$tarball" ] || { tail -5 "$DL/apt-source.log" >&2; die "apt-get source gave no $tarball"; }
  echo "$sha  $DL/$tarball" | sha256sum -c --status || die "$tarball does not match the SHA-256 of the Sources index"
  log "unpacking src/ cmake/ examples/plugins/ of $tarball"
  # the tarball may or may not have a top directory (unstable's has none)
  vh=$(tar -tf "$DL/$tarball" 2>/dev/null | grep -m1 -E '^(\./)?([^/]+/)?src/version\.h$' || true)
  [ -n "$vh" ] || die "$tarball holds no src/version.h"
  top=${vh%src/version.h}
  strip=$(printf '%s' "$top" | tr -cd / | wc -c)
  rm -rf "$SRC.tmp"; mkdir -p "$SRC.tmp"
  tar -xf "$DL/$tarball" -C "$SRC.tmp" --strip-components="$strip" \
    "${top}src" "${top}cmake" "${top}examples/plugins"
  rm -rf "$SRC"; mv "$SRC.tmp" "$SRC"
  rm -f "$DL/$tarball" "$DL"/*.dsc "$DL"/*.debian.tar.*
fi
have_src || die "no LAMMPS tree in $SRC"
VERSION_STRING=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$SRC/src/version.h")
log "LAMMPS source: $SRC ($VERSION_STRING)"

# ---------------------------------------------------------------------------
# 3. The build.  The option list is the cache key.
OPTS="-D CMAKE_BUILD_TYPE=Release -D BUILD_MPI=on -D BUILD_OMP=on -D BUILD_SHARED_LIBS=on
 -D LAMMPS_EXCEPTIONS=on -D PKG_GRANULAR=on -D PKG_PLUGIN=on -D PKG_KSPACE=on -D FFT=FFTW3
 -D WITH_PNG=on -D WITH_JPEG=off -D WITH_FFMPEG=off -D WITH_GZIP=on -D LAMMPS_SIZES=smallbig
 -D BUILD_TOOLS=off -D BUILD_DOC=off"
# dump image moved from the core into the GRAPHICS package in 2026
if [ -d "$SRC/src/GRAPHICS" ]; then OPTS="$OPTS -D PKG_GRAPHICS=on"; fi
KEY=$(echo "$PIN $OPTS" | md5sum | cut -c1-10)
BUILD="$CACHE/build-$V-$KEY"
if [ ! -x "$BUILD/lmp" ] || [ ! -f "$BUILD/.capillary-ok" ]; then
  log "building LAMMPS in $BUILD (3-7 minutes on 2 cores)"
  mkdir -p "$BUILD"
  # shellcheck disable=SC2086
  cmake -S "$SRC/cmake" -B "$BUILD" $OPTS > "$BUILD/cmake.log" 2>&1 \
    || { tail -30 "$BUILD/cmake.log"; exit 1; }
  cmake --build "$BUILD" -j "$JOBS" > "$BUILD/build.log" 2>&1 \
    || { tail -40 "$BUILD/build.log"; exit 1; }
  "$BUILD/lmp" -h > "$BUILD/help.txt" 2>&1 || die "the new lmp does not run"
  touch "$BUILD/.capillary-ok"
else
  log "reusing cached LAMMPS build $BUILD"
fi

cat > "$CACHE/lammps-$V.env" <<EOT
LAMMPS_SOURCE_DIR=$SRC
LAMMPS_BUILD_DIR=$BUILD
LAMMPS_VERSION_STRING="$VERSION_STRING"
LAMMPS_DEBIAN_VERSION=$PIN
LMP=$BUILD/lmp
EOT
log "ready: $BUILD/lmp"
