"""The payment rule's cap of 32 rounds per step (doc/design.md, "Identical decisions on
any number of ranks"): a step whose new bridges need more rounds warns once, leaves the
rest open, and the open candidates are decided at the next steps, with the same bridges
in the end as the sequential rule and on any number of ranks.

The deck: a chain of touching wet spheres in ID order, each with free liquid for one share
and not two.  Sequentially, (1,2) forms, (2,3) cannot (2 has paid), (3,4) forms, and so
on.  In rounds, each interior atom (two candidates, liquid for one) declares only its first
open candidate, so each round settles one more link of the chain: a chain of 80 links
needs 80 rounds, three steps at 32 rounds a step."""
import os
import unittest

import captest as ct

N = 81                     # atoms; N - 1 = 80 links
R = 4e-4                   # radius (m)
V = 2e-11                  # bridge volume (m^3)
SHARE = V / 2              # equal radii: each atom pays half
LIQ = 1.5 * SHARE          # enough for one share, not for two
OVERLAP = 1e-8             # of each touching pair (m)
MAX_ROUNDS = 32            # BridgeEngine::MAX_ROUNDS
WARNING = f"were not all decided in {MAX_ROUNDS} rounds"
STEPS = 5


def deck():
    s = 2 * R - OVERLAP            # centre spacing of the closed chain
    dr = ct.d_rupt(V, 0.0)
    # at set-up the chain is a zigzag whose neighbours are beyond 2R + d_rupt (no
    # initial bridge); then every atom is moved to y = 0 and the chain touches
    h = 0.5 * ((2 * R + 2 * dr) ** 2 - s * s) ** 0.5
    assert 2 * s > 2 * R + dr      # second neighbours never within reach
    atoms = "".join(f"create_atoms 1 single {k * s:.17g} {h if k % 2 else -h:.17g} 0\n"
                    for k in range(N))
    close = "".join(f"set atom {k + 1} y 0\n" for k in range(N))
    return ct.sphere_box(f"{-4 * R:.17g} {N * s + 4 * R:.17g} -0.002 0.002 -0.002 0.002") + f"""\
{atoms}
set group all diameter {2 * R:.17g} density 2600
fix liq all property/atom d_liquid ghost yes
set group all d_liquid {LIQ:.17g}
neighbor 1e-4 bin
pair_style granular/capillary
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary 0.073 0 volume {V:.17g}
timestep 1e-7
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nf equal f_CAPILLARY_BRIDGES[4]
variable tot equal f_CAPILLARY_BRIDGES[8]
run 0 post no
print "CAP open $(v_nb) $(v_nf) $(v_tot:%.17g)"
{close}
compute br all capillary/bridges
dump b all local 1 bridges.dump c_br[1] c_br[2]
thermo_style custom step v_nb v_nf v_tot
thermo_modify format float %.17g
thermo 1
run {STEPS} post no
write_dump all custom final.dump id d_liquid f_CAPILLARY_BRIDGES modify sort id format float %.17g
"""


def bridges_by_step(path):
    """{step: sorted list of (id1, id2)} of a dump local of capillary/bridges."""
    return ct.bridge_pairs_by_step(path)


def thermo_rows(out):
    """(step, bridges, formed, total liquid) of the last run's thermo lines."""
    lines = out.splitlines()
    k = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    rows = []
    for l in lines[k + 1:]:
        w = l.split()
        if len(w) != 4 or not w[0].isdigit():
            break
        rows.append((int(w[0]), float(w[1]), float(w[2]), float(w[3])))
    return rows


def sequential(n, liq, share):
    """The sequential rule on the chain: pairs in ID order, each formed while both atoms
    can pay."""
    free = {a: liq for a in range(1, n + 1)}
    formed = []
    for a in range(1, n):
        if free[a] >= share and free[a + 1] >= share:
            free[a] -= share
            free[a + 1] -= share
            formed.append((a, a + 1))
    return formed, free


class RoundCap(ct.DeckTest):
    @classmethod
    def setUpClass(cls):
        cls.runs = {}
        for np_ in (1, 2, 4):
            d = deck()
            if np_ > 1:
                d = d.replace("create_box 1 box", f"processors {np_} 1 1\ncreate_box 1 box")
            out, wd = ct.run(d, nprocs=np_)
            cls.runs[np_] = (out, bridges_by_step(os.path.join(wd, "bridges.dump")),
                             thermo_rows(out), ct.read_dump(os.path.join(wd, "final.dump"))[1])

    def test_warning_once_and_the_rest_later(self):
        out, br, rows, _ = self.runs[1]
        self.assertEqual(ct.values(out, "open")[0][:2], [0.0, 0.0], "bridges at set-up: not the case")
        self.assertEqual(out.count(WARNING), 1, "the warning, once")
        self.assertIn("WARNING: pair granular/capillary: the new bridges of step 0", out)
        counts = [r[1] for r in rows]
        self.assertEqual([r[0] for r in rows], list(range(STEPS + 1)))
        # the chain needs N - 1 rounds: the first step leaves some open, which later
        # steps form; the count grows over more than one step, then stays
        self.assertGreater(counts[0], 0)
        self.assertLess(counts[0], counts[-1], "all decided in the first step: the cap not reached")
        self.assertTrue(all(b >= a for a, b in zip(counts, counts[1:])))
        self.assertGreater(counts[2], counts[1], "the second step also hits the cap")
        # each round settles the lowest open link, so a step settles 32 links (each odd
        # link forms): after step s, the links up to 32 (s + 1) are decided
        for s, c in enumerate(counts):
            settled = min(N - 1, MAX_ROUNDS * (s + 1))
            self.assertEqual(c, (settled + 1) // 2, f"bridges after step {s}")
        self.assertEqual([r[2] for r in rows], counts, "formed = bridges (none ruptured)")
        for step, pairs in br.items():
            self.assertEqual(len(pairs), counts[step], f"bridge rows at step {step}")

    def test_final_bridges_are_the_sequential_rule(self):
        _, br, rows, final = self.runs[1]
        want, free = sequential(N, LIQ, SHARE)
        self.assertEqual(br[STEPS], want)
        for a in range(1, N + 1):
            self.assertAlmostEqual(final[a][0], free[a], delta=1e-12 * LIQ, msg=f"liquid of {a}")
            self.assertEqual(final[a][1], sum(a in p for p in want), f"bridges of {a}")

    def test_liquid_balance(self):
        out, _, rows, _ = self.runs[1]
        total = N * LIQ
        self.assertRel(ct.values(out, "open")[0][2], total, 1e-14)
        for r in rows:
            self.assertRel(r[3], total, 1e-14, f"f_CAPILLARY_BRIDGES[8] at step {r[0]}")

    def test_same_on_2_and_4_ranks(self):
        out1, br1, rows1, fin1 = self.runs[1]
        for np_ in (2, 4):
            out, br, rows, fin = self.runs[np_]
            self.assertTrue(f"on {np_} procs for {STEPS} steps" in out, f"not run on {np_} ranks")
            self.assertEqual(out.count(WARNING), 1, f"{np_} ranks")
            self.assertEqual(br, br1, f"bridges at every step on {np_} ranks")
            self.assertEqual([r[:3] for r in rows], [r[:3] for r in rows1], f"{np_} ranks")
            for r in rows:
                self.assertRel(r[3], N * LIQ, 1e-14, f"liquid on {np_} ranks")
            for a in fin1:
                self.assertAlmostEqual(fin[a][0], fin1[a][0], delta=1e-14 * LIQ)


if __name__ == "__main__":
    unittest.main()
