#!/usr/bin/env bash
# Communication of the liquid model under weak scaling, in bytes (not seconds): the
# all-wet gas of bench/in.dry with 16^3 = 4096 beads per rank, on 1 rank (N), 2 ranks
# (2N, box 32x16x16) and 8 oversubscribed ranks (8N, box 32^3), every subdomain 16^3.
# Printed per run, from the package's own counters (f_CAPILLARY_BRIDGES[12], [13] and
# fix agglomerate's [20]):
#   - bytes packed per step by the liquid model, largest rank and mean over ranks
#     (neighbour comms, self copies of periodic images included, and the payloads of
#     its reductions), over STEPS steps after WARM steps (bridges made, then ruptures);
#   - what the per-step gather of every event to every rank (the engine before issue 13)
#     would have received per rank per step: 56 bytes per event of the whole system,
#     events = formed + ruptured (a lower bound: it also gathered refused candidates);
#   - fix agglomerate every AGG steps: bytes of the busiest rank per analysis and the
#     rounds of label propagation; before, every analysis gathered 72 bytes per wet atom
#     and 16 per bridge of the whole system to every rank.
# STEPS=2000 WARM=1000 AGG=500 by default; LAMMPS_VERSION picks the LAMMPS (default 2026).
set -euo pipefail
# shellcheck disable=SC1091
. "$(dirname "$0")/common.sh"
steps=${STEPS:-2000}; warm=${WARM:-1000}; agg=${AGG:-500}
tmp=$(mktemp -d)
deck=$here/bench/in.dry

printf '| ranks | beads | bytes/step, largest rank | mean | events/step (system) | gather of all events, bytes/step/rank | analysis: bytes, largest rank | rounds | gather of all nodes and bridges, bytes/analysis |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for spec in "1 16 16 16" "2 32 16 16" "8 32 32 32"; do
  read -r np ex ey ez <<<"$spec"
  out=$tmp/run$np.out
  cmd=("$LMP" -in "$deck" -var style capillary -var wet 1 -var plugin "$plugin"
       -var ex "$ex" -var ey "$ey" -var ez "$ez" -var steps "$steps" -var warm "$warm"
       -var thermo "$steps" -var agg "$agg" -var bytes 1 -log none -screen "$out")
  [ "$np" -gt 1 ] && cmd=(mpirun --allow-run-as-root --oversubscribe -np "$np" "${cmd[@]}")
  "${cmd[@]}" >/dev/null
  # the last thermo line of the measured run, and the first (its start)
  awk -v np="$np" -v steps="$steps" '
    /^ *Step/ {run++; getline; first=$0; next}
    run == 2 && NF >= 10 && $1 ~ /^[0-9]+$/ {last=$0}
    END {
      split(first, a); split(last, b)
      n = b[2]; ev = (b[4] - a[4] + b[5] - a[5]) / steps
      old_agg = 72 * n + 16 * b[3]
      printf "| %d | %d | %.0f | %.0f | %.2f | %.0f | %.0f | %d | %.0f |\n", np, n, b[6], b[7], ev, 56 * ev, b[10], b[9], old_agg
    }' "$out"
done
rm -rf "$tmp"
