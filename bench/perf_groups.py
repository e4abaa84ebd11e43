"""Group the lines of `perf report --sort symbol --stdio` (read from stdin) into the parts
of a granular MD step and print each part's share of the samples and its top symbols.
Used by bench/scene_perf.sh."""
import re
import sys
from collections import defaultdict

# first match wins: (part, regular expression on the symbol)
GROUPS = [
    ("contact kernel (CAPILLARY)", r"PairGranularCapillary::kernel|Capillary::Contact::"),
    ("bridge engine (CAPILLARY)", r"BridgeEngine|Capillary|capillary|FixAgglomerate|Agglomerate|"
                                  r"BridgeStore|FixCapillary"),
    ("contact model (LAMMPS pair granular)", r"Granular|granular|Gran[A-Z]|PairGranular|"
                                             r"NormalModel|TangentialModel|DampingModel|"
                                             r"RollingModel|TwistingModel|HeatModel"),
    ("neighbour lists", r"NPair|NStencil|NBin|Neighbor|NeighList|FixNeighHistory"),
    ("integration", r"FixNVE|FixAveForce|FixSetForce"),
    ("communication", r"Comm|comm|MPI|mca_|ompi_|opal_|pack_|unpack_|AtomVec|Irregular"),
    ("averaging fixes, computes, variables", r"FixAve|Compute|Variable|FixStoreState|Chunk"),
    ("maths library", r"libm|__ieee|__sqrt|__exp|__pow|__log|sqrt|exp|pow"),
]


def main():
    parts = defaultdict(float)
    tops = defaultdict(list)
    for line in sys.stdin:
        m = re.match(r"\s*([0-9.]+)%\s+\[[.kKuH]\]\s+(.*\S)", line)
        if not m:
            continue
        pct, sym = float(m.group(1)), m.group(2)
        part = next((g for g, rx in GROUPS if re.search(rx, sym)), "other")
        parts[part] += pct
        tops[part].append((pct, sym))
    total = sum(parts.values())
    print(f"perf samples by part of the step ({total:.1f} % of the samples attributed):")
    for part, pct in sorted(parts.items(), key=lambda x: -x[1]):
        top = ", ".join(f"{s[:60]} {p:.1f}" for p, s in sorted(tops[part], reverse=True)[:3])
        print(f"  {pct:5.1f} %  {part:<40} {top}")


if __name__ == "__main__":
    main()
