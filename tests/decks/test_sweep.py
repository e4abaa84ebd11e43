"""The sweep drivers on the tiny scene: the partition deck with 2 partitions (one
point each), the same deck serially with one partition (two points in its loop,
through 'clear'), and the points file for job schedulers; each point leaves its
log and series, and the analysis makes one result row per point."""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import captest as ct

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENE = os.path.join(SRC, "examples", "agglomerate-shear")
SWEEP = os.path.join(SRC, "tools", "analysis", "sweep.py")


def lmp_cmd(nprocs, *args):
    cmd = [ct.LMP] + list(args)
    if nprocs > 1:
        cmd = [ct.MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs)] + cmd
    return cmd


def plugin_vars():
    return ["-var", "load", "0"] if ct.NO_PLUGIN else ["-var", "plugin", ct.PLUGIN]


class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.wd = tempfile.mkdtemp(prefix="captest-sweep-")
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for deck in ("in.bed", "in.walls", "in.probe"):
            p = subprocess.run(lmp_cmd(1, "-in", deck, "-var", "size", "tiny", "-var", "out", cls.wd,
                                       "-log", os.path.join(cls.wd, f"log.{deck}"), *plugin_vars()),
                               cwd=SCENE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               env=env, timeout=600)
            if p.returncode != 0:
                raise RuntimeError(f"{deck} failed:\n{p.stdout[-3000:]}")
        cls.env = env

    def points(self, name, n_I=2, n_xi=1):
        d = os.path.join(self.wd, name)
        Is = ",".join(["0.1", "0.15"][:n_I])
        xis = ",".join(["2", "4"][:n_xi])
        out = subprocess.run([sys.executable, SWEEP, "points", d, "--I", Is, "--xi", xis,
                              "--strain", "0.3", "--bed", os.path.join(self.wd, "agg.restart"),
                              "--extra", "-var size tiny -var images 0 -var Mevery 200"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(out.returncode, 0, out.stdout)
        return d

    def sweep_deck(self, d, nparts):
        args = ["-in", "in.sweep", "-var", "points", d, "-var", "size", "tiny", "-var", "images", "0",
                "-var", "Mevery", "200", "-log", os.path.join(d, "log.sweep"), *plugin_vars()]
        if nparts > 1:
            args = [f"-partition", f"{nparts}x1", "-plog", os.path.join(d, "log.part"),
                    "-pscreen", os.path.join(d, "screen.part")] + args
        p = subprocess.run(lmp_cmd(nparts, *args), cwd=SCENE, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, env=self.env, timeout=900)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])

    def analyse(self, d, n):
        p = subprocess.run([sys.executable, SWEEP, "analyse", d, "--nboot", "2"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(p.returncode, 0, p.stdout)
        with open(os.path.join(d, "results", "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), n)
        for r, name in zip(rows, sorted(r["name"] for r in rows)):
            self.assertEqual(r["name"], name)
            self.assertTrue(os.path.exists(os.path.join(d, name, "log.lammps")))
            # the I the deck drives (v/h); r["I"] is at the shear rate measured at the
            # agglomerate's height, which the flow sets (tools/analysis/shear_rate.py)
            self.assertGreater(float(r["I_nominal"]), 0.05)
            self.assertGreater(float(r["strain"]), 0.25)
        return rows

    def test_partitions(self):
        d = self.points("part")
        self.sweep_deck(d, 2)
        rows = self.analyse(d, 2)
        # each point ran at its own target: the nominal I differ by the factor asked (0.15 / 0.1)
        i = sorted(float(r["I_nominal"]) for r in rows)
        self.assertAlmostEqual(i[1] / i[0], 1.5, delta=0.1)

    def test_serial_single_partition(self):
        d = self.points("serial", n_I=1, n_xi=2)
        self.sweep_deck(d, 1)
        rows = self.analyse(d, 2)
        xi = sorted(float(r["xi"]) for r in rows)
        self.assertAlmostEqual(xi[1] / xi[0], 2.0, delta=1e-6)

    def test_points_file_for_schedulers(self):
        d = self.points("jobs", n_I=1, n_xi=1)
        p = subprocess.run(["bash", os.path.join(SRC, "tools", "run", "run-point.sh"), d, "1"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           env=self.tool_env())
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        self.analyse(d, 1)

    def tool_env(self, **env):
        """The environment of tools/run/run-point.sh and run-sweep.sh: the tested LAMMPS and plugin."""
        return dict(self.env, CAPILLARY_LMP=ct.LMP, CAPILLARY_PLUGIN=ct.PLUGIN, **env)

    def run_point(self, d, line=1, **env):
        return subprocess.run(["bash", os.path.join(SRC, "tools", "run", "run-point.sh"), d, str(line)],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env=self.tool_env(**env))

    def test_runner(self):
        """tools/run/run-sweep.sh with 2 workers runs each point once, compresses its series and
        writes its wall seconds to done; with COMMIT=1 each finished point is one commit of
        its own files only (a file staged beforehand stays staged, outside them); started
        again, it runs nothing."""
        d = self.points("runner", n_I=2)
        git = lambda *a: subprocess.run(["git", "-C", d, *a], stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, text=True)
        self.assertEqual(git("init", "-q").returncode, 0)
        git("config", "user.email", "test@example.org"); git("config", "user.name", "test")
        git("add", "points.txt"); git("commit", "-qm", "points")
        with open(os.path.join(d, "notes.txt"), "w") as f:
            f.write("staged, not a point's\n")
        git("add", "notes.txt")
        env = self.tool_env(COMMIT="1")
        runner = ["bash", os.path.join(SRC, "tools", "run", "run-sweep.sh"), d, "2"]
        p = subprocess.run(runner, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        self.assertIn("run-sweep: 0 of 2 points not finished", p.stdout, p.stdout[-3000:])
        for name in ("p1", "p2"):
            self.assertEqual(p.stdout.count(f"run-sweep: {name} done in "), 1, p.stdout)
            with open(os.path.join(d, name, "done")) as f:
                self.assertGreaterEqual(int(f.read()), 0)
            self.assertTrue(os.path.exists(os.path.join(d, name, "series.dat.gz")))
            self.assertFalse(os.path.exists(os.path.join(d, name, "series.dat")))
        log = git("log", "--format=@@%s", "--name-only").stdout
        commits = [[l for l in c.split("\n") if l] for c in log.split("@@")[1:]]
        points = {c[0].split(": ")[1].split()[0]: sorted(c[1:]) for c in commits if "done in" in c[0]}
        self.assertEqual(points, {n: [f"{n}/done", f"{n}/profile.dat", f"{n}/series.dat.gz"]
                                  for n in ("p1", "p2")}, log)
        self.assertEqual(git("diff", "--cached", "--name-only").stdout.split(), ["notes.txt"])
        head = git("rev-parse", "HEAD").stdout
        again = subprocess.run(runner, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self.assertEqual(again.returncode, 0, again.stdout)
        self.assertNotIn("done in", again.stdout)
        self.assertEqual(git("rev-parse", "HEAD").stdout, head)

    def test_stop_and_continue(self):
        """A point stopped after MAXSTEPS (a batch limit) whose newest checkpoint was cut
        short (killed while writing) continues from the newest complete one; the joined
        outputs have every sample of the uninterrupted run once, the same up to the
        checkpoint; the counters and the clock go on from the checkpoint, not from zero."""
        import numpy as np
        ref, d = self.points("uninterrupted", n_I=1), self.points("stopped", n_I=1)
        # the same checkpoints in both: LAMMPS re-neighbours on the steps it writes one
        p = self.run_point(ref, CHECKPOINT="3000")
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        p = self.run_point(d, CHECKPOINT="3000", MAXSTEPS="8000")
        self.assertEqual(p.returncode, 3, p.stdout[-3000:])
        out = os.path.join(d, "p1")
        import re
        stop = int(re.search(r"stopped at step (\d+) of", p.stdout).group(1))
        def text(path):
            with open(path) as f:
                return f.read()
        log = text(os.path.join(out, "log.lammps"))
        nfreq = int(re.search(r"^fix\s+prof flow ave/chunk 10 \d+ (\d+)", log, re.M).group(1))
        # stops and checkpoints fall on whole profile windows
        every = nfreq * math.ceil(3000 / nfreq)
        self.assertEqual(stop, nfreq * math.ceil(8000 / nfreq))
        resume = every * (stop // every)
        self.assertLess(resume, stop)
        for f in ("a", "b", "c"):
            self.assertTrue(os.path.isfile(os.path.join(out, f"checkpoint.{f}.restart")), f)
        # a checkpoint cut short while it was written: the continuation must skip it
        c = os.path.join(out, "checkpoint.c.restart")
        with open(c, "r+b") as f:
            f.truncate(os.path.getsize(c) // 2)
        p = self.run_point(d, CHECKPOINT="3000")
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        self.assertIn(f"continues from step {resume}", p.stdout)
        self.assertIn(f"series.dat: {(stop - resume) // 200} records after the restart step replaced by",
                      p.stdout)
        left = [f for f in os.listdir(out) if f.startswith(("checkpoint", "resume", "series.", "profile.", "scene."))
                and f not in ("series.dat", "profile.dat", "scene.dump")]
        self.assertEqual(left, [])
        self.assertTrue(os.path.isfile(os.path.join(out, f"log.{resume}.lammps")))

        def series(path):
            with open(path) as f:
                names = [l for l in f if l.startswith("# TimeStep")][0][1:].split()
            return {n: c for n, c in zip(names, np.loadtxt(path, comments="#", ndmin=2).T)}
        a, b = series(os.path.join(ref, "p1", "series.dat")), series(os.path.join(out, "series.dat"))
        np.testing.assert_array_equal(a["TimeStep"], b["TimeStep"])
        upto = a["TimeStep"] <= resume
        for k in a:
            np.testing.assert_array_equal(a[k][upto], b[k][upto], err_msg=k)
        for k in ("v_Nwet0", "v_B0"):
            self.assertEqual(len(set(b[k])), 1, k)
        # bridges now = formed - ruptured - drained, all cumulative over both parts
        np.testing.assert_array_equal(b["v_nbr"], b["v_nform"] - b["v_nrupt"] - b["v_ndrain"])
        self.assertTrue((np.diff(b["v_nform"]) >= 0).all() and (np.diff(b["v_nrupt"]) >= 0).all())
        v = float([l.split()[-1] for l in text(os.path.join(out, "shear.vars")).splitlines()
                   if l.startswith("variable v equal")][0])
        dt = 7e-7
        np.testing.assert_allclose(b["v_strain_now"] * b["v_h"] / v, b["TimeStep"] * dt, rtol=1e-4, atol=1e-12)

        def blocks(path):
            return [int(l.split()[0]) for l in text(path).splitlines()
                    if l.strip() and not l.startswith("#") and len(l.split()) == 3]
        self.assertEqual(blocks(os.path.join(ref, "p1", "profile.dat")), blocks(os.path.join(out, "profile.dat")))
        frames = lambda f: text(f).splitlines().count("ITEM: TIMESTEP")
        self.assertEqual(frames(os.path.join(ref, "p1", "scene.dump")), frames(os.path.join(out, "scene.dump")))

    def test_deck_edited_while_running(self):
        """LAMMPS reads its input a line at a time while it runs: a point runs a private copy
        of the decks, so that a deck edited while the point runs changes nothing in it.  The
        scripts and decks are copied to a folder of the test's own, whose in.shear signals
        (a file) and waits 3 s before its shear run; meanwhile a line is appended to that
        in.shear.  Read from the file being edited, the line would be run after the deck's
        last line."""
        tree = os.path.join(self.wd, "tree")
        shutil.copytree(os.path.join(SRC, "tools"), os.path.join(tree, "tools"),
                        ignore=shutil.ignore_patterns("__pycache__"))
        scene = os.path.join(tree, "examples", "agglomerate-shear")
        os.makedirs(scene)
        for f in os.listdir(SCENE):
            if f.startswith("in.") or f.endswith(".in"):
                shutil.copy(os.path.join(SCENE, f), scene)
        deck = os.path.join(scene, "in.shear")
        with open(deck) as f:
            text = f.read()
        run = "\nrun             ${nrun}\n"
        self.assertEqual(text.count(run), 1, "in.shear's shear run line changed: update this test")
        with open(deck, "w") as f:
            f.write(text.replace(run, "\nshell touch ${out}/ready\nshell sleep 3" + run))
        d = self.points("edited", n_I=1)
        ready = os.path.join(d, "p1", "ready")
        p = subprocess.Popen(["bash", os.path.join(tree, "tools", "run", "run-point.sh"), d, "1"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             env=self.tool_env())
        import time
        t0 = time.time()
        while p.poll() is None and not os.path.exists(ready) and time.time() - t0 < 600:
            time.sleep(0.02)
        with open(deck, "a") as f:
            f.write('print "DECK EDITED WHILE RUNNING"\n')
        out = p.communicate(timeout=900)[0]
        self.assertTrue(os.path.exists(ready), "the point never reached its shear run: " + out[-2000:])
        self.assertEqual(p.returncode, 0, out[-3000:])
        with open(os.path.join(d, "p1", "log.lammps")) as f:
            log = f.read()
        self.assertIn("STAGE shear done", log)
        self.assertFalse("DECK EDITED WHILE RUNNING" in log,
                         "the point ran the line appended to its deck while it ran")
        self.assertFalse(os.path.exists(os.path.join(d, "p1", ".deck")), "a finished point keeps its copy")

    def test_stop_when_eroded(self):
        """-var stop_eroded F (in.shear) ends a point at the first analysis where M_e >= F,
        as a finished point: rc 0, no checkpoint left, and its series is the full run's,
        sample by sample, up to that analysis.  The scene: the tiny agglomerate at xi = 0.25,
        I = 0.15, which loses members within strain 3; F is the M_e of its first loss."""
        import re
        import numpy as np
        d = os.path.join(self.wd, "eroded")
        os.makedirs(d)
        common = (f"-var size tiny -var images 0 -var Mevery 200 -var I_target 0.15 "
                  f"-var gamma_s 0.0134 -var strain 3 -var bed {os.path.join(self.wd, 'agg.restart')}")

        def run(name, extra, line):
            with open(os.path.join(d, "points.txt"), "a") as f:
                f.write(f"{name} {common} {extra} -var out {name}\n")
            p = self.run_point(d, line, CHECKPOINT="20000")
            self.assertEqual(p.returncode, 0, p.stdout[-3000:])
            path = os.path.join(d, name, "series.dat")
            with open(path) as f:
                names = [l for l in f if l.startswith("# TimeStep")][0][1:].split()
            return {n: c for n, c in zip(names, np.loadtxt(path, comments="#", ndmin=2).T)}

        full = run("full", "", 1)
        lost = full["v_Me"][full["v_Me"] > 0]
        self.assertGreater(len(lost), 0, "the tiny agglomerate at xi = 0.25 lost no member: "
                                         "the test has no erosion to stop at")
        # half a member below the first loss (the series holds M_e to 6 digits only)
        n0 = float(full["v_Nwet0"][0])
        F = f"{(round(float(lost[0]) * n0) - 0.5) / n0:.12g}"
        cut = run("cut", f"-var stop_eroded {F}", 2)
        first = int(np.argmax(full["v_Me"] >= float(F)))
        self.assertEqual(full["v_Me"][first], lost[0])
        self.assertEqual(len(cut["TimeStep"]), first + 1)
        self.assertLess(first + 1, len(full["TimeStep"]))       # it did end early
        for k in full:
            np.testing.assert_array_equal(cut[k], full[k][:first + 1], err_msg=k)
        with open(os.path.join(d, "cut", "log.lammps")) as f:
            log = f.read()
        m = re.search(r"^STAGE shear ended at step (\d+) of (\d+): M_e = ", log, re.M)
        self.assertIsNotNone(m, log[-2000:])
        self.assertEqual(int(m.group(1)), int(cut["TimeStep"][-1]))
        # lines the deck prints (the echo of its commands holds the same words inside them)
        self.assertIsNotNone(re.search(r"^STAGE shear done", log, re.M))
        self.assertIsNone(re.search(r"^STAGE shear stopped", log, re.M))
        self.assertEqual([f for f in os.listdir(os.path.join(d, "cut")) if f.startswith("checkpoint")], [])


class FitWindow(unittest.TestCase):
    """fixed_time.py's window "before half eroded" on a synthetic run whose erosion grows
    linearly with strain, then saturates at 1 (eroded away within the run)."""

    def test_rate_before_saturation(self):
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import numpy as np
        import fixed_time
        strain = np.linspace(0.0, 40.0, 401)
        k = 0.05                                     # M_e per unit strain until M_e = 1
        me = np.minimum(1.0, k * strain)
        series = {"strain_now": strain, "Me": me}
        end = fixed_time.half_eroded(series)
        self.assertIsNotNone(end)
        self.assertLessEqual(k * end, 0.5)
        self.assertGreater(k * end, 0.5 - k * 0.1 - 1e-12)
        w = strain <= end
        slope_window = np.polyfit(strain[w], me[w], 1)[0]
        slope_whole = np.polyfit(strain, me, 1)[0]
        self.assertAlmostEqual(slope_window, k, delta=1e-9)
        self.assertLess(slope_whole, 0.6 * k)        # the whole-run slope measures T
        # never half eroded, or too early to fit: no window (the whole run)
        self.assertIsNone(fixed_time.half_eroded({"strain_now": strain, "Me": 0.4 * me}))
        self.assertIsNone(fixed_time.half_eroded({"strain_now": strain, "Me": np.ones(401)}))


class FixedTimeAnalysis(unittest.TestCase):
    """fixed_time.py end to end on a sweep made from one committed run of the fixed-time
    sweep: three realisations whose M curves are the run's scaled by known factors (so
    each K t_i scales by the factor), and a stiffness check (another k_n).  The pooled
    realisation scatter must be the factors' relative sd, the point's error must combine
    it with the slopes' own errors, the check must be compared with the soft run, and
    every table and figure must be written (without logs, as in a clone)."""

    FACTORS = (1.0, 1.2, 0.8, 1.1)
    STIFF = 1.3          # the check's M curves: the soft run's first second, scaled

    def test_realisations_and_checks(self):
        import gzip
        import json
        import numpy as np
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import fixed_time
        src = os.path.join(SCENE, "sweeps", "fixed-time", "p11")
        if not os.path.isfile(os.path.join(src, "series.dat.gz")):
            self.skipTest("the committed run p11 is not there")
        with gzip.open(os.path.join(src, "series.dat.gz"), "rt") as f:
            text = f.read().splitlines()
        head = [l for l in text if l.startswith("#")]
        names = head[-1][1:].split()
        data = np.loadtxt([l for l in text if not l.startswith("#")], ndmin=2)
        cols = [names.index(c) for c in ("v_Mg", "v_Mb", "v_Me")]
        d = tempfile.mkdtemp(prefix="captest-fixedtime-")
        self.addCleanup(shutil.rmtree, d)
        base = "-var I_target 0.005 -var gamma_s 0.02673803044 -var duration 3"
        lines = []
        runs = [(k, 1e5, f) for k, f in enumerate(self.FACTORS)] + [(0, 1e6, self.STIFF)]
        step = names.index("TimeStep")
        for n, (k, kn, f) in enumerate(runs, 1):
            name = f"p{n}"
            os.makedirs(os.path.join(d, name))
            x = data.copy()
            if kn != 1e5:
                # a check that lasts 1 s of the soft runs' 3 s (same time step here)
                x = x[x[:, step] * 1.8e-6 <= 1.0]
            x[:, cols] *= f
            with gzip.open(os.path.join(d, name, "series.dat.gz"), "wt") as g:
                g.write("\n".join(head) + "\n")
                np.savetxt(g, x, fmt="%.10g")
            shutil.copy(os.path.join(src, "profile.dat"), os.path.join(d, name))
            with open(os.path.join(d, name, "done"), "w") as g:
                g.write("1\n")
            lines.append(f"{name} {base if kn == 1e5 else base.replace('duration 3', 'duration 1')} "
                         f"-var kn {kn:g} -var dt 1.8e-6" + (f" -var perturb {k}" if k else ""))
        with open(os.path.join(d, "points.txt"), "w") as g:
            g.write("# test\n" + "\n".join(lines) + "\n")
        res = os.path.join(d, "results")
        fixed_time.main([d, "--results", res, "--nboot", "5"])
        with open(os.path.join(res, "fits.json")) as g:
            fits = json.load(g)
        rel = np.std(self.FACTORS, ddof=1) / np.mean(self.FACTORS)
        rows = fixed_time.runs(d)
        for proto, _, _ in fixed_time.PROTOCOLS:
            e = fits[proto]
            self.assertEqual(e["points"], 1)
            self.assertEqual(e["realisation_groups"], 1)
            for m in ("g", "b", "e"):
                self.assertAlmostEqual(e["scatter_rel"][m], rel, places=9, msg=(proto, m))
            scatter, _ = fixed_time.realisation_scatter(rows, proto)
            p = fixed_time.point_rows(rows, proto, 1e5, scatter)[0]
            own = [r for r in rows if r["protocol"] == proto and r["kn"] == 1e5]
            for m in ("g", "b", "e"):
                y = np.array([r[f"K{m}_ti"] for r in own])
                se = np.array([r[f"K{m}_ti_serr"] for r in own])
                self.assertAlmostEqual(p[f"K{m}_ti"], y.mean(), places=12)
                want = math.sqrt(np.mean(se ** 2) + (rel * y.mean()) ** 2) / 2.0
                self.assertAlmostEqual(p[f"K{m}_ti_err"], want, places=12)
        with open(os.path.join(res, "checks.md")) as g:
            chk = g.read()
        self.assertIn("| 1e+06 |", chk)
        self.assertNotIn("not run", chk)
        # the check against the soft run over the same first second: the ratio is the
        # scale factor in every protocol and mode (over the soft run's 3 s it would not be,
        # since M is not linear in time), within the scatter and both slopes' errors
        with open(os.path.join(res, "checks.json")) as g:
            checks = json.load(g)
        self.assertEqual(len(checks), len(fixed_time.PROTOCOLS) * 3)
        compared = 0
        for c in checks:
            self.assertEqual((c["name"], c["soft"]), ("p5", "p1"))
            self.assertAlmostEqual(c["window"], 1.0, delta=1.8e-6 * 1000)
            if c["K_soft"] <= 0:          # nothing eroded in the first second: no ratio
                self.assertTrue(math.isnan(c["ratio"]), c)
                continue
            compared += 1
            self.assertAlmostEqual(c["ratio"], self.STIFF, places=6, msg=c)
            want = self.STIFF * math.hypot(math.hypot(c["K_err"] / c["K"], rel),
                                           math.hypot(c["K_soft_err"] / c["K_soft"], rel))
            self.assertAlmostEqual(c["ratio_err"], want, places=9)
            self.assertAlmostEqual(c["Fn_ratio"], 1.0, places=9)
        self.assertGreaterEqual(compared, 2 * len(fixed_time.PROTOCOLS))
        whole = [r for r in rows if r["name"] == "p1" and r["protocol"] == "whole"][0]
        self.assertGreater(abs(checks[1]["K"] / whole["Kb_ti"] - self.STIFF), 0.01)
        for f in ("runs.csv", "fits.md", "observations.md", "rates_raw.png", "forces.png",
                  "profiles.png", "M_gb_lowest_I.png"):
            self.assertTrue(os.path.isfile(os.path.join(res, f)), f)
        self.assertFalse(os.path.exists(os.path.join(res, "runtime.md")))     # no logs


class ScatterModel(unittest.TestCase):
    """fixed_time.scatter_model: variances made of a known absolute floor and relative part
    must give both back; purely relative or purely absolute variances must give the other
    part zero (the clipped fit), and one group its relative sd."""

    def test_recovers_floor_and_relative_part(self):
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import fixed_time
        means = (0.01, 0.2, 0.5)
        for a, r in ((0.01, 0.1), (0.0, 0.07), (0.02, 0.0)):
            groups = [(m, a * a + (r * m) ** 2) for m in means]
            fa, fr = fixed_time.scatter_model(groups)
            self.assertAlmostEqual(fa, a, places=9, msg=(a, r))
            self.assertAlmostEqual(fr, r, places=9, msg=(a, r))
            self.assertAlmostEqual(fixed_time.run_sd((fa, fr), 0.3), math.hypot(a, r * 0.3), places=9)
        # a variance that falls with the mean is no relative scatter: the floor only
        fa, fr = fixed_time.scatter_model([(0.01, 4e-4), (0.5, 1e-4)])
        self.assertEqual(fr, 0.0)
        self.assertAlmostEqual(fa, math.sqrt(2.5e-4), places=12)
        fa, fr = fixed_time.scatter_model([(0.2, 0.02 ** 2)])
        self.assertEqual(fa, 0.0)
        self.assertAlmostEqual(fr, 0.1, places=12)
        self.assertTrue(all(map(math.isnan, fixed_time.scatter_model([]))))
        self.assertEqual(fixed_time.run_sd((math.nan, math.nan), 0.3), 0.0)


class RunTime(unittest.TestCase):
    """fixed_time.cost on synthetic logs: a point run at once is its timing line (core
    seconds = wall x CPU use); a point whose first part was killed without a timing line
    and whose continuation ran 40 % of the planned steps is the continuation's cost per
    step times the planned steps, marked estimated."""

    def write_log(self, path, planned, loop=None):
        with open(path, "w") as f:
            f.write("Loop time of 1e-06 on 1 procs for 0 steps with 100 atoms\n")
            f.write(f"STAGE shear: v = 0.01 m/s, {planned} steps for strain 2.9\n")
            if loop:
                wall, n = loop
                f.write(f"Loop time of {wall} on 1 procs for {n} steps with 100 atoms\n\n")
                f.write("80.0% CPU use with 1 MPI tasks x 1 OpenMP threads\n")

    def test_timed_and_estimated(self):
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import fixed_time
        d = tempfile.mkdtemp(prefix="captest-cost-")
        self.addCleanup(shutil.rmtree, d)
        for name in ("p1", "p2"):
            os.makedirs(os.path.join(d, name))
            with open(os.path.join(d, name, "done"), "w") as f:
                f.write("1\n")
        self.write_log(os.path.join(d, "p1", "log.lammps"), 1000, (10.0, 1000))
        self.write_log(os.path.join(d, "p2", "log.lammps"), 1000)             # killed
        self.write_log(os.path.join(d, "p2", "log.600.lammps"), 1000, (4.0, 400))
        with open(os.path.join(d, "points.txt"), "w") as f:
            f.write("p1 -var I_target 0.005 -var gamma_s 0.1\np2 -var I_target 0.02 -var gamma_s 0.1\n")
        c = dict(fixed_time.cost(d))
        self.assertFalse(c["p1"]["estimated"])
        self.assertAlmostEqual(c["p1"]["wall"], 10.0)
        self.assertAlmostEqual(c["p1"]["core_s"], 8.0)
        self.assertEqual(c["p1"]["steps"], 1000)
        self.assertTrue(c["p2"]["estimated"])
        self.assertAlmostEqual(c["p2"]["wall"], 10.0)
        self.assertAlmostEqual(c["p2"]["core_s"], 8.0)
        self.assertEqual(c["p2"]["steps"], 1000)
        self.assertIn("(est.)", fixed_time.cost_table(list(c.items()), 1e6))


class SizeEffect(unittest.TestCase):
    """size_effect.py on two committed runs of the fixed-time sweep: each ratio must be the
    ratio of the two runs' own K t_i (as fitted by agg_analysis), with the propagated
    relative errors of both slopes."""

    def test_ratio_of_the_fits(self):
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import agg_analysis
        import size_effect
        base = os.path.join(SCENE, "sweeps", "fixed-time")
        names = ("p03", "p11")
        if not all(os.path.isfile(os.path.join(base, n, "series.dat.gz")) for n in names):
            self.skipTest("the committed runs are not there")
        d = tempfile.mkdtemp(prefix="captest-size-")
        self.addCleanup(shutil.rmtree, d)
        lines = []
        for n in names:
            os.makedirs(os.path.join(d, n))
            for f in ("series.dat.gz", "profile.dat", "done"):
                shutil.copy(os.path.join(base, n, f), os.path.join(d, n))
            lines.append(f"{n} -var I_target 0.3 -var gamma_s 0.1")
        with open(os.path.join(d, "points.txt"), "w") as f:
            f.write("\n".join(lines) + "\n")
        size_effect.main([d])
        with open(os.path.join(d, "results", "size_effect.md")) as f:
            table = f.read()
        r0 = agg_analysis.analyse(os.path.join(d, names[0]), start=0.0)
        r1 = agg_analysis.analyse(os.path.join(d, names[1]), start=0.0)
        row = [l for l in table.splitlines() if l.startswith(f"| {names[1]} | whole |")][0]
        cells = [c.strip() for c in row.strip("|").split("|")][2:]
        for c, m in zip(cells, ("g", "b", "e")):
            q, e = (float(x) for x in c.split("±"))
            a, b = r1[f"K_{m}_ti"], r0[f"K_{m}_ti"]
            self.assertAlmostEqual(q, a.slope / b.slope, delta=0.006 * abs(a.slope / b.slope) + 0.005)
            want = abs(a.slope / b.slope) * math.hypot(a.slope_err / a.slope, b.slope_err / b.slope)
            self.assertAlmostEqual(e, want, delta=0.006 * want + 0.005)
        self.assertTrue(os.path.isfile(os.path.join(d, "results", "size_effect.png")))


class Readings(unittest.TestCase):
    """The readings of M_b and M_g in the analysis (agg_analysis.py): a series with the
    columns of every reading fits each with its own slope and uses the chosen one (default:
    initial bonds lost; --mb, --mg); a series written before the readings existed (the
    committed run p11) is read with M_b counted at every loss, the net loss from its bond
    counts and M_g with D0 from its l and D columns."""

    def setUp(self):
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import agg_analysis
        self.aa = agg_analysis
        self.addCleanup(setattr, agg_analysis, "MB", agg_analysis.MB)
        self.addCleanup(setattr, agg_analysis, "MG", agg_analysis.MG)

    def test_new_series(self):
        import numpy as np
        aa = self.aa
        d = tempfile.mkdtemp(prefix="captest-readings-")
        self.addCleanup(shutil.rmtree, d)
        n, gdot, h, v = 50, 4.0, 0.02, 0.08          # v / h = gdot
        t = np.linspace(0.0, 2.0, n)
        slopes = {"Mb_initial": 0.03, "Mb_every": 0.09, "Mb_net": 0.01, "Mg": 0.05, "Mg_D0": 0.07}
        cols = {"strain_now": gdot * t, "h": np.full(n, h), "davg": np.full(n, 1e-3),
                "gdot": np.full(n, gdot), "I": np.full(n, 0.01), "xi": np.full(n, 2.0),
                "Pavg": np.full(n, 140.0), "tauavg": np.full(n, 40.0), "vtop": np.full(n, v),
                "Fn": np.ones(n), "Ft": np.ones(n), "ncl": np.ones(n), "Me": 0.02 * t,
                "Nwet0": np.full(n, 300.0), "B0": np.full(n, 800.0), "Bnow": np.full(n, 700.0),
                "ell": np.full(n, 0.01), "Dagg": np.full(n, 0.009)}
        for k, a in slopes.items():
            cols[k] = a * t
        cols["Mb"] = cols["Mb_initial"]              # f_agg[8], the fix's default
        names = list(cols)
        with open(os.path.join(d, "series.dat"), "w") as f:
            f.write("# Time-averaged data\n# TimeStep " + " ".join("v_" + k for k in names) + "\n")
            for k in range(n):
                f.write(f"{k * 100} " + " ".join(repr(float(cols[c][k])) for c in names) + "\n")
        r = aa.analyse(d, start=0.0)
        self.assertEqual((r["mb_reading"], r["mg_reading"]), ("initial", "D"))
        for x in aa.MB_READINGS:
            self.assertAlmostEqual(r[f"K_b_{x}_ti"].slope, slopes[f"Mb_{x}"] / gdot, places=12)
        self.assertAlmostEqual(r["K_g_D0_ti"].slope, slopes["Mg_D0"] / gdot, places=12)
        self.assertAlmostEqual(r["K_g_D_ti"].slope, slopes["Mg"] / gdot, places=12)
        self.assertAlmostEqual(r["K_b_ti"].slope, slopes["Mb_initial"] / gdot, places=12)
        self.assertAlmostEqual(r["K_g_ti"].slope, slopes["Mg"] / gdot, places=12)
        # the command-line choice
        import argparse
        ap = argparse.ArgumentParser()
        aa.add_reading_options(ap)
        aa.set_readings(ap.parse_args(["--mb", "every", "--mg", "D0"]))
        r = aa.analyse(d, start=0.0)
        self.assertEqual((r["mb_reading"], r["mg_reading"]), ("every", "D0"))
        self.assertAlmostEqual(r["K_b_ti"].slope, slopes["Mb_every"] / gdot, places=12)
        self.assertAlmostEqual(r["K_g_ti"].slope, slopes["Mg_D0"] / gdot, places=12)
        self.assertIn("K_b t_i by reading of M_b: initial 0.0075", aa.summary_text(r))

    def test_older_series(self):
        import numpy as np
        aa = self.aa
        path = os.path.join(SCENE, "sweeps", "fixed-time", "p11", "series.dat")
        if not os.path.isfile(path + ".gz"):
            self.skipTest("the committed run p11 is not there")
        s = aa.read_series(path)
        self.assertNotIn("Mb_initial", s)
        self.assertEqual(aa.mb_used(s), "every")
        import gzip
        with gzip.open(path + ".gz", "rt") as f:
            names = [l for l in f if l.startswith("# TimeStep")][0][1:].split()
        raw = np.loadtxt(path + ".gz", comments="#", ndmin=2)
        col = {n: raw[:, k] for k, n in enumerate(names)}
        np.testing.assert_array_equal(s["Mb"], col["v_Mb"])
        np.testing.assert_array_equal(s["Mb_every"], col["v_Mb"])
        np.testing.assert_allclose(s["Mb_net"], (col["v_B0"] - col["v_Bnow"]) / col["v_B0"], rtol=1e-15)
        np.testing.assert_allclose(s["Mg_D0"], np.log(col["v_ell"] / col["v_Dagg"][0]), rtol=1e-12)
        # at the first analysis D = D0
        self.assertAlmostEqual(s["Mg_D0"][0], col["v_Mg"][0], delta=2e-5)
        r = aa.analyse(os.path.dirname(path), start=0.0, series=s)
        self.assertNotIn("K_b_initial_ti", r)
        self.assertEqual(r["K_b_ti"], r["K_b_every_ti"])


class RelativePaths(unittest.TestCase):
    """Points files hold paths relative to the sweep's folder, never absolute ones, so that
    a clone elsewhere reruns them; run-point.sh resolves them against that folder from any
    current directory."""

    def words(self, spec):
        return spec.split()

    def test_written_relative_and_resolved(self):
        root = tempfile.mkdtemp(prefix="captest-relpaths-")
        self.addCleanup(shutil.rmtree, root)
        os.makedirs(os.path.join(root, "beds"))
        os.makedirs(os.path.join(root, "elsewhere"))
        bed = os.path.join(root, "beds", "agg.restart")
        open(bed, "w").close()
        # written from the folder above, the bed and the sweep given relative to it
        p = subprocess.run([sys.executable, SWEEP, "points", os.path.join("runs", "s1"), "--I", "0.1,0.2",
                            "--xi", "2", "--strain", "0.3", "--bed", os.path.join("beds", "agg.restart")],
                           cwd=root, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(p.returncode, 0, p.stdout)
        d = os.path.join(root, "runs", "s1")
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import sweep
        pts = sweep.read_points(d)
        self.assertEqual(len(pts), 2)
        for name, spec in pts:
            w = self.words(spec)
            self.assertFalse([x for x in w if os.path.isabs(x)], spec)
            self.assertNotIn(root, spec)
            v = sweep.point_vars(spec)
            self.assertEqual(v["bed"], os.path.join("..", "..", "beds", "agg.restart"))
            self.assertEqual(v["out"], name)
            # in.sweep includes p<NN>.in with ${points} = the sweep's folder
            with open(os.path.join(d, f"{name}.in")) as f:
                inc = f.read()
            self.assertNotIn(root, inc)
            self.assertIn(f"variable bed index ${{points}}/{v['bed']}\n", inc)
            self.assertIn(f"variable out index ${{points}}/{name}\n", inc)
        # run-point.sh from another folder, the sweep given relative to it: a dry run
        for line, (name, _) in enumerate(pts, 1):
            p = subprocess.run(["bash", os.path.join(SRC, "tools", "run", "run-point.sh"),
                                os.path.join("..", "runs", "s1"), str(line)],
                               cwd=os.path.join(root, "elsewhere"), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, env=dict(os.environ, DRYRUN="1"))
            self.assertEqual(p.returncode, 0, p.stdout)
            w = p.stdout.split()
            got = {w[k + 1]: w[k + 2] for k in range(len(w) - 2) if w[k] == "-var"}
            self.assertTrue(os.path.isabs(got["bed"]) and os.path.isabs(got["out"]), p.stdout)
            self.assertEqual(os.path.realpath(got["bed"]), os.path.realpath(bed))
            self.assertEqual(os.path.realpath(got["out"]), os.path.realpath(os.path.join(d, name)))
            self.assertFalse(os.path.exists(os.path.join(d, name)), "a dry run made the output folder")

    def test_committed_sweeps(self):
        """The committed points files name their beds relative to their folders (each bed's
        checksum file is there: the bed itself is not committed) and their outputs as the
        point's own folder."""
        sys.path.insert(0, os.path.join(SRC, "tools", "analysis"))
        import sweep
        found = 0
        for sub in ("fixed-time", "size-effect", "collapse", "vbridge"):
            d = os.path.join(SCENE, "sweeps", sub)
            if not os.path.isfile(os.path.join(d, "points.txt")):
                continue
            for name, spec in sweep.read_points(d):
                found += 1
                self.assertFalse([x for x in spec.split() if os.path.isabs(x)], spec)
                v = sweep.point_vars(spec)
                self.assertEqual(v["out"], name)
                self.assertTrue(os.path.isfile(os.path.join(d, v["bed"] + ".md5")), (sub, name, v["bed"]))
                inc = os.path.join(d, f"{name}.in")
                if os.path.isfile(inc):
                    with open(inc) as f:
                        text = f.read()
                    self.assertIn(f"variable bed index ${{points}}/{v['bed']}\n", text)
                    self.assertIn(f"variable out index ${{points}}/{name}\n", text)
        if not found:
            self.skipTest("no committed sweep")


if __name__ == "__main__":
    unittest.main()
