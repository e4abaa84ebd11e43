"""Bridges and comm_modify group (issue 23, defect 3; issue 33, defect 2).
comm_modify group sends only the atoms of one group as ghosts: a wet atom outside it is
seen by its neighbours' ranks but does not see them.  The initial distribution then waited
for that atom's declaration for ever (the run hung); a bridge of such an atom was seen
from one side only, which took the other for removed (its record ended, the other kept
it).  Now every re-neighbouring checks that each wet or bridged atom is in the group and
stops with an ERROR naming the atom and the remedy, and following the advice (every wet
atom in the group) gives the bridges of a deck without comm_modify group."""
import subprocess
import unittest

import captest as ct
import test_cloud as tc

BODY = tc.STATS + 'run 0\nprint "CAP n ${nb} ${nf} $(v_tot:%.17g)"\n'


def deck(group):
    d = tc.cloud(body=BODY)
    d = d.replace("atom_modify map array\n", "atom_modify map array first grp\n")
    return d.replace("read_data cloud.data\n",
                     f"read_data cloud.data\ngroup grp {group}\ncomm_modify group grp\n")


class GhostsMissing(ct.DeckTest):

    def test_partner_not_a_ghost_stops_instead_of_hanging(self):
        try:
            out, _ = ct.run(deck("id <= 50"), nprocs=2, expect_error=True, timeout=120,
                            extra_files={"cloud.data": tc.cloud_data()})
        except subprocess.TimeoutExpired:
            self.fail("the initial distribution hung")
        err = [l for l in out.splitlines() if l.startswith("ERROR")][0]
        self.assertIn("atom 51 is wet or bridged but not in group grp of 'comm_modify group'", err)
        self.assertIn("put every wet atom in that group", err)

    def test_bridged_atom_leaves_the_group(self):
        # bridges made with every atom in the group; then one bridged atom near a
        # sub-domain face is left out: its partners' ranks would take it for removed
        body = (tc.STATS + 'run 0\nprint "CAP n ${nb} ${nf} $(v_tot:%.17g)"\n'
                "group lone id 13\ngroup grp clear\ngroup grp subtract all lone\n"
                'variable ne equal f_CAPILLARY_BRIDGES[10]\nrun 10\nprint "CAP e ${ne}"\n')
        d = deck("type 1").replace(BODY, body)
        out, _ = ct.run(d, nprocs=2, expect_error=True, timeout=120,
                        extra_files={"cloud.data": tc.cloud_data()})
        self.assertGreater(ct.values(out, "n")[0][0], 50, "no bridges: test vacuous")
        err = [l for l in out.splitlines() if l.startswith("ERROR")][0]
        self.assertIn("atom 13 is wet or bridged but not in group grp", err)
        self.assertIn("comm_modify group all", err)

    def test_the_advice_works(self):
        ref, _ = ct.run(tc.cloud(body=BODY), nprocs=2, extra_files={"cloud.data": tc.cloud_data()})
        out, _ = ct.run(deck("type 1"), nprocs=2, timeout=120,
                        extra_files={"cloud.data": tc.cloud_data()})
        self.assertEqual(ct.values(out, "n"), ct.values(ref, "n"))
        self.assertGreater(ct.values(ref, "n")[0][0], 50)



class GhostFlag(ct.DeckTest):
    """'ghost yes' on fix property/atom d_liquid is not needed (README.md): the pair's
    bridge store sends the owners' free liquid to the ghosts itself after every
    re-neighbouring and after every step's bridge events.  A wet cloud on 2 ranks with
    film volumes and migration, re-neighboured many times, gives the same bridges and the
    same free liquid of every atom to the last bit with and without the flag."""

    def run_flag(self, ghost):
        body = (tc.STATS + "run 3000\n"
                "write_dump all custom liq.dump id d_liquid f_CAPILLARY_BRIDGES "
                "modify sort id format float %.17g\n"
                'print "CAP n ${nb} ${nf} ${nr} $(v_tot:%.17g) $(f_CAPILLARY_BRIDGES[16]:%.17g)"\n')
        d = tc.cloud(body=body).replace(
            f"capillary 0.073 0 volume {tc.V}",
            f"capillary 0.073 0 volume film 0.1 max {2 * tc.V} migration bridges 0.5")
        if not ghost:
            d = d.replace("d_liquid ghost yes", "d_liquid")
        self.assertEqual("ghost yes" in d, ghost)
        out, wd = ct.run(d, nprocs=2, extra_files={"cloud.data": tc.cloud_data()})
        _, atoms = ct.read_dump(wd + "/liq.dump")
        return ct.values(out, "n")[-1], atoms

    def test_same_bits_without_ghost_yes(self):
        (n_yes, a_yes), (n_no, a_no) = self.run_flag(True), self.run_flag(False)
        self.assertGreater(n_yes[2], 0)        # bridges ruptured: liquid moved
        self.assertGreater(n_yes[4], 0)        # and migrated
        self.assertEqual(n_no, n_yes)
        self.assertEqual(a_no, a_yes)


if __name__ == "__main__":
    unittest.main()
