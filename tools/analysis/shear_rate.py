"""The shear rate a run really has: slopes of the measured velocity profile v_x(z).

The study (SPEC 4, 6) sets the shear rate to v/h because its shear is "nearly uniform ...
independently of the values of xi and I".  Ours is not always: this module measures, from a
run's profile.dat (fix ave/chunk of in.shear) and series.dat, the slope of v_x(z) in four
ways, each as a ratio r to the nominal rate v/h (r = 1 for uniform shear without slip):

  whole        linear fit over the whole flow (bins between the two wall crests)
  central      linear fit over the central half of the gap, 1/4 < zeta < 3/4
  layers       (v_x of the top layer - v_x of the bottom layer) / their distance; a layer is
               the flow within one <d> of a wall crest
  agg          linear fit over the agglomerate's height: its centre of mass z_c +- a, with a
               = sqrt(5) sd_z of its members' heights (the semi-axis along z of the uniform
               ellipsoid with the same spread, as fix agglomerate's axes), from the member
               column of profile.dat; runs written before that column existed use the gap's
               centre (the probe's, where the agglomerate starts) and a = D/2 of the series;
               with no member left (or none tracked, a dry bed) the central half
  agg_dry      as agg, from the dry particles only (needs the member columns)

zeta = (z - z_crest,bottom) / h, h the measured gap between the crests.  The ratios come
from the count-weighted mean profile over the profile windows that lie inside the fit
window (strain `start` to `end`, in time: agg_analysis.window_rows); where no window lies
inside (a run that ended early has one window from strain 0), over those that overlap it,
and the result says so (windows_inside, windows_span); their errors are the standard
errors of the same slopes taken window by window
(sd / sqrt(n_eff), n_eff the number of windows corrected for their lag-1 autocorrelation).  The shear rate measured at the agglomerate's height is
r_agg v/h: I_meas = r_agg I, t_i,meas = 1 / (r_agg v/h), K t_i,meas = K t_i / r_agg.

  measured(outdir, start=1.0, end=None) -> dict of ratios, errors, the band, gdot_nominal,
                                          gdot_agg (1/s); None if the run has no profile
  profile_windows(outdir)               -> (series, [(step, {column: array})])
  ratios(zeta, vx_over_v, count, band)  -> the four slopes of one profile (pure function)
  use_measured(res, outdir, reading)    -> an agg_analysis.analyse() result with I, gdot and
                                          every K t_i taken at the measured rate, the
                                          nominal values beside them (the tools' --gdot)

Command line:
  /usr/bin/python3 tools/analysis/shear_rate.py RUNDIR [RUNDIR ...] [--start 1] [--end E]
      [--json FILE] [--plot FILE.png] [--labels a,b,...]
prints one row per run and optionally writes the numbers and a plot of the mean profiles.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402

CENTRAL = (0.25, 0.75)
KEYS = ("whole", "central", "layers", "agg", "agg_dry")


def read_chunks(path):
    """fix ave/chunk file with named columns: [(step, {name: array})].  The names come from
    the third header line ('# Chunk Coord1 Ncount vx density/number ...'); a LAMMPS value
    v_NAME / c_NAME is keyed NAME."""
    names, out = None, []
    with open(path) as f:
        lines = f.readlines()
    body = []
    for l in lines:
        if l.startswith("#"):
            w = l[1:].split()
            if w and w[0] == "Chunk":
                names = [x[2:] if x.startswith(("v_", "c_", "f_")) else x for x in w]
        elif l.strip():
            body.append(l)
    if names is None:
        raise ValueError(f"{path}: no '# Chunk ...' header")
    k = 0
    while k < len(body):
        w = body[k].split()
        step, nch = int(w[0]), int(w[1])
        a = np.array([[float(x) for x in l.split()] for l in body[k + 1:k + 1 + nch]], ndmin=2)
        out.append((step, {n: a[:, j] for j, n in enumerate(names)}))
        k += nch + 1
    return out


def pad_windows(wins):
    """The windows on common bins: the bins start at the box's lower bound (the fixed
    bottom wall), so bin k is at the same height in every window; the box grows and
    shrinks at the top with the plate, so windows differ by empty bins at the top.  Each
    table is padded to the most bins (count 0) with the bin centres continued."""
    n = max(len(t["Coord1"]) for _, t in wins)
    out = []
    for st, t in wins:
        k = len(t["Coord1"])
        if k < n:
            dz = t["Coord1"][1] - t["Coord1"][0] if k > 1 else 0.0
            t = {c: np.concatenate([a, np.zeros(n - k)]) for c, a in t.items()}
            t["Coord1"][k:] = t["Coord1"][k - 1] + dz * np.arange(1, n - k + 1)
        out.append((st, t))
    z0 = out[0][1]["Coord1"]
    for st, t in out:
        if not np.allclose(t["Coord1"], z0, rtol=0, atol=1e-6 * (abs(z0).max() + 1e-30)):
            raise ValueError(f"profile window at step {st}: the bins moved (the box's lower "
                             "bound is not fixed)")
    return out


def profile_windows(outdir):
    s = agg_analysis.read_series(os.path.join(outdir, "series.dat"))
    return s, read_chunks(os.path.join(outdir, "profile.dat"))


def slope(zeta, y, w, lo, hi):
    """Weighted least-squares slope of y(zeta) over the bins with lo <= zeta <= hi and w > 0
    (weights: the bins' mean counts); nan with fewer than 3 bins."""
    m = (zeta >= lo) & (zeta <= hi) & (w > 0) & np.isfinite(y)
    if m.sum() < 3:
        return float("nan")
    x, y, w = zeta[m], y[m], w[m]
    xm = np.sum(w * x) / np.sum(w)
    ym = np.sum(w * y) / np.sum(w)
    return float(np.sum(w * (x - xm) * (y - ym)) / np.sum(w * (x - xm) ** 2))


def layer_mean(zeta, y, w, lo, hi):
    m = (zeta >= lo) & (zeta <= hi) & (w > 0) & np.isfinite(y)
    return float(np.sum(w[m] * y[m]) / np.sum(w[m])), float(np.sum(w[m] * zeta[m]) / np.sum(w[m]))


def ratios(zeta, vx, count, band, layer=None, vx_dry=None, count_dry=None):
    """The slopes of one profile v_x/v against zeta (so each is a ratio to v/h).
    band = (lo, hi) in zeta: the agglomerate's height; layer: the thickness of a wall
    layer in zeta (one <d> / h); vx_dry, count_dry: the dry particles' profile."""
    out = {"whole": slope(zeta, vx, count, 0.0, 1.0),
           "central": slope(zeta, vx, count, *CENTRAL),
           "agg": slope(zeta, vx, count, *band)}
    if layer is not None:
        vb, zb = layer_mean(zeta, vx, count, 0.0, layer)
        vt, zt = layer_mean(zeta, vx, count, 1.0 - layer, 1.0)
        out["layers"] = (vt - vb) / (zt - zb)
    else:
        out["layers"] = float("nan")
    out["agg_dry"] = (slope(zeta, vx_dry, count_dry, *band) if vx_dry is not None
                      else float("nan"))
    return out


def _window_state(series, step0, step1):
    """Means of the series rows inside (step0, step1] (the last row before if none)."""
    st = series["TimeStep"]
    m = (st > step0) & (st <= step1)
    if not m.any():
        m = st == st[st <= step1].max() if (st <= step1).any() else st == st[0]
    g = {k: float(np.mean(series[k][m])) for k in ("h", "zbot", "ztop", "vtop", "davg")}
    g["Dagg"] = float(np.mean(series["Dagg"][m])) if "Dagg" in series else float("nan")
    g["zb"] = g["zbot"] + 0.5 * (g["ztop"] - g["zbot"] - g["h"])     # bottom crest
    return g


def _dry(tab):
    """The dry particles' vx and count per bin from the member columns (fix ave/chunk
    norm sample: member = fraction of members, mvx = mean of member * vx)."""
    if "member" not in tab or "mvx" not in tab:
        return None, None
    n = tab["Ncount"]
    nd = n * (1.0 - tab["member"])
    with np.errstate(invalid="ignore", divide="ignore"):
        vd = np.where(nd > 1e-9, (n * tab["vx"] - n * tab["mvx"]) / np.where(nd > 1e-9, nd, 1), np.nan)
    return vd, nd


def _band(tab, zeta, g):
    """(lo, hi, zc, a, source) of the agglomerate in zeta units."""
    if "member" in tab:
        nm = tab["Ncount"] * tab["member"]
        if nm.sum() > 0:
            zc = float(np.sum(nm * zeta) / nm.sum())
            sd = float(math.sqrt(max(np.sum(nm * (zeta - zc) ** 2) / nm.sum(), 0.0)))
            a = math.sqrt(5.0) * sd
            return zc - a, zc + a, zc, a, "members"
    if math.isfinite(g["Dagg"]) and g["Dagg"] > 0:
        a = 0.5 * g["Dagg"] / g["h"]
        return 0.5 - a, 0.5 + a, 0.5, a, "gap centre, D/2"
    # no agglomerate left, or none tracked (a dry bed): the central half
    return 0.25, 0.75, 0.5, 0.25, "gap centre, no agglomerate"


def measured(outdir, start=1.0, end=None):
    """Ratios of the measured shear rates to v/h over the steady windows (strain in
    [start, end]); None if outdir has no profile.dat."""
    if not os.path.isfile(os.path.join(outdir, "profile.dat")):
        return None
    s, wins = profile_windows(outdir)
    steps = s["TimeStep"]
    # the fit window in steps, in time order (agg_analysis.window_rows)
    i0, i1 = agg_analysis.window_rows(s, start, end)
    if i1 < i0:
        i0, i1 = len(steps) // 2, len(steps) - 1
    s0, s1 = float(steps[i0]), float(steps[i1])
    if end is None:
        s1 = max(s1, float(wins[-1][0]))
    prev = [0] + [w[0] for w in wins[:-1]]
    # the windows (p, st] inside the fit window; where none is, those that overlap it
    # (the last window if none does), and the result says so (windows_inside False,
    # windows_span: the strain they cover)
    sel = [(p, st, tab) for p, (st, tab) in zip(prev, wins) if p >= s0 and st <= s1]
    inside = bool(sel)
    if not sel:
        sel = [(p, st, tab) for p, (st, tab) in zip(prev, wins) if st > s0 and p < s1]
    if not sel:
        sel = [(prev[-1], wins[-1][0], wins[-1][1])]
    padded = pad_windows([(st, tab) for _, st, tab in sel])
    sel = [(p, st, tab) for (p, _, _), (st, tab) in zip(sel, padded)]
    per = {k: [] for k in KEYS}
    acc = None
    for p, st, tab in sel:
        g = _window_state(s, p, st)
        zeta = (tab["Coord1"] - g["zb"]) / g["h"]
        vx = tab["vx"] / g["vtop"]
        vd, nd = _dry(tab)
        lo, hi, zc, a, src = _band(tab, zeta, g)
        r = ratios(zeta, vx, tab["Ncount"], (lo, hi), g["davg"] / g["h"],
                   None if vd is None else vd / g["vtop"], nd)
        for k in KEYS:
            per[k].append(r[k])
        # the mean profile: count-weighted sums, on the bins of the first window
        n = tab["Ncount"]
        row = {"n": n, "nv": n * vx, "zeta": n * zeta, "h": g["h"], "v": g["vtop"], "d": g["davg"],
               "band": (lo, hi, zc, a), "src": src, "D": g["Dagg"]}
        for k in ("prad", "vx2", "vy2", "vz2"):
            if k in tab:
                row["n_" + k] = n * tab[k] / (1.0 if k == "prad" else g["vtop"] ** 2)
        if vd is not None:
            row["nd"] = nd
            row["ndv"] = np.where(nd > 0, nd * np.nan_to_num(vd) / g["vtop"], 0.0)
            row["nm"] = n * tab["member"]
        if acc is None:
            acc = {k: [] for k in row}
        for k in row:
            acc[k].append(row[k])
    cnt = np.sum(acc["n"], axis=0)
    ok = cnt > 0
    zeta = np.where(ok, np.sum(acc["zeta"], axis=0) / np.where(ok, cnt, 1), np.nan)
    vx = np.where(ok, np.sum(acc["nv"], axis=0) / np.where(ok, cnt, 1), np.nan)
    h, v, d = (float(np.mean(acc[k])) for k in ("h", "v", "d"))
    band = tuple(float(np.mean([b[j] for b in acc["band"]])) for j in range(4))
    span = [float(np.interp(x, steps, s["strain_now"])) for x in (sel[0][0], sel[-1][1])]
    res = {"outdir": outdir, "start": start, "end": end, "windows": len(sel),
           "windows_inside": inside, "windows_span": span,
           "h": h, "v": v, "davg": d, "gdot_nominal": v / h, "band_source": acc["src"][0],
           "band": band[:2], "z_agg": band[2], "a_agg": band[3],
           "profile": {"zeta": zeta, "vx_over_v": vx, "count": cnt / len(sel)}}
    # mean radius and granular temperature per bin (units of <d> and v^2), where written
    for k in ("prad", "vx2", "vy2", "vz2"):
        if "n_" + k in acc:
            res["profile"][k] = np.where(ok, np.sum(acc["n_" + k], axis=0) / np.where(ok, cnt, 1), np.nan)
    if "vx2" in res["profile"]:
        p = res["profile"]
        p["d_over_davg"] = 2 * p["prad"] / d
        p["T_over_v2"] = (p["vx2"] - vx ** 2 + p["vy2"] + p["vz2"]) / 3
    vxd = nd = None
    if "nd" in acc:
        nd = np.sum(acc["nd"], axis=0)
        vxd = np.where(nd > 0, np.sum(acc["ndv"], axis=0) / np.where(nd > 0, nd, 1), np.nan)
        res["profile"]["vx_dry_over_v"] = vxd
        res["profile"]["members"] = np.sum(acc["nm"], axis=0) / len(sel)
    mean = ratios(zeta, vx, cnt, band[:2], d / h, vxd, nd)
    for k in KEYS:
        res[k] = mean[k]
        res[k + "_err"] = window_se(per[k])
    res["central_over_whole"] = res["central"] / res["whole"]
    res["central_over_whole_err"] = window_se(np.array(per["central"]) / np.array(per["whole"]))
    res["gdot_agg"] = res["agg"] * res["gdot_nominal"]
    return res


# which shear rate the fits use for I and t_i (the tools' --gdot): the measured one at the
# agglomerate's height (the default), over the central half or the whole flow, or v/h
GDOT_READINGS = ("agg", "central", "whole", "nominal")


def use_measured(res, outdir, reading="agg", start=None, end=None):
    """Rescale an agg_analysis.analyse() result to the measured shear rate: with r the
    ratio of `reading` to v/h over the fit's window, gdot -> r gdot, I -> r I and every
    normalised rate K t_i -> K t_i / r (t_i = 1 / gdot).  The nominal values stay beside
    them (gdot_nominal, I_nominal, <key>_nominal); res["gdot_reading"] says which rate
    the result now holds and res["gdot_ratio"], res["gdot_ratio_err"] its ratio to v/h.
    A run without profile.dat, or with reading 'nominal', keeps v/h (ratio 1)."""
    ratio, err, used = 1.0, 0.0, "nominal"
    if end is None:
        # the window of the analysis: its end, or the end of the series it was given (a
        # caller may pass a series cut short, e.g. the first second of a longer run)
        end = res.get("end") if res.get("end") is not None else res.get("strain_end")
    if reading != "nominal":
        m = measured(outdir, res["start"] if start is None else start, end)
        if m is not None and math.isfinite(m[reading]) and m[reading] > 0:
            ratio, err, used = m[reading], m[reading + "_err"], reading
            res["shear_rate"] = {k: v for k, v in m.items() if k != "profile"}
    res["gdot_nominal"], res["I_nominal"] = res["gdot"], res["I"]
    res["gdot"], res["I"] = res["gdot"] * ratio, res["I"] * ratio
    for k in [k for k in res if k.endswith("_ti") and hasattr(res[k], "_replace")]:
        f = res[k]
        res[k + "_nominal"] = f
        res[k] = f._replace(slope=f.slope / ratio, slope_err=f.slope_err / ratio,
                            slope_err_iid=(f.slope_err_iid / ratio if math.isfinite(f.slope_err_iid)
                                           else f.slope_err_iid))
    res["gdot_reading"], res["gdot_ratio"], res["gdot_ratio_err"] = used, ratio, err
    return res


def add_gdot_option(ap):
    ap.add_argument("--gdot", choices=GDOT_READINGS, default="agg",
                    help="shear rate for I and t_i: measured at the agglomerate's height (agg, "
                         "default), over the central half or the whole flow, or v/h (nominal); "
                         "tools/analysis/shear_rate.py")


def window_se(vals):
    """Standard error of the mean of the window-by-window values: sd / sqrt(n_eff), with
    n_eff = n (1 - rho) / (1 + rho) from their lag-1 autocorrelation rho (clipped to
    [0, 0.9]): neighbouring windows of a slowly wandering profile are not independent."""
    v = np.array([x for x in vals if math.isfinite(x)])
    n = len(v)
    if n < 2:
        return float("nan")
    rho = 0.0
    if n >= 4 and np.var(v) > 0:
        d = v - v.mean()
        rho = float(np.clip(np.sum(d[1:] * d[:-1]) / np.sum(d * d), 0.0, 0.9))
    neff = max(n * (1 - rho) / (1 + rho), 1.0)
    return float(np.std(v, ddof=1) / math.sqrt(neff))


def row_text(label, r):
    f = lambda k: f"{r[k]:.3f} +- {r[k + '_err']:.3f}" if math.isfinite(r[k]) else "-"
    return (f"| {label} | {r['windows']} | {f('whole')} | {f('central')} | "
            f"{f('central_over_whole')} | {f('layers')} | {f('agg')} | {f('agg_dry')} | "
            f"{r['z_agg']:.2f} +- {r['a_agg']:.2f} |")


HEADER = ("| run | windows | whole | central half | central / whole | top-bottom layers | "
          "agglomerate's height | dry at its height | agglomerate z / h |\n"
          "|---|---|---|---|---|---|---|---|---|")


def plot(results, labels, path, title=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 6))
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(results), 1)))
    for c, lab, r in zip(colours, labels, results):
        p = r["profile"]
        ok = p["count"] > 0.1 * np.median(p["count"][p["count"] > 0])
        ax.plot(p["vx_over_v"][ok], p["zeta"][ok], "o-", ms=2.5, lw=0.8, color=c,
                label=f"{lab}: central/whole {r['central_over_whole']:.2f}")
        ax.axhspan(r["band"][0], r["band"][1], color=c, alpha=0.07)
    ax.plot([0, 1], [0, 1], "k:", lw=0.8, label="uniform shear $v_x = v\\,\\zeta$")
    ax.axhline(0.25, color="gray", lw=0.5, ls="--")
    ax.axhline(0.75, color="gray", lw=0.5, ls="--")
    ax.set_xlabel("$v_x / v$ (v: top-wall velocity, m/s over m/s)")
    ax.set_ylabel("$\\zeta$ = height above the bottom wall crest / h")
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylim(-0.05, 1.05)
    if title:
        ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--start", type=float, default=1.0, help="strain where the steady part starts")
    ap.add_argument("--end", type=float, default=None)
    ap.add_argument("--labels", default=None, help="comma-separated labels (default: the run dirs)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--plot", default=None)
    ap.add_argument("--title", default=None)
    a = ap.parse_args(argv)
    labels = a.labels.split(",") if a.labels else a.runs
    res, labs = [], []
    print(HEADER)
    for lab, d in zip(labels, a.runs):
        r = measured(d, a.start, a.end)
        if r is None:
            print(f"| {lab} | no profile.dat |")
            continue
        res.append(r)
        labs.append(lab)
        print(row_text(lab, r))
    if a.json:
        keep = [{k: v for k, v in r.items() if k != "profile"} for r in res]
        for lab, r in zip(labs, keep):
            r["label"] = lab
        with open(a.json, "w") as f:
            json.dump(keep, f, indent=1)
    if a.plot and res:
        plot(res, labs, a.plot, a.title)
    return res


if __name__ == "__main__":
    main()
