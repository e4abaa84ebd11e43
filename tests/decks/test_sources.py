"""Facts about the sources that a compiler does not check.

- An explicit template instantiation definition (``template struct X<...>;``) in a header
  is compiled into every translation unit that includes it; two such units in one link
  break the one-definition rule (issue 23, defect 5: the 2021 accessors of PairGranular's
  private members sat in capillary_lammps_compat.h, included by three units).
- Every unit of the bridge engine opens with the comment that says what it owns and which
  other units it may call (the layout of issue 23).
- The scripts build on every core: GNU nproc honours OMP_NUM_THREADS, which the run
  scripts set to 1, and tools/run/run-demo.sh built LAMMPS with -j 1 (issue 33, defect 6)."""
import glob
import os
import re
import shutil
import subprocess
import tempfile
import unittest

SRC = os.path.join(os.environ.get("CAPILLARY_SOURCE",
                                  os.path.join(os.path.dirname(__file__), "..", "..")),
                   "src", "PAIR_CAPILLARY")
ROOT = os.path.join(SRC, "..", "..")
INSTANTIATION = re.compile(r"^\s*template\s+(struct|class)\s+\w+\s*<", re.M)
UNITS = ["input", "laws", "reach", "links", "candidates", "protocol", "removal"]


class Sources(unittest.TestCase):

    def test_no_explicit_instantiation_in_headers(self):
        headers = glob.glob(os.path.join(SRC, "*.h"))
        self.assertGreater(len(headers), 10)
        for h in headers:
            with open(h) as f:
                text = f.read()
            self.assertIsNone(INSTANTIATION.search(text),
                              f"{os.path.basename(h)}: explicit instantiation in a header")
        # the pattern does see what it is meant for
        self.assertIsNotNone(INSTANTIATION.search(
            "template struct Expose<NormalModelTag, &LAMMPS_NS::PairGranular::normal_model>;"))
        self.assertIsNone(INSTANTIATION.search("template <class T> struct Expose {"))

    def test_units_say_what_they_own_and_call(self):
        for u in UNITS:
            with open(os.path.join(SRC, f"capillary_{u}.h")) as f:
                head = f.read().split("#ifndef")[0]
            self.assertIn(f'unit "', head, f"capillary_{u}.h names no unit")
            self.assertRegex(head, r"Owns|owns", f"capillary_{u}.h: what it owns")
            self.assertRegex(head, r"Calls", f"capillary_{u}.h: whom it calls")
            self.assertRegex(head, r"Called by", f"capillary_{u}.h: who calls it")


# a core count that OMP_NUM_THREADS cuts down: nproc with OMP_NUM_THREADS or
# OMP_THREAD_LIMIT left in the environment
BARE_NPROC = re.compile(r"(?<![-\w])nproc\b")
SAFE_NPROC = "env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc"


def scripts():
    """Every shell script and Python file of tools/, bench/, .ci/ and tests/."""
    out = []
    for d in ("tools", "bench", ".ci", "tests"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, d)):
            for f in files:
                path = os.path.join(dirpath, f)
                if f.endswith((".sh", ".py")) or (d == ".ci" and "." not in f):
                    out.append(path)
    return out


class Scripts(unittest.TestCase):

    def test_cores_are_counted_without_omp_num_threads(self):
        found = []
        for path in scripts():
            if os.path.abspath(path) == os.path.abspath(__file__):
                continue
            with open(path) as f:
                for n, line in enumerate(f, 1):
                    code = line.split("#")[0]
                    if BARE_NPROC.search(code.replace(SAFE_NPROC, "")):
                        found.append(f"{os.path.relpath(path, ROOT)}:{n}: {line.strip()}")
        self.assertGreater(len(scripts()), 20)
        self.assertEqual(found, [], "nproc honours OMP_NUM_THREADS; count cores with "
                         "capillary_cores (tools/lammps/lammps-env.sh)")
        # the pattern sees what it is meant for
        self.assertIsNotNone(BARE_NPROC.search('cmake --build b -j "$(nproc)"'))
        self.assertIsNone(BARE_NPROC.search('cmake --build b -j "$(capillary_cores)"'))
        self.assertIsNone(BARE_NPROC.search("nprocs=2"))

    def test_demo_builds_on_every_core(self):
        # tools/run/run-demo.sh and tools/lammps/build.sh as they are, in a copy of the tree whose
        # LAMMPS set-up is a stand-in (no LAMMPS is built) and whose cmake records its
        # arguments; the demo runs with OMP_NUM_THREADS=1 in its environment, as a user's
        # shell for MPI runs may have it.  The plugin build must get -j <all cores>.  (On
        # one core this cannot tell; the count is that of the cores this process may use.)
        cores = len(os.sched_getaffinity(0))
        tmp = tempfile.mkdtemp(prefix="capscripts-")
        try:
            tools = os.path.join(tmp, "tree", "tools")
            for sub, f in (("run", "run-demo.sh"), ("lammps", "build.sh"),
                           ("lammps", "lammps-env.sh")):
                os.makedirs(os.path.join(tools, sub), exist_ok=True)
                shutil.copy(os.path.join(ROOT, "tools", sub, f), os.path.join(tools, sub))
            cache, fake = os.path.join(tmp, "cache"), os.path.join(tmp, "bin")
            os.makedirs(cache)
            os.makedirs(fake)
            with open(os.path.join(tools, "lammps", "setup-lammps.sh"), "w") as f:
                f.write(f"cat > {cache}/lammps-2026.env <<EOF\nLAMMPS_SOURCE_DIR=/nonexistent\n"
                        "LAMMPS_VERSION_STRING=test\nLMP=/bin/false\nEOF\n")
            with open(os.path.join(fake, "cmake"), "w") as f:
                f.write("#!/bin/sh\necho \"$@\" >> \"$CAP_CMAKE_LOG\"\n"
                        "if [ \"$1\" = --build ]; then touch \"$2/capillaryplugin.so\"; fi\n")
            os.chmod(os.path.join(fake, "cmake"), 0o755)
            log = os.path.join(tmp, "cmake.log")
            env = dict(os.environ, OMP_NUM_THREADS="1", CAPILLARY_CACHE=cache,
                       LAMMPS_VERSION="2026", CAP_CMAKE_LOG=log,
                       PATH=fake + os.pathsep + os.environ["PATH"])
            # the demo stops at its first LAMMPS run (/bin/false): only the build is looked at
            subprocess.run(["bash", os.path.join(tools, "run", "run-demo.sh")], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=120)
            with open(log) as f:
                builds = [l.split() for l in f if l.startswith("--build")]
            self.assertEqual(len(builds), 1, "the demo did not build the plugin")
            self.assertIn("-j", builds[0])
            self.assertEqual(int(builds[0][builds[0].index("-j") + 1]), cores)
        finally:
            shutil.rmtree(tmp)


if __name__ == "__main__":
    unittest.main()
