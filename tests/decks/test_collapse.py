"""tools/analysis/collapse.py without LAMMPS: the study's laws at the point the issue quotes, the
pairing of points by scene and nominal xi*I, the fitted alpha of synthetic rates built with
a known alpha, the verdict of a pair that collapses and of one that does not, and the
twins (formation on contact, k_n = 10^6) beside their reference runs over one window."""
import math
import os
import sys
import tempfile
import unittest

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import collapse  # noqa: E402


def row(name, I, xi, Kg, Kb, size="paper", formation="none", perturb=0, rel=0.05):
    """A finished point as analyse_dir makes it, rates given, relative errors rel."""
    r = {"name": name, "size": size, "formation": formation, "kn": 1e5, "perturb": perturb,
         "I_target": I, "gamma_s": xi * 0.0534760609, "I": I, "I_nominal": I, "xi": xi}
    for m, y in (("g", Kg), ("b", Kb), ("e", 0.0)):
        r[f"K{m}"] = r[f"K{m}_nominal"] = y
        r[f"K{m}_err"] = r[f"K{m}_nominal_err"] = rel * y
    r["_rel"] = {m + s: rel for m in "gbe" for s in ("", "_nominal")}
    return r


def committed_a2(test):
    """The committed paper-size run a2: its points line, series header and rows, and the
    sweep's folder; the test is skipped where the run is not there."""
    import gzip
    src = os.path.join(SRC, "examples", "agglomerate-shear", "sweeps", "collapse")
    if not os.path.isfile(os.path.join(src, "a2", "series.dat.gz")):
        test.skipTest("the committed run a2 is not there")
    with open(os.path.join(src, "points.txt")) as f:
        line = [l for l in f if l.startswith("a2 ")][0].strip()
    with gzip.open(os.path.join(src, "a2", "series.dat.gz"), "rt") as f:
        text = f.read().splitlines()
    return (line, [l for l in text if l.startswith("#")],
            [l for l in text if not l.startswith("#")], src)


class StudyLaws(unittest.TestCase):
    def test_issue_point(self):
        # issue 22 quotes the laws at p1 (I = 0.0365, xi = 1.87): 0.0069, 0.017, 0.005
        I, xi = 0.0365, 1.87
        self.assertAlmostEqual(collapse.study_law("g", I, xi), 6.5e-4 * (xi * I) ** -0.88, places=12)
        self.assertAlmostEqual(collapse.study_law("g", I, xi), 0.0069, delta=0.0001)
        self.assertAlmostEqual(collapse.study_law("b", I, xi), 0.017, delta=0.0005)
        self.assertAlmostEqual(collapse.study_law("e", I, xi), 0.005, delta=0.0005)

    def test_erosion_threshold(self):
        # below I^(1/4)/xi = 0.052 the study's erosion rate is 0, above it positive
        xi = 8.0
        I_c = (0.052 * xi) ** 4
        self.assertEqual(collapse.study_law("e", 0.9 * I_c, xi), 0.0)
        self.assertGreater(collapse.study_law("e", 1.1 * I_c, xi), 0.0)


class Pairs(unittest.TestCase):
    def test_pairing(self):
        rows = [row("a1", 0.005, 4, 1, 1), row("a2", 0.02, 1, 1, 1),
                row("ra1", 0.005, 4, 1, 1, size="reduced"), row("ra2", 0.02, 1, 1, 1, size="reduced"),
                row("a2s2", 0.02, 1, 1, 1, perturb=2), row("fa1", 0.005, 4, 1, 1, formation="contact"),
                row("b1", 0.01, 8, 1, 1)]
        got = sorted((lo["name"], hi["name"]) for lo, hi in collapse.pairs_of(rows))
        # same scene and xi*I only; the realisation and the other formation are not paired;
        # the low-I run comes first
        self.assertEqual(got, [("a1", "a2"), ("ra1", "ra2")])

    def test_pairs_within_ten_percent(self):
        # the issue's third pair, (0.04, 8) and (0.15, 2), is at xi*I 0.32 and 0.30: paired,
        # and drawn in one row of the curves; 0.02 and 0.08 are not
        rows = [row("rc1", 0.04, 8, 1, 1, size="reduced"), row("rc2", 0.15, 2, 1, 1, size="reduced"),
                row("ra1", 0.005, 4, 1, 1, size="reduced"), row("rb2", 0.08, 1, 1, 1, size="reduced")]
        got = [(lo["name"], hi["name"]) for lo, hi in collapse.pairs_of(rows)]
        self.assertEqual(got, [("rc1", "rc2")])
        groups = collapse.xi_I_groups(rows)
        self.assertEqual([(lab, sorted(r["name"] for r in g)) for _, lab, g in groups],
                         [("0.02", ["ra1"]), ("0.08", ["rb2"]), ("0.3–0.32", ["rc1", "rc2"])])
        # 15 % apart is two points, not a pair
        far = [row("x1", 0.04, 8, 1, 1), row("x2", 0.15, 1.85, 1, 1)]
        self.assertEqual(collapse.pairs_of(far), [])

    def test_points_file_meta(self):
        p = collapse.point_meta("fa1 -var size paper -var I_target 0.005 -var gamma_s 0.2139 "
                                "-var kn 1e5 -var formation contact -var perturb 3 -var out fa1")
        self.assertEqual((p["size"], p["formation"], p["kn"], p["perturb"]), ("paper", "contact", 1e5, 3))
        q = collapse.point_meta("ra1 -var I_target 0.005 -var gamma_s 0.2 -var out ra1")
        self.assertEqual((q["size"], q["formation"], q["perturb"]), ("reduced", "contact", 0))

    def test_bridge_volume_is_a_scene(self):
        # runs at another V_b (-var Vbf, the bridge-volume sweep) pair and fit only with
        # runs of their own V_b; the default 5e-3 keeps the labels it had
        spec = "-var I_target {} -var gamma_s {} -var formation none -var kn 1e5"
        pts = [collapse.point_meta(f"{n} " + spec.format(I, g) + (f" -var Vbf {vb}" if vb else ""))
               for n, I, g, vb in (("ra1", 0.005, 0.2139042436, None), ("ra2", 0.02, 0.0534760609, None),
                                   ("ra1_vb1e-1", 0.005, 0.2139042436, "1e-1"),
                                   ("ra2_vb1e-1", 0.02, 0.0534760609, "1e-1"))]
        rows = []
        for p in pts:
            r = row(p["name"], p["I_target"], p["gamma_s"] / 0.0534760609, 1, 1, size="reduced")
            r["Vbf"] = p["Vbf"]
            rows.append(r)
        got = sorted((lo["name"], hi["name"]) for lo, hi in collapse.pairs_of(rows))
        self.assertEqual(got, [("ra1", "ra2"), ("ra1_vb1e-1", "ra2_vb1e-1")])
        self.assertEqual(collapse.scene_label(collapse.scene_key(rows[0])),
                         "reduced, formation none, k_n 1e5 N/m")
        self.assertEqual(collapse.scene_label(collapse.scene_key(rows[2])),
                         "reduced, formation none, k_n 1e5 N/m, V_b 0.1 V(d_min)")


class FinishedOrStopped(unittest.TestCase):
    def test_which_runs_are_analysed(self):
        # a run is analysed when it has a series and either reached its end (done) or
        # stopped for good (stopped, with its reason); a run in progress is not
        with tempfile.TemporaryDirectory() as d:
            for name, marks in (("a", {"done": "100"}), ("b", {"stopped": "machine reset."}),
                                ("c", {}), ("e", {"stopped": ""}), ("f", {"done": "1", "stopped": "x"})):
                os.makedirs(os.path.join(d, name))
                with open(os.path.join(d, name, "series.dat"), "w") as f:
                    f.write("# series\n")
                for k, v in marks.items():
                    with open(os.path.join(d, name, k), "w") as f:
                        f.write(v)
            os.makedirs(os.path.join(d, "g"))
            with open(os.path.join(d, "g", "done"), "w") as f:
                f.write("1")
            got = {n: collapse.finished(d, {"name": n}) for n in "abcefg"}
            self.assertEqual(got, {"a": True, "b": True, "c": False, "e": True, "f": True, "g": False})
            self.assertIsNone(collapse.stopped_reason(d, {"name": "a"}))
            self.assertEqual(collapse.stopped_reason(d, {"name": "b"}), "machine reset.")
            self.assertEqual(collapse.stopped_reason(d, {"name": "e"}), "stopped before its end")
            # a run that has reached its end is not a stopped one, whatever else lies there
            self.assertIsNone(collapse.stopped_reason(d, {"name": "f"}))


class AlphaAndVerdict(unittest.TestCase):
    def synthetic(self, alpha, n, A=1e-3):
        rows = []
        for k, (I, xi) in enumerate([(0.005, 1), (0.02, 1), (0.08, 1), (0.005, 4), (0.02, 4),
                                     (0.01, 8), (0.04, 8), (0.15, 2)]):
            y = A * (I ** alpha * xi) ** n
            rows.append(row(f"p{k}", I, xi, y, y))
        return rows

    def test_alpha_recovered(self):
        for alpha in (1.0, 0.5, 1.6):
            f = collapse.fit_alpha(self.synthetic(alpha, -0.7), "g")
            self.assertAlmostEqual(f["alpha"], alpha, places=9)
            self.assertAlmostEqual(f["n"], -0.7, places=9)
            # K t_i = A (I^alpha xi)^n, so the raw rate K ~ K t_i I goes as I^(1 + alpha n) xi^n
            self.assertAlmostEqual(f["raw_I"], 1.0 - 0.7 * alpha, places=9)
            self.assertAlmostEqual(f["raw_xi"], -0.7, places=9)
        # a run that dispersed at once has no steady rate: it is left out of the fit
        rows = self.synthetic(1.0, -0.7) + [dict(row("d1", 0.2, 1, 5.0, 5.0), dispersed=True)]
        f = collapse.fit_alpha(rows, "g")
        self.assertAlmostEqual(f["alpha"], 1.0, places=9)
        self.assertEqual(f["npoints"], 8)

    def test_verdict(self):
        # alpha = 1: the pair at equal xi*I has equal rates, residual 0
        lo, hi = row("a1", 0.005, 4, 0.1, 0.2), row("a2", 0.02, 1, 0.1, 0.2)
        r, e, z = collapse.pair_verdict(lo, hi, "g", -0.8)
        self.assertAlmostEqual(r, 0.0, places=12)
        self.assertAlmostEqual(e, math.hypot(0.05, 0.05), places=12)
        # rates 30 % apart with 5 % errors: 0.26 / 0.071 = 3.7 sigma, not collapsed
        hi2 = row("a2", 0.02, 1, 0.1 / 1.3, 0.2)
        r, e, z = collapse.pair_verdict(lo, hi2, "g", -0.8)
        self.assertAlmostEqual(r, math.log(1.3), places=12)
        self.assertGreater(z, 2.0)
        # a measured xi*I that differs: the residual moves the rate along the power law
        lo3 = dict(lo, I=0.004)
        y3 = 0.1 * (0.004 * 4 / (0.02 * 1)) ** -0.8
        lo3["Kg"] = y3
        r, _, _ = collapse.pair_verdict(lo3, hi, "g", -0.8)
        self.assertAlmostEqual(r, 0.0, places=12)
        # a rate of 0 (no erosion) has no verdict
        self.assertIsNone(collapse.pair_verdict(lo, hi, "e", 1.0))


class SizeFactorAndFate(unittest.TestCase):
    def test_size_factor_pairs_the_same_point(self):
        # a paper run beside the reduced run of its point, scene and k_n; the realisation,
        # the other formation and a point without a reduced twin get no row
        rows = [row("a1", 0.005, 4, 0.3, 0.2), row("ra1", 0.005, 4, 0.1, 0.4, size="reduced"),
                row("a2s2", 0.005, 4, 0.3, 0.2, perturb=2),
                row("fa1", 0.005, 4, 0.3, 0.2, formation="contact"),
                row("b1", 0.01, 8, 0.1, 0.1), row("rb2", 0.08, 1, 0.1, 0.1, size="reduced")]
        got = collapse.size_factors(rows)
        self.assertEqual([(p["name"], q["name"]) for p, q, _ in got], [("a1", "ra1")])
        f = got[0][2]
        self.assertAlmostEqual(f["g"][0], 3.0, places=12)
        self.assertAlmostEqual(f["b"][0], 0.5, places=12)
        self.assertAlmostEqual(f["g"][1], math.hypot(0.05, 0.05), places=12)
        self.assertIsNone(f["e"])           # no erosion in either run: no ratio

    def test_size_factor_pairs_the_same_bridge_volume(self):
        # the V_b sweep: a paper run at V_b = 1e-3 beside the reduced run of its point at
        # 1e-3, not at another volume (the reduced runs of every V_b share their point)
        rows = [dict(row("b1_vb1e-3", 0.01, 8, 0.3, 0.2), Vbf=1e-3),
                dict(row("rb1_vb1e-3", 0.01, 8, 0.1, 0.4, size="reduced"), Vbf=1e-3),
                dict(row("rb1_vb1e-1", 0.01, 8, 0.2, 0.1, size="reduced"), Vbf=1e-1),
                dict(row("c1_vb2.5e-2", 0.04, 8, 0.3, 0.2), Vbf=2.5e-2),
                dict(row("rc1_vb1e-1", 0.04, 8, 0.2, 0.1, size="reduced"), Vbf=1e-1)]
        got = collapse.size_factors(rows)
        self.assertEqual([(p["name"], q["name"]) for p, q, _ in got], [("b1_vb1e-3", "rb1_vb1e-3")])
        self.assertAlmostEqual(got[0][2]["g"][0], 3.0, places=12)

    def test_fate(self):
        base = {"dispersed": False, "Me_end": 0.2, "dMe_max": 0.05}
        self.assertEqual(collapse.fate(base), ("survives", False))
        self.assertEqual(collapse.fate(dict(base, Me_end=0.9, dMe_max=0.1)), ("erodes", True))
        self.assertEqual(collapse.fate(dict(base, dispersed=True, Me_end=1.0)),
                         ("disperses at once", False))


class Twins(unittest.TestCase):
    """The formation and stiffness checks of issue 22: which runs are compared, the ratio
    and its error, and that every run of a group is fitted again over the group's window."""

    def test_twins_pair_the_same_point(self):
        def kn(r, k):
            return dict(r, kn=k)
        rows = [row("a1", 0.005, 4, 0.3, 0.2), row("fa1", 0.005, 4, 0.3, 0.2, formation="contact"),
                row("a2", 0.02, 1, 0.3, 0.2), row("a2s2", 0.02, 1, 0.3, 0.2, perturb=2),
                row("fa2", 0.02, 1, 0.3, 0.2, formation="contact"),
                kn(row("k6a2", 0.02, 1, 0.3, 0.2), 1e6),
                # no formation twin: the other size; and k6fa1 (k_n 1e6, contact) has no k_n 1e6
                # run without formation, but fa1 is its stiffness twin
                row("rfa2", 0.02, 1, 0.3, 0.2, size="reduced", formation="contact"),
                kn(row("k6fa1", 0.005, 4, 0.3, 0.2, formation="contact"), 1e6)]
        got = {p["name"]: [q["name"] for q in qs] for p, qs in collapse.twins(rows, "formation")}
        self.assertEqual(got, {"fa1": ["a1"], "fa2": ["a2", "a2s2"]})
        got = {p["name"]: [q["name"] for q in qs] for p, qs in collapse.twins(rows, "kn")}
        self.assertEqual(got, {"k6a2": ["a2", "a2s2"], "k6fa1": ["fa1"]})
        # runs of another sweep (--twins-from) are twins, never references; its gamma_s
        # may be rounded differently in the 10th digit
        other = [dict(row("p15", 0.02, 1, 0.3, 0.2, formation="contact"), label="ft/p15"),
                 dict(row("p16", 0.005, 4, 0.3, 0.2), gamma_s=4 * 0.0534760609 * (1 + 1e-10))]
        other[0]["gamma_s"] *= 1 - 1e-10
        got = {p.get("label", p["name"]): [q["name"] for q in qs]
               for p, qs in collapse.twins(rows, "formation", other)}
        self.assertEqual(got, {"fa1": ["a1"], "fa2": ["a2", "a2s2"], "ft/p15": ["a2", "a2s2"]})

    def test_twin_factor(self):
        ratio, err = collapse.twin_factor(0.5, 0.05, [1.0, 1.2], [0.1, 0.1], 0.1)
        self.assertAlmostEqual(ratio, 0.5 / 1.1, places=12)
        e_ref = math.sqrt(0.02) / 2 / 1.1
        self.assertAlmostEqual(err, math.sqrt(0.1 ** 2 + e_ref ** 2 + 0.01 * 1.5), places=12)
        self.assertIsNone(collapse.twin_factor(0.5, 0.05, [1.0, 0.0], [0.1, 0.1], 0.1))
        self.assertIsNone(collapse.twin_factor(0.0, 0.05, [1.0], [0.1], 0.1))

    def test_group_fitted_over_one_window(self):
        # the committed run a2 against itself cut at strain 2.5 (as if stopped there, with
        # formation on contact): fitted over [1, 2.5] both, every ratio is 1 exactly; with
        # a2's own window (to half eroded, 3.1) they would differ
        import gzip
        line, head, body, src = committed_a2(self)
        sn = head[-1][1:].split().index("v_strain_now")
        cut = [l for l in body if float(l.split()[sn]) <= 2.5]
        with open(os.path.join(src, "a2", "profile.dat")) as f:
            prof = f.read()
        with tempfile.TemporaryDirectory() as d:
            for name, rows, mark in (("a2", body, ("done", "1")), ("fa2", cut, ("stopped", "test."))):
                os.makedirs(os.path.join(d, name))
                with gzip.open(os.path.join(d, name, "series.dat.gz"), "wt") as g:
                    g.write("\n".join(head + rows) + "\n")
                with open(os.path.join(d, name, "profile.dat"), "w") as g:
                    g.write(prof)
                with open(os.path.join(d, name, mark[0]), "w") as g:
                    g.write(mark[1] + "\n")
            with open(os.path.join(d, "points.txt"), "w") as g:
                g.write(line + "\n" + line.replace("a2 ", "fa2 ", 1).replace("formation none", "formation contact")
                        .replace("-var out a2", "-var out fa2") + "\n")
            rows, scatter, _, _, _ = collapse.analyse_dir(d)
            self.assertGreater(rows[0]["end"], 3.0)             # a2's own window: to half eroded
            self.assertNotAlmostEqual(rows[0]["Kg"], rows[1]["Kg"], places=3)
            (q, qs, E, f), = collapse.twin_table(rows, "formation", scatter, None)
        self.assertEqual((q["name"], [r["name"] for r in qs]), ("fa2", ["a2"]))
        self.assertAlmostEqual(E, rows[1]["end"], places=12)
        self.assertLessEqual(E, 2.5)
        for m in ("g", "b", "e", "b_every", "b_net"):
            self.assertAlmostEqual(f[m][0], 1.0, places=12, msg=m)


class EndedEroded(unittest.TestCase):
    """A run ended by -var stop_eroded F (in.shear) is the full run cut at the first
    analysis where M_e >= F (tests/decks/test_sweep.py checks that with LAMMPS).  Cut so,
    the committed paper-size run a2 must give the same rates, shear rate and contact
    forces as in full, and only its end (M_e, strain) moves."""

    def test_cut_run_gives_the_full_rates(self):
        import gzip
        import shutil
        import numpy as np
        line, head, body, src = committed_a2(self)
        me = head[-1][1:].split().index("v_Me")
        cut = next(k for k, l in enumerate(body) if float(l.split()[me]) >= 0.99)
        stop = int(body[cut].split()[0])
        self.assertLess(cut + 1, len(body))
        with open(os.path.join(src, "a2", "profile.dat")) as f:
            prof = f.read().splitlines()
        kept, on = [], True
        for l in prof:
            w = l.split()
            if not l.startswith("#") and len(w) == 3:      # a window's header: step n total
                on = int(w[0]) <= stop
            if on:
                kept.append(l)
        with tempfile.TemporaryDirectory() as d:
            for name, rows, extra in (("full", body, ""), ("cut", body[:cut + 1], " -var stop_eroded 0.99")):
                os.makedirs(os.path.join(d, name))
                with gzip.open(os.path.join(d, name, "series.dat.gz"), "wt") as g:
                    g.write("\n".join(head + rows) + "\n")
                with open(os.path.join(d, name, "profile.dat"), "w") as g:
                    g.write("\n".join(prof if name == "full" else kept) + "\n")
                with open(os.path.join(d, name, "done"), "w") as g:
                    g.write("1\n")
            with open(os.path.join(d, "points.txt"), "w") as g:
                g.write("# test\n" + line.replace("a2 ", "full ", 1).replace("-var out a2", "-var out full") + "\n")
                g.write(line.replace("a2 ", "cut ", 1).replace("-var out a2", "-var stop_eroded 0.99 -var out cut") + "\n")
            pts = collapse.read_points(d)
            full, short = (collapse.analyse_point(d, p) for p in pts)
        self.assertFalse(full["ended_eroded"])
        self.assertTrue(short["ended_eroded"])
        self.assertGreaterEqual(short["Me_end"], 0.99)
        self.assertLess(short["strain_end"], full["strain_end"])
        self.assertEqual(short["end"], full["end"])         # both fits end before half eroded
        for k in ("Kg", "Kb", "Ke", "Kg_err", "Kb_err", "Ke_err", "I", "I_nominal", "xi",
                  "gdot_ratio", "Fn", "Ft", "r2_g", "r2_b", "dispersed", "dMe_max"):
            self.assertEqual(short[k], full[k], k)


if __name__ == "__main__":
    unittest.main()
