"""The three readings of the breakage M_b and the elongation with D0 (fix agglomerate,
doc/fix_agglomerate.rst) on a hand-made agglomerate whose bonds break and form again in
a known order.

Six wet spheres (created by create_atoms) on a hexagon whose side is a little shorter than
their diameter: six bonds at the start, between neighbours (second neighbours are beyond
the rupture distance).  Without time integration, displace_atoms moves sphere 1 (and at
the end sphere 4) between runs; each position breaks or forms bonds that are written
down here from the geometry (and checked against it: a broken bond's gap exceeds d_rupt,
a formed one overlaps).  From that sequence the test counts by hand the losses, the
initial bonds that no longer exist and the bonds now, and so the three readings, and
computes the agglomerate's axes with numpy; the fix must give them exactly (the same
integer ratios), on 1, 2 and 4 ranks (the ring straddles the subdomain boundaries and
sphere 1 crosses one), across a restart, and after the atom IDs are renumbered.  With
pair_style ... formation none the same moves form no bond, and the readings coincide."""
import math
import os
import tempfile
import unittest

import numpy as np

import captest as ct
import test_agglomerate as ta

D = ta.DMIN
V = ta.V
DRUPT = ta.DRUPT
EPS = 2e-5                   # neighbours overlap by this: they touch, and form again
S = D - EPS                  # side of the hexagon (= its circumradius)
LIQ = 4 * V                  # each sphere pays V/2 per bridge: room for 3 bridges more
# off the box centre, so that the subdomain boundaries x = y = 0.005 of 2 and 4 ranks cut
# the ring (bonds 2-3 and 5-6 cross x = 0.005, 1-2 and 3-4 cross y = 0.005) and sphere 1
# changes rank when it moves to the centre
CENTRE = np.array([0.005 - 2e-4, 0.005 - 1e-4, 0.005])
BOX = 0.01


def ring_positions():
    return {k: CENTRE + S * np.array([math.cos(math.pi / 3 * (k - 1)),
                                      math.sin(math.pi / 3 * (k - 1)), 0.0])
            for k in range(1, 7)}


def bond(a, b):
    return frozenset((a, b))


def stages():
    """[(what, {sphere: new position}, bonds broken, bonds formed)] after the start."""
    p = ring_positions()
    p1 = p[1]
    e21 = (p[1] - p[2]) / np.linalg.norm(p[1] - p[2])
    away = p1 + 1.5 * DRUPT * e21           # 1-2 stretched beyond d_rupt; 1-6 overlaps more
    out4 = p[4] + 3 * DRUPT * (p[4] - CENTRE) / S    # sphere 4 pulled out of the ring
    return [
        ("1 pulled away from 2", {1: away}, {bond(1, 2)}, set()),
        ("1 back: 1-2 forms again", {1: p1}, set(), {bond(1, 2)}),
        ("1 to the centre: new bonds 1-3, 1-4, 1-5", {1: CENTRE.copy()}, set(),
         {bond(1, 3), bond(1, 4), bond(1, 5)}),
        ("1 back to the ring: the new bonds break", {1: p1}, {bond(1, 3), bond(1, 4), bond(1, 5)},
         set()),
        ("1 pulled away from 2 again", {1: away}, {bond(1, 2)}, set()),
        ("1 back: 1-2 forms again", {1: p1}, set(), {bond(1, 2)}),
        # the ring opens into the chain 5-6-1-2-3: still one agglomerate (without formation
        # 1-2 is open too, and 2-3 leaves with 4)
        ("4 pulled out: 3-4, 4-5 break, 4 leaves and is drained", {4: out4},
         {bond(3, 4), bond(4, 5)}, set()),
    ]


def expected(formation=True):
    """The sequence counted by hand: per output (start, then after each stage) the bonds
    now, losses, formations, initial bonds lost, members, the three readings, and the
    positions of the members.  formation=False (pair_style ... formation none): no bond
    forms after the start, and a bond that does not exist cannot break."""
    pos = ring_positions()
    initial = {bond(k, k % 6 + 1) for k in range(1, 7)}
    now, members = set(initial), set(range(1, 7))
    losses = formed = 0
    n0 = len(initial)
    rows = []

    def snapshot():
        rows.append({"nbond": len(now), "lost": losses, "formed": formed, "nlost": 6 - len(members),
                     "lost0": len(initial - now), "nagg": len(members),
                     "Mb_every": losses / n0, "Mb_initial": len(initial - now) / n0,
                     "Mb_net": (n0 - len(now)) / n0,
                     "pos": {k: pos[k].copy() for k in members}})

    snapshot()
    for _, moves, broken, new in stages():
        pos.update(moves)
        assert formation is False or (broken <= now and not (new & now))
        broken = broken & now
        new = new if formation else set()
        now = (now - broken) | new
        losses += len(broken)
        formed += len(new)
        # the agglomerate: the largest component of the members' bonds (ties: the one with
        # the lowest ID); the others leave, and their bonds are drained (drain yes)
        comps, left = [], set(members)
        while left:
            comp, todo = set(), [min(left)]
            while todo:
                k = todo.pop()
                if k in comp:
                    continue
                comp.add(k)
                todo += [j for b in now if k in b for j in b if j not in comp]
            comps.append(comp)
            left -= comp
        members = max(comps, key=lambda c: (len(c), -min(c)))
        drained = {b for b in now if not b <= members}
        now -= drained
        losses += len(drained)
        snapshot()
    return rows


def axes(pos):
    """l and D of the equivalent uniform ellipsoid of the member spheres (equal masses):
    the gyration tensor of the centres plus each sphere's r^2/5."""
    x = np.array(list(pos.values()))
    dr = x - x.mean(0)
    g = dr.T @ dr / len(x) + np.eye(3) * (D / 2) ** 2 / 5
    semi = np.sqrt(5 * np.linalg.eigvalsh(g))
    return 2 * semi.max(), 2 * semi.sum() / 3


def move_cmds(moves, pos):
    """Sphere k is group s<k> (defined at its creation: groups follow a renumbering)."""
    cmds = ""
    for k, target in moves.items():
        dx = target - pos[k]
        cmds += f"displace_atoms s{k} move {dx[0]!r} {dx[1]!r} {dx[2]!r} units box\n"
        pos[k] = target
    return cmds


def setup_deck(agg_kw="", processors="", far_atom=False, pair_kw=""):
    """Creates the ring (IDs 1-6, or 2-7 after a dry far atom with ID 1)."""
    atoms = ([np.array([0.001, 0.001, 0.001])] if far_atom else []) + list(ring_positions().values())
    off = 1 if far_atom else 0
    groups = "\n".join(f"group s{k} id {k + off}" for k in range(1, 7))
    create = "\n".join(f"create_atoms 1 single {p[0]!r} {p[1]!r} {p[2]!r} units box" for p in atoms)
    return ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
{processors}
region box block 0 {BOX} 0 {BOX} 0 {BOX}
create_box 1 box
{create}
set group all diameter {D} density 2600
fix liq all property/atom d_liquid ghost yes
group wet id {1 + off}:{6 + off}
{groups}
set group wet d_liquid {LIQ}
{"group far id 1" if far_atom else ""}
neighbor {0.4 * D} bin
neigh_modify every 1 delay 0 check yes
pair_style granular/capillary {pair_kw}
{ta.PAIR}
timestep 5e-7
""" + agg_block(agg_kw)


def agg_block(agg_kw=""):
    return f"""fix agg all agglomerate 10 {agg_kw}
variable free equal f_CAPILLARY_BRIDGES[3]
variable inbr equal f_CAPILLARY_BRIDGES[2]
thermo 10
"""


def stage_cmds(first, last, pos):
    """Stages first..last-1 (0-based), each: move, run 20, report."""
    body = ""
    for _, moves, _, _ in stages()[first:last]:
        body += move_cmds(moves, pos) + "run 20\n" + ta.report()
    return body


class KnownSequence(ct.DeckTest):
    def run_sequence(self, agg_kw="", nprocs=1, processors="", pair_kw=""):
        pos = ring_positions()
        body = "run 20\n" + ta.report() + stage_cmds(0, len(stages()), pos)
        out, _ = ct.run(setup_deck(agg_kw, processors, pair_kw=pair_kw) + body, nprocs=nprocs)
        return ta.parse(out)

    def check(self, rows, reading="initial", formation=True):
        exp = expected(formation)
        self.assertEqual(len(rows), len(exp))
        n0 = 6
        l0, d0 = axes(exp[0]["pos"])
        names = [w for w, _, _, _ in stages()]
        for k, (r, e) in enumerate(zip(rows, exp)):
            what = "start" if k == 0 else names[k - 1]
            with self.subTest(stage=what):
                self.assertEqual(r["nbond0"], n0)
                for key in ("nbond", "lost", "formed", "lost0", "nagg", "nlost", "Mb_every",
                            "Mb_initial", "Mb_net"):
                    self.assertEqual(r[key], e[key], key)
                self.assertEqual(r["Mb"], e["Mb_" + reading], f"f_agg[8] gives {reading}")
                self.assertEqual(r["nbond"], r["nbond0"] - r["lost"] + r["formed"])
                self.assertRel(r["free"] + r["inbr"] + r["drained"], r["liquid0"], 1e-14)
                # geometry: D0 is the start's mean diameter, ever after
                l, d = axes(e["pos"])
                self.assertRel(r["l"], l, 1e-12)
                self.assertRel(r["D"], d, 1e-12)
                self.assertRel(r["D0"], d0, 1e-12)
                self.assertRel(r["Mg"], math.log(l / d), 1e-10)
                self.assertRel(r["Mg0"], math.log(l / d0), 1e-10)
        # with formation the sequence tells the readings apart (not all equal at some output);
        # without, they are one number
        distinct = [len({e["Mb_every"], e["Mb_initial"], e["Mb_net"]}) for e in exp]
        if formation:
            self.assertIn(3, distinct)
        else:
            self.assertEqual(set(distinct), {1})
            self.assertEqual(rows[-1]["formed"], 0)
        # particles left (sphere 4; without formation 2 and 3 too, cut off by 1-2): the
        # geometry lost members
        self.assertEqual(rows[-1]["nlost"], 1 if formation else 3)
        self.assertNotEqual(rows[-1]["D"], rows[-1]["D0"])

    def test_geometry_of_the_stages(self):
        """The hand-written events agree with the geometry: a broken bond's gap exceeds
        d_rupt, a formed bond and every bond kept overlap or lie within d_rupt, and no other
        pair touches (which would form a bond not written down)."""
        pos = ring_positions()
        now = {bond(k, k % 6 + 1) for k in range(1, 7)}
        for what, moves, broken, new in stages():
            pos.update(moves)
            now = (now - broken) | new
            for a in range(1, 7):
                for b in range(a + 1, 7):
                    gap = np.linalg.norm(pos[a] - pos[b]) - D
                    with self.subTest(stage=what, pair=(a, b)):
                        if bond(a, b) in broken:
                            self.assertGreater(gap, 1.05 * DRUPT)
                        elif bond(a, b) in new:
                            self.assertLess(gap, -0.5 * EPS)
                        elif bond(a, b) in now:
                            self.assertLess(gap, 0.9 * DRUPT)
                        else:
                            self.assertGreater(gap, 0.5 * EPS)

    def test_serial_each_reading(self):
        for kw, reading in (("", "initial"), ("breakage initial", "initial"),
                            ("breakage every", "every"), ("breakage net", "net")):
            with self.subTest(keyword=kw):
                self.check(self.run_sequence(kw), reading)

    def test_no_formation(self):
        """pair_style ... formation none (the study's set-up): the same moves form no bond,
        so the three readings coincide at every output, serial and on 2 ranks."""
        for npr, grid in ((1, ""), (2, "processors 2 1 1")):
            with self.subTest(ranks=npr):
                self.check(self.run_sequence(nprocs=npr, processors=grid, pair_kw="formation none"),
                           formation=False)

    def test_mpi_2_and_4_ranks(self):
        for npr, grid in ((2, "processors 2 1 1"), (4, "processors 2 2 1")):
            with self.subTest(ranks=npr):
                self.check(self.run_sequence(nprocs=npr, processors=grid))

    def test_restart_continues(self):
        """Stopped after the re-formation of 1-2 (the initial bonds matter from then on),
        written to a restart file, read on 1 and on 2 ranks, continued: the same values
        as without the stop."""
        pos = ring_positions()
        body = "run 20\n" + ta.report() + stage_cmds(0, 2, pos) + "write_restart half.restart\n"
        out_a, wd = ct.run(setup_deck() + body)
        first = ta.parse(out_a)
        for npr in (1, 2):
            with self.subTest(ranks=npr):
                pos_b = dict(pos)
                deck2 = ct.header() + ("processors 2 1 1\n" if npr == 2 else "") + f"""
read_restart half.restart
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
neighbor {0.4 * D} bin
neigh_modify every 1 delay 0 check yes
timestep 5e-7
""" + agg_block() + "run 0\n" + stage_cmds(2, len(stages()), pos_b)
                out_b, _ = ct.run(deck2, nprocs=npr, workdir=wd)
                self.assertIn("fix style: agglomerate", out_b, "fix agglomerate state not restored")
                rows = first + ta.parse(out_b)
                self.check(rows)

    def test_deleted_members(self):
        """delete_atoms of members after the re-formation of 1-2 (issue 33, defect 3): a
        removed member has left the agglomerate (M_e), and every bridge that ended with it
        is a bond lost, one between two removed atoms included, so N_b = N_b0 - lost +
        formed and M_b initial <= M_b every still hold."""
        # {3, 4}: bond 3-4 ends with both its atoms, and no survivor counts it
        for gone, npr, grid in (({4}, 1, ""), ({3, 4}, 1, ""), ({3, 4}, 2, "processors 2 1 1")):
            with self.subTest(deleted=sorted(gone), ranks=npr):
                pos = ring_positions()
                body = "run 20\n" + ta.report() + stage_cmds(0, 2, pos)
                body += "".join(f"delete_atoms group s{k}\n" for k in sorted(gone))
                body += "run 20\n" + ta.report()
                out, _ = ct.run(setup_deck(processors=grid) + body, nprocs=npr)
                rows = ta.parse(out)
                before, after = expected()[2], rows[-1]
                ring = {bond(k, k % 6 + 1) for k in range(1, 7)}
                ended = {b for b in ring if b & gone}
                self.assertEqual(rows[2]["nbond"], before["nbond"])
                self.assertEqual(after["nbond"], 6 - len(ended))
                self.assertEqual(after["lost"], before["lost"] + len(ended))
                self.assertEqual(after["formed"], before["formed"])
                self.assertEqual(after["nbond"], after["nbond0"] - after["lost"] + after["formed"])
                self.assertEqual(after["lost0"], len(ended))
                self.assertLessEqual(after["Mb_initial"], after["Mb_every"])
                self.assertEqual(after["Mb_every"], (before["lost"] + len(ended)) / 6)
                # the rest of the ring is one chain: no other member left
                self.assertEqual(after["nagg"], 6 - len(gone))
                self.assertEqual(after["nlost"], len(gone))
                self.assertEqual(after["Me"], len(gone) / 6)

    def test_renumbered_ids(self):
        """A dry atom with ID 1 is deleted with 'compress yes' before the third stage: the
        ring's six spheres get new IDs (1-6, in another order); the initial bonds follow
        them."""
        pos = ring_positions()
        body = "run 20\n" + ta.report() + stage_cmds(0, 2, pos)
        body += "delete_atoms group far compress yes\n"
        body += stage_cmds(2, len(stages()), pos)
        out, _ = ct.run(setup_deck(far_atom=True) + body)
        self.assertIn("atom IDs were renumbered; the initial bonds follow their atoms (0 with", out)
        self.check(ta.parse(out))

    def test_renumbered_ids_with_a_late_atom(self):
        """As above, with a dry atom created just before (ID 8, far from the ring, never seen
        at a set-up): compressed, it takes ID 7, the old ID of a ring sphere, and the
        deletion moves it to the first slot of the atom arrays.  It is nobody's initial
        partner and must not be taken for that sphere."""
        pos = ring_positions()
        body = "run 20\n" + ta.report() + stage_cmds(0, 2, pos)
        body += ("create_atoms 1 single 0.009 0.001 0.001 units box\n"
                 "group late id 8\n"
                 f"set group late diameter {D} density 2600\n"
                 "delete_atoms group far compress yes\n")
        body += stage_cmds(2, len(stages()), pos)
        for npr, grid in ((1, ""), (2, "processors 2 1 1")):
            with self.subTest(ranks=npr):
                out, _ = ct.run(setup_deck(far_atom=True, processors=grid) + body, nprocs=npr)
                self.assertIn("atom IDs were renumbered; the initial bonds follow their atoms (0 with",
                              out)
                self.check(ta.parse(out))


class BadInput(ct.DeckTest):
    def test_breakage_keyword(self):
        for kw, word in (("breakage maybe", "maybe"), ("breakage", "breakage")):
            with self.subTest(kw=kw):
                out, _ = ct.run(setup_deck(kw) + "run 0\n", expect_error=True)
                err = out[out.index("ERROR"):][:400]
                self.assertIn("fix agglomerate", err)
                self.assertIn(word, err)


if __name__ == "__main__":
    unittest.main()
