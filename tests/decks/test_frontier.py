"""tools/analysis/frontier.py without LAMMPS: the state of a run from the members it lost, the
study's frontier xi = I^(1/4) / 0.052, the agreement point by point, and the runs read
from a synthetic scene folder (the fixed-strain and collapse sweeps' result files)."""
import csv
import json
import os
import shutil
import sys
import tempfile
import unittest

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import frontier  # noqa: E402


class Classify(unittest.TestCase):
    def test_states(self):
        self.assertEqual(frontier.classify(0.0, False), "non-eroding")
        self.assertEqual(frontier.classify(0.6 * frontier.PARTIAL, False), "non-eroding")
        self.assertEqual(frontier.classify(frontier.PARTIAL, False), "partially eroding")
        self.assertEqual(frontier.classify(0.49, False), "partially eroding")
        self.assertEqual(frontier.classify(0.5, False), "eroding")
        # dispersed at once whatever is left at the end
        self.assertEqual(frontier.classify(0.99, True), "dispersed at once")

    def test_frontier_line(self):
        # xi = I^(1/4) / 0.052: at I = 0.0081 (I^(1/4) = 0.3) the frontier is 0.3 / 0.052
        self.assertAlmostEqual(frontier.frontier_xi(0.0081), 0.3 / 0.052, places=12)
        I = 0.0081
        self.assertTrue(frontier.study_expects_erosion(I, 0.99 * 0.3 / 0.052))
        self.assertFalse(frontier.study_expects_erosion(I, 1.01 * 0.3 / 0.052))

    def test_agreement(self):
        I = 0.0081
        below, above = 0.5 * 0.3 / 0.052, 2.0 * 0.3 / 0.052
        for st in ("partially eroding", "eroding", "dispersed at once"):
            self.assertTrue(frontier.agrees(st, I, below))
            self.assertFalse(frontier.agrees(st, I, above))
        self.assertFalse(frontier.agrees("non-eroding", I, below))
        self.assertTrue(frontier.agrees("non-eroding", I, above))
        # the nominal rate may put a run on the other side: both are kept
        p = frontier.point("s", "x", "reduced", 0.0081, 0.0081 * 3.0 ** 4, 1.3 * 0.3 / 0.052,
                           0.0, False, "agg")
        self.assertTrue(p["agrees"])            # above the line at the measured I: none, none
        self.assertFalse(p["agrees_nominal"])   # I x 81 moves the frontier up 3x: below it


class Sources(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp(prefix="captest-frontier-")

    def tearDown(self):
        shutil.rmtree(self.d, ignore_errors=True)

    def test_reads_the_sweeps(self):
        os.makedirs(os.path.join(self.d, "results"))
        with open(os.path.join(self.d, "results", "results.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["name", "I", "xi", "dispersed", "Me_end"])
            w.writeheader()
            w.writerow({"name": "p01", "I": 0.001, "xi": 8.0, "dispersed": "False", "Me_end": 0.0})
            w.writerow({"name": "p02", "I": 0.2, "xi": 1.0, "dispersed": "True", "Me_end": 1.0})
        cdir = os.path.join(self.d, "sweeps", "collapse", "results")
        os.makedirs(cdir)
        with open(os.path.join(cdir, "collapse.json"), "w") as f:
            json.dump({"rows": [{"name": "a1", "size": "paper", "formation": "none", "kn": 1e5,
                                 "I": 0.004, "I_nominal": 0.005, "xi": 4.0, "Me_end": 0.0,
                                 "dispersed": False, "gdot_reading": "agg"}]}, f)
        # the V_b sweep holds reduced and paper-size runs: each keeps its size (a paper
        # run is drawn large)
        vdir = os.path.join(self.d, "sweeps", "vbridge", "results")
        os.makedirs(vdir)
        with open(os.path.join(vdir, "collapse.json"), "w") as f:
            json.dump({"rows": [dict(name=n, size=sz, formation="none", kn=1e5, Vbf=1e-3, I=0.006,
                                     I_nominal=0.01, xi=8.0, Me_end=0.0, dispersed=False,
                                     gdot_reading="agg")
                                for n, sz in (("rb1_vb1e-3", "reduced"), ("b1_vb1e-3", "paper"))]}, f)
        out = os.path.join(self.d, "out")
        self.assertEqual(frontier.main(["--scene", self.d, "--out", out]), 0)
        with open(os.path.join(out, "frontier.json")) as f:
            pts = {p["name"]: p for p in json.load(f)["points"]}
        self.assertTrue(pts.pop("b1_vb1e-3")["scene"].startswith("paper,"))
        self.assertTrue(pts.pop("rb1_vb1e-3")["scene"].startswith("reduced,"))
        self.assertEqual(set(pts), {"p01", "p02", "a1"})
        # p01 above the frontier (0.001^(1/4)/0.052 = 3.4 < 8), no erosion: agrees
        self.assertEqual(pts["p01"]["state"], "non-eroding")
        self.assertTrue(pts["p01"]["agrees"])
        self.assertEqual(pts["p02"]["state"], "dispersed at once")
        self.assertTrue(pts["p02"]["agrees"])
        # a1: frontier 0.004^(1/4)/0.052 = 4.84 > 4, the study expects erosion, none seen
        self.assertFalse(pts["a1"]["agrees"])
        self.assertTrue(os.path.isfile(os.path.join(out, "frontier.png")))
        with open(os.path.join(out, "frontier.md")) as f:
            self.assertIn("| all | 5 | 4 | 4 |", f.read())


if __name__ == "__main__":
    unittest.main()
