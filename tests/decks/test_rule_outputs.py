"""Outputs 16-18 of fix CAPILLARY_BRIDGES show the liquid rules acting (issue 36):

- 16: liquid migrated, what ruptures sent into other bridges ('migration bridges C');
- 17: bridges that took the cap (formed at 'max Vmax', or cut by it in a migration step);
- 18: liquid the cap kept in the films (out of a new film bridge, or sent back from a
  full bridge by migration).

Each moves by the amount worked out here from the rules when the rule acts, and stays
exactly 0 when it does not, on 1 and 2 ranks; a restart keeps them.  The outputs are
summed over the ranks, so every rank prints the same value."""
import os
import unittest

import captest as ct
from test_liquid import L0, R, V, atoms_deck, chain_atoms, move, share

OUTS = ("f_CAPILLARY_BRIDGES[16]", "f_CAPILLARY_BRIDGES[17]", "f_CAPILLARY_BRIDGES[18]")


def print_outs(tag):
    """CAP tag migrated capped kept total, to the last bit."""
    return (f'print "CAP {tag} ' + " ".join(f"$({o}:%.17g)" for o in OUTS) +
            ' $(f_CAPILLARY_BRIDGES[8]:%.17g) ${nb}"\n')


class Migration(ct.DeckTest):
    """The chain of test_liquid.Chain: 1-2 ruptures first, atom 2 sends C h_2 into 2-3
    (atom 1 has no other bridge: its part goes to its film, nothing migrates); then 2-3
    ruptures and neither atom has another bridge."""

    C = 0.6

    def run_chain(self, words, nprocs=1, restart=False):
        body = (move(1, -0.5) + move(3, 0.2) + "run 9000\n" + print_outs("A"))
        if restart:
            body += "write_restart chain.restart\n"
        else:
            body += "run 11000\n" + print_outs("B")
        grid = "processors 2 1 1" if nprocs == 2 else ""
        out, wd = ct.run(atoms_deck(chain_atoms(), f"capillary 0.073 0 volume {V!r} {words}",
                                    body=body, processors=grid), nprocs=nprocs)
        if nprocs == 2:
            self.assertIn("2 by 1 by 1 MPI processor grid", out)
        return out, wd

    def test_migration_below_the_cap(self):
        h2 = share(V, R[2], R[1])
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                out, _ = self.run_chain(f"max 4e-11 migration bridges {self.C}", nprocs)
                (a,), (b,) = ct.values(out, "A"), ct.values(out, "B")
                self.assertEqual(a[4], 1.0)             # 2-3 alone survives the first rupture
                self.assertRel(a[0], self.C * h2, 1e-15, "migrated")
                self.assertEqual(a[1:3], [0.0, 0.0])    # V + C h_2 < 4e-11: no cap
                self.assertEqual(b[4], 0.0)
                self.assertEqual(b[0:3], a[0:3])        # nothing more to migrate to
                self.assertRel(b[3], 3 * L0, 1e-15, "liquid balance")

    def test_cap_cuts_the_migration(self):
        h2 = share(V, R[2], R[1])
        vmax = V + 0.5 * self.C * h2
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                out, _ = self.run_chain(f"max {vmax!r} migration bridges {self.C}", nprocs)
                (a,), (b,) = ct.values(out, "A"), ct.values(out, "B")
                self.assertRel(a[0], self.C * h2, 1e-15, "migrated")
                self.assertEqual(a[1], 1.0)             # 2-3 filled to its cap, once
                self.assertRel(a[2], (V + self.C * h2) - vmax, 1e-12, "sent back by the cap")
                self.assertEqual(b[0:3], a[0:3])
                self.assertRel(b[3], 3 * L0, 1e-15, "liquid balance")

    def test_radii_rule_migrates_nothing(self):
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                out, _ = self.run_chain("max 2.1e-11 migration radii", nprocs)
                (a,), (b,) = ct.values(out, "A"), ct.values(out, "B")
                self.assertEqual(b[4], 0.0)             # both bridges ruptured
                self.assertEqual(a[0:3] + b[0:3], [0.0] * 6)

    def test_restart_keeps_them(self):
        h2 = share(V, R[2], R[1])
        vmax = V + 0.5 * self.C * h2
        out, wd = self.run_chain(f"max {vmax!r} migration bridges {self.C}", restart=True)
        (a,) = ct.values(out, "A")
        self.assertGreater(a[2], 0.0)
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                deck = (ct.header() + ("processors 2 1 1\n" if nprocs == 2 else "") +
                        f"read_restart {os.path.join(wd, 'chain.restart')}\n"
                        "comm_modify vel yes\n"
                        "fix liq all property/atom d_liquid ghost yes\n"
                        "variable nb equal f_CAPILLARY_BRIDGES[1]\nrun 0\n" + print_outs("R"))
                o, _ = ct.run(deck, nprocs=nprocs)
                (r,) = ct.values(o, "R")
                self.assertEqual(r[0:3], a[0:3])


class FormationCap(ct.DeckTest):
    """Two touching wet spheres bridged at the start.  With 'volume film 1 max Vmax' and
    films L_1 + L_2 > Vmax the bridge forms at the cap (MercuryDPM's rule): each film
    keeps (1 - Vmax / (L_1 + L_2)) of itself.  With 'volume film 0.05' it takes 5 % of
    each film and the cap is not there to act."""

    FILMS = (3e-11, 1e-11)

    def run_pair(self, words, nprocs):
        atoms = [(x, y, r, l) for (x, y, r, _), l in zip(chain_atoms(), self.FILMS)]
        grid = "processors 2 1 1" if nprocs == 2 else ""
        out, _ = ct.run(atoms_deck(atoms, f"capillary 0.073 0 {words}", processors=grid,
                                   body="run 0\n" + print_outs("A")), nprocs=nprocs)
        (a,) = ct.values(out, "A")
        self.assertEqual(a[4], 1.0)
        self.assertRel(a[3], sum(self.FILMS), 1e-15, "liquid balance")
        return a

    def test_bridge_formed_at_the_cap(self):
        vmax = 2e-11
        l1, l2 = self.FILMS
        c = vmax / (l1 + l2)
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                a = self.run_pair(f"volume film 1 max {vmax!r}", nprocs)
                self.assertEqual(a[0], 0.0)
                self.assertEqual(a[1], 1.0)
                self.assertRel(a[2], (l1 - c * l1) + (l2 - c * l2), 1e-15, "kept in the films")

    def test_no_cap_no_count(self):
        for nprocs in (1, 2):
            with self.subTest(nprocs=nprocs):
                a = self.run_pair("volume film 0.05", nprocs)
                self.assertEqual(a[0:3], [0.0, 0.0, 0.0])
                # a cap above the bridge is there but does not act
                a = self.run_pair("volume film 0.05 max 1e-11", nprocs)
                self.assertEqual(a[0:3], [0.0, 0.0, 0.0])


if __name__ == "__main__":
    unittest.main()
