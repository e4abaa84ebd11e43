#!/usr/bin/env python3
"""How the liquid spreads through the drum's bed for each liquid choice of in.pour-liquid.

    /usr/bin/python3 plot_spread.py [DIR] [OUT.png]

Reads DIR/liquid-<choice>.dump (per sphere: id, type, free liquid) and
DIR/bridges-<choice>.dump (per bridge: both IDs, volume) of the four choices and draws
  - for each choice, the distribution of the liquid a sphere carries (its free liquid
    plus half of each of its bridges) at four times of the rotation, as the fraction of
    spheres carrying at most that much;
  - the share of all the liquid that the spheres poured damp carry, against time
    (dashed: what they were given, 20 nL each against 300 nL for a wet sphere).
Prints that share at the end for each choice."""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.gridspec import GridSpec

CHOICES = [("fixed", "fixed: volume 2e-11\n(the study's)"),
           ("film", "film: volume film 0.05 max 4e-11\n(LIGGGHTS washino/capillary/viscous)"),
           ("migration", "migration: volume 2e-11 max 4e-11 migration bridges 0.8\n"
                         "(MercuryDPM LiquidMigrationWillet at rupture)"),
           ("mercury", "mercury: volume film 1 max 4e-11 migration bridges 0.8\n"
                       "(MercuryDPM at formation and rupture)")]
DT = 2e-6          # the deck's time step (s)
POUR = 60000       # the steps of the pour
GIVEN = {1: 3e-10, 2: 2e-11}    # the liquid given to each wet (1) and damp (2) sphere
NL = 1e-12         # m^3 in a nanolitre


def read_snapshots(path):
    """[(step, rows)], rows a 2-D array of the snapshot's columns."""
    snaps = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            while not lines[k].startswith(("ITEM: ATOMS", "ITEM: ENTRIES")):
                k += 1
            rows = np.array([[float(x) for x in l.split()] for l in lines[k + 1:k + 1 + n]])
            snaps.append((step, rows.reshape(n, -1) if n else np.zeros((0, 3))))
            k += n + 1
        else:
            k += 1
    return snaps


def carried(atoms, bridges):
    """Liquid per sphere: free liquid + half of each of its bridges; and the types."""
    ids = atoms[:, 0].astype(int)
    where = {i: k for k, i in enumerate(ids)}
    liq = atoms[:, 2].copy()
    for a, b, v in bridges:
        liq[where[int(a)]] += 0.5 * v
        liq[where[int(b)]] += 0.5 * v
    return liq, atoms[:, 1].astype(int)


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "."
    out = sys.argv[2] if len(sys.argv) > 2 else "spread.png"
    fig = plt.figure(figsize=(13, 7))
    gs = GridSpec(2, 3, figure=fig, width_ratios=[1, 1, 1.1])
    axs = [fig.add_subplot(gs[r, c]) for r in range(2) for c in range(2)]
    axt = fig.add_subplot(gs[:, 2])
    colours = plt.cm.viridis(np.linspace(0, 0.9, 4))
    givens = []
    for ax, (choice, label) in zip(axs, CHOICES):
        la = read_snapshots(os.path.join(d, f"liquid-{choice}.dump"))
        lb = dict(read_snapshots(os.path.join(d, f"bridges-{choice}.dump")))
        la = [(s, a) for s, a in la if len(a)]    # from the first sphere on
        steps = [s for s, _ in la]
        mid = min(steps, key=lambda st: abs(st - (POUR + steps[-1]) / 2))
        pick = [steps[1], POUR, mid, steps[-1]]
        share = []
        for step, atoms in la:
            liq, typ = carried(atoms, lb.get(step, np.zeros((0, 3))))
            share.append((step * DT, liq[typ == 2].sum() / liq.sum()))
            if step in pick:
                x = np.sort(liq) / NL
                y = np.arange(1, len(x) + 1) / len(x)
                c = colours[pick.index(step)]
                ax.step(x, y, where="post", color=c, label=f"t = {step * DT:.2f} s")
        ax.set_xscale("log")
        ax.set_xlim(3, 1000)
        ax.set_ylim(0, 1.02)
        ax.set_title(label, fontsize=8.5)
        ax.set_xlabel("liquid carried by a sphere (nL)")
        ax.set_ylabel("fraction of spheres carrying at most that")
        ax.legend(fontsize=8, loc="upper left")
        t, f = zip(*share)
        line, = axt.plot(t, np.array(f) * 100, "o-", ms=3, label=choice)
        # what the damp spheres were given, as a share of all the liquid given
        nw, nd = (typ == 1).sum(), (typ == 2).sum()
        givens.append(nd * GIVEN[2] / (nw * GIVEN[1] + nd * GIVEN[2]))
        fp = f[steps.index(POUR)]
        print(f"{choice:10s} share of the liquid on the spheres poured damp: "
              f"{f[0] * 100:.2f} % at t = {t[0]:.3f} s, {fp * 100:.2f} % at the end of the "
              f"pour, {f[-1] * 100:.2f} % at t = {t[-1]:.2f} s")
    axt.axvline(POUR * DT, color="grey", ls=":", lw=1)
    axt.text(POUR * DT, 1, " the drum starts turning", fontsize=8, color="grey")
    axt.text(0.5 * POUR * DT, 1, "pour", fontsize=8, color="grey", ha="center")
    axt.set_xlabel("time since the pour began (s)")
    axt.set_ylabel("liquid carried by the spheres poured damp (% of all)")
    axt.set_title("spreading from the wet half to the damp half", fontsize=9)
    # what the damp spheres were given, as a share of all the liquid given (the same in
    # every run when every sphere was poured)
    for g in sorted(set(round(x, 6) for x in givens)):
        axt.axhline(g * 100, color="k", ls="--", lw=0.8,
                    label=f"given to them: {g * 100:.2f} %")
    axt.set_ylim(0, 1.25 * axt.get_ylim()[1])
    axt.legend(fontsize=8, loc="upper left", ncol=2)
    fig.suptitle("A wet pour (100 spheres with 300 nL, 100 with 20 nL) into a drum turning at "
                 "30 rad/s: the liquid per sphere for each liquid choice", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
