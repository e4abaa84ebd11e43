"""Two builds of the plugin on the same decks, side by side: forces, bridge events and
per-atom liquid.  For a change of the bridge engine that must not change the physics
(issue 12): the forces agree to round-off on the same positions (step 0; the order of
summation may change), and the bridge histories (bridges, formed, ruptured at every step, the
liquid of every atom at the end) are identical.

  /usr/bin/python3 tools/checks/compare_engines.py OLD.so NEW.so [--lmp LMP] [--steps N]

The decks are those of the deck tests (tests/decks/test_cloud.py): the wet cloud with
lubrication, on 1 and 2 ranks and with newton off, the Willett and Rabinovich laws, and
an all-wet gas (bench/in.dry with every atom wet).
"""
import argparse
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "decks"))
import captest as ct  # noqa: E402
import test_cloud as tcl  # noqa: E402

EVERY = ('variable nb equal f_CAPILLARY_BRIDGES[1]\n'
         'variable nf equal f_CAPILLARY_BRIDGES[4]\n'
         'variable nr equal f_CAPILLARY_BRIDGES[5]\n'
         'variable fr equal f_CAPILLARY_BRIDGES[3]\n'
         'fix pr all print 1 "CAP e ${nb} ${nf} ${nr} $(v_fr:%.17g)" screen yes\n')


def cloud_body(steps, first):
    return (EVERY + f"dump f all custom 1 forces.dump id fx fy fz\n"
            f"dump_modify f format float %.17g sort id\n"
            f"run {first}\nundump f\nrun {steps - first}\n"
            f"write_dump all custom end.dump id d_liquid f_CAPILLARY_BRIDGES modify format float %.17g sort id\n")


def decks(steps):
    first = 20
    body = cloud_body(steps, first)
    out = []
    out.append(("cloud, 1 rank", 1, tcl.cloud(body=body)))
    out.append(("cloud, 2 ranks", 2, tcl.cloud(body=body)))
    # liquid short (0.7 V per atom, about one share): the payment rule decides
    out.append(("cloud, liquid short, 1 rank", 1, tcl.cloud(body=body, liquid=0.7 * tcl.V)))
    out.append(("cloud, liquid short, 4 ranks", 4, tcl.cloud(body=body, liquid=0.7 * tcl.V)))
    out.append(("cloud, newton off", 1, tcl.cloud(body="newton off\n" + body).replace(
        "atom_style sphere", "newton off\natom_style sphere")))
    for model in ("willett", "rabinovich"):
        d = tcl.cloud(body=body).replace("volume 2.7e-11", f"volume 2.7e-11 model {model}")
        out.append((f"cloud, {model}", 1, d))
    return out


def allwet(steps):
    deck = open(os.path.join(here, "..", "..", "bench", "in.dry")).read()
    return deck.replace("run ${steps}", "set type 1 d_liquid 1e-10\n" + cloud_body(int(steps), 20))


def run(nprocs, deck, workdir):
    os.makedirs(workdir, exist_ok=True)
    return ct.run(deck, nprocs=nprocs, workdir=workdir,
                  extra_files={"cloud.data": tcl.cloud_data()})


def compare(name, nprocs, deck_old, deck_new, base):
    oa, wa = run(nprocs, deck_old, os.path.join(base, "old"))
    ob, wb = run(nprocs, deck_new, os.path.join(base, "new"))
    fa = ct.read_dump_all(os.path.join(wa, "forces.dump"))
    fb = ct.read_dump_all(os.path.join(wb, "forces.dump"))
    worst = []
    for (sa, da), (sb, db) in zip(fa, fb):
        assert sa == sb
        fmax = max(max(abs(v) for v in row) for row in da.values())
        w = max(abs(da[i][k] - db[i][k]) for i in da for k in range(3)) / fmax
        worst.append(w)
    ea, eb = ct.values(oa, "e"), ct.values(ob, "e")
    same_counts = [r[:3] for r in ea] == [r[:3] for r in eb]
    free = max(abs(a[3] - b[3]) / max(abs(a[3]), 1e-300) for a, b in zip(ea, eb))
    _, la = ct.read_dump(os.path.join(wa, "end.dump"))
    _, lb = ct.read_dump(os.path.join(wb, "end.dump"))
    liq = max(abs(la[i][0] - lb[i][0]) / max(abs(la[i][0]), 1e-30) for i in la)
    nbr = all(la[i][1] == lb[i][1] for i in la)
    ev = ea[-1]
    return {"deck": name, "steps": len(ea) - 1, "bridges": int(ev[0]), "formed": int(ev[1]),
            "ruptured": int(ev[2]), "f0": worst[0], "fmax_first": max(worst),
            "counts_identical": same_counts and nbr, "free_liquid": free, "atom_liquid": liq}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--lmp", default=os.environ.get("CAPILLARY_LMP", "lmp"))
    ap.add_argument("--steps", type=int, default=1500)
    ap.add_argument("--work", default="/tmp/compare-engines")
    a = ap.parse_args()
    ct.LMP = a.lmp
    # the decks run in their own directories: the plugins by absolute path
    a.old, a.new = os.path.abspath(a.old), os.path.abspath(a.new)
    rows = []
    ct.PLUGIN = a.old    # the decks load the plugin named when they are written
    old_decks = decks(a.steps)
    ct.PLUGIN = a.new
    new_decks = decks(a.steps)
    for k, ((name, nprocs, d_old), (_, _, d_new)) in enumerate(zip(old_decks, new_decks)):
        rows.append(compare(name, nprocs, d_old, d_new, os.path.join(a.work, f"d{k}")))
        print(rows[-1], flush=True)
    d_old = allwet(300).replace("${plugin}", a.old)
    d_new = allwet(300).replace("${plugin}", a.new)
    rows.append(compare("all-wet gas (bench/in.dry)", 1, d_old, d_new, os.path.join(a.work, "allwet")))
    print(rows[-1], flush=True)
    print("\n| deck | steps | bridges at end | formed | ruptured | max force difference, "
          "step 0 | over the first 20 steps | bridge counts identical | free liquid | "
          "per-atom liquid at end |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['deck']} | {r['steps']} | {r['bridges']} | {r['formed']} | {r['ruptured']} | "
              f"{r['f0']:.1e} | {r['fmax_first']:.1e} | {'yes' if r['counts_identical'] else 'NO'} | "
              f"{r['free_liquid']:.1e} | {r['atom_liquid']:.1e} |")
    print("(force differences: max over atoms and components of |f_new - f_old| / max |f_old|;"
          " after step 0 the trajectories themselves separate, from round-off; liquid: largest"
          " relative difference)")
    bad = [r for r in rows if not r["counts_identical"] or r["f0"] > 1e-12]
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
