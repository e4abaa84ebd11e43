"""Analysis of a fixed-time sweep (issue 14, SPEC 4 and 7): both protocols side by side.

  fixed_time.py DIR [--results RESDIR] [--nboot N] [--mb initial|every|net] [--mg D|D0]

DIR is a sweep written by `sweep.py points ... --time T` (points.txt, pNN/series.dat.gz of
the finished points, those with pNN/done).  For every finished run the rates are fitted
three times:
  "whole": over the whole run, as the study does (its runs last the same time);
  "from 0.5": from strain 0.5 on, as the fixed-strain sweep of results/ does;
  "before half eroded": from the start to the first sample where M_e exceeds 0.5 (the
  whole run if it never does): a run whose agglomerate is eroded away within T has
  curves that saturate, and a slope over the whole run then measures T, not the rate.
Runs that dispersed at once (more than half of the members lost before strain 1) are
marked, kept out of the fits and shown in the phase diagram.  Realisations of one point
(-var perturb k) give the scatter of a single run's rate, per mode and protocol, as an
absolute floor and a relative part fitted to the variances of the points that have them
(scatter_model); it is added in quadrature to each run's own standard error, and the fits
use the mean over the realisations of a point.  Runs with -var kn
other than the sweep's are the stiffness checks, not fitted: each is compared with the soft
run of the same (I, xi) over the same time (the check's duration: a check may be shorter
than the sweep's runs, and the soft run is then cut at that time), in every protocol.

M_b and M_g are the readings given by --mb and --mg (doc/fix_agglomerate.rst; a series
written before the readings were output has M_b counted at every loss, which is then
used); runs.csv and readings.md also have K t_i of every reading.

Writes RESDIR (default DIR/results): runs.csv, readings.md, fits.json, fits.md (both protocols, with
errors), checks.md and checks.json (stiffness: ratios with errors), and figures: rates_raw.png (K against I, the study's
figure 5), for each protocol its collapse, master curves and phase diagram (scaling.py;
figures 7 and 8), M_g and M_b against strain at the lowest I and M_e against strain at
I near 0.1 (figures 3 and 4), forces.png (dry-wet forces against I, figure 6).
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402
import join_parts  # noqa: E402
import observations  # noqa: E402
import scaling  # noqa: E402
import sweep  # noqa: E402

# name, start strain, end: None (the run's) or "half eroded"
PROTOCOLS = (("whole", 0.0, None), ("from 0.5", 0.5, None), ("before half eroded", 0.0, "half"))
MIN_SAMPLES = 10    # a window shorter than this falls back to the whole run


def half_eroded(series, start=0.0):
    """Strain reached at the last sample before half the members are eroded (M_e >= 0.5:
    the sample at exactly 0.5 is half eroded), counting in time from the first sample of
    strain >= start; None if it never happens (or if that leaves fewer than MIN_SAMPLES
    samples).  The strain is the largest reached so far: v t / h falls when h jumps, and
    agg_analysis.window_rows ends the window where the strain first reaches it."""
    s, me = series["strain_now"], series["Me"]
    i0, i1 = agg_analysis.window_rows(series, start)
    if i1 < i0:
        return None
    over = np.nonzero(me[i0:] >= 0.5)[0]
    if len(over) == 0 or i0 + over[0] < MIN_SAMPLES:
        return None
    return float(np.max(s[:i0 + over[0]]))


MODES = ("g", "b", "e")


def finished(d):
    """(name, deck variables) of the finished points, in the order of points.txt."""
    out = []
    for name, spec in sweep.read_points(d):
        if os.path.isfile(os.path.join(d, name, "done")):
            out.append((name, sweep.point_vars(spec)))
    return out


def largest_me_rise(series):
    """The largest rise of M_e between two analyses: a lump leaving at once (fix
    agglomerate drains a fragment in one analysis)."""
    me = series["Me"]
    return float(np.max(np.diff(me))) if len(me) > 1 else 0.0


def fit_windows(pdir, base, series):
    """One row per protocol for the run in pdir whose series is given: its rates and means
    over each protocol's window."""
    rows = []
    for proto, start, end in PROTOCOLS:
        if end == "half":
            end = half_eroded(series, start)
        r = agg_analysis.analyse(pdir, start=start, end=end, series=series)
        s = r["series"]
        dme = largest_me_rise(s)
        row = dict(base, protocol=proto, I=r["I"], xi=r["xi"], strain=r["strain_end"],
                   fit_end=end if end is not None else r["strain_end"],
                   steady_from=r["start"], dispersed=sweep.dispersed(s), Fn=r["Fn"],
                   Ft=r["Ft"], gdot=r["gdot"], dMe_max=dme,
                   r2_g=float(r["K_g"].r2), r2_b=float(r["K_b"].r2))
        for m in MODES:
            f, fr = r[f"K_{m}_ti"], r[f"K_{m}"]
            row[f"K{m}_ti"], row[f"K{m}_ti_serr"] = float(f.slope), float(f.slope_err)
            row[f"K{m}"] = float(fr.slope)
            row[f"M{m}_end"] = float(s[f"M{m}"][-1])
        row.update(sweep.reading_columns(r))
        rows.append(row)
    return rows


BASE_KEYS = ("name", "I_target", "gamma_s", "kn", "perturb", "duration", "dt")


def run_base(name, v):
    """The fields of a run's rows that come from its deck variables (BASE_KEYS)."""
    return {"name": name, "I_target": float(v["I_target"]), "gamma_s": float(v["gamma_s"]),
            "kn": float(v.get("kn", "1e6")), "perturb": int(v.get("perturb", "0")),
            "duration": float(v.get("duration", "0")), "dt": float(v.get("dt", "7e-7"))}


def runs(d):
    rows = []
    for name, v in finished(d):
        pdir = os.path.join(d, name)
        series = agg_analysis.read_series(os.path.join(pdir, "series.dat"))
        rows += fit_windows(pdir, run_base(name, v), series)
    return rows


def truncated(series, dt, t_end):
    """The rows of a series up to time t_end (s), time = step x dt."""
    m = series["TimeStep"] * dt <= t_end * (1 + 1e-9)
    return {k: v[m] for k, v in series.items()}


def stiffness_checks(d, rows, soft, scatter):
    """Each run at another k_n against the first realisation at the sweep's k_n of the same
    (I, xi), both fitted over the same time (the check's duration, which may be shorter than
    the soft run's: its series is cut there) in every protocol.  The ratio's error combines
    both slopes' standard errors and, when measured, the realisation sd of one run
    (run_sd of scatter[protocol][mode]) for each of the two runs."""
    lines = ["| point | k_n | protocol | window (s) | mode | K t_i, this k_n | K t_i, k_n = %g | ratio |"
             " ratio − 1 in errors | I, this / soft | ⟨f_n⟩, this / soft |" % soft,
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    out = []
    for r in rows:
        if r["kn"] == soft or r["protocol"] != PROTOCOLS[0][0]:
            continue
        ref = [q for q in rows if q["kn"] == soft and q["perturb"] == 0
               and q["protocol"] == r["protocol"] and key(q)[:2] == key(r)[:2]]
        if not ref:
            lines.append(f"| {r['name']} | {r['kn']:g} | – | – | – | – | not run | – | – | – | – |")
            continue
        q = ref[0]
        series = agg_analysis.read_series(os.path.join(d, q["name"], "series.dat"))
        T = r["duration"] if r["duration"] > 0 else float("inf")
        cut = truncated(series, q["dt"], T)
        mine = {x["protocol"]: x for x in rows if x["name"] == r["name"]}
        base = {k: q[k] for k in BASE_KEYS}          # the soft run's deck variables
        theirs = {x["protocol"]: x for x in fit_windows(os.path.join(d, q["name"]), base, cut)}
        for proto, _, _ in PROTOCOLS:
            a, b = mine[proto], theirs[proto]
            for m in MODES:
                ya, yb = a[f"K{m}_ti"], b[f"K{m}_ti"]
                if not (ya > 0 and yb > 0):
                    ratio = err = float("nan")
                else:
                    model = scatter.get(proto, {}).get(m, (float("nan"), float("nan")))
                    ra = math.hypot(a[f"K{m}_ti_serr"], run_sd(model, ya)) / ya
                    rb = math.hypot(b[f"K{m}_ti_serr"], run_sd(model, yb)) / yb
                    ratio = ya / yb
                    err = ratio * math.hypot(ra, rb)
                out.append({"name": r["name"], "soft": q["name"], "protocol": proto, "mode": m,
                            "kn": r["kn"], "window": min(T, float(cut["TimeStep"][-1]) * q["dt"]),
                            "K": ya, "K_err": a[f"K{m}_ti_serr"], "K_soft": yb,
                            "K_soft_err": b[f"K{m}_ti_serr"], "ratio": ratio, "ratio_err": err,
                            "I_ratio": a["I"] / b["I"], "Fn_ratio": a["Fn"] / b["Fn"]})
                o = out[-1]
                dev = (ratio - 1) / err if err > 0 else float("nan")
                lines.append(
                    f"| {r['name']} (I = {a['I']:.3g}, ξ = {a['xi']:.2g}) against {q['name']} | {r['kn']:g} | "
                    f"{proto} | {o['window']:.3g} | {m} | {ya:.3g} ± {o['K_err']:.2g} | "
                    f"{yb:.3g} ± {o['K_soft_err']:.2g} | {ratio:.3g} ± {err:.2g} | {dev:+.1f} | "
                    f"{o['I_ratio']:.3f} | {o['Fn_ratio']:.3f} |")
    return out, "\n".join(lines) + "\n"


def cost(d):
    """Run time of each finished point from its log: wall seconds of the run, the CPU use
    LAMMPS reports (below 100 % when the core was shared), core seconds = wall x use,
    steps and atoms.  [(name, dict)]"""
    pat = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
    planned = re.compile(r"^STAGE shear: .* (\d+) steps for strain")
    use = re.compile(r"([0-9.]+)% CPU use with (\d+) MPI tasks")
    out = []
    for name, v in finished(d):
        # a point stopped and continued has a log per part (log.lammps, log.<step>.lammps)
        logs = sorted(glob.glob(os.path.join(d, name, "log*.lammps")))
        if not logs:
            continue    # logs are not kept in git: a clone has the results, not the costs
        wall = steps = core = 0.0
        atoms = procs = None
        parts = 0
        nsteps = 0
        for log in logs:
            with open(log, errors="replace") as f:
                lines = f.readlines()
            part = None
            for k, line in enumerate(lines):
                pl = planned.search(line)
                if pl:
                    nsteps = max(nsteps, int(pl.group(1)))
                m = pat.search(line)
                if m and int(m.group(3)) > 0:
                    part = [float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4)), None]
                    for l2 in lines[k + 1:k + 4]:
                        u = use.search(l2)
                        if u:
                            part[4] = float(u.group(1)) / 100.0
            if part is None:
                continue
            w, procs, n, atoms, cpu = part
            wall += w
            steps += n
            core += w * procs * (min(cpu, 1.0) if cpu else 1.0)
            parts += 1
        if not steps:
            continue
        # a part killed at a session's end has no timing line, and the part continued from
        # its checkpoint reran some of its steps: the point's cost is the timed parts' rate
        # times its planned steps (marked "estimated")
        estimated = bool(nsteps) and steps < nsteps
        if estimated:
            wall *= nsteps / steps
            core *= nsteps / steps
            steps = nsteps
        out.append((name, {"wall": wall, "procs": procs, "steps": int(steps), "atoms": atoms,
                           "estimated": estimated,
                           "cpu_use": core / (wall * procs) if wall else float("nan"),
                           "core_s": core, "parts": parts,
                           "I_target": float(v["I_target"]), "gamma_s": float(v["gamma_s"]),
                           "kn": float(v.get("kn", "1e6")), "perturb": int(v.get("perturb", "0"))}))
    return out


def cost_table(costs, soft):
    """runtime.md: one row per point, and the totals of the grid, the extra realisations
    and the stiffness checks."""
    lines = ["| point | I | γ_s (N/m) | k_n | steps | wall (s) | CPU use | core s | µs per atom-step |",
             "|---|---|---|---|---|---|---|---|---|"]
    groups = {"grid": [], "realisations": [], "stiffness checks": []}
    for name, c in costs:
        g = "stiffness checks" if c["kn"] != soft else ("realisations" if c["perturb"] else "grid")
        groups[g].append(c)
        lines.append(f"| {name} | {c['I_target']:g} | {c['gamma_s']:.3g} | {c['kn']:g} | {c['steps']} | "
                     f"{c['wall']:.0f}{' (est.)' if c.get('estimated') else ''} | {c['cpu_use']:.0%} | "
                     f"{c['core_s']:.0f}{' (est.)' if c.get('estimated') else ''} | "
                     f"{1e6 * c['core_s'] / (c['steps'] * c['atoms']):.3f} |")
    if any(c.get("estimated") for _, c in costs):
        lines += ["", "(est.): a part of the point was killed before LAMMPS printed its timing; "
                  "its cost is the timed parts' cost per step times the planned steps."]
    lines += ["", "| part | points | wall, sum (h) | core hours | core s per point (median) |",
              "|---|---|---|---|---|"]
    for g, cs in groups.items():
        if cs:
            lines.append(f"| {g} | {len(cs)} | {sum(c['wall'] for c in cs) / 3600:.2f} | "
                         f"{sum(c['core_s'] for c in cs) / 3600:.2f} | "
                         f"{np.median([c['core_s'] for c in cs]):.0f} |")
    return "\n".join(lines) + "\n"


def key(r):
    return (round(r["I_target"], 9), round(r["gamma_s"], 12), r["kn"])


def scatter_model(groups):
    """The scatter of one run's rate between realisations, sd(K) = sqrt(a^2 + (r K)^2): an
    absolute floor a and a relative part r.  A rate near zero (no elongation, a few members
    eroded) scatters by about as much as a large one, so a relative sd alone would blow up
    there.  a^2 and r^2 are the least-squares fit of the groups' variances to
    a^2 + r^2 mean^2 (each clipped at zero, the other refitted); one group gives r only
    (or a only if its mean is zero).  groups: [(mean, variance)].  (a, r), nan if none."""
    g = [(m, v) for m, v in groups if np.isfinite(m) and np.isfinite(v)]
    if not g:
        return float("nan"), float("nan")
    m2 = np.array([m * m for m, _ in g])
    var = np.array([v for _, v in g])
    if len(g) == 1:
        return (0.0, float(math.sqrt(var[0] / m2[0]))) if m2[0] > 0 else (float(math.sqrt(var[0])), 0.0)
    A, R = np.linalg.lstsq(np.column_stack([np.ones_like(m2), m2]), var, rcond=None)[0]
    if A < 0:
        A, R = 0.0, float(np.sum(var * m2) / np.sum(m2 * m2)) if np.sum(m2 * m2) > 0 else 0.0
    if R < 0:
        A, R = float(np.mean(var)), 0.0
    return float(math.sqrt(A)), float(math.sqrt(R))


def run_sd(model, K):
    """One run's realisation sd at rate K under scatter_model's (a, r); 0 if unmeasured."""
    a, r = model
    if not (np.isfinite(a) and np.isfinite(r)):
        return 0.0
    return math.hypot(a, r * K)


def realisation_scatter(rows, proto):
    """scatter_model of each mode's K t_i from the points with several realisations (at any
    k_n): {mode: (a, r)}, and the number of such points."""
    groups = {}
    for r in rows:
        if r["protocol"] == proto:
            groups.setdefault(key(r), []).append(r)
    stats = {m: [] for m in MODES}
    n = 0
    for g in groups.values():
        if len(g) < 2:
            continue
        n += 1
        for m in MODES:
            y = np.array([r[f"K{m}_ti"] for r in g])
            stats[m].append((float(np.mean(y)), float(np.var(y, ddof=1))))
    return {m: scatter_model(v) for m, v in stats.items()}, n


def point_rows(rows, proto, soft_kn, scatter):
    """One row per (I, xi) point of the sweep's stiffness: the mean over its realisations,
    with errors = own standard error (+) the realisation sd of one run (run_sd at the
    mean) / sqrt(n)."""
    groups = {}
    for r in rows:
        if r["protocol"] == proto and r["kn"] == soft_kn:
            groups.setdefault(key(r), []).append(r)
    out = []
    for g in groups.values():
        p = {"name": "+".join(r["name"] for r in g), "n": len(g),
             "dispersed": any(r["dispersed"] for r in g)}
        for k in ("I", "xi", "strain", "Fn", "Ft", "I_target", "gamma_s", "gdot", "r2_g", "r2_b"):
            p[k] = float(np.mean([r[k] for r in g]))
        for m in MODES:
            y = np.array([r[f"K{m}_ti"] for r in g])
            se = np.array([r[f"K{m}_ti_serr"] for r in g])
            p[f"K{m}_ti"] = float(np.mean(y))
            p[f"K{m}_ti_err"] = float(math.sqrt(np.mean(se ** 2) + run_sd(scatter[m], np.mean(y)) ** 2)
                                      / math.sqrt(len(g)))
            # the slopes' own error alone: whether the point erodes (scaling.own_err)
            p[f"K{m}_ti_serr"] = float(math.sqrt(np.mean(se ** 2) / len(g)))
            p[f"K{m}"] = float(np.mean([r[f"K{m}"] for r in g]))
            p[f"M{m}_end"] = float(np.mean([r[f"M{m}_end"] for r in g]))
        p["dMe_max"] = float(max(r["dMe_max"] for r in g))
        out.append(p)
    return sorted(out, key=lambda p: (p["gamma_s"], p["I_target"]))


def xi_label(x):
    return f"ξ = {x:.2g}"


def plot_raw(points, outdir, proto):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    xis = sorted({round(p["xi"], 2) for p in points})
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(xis), 1)))
    names = {"g": "elongation $K_g$", "b": "breakage $K_b$", "e": "erosion $K_e$"}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, m in zip(axes, MODES):
        for c, x0 in zip(colours, xis):
            s = sorted((p for p in points if round(p["xi"], 2) == x0), key=lambda p: p["I"])
            ok = [p for p in s if p[f"K{m}"] > 0 and not p["dispersed"]]
            if ok:
                ax.errorbar([p["I"] for p in ok], [p[f"K{m}"] for p in ok],
                            yerr=[p[f"K{m}_ti_err"] * p["gdot"] for p in ok], fmt="o-",
                            color=c, ms=4, label=xi_label(x0))
            dis = [p for p in s if p["dispersed"] and p[f"K{m}"] > 0]
            if dis:
                ax.plot([p["I"] for p in dis], [p[f"K{m}"] for p in dis], "x", color=c, ms=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("inertial number I")
        ax.set_ylabel("rate K (1/s)")
        ax.set_title(names[m] + f" ({proto}; x: dispersed at once)", fontsize=9)
        scaling.tidy_log_axes(ax)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "rates_raw.png"), dpi=120)
    plt.close(fig)


def sweep_stiffness(rows):
    """The sweep's own k_n: the most common one (the softest of a tie); runs at another
    k_n are the stiffness checks."""
    kns = [r["kn"] for r in rows]
    return min(set(kns), key=lambda k: (-kns.count(k), k)) if kns else None


def soft_whole(rows):
    """The whole-run rows of the first realisation at the sweep's own k_n: the runs the
    figures of single runs draw."""
    soft = sweep_stiffness(rows)
    return [r for r in rows if r["protocol"] == "whole" and r["perturb"] == 0 and r["kn"] == soft]


def plot_M_and_forces(d, rows, points, outdir):
    """The study's figures 3, 4 and 6 (SPEC 7): M_g and M_b against strain for every xi at
    the lowest I, M_e against strain for every xi at the I nearest 0.1, and the dry-wet
    normal force against I, one curve per xi."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    whole = soft_whole(rows)
    if not whole:
        return
    targets = sorted({r["I_target"] for r in whole})
    panels = (("M_gb_lowest_I.png", min(targets), ("g", "b")),
              ("M_e_I_near_0.1.png", min(targets, key=lambda t: abs(math.log(t / 0.1))), ("e",)))
    for fname, it, modes in panels:
        sel = sorted((r for r in whole if r["I_target"] == it), key=lambda r: r["xi"])
        fig, axes = plt.subplots(1, len(modes), figsize=(5.5 * len(modes), 4), squeeze=False)
        colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(sel), 1)))
        any_half = False
        for c, r in zip(colours, sel):
            s = agg_analysis.read_series(os.path.join(d, r["name"], "series.dat"))
            g = s["strain_now"]
            half = half_eroded(s)
            any_half |= half is not None
            for ax, m in zip(axes[0], modes):
                ax.plot(g, s[f"M{m}"], color=c, lw=1.2, label=xi_label(r["xi"]))
                # the linear fits of the whole run (dashed) and, if the agglomerate was
                # half eroded within T, of the window before (dotted)
                for end, ls in ((None, "--"), (half, ":")):
                    w = g <= end if end is not None else np.ones_like(g, bool)
                    if end is None or w.sum() >= MIN_SAMPLES:
                        k, b = np.polyfit(g[w], s[f"M{m}"][w], 1)
                        ax.plot(g[w][[0, -1]], b + k * g[w][[0, -1]], ls, color=c, lw=0.9)
        for ax, m in zip(axes[0], modes):
            ax.plot([], [], "k--", lw=0.9, label="fit, whole run")
            if any_half:
                ax.plot([], [], "k:", lw=0.9, label="fit before half eroded")
            ax.set_xlabel("shear strain")
            ax.set_ylabel(f"$M_{m}$")
            ax.set_title(f"I = {np.mean([r['I'] for r in sel]):.2g}, T = {sel[0]['duration']:g} s",
                         fontsize=9)
        axes[0][0].legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, fname), dpi=120)
        plt.close(fig)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    xis = sorted({round(p["xi"], 2) for p in points})
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(xis), 1)))
    for ax, k, lab in ((axes[0], "Fn", "n"), (axes[1], "Ft", "t")):
        for c, x0 in zip(colours, xis):
            s = sorted((p for p in points if round(p["xi"], 2) == x0), key=lambda p: p["I"])
            ax.plot([p["I"] for p in s], [p[k] for p in s], "o-", color=c, label=xi_label(x0))
        ax.axhline(1.0, color="gray", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_xlabel("inertial number I")
        ax.set_ylabel(rf"$\langle f_{lab}\rangle / \sigma_p \langle d\rangle^2$ (dry–wet contacts)")
        scaling.tidy_log_axes(ax)
    axes[0].legend(fontsize=7)
    axes[0].set_title("normal force (dotted: the confining force)", fontsize=9)
    axes[1].set_title("tangential force", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "forces.png"), dpi=120)
    plt.close(fig)


STUDY_ALPHA = {"g": 1.0, "b": 1.0, "e": 0.25}


def study_combination(points):
    """The master curves at the study's combinations (SPEC 7: xi I for g and b, I^(1/4)/xi
    for e), alpha fixed, A and n (and X0) fitted: {m: (X, fit)}.  Beside the collapse at
    the fitted alpha, this says how far the study's own scaling carries our data."""
    use = [p for p in points if not p["dispersed"]]
    I = np.array([p["I"] for p in use])
    xi = np.array([p["xi"] for p in use])
    out = {}
    for m in MODES:
        X = I ** STUDY_ALPHA[m] * xi ** scaling.BETA[m]
        y = np.array([p[f"K{m}_ti"] for p in use])
        e = np.array([p[f"K{m}_ti_err"] for p in use])
        try:
            if m == "e":
                er = np.array([scaling.eroding(p) for p in use], bool)
                f = scaling.fit_truncated_power_law(X, np.where(er, y, 0.0), e, er)
            else:
                f = scaling.fit_power_law(X, y, e)
        except (ValueError, np.linalg.LinAlgError):
            f = None
        out[m] = (X, y, e, f)
    return out


def plot_study_combination(points, outdir, proto):
    """The study's figure 7: K t_i against xi I (g, b) and I^(1/4)/xi (e), linear and
    log-log, with the master curve fitted at that combination."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sc = study_combination(points)
    use = [p for p in points if not p["dispersed"]]
    xis = sorted({round(p["xi"], 2) for p in use})
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(xis), 1)))
    xlab = {"g": r"$\xi\, I$", "b": r"$\xi\, I$", "e": r"$I^{1/4} / \xi$"}
    names = {"g": "elongation", "b": "breakage", "e": "erosion"}
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    for col, m in enumerate(MODES):
        X, y, e, f = sc[m]
        for row in (0, 1):
            ax = axes[row][col]
            for c, x0 in zip(colours, xis):
                s = np.array([round(p["xi"], 2) == x0 for p in use])
                if row == 1:
                    s &= y > 0
                lo = np.minimum(e[s], 0.95 * y[s]) if row == 1 else e[s]
                ax.errorbar(X[s], y[s], yerr=[lo, e[s]], fmt="o", ms=4, capsize=2, color=c,
                            label=xi_label(x0))
            if f is not None:
                if m == "e":
                    xs = np.geomspace(f["X0"] * 1.001, X.max(), 200) if f["X0"] > 0 else np.geomspace(X.min(), X.max(), 200)
                    ys = f["A"] * np.clip(xs - f["X0"], 1e-300, None) ** f["n"]
                    lab = f"fit {f['A']:.2g} (X − {f['X0']:.2g})^{f['n']:.2f}"
                    ax.axvline(f["X0"], color="k", ls=":", lw=0.8)
                else:
                    xs = np.geomspace(X.min(), X.max(), 200)
                    ys = f["A"] * xs ** f["n"]
                    lab = f"fit {f['A']:.2g} X^{f['n']:.2f} (± {f['n_err']:.2f})"
                ax.plot(xs, ys, "k-", lw=1.2, label=lab)
            if row == 1:
                ax.set_xscale("log")
                ax.set_yscale("log")
                scaling.tidy_log_axes(ax)
            ax.set_xlabel(xlab[m])
            ax.set_ylabel(rf"$K_{m}\, t_i$ ({names[m]})")
        axes[0][col].legend(fontsize=7)
    fig.suptitle(f"normalised rates at the study's combinations ({proto} run fits; top linear, bottom log–log)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "study_combination.png"), dpi=120)
    plt.close(fig)
    return {m: sc[m][3] for m in MODES}


def read_dump(path):
    """Frames of a LAMMPS 'dump custom' text file: [(step, box (3x2), {column: array})]."""
    with open(path) as f:
        _, recs = join_parts.dump_records(f.read().splitlines())
    frames = []
    for step, lines in recs:
        n = int(lines[3])
        box = np.array([[float(x) for x in lines[5 + j].split()[:2]] for j in range(3)])
        cols = lines[8].split()[2:]
        data = np.array([[float(x) for x in l.split()] for l in lines[9:9 + n]])
        frames.append((step, box, {c: data[:, j] for j, c in enumerate(cols)}))
    return frames


def plot_profiles(d, rows, outdir):
    """The study's figure 1: steady v_x(z) for every xi at the lowest I, and for every I
    at the xi nearest 5 (the study's)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    whole = [r for r in soft_whole(rows) if os.path.isfile(os.path.join(d, r["name"], "profile.dat"))]
    if not whole:
        return
    lowest = min(r["I_target"] for r in whole)
    xi5 = min({r["gamma_s"] for r in whole}, key=lambda g: abs(math.log(
        [r["xi"] for r in whole if r["gamma_s"] == g][0] / 5)))
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), sharey=True)
    sets = ((axes[0], sorted((r for r in whole if r["I_target"] == lowest), key=lambda r: r["xi"]),
             lambda r: xi_label(r["xi"]), f"I = {lowest:g}"),
            (axes[1], sorted((r for r in whole if r["gamma_s"] == xi5), key=lambda r: r["I"]),
             lambda r: f"I = {r['I']:.2g}", None))
    for ax, sel, lab, title in sets:
        colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(sel), 1)))
        for c, r in zip(colours, sel):
            pdir = os.path.join(d, r["name"])
            ser = agg_analysis.read_series(os.path.join(pdir, "series.dat"))
            pr = agg_analysis.mean_profile(agg_analysis.read_profiles(os.path.join(pdir, "profile.dat")),
                                           ser, min(0.5, 0.5 * ser["strain_now"][-1]))
            # bins the dilating bed reaches only part of the time are left out
            ok = pr["count"] > 0.1 * np.median(pr["count"][pr["count"] > 0])
            ax.plot(pr["vx_over_v"][ok], pr["zeta"][ok], "o-", ms=3, lw=0.8, color=c, label=lab(r))
        ax.plot([0, 1], [0, 1], "k:", lw=0.8, label="uniform shear")
        ax.set_xlabel("$v_x / v$ (top wall velocity $v$)")
        ax.set_title(title or (xi_label(sel[0]["xi"]) if sel else ""), fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_ylabel("height above the bottom wall crest / h")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "profiles.png"), dpi=120)
    plt.close(fig)


def pick_states(rows):
    """Runs that show the study's four states (figure 2), from the whole-run rows of the
    soft grid: intact (least eroded at the lowest I and largest xi), elongated and eroded
    (the largest M_g with M_e below 0.5), eroded and broken (the largest M_b with M_e
    above 0.5, not dispersed), dispersed at once (if any run was)."""
    w = soft_whole(rows)
    if not w:
        return []
    out = []
    low = min(r["I_target"] for r in w)
    intact = max((r for r in w if r["I_target"] == low), key=lambda r: r["xi"])
    out.append(("intact", intact))
    mid = [r for r in w if r["Me_end"] < 0.5 and r is not intact and not r["dispersed"]]
    if mid:
        out.append(("elongated, eroded", max(mid, key=lambda r: r["Mg_end"])))
    broken = [r for r in w if r["Me_end"] >= 0.5 and not r["dispersed"]]
    if broken:
        out.append(("eroded and broken", max(broken, key=lambda r: r["Mb_end"])))
    disp = [r for r in w if r["dispersed"]]
    if disp:
        out.append(("dispersed at once", min(disp, key=lambda r: r["xi"])))
    return out


def plot_snapshots(d, rows, outdir):
    """The study's figure 2: the agglomerate's initial members in the last dump frame of
    a few runs (x-z projection, unwrapped about their centre): still in the agglomerate
    (blue), lost (orange), and the dry flow particles of a slab through the centre (grey).
    Needs the runs' scene.dump (not kept in git); skipped without them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    states = [(s, r) for s, r in pick_states(rows)
              if os.path.isfile(os.path.join(d, r["name"], "scene.dump"))]
    if not states:
        return
    fig, axes = plt.subplots(1, len(states), figsize=(3.0 * len(states), 4.4), squeeze=False)
    for ax, (state, r) in zip(axes[0], states):
        frames = read_dump(os.path.join(d, r["name"], "scene.dump"))
        ids0 = set(frames[0][2]["id"][frames[0][2]["v_member"] > 0].astype(int))
        step, box, a = frames[-1]
        L = box[:, 1] - box[:, 0]
        mem0 = np.array([int(i) in ids0 for i in a["id"]])
        now = a["v_member"] > 0
        # centre of the members by the mean of angles (periodic x, y)
        c = []
        for k, col in enumerate("xy"):
            th = 2 * np.pi * (a[col][mem0] - box[k, 0]) / L[k]
            c.append(box[k, 0] + L[k] * (np.arctan2(np.sin(th).mean(), np.cos(th).mean()) % (2 * np.pi)) / (2 * np.pi))
        dx = (a["x"] - c[0] + 0.5 * L[0]) % L[0] - 0.5 * L[0]
        dy = (a["y"] - c[1] + 0.5 * L[1]) % L[1] - 0.5 * L[1]
        dav = 2 * np.mean(a["radius"])
        slab = (~mem0) & (np.abs(dy) < 1.0 * dav)
        for sel, col, alpha in ((slab, "0.75", 0.6), (mem0 & ~now, "tab:orange", 0.9), (mem0 & now, "tab:blue", 0.9)):
            dd = 2 * a["radius"][sel] / dav
            ax.add_collection(EllipseCollection(dd, dd, np.zeros(sel.sum()), units="xy",
                                                offsets=np.column_stack([dx[sel] / dav, a["z"][sel] / dav]),
                                                transOffset=ax.transData, facecolors=col, alpha=alpha,
                                                edgecolors="none"))
        ax.set_xlim(-0.5 * L[0] / dav, 0.5 * L[0] / dav)
        ax.set_ylim(box[2, 0] / dav, box[2, 1] / dav)
        ax.set_aspect("equal")
        ax.set_xlabel("x − centre (⟨d⟩)")
        ser = agg_analysis.read_series(os.path.join(d, r["name"], "series.dat"))
        strain = float(np.interp(step, ser["TimeStep"], ser["strain_now"]))
        lost = (mem0 & ~now).sum() / max(len(ids0), 1)
        if state.startswith("elongated") and lost == 0:
            state = "elongated"
        ax.set_title(f"{state}\nI = {r['I']:.2g}, {xi_label(r['xi'])}; strain {strain:.2g}, lost {100 * lost:.0f} %",
                     fontsize=9)
    axes[0][0].set_ylabel("z (⟨d⟩)")
    fig.suptitle("initial members at mid-run: blue in the agglomerate, orange lost; grey: dry slab", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "snapshots.png"), dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--results", default=None)
    ap.add_argument("--nboot", type=int, default=100)
    agg_analysis.add_reading_options(ap)
    a = ap.parse_args(argv)
    agg_analysis.set_readings(a)
    res = a.results or os.path.join(a.dir, "results")
    os.makedirs(res, exist_ok=True)
    rows = runs(a.dir)
    if not rows:
        sys.exit(f"no finished point in {a.dir}")
    soft = sweep_stiffness(rows)
    cols = list(rows[0].keys())
    with open(os.path.join(res, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(res, "readings.md"), "w") as f:
        f.write(sweep.readings_table(rows, window="protocol"))
    names = [p[0] for p in PROTOCOLS]
    out, lines = {}, ["| quantity | " + " | ".join(names) + " |",
                      "|---|" + "---|" * len(names)]
    per, obs = {}, {}
    for proto, _, _ in PROTOCOLS:
        scatter, ngroups = realisation_scatter(rows, proto)
        pts = point_rows(rows, proto, soft, scatter)
        per[proto] = (pts, scatter, ngroups)
        entry = {"points": len(pts), "dispersed": sum(p["dispersed"] for p in pts),
                 "realisation_groups": ngroups,
                 "scatter_abs": {m: scatter[m][0] for m in MODES},
                 "scatter_rel": {m: scatter[m][1] for m in MODES}}
        sub = os.path.join(res, proto.replace(" ", "_").replace(".", ""))
        os.makedirs(sub, exist_ok=True)
        try:
            fits, extra = scaling.analyse(pts, nboot=a.nboot)
            entry.update(fits)
            scaling.plot_all(pts, fits, extra, sub)
        except (ValueError, np.linalg.LinAlgError) as e:
            entry["no_fit"] = str(e)
        out[proto] = entry
        obs[proto] = observations.observations(pts, entry)
        sf = plot_study_combination(pts, sub, proto)
        for m in MODES:
            if sf[m] is not None:
                entry[f"n_{m}_study_X"] = sf[m]["n"]
                entry[f"n_{m}_study_X_err"] = sf[m]["n_err"]
        plot_raw(pts, sub, proto)         # figure 5 in every window
        if proto == "whole":
            plot_raw(pts, res, proto)
    with open(os.path.join(res, "fits.json"), "w") as f:
        json.dump({"conventions": scaling.CONVENTIONS, "stiffness": soft, **out}, f, indent=1)

    def cell(proto, k):
        e = out[proto]
        if k in e and (k + "_err") in e:
            return f"{e[k]:.3g} ± {e[k + '_err']:.2g}"
        return e.get(k, "–") if not isinstance(e.get(k), float) else f"{e[k]:.3g}"
    for k in ("points", "dispersed", "realisation_groups", "alpha_g", "n_g", "A_g", "alpha_b",
              "n_b", "A_b", "alpha_e", "n_e", "A_e", "I0", "scatter_g", "scatter_b", "scatter_e",
              "n_g_study_X", "n_b_study_X", "n_e_study_X"):
        lines.append(f"| {k} | " + " | ".join(str(cell(p, k)) for p in names) + " |")
    lines.append("| realisation sd of one run, √(a² + (r K t_i)²): a, r | " + " | ".join(
        ", ".join(f"{m}: {out[p]['scatter_abs'][m]:.2g}, {out[p]['scatter_rel'][m]:.2g}" for m in MODES)
        for p in names) + " |")
    with open(os.path.join(res, "fits.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(res, "observations.md"), "w") as f:
        f.write("Verdicts:\n\n" + observations.table(obs, measured=False)
                + "\nCriteria and what was measured:\n\n" + observations.table(obs))
    # stiffness checks: runs at another k_n against the soft run of the same point
    checks, text = stiffness_checks(a.dir, rows, soft, {p: per[p][1] for p in names})
    with open(os.path.join(res, "checks.md"), "w") as f:
        f.write(text)
    with open(os.path.join(res, "checks.json"), "w") as f:
        json.dump(checks, f, indent=1)
    plot_M_and_forces(a.dir, rows, per["whole"][0], res)
    plot_profiles(a.dir, rows, res)
    plot_snapshots(a.dir, rows, res)
    costs = cost(a.dir)
    if costs:
        with open(os.path.join(res, "runtime.md"), "w") as f:
            f.write(cost_table(costs, soft))
    print(f"{len(rows) // len(PROTOCOLS)} runs ({len(per['whole'][0])} points at k_n = {soft:g}); "
          f"results in {res}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
