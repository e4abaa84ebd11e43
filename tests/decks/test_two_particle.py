"""Two-particle deck tests: capillary force at prescribed gaps, rupture and
liquid return, lubrication on approach and under overlap."""
import math
import unittest

import captest as ct

KN, GN = 1e6, 0.8


def two_atoms(r1, r2, gap, gamma=0.073, theta=0.0, V=2e-11, liq=(1e-10, 1e-10), lub="",
              extra=""):
    x1 = -r1 - gap / 2
    x2 = r2 + gap / 2
    return ct.sphere_box("-0.01 0.01 -0.005 0.005 -0.005 0.005") + f"""\
create_atoms 1 single {x1:.17g} 0 0
create_atoms 1 single {x2:.17g} 0 0
set atom 1 diameter {2*r1:.17g} density 2600
set atom 2 diameter {2*r2:.17g} density 2600
fix liq all property/atom d_liquid ghost yes
set atom 1 d_liquid {liq[0]:.17g}
set atom 2 d_liquid {liq[1]:.17g}
neighbor 1e-3 bin
pair_style granular/capillary
pair_coeff * * hooke {KN} {GN} tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary {gamma} {theta} volume {V} {lub}
compute pl all property/atom d_liquid
variable l1 equal C_pl[1]
variable l2 equal C_pl[2]
variable nb equal f_CAPILLARY_BRIDGES[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable gap equal x[2]-x[1]-{r1+r2:.17g}
timestep 1e-7
{extra}
"""


class PrescribedGaps(ct.DeckTest):
    def check(self, r1, r2, theta):
        V = 2e-11
        dr = ct.d_rupt(V, theta)
        gaps = [0.9 * dr, 0.5 * dr, 0.2 * dr, 0.05 * dr, 0.0 + 1e-12, -1e-7]
        cmds = ""
        for g in gaps:
            x2 = r2 + g / 2
            x1 = -r1 - g / 2
            cmds += (f"set atom 1 x {x1:.17g}\nset atom 2 x {x2:.17g}\nrun 0 post no\n"
                     f'print "CAP f {g:.17g} $(fx[1]:%.17g) $(fx[2]:%.17g) $(v_nb)"\n')
        # beyond rupture the bridge breaks and the force vanishes
        g = 1.02 * dr
        cmds += (f"set atom 1 x {-r1 - g/2:.17g}\nset atom 2 x {r2 + g/2:.17g}\nrun 0 post no\n"
                 f'print "CAP f {g:.17g} $(fx[1]:%.17g) $(fx[2]:%.17g) $(v_nb)"\n')
        out, _ = ct.run(two_atoms(r1, r2, gaps[0], theta=theta, V=V, extra=cmds))
        rows = ct.values(out, "f")
        self.assertEqual(len(rows), len(gaps) + 1)
        for g, f1, f2, nb in rows[:-1]:
            expect = ct.cap_force(g, 0.073, theta, V, r1, r2)
            if g < 0:
                expect -= KN * (-g)    # the hooke spring pushes atom 1 to -x
            self.assertEqual(nb, 1.0)
            self.assertRel(f1, expect, 1e-10, f"gap {g}")
            self.assertRel(-f2, f1, 1e-14, "Newton's third law")
        g, f1, f2, nb = rows[-1]
        self.assertEqual(nb, 0.0)
        self.assertEqual(f1, 0.0)
        self.assertEqual(f2, 0.0)

    def test_equal_radii(self):
        self.check(4e-4, 4e-4, 0.0)

    def test_unequal_radii(self):
        self.check(4e-4, 7e-4, 0.0)

    def test_contact_angle(self):
        self.check(4e-4, 6e-4, 40.0)


class PullApart(ct.DeckTest):
    def test_rupture_and_liquid_return(self):
        r1, r2, V, u = 4e-4, 6e-4, 2e-11, 0.5
        L1, L2 = 3e-11, 5e-11
        dr = ct.d_rupt(V, 0.0)
        extra = f"""
group a1 id 1
group a2 id 2
fix h1 a1 setforce 0 0 0
fix h2 a2 setforce 0 0 0
velocity a2 set {u} 0 0
fix nve all nve/sphere
fix pr all print 1 "CAP s $(step) ${{gap}} ${{nb}} ${{l1}} ${{l2}} ${{tot}}" screen yes
run {int(1.2 * dr / (u * 1e-7))}
"""
        out, _ = ct.run(two_atoms(r1, r2, 0.0, liq=(L1, L2), extra=extra))
        rows = ct.values(out, "s")
        self.assertGreater(len(rows), 100)
        broken = [k for k, r in enumerate(rows) if r[2] == 0.0]
        self.assertTrue(broken, "the bridge never ruptured")
        k = broken[0]
        # rupture exactly at the first step whose gap exceeds d_rupt
        self.assertGreater(rows[k][1], dr)
        self.assertLessEqual(rows[k - 1][1], dr)
        # while bridged, each atom has paid its radius-proportional share
        s1, s2 = V * r1 / (r1 + r2), V * r2 / (r1 + r2)
        self.assertRel(rows[k - 1][3], L1 - s1, 1e-14)
        self.assertRel(rows[k - 1][4], L2 - s2, 1e-14)
        # after rupture the liquid is back, in the same proportion
        self.assertRel(rows[k][3], L1, 1e-14)
        self.assertRel(rows[k][4], L2, 1e-14)
        for r in rows:
            self.assertRel(r[5], L1 + L2, 1e-14, "total liquid")


class Lubrication(ct.DeckTest):
    def test_approach(self):
        r1, r2, V, u = 4e-4, 5e-4, 2e-11, 0.05
        eta, d0 = 1e-3, 4e-7
        dr = ct.d_rupt(V, 0.0)
        g0 = 0.5 * dr
        dt = 1e-7
        nsteps = int((g0 + 3e-6) / (2 * u * dt))
        extra = f"""
group a1 id 1
group a2 id 2
fix h1 a1 setforce 0 0 0
fix h2 a2 setforce 0 0 0
velocity a1 set {u} 0 0
velocity a2 set {-u} 0 0
fix nve all nve/sphere
variable F2 equal f_h2[1]
compute pw all pair/local p13 p14
compute pws all reduce sum c_pw[1] c_pw[2]{ct.REDUCE_LOCAL}
variable fl equal c_pws[2]
fix pr all print 50 "CAP s ${{gap}} ${{F2}} ${{fl}} ${{nb}}" screen yes
run {nsteps}
"""
        out, _ = ct.run(two_atoms(r1, r2, g0, lub=f"lubrication {eta} {d0}", extra=extra))
        rows = ct.values(out, "s")
        self.assertGreater(len(rows), 10)
        vn = 2 * u
        R = math.sqrt(r1 * r2)
        kap = ct.kappa(0.073, 0.0)
        # SPEC 1 under overlap (gap <= 0): f_vis = 3/2 pi R^2 eta v_n / delta_0, whatever
        # the overlap (the gap is not clipped into the denominator)
        lub_overlap = 1.5 * math.pi * R * R * eta * vn / d0
        n_over = n_single = 0
        for gap, F2, fl_single, nb in rows:
            self.assertEqual(nb, 1.0)
            lub = ct.lub_force(gap, vn, eta, r1, r2, d0)
            if gap > 0:
                expect = -ct.cap_force(gap, 0.073, 0.0, V, r1, r2) + lub
            else:
                n_over += 1
                # LAMMPS's lubrication under overlap: the force on atom 2 less the contact
                # (k_n overlap + gamma_n v_n) and the capillary force kappa R, and single()'s
                # lubrication output, against the overlap branch of SPEC 1.  The force is
                # held to 1e-9 of itself, and the contact is most of it: the lubrication
                # left by the difference is known to 1e-9 |F2|
                contact = KN * (-gap) + GN * vn
                self.assertRel(F2 - contact + kap * R, lub_overlap, 1e-9 * abs(F2) / lub_overlap,
                               f"lubrication in the force at overlap {gap}")
                self.assertRel(fl_single, lub_overlap, 1e-9, f"single() lubrication at overlap {gap}")
                expect = -kap * R + lub + contact
            self.assertRel(F2, expect, 1e-9, f"gap {gap}")
            # compute pair/local lists the pair while r is below pair granular's cut-off,
            # 2 max(R) without a cutoff argument; beyond it the pair is not listed
            if gap < 2 * max(r1, r2) - (r1 + r2):
                self.assertRel(fl_single, lub, 1e-9, f"single() lubrication at gap {gap}")
                n_single += 1
            else:
                self.assertEqual(fl_single, 0.0)
        self.assertGreater(n_over, 1, "no step under overlap")
        self.assertGreater(n_single, n_over, "single() checked on no bridged gap > 0")


class TimestepWarning(unittest.TestCase):
    def test_warning(self):
        extra = "timestep 5e-6\nrun 0\n"
        out, _ = ct.run(two_atoms(4e-4, 4e-4, 1e-5, lub="lubrication 1e-3 4e-7", extra=extra))
        self.assertIn("WARNING: pair granular/capillary: timestep", out)
        self.assertIn("critical step", out)


if __name__ == "__main__":
    unittest.main()
