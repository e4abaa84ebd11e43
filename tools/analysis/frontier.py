"""The erosion frontier (issue 34): every run of every committed sweep in one (I, xi)
phase diagram in the study's style, with the study's frontier xi = I^(1/4) / 0.052 (its
Fig. 12 and Eq. 23: erosion below the line, none above), and the agreement point by point.

State of a run, from the members it lost (M_e) by its end (classify):
  dispersed at once   more than half the members lost before strain 1 (sweep.dispersed,
                      the criterion of every sweep)                       half-filled (left)
  eroding             M_e >= 0.5 at the end (half the members or more)     filled
  partially eroding   PARTIAL <= M_e < 0.5 at the end                      half-filled (bottom)
  non-eroding         M_e < PARTIAL at the end (at most a few members)     empty
PARTIAL = 0.05: one or two members of 120 (0.8-1.7 %) leave the surface of an agglomerate
that does not erode (the fixed-strain sweep's p01, the formation pair's fa1); 5 % is six
of 120 and fifteen of 300.  The study's side of a run: below its frontier (xi < I^(1/4) /
0.052) it expects erosion, above it none; a run agrees when it erodes (any of the three
eroding states) below the line, or does not erode above it.  I is the shear rate's as
each sweep's analysis gives it (measured at the agglomerate's height where the sweep has
profiles and the analysis measures it, else v/h: the table says which), and the nominal
v/h beside it; agreement is given at both.

Sources (each sweep's committed analysis, or its series where it has none):
  results/results.csv                   the fixed-strain reduced sweep (k_n 1e4; v/h)
  sweeps/fixed-time/results/runs.csv    the fixed-time sweep ('whole' rows; measured rate)
  sweeps/collapse/results/collapse.json the collapse sweep (reduced and paper size)
  sweeps/size-effect/pN/series.dat.gz   the size-effect pair (analysed here)
  sweeps/vbridge/results/collapse.json  the bridge-volume sweep, once it has run
sweeps/paper holds the paper-size bed only: the paper-size runs are in collapse and
size-effect.

    /usr/bin/python3 tools/analysis/frontier.py [--scene examples/agglomerate-shear] [--out DIR]
writes DIR (default SCENE/results/frontier): frontier.png, frontier.md, frontier.json.
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

X0 = 0.052          # the study's threshold of I^(1/4) / xi (its Eq. 23)
PARTIAL = 0.05      # members lost by the end below which a run is non-eroding
STATES = ("non-eroding", "partially eroding", "eroding", "dispersed at once")


def frontier_xi(I):
    """The study's frontier: xi = I^(1/4) / X0."""
    return I ** 0.25 / X0


def classify(me_end, dispersed, partial=PARTIAL):
    """The state of a run (module docstring) from M_e at its end and whether it
    dispersed at once."""
    if dispersed:
        return "dispersed at once"
    if me_end >= 0.5:
        return "eroding"
    if me_end >= partial:
        return "partially eroding"
    return "non-eroding"


def study_expects_erosion(I, xi):
    """Below the study's frontier (xi < I^(1/4) / X0) it expects erosion."""
    return xi < frontier_xi(I)


def agrees(state, I, xi):
    return (state != "non-eroding") == study_expects_erosion(I, xi)


def agrees_any_loss(p):
    """The agreement if any member lost counted as erosion (the criterion's sensitivity)."""
    return (p["Me_end"] > 0 or p["dispersed"]) == study_expects_erosion(p["I"], p["xi"])


def point(sweep, name, scene, I, I_nominal, xi, me_end, dispersed, rate):
    """One run of the diagram, classified, with the study's side at both rates."""
    st = classify(me_end, dispersed)
    return {"sweep": sweep, "name": name, "scene": scene, "I": float(I),
            "I_nominal": float(I_nominal), "xi": float(xi), "Me_end": float(me_end),
            "dispersed": bool(dispersed), "state": st, "rate": rate,
            "xi_over_frontier": float(xi / frontier_xi(I)),
            "agrees": agrees(st, I, xi), "agrees_nominal": agrees(st, I_nominal, xi)}


def truthy(x):
    return str(x).strip().lower() in ("true", "1", "yes")


def from_fixed_strain(scene):
    path = os.path.join(scene, "results", "results.csv")
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return [point("fixed-strain (results/)", r["name"], "reduced, k_n 1e4, strain 3", float(r["I"]),
                      float(r["I"]), float(r["xi"]), float(r["Me_end"]), truthy(r["dispersed"]), "v/h")
                for r in csv.DictReader(f)]


def from_fixed_time(scene):
    path = os.path.join(scene, "sweeps", "fixed-time", "results", "runs.csv")
    if not os.path.isfile(path):
        return []
    out = []
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["protocol"] != "whole":
                continue
            kn = float(r["kn"])
            sc = "reduced, formation contact, k_n %.0e, 3 s" % kn if float(r["duration"]) == 3 else \
                "reduced, formation contact, k_n %.0e, %g s" % (kn, float(r["duration"]))
            out.append(point("fixed-time", r["name"] + (f" (perturb {r['perturb']})" if r["perturb"] != "0" else ""),
                             sc.replace("e+0", "e"), float(r["I"]), float(r["I_nominal"]), float(r["xi"]),
                             float(r["Me_end"]), truthy(r["dispersed"]), r.get("gdot_reading", "agg")))
    return out


def collapse_points(path, sweep_name, scene_of):
    """The runs of a collapse.json written by tools/analysis/collapse.py; scene_of(row)
    names each run's scene."""
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        rows = json.load(f)["rows"]
    return [point(sweep_name, r["name"], scene_of(r), r["I"], r["I_nominal"], r["xi"],
                  r["Me_end"], r["dispersed"], r.get("gdot_reading", "agg")) for r in rows]


def from_collapse(scene):
    return collapse_points(
        os.path.join(scene, "sweeps", "collapse", "results", "collapse.json"), "collapse",
        lambda r: f"{r['size']}, formation {r['formation']}, k_n {r['kn']:.0e}".replace("e+0", "e"))


def from_size_effect(scene):
    import agg_analysis
    import sweep
    d = os.path.join(scene, "sweeps", "size-effect")
    out = []
    if not os.path.isfile(os.path.join(d, "points.txt")):
        return out
    for name, spec in sweep.read_points(d):
        run = os.path.join(d, name)
        if not os.path.isfile(os.path.join(run, "done")):
            continue
        s = agg_analysis.read_series(os.path.join(run, "series.dat"))
        r = agg_analysis.analyse(run, start=1.0, series=s)
        size = "paper" if "-var size paper" in spec else "reduced"
        out.append(point("size-effect", name, f"{size}, formation contact, k_n 1e6, 1 s", r["I"],
                         r.get("I_nominal", r["I"]), r["xi"], float(s["Me"][-1]), sweep.dispersed(s),
                         r.get("gdot_reading", "agg")))
    return out


def from_vbridge(scene):
    """The bridge-volume sweep, once run and analysed by tools/analysis/collapse.py."""
    return collapse_points(
        os.path.join(scene, "sweeps", "vbridge", "results", "collapse.json"), "vbridge",
        lambda r: f"{r['size']}, formation none, V_b {r.get('Vbf', 5e-3):g} V(d_min)")


SOURCES = (from_fixed_strain, from_fixed_time, from_collapse, from_size_effect, from_vbridge)
MARKERS = {"fixed-strain (results/)": "s", "fixed-time": "o", "collapse": "D", "size-effect": "^",
           "vbridge": "v"}
FILL = {"non-eroding": "none", "partially eroding": "bottom", "eroding": "full",
        "dispersed at once": "left"}


def plot(points, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    fig, ax = plt.subplots(figsize=(10, 5.6))
    cols = {"fixed-strain (results/)": "C0", "fixed-time": "C1", "collapse": "C2",
            "size-effect": "C3", "vbridge": "C4"}
    for p in points:
        big = "paper" in p["scene"]
        ax.plot(p["I"], p["xi"], marker=MARKERS[p["sweep"]], ms=9 if big else 6.5, ls="none",
                color=cols[p["sweep"]], fillstyle=FILL[p["state"]], mew=1.3,
                markerfacecoloralt="white")
    Is = np.geomspace(5e-4, 0.5, 100)
    ax.plot(Is, frontier_xi(Is), "k-", lw=1.2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("inertial number I (–), at the shear rate of each sweep's analysis")
    ax.set_ylabel("cohesion index ξ = π γ_s cos θ / (σ_p ⟨d⟩) (–)")
    ax.grid(True, which="major", lw=0.3, color="0.85")
    ax.set_xlim(5e-4, 0.5)
    ax.set_ylim(0.3, 12)
    hs = [Line2D([], [], color="k", lw=1.2, label=f"the study: ξ = I^(1/4) / {X0}")]
    for st in STATES:
        hs.append(Line2D([], [], marker="o", ls="none", color="k", fillstyle=FILL[st],
                         markerfacecoloralt="white", label=st))
    for sw in cols:
        if any(p["sweep"] == sw for p in points):
            hs.append(Line2D([], [], marker=MARKERS[sw], ls="none", color=cols[sw], label=sw))
    hs.append(Line2D([], [], marker="D", ms=9, ls="none", color="k", fillstyle="none",
                     label="large symbol: paper size"))
    ax.legend(handles=hs, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    n = len(points)
    k = sum(p["agrees"] for p in points)
    ax.set_title(f"erosion frontier: {k} of {n} runs on the study's side "
                 "(erosion expected below the line)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def markdown(points):
    L = ["# The erosion frontier: every run against the study's ξ = I^(1/4) / 0.052", "",
         "Written by `tools/analysis/frontier.py` (its docstring gives the criteria). State from M_e at the "
         f"run's end: eroding ≥ 0.5, partially eroding ≥ {PARTIAL:g}, non-eroding below; dispersed "
         "at once: half the members lost before strain 1. The study expects erosion below its "
         "frontier (ξ / ξ_frontier < 1). I: the rate each sweep's analysis uses (column 'γ̇'), "
         "nominal v/h in brackets.", ""]
    by = {}
    for p in points:
        by.setdefault(p["sweep"], []).append(p)
    L += ["| sweep | runs | on the study's side (measured γ̇) | at v/h | if any member lost were erosion |",
          "|---|---|---|---|---|"]
    for sw, ps in list(by.items()) + [("all", points)]:
        L.append(f"| {sw} | {len(ps)} | {sum(p['agrees'] for p in ps)} | "
                 f"{sum(p['agrees_nominal'] for p in ps)} | {sum(agrees_any_loss(p) for p in ps)} |")
    L += ["", "| sweep | run | scene | I [nominal] | γ̇ | ξ | ξ / ξ_frontier | M_e end | state | "
          "the study expects | agrees | agrees at v/h |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in points:
        L.append(f"| {p['sweep']} | {p['name']} | {p['scene']} | {p['I']:.3g} [{p['I_nominal']:.3g}] | "
                 f"{p['rate']} | {p['xi']:.3g} | {p['xi_over_frontier']:.2f} | {p['Me_end']:.3f} | "
                 f"{p['state']} | {'erosion' if study_expects_erosion(p['I'], p['xi']) else 'none'} | "
                 f"{'yes' if p['agrees'] else '**no**'} | {'yes' if p['agrees_nominal'] else '**no**'} |")
    return "\n".join(L) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--scene", default=os.path.join(here, "..", "..", "examples", "agglomerate-shear"))
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    out = a.out or os.path.join(a.scene, "results", "frontier")
    points = [p for src in SOURCES for p in src(a.scene)]
    if not points:
        print("frontier: no run found under", a.scene)
        return 1
    os.makedirs(out, exist_ok=True)
    plot(points, os.path.join(out, "frontier.png"))
    text = markdown(points)
    with open(os.path.join(out, "frontier.md"), "w") as f:
        f.write(text)
    with open(os.path.join(out, "frontier.json"), "w") as f:
        json.dump({"X0": X0, "partial": PARTIAL, "points": points}, f, indent=1)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
