"""fix agglomerate of two builds of the plugin on the decks of tests/decks/test_agglomerate.py:
the moving bed that straddles the periodic boundary (1 and 4 ranks, 20 analyses) and the
rotated ellipsoid cut in eight by the box corner.  Prints, per deck, whether every counter
is identical and the largest relative difference of l, D and M_g.

    /usr/bin/python3 tools/checks/compare_agglomerate.py OLD.so NEW.so --lmp LMP

(used for issue 13: the distributed analysis against the gather before it)."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "decks"))
if "--lmp" in sys.argv:
    k = sys.argv.index("--lmp")
    os.environ["CAPILLARY_LMP"] = sys.argv[k + 1]
    del sys.argv[k:k + 2]
import numpy as np  # noqa: E402
import captest as ct  # noqa: E402
import test_agglomerate as ta  # noqa: E402

def bed(plugin, npr):
    ct.PLUGIN = plugin
    atoms, vel, wet, L = ta.sheared_bed(rate=ta.RATE)
    body = "thermo 100\n" + "\n".join(f"run 100\n{ta.report()}" for _ in range(20))
    out, _ = ct.run(ta.deck(body, wet=ta.ids(wet), agg="fix agg all agglomerate 100",
                            integrate=True, gamma=ta.WEAK), nprocs=npr,
                    extra_files={"in.data": ta.data_file(atoms, L, vel)})
    return ta.parse(out)

def ellipsoid(plugin):
    ct.PLUGIN = plugin
    h = ta.DMIN; axes = np.array([14.0, 8.0, 5.0]) * h; L = 0.04
    pts = ta.lattice_ellipsoid(axes, h, np.zeros(3), ta.rotation(0.4, 0.3, 0.2))
    atoms = [(h, p[0] % L, p[1] % L, p[2] % L) for p in pts]
    out, _ = ct.run(ta.deck("run 0\n" + ta.report(), agg="fix agg all agglomerate 1", liquid=4 * ta.V),
                    extra_files={"in.data": ta.data_file(atoms, (L, L, L))})
    return ta.parse(out)

A, B = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
print("| deck | analyses | counters identical | l | D | M_g |")
print("|---|---|---|---|---|---|")
cases = [("moving bed, 1 rank", lambda p: bed(p, 1)), ("moving bed, 4 ranks", lambda p: bed(p, 4)),
         ("ellipsoid across the corner", ellipsoid)]
for name, f in cases:
    ra, rb = f(A), f(B)
    assert len(ra) == len(rb)
    exact = all(x[k] == y[k] for x, y in zip(ra, rb)
                for k in ("nagg", "nwet0", "nbond", "nbond0", "lost", "formed", "nlost", "ncluster"))
    rel = {k: max(abs(x[k] - y[k]) / max(abs(x[k]), 1e-300) for x, y in zip(ra, rb))
           for k in ("l", "D", "Mg")}
    print(f"| {name} | {len(ra)} | {'yes' if exact else 'NO'} | {rel['l']:.1e} | {rel['D']:.1e} | {rel['Mg']:.1e} |")
