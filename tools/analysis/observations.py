"""SPEC 7's observations as measurable checks on a sweep (issue 14): which of the study's
findings a sweep reproduces, under a given fit protocol.

observations(points, fits) -> list of rows (observation, criterion, measured, verdict)

points: one dict per (I, xi) point (fixed_time.point_rows): I, xi, I_target, gamma_s,
dispersed, K{g,b,e} (raw, 1/s), K{m}_ti, K{m}_ti_err, Fn, Me_end, dMe_max (largest rise
of M_e between two analyses), r2_g, r2_b (R^2 of the linear fits of M_g, M_b).
fits: scaling.analyse's dictionary (alpha_m, n_m, A_m, I0 and their _err).

Verdicts are "yes", "partly", "no" or "not testable" (too few points).  Every criterion
is fixed here, before the data are seen, and printed with the verdict:
  - "about equal" for an exponent: within twice its error, or within ABOUT of the
    study's value, whichever is wider; an exponent whose error exceeds MAX_ERR is
    undetermined, and the row is "not testable";
  - a trend holds "mostly" when at least TREND of the neighbouring pairs (next I at
    the same xi, or next xi at the same I) go the study's way, "partly" at >= 1/2;
  - a lump is a fragment of at least LUMP of the initial members lost between two
    analyses (fix agglomerate drains it at once, so it shows as one rise of M_e).
Pure numpy; no LAMMPS, no plotting.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scaling  # noqa: E402  (own_err: a point's own slope error)

MODES = ("g", "b", "e")
ABOUT = 0.2          # absolute tolerance on an exponent
TREND = 0.8          # fraction of neighbouring pairs for "mostly"
LUMP = 0.1           # fragment size (fraction of initial members) that counts as a lump
LINEAR_R2 = 0.9      # "nearly linear"
RATE_REL = 0.1       # "well-defined mean rate": relative standard error of K_e below this
MAX_ERR = 0.5        # an exponent known worse than this is undetermined: "not testable"


# a point erodes: K_e t_i above twice its own slope's error (one criterion for all)
eroding = scaling.eroding


def _grid(points):
    """Points by (xi row, I column) of the sweep's targets."""
    xis = sorted({round(p["gamma_s"], 12) for p in points})
    Is = sorted({round(p["I_target"], 9) for p in points})
    at = {(round(p["gamma_s"], 12), round(p["I_target"], 9)): p for p in points}
    return xis, Is, at


def _verdict_fraction(f):
    if f is None:
        return "not testable"
    return "yes" if f >= TREND else ("partly" if f >= 0.5 else "no")


def _about(value, err, target):
    if value is None or not np.isfinite(value):
        return False
    tol = max(2 * err if np.isfinite(err) else 0.0, ABOUT)
    return abs(value - target) <= tol


def _pairs(points, along):
    """Neighbouring pairs (p, q) along I (q has the next larger I, same xi) or along xi."""
    xis, Is, at = _grid(points)
    out = []
    if along == "I":
        for x in xis:
            row = [at[(x, i)] for i in Is if (x, i) in at and not at[(x, i)]["dispersed"]]
            out += list(zip(row[:-1], row[1:]))
    else:
        for i in Is:
            col = [at[(x, i)] for x in xis if (x, i) in at and not at[(x, i)]["dispersed"]]
            out += list(zip(col[:-1], col[1:]))
    return out


def trend_fraction(points, key, along, sign):
    """Fraction of neighbouring pairs whose `key` changes with the sign `sign` (+1 grows)
    going to larger I (along="I") or larger xi; pairs where both values are <= 0 (no
    erosion at either) say nothing and are skipped.  (fraction, pairs counted)."""
    good = n = 0
    for p, q in _pairs(points, along):
        a, b = p[key], q[key]
        if a <= 0 and b <= 0:
            continue
        n += 1
        good += (b - a) * sign > 0
    return (good / n if n else None), n


def slope_vs_I(points, key):
    """Median over xi of the log-log slope of `key` against I (non-dispersed points with
    key > 0, at least 3 per xi); None if no xi has 3."""
    xis, Is, at = _grid(points)
    slopes = []
    for x in xis:
        s = [at[(x, i)] for i in Is if (x, i) in at]
        s = [p for p in s if not p["dispersed"] and p[key] > 0]
        if len(s) >= 3:
            slopes.append(np.polyfit(np.log([p["I"] for p in s]), np.log([p[key] for p in s]), 1)[0])
    return (float(np.median(slopes)), len(slopes)) if slopes else (None, 0)


def erosion_thresholds(points):
    """For each xi, the smallest I (target) of the grid at which the point erodes, if every smaller
    I does not (a clean threshold), 'none' if none erodes, 'all' if even the smallest I
    erodes, 'mixed' otherwise.  Returns [(xi, I_c or label)] in increasing xi."""
    xis, Is, at = _grid(points)
    out = []
    for x in xis:
        s = [at[(x, i)] for i in Is if (x, i) in at and not at[(x, i)]["dispersed"]]
        if not s:
            continue
        e = [eroding(p) for p in s]
        xi = float(np.mean([p["xi"] for p in s]))
        if not any(e):
            out.append((xi, "none"))
        elif all(e):
            out.append((xi, "all"))
        else:
            k = e.index(True)
            # the grid's I (the measured ones scatter around it): I_c lies between it
            # and the grid's previous I
            out.append((xi, s[k]["I_target"] if all(e[k:]) else "mixed"))
    return out


def observations(points, fits):
    rows = []
    live = [p for p in points if not p["dispersed"]]
    xis, Is, at = _grid(points)

    def add(obs, crit, meas, verdict):
        rows.append({"observation": obs, "criterion": crit, "measured": meas, "verdict": verdict})

    # 1. survival at high xi, low I; dispersal at low xi, high I
    p = at.get((xis[-1], Is[0]))
    if p is None:
        add("High ξ, low I: the agglomerate survives", "M_e(T) < 0.5 at the lowest I, largest ξ",
            "point not run", "not testable")
    else:
        add("High ξ, low I: the agglomerate survives", "M_e(T) < 0.5 at the lowest I, largest ξ",
            f"M_e(T) = {p['Me_end']:.2f} at I = {p['I']:.2g}, ξ = {p['xi']:.2g}",
            "yes" if p["Me_end"] < 0.5 and not p["dispersed"] else "no")
    p = at.get((xis[0], Is[-1]))
    disp = [q for q in points if q["dispersed"]]
    where = ", ".join(f"(I = {q['I']:.2g}, ξ = {q['xi']:.2g})" for q in disp) or "none"
    if p is None:
        add("Low ξ, highest I: disperses at once", "half the members lost before strain 1",
            "point not run", "not testable")
    else:
        add("Low ξ, highest I: disperses at once", "half the members lost before strain 1",
            f"dispersed runs: {where}", "yes" if p["dispersed"] else "no")
    # 2. no lumps
    lumps = [q for q in live if q["dMe_max"] >= LUMP]
    big = max((q["dMe_max"] for q in live), default=float("nan"))
    add("Erosion, breakage and elongation together, no splitting into lumps",
        f"no fragment of ≥ {LUMP:g} of the members lost at one analysis",
        f"largest fragment {big:.2f}; runs with a lump: {len(lumps)} of {len(live)}",
        "yes" if not lumps else ("partly" if len(lumps) <= len(live) // 4 else "no"))
    # 3. linear growth with strain, well-defined erosion rate
    r2g = float(np.median([q["r2_g"] for q in live])) if live else float("nan")
    r2b = float(np.median([q["r2_b"] for q in live])) if live else float("nan")
    ok = [r2g >= LINEAR_R2, r2b >= LINEAR_R2]
    add("M_g and M_b grow nearly linearly with strain", f"median R² of the linear fits ≥ {LINEAR_R2:g}",
        f"median R²: M_g {r2g:.2f}, M_b {r2b:.2f}", "yes" if all(ok) else ("partly" if any(ok) else "no"))
    er = [q for q in live if eroding(q)]
    # how well one run's steps define its mean rate: the slope's own error
    rel = float(np.median([scaling.own_err(q, "e") / q["Ke_ti"] for q in er])) if er else None
    add("M_e grows in steps with a well-defined mean rate",
        f"median relative error of K_e < {RATE_REL:g} over eroding runs",
        f"{rel:.2f} over {len(er)} eroding runs" if rel is not None else "no eroding run",
        "not testable" if rel is None else ("yes" if rel < RATE_REL else "no"))
    # 4. raw rates: up with I, down with xi; K_g about linear in I, K_b and K_e faster
    fr = []
    meas = []
    for m in MODES:
        fi, ni = trend_fraction(points, f"K{m}", "I", +1)
        fx, nx = trend_fraction(points, f"K{m}", "xi", -1)
        fr += [fi, fx]
        meas.append(f"K_{m}: " + (f"{fi:.0%} of {ni}" if fi is not None else "–") + " up with I, "
                    + (f"{fx:.0%} of {nx}" if fx is not None else "–") + " down with ξ")
    fr = [f for f in fr if f is not None]
    add("All raw rates K increase with I and decrease with ξ",
        f"≥ {TREND:.0%} of neighbouring pairs each way",
        "; ".join(meas), _verdict_fraction(min(fr)) if fr else "not testable")
    sl = {m: slope_vs_I(points, f"K{m}") for m in MODES}
    meas = "; ".join(f"K_{m} ∝ I^{s:.2f} (median of {n} ξ)" if s is not None else f"K_{m}: –"
                     for m, (s, n) in sl.items())
    if sl["g"][0] is None:
        v = "not testable"
    else:
        ok = [abs(sl["g"][0] - 1) <= ABOUT] + [sl[m][0] is not None and sl[m][0] > 1 for m in ("b", "e")]
        v = "yes" if all(ok) else ("partly" if any(ok) else "no")
    add("K_g grows about linearly with I; K_b and K_e faster than linearly",
        f"log-log slope against I: |s_g − 1| ≤ {ABOUT:g}; s_b, s_e > 1", meas, v)
    # 5. erosion threshold in I, growing with xi
    th = erosion_thresholds(points)
    meas = ", ".join(f"ξ = {x:.2g}: " + (f"erodes from I = {t:.2g}" if isinstance(t, float) else t) for x, t in th)
    # "all": the threshold lies below the grid, "none": above it
    place = [(-math.inf if t == "all" else math.inf if t == "none" else t) for _, t in th if t != "mixed"]
    grows = all(a <= b for a, b in zip(place[:-1], place[1:]))
    inside = sum(isinstance(t, float) for _, t in th)
    mixed = sum(t == "mixed" for _, t in th)
    if grows and inside and not mixed:
        v = "yes"
    elif grows and (inside or mixed):
        v = "partly"
    else:
        v = "no"
    add("Below a threshold I that grows with ξ, no erosion",
        "for each ξ, runs below I_c do not erode and runs above do (none mixed); I_c grows with ξ, one inside the grid", meas, v)
    # 6. forces
    low = [at[(x, Is[0])] for x in xis if (x, Is[0]) in at]
    i01 = min(Is, key=lambda i: abs(math.log(i / 0.1)))
    ratios = [at[(x, i01)]["Fn"] / at[(x, Is[0])]["Fn"] for x in xis
              if (x, i01) in at and (x, Is[0]) in at and at[(x, Is[0])]["Fn"] > 0]
    fx, nx = trend_fraction(points, "Fn", "xi", +1)
    above = all(p["Fn"] > 1 for p in low) if low else False
    grow = bool(ratios) and min(ratios) > 1
    meas = (f"lowest I: ⟨F_n⟩ = {min(p['Fn'] for p in low):.2f}–{max(p['Fn'] for p in low):.2f} σ_p⟨d⟩²; "
            f"⟨F_n⟩(I ≈ {i01:g}) / ⟨F_n⟩(I = {Is[0]:g}) = {min(ratios):.2f}–{max(ratios):.2f}; "
            + (f"{fx:.0%} of {nx} pairs larger at larger ξ" if fx is not None else "")) if low and ratios else "–"
    ok = [above, grow, fx is not None and fx >= TREND]
    add("Dry–wet forces exceed σ_p⟨d⟩² at low I, grow with I, larger at larger ξ",
        f"⟨F_n⟩ > 1 at the lowest I; ratio > 1 from the lowest I to I ≈ 0.1; ≥ {TREND:.0%} pairs up with ξ",
        meas, "yes" if all(ok) else ("partly" if any(ok) else "no"))
    # 7. collapse: g and b on xi I with negative exponents, e on I^(1/4)/xi, truncated
    for m, name in (("g", "elongation"), ("b", "breakage")):
        a, ae = fits.get(f"alpha_{m}", math.nan), fits.get(f"alpha_{m}_err", math.nan)
        n, ne = fits.get(f"n_{m}", math.nan), fits.get(f"n_{m}_err", math.nan)
        if not np.isfinite(a) or not (ae <= MAX_ERR):
            add(f"K_{m} t_i ({name}) collapses on ξ·I with n_{m} < 0",
                f"α_{m} about 1 (β = +1); n_{m} < 0 by two errors",
                f"α_{m} = {a:.2f} ± {ae:.2g}: undetermined" if np.isfinite(a) else "no fit", "not testable")
            continue
        ok = [_about(a, ae, 1.0), np.isfinite(n) and n + 2 * (ne if np.isfinite(ne) else 0) < 0]
        add(f"K_{m} t_i ({name}) collapses on ξ·I with n_{m} < 0",
            f"α_{m} about 1 (β = +1); n_{m} < 0 by two errors",
            f"α_{m} = {a:.2f} ± {ae:.2g}, n_{m} = {n:.2f} ± {ne:.2g}",
            "yes" if all(ok) else ("partly" if any(ok) else "no"))
    a, ae = fits.get("alpha_e", math.nan), fits.get("alpha_e_err", math.nan)
    n, ne = fits.get("n_e", math.nan), fits.get("n_e_err", math.nan)
    I0, I0e = fits.get("I0", math.nan), fits.get("I0_err", math.nan)
    if not np.isfinite(a) or not (ae <= MAX_ERR):
        add("K_e t_i collapses on I^(1/4)/ξ, truncated at a threshold (borderline ξ ∝ I^(1/4))",
            "α_e about 1/4 (β = −1); a threshold I0 > 0 and n_e > 0, each by two errors",
            f"α_e = {a:.2f} ± {ae:.2g}: undetermined" if np.isfinite(a) else "no fit", "not testable")
    else:
        # both by two errors, as the signs of n_g and n_b: a threshold or an exponent
        # consistent with zero is not found
        ok = [_about(a, ae, 0.25), np.isfinite(I0) and I0 - 2 * (I0e if np.isfinite(I0e) else 0) > 0,
              np.isfinite(n) and n - 2 * (ne if np.isfinite(ne) else 0) > 0]
        add("K_e t_i collapses on I^(1/4)/ξ, truncated at a threshold (borderline ξ ∝ I^(1/4))",
            "α_e about 1/4 (β = −1); a threshold I0 > 0 and n_e > 0, each by two errors",
            f"α_e = {a:.2f} ± {ae:.2g}, I0 = {I0:.2g} ± {I0e:.2g}, n_e = {n:.2f} ± {ne:.2g}",
            "yes" if all(ok) else ("partly" if any(ok) else "no"))
    return rows


def table(by_protocol, measured=True):
    """Markdown table: one row per observation, one verdict column per protocol (the
    measured values follow each verdict; measured=False: the verdicts only, without the
    criteria)."""
    names = list(by_protocol)
    first = by_protocol[names[0]]
    if measured:
        lines = ["| SPEC 7 observation | criterion | " + " | ".join(names) + " |",
                 "|---|---|" + "---|" * len(names)]
    else:
        lines = ["| SPEC 7 observation | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for k, r in enumerate(first):
        if measured:
            cells = [f"**{by_protocol[p][k]['verdict']}**: {by_protocol[p][k]['measured']}" for p in names]
            lines.append(f"| {r['observation']} | {r['criterion']} | " + " | ".join(cells) + " |")
        else:
            lines.append(f"| {r['observation']} | " + " | ".join(by_protocol[p][k]["verdict"] for p in names) + " |")
    return "\n".join(lines) + "\n"
