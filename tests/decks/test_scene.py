"""The agglomerate-shear scene (examples/agglomerate-shear) at a tiny size, through every
stage: bed, walls, probe + wetting, shear.  Checks the probe's count, the wall motion,
the top-wall pressure, the linearity of the velocity profile and the bridge and
agglomerate counters."""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import captest as ct

SRC = os.environ.get("CAPILLARY_SOURCE",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
EX = os.path.join(SRC, "examples", "agglomerate-shear")
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import agg_analysis as aa  # noqa: E402

NAGG = 30
STRAIN = 3.0
STEADY = 1.0
SIGMA_P = 140.0


def lmp(deck, wd, nprocs=1, extra=()):
    cmd = [ct.LMP, "-nocite", "-in", deck, "-log", "log." + deck[3:],
           "-var", "size", "tiny", "-var", "out", "."]
    cmd += ["-var", "load", "0"] if ct.NO_PLUGIN else ["-var", "plugin", ct.PLUGIN]
    cmd += list(extra)
    if nprocs > 1:
        cmd = [ct.MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs)] + cmd
    p = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=900, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if p.returncode != 0 or "ERROR" in p.stdout:
        raise AssertionError(f"{deck} failed (rc={p.returncode}) in {wd}:\n{p.stdout[-4000:]}")
    return p.stdout


def read_frames(path):
    """dump custom frames: list of (step, box (lo, hi) x3, column names, array sorted by id)."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            box = [tuple(float(x) for x in lines[k + 5 + i].split()[:2]) for i in range(3)]
            cols = lines[k + 8].split()[2:]
            arr = np.array([[float(x) for x in l.split()] for l in lines[k + 9:k + 9 + n]])
            frames.append((step, box, cols, arr[np.argsort(arr[:, 0])]))
            k += 9 + n
        else:
            k += 1
    return frames


class Scene(ct.DeckTest):
    @classmethod
    def setUpClass(cls):
        cls.wd = tempfile.mkdtemp(prefix="captest-scene-")
        for f in glob.glob(os.path.join(EX, "in.*")) + glob.glob(os.path.join(EX, "*.in")):
            shutil.copy(f, cls.wd)
        np2 = 2 if shutil.which(ct.MPIRUN) or os.path.exists(ct.MPIRUN) else 1
        cls.out = {}
        cls.out["bed"] = lmp("in.bed", cls.wd)
        cls.out["walls"] = lmp("in.walls", cls.wd, nprocs=np2)
        cls.out["probe"] = lmp("in.probe", cls.wd)
        extra = ["-var", "strain", str(STRAIN), "-var", "ndump", "6", "-var", "track", "1"]
        cls.out["shear"] = lmp("in.shear", cls.wd, nprocs=np2, extra=extra)
        cls.series = aa.read_series(os.path.join(cls.wd, "series.dat"))
        cls.frames = read_frames(os.path.join(cls.wd, "scene.dump"))
        cls.dt = float(re.search(r"Time step\s*:\s*(\S+)", cls.out["shear"]).group(1))
        v = re.search(r"STAGE shear: v = (\S+) m/s", cls.out["shear"])
        cls.v = float(v.group(1))

    def test_probe_holds_exactly_nagg(self):
        m = re.search(r"STAGE probe: .* holds (\d+) particles", self.out["probe"])
        self.assertIsNotNone(m)
        self.assertEqual(int(m.group(1)), NAGG)
        m = re.search(r"STAGE wet: (\d+) wet particles, (\d+) bridges", self.out["probe"])
        self.assertEqual(int(m.group(1)), NAGG)
        self.assertGreater(int(m.group(2)), NAGG, "the agglomerate should be well bridged")
        # in the shear dump: exactly NAGG particles of the agglomerate type, and they were
        # the wet ones at the start
        step, box, cols, a = self.frames[0]
        typ, liq, nb = a[:, 1], a[:, cols.index("d_liquid")], a[:, cols.index("f_CAPILLARY_BRIDGES")]
        self.assertEqual(int((typ == 4).sum()), NAGG)
        self.assertTrue(np.all(liq[typ != 4] == 0) and np.all(nb[typ != 4] == 0), "dry bed")

    def test_walls_move_as_specified(self):
        first, last = self.frames[0], self.frames[-1]
        self.assertGreater(last[0], first[0])
        c = first[2]
        ix, iz, ivx = c.index("x"), c.index("z"), c.index("vx")
        for step, box, cols, a in self.frames:
            bot, top = a[a[:, 1] == 2], a[a[:, 1] == 3]
            self.assertGreater(len(top), 0)
            # bottom: glued, fixed, at rest
            self.assertTrue(np.array_equal(bot[:, ix:iz + 1], first[3][first[3][:, 1] == 2][:, ix:iz + 1]))
            self.assertTrue(np.all(bot[:, ivx:ivx + 3] == 0))
            # top: one rigid plate, vx = v, vy = 0, one common vz and z
            self.assertEqual(np.ptp(top[:, ivx]), 0.0)
            self.assertTrue(np.allclose(top[:, ivx], self.v, rtol=1e-3, atol=0))  # v printed to 4 digits
            self.assertTrue(np.all(top[:, ivx + 1] == 0))
            self.assertLess(np.ptp(top[:, ivx + 2]), 1e-12 * max(1e-9, np.abs(top[:, ivx + 2]).max()))
            self.assertLess(np.ptp(top[:, iz]), 1e-12 * abs(top[0, iz]) + 1e-15)
        # x displacement of the top plate = v * elapsed time (modulo the period)
        lx = first[1][0][1] - first[1][0][0]
        t0 = first[3][first[3][:, 1] == 3]
        t1 = last[3][last[3][:, 1] == 3]
        v = top[0, ivx]
        dx = (t1[:, ix] - t0[:, ix] - v * (last[0] - first[0]) * self.dt) % lx
        dx = np.minimum(dx, lx - dx)
        self.assertLess(dx.max(), 1e-6 * lx)
        # and the top wall really moved along z (free under pressure), so z is not frozen
        zs = self.series["ztop"]
        self.assertGreater(np.ptp(zs), 0)

    def test_top_pressure_is_sigma_p(self):
        s = self.series
        m = aa.steady(s, STEADY)
        self.assertGreater(m.sum(), 20, "too few steady samples")
        p = float(np.mean(s["Pavg"][m]))
        self.assertRel(p, SIGMA_P, 0.05, "mean pressure of the bed on the top wall")

    def test_velocity_profile_linear(self):
        r = aa.analyse(self.wd, STEADY)
        p = r["profile"]
        self.assertGreater(p["fit"].r2, 0.9)
        self.assertGreater(p["fit"].slope, 0.3, "the bed should be sheared across its height")
        # thermo's I and xi are those of the measured h and <d>
        self.assertAlmostEqual(r["I"], r["gdot"] * r["davg"] * (2600 / SIGMA_P) ** 0.5, delta=1e-3 * r["I"])

    def test_counters(self):
        s = self.series
        nb, nf, nr, nd = s["nbr"], s["nform"], s["nrupt"], s["ndrain"]
        for col in (nf, nr, nd):
            self.assertTrue(np.all(np.diff(col) >= 0), "cumulative bridge counter decreased")
        # bridges now = formed - ruptured - drained (the initial distribution counts as formed)
        self.assertTrue(np.array_equal(nb, nf - nr - nd))
        self.assertGreater(nr[-1] + nd[-1], 0, "no bridge broke: the shear did nothing")
        liq = s["liq"]
        self.assertLess(np.ptp(liq), 1e-12 * liq[0], "liquid not conserved")
        B0, Bnow, Blost, Bform = s["B0"], s["Bnow"], s["Blost"], s["Bform"]
        Plost, Nwet0 = s["Plost"], s["Nwet0"]
        self.assertTrue(np.all(B0 == B0[0]) and np.all(Nwet0 == Nwet0[0]))
        # a probe member with no neighbour within d_rupt gets no bridge; it is not linked to
        # the agglomerate and fix agglomerate drains it at its first analysis
        self.assertLessEqual(Nwet0[0], NAGG)
        self.assertGreaterEqual(Nwet0[0], NAGG - 3)
        self.assertEqual(B0[0], nb[0], "initial bonds = initial bridges")
        # M_b counted at every loss is cumulative (the fix's default reading, initial bonds
        # lost, falls when an initial bond forms again: test_breakage.py)
        for col in (Blost, Bform, Plost, s["Mb_every"], s["Me"]):
            self.assertTrue(np.all(np.diff(col) >= 0), "cumulative counter decreased")
        self.assertTrue(np.array_equal(Bnow, B0 - Blost + Bform))
        # (series.dat holds 6 significant digits)
        self.assertTrue(np.allclose(s["Mb_every"], Blost / B0[0], rtol=1e-5, atol=1e-6))
        self.assertTrue(np.allclose(s["Mb_net"], (B0[0] - Bnow) / B0[0], rtol=1e-5, atol=1e-6))
        self.assertTrue(np.all(s["Mb_net"] <= s["Mb_initial"] + 1e-6))
        self.assertTrue(np.all(s["Mb_initial"] <= s["Mb_every"] + 1e-6))
        self.assertTrue(np.allclose(s["Me"], Plost / Nwet0[0], rtol=1e-5, atol=1e-6))
        self.assertTrue(np.all(s["Nin"] <= NAGG))

    def test_same_on_1_2_4_8_ranks(self):
        # a short shear from the same wet bed on 1, 2, 4 and 8 ranks (oversubscribed):
        # the bridge and agglomerate counters at every output are the same, and the
        # liquid to the 6 digits series.dat holds.  The dense flow itself (LAMMPS's
        # contacts and the pressure-controlled wall, summed in another order on another
        # decomposition) separates the trajectories from round-off: M_g differs by 1e-6
        # after a few hundred steps, and later event times differ by an output, with any
        # engine (measured on 2021, 2025 and 2026, and with the engine before issue 13).
        # So the run is short and fast (I = 1, strain 0.08: about 600 steps), with weak
        # bridges (surface tension 0.002 N/m) that break early, and the counters are
        # compared while the flows are still the same (M_g within 1e-5 of the 1-rank run)
        extra = ["-var", "I_target", "1.0", "-var", "strain", "0.08", "-var", "gamma_s", "0.002",
                 "-var", "Mevery", "50",
                 "-var", "ndump", "1", "-var", "track", "1"]
        series = {}
        for npr in (1, 2, 4, 8):
            wd = tempfile.mkdtemp(prefix=f"captest-scene-np{npr}-")
            for f in os.listdir(self.wd):
                if f.startswith("in.") or f.endswith((".in", ".restart", ".data")):
                    shutil.copy(os.path.join(self.wd, f), wd)
            out = lmp("in.shear", wd, nprocs=npr, extra=extra)
            if npr > 1:
                self.assertIn(f"with {npr} MPI tasks", out)
            series[npr] = aa.read_series(os.path.join(wd, "series.dat"))
            shutil.rmtree(wd, ignore_errors=True)
        self.assert_same_as_serial(series)

    def assert_same_as_serial(self, series):
        """series: {ranks: read_series of that run}; compares each with the 1-rank run."""
        s1 = series[1]
        # the outputs while every run's flow is still the 1-rank one (M_g within 1e-5):
        # there the counters must be the same, and some bridges must have broken
        same = np.ones(len(s1["Mg"]), dtype=bool)
        for npr in series:
            self.assertEqual(len(series[npr]["nbr"]), len(s1["nbr"]))
            same &= np.abs(series[npr]["Mg"] - s1["Mg"]) <= 1e-5 * np.abs(s1["Mg"])
        # K: the number of leading outputs where every run still follows the 1-rank flow.
        # K = 0 (the first output already differs) compares nothing: that is a failure
        K = len(same) if same.all() else int(np.argmin(same))
        self.assertGreater(K, 0, "the first output already differs from the 1-rank run "
                           f"(M_g: {[series[n]['Mg'][0] for n in sorted(series)]})")
        self.assertGreater(s1["nrupt"][K - 1], 0,
                           f"no bridge broke in the first {K} outputs: the comparison is vacuous")
        exact = [k for k in ("nbr", "nform", "nrupt", "ndrain", "B0", "Bnow", "Blost", "Bform",
                             "Plost", "Nwet0", "Nin") if k in s1]
        for npr in sorted(n for n in series if n != 1):
            sn = series[npr]
            for k in exact:
                self.assertTrue(np.array_equal(s1[k][:K], sn[k][:K]), f"{k} on {npr} ranks")
            for k in ("Mb", "Me", "liq"):
                self.assertTrue(np.allclose(s1[k][:K], sn[k][:K], rtol=2e-6, atol=0.0),
                                f"{k} on {npr} ranks")
            # the liquid is conserved to round-off on every run, to the end
            self.assertLess(np.ptp(sn["liq"]), 1e-12 * sn["liq"][0])

if __name__ == "__main__":
    unittest.main()
