#!/usr/bin/env bash
# The liquid model on a deck nobody here wrote: LAMMPS's own benchmark bench/in.chute
# (32 000 spheres flowing down a 26 degree chute on a frozen rough base, newton off as it
# ships) with bench/data.chute, as LAMMPS ships them; only the style lines change:
#   hooke dry    gran/hooke/history 200000.0 NULL 50.0 NULL 0.5 0        (as shipped)
#   hooke wet    gran/hooke/history/capillary, the same constants,
#                pair_coeff * * capillary 0.1 0 volume 0.001
#   gran dry     pair granular, pair_coeff * * hooke 200000 50 damping mass_velocity
#                tangential linear_history 57142.857 0 0.5               (the same physics)
#   gran wet     granular/capillary, the same words and the liquid words above
# and for the wet decks the liquid: fix property/atom d_liquid, set type 1 d_liquid 0.003
# (type 2, the frozen base, stays dry).  Each with newton off (as shipped) and on, and on
# each LAMMPS of VERSIONS.  Printed side by side: loop times, wet/dry, the mean bridge
# count, bridge-steps (mean bridges x steps) and the liquid model's cost per bridge-step,
# (t_wet - t_dry) / bridge-steps.  With OLD=<a worktree> the wet decks also run with that
# tree's plugin (OLD/build, OLD/build-2021): before/after in the same run (NEW=<a tree>
# for another plugin than this tree's own).  OLD may also be a plugin file itself (for
# the 2026 build), and OLD_<version>=<plugin file> names the old plugin of one version
# (OLD_2021=... beside OLD=.../build/capillaryplugin.so).
#
#   bash bench/chute_cost.sh          # VERSIONS="2026 2021" REPS=3 STEPS=1000
#   OLD=/path/to/base REPS=3 bash bench/chute_cost.sh
#   CASES="hooke.0.off hooke.1.off" bash bench/chute_cost.sh    # FORM.WET.NEWTON, a subset
#   OLD=/path/to/base COMPARE=400 bash bench/chute_cost.sh   # histories, not times
#   METRIC=cpu bash bench/chute_cost.sh      # the loops' CPU time instead of wall time
#   SHOW_RUNS=1 bash bench/chute_cost.sh     # also every repetition's time of each case
#   PAUSE_PATTERN=in.shear bash bench/chute_cost.sh   # SIGSTOP what matches during each
#                                                     # repetition (SIGCONT after, always)
# Interleaved repetitions, medians, 1 rank.  The LAMMPS deck and data are read from the
# source tree of each version ($LAMMPS_SOURCE_DIR/bench); if absent they are unpacked from
# the version's Debian source package (tools/lammps/setup-lammps.sh's private apt
# directory), checked against the SHA-256 of its Sources index.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
reps=${REPS:-3}; steps=${STEPS:-1000}
versions=${VERSIONS:-2026 2021}
old=${OLD:-}
pause=${PAUSE_PATTERN:-}
tmp=$(mktemp -d)
export OMP_NUM_THREADS=1
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.3f", a/b}'; }

resume() { [ -n "$pause" ] && pkill -CONT -f "$pause" 2>/dev/null; return 0; }
cleanup() { resume; rm -rf "$tmp"; }
trap cleanup EXIT INT TERM

# the LAMMPS benchmark of one version: its source tree's bench/, else its Debian source
fetch_chute() {  # fetch_chute SRC_DIR DEBIAN_VERSION
  local src=$1 pin=$2 apt=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}/apt dl info sha tarball top
  [ -f "$src/bench/in.chute" ] && [ -f "$src/bench/data.chute" ] && return 0
  local aptopts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt/sources.list.d"
                 -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt/cache"
                 -o "Dir::State::status=/var/lib/dpkg/status" -o "APT::Sandbox::User=root")
  info=$(apt-cache "${aptopts[@]}" showsrc lammps 2>/dev/null |
         awk -v v="$pin" 'BEGIN{RS=""; ORS="\n\n"} index($0, "\nVersion: " v "\n") {print; exit}')
  read -r sha _ tarball < <(printf '%s\n' "$info" | awk '/^Checksums-Sha256:/{f=1; next} /^[^ ]/{f=0}
      f && $3 ~ /\.orig\.tar\./ {print $1, $2, $3; exit}')
  [ -n "${tarball:-}" ] || { echo "no source package lammps=$pin (run tools/lammps/setup-lammps.sh)" >&2; exit 1; }
  dl=$tmp/dl; mkdir -p "$dl"
  (cd "$dl" && apt-get "${aptopts[@]}" source --download-only -qq "lammps=$pin" > /dev/null 2>&1) || true
  echo "$sha  $dl/$tarball" | sha256sum -c --status || { echo "$tarball: no download or bad SHA-256" >&2; exit 1; }
  top=$(tar -tf "$dl/$tarball" | grep -m1 -E '^(\./)?([^/]+/)?bench/in\.chute$'); top=${top%bench/in.chute}
  mkdir -p "$src/bench"
  tar -xf "$dl/$tarball" -C "$src/bench" --strip-components="$(printf '%s' "${top}bench/" | tr -cd / | wc -c)" \
    "${top}bench/in.chute" "${top}bench/data.chute"
  rm -rf "$dl"
}

# the deck of one case from LAMMPS's in.chute: only the style lines change (and the run
# length, and the plugin load and the liquid for the wet decks)
make_deck() {  # make_deck IN FORM(hooke|gran) WET(0|1) NEWTON(on|off) OUT
  local in=$1 form=$2 wet=$3 newton=$4 out=$5 ps pc
  local hooke="200000.0 NULL 50.0 NULL 0.5 0"
  local gran="hooke 200000 50 damping mass_velocity tangential linear_history 57142.857 0 0.5"
  local liquid="capillary 0.1 0 volume 0.001"
  case "$form.$wet" in
    hooke.0) ps="gran/hooke/history $hooke"; pc="* *" ;;
    hooke.1) ps="gran/hooke/history/capillary $hooke"; pc="* * $liquid" ;;
    gran.0) ps="granular"; pc="* * $gran" ;;
    gran.1) ps="granular/capillary"; pc="* * $gran $liquid" ;;
  esac
  awk -v ps="$ps" -v pc="$pc" -v wet="$wet" -v newton="$newton" -v steps="$steps" '
    /^units/ {print "plugin load ${plugin}"}
    /^newton/ {print "newton " newton; next}
    /^pair_style/ {print "pair_style " ps; next}
    /^pair_coeff/ {print "pair_coeff " pc; next}
    /^thermo_style/ && wet {print $0 " v_nb"; next}
    /^run/ {print "run " steps; next}
    {print}
    /^read_data/ && wet {print "fix liq all property/atom d_liquid ghost yes"
                         print "set type 1 d_liquid 0.003"
                         print "variable nb equal f_CAPILLARY_BRIDGES[1]"}' "$in" > "$out"
}

declare -A t nb lmp plug oplug
cases=${CASES:-hooke.0.off hooke.1.off hooke.0.on hooke.1.on gran.0.off gran.1.off gran.0.on gran.1.on}
for v in $versions; do
  env_file=${CAPILLARY_CACHE:-${HOME:-/root}/.cache/capillary}/lammps-$v.env
  [ -f "$env_file" ] || { echo "no $env_file: run LAMMPS_VERSION=$v bash tools/lammps/build.sh" >&2; exit 1; }
  # shellcheck disable=SC1090
  (. "$env_file"; fetch_chute "$LAMMPS_SOURCE_DIR" "$LAMMPS_DEBIAN_VERSION")
  src=$(. "$env_file"; echo "$LAMMPS_SOURCE_DIR")
  lmp[$v]=$(. "$env_file"; echo "$LMP")
  if [ "$v" = 2026 ]; then b=build; else b=build-$v; fi
  plug[$v]=${NEW:-$here}/$b/capillaryplugin.so
  [ -f "${plug[$v]}" ] || { echo "no ${plug[$v]}: run LAMMPS_VERSION=$v bash tools/lammps/build.sh" >&2; exit 1; }
  if [ -n "$old" ]; then
    ov=OLD_$v
    if [ -n "${!ov:-}" ]; then oplug[$v]=${!ov}
    elif [ -f "$old" ]; then oplug[$v]=$old
    else oplug[$v]=$old/$b/capillaryplugin.so; fi
    [ -f "${oplug[$v]}" ] || { echo "no ${oplug[$v]}" >&2; exit 1; }
  fi
  mkdir -p "$tmp/$v"
  cp "$src/bench/data.chute" "$tmp/$v/"
  for c in $cases; do
    IFS=. read -r form wet newton <<< "$c"
    make_deck "$src/bench/in.chute" "$form" "$wet" "$newton" "$tmp/$v/in.$c"
  done
done

# COMPARE=N: instead of timing, the wet decks for N steps with OLD's plugin and this
# tree's, side by side: bridges, formed and ruptured at every step, and the end state
# (positions, velocities, forces, free liquid, bridge counts of every atom)
if [ -n "${COMPARE:-}" ]; then
  [ -n "$old" ] || { echo "COMPARE needs OLD=<tree>" >&2; exit 1; }
  for v in $versions; do
    for c in $cases; do
      [[ $c == *.1.* ]] || continue
      for w in old new; do
        if [ $w = old ]; then pl=${oplug[$v]}; else pl=${plug[$v]}; fi
        d=$tmp/$v/$w.$c; mkdir -p "$d"; cp "$tmp/$v/data.chute" "$d/"
        awk -v n="$COMPARE" '/^run/ {
            print "variable nf equal f_CAPILLARY_BRIDGES[4]"
            print "variable nr equal f_CAPILLARY_BRIDGES[5]"
            print "fix pr all print 1 \"CAP ${nb} ${nf} ${nr}\" screen yes"
            print "run " n
            print "write_dump all custom end.dump id x y z vx vy vz fx fy fz d_liquid f_CAPILLARY_BRIDGES modify format float %.17g sort id"
            next} {print}' "$tmp/$v/in.$c" > "$d/in.deck"
        (cd "$d" && "${lmp[$v]}" -in in.deck -var plugin "$pl" -log none -screen out > /dev/null)
      done
      /usr/bin/python3 - "$tmp/$v/old.$c" "$tmp/$v/new.$c" "$v $c" <<'PY'
import sys
def counts(d):
    return [l for l in open(d + "/out") if l.startswith("CAP")]
def dump(d):
    lines = open(d + "/end.dump").read().split("ITEM: ATOMS")[1].strip().split("\n")
    return lines[0].split()[1:], {l.split()[0]: [float(t) for t in l.split()[1:]] for l in lines[1:]}
a, b = sys.argv[1], sys.argv[2]
ca, cb = counts(a), counts(b)
h, da = dump(a)
_, db = dump(b)
worst = {}
for c, name in enumerate(h):
    top = max(abs(r[c]) for r in da.values()) or 1.0
    worst[name] = max(abs(da[k][c] - db[k][c]) for k in da) / top
same = all(w == 0.0 for w in worst.values())
hist = all(worst[n] == 0.0 for n in ("d_liquid", "f_CAPILLARY_BRIDGES"))
print(f"  {sys.argv[3]}: {len(ca) - 1} steps, bridges/formed/ruptured at every step "
      f"{'identical' if ca == cb else 'DIFFER'} (last: {cb[-1].split()[1:]}); end state "
      + ("identical bit for bit" if same else
         f"{'liquid and counts identical' if hist else 'liquid or counts DIFFER'}, largest relative "
         f"difference: " + ", ".join(f"{n} {w:.1e}" for n, w in worst.items() if w > 0)))
PY
    done
  done
  exit 0
fi

run1() {  # run1 VERSION CASE PLUGIN KEY
  local v=$1 c=$2 pl=$3 key=$4 out
  out=$tmp/$v/$key.$RANDOM.out
  (cd "$tmp/$v" && "${lmp[$v]}" -in "in.$c" -var plugin "$pl" -log none -screen "$out" > /dev/null)
  # METRIC=cpu: the loop's CPU time (loop time x LAMMPS's "% CPU use"), less sensitive
  # to a busy machine than the wall-clock loop time (the default)
  if [ "${METRIC:-wall}" = cpu ]; then
    t[$key]="${t[$key]:-} $(awk '/^Loop time/{w=$4} /% CPU use/{c=$1+0} END{print w*c/100}' "$out")"
  else
    t[$key]="${t[$key]:-} $(awk '/^Loop time/{print $4}' "$out")"
  fi
  # the mean bridge count over the thermo lines (every 100 steps, the first included)
  nb[$key]=$(awk '/^ *Step/{on=1; next} /^Loop time/{on=0} on && NF>=6 {s+=$NF; n++}
                  END{if (n) printf "%.0f", s/n; else print 0}' "$out")
}

for r in $(seq "$reps"); do
  [ -n "$pause" ] && pkill -STOP -f "$pause" 2>/dev/null || true
  for v in $versions; do
    for c in $cases; do
      run1 "$v" "$c" "${plug[$v]}" "$v.$c"
      if [ -n "$old" ] && [[ $c == *.1.* ]]; then run1 "$v" "$c" "${oplug[$v]}" "$v.$c.old"; fi
    done
  done
  resume
done

med() { echo "${t[$1]}" | median; }
# SHOW_RUNS=1: every repetition's time of every case, in the order they ran
if [ -n "${SHOW_RUNS:-}" ]; then
  for k in $(printf '%s\n' "${!t[@]}" | sort); do echo "  runs $k:${t[$k]}"; done
fi
nsper() { awk -v w="$1" -v d="$2" -v b="$3" -v s="$steps" 'BEGIN{printf "%.1f", (w-d)/(b*s)*1e9}'; }
echo "LAMMPS bench/in.chute + data.chute (32000 spheres), $steps steps, 1 rank; median of $reps interleaved runs"
printf "  %-5s %-22s %-6s %8s %8s %8s %9s %12s %14s\n" LAMMPS form newton "dry (s)" "wet (s)" wet/dry \
  bridges bridge-steps "ns/bridge-step"
row() {  # row VERSION FORM NEWTON WETKEY LABEL
  local v=$1 f=$2 n=$3 wk=$4 label=$5 d w b
  d=$(med "$v.$f.0.$n"); w=$(med "$wk"); b=${nb[$wk]}
  printf "  %-5s %-22s %-6s %8.3f %8.3f %8s %9s %12.3g %14s\n" "$v" "$label" "$n" "$d" "$w" \
    "$(ratio "$w" "$d")" "$b" "$(awk -v b="$b" -v s="$steps" 'BEGIN{print b*s}')" "$(nsper "$w" "$d" "$b")"
}
for v in $versions; do
  for f in hooke gran; do
    if [ $f = hooke ]; then label=gran/hooke/history; else label="pair granular"; fi
    for n in off on; do
      [[ " $cases " == *" $f.1.$n "* ]] || continue
      row "$v" $f $n "$v.$f.1.$n" "$label"
      [ -n "$old" ] && row "$v" $f $n "$v.$f.1.$n.old" "$label (OLD)"
    done
  done
done
[[ " $cases " == *" hooke.0.off "*" hooke.0.on "*" gran.0.off "*" gran.0.on "* ]] && for v in $versions; do
  echo "  $v: pair granular dry / gran/hooke/history dry: newton off $(ratio "$(med "$v.gran.0.off")" "$(med "$v.hooke.0.off")"), on $(ratio "$(med "$v.gran.0.on")" "$(med "$v.hooke.0.on")")"
done
[ -n "$old" ] && for v in $versions; do echo "  OLD $v = ${oplug[$v]} (its plugin on the wet decks; the dry decks are LAMMPS's own styles)"; done
echo "  (ns/bridge-step = (t_wet - t_dry) / (mean bridges x steps): everything the liquid makes"
echo "   the run cost, over the same deck dry; the set-up with its initial bridges is not in the loop time)"
