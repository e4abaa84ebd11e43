"""The compiled contact kernel of granular/capillary (issue 32) gives the forces, torques
and contact history of LAMMPS's own GranularModel path ('kernel lammps') bit for bit,
for every sub-model combination it covers, from identical states: a restart of a dense,
jittered packing with overlaps, velocities, spins and tangential history, beside
fix wall/gran, with dry and wet type pairs; on 1, 2 and 4 ranks, newton on and off,
through single() (compute pair/local) and across a restart.  On a LAMMPS version the
kernel does not follow, and for combinations it does not cover, the log says LAMMPS's
path runs (and the results are then trivially the same)."""
import glob
import os
import re
import unittest

import captest as ct

# sub-model combinations of the kernel (doc/speed-accuracy.md), as pair_coeff words
COVERED = {
    "hooke_massvel_linhist": "hooke 200000 50 damping mass_velocity tangential linear_history 57142.857 0 0.5",
    "hooke_vel_linhist_limit": "hooke 200000 30 damping velocity tangential linear_history 50000 0.5 0.5 limit_damping",
    "hooke_vel_nohist": "hooke 200000 30 damping velocity tangential linear_nohistory 0.5 0.4",
    "hooke_visco_mindlin": "hooke 200000 30 damping viscoelastic tangential mindlin 80000 0.5 0.5",
    "hooke_cor_linhist": "hooke 200000 0.7 damping coeff_restitution tangential linear_history 50000 1.0 0.5",
    "hertzmat_visco_mindlin": "hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.5",
    "hertzmat_tsuji_linhist": "hertz/material 1e6 0.6 0.3 damping tsuji tangential linear_history 100000 1.0 0.4",
    "hertz_massvel_nohist": "hertz 1e6 40 damping mass_velocity tangential linear_nohistory 0.4 0.5",
    "dmt_massvel_mindlin": "dmt 1e6 30 0.3 20 damping mass_velocity tangential mindlin NULL 0.5 0.5",
    "dmt_visco_linhist": "dmt 1e6 0.3 0.3 20 damping viscoelastic tangential linear_history 100000 0.5 0.5",
}
# rolling sds and twisting marshall / sds on top of them (the rolling friction 0.1 and
# twisting friction 0.05 are small enough that both springs slip at some contacts)
ROLL = " rolling sds 20000 50 0.1"
TWIST_SDS = " twisting sds 2000 5 0.05"
TWIST_M = " twisting marshall"
ROLLTWIST = {
    "hooke_massvel_linhist_roll": COVERED["hooke_massvel_linhist"] + ROLL,
    "hooke_massvel_linhist_twmarshall": COVERED["hooke_massvel_linhist"] + TWIST_M,
    "hooke_massvel_linhist_twsds": COVERED["hooke_massvel_linhist"] + TWIST_SDS,
    "hooke_massvel_linhist_roll_twsds": COVERED["hooke_massvel_linhist"] + ROLL + TWIST_SDS,
    "hooke_visco_mindlin_roll_twmarshall": COVERED["hooke_visco_mindlin"] + ROLL + TWIST_M,
    # (not marshall: linear_nohistory has no tangential stiffness for its twisting spring)
    "hooke_vel_nohist_roll_twsds": COVERED["hooke_vel_nohist"] + ROLL + TWIST_SDS,
    "hooke_vel_linhist_limit_roll_twsds": COVERED["hooke_vel_linhist_limit"] + ROLL + TWIST_SDS,
    "hertzmat_visco_mindlin_roll": COVERED["hertzmat_visco_mindlin"] + ROLL,
    "hertzmat_visco_mindlin_twmarshall": COVERED["hertzmat_visco_mindlin"] + TWIST_M,
    "hertzmat_visco_mindlin_twsds": COVERED["hertzmat_visco_mindlin"] + TWIST_SDS,
    "hertzmat_visco_mindlin_roll_twmarshall": COVERED["hertzmat_visco_mindlin"] + ROLL + TWIST_M,
    "hertzmat_tsuji_linhist_roll_twsds": COVERED["hertzmat_tsuji_linhist"] + ROLL + TWIST_SDS,
    "dmt_massvel_mindlin_roll_twsds": COVERED["dmt_massvel_mindlin"] + ROLL + TWIST_SDS,
}
# one type pair per kernel: 1-1, 2-2 and 1-2 each with another combination
MIXED = [
    "1 1 hooke 200000 50 damping mass_velocity tangential linear_history 57142.857 0 0.5",
    "2 2 hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.5",
    "1 2 hooke 150000 20 damping velocity tangential linear_history 40000 0.5 0.5",
]
# covered and uncovered type pairs in one deck: 1-1 and 1-2 by two kernels, 2-2 (wet)
# by LAMMPS's model (mindlin_rescale: 4 history values, against 3 + 3 + 3 for the
# others, so the layout of the history is LAMMPS's mixed one)
MIXED_LMP = [
    "1 1 " + COVERED["hooke_massvel_linhist"] + ROLL + TWIST_M,
    "2 2 hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin_rescale NULL 1.0 0.5",
    "1 2 hooke 150000 20 damping velocity tangential linear_history 40000 0.5 0.5" + TWIST_SDS,
]
# a cohesive model beyond contact (jkr, LAMMPS's) for 1-2 between two kernels
MIXED_JKR = [
    "1 1 " + COVERED["hooke_massvel_linhist"],
    "2 2 hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.5" + ROLL,
    "1 2 jkr 1e6 50 0.3 2 damping viscoelastic tangential mindlin NULL 1.0 0.5",
]
# hertz/material of two materials: the 1-2 pair from LAMMPS's mixing
MIXING = [
    "1 1 hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.5",
    "2 2 hertz/material 4e6 0.3 0.25 damping viscoelastic tangential mindlin NULL 1.0 0.5",
]
# combinations left to LAMMPS's path
UNCOVERED = {
    "mindlin_rescale_rolling": "hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin_rescale NULL 1.0 0.5" + ROLL,
    "mindlin_rescale": "hertz/material 1e6 0.3 0.3 damping viscoelastic tangential mindlin_rescale NULL 1.0 0.5",
}
WALL = ("fix wall all wall/gran granular hooke 200000 50 damping mass_velocity "
        "tangential linear_history 57142.857 0 0.5 zplane 0.2 5.2")

KERNEL_LOG = re.compile(r"pair granular/capillary: (compiled contact kernel|LAMMPS's GranularModel path)")


def coeff_lines(model):
    """pair_coeff lines: a list of 'I J words' or one set of words for * *; type 2 is
    wet (liquid words on 2 2) in both forms"""
    wet = " capillary 0.5 0 volume 0.001"
    if isinstance(model, list):
        return "\n".join(f"pair_coeff {c}{wet if c.startswith('2 2') else ''}" for c in model)
    return f"pair_coeff * * {model}\npair_coeff 2 2 {model}{wet}"


def maker(model, newton):
    """A jittered fcc packing of two sizes (nearest neighbours at 0.96, diameters 1 and
    0.9) over a frozen-free wall, shaken for 150 steps by LAMMPS's path: overlaps,
    velocities, spins, tangential and wall history; written to a restart file."""
    return ct.header() + f"""
units lj
atom_style sphere
atom_modify map array
boundary p p f
newton {newton}
comm_modify vel yes
lattice fcc 1.6
region box block 0 4 0 4 -0.1 4.1
create_box 2 box
region lat block 0 4 0 4 0.4 3.9
create_atoms 1 region lat
set type 1 type/fraction 2 0.4 4711
displace_atoms all random 0.04 0.04 0.04 8123 units box
set type 1 diameter 1.0 density 1.9
set type 2 diameter 0.9 density 1.9
fix liq all property/atom d_liquid ghost yes
set type 2 d_liquid 0.003
velocity all create 1.0 5531 loop geom
variable wx atom 3*sin(2.1*y+z)
variable wy atom 3*cos(1.7*z-x)
variable wz atom 3*sin(1.3*x+0.5*y)
set group all omega v_wx v_wy v_wz
neighbor 0.2 bin
pair_style granular/capillary kernel lammps
{coeff_lines(model)}
{WALL}
fix nve all nve/sphere
timestep 0.0001
run 150
write_restart state.restart
"""


def single_words(model):
    """single()'s outputs to dump: p1-p4 (tangential force), p5-p8 (rolling resistance)
    when every type pair has rolling, p9 (twisting moment) when every one has twisting:
    LAMMPS's single() reports what its model last held for the others (not reset)"""
    lines = [model] if isinstance(model, str) else model
    words = "p1 p2 p3 p4"
    if all("rolling" in m for m in lines):
        words += " p5 p6 p7 p8"
    if all("twisting" in m for m in lines):
        words += " p9"
    return words


def runner(kernel, newton, steps, model, write=False, read="state.restart"):
    """Continue the restart with a kernel; dump forces, torques and single()'s tangential
    force, rolling resistance and twisting moment of every pair (p1-p9: LAMMPS's own
    functions of the pair's history) at every step (17 significant digits: exact doubles).  The
    pair_coeff lines are given again after the pair_style line: 29 Sep 2021's
    PairGranular::settings() clears its history flags, which pair_coeff sets."""
    return ct.header() + f"""
read_restart {read}
newton {newton}
comm_modify vel yes
neighbor 0.2 bin
pair_style granular/capillary kernel {kernel}
{coeff_lines(model)}
fix liq all property/atom d_liquid ghost yes
{WALL}
fix nve all nve/sphere
timestep 0.0001
compute pl all pair/local dist {single_words(model)}
dump a all custom 1 atoms.*.{kernel} id x y z fx fy fz tqx tqy tqz
dump_modify a format float %.17g sort id first yes
dump l all local 1 local.*.{kernel} {" ".join(f"c_pl[{k + 1}]" for k in range(1 + len(single_words(model).split())))}
dump_modify l format float %.17g first yes
run {steps}
{"write_restart mid.restart" if write else ""}
"""


def read_atoms(path):
    rows = {}
    with open(path) as f:
        lines = f.read().splitlines()
    k = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    for l in lines[k + 1:]:
        w = l.split()
        rows[int(w[0])] = tuple(float(x) for x in w[1:])
    return rows


def read_local(path):
    with open(path) as f:
        lines = f.read().splitlines()
    k = lines.index(next(l for l in lines if l.startswith("ITEM: ENTRIES")))
    return sorted(tuple(float(x) for x in l.split()) for l in lines[k + 1:])


def dumps(wd, stem, kernel):
    """{step: file} of one run's dumps"""
    out = {}
    for p in glob.glob(os.path.join(wd, f"{stem}.*.{kernel}")):
        out[int(p.split(".")[-2])] = p
    return out


class KernelTest(ct.DeckTest):
    def make(self, model, newton="off"):
        _, wd = ct.run(maker(model, newton))
        return wd

    def compare_runs(self, wd, newton, nprocs, model, steps=4):
        """kernel lammps and kernel auto from the same restart: equal bits at each step"""
        outs = {}
        for kernel in ("lammps", "auto"):
            outs[kernel], _ = ct.run(runner(kernel, newton, steps, model), nprocs=nprocs,
                                     workdir=wd)
        for stem, read in (("atoms", read_atoms), ("local", read_local)):
            a, b = dumps(wd, stem, "lammps"), dumps(wd, stem, "auto")
            self.assertEqual(sorted(a), sorted(b))
            self.assertEqual(len(a), steps + 1)
            for step in sorted(a):
                ra, rb = read(a[step]), read(b[step])
                self.assertEqual(len(ra), len(rb))
                self.assertGreater(len(ra), 100)
                if ra != rb:
                    if stem == "atoms":
                        bad = [t for t in ra if ra[t] != rb[t]]
                        self.fail(f"{stem} step {step}, {nprocs} ranks, newton {newton}: "
                                  f"{len(bad)} atoms differ, e.g. {bad[0]}: {ra[bad[0]]} vs "
                                  f"{rb[bad[0]]}")
                    self.fail(f"{stem} step {step}, {nprocs} ranks, newton {newton}: differ")
        return outs

    def kernel_said(self, out):
        m = KERNEL_LOG.search(out)
        self.assertIsNotNone(m, "the log does not say which kernel runs")
        return m.group(1) == "compiled contact kernel"

    def state_is_rich(self, wd, model=""):
        """the restart state exercises the kernel: overlapping pairs with tangential force"""
        rows = read_local(dumps(wd, "local", "lammps")[min(dumps(wd, "local", "lammps"))])
        overl = [r for r in rows if r[4] != 0.0]
        self.assertGreater(len(overl), 200, "too few touching pairs with tangential force")
        words = single_words(model).split()
        if "p8" in words:
            self.assertGreater(len([r for r in rows if r[8] != 0.0]), 200,
                               "too few pairs with rolling resistance")
        if "p9" in words:
            self.assertGreater(len([r for r in rows if r[words.index("p9") + 1] != 0.0]), 200,
                               "too few pairs with a twisting moment")

    def check(self, model, expect_compiled=True, variants=(("off", 1), ("on", 1))):
        if not KERNEL_ON:
            self.lammps_path_only(model)
            return
        for newton, nprocs in variants:
            with self.subTest(newton=newton, nprocs=nprocs):
                wd = self.make(model, newton)
                outs = self.compare_runs(wd, newton, nprocs, model)
                self.state_is_rich(wd, model)
                self.assertFalse(self.kernel_said(outs["lammps"]))
                self.assertEqual(self.kernel_said(outs["auto"]),
                                 expect_compiled and KERNEL_ON)


def _lammps_path_only(self, model):
    """Where the kernel does not run (29 Sep 2021): the log says LAMMPS's path runs, and
    why.  There both 'kernels' are LAMMPS's own code, so comparing them says nothing of
    the kernel; and 2021's pair granular is not reproducible from run to run on these
    decks (seen: dmt with newton on differing at 1e-6 in the first step, hertz/material
    mixing stopping on a cut-off of 2.96 once in three runs), so no comparison is made."""
    out, _ = ct.run(maker(model, "off").replace("kernel lammps", "kernel auto")
                    .replace("run 150", "run 2"))
    self.assertFalse(self.kernel_said(out))
    self.assertIn("the kernel follows 4 Jul 2026's sub-models", out)


def _kernel_on():
    """does this LAMMPS run the compiled kernel?  (4 Jul 2026: yes; 2021: LAMMPS's path)"""
    return ct.LAMMPS_YEAR == 2026


KERNEL_ON = _kernel_on()


KernelTest.lammps_path_only = _lammps_path_only


class Covered(KernelTest):
    pass


def _add(name, model):
    def test(self):
        self.check(model)
    test.__doc__ = f"{name}: {model if isinstance(model, str) else '; '.join(model)}"
    setattr(Covered, f"test_{name}", test)


for _n, _m in list(COVERED.items()) + list(ROLLTWIST.items()):
    # coeff_restitution damping came with LAMMPS's 2023 refactor: 2021 has no such model
    if "coeff_restitution" in _m and 0 < ct.LAMMPS_YEAR < 2023:
        continue
    _add(_n, _m)
_add("mixed_kernels", MIXED)
_add("hertz_material_mixing", MIXING)


class PerTypePair(KernelTest):
    """Covered and uncovered type pairs in one deck: the kernel for the covered ones,
    LAMMPS's GranularModel for the others, in one pass; the log names each type pair's
    path; the bits of 'kernel lammps' for every pair, newton on and off"""

    def per_pair(self, model, lammps_pairs, kernel_pairs, variants):
        if not KERNEL_ON:
            return self.lammps_path_only(model)
        for newton, nprocs in variants:
            with self.subTest(newton=newton, nprocs=nprocs):
                wd = self.make(model, newton)
                # 20 steps: some contacts of LAMMPS's type pairs open and close again
                # (the history zeroed when apart then matters: a loop that kept it
                # failed the jkr deck from its 15th step on)
                outs = self.compare_runs(wd, newton, nprocs, model, steps=20)
                self.state_is_rich(wd, model)
                self.assertTrue(self.kernel_said(outs["auto"]))
                self.assertIn("LAMMPS's GranularModel for", outs["auto"])
                for p in lammps_pairs:
                    self.assertRegex(outs["auto"], rf"\n  {p}: LAMMPS's GranularModel \(")
                for p in kernel_pairs:
                    self.assertRegex(outs["auto"], rf"\n  {p}: kernel ")

    def test_mindlin_rescale_beside_kernels(self):
        self.per_pair(MIXED_LMP, ["2 2"], ["1 1", "1 2"], (("off", 1), ("on", 1), ("on", 4)))

    def test_jkr_beside_kernels(self):
        self.per_pair(MIXED_JKR, ["1 2"], ["1 1", "2 2"], (("off", 1), ("on", 1), ("off", 2)))


class Uncovered(KernelTest):
    def test_rolling_and_rescale_take_lammps_path(self):
        if not KERNEL_ON:
            for model in UNCOVERED.values():
                self.lammps_path_only(model)
            return
        for name, model in UNCOVERED.items():
            with self.subTest(model=name):
                wd = self.make(model)
                outs = self.compare_runs(wd, "off", 1, model, steps=2)
                self.assertFalse(self.kernel_said(outs["auto"]))
                if KERNEL_ON:    # else the version is the reason the log gives
                    self.assertIn("not in the kernel", outs["auto"])


class Ranks(KernelTest):
    def test_mpi_ranks_newton(self):
        if not KERNEL_ON:
            return self.lammps_path_only(COVERED["hooke_massvel_linhist"])
        for newton in ("off", "on"):
            for nprocs in (2, 4):
                with self.subTest(newton=newton, nprocs=nprocs):
                    model = COVERED["hooke_massvel_linhist"]
                    wd = self.make(model, newton)
                    outs = self.compare_runs(wd, newton, nprocs, model)
                    self.assertEqual(self.kernel_said(outs["auto"]), KERNEL_ON)

    def test_mpi_rolling_twisting(self):
        model = ROLLTWIST["hooke_massvel_linhist_roll_twsds"]
        if not KERNEL_ON:
            return self.lammps_path_only(model)
        for newton, nprocs in (("off", 2), ("on", 2), ("off", 4), ("on", 4)):
            with self.subTest(newton=newton, nprocs=nprocs):
                wd = self.make(model, newton)
                outs = self.compare_runs(wd, newton, nprocs, model)
                self.assertTrue(self.kernel_said(outs["auto"]))

    def test_mpi_mixed(self):
        if not KERNEL_ON:
            return self.lammps_path_only(MIXED)
        wd = self.make(MIXED, "on")
        self.compare_runs(wd, "on", 4, MIXED)


class Restart(KernelTest):
    def test_restart_continues_exactly(self):
        """4 steps, a restart, 4 more: the kernel's run (its history through the restart
        file) has the bits of LAMMPS's path doing the same.  (A restart is not a
        continuation bit for bit in LAMMPS itself: the neighbour lists, hence the order of
        the force sums, are rebuilt at the restart; so both runs go through one.)"""
        self.restart_case(COVERED["hertzmat_visco_mindlin"])

    def test_restart_rolling_twisting(self):
        """the same with rolling and twisting history (and a LAMMPS-path type pair)"""
        self.restart_case(ROLLTWIST["hertzmat_visco_mindlin_roll_twmarshall"])
        self.restart_case(MIXED_LMP)

    def restart_case(self, model):
        if not KERNEL_ON:
            return self.lammps_path_only(model)
        wd = self.make(model)
        got = {}
        for first, second in (("lammps", "lammps"), ("auto", "auto"), ("auto", "lammps")):
            ct.run(runner(first, "off", 4, model, write=True), workdir=wd)
            for p in glob.glob(os.path.join(wd, "atoms.*")) + glob.glob(os.path.join(wd, "local.*")):
                os.remove(p)
            ct.run(runner(second, "off", 4, model, read="mid.restart"), workdir=wd)
            got[first, second] = {s: read_atoms(p) for s, p in dumps(wd, "atoms", second).items()}
        ref = got["lammps", "lammps"]
        self.assertEqual(sorted(ref), list(range(154, 159)))
        for key in (("auto", "auto"), ("auto", "lammps")):
            self.assertEqual(sorted(got[key]), sorted(ref))
            for step in ref:
                self.assertEqual(got[key][step], ref[step], f"{key} step {step}")


class Keyword(KernelTest):
    def test_bad_kernel_value(self):
        out, _ = ct.run(ct.header() + """
units lj
atom_style sphere
region box block 0 4 0 4 0 4
create_box 1 box
pair_style granular/capillary kernel fast
""", expect_error=True)
        self.assertIn("kernel fast", out)
        self.assertIn("auto or lammps", out)


if __name__ == "__main__":
    unittest.main()
