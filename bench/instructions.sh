#!/usr/bin/env bash
# Instructions, not seconds: the all-wet deck of allwet_cost.sh (bench/in.dry -var wet 1,
# 4096 beads, about 10^4 bridges) under valgrind --tool=callgrind for two builds of the
# plugin, side by side in one run, with the ratio new / old of the whole run and of the
# bridge engine's hot functions.  Instruction counts repeat exactly for the same binary
# and input whatever else the machine does, so a change of the engine that must not
# slow the hot loop shows here when wall-clock times are too noisy.
#   OLD=path/to/old/capillaryplugin.so bash bench/instructions.sh [NEW.so]
#   STEPS=300 EDGE=16 by default; LAMMPS_VERSION picks the LAMMPS (default 2026).
# CHOICES=1 also counts, with NEW, the same deck dry (pair granular) and with each liquid
# choice of issue 24 (the volumes and tally of allwet_cost.sh section 4), and prints the
# instructions per bridge-step over the dry deck and the ratio of each choice to the
# default (OLD may then be left out).
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
choices=${CHOICES:-0}
if [ "$choices" = 1 ]; then old=${OLD:-}; else old=${OLD:?set OLD to the other build of capillaryplugin.so}; fi
new=${1:-$plugin}
steps=${STEPS:-300}; edge=${EDGE:-16}
tmp=$(mktemp -d)
count() {  # count TAG style plugin [more -var NAME VALUE ...]: instructions and mean bridges
  local tag=$1 st=$2 pl=$3; shift 3
  (cd "$tmp" && valgrind --tool=callgrind --callgrind-out-file="$tmp/$tag.cg" "$LMP" \
     -in "$here/bench/in.dry" -var style "$st" -var wet 1 -var plugin "$pl" \
     -var edge "$edge" -var steps "$steps" -var thermo 100 "$@" -log none \
     -screen "$tmp/$tag.screen" > /dev/null 2>&1)
  callgrind_annotate "$tmp/$tag.cg" 2>/dev/null | awk '/PROGRAM TOTALS/{gsub(",", "", $1); print $1}' > "$tmp/$tag.ir"
  awk '/^ *Step/{on=1; next} /^Loop time/{on=0} on && NF==3 {s+=$3; n++} END{if (n) printf "%.1f", s/n; else print 0}' \
    "$tmp/$tag.screen" > "$tmp/$tag.nb"
}
if [ "$choices" = 1 ]; then
  count dry granular "$new"
  count c_default capillary "$new"
  count c_film capillary "$new" -var volume "volume film 0.1"
  count c_mig capillary "$new" -var volume "volume 2e-11 max 4e-11 migration bridges 0.5"
  count c_tally capillary "$new" -var tally yes
  count c_all capillary "$new" -var volume "volume film 0.1 max 4e-11 migration bridges 0.5" -var tally yes
  echo "all-wet deck, $steps steps, 1 rank, $((edge * edge * edge)) beads: instructions (callgrind) of $new"
  printf "  %-58s %15s %9s %16s %10s\n" "pair_coeff words / pair_style" "instructions" "bridges" "per bridge-step" "/ default"
  dry=$(cat "$tmp/dry.ir")
  printf "  %-58s %15s\n" "pair granular, dry (reference)" "$dry"
  def=""
  for k in c_default c_film c_mig c_tally c_all; do
    case $k in
      c_default) label="volume 2e-11 (default)";;
      c_film) label="volume film 0.1";;
      c_mig) label="volume 2e-11 max 4e-11 migration bridges 0.5";;
      c_tally) label="volume 2e-11, tally yes";;
      c_all) label="volume film 0.1 max 4e-11 migration bridges 0.5, tally yes";;
    esac
    ir=$(cat "$tmp/$k.ir"); nb=$(cat "$tmp/$k.nb")
    per=$(awk -v a="$ir" -v d="$dry" -v b="$nb" -v s="$steps" 'BEGIN{printf "%.1f", (a-d)/(b*s)}')
    [ -z "$def" ] && def=$per
    printf "  %-58s %15s %9s %16s %10s\n" "$label" "$ir" "$nb" "$per" "$(ratio "$per" "$def")"
  done
  echo "  (per bridge-step: (instructions - dry) / (mean bridges x steps); / default: that of the default)"
  [ -z "$old" ] && { rm -rf "$tmp"; exit 0; }
fi
for tag in old new; do
  pl=$old; [ $tag = new ] && pl=$new
  (cd "$tmp" && valgrind --tool=callgrind --callgrind-out-file="$tmp/$tag.cg" "$LMP" \
     -in "$here/bench/in.dry" -var style capillary -var wet 1 -var plugin "$pl" \
     -var edge "$edge" -var steps "$steps" -var thermo 100 -log none -screen none \
     > /dev/null 2>&1)
  callgrind_annotate "$tmp/$tag.cg" > "$tmp/$tag.txt" 2>/dev/null
done
/usr/bin/python3 - "$tmp" "$old" "$new" "$steps" <<'PY'
import re, sys
tmp, old, new, steps = sys.argv[1:]
def parse(path):
    tot, fn = 0, {}
    for line in open(path):
        m = re.match(r"\s*([\d,]+) \(\s*[\d.]+%\)\s+(\S.*)$", line)
        if not m:
            continue
        n = int(m.group(1).replace(",", ""))
        name = m.group(2)
        if "PROGRAM TOTALS" in name:
            tot = n
        else:
            fn[name.split(" [")[0]] = n
    return tot, fn
(to, fo), (tn, fnw) = parse(f"{tmp}/old.txt"), parse(f"{tmp}/new.txt")
print(f"all-wet deck, {steps} steps, 1 rank: instructions (callgrind)")
print(f"  old: {old}\n  new: {new}")
print(f"  whole run        old {to:>15,}  new {tn:>15,}  new/old {tn / to:.4f}")
groups = {"force pass (bridge_pass / BridgeLinks::pass)": ("bridge_pass", "BridgeLinks::pass"),
          "contact candidates (find_candidates / on_contact)": ("find_candidates", "on_contact"),
          "pair granular contacts (LAMMPS)": ("PairGranular::compute",)}
for label, keys in groups.items():
    a = sum(v for k, v in fo.items() if any(s in k for s in keys))
    b = sum(v for k, v in fnw.items() if any(s in k for s in keys))
    if a and b:
        print(f"  {label:<50} old {a:>13,}  new {b:>13,}  new/old {b / a:.4f}")
PY
