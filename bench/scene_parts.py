"""Instructions of the time-stepping loop by part of the step, from the inclusive listing
of `callgrind_annotate --inclusive=yes` (stdin) of a run collected inside Verlet::run.
Used by bench/scene_perf.sh CALLGRIND=1.

The parts follow LAMMPS's timer sections (verlet.cpp): Pair (split into the contact pass,
LAMMPS's or CAPILLARY's kernel, and the liquid model), Neigh, Comm, Modify (each fix's
per-step method, computes and variables included in the fix that invokes them), Output.
Counts are inclusive, so a part holds what it calls (MPI calls included: on more than one
rank they hold polling while waiting, which is why NP=1 is the clean count).  A memset or
memcpy done by 'rep stos/movs' counts one instruction per byte: Verlet::force_clear and the
copies of the communication show more instructions than their time."""
import re
import sys
from collections import defaultdict

LINE = re.compile(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*\S)\s*$")


def function_of(rest):
    # "file:function [object]": drop the object and the file
    rest = re.sub(r"\s+\[[^\]]*\]$", "", rest)
    m = re.match(r"^[^:]*:(.*)$", rest)
    return m.group(1) if m else rest


def main():
    ir = defaultdict(int)
    for line in sys.stdin:
        m = LINE.match(line)
        if m:
            ir[function_of(m.group(2))] += int(m.group(1).replace(",", ""))

    def total(rx):
        return sum(v for f, v in ir.items() if re.search(rx, f))

    run = total(r"^LAMMPS_NS::Verlet::run\(int\)$")
    if run == 0:
        sys.exit("scene_parts.py: no Verlet::run in the listing")
    N = r"LAMMPS_NS::"
    # the pair style's own compute (PairGranular::compute runs inside it with kernel lammps)
    pair = total(rf"^{N}PairGranularCapillary::compute\(int, int\)$") \
        or total(rf"^{N}Pair\w+::compute\(int, int\)$")
    kernel = total(rf"{N}PairGranularCapillary::kernel_(uniform|mixed)")
    lammps_contact = total(rf"^{N}PairGranular::compute\(int, int\)$")
    liquid = total(rf"^{N}BridgeEngine::compute\(")
    neigh = total(rf"^{N}Neighbor::build\(int\)$") + total(rf"^{N}Neighbor::decide\(\)$")
    comm = {k: total(rf"^{N}Comm\w*::{k}\(") for k in ("forward_comm", "reverse_comm", "exchange", "borders")}
    sort = total(rf"^{N}Atom::sort\(\)$")
    hooks = ("initial_integrate", "post_integrate", "pre_exchange", "pre_neighbor", "post_neighbor",
             "pre_force", "pre_reverse", "post_force", "final_integrate", "end_of_step")
    fixes = defaultdict(int)
    for f, v in ir.items():
        m = re.match(rf"^{N}(Fix\w+)::({'|'.join(hooks)})\(", f)
        if m:
            fixes[f"{m.group(1)}::{m.group(2)}"] += v
    modify = total(rf"^{N}Modify::({'|'.join(hooks)})\(")
    output = total(rf"^{N}Output::write\(")
    force_clear = total(rf"^{N}Verlet::force_clear\(\)")
    ours = {k: total(rf"^{N}{k}\(") for k in ("FixAgglomerate::end_of_step", "ComputeAgglomerateContacts::compute_vector",
                                              "ComputeCapillaryBridges::compute_local")}
    variables = total(rf"^{N}Variable::compute_atom\(")

    def pct(v):
        return f"{100.0 * v / run:5.1f} %"

    print(f"instructions inside Verlet::run: {run:,}")
    print(f"  Pair     {pct(pair)}  (the pair style's compute)")
    if kernel:
        print(f"    contact pass, CAPILLARY's compiled kernel   {pct(kernel)}")
    if lammps_contact:
        print(f"    contact pass, LAMMPS's PairGranular::compute {pct(lammps_contact)}")
    print(f"    liquid model (BridgeEngine::compute)         {pct(liquid)}")
    print(f"  Neigh    {pct(neigh)}")
    csum = sum(comm.values()) + sort
    print(f"  Comm     {pct(csum)}  (" + ", ".join(f"{k} {pct(v).strip()}" for k, v in comm.items())
          + f", sort {pct(sort).strip()})")
    print(f"  Modify   {pct(modify)}")
    for k, v in sorted(fixes.items(), key=lambda kv: -kv[1]):
        if v >= 0.0005 * run:
            print(f"    {k:<40} {pct(v)}")
    for k, v in ours.items():
        if v:
            print(f"    of which CAPILLARY's {k:<40} {pct(v)}")
    print(f"    atom-style variables (Variable::compute_atom, inside the fixes above) {pct(variables)}")
    print(f"  Output   {pct(output)}")
    rest = run - pair - neigh - csum - modify - output
    print(f"  other    {pct(rest)}  (Verlet::force_clear {pct(force_clear).strip()}: a memset, which callgrind counts"
          " one instruction per byte of 'rep stosb', so far more than its time)")


if __name__ == "__main__":
    main()
