"""Young-Laplace tables belong to their type pair (issue 23, defect 2): a type with no
atom at the start of a run gets its table when its atoms arrive (fix deposit), and a
mixed type pair gets a table of its own radii.  Each is checked against the same
configuration whose atoms and coefficients were all there from the start."""
import os
import unittest

import captest as ct

HEAD = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region b block 0 4e-3 0 4e-3 0 4e-3 units box
create_box 2 b
"""
LIQ = "capillary 0.0728 0 model young-laplace volume 1e-11"
CONTACT = "hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
TAIL = """
fix liq all property/atom d_liquid ghost yes
set group all d_liquid 1e-10
timestep 1e-7
fix nve all nve/sphere
"""
DUMP = ("write_dump all custom {name}.dump id type radius x y z fx fy fz "
        "f_CAPILLARY_BRIDGES modify sort id format float %.17g\n")


def atoms(with_type2=True):
    s = ("create_atoms 1 single 1.5e-3 2e-3 2e-3 units box\n"
         "create_atoms 1 single 2.31e-3 2e-3 2e-3 units box\n"
         "set type 1 diameter 8e-4 density 2600\n")
    if with_type2:
        s += ("create_atoms 2 single 2e-3 2.91e-3 2e-3 units box\n"
              "set type 2 diameter 1e-3 density 2600\n")
    return s


class YoungLaplaceTypes(ct.DeckTest):

    def compare(self, wd_a, name_a, wd_b, name_b):
        _, a = ct.read_dump(os.path.join(wd_a, name_a + ".dump"))
        _, b = ct.read_dump(os.path.join(wd_b, name_b + ".dump"))
        self.assertEqual(sorted(a), sorted(b))
        for i in a:
            self.assertEqual(a[i][:5], b[i][:5], f"atom {i}: type, radius, position")
            for k in range(5, 8):
                self.assertAlmostEqual(a[i][k], b[i][k], delta=1e-12 * max(abs(v) for v in a[i][5:8]),
                                       msg=f"atom {i} force")
            self.assertEqual(a[i][8], b[i][8], f"atom {i} bridges")
        self.assertGreaterEqual(a[3][8], 1.0, "the type-2 atom is not bridged: test vacuous")

    def bridges(self, path):
        """Rows of a dump local of compute capillary/bridges: (i, j) -> (gap, fc)."""
        rows = {}
        with open(path) as f:
            lines = f.read().splitlines()
        k = max(n for n, l in enumerate(lines) if l.startswith("ITEM: ENTRIES"))
        for l in lines[k + 1:]:
            w = l.split()
            rows[(int(float(w[0])), int(float(w[1])))] = (float(w[2]), float(w[4]))
        return rows

    def test_type_arriving_during_a_run(self):
        # type 2 has no atom when the run starts: one is deposited (at a fixed place: a
        # tiny region), just touching a type-1 atom, and bridges on contact; its
        # young-laplace table is made at the re-neighbouring it arrives with.  The
        # reference reads the final positions back: all types present at its start.
        mol = ("one sphere\n\n1 atoms\n\nCoords\n\n1 0 0 0\n\nTypes\n\n1 2\n\n"
               "Diameters\n\n1 1e-3\n\nMasses\n\n1 1.361e-6\n")
        bdump = ("compute br all capillary/bridges\n"
                 "dump b all local 20 {name}.local c_br[1] c_br[2] c_br[3] c_br[4] c_br[5]\n"
                 "dump_modify b format float %.17g\n")
        deck = ct.header() + HEAD + atoms(False) + f"""
pair_style granular/capillary
pair_coeff * * {CONTACT} {LIQ}
""" + TAIL + bdump.format(name="a") + """
molecule sph sphere.mol
region spot block 2.31e-3 2.3100001e-3 2.899e-3 2.8990001e-3 2e-3 2.0000001e-3 units box
fix dep all deposit 1 0 10 4711 region spot mol sph units box
fix wet all capillary/wet 1e-10
run 20
write_data moved.data
"""
        out, wd = ct.run(deck, extra_files={"sphere.mol": mol})
        self.assertIn("young-laplace table for types 1 2", out)
        ref = ct.header() + """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
read_data moved.data fix liq NULL liq
""" + f"""
pair_style granular/capillary
pair_coeff * * {CONTACT} {LIQ}
timestep 1e-7
""" + bdump.format(name="b") + "run 0\n"
        ct.run(ref, workdir=wd)
        a = self.bridges(os.path.join(wd, "a.local"))
        b = self.bridges(os.path.join(wd, "b.local"))
        self.assertIn((2, 3), a, "the deposited atom did not bridge: test vacuous")
        self.assertEqual(sorted(a), sorted(b))
        for key in a:
            self.assertEqual(a[key][0], b[key][0], f"gap of {key}")
            self.assertRel(a[key][1], b[key][1], 1e-13, f"young-laplace force of {key}")
        self.assertGreater(a[(2, 3)][1], 0.0)

    def test_mixed_pair_has_its_own_table(self):
        mixed = ct.header() + HEAD + atoms() + f"""
pair_style granular/capillary
pair_coeff 1 1 {CONTACT} {LIQ}
pair_coeff 2 2 {CONTACT} {LIQ}
""" + TAIL + "run 0\n" + DUMP.format(name="mixed")
        explicit = mixed.replace(f"pair_coeff 2 2 {CONTACT} {LIQ}\n",
                                 f"pair_coeff 2 2 {CONTACT} {LIQ}\npair_coeff 1 2 {CONTACT} {LIQ}\n")
        self.assertNotEqual(mixed, explicit)
        out_m, wm = ct.run(mixed)
        out_e, we = ct.run(explicit)
        self.assertIn("young-laplace table for types 1 2", out_m)
        self.compare(wm, "mixed", we, "mixed")


if __name__ == "__main__":
    unittest.main()
