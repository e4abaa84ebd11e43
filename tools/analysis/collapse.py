"""The direct test of the study's collapse on xi*I (issue 22): pairs of runs at equal xi*I
whose I differ by 4x or more.  If alpha = 1 (SPEC 7: K_g t_i and K_b t_i are functions of
xi*I only), both runs of a pair give the same K t_i within their scatter.

For each finished point of DIR/points.txt (tools/run/run-sweep.sh), the rates of
agg_analysis.analyse (steady from strain 1, M_b and M_g in the readings chosen, I and t_i
at the shear rate measured at the agglomerate's height unless --gdot says otherwise)
beside the study's fitted laws at that point (the numbers quoted in issue 22):

    K_g t_i = 6.5e-4 (xi I)^-0.88,  K_b t_i = 3.0e-3 (xi I)^-0.65,
    K_e t_i = 4.5e-2 ((I^(1/4)/xi)^1.4 - 0.052^1.4)   (0 below the threshold)

Pairs: points of the same scene (size, bridge formation, k_n, no perturbation) whose
nominal xi*I agree to 1 %.  The verdict of a pair on mode m compares the two rates after
moving the second to the first's xi*I along a power law of exponent n (the fit of all
points of that scene, or the study's if they are too few): with the nominal rates the two
xi*I are equal by design and n plays no part.  The residual

    r = ln y1 - ln y2 - n (ln X1 - ln X2)

has the error sqrt(s1^2 + s2^2), s the relative error of each rate: its slope error
(corrected for the correlation of successive samples: agg_analysis.trend_fit) and the
realisation scatter (the relative sd of K t_i over the realisations of DIR when it has
two or more, else the fixed-time sweep's scatter model, --scatter fits.json).  |r| / error
below 2: the pair collapses.

alpha fitted from the points of one scene: ln y = c0 + c_I ln I + c_xi ln xi by weighted
least squares, alpha = beta c_I / c_xi (beta = +1 for g and b, -1 for e, eroding points
only for e; runs that dispersed at once have no steady part and are left out, as in
fixed_time.py), its error by propagation of the fit's covariance.

Twins (twin_table): a run with bridge formation on contact, or with k_n other than 10^5,
beside the runs of the same point that have the collapse test's scene (formation none,
k_n 10^5; all realisations), each group fitted again over one window (to its earliest
end): K t_i of the twin over the mean of the references, what re-formation and stiffness do
(issue 22: "the same pair run with formation on contact", "one stiffness check").
--twins-from DIR2 adds the runs of another sweep as twins (never as references): the
reduced fixed-time sweep ran with formation on contact at three of the reduced points.

    /usr/bin/python3 tools/analysis/collapse.py DIR [--gdot agg|central|whole|nominal] [--scatter FITS]
        [--twins-from DIR2]
writes DIR/results/collapse.md, collapse.json, curves.png (M against strain, the study's
figures 3 and 4), pairs.png and twins.png (each twin beside its references).  collapse.md also holds the size factor (each paper-size
run's K t_i over the reduced run's at the same point, size_factors) and SPEC 7 run by run
(fate, lumps, clusters, linearity of M_g and M_b, dry-wet forces).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402
import fixed_time  # noqa: E402
import observations  # noqa: E402
import shear_rate  # noqa: E402
import sweep  # noqa: E402

MODES = ("g", "b", "e")
BETA = {"g": 1.0, "b": 1.0, "e": -1.0}
# the study's laws as quoted in issue 22 (SPEC 7 gives their form)
STUDY = {"g": (6.5e-4, -0.88), "b": (3.0e-3, -0.65), "e": (4.5e-2, 1.4, 0.052)}
# pairs at nominal xi*I equal within 10 %: the third pair, (0.04, 8) and (0.15, 2),
# is 0.32 against 0.30, and the fixed-time grid's I = 0.3 row pairs so with I = 0.08; the
# verdict's residual moves each rate along the power law by the difference (pair_verdict)
PAIR_TOL = 0.1


def study_law(m, I, xi):
    """The study's fitted K_m t_i at (I, xi)."""
    if m == "e":
        A, n, X0 = STUDY["e"]
        X = I ** 0.25 / xi
        return A * max(X ** n - X0 ** n, 0.0)
    A, n = STUDY[m]
    return A * (xi * I) ** n


# the bridge volume / V(d_min sphere) of params.in (SPEC 8's choice), the scene's default
VBF = 5e-3


def point_meta(spec):
    """Scene of a points.txt line: {'name', 'size', 'formation', 'kn', 'Vbf', 'perturb', vars}."""
    w = spec.split()
    v = {w[k + 1]: w[k + 2] for k in range(1, len(w) - 2) if w[k] == "-var"}
    return {"name": w[0], "size": v.get("size", "reduced"), "formation": v.get("formation", "contact"),
            "kn": float(v.get("kn", "1e6")), "Vbf": float(v.get("Vbf", VBF)), "perturb": int(v.get("perturb", "0")),
            "I_target": float(v["I_target"]), "gamma_s": float(v["gamma_s"]), "vars": v}


def scene_key(p):
    """(size, formation, k_n, V_b / V(d_min sphere)): runs of one scene pair and fit together."""
    return (p["size"], p["formation"], p["kn"], p.get("Vbf", VBF))


def scene_label(key):
    size, form, kn, vbf = key
    return (f"{size}, formation {form}, k_n {kn:.0e}".replace("e+0", "e") + " N/m"
            + ("" if math.isclose(vbf, VBF) else f", V_b {vbf:g} V(d_min)"))


def read_points(d):
    with open(os.path.join(d, "points.txt")) as f:
        return [point_meta(x) for x in f.read().splitlines() if x.strip() and not x.startswith("#")]


def finished(d, p):
    """A run that ended (NAME/done) or one that stopped before its end and cannot be
    continued (NAME/stopped: why, in a line; its series is analysed as far as it goes and
    the tables say so)."""
    run = os.path.join(d, p["name"])
    ended = os.path.isfile(os.path.join(run, "done")) or stopped_reason(d, p) is not None
    return ended and (os.path.isfile(os.path.join(run, "series.dat.gz"))
                      or os.path.isfile(os.path.join(run, "series.dat")))


def stopped_reason(d, p):
    """The line of NAME/stopped, or None for a run that reached its end."""
    path = os.path.join(d, p["name"], "stopped")
    if os.path.isfile(os.path.join(d, p["name"], "done")) or not os.path.isfile(path):
        return None
    with open(path) as f:
        return f.read().strip() or "stopped before its end"


def analyse_point(d, p, start=1.0, window="half", end_at=None):
    """One run's rates from strain `start` to its end, or (window 'half') to the last
    sample before half its members are eroded: a straight line through a run that ends
    eroded away measures the run's length, not a rate (fixed_time.py, 'before half
    eroded').  end_at: end there at the latest (twins compares runs over one window)."""
    run = os.path.join(d, p["name"])
    path = os.path.join(run, "series.dat")
    series = agg_analysis.read_series(path if os.path.exists(path) else path + ".gz")
    end = fixed_time.half_eroded(series, start) if window == "half" else None
    if end_at is not None:
        end = min(end if end is not None else float(series["strain_now"][-1]), end_at)
    r = agg_analysis.analyse(run, start=start, end=end, series=series)
    row = dict(p)
    row.pop("vars")
    row["dir"] = d
    row.update({"I": r["I"], "xi": r["xi"], "I_nominal": r.get("I_nominal", r["I"]),
                "gdot_ratio": r.get("gdot_ratio", 1.0), "gdot_reading": r.get("gdot_reading", "nominal"),
                "strain_end": r["strain_end"], "start": r["start"], "bonds0": r["bonds0"],
                "wet0": r["wet0"], "Me_end": float(r["series"]["Me"][-1]),
                "Mb_reading": r["mb_reading"], "Mg_reading": r["mg_reading"],
                "end": end if end is not None else r["strain_end"],
                "strain_target": float(p["vars"].get("strain", "nan")),
                "stop_eroded": float(p["vars"].get("stop_eroded", 0.0)),
                "stopped": stopped_reason(d, p)})
    # -var stop_eroded F (in.shear): the run ended once M_e >= F; what came before is the
    # full run's, so only M_e at the end, the curves and the cluster count stop there
    row["ended_eroded"] = bool(row["stop_eroded"] > 0 and row["Me_end"] >= row["stop_eroded"])
    # the profile windows the shear rate comes from: inside the fit window, or (none
    # inside: a run that ended early has one window from strain 0) overlapping it
    sr = r.get("shear_rate", {})
    row["gdot_inside"] = bool(sr.get("windows_inside", True))
    row["gdot_span"] = sr.get("windows_span")
    for m in MODES:
        f = r[f"K_{m}_ti"]
        row[f"K{m}"], row[f"K{m}_err"] = float(f.slope), float(f.slope_err)
        # the slope error as independent samples, and the residuals' lag-1 correlation
        row[f"K{m}_err_iid"], row[f"K{m}_phi"] = float(f.slope_err_iid), float(f.phi)
        fn = r.get(f"K_{m}_ti_nominal", f)
        row[f"K{m}_nominal"] = float(fn.slope)
        row[f"K{m}_nominal_err"] = float(getattr(fn, "slope_err", f.slope_err))
        row[f"law_{m}"] = study_law(m, row["I"], row["xi"])
        row[f"law_{m}_nominal"] = study_law(m, row["I_nominal"], row["xi"])
    for x in agg_analysis.MB_READINGS:
        f = r.get(f"K_b_{x}_ti")
        row[f"Kb_{x}"] = float(f.slope) if f else math.nan
        row[f"Kb_{x}_err"] = float(f.slope_err) if f else math.nan
    s = r["series"]
    # over the fit window: bridges formed after the start per initial bond (formation
    # 'contact' only) and the members eroded at the window's end
    w = agg_analysis.steady(s, r["start"], row["end"])
    k = int(np.nonzero(w)[0][-1]) if np.any(w) else len(s["Me"]) - 1
    row["formed_end"] = float(s["Bform"][k] / s["B0"][k]) if "Bform" in s and s["B0"][k] > 0 else 0.0
    row["Me_window_end"] = float(s["Me"][k])
    # SPEC 7, run by run: its fate, lumps (the largest rise of M_e between two analyses:
    # fix agglomerate drains a fragment at once), clusters of wet particles, linearity of
    # M_g and M_b over the fit window, dry-wet contact force in sigma_p <d>^2
    row.update({"dispersed": sweep.dispersed(s),
                "dMe_max": fixed_time.largest_me_rise(s),
                "ncl_max": int(np.max(s["ncl"])), "r2_g": float(r["K_g"].r2),
                "r2_b": float(r["K_b"].r2), "Fn": r["Fn"], "Ft": r["Ft"]})
    row["curve"] = {"strain": s["strain_now"].tolist(), "Mg": s["Mg"].tolist(),
                    "Mb": s["Mb"].tolist(), "Me": s["Me"].tolist()}
    # every reading the series has (twins of an older sweep lack 'initial': plot_twins
    # then draws a reading both have)
    row["curve"].update({f"Mb_{x}": s[f"Mb_{x}"].tolist() for x in agg_analysis.MB_READINGS
                         if f"Mb_{x}" in s})
    return row


def realisation_scatter(rows):
    """Relative sd of K_m t_i over the runs that differ only by -var perturb, per scene:
    {scene: {m: (rel_sd, n_runs)}}."""
    groups = {}
    for r in rows:
        groups.setdefault((scene_key(r), r["I_target"], r["gamma_s"]), []).append(r)
    out = {}
    for (key, _, _), g in groups.items():
        if len({r["perturb"] for r in g}) < 2:
            continue
        for m in MODES:
            y = np.array([r[f"K{m}"] for r in g])
            if np.all(y > 0):
                out.setdefault(key, {})[m] = (float(np.std(y, ddof=1) / np.mean(y)), len(y))
    return out


def scatter_rel(key, m, y, scatter, model):
    """Relative realisation sd of one run's rate y of mode m in scene `key`: the scene's
    measured one (realisation_scatter), else the model's (absolute floor and relative
    part), else 0."""
    sc = scatter.get(key, {}).get(m)
    if sc:
        return sc[0]
    if model and y > 0:
        a, rr = model[m]
        return math.hypot(a, rr * y) / y
    return 0.0


def rel_err(r, m, scatter, model, suffix=""):
    """Relative error of one run's K t_i: its slope error and the realisation scatter."""
    y, e = r[f"K{m}{suffix}"], r.get(f"K{m}{suffix}_err", r[f"K{m}_err"])
    if y <= 0:
        return math.nan
    return math.hypot(e / y, scatter_rel(scene_key(r), m, y, scatter, model))


def fit_alpha(rows, m, suffix=""):
    """alpha_m and the power-law exponent n from ln y = c0 + c_I ln I + c_xi ln xi (weighted
    by the relative errors, with the runs' own slope errors): {'alpha', 'alpha_err', 'n',
    'n_err', 'npoints'} or None when fewer than 4 points have a positive rate or the
    points span one xi or one I only.  Runs that dispersed at once are not fitted."""
    use = [r for r in rows if r[f"K{m}{suffix}"] > 0 and not r.get("dispersed", False)]
    if len(use) < 4:
        return None
    I = np.array([r["I" if suffix == "" else "I_nominal"] for r in use])
    xi = np.array([r["xi"] for r in use])
    y = np.array([r[f"K{m}{suffix}"] for r in use])
    s = np.array([max(r.get("_rel", {}).get(m + suffix, 0.0), 1e-3) for r in use])
    A = np.vstack([np.ones(len(y)), np.log(I), np.log(xi)]).T
    if np.linalg.matrix_rank(A) < 3:
        return None
    W = np.diag(1.0 / s ** 2)
    cov = np.linalg.inv(A.T @ W @ A)
    c = cov @ A.T @ W @ np.log(y)
    res = np.log(y) - A @ c
    dof = max(len(y) - 3, 1)
    chi2 = float(res @ W @ res) / dof
    cov = cov * max(chi2, 1.0)          # errors of the runs may be underestimated
    cI, cx = c[1], c[2]
    alpha = BETA[m] * cI / cx
    # d alpha = beta (dcI / cx - cI dcx / cx^2)
    g = np.array([0.0, BETA[m] / cx, -BETA[m] * cI / cx ** 2])
    # the raw rate K = K t_i / t_i with 1/t_i = gdot = I / (<d> sqrt(rho/sigma_p)), fixed
    # sigma_p, rho, <d>: K ~ I^(1 + c_I) xi^c_xi (SPEC 7: "K_g grows about linearly with I;
    # K_e and K_b grow faster than linearly", "decrease with xi")
    return {"alpha": float(alpha), "alpha_err": float(math.sqrt(g @ cov @ g)),
            "n": float(BETA[m] * cx), "n_err": float(math.sqrt(cov[2, 2])), "npoints": len(y),
            "chi2_red": chi2, "raw_I": float(1.0 + cI), "raw_I_err": float(math.sqrt(cov[1, 1])),
            "raw_xi": float(cx), "raw_xi_err": float(math.sqrt(cov[2, 2]))}


def nominal_xi_I(r):
    return r["gamma_s"] * r["I_target"]


def same_xi_I(p, q):
    """Nominal xi*I within PAIR_TOL of the smaller one."""
    a, b = sorted((nominal_xi_I(p), nominal_xi_I(q)))
    return b - a <= PAIR_TOL * a


def pairs_of(rows):
    """Pairs (low I, high I) of one scene at equal nominal xi*I within PAIR_TOL (perturb 0 only)."""
    base = sorted((r for r in rows if r["perturb"] == 0), key=lambda r: r["name"])
    out = []
    for i, p in enumerate(base):
        for q in base[i + 1:]:
            if scene_key(p) != scene_key(q):
                continue
            if same_xi_I(p, q):
                lo, hi = sorted((p, q), key=lambda r: r["I_target"])
                out.append((lo, hi))
    return out


def xi_I_groups(rows):
    """[(scene, label, runs)]: the runs of a scene whose nominal xi*I lie within PAIR_TOL of
    the group's smallest, as pairs_of pairs them; the label gives the range, rounded."""
    out = []
    for key in sorted({scene_key(r) for r in rows}):
        for r in sorted((r for r in rows if scene_key(r) == key), key=nominal_xi_I):
            # against the group's smallest, its first run
            if out and out[-1][0] == key and same_xi_I(out[-1][2][0], r):
                out[-1][2].append(r)
            else:
                out.append([key, None, [r]])
    for grp in out:
        xs = sorted({round(r["xi"] * r["I_target"], 10) for r in grp[2]})
        grp[1] = f"{xs[0]:.2g}" if f"{xs[0]:.2g}" == f"{xs[-1]:.2g}" else f"{xs[0]:.2g}–{xs[-1]:.2g}"
    return [tuple(grp) for grp in out]


def size_factors(rows):
    """[(paper run, reduced run, {m: (ratio, rel_err) or None})]: each paper-size run of
    perturb 0 beside the reduced run at the same nominal point (I_target, gamma_s) with the
    same formation, k_n and bridge volume, K t_i paper / reduced at the measured shear rate,
    the relative errors (slope and scatter) in quadrature."""
    def key(r):
        return (r["formation"], r["kn"], r.get("Vbf", VBF), r["I_target"], r["gamma_s"])
    reduced = {key(r): r for r in rows if r["size"] == "reduced" and r["perturb"] == 0}
    out = []
    for p in sorted((r for r in rows if r["size"] == "paper" and r["perturb"] == 0),
                    key=lambda r: r["name"]):
        q = reduced.get(key(p))
        if q is None:
            continue
        f = {}
        for m in MODES:
            y1, y2 = p[f"K{m}"], q[f"K{m}"]
            f[m] = ((y1 / y2, math.hypot(p["_rel"][m], q["_rel"][m]))
                    if y1 > 0 and y2 > 0 else None)
        out.append((p, q, f))
    return out


# what the collapse test uses, the reference twins are compared with: no bridge
# formation after the start, the reduced k_n of the sweeps (issue 22: "the same pair run
# with formation on contact", "one stiffness check at k_n = 10^6")
TWIN_REF = {"formation": "none", "kn": 1e5}


def same_point(p, q):
    """The same nominal (I, gamma_s): sweeps written apart round gamma_s in its 10th digit."""
    return (math.isclose(p["I_target"], q["I_target"], rel_tol=1e-6)
            and math.isclose(p["gamma_s"], q["gamma_s"], rel_tol=1e-6))


def twins(rows, vary, extra=()):
    """[(run, [reference runs])]: each run of perturb 0 whose `vary` ('formation' or 'kn')
    is not TWIN_REF's, beside every run (all realisations) of the same size, point
    (I_target, gamma_s) and other scene variable that has the reference value.  `extra`:
    runs of other sweeps (--twins-from), taken as twins only, never as references."""
    other = "kn" if vary == "formation" else "formation"
    out = []
    for p in sorted((r for r in list(rows) + list(extra) if r[vary] != TWIN_REF[vary] and r["perturb"] == 0),
                    key=lambda r: r.get("label", r["name"])):
        refs = [q for q in rows if q[vary] == TWIN_REF[vary] and q["size"] == p["size"]
                and q[other] == p[other] and same_point(p, q)]
        if refs:
            out.append((p, sorted(refs, key=lambda r: r["perturb"])))
    return out


def twin_factor(y, e, ys, es, s):
    """(ratio, relative error) of a rate y (slope error e) over the mean of the reference
    rates ys (slope errors es), or None when a rate is not positive.  s: the relative sd of
    one run's rate over realisations, taken to hold for both scenes; the mean of n
    references carries s / sqrt(n), the one run s."""
    ys, es = np.asarray(ys, float), np.asarray(es, float)
    # not positive, or not measured (a reading a run's series does not have: nan)
    if not (y > 0 and np.all(ys > 0) and math.isfinite(e) and np.all(np.isfinite(es))):
        return None
    n, ym = len(ys), float(np.mean(ys))
    e_ref = float(np.sqrt(np.sum(es ** 2))) / n / ym
    return y / ym, math.sqrt((e / y) ** 2 + e_ref ** 2 + s ** 2 * (1.0 + 1.0 / n))


def twin_table(rows, vary, scatter, model, start=1.0, window="half", extra=()):
    """twins(rows, vary, extra), each group analysed again over one window, from `start` to
    the earliest end of its runs (a run stopped early, or half eroded sooner, sets it for
    all): [(run, refs, common end, {m or 'b_<reading>': twin_factor or None})].  The
    scatter is the reference scene's measured one (realisation_scatter) or else the
    model's.  A rate not measured in every run of the group has '–' instead: K_b ('b')
    when the runs' series give it in different readings of M_b, a reading a series does
    not have (a run written before fix agglomerate had the initial-bonds reading)."""
    metas = {}
    for r in list(rows) + list(extra):
        if r["dir"] not in metas:
            metas[r["dir"]] = {p["name"]: p for p in read_points(r["dir"])}
    out = []
    for p, refs in twins(rows, vary, extra):
        E = min(r["end"] for r in [p] + refs)
        again = [r if abs(r["end"] - E) < 1e-9 else
                 dict(analyse_point(r["dir"], metas[r["dir"]][r["name"]], start, window, end_at=E),
                      _rel=r["_rel"], **({"label": r["label"]} if "label" in r else {}))
                 for r in [p] + refs]
        q, qs = again[0], again[1:]
        f = {}
        for m in MODES + tuple("b_" + x for x in agg_analysis.MB_READINGS):
            key = "K" + m if len(m) == 1 else "Kb_" + m[2:]
            if (m == "b" and any(r["Mb_reading"] != q["Mb_reading"] for r in qs)) \
                    or not all(math.isfinite(r[key]) for r in [q] + qs):
                f[m] = "–"
                continue
            s = scatter_rel(scene_key(refs[0]), m[0], q[key], scatter, model)
            f[m] = twin_factor(q[key], q[key + "_err"], [r[key] for r in qs],
                               [r[key + "_err"] for r in qs], s)
        out.append((q, qs, E, f))
    return out


def fate(r, lump=observations.LUMP):
    """SPEC 7's first two observations for one run: 'disperses at once' (half the members
    lost before strain 1), 'survives' (M_e < 0.5 at its end), else 'erodes'; and whether a
    lump (a fragment of >= `lump` of the members, the sweep's criterion) left."""
    f = "disperses at once" if r["dispersed"] else ("survives" if r["Me_end"] < 0.5 else "erodes")
    return f, r["dMe_max"] >= lump


def pair_verdict(lo, hi, m, n, suffix=""):
    """(residual, error, |r|/error) of the pair on mode m, or None when a rate is 0 or negative."""
    y1, y2 = lo[f"K{m}{suffix}"], hi[f"K{m}{suffix}"]
    if y1 <= 0 or y2 <= 0:
        return None
    Ik = "I" if suffix == "" else "I_nominal"
    X1, X2 = lo["xi"] * lo[Ik], hi["xi"] * hi[Ik]
    if m == "e":
        X1, X2 = lo[Ik] ** 0.25 / lo["xi"], hi[Ik] ** 0.25 / hi["xi"]
    r = math.log(y1) - math.log(y2) - n * (math.log(X1) - math.log(X2))
    e = math.hypot(lo["_rel"][m + suffix], hi["_rel"][m + suffix])
    return r, e, abs(r) / e if e > 0 else math.inf


def fmt(y, e=None):
    if not math.isfinite(y):
        return "–"
    if e is None or not math.isfinite(e):
        return f"{y:.3g}"
    return f"{y:.3g} ± {e:.1g}"


def analyse_dir(d, scatter_model=None, start=1.0, window="half"):
    pts = read_points(d)
    rows = [analyse_point(d, p, start, window) for p in pts if finished(d, p)]
    scatter = realisation_scatter(rows)
    for r in rows:
        r["_rel"] = {m + sfx: rel_err(r, m, scatter, scatter_model, sfx) for m in MODES
                     for sfx in ("", "_nominal")}
    scenes = sorted({scene_key(r) for r in rows})
    fits = {}
    for key in scenes:
        sr = [r for r in rows if scene_key(r) == key]
        for m in MODES:
            for sfx in ("", "_nominal"):
                use = [r for r in sr if m != "e" or r[f"K{m}{sfx}"] > 0]
                fits[(key, m + sfx)] = fit_alpha(use, m, sfx)
    verdicts = []
    for lo, hi in pairs_of(rows):
        v = {"scene": scene_label(scene_key(lo)), "lo": lo["name"], "hi": hi["name"]}
        for m in MODES:
            for sfx in ("", "_nominal"):
                f = fits.get((scene_key(lo), m + sfx))
                n = f["n"] if f and f["npoints"] >= 5 else (STUDY[m][1] if m != "e" else 0.0)
                v[m + sfx] = pair_verdict(lo, hi, m, n, sfx)
                v["n_" + m + sfx] = n
        verdicts.append(v)
    return rows, scatter, fits, verdicts, scenes


def write_markdown(d, rows, scatter, fits, verdicts, scenes, gdot, have_model, tw=()):
    L = ["# The collapse test on ξ·I (issue 22)", "",
         f"Written by `tools/analysis/collapse.py`. Rates are slopes from strain {rows[0]['start'] if rows else 1:.3g} "
         f"to each run's end or, where it is given in the column 'fit to', to the last sample before "
         f"half the members were eroded; M_b read as '{rows[0]['Mb_reading'] if rows else '?'}', "
         f"M_g with '{rows[0]['Mg_reading'] if rows else '?'}'; I and t_i at the shear rate "
         f"'{gdot}' (tools/analysis/shear_rate.py), the nominal v/h values in brackets. "
         "The study's law is evaluated at each run's own I and ξ. A run given `-var stop_eroded F` "
         "ended at the first analysis where M_e ≥ F ('M_e end' gives the strain); its samples up "
         "to there are the full run's.", ""]
    L += ["## Point by point", "",
          "| run | scene | I [nominal] | ξ | fit to | K_g t_i | law | ratio | K_b t_i | law | ratio | K_e t_i | law | ratio | M_e end |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        c = [r["name"], scene_label(scene_key(r)), f"{r['I']:.3g} [{r['I_nominal']:.3g}]", f"{r['xi']:.3g}",
             f"{r['end']:.3g}" + ("" if r["end"] >= r["strain_end"] else " (half eroded)")]
        for m in MODES:
            y, law = r[f"K{m}"], r[f"law_{m}"]
            c += [fmt(y, y * r["_rel"][m] if math.isfinite(r["_rel"][m]) else r[f"K{m}_err"]),
                  fmt(law), fmt(y / law) if law > 0 else "–"]
        c.append(f"{r['Me_end']:.3f}" + (f" (ended at strain {r['strain_end']:.3g})" if r["ended_eroded"] else ""))
        L.append("| " + " | ".join(c) + " |")
    for r in rows:
        if r["stopped"]:
            L += ["", f"**{r['name']} stopped** at strain {r['strain_end']:.3g} of {r['strain_target']:.3g}: "
                  f"{r['stopped']} Its rates are fitted to strain {r['end']:.3g}"
                  + (" (half eroded, inside the part it ran)." if r["end"] < r["strain_end"]
                     else ", its last sample: they cover less than the run asked for.")]
    outside = [r for r in rows if not r["gdot_inside"]]
    if outside:
        L += ["", "**Shear rate outside the fit window:** no profile window lies inside the fit "
              "window of " + ", ".join(f"{r['name']} (fit {r['start']:.3g}–{r['end']:.3g}, window "
                                       f"{r['gdot_span'][0]:.2g}–{r['gdot_span'][1]:.2g})" for r in outside)
              + ": their γ̇ at the agglomerate's height comes from the window that overlaps the fit "
              "(the nominal columns do not depend on it)."]
    L += ["", "Errors: slope error (corrected for the correlation of successive samples, "
          "agg_analysis.trend_fit) and realisation scatter, in quadrature. Realisation scatter: "
          + ("; ".join(f"{scene_label(k)}: " + ", ".join(f"K_{m} {v[0]*100:.0f} % ({v[1]} runs)"
                                                         for m, v in s.items()) for k, s in scatter.items())
             if scatter else ("the fixed-time sweep's model (reduced scene, --scatter)" if have_model
                              else "none measured (slope errors only)")), ""]
    L += ["## The pairs at equal ξ·I", "",
          "r = ln y_low − ln y_high − n (ln X_low − ln X_high): 0 if the pair collapses; "
          "|r|/σ < 2 counts as collapsed. n: this scene's fitted exponent (5 points or more), "
          "else the study's.", "",
          "| pair | scene | mode | measured γ̇: r ± σ (n) | verdict | nominal: r ± σ | verdict |",
          "|---|---|---|---|---|---|---|"]
    for v in verdicts:
        for m in MODES:
            cells = [f"{v['lo']} / {v['hi']}", v["scene"], m]
            for sfx in ("", "_nominal"):
                x = v[m + sfx]
                if x is None:
                    cells += ["a rate ≤ 0", "–"]
                    continue
                r, e, z = x
                cells.append(f"{r:+.2f} ± {e:.2f}" + (f" (n {v['n_' + m + sfx]:.2f})" if sfx == "" else ""))
                cells.append(("collapses" if z < 2 else "does not") + f" ({z:.1f} σ)")
            L.append("| " + " | ".join(cells) + " |")
    sf = size_factors(rows)
    if sf:
        L += ["", "## Size factor: paper / reduced at the same point", "",
              "K t_i of the paper-size run over the reduced run's, same nominal I and ξ, same "
              "formation and k_n, at the measured γ̇ (errors: both runs', in quadrature).", "",
              "| paper / reduced | I [nominal] | ξ | K_g | K_b | K_e |", "|---|---|---|---|---|---|"]
        for p, q, f in sf:
            c = [f"{p['name']} / {q['name']}", f"{p['I']:.3g} / {q['I']:.3g} [{p['I_nominal']:.3g}]",
                 f"{p['xi']:.3g}"]
            c += [fmt(f[m][0], f[m][0] * f[m][1]) if f[m] else "a rate ≤ 0" for m in MODES]
            L.append("| " + " | ".join(c) + " |")
    for vary, title, what in (("formation", "Bridge formation after the start: on contact / none",
                               "formation on contact"),
                              ("kn", "Stiffness: k_n = 10⁶ / 10⁵ N/m", "k_n")):
        group = [t for t in tw if t[0] == vary]
        if not group:
            continue
        L += ["", f"## {title}", "",
              f"K t_i of the run with {what} over the mean of the reference runs (formation none, "
              "k_n = 10⁵ N/m; all realisations) at the same point, every run fitted again over one "
              "window, from strain " + f"{group[0][1][0]['start']:.3g}" + " to the earliest end of the group "
              "(half eroded, or where a run stopped). Errors: the slope errors and the reference "
              "scene's realisation scatter, taken to hold for both scenes (one run against the "
              "mean of n). K_b by each reading of M_b (K_b: the default reading, "
              "initial bonds lost; – where a run's series predates it); formed: bridges formed after "
              "the start per initial bond, and M_e, at the window's end. Runs named DIR/NAME are "
              "from another sweep (--twins-from).", "",
              "| run / references | I [nominal] | ξ | window | K_g | K_b | K_e | K_b every | K_b net "
              "| formed | M_e at window end |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for _, (q, qs, E, f) in group:
            c = [f"{q.get('label', q['name'])} / " + ", ".join(r["name"] for r in qs),
                 f"{q['I']:.3g} / {np.mean([r['I'] for r in qs]):.3g} [{q['I_nominal']:.3g}]",
                 f"{q['xi']:.3g}", f"{q['start']:.3g}–{E:.3g}"]
            for m in ("g", "b", "e", "b_every", "b_net"):
                x = f[m]
                c.append(fmt(x[0], x[0] * x[1]) if isinstance(x, tuple) else (x or "a rate ≤ 0"))
            c += [f"{q['formed_end']:.2f} / " + ", ".join(f"{r['formed_end']:.2f}" for r in qs),
                  f"{q['Me_window_end']:.3f} / " + ", ".join(f"{r['Me_window_end']:.3f}" for r in qs)]
            L.append("| " + " | ".join(c) + " |")
    L += ["", "## SPEC §7 run by run", "",
          "Fate: 'disperses at once' when half the members are lost before strain 1, "
          "'survives' when M_e < 0.5 at the end, else 'erodes'. "
          f"Lump: a fragment of ≥ {observations.LUMP:g} of "
          "the members lost between two analyses (largest rise of M_e). Clusters: the most "
          "clusters of wet particles at one analysis (1: never split). R²: linear fits of M_g "
          "and M_b over the fit window. ⟨F_n⟩, ⟨F_t⟩: mean dry–wet contact forces in σ_p⟨d⟩².", "",
          "| run | scene | I | ξ | fate | largest M_e rise | lump | clusters (max) | R² M_g | R² M_b | ⟨F_n⟩ | ⟨F_t⟩ |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        f, lumped = fate(r)
        L.append("| " + " | ".join([r["name"], scene_label(scene_key(r)), f"{r['I']:.3g}", f"{r['xi']:.3g}",
                                    f, f"{r['dMe_max']:.3f}", "yes" if lumped else "no",
                                    str(r["ncl_max"]), f"{r['r2_g']:.2f}", f"{r['r2_b']:.2f}",
                                    f"{r['Fn']:.2f}", f"{r['Ft']:.2f}"]) + " |")
    L += ["", "## α fitted per scene", "",
          "ln K t_i = c0 + c_I ln I + c_ξ ln ξ, α = β c_I / c_ξ (β = +1 for g, b; −1 for e, eroding runs "
          "only); the study: α_g = α_b = 1, α_e = 1/4. The raw rate K = K t_i γ̇ (γ̇ ∝ I at fixed σ_p, ρ, "
          "⟨d⟩) then goes as I^(1 + c_I) ξ^c_ξ: the study saw K_g grow about linearly with I, K_b and K_e "
          "faster, and every K fall with ξ (SPEC §7).", "",
          "| scene | mode | α (measured γ̇) | n | α (nominal) | raw K: I exponent | raw K: ξ exponent | points |",
          "|---|---|---|---|---|---|---|---|"]
    for key in scenes:
        for m in MODES:
            f, fnom = fits.get((key, m)), fits.get((key, m + "_nominal"))
            if f is None and fnom is None:
                L.append(f"| {scene_label(key)} | {m} | too few points | | | | | |")
                continue
            L.append(f"| {scene_label(key)} | {m} | " + (fmt(f["alpha"], f["alpha_err"]) if f else "–")
                     + " | " + (fmt(f["n"], f["n_err"]) if f else "–") + " | "
                     + (fmt(fnom["alpha"], fnom["alpha_err"]) if fnom else "–") + " | "
                     + (fmt(f["raw_I"], f["raw_I_err"]) + " | " + fmt(f["raw_xi"], f["raw_xi_err"]) if f else "– | –")
                     + " | " + str(f["npoints"] if f else fnom["npoints"]) + " |")
    with open(os.path.join(d, "results", "collapse.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")


def label_strain_panel(ax, lab, title):
    ax.set_xlabel(r"shear strain $\dot\gamma t$ (nominal, v/h)")
    ax.set_ylabel(lab + " (–)")
    ax.set_title(title, fontsize=9)


def plot_curves(d, rows):
    """M_g, M_b and M_e against strain (linear, as the study's figures 3 and 4), one row of
    panels per scene and nominal xi*I: the two runs of a pair and their realisations
    (dotted) side by side."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = xi_I_groups(rows)
    fig, axes = plt.subplots(len(groups), 3, figsize=(13, 3.2 * len(groups)), squeeze=False)
    for i, (key, xiI, g) in enumerate(groups):
        g = sorted(g, key=lambda r: (r["I_target"], r["perturb"]))
        cols = plt.cm.viridis(np.linspace(0, 0.8, max(len({r["I_target"] for r in g}), 1)))
        ci = {I: c for I, c in zip(sorted({r["I_target"] for r in g}), cols)}
        for j, (k, lab) in enumerate((("Mg", r"elongation $M_g$"), ("Mb", r"breakage $M_b$"),
                                      ("Me", r"erosion $M_e$"))):
            ax = axes[i][j]
            for r in g:
                ax.plot(r["curve"]["strain"], r["curve"][k], color=ci[r["I_target"]], lw=1.2,
                        ls="-" if r["perturb"] == 0 else ":",
                        label=f"{r['name']}: I = {r['I_target']:g}, ξ = {r['xi']:.1f}"
                        + (f" (stopped at {r['strain_end']:.2g})" if r["stopped"] else "")
                        + (f" (ended, M_e ≥ {r['stop_eroded']:g})" if r["ended_eroded"] else ""))
                if r["end"] < r["strain_end"]:
                    # where the fits end: half the members eroded
                    ax.axvline(r["end"], color=ci[r["I_target"]], lw=0.8, ls="--")
            # the row's scene once, over its middle panel, on two lines: three copies of a
            # long scene name ran into each other
            label_strain_panel(ax, lab, f"{scene_label(key)}\nξI = {xiI} (nominal)" if j == 1 else "")
        axes[i][0].legend(fontsize=7, title="dashed: fits end (half eroded)", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "results", "curves.png"), dpi=100)
    plt.close(fig)


def plot_pairs(d, rows, verdicts):
    """K_g t_i and K_b t_i against xi*I (measured shear rate), pairs joined, with the
    study's laws."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    scenes = sorted({scene_key(r) for r in rows})
    marks = "osD^v"
    byname = {r["name"]: r for r in rows}
    for ax, m, lab in ((axes[0], "g", "elongation"), (axes[1], "b", "breakage")):
        for k, key in enumerate(scenes):
            sr = [r for r in rows if scene_key(r) == key and r[f"K{m}"] > 0]
            X = np.array([r["xi"] * r["I"] for r in sr])
            y = np.array([r[f"K{m}"] for r in sr])
            e = np.array([r[f"K{m}"] * r["_rel"][m] for r in sr])
            ax.errorbar(X, y, yerr=np.minimum(e, 0.95 * y), fmt=marks[k % len(marks)], ms=5, capsize=2,
                        label=scene_label(key))
        for v in verdicts:
            a, b = byname[v["lo"]], byname[v["hi"]]
            if a[f"K{m}"] > 0 and b[f"K{m}"] > 0:
                ax.plot([a["xi"] * a["I"], b["xi"] * b["I"]], [a[f"K{m}"], b[f"K{m}"]], "k-", lw=0.7)
        xs = np.geomspace(5e-3, 1.0, 100)
        A, n = STUDY[m]
        ax.plot(xs, A * xs ** n, "k--", lw=1, label=f"the study: {A:g} (ξI)^{n}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\xi\, I$ (I at the measured shear rate)")
        ax.set_ylabel(rf"$K_{m}\, t_i$ (–), {lab}")
        ax.legend(fontsize=7)
    axes[0].set_title("pairs at equal nominal ξI joined by a line", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "results", "pairs.png"), dpi=110)
    plt.close(fig)


def plot_twins(d, tw):
    """M_g, M_b and M_e against strain for each twin group (table 'Bridge formation',
    'Stiffness'): the run beside its references (realisations dotted), the window's end."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    if not tw:
        return
    fig, axes = plt.subplots(len(tw), 3, figsize=(13, 3.2 * len(tw)), squeeze=False)
    for i, (vary, (q, qs, E, _)) in enumerate(tw):
        # M_b in one reading for the whole row: the fits' one if every run has it
        mb = next(x for x in (q["Mb_reading"], "every")
                  if all(f"Mb_{x}" in r["curve"] for r in [q] + qs))
        mbname = {"initial": "initial bonds lost", "every": "every rupture", "net": "net loss"}[mb]
        for j, (k, lab) in enumerate((("Mg", r"elongation $M_g$"), (f"Mb_{mb}", rf"breakage $M_b$ ({mbname})"),
                                      ("Me", r"erosion $M_e$"))):
            ax = axes[i][j]
            for r, col in [(q, "C3")] + [(x, "C0") for x in qs]:
                what = (f"formation {r['formation']}" if vary == "formation"
                        else f"k_n = {r['kn']:.0e}".replace("e+0", "e") + " N/m")
                ax.plot(r["curve"]["strain"], r["curve"][k], color=col, lw=1.2,
                        ls="-" if r["perturb"] == 0 else ":",
                        label=f"{r.get('label', r['name'])}: {what}"
                        + (f" (stopped at {r['strain_end']:.2g})" if r["stopped"] else ""))
            ax.axvline(E, color="k", lw=0.8, ls="--")
            label_strain_panel(ax, lab, f"{q['size']}, I = {q['I_target']:g}, ξ = {q['xi']:.1f} (nominal I)")
        axes[i][0].legend(fontsize=7, title="dashed: end of the common fit window", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "results", "twins.png"), dpi=100)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--scatter", default=None,
                    help="fits.json of fixed_time.py: its realisation scatter model, used when DIR "
                         "has no realisations of its own")
    ap.add_argument("--start", type=float, default=1.0, help="strain where the rate fits start")
    ap.add_argument("--window", choices=("half", "whole"), default="half",
                    help="fits end before half the members are eroded (default) or at the run's end")
    ap.add_argument("--twins-from", action="append", default=[], metavar="DIR2",
                    help="another sweep whose runs may be twins (formation on contact, another "
                         "k_n) of reference runs here: shown in the twin tables only")
    agg_analysis.add_reading_options(ap)
    a = ap.parse_args(argv)
    agg_analysis.set_readings(a)
    model = None
    if a.scatter:
        with open(a.scatter) as f:
            w = json.load(f)["whole"]
        model = {m: (w["scatter_abs"][m], w["scatter_rel"][m]) for m in MODES}
    rows, scatter, fits, verdicts, scenes = analyse_dir(a.dir, model, a.start, a.window)
    if not rows:
        print("collapse: no finished point in", a.dir)
        return 1
    os.makedirs(os.path.join(a.dir, "results"), exist_ok=True)
    extra = []
    for x in a.twins_from:
        # the runs of another sweep that are a twin of a reference run here (the reduced
        # fixed-time sweep ran with formation on contact at three of the reduced points)
        for p in read_points(x):
            if finished(x, p) and any(q is p for vary in ("formation", "kn")
                                      for q, _ in twins(rows, vary, [p])):
                r = analyse_point(x, p, a.start, a.window)
                r["label"] = os.path.basename(os.path.normpath(x)) + "/" + p["name"]
                r["_rel"] = {}
                extra.append(r)
    tw = [(vary, t) for vary in ("formation", "kn")
          for t in twin_table(rows, vary, scatter, model, a.start, a.window, extra)]
    write_markdown(a.dir, rows, scatter, fits, verdicts, scenes, agg_analysis.GDOT, model is not None, tw)
    plot_curves(a.dir, rows)
    plot_pairs(a.dir, rows, verdicts)
    plot_twins(a.dir, tw)
    out = {"rows": [{k: v for k, v in r.items() if k != "curve"} for r in rows],
           "pairs": verdicts,
           "fits": {f"{scene_label(k)} {m}": f for (k, m), f in fits.items()},
           "twins": [{"vary": v, "run": q.get("label", q["name"]), "refs": [r["name"] for r in qs], "window_end": E,
                      "factors": f} for v, (q, qs, E, f) in tw]}
    with open(os.path.join(a.dir, "results", "collapse.json"), "w") as f:
        json.dump(out, f, indent=1, default=str)
    print(open(os.path.join(a.dir, "results", "collapse.md")).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
