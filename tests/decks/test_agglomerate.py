"""Deck tests of fix agglomerate and compute agglomerate/contacts: hand-built
clusters with known answers (one bridge cut, one particle detached, an
ellipsoid of known axes), parallel and periodic consistency, a sheared
agglomerate's bookkeeping, restart, contact forces and bad input."""
import math
import os
import random
import unittest

import numpy as np

import captest as ct

DMIN = 8e-4
V = 2.7e-11                      # bridge volume: d_rupt = V^(1/3) = 300 um at theta = 0
DRUPT = ct.d_rupt(V, 0.0)
KN, MU = 1e6, 0.3

PAIR = ("pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"
        f" capillary 0.073 0 volume {V} lubrication 1e-3 4e-7")
RATE = 1000.0   # shear rate of the moving beds (1/s): neighbours part at about 1 m/s
WEAK = 0.003    # surface tension of the moving beds, weak enough for the flow to break bridges

# f_agg[k] names, in the documented order
NAMES = ["nagg", "nwet0", "nbond", "nbond0", "lost", "formed", "nlost", "Mb", "Me", "Mg",
         "l", "D", "drained", "cx", "cy", "cz", "ncluster", "liquid0", "rounds", "bytes",
         "Mb_every", "Mb_initial", "Mb_net", "lost0", "Mg0", "D0"]


def data_file(atoms, box, vel=None, triclinic=None):
    """atoms: list of (d, x, y, z); box: (lx, ly, lz) from 0, or ((xlo,xhi),...)."""
    if not isinstance(box[0], tuple):
        box = [(0.0, b) for b in box]
    lines = ["CAPILLARY agglomerate test", "", f"{len(atoms)} atoms", "1 atom types"]
    for (lo, hi), ax in zip(box, "xyz"):
        lines.append(f"{lo!r} {hi!r} {ax}lo {ax}hi")
    if triclinic:
        lines.append(f"{triclinic[0]!r} {triclinic[1]!r} {triclinic[2]!r} xy xz yz")
    lines += ["", "Atoms # sphere", ""]
    for k, (d, x, y, z) in enumerate(atoms, 1):
        lines.append(f"{k} 1 {d!r} 2600 {x!r} {y!r} {z!r}")
    if vel:
        lines += ["", "Velocities", ""]
        for k, v in enumerate(vel, 1):
            lines.append(f"{k} {v[0]!r} {v[1]!r} {v[2]!r} 0 0 0")
    return "\n".join(lines) + "\n"


def deck(body, wet="type 1", liquid=2 * V, boundary="p p p", agg="fix agg all agglomerate 10",
         integrate=False, skin=0.4 * DMIN, gamma=0.073):
    return ct.header() + f"""
units si
atom_style sphere
atom_modify map array
boundary {boundary}
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
read_data in.data
group wet {wet}
set group wet d_liquid {liquid}
neighbor {skin} bin
neigh_modify every 1 delay 0 check yes
pair_style granular/capillary
{PAIR.replace("capillary 0.073", f"capillary {gamma}")}
timestep 5e-7
{"fix nve all nve/sphere" if integrate else ""}
{agg}
variable free equal f_CAPILLARY_BRIDGES[3]
variable inbr equal f_CAPILLARY_BRIDGES[2]
thermo_style custom step f_agg[1] f_agg[3]
thermo 10
{body}
"""


def report(tag="a"):
    words = " ".join(f"$(f_agg[{k}]:%.17g)" for k in range(1, len(NAMES) + 1))
    return f'print "CAP {tag} {words} $(v_free:%.17g) $(v_inbr:%.17g)"\n'


def parse(out, tag="a"):
    rows = ct.values(out, tag)
    return [dict(zip(NAMES + ["free", "inbr"], r)) for r in rows]


def bridge_pairs(path):
    """{step: set of (id1, id2)} of a dump local of compute capillary/bridges columns 1, 2."""
    return {step: set(p) for step, p in ct.bridge_pairs_by_step(path).items()}


def ring(n=6, d=DMIN, centre=(0.005, 0.005, 0.005)):
    """n touching spheres on a regular polygon of side d (gap 0 between
    neighbours, second neighbours far beyond d_rupt for n = 6)."""
    rad = d / (2 * math.sin(math.pi / n))
    return [(d, centre[0] + rad * math.cos(2 * math.pi * k / n),
             centre[1] + rad * math.sin(2 * math.pi * k / n), centre[2]) for k in range(n)]


class HandBuilt(ct.DeckTest):
    """A ring of six wet spheres, moved by hand between runs (no time integration)."""

    def run_ring(self, moves, drain="yes"):
        atoms = ring()
        body = "run 20\n" + report()
        for dx in moves:
            body += f"displace_atoms one move {dx[0]!r} {dx[1]!r} {dx[2]!r}\nrun 20\n" + report()
        body += ("write_dump all custom final.dump id d_liquid f_agg f_CAPILLARY_BRIDGES "
                 "modify sort id format float %.17g\n")
        out, wd = ct.run(deck("group one id 1\n" + body, agg=f"fix agg all agglomerate 10 drain {drain}"),
                         extra_files={"in.data": data_file(atoms, (0.01, 0.01, 0.01))})
        return parse(out), ct.read_dump(os.path.join(wd, "final.dump"))[1], atoms

    def test_cut_one_bridge(self):
        atoms = ring()
        # move atom 1 straight away from atom 2: only bridge 1-2 stretches
        # beyond d_rupt (1-6 goes into overlap, and keeps its bridge)
        e = np.subtract(atoms[0][1:], atoms[1][1:])
        e /= np.linalg.norm(e)
        s, dump, _ = self.run_ring([tuple(1.5 * DRUPT * e)])
        a, b = s
        self.assertEqual((a["nagg"], a["nwet0"], a["nbond"], a["nbond0"]), (6, 6, 6, 6))
        self.assertEqual((a["Mb"], a["Me"], a["lost"]), (0, 0, 0))
        self.assertEqual((b["nagg"], b["nbond"], b["lost"], b["formed"]), (6, 5, 1, 0))
        # no bond formed again: the three readings of M_b agree
        for k in ("Mb", "Mb_every", "Mb_initial", "Mb_net"):
            self.assertEqual(b[k], 1.0 / 6.0, k)
        self.assertEqual(b["Me"], 0.0)
        self.assertEqual(b["drained"], 0.0)
        # the flat ring: in-plane gyration d^2/2 + r^2/5, out of plane r^2/5
        r = DMIN / 2
        semi_in, semi_out = math.sqrt(5 * (DMIN ** 2 / 2 + r * r / 5)), r
        self.assertRel(a["l"], 2 * semi_in, 1e-12)
        self.assertRel(a["D"], 2 * (2 * semi_in + semi_out) / 3, 1e-12)
        self.assertRel(a["Mg"], math.log(3 * semi_in / (2 * semi_in + semi_out)), 1e-12)

    def test_detach_one_particle(self):
        atoms = ring()
        c = np.mean([p[1:] for p in atoms], axis=0)
        e = np.subtract(atoms[0][1:], c)
        e /= np.linalg.norm(e)
        out_move = tuple(3 * DRUPT * e)
        back = tuple(-(3 * DRUPT + 1e-5) * e)    # a little overlap: in contact again
        s, dump, _ = self.run_ring([out_move, back])
        a, b, c2 = s
        # atom 1 left: its two bridges ruptured and it drained
        self.assertEqual((b["nagg"], b["nlost"], b["nbond"], b["lost"]), (5, 1, 4, 2))
        self.assertEqual(b["Me"], 1.0 / 6.0)
        self.assertEqual(b["Mb"], 2.0 / 6.0)
        # its liquid: 2V given, V paid into two bridges, V/2 back from each rupture
        self.assertRel(b["drained"], 2 * V, 1e-14)
        self.assertEqual(dump[1][0], 0.0)
        for r in (a, b, c2):
            self.assertRel(r["free"] + r["inbr"] + r["drained"], r["liquid0"], 1e-14)
        self.assertRel(a["liquid0"], 6 * 2 * V, 1e-14)
        # moved back into contact it stays dry: no bridge, no membership
        self.assertEqual((c2["nagg"], c2["nlost"], c2["nbond"], c2["formed"]), (5, 1, 4, 0))
        self.assertEqual(dump[1][1], 0.0)     # f_agg of atom 1
        self.assertEqual(dump[2][1], 1.0)

    def test_detach_without_drainage(self):
        atoms = ring()
        c = np.mean([p[1:] for p in atoms], axis=0)
        e = np.subtract(atoms[0][1:], c)
        e /= np.linalg.norm(e)
        s, dump, _ = self.run_ring([tuple(3 * DRUPT * e), tuple(-(3 * DRUPT + 1e-5) * e)],
                                   drain="no")
        a, b, c2 = s
        self.assertEqual((b["nagg"], b["nlost"], b["nbond"]), (5, 1, 4))
        self.assertEqual(b["drained"], 0.0)
        # back in contact, the wet particle bridges again and rejoins; it
        # stays counted once as lost (the count is cumulative)
        self.assertEqual((c2["nagg"], c2["nlost"], c2["nbond"], c2["formed"]), (6, 1, 6, 2))
        self.assertEqual(c2["nbond"], c2["nbond0"] - c2["lost"] + c2["formed"])
        self.assertEqual(dump[1][1], 1.0)
        for r in (a, b, c2):
            self.assertRel(r["free"] + r["inbr"] + r["drained"], r["liquid0"], 1e-14)


def lattice_ellipsoid(axes, h, centre, rot, jitter=0.37):
    """Centres of a simple cubic lattice (spacing h) inside a rotated
    ellipsoid of semi-axes `axes`; spheres of diameter h touch their six
    neighbours."""
    pts = []
    n = int(max(axes) / h) + 2
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            for k in range(-n, n + 1):
                p = (np.array([i, j, k]) + jitter) * h
                if sum((p[m] / axes[m]) ** 2 for m in range(3)) <= 1.0:
                    pts.append(rot @ p + centre)
    return pts


def rotation(a, b, c):
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


class Ellipsoid(ct.DeckTest):
    def test_axes_of_a_rotated_ellipsoid_across_the_corner(self):
        # a lattice ellipsoid, rotated and centred on the box corner so that it
        # is cut in eight by the periodic boundaries
        h = DMIN
        axes = np.array([14.0, 8.0, 5.0]) * h
        L = 0.04
        pts = lattice_ellipsoid(axes, h, np.zeros(3), rotation(0.4, 0.3, 0.2))
        atoms = [(h, p[0] % L, p[1] % L, p[2] % L) for p in pts]
        out, _ = ct.run(deck("run 0\n" + report(), agg="fix agg all agglomerate 1", liquid=4 * V),
                        extra_files={"in.data": data_file(atoms, (L, L, L))})
        r = parse(out)[0]
        self.assertEqual(r["nagg"], len(atoms))
        self.assertRel(r["l"], 2 * axes[0], 0.01)
        self.assertRel(r["D"], 2 * axes.sum() / 3, 0.01)
        self.assertRel(r["Mg"], math.log(3 * axes[0] / axes.sum()), 0.03)
        # the centre of mass is the ellipsoid's centre, up to a box vector
        for k, cx in enumerate(("cx", "cy", "cz")):
            off = r[cx] - round(r[cx] / L) * L
            self.assertLess(abs(off), 0.05 * h, cx)


def sheared_bed(n=(8, 8, 6), a=1.25 * DMIN, seed=3, wet_radius=2.2 * DMIN, centre=None, rate=0.0):
    """A lattice bed of polydisperse beads in a periodic box; the beads within
    wet_radius (minimum image) of `centre` form the wet cluster.  Velocities
    follow a shear profile v_x = rate * (z - Lz/2) plus noise."""
    rng = random.Random(seed)
    L = [n[0] * a, n[1] * a, n[2] * a]
    centre = centre or (0.0, L[1] / 2, L[2] / 2)
    atoms, vel, wet = [], [], []
    k = 0
    for iz in range(n[2]):
        for iy in range(n[1]):
            for ix in range(n[0]):
                k += 1
                d = DMIN * (1 + 0.2 * rng.random())
                p = [(i + 0.5) * a + 2e-5 * (2 * rng.random() - 1) for i in (ix, iy, iz)]
                atoms.append((d, *p))
                vel.append((rate * (p[2] - L[2] / 2) + 0.05 * (2 * rng.random() - 1),
                            0.05 * (2 * rng.random() - 1), 0.05 * (2 * rng.random() - 1)))
                dx = [p[m] - centre[m] for m in range(3)]
                dx = [x - round(x / L[m]) * L[m] for m, x in enumerate(dx)]
                if math.sqrt(sum(x * x for x in dx)) < wet_radius:
                    wet.append(k)
    return atoms, vel, wet, L


def ids(wet):
    return "id " + " ".join(str(i) for i in wet)


class Parallel(ct.DeckTest):
    """A wet cluster that straddles the periodic boundary x = 0 (and so the
    boundary between ranks for 2 and 4 ranks) in a moving bed: membership,
    geometry and counters identical for 1, 2 and 4 ranks."""

    def run_np(self, nprocs, atoms, vel, wet, L):
        body = ("thermo 100\n" + "\n".join(f"run 100\n{report()}" for _ in range(20)) +
                "\nwrite_dump all custom final.dump id x y z ix iy iz mass radius f_agg "
                "modify sort id format float %.17g\n")
        out, wd = ct.run(deck(body, wet=ids(wet), agg="fix agg all agglomerate 100",
                              integrate=True, gamma=WEAK),
                         nprocs=nprocs,
                         extra_files={"in.data": data_file(atoms, L, vel)})
        return parse(out), ct.read_dump(os.path.join(wd, "final.dump"))

    def test_serial_mpi2_mpi4_mpi8(self):
        atoms, vel, wet, L = sheared_bed(rate=RATE)
        s1, (cols, d1) = self.run_np(1, atoms, vel, wet, L)
        self.assertGreater(len(wet), 20)
        self.assertGreater(s1[-1]["lost"], 0, "no bridge lost: test vacuous")
        for npr in (2, 4, 8):
            sn, (_, dn) = self.run_np(npr, atoms, vel, wet, L)
            self.assertEqual(len(sn), len(s1))
            for r1, rn in zip(s1, sn):
                for k in ("nagg", "nwet0", "nbond", "nbond0", "lost", "formed", "nlost", "ncluster",
                          "lost0", "Mb", "Mb_every", "Mb_initial", "Mb_net"):
                    self.assertEqual(r1[k], rn[k], f"{k} with {npr} ranks")
                for k in ("l", "D", "Mg", "cx", "cy", "cz", "drained", "D0", "Mg0"):
                    self.assertLessEqual(abs(r1[k] - rn[k]), 1e-9 * max(abs(r1[k]), DMIN),
                                         f"{k} with {npr} ranks")
            member = cols.index("f_agg") - 1
            for i in d1:
                self.assertEqual(d1[i][member], dn[i][member], f"membership of {i}, {npr} ranks")
        # the fix's geometry against the dump: unwrap the members around one of
        # them with the minimum image, then the gyration tensor with numpy
        x = cols.index("x") - 1
        m = cols.index("mass") - 1
        rad = cols.index("radius") - 1
        mem = [v for v in d1.values() if v[member] == 1.0]
        self.assertEqual(len(mem), s1[-1]["nagg"])
        p0 = np.array(mem[0][x:x + 3])
        pos = []
        for v in mem:
            d = np.array(v[x:x + 3]) - p0
            d -= np.round(d / L) * L
            pos.append(p0 + d)
        pos, mass = np.array(pos), np.array([v[m] for v in mem])
        r = np.array([v[rad] for v in mem])
        c = (mass[:, None] * pos).sum(0) / mass.sum()
        dr = pos - c
        g = (mass[:, None, None] * np.einsum("ni,nj->nij", dr, dr)).sum(0) / mass.sum()
        g += np.eye(3) * (mass * r * r / 5).sum() / mass.sum()
        semi = np.sqrt(5 * np.linalg.eigvalsh(g))
        self.assertRel(s1[-1]["l"], 2 * semi.max(), 1e-9)
        self.assertRel(s1[-1]["D"], 2 * semi.sum() / 3, 1e-9)
        com = np.array([s1[-1][k] for k in ("cx", "cy", "cz")])
        off = com - c
        off -= np.round(off / L) * L
        self.assertLess(np.abs(off).max(), 1e-9 * DMIN)


class Shear(ct.DeckTest):
    """A small agglomerate in a sheared bed (Lees-Edwards through fix deform):
    counters monotone, bond bookkeeping and liquid balance at every output."""

    BODY = """
change_box all triclinic
fix shear all deform 1 xz erate {rate} remap v
"""

    def shear_deck(self, steps, every=100, extra=""):
        body = self.BODY.format(rate=RATE) + extra + "".join(
            f"run {every}\n{report()}" for _ in range(steps // every))
        return body

    # every bridge's pair of IDs at every step, and the bridge store's count: the bonds
    # counted by a second code path, the events seen as pairs that appear and vanish
    STORE = ("compute brl all capillary/bridges\n"
             "dump brl all local 1 bridges.dump c_brl[1] c_brl[2]\n")
    STORE_PRINT = 'print "CAP st $(step) $(f_CAPILLARY_BRIDGES[1])"\n'

    def test_bookkeeping(self):
        atoms, vel, wet, L = sheared_bed(rate=RATE)
        body = self.shear_deck(3000, extra=self.STORE + "run 0\n" + self.STORE_PRINT).replace(
            report(), report() + self.STORE_PRINT)
        out, wd = ct.run(deck(body, wet=ids(wet), integrate=True,
                              agg="fix agg all agglomerate 100", gamma=WEAK),
                         extra_files={"in.data": data_file(atoms, L, vel)})
        rows = parse(out)
        self.assertEqual(len(rows), 30)
        store = ct.values(out, "st")
        self.assertEqual(len(store), 31)
        pairs = bridge_pairs(os.path.join(wd, "bridges.dump"))
        self.assertEqual(sorted(pairs), list(range(3001)))
        # the breakage readings against counts that fix agglomerate does not make: the
        # bonds of the first analysis (step 0, after its drainage) are the bridges of the
        # dump then, the bonds now the dump's now; a bond lost (ruptured or drained) is a
        # pair present at one step and gone at the next, a bond formed one that appears;
        # the initial bonds lost are the pairs of step 0 missing now
        b0 = pairs[0]
        self.assertGreater(len(b0), 0)
        lost = formed = 0
        for (step, nstore), r in zip(store[1:], rows):
            step = int(step)
            for t in range(step - 99, step + 1):
                lost += len(pairs[t - 1] - pairs[t])
                formed += len(pairs[t] - pairs[t - 1])
            now = pairs[step]
            self.assertEqual(len(now), nstore, "the dump and the store disagree")
            nb0, nb, lost0 = len(b0), len(now), len(b0 - now)
            self.assertEqual((r["nbond0"], r["nbond"]), (nb0, nb), f"step {step}")
            self.assertEqual((r["lost"], r["formed"], r["lost0"]), (lost, formed, lost0),
                             f"step {step}")
            self.assertEqual(r["Mb_every"], lost / nb0)
            self.assertEqual(r["Mb_initial"], lost0 / nb0)
            self.assertEqual(r["Mb_net"], (nb0 - nb) / nb0)
        self.assertGreater(rows[-1]["lost"], 0, "no breakage: test vacuous")
        self.assertGreater(rows[-1]["nlost"], 0, "no erosion: test vacuous")
        self.assertGreater(rows[-1]["formed"], 0, "no bond formed: the readings of M_b coincide")
        prev = None
        for r in rows:
            self.assertEqual(r["nbond"], r["nbond0"] - r["lost"] + r["formed"])
            self.assertRel(r["free"] + r["inbr"] + r["drained"], r["liquid0"], 1e-12)
            # the default reading in f_agg[8] (the three readings: above)
            self.assertEqual(r["Mb"], r["Mb_initial"])
            # an initial bond lost was lost at least once; bonds now include every initial
            # bond that exists: net <= initial <= every
            self.assertLessEqual(r["lost0"], r["lost"])
            self.assertLessEqual(r["nbond0"] - r["nbond"], r["lost0"])
            self.assertEqual(r["Me"], r["nlost"] / r["nwet0"])
            self.assertEqual(r["nagg"], r["nwet0"] - r["nlost"])    # drain yes: nobody rejoins
            self.assertEqual(r["D0"], rows[0]["D0"])
            if r["nagg"] > 0:
                self.assertRel(r["Mg0"], math.log(r["l"] / r["D0"]), 1e-14)
            if prev:
                # M_b as initial bonds lost falls when an initial bond forms again
                for k in ("lost", "formed", "nlost", "drained", "Mb_every", "Me"):
                    self.assertGreaterEqual(r[k], prev[k], k)
            prev = r

    def test_restart_continues(self):
        atoms, vel, wet, L = sheared_bed(rate=RATE)
        files = {"in.data": data_file(atoms, L, vel)}
        dump = ("write_dump all custom final.dump id x y z d_liquid f_agg f_CAPILLARY_BRIDGES "
                "modify sort id format float %.17g\n")
        body_a = self.shear_deck(2400) + dump
        out_a, wa = ct.run(deck(body_a, wet=ids(wet), integrate=True, gamma=WEAK,
                                agg="fix agg all agglomerate 100"), extra_files=files)
        body_b = self.shear_deck(1600) + "write_restart half.restart\n"
        out_b1, wb = ct.run(deck(body_b, wet=ids(wet), integrate=True, gamma=WEAK,
                                 agg="fix agg all agglomerate 100"), extra_files=files)
        deck2 = ct.header() + f"""
read_restart half.restart
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
neighbor {0.4 * DMIN} bin
neigh_modify every 1 delay 0 check yes
timestep 5e-7
fix nve all nve/sphere
fix shear all deform 1 xz erate {RATE} remap v
fix agg all agglomerate 100
variable free equal f_CAPILLARY_BRIDGES[3]
variable inbr equal f_CAPILLARY_BRIDGES[2]
thermo 100
""" + "".join(f"run 100\n{report()}" for _ in range(8)) + dump
        out_b, _ = ct.run(deck2, workdir=wb)
        self.assertIn("fix style: agglomerate", out_b, "fix agglomerate state not restored")
        ra, rb1, rb = parse(out_a), parse(out_b1), parse(out_b)
        self.assertGreater(rb1[-1]["nlost"], 0, "no erosion before the restart: test vacuous")
        self.assertEqual(len(rb), 8)
        for x, y in zip(ra[16:], rb):
            for k in ("nagg", "nwet0", "nbond", "nbond0", "lost", "formed", "nlost", "ncluster",
                      "lost0", "Mb", "Mb_every", "Mb_initial", "Mb_net"):
                self.assertEqual(x[k], y[k], k)
            for k in ("l", "D", "drained", "liquid0", "cx", "cy", "cz", "D0", "Mg0"):
                self.assertLessEqual(abs(x[k] - y[k]), 1e-9 * max(abs(x[k]), DMIN), k)
        _, da = ct.read_dump(os.path.join(wa, "final.dump"))
        _, db = ct.read_dump(os.path.join(wb, "final.dump"))
        for i in da:
            self.assertEqual(da[i][3:], db[i][3:], f"atom {i} liquid/membership/bridges")


class Contacts(ct.DeckTest):
    """compute agglomerate/contacts on a static arrangement: a bridged wet
    pair (1, 2), a dry sphere 3 pressed onto 2 with overlap delta and sliding
    tangentially, a dry sphere 4 touching 3 only (dry-dry, not counted)."""

    def run_contacts(self, nprocs=1, scale=None):
        d, delta = DMIN, 2e-5
        atoms = [(d, 0.004, 0.005, 0.005), (d, 0.004 + d, 0.005, 0.005),
                 (d, 0.004 + 2 * d - delta, 0.005, 0.005), (d, 0.004 + 3 * d - 2 * delta, 0.005, 0.005)]
        vel = [(0, 0, 0), (0, 0, 0), (0, 5.0, 0), (0, 5.0, 0)]
        sc = f"scale {scale}" if scale else ""
        body = f"""
compute cc all agglomerate/contacts agg {sc}
thermo_style custom step c_cc[1] c_cc[2] c_cc[3]
run 10
print "CAP c $(c_cc[1]:%.17g) $(c_cc[2]:%.17g) $(c_cc[3]:%.17g)"
"""
        out, _ = ct.run(deck(body, wet="id 1 2", agg="fix agg all agglomerate 1"), nprocs=nprocs,
                        extra_files={"in.data": data_file(atoms, (0.01, 0.01, 0.01), vel)})
        return ct.values(out, "c")[0], delta

    def test_forces(self):
        (fn, ft, n), delta = self.run_contacts()
        self.assertEqual(n, 1)
        self.assertRel(fn, KN * delta, 1e-9)
        # the sliding contact's tangential force is at the Coulomb cap
        self.assertRel(ft, MU * KN * delta, 1e-9)
        (fn2, ft2, n2), _ = self.run_contacts(scale=0.5)
        self.assertEqual(n2, 1)
        self.assertRel(fn2, fn / 0.5, 1e-12)
        self.assertRel(ft2, ft / 0.5, 1e-12)
        (fn3, ft3, n3), _ = self.run_contacts(nprocs=2)
        self.assertEqual(n3, 1)
        self.assertRel(fn3, fn, 1e-12)
        self.assertRel(ft3, ft, 1e-12)


class Example(ct.DeckTest):
    def test_example_deck_runs_and_balances(self):
        src = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
        with open(os.path.join(src, "examples", "agglomerate-cluster", "in.cluster")) as f:
            text = f.read()
        text = text.replace('if "${load} == 1" then "plugin load ${plugin}"', ct.header())
        out, _ = ct.run(text.replace("variable steps index 8000", "variable steps index 3000"))
        line = [l for l in out.splitlines() if l.startswith("liquid balance")][-1].split()
        total, initial = float(line[-3]), float(line[-1].rstrip(")"))
        self.assertRel(total, initial, 1e-13)


class BadInput(ct.DeckTest):
    def err(self, agg, body="run 0\n", pair=None, wet="type 1", liquid=2 * V):
        d = deck(body, agg=agg, wet=wet, liquid=liquid)
        if pair:
            d = d.replace("pair_style granular/capillary\n", pair + "\n").replace(PAIR, "pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity")
        d = d.replace("thermo_style custom step f_agg[1] f_agg[3]\n", "")
        out, _ = ct.run(d, expect_error=True, extra_files={"in.data": data_file(ring(), (0.01,) * 3)})
        return out

    def test_errors(self):
        cases = [
            ("fix agg all agglomerate 0", None, "N = 0"),
            ("fix agg all agglomerate -5", None, "N = -5"),
            ("fix agg all agglomerate abc", None, "abc"),
            ("fix agg all agglomerate", None, "expected"),
            ("fix agg all agglomerate 10 drain maybe", None, "maybe"),
            ("fix agg all agglomerate 10 drain", None, "drain"),
            ("fix agg all agglomerate 10 colour red", None, "colour"),
            ("fix agg all agglomerate 10 breakage all", None, "breakage must be initial, every or net, not 'all'"),
            ("fix agg all agglomerate 10 drain yes breakage", None, "breakage needs"),
            ("fix agg all agglomerate 10", "pair_style granular", "requires pair_style granular/capillary"),
        ]
        for agg, pair, word in cases:
            with self.subTest(agg=agg, pair=pair):
                out = self.err(agg, pair=pair)
                self.assertIn(word, out[out.index("ERROR"):][:400])
        # no pair style at all
        d = deck("run 0\n").replace("pair_style granular/capillary\n", "").replace(PAIR, "")
        d = d.replace("thermo_style custom step f_agg[1] f_agg[3]\n", "")
        out, _ = ct.run(d, expect_error=True, extra_files={"in.data": data_file(ring(), (0.01,) * 3)})
        self.assertIn("requires pair_style granular/capillary or gran/hooke/history/capillary (found none)", out)
        # pair granular/capillary without any capillary term
        d = deck("run 0\n").replace(PAIR, "pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity")
        d = d.replace("thermo_style custom step f_agg[1] f_agg[3]\n", "")
        out, _ = ct.run(d, expect_error=True, extra_files={"in.data": data_file(ring(), (0.01,) * 3)})
        self.assertIn("no pair_coeff of pair granular/capillary has the capillary keyword", out)
        # a group without liquid
        out = self.err("group none id 1 2\nfix agg none agglomerate 10", wet="id 3 4")
        self.assertIn("no wet particle", out)
        # compute agglomerate/contacts
        for body, word in [("compute cc all agglomerate/contacts nofix\nrun 0\n", "nofix"),
                           ("compute cc all agglomerate/contacts liq\nrun 0\n", "not a fix agglomerate"),
                           ("compute cc all agglomerate/contacts agg scale -1\n", "scale"),
                           ("compute cc all agglomerate/contacts agg scale 1 size 2\n", "size"),
                           ("compute cc all agglomerate/contacts\n", "expected")]:
            with self.subTest(body=body):
                out = self.err("fix agg all agglomerate 10", body=body)
                self.assertIn(word, out[out.index("ERROR"):][:400])


if __name__ == "__main__":
    unittest.main()
