"""Facts about the sources that a compiler does not check.

- An explicit template instantiation definition (``template struct X<...>;``) in a header
  is compiled into every translation unit that includes it; two such units in one link
  break the one-definition rule (issue 23, defect 5: the 2021 accessors of PairGranular's
  private members sat in capillary_lammps_compat.h, included by three units).
- Every unit of the bridge engine opens with the comment that says what it owns and which
  other units it may call (the layout of issue 23)."""
import glob
import os
import re
import unittest

SRC = os.path.join(os.environ.get("CAPILLARY_SOURCE",
                                  os.path.join(os.path.dirname(__file__), "..", "..")),
                   "src", "PAIR_CAPILLARY")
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


if __name__ == "__main__":
    unittest.main()
