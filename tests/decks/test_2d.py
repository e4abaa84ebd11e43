"""2D decks (dimension 2, spheres in the x-y plane, z periodic of unit length as LAMMPS
requires): the bridge reach is checked in x and y only, bridges form and break in the
plane, the liquid balance holds, and serial and MPI runs agree (issue 23, defect 8)."""
import os
import random
import unittest

import captest as ct

# a wet 2D chute: a glued rough floor (type 2), a layer of wet spheres (type 1) on it,
# gravity tilted down the slope, x periodic.  Our own deck, in the manner of LAMMPS's 2D
# granular chute examples.  The atoms come from a data file, so that their IDs do not
# depend on the number of ranks.
def chute_data(seed=7):
    rng = random.Random(seed)
    atoms, vel = [], []
    k = 0
    for iy in range(10):
        for ix in range(24):
            k += 1
            floor = iy == 0
            d = 1.0 if floor else 0.95
            x = ix + 0.5 + (0.0 if floor else 0.04 * (2 * rng.random() - 1))
            y = 0.5 + iy * 1.0 if floor else 1.0 + iy * 0.97
            atoms.append(f"{k} {2 if floor else 1} {d!r} 1.0 {x!r} {y!r} 0.0")
            v = (0.0, 0.0) if floor else (0.2 * (2 * rng.random() - 1), 0.2 * (2 * rng.random() - 1))
            vel.append(f"{k} {v[0]!r} {v[1]!r} 0 0 0 0")
    return "\n".join(["2D wet chute", "", f"{k} atoms", "2 atom types", "0 24 xlo xhi",
                      "0 20 ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # sphere", ""] + atoms +
                     ["", "Velocities", ""] + vel) + "\n"


CHUTE = """
dimension 2
units lj
atom_style sphere
atom_modify map array
boundary p fm p
comm_modify vel yes
{processors}
fix liq all property/atom d_liquid ghost yes
read_data chute.data
set type 1 d_liquid 0.04
neighbor 0.3 bin
neigh_modify delay 0
pair_style granular/capillary
pair_coeff * * hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity &
   capillary 0.5 0 volume {volume}
pair_coeff 1 2 hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity
pair_coeff 2 2 hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity
group flow type 1
group floor type 2
velocity floor set 0 0 0
fix frozen floor setforce 0 0 0
timestep 0.001
fix grav flow gravity 1.0 chute 26.0
fix nve flow nve/sphere
fix twod all enforce2d
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nf equal f_CAPILLARY_BRIDGES[4]
variable nr equal f_CAPILLARY_BRIDGES[5]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable zmax equal bound(flow,zmax)
variable zmin equal bound(flow,zmin)
thermo 500
run 0
print "CAP s0 ${{nb}} $(v_tot:%.17g)"
run {steps}
print "CAP s1 ${{nb}} ${{nf}} ${{nr}} $(v_tot:%.17g) $(v_zmin:%.17g) $(v_zmax:%.17g)"
write_dump all custom final.dump id fx fy fz x y z d_liquid f_CAPILLARY_BRIDGES modify sort id format float %.17g
"""


class WetChute2D(ct.DeckTest):

    def run_chute(self, nprocs=1, processors="", steps=3000, volume=0.01):
        return ct.run(ct.header() + CHUTE.format(processors=processors, steps=steps,
                                                 volume=volume), nprocs=nprocs,
                      extra_files={"chute.data": chute_data()})

    def test_runs_and_conserves(self):
        out, wd = self.run_chute()
        nb0, tot0 = ct.values(out, "s0")[0]
        nb, nf, nr, tot, zmin, zmax = ct.values(out, "s1")[0]
        self.assertGreater(nb0, 50, "no initial bridges in the plane")
        self.assertGreater(nr, 0, "the chute flow broke no bridge: the test says little")
        self.assertRel(tot, tot0, 1e-12, "liquid balance")
        self.assertEqual((zmin, zmax), (0.0, 0.0), "atoms left the plane")
        cols, d = ct.read_dump(os.path.join(wd, "final.dump"))
        self.assertTrue(all(row[2] == 0.0 for row in d.values()), "a force out of the plane")

    def test_serial_equals_mpi(self):
        s, w1 = self.run_chute(steps=600)
        for np_, proc in ((2, "processors 2 1 1"), (4, "processors 2 2 1")):
            with self.subTest(ranks=np_):
                m, wn = self.run_chute(nprocs=np_, processors=proc, steps=600)
                self.assertEqual(ct.values(m, "s1")[0][:3], ct.values(s, "s1")[0][:3])
                self.assertRel(ct.values(m, "s1")[0][3], ct.values(s, "s1")[0][3], 1e-12)
                _, da = ct.read_dump(os.path.join(w1, "final.dump"))
                _, db = ct.read_dump(os.path.join(wn, "final.dump"))
                fmax = max(abs(v) for row in da.values() for v in row[0:2])
                worst = max(abs(da[i][k] - db[i][k]) for i in da for k in range(2)) / fmax
                self.assertLess(worst, 1e-9)

    def test_reach_checked_in_the_plane(self):
        # z is 1 long (LAMMPS's 2D rule) and takes no part; x and y still do: a bridge
        # volume whose reach exceeds half the periodic x length is refused, naming x
        out, _ = ct.run(ct.header() + CHUTE.format(processors="", steps=10, volume=2000.0),
                        expect_error=True, extra_files={"chute.data": chute_data()})
        self.assertRegex(out, r"ERROR.*half the periodic box length 24 in x")


class Agglomerate2D(ct.DeckTest):
    """fix agglomerate in 2D: the agglomerate is an ellipse in the plane, whose long axis
    and mean diameter come from the in-plane gyration tensor (a uniform ellipse of
    semi-axes a, b has diag(a^2, b^2)/4): checked against numpy on a patch of 3 x 7
    touching wet spheres."""

    def test_ellipse_of_a_patch(self):
        import numpy as np
        atoms = []
        for row in range(3):
            for k in range(7):
                atoms.append((5.0 + k + 0.5 * (row % 2), 8.0 + row * 0.8660254037844386))
        lines = ["", "Atoms # sphere", ""] + [f"{n} 1 1.0 1.0 {x!r} {y!r} 0.0"
                                             for n, (x, y) in enumerate(atoms, 1)]
        data = "\n".join(["2D patch", "", f"{len(atoms)} atoms", "1 atom types",
                           "0 20 xlo xhi", "0 20 ylo yhi", "-0.5 0.5 zlo zhi"] + lines) + "\n"
        deck = ct.header() + """
dimension 2
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
read_data patch.data
set type 1 d_liquid 0.1
pair_style granular/capillary
pair_coeff * * hooke 2000 50 tangential linear_history 1500 1.0 0.5 damping velocity &
   capillary 0.5 0 volume 0.01
fix agg all agglomerate 1
timestep 0.001
run 0
print "CAP g $(f_agg[1]) $(f_agg[11]:%.17g) $(f_agg[12]:%.17g) $(f_agg[10]:%.17g)"
write_dump all custom patch.dump id x y mass radius modify sort id format float %.17g
"""
        out, wd = ct.run(deck, extra_files={"patch.data": data})
        n, l, D, mg = ct.values(out, "g")[0]
        self.assertEqual(n, len(atoms))
        _, d = ct.read_dump(os.path.join(wd, "patch.dump"))
        pos = np.array([[v[0], v[1]] for v in d.values()])
        m = np.array([v[2] for v in d.values()])
        r = np.array([v[3] for v in d.values()])
        c = (m[:, None] * pos).sum(0) / m.sum()
        dr = pos - c
        g = (m[:, None, None] * np.einsum("ni,nj->nij", dr, dr)).sum(0) / m.sum()
        g += np.eye(2) * (m * r * r / 5).sum() / m.sum()
        semi = np.sqrt(4 * np.linalg.eigvalsh(g))
        self.assertRel(l, 2 * semi.max(), 1e-9)
        self.assertRel(D, semi.sum(), 1e-9)
        self.assertRel(mg, np.log(2 * semi.max() / semi.sum()), 1e-9)
        self.assertGreater(mg, 0.3, "the patch is elongated")


if __name__ == "__main__":
    unittest.main()
