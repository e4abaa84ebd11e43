#!/usr/bin/env bash
# Load balancing a wet pour into a heap (examples/wet-heap/in.heap): the same deck on
# NP ranks (default 2) with comm_style brick and with comm_style tiled + fix balance rcb,
# one after the other in this run, and the ratio of their loop times.  The bridges agree
# to round-off (the trajectories separate with the decomposition; the bridge decisions of
# both comm styles are tested equal in tests/decks/test_tiled.py).
#   bash bench/heap_balance.sh            (LAMMPS_VERSION=2026 by default)
#   NP=4 NPOUR=3000 STEPS=30000 bash bench/heap_balance.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/bench/common.sh"
NP=${NP:-2}
NPOUR=${NPOUR:-1500}
STEPS=${STEPS:-20000}
out="$here/bench/out/heap"
mkdir -p "$out"
cd "$here/examples/wet-heap"
for b in 0 1; do
  mpirun --allow-run-as-root --oversubscribe -np "$NP" "$LMP" -in in.heap -log "$out/log.balance$b" \
    -var balance $b -var npour "$NPOUR" -var steps "$STEPS" -var plugin "$plugin" > /dev/null
done
/usr/bin/python3 - "$out" "$NP" <<'PY'
import re, sys
out, np_ = sys.argv[1], sys.argv[2]
res = {}
for b in (0, 1):
    log = open(f"{out}/log.balance{b}").read()
    loop = float(re.search(r"Loop time of (\S+) on", log).group(1))
    heap = re.search(r"HEAP balance \d atoms (\d+) bridges (\d+) liquid (\S+) added (\S+)", log)
    nloc = re.findall(r"Nlocal:\s+(\S+) ave\s+(\S+) max\s+(\S+) min", log)[-1]
    res[b] = (loop, int(heap.group(1)), int(heap.group(2)), float(nloc[1]) / float(nloc[0]))
    print(f"{'rcb  ' if b else 'brick'}: loop {loop:8.2f} s, {res[b][1]} atoms, {res[b][2]} bridges,"
          f" max/mean atoms per rank {res[b][3]:.2f}")
print(f"speed-up of rcb over brick on {np_} ranks: {res[0][0] / res[1][0]:.2f}")
PY
