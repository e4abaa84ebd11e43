#!/usr/bin/env bash
# Instructions, not seconds: the all-wet deck of allwet_cost.sh (bench/in.dry -var wet 1,
# 4096 beads, about 10^4 bridges) under valgrind --tool=callgrind for two builds of the
# plugin, side by side in one run, with the ratio new / old of the whole run and of the
# bridge engine's hot functions.  Instruction counts repeat exactly for the same binary
# and input whatever else the machine does, so a change of the engine that must not
# slow the hot loop shows here when wall-clock times are too noisy.
#   OLD=path/to/old/capillaryplugin.so bash bench/instructions.sh [NEW.so]
#   STEPS=300 EDGE=16 by default; LAMMPS_VERSION picks the LAMMPS (default 2026).
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
old=${OLD:?set OLD to the other build of capillaryplugin.so}
new=${1:-$plugin}
steps=${STEPS:-300}; edge=${EDGE:-16}
tmp=$(mktemp -d)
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
