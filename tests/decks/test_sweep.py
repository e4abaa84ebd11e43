"""The sweep drivers on the tiny scene: the partition deck with 2 partitions (one
point each), the same deck serially with one partition (two points in its loop,
through 'clear'), and the points file for job schedulers; each point leaves its
log and series, and the analysis makes one result row per point."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import captest as ct

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENE = os.path.join(SRC, "examples", "agglomerate-shear")
SWEEP = os.path.join(SRC, "tools", "sweep.py")


def lmp_cmd(nprocs, *args):
    cmd = [ct.LMP] + list(args)
    if nprocs > 1:
        cmd = [ct.MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs)] + cmd
    return cmd


def plugin_vars():
    return ["-var", "load", "0"] if ct.NO_PLUGIN else ["-var", "plugin", ct.PLUGIN]


class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.wd = tempfile.mkdtemp(prefix="captest-sweep-")
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for deck in ("in.bed", "in.walls", "in.probe"):
            p = subprocess.run(lmp_cmd(1, "-in", deck, "-var", "size", "tiny", "-var", "out", cls.wd,
                                       "-log", os.path.join(cls.wd, f"log.{deck}"), *plugin_vars()),
                               cwd=SCENE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               env=env, timeout=600)
            if p.returncode != 0:
                raise RuntimeError(f"{deck} failed:\n{p.stdout[-3000:]}")
        cls.env = env

    def points(self, name, n_I=2, n_xi=1):
        d = os.path.join(self.wd, name)
        Is = ",".join(["0.1", "0.15"][:n_I])
        xis = ",".join(["2", "4"][:n_xi])
        out = subprocess.run([sys.executable, SWEEP, "points", d, "--I", Is, "--xi", xis,
                              "--strain", "0.3", "--bed", os.path.join(self.wd, "agg.restart"),
                              "--extra", "-var size tiny -var images 0 -var Mevery 200"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(out.returncode, 0, out.stdout)
        return d

    def sweep_deck(self, d, nparts):
        args = ["-in", "in.sweep", "-var", "points", d, "-var", "size", "tiny", "-var", "images", "0",
                "-var", "Mevery", "200", "-log", os.path.join(d, "log.sweep"), *plugin_vars()]
        if nparts > 1:
            args = [f"-partition", f"{nparts}x1", "-plog", os.path.join(d, "log.part"),
                    "-pscreen", os.path.join(d, "screen.part")] + args
        p = subprocess.run(lmp_cmd(nparts, *args), cwd=SCENE, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, env=self.env, timeout=900)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])

    def analyse(self, d, n):
        p = subprocess.run([sys.executable, SWEEP, "analyse", d, "--nboot", "2"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(p.returncode, 0, p.stdout)
        with open(os.path.join(d, "results", "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), n)
        for r, name in zip(rows, sorted(r["name"] for r in rows)):
            self.assertEqual(r["name"], name)
            self.assertTrue(os.path.exists(os.path.join(d, name, "log.lammps")))
            self.assertGreater(float(r["I"]), 0.05)
            self.assertGreater(float(r["strain"]), 0.25)
        return rows

    def test_partitions(self):
        d = self.points("part")
        self.sweep_deck(d, 2)
        rows = self.analyse(d, 2)
        # each point ran at its own target: I differ by the factor asked (0.15 / 0.1)
        i = sorted(float(r["I"]) for r in rows)
        self.assertAlmostEqual(i[1] / i[0], 1.5, delta=0.1)

    def test_serial_single_partition(self):
        d = self.points("serial", n_I=1, n_xi=2)
        self.sweep_deck(d, 1)
        rows = self.analyse(d, 2)
        xi = sorted(float(r["xi"]) for r in rows)
        self.assertAlmostEqual(xi[1] / xi[0], 2.0, delta=1e-6)

    def test_points_file_for_schedulers(self):
        d = self.points("jobs", n_I=1, n_xi=1)
        p = subprocess.run(["bash", os.path.join(SRC, "tools", "run-point.sh"), d, "1"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           env=dict(self.env, CAPILLARY_LMP=ct.LMP, CAPILLARY_PLUGIN=ct.PLUGIN))
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        self.analyse(d, 1)


class FitWindow(unittest.TestCase):
    """fixed_time.py's window "before half eroded" on a synthetic run whose erosion grows
    linearly with strain, then saturates at 1 (eroded away within the run)."""

    def test_rate_before_saturation(self):
        sys.path.insert(0, os.path.join(SRC, "tools"))
        import numpy as np
        import fixed_time
        strain = np.linspace(0.0, 40.0, 401)
        k = 0.05                                     # M_e per unit strain until M_e = 1
        me = np.minimum(1.0, k * strain)
        series = {"strain_now": strain, "Me": me}
        end = fixed_time.half_eroded(series)
        self.assertIsNotNone(end)
        self.assertLessEqual(k * end, 0.5)
        self.assertGreater(k * end, 0.5 - k * 0.1 - 1e-12)
        w = strain <= end
        slope_window = np.polyfit(strain[w], me[w], 1)[0]
        slope_whole = np.polyfit(strain, me, 1)[0]
        self.assertAlmostEqual(slope_window, k, delta=1e-9)
        self.assertLess(slope_whole, 0.6 * k)        # the whole-run slope measures T
        # never half eroded, or too early to fit: no window (the whole run)
        self.assertIsNone(fixed_time.half_eroded({"strain_now": strain, "Me": 0.4 * me}))
        self.assertIsNone(fixed_time.half_eroded({"strain_now": strain, "Me": np.ones(401)}))


if __name__ == "__main__":
    unittest.main()
