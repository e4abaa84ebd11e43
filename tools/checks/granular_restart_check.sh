#!/usr/bin/env bash
# Does LAMMPS's own pair granular restart continue a run?  (Why CAPILLARY replays its
# pair_coeff commands on read_restart: doc/versions.md.)  For LAMMPS_VERSION=2026|2025|2021
# (set up by tools/lammps/setup-lammps.sh): a dry cloud of 100 spheres, 300 steps, write_restart,
# then 300 more steps once in the same run and once after read_restart.  Prints the
# cut-offs LAMMPS reports after the restart and the largest force difference at the end,
# relative to the largest force, with and without tangential history.  No plugin needed.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck disable=SC1091
. "$here/tools/lammps/lammps-env.sh"
# shellcheck disable=SC1090
. "$LAMMPS_ENV"
tmp=$(mktemp -d)
cd "$tmp"
/usr/bin/python3 - "$here" <<'PY'
import sys
sys.path.insert(0, sys.argv[1] + "/tests/decks")
import test_cloud as tc
open("cloud.data", "w").write(tc.cloud_data(1.1e-3))
PY
for tangential in "linear_history 8e5 1.0 0.3" "linear_nohistory 1.0 0.3"; do
  cat > in.a <<EOT
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
read_data cloud.data
neighbor 3.2e-4 bin
neigh_modify every 1 delay 0 check yes
pair_style granular
pair_coeff * * hooke 1e6 0.8 tangential $tangential damping velocity
timestep 5e-7
fix nve all nve/sphere
run 300
write_restart r.restart
run 300
write_dump all custom a.dump id fx fy fz modify sort id format float %.17g
EOT
  cat > in.b <<EOT
read_restart r.restart
neighbor 3.2e-4 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
timestep 5e-7
fix nve all nve/sphere
run 300
write_dump all custom b.dump id fx fy fz modify sort id format float %.17g
EOT
  "$LMP" -in in.a -log none > a.out 2>&1
  "$LMP" -in in.b -log none > b.out 2>&1
  echo "LAMMPS $LAMMPS_VERSION ($LAMMPS_VERSION_STRING), tangential $tangential:"
  grep -E "master list distance cutoff|ghost atom cutoff" b.out | head -2 | sed 's/^ */  after restart: /'
  /usr/bin/python3 - <<'PY'
def last(p):
    lines = open(p).read().splitlines()
    k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    return {int(l.split()[0]): list(map(float, l.split()[1:4])) for l in lines[k + 1:]}
a, b = last("a.dump"), last("b.dump")
fmax = max(abs(v) for r in a.values() for v in r)
d = max(abs(a[i][k] - b[i][k]) for i in a for k in range(3))
print(f"  force difference after 300 + 300 steps: {d / fmax:.3g} of max |f|")
PY
done
rm -rf "$tmp"
