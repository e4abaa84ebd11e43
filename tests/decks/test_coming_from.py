"""The two LIGGGHTS decks of examples/coming-from-liggghts, as converted there and in
doc/coming-from.md, run and checked against what their conversion says:

- in.lattice-easo: surfaceLiquidContentInitial c (per cent of the solid volume) becomes
  d_liquid = c/100 x 4/3 pi r^3 per atom; 'volume film 0.05' bridges every touching pair
  of the simple-cubic lattice (3 per atom in the periodic box, none across the diagonals)
  with 0.05 of both films, paid from the films of the start; the liquid balance holds and
  the outputs of migration and of the cap stay 0 (neither rule is asked for); 2 ranks
  give the same bridges;
- in.pulloff-washino: the bridge of lbVolumeFraction 0.1 of the two films ruptures at the
  Lian distance of its own volume, and each bead gets back half of it (equal beads), so
  both films are whole again."""
import math
import os
import unittest

import captest as ct
from test_liquid import read_bridges

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                   "coming-from-liggghts")


def example(name, **replace):
    with open(os.path.join(SRC, name)) as f:
        deck = f.read()
    deck = deck.replace("plugin load ${plugin}", ct.header().strip())
    for old, new in replace.items():
        assert old in deck, old
        deck = deck.replace(old, new)
    return deck


def film(content, d):
    """LIGGGHTS's surface liquid content (per cent of the solid volume) as a volume."""
    return content / 100.0 * 4.0 / 3.0 * math.pi * (d / 2.0) ** 3


def thermo_rows(out, first_word, ncol):
    rows = []
    for line in out.splitlines():
        w = line.split()
        if len(w) == ncol and w[0].isdigit():
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                pass
    return rows


class LatticeEaso(ct.DeckTest):
    N, D, CONTENT, F = 512, 1e-3, 1.0, 0.05

    def run_lattice(self, nprocs):
        start = ("run 0\n"
                 "write_dump all custom start.dump id d_liquid f_CAPILLARY_BRIDGES "
                 "modify sort id format float %.17g\n"
                 "compute br all capillary/bridges\n"
                 "dump b all local 1 bridges.dump c_br[1] c_br[2] c_br[3] c_br[4]\n"
                 "dump_modify b format float %.17g\nrun 0\nundump b\n"
                 "run             ${steps}\n")
        out, wd = ct.run(example("in.lattice-easo", **{"run             ${steps}\n": start}),
                         nprocs=nprocs)
        return out, wd

    def test_converted_deck(self):
        out, wd = self.run_lattice(1)
        L = film(self.CONTENT, self.D)
        # every bead: its film less 6 bridges of F x (L + L) / 2 each
        _, atoms = ct.read_dump(os.path.join(wd, "start.dump"))
        self.assertEqual(len(atoms), self.N)
        for tag, (liq, nb) in atoms.items():
            self.assertEqual(nb, 6.0, f"atom {tag}")
            self.assertRel(liq, L - 6 * (self.F * L), 1e-14, f"atom {tag}")
        br = read_bridges(os.path.join(wd, "bridges.dump"))
        self.assertEqual(len(br), 3 * self.N)
        for pair, (gap, vol) in br.items():
            self.assertLess(abs(gap), 1e-12, pair)                 # face neighbours only
            self.assertRel(vol, self.F * L + self.F * L, 1e-15, pair)
        rows = thermo_rows(out, None, 10)
        self.assertTrue(rows, out[-2000:])
        for step, atoms_, ke, nb, formed, ruptured, total, mig, capped, kept in rows:
            self.assertEqual(nb, formed - ruptured)
            self.assertRel(total, self.N * L, 1e-11, f"liquid balance at step {step}")
            self.assertEqual((mig, capped, kept), (0.0, 0.0, 0.0))
        self.assertEqual(rows[-1][0], 2000)
        # 2 ranks: the same bridges and balance (the random velocities of an atom-style
        # variable differ per rank, the kinetic energy is not compared)
        out2, _ = self.run_lattice(2)
        rows2 = thermo_rows(out2, None, 10)
        self.assertEqual([r[3:6] for r in rows2], [r[3:6] for r in rows])
        for r in rows2:
            self.assertRel(r[6], self.N * L, 1e-11, "liquid balance, 2 ranks")
            self.assertEqual(r[7:10], [0.0, 0.0, 0.0])


class PulloffWashino(ct.DeckTest):
    D, CONTENT, F, U, DT, EVERY = 1e-3, 2.0, 0.1, 0.05, 1e-7, 10

    def test_converted_deck(self):
        out, _ = ct.run(example("in.pulloff-washino",
                                **{"thermo          1000": f"thermo          {self.EVERY}"}))
        rows = thermo_rows(out, None, 6)
        self.assertTrue(rows, out[-2000:])
        L = film(self.CONTENT, self.D)
        v = self.F * L + self.F * L
        dr = (1.0 + 0.0 / 2.0) * v ** (1.0 / 3.0)        # Lian, theta = 0
        bridged = [r for r in rows if r[2] == 1.0]
        broken = [r for r in rows if r[2] == 0.0]
        self.assertTrue(bridged and broken)
        self.assertRel(bridged[0][3], v, 1e-11, "bridge volume")
        self.assertRel(bridged[0][4], 2 * L - v, 1e-11, "free liquid while bridged")
        # it ruptures at the first step whose gap exceeds its own d_rupt
        self.assertLessEqual(bridged[-1][1], dr)
        self.assertGreater(broken[0][1], dr)
        self.assertLessEqual(broken[0][1] - dr, self.EVERY * self.U * self.DT * (1 + 1e-9))
        self.assertLess(bridged[-1][0], broken[0][0])
        # each bead gets back half: both films whole again; the balance at every row (the
        # thermo rows have 12 digits)
        self.assertRel(broken[-1][4], 2 * L, 1e-11, "free liquid after the rupture")
        for r in rows:
            self.assertRel(r[5], 2 * L, 1e-11, f"liquid balance at step {r[0]}")


if __name__ == "__main__":
    unittest.main()
