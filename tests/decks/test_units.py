"""The same two-sphere bridge in five LAMMPS unit systems (issue 23, defect 4): the
capillary and lubrication forces, converted to SI, are the SI run's.  Viscosity is given
in pressure x time units, which in units real (atm fs) and metal (bar ps) is not
force x time / area: the pair converts it with LAMMPS's own force->nktv2p.  units lj is
used here with a length of 1 mm, a mass of 1 mg and a time of 1 ms (then force 1e-3 N,
pressure 1e3 Pa, surface tension 1 N/m, viscosity 1 Pa s)."""
import unittest

import captest as ct

NA = 6.02214076e23
KCAL = 4184.0 / NA          # J
EV = 1.602176634e-19        # J
# per unit system: length, mass, time, force, pressure in SI
UNITS = {
    "si": dict(L=1.0, M=1.0, T=1.0, F=1.0, P=1.0),
    "cgs": dict(L=1e-2, M=1e-3, T=1.0, F=1e-5, P=0.1),
    "lj": dict(L=1e-3, M=1e-6, T=1e-3, F=1e-3, P=1e3),
    "real": dict(L=1e-10, M=1e-3 / NA, T=1e-15, F=KCAL / 1e-10, P=101325.0),
    "metal": dict(L=1e-10, M=1e-3 / NA, T=1e-12, F=EV / 1e-10, P=1e5),
}
# the physical system (SI)
R, GAP, GAMMA, VB, ETA, D0, VEL = 4e-4, 2e-5, 0.0728, 1e-11, 1e-3, 4e-7, 0.01
MASS, DT, LBOX = 3.5e-7, 1e-6, 2e-3


def deck(u, velocity):
    c = UNITS[u]
    L, M, T, F, P = c["L"], c["M"], c["T"], c["F"], c["P"]
    x1, x2, mid, box = 0.5 * LBOX / L, (0.5 * LBOX + 2 * R + GAP) / L, 0.5 * LBOX / L, 2 * LBOX / L
    return ct.header() + f"""
units {u}
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region b block 0 {box!r} 0 {box!r} 0 {box!r} units box
create_box 1 b
create_atoms 1 single {x1!r} {mid!r} {mid!r} units box
create_atoms 1 single {x2!r} {mid!r} {mid!r} units box
set atom * diameter {2 * R / L!r}
set atom * mass {MASS / M!r}
velocity all set 0 0 0 units box
velocity all set {-velocity * VEL / (L / T)!r} 0 0 sum no units box
group one id 1
velocity one set 0 0 0 units box
fix liq all property/atom d_liquid ghost yes
set atom * d_liquid {VB / L ** 3!r}
pair_style granular/capillary
pair_coeff * * hooke {1e6 / (F / L)!r} {0.8 / (F * T / L)!r} tangential linear_history \
   {8e5 / (F / L)!r} 1.0 0.3 damping velocity capillary {GAMMA / (F / L)!r} 0 \
   volume {VB / L ** 3!r} lubrication {ETA / (P * T)!r} {D0 / L!r}
timestep {DT / T!r}
run 0
print "CAP f $(fx[1]:%.17g) $(f_CAPILLARY_BRIDGES[1])"
"""


def force_si(u, velocity):
    out, _ = ct.run(deck(u, velocity))
    fx, nb = ct.values(out, "f")[0]
    assert nb == 1, f"{u}: {nb} bridges"
    return fx * UNITS[u]["F"]


class UnitSystems(ct.DeckTest):

    def test_same_forces(self):
        ref_cap = force_si("si", 0)
        ref_tot = force_si("si", 1)
        ref_lub = ref_tot - ref_cap
        # the SI run itself: attractive capillary force (on atom 1, towards +x) and a
        # repulsive lubrication force for a closing gap, of the size SPEC's laws give
        self.assertRel(ref_cap, ct.cap_force(GAP, GAMMA, 0, VB, R, R), 1e-12)
        self.assertRel(-ref_lub, ct.lub_force(GAP, VEL, ETA, R, R, D0), 1e-12)
        for u in ("cgs", "lj", "real", "metal"):
            with self.subTest(units=u):
                cap = force_si(u, 0)
                tot = force_si(u, 1)
                # LAMMPS's real and metal constants carry 6-8 digits
                tol = 1e-12 if u in ("cgs", "lj") else 1e-6
                self.assertRel(cap, ref_cap, tol, "capillary force")
                self.assertRel(tot - cap, ref_lub, tol, "lubrication force")

    def test_liquids_file_is_si_only(self):
        # the named liquids carry SI numbers: in another unit system they are refused
        # rather than used unconverted
        d = deck("cgs", 0).replace(f"capillary {GAMMA / (1e-5 / 1e-2)!r} 0",
                                   "capillary liquid water")
        self.assertIn("capillary liquid water", d)
        out, _ = ct.run(d, expect_error=True)
        self.assertIn("the liquids file holds SI values", out)
        self.assertIn("'units cgs'", out)


if __name__ == "__main__":
    unittest.main()
