"""Bad-input deck tests: every malformed or out-of-range argument of
pair_style / pair_coeff granular/capillary, and every missing prerequisite of
the style, must stop LAMMPS with a clean ERROR whose message names the bad
argument or the problem.  One positive test checks that a named liquid from
potentials/liquids.capillary gives the same force as its numbers given
explicitly."""
import os
import re
import subprocess
import tempfile
import unittest

import captest as ct

HERE = os.path.dirname(os.path.abspath(__file__))
LIQUIDS = os.path.normpath(os.path.join(HERE, "..", "..", "potentials", "liquids.capillary"))

R1, R2 = 4e-4, 5e-4
V = 2e-11
CONTACT = "hooke 1e6 0.8 tangential linear_history 8e5 1.0 0.3 damping velocity"


def deck(liquid=f"capillary 0.073 0 volume {V}", style="", atom_style="sphere", comm_vel=True,
         prop=True, liq=(1e-10, 1e-10), gap=None, extra="run 0\n"):
    """Two atoms at a gap inside the rupture distance; every ingredient can be
    left out or replaced to make the deck wrong in exactly one way."""
    if gap is None:
        gap = 0.2 * ct.d_rupt(V, 0.0)
    x1, x2 = -R1 - gap / 2, R2 + gap / 2
    sphere = atom_style == "sphere"
    lines = [ct.header().rstrip("\n"),
             "units si",
             f"atom_style {atom_style}",
             "atom_modify map array",
             "boundary f f f"]
    if comm_vel:
        lines.append("comm_modify vel yes")
    lines += ["region box block -0.01 0.01 -0.005 0.005 -0.005 0.005",
              "create_box 1 box",
              f"create_atoms 1 single {x1:.17g} 0 0",
              f"create_atoms 1 single {x2:.17g} 0 0"]
    if sphere:
        lines += [f"set atom 1 diameter {2*R1:.17g} density 2600",
                  f"set atom 2 diameter {2*R2:.17g} density 2600"]
    else:
        lines.append("mass 1 1e-6")
    if prop:
        lines += ["fix liq all property/atom d_liquid ghost yes",
                  f"set atom 1 d_liquid {liq[0]:.17g}",
                  f"set atom 2 d_liquid {liq[1]:.17g}"]
    lines += ["neighbor 1e-3 bin",
              f"pair_style granular/capillary {style}".rstrip(),
              f"pair_coeff * * {CONTACT} {liquid}".rstrip(),
              "timestep 1e-7"]
    return "\n".join(l for l in lines if l) + "\n" + extra


def error_text(out):
    """The ERROR lines only (the echoed input and 'Last command:' repeat the
    bad arguments, so a fragment must be looked for in the message itself)."""
    return "\n".join(l for l in out.splitlines() if "ERROR" in l)


def run_error_nan(deck_text, extra_files=None):
    """ct.run(expect_error=True) counts any 'nan' in the output as a crash, but a
    deck that passes nan must echo it and the ERROR must quote it.  Same run and
    same checks, except that 'nan' is allowed in the echoed input, the ERROR
    line and LAMMPS's 'Last command:' line, and nowhere else."""
    wd = tempfile.mkdtemp(prefix="captest-")
    with open(os.path.join(wd, "in.test"), "w") as f:
        f.write(deck_text)
    for name, text in (extra_files or {}).items():
        with open(os.path.join(wd, name), "w") as f:
            f.write(text)
    cmd = [ct.LMP, "-log", "log.lammps", "-echo", "screen", "-in", "in.test"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=600, env=env)
    out = p.stdout
    if "ERROR" not in out:
        raise AssertionError(f"expected an ERROR, got rc={p.returncode}:\n{out[-3000:]}")
    if p.returncode < 0 or re.search(r"Segmentation|signal \d+|core dumped|terminate called",
                                     out, re.I):
        raise AssertionError(f"crash instead of a clean ERROR (rc={p.returncode}):\n{out[-3000:]}")
    echoed = set(l.strip() for l in deck_text.splitlines())
    for l in out.splitlines():
        if re.search(r"nan\b", l, re.I) and not ("ERROR" in l or l.startswith("Last command:")
                                                 or l.startswith("Last input line:")
                                                 or l.strip() in echoed):
            raise AssertionError(f"'nan' outside the echo and the ERROR: {l!r}\n{out[-3000:]}")
    return out


def read_liquids(path):
    """name -> (gamma_s, eta, theta_deg), parsed as the file's header describes."""
    table = {}
    with open(path) as f:
        for line in f:
            w = line.split("#")[0].split()
            if len(w) >= 4:
                table[w[0]] = (float(w[1]), float(w[2]), float(w[3]))
    return table


class ErrorCase(unittest.TestCase):
    def check(self, deck_text, *fragments, extra_files=None, nan=False):
        if nan:
            out = run_error_nan(deck_text, extra_files=extra_files)
        else:
            out, _ = ct.run(deck_text, expect_error=True, extra_files=extra_files)
        msg = error_text(out)
        self.assertIn("ERROR", msg)
        for frag in fragments:
            self.assertIn(frag, msg, f"ERROR message lacks {frag!r}:\n{out[-2000:]}")
        return msg


class NumberErrors(ErrorCase):
    def test_malformed_number(self):
        self.check(deck(f"capillary 0.07x 0 volume {V}"),
                   "pair_coeff granular/capillary: surface tension '0.07x' is not a number")

    def test_malformed_volume(self):
        self.check(deck("capillary 0.073 0 volume 2e-11q"),
                   "pair_coeff granular/capillary: bridge volume '2e-11q' is not a number")

    def test_negative_surface_tension(self):
        self.check(deck(f"capillary -0.07 0 volume {V}"), "surface tension -0.07", ">= 0")

    def test_nan_surface_tension(self):
        self.check(deck(f"capillary nan 0 volume {V}"), "surface tension nan", "must be finite",
                   nan=True)

    def test_inf_contact_angle(self):
        self.check(deck(f"capillary 0.073 inf volume {V}"), "contact angle inf", "must be finite")

    def test_overflow_surface_tension(self):
        # 1e400 overflows to +inf; the message quotes the argument as given
        self.check(deck(f"capillary 1e400 0 volume {V}"), "surface tension 1e400",
                   "must be finite")

    def test_overflow_volume(self):
        self.check(deck("capillary 0.073 0 volume 1e400"), "bridge volume 1e400",
                   "must be finite")

    def test_nan_viscosity(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication nan 4e-7"),
                   "viscosity nan", "must be finite", nan=True)

    def test_overflow_viscosity(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication 1e400 4e-7"),
                   "viscosity 1e400", "must be finite")

    def test_theta_90(self):
        self.check(deck(f"capillary 0.073 90 volume {V}"), "contact angle 90", "[0, 90)")

    def test_theta_negative(self):
        self.check(deck(f"capillary 0.073 -5 volume {V}"), "contact angle -5", "[0, 90)")

    def test_negative_volume(self):
        self.check(deck("capillary 0.073 0 volume -2e-11"), "bridge volume -2e-11", "> 0")

    def test_zero_volume(self):
        self.check(deck("capillary 0.073 0 volume 0"), "bridge volume 0 ", "> 0")

    def test_delta0_zero(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication 1e-3 0"),
                   "asperity length delta0 0 ", "> 0")

    def test_delta0_negative(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication 1e-3 -4e-7"),
                   "asperity length delta0 -4e-0", "> 0")

    def test_negative_viscosity(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication -1e-3 4e-7"),
                   "viscosity -0.001", ">= 0")


class KeywordErrors(ErrorCase):
    def test_missing_volume(self):
        self.check(deck("capillary 0.073 0"), "need the bridge volume", "volume V_b")

    def test_volume_without_capillary(self):
        self.check(deck(f"volume {V}"), "'volume' given without", "capillary")

    def test_lubrication_without_capillary(self):
        # the natural mistake: a wet deck with the capillary keyword forgotten;
        # the message must say that lubrication needs capillary
        for liquid in (f"volume {V} lubrication 1e-3 4e-7", "lubrication 1e-3 4e-7"):
            with self.subTest(liquid=liquid):
                self.check(deck(liquid), "lubrication acts only through bridges")

    def test_capillary_missing_values(self):
        self.check(deck("capillary 0.07"), "keyword capillary needs")

    def test_volume_missing_value(self):
        self.check(deck("capillary 0.073 0 volume"), "keyword volume needs")

    def test_unknown_model(self):
        self.check(deck(f"capillary 0.073 0 volume {V} model nosuchlaw"),
                   "unknown capillary model nosuchlaw", "willett")

    def test_mdr_stops_at_pair_coeff(self):
        # LAMMPS's tableting model needs fix granular/mdr, which takes pair_style granular
        # alone (issue 33, defect 5): our pair_coeff says so, on every LAMMPS version
        mdr = "mdr 5e6 0.4 1.9e5 2 0.5 0.5 damping mdr 1 tangential linear_nohistory 1 0.7"
        self.check(deck().replace(CONTACT, mdr), "pair_coeff granular/capillary",
                   "normal model mdr is not supported", "fix granular/mdr",
                   "Use pair_style granular for mdr")

    def test_model_missing_name(self):
        self.check(deck(f"capillary 0.073 0 volume {V} model"), "keyword model needs")

    def test_model_without_capillary(self):
        self.check(deck("model willett"), "'model' given without")

    def test_lubrication_missing_value(self):
        self.check(deck(f"capillary 0.073 0 volume {V} lubrication 1e-3"),
                   "keyword lubrication needs")


class LiquidFileErrors(ErrorCase):
    def test_unknown_liquid(self):
        self.check(deck(f"capillary liquid nosuch file {LIQUIDS} volume {V}"),
                   "liquid nosuch not found", LIQUIDS)

    def test_missing_liquid_file(self):
        path = "/nonexistent-capillary-dir/no_such_liquids.capillary"
        self.check(deck(f"capillary liquid water file {path} volume {V}"),
                   "cannot find liquid file", path)

    def test_malformed_value_in_liquid_file(self):
        # extra case: a malformed field in a liquid file must be an ERROR naming
        # the field, neither an uncaught std::stod exception ('abc') nor a silent
        # partial read ('0.0728x' taken as 0.0728)
        for field in ("abc", "0.0728x"):
            with self.subTest(field=field):
                self.check(deck(f"capillary liquid badliq file bad.capillary volume {V}"),
                           field, extra_files={"bad.capillary": f"badliq {field} 1e-3 0\n"})

    def test_nan_in_liquid_file(self):
        # extra case: 'nan' parses as a number, so the finiteness check must catch it
        self.check(deck(f"capillary liquid badliq file bad.capillary volume {V}"),
                   "malformed number 'nan'", nan=True,
                   extra_files={"bad.capillary": "badliq nan 1e-3 0\n"})

    def test_overflow_in_liquid_file(self):
        # found by the fuzz suite: std::stod threw on an overflow, killing LAMMPS
        # without an ERROR line
        for field in ("1e400", "-1e400"):
            with self.subTest(field=field):
                self.check(deck(f"capillary liquid badliq file bad.capillary volume {V}"),
                           f"malformed number '{field}'",
                           extra_files={"bad.capillary": f"badliq 0.07 {field} 0\n"})


class SetupErrors(ErrorCase):
    def test_missing_d_liquid(self):
        self.check(deck(prop=False), "d_liquid", "fix ID all property/atom d_liquid")

    def test_atom_style_atomic(self):
        self.check(deck(atom_style="atomic"), "requires atom_style sphere")

    def test_missing_comm_vel(self):
        self.check(deck(comm_vel=False), "ghost velocities", "comm_modify vel yes")

    def test_maxbridge_zero(self):
        self.check(deck(style="maxbridge 0"), "maxbridge 0", "between 1 and 1000")

    def test_maxbridge_missing_value(self):
        self.check(deck(style="maxbridge"), "maxbridge needs a value")

    def test_bad_pair_style_argument(self):
        self.check(deck(style="foo"), "pair_style granular/capillary: cutoff 'foo' is not a number")

    def test_negative_cutoff(self):
        self.check(deck(style="-1e-3"), "cutoff -1e-3", "must be positive")

    def test_two_cutoffs(self):
        self.check(deck(style="1e-3 2e-3"), "unknown argument 2e-3")

    def test_negative_d_liquid(self):
        self.check(deck(liq=(-1e-10, 1e-10)), "invalid d_liquid", "atom 1")


class NamedLiquid(ct.DeckTest):
    def test_water_from_file(self):
        gamma, _, theta = read_liquids(LIQUIDS)["water"]
        probe = 'print "CAP f $(fx[1]:%.17g) $(fx[2]:%.17g) $(f_CAPILLARY_BRIDGES[1])"\n'
        extra = "run 0\n" + probe
        named, _ = ct.run(deck(f"capillary liquid water file {LIQUIDS} volume {V}", extra=extra))
        explicit, _ = ct.run(deck(f"capillary {gamma!r} {theta!r} volume {V}", extra=extra))
        self.assertNotIn("ERROR", named)
        f_named, f_explicit = ct.values(named, "f"), ct.values(explicit, "f")
        self.assertEqual(len(f_named), 1)
        self.assertEqual(len(f_explicit), 1)
        self.assertEqual(f_named[0][2], 1.0, "no bridge formed")
        self.assertEqual(f_explicit[0][2], 1.0, "no bridge formed")
        self.assertNotEqual(f_named[0][0], 0.0)
        self.assertRel(f_named[0][0], f_explicit[0][0], 1e-12, "fx[1] named vs explicit")
        # and both are the model's capillary force for these numbers
        gap = 0.2 * ct.d_rupt(V, 0.0)
        self.assertRel(f_explicit[0][0], ct.cap_force(gap, gamma, theta, V, R1, R2), 1e-9)



class HelpfulErrors(ErrorCase):
    """Words of another code's syntax get an ERROR that lists what is valid (issue 36)."""

    def test_liggghts_model_word_on_pair_style(self):
        # LIGGGHTS: pair_style gran model hooke/stiffness tangential history ...
        self.check(deck(style="model hooke/stiffness"),
                   "cutoff 'model' is not a number",
                   "maxbridge N, formation contact|none, initial yes|no, tally yes|no",
                   "go on pair_coeff")

    def test_word_on_gran_hooke_history_capillary(self):
        text = deck().replace("pair_style granular/capillary",
                              "pair_style gran/hooke/history/capillary 1e6 NULL 0 NULL 0.3 1 "
                              "model hooke/stiffness")
        text = text.replace(f"pair_coeff * * {CONTACT}", "pair_coeff * *")
        self.check(text, "'model' is neither a number", "limit_damping, maxbridge N")


def warnings(out, fragment):
    return [l for l in out.splitlines() if l.startswith("WARNING") and fragment in l]


class Warnings(ct.DeckTest):
    """WARNINGs for a likely slip, each given once (issue 36)."""

    def test_tallies_read_without_tally_yes(self):
        thermo = ("thermo_style custom step f_CAPILLARY_BRIDGES[14] f_CAPILLARY_BRIDGES[15]\n"
                  "thermo 5\nrun 10\nrun 10\n")
        out, _ = ct.run(deck(extra=thermo))
        self.assertEqual(len(warnings(out, "tally yes")), 1, out[-3000:])
        self.assertIn("f_CAPILLARY_BRIDGES[14]", warnings(out, "tally yes")[0])
        out, _ = ct.run(deck(style="tally yes", extra=thermo))
        self.assertEqual(warnings(out, "tally yes"), [])
        # 'tally yes' on a deck with no capillary pair: 0 because nothing is tallied, not
        # because the tallies are off, so no WARNING says to give 'tally yes'
        out, _ = ct.run(deck(liquid="", style="tally yes", extra=thermo))
        self.assertEqual(warnings(out, "tally yes"), [])
        # the other outputs do not warn
        out, _ = ct.run(deck(extra="thermo_style custom step f_CAPILLARY_BRIDGES[1]\nrun 10\n"))
        self.assertEqual(warnings(out, "tally yes"), [])

    def test_d_liquid_larger_than_the_particle(self):
        # a LIGGGHTS surfaceLiquidContentInitial (per cent) typed into d_liquid: atom 2
        # (radius 5e-4 m, 5.2e-10 m^3) is given 5 m^3
        out, _ = ct.run(deck(liq=(1e-10, 5.0), extra="run 10\nrun 10\n"))
        w = warnings(out, "absolute volume")
        self.assertEqual(len(w), 1, out[-3000:])
        self.assertIn("atom 2 has d_liquid 5", w[0])
        self.assertIn("c/100 x 4/3 pi r^3", w[0])
        # with film volumes the reach follows the films and stops the run: the WARNING
        # comes first
        out, _ = ct.run(deck(liquid="capillary 0.073 0 volume film 0.05", liq=(5.0, 5.0)),
                        expect_error=True)
        lines = out.splitlines()
        w = [k for k, l in enumerate(lines) if l.startswith("WARNING") and "absolute volume" in l]
        e = [k for k, l in enumerate(lines) if l.startswith("ERROR")]
        self.assertEqual(len(w), 1)
        self.assertIn("atom 1 has d_liquid 5", lines[w[0]])
        self.assertLess(w[0], e[0])
        out, _ = ct.run(deck(extra="run 10\n"))
        self.assertEqual(warnings(out, "absolute volume"), [])


if __name__ == "__main__":
    unittest.main()
