"""The size effect on the normalised rates (issue 14): the paper-size scene against the
reduced one at the same (I, xi), contacts and duration.

  size_effect.py DIR [--results R] [--mb initial|every|net] [--mg D|D0]

DIR holds points.txt and the finished runs pNN/ (written by sweep.py points, run by
run-sweep.sh); every run is compared with the first one (the paper-size run).  For each
run the rates K t_i are fitted over the whole run (the study's protocol) and from strain
0.5, each with its standard error; the table also gives the agglomerate's size, its
initial bonds and the measured I and xi.  The scatter between realisations of the
reduced scene (fixed_time.py's scatter model, from --scatter FITS.json) can be given to
judge whether a difference exceeds the noise of one run.

M_b and M_g are the readings given by --mb and --mg (doc/fix_agglomerate.rst; a series
written before the readings were output has M_b counted at every loss, which is then
used).  Writes R (default DIR/results): size_effect.md and size_effect.png (M against
strain for every run, both sizes), readings.md (K t_i of every reading of M_b and M_g).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402
import fixed_time  # noqa: E402  (run_sd: one run's realisation sd)
import sweep  # noqa: E402

MODES = ("g", "b", "e")
WINDOWS = (("whole", 0.0), ("from 0.5", 0.5))


def measure(pdir):
    out = {}
    series = agg_analysis.read_series(os.path.join(pdir, "series.dat"))
    for name, start in WINDOWS:
        r = agg_analysis.analyse(pdir, start=start, series=series)
        s = r["series"]
        out[name] = {m: (float(r[f"K_{m}_ti"].slope), float(r[f"K_{m}_ti"].slope_err)) for m in MODES}
        out[name]["readings"] = dict(sweep.reading_columns(r), window=name, I=r["I"], xi=r["xi"])
        out["I"], out["xi"], out["strain"] = r["I"], r["xi"], r["strain_end"]
        out["wet0"], out["bonds0"] = float(s["Nwet0"][0]), float(s["B0"][0])
        out["series"] = s
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--results", default=None)
    ap.add_argument("--scatter", default=None, help="fits.json of fixed_time.py (realisation scatter)")
    agg_analysis.add_reading_options(ap)
    a = ap.parse_args(argv)
    agg_analysis.set_readings(a)
    res = a.results or os.path.join(a.dir, "results")
    os.makedirs(res, exist_ok=True)
    runs = [(n, v) for n, v in ((n, sweep.point_vars(s)) for n, s in sweep.read_points(a.dir))
            if os.path.isfile(os.path.join(a.dir, n, "done"))]
    if not runs:
        sys.exit(f"no finished run in {a.dir}")
    data = [(n, v, measure(os.path.join(a.dir, n))) for n, v in runs]
    scatter = None
    if a.scatter:
        with open(a.scatter) as f:
            fj = json.load(f)
        scatter = {w: {m: (fj.get(w, {}).get("scatter_abs", {}).get(m, 0.0),
                           fj.get(w, {}).get("scatter_rel", {}).get(m, math.nan)) for m in MODES}
                   for w, _ in WINDOWS}
    lines = ["| run | scene | members | bonds | I | ξ | strain | window | K_g t_i | K_b t_i | K_e t_i |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for n, v, d in data:
        for w, _ in WINDOWS:
            cells = " | ".join(f"{d[w][m][0]:.3g} ± {d[w][m][1]:.1g}" for m in MODES)
            lines.append(f"| {n} | {v.get('size', 'reduced')} | {d['wet0']:.0f} | {d['bonds0']:.0f} | "
                         f"{d['I']:.3g} | {d['xi']:.3g} | {d['strain']:.2f} | {w} | {cells} |")
    ref_n, _, ref = data[0]
    lines += ["", f"Ratio to {ref_n} (the first run), with the standard errors of both slopes"
              + (" and, in brackets, the realisation scatter of one reduced run" if scatter else "") + ":", "",
              "| run | window | K_g t_i | K_b t_i | K_e t_i |", "|---|---|---|---|---|"]
    for n, v, d in data[1:]:
        for w, _ in WINDOWS:
            cells = []
            for m in MODES:
                y, e = d[w][m]
                y0, e0 = ref[w][m]
                if y0 == 0:
                    cells.append("–")
                    continue
                q = y / y0
                err = abs(q) * math.hypot(e / y if y else 0.0, e0 / y0)
                c = f"{q:.2f} ± {err:.2f}"
                if scatter and scatter.get(w) and np.isfinite(scatter[w][m][1]):
                    # one reduced run's realisation sd at its rate, as a fraction of the ratio
                    sd = fixed_time.run_sd(scatter[w][m], y)
                    c += f" (± {abs(q) * sd / y if y else math.nan:.2f})"
                cells.append(c)
            lines.append(f"| {n} | {w} | " + " | ".join(cells) + " |")
    with open(os.path.join(res, "size_effect.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(res, "readings.md"), "w") as f:
        f.write(sweep.readings_table([dict(d[w]["readings"], name=n) for n, _, d in data
                                      for w, _ in WINDOWS], window="window"))
    print("\n".join(lines))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for (n, v, d), ls in zip(data, ("-", "--", ":", "-.")):
        s = d["series"]
        lab = f"{n}: {v.get('size', 'reduced')}, {d['wet0']:.0f} members"
        for ax, m in zip(axes, MODES):
            ax.plot(s["strain_now"], s[f"M{m}"], ls, lw=1.3, label=lab)
    for ax, m, name in zip(axes, MODES, ("elongation", "breakage", "erosion")):
        ax.set_xlabel("shear strain")
        ax.set_ylabel(f"$M_{m}$ ({name})")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"I = {ref['I']:.2g}, ξ = {ref['xi']:.2g}, the same contacts and duration", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(res, "size_effect.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
