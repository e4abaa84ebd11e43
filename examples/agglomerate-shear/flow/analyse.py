"""The flow study's tables and figures (issue 22): the shear-rate ratios of every run of
flow/run.sh, of the size-effect runs and of the fixed-time sweep, by tools/analysis/shear_rate.py.

  /usr/bin/python3 examples/agglomerate-shear/flow/analyse.py [--start 1]

writes flow/results/ratios.md, ratios.json, and the figures profiles_*.png (v_x(z) of the
candidates side by side), temperature_*.png (granular temperature and mean diameter
against height), sweep_ratio.png (the fixed-time sweep's ratio against I, per xi).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "analysis"))
import agg_analysis  # noqa: E402
import shear_rate  # noqa: E402

SWEEPS = os.path.join(HERE, "..", "sweeps")

# figure groups: title, [(run, label)]
GROUPS = [
    ("agglomerate: wet (xi = 4) and dry bed, I = 0.08, reduced",
     "agglomerate", [("wet_I0.08", "wet, xi = 4"), ("wet_I0.08_xi1", "wet, xi = 1"), ("dry_I0.08", "dry bed")]),
    ("start-up: linear initial profile (ramp 1) or from rest, I = 0.08, reduced",
     "ramp", [("wet_I0.08", "wet, ramp"), ("wet_I0.08_ramp0", "wet, from rest"),
              ("dry_I0.08", "dry, ramp"), ("dry_I0.08_ramp0", "dry, from rest")]),
    ("pressure control: top wall under sigma_p or held at its height, I = 0.08, reduced",
     "plate", [("wet_I0.08_press", "wet, sigma_p"), ("wet_I0.08_fixed", "wet, fixed plate"),
               ("dry_I0.08_press", "dry, sigma_p"), ("dry_I0.08_fixed", "dry, fixed plate")]),
    ("wall roughness: spacing 0.95 (ours), 0.8 dwall; checkerboard depth 0.5 dwall, I = 0.08",
     "walls", [("wet_I0.08", "wet, spacing 0.95"), ("wet_I0.08_s0.8", "wet, spacing 0.8"),
               ("wet_I0.08_d0.5", "wet, depth 0.5"), ("dry_I0.08", "dry, spacing 0.95"),
               ("dry_I0.08_s0.8", "dry, spacing 0.8"), ("dry_I0.08_d0.5", "dry, depth 0.5")]),
    ("granular temperature from the walls: wall contacts damped more (g_n = 0.5 instead of 0.253 N s/m), I = 0.08",
     "wallgn", [("wet_I0.08", "wet, g_n 0.253"), ("wet_I0.08_wallgn", "wet, walls g_n 0.5"),
                ("dry_I0.08", "dry, g_n 0.253"), ("dry_I0.08_wallgn", "dry, walls g_n 0.5")]),
    ("inertial number: dry bed, reduced",
     "dry_I", [("dry_I0.001", "I = 0.001"), ("dry_I0.005", "I = 0.005"), ("dry_I0.02", "I = 0.02"),
               ("dry_I0.08", "I = 0.08"), ("dry_I0.2", "I = 0.2")]),
    ("inertial number: wet, xi = 4, reduced",
     "wet_I", [("wet_I0.005", "I = 0.005"), ("wet_I0.02", "I = 0.02"), ("wet_I0.08", "I = 0.08"),
               ("wet_I0.2", "I = 0.2")]),
    ("the paper-size bed (20 578 atoms) beside the reduced one, I = 0.08",
     "paper", [("paper_wet_I0.08", "paper, wet"), ("paper_dry_I0.08", "paper, dry"),
               ("wet_I0.08", "reduced, wet"), ("dry_I0.08", "reduced, dry")]),
]


def run_dir(name):
    return os.path.join(HERE, "runs", name)


def state(d):
    s = agg_analysis.read_series(os.path.join(d, "series.dat"))
    m = s["strain_now"] >= 1.0
    if m.sum() < 3:
        m = s["strain_now"] >= 0.5 * s["strain_now"][-1]
    return {"I": float(np.mean(s["I"][m])), "xi": float(np.mean(s["xi"][m])),
            "P": float(np.mean(s["Pavg"][m])), "strain": float(s["strain_now"][-1]),
            "Me_end": float(s["Me"][-1]), "Nin_end": float(s["Nin"][-1])}


def collect(start):
    rows = []
    names = sorted(os.listdir(os.path.join(HERE, "runs"))) if os.path.isdir(os.path.join(HERE, "runs")) else []
    for n in names:
        d = run_dir(n)
        if not os.path.isfile(os.path.join(d, "done")):
            continue
        st = state(d)
        r = shear_rate.measured(d, start if st["strain"] > start + 1 else 0.3)
        r.update(st, name=n, group="flow")
        rows.append(r)
    for n in ("p1", "p2"):
        d = os.path.join(SWEEPS, "size-effect", n)
        st = state(d)
        r = shear_rate.measured(d, start)
        r.update(st, name="size-effect/" + n, group="size-effect")
        rows.append(r)
    ft = os.path.join(SWEEPS, "fixed-time")
    for n in sorted(os.listdir(ft)):
        d = os.path.join(ft, n)
        if not (n.startswith("p") and os.path.isfile(os.path.join(d, "done"))):
            continue
        st = state(d)
        # a run shorter than strain 2 (I = 0.001: strain 0.6) has no window after strain
        # 1: its second half is used, and it is marked
        r = shear_rate.measured(d, start if st["strain"] >= start + 1 else 0.5 * st["strain"])
        r.update(st, name="fixed-time/" + n, group="fixed-time")
        rows.append(r)
    return rows


def fmt(r, k):
    y, e = r[k], r.get(k + "_err", float("nan"))
    if not math.isfinite(y):
        return "–"
    return f"{y:.2f} ± {e:.2f}" if math.isfinite(e) else f"{y:.2f}"


def table(rows):
    head = ("| run | I | ξ | strain | from | M_e end | whole / (v/h) | central / (v/h) | "
            "**central / whole** | layers / (v/h) | agglomerate's height / (v/h) | "
            "dry at its height / (v/h) |\n|---|---|---|---|---|---|---|---|---|---|---|---|")
    out = [head]
    for r in rows:
        xi = "dry" if "dry" in r["name"] else f"{r['xi']:.2g}"
        out.append(f"| {r['name']} | {r['I']:.3g} | {xi} | {r['strain']:.1f} | {r['start']:.2g} | "
                   f"{r['Me_end']:.2f} | {fmt(r, 'whole')} | {fmt(r, 'central')} | "
                   f"**{fmt(r, 'central_over_whole')}** | {fmt(r, 'layers')} | {fmt(r, 'agg')} | "
                   f"{fmt(r, 'agg_dry')} |")
    return "\n".join(out) + "\n"


def plot_group(rows, title, tag, members, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    by = {r["name"]: r for r in rows}
    sel = [(by[n], lab) for n, lab in members if n in by]
    if not sel:
        return None
    fig, axes = plt.subplots(1, 3, figsize=(13, 5), sharey=True)
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(sel)))
    for c, (r, lab) in zip(colours, sel):
        p = r["profile"]
        ok = p["count"] > 0.1 * np.median(p["count"][p["count"] > 0])
        axes[0].plot(p["vx_over_v"][ok], p["zeta"][ok], "o-", ms=2.5, lw=0.8, color=c,
                     label=f"{lab}: central/whole {r['central_over_whole']:.2f}")
        # local slope d(v_x/v)/d(zeta), smoothed over 3 bins
        z, v = p["zeta"][ok], p["vx_over_v"][ok]
        if len(z) > 5:
            g = np.gradient(v, z)
            g = np.convolve(g, np.ones(3) / 3, mode="same")
            axes[1].plot(g[1:-1], z[1:-1], "-", lw=1, color=c, label=lab)
        if "T_over_v2" in p:
            axes[2].plot(1e3 * p["T_over_v2"][ok], p["zeta"][ok], "-", lw=1, color=c, label=lab)
        if "members" in p and np.nansum(p["members"]) > 0:
            axes[0].fill_betweenx(p["zeta"][ok], 0, p["members"][ok] / np.nanmax(p["members"]) * 0.15,
                                  color=c, alpha=0.15, lw=0)
    axes[0].plot([0, 1], [0, 1], "k:", lw=0.8, label="uniform shear")
    for a in axes:
        a.axhline(0.25, color="gray", lw=0.5, ls="--")
        a.axhline(0.75, color="gray", lw=0.5, ls="--")
    axes[0].set_xlabel("$v_x / v$ (top-wall velocity v)")
    axes[0].set_ylabel("$\\zeta$ = height above the bottom wall crest / h")
    axes[0].set_xlim(-0.05, 1.05)
    axes[0].set_ylim(-0.05, 1.05)
    axes[0].legend(fontsize=7, loc="upper left")
    axes[1].axvline(1, color="k", lw=0.8, ls=":")
    axes[1].set_xlabel("local shear rate / (v/h) = $d(v_x/v)/d\\zeta$")
    axes[1].set_xlim(0, 2.5)
    axes[2].set_xlabel("granular temperature $T / v^2$ ($10^{-3}$), T = ($\\delta v_x^2 + v_y^2 + v_z^2$)/3")
    axes[1].legend(fontsize=7)
    missing = [lab for n, lab in members if n not in by]
    left_out = f" (not run yet, left out: {', '.join(missing)})" if missing else ""
    fig.suptitle(title + left_out + " (shaded: the agglomerate's members, profiles from strain 1)", fontsize=9)
    fig.tight_layout()
    path = os.path.join(outdir, f"profiles_{tag}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_sweep(rows, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ft = [r for r in rows if r["group"] == "fixed-time" and r["strain"] >= 2]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    xis = sorted({round(r["xi"], 1) for r in ft})
    colours = plt.cm.plasma(np.linspace(0, 0.85, len(xis)))
    for c, xi in zip(colours, xis):
        sel = sorted((r for r in ft if round(r["xi"], 1) == xi), key=lambda r: r["I"])
        axes[0].errorbar([r["I"] for r in sel], [r["central_over_whole"] for r in sel],
                         [r["central_over_whole_err"] for r in sel], fmt="o-", ms=4, color=c,
                         label=f"ξ = {xi:g}")
        axes[1].errorbar([r["Me_end"] for r in sel], [r["central_over_whole"] for r in sel],
                         [r["central_over_whole_err"] for r in sel], fmt="o", ms=4, color=c,
                         label=f"ξ = {xi:g}")
    dry = [r for r in rows if r["group"] == "flow" and r["name"].startswith("dry_I") and
           r["name"].count("_") == 1]
    if dry:
        dry.sort(key=lambda r: r["I"])
        axes[0].errorbar([r["I"] for r in dry], [r["central_over_whole"] for r in dry],
                         [r["central_over_whole_err"] for r in dry], fmt="ks--", ms=5,
                         label="dry bed (flow/)")
    for a in axes:
        a.axhspan(0.9, 1.1, color="green", alpha=0.08, lw=0)
        a.set_ylabel("central-half rate / whole-flow rate")
        a.set_ylim(0.6, 1.1)
    axes[0].set_xscale("log")
    axes[0].set_xlabel("inertial number I")
    axes[0].set_title("fixed-time sweep (reduced, 3 s), from strain 1", fontsize=9)
    axes[1].set_xlabel("$M_e$ at the end of the run (fraction of members eroded)")
    axes[1].set_title("the same runs against how much of the agglomerate is left", fontsize=9)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(outdir, "sweep_ratio.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--start", type=float, default=1.0)
    a = ap.parse_args(argv)
    out = os.path.join(HERE, "results")
    os.makedirs(out, exist_ok=True)
    rows = collect(a.start)
    with open(os.path.join(out, "ratios.md"), "w") as f:
        f.write("Shear rates measured from the velocity profiles (tools/analysis/shear_rate.py), as ratios "
                "to v/h; ± the standard error over the profile windows (sd / sqrt(n)). 'from': the "
                "strain the windows start at. Written by flow/analyse.py.\n\n")
        for g, title in (("flow", "## The candidates (flow/run.sh)"),
                         ("size-effect", "## The size-effect runs (1 s, k_n = 1e6)"),
                         ("fixed-time", "## The fixed-time sweep (reduced, k_n = 1e5, 3 s; I = 0.001 "
                                        "runs reach strain 0.6: their second half)")):
            sel = [r for r in rows if r["group"] == g]
            if sel:
                f.write(title + "\n\n" + table(sel) + "\n")
    # paths relative to this folder, so that the file is the same in any clone
    keep = [{k: (os.path.relpath(v, HERE) if k == "outdir" else v) for k, v in r.items() if k != "profile"}
            for r in rows]
    with open(os.path.join(out, "ratios.json"), "w") as f:
        json.dump(keep, f, indent=1)
    for title, tag, members in GROUPS:
        p = plot_group(rows, title, tag, members, out)
        if p:
            print("wrote", p)
    print("wrote", plot_sweep(rows, out))


if __name__ == "__main__":
    main()
