"""Seeded random mutations of valid decks: every case must end in a clean ERROR line or
a finite run; no crash, no hang, no NaN.

Mutated: the words of pair_style and pair_coeff, the arguments of fix agglomerate and
compute agglomerate/contacts, d_liquid values and lines of a liquids file.  Two valid
decks are mutated: the study's (fixed bridge volume, water from a liquids file) and one
with the keywords added since (issue 24, fuzzed as issue 33 asks): pair_style
``formation``, ``initial`` and ``tally``, pair_coeff ``model``, ``volume film F max
Vmax`` and ``migration bridges C``, on a bed that a random displacement between runs
tears apart so that bridges rupture and migrate and others form on contact.  Its cases
start from a valid variant (each model, radii or bridges migration, film with or without
max, the pair_style keywords switched) and mutate it or not.

    CAPILLARY_FUZZ_CASES=2000 CAPILLARY_FUZZ_SEED=7 ctest -R deck.fuzz --output-on-failure

(200 cases by default, as CI runs them; `tools/checks/fuzz.sh N [SEED]` runs N.)  The counts of
each outcome are printed at the end.
"""
import os
import random
import re
import subprocess
import tempfile
import unittest
from concurrent.futures import ThreadPoolExecutor

import captest as ct

CASES = int(os.environ.get("CAPILLARY_FUZZ_CASES", "200"))
SEED = int(os.environ.get("CAPILLARY_FUZZ_SEED", "20261213"))
TIMEOUT = float(os.environ.get("CAPILLARY_FUZZ_TIMEOUT", "60"))

# replacement words: numbers at and beyond the edges, malformed words, our keywords
WORDS = ["0", "-1", "1", "2", "-0", "1e-300", "1e300", "1e400", "-1e400", "nan", "inf", "-inf",
         "1e", "e5", "0x10", "abc", "", "89.999", "1e20", "1e308", "2e-11", "0.073", "90",
         "-90", "1000000", "24", "-24", "2147483648", "*", "1*", "capillary", "volume", "decay",
         "lubrication", "liquid", "water", "file", "model", "richefeu", "willett", "rabinovich",
         "young-laplace", "hooke", "tangential", "damping", "maxbridge", "drain", "yes", "no",
         "scale", "agg", "foo",
         # the keywords of issue 24 and their values
         "film", "max", "migration", "radii", "bridges", "tally", "formation", "initial",
         "contact", "none", "0.5", "1.5", "6e-11", "1e-10", "model"]

BASE = """
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 0.004 0 0.004 0 0.004 units box
create_box 2 box
lattice sc 8.4e-4
region inner block 0 4.9 0 4.9 0 4.9
create_atoms 1 region inner
set type 1 diameter 8e-4 density 2600
region core sphere 2 2 2 1.2
set region core type 2
fix liq all property/atom d_liquid ghost yes
set type 2 d_liquid {liquid}
velocity all create 1e-6 4321 loop geom
neighbor 1e-4 bin
{pair_style}
{pair_coeff}
fix agg all {agglomerate}
compute surf all {contacts}
timestep 1e-7
fix nve all nve/sphere
thermo_style custom step f_CAPILLARY_BRIDGES[1] f_CAPILLARY_BRIDGES[8] f_agg[1] f_agg[10] c_surf[1] ke
thermo 10
run 40
"""

VALID = {
    "pair_style": "pair_style granular/capillary maxbridge 24",
    "pair_coeff": ("pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping "
                   "velocity capillary liquid water file liq.capillary volume 2e-11 decay 0.9 "
                   "lubrication 1e-3 4e-7"),
    "agglomerate": "agglomerate 10 drain yes",
    "contacts": "agglomerate/contacts agg scale 1.0",
    "liquid": "1e-10",
}
# the film-volume deck with migration: a bed torn apart by a random displacement between
# runs (many ruptures in one step, liquid migrating into surviving bridges, new bridges on
# contact), the tallies and the bridge counters on the thermo line
FILM_BASE = BASE.replace("set type 2 d_liquid {liquid}", "set group all d_liquid {liquid}").replace(
    """thermo 10
run 40
""", """thermo_modify lost ignore
thermo 10
run 20
displace_atoms all random 2e-4 2e-4 2e-4 {seed} units box
run 20
print "CAP film $(f_CAPILLARY_BRIDGES[4]) $(f_CAPILLARY_BRIDGES[5]) $(f_CAPILLARY_BRIDGES[8]:%.17g) $(f_CAPILLARY_BRIDGES[14]:%.17g) $(f_CAPILLARY_BRIDGES[15]:%.17g)"
""")
FILM_VALID = dict(VALID)
FILM_VALID.update({
    "pair_style": "pair_style granular/capillary maxbridge 24 formation contact initial yes tally yes",
    "pair_coeff": ("pair_coeff * * hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping "
                   "velocity capillary 0.073 0 model richefeu volume film 0.5 max 6e-11 "
                   "migration bridges 0.5 decay 0.9 lubrication 1e-3 4e-7"),
    "seed": "4321",
})
# valid variants of the film deck, each a case's starting point: every model (young-laplace
# takes a fixed volume and radii migration), radii migration, film without max, the
# pair_style keywords switched
FILM_VARIANTS = [
    {}, {"model richefeu": "model willett"}, {"model richefeu": "model rabinovich"},
    {"model richefeu": "model young-laplace", "volume film 0.5 max 6e-11": "volume 2e-11",
     "migration bridges 0.5": "migration radii"},
    {"migration bridges 0.5": "migration radii"},
    {"volume film 0.5 max 6e-11 migration bridges 0.5": "volume film 0.2"},
    {"migration bridges 0.5": "migration bridges 1"}, {"migration bridges 0.5": "migration bridges 0"},
    {"formation contact": "formation none"}, {"initial yes": "initial no"},
    {"tally yes": "tally no"},
]
LIQUIDS = "# name gamma eta theta\nwater 0.0728 1.002e-3 0\nglycerol 0.0634 1.41 0\n"


def mutate_words(rng, line, keep):
    """Mutate a command line (the first `keep` words stay): replace, delete, duplicate,
    swap or insert words."""
    w = line.split()
    for _ in range(rng.randint(1, 3)):
        op = rng.choice(["replace", "replace", "replace", "delete", "dup", "swap", "insert"])
        k = rng.randrange(keep, len(w)) if len(w) > keep else keep
        if op == "replace" and k < len(w):
            w[k] = rng.choice(WORDS)
        elif op == "delete" and k < len(w):
            del w[k]
        elif op == "dup" and k < len(w):
            w.insert(k, w[k])
        elif op == "swap" and len(w) > keep + 1:
            j = rng.randrange(keep, len(w))
            if k < len(w):
                w[k], w[j] = w[j], w[k]
        else:
            w.insert(min(k, len(w)), rng.choice(WORDS))
    return " ".join(x for x in w if x != "") if rng.random() < 0.9 else " ".join(w)


def make_film_case(rng):
    """A case of the film-volume deck: a valid variant, mutated (4 in 5) or not."""
    parts = dict(FILM_VALID)
    variant = rng.randrange(len(FILM_VARIANTS))
    for old, new in FILM_VARIANTS[variant].items():
        key = "pair_style" if old in parts["pair_style"] else "pair_coeff"
        assert old in parts[key], old
        parts[key] = parts[key].replace(old, new)
    what = f"film v{variant}"
    if rng.random() < 0.8:
        part = rng.choice(["pair_style", "pair_coeff", "pair_coeff", "pair_coeff", "liquid",
                           "seed"])
        what += " " + part
        if part in ("liquid", "seed"):
            parts[part] = rng.choice(WORDS)
        else:
            parts[part] = mutate_words(rng, parts[part], 1)
    return what, FILM_BASE.format(**parts), LIQUIDS


def make_case(rng):
    if rng.random() < 0.5:
        return make_film_case(rng)
    parts = dict(VALID)
    liquids = LIQUIDS
    what = rng.choice(["pair_style", "pair_coeff", "pair_coeff", "agglomerate", "contacts",
                       "liquid", "liquids"])
    if what == "pair_style":
        parts[what] = mutate_words(rng, parts[what], 1)
    elif what == "pair_coeff":
        parts[what] = mutate_words(rng, parts[what], 1)
    elif what in ("agglomerate", "contacts"):
        parts[what] = mutate_words(rng, parts[what], 1)
    elif what == "liquid":
        parts[what] = rng.choice(WORDS)
    else:
        lines = liquids.splitlines()
        k = rng.randrange(len(lines))
        lines[k] = mutate_words(rng, lines[k], 0)
        liquids = "\n".join(lines) + "\n"
    return what, BASE.format(**parts), liquids


def outcome(out, rc):
    """'error' (a clean ERROR line), 'finite' (a complete finite run) or a failure text."""
    lines = out.splitlines()
    if re.search(r"Segmentation|signal \d+|core dumped|terminate called|Abort", out):
        return "crash"
    err = [l for l in lines if l.startswith("ERROR")]
    if err:
        return "error"
    if rc != 0:
        return f"exit code {rc} without an ERROR line"
    # NaN or inf anywhere but in the echo of the input and LAMMPS's last-command lines
    for l in lines:
        if re.search(r"\bnan\b|\binf\b", l, re.I) and not l.startswith(("Last", "  Last")):
            return f"non-finite output: {l.strip()}"
    if "Total wall time" not in out:
        return "incomplete run without an ERROR line"
    return "finite"


def run_case(case):
    k, what, deck, liquids = case
    wd = tempfile.mkdtemp(prefix=f"capfuzz{k}-")
    with open(os.path.join(wd, "in.fuzz"), "w") as f:
        f.write(ct.header() + deck)
    with open(os.path.join(wd, "liq.capillary"), "w") as f:
        f.write(liquids)
    cmd = [ct.LMP, "-log", "none", "-in", "in.fuzz"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    try:
        p = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=TIMEOUT, env=env)
        res = outcome(p.stdout, p.returncode)
        tail = p.stdout[-1500:]
    except subprocess.TimeoutExpired as e:
        res, tail = f"hang (no end in {TIMEOUT:g} s)", str(e.stdout or "")[-1500:]
    return k, what, res, tail, wd


class Fuzz(unittest.TestCase):
    def test_random_decks(self):
        rng = random.Random(SEED)
        cases = [(k,) + make_case(rng) for k in range(CASES)]
        # the unmutated deck must run, or every case would just be an ERROR
        base = run_case((-1, "valid", BASE.format(**VALID), LIQUIDS))
        self.assertEqual(base[2], "finite", base[3])
        # and every valid variant of the film deck runs, with ruptures and formations
        for v, words in enumerate(FILM_VARIANTS):
            parts = dict(FILM_VALID)
            for old, new in words.items():
                key = "pair_style" if old in parts["pair_style"] else "pair_coeff"
                parts[key] = parts[key].replace(old, new)
            k, _, res, tail, _ = run_case((-2 - v, f"film v{v}", FILM_BASE.format(**parts), LIQUIDS))
            # film without max runs too: its bridges take the implicit cap (issue 33,
            # defect 1; before, this bed stopped with the film-reach ERROR)
            self.assertEqual(res, "finite", f"film variant {v}: {words}\n{tail}")
            film = [l.split()[2:] for l in tail.splitlines() if l.startswith("CAP film")]
            self.assertEqual(len(film), 1, tail)
            formed, ruptured = float(film[0][0]), float(film[0][1])
            self.assertGreater(formed, 0, f"variant {v}: no bridge")
            if "initial no" not in words.values():
                self.assertGreater(ruptured, 0, f"variant {v}: no rupture, migration untested")
        with ThreadPoolExecutor(max_workers=max(1, min(2, os.cpu_count() or 1))) as pool:
            results = list(pool.map(run_case, cases))
        counts = {}
        bad = []
        by_deck = {"study": {}, "film": {}}
        for k, what, res, tail, wd in results:
            key = res if res in ("error", "finite") else "FAILED"
            counts[key] = counts.get(key, 0) + 1
            d = by_deck["film" if what.startswith("film") else "study"]
            d[key] = d.get(key, 0) + 1
            if key == "FAILED":
                bad.append(f"case {k} ({what}): {res} in {wd}\n{tail}")
        print(f"\nfuzz: {CASES} cases, seed {SEED}: {counts.get('error', 0)} clean ERROR, "
              f"{counts.get('finite', 0)} finite runs, {counts.get('FAILED', 0)} failed")
        for name, d in by_deck.items():
            print(f"fuzz: {name} deck: {d.get('error', 0)} clean ERROR, "
                  f"{d.get('finite', 0)} finite runs, {d.get('FAILED', 0)} failed")
        self.assertGreater(counts.get("finite", 0), 0, "no mutated deck ran: the mutations "
                           "are too coarse to say anything")
        self.assertEqual(bad, [], "\n\n".join(bad[:5]))


if __name__ == "__main__":
    unittest.main()
