"""Scaling analysis of a sweep over (I, xi): data collapse, master curves and the
erosion phase diagram (SPEC sections 5-7).  numpy and matplotlib only.

Conventions (also in examples/agglomerate-shear/README.md):
  For each mode m in g (elongation), b (breakage), e (erosion) the normalised rate
  y = K_m t_i is plotted against the combination

      X_m = I^alpha_m * xi^beta_m,   beta_g = beta_b = +1,  beta_e = -1,

  and alpha_m is searched, not assumed.  The study (SPEC 7): the normalised rates of g
  and b fall as I grows and collapse on X = xi I (alpha_g = alpha_b = +1, beta = +1)
  with power laws of negative exponent (n_g, n_b < 0); only the raw rates K = (K t_i)
  gdot grow with I.  Erosion collapses on I^(1/4)/xi, i.e. alpha_e = 1/4.
  Master curves:
      g, b:  y = A X^n                                  (power law)
      e:     y = A (X - X0)^n  for X > X0,  0 otherwise  (truncated power law)
  The erosion threshold X0 gives the borderline X = X0 in the (I, xi) plane:
      xi_c(I) = (I / I0)^alpha_e    with  I0 = X0^(1/alpha_e),
  so I0 is the threshold inertial number at xi = 1.

Collapse quality (what is minimised over alpha): the points are grouped in curves of
equal xi; each curve is interpolated linearly in (log X, log y) and the quality is the
mean squared log-difference between every point of the other curves that falls inside
its range and the interpolation (Bhattacharjee and Seno, J. Phys. A 34 (2001) 6375).
A perfect collapse gives 0.  Points with y <= 0 (no erosion) carry no logarithm and
are left out of the collapse of e; they enter the threshold fit.
Uncertainties: alpha by a parametric bootstrap (each y redrawn within its error),
the master-curve parameters from the least-squares covariance.
"""
import json
import math

import numpy as np

BETA = {"g": 1.0, "b": 1.0, "e": -1.0}
MODES = ("g", "b", "e")


# ---- collapse ---------------------------------------------------------------------------
def interp_quadratic(xq, xc, yc):
    """Piecewise quadratic interpolation through the three nearest nodes (linear for
    two nodes): less bias than linear on curved master curves such as the truncated
    power law near its threshold."""
    if len(xc) < 3:
        return np.interp(xq, xc, yc)
    k = np.clip(np.searchsorted(xc, xq), 1, len(xc) - 1)
    # centre the three-node stencil on the nearer side
    left = np.where((k >= 2) & ((k == len(xc) - 1) | (xq - xc[k - 1] < xc[k] - xq)), k - 2, k - 1)
    left = np.clip(left, 0, len(xc) - 3)
    x0, x1, x2 = xc[left], xc[left + 1], xc[left + 2]
    y0, y1, y2 = yc[left], yc[left + 1], yc[left + 2]
    l0 = (xq - x1) * (xq - x2) / ((x0 - x1) * (x0 - x2))
    l1 = (xq - x0) * (xq - x2) / ((x1 - x0) * (x1 - x2))
    l2 = (xq - x0) * (xq - x1) / ((x2 - x0) * (x2 - x1))
    return y0 * l0 + y1 * l1 + y2 * l2


def collapse_quality(logI, logxi, logy, groups, alpha, beta):
    """Mean squared distance of the points to the other curves' interpolations."""
    x = alpha * logI + beta * logxi
    total, count = 0.0, 0
    curves = []
    for g in np.unique(groups):
        sel = groups == g
        if sel.sum() < 2:
            continue
        order = np.argsort(x[sel])
        curves.append((x[sel][order], logy[sel][order], g))
    for xc, yc, g in curves:
        other = groups != g
        xo, yo = x[other], logy[other]
        inside = (xo >= xc[0]) & (xo <= xc[-1])
        if not inside.any():
            continue
        d = yo[inside] - interp_quadratic(xo[inside], xc, yc)
        total += float((d * d).sum())
        count += int(inside.sum())
    if count < 2:
        return math.inf, count
    return total / count, count


def best_alpha(logI, logxi, logy, groups, beta, lo=-3.0, hi=3.0, n=301):
    """Grid search of alpha followed by a golden-section refinement."""
    grid = np.linspace(lo, hi, n)
    q = np.array([collapse_quality(logI, logxi, logy, groups, a, beta)[0] for a in grid])
    k = int(np.argmin(q))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, n - 1)]
    phi = (math.sqrt(5) - 1) / 2
    f = lambda al: collapse_quality(logI, logxi, logy, groups, al, beta)[0]
    c, d = b - phi * (b - a), a + phi * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(40):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - phi * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + phi * (b - a)
            fd = f(d)
    al = 0.5 * (a + b)
    return al, f(al), grid, q


def log_curves(I, xi, y):
    """The points with a positive rate, in logarithms, grouped in curves of equal xi:
    (mask, log I, log xi, log y, group labels)."""
    ok = (y > 0) & np.isfinite(y)
    logxi = np.log(xi[ok])
    return ok, np.log(I[ok]), logxi, np.log(y[ok]), np.round(logxi, 6)


def collapse(I, xi, y, yerr, beta, nboot=100, seed=1):
    """alpha that best collapses y(I, xi) onto one curve of I^alpha xi^beta, with a
    bootstrap error.  Only points with y > 0 are used."""
    I, xi, y, yerr = map(lambda a: np.asarray(a, float), (I, xi, y, yerr))
    ok, logI, logxi, logy, groups = log_curves(I, xi, y)
    if ok.sum() < 4:
        raise ValueError(f"{int(ok.sum())} points with a positive rate: too few to collapse")
    alpha, quality, grid, q = best_alpha(logI, logxi, logy, groups, beta)
    rng = np.random.default_rng(seed)
    boots = []
    rel = np.abs(yerr[ok]) / y[ok]
    for _ in range(nboot):
        yb = y[ok] * np.exp(rel * rng.standard_normal(ok.sum()))
        ab, _, _, _ = best_alpha(logI, logxi, np.log(yb), groups, beta, n=121)
        boots.append(ab)
    err = float(np.std(boots)) if boots else float("nan")
    return {"alpha": float(alpha), "alpha_err": err, "quality": float(quality),
            "grid": grid, "qgrid": q, "npoints": int(ok.sum())}


# ---- master curves ----------------------------------------------------------------------
def _wls(x, y, w):
    """Weighted straight line y = a + b x; returns (a, b, cov) with the covariance
    scaled by the reduced chi^2 (errors of the data may be underestimated)."""
    A = np.vstack([np.ones_like(x), x]).T
    W = np.diag(w)
    cov = np.linalg.inv(A.T @ W @ A)
    p = cov @ A.T @ W @ y
    res = y - A @ p
    dof = max(len(x) - 2, 1)
    chi2 = float(res @ W @ res) / dof
    return p[0], p[1], cov * max(chi2, 1e-300)


def _wls_scatter(x, y, sig):
    """Straight line through (x, y) whose points have errors sig, plus an intrinsic
    scatter s common to all points, found so that the reduced chi^2 with errors
    sqrt(sig^2 + s^2) is 1 (s = 0 if the errors already account for the residuals).
    Without it, a few points whose slope errors are tiny (long, smooth runs) carry all
    the weight whenever the points scatter more than their own errors, and the line
    misses the others.  Returns (a, b, cov, s)."""
    n = len(x)
    def chi2r(s2):
        w = 1.0 / (sig ** 2 + s2)
        a, b, _ = _wls(x, y, w)
        return float((((y - a - b * x) ** 2) * w).sum()) / max(n - 2, 1)
    s2 = 0.0
    if n > 2 and chi2r(0.0) > 1.0:
        lo, hi = 0.0, float(np.var(y)) + float(np.max(sig)) ** 2 + 1e-300
        while chi2r(hi) > 1.0:
            hi *= 4.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if chi2r(mid) > 1.0 else (lo, mid)
        s2 = hi
    a, b, cov = _wls(x, y, 1.0 / (sig ** 2 + s2))
    return a, b, cov, math.sqrt(s2)


def fit_power_law(X, y, yerr):
    """y = A X^n by weighted least squares in log-log, with the intrinsic scatter of
    _wls_scatter (returned as "scatter": relative, since it is added in log y)."""
    X, y, yerr = map(lambda a: np.asarray(a, float), (X, y, yerr))
    ok = (y > 0) & (X > 0)
    lx, ly = np.log(X[ok]), np.log(y[ok])
    sig = np.where(yerr[ok] > 0, yerr[ok] / y[ok], 1.0)
    a, b, cov, sc = _wls_scatter(lx, ly, sig)
    A = math.exp(a)
    return {"A": A, "A_err": A * math.sqrt(cov[0, 0]), "n": float(b), "n_err": math.sqrt(cov[1, 1]),
            "scatter": sc}


def fit_truncated_power_law(X, y, yerr, eroding):
    """y = A (X - X0)^n above the threshold X0, 0 below.  X0 is scanned over [0, X_max);
    a point is misclassified when it erodes below X0 or does not erode above it.  The
    chosen X0 has the fewest misclassified points and, among those, the smallest chi^2
    of the weighted log-log fit of (A, n) through the eroding points above it (at least
    3).  The error of X0 is the half width of the range of X0 with the same
    misclassification count whose chi^2 is within one reduced chi^2 of the minimum."""
    X, y, yerr = map(lambda a: np.asarray(a, float), (X, y, yerr))
    eroding = np.asarray(eroding, bool)
    if eroding.sum() < 3:
        raise ValueError("fewer than 3 eroding points: no threshold fit")
    Xe_sorted = np.sort(X[eroding])
    grid = np.linspace(0.0, Xe_sorted[-3] * (1 - 1e-9), 1200)
    results = []
    for X0 in grid:
        above = eroding & (X > X0)
        if above.sum() < 3:
            continue
        sig = np.where(yerr[above] > 0, yerr[above] / y[above], 1.0)
        lx = np.log(X[above] - X0)
        ly = np.log(y[above])
        a, b, cov = _wls(lx, ly, 1.0 / sig ** 2)
        chi2 = float((((ly - (a + b * lx)) / sig) ** 2).sum())
        wrong = int(((X > X0) & ~eroding).sum() + ((X <= X0) & eroding).sum())
        results.append((wrong, chi2, X0, a, b, cov, int(above.sum())))
    wrong_min = min(r[0] for r in results)
    best = min((r for r in results if r[0] == wrong_min), key=lambda r: r[1])
    wrong, chi2, X0, a, b, cov, nabove = best
    s2 = max(chi2 / max(nabove - 3, 1), 1e-12)
    near = np.array([r[2] for r in results if r[0] == wrong_min and r[1] <= chi2 + s2])
    X0_err = 0.5 * (near.max() - near.min()) if near.size > 1 else 0.0
    # the master curve through the eroding points above X0, with their intrinsic scatter
    above = eroding & (X > X0)
    sig = np.where(yerr[above] > 0, yerr[above] / y[above], 1.0)
    a, b, cov, sc = _wls_scatter(np.log(X[above] - X0), np.log(y[above]), sig)
    A = math.exp(a)
    return {"A": A, "A_err": A * math.sqrt(cov[0, 0]), "n": float(b), "n_err": math.sqrt(cov[1, 1]),
            "X0": float(X0), "X0_err": float(X0_err), "misclassified": wrong, "scatter": sc}


# ---- the whole analysis -----------------------------------------------------------------
def own_err(r, m):
    """The standard error of a point's own slope, K{m}_ti_serr, where it is given apart from
    K{m}_ti_err (which may add the scatter between realisations: fixed_time.py); whether a
    point erodes is a fact of its own runs, not of the noise of other points' realisations."""
    return r.get(f"K{m}_ti_serr", r[f"K{m}_ti_err"])


def eroding(r, floor=0.0):
    """A point erodes when its K_e t_i is above `floor` and more than twice its own slope's
    error: the one criterion of the threshold fits, the phase diagram and the checks."""
    return bool(r["Ke_ti"] > floor and r["Ke_ti"] > 2 * abs(own_err(r, "e")))


def analyse(rows, nboot=100, erosion_floor=None):
    """rows: list of dicts with I, xi, Kg_ti, Kg_ti_err, Kb_ti, ..., Ke_ti_err (the errors
    that weigh the fits), optionally Ke_ti_serr (own_err) and dispersed (bool).  Returns
    the fits dictionary (fits.json content)."""
    use = [r for r in rows if not r.get("dispersed", False)]
    I = np.array([r["I"] for r in use])
    xi = np.array([r["xi"] for r in use])
    fits, extra = {}, {"notes": []}
    for m in MODES:
        try:
            _analyse_mode(m, use, I, xi, fits, extra, nboot, erosion_floor)
        except (ValueError, np.linalg.LinAlgError) as err:
            # too few usable points for this mode: its entries are NaN, the others stand
            for k in (f"alpha_{m}", f"A_{m}", f"n_{m}") + (("I0",) if m == "e" else ()):
                fits[k], fits[k + "_err"] = math.nan, math.nan
            if m == "e":
                extra["X0"], extra["X0_err"], extra["misclassified"] = math.nan, math.nan, -1
            extra[m] = None
            extra["notes"].append(f"{m}: {err}")
    return fits, extra


def misclassified(X, eroding):
    """Fewest points on the wrong side of any threshold X0 (eroding above it)."""
    order = np.argsort(X)
    er = np.asarray(eroding, bool)[order]
    # threshold after the k-th smallest point: wrong = eroding at or below + dry above
    below_er = np.concatenate([[0], np.cumsum(er)])
    above_dry = np.concatenate([[0], np.cumsum((~er)[::-1])])[::-1]
    return int(np.min(below_er + above_dry))


def separating_alpha(I, xi, eroding, c, y, lo=-3.0, hi=3.0, n=601):
    """alpha for erosion: the collapse optimum c if it separates eroding from
    non-eroding runs as well as any alpha does, else the best-collapsing alpha among
    those that do; its error is half the width of the separating range."""
    grid = np.linspace(lo, hi, n)
    wrong = np.array([misclassified(I ** a * xi ** BETA["e"], eroding) for a in grid])
    best = wrong.min()
    ok = grid[wrong == best]
    if lo < c["alpha"] < hi and misclassified(I ** c["alpha"] * xi ** BETA["e"], eroding) == best:
        return c    # the collapse optimum already separates as well as any alpha
    _, logI, logxi, logy, groups = log_curves(I, xi, y)
    q = np.array([collapse_quality(logI, logxi, logy, groups, a, BETA["e"])[0] for a in ok])
    k = int(np.argmin(q)) if np.isfinite(q).any() else len(ok) // 2
    out = dict(c)
    out["alpha"] = float(ok[k])
    # uncertainty: the half width of the separating range
    out["alpha_err"] = float(0.5 * (ok.max() - ok.min())) if ok.size > 1 else float(grid[1] - grid[0])
    out["quality"] = float(q[k]) if np.isfinite(q).any() else math.inf
    out["separation"] = int(best)
    return out


def _analyse_mode(m, use, I, xi, fits, extra, nboot, erosion_floor):
    y = np.array([r[f"K{m}_ti"] for r in use])
    e = np.array([r[f"K{m}_ti_err"] for r in use])
    if m == "e":
        floor = erosion_floor if erosion_floor is not None else 0.0
        erodes = np.array([eroding(r, floor) for r in use], bool)
        yc = np.where(erodes, y, 0.0)
    else:
        yc = y
    c = collapse(I, xi, yc, e, BETA[m], nboot=nboot)
    if m == "e":
        # the master curve of erosion is truncated at a threshold, so the combination
        # must also separate eroding from non-eroding runs: among the alphas with the
        # fewest points on the wrong side of the best threshold, the best collapse
        c = separating_alpha(I, xi, erodes, c, yc)
    X = I ** c["alpha"] * xi ** BETA[m]
    p = fit_truncated_power_law(X, yc, e, erodes) if m == "e" else fit_power_law(X, yc, e)
    if p["scatter"] > 0 and nboot > 0:
        # the runs scatter about the master curve more than their slope errors say: the
        # bootstrap of alpha redraws each rate within that scatter too
        eff = np.sqrt(e ** 2 + (p["scatter"] * np.abs(yc)) ** 2)
        c2 = collapse(I, xi, yc, eff, BETA[m], nboot=nboot)
        c = dict(c, alpha_err=max(c["alpha_err"], c2["alpha_err"]))
    fits[f"alpha_{m}"] = c["alpha"]
    fits[f"alpha_{m}_err"] = c["alpha_err"]
    if m == "e":
        X0 = p["X0"]
        a = c["alpha"]
        # alpha = 0: the threshold X0 does not involve I, and I0 is not defined
        I0 = (X0 ** (1.0 / a) if a != 0 else math.nan) if X0 > 0 else 0.0
        # error propagation of I0 = X0^(1/alpha)
        dI0 = 0.0 if a != 0 else math.nan
        if X0 > 0 and a != 0:
            dI0 = I0 * math.hypot(p["X0_err"] / (a * X0), math.log(X0) * c["alpha_err"] / a ** 2)
        fits["I0"], fits["I0_err"] = I0, dI0
        extra["X0"], extra["X0_err"], extra["misclassified"] = X0, p["X0_err"], p["misclassified"]
    fits[f"A_{m}"], fits[f"A_{m}_err"] = p["A"], p["A_err"]
    fits[f"n_{m}"], fits[f"n_{m}_err"] = p["n"], p["n_err"]
    fits[f"scatter_{m}"] = p["scatter"]
    extra[m] = c


def write_fits(path, fits, meta=None):
    out = {k: float(v) for k, v in fits.items()}
    if meta:
        out["conventions"] = meta
    with open(path, "w") as f:
        json.dump(out, f, indent=2, sort_keys=True)


CONVENTIONS = ("X_m = I^alpha_m * xi^beta_m with beta_g = beta_b = 1, beta_e = -1; "
               "g, b: K t_i = A X^n; e: K t_i = A (X - X0)^n above X0, 0 below; "
               "I0 = X0^(1/alpha_e): borderline xi = (I/I0)^alpha_e; "
               "the study: alpha_g = alpha_b = +1 (X = xi I) with n_g, n_b < 0 "
               "(K t_i falls with I), alpha_e = 1/4")


# ---- figures ----------------------------------------------------------------------------
def tidy_log_axes(ax):
    """Log axes whose tick labels do not overlap: labels on the decades only, or on 1, 2
    and 5 times them when an axis spans less than two decades."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        if axis.get_scale() != "log" or min(lim) <= 0:
            continue
        span = math.log10(max(lim) / min(lim))
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if span < 2.0 else (1.0,)))
        axis.set_major_formatter(fmt)
        axis.set_minor_formatter(NullFormatter())


def plot_all(rows, fits, extra, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    I = np.array([r["I"] for r in rows])
    xi = np.array([r["xi"] for r in rows])
    disp = np.array([bool(r.get("dispersed", False)) for r in rows])
    xis = np.unique(np.round(xi, 6))
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(xis)))
    names = {"g": "elongation $K_g t_i$", "b": "breakage $K_b t_i$", "e": "erosion $K_e t_i$"}

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, m in zip(axes, MODES):
        if not any(r[f"K{m}_ti"] > 0 for r in rows):
            ax.set_title(names[m] + ": no positive rate", fontsize=9)
            continue
        for c, x0 in zip(colours, xis):
            s = (np.round(xi, 6) == x0) & ~disp
            y = np.array([r[f"K{m}_ti"] for r in rows])[s]
            e = np.array([r[f"K{m}_ti_err"] for r in rows])[s]
            o = np.argsort(I[s])
            pos = y[o] > 0
            ax.errorbar(I[s][o][pos], y[o][pos], yerr=e[o][pos], fmt="o-", color=c, ms=4,
                        label=f"ξ = {x0:.2g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("inertial number I")
        ax.set_ylabel("normalised rate $K\\,t_i$")
        ax.set_title(names[m])
        tidy_log_axes(ax)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{outdir}/rates.png", dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, m in zip(axes, MODES):
        a = fits[f"alpha_{m}"]
        if not math.isfinite(a):
            ax.set_title(names[m] + ": too few points to collapse", fontsize=9)
            continue
        X = I ** a * xi ** BETA[m]
        y = np.array([r[f"K{m}_ti"] for r in rows])
        ye = np.array([r[f"K{m}_ti_err"] for r in rows])
        for c, x0 in zip(colours, xis):
            s = (np.round(xi, 6) == x0) & ~disp & (y > 0)
            # error bars clipped at the axis: a lower bar below zero has no logarithm
            lo = np.minimum(ye[s], 0.95 * y[s])
            ax.errorbar(X[s], y[s], yerr=[lo, ye[s]], fmt="o", color=c, ms=4, capsize=2,
                        label=f"ξ = {x0:.2g}")
        xs = np.geomspace(X[~disp].min(), X[~disp].max(), 200)
        if m == "e":
            X0 = extra["X0"]
            xs = np.geomspace(max(X0 * 1.001, X[~disp].min()), X[~disp].max(), 200)
            ax.plot(xs, fits["A_e"] * np.clip(xs - X0, 1e-300, None) ** fits["n_e"], "k-",
                    label=f"fit {fits['A_e']:.2g} (X − {X0:.2g})^{fits['n_e']:.2f}")
            ax.axvline(X0, color="k", ls=":")
        else:
            ax.plot(xs, fits[f"A_{m}"] * xs ** fits[f"n_{m}"], "k-",
                    label=f"fit {fits[f'A_{m}']:.2g} X^{fits[f'n_{m}']:.2f}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"$I^{{{a:.2f}}}\\,\\xi^{{{BETA[m]:+g}}}$")
        ax.set_ylabel("normalised rate $K\\,t_i$")
        ax.set_title(names[m] + f"  (α = {a:.2f} ± {fits[f'alpha_{m}_err']:.2f})", fontsize=9)
        ax.legend(fontsize=7)
        tidy_log_axes(ax)
    fig.tight_layout()
    fig.savefig(f"{outdir}/collapse.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    er = np.array([eroding(r) for r in rows], bool) & ~disp
    ax.plot(I[er], xi[er], "o", color="tab:red", label="erosion")
    ax.plot(I[~er & ~disp], xi[~er & ~disp], "s", mfc="none", color="tab:blue", label="no erosion")
    # the legend names the dispersed class even when no run is in it
    ax.plot(I[disp], xi[disp], "x", color="k",
            label="dispersed at once" + ("" if disp.any() else " (none)"))
    Is = np.geomspace(I.min() / 2, I.max() * 2, 100)
    if fits.get("I0", 0) > 0:
        ax.plot(Is, (Is / fits["I0"]) ** fits["alpha_e"], "k--",
                label=f"borderline ξ = (I / {fits['I0']:.1g})^{fits['alpha_e']:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(xi.min() / 1.5, xi.max() * 1.5)
    ax.set_xlabel("inertial number I")
    ax.set_ylabel("cohesion index ξ")
    # outside the axes: inside, it hides the runs in a corner of the grid
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    ax.set_title("erosion phase diagram")
    tidy_log_axes(ax)
    fig.tight_layout()
    fig.savefig(f"{outdir}/phase_diagram.png", dpi=120)
    plt.close(fig)


def write_table(rows, outdir, columns):
    with open(f"{outdir}/results.csv", "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(repr(r[c]) if not isinstance(r[c], str) else r[c] for c in columns) + "\n")
    with open(f"{outdir}/results.md", "w") as f:
        f.write("| " + " | ".join(columns) + " |\n")
        f.write("|" + "---|" * len(columns) + "\n")
        for r in rows:
            cells = []
            for c in columns:
                v = r[c]
                cells.append(f"{v:.4g}" if isinstance(v, float) else str(v))
            f.write("| " + " | ".join(cells) + " |\n")
