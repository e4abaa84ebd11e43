"""run_module.py (ctest's runner of a deck test module): the temporary folders a module's
tests make go into one folder, removed when the tests pass and kept, path printed, when
one fails.  A module of one test, which makes a folder with tempfile.mkdtemp and writes
its path to a file, is run both ways."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))

FAKE = '''import os, tempfile, unittest
class T(unittest.TestCase):
    def test_makes_a_folder(self):
        d = tempfile.mkdtemp()
        with open(os.path.join(d, "f"), "w") as f:
            f.write("x")
        with open(os.environ["WHERE"], "w") as f:
            f.write(d)
        self.assertEqual(os.environ["PASS"], "1")
'''


class TempFolders(unittest.TestCase):
    def run_fake(self, passes):
        d = tempfile.mkdtemp(prefix="captest-runmodule-")
        self.addCleanup(subprocess.run, ["rm", "-rf", d])
        with open(os.path.join(d, "fake_module.py"), "w") as f:
            f.write(FAKE)
        where = os.path.join(d, "where")
        env = dict(os.environ, PYTHONPATH=d, WHERE=where, PASS="1" if passes else "0")
        env.pop("CAPILLARY_KEEP", None)
        env.pop("CAPILLARY_REQUIRE", None)
        p = subprocess.run([sys.executable, os.path.join(HERE, "run_module.py"), "fake_module"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        with open(where) as f:
            made = f.read()
        return p, made

    def test_removed_when_passed(self):
        p, made = self.run_fake(True)
        self.assertEqual(p.returncode, 0, p.stdout)
        self.assertIn("captest-fake_module-", made)
        self.assertFalse(os.path.exists(os.path.dirname(made)), p.stdout)

    def test_kept_when_failed(self):
        p, made = self.run_fake(False)
        self.assertEqual(p.returncode, 1, p.stdout)
        work = os.path.dirname(made)
        self.assertTrue(os.path.exists(os.path.join(made, "f")), p.stdout)
        self.assertIn(f"the test files are kept in {work}", p.stdout)
        subprocess.run(["rm", "-rf", work])


if __name__ == "__main__":
    unittest.main()
