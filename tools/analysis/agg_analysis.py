"""Analysis of one agglomerate-shear run (examples/agglomerate-shear/in.shear output).

Reusable pieces for a sweep analysis (import tools/analysis/agg_analysis.py):
  read_series(path)          -> dict column -> numpy array (fix ave/time file, 'v_' dropped),
                                with the readings of M_b and M_g (below) as columns
  read_profiles(path)        -> list of (step, table) from fix ave/chunk (table: z, n, vx)
  linfit(x, y)               -> Fit(slope, intercept, slope_err, intercept_err, r2, n)
  trend_fit(t, y)            -> the same, for samples in time order with correlated
                                residuals: errors corrected for their lag-1 correlation
  steady(series, start, end) -> boolean mask of the fit window, by time (window_rows)
  rates(series, start)       -> dict K_g, K_b, K_e (1/s) and normalised K t_i, each a Fit
  mean_profile(...)          -> time-averaged v_x(z) over the steady part, with its linear fit
  analyse(outdir, start)     -> dict of everything above; summary_text(result) formats it

Conventions (see examples/agglomerate-shear/README.md):
  strain = v t / h (nominal), h the measured gap between the crests of the rough walls; the
  shear rate gdot of I and t_i = 1 / gdot is the one measured at the agglomerate's height
  (tools/analysis/shear_rate.py; --gdot nominal: v / h, which is always kept beside it as
  gdot_nominal, I_nominal, K_*_ti_nominal); K = slope of a least-squares line through M(t) over the
  steady part; its error is the standard error of the slope corrected for the correlation
  of successive samples (trend_fit: an AR(1) effective sample size; the error of
  independent samples is kept beside it as slope_err_iid).  The window runs in time: from
  the first sample whose strain reaches `start` to the first that reaches `end`
  (window_rows; strain = v t / h falls for a while when h jumps).

Readings (doc/fix_agglomerate.rst; "Mb" and "Mg" of a series read here are the chosen ones,
which every fit and figure uses; K_b and K_g of the other readings are fitted beside them):
  M_b  Mb_initial  initial bonds lost (the default: the study's Eq. 14 as read there)
       Mb_every    every bond loss, re-formed bonds again (f_agg[8] of series written
                   before the readings existed: the fallback when a series has no
                   Mb_initial, so that older results are reproduced)
       Mb_net      (N_b,0 - N_b) / N_b,0 (from the B0 and Bnow columns in older series)
  M_g  Mg_D        ln(l / D), D the current mean diameter (the default)
       Mg_D0       ln(l / D0), D0 the mean diameter at the first analysis (from the l and
                   D columns, 6 digits, in older series)

Command line:  /usr/bin/python3 tools/analysis/agg_analysis.py OUTDIR [--steady 1.0] [--no-plots]
                   [--mb initial|every|net] [--mg D|D0] [--gdot agg|central|whole|nominal]
writes OUTDIR/summary.txt, OUTDIR/profile.png, OUTDIR/measures.png.
"""
import argparse
import gzip
import math
import os
from collections import namedtuple

import numpy as np

# phi: the lag-1 correlation of the residuals used for the errors (after its bias
# correction), n_eff the effective number of samples, slope_err_iid the error of
# independent samples; nan for fits that do not correct (linfit)
Fit = namedtuple("Fit", "slope intercept slope_err intercept_err r2 n phi n_eff slope_err_iid",
                 defaults=(float("nan"), float("nan"), float("nan")))

MB_READINGS = ("initial", "every", "net")
MG_READINGS = ("D", "D0")
# the readings read_series puts in "Mb" and "Mg" (the command-line tools set them)
MB = "initial"
MG = "D"
# the shear rate of I and t_i: measured at the agglomerate's height (tools/analysis/shear_rate.py,
# GDOT_READINGS; the nominal v/h is kept beside it as I_nominal, K_*_ti_nominal)
GDOT = "agg"


def add_readings(s):
    """Every reading of M_b and M_g the series holds or allows, as columns Mb_<reading>,
    Mg_<reading> (module docstring)."""
    if "Mb" in s and "Mb_every" not in s:
        s["Mb_every"] = s["Mb"].copy()    # before the readings, f_agg[8] counted every loss
    if "Mb_net" not in s and "B0" in s and "Bnow" in s:
        b0 = s["B0"]
        s["Mb_net"] = np.where(b0 > 0, (b0 - s["Bnow"]) / np.where(b0 > 0, b0, 1), 0.0)
    if "Mb_initial" in s and np.any(s["Mb_initial"] < 0):
        del s["Mb_initial"]               # -1: unknown (continued from an older restart)
    if "Mg" in s and "Mg_D" not in s:
        s["Mg_D"] = s["Mg"].copy()
    if "Mg_D0" not in s and "ell" in s and "Dagg" in s and len(s["Dagg"]) and s["Dagg"][0] > 0:
        ell = s["ell"]
        s["Mg_D0"] = np.log(np.where(ell > 0, ell, 1.0) / s["Dagg"][0]) * (ell > 0)


def mb_used(s, mb=None):
    """The reading of M_b the fits of series s use: mb (default MB) if s has it, else
    'every'."""
    mb = mb or MB
    return mb if f"Mb_{mb}" in s else "every"


def mg_used(s, mg=None):
    mg = mg or MG
    return mg if f"Mg_{mg}" in s else "D"


def use_readings(s, mb=None, mg=None):
    """Put the chosen readings in s["Mb"] and s["Mg"]."""
    if "Mb_every" in s:
        s["Mb"] = s[f"Mb_{mb_used(s, mb)}"]
    if "Mg_D" in s:
        s["Mg"] = s[f"Mg_{mg_used(s, mg)}"]
    return s


def read_series(path, mb=None, mg=None):
    """fix ave/time file: '# TimeStep v_a v_b ...' header line, then rows.  A sweep
    keeps finished points compressed: PATH.gz is read when PATH is not there.  With the
    readings of M_b and M_g as columns, the chosen ones (mb, mg; default MB, MG) in "Mb"
    and "Mg"."""
    if not os.path.isfile(path) and os.path.isfile(path + ".gz"):
        path += ".gz"
    names = None
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        for line in f:
            if line.startswith("# TimeStep"):
                names = [w[2:] if w.startswith(("v_", "c_", "f_")) else w
                         for w in line[1:].split()]
                break
    if names is None:
        raise ValueError(f"{path}: no '# TimeStep' header")
    data = np.loadtxt(path, comments="#", ndmin=2)
    s = {n: data[:, k] for k, n in enumerate(names)}
    add_readings(s)
    return use_readings(s, mb, mg)


def read_profiles(path):
    """fix ave/chunk file (bin/1d, values vx density/number): [(step, array[nbins, 4])],
    columns z, count, vx, number density."""
    out = []
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    k = 0
    while k < len(lines):
        w = lines[k].split()
        step, nch = int(w[0]), int(w[1])
        rows = np.array([[float(x) for x in l.split()[1:5]] for l in lines[k + 1:k + 1 + nch]])
        out.append((step, rows))
        k += nch + 1
    return out


def linfit(x, y):
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(x)
    if n < 3:
        return Fit(float("nan"), float("nan"), float("nan"), float("nan"), float("nan"), n)
    xm, ym = x.mean(), y.mean()
    sxx = ((x - xm) ** 2).sum()
    b = ((x - xm) * (y - ym)).sum() / sxx
    a = ym - b * xm
    res = y - (a + b * x)
    ssr = (res ** 2).sum()
    sst = ((y - ym) ** 2).sum()
    s2 = ssr / (n - 2)
    r2 = 1 - ssr / sst if sst > 0 else (1.0 if ssr == 0 else 0.0)
    return Fit(b, a, math.sqrt(s2 / sxx), math.sqrt(s2 * (1 / n + xm ** 2 / sxx)), r2, n)


def trend_fit(t, y):
    """linfit of samples in time order whose residuals are correlated (a rate fitted to
    M(t): M changes by steps and wanders, so neighbouring samples are not independent).
    The residuals are taken as an AR(1) process: phi, their lag-1 correlation, corrected
    for its first-order bias after a line is removed, -(2 + 4 phi) / n, clipped to
    [0, 1); n_eff = n (1 - phi) / (1 + phi), at least 3; both errors are the independent
    samples' ones times sqrt(n / n_eff), i.e. sqrt((1 + phi) / (1 - phi)), and the
    residual variance is divided by n - 2 n / n_eff instead of n - 2 (the line takes two
    of the n_eff independent samples).  tests/decks/test_agg_errors.py checks the 1-sigma
    coverage on synthetic AR(1) series: 65-72 % for phi 0.6-0.98 and 150-1000 samples.  In
    the limit of a random walk (phi -> 1, n_eff at its floor) the error is about 2/3 of the
    slope's real scatter (coverage near 50 %): a lower bound, as is any error from one
    window whose residuals wander more slowly than the window is long."""
    f = linfit(t, y)
    n = f.n
    if n < 4 or not math.isfinite(f.slope):
        return f
    t = np.asarray(t, float)
    res = np.asarray(y, float) - (f.intercept + f.slope * t)
    ss = float(res @ res)
    phi = float(res[1:] @ res[:-1]) / ss if ss > 0 else 0.0
    phi = min(max(phi + (2.0 + 4.0 * max(phi, 0.0)) / n, 0.0), 1.0 - 1e-12)
    n_eff = max(n * (1.0 - phi) / (1.0 + phi), 3.0)
    # the residuals' scatter misses the part of the noise the line absorbed: two of the
    # n_eff independent samples, not two of n
    k = math.sqrt(n / n_eff * (n - 2.0) / (n - 2.0 * n / n_eff))
    return f._replace(slope_err=f.slope_err * k, intercept_err=f.intercept_err * k,
                      phi=phi, n_eff=n_eff, slope_err_iid=f.slope_err)


def window_rows(series, start=1.0, end=None):
    """(first, last) row index of the fit window, in time: from the first sample whose
    strain reaches `start` to the last one before the strain first passes `end` (the one
    that reaches it exactly included); (0, -1) when the strain never reaches `start`.
    The strain v t / h is not monotone in time when h jumps (it fell from 3.456 to 3.379
    in rk6a2 as it eroded): a window by the value of the strain took samples after its
    end."""
    s = series["strain_now"]
    i0 = np.nonzero(s >= start)[0]
    if len(i0) == 0:
        return 0, -1
    i0 = int(i0[0])
    i1 = len(s) - 1
    if end is not None:
        over = np.nonzero(s[i0:] >= end)[0]
        if len(over):
            k = i0 + int(over[0])
            i1 = k if s[k] <= end else k - 1
    return i0, i1


def steady(series, start=1.0, end=None):
    """Boolean mask of the rows of the fit window (window_rows)."""
    i0, i1 = window_rows(series, start, end)
    idx = np.arange(len(series["strain_now"]))
    return (idx >= i0) & (idx <= i1)


def time_of(series, dt=None):
    """Time (s) of each row: strain h / v, or step * dt if dt is given."""
    if dt is not None:
        return series["TimeStep"] * dt
    v = series["vtop"]
    return series["strain_now"] * series["h"] / np.where(v != 0, v, np.nan)


def rates(series, start=1.0, dt=None, end=None):
    m = steady(series, start, end)
    t = time_of(series, dt)[m]
    gdot = float(np.mean(series["gdot"][m]))
    out = {"gdot": gdot}
    cols = [("K_g", "Mg"), ("K_b", "Mb"), ("K_e", "Me")]
    # every reading beside the chosen one (K_b_every, K_g_D0, ...)
    cols += [(f"K_b_{r}", f"Mb_{r}") for r in MB_READINGS if f"Mb_{r}" in series]
    cols += [(f"K_g_{r}", f"Mg_{r}") for r in MG_READINGS if f"Mg_{r}" in series]
    for key, col in cols:
        if col not in series:
            continue
        f = trend_fit(t, series[col][m])
        out[key] = f
        # normalised rate K t_i = K / gdot (= slope against strain)
        out[key + "_ti"] = f._replace(slope=f.slope / gdot, slope_err=f.slope_err / gdot,
                                      slope_err_iid=f.slope_err_iid / gdot)
    out["mb_reading"], out["mg_reading"] = mb_used(series), mg_used(series)
    return out


def mean_profile(profiles, series, start=1.0, margin=1.0):
    """Count-weighted mean v_x(z) of the profiles whose window lies in the steady part
    (it starts at or after the first sample of strain >= start; the last window if none
    does), heights measured from the bottom wall's crest and normalised by h; the linear
    fit uses the bins at least `margin` <d> away from both crests."""
    steps = series["TimeStep"]
    strain = series["strain_now"]
    i0, i1 = window_rows(series, start)
    s0 = steps[i0] if i1 >= i0 else steps[-1]
    prev = [0] + [step for step, _ in profiles[:-1]]
    sel = [rows for p, (step, rows) in zip(prev, profiles) if p >= s0]
    if not sel:
        sel = [profiles[-1][1]]
    z = sel[0][:, 0]
    cnt = np.sum([r[:, 1] for r in sel], axis=0)
    vsum = np.sum([r[:, 1] * r[:, 2] for r in sel], axis=0)
    vx = np.where(cnt > 0, vsum / np.where(cnt > 0, cnt, 1), np.nan)
    m = steady(series, start)
    if not m.any():
        m = np.ones_like(strain, bool)
    zb = float(np.mean(series["zbot"][m])) + 0.5 * float(np.mean(series["ztop"][m]
                                                                  - series["zbot"][m]
                                                                  - series["h"][m]))
    h = float(np.mean(series["h"][m]))
    d = float(np.mean(series["davg"][m]))
    v = float(np.mean(series["vtop"][m]))
    zeta = (z - zb) / h
    inside = (cnt > 0) & (z - zb >= margin * d) & (zb + h - z >= margin * d)
    fit = linfit(zeta[inside], vx[inside] / v)
    return {"zeta": zeta, "vx_over_v": vx / v, "count": cnt, "inside": inside, "fit": fit,
            "gdot_profile": fit.slope * v / h, "h": h, "v": v, "nprofiles": len(sel)}


def analyse(outdir, start=1.0, dt=None, end=None, series=None):
    """The run in outdir, its means and rates over strain [start, end] (end: the run's).
    `series`: the run's series if the caller has read it already (several windows)."""
    s = series if series is not None else read_series(os.path.join(outdir, "series.dat"))
    m = steady(s, start, end)
    res = {"series": s, "start": start, "steady_rows": int(m.sum()),
           "strain_end": float(s["strain_now"][-1])}
    if m.sum() < 3:
        res["start"] = float(0.5 * s["strain_now"][-1])
        m = steady(s, res["start"])
        res["note"] = f"fewer than 3 rows after strain {start}: steady part taken from strain {res['start']:.2f}"
    for k in ("I", "xi", "h", "davg", "gdot", "Pavg", "tauavg", "vtop", "Fn", "Ft", "ncl"):
        res[k] = float(np.mean(s[k][m]))
        res[k + "_sd"] = float(np.std(s[k][m]))
    res["mu_eff"] = res["tauavg"] / res["Pavg"]
    res["end"] = end
    res.update(rates(s, res["start"], dt, end if m.sum() >= 3 and end is not None else None))
    res["wet0"] = float(s["Nwet0"][m][0]) if "Nwet0" in s else float("nan")
    res["bonds0"] = float(s["B0"][m][0]) if "B0" in s else float("nan")
    prof = os.path.join(outdir, "profile.dat")
    if os.path.exists(prof):
        res["profile"] = mean_profile(read_profiles(prof), s, res["start"])
    import shear_rate    # here: shear_rate imports this module
    return shear_rate.use_measured(res, outdir, GDOT)


def summary_text(r):
    L = [f"agglomerate-shear run: steady part strain >= {r['start']:.2f} "
         f"({r['steady_rows']} samples, run to strain {r['strain_end']:.2f})"]
    if "note" in r:
        L.append("note: " + r["note"])
    L.append(f"I   = {r['I']:.4f} at the shear rate {r['gdot_reading']} = {r['gdot_ratio']:.3f} v/h "
             f"(gdot = {r['gdot']:.4g} 1/s); nominal I = {r['I_nominal']:.4f} at gdot = v/h = "
             f"{r['gdot_nominal']:.4g} 1/s, <d> = {r['davg']:.5g} m, "
             f"h = {r['h']:.5g} m = {r['h'] / r['davg']:.2f} <d>")
    L.append(f"xi  = {r['xi']:.4f}")
    L.append(f"P_top = {r['Pavg']:.2f} Pa (sd of {r['steady_rows']} interval means {r['Pavg_sd']:.1f}), "
             f"shear stress {r['tauavg']:.2f} Pa, "
             f"mu_eff = {r['mu_eff']:.3f}")
    if "profile" in r:
        p = r["profile"]
        L.append(f"velocity profile: linear fit R^2 = {p['fit'].r2:.4f}, "
                 f"gdot from profile = {p['gdot_profile']:.4g} 1/s "
                 f"({p['gdot_profile'] / r['gdot_nominal']:.3f} of v/h), {p['nprofiles']} profiles")
    L.append(f"initial wet particles {r['wet0']:.0f}, initial bonds {r['bonds0']:.0f}; "
             f"at the end: M_g {r['series']['Mg'][-1]:.4g}, M_b {r['series']['Mb'][-1]:.4g}, "
             f"M_e {r['series']['Me'][-1]:.4g}, clusters of >= 2 wet particles: at most "
             f"{np.max(r['series']['ncl']):.0f}")
    L.append(f"dry-wet contacts: <F_n> = {r['Fn']:.3f}, <|F_t|> = {r['Ft']:.3f} "
             f"(units of sigma_p <d>^2 at the start of shear)")
    for k, name in (("K_g", "elongation"), ("K_b", "breakage"), ("K_e", "erosion")):
        f, g = r[k], r[k + "_ti"]
        gn = r.get(k + "_ti_nominal", g)
        L.append(f"{k} = {f.slope:.5g} +- {f.slope_err:.2g} 1/s   {k} t_i = {g.slope:.5g} +- "
                 f"{g.slope_err:.2g} (nominal t_i = h/v: {gn.slope:.5g})   ({name}, fit R^2 = "
                 f"{f.r2:.3f}, n = {f.n}, residuals' lag-1 correlation {f.phi:.2f}, n_eff = "
                 f"{f.n_eff:.1f}; as independent samples +- {g.slope_err_iid:.2g})")
    L.append(readings_text(r))
    return "\n".join(L) + "\n"


def readings_text(r):
    """K_b t_i of every reading of M_b and K_g t_i with D and D0 (those the series has)."""
    def one(k):
        f = r.get(k + "_ti")
        return f"{f.slope:.5g} +- {f.slope_err:.2g}" if f else "not in the series"
    b = ", ".join(f"{x} {one('K_b_' + x)}" for x in MB_READINGS)
    g = ", ".join(f"{x} {one('K_g_' + x)}" for x in MG_READINGS)
    return (f"K_b t_i by reading of M_b: {b} (fits use: {r['mb_reading']})\n"
            f"K_g t_i with D and D0: {g} (fits use: {r['mg_reading']})")


def plot(r, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = r["series"]
    if "profile" in r:
        p = r["profile"]
        fig, ax = plt.subplots(figsize=(4.5, 5))
        ok = p["count"] > 0
        ax.plot(p["vx_over_v"][ok], p["zeta"][ok], "o", ms=4, label="flow particles")
        zz = np.linspace(0, 1, 50)
        f = p["fit"]
        ax.plot(f.intercept + f.slope * zz, zz, "-", label=f"linear fit, $R^2$ = {f.r2:.3f}")
        ax.axhline(0, color="gray", lw=0.8)
        ax.axhline(1, color="gray", lw=0.8)
        ax.set_xlabel("$v_x / v$")
        ax.set_ylabel("height above bottom wall crest / $h$")
        ax.set_title(f"steady profile (strain $\\geq$ {r['start']:.1f})")
        ax.legend(loc="upper left", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, "profile.png"), dpi=120)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    g = s["strain_now"]
    for col, lab in (("Mg", "$M_g$ elongation"), ("Mb", "$M_b$ breakage"), ("Me", "$M_e$ erosion")):
        ax.plot(g, s[col], label=lab)
        k = {"Mg": "K_g", "Mb": "K_b", "Me": "K_e"}[col]
        f = r[k + "_ti"]
        gg = g[g >= r["start"]]
        if len(gg) and math.isfinite(f.slope):
            # the fit against time, drawn against strain (t = strain / gdot)
            ft = r[k]
            ax.plot(gg, ft.intercept + ft.slope * gg / r.get("gdot_nominal", r["gdot"]), "k--", lw=0.8)
    ax.axvline(r["start"], color="gray", lw=0.8, ls=":")
    ax.set_xlabel("shear strain $\\dot\\gamma t$")
    ax.set_ylabel("M")
    ax.set_title(f"I = {r['I']:.3f}, $\\xi$ = {r['xi']:.2f} (dashed: linear fits)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "measures.png"), dpi=120)
    plt.close(fig)


def add_reading_options(ap):
    """--mb, --mg and --gdot for the command-line tools that fit rates."""
    import shear_rate
    shear_rate.add_gdot_option(ap)
    ap.add_argument("--mb", choices=MB_READINGS, default=MB,
                    help="reading of M_b for the fits (doc/fix_agglomerate.rst; default %(default)s; "
                         "a series without it falls back to 'every')")
    ap.add_argument("--mg", choices=MG_READINGS, default=MG,
                    help="M_g with the current D or with D0 for the fits (default %(default)s)")


def set_readings(args):
    global MB, MG, GDOT
    MB, MG = args.mb, args.mg
    GDOT = getattr(args, "gdot", GDOT)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("outdir")
    ap.add_argument("--steady", type=float, default=1.0, help="strain where the steady part starts")
    ap.add_argument("--no-plots", action="store_true")
    add_reading_options(ap)
    a = ap.parse_args(argv)
    set_readings(a)
    r = analyse(a.outdir, a.steady)
    text = summary_text(r)
    with open(os.path.join(a.outdir, "summary.txt"), "w") as f:
        f.write(text)
    if not a.no_plots:
        plot(r, a.outdir)
    print(text, end="")
    return r


if __name__ == "__main__":
    main()
