"""Stability at the extremes of the parameter space (issue 6, part 3): each case
runs to its end without an ERROR, NaN or blow-up and keeps the model's invariants; and
energy conservation of an undamped bridged pair, second order in dt."""
import math
import os
import re
import unittest

import captest as ct
from test_two_particle import two_atoms, KN
from test_cloud import cloud, cloud_data, DMIN

R = 4e-4                                # particle radius of the two-particle cases
VP = 4.0 / 3.0 * math.pi * R ** 3       # particle volume


def finite_numbers(out):
    return not re.search(r"\bnan\b|\binf\b", out, re.I)


def prescribed_gap_forces(test, r1, r2, V, theta=0.0, gamma=0.073):
    """Force at gaps from overlap to 0.95 d_rupt against the law, and zero beyond."""
    dr = ct.d_rupt(V, theta)
    gaps = [-1e-7, 1e-12, 0.05 * dr, 0.3 * dr, 0.7 * dr, 0.95 * dr, 1.05 * dr]
    cmds = ""
    for g in gaps:
        cmds += (f"set atom 1 x {-r1 - g / 2:.17g}\nset atom 2 x {r2 + g / 2:.17g}\nrun 0 post no\n"
                 f'print "CAP f {g:.17g} $(fx[1]:%.17g) $(fx[2]:%.17g) $(v_nb)"\n')
    out, _ = ct.run(two_atoms(r1, r2, gaps[0], gamma=gamma, theta=theta, V=V,
                              liq=(4 * V, 4 * V), extra=cmds))
    rows = ct.values(out, "f")
    test.assertEqual(len(rows), len(gaps))
    for g, f1, f2, nb in rows[:-1]:
        expect = ct.cap_force(g, gamma, theta, V, r1, r2)
        if g < 0:
            expect -= KN * (-g)
        test.assertEqual(nb, 1.0, f"gap {g}")
        test.assertTrue(math.isfinite(f1))
        test.assertRel(f1, expect, 1e-9, f"gap {g}, V {V}, theta {theta}, r {r2 / r1}")
        test.assertRel(-f2, f1, 1e-12)
    test.assertEqual(rows[-1][1:], [0.0, 0.0, 0.0])


class Geometry(ct.DeckTest):
    def test_contact_angle_80(self):
        prescribed_gap_forces(self, R, R, 2e-11, theta=80.0)
        prescribed_gap_forces(self, R, 1.7 * R, 2e-11, theta=80.0)

    def test_size_ratio_10(self):
        prescribed_gap_forces(self, R, 10 * R, 2e-11)
        prescribed_gap_forces(self, 10 * R, R, 2e-11, theta=40.0)

    def test_bridge_volume_range(self):
        # 1e-6 ... 1e-1 particle volumes: d_rupt from 0.0081 to 0.37 particle diameters
        for f in (1e-6, 1e-4, 1e-2, 1e-1):
            with self.subTest(Vb=f):
                prescribed_gap_forces(self, R, R, f * VP)
                prescribed_gap_forces(self, R, 3 * R, f * VP)


class Dynamics(ct.DeckTest):
    """A wet cloud run for 2000 steps at an extreme: finite, liquid conserved."""

    STATS = """
variable tot equal f_CAPILLARY_BRIDGES[8]
variable nb equal f_CAPILLARY_BRIDGES[1]
variable nr equal f_CAPILLARY_BRIDGES[5]
variable ke equal ke
thermo_style custom step v_nb v_nr v_tot ke
thermo 500
run 0
print "CAP a $(v_tot:%.17g) $(v_nb) $(v_nr) $(v_ke:%.17g)"
run 2000
print "CAP b $(v_tot:%.17g) $(v_nb) $(v_nr) $(v_ke:%.17g)"
"""

    def test_strong_cohesion_xi_100(self):
        # xi = pi gamma / (sigma_p <d>) = 100 at the study's sigma_p = 140 Pa and
        # <d> = 1.2 d_min: gamma = 4.2 N/m (60 times water)
        gamma = 100 * 140 * 1.2 * DMIN / math.pi
        a, b, out = self._cloud_gamma(gamma)
        # the cloud collapses into clusters but nothing explodes
        self.assertLess(b[3], 1e3 * max(a[3], 1e-12) + 1e-6)

    def _cloud_gamma(self, gamma):
        d = cloud(body=self.STATS).replace("capillary 0.073 0", f"capillary {gamma!r} 0")
        self.assertIn(f"capillary {gamma!r} 0", d)
        out, _ = ct.run(d, extra_files={"cloud.data": cloud_data()})
        self.assertTrue(finite_numbers(out), out[-2000:])
        a, b = ct.values(out, "a")[0], ct.values(out, "b")[0]
        self.assertRel(b[0], a[0], 1e-12, "liquid")
        return a, b, out

    def test_contact_angle_80_cloud(self):
        d = cloud(body=self.STATS).replace("capillary 0.073 0", "capillary 0.073 80")
        out, _ = ct.run(d, extra_files={"cloud.data": cloud_data()})
        self.assertTrue(finite_numbers(out))
        a, b = ct.values(out, "a")[0], ct.values(out, "b")[0]
        self.assertRel(b[0], a[0], 1e-12)

    def test_bridge_volume_extremes_cloud(self):
        vp = math.pi / 6 * DMIN ** 3
        for f in (1e-6, 1e-1):
            with self.subTest(Vb=f):
                V = f * vp
                d = cloud(body=self.STATS, liquid=4 * V).replace("volume 2.7e-11", f"volume {V!r}")
                self.assertIn(f"volume {V!r}", d)
                out, _ = ct.run(d, extra_files={"cloud.data": cloud_data()})
                self.assertTrue(finite_numbers(out))
                a, b = ct.values(out, "a")[0], ct.values(out, "b")[0]
                self.assertRel(b[0], a[0], 1e-12)


class StiffLubrication(ct.DeckTest):
    """Viscosity up to 1 Pa s and asperity length down to 1e-6 d_min: the
    lubrication dashpot is far stiffer than the contact's (c dt / m_eff up to 270
    at dt = 1e-7 s), and must stay stable: a bridged pair driven together and
    apart never gains mechanical energy (lubrication only dissipates)."""

    def energy_track(self, eta, delta0, v0=0.2, steps=4000):
        V = 2e-11
        extra = ("timestep 1e-7\nfix nve all nve/sphere\n"
                 f"set atom 1 vx {v0 / 2!r}\nset atom 2 vx {-v0 / 2!r}\n"
                 'fix pr all print 1 "CAP e $(x[1]:%.17g) $(x[2]:%.17g) $(vx[1]:%.17g) $(vx[2]:%.17g)" screen yes\n'
                 f"run {steps}\n"
                 f"set atom 1 vx {-v0 / 2!r}\nset atom 2 vx {v0 / 2!r}\n"
                 'print "CAP kick"\n'
                 f"run {steps}\n")
        # start 10 nm apart, inside the range where c dt / m_eff > 1
        d = two_atoms(R, R, 1e-8, V=V, liq=(4 * V, 4 * V),
                      lub=f"lubrication {eta!r} {delta0!r}", extra=extra)
        d = d.replace(f"hooke {KN} 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity",
                      f"hooke {KN} 0.0 tangential linear_nohistory 0.0 0.0 damping velocity")
        out, _ = ct.run(d)
        self.assertTrue(finite_numbers(out))
        m = 2600 * 4 / 3 * math.pi * R ** 3
        kap = ct.kappa(0.073, 0)
        lam = 0.9 * math.sqrt(V / R)
        depth = kap * R * lam

        def U(gap):
            if gap < 0:
                return 0.5 * KN * gap * gap + kap * R * gap - depth
            return -depth * math.exp(-gap / lam)

        lines = [l for l in out.splitlines() if l.startswith("CAP ")]
        k = lines.index("CAP kick")
        series = []
        for part in (lines[:k], lines[k + 1:]):
            E, vr = [], []
            for l in part:
                x1, x2, v1, v2 = map(float, l.split()[2:])
                E.append(0.5 * m * (v1 * v1 + v2 * v2) + U(x2 - x1 - 2 * R))
                vr.append(v1 - v2)
            series.append((E, vr))
        return series, depth

    def check(self, eta, delta0):
        series, depth = self.energy_track(eta, delta0)
        for E, vr in series:
            # lubrication dissipates: the energy may only fall (up to the
            # integrator's error, 1e-4 of the well depth at this step)
            for a, b in zip(E, E[1:]):
                self.assertLessEqual(b, a + 1e-4 * depth, (eta, delta0))

    def test_viscosity_1_Pa_s(self):
        self.check(1.0, 4e-7)

    def test_asperity_1e_6_dmin(self):
        self.check(1e-3, 1e-6 * DMIN)
        self.check(1.0, 1e-6 * DMIN)

    def test_cloud_at_1_Pa_s(self):
        d = cloud(body=Dynamics.STATS).replace("lubrication 1e-3 4e-7", f"lubrication 1.0 {1e-6 * DMIN!r}")
        self.assertIn("lubrication 1.0", d)
        out, _ = ct.run(d, extra_files={"cloud.data": cloud_data()})
        self.assertTrue(finite_numbers(out))
        a, b = ct.values(out, "a")[0], ct.values(out, "b")[0]
        self.assertRel(b[0], a[0], 1e-12)
        # strongly damped: the cloud slows down instead of heating up
        self.assertLess(b[3], a[3])


class TimeStep(ct.DeckTest):
    def crit(self):
        m = 2600 * 4 / 3 * math.pi * R ** 3
        meff = m / 2
        w0 = math.sqrt(KN / meff)
        zeta = 0.8 / (2 * math.sqrt(KN * meff))
        return 2 / w0 * (math.sqrt(1 + zeta * zeta) - zeta)

    def collide(self, dt, steps):
        # a head-on collision at 1 m/s; ct.run fails on any ERROR (Lost atoms included)
        extra = (f"timestep {dt!r}\nfix nve all nve/sphere\nvelocity all set 0 0 0\n"
                 "set atom 1 vx 0.5\nset atom 2 vx -0.5\n"
                 f"thermo 100\nrun {steps}\n"
                 'print "CAP v $(vx[1]:%.17g) $(vx[2]:%.17g) $(x[1]:%.17g) $(x[2]:%.17g)"\n')
        out, _ = ct.run(two_atoms(R, R, 1e-6, extra=extra))
        self.assertTrue(finite_numbers(out), out[-1500:])
        v1, v2, x1, x2 = ct.values(out, "v")[0]
        self.assertLess(abs(v1 + v2), 1e-12, "momentum")
        return out, v1, v2

    # Each case must run clean, with finite numbers.  Above the critical step velocity
    # Verlet amplifies the contact's oscillation: at 3 times it the pair leaves the
    # contact far faster than it came, and would leave the 2 cm box after some 1300 steps
    # (LAMMPS's ERROR "Lost atoms": a failure of the scenario, not what is tested here),
    # so that case runs 300 steps, well past the contact (the gap closes in one step)
    def test_warning_gives_the_critical_step(self):
        dtc = self.crit()
        for factor, steps in ((1.02, 2000), (3.0, 300)):
            with self.subTest(factor=factor):
                out, v1, v2 = self.collide(factor * dtc, steps)
                m = re.search(r"timestep (\S+) exceeds the critical step (\S+) of the contact", out)
                self.assertIsNotNone(m, out[-1500:])
                self.assertRel(float(m.group(2)), dtc, 1e-5)
                if factor > 2:
                    # the instability the warning is about: a damped contact (restitution
                    # 0.05 at this damping) that returns more than 10 times the kinetic
                    # energy it was given
                    self.assertGreater(abs(v1), 0.5 * 10 ** 0.5, "no energy gained at 3 times the step")
        # below the estimate: no warning, and the collision conserves momentum
        out, v1, v2 = self.collide(0.5 * dtc, 2000)
        self.assertNotIn("exceeds the critical step", out)


class Energy(ct.DeckTest):
    """No damping, friction or lubrication: a bridged pair falls into contact,
    bounces and oscillates inside the bridge.  E = kinetic + elastic + capillary
    potential is conserved; its error falls as dt^2 (velocity Verlet)."""

    V = 2e-11
    T = 2.4e-3    # about one oscillation period

    def energy_error(self, dt):
        every = max(1, int(round(2e-6 / dt)))
        steps = int(round(self.T / dt))
        dr = ct.d_rupt(self.V, 0)
        g0 = 0.5 * dr
        extra = (f"timestep {dt!r}\nfix nve all nve/sphere\n"
                 f'fix pr all print {every} "CAP e $(x[1]:%.17g) $(x[2]:%.17g) $(vx[1]:%.17g) $(vx[2]:%.17g)" screen yes\n'
                 f"run {steps}\n")
        d = two_atoms(R, R, g0, V=self.V, liq=(4 * self.V, 4 * self.V), extra=extra)
        d = d.replace(f"hooke {KN} 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity",
                      f"hooke {KN} 0.0 tangential linear_nohistory 0.0 0.0 damping velocity")
        self.assertIn("hooke 1000000.0 0.0 tangential linear_nohistory", d)
        out, _ = ct.run(d, timeout=900)
        rows = ct.values(out, "e")
        m = 2600 * 4 / 3 * math.pi * R ** 3
        kap = ct.kappa(0.073, 0)
        Rg = R
        lam = 0.9 * math.sqrt(self.V / R)    # equal radii: R' = R, h(1) = 1
        depth = kap * Rg * lam

        def U(gap):
            if gap < 0:
                return 0.5 * KN * gap * gap + kap * Rg * gap - depth
            return -depth * math.exp(-gap / lam)

        E = []
        gaps = []
        for x1, x2, v1, v2 in rows:
            gap = x2 - x1 - 2 * R
            gaps.append(gap)
            E.append(0.5 * m * (v1 * v1 + v2 * v2) + U(gap))
        self.assertLess(min(gaps), 0.0, "never in contact: vacuous")
        self.assertLess(max(gaps), dr, "the bridge broke")
        return max(abs(e - E[0]) for e in E) / depth

    def test_second_order(self):
        # the contact lasts pi sqrt(m_eff / k_n) = 1.9 us: 23 to 370 steps per contact.
        # Where a step falls relative to the instant of contact (the force law has a
        # kink there) scatters the error by a factor of up to 2 from one dt to the
        # next, so the order is the slope of a fit over a 16-fold range of dt.
        dts = [8e-8, 4e-8, 2e-8, 1e-8, 5e-9]
        errs = [self.energy_error(dt) for dt in dts]
        lx = [math.log(d) for d in dts]
        ly = [math.log(e) for e in errs]
        mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
        slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
        self.assertGreater(slope, 1.7, errs)
        self.assertLess(slope, 2.3, errs)
        # stated tolerance: below 1e-4 of the well depth kappa R lambda at 1e-8 s
        self.assertLess(errs[3], 1e-4, errs)



class HighInertia(ct.DeckTest):
    """I = 1 (five times the study's largest) on the tiny shear scene: the run
    completes with finite numbers, the liquid is conserved and the agglomerate's
    counters stay consistent."""

    def test_inertial_number_1(self):
        import subprocess
        import sys
        import tempfile
        src = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
        scene = os.path.join(src, "examples", "agglomerate-shear")
        sys.path.insert(0, os.path.join(src, "tools", "analysis"))
        import agg_analysis
        wd = tempfile.mkdtemp(prefix="captest-highI-")
        plug = ["-var", "load", "0"] if ct.NO_PLUGIN else ["-var", "plugin", ct.PLUGIN]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for deck, extra in (("in.bed", []), ("in.walls", []), ("in.probe", []),
                            ("in.shear", ["-var", "I_target", "1.0", "-var", "strain", "1.5",
                                          "-var", "images", "0", "-var", "Mevery", "100"])):
            p = subprocess.run([ct.LMP, "-in", deck, "-var", "size", "tiny", "-var", "out", wd,
                                "-log", os.path.join(wd, f"log.{deck}")] + plug + extra,
                               cwd=scene, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 0, p.stdout[-3000:])
            self.assertTrue(finite_numbers(p.stdout), deck)
        s = agg_analysis.read_series(os.path.join(wd, "series.dat"))
        self.assertGreater(s["I"][-1], 0.7)
        self.assertGreater(s["strain_now"][-1], 1.0)
        for k in ("h", "Pavg", "Mg", "Mb", "Me"):
            self.assertTrue(all(math.isfinite(v) for v in s[k]), k)
        for a in s["liq"]:
            self.assertRel(a, s["liq"][0], 1e-12, "liquid")
        for b, b0, lost, formed in zip(s["Bnow"], s["B0"], s["Blost"], s["Bform"]):
            self.assertEqual(b, b0 - lost + formed)


if __name__ == "__main__":
    unittest.main()
