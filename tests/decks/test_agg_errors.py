"""The errors and the fit window of the rates (tools/analysis/agg_analysis.py, shared by
agg_analysis, fixed_time, collapse and sweep), without LAMMPS.

Errors: on synthetic series of a linear trend plus AR(1) noise of known phi, the 1-sigma
interval of trend_fit must hold the true slope in about 68 % of the realisations (60-75 %
asserted), while the error of independent samples does not (it covers far less); in the
random-walk limit (phi -> 1) it is a lower bound, about 2/3 of the scatter.
Window: the fit window runs in time, so samples after half the members are eroded never
enter it when the strain v t / h falls as h jumps; the sample at exactly M_e = 0.5 is
half eroded."""
import math
import os
import sys
import unittest

import numpy as np

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import agg_analysis  # noqa: E402
import fixed_time  # noqa: E402


def ar1(n, phi, rng):
    """Stationary AR(1) series of unit variance."""
    x = np.empty(n)
    x[0] = rng.standard_normal()
    e = rng.standard_normal(n) * math.sqrt(1.0 - phi * phi)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


def coverage(n, phi, realisations, seed):
    """Fractions of realisations whose 1-sigma interval holds the true slope: (trend_fit,
    independent samples)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0, n)            # time in s
    slope = 0.3
    hit = hit_iid = 0
    for _ in range(realisations):
        y = 0.1 + slope * t + 0.05 * ar1(n, phi, rng)
        f = agg_analysis.trend_fit(t, y)
        hit += abs(f.slope - slope) <= f.slope_err
        hit_iid += abs(f.slope - slope) <= f.slope_err_iid
    return hit / realisations, hit_iid / realisations


class CorrelatedErrors(unittest.TestCase):
    def test_coverage_of_the_slope_error(self):
        # the fit windows of the sweeps hold 150-1 500 samples; phi 0.6-0.98
        for n in (150, 300, 1000):
            for phi in (0.6, 0.8, 0.9, 0.95, 0.98):
                with self.subTest(n=n, phi=phi):
                    c, c_iid = coverage(n, phi, 400, seed=int(1000 * phi) + n)
                    self.assertGreaterEqual(c, 0.60)
                    self.assertLessEqual(c, 0.75)
                    # independent samples: 0.68 only at phi = 0; here far below
                    self.assertLess(c_iid, 0.45)

    def test_random_walk_is_a_lower_bound(self):
        # the limit phi -> 1 (a random walk, as a count of broken bonds may be over a short
        # window): n_eff sits at its floor of 3 and the error is about 2/3 of the slope's
        # scatter, coverage near 50 %; still far above the independent samples' error
        rng = np.random.default_rng(5)
        n, hit, hit_iid = 300, 0, 0
        t = np.linspace(0.0, 2.0, n)
        for _ in range(400):
            y = 0.3 * t + 0.01 * np.cumsum(rng.standard_normal(n))
            f = agg_analysis.trend_fit(t, y)
            hit += abs(f.slope - 0.3) <= f.slope_err
            hit_iid += abs(f.slope - 0.3) <= f.slope_err_iid
        self.assertGreater(hit / 400, 0.40)
        self.assertLess(hit / 400, 0.62)
        self.assertLess(hit_iid / 400, 0.1)

    def test_independent_samples_unchanged(self):
        # white noise: the correction stays near 1 and the coverage near 68 %
        c, c_iid = coverage(300, 0.0, 400, seed=7)
        self.assertGreaterEqual(c, 0.60)
        self.assertLessEqual(c, 0.78)
        self.assertGreaterEqual(c_iid, 0.60)

    def test_rates_carry_the_corrected_error(self):
        # rates() fits with trend_fit: its K t_i error is the corrected one over gdot
        rng = np.random.default_rng(3)
        n = 400
        strain = np.linspace(0.0, 4.0, n)
        s = {"strain_now": strain, "h": np.full(n, 0.02), "vtop": np.full(n, 0.1),
             "gdot": np.full(n, 5.0), "Mg": 0.05 * strain + 0.01 * ar1(n, 0.9, rng),
             "Mb": 0.1 * strain + 0.01 * ar1(n, 0.9, rng), "Me": np.zeros(n)}
        r = agg_analysis.rates(s, start=1.0)
        t = agg_analysis.time_of(s)[strain >= 1.0]
        f = agg_analysis.trend_fit(t, s["Mb"][strain >= 1.0])
        self.assertAlmostEqual(r["K_b_ti"].slope_err, f.slope_err / 5.0, places=12)
        self.assertGreater(r["K_b_ti"].slope_err, 3 * r["K_b_ti"].slope_err_iid)


def eroding_series():
    """A run that is half eroded at row 60 (M_e = 0.5 exactly) and past half at row 61;
    h jumps up 16 % at row 61, so v t / h falls below its value at row 59 for 8 rows (rk6a2:
    h rose 3 % as it eroded, and 8 of its denser samples fell so)."""
    n = 100
    step = np.arange(n) * 1000.0
    v, dt = 0.1, 1e-5
    h = np.where(np.arange(n) >= 61, 0.0232, 0.02)
    strain = v * step * dt / h
    me = np.clip((np.arange(n) - 40) / 40.0, 0.0, 1.0)   # 0.5 at row 60
    mb = 0.1 * strain
    mb[61:] += 0.3           # what comes after half eroded, far off the line
    return {"TimeStep": step, "strain_now": strain, "h": h, "vtop": np.full(n, v),
            "gdot": v / h, "Me": me, "Mb": mb, "Mg": 0.05 * strain}


class WindowInTime(unittest.TestCase):
    def test_sample_at_half_is_out(self):
        s = eroding_series()
        self.assertEqual(s["Me"][60], 0.5)
        end = fixed_time.half_eroded(s, start=0.0)
        self.assertEqual(end, s["strain_now"][59])
        m = agg_analysis.steady(s, 0.0, end)
        self.assertEqual(int(np.nonzero(m)[0][-1]), 59)

    def test_strain_falling_after_the_end(self):
        s = eroding_series()
        # the strain falls below row 59's for rows 61 ... 68
        dips = np.nonzero((np.arange(100) > 59) & (s["strain_now"] <= s["strain_now"][59]))[0]
        self.assertEqual(len(dips), 8)
        end = fixed_time.half_eroded(s, start=0.0)
        m = agg_analysis.steady(s, 0.2, end)
        self.assertFalse(m[60:].any())
        # so the breakage rate is the line's, 0.1 per unit strain
        r = agg_analysis.rates(s, start=0.2, end=end)
        self.assertAlmostEqual(r["K_b_ti"].slope, 0.1, places=9)

    def test_window_start_in_time(self):
        s = eroding_series()
        i0, i1 = agg_analysis.window_rows(s, 1.0)
        self.assertEqual(i0, int(np.nonzero(s["strain_now"] >= 1.0)[0][0]))
        self.assertEqual(i1, 99)
        # a strain never reached: an empty window
        self.assertEqual(agg_analysis.window_rows(s, 100.0), (0, -1))


if __name__ == "__main__":
    unittest.main()
