"""tools/analysis/shear_rate.py on synthetic runs (no LAMMPS): a series.dat and a profile.dat written
as in.shear writes them, with a velocity profile of known slopes (piecewise linear in the
height: steep near the walls, another slope over the central half, a third over the
agglomerate's height), an agglomerate whose members are spread as a sphere's volume along
z, and dry particles that move differently from the members.  The tool must return the
slopes it was built with, the sphere's height and radius, and the dry particles' slope."""
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
import agg_analysis  # noqa: E402
import shear_rate  # noqa: E402

H, DWALL, ZBOT, V, D = 0.02, 1.784e-3, 0.005, 0.3, 1.2e-3
ZB = ZBOT + 0.5 * DWALL                     # bottom crest
ZC, A = 0.52, 0.15                          # agglomerate centre and radius (units of h)
# slopes of v_x / v against zeta: walls, central half, agglomerate band
S_WALL, S_MID, S_AGG = 1.4, 0.7, 0.45
S_MEMBERS = 0.2                              # the members' own slope (a rigid lump turns)


def f_all(z):
    """Piecewise-linear v_x/v of all flow particles, continuous, f(0) = 0.02."""
    knots = [0.0, 0.25, ZC - A, ZC + A, 0.75, 1.0]
    slopes = [S_WALL, S_MID, S_AGG, S_MID, S_WALL]
    vals = [0.02]
    for k, s in enumerate(slopes):
        vals.append(vals[-1] + s * (knots[k + 1] - knots[k]))
    return np.interp(z, knots, vals)


def member_fraction(z, peak=0.3):
    """Members along z as a sphere's volume: n_m ~ A^2 - (z - ZC)^2 (sd = A / sqrt 5)."""
    return peak * np.clip(1 - ((z - ZC) / A) ** 2, 0, None)


def write_run(d, nbins=400, windows=8, noise=0.0, members=True, seed=3, dry_slope=None,
              extra_top=0):
    """Writes d/series.dat and d/profile.dat.  With members, the dry particles follow
    f_all except in the band, where they have dry_slope, and the members the slope
    S_MEMBERS about the centre, mixed so that the mean of all is f_all.  extra_top: every
    other window has that many more (empty) bins at the top, as when the shrink-wrapped box
    follows the plate up."""
    rng = np.random.default_rng(seed)
    os.makedirs(d, exist_ok=True)
    nstep = 1000
    with open(os.path.join(d, "series.dat"), "w") as f:
        f.write("# Time-averaged data for fix series\n")
        f.write("# TimeStep v_strain_now v_h v_davg v_gdot v_vtop v_Dagg v_zbot v_ztop\n")
        for st in range(0, nstep * windows + 1, 100):
            f.write(f"{st} {st / (nstep * windows) * 8.0} {H} {D} {V / H} {V} {2 * A * H} "
                    f"{ZBOT} {ZBOT + H + DWALL}\n")
    lo, hi = ZB - 0.05 * H, ZB + 1.05 * H
    zb = np.linspace(lo, hi, nbins)
    zeta = (zb - ZB) / H
    inflow = (zeta >= 0) & (zeta <= 1)
    cnt = np.where(inflow, 100.0, 0.0)
    cols = "Chunk Coord1 Ncount vx density/number" + (" v_member v_mvx" if members else "")
    with open(os.path.join(d, "profile.dat"), "w") as f:
        f.write("# Chunk-averaged data for fix prof and group flow\n")
        f.write("# Timestep Number-of-chunks Total-count\n")
        f.write("# " + cols + "\n")
        for w in range(1, windows + 1):
            vx = f_all(zeta) + noise * rng.standard_normal(nbins)
            fm = member_fraction(zeta) if members else np.zeros(nbins)
            vm = f_all(ZC) + S_MEMBERS * (zeta - ZC)
            if members and dry_slope is not None:
                # the dry particles' own profile in the band; the members then make up the mean
                vd = np.where(fm > 0, f_all(ZC) + dry_slope * (zeta - ZC), vx)
                vm = np.where(fm > 0, (vx - (1 - fm) * vd) / np.where(fm > 0, fm, 1), vm)
            nb = nbins + (extra_top if w % 2 else 0)
            f.write(f"{w * nstep} {nb} {cnt.sum()}\n")
            for k in range(nb):
                if k >= nbins:                     # empty bins above the flow
                    zk = zb[-1] + (k - nbins + 1) * (zb[1] - zb[0])
                    f.write(f"{k + 1} {zk:.9g} 0 0 0" + (" 0 0" if members else "") + "\n")
                    continue
                row = f"{k + 1} {zb[k]:.9g} {cnt[k]:g} {V * vx[k] * (cnt[k] > 0):.9g} {cnt[k] * 1e6:g}"
                if members:
                    row += f" {fm[k]:.9g} {V * fm[k] * vm[k] * (cnt[k] > 0):.9g}"
                f.write(row + "\n")
    return zeta[inflow]


class ShearRate(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp(prefix="captest-shear-rate-")

    def tearDown(self):
        shutil.rmtree(self.d, ignore_errors=True)

    def test_slopes_of_a_piecewise_profile(self):
        zeta = write_run(self.d, dry_slope=0.6)
        r = shear_rate.measured(self.d, start=0.5)
        # windows (0, 1], (1, 2], ..., (7, 8] in strain: the seven that start after 0.5
        self.assertEqual(r["windows"], 7)
        self.assertTrue(r["windows_inside"])
        # central half: the profile there is S_MID except the band; an independent fit
        c = (zeta >= 0.25) & (zeta <= 0.75)
        self.assertAlmostEqual(r["central"], np.polyfit(zeta[c], f_all(zeta[c]), 1)[0], places=6)
        self.assertAlmostEqual(r["whole"], np.polyfit(zeta, f_all(zeta), 1)[0], places=6)
        # the agglomerate: found from the members' spread, the band's slope is S_AGG
        self.assertEqual(r["band_source"], "members")
        self.assertAlmostEqual(r["z_agg"], ZC, delta=1e-3)
        self.assertAlmostEqual(r["a_agg"], A, delta=2e-3)
        self.assertAlmostEqual(r["agg"], S_AGG, delta=0.01)
        self.assertAlmostEqual(r["agg_dry"], 0.6, delta=0.01)
        # layers: the mean velocities of the first and last <d> of the flow, at their centroids
        ell = D / H
        zl = zeta[zeta <= ell].mean()
        zu = zeta[zeta >= 1 - ell].mean()
        want = (f_all(zeta[zeta >= 1 - ell]).mean() - f_all(zeta[zeta <= ell]).mean()) / (zu - zl)
        self.assertAlmostEqual(r["layers"], want, places=6)
        self.assertAlmostEqual(r["gdot_nominal"], V / H, places=9)
        self.assertAlmostEqual(r["gdot_agg"], r["agg"] * V / H, places=9)
        # a uniform profile would give 1 everywhere: this one is S-shaped
        self.assertLess(r["central_over_whole"], 0.9)

    def test_windows_with_more_bins_at_the_top(self):
        write_run(self.d, dry_slope=0.6)
        ref = shear_rate.measured(self.d, start=0.5)
        shutil.rmtree(self.d)
        write_run(self.d, dry_slope=0.6, extra_top=7)
        r = shear_rate.measured(self.d, start=0.5)
        for k in shear_rate.KEYS:
            self.assertAlmostEqual(r[k], ref[k], places=9)

    def test_old_profile_without_members_uses_the_gap_centre(self):
        write_run(self.d, members=False)
        r = shear_rate.measured(self.d, start=0.5)
        self.assertEqual(r["band_source"], "gap centre, D/2")
        self.assertAlmostEqual(r["z_agg"], 0.5)
        self.assertAlmostEqual(r["a_agg"], A, places=9)           # D/2 = A h
        self.assertTrue(math.isnan(r["agg_dry"]))
        # the band [0.5 - A, 0.5 + A] is offset from the true one by ZC - 0.5: its slope is
        # the independent fit over those bins
        zeta = np.linspace(-0.05, 1.05, 400)
        b = (zeta >= 0.5 - A) & (zeta <= 0.5 + A)
        self.assertAlmostEqual(r["agg"], np.polyfit(zeta[b], f_all(zeta[b]), 1)[0], places=6)

    def test_noise_gives_an_error_that_covers_the_truth(self):
        write_run(self.d, noise=0.05, windows=20, dry_slope=None)
        r = shear_rate.measured(self.d, start=0.0)
        zeta = np.linspace(-0.05, 1.05, 400)
        c = (zeta >= 0.25) & (zeta <= 0.75)
        truth = np.polyfit(zeta[c], f_all(zeta[c]), 1)[0]
        self.assertGreater(r["central_err"], 0)
        self.assertLess(abs(r["central"] - truth), 4 * r["central_err"])
        # the window-by-window error is the slopes' sd / sqrt(n): about the noise's
        # standard error of one fit over the central half (~ 200 bins) / sqrt(20)
        n = c.sum()
        se1 = 0.05 / math.sqrt(np.sum((zeta[c] - zeta[c].mean()) ** 2))
        self.assertGreater(r["central_err"], 0.5 * se1 / math.sqrt(20))
        self.assertLess(r["central_err"], 2.0 * se1 / math.sqrt(20))
        self.assertGreater(n, 100)

    def test_window_error_counts_correlated_windows_once(self):
        rng = np.random.default_rng(5)
        white = rng.standard_normal(4000)
        naive = np.std(white, ddof=1) / math.sqrt(len(white))
        self.assertAlmostEqual(shear_rate.window_se(white) / naive, 1.0, delta=0.1)
        # AR(1) with rho = 0.6: the mean's standard error is sqrt((1 + rho) / (1 - rho)) = 2
        # times the naive one
        x = np.zeros(4000)
        for k in range(1, len(x)):
            x[k] = 0.6 * x[k - 1] + white[k]
        naive = np.std(x, ddof=1) / math.sqrt(len(x))
        self.assertAlmostEqual(shear_rate.window_se(x) / naive, 2.0, delta=0.2)
        self.assertTrue(math.isnan(shear_rate.window_se([0.7])))

    def test_start_selects_the_windows(self):
        write_run(self.d, windows=8)
        # strain 8 over 8 windows: windows end at strain 1, 2, ..., 8; only those inside
        # the fit window count: (5, 6], (6, 7], (7, 8] for a fit from 4.5 on
        self.assertEqual(shear_rate.measured(self.d, start=4.5)["windows"], 3)
        self.assertEqual(shear_rate.measured(self.d, start=0.0, end=3.0)["windows"], 3)

    def test_no_window_inside_the_fit(self):
        # a fit from strain 1.2 to 1.8 holds no window: the one that overlaps it, (1, 2],
        # is used and the result says so (before: the last window, (7, 8], far outside)
        write_run(self.d, windows=8)
        r = shear_rate.measured(self.d, start=1.2, end=1.8)
        self.assertFalse(r["windows_inside"])
        self.assertEqual(r["windows"], 1)
        self.assertAlmostEqual(r["windows_span"][0], 1.0, delta=0.02)
        self.assertAlmostEqual(r["windows_span"][1], 2.0, delta=0.02)
        # a window wholly inside: (2, 3] for a fit from 1.5 to 3.5
        r = shear_rate.measured(self.d, start=1.5, end=3.5)
        self.assertTrue(r["windows_inside"])
        self.assertEqual(r["windows"], 1)

    def test_use_measured_rescales_I_and_t_i(self):
        write_run(self.d, dry_slope=0.6)
        fit = agg_analysis.Fit(0.2, 0.0, 0.01, 0.0, 0.9, 10)
        base = {"start": 0.5, "end": None, "gdot": V / H, "I": 0.08, "K_b_ti": fit, "K_b": fit}
        r = shear_rate.use_measured(dict(base), self.d, "agg")
        ratio = shear_rate.measured(self.d, 0.5)["agg"]
        self.assertAlmostEqual(ratio, S_AGG, delta=0.01)
        self.assertEqual(r["gdot_reading"], "agg")
        self.assertAlmostEqual(r["gdot"], ratio * V / H, places=9)
        self.assertAlmostEqual(r["I"], ratio * 0.08, places=12)
        # K t_i = K / gdot: the same K over a smaller rate is a larger normalised rate
        self.assertAlmostEqual(r["K_b_ti"].slope, 0.2 / ratio, places=12)
        self.assertAlmostEqual(r["K_b_ti"].slope_err, 0.01 / ratio, places=12)
        self.assertEqual(r["K_b_ti_nominal"], fit)
        self.assertEqual(r["K_b"], fit)                       # per unit time: unchanged
        self.assertAlmostEqual(r["I_nominal"], 0.08)
        # nominal, and a run without a profile: v/h as before
        n = shear_rate.use_measured(dict(base), self.d, "nominal")
        self.assertEqual((n["gdot_ratio"], n["K_b_ti"]), (1.0, fit))
        os.remove(os.path.join(self.d, "profile.dat"))
        n = shear_rate.use_measured(dict(base), self.d, "agg")
        self.assertEqual((n["gdot_reading"], n["I"]), ("nominal", 0.08))

    def test_command_line_writes_json_and_plot(self):
        write_run(self.d)
        js = os.path.join(self.d, "r.json")
        png = os.path.join(self.d, "p.png")
        shear_rate.main([self.d, "--start", "1", "--json", js, "--plot", png, "--labels", "syn"])
        self.assertTrue(os.path.getsize(png) > 1000)
        import json
        with open(js) as f:
            out = json.load(f)
        self.assertEqual(out[0]["label"], "syn")
        self.assertAlmostEqual(out[0]["agg"], S_AGG, delta=0.01)


if __name__ == "__main__":
    unittest.main()
