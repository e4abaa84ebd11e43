"""Analysis of a fixed-time sweep (issue 14, SPEC 4 and 7): both protocols side by side.

  fixed_time.py DIR [--results RESDIR] [--nboot N]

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
(-var perturb k) give the scatter of a single run's rate: its pooled relative standard
deviation, per mode and protocol, is added in quadrature to each run's own standard
error, and the fits use the mean over the realisations of a point.  Runs with -var kn
other than the sweep's are the stiffness checks: compared with the soft run of the same
(I, xi), not fitted.

Writes RESDIR (default DIR/results): runs.csv, fits.json, fits.md (both protocols, with
errors), checks.md (stiffness), and figures: rates_raw.png (K against I, the study's
figure 5), for each protocol its collapse, master curves and phase diagram (scaling.py;
figures 7 and 8), M_g and M_b against strain at the lowest I and M_e against strain at
I near 0.1 (figures 3 and 4), forces.png (dry-wet forces against I, figure 6).
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402
import observations  # noqa: E402
import scaling  # noqa: E402
import sweep  # noqa: E402

# name, start strain, end: None (the run's) or "half eroded"
PROTOCOLS = (("whole", 0.0, None), ("from 0.5", 0.5, None), ("before half eroded", 0.0, "half"))
MIN_SAMPLES = 10    # a window shorter than this falls back to the whole run


def half_eroded(series, start=0.0):
    """Strain of the last sample before M_e first exceeds 0.5, None if it never does (or
    if that leaves fewer than MIN_SAMPLES samples)."""
    s, me = series["strain_now"], series["Me"]
    over = np.nonzero((me > 0.5) & (s >= start))[0]
    if len(over) == 0 or over[0] < MIN_SAMPLES:
        return None
    return float(s[over[0] - 1])
MODES = ("g", "b", "e")


def finished(d):
    """(name, deck variables) of the finished points, in the order of points.txt."""
    out = []
    for name, spec in sweep.read_points(d):
        if os.path.isfile(os.path.join(d, name, "done")):
            out.append((name, sweep.point_vars(spec)))
    return out


def runs(d):
    rows = []
    for name, v in finished(d):
        pdir = os.path.join(d, name)
        base = {"name": name, "I_target": float(v["I_target"]), "gamma_s": float(v["gamma_s"]),
                "kn": float(v.get("kn", "1e6")), "perturb": int(v.get("perturb", "0")),
                "duration": float(v.get("duration", "0"))}
        series = None
        for proto, start, end in PROTOCOLS:
            if end == "half":
                if series is None:
                    series = agg_analysis.read_series(os.path.join(pdir, "series.dat"))
                end = half_eroded(series, start)
            r = agg_analysis.analyse(pdir, start=start, end=end)
            s = r["series"]
            # the largest rise of M_e between two analyses: a lump leaving at once
            dme = float(np.max(np.diff(s["Me"]))) if len(s["Me"]) > 1 else 0.0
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
            rows.append(row)
    return rows


def key(r):
    return (round(r["I_target"], 9), round(r["gamma_s"], 12), r["kn"])


def realisation_scatter(rows, proto):
    """Pooled relative sd of a single run's K t_i, per mode, from the points that have
    several realisations; and the number of such points."""
    groups = {}
    for r in rows:
        if r["protocol"] == proto:
            groups.setdefault(key(r), []).append(r)
    rel = {m: [] for m in MODES}
    n = 0
    for g in groups.values():
        if len(g) < 2:
            continue
        n += 1
        for m in MODES:
            y = np.array([r[f"K{m}_ti"] for r in g])
            if np.mean(y) > 0:
                rel[m].append(np.std(y, ddof=1) / np.mean(y))
    return {m: (float(np.sqrt(np.mean(np.square(v)))) if v else float("nan")) for m, v in rel.items()}, n


def point_rows(rows, proto, soft_kn, scatter):
    """One row per (I, xi) point of the sweep's stiffness: the mean over its realisations,
    with errors = own standard error (+) the realisation scatter of one run / sqrt(n)."""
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
            rs = scatter[m] if np.isfinite(scatter[m]) else 0.0
            p[f"K{m}_ti_err"] = float(math.sqrt(np.mean(se ** 2) + (rs * np.mean(y)) ** 2)
                                      / math.sqrt(len(g)))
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
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "rates_raw.png"), dpi=120)
    plt.close(fig)


def plot_M_and_forces(d, rows, points, outdir):
    """The study's figures 3, 4 and 6 (SPEC 7): M_g and M_b against strain for every xi at
    the lowest I, M_e against strain for every xi at the I nearest 0.1, and the dry-wet
    normal force against I, one curve per xi."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    whole = [r for r in rows if r["protocol"] == "whole" and r["perturb"] == 0]
    if not whole:
        return
    targets = sorted({r["I_target"] for r in whole})
    panels = (("M_gb_lowest_I.png", min(targets), ("g", "b")),
              ("M_e_I_near_0.1.png", min(targets, key=lambda t: abs(math.log(t / 0.1))), ("e",)))
    for fname, it, modes in panels:
        sel = sorted((r for r in whole if r["I_target"] == it), key=lambda r: r["xi"])
        fig, axes = plt.subplots(1, len(modes), figsize=(5.5 * len(modes), 4), squeeze=False)
        colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(sel), 1)))
        for c, r in zip(colours, sel):
            s = agg_analysis.read_series(os.path.join(d, r["name"], "series.dat"))
            for ax, m in zip(axes[0], modes):
                ax.plot(s["strain_now"], s[f"M{m}"], color=c, lw=1.2, label=xi_label(r["xi"]))
        for ax, m in zip(axes[0], modes):
            ax.set_xlabel("shear strain")
            ax.set_ylabel(f"$M_{m}$")
            ax.set_title(f"I = {np.mean([r['I'] for r in sel]):.2g}, T = {sel[0]['duration']:g} s",
                         fontsize=9)
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, fname), dpi=120)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    xis = sorted({round(p["xi"], 2) for p in points})
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(xis), 1)))
    for c, x0 in zip(colours, xis):
        s = sorted((p for p in points if round(p["xi"], 2) == x0), key=lambda p: p["I"])
        ax.plot([p["I"] for p in s], [p["Fn"] for p in s], "o-", color=c, label=xi_label(x0))
    ax.set_xscale("log")
    ax.set_xlabel("inertial number I")
    ax.set_ylabel(r"$\langle F_n\rangle / \sigma_p \langle d\rangle^2$ (dry–wet contacts)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "forces.png"), dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--results", default=None)
    ap.add_argument("--nboot", type=int, default=100)
    a = ap.parse_args(argv)
    res = a.results or os.path.join(a.dir, "results")
    os.makedirs(res, exist_ok=True)
    rows = runs(a.dir)
    if not rows:
        sys.exit(f"no finished point in {a.dir}")
    kns = [r["kn"] for r in rows]
    soft = min(set(kns), key=lambda k: (-kns.count(k), k))    # the sweep's own stiffness
    cols = list(rows[0].keys())
    with open(os.path.join(res, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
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
                 "scatter_rel": {m: scatter[m] for m in MODES}}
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
              "n_b", "A_b", "alpha_e", "n_e", "A_e", "I0"):
        lines.append(f"| {k} | " + " | ".join(str(cell(p, k)) for p in names) + " |")
    lines.append("| realisation scatter of one run | " + " | ".join(
        ", ".join(f"{m}: {out[p]['scatter_rel'][m]:.2g}" for m in MODES) for p in names) + " |")
    with open(os.path.join(res, "fits.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(res, "observations.md"), "w") as f:
        f.write(observations.table(obs))
    # stiffness checks: runs at another k_n against the soft run of the same point
    chk = ["| point | k_n | protocol | K_g t_i | K_b t_i | K_e t_i | soft run (k_n = %g) |" % soft,
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["kn"] == soft:
            continue
        ref = [q for q in rows if q["kn"] == soft and q["perturb"] == 0 and q["protocol"] == r["protocol"]
               and key(q)[:2] == key(r)[:2]]
        refs = ", ".join(f"{q['K' + m + '_ti']:.3g}" for q in ref[:1] for m in MODES) or "not run"
        chk.append(f"| {r['name']} (I = {r['I']:.3g}, ξ = {r['xi']:.2g}) | {r['kn']:g} | {r['protocol']} | "
                   + " | ".join(f"{r['K' + m + '_ti']:.3g}" for m in MODES) + f" | {refs} |")
    with open(os.path.join(res, "checks.md"), "w") as f:
        f.write("\n".join(chk) + "\n")
    plot_M_and_forces(a.dir, rows, per["whole"][0], res)
    print(f"{len(rows) // len(PROTOCOLS)} runs ({len(per['whole'][0])} points at k_n = {soft:g}); "
          f"results in {res}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
