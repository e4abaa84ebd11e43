"""tools/analysis/scaling.py against synthetic sweeps with known exponents, prefactors and
erosion threshold (no LAMMPS): the collapse search must find alpha, the fits must
recover the master curves, with and without noise."""
import math
import os
import sys
import unittest

import numpy as np

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import scaling  # noqa: E402

# the study's signs (SPEC 7): g and b collapse on X = xi I (alpha = +1, beta = +1) with
# power laws falling in X (n < 0): K t_i falls as I grows
TRUE = {"alpha_g": 1.0, "A_g": 0.05, "n_g": -0.9,
        "alpha_b": 1.0, "A_b": 0.02, "n_b": -1.3,
        "alpha_e": 0.25, "A_e": 0.5, "n_e": 1.5, "X0": 0.1}
TRUE["I0"] = TRUE["X0"] ** (1 / TRUE["alpha_e"])


def synthetic(noise, seed=7):
    rng = np.random.default_rng(seed)
    rows = []
    for xi in (1.0, 2.0, 4.0, 8.0):
        for I in np.geomspace(1e-3, 0.2, 8):
            r = {"I": I, "xi": xi}
            for m in ("g", "b"):
                X = I ** TRUE[f"alpha_{m}"] * xi ** scaling.BETA[m]
                y = TRUE[f"A_{m}"] * X ** TRUE[f"n_{m}"]
                r[f"K{m}_ti"] = y * math.exp(noise * rng.standard_normal())
                r[f"K{m}_ti_err"] = max(noise, 1e-6) * y
            X = I ** TRUE["alpha_e"] / xi
            y = TRUE["A_e"] * max(X - TRUE["X0"], 0.0) ** TRUE["n_e"]
            err = max(noise, 1e-6) * y + 1e-5
            r["Ke_ti"] = y * math.exp(noise * rng.standard_normal()) + 1e-5 * rng.standard_normal() * (noise > 0)
            r["Ke_ti_err"] = err
            rows.append(r)
    # one run that dispersed at once: it must be ignored by the fits
    rows.append({"I": 0.2, "xi": 1.0, "Kg_ti": 50.0, "Kg_ti_err": 1.0, "Kb_ti": 50.0,
                 "Kb_ti_err": 1.0, "Ke_ti": 50.0, "Ke_ti_err": 1.0, "dispersed": True})
    return rows


class Synthetic(unittest.TestCase):
    def test_exact_data(self):
        fits, extra = scaling.analyse(synthetic(0.0), nboot=5)
        for k in ("alpha_g", "alpha_b", "alpha_e"):
            # (interpolating the curves between sparse points biases alpha slightly)
            self.assertAlmostEqual(fits[k], TRUE[k], delta=4e-3, msg=k)
        for k in ("n_g", "n_b", "n_e"):
            self.assertAlmostEqual(fits[k], TRUE[k], delta=2e-2, msg=k)
        for k in ("A_g", "A_b", "A_e"):
            self.assertLess(abs(fits[k] / TRUE[k] - 1), 0.03, k)
        self.assertLess(abs(extra["X0"] / TRUE["X0"] - 1), 0.03)
        self.assertEqual(extra["misclassified"], 0)

    def test_noisy_data(self):
        fits, extra = scaling.analyse(synthetic(0.05), nboot=40)
        for k in ("alpha_g", "alpha_b", "alpha_e", "n_g", "n_b", "n_e"):
            err = fits[k + "_err"]
            self.assertGreater(err, 0, k)
            # the estimate is within 4 of its own error bars of the truth, and close
            self.assertLess(abs(fits[k] - TRUE[k]), max(4 * err, 0.02), f"{k}: {fits[k]} ± {err}")
            self.assertLess(abs(fits[k] - TRUE[k]), 0.15 * abs(TRUE[k]) + 0.03, k)
        self.assertLess(abs(math.log(fits["I0"] / TRUE["I0"])), 0.7,
                        f"I0 {fits['I0']} vs {TRUE['I0']}")
        self.assertLess(abs(extra["X0"] / TRUE["X0"] - 1), 0.15)

    def test_errors_that_understate_the_scatter(self):
        """Points that scatter 20 % about the law while their errors say 0.2 %, and one point
        60 % off the law whose error says 0.001 %: the fit must go through the cloud (about
        half the points on each side), recover n, and report a scatter near 20 %.  (Weighted
        by the stated errors alone, the line follows the outlier: n = -0.65 +- 0.03.)"""
        rng = np.random.default_rng(3)
        X = np.geomspace(0.05, 5.0, 24)
        y = 0.1 * X ** -0.5 * np.exp(0.2 * rng.standard_normal(X.size))
        e = 0.002 * y
        y[1] = 0.1 * X[1] ** -0.5 * 1.6
        e[1] = 1e-5 * y[1]
        p = scaling.fit_power_law(X, y, e)
        self.assertAlmostEqual(p["n"], -0.5, delta=3 * p["n_err"] + 0.02)
        self.assertLess(p["n_err"], 0.1)
        self.assertGreater(p["scatter"], 0.12)
        self.assertLess(p["scatter"], 0.3)
        above = np.mean(y > p["A"] * X ** p["n"])
        self.assertGreater(above, 0.3)
        self.assertLess(above, 0.7)
        # errors that do account for the residuals: no scatter is added
        q = scaling.fit_power_law(X, 0.1 * X ** -0.5, 0.05 * 0.1 * X ** -0.5)
        self.assertEqual(q["scatter"], 0.0)

    def test_alpha_error_counts_the_scatter(self):
        """Rates that scatter 10 % with errors that say 0.1 %: the bootstrap error of alpha
        must reflect the scatter (as with errors that say 10 %), not the stated errors."""
        rows = synthetic(0.10)
        under = [dict(r) for r in rows]
        for r in under:
            for m in ("g", "b"):
                r[f"K{m}_ti_err"] = 1e-3 * abs(r[f"K{m}_ti"])
        honest, _ = scaling.analyse(rows, nboot=40)
        low, _ = scaling.analyse(under, nboot=40)
        for m in ("g", "b"):
            self.assertGreater(low[f"alpha_{m}_err"], 0.3 * honest[f"alpha_{m}_err"], m)
            self.assertGreater(low[f"scatter_{m}"], 0.05, m)

    def test_refit_reads_the_table_back(self):
        """sweep.py refit fits from results.csv: the table must give back the rows that
        were written (floats to the last bit), so refitting reproduces the fits."""
        import tempfile
        import sweep
        rows = synthetic(0.05)
        for k, r in enumerate(rows):
            r.setdefault("dispersed", False)
            r["name"] = f"p{k:02d}"
        cols = ["name", "I", "xi", "dispersed"] + [f"K{m}_ti{e}" for m in "gbe" for e in ("", "_err")]
        with tempfile.TemporaryDirectory() as d:
            scaling.write_table(rows, d, cols)
            back = sweep.read_table(os.path.join(d, "results.csv"))
        self.assertEqual([{c: r[c] for c in cols} for r in rows], back)
        a, _ = scaling.analyse(rows, nboot=5)
        b, _ = scaling.analyse(back, nboot=5)
        self.assertEqual(a, b)

    def test_collapse_quality_is_minimal_at_truth(self):
        rows = synthetic(0.0)[:-1]
        I = np.log([r["I"] for r in rows])
        xi = np.log([r["xi"] for r in rows])
        y = np.log([r["Kg_ti"] for r in rows])
        g = np.round(xi, 6)
        q0, _ = scaling.collapse_quality(I, xi, y, g, 1.0, 1.0)
        q1, _ = scaling.collapse_quality(I, xi, y, g, 0.7, 1.0)
        q2, _ = scaling.collapse_quality(I, xi, y, g, -1.0, 1.0)    # the old misreading
        self.assertLess(q0, 1e-20)
        self.assertGreater(q1, 1e-3)
        self.assertGreater(q2, 1e-3)

    def test_outputs(self):
        import tempfile
        rows = synthetic(0.05)
        fits, extra = scaling.analyse(rows, nboot=5)
        d = tempfile.mkdtemp(prefix="scaling-")
        scaling.plot_all(rows, fits, extra, d)
        scaling.write_fits(os.path.join(d, "fits.json"), fits, scaling.CONVENTIONS)
        import json
        with open(os.path.join(d, "fits.json")) as f:
            js = json.load(f)
        for k in ("alpha_g", "alpha_b", "alpha_e", "A_g", "n_g", "A_b", "n_b", "A_e", "n_e", "I0"):
            self.assertIn(k, js)
            self.assertIn(k + "_err", js)
        for png in ("rates.png", "collapse.png", "phase_diagram.png"):
            self.assertGreater(os.path.getsize(os.path.join(d, png)), 10000)


if __name__ == "__main__":
    unittest.main()
