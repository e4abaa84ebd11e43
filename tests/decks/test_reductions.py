"""How many MPI reductions the bridge store's outputs cost (issue 23, defect 6): a thermo
line that prints every element of f_CAPILLARY_BRIDGES used to make one MPI_Allreduce per
element (a dozen a step); now elements 1-11 and 13 share one per step, and element 12 (the
busiest rank's bytes, a maximum) one of its own.  Counted with a PMPI wrapper preloaded
into LAMMPS: the same deck with and without those thermo columns, the difference per
thermo step."""
import os
import shutil
import subprocess
import tempfile
import unittest

import captest as ct
import test_cloud as tc

WRAPPER = r"""
#include <mpi.h>
#include <stdio.h>
static long count = 0;
int MPI_Allreduce(const void *s, void *r, int n, MPI_Datatype t, MPI_Op o, MPI_Comm c)
{
  count++;
  return PMPI_Allreduce(s, r, n, t, o, c);
}
int MPI_Finalize(void)
{
  int me;
  PMPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) printf("PMPI allreduce %ld\n", count);
  return PMPI_Finalize();
}
"""
STEPS = 200


def build_wrapper():
    mpicc = shutil.which("mpicc")
    if not mpicc:
        return None
    d = tempfile.mkdtemp(prefix="pmpi-")
    with open(os.path.join(d, "w.c"), "w") as f:
        f.write(WRAPPER)
    lib = os.path.join(d, "libcount.so")
    subprocess.run([mpicc, "-shared", "-fPIC", "-o", lib, os.path.join(d, "w.c")], check=True)
    return lib


class StoreOutputReductions(ct.DeckTest):

    def count(self, lib, columns):
        body = (f"thermo_style custom step {columns}\nthermo 1\nrun {STEPS}\n")
        deck = tc.cloud(body=body)
        env = dict(os.environ, LD_PRELOAD=lib)
        wd = tempfile.mkdtemp(prefix="captest-")
        with open(os.path.join(wd, "cloud.data"), "w") as f:
            f.write(tc.cloud_data())
        with open(os.path.join(wd, "in.test"), "w") as f:
            f.write(deck)
        p = subprocess.run([ct.MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", "2",
                            "-x", "LD_PRELOAD", ct.LMP, "-in", "in.test", "-log", "none"],
                           cwd=wd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:])
        line = [l for l in p.stdout.splitlines() if l.startswith("PMPI allreduce")]
        self.assertTrue(line, p.stdout[-2000:])
        return int(line[0].split()[2])

    def test_one_reduction_per_step_for_all_elements(self):
        lib = build_wrapper()
        if lib is None:
            self.skipTest("no mpicc to build the PMPI wrapper")
        base = self.count(lib, "")
        most = " ".join(f"f_CAPILLARY_BRIDGES[{k}]" for k in (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13))
        every = most + " f_CAPILLARY_BRIDGES[12]"
        per_most = (self.count(lib, most) - base) / (STEPS + 1)
        per_every = (self.count(lib, every) - base) / (STEPS + 1)
        # thermo evaluates at every step and at set-up; a reduction per element would
        # give 12 and 13
        self.assertLessEqual(per_most, 1.0 + 1e-9)
        self.assertLessEqual(per_every, 2.0 + 1e-9)
        self.assertGreaterEqual(per_most, 1.0 - 1e-9, "the wrapper counted nothing: vacuous")


if __name__ == "__main__":
    unittest.main()
