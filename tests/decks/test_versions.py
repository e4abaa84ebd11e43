"""What must hold on every supported LAMMPS version (2021, 2025, 2026): our pair_coeff
words never collide with that LAMMPS's granular keywords, the time-step warning reads
the contact model LAMMPS parsed, compute capillary/bridges lists every bridge once,
and the installed plugin loads from LAMMPS_PLUGIN_PATH where LAMMPS supports it."""
import glob
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import captest as ct
import test_cloud as tc

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("CAPILLARY_SOURCE", os.path.join(HERE, "..", ".."))
LAMMPS_SRC = os.environ.get("CAPILLARY_LAMMPS_SRC", "")
BUILD = os.environ.get("CAPILLARY_BUILD_DIR", "")


def lammps_granular_words(src):
    """Every keyword and sub-model name that this LAMMPS's pair granular parses."""
    words = set()
    files = glob.glob(os.path.join(src, "GRANULAR", "pair_granular.cpp")) + \
        glob.glob(os.path.join(src, "GRANULAR", "granular_model.cpp")) + \
        glob.glob(os.path.join(src, "GRANULAR", "gran_sub_mod*.h"))
    for f in files:
        text = open(f).read()
        words |= set(re.findall(r'strcmp\(arg\[[^]]*\],\s*"([^"]+)"\)', text))
        words |= set(re.findall(r'GranSubModStyle\(([^,]+),', text))
    return words


def our_pair_coeff_words():
    text = open(os.path.join(SOURCE, "src", "PAIR_CAPILLARY", "capillary_input.cpp")).read()
    body = text[text.index("std::vector<char *> LiquidInput::coeff"):]
    body = body[:body.index("\n}\n")]
    words = set(re.findall(r'kw == "([^"]+)"', body))
    words |= set(re.findall(r'strcmp\(arg\[[^]]*\],\s*"([^"]+)"\)', body))
    return words


class KeywordCollision(ct.DeckTest):
    def test_no_collision_with_lammps_keywords(self):
        self.assertTrue(LAMMPS_SRC and os.path.isdir(LAMMPS_SRC), "CAPILLARY_LAMMPS_SRC not set")
        theirs = lammps_granular_words(LAMMPS_SRC)
        ours = our_pair_coeff_words()
        # the extraction must see what it is meant to see, or the test says nothing
        for w in ("hooke", "tangential", "damping", "linear_history", "velocity"):
            self.assertIn(w, theirs)
        for w in ("capillary", "volume", "lubrication", "model", "decay", "liquid", "file"):
            self.assertIn(w, ours)
        self.assertEqual(ours & theirs, set(), "pair_coeff words shared with pair granular")

    def test_pair_granular_rejects_our_words(self):
        # the same fact from LAMMPS itself: pair granular does not take our keywords
        for w in ("capillary", "volume", "lubrication", "model", "decay"):
            with self.subTest(word=w):
                deck = ct.header(False) + f"""
units si
atom_style sphere
region box block -1 1 -1 1 -1 1
create_box 1 box
comm_modify vel yes
pair_style granular
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 {w} 1
"""
                out, _ = ct.run(deck, expect_error=True)
                err = [l for l in out.splitlines() if l.startswith("ERROR")][0]
                # 2021 names no argument; later versions name the word
                self.assertRegex(err, r"ERROR: Illegal pair_coeff command")
                if ct.LAMMPS_YEAR >= 2023:
                    self.assertIn(w, err)
        # the control: the same line without our word is accepted
        ct.run(deck.replace(f" {w} 1\n", "\n"))


R = 4e-4


def two_atoms(pair_coeff, dt, extra=""):
    return ct.sphere_box("-0.01 0.01 -0.005 0.005 -0.005 0.005") + f"""\
create_atoms 1 single {-R - 5e-7!r} 0 0
create_atoms 1 single {R + 5e-7!r} 0 0
set group all diameter {2 * R!r} density 2600
fix liq all property/atom d_liquid ghost yes
neighbor 1e-4 bin
pair_style granular/capillary
pair_coeff {pair_coeff}
timestep {dt!r}
run 0
{extra}
"""


class TimeStepWarning(ct.DeckTest):
    """The critical step comes from the contact model LAMMPS parsed: the damping model
    sets the dashpot coefficient, wherever the liquid words stand."""

    def critical(self, kn, gamma):
        m = 2600 * 4 / 3 * math.pi * R ** 3
        meff = m / 2
        return 2 / math.sqrt(kn / meff) * (math.sqrt(1 + (gamma / (2 * math.sqrt(kn * meff))) ** 2)
                                           - gamma / (2 * math.sqrt(kn * meff)))

    def warned(self, coeff, dt):
        out, _ = ct.run(two_atoms(coeff, dt))
        m = re.search(r"timestep (\S+) exceeds the critical step (\S+) of the contact", out)
        return float(m.group(2)) if m else None

    def test_mass_velocity_after_liquid_words(self):
        kn, damp = 1e6, 0.5
        m = 2600 * 4 / 3 * math.pi * R ** 3
        dtc = self.critical(kn, damp * m / 2)    # mass_velocity: gamma = damp * m_eff
        coeff = (f"* * capillary 0.073 0 volume 2e-11 hooke {kn} {damp} "
                 "tangential linear_history 8e5 1.0 0.3 damping mass_velocity")
        got = self.warned(coeff, 1.05 * dtc)
        self.assertIsNotNone(got, "no warning above the critical step")
        self.assertRel(got, dtc, 1e-5)
        self.assertIsNone(self.warned(coeff, 0.95 * dtc))

    def test_velocity_damping(self):
        kn, damp = 2e6, 0.8
        dtc = self.critical(kn, damp)
        coeff = (f"* * hooke {kn} {damp} tangential linear_history 8e5 1.0 0.3 "
                 "damping velocity capillary 0.073 0 volume 2e-11")
        self.assertRel(self.warned(coeff, 1.05 * dtc), dtc, 1e-5)
        self.assertIsNone(self.warned(coeff, 0.95 * dtc))


BRIDGES = """
compute br all capillary/bridges
compute rad all property/atom radius
variable nb equal f_CAPILLARY_BRIDGES[1]
variable vbr equal f_CAPILLARY_BRIDGES[2]
dump bl all local {every} bridges.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] c_br[6]
dump_modify bl format float %.17g
dump at all custom {every} atoms.dump id x y z radius
dump_modify at format float %.17g sort id
fix pr all print {every} "CAP s $(step) ${{nb}} $(v_vbr:%.17g)" screen yes
run {steps}
"""


def read_local(path):
    """dump local: list of (timestep, rows)."""
    snaps, lines, k = [], open(path).read().splitlines(), 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            while not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            snaps.append((step, [[float(x) for x in l.split()] for l in lines[k + 1:k + 1 + n]]))
            k += n + 1
        else:
            k += 1
    return snaps


class BridgesCompute(ct.DeckTest):
    """Every bridge once, stretched ones beyond the neighbour skin included, with the
    gap, volume and forces of the model."""

    def run_cloud(self, nprocs, steps=3000):
        skin = 0.1 * tc.DMIN
        body = BRIDGES.format(every=500, steps=steps)
        out, wd = tc.run_cloud(nprocs=nprocs, skin=skin, body=body)
        return out, wd

    def test_rows(self):
        out, wd = self.run_cloud(1)
        stats = {int(r[0]): r[1:] for r in ct.values(out, "s")}
        snaps = read_local(os.path.join(wd, "bridges.dump"))
        atoms = dict(ct.read_dump_all(os.path.join(wd, "atoms.dump")))
        box = 5 * 1.3e-3, 5 * 1.3e-3, 4 * 1.3e-3
        self.assertEqual(len(snaps), 7)
        beyond = 0
        for step, rows in snaps:
            nb, vbr = stats[step]
            self.assertEqual(len(rows), nb, f"step {step}: one row per bridge")
            pairs = [(int(r[0]), int(r[1])) for r in rows]
            self.assertEqual(len(set(pairs)), len(pairs), "a bridge listed twice")
            self.assertTrue(all(a < b for a, b in pairs))
            self.assertRel(sum(r[3] for r in rows), vbr, 1e-12, "liquid in bridges")
            at = atoms[step]
            for a, b, gap, vol, fc, fl in rows:
                xa, xb = at[int(a)], at[int(b)]
                d = [xa[k] - xb[k] for k in range(3)]
                d = [dk - L * round(dk / L) for dk, L in zip(d, box)]
                g = math.sqrt(sum(x * x for x in d)) - xa[3] - xb[3]
                self.assertAlmostEqual(gap, g, delta=1e-12 * tc.DMIN)
                self.assertLessEqual(gap, ct.d_rupt(vol, 0.0) * (1 + 1e-12))
                self.assertRel(fc, ct.cap_force(gap, 0.073, 0.0, vol, xa[3], xb[3]), 1e-12)
                self.assertTrue(math.isfinite(fl))
                if gap > 0.1 * tc.DMIN:
                    beyond += 1
        self.assertGreater(beyond, 0, "no bridge stretched beyond the skin: the test is vacuous")

    def test_serial_equals_mpi(self):
        _, w1 = self.run_cloud(1, steps=1000)
        _, w2 = self.run_cloud(2, steps=1000)
        s1, s2 = read_local(os.path.join(w1, "bridges.dump")), read_local(os.path.join(w2, "bridges.dump"))
        self.assertEqual([s for s, _ in s1], [s for s, _ in s2])
        for (_, r1), (_, r2) in zip(s1, s2):
            r1, r2 = sorted(r1), sorted(r2)
            self.assertEqual([r[:2] for r in r1], [r[:2] for r in r2])
            for a, b in zip(r1, r2):
                self.assertEqual(a[3], b[3])
                # the summation order differs between decompositions; after 1000
                # steps positions still agree to about 1e-12 d_min
                self.assertAlmostEqual(a[2], b[2], delta=1e-11 * tc.DMIN)
                self.assertRel(a[4], b[4], 1e-8)

    def test_bad_arguments(self):
        out, _ = ct.run(tc.cloud(body="compute br all capillary/bridges extra\nrun 0\n"),
                        expect_error=True, extra_files={"cloud.data": tc.cloud_data()})
        self.assertIn("compute capillary/bridges", out)
        deck = ct.header() + """
units si
atom_style sphere
region box block -1 1 -1 1 -1 1
create_box 1 box
comm_modify vel yes
pair_style granular
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3
compute br all capillary/bridges
run 0
"""
        out, _ = ct.run(deck, expect_error=True)
        self.assertIn("compute capillary/bridges requires pair_style granular/capillary", out)


class InstalledPlugin(ct.DeckTest):
    """cmake --install puts the plugin and the liquids file under a prefix; LAMMPS
    (2022 and later) loads every plugin in LAMMPS_PLUGIN_PATH at start-up."""

    def test_install_and_autoload(self):
        self.assertTrue(BUILD and os.path.isdir(BUILD), "CAPILLARY_BUILD_DIR not set")
        prefix = tempfile.mkdtemp(prefix="capinst-")
        p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(p.returncode, 0, p.stdout)
        so = os.path.join(prefix, "lib", "lammps", "plugins", "capillaryplugin.so")
        liq = os.path.join(prefix, "share", "lammps", "potentials", "liquids.capillary")
        self.assertTrue(os.path.isfile(so), p.stdout)
        self.assertTrue(os.path.isfile(liq), p.stdout)
        if ct.LAMMPS_YEAR < 2022:
            self.skipTest(f"LAMMPS {ct.LAMMPS_YEAR} does not load plugins from LAMMPS_PLUGIN_PATH")
        # no 'plugin load' in the deck; the liquid is found through LAMMPS_POTENTIALS
        deck = """
units si
atom_style sphere
atom_modify map array
region box block -0.01 0.01 -0.005 0.005 -0.005 0.005
create_box 1 box
create_atoms 1 single -4.001e-4 0 0
create_atoms 1 single 4.001e-4 0 0
set group all diameter 8e-4 density 2600
comm_modify vel yes
fix liq all property/atom d_liquid ghost yes
set group all d_liquid 1e-10
pair_style granular/capillary
pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity &
   capillary liquid water volume 2e-11
run 0
print "CAP n $(f_CAPILLARY_BRIDGES[1])"
"""
        old = {k: os.environ.get(k) for k in ("LAMMPS_PLUGIN_PATH", "LAMMPS_POTENTIALS")}
        os.environ["LAMMPS_PLUGIN_PATH"] = os.path.dirname(so)
        os.environ["LAMMPS_POTENTIALS"] = os.path.dirname(liq)
        try:
            out, _ = ct.run(deck)
        finally:
            for k, v in old.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        self.assertIn("granular/capillary", out)
        self.assertEqual(ct.values(out, "n"), [[1.0]])
        shutil.rmtree(prefix, ignore_errors=True)


class PinnedSourcePackage(ct.DeckTest):
    """When the pinned Debian source package is gone, the set-up says so, lists what is
    there and names the override; it never builds another version silently."""

    def test_missing_pin_is_an_error(self):
        cache = tempfile.mkdtemp(prefix="capcache-")
        env = dict(os.environ, CAPILLARY_CACHE=cache, LAMMPS_VERSION="2026",
                   LAMMPS_DEBIAN_VERSION="20991231+dfsg-9")
        p = subprocess.run(["bash", os.path.join(SOURCE, "tools", "lammps", "setup-lammps.sh")], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
        self.assertNotEqual(p.returncode, 0, p.stdout)
        self.assertIn("lammps=20991231+dfsg-9", p.stdout)
        self.assertIn("is not in the Sources index", p.stdout)
        self.assertIn("LAMMPS_DEBIAN_VERSION=", p.stdout)
        self.assertRegex(p.stdout, r"Available: .*20260704\+dfsg-2")
        self.assertEqual(glob.glob(os.path.join(cache, "build-*")), [], "something was built")
        shutil.rmtree(cache, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
