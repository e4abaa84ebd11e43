"""The same example deck through the plugin and through a LAMMPS with CAPILLARY
compiled in (tools/lammps/build-compiled-in.sh) gives the same result."""
import os
import shutil
import subprocess
import tempfile
import unittest

import captest as ct

SRC = os.environ.get("CAPILLARY_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
LMP_IN = os.environ.get("CAPILLARY_COMPILED_IN_LMP", "")


def run_example(lmp, args):
    wd = tempfile.mkdtemp(prefix="capex-")
    ex = os.path.join(SRC, "examples", "two-particle")
    run_dir = os.path.join(wd, "examples", "two-particle")
    os.makedirs(run_dir)
    shutil.copy(os.path.join(ex, "in.bridge"), run_dir)
    shutil.copytree(os.path.join(SRC, "potentials"), os.path.join(wd, "potentials"))
    p = subprocess.run([lmp, "-in", "in.bridge"] + args, cwd=run_dir,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if p.returncode != 0 or "ERROR" in p.stdout:
        raise AssertionError(p.stdout[-3000:])
    with open(os.path.join(run_dir, "bridge.dat")) as f:
        return [l for l in f if not l.startswith("#")], p.stdout


class CompiledIn(unittest.TestCase):
    @unittest.skipUnless(LMP_IN, "no compiled-in LAMMPS given (CAPILLARY_COMPILED_IN_LMP)")
    def test_same_result(self):
        a, out_a = run_example(ct.LMP, ["-var", "plugin", ct.PLUGIN])
        b, out_b = run_example(LMP_IN, ["-var", "load", "0"])
        self.assertIn("Loading plugin", out_a)
        self.assertNotIn("Loading plugin", out_b)
        self.assertGreater(len(a), 100)
        self.assertEqual(a, b)


if __name__ == "__main__":
    unittest.main()
