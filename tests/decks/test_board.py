"""The message board's delivery repeated while a swap overflows (doc/design.md, "Events",
step 3; capillary_protocol.cpp EventProtocol::deliver).

A swap of the store's reverse comm carries 6 doubles per atom in it, and a message takes
4 (with 1 for the count): a swap whose ghosts hold more messages than that keeps the rest
on the board, and the comm is repeated until none is left anywhere.  Output 19 of the
internal fix counts the repeats of the current run.

The deck (a real one, no test-only setting): on 2 ranks (processors 2 1 1, the cut at
x = 0), atom X just right of the cut is bridged to N atoms of rank 0, all of lower ID, on a
cone around one direction, and to atom B of rank 1 beyond it.  X and B are moved straight
away from the cone's apex direction between runs, so that the N bridges stretch alike and
all rupture in the same step, each judged by rank 0 (the lower ID's owner): N RUPTURE
messages on the one ghost X, more than its swap carries at once (B lies beyond the ghost
cut-off of rank 0, so X is alone in it and the swap carries one message).  The
ruptures' liquid migrates (film volumes, migration bridges 0.5) into X-B, the bridge that
survives.  Serially there are no ghosts and nothing to repeat; the bridges, their volumes
and every atom's free liquid must be the serial run's to the last bit (film volumes and
migration credit each atom's ruptures in partner-ID order, so the order in which the
messages arrive cannot show)."""
import math
import os
import unittest

import captest as ct
import test_liquid as tl

R = 1e-3                  # radius of every sphere (m)
L0 = 1e-10                # free liquid of the cone atoms and of X at the start (m^3)
LB = 1e-12                # and of B: X-B starts small and takes the migrated liquid
N = 5                     # atoms on the cone (type 1, dry among themselves), bridged to X
ALPHA = math.radians(55)  # half-angle of the cone: neighbours on it just apart
X0 = 1e-4                 # X's distance from the cut
# F = 0.15: X pays 0.15 L0 for each of its N + 1 bridges; X-A 3e-11, X-B 1.5e-11, which
# takes 0.5 of X's part (1.5e-11) of each of the N ruptures up to the cap
VMAX = 5e-11
LIQUID = f"capillary 0.073 0 volume film 0.15 max {VMAX!r} migration bridges 0.5"


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


D0 = (-1.0, 0.0, 0.0)             # the cone's axis, from X, into rank 0
E1, E2 = (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def atoms():
    """[(x, y, z)] of the N cone atoms (IDs 1..N), X (N + 1) and B (N + 2)."""
    x = (X0, 0.0, 0.0)
    out = []
    for k in range(N):
        phi = 2 * math.pi * k / N
        d = [math.cos(ALPHA) * D0[c] + math.sin(ALPHA) * (math.cos(phi) * E1[c] +
                                                          math.sin(phi) * E2[c]) for c in range(3)]
        # a hair inside contact, so that the initial distribution bridges them
        out.append(tuple(x[c] + (2 * R - 1e-8) * d[c] for c in range(3)))
    out.append(x)
    out.append(tuple(x[c] - (2 * R - 1e-8) * D0[c] for c in range(3)))
    return out


def shift():
    """The move of X and B: along -D0, far enough for every cone bridge to rupture
    (|2R d_k + s D0|^2 = 4R^2 + s^2 + 4 R s cos(alpha) is the same for every k)."""
    target = 2 * R + 1.3 * ct.d_rupt(VMAX, 0.0)
    c = math.cos(ALPHA)
    s = -2 * R * c + math.sqrt(4 * R * R * c * c - 4 * R * R + target * target)
    return [-s * d for d in D0]


def deck(processors):
    create = "".join(f"create_atoms 1 single {x!r} {y!r} {z!r} units box\n" for x, y, z in atoms())
    s = shift()
    return ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
{processors}
comm_modify vel yes
region box block -6e-3 6e-3 -6e-3 6e-3 -6e-3 6e-3 units box
create_box 2 box
fix liq all property/atom d_liquid ghost yes
{create}set group all diameter {2 * R!r} density 2600
set atom {N + 1}*{N + 2} type 2
set group all d_liquid {L0!r}
set atom {N + 2} d_liquid {LB!r}
neighbor 2e-4 bin
neigh_modify every 1 delay 0 check yes
pair_style granular/capillary
pair_coeff 1 1 {tl.CONTACT}
pair_coeff 1 2 {tl.CONTACT} {LIQUID}
pair_coeff 2 2 {tl.CONTACT} {LIQUID}
compute br all capillary/bridges
variable nb equal f_CAPILLARY_BRIDGES[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
timestep 1e-7
run 0
print "CAP r0 ${{nb}} $(f_CAPILLARY_BRIDGES[19]) $(f_CAPILLARY_BRIDGES[5])"
{tl.liquids_line(N + 2, "A")}{tl.bridges_dump("ba")}group moved id {N + 1} {N + 2}
displace_atoms moved move {s[0]!r} {s[1]!r} {s[2]!r} units box
run 1
print "CAP r1 ${{nb}} $(f_CAPILLARY_BRIDGES[19]) $(f_CAPILLARY_BRIDGES[5])"
{tl.liquids_line(N + 2, "B")}{tl.bridges_dump("bb")}"""


class Overflow(ct.DeckTest):

    def run_deck(self, nprocs, processors=""):
        # a second is enough; a delivery that gives up on what is left hangs the rounds
        out, wd = ct.run(deck(processors), nprocs=nprocs, timeout=120)
        r0, r1 = ct.values(out, "r0")[0], ct.values(out, "r1")[0]
        return (out, wd, r0, r1, tl.liquids(out, wd, N + 2, "A"), tl.liquids(out, wd, N + 2, "B"),
                tl.read_bridges(os.path.join(wd, "ba.dump")),
                tl.read_bridges(os.path.join(wd, "bb.dump")))

    def test_repeated_delivery_gives_the_serial_result(self):
        ser = self.run_deck(1)
        par = self.run_deck(2, "processors 2 1 1")
        x, b = N + 1, N + 2
        # the serial run: every cone atom bridged to X at the start, X to B; then the N
        # cone bridges rupture in one step and X-B survives, having taken migrated liquid
        ba, bb = ser[6], ser[7]
        for k in range(1, N + 1):
            self.assertIn((k, x), ba, f"no initial bridge {k}-{x}: the deck is not as meant")
            self.assertNotIn((k, x), bb, f"bridge {k}-{x} did not rupture")
        self.assertIn((x, b), bb)
        self.assertGreater(bb[(x, b)][1], ba[(x, b)][1], "no liquid migrated into X-B")
        self.assertEqual(ser[3][2] - ser[2][2], N, "not N ruptures in the second run")
        # no ghosts serially: nothing to repeat; on 2 ranks the rupture step repeated
        self.assertEqual(ser[2][1], 0.0)
        self.assertEqual(ser[3][1], 0.0)
        self.assertGreater(par[3][1], 0.0, "the swap did not overflow: the test is vacuous")
        # the outcome on 2 ranks is the serial one, to the last bit
        self.assertEqual(par[4], ser[4], "after the initial distribution")
        self.assertEqual(par[6], ser[6])
        self.assertEqual(par[5], ser[5], "free liquid after the ruptures")
        self.assertEqual(par[7], ser[7], "bridges after the ruptures")
        # and the liquid is all there
        self.assertRel(par[5][-1], (N + 1) * L0 + LB, 1e-14)


if __name__ == "__main__":
    unittest.main()
