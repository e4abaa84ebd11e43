"""Many-particle deck tests on a periodic wet cloud: Newton's third law and
momentum, serial against MPI, restart, skin independence, and identity with
pair granular when dry."""
import os
import random
import unittest

import captest as ct

DMIN = 8e-4
V = 2.7e-11


def cloud_data(a=1.3e-3, n=(5, 5, 4), seed=1):
    """Data file: beads on a jittered cubic lattice filling a periodic box,
    diameters uniform in [d_min, 1.5 d_min], random velocities (same for any
    number of ranks, since the file fixes every ID)."""
    rng = random.Random(seed)
    lines = ["wet cloud for CAPILLARY tests", "", f"{n[0]*n[1]*n[2]} atoms", "1 atom types",
             f"0 {n[0]*a!r} xlo xhi", f"0 {n[1]*a!r} ylo yhi", f"0 {n[2]*a!r} zlo zhi", "",
             "Atoms # sphere", ""]
    vel = ["", "Velocities", ""]
    k = 0
    for iz in range(n[2]):
        for iy in range(n[1]):
            for ix in range(n[0]):
                k += 1
                d = DMIN * (1 + 0.5 * rng.random())
                x = [(i + 0.5) * a + 1e-4 * (2 * rng.random() - 1) for i in (ix, iy, iz)]
                lines.append(f"{k} 1 {d!r} 2600 {x[0]!r} {x[1]!r} {x[2]!r}")
                v = [0.5 * (2 * rng.random() - 1) for _ in range(3)]
                vel.append(f"{k} {v[0]!r} {v[1]!r} {v[2]!r} 0 0 0")
    return "\n".join(lines + vel) + "\n"


def cloud(pair="capillary", skin=0.4 * DMIN, a=1.3e-3, liquid=4 * V, steps=0, dump_every=0,
          body="", lub=True, setup=True, boundary="p p p", processors=""):
    """The deck for the cloud of cloud_data(a); the data file is passed as cloud.data.
    A fixed (f) z boundary gets reflecting walls at the box's faces."""
    lubkw = "lubrication 1e-3 4e-7" if lub else ""
    if pair == "capillary":
        ps = "pair_style granular/capillary"
        pc = ("pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
              f" capillary 0.073 0 volume {V} {lubkw}")
    elif pair == "capillary-nokw":
        ps = "pair_style granular/capillary"
        pc = "pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
    elif pair == "granular-nohist":
        ps = "pair_style granular"
        pc = "pair_coeff * * hooke 1e6 0.8 tangential linear_nohistory 1.0 0.3 damping velocity"
    elif pair == "capillary-nohist":
        ps = "pair_style granular/capillary"
        pc = ("pair_coeff * * hooke 1e6 0.8 tangential linear_nohistory 1.0 0.3 damping velocity"
              f" capillary 0.073 0 volume {V} {lubkw}")
    else:
        ps = "pair_style granular"
        pc = "pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
    head = ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary {boundary}
{processors}
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
read_data cloud.data
set type 1 d_liquid {liquid}
"""
    if not setup:
        head = ""
    walls = "fix zwalls all wall/reflect zlo EDGE zhi EDGE" if boundary.split()[2] == "f" else ""
    return head + f"""
neighbor {skin} bin
neigh_modify every 1 delay 0 check yes
{ps}
{pc}
timestep 5e-7
fix nve all nve/sphere
{walls}
{body}
"""


def run_cloud(nprocs=1, workdir=None, **kw):
    a = kw.get("a", 1.3e-3)
    return ct.run(cloud(**kw), nprocs=nprocs, workdir=workdir,
                  extra_files={"cloud.data": cloud_data(a)})


def restart_deck(restart, extra=""):
    """The cloud deck's settings after read_restart (the styles and coefficients come from
    the restart file); `extra`: more lines, e.g. a compute."""
    return ct.header() + f"""
read_restart {restart}
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
neighbor {0.4 * DMIN} bin
neigh_modify every 1 delay 0 check yes
timestep 5e-7
fix nve all nve/sphere
""" + extra


STATS = ('variable nb equal f_CAPILLARY_BRIDGES[1]\n'
         'variable vbr equal f_CAPILLARY_BRIDGES[2]\n'
         'variable free equal f_CAPILLARY_BRIDGES[3]\n'
         'variable nf equal f_CAPILLARY_BRIDGES[4]\n'
         'variable nr equal f_CAPILLARY_BRIDGES[5]\n'
         'variable tot equal f_CAPILLARY_BRIDGES[8]\n')


def compare_dumps(tc, a, b, tol):
    cols, da = ct.read_dump(a)
    _, db = ct.read_dump(b)
    tc.assertEqual(sorted(da), sorted(db))
    fmax = max(max(abs(v) for v in row[0:3]) for row in da.values())
    tc.assertGreater(fmax, 0.0)
    worst = 0.0
    for i in da:
        for k in range(3):
            worst = max(worst, abs(da[i][k] - db[i][k]) / fmax)
    tc.assertLess(worst, tol, f"max force difference {worst:g} of max |f|")
    return worst


MPI_BODY = STATS + """
run 600
write_dump all custom final.dump id fx fy fz x y z d_liquid modify sort id format float %.17g
print "CAP s ${nb} $(v_vbr:%.17g) $(v_free:%.17g) ${nf} ${nr} $(v_tot:%.17g)"
"""


def assert_same_as_serial(tc, s1, w1, outn, wn, msg):
    """A run of MPI_BODY on several ranks (output outn, directory wn) against the serial
    one (its CAP s row s1, directory w1): the same bridges and events, liquids to 1e-12,
    forces to 1e-10 of the largest, the liquid of every atom to 1e-12 V."""
    sn = ct.values(outn, "s")[0]
    tc.assertEqual(s1[0], sn[0], "bridge count, " + msg)
    tc.assertEqual(s1[3], sn[3], "bridges formed, " + msg)
    tc.assertEqual(s1[4], sn[4], "bridges ruptured, " + msg)
    for k in (1, 2, 5):
        tc.assertRel(s1[k], sn[k], 1e-12, "liquid, " + msg)
    compare_dumps(tc, os.path.join(w1, "final.dump"), os.path.join(wn, "final.dump"), 1e-10)
    _, d1 = ct.read_dump(os.path.join(w1, "final.dump"))
    _, dn = ct.read_dump(os.path.join(wn, "final.dump"))
    for i in d1:
        tc.assertAlmostEqual(d1[i][6], dn[i][6], delta=1e-12 * V)


def assert_identical_dumps(tc, a, b):
    """Every column of every atom equal to the last bit."""
    cols, da = ct.read_dump(a)
    _, db = ct.read_dump(b)
    tc.assertEqual(sorted(da), sorted(db))
    tc.assertGreater(max(max(abs(v) for v in row[0:3]) for row in da.values()), 0.0)
    for i in da:
        tc.assertEqual(da[i], db[i], f"atom {i}: {cols}")


class Cloud(ct.DeckTest):
    def test_newton_and_momentum(self):
        body = STATS + """
variable fabs atom abs(fx)+abs(fy)+abs(fz)
compute fs all reduce sum fx fy fz
compute fa all reduce sum v_fabs
variable px equal mass(all)*vcm(all,x)
variable py equal mass(all)*vcm(all,y)
variable pz equal mass(all)*vcm(all,z)
fix pr all print 200 "CAP s ${nb} $(c_fs[1]:%.17g) $(c_fs[2]:%.17g) $(c_fs[3]:%.17g) $(c_fa:%.17g) $(v_px:%.17g) $(v_py:%.17g) $(v_pz:%.17g) ${nf} ${nr} $(v_tot:%.17g)" screen yes
run 4000
"""
        out, _ = run_cloud(body=body)
        rows = ct.values(out, "s")
        self.assertGreaterEqual(len(rows), 20)
        self.assertGreater(rows[0][0], 50, "the cloud should start with many bridges")
        self.assertGreater(rows[-1][9] + rows[-1][8], 0, "no bridge event happened")
        p0 = rows[0][5:8]
        pscale = max(abs(x) for x in p0) + 1e-30
        for r in rows:
            for k in range(3):
                self.assertLess(abs(r[1 + k]), 1e-12 * r[4], "sum of forces")
                self.assertLess(abs(r[5 + k] - p0[k]), 1e-10 * pscale + 1e-22, "momentum")
            # liquid conservation: 100 atoms started with 4 V each
            self.assertRel(r[10], 100 * 4 * V, 1e-13, "total liquid")

    def test_serial_equals_mpi(self):
        formed = {}
        # ample liquid (4 V each), and short (0.7 V: about one share each), where the
        # payment rule decides which bridges form
        for liquid in (4 * V, 0.7 * V):
            out1, w1 = run_cloud(body=MPI_BODY, nprocs=1, liquid=liquid)
            s1 = ct.values(out1, "s")[0]
            formed[liquid] = s1[3]
            # 2, 4 and 8 ranks (oversubscribed): the events cross 1, 2 and 3 directions of
            # subdomain boundaries, and 8 ranks give 12-atom subdomains
            for npr in (2, 4, 8):
                outn, wn = run_cloud(body=MPI_BODY, nprocs=npr, liquid=liquid)
                self.assertIn(f"with {npr} MPI tasks", outn)
                assert_same_as_serial(self, s1, w1, outn, wn, f"{npr} ranks, liquid {liquid / V:g} V")
        self.assertLess(formed[0.7 * V], formed[4 * V], "short liquid refused no bridge")

    def test_serial_equals_mpi_nonperiodic_split(self):
        # z fixed and split over 2 and 4 ranks: the swaps at the box's z faces exchange
        # no atoms, and comm then hands the fix a receive buffer holding an older
        # message (a bug hung the run or posted stale bridge messages to other atoms)
        ref, w1 = run_cloud(body=MPI_BODY, boundary="p p f")
        s1 = ct.values(ref, "s")[0]
        self.assertGreater(s1[3] * s1[4], 0, "no bridge formed or ruptured: test vacuous")
        self.assertRel(s1[5], 100 * 4 * V, 1e-13, "total liquid, serial")
        for npr in (2, 4):
            with self.subTest(nprocs=npr):
                out, wn = run_cloud(body=MPI_BODY, nprocs=npr, boundary="p p f",
                                    processors=f"processors 1 1 {npr}")
                self.assertIn(f"1 by 1 by {npr} MPI processor grid", out)
                assert_same_as_serial(self, s1, w1, out, wn, f"{npr} ranks along a fixed z")

    def test_newton_off_same_bridges(self):
        # newton off: each owner evaluates its own side of a bridge to a ghost, the lower
        # ID's owner judges the rupture; on 1 and 2 ranks the bridges are those of newton on
        body = (STATS + 'fix pr all print 50 "CAP s ${nb} ${nf} ${nr} $(v_tot:%.17g)" screen yes\n'
                "variable fabs atom abs(fx)+abs(fy)+abs(fz)\ncompute fs all reduce sum fx fy fz\n"
                "compute fa all reduce sum v_fabs\n"
                'fix pf all print 50 "CAP f $(c_fs[1]:%.17g) $(c_fs[2]:%.17g) $(c_fs[3]:%.17g) '
                '$(c_fa:%.17g)" screen yes\nrun 1500\n'
                "write_dump all custom final.dump id fx fy fz x y z d_liquid modify sort id "
                "format float %.17g\n")
        ref, wr = run_cloud(body=body)
        rows_ref = ct.values(ref, "s")
        self.assertGreater(rows_ref[-1][2], 0, "no rupture: test vacuous")
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                deck = cloud(body=body).replace("units si\n", "units si\nnewton off\n")
                self.assertIn("newton off", deck)
                out, w = ct.run(deck, nprocs=nprocs, extra_files={"cloud.data": cloud_data()})
                rows = ct.values(out, "s")
                self.assertEqual([r[:3] for r in rows], [r[:3] for r in rows_ref])
                for a, b in zip(rows, rows_ref):
                    self.assertRel(a[3], b[3], 1e-12, "total liquid")
                # each side of a bridge across a periodic boundary is computed from its own
                # image of the partner, whose position differs by round-off: the sum of
                # forces is zero to about 1e-11 of sum |f| here (the same before the bridge
                # engine's links, and for pair granular's contacts with newton off)
                for r in ct.values(out, "f"):
                    for k in range(3):
                        self.assertLess(abs(r[k]), 1e-10 * r[3], "sum of forces")
                compare_dumps(self, os.path.join(wr, "final.dump"), os.path.join(w, "final.dump"), 1e-8)

    def test_restart_continues(self):
        # N steps, restart, N steps against 2N steps in one go
        n, m = 300, 300
        dump = ("write_dump all custom final.dump id fx fy fz x y z d_liquid "
                "f_CAPILLARY_BRIDGES modify sort id format float %.17g\n")
        pr = 'print "CAP s ${nb} $(v_vbr:%.17g) ${nf} ${nr} $(v_tot:%.17g)"\n'
        # (run 0 recomputes the forces as a setup does: pair granular's forces at
        # the last step of a run and at the next setup differ by its history update)
        out_a, wa = run_cloud(body=STATS + f"run {n}\nrun 0\n" + dump.replace("final", "half") +
                              f"run {m}\n" + dump + pr)
        out_b1, wb = run_cloud(body=STATS + f"run {n}\nwrite_restart half.restart\n" + pr)
        deck2 = (restart_deck("half.restart") + STATS + "run 0\n" + dump.replace("final", "half")
                 + f"run {m}\n" + dump + pr)
        out_b, _ = ct.run(deck2, workdir=wb)
        self.assertIn("fix style: CAPILLARY/BRIDGE", out_b, "bridge state not restored")
        s_half = ct.values(out_b1, "s")[0]
        self.assertGreater(s_half[0], 50)
        self.assertGreater(s_half[3], 0, "no rupture before the restart: test vacuous")
        # the per-atom state right after read_restart: forces, liquid, bridge counts
        _, ha = ct.read_dump(os.path.join(wa, "half.dump"))
        _, hb = ct.read_dump(os.path.join(wb, "half.dump"))
        for i in ha:
            self.assertEqual(ha[i][6:], hb[i][6:], f"atom {i} liquid/bridges after restart")
        compare_dumps(self, os.path.join(wa, "half.dump"), os.path.join(wb, "half.dump"), 1e-10)
        # and the continued run
        sa, sb = ct.values(out_a, "s")[0], ct.values(out_b, "s")[0]
        self.assertEqual(sa[0], sb[0])
        self.assertEqual(sa[2], sb[2])
        self.assertEqual(sa[3], sb[3])
        self.assertRel(sa[1], sb[1], 1e-12)
        self.assertRel(sa[4], sb[4], 1e-14)
        compare_dumps(self, os.path.join(wa, "final.dump"), os.path.join(wb, "final.dump"), 1e-10)

    def test_skin_independence(self):
        series = []
        for skin in (0.1, 0.3, 1.0):
            body = STATS + 'fix pr all print 100 "CAP s ${nb} ${nf} ${nr}" screen yes\nrun 3000\n'
            out, _ = run_cloud(skin=skin * DMIN, body=body)
            series.append(ct.values(out, "s"))
        self.assertGreater(series[0][-1][2], 0, "no rupture happened: the test would be vacuous")
        for s in series[1:]:
            self.assertEqual(s, series[0])

    def test_dry_identical_to_pair_granular(self):
        dump = ("run 400\nwrite_dump all custom final.dump id fx fy fz x y z modify sort id "
                "format float %.17g\n")
        # a denser cloud, so that many contacts are active at the end
        a = 1.1e-3
        _, wg = run_cloud(pair="granular", a=a, body=dump)
        _, wc = run_cloud(pair="capillary-nokw", a=a, body=dump)
        _, wd = run_cloud(pair="capillary", a=a, liquid=0.0, body=dump)
        # no liquid keywords: the very same arithmetic as pair granular, bit for bit
        assert_identical_dumps(self, os.path.join(wg, "final.dump"), os.path.join(wc, "final.dump"))
        # liquid keywords but every atom dry: the same contact forces and the same
        # neighbour list (bridges reach their partners through the ghost cut-off,
        # not the pair cut-off), so the runs stay identical too
        assert_identical_dumps(self, os.path.join(wg, "final.dump"), os.path.join(wd, "final.dump"))


if __name__ == "__main__":
    unittest.main()
