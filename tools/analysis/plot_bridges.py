#!/usr/bin/python3
"""Draw the bridge network of the last snapshot: spheres from a 'dump custom' (id x y z
radius ...) and bridges from a 'dump local' of compute capillary/bridges, each bridge a
segment coloured by its capillary force.

    tools/analysis/plot_bridges.py ATOMS.dump BRIDGES.dump OUT.png
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def last_snapshot(path, item):
    """(box lines, column names, rows) of the last snapshot of a LAMMPS dump."""
    lines = open(path).read().splitlines()
    k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP"))
    n = int(lines[k + 3])
    box = [list(map(float, lines[k + 5 + d].split())) for d in range(3)]
    h = k + 8
    assert lines[h].startswith("ITEM: " + item), lines[h]
    cols = lines[h].split()[2:]
    rows = np.array([[float(x) for x in l.split()] for l in lines[h + 1:h + 1 + n]]).reshape(n, -1)
    return int(lines[k + 1]), box, cols, rows


def cell(box):
    """Box vectors (rows) from the BOX BOUNDS lines, orthogonal or triclinic."""
    if len(box[0]) == 2:
        return np.diag([hi - lo for lo, hi in box])
    (xlb, xhb, xy), (ylb, yhb, xz), (zlo, zhi, yz) = box
    lx = (xhb - max(0, xy, xz, xy + xz)) - (xlb - min(0, xy, xz, xy + xz))
    ly = (yhb - max(0, yz)) - (ylb - min(0, yz))
    return np.array([[lx, 0, 0], [xy, ly, 0], [xz, yz, zhi - zlo]])


def main(atoms, bridges, out):
    step, box, cols, a = last_snapshot(atoms, "ATOMS")
    bstep, _, _, b = last_snapshot(bridges, "ENTRIES")
    if bstep != step:
        sys.exit(f"last snapshots differ: atoms at step {step}, bridges at step {bstep}")
    ix = {c: k for k, c in enumerate(cols)}
    pos = {int(r[ix["id"]]): r[[ix["x"], ix["y"], ix["z"]]] for r in a}
    wet = a[:, ix["f_CAPILLARY_BRIDGES"]] > 0 if "f_CAPILLARY_BRIDGES" in ix else np.ones(len(a), bool)
    h = cell(box)
    hinv = np.linalg.inv(h)
    fig = plt.figure(figsize=(6.4, 5.2))
    ax = fig.add_subplot(projection="3d")
    dry = ~wet
    ax.scatter(*(a[dry][:, [ix["x"], ix["y"], ix["z"]]] * 1e3).T, s=2, c="0.8", depthshade=False)
    ax.scatter(*(a[wet][:, [ix["x"], ix["y"], ix["z"]]] * 1e3).T, s=8, c="tab:blue",
               depthshade=False, label="wet particles")
    fc = b[:, 4] if len(b) else np.zeros(0)
    norm = matplotlib.colors.Normalize(vmin=0, vmax=fc.max() * 1e3 if len(fc) else 1)
    # plasma without its palest end, so that every bridge stands out on white
    cmap = matplotlib.colors.ListedColormap(plt.get_cmap("plasma")(np.linspace(0, 0.85, 256)))
    for r in b:
        p1, p2 = pos[int(r[0])], pos[int(r[1])]
        d = p2 - p1
        f = d @ hinv
        d = (f - np.round(f)) @ h    # minimum image, also in a sheared (triclinic) box
        seg = np.array([p1, p1 + d]) * 1e3
        ax.plot(*seg.T, color=cmap(norm(r[4] * 1e3)), lw=1.5)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, shrink=0.6, pad=0.12, label="capillary force (mN)")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title(f"{len(b)} liquid bridges at step {step}")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
