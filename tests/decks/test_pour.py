"""Wet spheres poured, deposited or tumbled into a container that is empty when the first
run starts (issue 23, defect 0): the liquid model is on from the first step, the wet
spheres that arrive form bridges on contact during that run, and the next run's set-up
makes no initial distribution of its own (the bridge count carries over unchanged).  The
liquid balance is what fix capillary/wet added.  On 1 and 2 ranks."""
import unittest

import captest as ct

# A pour into an empty box, in LJ units, with gran/hooke/history/capillary: the set-up of
# LAMMPS's examples/pour (box, contact law, gravity, floor wall), written here for a few
# hundred spheres, made wet by the liquid words and fix capillary/wet.
POUR_LJ = """
units lj
atom_style sphere
boundary p p fm
comm_modify vel yes
region reg block -4 4 -4 4 -0.5 14 units box
create_box 1 reg
neighbor 0.2 bin
neigh_modify delay 0
fix liq all property/atom d_liquid ghost yes
pair_style gran/hooke/history/capillary 2000.0 NULL 50.0 NULL 0.5 0 {pairkw}
pair_coeff * * capillary 0.5 0 volume 0.01
timestep 0.001
fix 1 all nve/sphere
fix 2 all gravity 1.0 spherical 0.0 -180.0
fix zlower all wall/gran hooke/history 2000.0 NULL 50.0 NULL 0.5 0 zplane 0.0 2000.0
region slab block -3.5 3.5 -3.5 3.5 9 13 units box
fix ins all pour {npour} 1 300719 vol 0.13 50 region slab
fix wet all capillary/wet 0.05
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nf equal f_CAPILLARY_BRIDGES[4]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable added equal f_CAPILLARY_BRIDGES[11]
thermo_style custom step atoms v_nb v_nf
thermo 1000
fix pr all print 1000 "CAP p $(step) $(atoms) ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g)"
run {steps}
unfix pr
print "CAP end1 ${{nb}} ${{nf}}"
run 0
print "CAP start2 ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g) $(atoms)"
run 500
print "CAP end2 ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g) $(atoms)"
"""

# fix deposit, SI units, pair granular/capillary: wet spheres dropped one at a time onto
# the floor of an empty box
DEPOSIT_SI = """
units si
atom_style sphere
boundary p p fm
comm_modify vel yes
region box block 0 2.4e-3 0 2.4e-3 0 8e-3 units box
create_box 1 box
fix liq all property/atom d_liquid ghost yes
neighbor 1e-4 bin
neigh_modify delay 0
pair_style granular/capillary
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary 0.073 0 volume 2e-11
timestep 2e-7
fix grav all gravity 9.81 vector 0 0 -1
fix floor all wall/gran granular hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 &
   damping velocity zplane 0.0 NULL
molecule sph sphere.mol
region slab block 0 2.4e-3 0 2.4e-3 1e-3 2.4e-3 units box
fix dep all deposit 12 0 1500 5527 region slab near 8.5e-4 vz -0.3 -0.3 mol sph units box
fix wet all capillary/wet 3e-11
fix nve all nve/sphere
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nf equal f_CAPILLARY_BRIDGES[4]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable added equal f_CAPILLARY_BRIDGES[11]
thermo 2000
fix pr all print 2000 "CAP p $(step) $(atoms) ${nb} ${nf} $(v_tot:%.17g) $(v_added:%.17g)"
run 24000
unfix pr
print "CAP end1 ${nb} ${nf}"
run 0
print "CAP start2 ${nb} ${nf} $(v_tot:%.17g) $(v_added:%.17g) $(atoms)"
run 500
print "CAP end2 ${nb} ${nf} $(v_tot:%.17g) $(v_added:%.17g) $(atoms)"
"""
SPHERE_MOL = ("one sphere\n\n1 atoms\n\nCoords\n\n1 0 0 0\n\nTypes\n\n1 1\n\n"
              "Diameters\n\n1 8e-4\n\nMasses\n\n1 6.97e-7\n")

# A rotating drum: two pours (dry type 1, wet type 2) into an empty cylinder with a
# granular region wall, fix balance shift while it tumbles, then the spheres of one end
# deleted.  The shape of LAMMPS's examples/granular/in.pour.drum, written here small.
DRUM = """
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
region box block -6 6 -2 2 -6 6 units box
create_box 2 box
fix liq all property/atom d_liquid ghost yes
neighbor 0.2 bin
neigh_modify delay 0
pair_style granular/capillary
pair_coeff * * hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity
pair_coeff 2 2 hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity &
   capillary 0.5 0 volume 0.01
timestep 0.001
variable theta equal 0.0
region drum cylinder y 0 0 5.5 -2 2 side in units box
fix wall all wall/gran/region granular hooke 2000 50 tangential linear_history 1500 1.0 0.5 &
   damping velocity region drum
fix grav all gravity 1.0 vector 0 0 -1
fix nve all nve/sphere
region slab1 block -3 0 -1.8 1.8 1 4 units box
region slab2 block 0 3 -1.8 1.8 1 4 units box
group dry type 1
group wetg type 2
fix ins1 dry pour 120 1 42424 region slab1 diam one 1.0 vol 0.2 50
fix ins2 wetg pour 120 2 17171 region slab2 diam one 1.0 vol 0.2 50
fix wet wetg capillary/wet 0.05
{balance}
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nf equal f_CAPILLARY_BRIDGES[4]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable added equal f_CAPILLARY_BRIDGES[11]
variable removed equal f_CAPILLARY_BRIDGES[9]
thermo 1000
fix pr all print 1000 "CAP p $(step) $(atoms) ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g)"
run 8000
unfix pr
unfix ins1
unfix ins2
print "CAP end1 ${{nb}} ${{nf}}"
run 0
print "CAP start2 ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g) $(atoms)"
# tumble: the drum turns about y
region drum delete
unfix wall
region drum cylinder y 0 0 5.5 -2 2 side in units box rotate v_theta 0 0 0 0 1 0
variable theta equal 0.5*elapsed*dt
fix wall all wall/gran/region granular hooke 2000 50 tangential linear_history 1500 1.0 0.5 &
   damping velocity region drum
run 3000
region cut block INF INF INF INF INF -4.0 units box
delete_atoms region cut
run 1000
print "CAP end2 ${{nb}} ${{nf}} $(v_tot:%.17g) $(v_added:%.17g) $(atoms) $(v_removed:%.17g)"
"""


class PourIntoEmptyBox(ct.DeckTest):

    def check(self, out, per_atom):
        rows = ct.values(out, "p")
        self.assertTrue(rows, out[-2000:])
        # the liquid model is on from the first step: bridges form during the pour itself
        self.assertGreater(max(r[3] for r in rows), 0, "no bridge formed during the pour")
        self.assertGreaterEqual(rows[-1][1], 12, "the spheres did not come in")
        for step, natoms, nb, nf, tot, added in rows:
            self.assertRel(added, natoms * per_atom, 1e-12, f"liquid added at step {step}")
            self.assertRel(tot, added, 1e-12, f"total liquid = added at step {step}")
        nb1, nf1 = ct.values(out, "end1")[0]
        nb2, nf2, tot2, added2, n2 = ct.values(out, "start2")[0]
        # the next run's set-up makes no initial distribution: every bridge carries over,
        # none is made between spheres that do not touch
        self.assertGreater(nb1, 0)
        self.assertEqual((nb2, nf2), (nb1, nf1), "bridges appeared at the next set-up")
        self.assertRel(tot2, added2, 1e-12)
        return rows

    def test_pour_lj(self):
        for np_ in (1, 2):
            with self.subTest(ranks=np_):
                out, _ = ct.run(ct.header() + POUR_LJ.format(pairkw="", npour=300, steps=9000),
                                nprocs=np_)
                self.assertIn("no wet atom at the set-up of this run", out)
                self.check(out, 0.05)
                nb, nf, tot, added, n = ct.values(out, "end2")[0]
                self.assertRel(tot, added, 1e-12)
                self.assertRel(added, n * 0.05, 1e-12)

    def test_pour_formation_none(self):
        # with no formation after the start, a pour into an empty box stays unbridged:
        # the contrast that shows the bridges above formed on contact
        out, _ = ct.run(ct.header() + POUR_LJ.format(pairkw="formation none", npour=300,
                                                      steps=9000))
        rows = ct.values(out, "p")
        self.assertGreater(rows[-1][1], 20)
        self.assertEqual(max(r[2] for r in rows), 0.0)
        self.assertEqual(max(r[3] for r in rows), 0.0)

    def test_renumbered_right_after_the_pour(self):
        # delete_atoms compress yes straight after the run that poured the spheres (as
        # LAMMPS's in.pour.drum does) renumbers atoms made during that run: the bridge
        # records name them by the IDs they had.  The bridges must follow them exactly as
        # with compress no.  Before the fix the new atoms took their new IDs as their old
        # ones, records went to wrong atoms: liquid was made from nothing (in.pour.drum
        # made wet: 200.0065 for 200 given, 2 ranks) and the count became 3611.5 (1 rank)
        tail = ("unfix pr\nunfix ins\n"
                "variable removed equal f_CAPILLARY_BRIDGES[9]\n"
                "variable nend equal f_CAPILLARY_BRIDGES[10]\n"
                "group gone id 1:12\n"
                "delete_atoms group gone compress {c}\n"
                "run 0\n"
                'print "CAP del ${{nb}} $(v_nend) $(v_tot:%.17g) $(v_added:%.17g) $(v_removed:%.17g) $(atoms)"\n'
                "run 500\n"
                'print "CAP after ${{nb}} $(v_tot:%.17g) $(v_added:%.17g)"\n')
        head = POUR_LJ[:POUR_LJ.index("unfix pr")]
        got = {}
        for np_ in (1, 2):
            for c in ("no", "yes"):
                with self.subTest(ranks=np_, compress=c):
                    deck = head.format(pairkw="", npour=300, steps=9000) + tail.format(c=c)
                    out, _ = ct.run(ct.header() + deck, nprocs=np_)
                    if c == "yes":
                        self.assertIn("atom IDs were renumbered", out)
                    nb, nend, tot, added, removed, n = ct.values(out, "del")[0]
                    self.assertGreater(nb, 0)
                    self.assertGreater(nend, 0, "the deleted spheres had no bridge: vacuous")
                    self.assertEqual(n, ct.values(out, "p")[-1][1] - 12)
                    # free + bridges + removed = added, before and after more steps
                    self.assertRel(tot, added, 1e-12)
                    nb2, tot2, added2 = ct.values(out, "after")[0]
                    self.assertRel(tot2, added2, 1e-12)
                    got[np_, c] = (nb, nend, tot, removed)
            # the same bridges end and the same survive, whatever the IDs
            self.assertEqual(got[np_, "yes"], got[np_, "no"])

    def test_deposit_si(self):
        for np_ in (1, 2):
            with self.subTest(ranks=np_):
                out, _ = ct.run(ct.header() + DEPOSIT_SI, nprocs=np_,
                                extra_files={"sphere.mol": SPHERE_MOL})
                rows = self.check(out, 3e-11)
                self.assertEqual(rows[-1][1], 12.0, "twelve deposited")

    def test_drum(self):
        for np_ in (1, 2):
            with self.subTest(ranks=np_):
                bal = "fix bal all balance 1000 1.05 shift x 10 1.05" if np_ > 1 else ""
                out, _ = ct.run(ct.header() + DRUM.format(balance=bal), nprocs=np_)
                rows = ct.values(out, "p")
                self.assertGreater(max(r[3] for r in rows), 0, "no bridge formed in the drum")
                for step, natoms, nb, nf, tot, added in rows:
                    self.assertRel(tot, added, 1e-12)
                nb1, nf1 = ct.values(out, "end1")[0]
                nb2, nf2, tot2, added2, n2 = ct.values(out, "start2")[0]
                self.assertEqual((nb2, nf2), (nb1, nf1), "bridges appeared at the next set-up")
                nb, nf, tot, added, n, removed = ct.values(out, "end2")[0]
                self.assertLess(n, n2, "delete_atoms removed nothing: the test says little")
                # what was added is in the bed or left with the deleted spheres
                self.assertRel(tot, added, 1e-12)


if __name__ == "__main__":
    unittest.main()
