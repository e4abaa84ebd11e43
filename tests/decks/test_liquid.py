"""The liquid models users bring from LIGGGHTS and MercuryDPM (issue 24):

- ``volume film F [max Vmax]``: a new bridge takes the fraction F of the two films
  (LIGGGHTS washino/capillary/viscous), capped at Vmax; its d_rupt and lambda follow
  its own volume; each atom gets back its radius part at rupture;
- ``migration bridges C``: at rupture the fraction C of each atom's part goes to its
  surviving bridges (MercuryDPM LiquidMigrationWillet), capped at Vmax, the excess to
  the film; several ruptures of one atom in one step give the same bits in any order
  and on any number of ranks;
- ``pair_style ... tally yes``: the work of the capillary and lubrication forces
  (outputs 14 and 15) and the dissipation rate of each bridge (compute
  capillary/bridges column 7);
- bad input stops with an ERROR naming the command and the word.

Every expected number is worked out here, from the rules as the docs state them."""
import math
import os
import unittest

import captest as ct
import test_cloud as tc

CONTACT = "hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
V = 2e-11
L0 = 1e-10


def share(v, ri, rj):
    """capillary_law.h liquid_share, in the same floating-point operations."""
    return v * ri / (ri + rj)


def atoms_deck(atoms, liquid, style="", body="", box=(-3.7e-3, 4.1e-3, -3e-3, 3e-3, -3e-3, 3e-3),
               processors="", skin=2e-4, dt=1e-7):
    """A deck of a few spheres: atoms = [(x, y, radius, free liquid), ...] (IDs 1, 2, ...),
    each static unless the body moves it; liquid = the liquid words of pair_coeff."""
    create = "".join(f"create_atoms 1 single {x!r} {y!r} 0 units box\n" for x, y, _, _ in atoms)
    sets = "".join(f"set atom {k + 1} diameter {2 * r!r} density 2600\n"
                   f"set atom {k + 1} d_liquid {l!r}\n" for k, (_, _, r, l) in enumerate(atoms))
    return ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
{processors}
comm_modify vel yes
region box block {' '.join(repr(b) for b in box)} units box
create_box 1 box
fix liq all property/atom d_liquid ghost yes
{create}{sets}neighbor {skin!r} bin
neigh_modify every 1 delay 0 check yes
pair_style granular/capillary {style}
pair_coeff * * {CONTACT} {liquid}
compute br all capillary/bridges
variable nb equal f_CAPILLARY_BRIDGES[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
variable wc equal f_CAPILLARY_BRIDGES[14]
variable wl equal f_CAPILLARY_BRIDGES[15]
timestep {dt!r}
{body}"""


def liquids_line(n, tag="L"):
    """The bridge count, the free liquid of atoms 1..n and the total liquid, to the last
    bit (read back by liquids(); a dump, since LAMMPS 2021 evaluates no per-atom compute
    between runs)."""
    return (f"write_dump all custom liq_{tag}.dump id d_liquid modify sort id format float %.17g\n"
            f'print "CAP {tag} ${{nb}} $(v_tot:%.17g)"\n')


def liquids(out, wd, n, tag="L"):
    """[bridges, L_1, ..., L_n, total] as liquids_line(n, tag) wrote them."""
    nb, tot = ct.values(out, tag)[-1]
    _, d = ct.read_dump(os.path.join(wd, f"liq_{tag}.dump"))
    return [nb] + [d[k][0] for k in range(1, n + 1)] + [tot]


def bridges_dump(name):
    """Every bridge (IDs, gap, volume, ...) to the last bit, one file per call."""
    return (f"dump {name} all local 1 {name}.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] "
            f"c_br[6] c_br[7]\ndump_modify {name} format float %.17g\nrun 0\nundump {name}\n")


def read_bridges(path, step=None):
    """{(id1, id2): [gap, volume, fcap, flub, diss]} of the last snapshot of a dump local
    (or of the one at the given step)."""
    with open(path) as f:
        lines = f.read().splitlines()
    heads = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if step is not None:
        heads = [i for i in heads if int(lines[i + 1]) == step]
    k = heads[-1]
    n = int(lines[k + 3])
    k = next(i for i in range(k, len(lines)) if lines[i].startswith("ITEM: ENTRIES"))
    out = {}
    for l in lines[k + 1:k + 1 + n]:
        w = l.split()
        out[(int(float(w[0])), int(float(w[1])))] = [float(x) for x in w[2:]]
    return out


# the chain and the star: atom 2 at x = 3e-4, atoms 1 and 3 touching it along x, atom 4
# along y; with 'processors 3 1 1' (or 2 1 1) in the box of atoms_deck, atoms 1, 2 and 3
# are owned by three (two) different ranks
R = {1: 1.0e-3, 2: 1.2e-3, 3: 1.4e-3}
X2 = 3e-4


def chain_atoms(radii=R):
    r1, r2, r3 = radii[1], radii[2], radii[3]
    return [(X2 - r1 - r2, 0.0, r1, L0), (X2, 0.0, r2, L0), (X2 + r2 + r3, 0.0, r3, L0)]


def move(atom, vx, vy=0.0):
    return (f"group g{atom} id {atom}\n"
            f"fix mv{atom} g{atom} move linear {vx!r} {vy!r} 0\n")


class Chain(ct.DeckTest):
    """Three spheres in a chain bridged at the start, 1-2 pulled apart first, then 2-3."""

    C = 0.6

    def run_chain(self, vmax, nprocs=1, processors=""):
        liquid = f"capillary 0.073 0 volume {V!r} max {vmax!r} migration bridges {self.C}"
        body = (move(1, -0.5) + move(3, 0.2) +
                'fix pr all print 100 "CAP t $(step) ${nb}" screen yes\n' +
                "run 9000\n" + liquids_line(3, "A") + bridges_dump("ba") +
                "run 11000\n" + liquids_line(3, "B"))
        out, wd = ct.run(atoms_deck(chain_atoms(), liquid, body=body, processors=processors),
                         nprocs=nprocs)
        return out, wd

    def by_hand(self, vmax):
        r1, r2, r3, c = R[1], R[2], R[3], self.C
        # the initial bridges: V each, paid in proportion to the radii
        l1, l2, l3 = L0 - share(V, r1, r2), L0 - share(V, r2, r1) - share(V, r2, r3), L0 - share(V, r3, r2)
        # 1-2 ruptures: atom 1 has no other bridge (its part to its film); atom 2 sends the
        # fraction c of its part into 2-3, its only surviving bridge, up to the cap
        h1, h2 = share(V, r1, r2), share(V, r2, r1)
        l1 += h1
        v23 = min(V + c * h2, vmax)
        l2 += h2 - c * h2 + (V + c * h2 - v23)
        after_first = (l1, l2, l3, v23)
        # 2-3 ruptures: neither atom has another bridge
        l2 += share(v23, r2, r3)
        l3 += share(v23, r3, r2)
        return after_first, (l1, l2, l3)

    def check(self, vmax):
        out, wd = self.run_chain(vmax)
        t = ct.values(out, "t")
        counts = [r[1] for r in t]
        self.assertEqual(counts[0], 2.0)
        # the order of the ruptures: 1-2 between steps 5000 and 6000, 2-3 after 9000
        first = next(r[0] for r in t if r[1] < 2)
        second = next(r[0] for r in t if r[1] < 1)
        self.assertLess(first, 9000)
        self.assertGreater(second, 9000)
        (a1, a2, a3, v23), (b1, b2, b3) = self.by_hand(vmax)
        A, B = liquids(out, wd, 3, "A"), liquids(out, wd, 3, "B")
        self.assertEqual(A[0], 1.0)
        br = read_bridges(os.path.join(wd, "ba.dump"))
        self.assertEqual(list(br), [(2, 3)])
        self.assertRel(br[(2, 3)][1], v23, 1e-15, "volume of 2-3 after migration")
        # the migrated bridge got new constants: its force follows its new lambda
        gap, fcap = br[(2, 3)][0], br[(2, 3)][2]
        self.assertGreater(gap, 0.0)
        self.assertRel(fcap, ct.cap_force(gap, 0.073, 0.0, v23, R[2], R[3]), 1e-12)
        self.assertGreater(ct.rel(fcap, ct.cap_force(gap, 0.073, 0.0, V, R[2], R[3])), 1e-3)
        for got, want, what in zip(A[1:4], (a1, a2, a3), ("L1", "L2", "L3")):
            self.assertRel(got, want, 1e-15, what + " after the first rupture")
        self.assertEqual(B[0], 0.0)
        for got, want, what in zip(B[1:4], (b1, b2, b3), ("L1", "L2", "L3")):
            self.assertRel(got, want, 1e-15, what + " at the end")
        for row in (A, B):
            self.assertRel(row[4], 3 * L0, 1e-15, "liquid balance")
        return out, wd

    def test_migration_by_hand(self):
        self.check(vmax=4e-11)

    def test_cap_returns_the_excess(self):
        # a cap below V + c h_2: the bridge fills up to it, the rest goes back to atom 2
        vmax = V + 0.5 * self.C * share(V, R[2], R[1])
        self.check(vmax=vmax)

    def test_ranks_give_the_same_bits(self):
        ref, wref = self.run_chain(4e-11)
        for npr, grid in ((2, "processors 2 1 1"), (3, "processors 3 1 1")):
            with self.subTest(nprocs=npr):
                out, wd = self.run_chain(4e-11, nprocs=npr, processors=grid)
                self.assertIn(f"{npr} by 1 by 1 MPI processor grid", out)
                for tag in ("A", "B"):
                    self.assertEqual(liquids(out, wd, 3, tag), liquids(ref, wref, 3, tag))
                self.assertEqual(read_bridges(os.path.join(wd, "ba.dump"))[(2, 3)][1],
                                 read_bridges(os.path.join(wref, "ba.dump"))[(2, 3)][1])


class Star(ct.DeckTest):
    """Atom 2 bridged to 1, 3 and 4; 1 and 3 pulled off symmetrically, so that both
    bridges rupture at the same step: atom 2 sends the fraction c of both parts, summed in
    partner order, into 2-4, the one bridge that survives the step."""

    C = 0.5

    def run_star(self, nprocs=1, processors="", vmax=6e-11):
        r = {1: 1.1e-3, 2: 1.0e-3, 3: 1.1e-3, 4: 0.8e-3}
        atoms = [(X2 - r[1] - r[2], 0.0, r[1], L0), (X2, 0.0, r[2], L0),
                 (X2 + r[2] + r[3], 0.0, r[3], L0), (X2, r[2] + r[4], r[4], L0)]
        liquid = f"capillary 0.073 0 volume {V!r} max {vmax!r} migration bridges {self.C}"
        body = (move(1, -0.3) + move(3, 0.3) +
                'fix pr all print 50 "CAP t $(step) ${nb}" screen yes\n' +
                "run 12000\n" + liquids_line(4, "A") + bridges_dump("ba"))
        out, wd = ct.run(atoms_deck(atoms, liquid, body=body, processors=processors),
                         nprocs=nprocs)
        return out, wd, r

    def test_simultaneous_ruptures(self):
        out, wd, r = self.run_star()
        t = ct.values(out, "t")
        self.assertEqual(t[0][1], 3.0)
        # from 3 bridges to 1 in one step, never 2
        self.assertNotIn(2.0, [row[1] for row in t])
        self.assertEqual(t[-1][1], 1.0)
        c = self.C
        h21, h23 = share(V, r[2], r[1]), share(V, r[2], r[3])
        sent = c * h21 + c * h23             # in partner order: 1, then 3
        l2 = L0 - share(V, r[2], r[1]) - share(V, r[2], r[3]) - share(V, r[2], r[4])
        l2 += h21 - c * h21
        l2 += h23 - c * h23
        v24 = V + sent
        A = liquids(out, wd, 4, "A")
        br = read_bridges(os.path.join(wd, "ba.dump"))
        self.assertEqual(list(br), [(2, 4)])
        self.assertRel(br[(2, 4)][1], v24, 1e-15)
        self.assertRel(A[2], l2, 1e-15, "L2")
        self.assertRel(A[1], L0, 1e-15, "L1: its part back")
        self.assertRel(A[3], L0, 1e-15, "L3: its part back")
        self.assertRel(A[4], L0 - share(V, r[4], r[2]), 1e-15, "L4 unchanged")
        self.assertRel(A[5], 4 * L0, 1e-15, "liquid balance")
        for npr, grid in ((2, "processors 2 1 1"), (3, "processors 3 1 1")):
            with self.subTest(nprocs=npr):
                o, w, _ = self.run_star(nprocs=npr, processors=grid)
                self.assertEqual(liquids(o, w, 4, "A"), A)
                self.assertEqual(read_bridges(os.path.join(w, "ba.dump"))[(2, 4)][1],
                                 br[(2, 4)][1])


class FilmVolume(ct.DeckTest):
    """'volume film F': each new bridge takes the fraction F of the two films at the start
    of its step, d_rupt and lambda follow its volume, and at rupture each atom gets back its
    radius part of it."""

    def test_fraction_of_the_films(self):
        F = 0.05    # LIGGGHTS's: easo/capillary/viscous's page, washino's default
        films = (3e-10, 1e-10, 2e-10)
        atoms = [(x, y, r, l) for (x, y, r, _), l in zip(chain_atoms(), films)]
        theta = 20.0
        u = 0.3
        body = (bridges_dump("b0") + liquids_line(3, "A") + move(3, u) +
                'fix pr all print 1 "CAP g $(step) ${nb} $(x[3]-x[2]:%.17g)" screen yes\n'
                "run 200\n" + bridges_dump("b1") + "run 14000\n" + liquids_line(3, "B"))
        out, wd = ct.run(atoms_deck(atoms, f"capillary 0.073 {theta} volume film {F}",
                                    body=body))
        l1, l2, l3 = films
        # both bridges of atom 2 formed in the same step (the initial distribution), from
        # the films before either was paid: LIGGGHTS's V = F (V_film,i + V_film,j)
        v12, v23 = F * l1 + F * l2, F * l2 + F * l3
        b0 = read_bridges(os.path.join(wd, "b0.dump"))
        self.assertEqual(b0[(1, 2)][1], v12)
        self.assertEqual(b0[(2, 3)][1], v23)
        A = liquids(out, wd, 3, "A")
        self.assertEqual(A[1:4], [l1 - F * l1, l2 - F * l2 - F * l2, l3 - F * l3])
        # the capillary force follows the bridge's own lambda (Richefeu et al. eq. 3)
        b1 = read_bridges(os.path.join(wd, "b1.dump"))
        gap, vol, fcap = b1[(2, 3)][0:3]
        self.assertGreater(gap, 0.0)
        self.assertRel(fcap, ct.cap_force(gap, 0.073, theta, v23, R[2], R[3]), 1e-12)
        # it ruptures at the first step whose gap exceeds its own d_rupt
        dr = ct.d_rupt(v23, theta)
        self.assertNotAlmostEqual(dr, ct.d_rupt(v12, theta), delta=1e-6)
        g = ct.values(out, "g")
        k = next(i for i, row in enumerate(g) if row[1] < 2)
        rr = R[2] + R[3]
        self.assertGreater(g[k][2] - rr, dr)
        self.assertLessEqual(g[k - 1][2] - rr, dr)
        # each atom gets back its radius part, not what it paid
        B = liquids(out, wd, 3, "B")
        self.assertRel(B[2], A[2] + share(v23, R[2], R[3]), 1e-15)
        self.assertRel(B[3], A[3] + share(v23, R[3], R[2]), 1e-15)
        self.assertRel(B[4], sum(films), 1e-15)

    def test_cap(self):
        # MercuryDPM's formation: the whole films (F = 1) up to the largest bridge volume,
        # taken in proportion to the films
        films, vmax = (3e-11, 1e-11, 1e-11), 2e-11
        atoms = [(x, y, r, l) for (x, y, r, _), l in zip(chain_atoms(), films)][:2]
        out, wd = ct.run(atoms_deck(atoms, f"capillary 0.073 0 volume film 1 max {vmax!r}",
                                    body=bridges_dump("b0") + liquids_line(2, "A")))
        v = read_bridges(os.path.join(wd, "b0.dump"))[(1, 2)][1]
        self.assertRel(v, vmax, 1e-15)
        A = liquids(out, wd, 2, "A")
        tot = films[0] + films[1]
        self.assertRel(A[1], films[0] - vmax * films[0] / tot, 1e-14)
        self.assertRel(A[2], films[1] - vmax * films[1] / tot, 1e-14)
        self.assertRel(A[3], tot, 1e-15)

    # the implicit cap (issue 33, defect 1): without 'max' the ghost reach is sized for
    # 2 F x the largest film at the first set-up with liquid, and every film bridge is
    # capped there.  Atom 1 (large) gets back more than it paid when its bridge to the
    # small atom 2 ruptures, so its next bridge, to atom 3, would hold F (L_1 + L_3) > 2 F L0
    CAP_ATOMS = [(0.0, 0.0, 1.0e-3, L0), (1.2e-3, 0.0, 2.0e-4, L0), (-2.6e-3, 0.0, 1.0e-3, L0)]
    CAP_LIQUID = "capillary 0.073 0 volume film 0.5"
    CAP_TAIL = liquids_line(3, "A") + bridges_dump("b1")

    def cap_by_hand(self):
        F = 0.5
        r1, r2 = self.CAP_ATOMS[0][2], self.CAP_ATOMS[1][2]
        cap = 2 * F * L0
        v12 = F * L0 + F * L0               # the initial bridge, at the cap exactly
        l1 = L0 - F * L0 + share(v12, r1, r2)
        l3 = L0
        self.assertGreater(F * (l1 + l3), cap * (1 + 1e-3), "no capping: test vacuous")
        c = cap / (l1 + l3)                 # film_shares: in proportion to the films
        return cap, c * l1 + c * l3, l1 - c * l1, l3 - c * l3

    def test_implicit_cap(self):
        body = move(2, 2.0) + move(3, 1.0) + "run 7000\n" + self.CAP_TAIL
        out, wd = ct.run(atoms_deck(self.CAP_ATOMS, self.CAP_LIQUID, body=body))
        cap, v13, l1, l3 = self.cap_by_hand()
        br = read_bridges(os.path.join(wd, "b1.dump"))
        self.assertEqual(list(br), [(1, 3)])
        self.assertRel(br[(1, 3)][1], v13, 1e-15, "bridge 1-3 at the cap")
        self.assertRel(br[(1, 3)][1], cap, 1e-15)
        A = liquids(out, wd, 3, "A")
        self.assertRel(A[1], l1, 1e-15, "L1")
        self.assertRel(A[3], l3, 1e-15, "L3: the rest stays in the film")
        self.assertRel(A[4], 3 * L0, 1e-15, "liquid balance")
        self.assertIn("film bridges without 'max' are capped at 2 F x 1e-10", out)
        warn = [l for l in out.splitlines() if "took the implicit cap" in l]
        self.assertEqual(len(warn), 1, "the WARNING is given once")
        for frag in ("atoms 1 and 3", "'pair_coeff * * hooke", "volume film 0.5'",
                     "add 'max Vmax'"):
            self.assertIn(frag, warn[0])

    def test_equal_spheres_the_film_grows(self):
        # the arithmetic of issue 33, defect 1 (the pair doc's example): equal spheres,
        # F = 0.5, films L0. 2 bridges with 1 (L0, at the start), 3 touches 2 (0.75 L0),
        # both rupture (2's film becomes 1.125 L0), 1 returns to 2: F (L1 + L2) = 1.0625 L0,
        # above 2 F L0, so the bridge forms at the cap L0 and 0.0625 L0 stays in the films
        r = 1.0e-3
        atoms = [(-2 * r, 0.0, r, L0), (0.0, 0.0, r, L0), (2 * r + 1e-3, 0.0, r, L0)]
        box = (-6e-3, 6e-3, -3e-3, 3e-3, -3e-3, 3e-3)
        out17 = 'print "CAP o $(f_CAPILLARY_BRIDGES[17]) $(f_CAPILLARY_BRIDGES[18]:%.17g)"\n'
        body = (move(3, -1.0) + "run 10100\n" + "unfix mv3\n" + move(1, -1.0) +
                move(3, 1.0).replace("group g3 id 3\n", "") + "run 6000\n" +
                liquids_line(3, "B") + "unfix mv1\nunfix mv3\n" +
                move(1, 1.0).replace("group g1 id 1\n", "") + "run 6100\n" +
                liquids_line(3, "C") + bridges_dump("b1") + out17)
        out, wd = ct.run(atoms_deck(atoms, self.CAP_LIQUID, body=body, box=box))
        F = 0.5
        l1, l2, l3 = L0 - F * L0, L0 - F * L0, L0           # 1-2 at the start
        v12, v23 = F * L0 + F * L0, F * l2 + F * l3           # 2-3 on contact
        l2, l3 = l2 - F * l2, l3 - F * l3
        self.assertEqual(v23, 0.75 * L0)
        # both rupture: equal radii, each atom gets half of each bridge back
        l1, l2, l3 = l1 + v12 / 2, l2 + v12 / 2 + v23 / 2, l3 + v23 / 2
        self.assertRel(l2, 1.125 * L0, 1e-15)
        B = liquids(out, wd, 3, "B")
        self.assertEqual(B[0], 0.0, "both bridges ruptured")
        for got, want, what in zip(B[1:4], (l1, l2, l3), ("L1", "L2", "L3")):
            self.assertRel(got, want, 1e-15, what + " after the ruptures")
        cap = 2 * F * L0
        self.assertRel(F * (l1 + l2), 1.0625 * L0, 1e-15)
        c = cap / (l1 + l2)
        br = read_bridges(os.path.join(wd, "b1.dump"))
        self.assertEqual(list(br), [(1, 2)])
        self.assertRel(br[(1, 2)][1], cap, 1e-15, "1-2 formed at the cap")
        C = liquids(out, wd, 3, "C")
        for got, want, what in zip(C[1:4], (l1 - c * l1, l2 - c * l2, l3), ("L1", "L2", "L3")):
            self.assertRel(got, want, 1e-15, what + " after the capped bridge")
        self.assertRel(C[4], 3 * L0, 1e-15, "liquid balance")
        n17, v18 = ct.values(out, "o")[0]
        self.assertEqual(n17, 1.0, "output 17: one bridge took the cap")
        self.assertRel(v18, F * (l1 + l2) - cap, 1e-12, "output 18: what the cap kept")

    def test_implicit_cap_is_kept_across_runs_and_restart(self):
        # a run split in two, and a restart between the halves, give the bridges and films
        # of one run: the cap stays that of the first set-up although the largest film at
        # the second one (atom 1's, 4/3 L0) is larger
        moves = move(2, 2.0) + move(3, 1.0)
        deck = lambda body: atoms_deck(self.CAP_ATOMS, self.CAP_LIQUID, body=moves + body)
        one, w1 = ct.run(deck("run 7000\n" + self.CAP_TAIL))
        two, w2 = ct.run(deck("run 3500\nrun 3500\n" + self.CAP_TAIL))
        first, w3 = ct.run(deck("run 3500\nwrite_restart h.restart\n"))
        rdeck = ct.header() + """
units si
atom_style sphere
atom_modify map array
read_restart h.restart
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
neighbor 2e-4 bin
neigh_modify every 1 delay 0 check yes
compute br all capillary/bridges
variable nb equal f_CAPILLARY_BRIDGES[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
timestep 1e-7
""" + moves + "run 3500\n" + self.CAP_TAIL
        second, _ = ct.run(rdeck, workdir=w3)
        ref = liquids(one, w1, 3, "A")
        vref = read_bridges(os.path.join(w1, "b1.dump"))[(1, 3)][1]
        self.assertRel(vref, self.cap_by_hand()[0], 1e-15)
        self.assertEqual(two.count("are capped at 2 F x"), 1, "the cap was fixed again")
        self.assertNotIn("are capped at 2 F x", second, "the restart fixed the cap again")
        for out, wd, what in ((two, w2, "run split in two"), (second, w3, "restart")):
            with self.subTest(what):
                self.assertEqual(liquids(out, wd, 3, "A"), ref)
                self.assertEqual(read_bridges(os.path.join(wd, "b1.dump"))[(1, 3)][1], vref)


class RuptureOrder(ct.DeckTest):
    """A fixed-volume bridge's liquid at rupture goes back to each atom in partner-ID order
    (issue 33, defect 4): atom 2 loses its bridges to 1 and 3 in one step, 1 judged on
    another rank (a RUPTURE message) and 3 on its own; the sums (L + h_21) + h_23 and
    (L + h_23) + h_21 differ in the last bit for these radii and films, so the bits of
    L_2 tell the order, on 1 rank and on 4 under comm_style tiled (rcb), twice."""

    R = {1: 0.9e-3, 2: 1.0e-3, 3: 1.05e-3, 4: 0.8e-3}
    L = 1.3e-10

    def run_star(self, nprocs=1, tiled=False):
        r, L = self.R, self.L
        atoms = [(X2 - r[1] - r[2], 0.0, r[1], L), (X2, 0.0, r[2], L),
                 (X2 + r[2] + r[3], 0.0, r[3], L), (X2, r[2] + r[4], r[4], L)]
        comm = "comm_style tiled\nbalance 1.0 rcb\n" if tiled else ""
        body = (comm + move(1, -0.3) + move(3, 0.3) +
                'fix pr all print 50 "CAP t $(step) ${nb}" screen yes\n' +
                "run 12000\n" + liquids_line(4, "A"))
        deck = atoms_deck(atoms, f"capillary 0.073 0 volume {V!r}", body=body)
        if tiled:
            deck = deck.replace("units si\n", "units si\nnewton off\n", 1)
        return ct.run(deck, nprocs=nprocs)

    def test_partner_order_on_any_ranks(self):
        r, L = self.R, self.L
        l2 = L - share(V, r[2], r[1]) - share(V, r[2], r[3]) - share(V, r[2], r[4])
        h21, h23 = share(V, r[2], r[1]), share(V, r[2], r[3])
        self.assertNotEqual((l2 + h21) + h23, (l2 + h23) + h21, "the orders agree: vacuous")
        want = (l2 + h21) + h23
        runs = [("serial", 1, False), ("tiled 4 ranks", 4, True), ("tiled 4 ranks again", 4, True)]
        for what, npr, tiled in runs:
            with self.subTest(what):
                out, wd = self.run_star(npr, tiled)
                if tiled:
                    self.assertIn("4 MPI tasks", out.replace("with 4", "4"))
                t = ct.values(out, "t")
                self.assertEqual(t[0][1], 3.0)
                self.assertNotIn(2.0, [row[1] for row in t], "the two ruptures are one step")
                self.assertEqual(t[-1][1], 1.0)
                A = liquids(out, wd, 4, "A")
                self.assertEqual(A[2], want, "L2: partner 1's part first, then 3's")
                self.assertRel(A[5], 4 * L, 1e-15, "liquid balance")


class Tallies(ct.DeckTest):

    def test_pull_off_work_is_the_integral_of_the_law(self):
        # contact to rupture at a prescribed speed: the work of the capillary force is
        # -int_0^d_rupt kappa R exp(-delta / lambda) d delta = -kappa R lambda (1 - e^(-d/lambda))
        r1 = r2 = 4e-4
        u, dt = 0.01, 1e-7       # 1e-9 of gap per step: the last step's part is below 1e-6
        dr = ct.d_rupt(V, 0.0)
        steps = int(1.01 * dr / (u * dt))
        atoms = [(-r1, 0.0, r1, L0), (r2, 0.0, r2, L0)]
        body = (move(1, -u / 2) + move(2, u / 2) + f"run {steps}\n" +
                'print "CAP w ${nb} $(v_wc:%.17g) $(v_wl:%.17g)"\n')
        box = (-3e-3, 3e-3, -2e-3, 2e-3, -2e-3, 2e-3)
        lam = 0.9 * math.sqrt(V / r1)
        exact = -ct.kappa(0.073, 0.0) * math.sqrt(r1 * r2) * lam * (1 - math.exp(-dr / lam))
        ref = None
        # on 2 ranks the two atoms are owned by two ranks: with newton on the force on the
        # ghost goes home by the tallies' reverse comm; with newton off each owner tallies
        # its own atom's side of a link to a ghost (the ghost branch)
        for npr, grid in ((1, ""), (2, "processors 2 1 1"), (2, "newton off\nprocessors 2 1 1")):
            out, _ = ct.run(atoms_deck(atoms, f"capillary 0.073 0 volume {V!r}", style="tally yes",
                                       body=body, box=box, processors=grid, dt=dt),
                            nprocs=npr, timeout=900)
            nb, wc, wl = ct.values(out, "w")[0]
            self.assertEqual(nb, 0.0, "the bridge did not rupture")
            self.assertRel(wc, exact, 1e-6, f"{npr} ranks, {grid!r}")
            self.assertEqual(wl, 0.0, "no lubrication, no lubrication work")
            if ref is None:
                ref = wc
            else:
                self.assertRel(wc, ref, 1e-12, "serial against 2 ranks")

    R, DT, V0, GAP0 = 4e-4, 1e-7, 0.5, 2e-4

    def run_damped(self, nprocs=1, grid=""):
        """Two spheres closing in a bridge with lubrication only: the values the deck
        prints before and after, and its working directory."""
        r, dt, v0, gap0 = self.R, self.DT, self.V0, self.GAP0
        atoms = [(-r - gap0 / 2, 0.0, r, L0), (r + gap0 / 2, 0.0, r, L0)]
        m = 2600 * 4.0 / 3.0 * math.pi * r ** 3
        body = f"""
velocity all set 0 0 0
group a1 id 1
group a2 id 2
velocity a1 set {v0 / 2!r} 0 0
velocity a2 set {-v0 / 2!r} 0 0
fix nve all nve/sphere
compute ke all ke
variable gap equal x[2]-x[1]-{2 * r!r}
thermo_style custom step c_ke
run 0
print "CAP k0 $(c_ke:%.17g) $(fx[1]:%.17g) $(fx[2]:%.17g)"
fix pr all print 100 "CAP g $(v_gap:%.17g)" screen yes
dump b1 all local 1000 b1.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] c_br[6] c_br[7]
dump_modify b1 format float %.17g
run 20000
print "CAP k1 $(c_ke:%.17g) $(fx[1]:%.17g) $(fx[2]:%.17g) $(v_wl:%.17g) $(v_wc:%.17g) ${{nb}}"
"""
        box = (-3e-3, 3e-3, -2e-3, 2e-3, -2e-3, 2e-3)
        liquid = "capillary 0 0 volume 2e-11 lubrication 0.1 4e-7"
        out, wd = ct.run(atoms_deck(atoms, liquid, style="tally yes", body=body, box=box, dt=dt,
                                    processors=grid), nprocs=nprocs)
        ke0, f10, f20 = ct.values(out, "k0")[0]
        ke1, f11, f21, wl, wc, nb = ct.values(out, "k1")[0]
        self.assertEqual(nb, 1.0)
        gaps = [row[0] for row in ct.values(out, "g")]
        self.assertGreater(min(gaps), 0.0, "the spheres touched")
        self.assertLess(ke1, 1e-3 * ke0, "the lubrication did not stop them")
        telescoped = dt * dt / (8 * m) * (f11 ** 2 + f21 ** 2 - f10 ** 2 - f20 ** 2)
        return ke0, ke1, telescoped, wl, wc, wd

    def test_damped_approach_lubrication_work_is_the_kinetic_energy_lost(self):
        # two spheres close in a bridge with lubrication and no capillary force
        # (capillary 0 0); the lubrication stops them before they touch (no contact, so
        # the contact takes no share): its work is the kinetic energy lost, to the
        # velocity-Verlet identity dKE = W + sum_i dt^2 / (8 m_i) (|F_i,end|^2 - |F_i,0|^2)
        r, v0 = self.R, self.V0
        ke0, ke1, telescoped, wl, wc, wd = self.run_damped()
        self.assertRel(wl, ke1 - ke0 - telescoped, 1e-10)
        self.assertEqual(wc, 0.0)
        # the dissipation rate of the bridge is f_vis v_n = f_vis^2 / c, c from its gap,
        # while the spheres still close fast (step 1000)
        gap, vol, fcap, flub, diss = read_bridges(os.path.join(wd, "b1.dump"), 1000)[(1, 2)]
        c = 1.5 * math.pi * r * r * 0.1 / (gap + 4e-7)
        self.assertGreater(flub, 1e-2 * c * v0, "the bridge barely moves: test vacuous")
        self.assertRel(diss, flub * flub / c, 1e-10)

    def test_lubrication_work_on_two_ranks(self):
        # the damped approach with the two spheres owned by two ranks: with newton on the
        # lubrication force on the ghost copy reaches its owner through the tallies'
        # reverse comm, with newton off each owner tallies its own side of the link (the
        # ghost branch).  Either way the work is the kinetic energy lost (the
        # velocity-Verlet identity, as in serial), and the serial run's to round-off.
        ref = self.run_damped()
        for grid in ("processors 2 1 1", "newton off\nprocessors 2 1 1"):
            with self.subTest(grid=grid):
                ke0, ke1, telescoped, wl, wc, _ = self.run_damped(2, grid)
                self.assertLess(wl, 0.5 * (ke1 - ke0), "less than half the loss: a side missing")
                self.assertRel(wl, ke1 - ke0 - telescoped, 1e-10)
                self.assertEqual(wc, 0.0)
                self.assertRel(wl, ref[3], 1e-12, "serial against 2 ranks")
                self.assertRel(ke1, ref[1], 1e-10, "serial against 2 ranks")

    def test_off_by_default_and_kept_by_restart(self):
        # off: the outputs are 0; on, N steps + restart + N steps tallies what the run of
        # 2N steps (with a run 0 between, which makes the forces again as the restart does)
        # tallies, to round-off
        pr = 'print "CAP s ${nb} $(f_CAPILLARY_BRIDGES[14]:%.17g) $(f_CAPILLARY_BRIDGES[15]:%.17g)"\n'
        off, _ = tc.run_cloud(body=tc.STATS + "run 200\n" + pr)
        self.assertEqual(ct.values(off, "s")[0][1:], [0.0, 0.0])
        deck = lambda body: tc.cloud(body=body).replace(
            "pair_style granular/capillary\n", "pair_style granular/capillary tally yes\n")
        n = 300
        one, _ = ct.run(deck(tc.STATS + f"run {n}\nrun 0\nrun {n}\n" + pr),
                        extra_files={"cloud.data": tc.cloud_data()})
        first, wd = ct.run(deck(tc.STATS + f"run {n}\nwrite_restart h.restart\n" + pr),
                           extra_files={"cloud.data": tc.cloud_data()})
        deck2 = tc.restart_deck("h.restart") + tc.STATS + f"run 0\nrun {n}\n" + pr
        second, _ = ct.run(deck2, workdir=wd)
        a, h, b = ct.values(one, "s")[0], ct.values(first, "s")[0], ct.values(second, "s")[0]
        self.assertNotEqual(h[1], 0.0)
        self.assertLess(h[2], 0.0, "lubrication dissipates")
        self.assertEqual(a[0], b[0])
        self.assertRel(a[1], b[1], 1e-9)
        self.assertRel(a[2], b[2], 1e-9)


# the cloud with the new rules, for serial = MPI and restart
RULES = {
    "film + migration": "volume film 0.2 max 6e-11 migration bridges 0.5",
    "fixed + migration": f"volume {tc.V} max 4e-11 migration bridges 0.8",
}


def cloud_rules(words, body):
    deck = tc.cloud(body=body)
    out = deck.replace(f"volume {tc.V}", words)
    assert out != deck
    return out


MPI_BODY = tc.STATS + """
compute br all capillary/bridges
run 600
write_dump all custom final.dump id d_liquid f_CAPILLARY_BRIDGES modify sort id format float %.17g
print "CAP s ${nb} $(v_vbr:%.17g) $(v_free:%.17g) ${nf} ${nr} $(v_tot:%.17g)"
""" + bridges_dump("bend")


class CloudRules(ct.DeckTest):

    def run_rules(self, words, nprocs=1, body=MPI_BODY):
        return ct.run(cloud_rules(words, body), nprocs=nprocs,
                      extra_files={"cloud.data": tc.cloud_data()})

    def test_serial_equals_mpi(self):
        for name, words in RULES.items():
            ref, w1 = self.run_rules(words)
            s1 = ct.values(ref, "s")[0]
            self.assertGreater(s1[4], 10, f"{name}: too few ruptures, test vacuous")
            self.assertRel(s1[5], 100 * 4 * tc.V, 1e-13, f"{name}: liquid balance")
            b1 = read_bridges(os.path.join(w1, "bend.dump"))
            vols = sorted(set(v[1] for v in b1.values()))
            self.assertGreater(len(vols), 10, f"{name}: the volumes do not vary: vacuous")
            _, d1 = ct.read_dump(os.path.join(w1, "final.dump"))
            for npr in (2, 4):
                with self.subTest(rules=name, nprocs=npr):
                    out, wn = self.run_rules(words, nprocs=npr)
                    sn = ct.values(out, "s")[0]
                    self.assertEqual([sn[0], sn[3], sn[4]], [s1[0], s1[3], s1[4]])
                    # the decisions and the liquid are the same to the last bit
                    _, dn = ct.read_dump(os.path.join(wn, "final.dump"))
                    self.assertEqual(d1, dn)
                    bn = read_bridges(os.path.join(wn, "bend.dump"))
                    self.assertEqual(sorted(bn), sorted(b1))
                    for k in b1:
                        self.assertEqual(bn[k][1], b1[k][1], f"volume of bridge {k}")

    def test_restart_keeps_the_rules_and_volumes(self):
        words = RULES["film + migration"]
        n = 300
        pr = 'print "CAP s ${nb} ${nf} ${nr} $(v_tot:%.17g)"\n'
        one, wa = self.run_rules(words, body=tc.STATS + "compute br all capillary/bridges\n" +
                                 f"run {n}\nrun 0\nrun {n}\n" + pr + bridges_dump("bend"))
        first, wb = self.run_rules(words, body=tc.STATS + f"run {n}\nwrite_restart h.restart\n" + pr)
        deck2 = (tc.restart_deck("h.restart", "compute br all capillary/bridges\n") + tc.STATS
                 + f"run 0\nrun {n}\n" + pr + bridges_dump("bend"))
        second, _ = ct.run(deck2, workdir=wb)
        a, h, b = ct.values(one, "s")[0], ct.values(first, "s")[0], ct.values(second, "s")[0]
        self.assertGreater(b[2], h[2], "no rupture after the restart: test vacuous")
        self.assertEqual(a[:3], b[:3])
        self.assertRel(a[3], b[3], 1e-14)
        ba = read_bridges(os.path.join(wa, "bend.dump"))
        bb = read_bridges(os.path.join(wb, "bend.dump"))
        self.assertEqual(sorted(ba), sorted(bb))
        for k in ba:
            self.assertEqual(ba[k][1], bb[k][1], f"volume of bridge {k}")


class BadInput(ct.DeckTest):

    def check(self, liquid, *frags, style=""):
        atoms = chain_atoms()[:2]
        out, _ = ct.run(atoms_deck(atoms, liquid, style=style, body="run 0\n"), expect_error=True)
        err = "\n".join(l for l in out.splitlines() if l.startswith("ERROR"))
        for f in frags:
            self.assertIn(f, err)

    def test_errors(self):
        pc = "pair_coeff granular/capillary"
        cases = [
            ("capillary 0.073 0 volume film 1.5", pc, "volume film 1.5", "(0, 1]"),
            ("capillary 0.073 0 volume film 0", pc, "volume film 0", "(0, 1]"),
            ("capillary 0.073 0 volume film -0.1", pc, "volume film -0.1", "(0, 1]"),
            ("capillary 0.073 0 volume film x", pc, "film fraction 'x' is not a number"),
            ("capillary 0.073 0 volume film", pc, "volume film needs"),
            (f"capillary 0.073 0 volume {V} max 1e-11", pc, "max 1e-11 is below the bridge volume"),
            ("capillary 0.073 0 volume film 0.1 max -1", pc, "max -1", "must be > 0"),
            (f"capillary 0.073 0 volume {V} migration bridges 0.5", pc, "migration bridges",
             "add 'max Vmax'"),
            (f"capillary 0.073 0 volume {V} max 3e-11 migration bridges 1.5", pc,
             "migration bridges 1.5", "[0, 1]"),
            (f"capillary 0.073 0 volume {V} max 3e-11 migration bridges -0.5", pc,
             "migration bridges -0.5", "[0, 1]"),
            (f"capillary 0.073 0 volume {V} migration sideways", pc,
             "migration sideways is not 'radii' or 'bridges C'"),
            (f"volume {V} max 3e-11 migration bridges 0.5", pc, "'volume' given without"),
            ("capillary 0.073 0 model young-laplace volume film 0.1", pc, "young-laplace",
             "'volume V_b' without 'max'"),
            ("capillary 0.073 0 lubrication 1e-3 4e-7", pc, "'volume V_b' or 'volume film F'"),
        ]
        for liquid, *frags in cases:
            with self.subTest(liquid=liquid):
                self.check(liquid, *frags)
        with self.subTest(style="tally"):
            self.check(f"capillary 0.073 0 volume {V}", "pair_style granular/capillary",
                       "tally maybe is not 'yes' or 'no'", style="tally maybe")


if __name__ == "__main__":
    unittest.main()
