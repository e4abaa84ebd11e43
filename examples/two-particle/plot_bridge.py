#!/usr/bin/env python3
"""Plot the force against the gap from bridge.dat, with the analytic law
(Richefeu et al. 2006) for comparison; prints the largest relative deviation."""
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

fn = sys.argv[1] if len(sys.argv) > 1 else "bridge.dat"
out = sys.argv[2] if len(sys.argv) > 2 else "bridge.png"
d = np.loadtxt(fn)
gap, f, nb = d[:, 0], d[:, 1], d[:, 2]
# the deck's parameters (water: potentials/liquids.capillary)
R1, R2, V, gamma, theta, eta, d0, u = 4e-4, 6e-4, 2e-11, 0.0728, 0.0, 1.002e-3, 4e-7, 0.1
R = math.sqrt(R1 * R2)
Rh = 2 * R1 * R2 / (R1 + R2)
lam = 0.9 * (R2 / R1) ** -0.5 * math.sqrt(V / Rh)
drupt = (1 + theta / 2) * V ** (1 / 3)
kap = 2 * math.pi * gamma * math.cos(theta)
g = np.linspace(0, 1.1 * drupt, 400)
fc = np.where(g <= drupt, -kap * R * np.exp(-g / lam), 0.0)
# lubrication while the gap opens (vn = -u): attractive too
fl = np.where(g <= drupt, 1.5 * math.pi * R * R * eta * (-u) / (g + d0), 0.0)
bridged = nb > 0
ana = -kap * R * np.exp(-gap / lam) + 1.5 * math.pi * R * R * eta * (-u) / (np.maximum(gap, 0) + d0)
sel = bridged & (gap > 0)
err = np.max(np.abs(f[sel] - ana[sel]) / np.abs(ana[sel]))
print(f"bridge ruptured at gap {gap[bridged].max()*1e6:.1f} um (d_rupt = {drupt*1e6:.1f} um); "
      f"max relative deviation from the analytic law: {err:.2e}")
print(f"total liquid first/last: {d[0,5]:.6e} {d[-1,5]:.6e}")
plt.figure(figsize=(6, 4))
plt.plot(g * 1e6, fc * 1e3, "k-", lw=1, label="capillary law")
plt.plot(g * 1e6, (fc + fl) * 1e3, "k--", lw=1, label="capillary + lubrication")
plt.plot(gap * 1e6, f * 1e3, "o", ms=3, mfc="none", label="LAMMPS, granular/capillary")
plt.axvline(drupt * 1e6, color="grey", ls=":", label="rupture distance")
plt.xlabel("gap (µm)")
plt.ylabel("force on particle 2 (mN)")
plt.title("water bridge, R = 0.4 and 0.6 mm, pulled at 0.1 m/s")
plt.legend(fontsize=8)
plt.tight_layout()
plt.savefig(out, dpi=120)
print(f"wrote {out}")
