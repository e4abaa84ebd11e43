"""Capillary laws selected per pair_coeff (model NAME): two particles at
prescribed gaps; the pair force (compute and single()) must equal the pure
function, printed by capillary_law_values (tools/checks/capillary_law_values.cpp, built
with the tests, no LAMMPS).  young-laplace is compared with a direct Young-Laplace solve within
the table's interpolation error.  Also: restart keeps the model, bad model
names stop with an ERROR (test_errors.py)."""
import os
import subprocess
import unittest

import captest as ct

LAWVALUES = os.environ.get("CAPILLARY_LAWVALUES", "")
KN, GN = 1e6, 0.8
GAMMA, V = 0.073, 2e-11


def reference(model, gamma, theta, vb, r1, r2, gaps):
    out = subprocess.run([LAWVALUES, model, repr(gamma), repr(theta), repr(vb), repr(r1),
                          repr(r2)] + [repr(g) for g in gaps], stdout=subprocess.PIPE,
                         text=True, check=True).stdout
    return [(float(w[1]), int(w[2])) for w in (l.split() for l in out.splitlines())]


def deck(r1, r2, theta, model, cmds, pre=""):
    return ct.sphere_box("-0.01 0.01 -0.005 0.005 -0.005 0.005") + f"""\
create_atoms 1 single {-r1:.17g} 0 0
create_atoms 1 single {r2:.17g} 0 0
set atom 1 diameter {2*r1:.17g} density 2600
set atom 2 diameter {2*r2:.17g} density 2600
fix liq all property/atom d_liquid ghost yes
set atom * d_liquid 1e-10
neighbor 1e-3 bin
pair_style granular/capillary 2.5e-3
pair_coeff * * hooke {KN} {GN} tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary {GAMMA} {theta} volume {V} {model}
compute pw all pair/local p13
compute pws all reduce sum c_pw{ct.REDUCE_LOCAL}
thermo_style custom step c_pws
timestep 1e-7
{pre}
{cmds}
"""


def gap_cmds(r1, r2, gaps):
    cmds = ""
    for g in gaps:
        cmds += (f"set atom 1 x {-r1 - g/2:.17g}\nset atom 2 x {r2 + g/2:.17g}\nrun 0 post no\n"
                 f'print "CAP f {g:.17g} $(fx[1]:%.17g) $(fx[2]:%.17g) $(c_pws:%.17g) '
                 f'$(f_CAPILLARY_BRIDGES[1])"\n')
    return cmds


class PrescribedGaps(ct.DeckTest):
    def check(self, model, r1, r2, theta, tol):
        dr = ct.d_rupt(V, theta)
        gaps = [0.0, 0.05 * dr, 0.2 * dr, 0.5 * dr, 0.8 * dr]
        word = f"model {model}" if model else ""
        out, _ = ct.run(deck(r1, r2, theta, word, gap_cmds(r1, r2, gaps)))
        rows = ct.values(out, "f")
        self.assertEqual(len(rows), len(gaps))
        ref = reference(model or "richefeu", GAMMA, theta, V, r1, r2, [r[0] for r in rows])
        for (g, f1, f2, fsingle, nb), (fref, ok) in zip(rows, ref):
            self.assertEqual(nb, 1.0)
            self.assertTrue(ok, f"no Young-Laplace solution at gap {g}")
            self.assertRel(f1, fref, tol, f"{model} gap {g}")
            self.assertRel(-f2, f1, 1e-14, "Newton's third law")
            self.assertRel(-fsingle, f1, 1e-12, "single() vs compute")

    def test_default_is_richefeu(self):
        self.check("", 4e-4, 6e-4, 0.0, 1e-12)

    def test_richefeu(self):
        self.check("richefeu", 4e-4, 6e-4, 20.0, 1e-12)

    def test_willett(self):
        for r2, th in ((4e-4, 0.0), (7e-4, 30.0)):
            with self.subTest(r2=r2, theta=th):
                self.check("willett", 4e-4, r2, th, 1e-12)

    def test_rabinovich(self):
        for r2, th in ((4e-4, 0.0), (7e-4, 30.0)):
            with self.subTest(r2=r2, theta=th):
                self.check("rabinovich", 4e-4, r2, th, 1e-12)

    def test_young_laplace(self):
        # table interpolation against the direct solve (doc: < 1e-2)
        for r2, th in ((4e-4, 0.0), (6e-4, 20.0)):
            with self.subTest(r2=r2, theta=th):
                self.check("young-laplace", 4e-4, r2, th, 1e-2)


class Restart(ct.DeckTest):
    def test_model_survives_restart(self):
        r1, r2 = 4e-4, 6e-4
        g = 0.3 * ct.d_rupt(V, 0.0)
        probe = f'print "CAP f $(fx[1]:%.17g)"\n'
        pos = f"set atom 1 x {-r1 - g/2:.17g}\nset atom 2 x {r2 + g/2:.17g}\n"
        out1, wd = ct.run(deck(r1, r2, 0.0, "model willett",
                               pos + "run 0 post no\n" + probe + "write_restart m.restart\n"))
        d2 = ct.header() + f"""
units si
read_restart m.restart
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
set atom * d_liquid 1e-10
neighbor 1e-3 bin
timestep 1e-7
run 0 post no
{probe}"""
        out2, _ = ct.run(d2, workdir=wd)
        f1, f2 = ct.values(out1, "f")[0][0], ct.values(out2, "f")[0][0]
        fw = reference("willett", GAMMA, 0.0, V, r1, r2, [g])[0][0]
        fr = reference("richefeu", GAMMA, 0.0, V, r1, r2, [g])[0][0]
        self.assertRel(f1, fw, 1e-12)
        self.assertRel(f2, f1, 1e-12, "force after restart")
        self.assertGreater(ct.rel(fw, fr), 1e-3, "willett and richefeu differ here")


if __name__ == "__main__":
    unittest.main()
