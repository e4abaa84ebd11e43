"""tools/analysis/observations.py (SPEC 7's observations as checks) on synthetic sweeps (no LAMMPS):
a sweep built with the study's behaviour must pass the checks it satisfies, one built the
other way round must fail them, and a check the data cannot decide must say so."""
import math
import os
import sys
import unittest


SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import observations as ob  # noqa: E402
import scaling  # noqa: E402

IS = (1e-3, 5e-3, 2e-2, 8e-2, 0.3)
XIS = (0.5, 1.0, 2.0, 4.0, 8.0)
N_G, N_B, N_E, A_E, X0 = -0.1, -0.4, 1.2, 0.4, 0.25


def synthetic(flip=False):
    """The study's laws (SPEC 7): K_g t_i, K_b t_i ~ (xi I)^n with n < 0, K_e t_i a
    truncated power law of I^(1/4)/xi; gdot proportional to I; forces above 1, growing
    with I and xi.  flip=True reverses every xi dependence."""
    pts = []
    for gs, xi in enumerate(XIS):
        xe = 1.0 / xi if flip else xi
        for I in IS:
            gdot = 100.0 * I
            p = {"I": I, "xi": xi, "I_target": I, "gamma_s": 0.01 * (gs + 1), "gdot": gdot,
                 "dispersed": xi == XIS[0] and I == IS[-1], "r2_g": 0.95, "r2_b": 0.97,
                 "dMe_max": 0.02, "Fn": 1.5 * xe ** (0.3) * (I / 1e-3) ** 0.2}
            X = {"g": xe * I, "b": xe * I, "e": I ** 0.25 / xe}
            y = {"g": 0.05 * X["g"] ** N_G, "b": 0.02 * X["b"] ** N_B,
                 "e": A_E * max(X["e"] - X0, 0.0) ** N_E}
            for m in ob.MODES:
                p[f"K{m}_ti"] = y[m]
                p[f"K{m}_ti_err"] = 0.02 * y[m] + (1e-6 if m == "e" else 0.0)
                p[f"K{m}"] = y[m] * gdot
            p["Me_end"] = min(1.0, p["Ke_ti"] * gdot * 3.0)
            pts.append(p)
    return pts


def verdicts(pts):
    fits, _ = scaling.analyse(pts, nboot=5)
    rows = ob.observations(pts, fits)
    return {r["observation"]: r for r in rows}, fits


def find(rows, start):
    hit = [r for k, r in rows.items() if k.startswith(start)]
    assert len(hit) == 1, start
    return hit[0]


class Observations(unittest.TestCase):
    def test_study_like(self):
        rows, fits = verdicts(synthetic())
        for start in ("High ξ, low I", "Low ξ, highest I", "Erosion, breakage", "M_g and M_b",
                      "M_e grows", "All raw rates", "Below a threshold", "Dry–wet forces",
                      "K_g t_i", "K_b t_i", "K_e t_i"):
            self.assertEqual(find(rows, start)["verdict"], "yes", find(rows, start))
        # SPEC 7 asks both K_b t_i falling with I (n_b < 0) and K_b growing faster than
        # linearly: with gdot ~ I these exclude each other, and the check must say so
        r = find(rows, "K_g grows about linearly")
        self.assertEqual(r["verdict"], "partly", r)
        self.assertIn(f"K_b ∝ I^{1 + N_B:.2f}", r["measured"])

    def test_reversed_xi(self):
        rows, _ = verdicts(synthetic(flip=True))
        self.assertEqual(find(rows, "All raw rates")["verdict"], "no")
        self.assertEqual(find(rows, "Below a threshold")["verdict"], "no")
        self.assertNotEqual(find(rows, "Dry–wet forces")["verdict"], "yes")

    def test_survival(self):
        pts = synthetic()
        for p in pts:
            if p["I"] == IS[0] and p["xi"] == XIS[-1]:
                p["Me_end"] = 0.8
        rows, _ = verdicts(pts)
        self.assertEqual(find(rows, "High ξ, low I")["verdict"], "no")

    def test_lumps_and_curvature(self):
        pts = synthetic()
        pts[7]["dMe_max"] = 0.3
        for p in pts:
            p["r2_g"] = 0.5
        rows, _ = verdicts(pts)
        self.assertEqual(find(rows, "Erosion, breakage")["verdict"], "partly")
        self.assertIn("1 of", find(rows, "Erosion, breakage")["measured"])
        self.assertEqual(find(rows, "M_g and M_b")["verdict"], "partly")

    def test_undetermined_exponent(self):
        pts = synthetic()
        fits, _ = scaling.analyse(pts, nboot=5)
        fits["alpha_e_err"] = 1.4
        rows = {r["observation"]: r for r in ob.observations(pts, fits)}
        self.assertEqual(find(rows, "K_e t_i")["verdict"], "not testable")

    def test_exponent_or_threshold_within_errors_of_zero(self):
        # the study-like fit passes; an erosion exponent, or a threshold, that is not
        # positive by two errors must not
        pts = synthetic()
        fits, _ = scaling.analyse(pts, nboot=5)
        self.assertEqual(find({r["observation"]: r for r in ob.observations(pts, fits)},
                              "K_e t_i")["verdict"], "yes")
        for change in ({"n_e": 0.05, "n_e_err": 0.23}, {"I0": 1e-3, "I0_err": 6e-3}):
            r = find({r["observation"]: r for r in ob.observations(pts, dict(fits, **change))},
                     "K_e t_i")
            self.assertEqual(r["verdict"], "partly", (change, r))

    def test_tables(self):
        # one row per observation in both tables, a column per protocol, the verdicts in
        # the same order; the compact one without criteria or measured values
        good = ob.observations(synthetic(), scaling.analyse(synthetic(), nboot=5)[0])
        bad = ob.observations(synthetic(flip=True), scaling.analyse(synthetic(flip=True), nboot=5)[0])
        by = {"study": good, "flipped": bad}
        full, short = ob.table(by).splitlines(), ob.table(by, measured=False).splitlines()
        self.assertEqual(len(full), len(good) + 2)
        self.assertEqual(len(short), len(good) + 2)
        for k, (g, b) in enumerate(zip(good, bad)):
            cells = [c.strip() for c in short[k + 2].strip("|").split("|")]
            self.assertEqual(cells, [g["observation"], g["verdict"], b["verdict"]])
            self.assertIn(g["criterion"], full[k + 2])
            self.assertIn(f"**{b['verdict']}**: {b['measured']}", full[k + 2])
            self.assertNotIn(g["criterion"], short[k + 2])

    def test_realisation_scatter_does_not_unmake_erosion(self):
        # errors that carry an 80 % realisation scatter weigh the fits, but whether a point
        # erodes is decided by its own slope error: the same thresholds and erosion fit
        pts = synthetic()
        wide = [dict(p, Ke_ti_serr=p["Ke_ti_err"], Ke_ti_err=0.8 * p["Ke_ti"] + p["Ke_ti_err"]) for p in pts]
        self.assertEqual(ob.erosion_thresholds(wide), ob.erosion_thresholds(pts))
        self.assertEqual([ob.eroding(p) for p in wide], [ob.eroding(p) for p in pts])
        self.assertTrue(any(ob.eroding(p) for p in pts))
        f_wide, _ = scaling.analyse(wide, nboot=5)
        self.assertTrue(math.isfinite(f_wide["alpha_e"]) and math.isfinite(f_wide["I0"]))
        # without the own error the wide errors alone would say no point erodes
        self.assertFalse(any(ob.eroding(dict(p, Ke_ti_serr=p["Ke_ti_err"])) for p in wide))

    def test_thresholds(self):
        th = dict(ob.erosion_thresholds(synthetic()))
        # eroding iff I^(1/4)/xi > X0: I_c = (X0 xi)^4 where it falls inside the grid
        for xi, t in th.items():
            Ic = (X0 * xi) ** 4
            if Ic < IS[0]:
                self.assertEqual(t, "all")
            elif Ic > IS[-1]:
                self.assertEqual(t, "none")
            else:
                self.assertEqual(t, min(i for i in IS if i > Ic), xi)


if __name__ == "__main__":
    unittest.main()
