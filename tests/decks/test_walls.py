"""Liquid bridges to walls (issue 35): fix wall/gran/capillary (plane walls) and
fix wall/gran/region/capillary (region walls).

- the force of each law against its sphere-plane formula (written out here again from
  doc/fix_wall_gran_capillary.rst), lubrication included, on plane and region walls;
- the rupture distance: a sphere pulled away at constant speed loses its bridge at
  d_rupt of Lian et al., within one step's displacement;
- the work of the capillary force on that pull against the integral of the formula;
- the liquid: paid by the sphere, back to it at rupture less the wall_share, which stays
  on the wall; the balance (output 8 of the bridge store) over a run where wet spheres
  are poured (fix pour, fix capillary/wet) into a wiggling wet container, with a deleted
  atom and an atom lost through the boundary while bridged;
- a restart continues exactly; serial = 2 and 4 ranks, brick and tiled, to the bit, on a
  deck whose spheres touch only walls (each atom's arithmetic is then the same on any
  decomposition); dry = LAMMPS's own fix to the bit;
- every wrong liquid word, and liquid words without a pair style of ours, stop with an
  ERROR that names them.
"""
import math
import os
import unittest

import captest as ct

R = 4e-4
RHO = 2600.0
KN = 1e6
G, THETA, V = 0.073, 20.0, 2e-11
ETA, D0 = 1e-3, 1e-6


# ---- the sphere-plane formulas (doc/fix_wall_gran_capillary.rst), written out again ----
def kap(gamma=G, theta=THETA):
    return 2 * math.pi * gamma * math.cos(math.radians(theta))


def f_richefeu(gap, r=R, vb=V, c=0.9):
    lam = c * math.sqrt(vb / (2 * r))
    return kap() * 2 * r * (1.0 if gap <= 0 else math.exp(-gap / lam))


def f_willett(gap, r=R, vb=V):
    s = 0.5 * max(gap, 0.0) * math.sqrt(2 * r / vb)
    return kap() * 2 * r / (1 + 2.1 * s + 10 * s * s)


def f_rabinovich(gap, r=R, vb=V, gamma=G, theta=THETA):
    h = max(gap, 0.0)
    d = -h + math.sqrt(h * h + vb / (math.pi * r))
    a = math.sqrt(2 * d / r)
    th = math.radians(theta)
    return (4 * math.pi * gamma * r * math.cos(th) / (1 + h / d)
            + 2 * math.pi * gamma * r * math.sin(a) * math.sin(th + a))


def f_lub(gap, vn, r=R):
    return 6 * math.pi * ETA * r * r * vn / (max(gap, 0.0) + D0)


def drupt(vb=V, theta=THETA):
    return (1 + math.radians(theta) / 2) * vb ** (1 / 3)


LIQUID = f"capillary {G} {THETA} volume {V}"
PAIR = (f"pair_style granular/capillary\n"
        f"pair_coeff * * hooke {KN} 0.5 tangential linear_nohistory 1.0 0.3 damping velocity "
        f"capillary {G} {THETA} volume {V}\n")


def one_sphere(wall, z0, liquid=1e-10, extra="", pair=PAIR):
    """One sphere above the plane z = 0 (given by 'wall'), wet with 'liquid'."""
    return ct.sphere_box("-0.004 0.004 -0.004 0.004 -0.001 0.004") + f"""\
create_atoms 1 single 0 0 {z0:.17g}
set atom 1 diameter {2*R:.17g} density {RHO}
fix liq all property/atom d_liquid ghost yes
set atom 1 d_liquid {liquid:.17g}
neighbor 1e-4 bin
{pair}
{wall}
compute pl all property/atom d_liquid
variable l1 equal C_pl[1]
variable gap equal z[1]-{R:.17g}
# the last step of every run evaluates the compute, so that it is current after the run
# (LAMMPS 2021 refuses a compute between runs otherwise)
thermo_style custom step v_l1
timestep 1e-7
{extra}
"""


PLANE = "fix w all wall/gran/capillary hooke {kn} 0 0 0 0.5 0 zplane 0 NULL {liq}"
REGION = ("region floor plane 0 0 0 0 0 1 side in\n"
          "fix w all wall/gran/region/capillary hooke {kn} 0 0 0 0.5 0 region floor {liq}")


def wall(kind, liq=LIQUID, kn=KN):
    return (PLANE if kind == "plane" else REGION).format(kn=kn, liq=liq)


def at_gaps(gaps, vz=0.0):
    """First in contact (the bridge forms), then at each gap; prints fz and the bridges."""
    cmds = f"set atom 1 z {R - 1e-7:.17g}\nrun 0 post no\n"
    for g in gaps:
        cmds += (f"set atom 1 z {R + g:.17g} vz {vz:.17g}\nrun 0 post no\n"
                 f'print "CAP f {g:.17g} $(fz[1]:%.17g) $(f_w[1]) $(f_w[2]:%.17g)"\n')
    return cmds


class ForceFormula(ct.DeckTest):
    """The force on a sphere held at gap h from the wall against the formula."""
    GAPS = [1e-7, 5e-6, 2e-5, 6e-5, 1.2e-4, 0.95 * drupt()]

    def check(self, kind, model, formula):
        liq = LIQUID + (f" model {model}" if model else "")
        out, _ = ct.run(one_sphere(wall(kind, liq), R, extra=at_gaps(self.GAPS)))
        rows = ct.values(out, "f")
        self.assertEqual(len(rows), len(self.GAPS))
        for g, fz, nb, vol in rows:
            self.assertEqual(nb, 1.0, f"gap {g}: no bridge")
            self.assertEqual(vol, V)
            self.assertRel(-fz, formula(g), 1e-12, f"{kind} {model} gap {g}")

    def test_richefeu_plane(self):
        self.check("plane", "", f_richefeu)

    def test_willett_plane(self):
        self.check("plane", "willett", f_willett)

    def test_rabinovich_plane(self):
        self.check("plane", "rabinovich", f_rabinovich)

    def test_richefeu_region(self):
        self.check("region", "", f_richefeu)

    def test_willett_region(self):
        self.check("region", "willett", f_willett)

    def test_lubrication(self):
        """approaching at 0.01 m/s: the capillary pull and Reynolds' 6 pi eta R^2 v / h"""
        vz = -0.01
        liq = LIQUID + f" lubrication {ETA} {D0}"
        for kind in ("plane", "region"):
            with self.subTest(kind=kind):
                out, _ = ct.run(one_sphere(wall(kind, liq), R, extra=at_gaps(self.GAPS, vz)))
                for g, fz, nb, vol in ct.values(out, "f"):
                    self.assertEqual(nb, 1.0)
                    expect = -f_richefeu(g) + f_lub(g, -vz)
                    self.assertRel(fz, expect, 1e-12, f"{kind} gap {g}")

    def test_zcylinder(self):
        """fix wall/gran zcylinder (LAMMPS 2021; 2026 removed it for wall/gran/region, and
        says so): a sphere inside the cylinder at gap h from it, pulled outwards along x"""
        rc = 3e-3
        cyl = f"fix w all wall/gran/capillary hooke {KN} 0 0 0 0.5 0 zcylinder {rc} {LIQUID}"
        cmds = f"set atom 1 x {rc - R + 1e-7:.17g} z 0.002\nrun 0 post no\n"
        for g in self.GAPS:
            cmds += (f"set atom 1 x {rc - R - g:.17g}\nrun 0 post no\n"
                     f'print "CAP f {g:.17g} $(fx[1]:%.17g) $(f_w[1])"\n')
        deck = one_sphere(cyl, 0.002, extra=cmds).replace("boundary f f f", "boundary f f f")
        if ct.LAMMPS_YEAR >= 2023:
            out, _ = ct.run(deck, expect_error=True)
            self.assertIn("zcylinder keyword has been removed", out)
            return
        out, _ = ct.run(deck)
        rows = ct.values(out, "f")
        self.assertEqual(len(rows), len(self.GAPS))
        for g, fx, nb in rows:
            self.assertEqual(nb, 1.0)
            self.assertRel(fx, f_richefeu(g), 1e-12, f"zcylinder gap {g}")

    def test_beyond_rupture_no_force(self):
        g = 1.01 * drupt()
        out, _ = ct.run(one_sphere(wall("plane"), R, extra=at_gaps([g])))
        (_, fz, nb, _), = ct.values(out, "f")
        self.assertEqual(nb, 0.0)
        self.assertEqual(fz, 0.0)

    def test_dry_sphere_no_bridge(self):
        out, _ = ct.run(one_sphere(wall("plane"), R, liquid=0.0, extra=at_gaps([1e-6])))
        (_, fz, nb, _), = ct.values(out, "f")
        self.assertEqual(nb, 0.0)
        self.assertEqual(fz, 0.0)


def pull(kind, vz, share=0.0, liquid=1e-10):
    """The sphere starts 1e-7 into the wall and is pulled away at vz (fix move)."""
    liq = LIQUID + (f" wall_share {share}" if share else "")
    extra = f"""
variable nb equal f_w[1]
variable tot equal f_CAPILLARY_BRIDGES[8]
run 0 post no
print "CAP start $(v_l1:%.17g) $(f_w[1]) $(v_tot:%.17g)"
fix mv all move linear 0 0 {vz:.17g}
fix pr all print 1 "CAP s $(step) $(v_gap:%.17g) $(v_nb) $(f_w[6]:%.17g)" screen yes
run {int(1.2 * drupt() / (vz * 1e-7)) + 10}
print "CAP end $(v_l1:%.17g) $(f_w[1]) $(f_w[3]:%.17g) $(v_tot:%.17g) $(f_w[5]) $(f_w[6]:%.17g)"
"""
    return one_sphere(wall(kind, liq), R - 1e-7, liquid=liquid, extra=extra)


class Rupture(ct.DeckTest):
    def test_rupture_distance(self):
        """the bridge ends at the first step whose gap exceeds d_rupt"""
        vz = 0.1
        step = vz * 1e-7
        for kind in ("plane", "region"):
            with self.subTest(kind=kind):
                out, _ = ct.run(pull(kind, vz))
                rows = ct.values(out, "s")
                last = max(r[1] for r in rows if r[2] == 1.0)
                first_gone = min(r[1] for r in rows if r[2] == 0.0)
                self.assertLessEqual(last, drupt())
                self.assertGreater(first_gone, drupt())
                self.assertLessEqual(first_gone - drupt(), step * 1.0001)

    def test_work_of_the_pull(self):
        """f_w[6] = the work of the capillary force from contact to rupture =
        -(kappa 2R 1e-7 + int_0^d_rupt F(g) dg), Richefeu: F0 lambda (1 - exp(-d/lambda))"""
        out, _ = ct.run(pull("plane", 0.1))
        end = ct.values(out, "end")[0]
        lam = 0.9 * math.sqrt(V / (2 * R))
        f0 = kap() * 2 * R
        expect = -(f0 * 1e-7 + f0 * lam * (1 - math.exp(-drupt() / lam)))
        # the last step's force is counted over the whole step: one step's work at d_rupt
        self.assertRel(end[5], expect, 1e-4)

    def test_liquid_back_and_wall_share(self):
        L = 1e-10
        for share in (0.0, 0.25):
            with self.subTest(share=share):
                out, _ = ct.run(pull("plane", 0.1, share=share, liquid=L))
                start = ct.values(out, "start")[0]
                end = ct.values(out, "end")[0]
                self.assertEqual(start[1], 1.0)
                self.assertRel(start[0], L - V, 1e-15, "the sphere pays the whole bridge")
                self.assertEqual(end[1], 0.0)
                self.assertEqual(end[4], 1.0, "one rupture")
                self.assertRel(end[0], L - share * V, 1e-14, "the sphere's liquid back")
                if share:
                    self.assertRel(end[2], share * V, 1e-14, "the wall's share")
                else:
                    self.assertEqual(end[2], 0.0)
                self.assertRel(end[3], start[2], 1e-15, "output 8")
                self.assertRel(end[3], L, 1e-15, "output 8 = the liquid given")

    def test_film_volume(self):
        L = 1e-10
        liq = f"capillary {G} {THETA} volume film 0.1"
        out, _ = ct.run(one_sphere(wall("plane", liq), R - 1e-7, liquid=L,
                                   extra='run 0 post no\nprint "CAP v $(f_w[2]:%.17g) '
                                         '$(v_l1:%.17g)"\n'))
        vol, left = ct.values(out, "v")[0]
        self.assertRel(vol, 0.1 * L, 1e-15)
        self.assertRel(left, 0.9 * L, 1e-14)


# ---- many spheres: balance, restart, decompositions, dry ------------------------------
def container(kind_liquid=True, pour=False, extra="", nsteps=3000, dump="", tiled=False,
              region_wet=True, pre_run="", wiggle=True, marked=False):
    """A box of 8 x 8 mm with a zplane floor (wall/gran/capillary, wiggling) and a
    rotating cylinder (wall/gran/region/capillary); 12 spheres on a ring near the
    cylinder, 30 degrees apart, each thrown at it and at the floor: they touch only
    walls.  kind_liquid: True wet fixes, False our fixes without liquid words, None
    LAMMPS's own fixes."""
    liq_plane = f"{LIQUID} lubrication {ETA} {D0} wall_share 0.3" if kind_liquid else ""
    liq_region = (f"{LIQUID} model willett lubrication {ETA} {D0}"
                  if (kind_liquid and region_wet) else "")
    sp = f"capillary {G} {THETA} volume {V}" if kind_liquid else ""
    fp = "fix w all wall/gran/capillary" if kind_liquid is not None else "fix w all wall/gran"
    fr = ("fix c all wall/gran/region/capillary" if kind_liquid is not None
          else "fix c all wall/gran/region")
    atoms = ""
    for k in range(12):
        a = 2 * math.pi * k / 12
        atoms += (f"create_atoms 1 single {3.3e-3*math.cos(a):.17g} {3.3e-3*math.sin(a):.17g} "
                  f"{0.45e-3 + 0.05e-3 * (k % 4):.17g}\n")
    pour_cmds = ""
    if pour:
        pour_cmds = ("region src cylinder z 0 0 1.5e-3 2.5e-3 3.5e-3\n"
                     "fix wet all capillary/wet 1e-10\n"
                     f"fix ins all pour 10 1 4767 region src diam one {2*R} dens {RHO} {RHO} "
                     "vel 0 0 0 0 -2\n")
    wig = "wiggle z 2e-5 2e-4" if wiggle else ""
    deck = ct.sphere_box("-0.004 0.004 -0.004 0.004 0 0.004",
                         comm="comm_style tiled" if tiled else "") + f"""\
{atoms}
set group all diameter {2*R:.17g} density {RHO}
fix liq all property/atom d_liquid ghost yes
set group all d_liquid 1e-10
variable rr atom sqrt(x*x+y*y)
variable vxx atom 0.3*(1+0.5*(id%3))*x/v_rr
variable vyy atom 0.3*(1+0.5*(id%3))*y/v_rr
variable vzz atom -0.1*(1+(id%4))
velocity all set v_vxx v_vyy v_vzz
neighbor 1e-4 bin
pair_style granular/capillary
pair_coeff * * hooke {KN} 0.5 tangential linear_nohistory 1.0 0.3 damping velocity {sp}
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
WALLS
{fp} hooke/history {KN} {KN*2/7} 0.2 0.1 0.5 1 zplane 0 NULL {wig} {liq_plane}
variable th equal 20*step*dt
region drum cylinder z 0 0 3.8e-3 -1 1 side in rotate v_th 0 0 0 0 0 1
{fr} hooke/history {KN} {KN*2/7} 0.2 0.1 0.5 1 region drum {liq_region}
{pour_cmds}
SLLAW
timestep 2e-7
{extra}
{dump}
{pre_run}
run {nsteps}
"""
    return deck if marked else strip_marks(deck)


def walls_block(deck):
    """the wall commands of a container deck (for the deck read from a restart file)"""
    return deck.split("WALLS\n")[1].split("SLLAW\n")[0]


def strip_marks(deck):
    return deck.replace("WALLS\n", "").replace("SLLAW\n", "")


STATS = """
variable tot equal f_CAPILLARY_BRIDGES[8]
variable added equal f_CAPILLARY_BRIDGES[11]
variable removed equal f_CAPILLARY_BRIDGES[9]
thermo_style custom step atoms v_tot
thermo 500
fix pr all print 250 "CAP b $(step) $(atoms) $(v_tot:%.17g) $(v_added:%.17g) $(v_removed:%.17g) $(f_w[1]) $(f_w[3]:%.17g) $(f_w[4]) $(f_w[5]) $(f_c[1]) $(f_c[4]) $(f_c[5])" screen yes
"""

DUMP = ("dump d all custom 3000 dump.end id x y z vx vy vz fx fy fz omegax omegay omegaz\n"
        "dump_modify d sort id format float %.17g\n")


class Balance(ct.DeckTest):
    def test_output_8_over_a_pour(self):
        """bridges + free + drained + removed + wall bridges + wall liquid, less what
        fix capillary/wet gave new atoms, stays what it was"""
        out, _ = ct.run(container(pour=True, extra=STATS, nsteps=6000))
        rows = ct.values(out, "b")
        first = rows[0]
        self.assertGreater(rows[-1][1], first[1] - 1, "fix pour inserted nothing")
        base = first[2] - first[3]
        for r in rows:
            self.assertRel(r[2] - r[3], base, 1e-12, f"step {r[0]}")
        last = rows[-1]
        self.assertGreater(last[7], 0, "no wall bridge formed on the floor: test vacuous")
        self.assertGreater(last[8], 0, "no wall bridge ruptured on the floor: test vacuous")
        self.assertGreater(last[6], 0, "no liquid on the wall: test vacuous")
        self.assertGreater(last[10], 0, "no wall bridge formed on the drum: test vacuous")
        self.assertGreater(last[3], 0, "fix capillary/wet gave nothing")

    def removed_with_its_bridge(self, setup, remove):
        """a sphere of liquid L bridged to the floor, then REMOVE takes it out: the removed
        liquid (output 9) is its free liquid and its bridge's, and the balance (output 8)
        holds; returns the rows before and after"""
        L = 1e-10
        extra = (setup +
                 'variable tot equal f_CAPILLARY_BRIDGES[8]\n'
                 'variable removed equal f_CAPILLARY_BRIDGES[9]\n'
                 'run 0 post no\n'
                 'print "CAP pre $(f_w[1]) $(v_tot:%.17g) $(v_removed:%.17g)"\n' + remove)
        out, _ = ct.run(one_sphere(wall("plane"), R - 1e-7, liquid=L, extra=extra))
        pre, post = ct.values(out, "pre")[0], ct.values(out, "post")[0]
        self.assertEqual(pre[0], 1.0, "not bridged: test vacuous")
        self.assertRel(post[2], L, 1e-15, "the removed liquid is the free liquid and the bridge's")
        self.assertRel(post[1], pre[1], 1e-15)
        return pre, post

    def test_deleted_while_bridged(self):
        """a sphere deleted while bridged to the wall takes its bridge's liquid out the way
        it takes its free liquid: counted as removed (output 9); the balance holds"""
        # a second, dry sphere stays: 'delete_atoms group all' empties the box without
        # closing each slot (LAMMPS's shortcut), a case of the bridge store of its own
        _, post = self.removed_with_its_bridge(
            'create_atoms 1 single 0.002 0.002 0.002\n'
            f'set atom 2 diameter {2*R} density {RHO}\n'
            'group gone id 1\n',
            'delete_atoms group gone compress no\n'
            'print "CAP post $(atoms) $(v_tot:%.17g) $(v_removed:%.17g)"\n')
        self.assertEqual(post[0], 1.0)

    def test_lost_through_the_boundary_while_bridged(self):
        """a sphere sliding along the wall out through a non-periodic boundary while
        bridged: lost with its bridge's liquid, counted as removed"""
        _, post = self.removed_with_its_bridge(
            'thermo_modify lost ignore\n',
            'fix mv all move linear 20 0 0\n'
            'run 3000\n'
            'print "CAP post $(atoms) $(v_tot:%.17g) $(v_removed:%.17g) $(f_w[5])"\n')
        self.assertEqual(post[0], 0.0, "the sphere was not lost")
        self.assertEqual(post[3], 0.0, "the bridge ruptured before the sphere left")


class Restart(ct.DeckTest):
    def test_continues_exactly(self):
        """run 2N = run N, write_restart, read_restart, run N: the same bits of x, v, f,
        omega and of the wall fixes' outputs.  The floor does not wiggle here: LAMMPS's
        fix wall/gran restarts its wiggle phase when it is defined again (time_origin),
        which is LAMMPS's behaviour, not ours; the drum turns (its region's motion is
        in the restart file)."""
        N = 1500
        out_w = ('print "CAP w $(f_w[1]) $(f_w[2]:%.17g) $(f_w[3]:%.17g) $(f_w[4]) $(f_w[5]) '
                 '$(f_w[6]:%.17g) $(f_w[7]:%.17g) $(f_c[1]) $(f_c[2]:%.17g) $(f_c[4]) '
                 '$(f_CAPILLARY_BRIDGES[8]:%.17g)"\n')
        dump = DUMP.replace("3000", str(2 * N))
        # the reference is two runs of N: a set-up at N recomputes the forces, and forces
        # that depend on velocities (LAMMPS's damping, the lubrication) then see v(N)
        # instead of v(N - 1/2), in LAMMPS's own fixes and pairs as in ours
        ref, w1 = ct.run(container(nsteps=N, dump=dump, wiggle=False) + f"run {N}\n" + out_w)
        first, w2 = ct.run(container(nsteps=N, wiggle=False) + "write_restart wall.restart\n"
                           + out_w)
        f = ct.values(first, "w")[0]
        self.assertGreater(f[0], 0, "no floor bridge at the restart: test vacuous")
        self.assertGreater(f[9], 0, "no drum bridge formed before the restart: test vacuous")
        walls = walls_block(container(nsteps=0, wiggle=False, marked=True))
        deck2 = ct.header() + f"""
read_restart {os.path.join(w2, 'wall.restart')}
fix liq all property/atom d_liquid ghost yes
neighbor 1e-4 bin
comm_modify vel yes
pair_style granular/capillary
pair_coeff * * hooke {KN} 0.5 tangential linear_nohistory 1.0 0.3 damping velocity capillary {G} {THETA} volume {V}
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
{walls}
timestep 2e-7
{dump}
run {N}
""" + out_w
        out2, w3 = ct.run(deck2)
        self.assertEqual(ct.values(out2, "w"), ct.values(ref, "w"))
        with open(os.path.join(w1, "dump.end")) as a, open(os.path.join(w3, "dump.end")) as b:
            sa = a.read().split("ITEM: ATOMS")[-1]
            sb = b.read().split("ITEM: ATOMS")[-1]
        self.assertEqual(sa, sb)


class Decompositions(ct.DeckTest):
    def test_serial_equals_mpi_brick_and_tiled(self):
        """spheres that touch only walls: each atom's arithmetic is its own, so 1, 2 and 4
        ranks, brick and tiled, give the same bits"""
        out = 'print "CAP w $(f_w[1]) $(f_w[2]:%.17g) $(f_w[3]:%.17g) $(f_w[4]) $(f_w[5]) $(f_w[6]:%.17g) $(f_c[1]) $(f_c[4]) $(f_c[5]) $(f_CAPILLARY_BRIDGES[8]:%.17g)"\n'
        ref, w1 = ct.run(container(dump=DUMP) + out)
        wref = ct.values(ref, "w")[0]
        self.assertGreater(wref[3] * wref[4] * wref[7], 0, "no wall event: test vacuous")
        dref = open(os.path.join(w1, "dump.end")).read().split("ITEM: ATOMS")[-1]
        for npr in (2, 4):
            for tiled in (False, True):
                with self.subTest(nprocs=npr, tiled=tiled):
                    o, w = ct.run(container(dump=DUMP, tiled=tiled) + out, nprocs=npr)
                    self.assertIn(f"with {npr} MPI tasks", o)
                    w_ = ct.values(o, "w")[0]
                    # counts exactly; sums over ranks (liquid, work) to round-off
                    for k in (0, 3, 4, 6, 7, 8):
                        self.assertEqual(w_[k], wref[k], f"output {k}")
                    for k in (1, 2, 5, 9):
                        self.assertRel(w_[k], wref[k], 1e-13, f"output {k}")
                    d = open(os.path.join(w, "dump.end")).read().split("ITEM: ATOMS")[-1]
                    self.assertEqual(d, dref)


class Dry(ct.DeckTest):
    def test_dry_equals_lammps(self):
        """without liquid words both fixes are LAMMPS's own, bit for bit (x, v, f, omega)"""
        dumps = []
        for kind in (None, False):
            out, w = ct.run(container(kind_liquid=kind, dump=DUMP))
            dumps.append(open(os.path.join(w, "dump.end")).read())
        self.assertEqual(dumps[0], dumps[1])

    def test_liquid_words_on_one_fix_leave_the_other_dry(self):
        """wet floor, dry drum: the drum fix adds nothing (no vector, no bridges)"""
        out, _ = ct.run(container(region_wet=False, nsteps=500) + 'print "CAP w $(f_w[4])"\n')
        self.assertGreater(ct.values(out, "w")[0][0], 0)


def give_deck(give, ndry, share=0.5):
    """sphere 1 (wet) bridged to the floor and pulled off it: the wall keeps share V;
    spheres 2.. (dry) rest on the floor far from it and ask the wall for liquid"""
    liq = LIQUID + f" wall_share {share} wall_give {give:.17g}"
    atoms = "".join(f"create_atoms 1 single {-3e-3 + 1.5e-3 * k:.17g} 3e-3 {R - 1e-7:.17g}\n"
                    f"set atom {k + 2} diameter {2*R:.17g} density {RHO}\n"
                    f"set atom {k + 2} d_liquid 0\n" for k in range(ndry))
    extra = (atoms + "group one id 1\n"
             "variable tot equal f_CAPILLARY_BRIDGES[8]\n"
             "run 0 post no\n"
             'print "CAP start $(f_w[1]) $(f_w[3]:%.17g) $(v_tot:%.17g)"\n'
             "fix mv one move linear 0 0 0.1\n"
             f"run {int(1.2 * drupt() / 1e-8) + 10}\n"
             "compute lq all property/atom d_liquid\n"
             "dump dq all custom 1 liq.dump id c_lq\n"
             "dump_modify dq sort id format float %.17g\n"
             "run 1\n"
             'print "CAP end $(f_w[1]) $(f_w[3]:%.17g) $(v_tot:%.17g) $(f_w[5]) $(f_w[8])"\n')
    return one_sphere(wall("plane", liq), R - 1e-7, liquid=1e-10, extra=extra)


class WallGive(ct.DeckTest):
    """wall_give Vg: dry spheres on a wall that holds liquid W receive Vg each, or W / n
    each when the n requests of a step exceed W; the balance holds; 2 ranks give the
    same outcome"""

    def run_give(self, give, ndry, nprocs=1):
        out, wd = ct.run(give_deck(give, ndry), nprocs=nprocs)
        start, end = ct.values(out, "start")[0], ct.values(out, "end")[0]
        _, d = ct.read_dump(os.path.join(wd, "liq.dump"))
        return start, end, d

    def test_enough_on_the_wall(self):
        start, end, d = self.run_give(0.2 * V, 2)
        self.assertEqual(end[3], 1.0, "sphere 1's bridge did not rupture")
        self.assertEqual(end[4], 2.0, "two spheres given liquid")
        for k in (2, 3):
            self.assertRel(d[k][0], 0.2 * V, 1e-14, f"sphere {k}")
        self.assertRel(end[1], 0.5 * V - 2 * 0.2 * V, 1e-12, "what the wall keeps")
        self.assertRel(end[2], start[2], 1e-14, "output 8")

    def test_short_wall_scales_every_request(self):
        start, end, d = self.run_give(V, 2)
        for k in (2, 3):
            self.assertRel(d[k][0], 0.25 * V, 1e-14, f"sphere {k}: half of the wall's 0.5 V")
        self.assertLessEqual(abs(end[1]), 1e-15 * V)
        self.assertRel(end[2], start[2], 1e-14, "output 8")

    def test_two_ranks_the_same(self):
        s1, e1, d1 = self.run_give(V, 3)
        s2, e2, d2 = self.run_give(V, 3, nprocs=2)
        self.assertEqual(sorted(d1), sorted(d2))
        for k in d1:
            self.assertRel(d2[k][0], d1[k][0], 1e-14, f"sphere {k}")
        self.assertEqual(e1[4], e2[4])

    def test_off_by_default(self):
        deck = give_deck(0.2 * V, 2).replace(f" wall_give {0.2 * V:.17g}", "")
        out, wd = ct.run(deck)
        _, d = ct.read_dump(os.path.join(wd, "liq.dump"))
        self.assertEqual(d[2][0], 0.0)
        self.assertEqual(d[3][0], 0.0)


def cluster_on_floor(wet_wall, extra=""):
    """a 2 x 2 cluster of touching wet spheres on a zplane floor (every member touches the
    wall) and a wet sphere on the floor away from it; no time integration"""
    liq = f" {LIQUID}" if wet_wall else ""
    atoms = ""
    for k, (x, y) in enumerate([(0, 0), (2 * R - 1e-7, 0), (0, 2 * R - 1e-7),
                                (2 * R - 1e-7, 2 * R - 1e-7), (2.5e-3, 2.5e-3)]):
        atoms += f"create_atoms 1 single {x:.17g} {y:.17g} {R - 1e-7:.17g}\n"
    return ct.sphere_box("-0.004 0.004 -0.004 0.004 -0.001 0.004") + f"""\
{atoms}
set group all diameter {2*R:.17g} density {RHO}
fix liq all property/atom d_liquid ghost yes
set group all d_liquid 1e-10
neighbor 1e-4 bin
{PAIR}
fix w all wall/gran/capillary hooke {KN} 0 0 0 0.5 0 zplane 0 NULL{liq}
fix agg all agglomerate 1
variable tot equal f_CAPILLARY_BRIDGES[8]
variable drained equal f_CAPILLARY_BRIDGES[7]
timestep 1e-7
run 5
print "CAP agg $(f_agg[1]) $(f_agg[2]) $(f_agg[3]) $(f_agg[4]) $(f_agg[5]) $(f_agg[6]) $(f_agg[7]) $(f_agg[13]:%.17g) $(f_agg[17]) $(f_agg[18]:%.17g)"
print "CAP liq $(v_tot:%.17g) $(v_drained:%.17g)"
{extra}
"""


class Agglomerate(ct.DeckTest):
    def test_wall_is_no_member_and_drained_with_the_atom(self):
        """members on a wet floor: the agglomerate's outputs (members, bonds, lost,
        drained, clusters, V_0) are those of the dry floor; the sphere outside it is
        drained with its wall bridge (its free liquid and the bridge's, counted drained)"""
        wet, _ = ct.run(cluster_on_floor(True, 'print "CAP w $(f_w[1]) $(f_w[4])"\n'))
        dry, _ = ct.run(cluster_on_floor(False))
        aw, ad = ct.values(wet, "agg")[0], ct.values(dry, "agg")[0]
        w = ct.values(wet, "w")[0]
        self.assertEqual(w[1], 5.0, "every sphere formed a wall bridge: the test's premise")
        self.assertEqual(w[0], 4.0, "the drained sphere kept its wall bridge")
        self.assertEqual(aw[0], 4.0)
        self.assertEqual(aw[:7], ad[:7])
        self.assertEqual(aw[8], ad[8])
        self.assertRel(aw[7], 1e-10, 1e-14, "the outside sphere's liquid drained, bridge included")
        self.assertRel(aw[7], ad[7], 1e-14)
        self.assertRel(aw[9], ad[9], 1e-14, "V_0: all the liquid, the wall bridges' too")
        lw = ct.values(wet, "liq")[0]
        self.assertRel(lw[0], 5e-10, 1e-14, "output 8 after the drainage")


class LocalRows(ct.DeckTest):
    def test_dump_local_of_the_wall_bridges(self):
        """dump local of the fix's local array: one row per wall bridge, its gap, volume
        and force those of the formula"""
        extra = ("dump dl all local 1 wall.local f_w[1] f_w[2] f_w[3] f_w[4] f_w[5]\n"
                 "dump_modify dl format float %.17g\n" + at_gaps([2e-5]) +
                 # a dump writes once per step: one step more (no integration) for the gap
                 "run 1 post no\n")
        out, wd = ct.run(one_sphere(wall("plane", LIQUID + f" lubrication {ETA} {D0}"), R,
                                    extra=extra))
        with open(os.path.join(wd, "wall.local")) as f:
            lines = f.read().splitlines()
        k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES"))
        rows = [[float(x) for x in l.split()] for l in lines[k + 1:]]
        self.assertEqual(len(rows), 1)
        tag, gap, vol, fc, fl = rows[0]
        self.assertEqual(tag, 1.0)
        self.assertRel(gap, 2e-5, 1e-9)
        self.assertEqual(vol, V)
        self.assertRel(fc, f_richefeu(gap), 1e-12)
        self.assertEqual(fl, 0.0)


class Errors(ct.DeckTest):
    def err(self, liq, expect, pair=PAIR):
        out, _ = ct.run(one_sphere(wall("plane", liq), R, pair=pair, extra="run 0 post no\n"),
                        expect_error=True)
        self.assertIn(expect, out)

    def test_bad_words(self):
        cases = [
            (f"capillary {G}", "keyword capillary needs"),
            (f"capillary x {THETA} volume {V}", "'x' is not a number"),
            (f"capillary {G} 95 volume {V}", "contact angle 95"),
            (f"capillary {G} {THETA}", "need the bridge volume"),
            (f"capillary {G} {THETA} volume -1", "bridge volume -1"),
            (f"capillary {G} {THETA} volume film 2", "volume film 2"),
            (f"capillary {G} {THETA} volume {V} model foo", "unknown capillary model foo"),
            (f"capillary {G} {THETA} volume {V} model young-laplace", "young-laplace"),
            (f"capillary {G} {THETA} volume {V} lubrication 1e-3", "keyword lubrication needs"),
            (f"capillary {G} {THETA} volume {V} lubrication 1e-3 0", "delta0 0"),
            (f"capillary {G} {THETA} volume {V} decay 0", "decay prefactor 0"),
            (f"capillary {G} {THETA} volume {V} wall_share", "wall_share needs"),
            (f"capillary {G} {THETA} volume {V} wall_share 1.5", "wall_share 1.5"),
            (f"capillary {G} {THETA} volume {V} wall_share q", "wall_share 'q'"),
            (f"capillary {G} {THETA} volume {V} wall_give", "wall_give needs"),
            (f"capillary {G} {THETA} volume {V} wall_give 0", "wall_give 0"),
            (f"capillary {G} {THETA} volume {V} wall_give z", "wall_give 'z'"),
            (f"capillary {G} {THETA} volume {V} migration radii", "'migration'"),
            (f"capillary {G} {THETA} volume {V} bogus 3", "unknown liquid keyword 'bogus'"),
        ]
        for liq, expect in cases:
            with self.subTest(words=liq):
                self.err(liq, expect)

    def test_every_message_names_the_fix(self):
        self.err(f"capillary {G} {THETA} volume {V} bogus 3", "fix wall/gran/capillary:")

    def test_no_pair_of_ours(self):
        pair = "pair_style granular\npair_coeff * * hooke 1e6 0.5 tangential linear_nohistory 1.0 0.3"
        self.err(LIQUID, "requires pair_style granular/capillary", pair=pair)

    def test_pair_without_capillary(self):
        pair = ("pair_style granular/capillary\n"
                "pair_coeff * * hooke 1e6 0.5 tangential linear_nohistory 1.0 0.3")
        self.err(LIQUID, "requires a pair_coeff with 'capillary'", pair=pair)

    def test_region_fix_bad_word(self):
        out, _ = ct.run(one_sphere(wall("region", LIQUID + " wall_share 2"), R,
                                   extra="run 0 post no\n"), expect_error=True)
        self.assertIn("fix wall/gran/region/capillary: wall_share 2", out)


if __name__ == "__main__":
    unittest.main()
