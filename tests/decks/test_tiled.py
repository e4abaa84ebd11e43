"""comm_style tiled and load balancing with rcb (issue 23): the bridge engine's messages
travel by the fixed-size reverse comm that CommTiled implements, so bridges run under
comm_style tiled with fix balance rcb, with the decisions of comm_style brick: the same
bridges, events and liquids, forces to round-off, on 2 and 4 ranks.

LAMMPS's own contact history (fix neigh/history) needs the variable-size reverse comm
with newton on, which CommTiled does not have: with history, tiled runs use newton off,
and newton on stops at set-up with the pair's ERROR.  Without history (linear_nohistory)
newton on works under tiled too."""
import os
import re
import unittest

import captest as ct
import test_cloud as tc

TILED = "comm_style tiled\nfix bal all balance 50 1.05 rcb\n"
NEWTON_OFF = ("units si\n", "units si\nnewton off\n")


def cloud(newton_off=False, **kw):
    deck = tc.cloud(**kw)
    return deck.replace(*NEWTON_OFF) if newton_off else deck


def run(nprocs=1, newton_off=False, data=None, **kw):
    return ct.run(cloud(newton_off, **kw), nprocs=nprocs,
                  extra_files={"cloud.data": data or tc.cloud_data()})
# a history: bridges, formed, ruptured every 20 steps
HISTORY = 'fix hist all print 20 "CAP h ${nb} ${nf} ${nr}" screen yes\n'


def body(tiled, agg=False):
    b = tc.STATS + HISTORY
    if agg:
        b += ("fix agg all agglomerate 50\n"
              'fix pa all print 50 "CAP a $(f_agg[1]) $(f_agg[3]) $(f_agg[5]) $(f_agg[8]:%.17g) '
              '$(f_agg[10]:%.17g)" screen yes\n')
    return (TILED if tiled else "") + b + tc.MPI_BODY


class Tiled(ct.DeckTest):

    def test_rcb_equals_brick(self):
        for boundary in ("p p p", "p p f"):
            ref, w1 = run(body=body(False), boundary=boundary)
            s1 = ct.values(ref, "s")[0]
            h1 = ct.values(ref, "h")
            self.assertGreater(s1[3] * s1[4], 0, "no bridge formed or ruptured: test vacuous")
            for npr in (2, 4):
                with self.subTest(boundary=boundary, nprocs=npr):
                    brick, wb = run(npr, True, body=body(False), boundary=boundary)
                    tiled, wt = run(npr, True, body=body(True), boundary=boundary)
                    self.assertIn(f"with {npr} MPI tasks", tiled)
                    # the history of brick on the same ranks, and of the serial run
                    self.assertEqual(ct.values(tiled, "h"), ct.values(brick, "h"))
                    self.assertEqual(ct.values(tiled, "h"), h1)
                    sb = ct.values(brick, "s")[0]
                    tc.assert_same_as_serial(self, sb, wb, tiled, wt,
                                             f"tiled rcb against brick, {npr} ranks, {boundary}")

    def test_newton_on_without_history(self):
        # no contact history: newton on runs under tiled too, with the serial bridges
        ref, w1 = run(pair="capillary-nohist", body=body(False))
        out, wn = run(4, pair="capillary-nohist", body=body(True))
        self.assertEqual(ct.values(out, "h"), ct.values(ref, "h"))
        tc.assert_same_as_serial(self, ct.values(ref, "s")[0], w1, out, wn, "tiled, newton on")

    def test_newton_on_with_history_stops_at_setup(self):
        out, _ = ct.run(tc.cloud(body=TILED + "run 10\n"), nprocs=2, expect_error=True,
                        extra_files={"cloud.data": tc.cloud_data()})
        err = [l for l in out.splitlines() if l.startswith("ERROR")][0]
        self.assertIn("comm_style tiled needs 'newton off'", err)
        self.assertNotIn("Step", out.split("ERROR")[0].split("run 10")[-1], "not at set-up")

    def test_rcb_balances_an_uneven_cloud(self):
        # the cloud in one half of a box twice as long in x: brick on 2 ranks leaves one
        # rank nearly empty, rcb splits the atoms; the bridges are those of the serial run
        data = tc.cloud_data()
        xhi = [l for l in data.splitlines() if l.endswith("xlo xhi")][0]
        lx = float(xhi.split()[1])
        data = data.replace(xhi, f"0 {2 * lx!r} xlo xhi")
        uneven = (tc.STATS + HISTORY + "comm_style tiled\n"
                  "fix bal all balance 20 1.05 rcb\n"
                  'fix pb all print 100 "CAP b $(f_bal[3]:%.6g) $(f_bal:%.6g)" screen yes\n'
                  + tc.MPI_BODY)
        ref, w1 = run(data=data, newton_off=True, body=tc.STATS + HISTORY + tc.MPI_BODY)
        out, wn = run(2, True, data=data, body=uneven)
        rows = ct.values(out, "b")
        self.assertGreater(max(r[0] for r in rows), 1.5, "brick was not uneven: test vacuous")
        self.assertLess(rows[-1][1], 1.2, "rcb did not balance")
        self.assertEqual(ct.values(out, "h"), ct.values(ref, "h"))
        tc.assert_same_as_serial(self, ct.values(ref, "s")[0], w1, out, wn, "uneven, rcb")

    def test_agglomerate_under_tiled(self):
        # fix agglomerate's label propagation and rendezvous under tiled: the sheared wet
        # cluster across a periodic boundary of test_agglomerate, its membership, counters
        # and geometry those of one rank (newton off for both: the contact history)
        import test_agglomerate as ta
        atoms, vel, wet, L = ta.sheared_bed(rate=ta.RATE)
        body = ("thermo 100\n" + "\n".join(f"run 100\n{ta.report()}" for _ in range(10)))

        def agg_run(nprocs, tiled):
            d = ta.deck((TILED.replace("50", "100") if tiled else "") + body, wet=ta.ids(wet),
                        agg="fix agg all agglomerate 100", integrate=True, gamma=ta.WEAK)
            d = d.replace(*NEWTON_OFF)
            out, _ = ct.run(d, nprocs=nprocs, extra_files={"in.data": ta.data_file(atoms, L, vel)})
            return ta.parse(out)

        s1 = agg_run(1, False)
        self.assertGreater(s1[-1]["lost"], 0, "no bridge lost: test vacuous")
        for npr in (2, 4):
            with self.subTest(nprocs=npr):
                sn = agg_run(npr, True)
                self.assertEqual(len(sn), len(s1))
                for r1, rn in zip(s1, sn):
                    for k in ("nagg", "nwet0", "nbond", "nbond0", "lost", "formed", "nlost",
                              "ncluster"):
                        self.assertEqual(r1[k], rn[k], f"{k}, tiled on {npr} ranks")
                    for k in ("l", "D", "Mg", "cx", "cy", "cz"):
                        self.assertLessEqual(abs(r1[k] - rn[k]), 1e-9 * max(abs(r1[k]), ta.DMIN),
                                             f"{k}, tiled on {npr} ranks")


class HeapExample(ct.DeckTest):
    """examples/wet-heap/in.heap runs balanced and unbalanced on 2 ranks (shortened), its
    spheres bridge on contact, and the liquid is what was added."""

    def test_runs_both_ways(self):
        src = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
        deck = open(os.path.join(src, "examples", "wet-heap", "in.heap")).read()
        load = "variable load index 0\n" if ct.NO_PLUGIN else f"variable plugin index {ct.PLUGIN}\n"
        for b in (1, 0):
            with self.subTest(balance=b):
                out, _ = ct.run(load + f"variable balance index {b}\nvariable steps index 6000\n"
                                + deck, nprocs=2)
                m = re.search(r"^HEAP balance (\d) atoms (\d+) bridges (\d+) liquid (\S+) "
                              r"added (\S+)$", out, re.M)
                self.assertIsNotNone(m, out[-2000:])
                self.assertGreater(int(m.group(2)), 100)
                self.assertGreater(int(m.group(3)), 0, "no bridge in the heap")
                self.assertRel(float(m.group(4)), float(m.group(5)), 1e-9)


if __name__ == "__main__":
    unittest.main()
