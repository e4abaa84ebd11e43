"""Parameter sweeps of the agglomerate-shear scene over (I, xi): the points, and the
analysis of their outputs (SPEC sections 5-7).

  sweep.py points DIR [--I 0.001,0.006,...] [--xi 1,2,4,8] [--max-steps N] [--strain S]
                     [--time T] [--perturb 0,1,2] [--append] [--extra "-var kn 1e5 ..."]
      writes DIR/points.txt (one line per run: name and its deck variables, for job
      schedulers: tools/run/run-point.sh DIR LINE), and the same points as LAMMPS include
      files DIR/count.in and DIR/p<NN>.in for the partition deck in.sweep.  Paths (the
      prepared bed, each point's output folder) are written relative to DIR.
  sweep.py refit RESDIR
      the scaling fits and figures again from RESDIR/results.csv (after a change of
      the fits, when the runs themselves are no longer at hand).
  sweep.py analyse DIR [--results RESDIR] [--mb initial|every|net] [--mg D|D0]
      reads every point's series.dat (tools/analysis/agg_analysis.py), computes I, xi and the
      normalised rates K t_i with their errors, flags runs that dispersed at once, runs
      the scaling analysis (tools/analysis/scaling.py) and writes RESDIR/results.csv,
      results.md, fits.json, rates.png, collapse.png, phase_diagram.png.  The fits use
      the reading of M_b and M_g given by --mb and --mg (doc/fix_agglomerate.rst); the
      table also has K t_i of every reading.

Points are given as target I (the wall velocity follows from the measured h and <d>)
and target xi (gamma_s = xi sigma_p <d>_nominal / pi with <d>_nominal = 1.5 d_min, the
mean of the diameter distribution); each run reports its own measured I and xi, and
those are what the analysis uses.  The strain of a run is min(--strain, what
--max-steps allows): a run at I = 1e-3 needs 7400 steps per unit strain per 1e-3 of I
at the study's time step, so low-I runs are short.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agg_analysis  # noqa: E402
import scaling  # noqa: E402

DMIN, RHO, SIGMA, DT = 8e-4, 2600.0, 140.0, 7e-7
D_NOMINAL = 1.5 * DMIN
DEFAULT_I = (0.001, 0.006, 0.035, 0.2)
DEFAULT_XI = (1.0, 2.0, 4.0, 8.0)


def gamma_for(xi, theta_deg=0.0):
    return xi * SIGMA * D_NOMINAL / (math.pi * math.cos(math.radians(theta_deg)))


def steps_per_strain(I, dt=None):
    """time steps per unit strain at inertial number I: t_i / dt with
    t_i = 1/gdot = <d> sqrt(rho/sigma_p) / I."""
    return D_NOMINAL * math.sqrt(RHO / SIGMA) / (I * (dt or DT))


# deck variables that hold paths: in points.txt and p<NN>.in relative to the sweep's
# folder (tools/run/run-point.sh and in.sweep resolve them there), so that a clone elsewhere
# reruns the sweep
PATH_VARS = ("bed", "out")


def relative_to(d, path):
    """path (absolute, or relative to the current directory) relative to folder d."""
    return os.path.relpath(os.path.abspath(path), os.path.abspath(d))


def read_points(d):
    """The points already in DIR/points.txt: [(name, variables string)]."""
    f = os.path.join(d, "points.txt")
    if not os.path.isfile(f):
        return []
    out = []
    with open(f) as lines:
        for line in lines:
            if line.strip() and not line.startswith("#"):
                name, _, rest = line.strip().partition(" ")
                out.append((name, rest))
    return out


def point_vars(spec):
    """The deck variables of a points.txt line as a dict ('-var NAME VALUE' pairs)."""
    w = spec.split()
    return {w[k + 1]: w[k + 2] for k in range(len(w) - 2) if w[k] == "-var"}


def make_points(d, Is, xis, strain, max_steps, bed, extra="", dt=None, duration=None,
                perturbs=(0,), append=False):
    """Write the points of a grid Is x xis into DIR.  With `duration` (s) every run lasts
    that physical time (the study's protocol, SPEC 4) and its strain follows from I;
    otherwise it runs to `strain`, capped at `max_steps`.  Each point runs once per seed
    in `perturbs` (0: the prepared state as it is; k > 0: another realisation).  With
    `append` the points are added after those already in DIR/points.txt."""
    os.makedirs(d, exist_ok=True)
    pts = []
    for xi in xis:
        for I in Is:
            if duration:
                s = duration / (steps_per_strain(I, dt) * (dt or DT))
            else:
                s = min(strain, max_steps / steps_per_strain(I, dt))
            for k in perturbs:
                pts.append((I, xi, gamma_for(xi), s, k))
    # the most expensive first, so that partitions taking the next free point finish
    # together
    pts.sort(key=lambda p: -p[3] * steps_per_strain(p[0], dt))
    old = read_points(d) if append else []
    specs = list(old)
    for I, xi, g, s, k in pts:
        out_vars = f"-var I_target {I:.6g} -var gamma_s {g:.10g} -var strain {s:.6g}"
        if duration:
            out_vars += f" -var duration {duration:.6g}"
        if k:
            out_vars += f" -var perturb {k}"
        specs.append((None, f"{out_vars} -var bed {relative_to(d, bed)} {extra}".rstrip()))
    width = len(str(len(specs)))    # as the uloop variable's "pad" option numbers them
    named = []
    for n, (name, rest) in enumerate(specs, 1):
        new = f"p{n:0{width}d}"
        if name is None:
            rest = f"{rest} -var out {new}"
        elif name != new:
            sys.exit(f"sweep.py: {d}/points.txt numbers its points differently ({name}); "
                     "append to a sweep written by this version")
        named.append((new, rest))
    with open(os.path.join(d, "points.txt"), "w") as f:
        f.write("# name  deck variables (tools/run/run-point.sh DIR LINE runs line LINE, 1-based,"
                " comments not counted)\n")
        for name, rest in named:
            f.write(f"{name} {rest}\n")
    with open(os.path.join(d, "count.in"), "w") as f:
        f.write(f"variable npoints equal {len(named)}\n")
    for name, rest in named:
        v = point_vars(rest)
        with open(os.path.join(d, f"{name}.in"), "w") as f:
            # index variables survive 'clear': each point deletes and sets its own
            f.write(f"# sweep point {name}\n")
            v.setdefault("v", "0")
            for var in ("duration", "perturb"):
                v.setdefault(var, "0")
            for var, val in v.items():
                # in.sweep includes this file with ${points} = the sweep's folder
                if var in PATH_VARS and not os.path.isabs(val):
                    val = "${points}/" + val
                f.write(f"variable {var} delete\nvariable {var} index {val}\n")
    return pts


def dispersed(series, strain=1.0, fraction=0.5):
    """The agglomerate dispersed at once: it lost more than `fraction` of its initial
    members before the strain `strain` (or before the run's end if shorter)."""
    s = series["strain_now"]
    upto = s <= min(strain, s[-1])
    return bool(np.any(series["Me"][upto] > fraction))


def collect(d, steady=1.0):
    rows = []
    names = sorted(n for n in os.listdir(d) if n.startswith("p") and
                   (os.path.isfile(os.path.join(d, n, "series.dat")) or
                    os.path.isfile(os.path.join(d, n, "series.dat.gz"))))
    for n in names:
        r = agg_analysis.analyse(os.path.join(d, n), start=steady)
        s = r["series"]
        row = {"name": n, "I": r["I"], "xi": r["xi"], "strain": r["strain_end"],
               "steady_from": r["start"], "dispersed": dispersed(s)}
        for m, k in (("g", "K_g"), ("b", "K_b"), ("e", "K_e")):
            f = r[k + "_ti"]
            row[f"K{m}_ti"] = float(f.slope)
            row[f"K{m}_ti_err"] = float(f.slope_err)
        row["Mg_end"], row["Mb_end"], row["Me_end"] = (float(s["Mg"][-1]), float(s["Mb"][-1]),
                                                       float(s["Me"][-1]))
        row["Fn"], row["Ft"] = r["Fn"], r["Ft"]
        row.update(reading_columns(r))
        rows.append(row)
    return rows


def reading_columns(r):
    """K t_i of every reading of M_b and of M_g with D and D0 (nan where the series has no
    such column), and the readings the fits used, from an agg_analysis.analyse result."""
    row = {}
    for m, readings in (("b", agg_analysis.MB_READINGS), ("g", agg_analysis.MG_READINGS)):
        for x in readings:
            f = r.get(f"K_{m}_{x}_ti")
            row[f"K{m}_{x}_ti"] = float(f.slope) if f else float("nan")
            row[f"K{m}_{x}_ti_err"] = float(f.slope_err) if f else float("nan")
    row["Mb_reading"], row["Mg_reading"] = r["mb_reading"], r["mg_reading"]
    # the shear rate the row's I and K t_i use (tools/analysis/shear_rate.py) and the nominal v/h
    # values beside them
    row["gdot_reading"] = r.get("gdot_reading", "nominal")
    row["gdot_ratio"], row["gdot_ratio_err"] = r.get("gdot_ratio", 1.0), r.get("gdot_ratio_err", 0.0)
    row["I_nominal"] = r.get("I_nominal", r["I"])
    for m in ("g", "b", "e"):
        f = r.get(f"K_{m}_ti_nominal", r[f"K_{m}_ti"])
        row[f"K{m}_ti_nominal"] = float(f.slope)
    return row


def readings_table(rows, window=None):
    """Markdown: per run (and window, the rows' key `window` if given) K_b t_i of the three
    readings of M_b and K_g t_i with D and with D0, with their standard errors ('–' where
    the series has no such column), and the readings the fits used."""
    def cell(r, k):
        y, e = r.get(k, float("nan")), r.get(k + "_err", float("nan"))
        return "–" if not math.isfinite(y) else f"{y:.3g} ± {e:.1g}"
    head = ["run"] + (["window"] if window else []) + ["I", "ξ"]
    head += [f"K_b t_i, {x}" for x in agg_analysis.MB_READINGS]
    head += [f"K_g t_i, {x}" for x in agg_analysis.MG_READINGS] + ["fits use"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["name"]] + ([str(r[window])] if window else []) + [f"{r['I']:.3g}", f"{r['xi']:.3g}"]
        cells += [cell(r, f"Kb_{x}_ti") for x in agg_analysis.MB_READINGS]
        cells += [cell(r, f"Kg_{x}_ti") for x in agg_analysis.MG_READINGS]
        cells.append(f"M_b {r['Mb_reading']}, M_g {r['Mg_reading']}")
        lines.append("| " + " | ".join(cells) + " |")
    return ("K t_i of every reading of M_b (initial bonds lost, every loss, net loss) and of "
            "M_g (with the current D, with D0), doc/fix_agglomerate.rst; '–': not in the series "
            "(written before the readings were output).\n\n" + "\n".join(lines) + "\n")


COLUMNS = ["name", "I", "xi", "strain", "steady_from", "dispersed", "Kg_ti", "Kg_ti_err",
           "Kb_ti", "Kb_ti_err", "Ke_ti", "Ke_ti_err", "Mg_end", "Mb_end", "Me_end", "Fn", "Ft"]
# after the columns of older tables, so that those keep their layout
COLUMNS += [f"Kb_{x}_ti{e}" for x in agg_analysis.MB_READINGS for e in ("", "_err")]
COLUMNS += [f"Kg_{x}_ti{e}" for x in agg_analysis.MG_READINGS for e in ("", "_err")]
COLUMNS += ["Mb_reading", "Mg_reading"]
COLUMNS += ["gdot_reading", "gdot_ratio", "gdot_ratio_err", "I_nominal", "Kg_ti_nominal",
            "Kb_ti_nominal", "Ke_ti_nominal"]
TEXT_COLUMNS = ("name", "Mb_reading", "Mg_reading", "gdot_reading")


def read_table(path):
    """results.csv (written by analyse) back into rows."""
    import csv
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if k in TEXT_COLUMNS:
                    row[k] = v
                elif k == "dispersed":
                    row[k] = v == "True"
                else:
                    row[k] = float(v)
            rows.append(row)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("points")
    p.add_argument("dir")
    p.add_argument("--I", default=",".join(map(str, DEFAULT_I)))
    p.add_argument("--xi", default=",".join(map(str, DEFAULT_XI)))
    p.add_argument("--strain", type=float, default=4.0)
    p.add_argument("--max-steps", type=float, default=6e5)
    p.add_argument("--bed", default=None,
                   help="prepared agg.restart (default DIR/agg.restart); written relative to DIR")
    p.add_argument("--extra", default="", help="more deck variables for every point")
    p.add_argument("--dt", type=float, default=None, help="time step if not the study's (for the step count)")
    p.add_argument("--time", type=float, default=None,
                   help="physical duration of every run (s): the study's fixed-time protocol")
    p.add_argument("--perturb", default="0",
                   help="realisations: seeds of the perturbation, 0 = the prepared state (e.g. 1,2,3)")
    p.add_argument("--append", action="store_true", help="add to the points already in DIR")
    rf = sub.add_parser("refit")
    rf.add_argument("results")
    rf.add_argument("--nboot", type=int, default=100)
    a = sub.add_parser("analyse")
    a.add_argument("dir")
    a.add_argument("--results", default=None)
    a.add_argument("--nboot", type=int, default=100)
    a.add_argument("--steady", type=float, default=1.0, help="strain where the rate fits start")
    agg_analysis.add_reading_options(a)
    args = ap.parse_args(argv)
    if args.cmd == "analyse":
        agg_analysis.set_readings(args)
    if args.cmd == "points":
        bed = args.bed or os.path.join(args.dir, "agg.restart")
        pts = make_points(args.dir, [float(x) for x in args.I.split(",")],
                          [float(x) for x in args.xi.split(",")], args.strain, args.max_steps,
                          bed, args.extra, args.dt, args.time,
                          [int(x) for x in args.perturb.split(",")], args.append)
        total = sum(s * steps_per_strain(I, args.dt) for I, _, _, s, _ in pts)
        print(f"{len(pts)} points in {args.dir}; about {total:.3g} time steps in all")
        return
    if args.cmd == "refit":
        res = args.results
        rows = read_table(os.path.join(res, "results.csv"))
    else:
        res = args.results or os.path.join(args.dir, "results")
        os.makedirs(res, exist_ok=True)
        rows = collect(args.dir, args.steady)
        if not rows:
            sys.exit(f"no point outputs (p*/series.dat) in {args.dir}")
        scaling.write_table(rows, res, COLUMNS)
        with open(os.path.join(res, "readings.md"), "w") as f:
            f.write(readings_table(rows))
        print(f"{len(rows)} runs ({sum(r['dispersed'] for r in rows)} dispersed at once); "
              f"table in {res}/results.csv and results.md")
    try:
        fits, extra = scaling.analyse(rows, nboot=args.nboot)
    except (ValueError, np.linalg.LinAlgError) as e:
        # too few points (or too few eroding ones) for the scaling fits
        print(f"no scaling fits: {e}")
        return
    scaling.write_fits(os.path.join(res, "fits.json"), fits, scaling.CONVENTIONS)
    scaling.plot_all(rows, fits, extra, res)
    for note in extra["notes"]:
        print(f"  no fit for {note}")
    for k in ("alpha_g", "alpha_b", "alpha_e", "n_g", "n_b", "n_e", "I0"):
        print(f"  {k} = {fits[k]:.4g} +- {fits[k + '_err']:.2g}")


if __name__ == "__main__":
    main()
