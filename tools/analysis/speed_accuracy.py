"""Speed against accuracy on the reduced shear scene (issue 6, part 2).

Runs the shear stage from one prepared agglomerate with one numerical choice changed
at a time (time step, softened contact stiffness, neighbour skin and check interval,
capillary law, lubrication), measures each run's loop time and its rates K_g, K_b, K_e
(tools/analysis/agg_analysis.py), and compares them with the reference: the stiffest,
smallest-step run.  The same configuration as the study's default run on a different
number of ranks (so only round-off differs) measures the noise floor: the chaotic
spread of the rates that no numerical choice can beat.

  /usr/bin/python3 tools/analysis/speed_accuracy.py [--bed bench/out/agg.restart] [--strain 3]
        [--np 2] [--out bench/out/speed-accuracy] [--only name,name]

Writes OUT/results.json, OUT/table.md and OUT/pareto.png.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import agg_analysis  # noqa: E402

DMIN, RHO, KN, GN = 8e-4, 2600.0, 1e6, 0.8
M_MIN = RHO * math.pi / 6 * DMIN ** 3     # lightest particle
MEFF = M_MIN / 2


def collision_time(kn, gn, meff=MEFF):
    w0 = math.sqrt(kn / meff)
    zeta = gn / (2 * math.sqrt(kn * meff))
    return math.pi / (w0 * math.sqrt(1 - zeta * zeta))


def soft(kn):
    """Contact softened to kn with the same restitution (gamma ~ sqrt(k)) and the same
    kt/kn; the time step keeps the study's fraction of the collision time."""
    s = math.sqrt(kn / KN)
    tc = collision_time(kn, GN * s)
    return {"kn": kn, "kt": 0.8 * kn, "gn": GN * s, "gt": GN * s,
            "dt": 7e-7 * tc / collision_time(KN, GN)}


TC = collision_time(KN, GN)
CONFIGS = [
    # name, variables, ranks (None: the --np default)
    ("reference dt = tc/10", {"dt": TC / 10}, None),
    ("dt = tc/5", {"dt": TC / 5}, None),
    ("study: dt = tc/3.6 (7e-7 s)", {}, None),
    ("same, other rank count (noise floor)", {}, "other"),
    ("soft kn = 1e5, dt = tc'/3.6", soft(1e5), None),
    ("soft kn = 1e4, dt = tc'/3.6", soft(1e4), None),
    ("skin 0.1 dmin", {"skinf": 0.1}, None),
    ("skin 0.5 dmin", {"skinf": 0.5}, None),
    ("skin 0.25, check every 10", {"nevery": 10}, None),
    ("law willett", {"model": "willett"}, None),
    ("law rabinovich", {"model": "rabinovich"}, None),
    ("law young-laplace (table)", {"model": "young-laplace"}, None),
    ("lubrication off", {"lub": 0}, None),
]


def ensemble(n):
    """Realisations of the study's settings that differ only by a displacement of
    1e-12 m of the flow particles (chaos does the rest): the noise floor."""
    return [(f"study, perturbed {k}", {"perturb": k}, None) for k in range(1, n + 1)]


def noise(results):
    """Standard deviation of each rate over the study-settings realisations."""
    same = [r for r in results if r.get("ok") and (r["name"].startswith("study") or
                                                   r["name"].startswith("same, other"))]
    if len(same) < 2:
        return None
    return {k: float(np.std([r[k] for r in same], ddof=1)) for k in ("K_g", "K_b", "K_e")}, \
        {k: float(np.mean([r[k] for r in same])) for k in ("K_g", "K_b", "K_e")}, len(same)


def run(cfg, bed, outdir, strain, nprocs, lmp, plugin):
    name, vars_, npr = cfg
    tag = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")
    d = os.path.join(outdir, tag)
    os.makedirs(d, exist_ok=True)
    if npr == "other":
        npr = 1 if nprocs > 1 else 2
    npr = npr or nprocs
    cmd = [lmp, "-in", "in.shear", "-var", "plugin", plugin, "-var", "bed", bed, "-var", "out", d,
           "-var", "strain", str(strain), "-var", "images", "0", "-var", "ndump", "1",
           "-log", os.path.join(d, "log.lammps")]
    for k, v in vars_.items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    if npr > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(npr)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with open(os.path.join(d, "screen"), "w") as f:
        p = subprocess.run(cmd, cwd=os.path.join(ROOT, "examples", "agglomerate-shear"),
                           stdout=f, stderr=subprocess.STDOUT, env=env)
    res = {"name": name, "vars": vars_, "ranks": npr, "ok": p.returncode == 0}
    if p.returncode != 0:
        return res
    loops = []
    with open(os.path.join(d, "log.lammps")) as f:
        for line in f:
            m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps", line)
            if m:
                loops.append((int(m.group(3)), float(m.group(1))))
    steps, secs = max(loops)
    r = agg_analysis.analyse(d, start=0.5)
    res.update({"steps": steps, "seconds": secs, "core_seconds": secs * npr,
                "I": r["I"], "xi": r["xi"], "Pavg": r["Pavg"]})
    for k in ("K_g", "K_b", "K_e"):
        res[k] = r[k + "_ti"].slope
        res[k + "_err"] = r[k + "_ti"].slope_err
    return res


def deviations(r, ref, sig):
    """Largest relative deviation of the three rates from the reference, and the
    largest deviation in units of the noise floor's standard deviation."""
    rel = max(abs(r[k] / ref[k] - 1) for k in ("K_g", "K_b", "K_e"))
    zs = max(abs(r[k] - ref[k]) / sig[k] for k in sig) if sig else float("nan")
    return rel, zs


def table(results):
    ref = results[0]
    nz = noise(results)
    sig = nz[0] if nz else None
    L = ["| configuration | ranks | steps | loop time (s) | core-s rel. to study | K_g t_i | K_b t_i | "
         "K_e t_i | max rel. dev. from reference | max dev. / noise sd |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    study = next(r for r in results if r["name"].startswith("study") and r.get("ok"))
    for r in results:
        if not r.get("ok"):
            L.append(f"| {r['name']} | {r['ranks']} | – | failed | – | – | – | – | – | – |")
            continue
        dev, zs = deviations(r, ref, sig)
        L.append(f"| {r['name']} | {r['ranks']} | {r['steps']} | {r['seconds']:.1f} | "
                 f"{r['core_seconds'] / study['core_seconds']:.2f} | {r['K_g']:.4f} | {r['K_b']:.4f} | "
                 f"{r['K_e']:.4f} | {dev:.3f} | {zs:.1f} |")
    if nz:
        sd, mean, n = nz
        L.append("")
        L.append(f"Noise floor ({n} realisations of the study's settings that differ only by "
                 f"round-off or a 1e-12 m displacement): mean ± sd K_g t_i = {mean['K_g']:.4f} ± "
                 f"{sd['K_g']:.4f} ({sd['K_g'] / mean['K_g']:.0%}), K_b t_i = {mean['K_b']:.4f} ± "
                 f"{sd['K_b']:.4f} ({sd['K_b'] / mean['K_b']:.0%}), K_e t_i = {mean['K_e']:.4f} ± "
                 f"{sd['K_e']:.4f} ({sd['K_e'] / mean['K_e']:.0%}).")
    return "\n".join(L) + "\n"


def pareto(results, path):
    """Cost against the largest deviation of the three rates from the reference, in
    units of the noise floor's standard deviation; the realisations of the study's
    settings (grey) show what chance alone gives."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in results if r.get("ok")]
    study = next(r for r in ok if r["name"].startswith("study"))
    nz = noise(results)
    sig = nz[0] if nz else None
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for r in ok[1:]:
        dev_sigma = deviations(r, ok[0], sig)[1]
        same = r["name"].startswith("study") or r["name"].startswith("same, other")
        # the realisations have the study's settings, hence its cost
        c = 1.0 if r["name"].startswith("study, perturbed") else r["core_seconds"] / study["core_seconds"]
        ax.plot(c, dev_sigma, "o", color="0.6" if same else None)
        ax.annotate(r["name"], (c, dev_sigma), fontsize=6, xytext=(3, 2),
                    textcoords="offset points", color="0.4" if same else "k")
    ax.axhline(2 * math.sqrt(2), color="gray", ls="--", lw=0.8,
               label="2 sd of the difference of two realisations")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_xscale("log")
    ax.set_xlabel("cost (core-seconds, relative to the study's settings)")
    ax.set_ylabel("max |K - K_ref| / sd(noise) over K_g, K_b, K_e")
    ax.set_title("reduced scene, strain 3: speed against accuracy (grey: same settings)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bed", default=os.path.join(ROOT, "bench", "out", "agg.restart"))
    ap.add_argument("--strain", type=float, default=3.0)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "out", "speed-accuracy"))
    ap.add_argument("--only", default="")
    ap.add_argument("--ensemble", type=int, default=3, help="perturbed realisations of the study's settings")
    ap.add_argument("--reuse", action="store_true", help="keep results of OUT/results.json, run the rest")
    a = ap.parse_args(argv)
    env_file = os.path.join(os.environ.get("CAPILLARY_CACHE", os.path.expanduser("~/.cache/capillary")),
                            "lammps-%s.env" % os.environ.get("LAMMPS_VERSION", "2026"))
    lmp = next(l.split("=", 1)[1].strip() for l in open(env_file) if l.startswith("LMP="))
    v = os.environ.get("LAMMPS_VERSION", "2026")
    plugin = os.path.join(ROOT, "build" if v == "2026" else "build-" + v, "capillaryplugin.so")
    if not os.path.exists(a.bed):
        sys.exit(f"no prepared agglomerate {a.bed}: run bench/agglomerate_cost.sh once (or the demo)")
    os.makedirs(a.out, exist_ok=True)
    cfgs = CONFIGS + ensemble(a.ensemble)
    if a.only:
        cfgs = [c for c in cfgs if c[0] in a.only.split(",")]
    old = {}
    if a.reuse and os.path.exists(os.path.join(a.out, "results.json")):
        old = {r["name"]: r for r in json.load(open(os.path.join(a.out, "results.json"))) if r.get("ok")}
    results = []
    for c in cfgs:
        if c[0] in old:
            results.append(old[c[0]])
            continue
        r = run(c, os.path.abspath(a.bed), a.out, a.strain, a.np, lmp, plugin)
        results.append(r)
        print(f"{r['name']:40s} " + (f"{r['seconds']:7.1f} s  K_g {r['K_g']:.4f}  K_b {r['K_b']:.4f}  "
                                    f"K_e {r['K_e']:.4f}" if r["ok"] else "FAILED"), flush=True)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    t = table(results)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(t)
    pareto(results, os.path.join(a.out, "pareto.png"))
    print(t)


if __name__ == "__main__":
    main()
