"""Runs one test module for ctest and turns skips into a status ctest can show.

    python3 run_module.py test_scene

`python3 -m unittest` exits 0 when tests skip, so ctest would report a module whose tests
did not run as passed.  Here:

- a failure or error (or an expected failure that passed) exits 1;
- a module in which any test skipped exits SKIP_RC, which tests/CMakeLists.txt gives ctest
  as SKIP_RETURN_CODE: ctest reports the module as skipped, not passed;
- with CAPILLARY_REQUIRE=1 (set by .ci/run) a skip is a failure unless
  tests/expected-skips.txt lists it for this LAMMPS version, or CAPILLARY_EXPECT_SKIP (test
  ids separated by spaces, for a part the caller chose not to build) names it; a listed
  skip that did not happen is a failure too (the list must stay true);
- otherwise 0.

Expected failures (unittest.expectedFailure: a known bug, named in a comment at the
test) count as passes, and are listed at the end of the output.

The module's temporary folders (tempfile.mkdtemp, the tests' working directories) go into
one folder of its own, removed when every test passed and kept, with its path printed,
when one did not (or when CAPILLARY_KEEP=1), so that repeated runs do not fill /tmp.
"""
import os
import shutil
import sys
import tempfile
import unittest

SKIP_RC = 77
HERE = os.path.dirname(os.path.abspath(__file__))
EXPECTED = os.path.join(HERE, "..", "expected-skips.txt")


def expected_skips(path=EXPECTED):
    """{LAMMPS year: {test id: reason}} from the list."""
    out = {}
    with open(path) as f:
        for line in f:
            w = line.split(None, 2)
            if not w or w[0].startswith("#"):
                continue
            out.setdefault(int(w[0]), {})[w[1]] = w[2].strip() if len(w) > 2 else ""
    return out


def lammps_year():
    import captest
    return captest.LAMMPS_YEAR


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    module = argv[1]
    sys.path.insert(0, HERE)
    # Python's own temporary folders only: the children (LAMMPS, mpirun) keep TMPDIR, as
    # Open MPI puts its sockets there and a long path would break them
    work = tempfile.mkdtemp(prefix=f"captest-{module}-")
    tempfile.tempdir = work
    suite = unittest.defaultTestLoader.loadTestsFromName(module)
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    tempfile.tempdir = None
    if result.wasSuccessful() and os.environ.get("CAPILLARY_KEEP", "") in ("", "0"):
        shutil.rmtree(work, ignore_errors=True)
    else:
        print(f"the test files are kept in {work}")
    sys.stdout.flush()
    for test, _ in result.expectedFailures:
        print(f"EXPECTED FAILURE (a known bug, see the test's comment): {test.id()}")
    if not result.wasSuccessful():
        return 1
    skipped = {t.id(): reason for t, reason in result.skipped}
    require = os.environ.get("CAPILLARY_REQUIRE", "") not in ("", "0")
    if require:
        year = lammps_year()
        listed = dict(expected_skips().get(year, {}))
        for tid in os.environ.get("CAPILLARY_EXPECT_SKIP", "").split():
            listed[tid] = "not built in this run (CAPILLARY_EXPECT_SKIP)"
        listed = {k: v for k, v in listed.items() if k.split(".")[0] == module}
        bad = False
        for tid, reason in sorted(skipped.items()):
            if tid in listed:
                print(f"SKIPPED (expected on LAMMPS {year}: {listed[tid]}): {tid}")
            else:
                print(f"FAILED: {tid} skipped ({reason}), and tests/expected-skips.txt does "
                      f"not list it for LAMMPS {year} (CAPILLARY_REQUIRE is set)")
                bad = True
        for tid in sorted(set(listed) - set(skipped)):
            print(f"FAILED: tests/expected-skips.txt lists {tid} as a skip on LAMMPS {year}, "
                  f"but it ran: take it off the list")
            bad = True
        if bad:
            return 1
    else:
        for tid, reason in sorted(skipped.items()):
            print(f"SKIPPED ({reason}): {tid}")
    return SKIP_RC if skipped else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
