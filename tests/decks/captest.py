"""Helpers for the deck tests: run LAMMPS with the plugin and read its output.

Each test writes a small input deck, runs the LAMMPS binary given by $CAPILLARY_LMP
(optionally under mpirun), and reads values the deck prints as lines
``CAP <name> <values...>`` or dumps.  No result is stored in the tests: every
expected number is computed here from the model's formulas or from a second run.
"""
import math
import os
import re
import subprocess
import tempfile
import unittest

LMP = os.environ.get("CAPILLARY_LMP", "lmp")
PLUGIN = os.environ.get("CAPILLARY_PLUGIN", "")
MPIRUN = os.environ.get("CAPILLARY_MPIRUN", "mpirun")
# extra words placed before the input, e.g. a compiled-in LAMMPS needs no plugin
NO_PLUGIN = os.environ.get("CAPILLARY_NO_PLUGIN", "") == "1"


def _lammps_year():
    """Year of the LAMMPS release behind $CAPILLARY_LMP (from 'lmp -h')."""
    try:
        p = subprocess.run([LMP, "-h"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=60)
        m = re.search(r"Simulator - (?:\d+ )?\w+ (\d{4})", p.stdout)
        return int(m.group(1)) if m else 0
    except (OSError, subprocess.SubprocessError):
        return 0


LAMMPS_YEAR = _lammps_year()
# 'compute reduce' of a local compute needs 'inputs local' since 2023; 2021 has no
# such keyword (it takes local inputs as they come)
REDUCE_LOCAL = " inputs local" if LAMMPS_YEAR >= 2023 else ""


def header(plugin=True):
    if NO_PLUGIN or not plugin:
        return ""
    return f"plugin load {PLUGIN}\n"


def sphere_box(box, comm=None):
    """The opening of a deck of granular spheres in SI units: the plugin (header()), one
    atom type in the closed box 'box' ("xlo xhi ylo yhi zlo zhi"), atoms mapped by ID,
    velocities on ghosts; 'comm', if given, a line after comm_modify (comm_style)."""
    comm_line = "" if comm is None else comm + "\n"
    return header() + f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
{comm_line}region box block {box}
create_box 1 box
"""


def run(deck, nprocs=1, workdir=None, expect_error=False, timeout=600, extra_files=None):
    """Run a deck; returns (stdout, workdir).  Raises unless the outcome is as expected."""
    wd = workdir or tempfile.mkdtemp(prefix="captest-")
    with open(os.path.join(wd, "in.test"), "w") as f:
        f.write(deck)
    for name, text in (extra_files or {}).items():
        with open(os.path.join(wd, name), "w") as f:
            f.write(text)
    cmd = [LMP, "-log", "log.lammps", "-echo", "screen", "-in", "in.test"]
    if nprocs > 1:
        cmd = [MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=timeout, env=env)
    out = p.stdout
    if expect_error:
        if "ERROR" not in out:
            raise AssertionError(f"expected an ERROR, got rc={p.returncode}:\n{out[-3000:]}")
        if re.search(r"Segmentation|signal \d+|core dumped|nan\b", out, re.I):
            raise AssertionError(f"crash instead of a clean ERROR:\n{out[-3000:]}")
        return out, wd
    if p.returncode != 0 or "ERROR" in out:
        raise AssertionError(f"LAMMPS failed (rc={p.returncode}) in {wd}:\n{out[-4000:]}")
    return out, wd


def values(out, name):
    """All lines 'CAP name v1 v2 ...' as lists of floats."""
    rows = []
    for line in out.splitlines():
        w = line.split()
        if len(w) >= 2 and w[0] == "CAP" and w[1] == name:
            rows.append([float(x) for x in w[2:]])
    return rows


def read_dump(path):
    """Last snapshot of a 'dump custom' file: dict id -> list of floats (columns after id)."""
    with open(path) as f:
        lines = f.read().splitlines()
    starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")]
    k = starts[-1]
    cols = lines[k].split()[2:]
    data = {}
    for l in lines[k + 1:]:
        if l.startswith("ITEM:"):
            break
        w = l.split()
        data[int(w[0])] = [float(x) for x in w[1:]]
    return cols, data


def bridge_pairs_by_step(path):
    """{step: sorted list of (id1, id2)} of a dump local of compute capillary/bridges whose
    first two columns are the IDs."""
    with open(path) as f:
        lines = f.read().splitlines()
    out, k = {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            while not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            out[step] = sorted(tuple(int(float(x)) for x in l.split()[:2])
                               for l in lines[k + 1:k + 1 + n])
            k += n
        k += 1
    return out


def read_dump_all(path):
    """Every snapshot: list of (timestep, dict id -> floats)."""
    with open(path) as f:
        lines = f.read().splitlines()
    snaps = []
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            while not lines[k].startswith("ITEM: ATOMS"):
                k += 1
            d = {}
            for l in lines[k + 1:k + 1 + n]:
                w = l.split()
                d[int(w[0])] = [float(x) for x in w[1:]]
            snaps.append((step, d))
            k += n + 1
        else:
            k += 1
    return snaps


# ---- the model's formulas, written out again from SPEC section 1 ---------------------------
def kappa(gamma, theta_deg):
    return 2 * math.pi * gamma * math.cos(math.radians(theta_deg))


def cap_force(gap, gamma, theta_deg, V, ri, rj, c=0.9):
    R = math.sqrt(ri * rj)
    Rh = 2 * ri * rj / (ri + rj)
    r = max(ri / rj, rj / ri)
    lam = c * r ** -0.5 * math.sqrt(V / Rh)
    if gap < 0:
        return kappa(gamma, theta_deg) * R
    return kappa(gamma, theta_deg) * R * math.exp(-gap / lam)


def d_rupt(V, theta_deg):
    return (1 + math.radians(theta_deg) / 2) * V ** (1.0 / 3.0)


def lub_force(gap, vn, eta, ri, rj, delta0):
    R2 = ri * rj
    return 1.5 * math.pi * R2 * eta * vn / (max(gap, 0.0) + delta0)


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


class DeckTest(unittest.TestCase):
    def assertRel(self, a, b, tol, msg=""):
        self.assertLessEqual(rel(a, b), tol, f"{a!r} vs {b!r} {msg}")
