"""pair_style gran/hooke/history/capillary: the bridge engine on LAMMPS's
gran/hooke/history contacts.  Dry it is its parent bit for bit; wet, with contact laws
that are the same in both styles, its bridges are those of granular/capillary; it
restarts, runs on 2 ranks, and its single() reports the bridge terms."""
import os
import unittest

import captest as ct
import test_cloud as tcl

V = tcl.V
LIQ = f"capillary 0.073 0 volume {V} lubrication 1e-3 4e-7"
# frictionless spring-dashpot: kn 1e6 N/m, mass-scaled damping 2e5 1/s, no tangential force
HOOKE = "pair_style gran/hooke/history 1e6 0 2e5 0 0 1\npair_coeff * *"
HOOKE_CAP = f"pair_style gran/hooke/history/capillary 1e6 0 2e5 0 0 1\npair_coeff * * {LIQ}"
GRANULAR_CAP = ("pair_style granular/capillary\npair_coeff * * hooke 1e6 2e5 damping mass_velocity "
                f"tangential linear_nohistory 0 0 {LIQ}")
# with friction (gran/hooke/history's own tangential history)
HOOKE_F = "pair_style gran/hooke/history 1e6 8e5 2e5 1e5 0.3 1\npair_coeff * *"
HOOKE_F_CAP = f"pair_style gran/hooke/history/capillary 1e6 8e5 2e5 1e5 0.3 1\npair_coeff * * {LIQ}"


def deck(pair_lines, body, liquid=4 * V, a=1.3e-3):
    d = tcl.cloud(body=body, liquid=liquid, a=a)
    start = d.index("pair_style granular/capillary")
    end = d.index("\n", d.index("pair_coeff", start))
    return d[:start] + pair_lines + d[end:]


def run(pair_lines, body, nprocs=1, liquid=4 * V, a=1.3e-3, workdir=None):
    return ct.run(deck(pair_lines, body, liquid, a), nprocs=nprocs, workdir=workdir,
                  extra_files={"cloud.data": tcl.cloud_data(a)})


EVENTS = (tcl.STATS + 'fix pr all print 50 "CAP e ${nb} ${nf} ${nr} $(v_free:%.17g) '
          '$(v_tot:%.17g)" screen yes\n')
FINAL = ("write_dump all custom final.dump id fx fy fz x y z vx vy vz d_liquid "
         "f_CAPILLARY_BRIDGES modify sort id format float %.17g\n")
BRIDGES = ("compute br all capillary/bridges\n"
           "dump b all local 1000000 bridges.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] c_br[6]\n"
           "dump_modify b format float %.17g\n")


def read_bridges(path, step):
    """{(id1, id2): (gap, volume, fcap, flub)} of the snapshot at timestep step."""
    with open(path) as f:
        lines = f.read().splitlines()
    out, k = {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP") and int(lines[k + 1]) == step:
            n = int(lines[k + 3])
            while not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            for l in lines[k + 1:k + 1 + n]:
                w = [float(x) for x in l.split()]
                out[(int(w[0]), int(w[1]))] = tuple(w[2:])
            return out
        k += 1
    raise AssertionError(f"no step {step} in {path}")


class Dry(ct.DeckTest):
    def test_bit_identical_to_parent(self):
        body = "run 400\n" + FINAL.replace(" d_liquid f_CAPILLARY_BRIDGES", "")
        a = 1.1e-3    # dense: many contacts, with friction and history
        _, wp = run(HOOKE_F, body, liquid=0.0, a=a)
        _, wc = run(HOOKE_F_CAP.replace(f"pair_coeff * * {LIQ}", "pair_coeff * *"), body,
                    liquid=0.0, a=a)
        _, wd = run(HOOKE_F_CAP, body, liquid=0.0, a=a)
        # no liquid words: the parent's arithmetic, bit for bit
        tcl.assert_identical_dumps(self, os.path.join(wp, "final.dump"), os.path.join(wc, "final.dump"))
        # liquid words, every atom dry: the same too
        tcl.assert_identical_dumps(self, os.path.join(wp, "final.dump"), os.path.join(wd, "final.dump"))


class Wet(ct.DeckTest):
    def test_same_bridges_as_granular_capillary(self):
        # the same frictionless spring-dashpot in both styles: the contacts agree to
        # round-off, so the bridge events, the liquid and the bridge forces must agree
        steps = 1000
        body = EVENTS + BRIDGES.replace("1000000", str(steps)) + f"run {steps}\n" + FINAL
        out_g, wg = run(GRANULAR_CAP, body)
        out_h, wh = run(HOOKE_CAP, body)
        eg, eh = ct.values(out_g, "e"), ct.values(out_h, "e")
        self.assertGreater(eg[-1][1], eg[0][1], "no bridge formed during the run: test vacuous")
        self.assertGreater(eg[-1][2], 0, "no bridge ruptured during the run: test vacuous")
        self.assertEqual([r[:3] for r in eg], [r[:3] for r in eh], "bridges, formed, ruptured")
        for a, b in zip(eg, eh):
            self.assertRel(a[3], b[3], 1e-12, "free liquid")
            self.assertRel(a[4], b[4], 1e-12, "total liquid")
        _, dg = ct.read_dump(os.path.join(wg, "final.dump"))
        _, dh = ct.read_dump(os.path.join(wh, "final.dump"))
        for i in dg:
            self.assertAlmostEqual(dg[i][9], dh[i][9], delta=1e-12 * V, msg=f"liquid of atom {i}")
            self.assertEqual(dg[i][10], dh[i][10], f"bridges of atom {i}")
        for step, tol in ((0, 1e-13), (steps, 1e-8)):
            bg = read_bridges(os.path.join(wg, "bridges.dump"), step)
            bh = read_bridges(os.path.join(wh, "bridges.dump"), step)
            self.assertGreater(len(bg), 50)
            self.assertEqual(sorted(bg), sorted(bh), f"bridge pairs at step {step}")
            fmax = max(abs(v[2]) for v in bg.values())
            for p in bg:
                for k in (0, 2, 3):    # gap, capillary, lubrication
                    scale = 1e-3 * tcl.DMIN if k == 0 else fmax
                    self.assertLess(abs(bg[p][k] - bh[p][k]), tol * scale, f"{p} column {k} at step {step}")

    def test_serial_equals_mpi(self):
        body = EVENTS + "run 600\n"
        e1 = ct.values(run(HOOKE_F_CAP, body)[0], "e")
        e2 = ct.values(run(HOOKE_F_CAP, body, nprocs=2)[0], "e")
        self.assertEqual([r[:3] for r in e1], [r[:3] for r in e2])
        self.assertGreater(e1[-1][2], 0, "no rupture: test vacuous")
        for a, b in zip(e1, e2):
            self.assertRel(a[4], b[4], 1e-12, "total liquid")

    def test_newton_and_liquid_conserved(self):
        body = (tcl.STATS + "compute fs all reduce sum fx fy fz\n"
                "variable fabs atom abs(fx)+abs(fy)+abs(fz)\ncompute fa all reduce sum v_fabs\n"
                'fix pr all print 100 "CAP s $(c_fs[1]:%.17g) $(c_fs[2]:%.17g) $(c_fs[3]:%.17g) '
                '$(c_fa:%.17g) $(v_tot:%.17g)" screen yes\nrun 2000\n')
        rows = ct.values(run(HOOKE_F_CAP, body)[0], "s")
        total0 = 100 * 4 * V    # 100 atoms with 4 V each
        for r in rows:
            for k in range(3):
                self.assertLess(abs(r[k]), 1e-12 * r[3], "sum of forces")
            self.assertRel(r[4], total0, 1e-12, "liquid")

    def test_restart_continues(self):
        n = 300
        pr = 'print "CAP s ${nb} ${nf} ${nr} $(v_tot:%.17g)"\n'
        out_a, wa = run(HOOKE_F_CAP, tcl.STATS + f"run {n}\nrun 0\nrun {n}\n" + FINAL + pr)
        out_b1, wb = run(HOOKE_F_CAP, tcl.STATS + f"run {n}\nwrite_restart half.restart\n" + pr)
        deck2 = ct.header() + f"""
read_restart half.restart
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
neighbor {0.4 * tcl.DMIN} bin
neigh_modify every 1 delay 0 check yes
timestep 5e-7
fix nve all nve/sphere
""" + tcl.STATS + f"run 0\nrun {n}\n" + FINAL + pr
        out_b, _ = ct.run(deck2, workdir=wb)
        self.assertIn("restoring pair style gran/hooke/history/capillary from restart", out_b)
        self.assertIn("fix style: CAPILLARY/BRIDGE", out_b, "bridge state not restored")
        half = ct.values(out_b1, "s")[0]
        self.assertGreater(half[2], 0, "no rupture before the restart: test vacuous")
        sa, sb = ct.values(out_a, "s")[-1], ct.values(out_b, "s")[-1]
        self.assertEqual(sa[:3], sb[:3])
        self.assertRel(sa[3], sb[3], 1e-14)
        tcl.compare_dumps(self, os.path.join(wa, "final.dump"), os.path.join(wb, "final.dump"), 1e-10)

    def test_single_reports_the_bridge_terms(self):
        # pair/local p11 p12 p13 (after gran/hooke/history's 10 outputs) against the
        # bridge compute at the same step, pair by pair: property/local patom1 patom2
        # walks the same neighbour list with the same filter (both are occasional copies
        # of the pair's list, cut at the pair cut-off), so in one dump local its rows name
        # the atoms of pair/local's rows; the gap of each bridge (dist less the two radii)
        # checks that the rows are matched
        body = (BRIDGES.replace("1000000", "1") +
                "compute pl all pair/local dist p11 p12 p13\n"
                "compute pp all property/local patom1 patom2\n"
                "dump p all local 1 pairs.dump index c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]\n"
                "dump_modify p format float %.17g\nrun 0\n"
                "write_dump all custom radii.dump id radius modify format float %.17g\n")
        _, w = run(HOOKE_CAP, body, a=1.1e-3)
        br = read_bridges(os.path.join(w, "bridges.dump"), 0)
        _, radii = ct.read_dump(os.path.join(w, "radii.dump"))
        with open(os.path.join(w, "pairs.dump")) as f:
            pl = [l.split() for l in f.read().split("ITEM: ENTRIES")[1].splitlines()[1:] if l.strip()]
        checked = dry = 0
        listed = set()
        for a in pl:
            i, j = int(float(a[1])), int(float(a[2]))
            dist, fc, fl, vol = (float(x) for x in a[3:7])
            key = (min(i, j), max(i, j))
            self.assertNotIn(key, listed, f"pair {key} listed twice")
            listed.add(key)
            if vol == 0.0:
                self.assertNotIn(key, br, f"pair/local says {key} is dry, the bridge compute lists it")
                self.assertEqual((fc, fl), (0.0, 0.0))
                dry += 1
                continue
            self.assertIn(key, br, f"pair/local row {a}: no bridge between these atoms")
            gap, bvol, bcap, blub = br[key]
            self.assertAlmostEqual(gap, dist - radii[i][0] - radii[j][0], delta=1e-12 * tcl.DMIN,
                                   msg=f"gap of {key}: the rows are not matched")
            self.assertEqual(bvol, vol, f"volume of {key}")
            self.assertRel(-fc, bcap, 1e-12, f"capillary force of {key}")
            self.assertAlmostEqual(blub, fl, delta=1e-12 * max(abs(fl), bcap), msg=f"lubrication of {key}")
            checked += 1
        self.assertGreater(checked, 20)
        self.assertGreater(dry, 0, "every listed pair is bridged: the zero case is not tested")
        # and every bridge in contact (within the pair cut-off and the list) is listed
        touching = [p for p, v in br.items() if v[0] < 0]
        self.assertGreater(len(touching), 10)
        for p in touching:
            self.assertIn(p, listed, f"bridge {p} in contact, not listed by pair/local")


class Example(ct.DeckTest):
    def test_example_runs(self):
        # examples/hooke-capillary/in.wet-gas, shortened: bridges form and rupture and the
        # liquid balance holds
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                           "hooke-capillary")
        deck = open(os.path.join(src, "in.wet-gas")).read().replace(
            "../../potentials", os.path.join(src, "..", "..", "potentials"))
        deck = deck.replace("plugin load ${plugin}", ct.header().strip()) if ct.header() else \
            deck.replace("plugin load ${plugin}", "")
        out, _ = ct.run(deck.replace("variable steps index 20000", "variable steps index 2000"))
        rows = [l.split() for l in out.splitlines() if l.split()[:1] == ["2000"]]
        self.assertTrue(rows, out[-2000:])
        nb, formed, ruptured, liquid = (float(x) for x in rows[-1][2:6])
        self.assertGreater(ruptured, 0)
        self.assertEqual(nb, formed - ruptured)
        self.assertRel(liquid, 1728 * 1e-10, 1e-12)


class Errors(ct.DeckTest):
    def check(self, pair_lines, frag):
        out, _ = ct.run(deck(pair_lines, "run 0\n"), expect_error=True,
                        extra_files={"cloud.data": tcl.cloud_data()})
        err = [l for l in out.splitlines() if l.startswith("ERROR")]
        self.assertTrue(err, out[-2000:])
        self.assertIn(frag, err[0])

    def test_contact_words_in_pair_coeff(self):
        self.check(HOOKE_CAP.replace("pair_coeff * *", "pair_coeff * * hooke 1e6"),
                   "pair_coeff gran/hooke/history/capillary: unknown keyword hooke")

    def test_wrong_number_of_settings(self):
        self.check(HOOKE_CAP.replace("1e6 0 2e5 0 0 1", "1e6 0 2e5 0 0"),
                   "expected Kn Kt gamma_n gamma_t xmu dampflag")

    def test_maxbridge(self):
        self.check(HOOKE_CAP.replace("0 0 1\n", "0 0 1 maxbridge 0\n"),
                   "maxbridge 0 must be between 1 and 1000")

    def test_liquid_word_errors_as_granular_capillary(self):
        self.check(HOOKE_CAP.replace("volume 2.7e-11", "volume -1"),
                   "bridge volume -1 must be finite and > 0")


if __name__ == "__main__":
    unittest.main()
