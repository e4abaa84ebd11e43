"""The pair_style keywords that say when bridges form (issues 22 and 23):

- ``formation contact|none``: new bridges on contact after the start (default) or never
  (the study's reading: its bridges are activated once, between the neighbours inside the
  probe).  With none the bridge count never rises, the liquid balance holds, and restart
  and MPI keep the choice.
- ``initial yes|no``: the initial distribution is made once, at the set-up of the first
  run (among the atoms wet then), or never; ``initial yes`` given again between runs asks
  for one at the next run."""
import os
import unittest

import captest as ct
import test_cloud as tc

V = tc.V
SERIES = (tc.STATS + 'fix pr all print 25 "CAP t $(step) ${nb} ${nf} ${nr} $(v_tot:%.17g)" '
          'screen yes\n')


def with_keywords(deck, kw):
    """The cloud deck with pair_style keywords kw."""
    out = deck.replace("pair_style granular/capillary\n", f"pair_style granular/capillary {kw}\n")
    assert out != deck
    return out


def touching_pairs(data):
    """Pairs of the cloud's data file that overlap (periodic box, minimum image): the
    bridges that form on contact at the first step when every atom can pay."""
    lines = data.splitlines()
    box = [float(l.split()[1]) for l in lines if l.endswith(("xhi", "yhi", "zhi"))]
    k = lines.index("Atoms # sphere") + 2
    atoms = []
    while k < len(lines) and lines[k].strip():
        w = lines[k].split()
        atoms.append((float(w[2]), [float(x) for x in w[4:7]]))
        k += 1
    n = 0
    for a in range(len(atoms)):
        for b in range(a + 1, len(atoms)):
            d = [atoms[a][1][c] - atoms[b][1][c] for c in range(3)]
            d = [x - box[c] * round(x / box[c]) for c, x in enumerate(d)]
            if sum(x * x for x in d) < (0.5 * (atoms[a][0] + atoms[b][0])) ** 2:
                n += 1
    return n


def run(deck, nprocs=1, workdir=None):
    return ct.run(deck, nprocs=nprocs, workdir=workdir,
                  extra_files={"cloud.data": tc.cloud_data()})


class Formation(ct.DeckTest):

    def test_none_never_forms(self):
        body = SERIES + "run 1500\n"
        on, _ = run(tc.cloud(body=body))
        off, _ = run(with_keywords(tc.cloud(body=body), "formation none"))
        rows_on, rows_off = ct.values(on, "t"), ct.values(off, "t")
        # the same initial distribution either way
        self.assertEqual(rows_on[0][1:3], rows_off[0][1:3])
        self.assertGreater(rows_off[0][1], 50)
        # with contact the colliding cloud forms bridges later (the contrast that makes
        # the test able to fail) ...
        self.assertGreater(rows_on[-1][2], rows_on[0][2], "no later formation: test vacuous")
        # ... with none, never: the count only falls, the formed counter is the initial one
        self.assertGreater(rows_off[-1][3], 0, "no rupture: the count could not fall")
        for a, b in zip(rows_off, rows_off[1:]):
            self.assertLessEqual(b[1], a[1], f"bridge count rose at step {b[0]}")
            self.assertEqual(b[2], rows_off[0][2], f"a bridge formed at step {b[0]}")
        for r in rows_off:
            self.assertRel(r[4], 100 * 4 * V, 1e-13, "liquid balance")

    def test_none_serial_equals_mpi(self):
        deck = with_keywords(tc.cloud(body=tc.MPI_BODY), "formation none")
        ref, w1 = run(deck)
        s1 = ct.values(ref, "s")[0]
        self.assertGreater(s1[4], 0, "no rupture: test vacuous")
        for npr in (2, 4):
            with self.subTest(nprocs=npr):
                out, wn = run(deck, nprocs=npr)
                tc.assert_same_as_serial(self, s1, w1, out, wn, f"{npr} ranks, formation none")

    def test_none_kept_by_restart(self):
        # N steps, restart (pair_style not given again), N steps: the restarted run forms
        # nothing and continues exactly like the run in one go
        n = 400
        pr = 'print "CAP s ${nb} ${nf} ${nr} $(v_tot:%.17g)"\n'
        one, _ = run(with_keywords(tc.cloud(body=tc.STATS + f"run {n}\nrun 0\nrun {n}\n" + pr),
                                   "formation none"))
        first, wd = run(with_keywords(tc.cloud(body=tc.STATS + f"run {n}\nwrite_restart h.restart\n"
                                               + pr), "formation none"))
        deck2 = tc.restart_deck("h.restart") + tc.STATS + f"run 0\nrun {n}\n" + pr
        second, _ = ct.run(deck2, workdir=wd)
        a, h, b = ct.values(one, "s")[0], ct.values(first, "s")[0], ct.values(second, "s")[0]
        self.assertEqual(b[1], h[1], "a bridge formed after the restart")
        self.assertEqual(a[:3], b[:3])
        self.assertRel(a[3], b[3], 1e-13)
        # and the default, contact, is what a restart without the keyword keeps
        first_c, wdc = run(tc.cloud(body=tc.STATS + f"run {n}\nwrite_restart h.restart\n" + pr))
        second_c, _ = ct.run(deck2, workdir=wdc)
        self.assertGreater(ct.values(second_c, "s")[0][1], ct.values(first_c, "s")[0][1])

    def test_bad_values(self):
        for kw, msg in (("formation sometimes", "formation sometimes is not 'contact' or 'none'"),
                        ("initial maybe", "initial maybe is not 'yes' or 'no'"),
                        ("formation", "formation needs a value")):
            with self.subTest(kw=kw):
                out, _ = ct.run(with_keywords(tc.cloud(body="run 0\n"), kw), expect_error=True,
                                extra_files={"cloud.data": tc.cloud_data()})
                self.assertIn("ERROR", out)
                self.assertIn(msg, out)


class Initial(ct.DeckTest):

    def test_no_initial(self):
        # no initial distribution: the first step forms only the bridges of the pairs
        # that touch (on contact), all of them, since every atom can pay
        ntouch = touching_pairs(tc.cloud_data())
        self.assertGreater(ntouch, 0, "no touching pair: the test says little")
        body = tc.STATS + 'run 0\nprint "CAP n ${nb} ${nf}"\n'
        out, _ = run(with_keywords(tc.cloud(body=body), "initial no"))
        self.assertEqual(ct.values(out, "n")[0], [ntouch, ntouch])
        out, _ = run(with_keywords(tc.cloud(body=body), "initial no formation none"))
        self.assertEqual(ct.values(out, "n")[0], [0.0, 0.0])
        ref, _ = run(tc.cloud(body=body))
        self.assertGreater(ct.values(ref, "n")[0][0], 5 * ntouch)

    def test_first_run_dry_then_asked_for(self):
        # the first run has no wet atom: it makes no initial distribution, and wetting the
        # atoms afterwards does not make one either; 'initial yes' given again does, the
        # same as a deck whose first run is wet
        ref, _ = run(tc.cloud(body=tc.STATS + 'run 0\nprint "CAP n ${nb} ${nf}"\n'))
        n_ref = ct.values(ref, "n")[0]
        deck = tc.cloud(liquid=0.0, body=tc.STATS + f"""
run 0
print "CAP a ${{nb}} ${{nf}}"
set type 1 d_liquid {4 * V}
run 0
print "CAP b ${{nb}} ${{nf}}"
pair_style granular/capillary initial yes
run 0
print "CAP c ${{nb}} ${{nf}} $(v_tot:%.17g)"
run 0
print "CAP d ${{nb}} ${{nf}}"
""")
        out, _ = run(deck)
        self.assertIn("no wet atom at the set-up of this run", out)
        self.assertEqual(ct.values(out, "a")[0], [0.0, 0.0])
        # wetted afterwards: only the touching pairs bridge, on contact
        ntouch = touching_pairs(tc.cloud_data())
        self.assertEqual(ct.values(out, "b")[0], [ntouch, ntouch])
        c = ct.values(out, "c")[0]
        # the touching pairs are bridged already; the distribution adds the rest
        self.assertEqual(c[:2], n_ref)
        self.assertRel(c[2], 100 * 4 * V, 1e-13)
        # asked for once: the run after it makes none again
        self.assertEqual(ct.values(out, "d")[0], n_ref)



def regained_deck(neigh):
    """Three spheres on a line: A bridged to B, B spent by that bridge (its liquid is its
    share of it), C wet and coming towards B, which is held in place.  A leaves, the
    bridge A-B ruptures and gives B its share back, then C touches B: with formation
    contact a bridge B-C forms on that contact.  'neigh' is the neigh_modify line."""
    R, rho = 4e-4, 2500.0
    return ct.sphere_box("-5e-3 5e-3 -2e-3 2e-3 -2e-3 2e-3") + f"""
fix liq all property/atom d_liquid ghost yes
create_atoms 1 single 0 0 0
create_atoms 1 single {2 * R} 0 0
create_atoms 1 single {4 * R + 9e-4} 0 0
set group all diameter {2 * R} density {rho}
set atom 1 d_liquid {4 * V}
set atom 2 d_liquid {V / 2}
set atom 3 d_liquid {4 * V}
velocity all set 0 0 0
set atom 1 vx -1.0
set atom 3 vx -1.0
group b id 2
neighbor 1.5e-3 bin
{neigh}
pair_style granular/capillary
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity capillary 0.073 0 volume {V}
timestep 5e-7
fix nve all nve/sphere
fix hold b setforce 0 0 0
""" + tc.STATS + """
thermo_style custom step atoms
thermo_modify lost ignore
fix pr all print 20 "CAP t $(step) ${nb} ${nf} ${nr} $(v_tot:%.17g)" screen yes
run 3000
"""


class Regained(ct.DeckTest):

    def test_payer_again_between_reneighbourings(self):
        """an atom that could not pay and gets liquid back from a rupture forms a bridge at
        its next contact whether or not the neighbour list was built in between: the same
        bridge counts, step by step, with the list built every step and built once"""
        every, _ = run(regained_deck("neigh_modify every 1 delay 0 check no"))
        once, _ = run(regained_deck("neigh_modify every 100000 delay 0 check no"))
        a, b = ct.values(every, "t"), ct.values(once, "t")
        # the case the test is for: one initial bridge, its rupture, then one new bridge
        self.assertEqual(a[0][1:3], [1.0, 1.0], "not one initial bridge A-B: test vacuous")
        self.assertEqual(a[-1][2:4], [2.0, 1.0], "no rupture then formation: test vacuous")
        formed = next(r[0] for r in a if r[2] == 2.0)
        ruptured = next(r[0] for r in a if r[3] == 1.0)
        self.assertLess(ruptured, formed, "B-C formed before A-B ruptured: test vacuous")
        self.assertEqual([r[:4] for r in a], [r[:4] for r in b])
        for r in a + b:
            self.assertRel(r[4], 8.5 * V, 1e-13, "liquid balance")

class RoundOff(ct.DeckTest):
    """An atom whose free liquid is exactly the sum of the four shares it pays (volume
    4e-11, equal spheres: shares of 2e-11, summed to 8.000000000000001e-11) is left at
    -6.5e-27 when they are subtracted one by one, which the next run's set-up refused as a
    negative d_liquid.  It must end at 0, and the balance hold."""

    def test_paying_everything_leaves_zero(self):
        r = 4e-4
        share = 4e-11 * r / (r + r)     # as capillary_law.h liquid_share computes it
        liquid = share + share + share + share
        self.assertLess(liquid - share - share - share - share, 0.0, "no round-off: vacuous")
        pos = [(0, 0), (2 * r, 0), (-2 * r, 0), (0, 2 * r), (0, -2 * r)]
        atoms = "".join(f"create_atoms 1 single {2e-3 + x!r} {2e-3 + y!r} 2e-3 units box\n"
                        for x, y in pos)
        deck = ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region b block 0 4e-3 0 4e-3 0 4e-3 units box
create_box 1 b
{atoms}set type 1 diameter {2 * r!r} density 2600
fix liq all property/atom d_liquid ghost yes
set group all d_liquid 1e-9
set atom 1 d_liquid {liquid!r}
pair_style granular/capillary
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary 0.073 0 volume 4e-11
variable nb equal f_CAPILLARY_BRIDGES[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
run 0
print "CAP a ${{nb}} $(v_tot:%.17g)"
run 0
print "CAP b ${{nb}} $(v_tot:%.17g)"
write_dump all custom final.dump id d_liquid f_CAPILLARY_BRIDGES modify sort id format float %.17g
"""
        out, wd = ct.run(deck)
        (nb_a, tot_a), (nb_b, tot_b) = ct.values(out, "a")[0], ct.values(out, "b")[0]
        _, d = ct.read_dump(os.path.join(wd, "final.dump"))
        self.assertEqual(d[1][1], 4.0, "the centre has its four bridges")
        self.assertEqual(d[1][0], 0.0, "the centre paid all it had")
        self.assertGreaterEqual(min(row[0] for row in d.values()), 0.0)
        self.assertRel(tot_a, 4e-9 + liquid, 1e-15)
        self.assertRel(tot_b, tot_a, 1e-15)


if __name__ == "__main__":
    unittest.main()
