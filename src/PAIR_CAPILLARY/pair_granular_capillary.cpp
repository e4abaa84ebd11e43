/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   pair_style granular/capillary -- see doc/pair_granular_capillary.rst
------------------------------------------------------------------------- */

#include "pair_granular_capillary.h"

#include "capillary_lammps_compat.h"
#include "capillary_law.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairGranularCapillary::PairGranularCapillary(LAMMPS *lmp) : PairGranular(lmp)
{
  // three more single() outputs: capillary force, lubrication force, bridge volume,
  // after those of pair granular (their number is final only in init_style())
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];
  engine = new BridgeEngine(lmp, this, "granular/capillary");
}

PairGranularCapillary::~PairGranularCapillary()
{
  delete engine;
}

/* ----------------------------------------------------------------------
   pair_style granular/capillary [cutoff] [maxbridge N] [formation contact|none]
   [initial yes|no]
------------------------------------------------------------------------- */

void PairGranularCapillary::settings(int narg, char **arg)
{
  std::vector<char *> pass;
  cutoff_arg.clear();
  int iarg = 0;
  while (iarg < narg) {
    if (engine->settings_keyword(narg, arg, iarg)) continue;
    char *end = nullptr;
    const double c = strtod(arg[iarg], &end);
    if (end == arg[iarg] || *end != '\0')
      error->all(FLERR, "pair_style granular/capillary: cutoff '{}' is not a number, nor a "
                 "keyword of this pair_style (maxbridge N, formation contact|none, initial "
                 "yes|no, tally yes|no); the contact model (hooke, hertz/material, ...) and the "
                 "liquid words (capillary, model, volume, ...) go on pair_coeff", arg[iarg]);
    if (!(c > 0.0) || !std::isfinite(c))
      error->all(FLERR, "Illegal pair_style granular/capillary command: cutoff {} must be "
                 "positive", arg[iarg]);
    if (!pass.empty())
      error->all(FLERR, "Illegal pair_style granular/capillary command: unknown argument {}",
                 arg[iarg]);
    cutoff_arg = arg[iarg];
    pass.push_back(arg[iarg]);
    iarg++;
  }
  PairGranular::settings((int) pass.size(), pass.data());
}

/* ----------------------------------------------------------------------
   pair_coeff I J <pair granular words> <liquid words>: the engine takes the
   liquid words, pair granular the rest
------------------------------------------------------------------------- */

void PairGranularCapillary::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for pair_coeff granular/capillary: too few");
  if (!allocated) allocate();
  std::vector<char *> contact = engine->coeff(narg, arg);
  if (contact.size() < 3)
    error->all(FLERR, "pair_coeff granular/capillary: missing the granular contact model "
               "(e.g. hooke kn damp ...)");
  // LAMMPS's tableting model needs its fix granular/mdr, which accepts pair_style
  // granular itself and no other style: say so here instead of at the fix's set-up
  // (issue 33, defect 5)
  for (size_t k = 2; k < contact.size(); k++)
    if (strcmp(contact[k], "mdr") == 0)
      error->all(FLERR, "pair_coeff granular/capillary: normal model mdr is not supported: "
                 "LAMMPS's mdr model needs fix granular/mdr, which works with pair_style "
                 "granular alone. Use pair_style granular for mdr tableting (dry), or another "
                 "normal model (hertz/material, dmt, jkr) with the liquid");
  PairGranular::coeff((int) contact.size(), contact.data());
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::init_style()
{
  // pair granular may size its own single() outputs here (sub-model extras since
  // 2023): ours follow them
  engine->check_atom_style();
  single_extra = sv_base;
  PairGranular::init_style();
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];
  engine->init_style(maxrad_dynamic, maxrad_frozen, use_history);
}

double PairGranularCapillary::init_one(int i, int j)
{
  const double cutoff = PairGranular::init_one(i, j);
  engine->init_one(i, j, cutoff, cutoff_arg);
  return cutoff;
}

/* ----------------------------------------------------------------------
   start of a run, after every type pair (mixed ones too) is initialised:
   the time-step warning reads the contact model as LAMMPS parsed it (hooke
   with velocity-type damping: a linear spring-dashpot, constant coefficient)
------------------------------------------------------------------------- */

void PairGranularCapillary::setup()
{
  PairGranular::setup();
  engine->stability_warning([this](int i, int j, double meff) {
    const CapillaryCompat::Contact c = CapillaryCompat::granular_contact(this, i, j);
    if (!c.hooke) return (double) HUGE_VAL;
    double gamma = -1.0;
    if (c.damping == "velocity") gamma = c.damp;
    else if (c.damping == "mass_velocity") gamma = c.damp * meff;
    else if (c.damping == "none") gamma = 0.0;
    return gamma >= 0.0 ? Capillary::critical_step_contact(c.kn, gamma, meff) : HUGE_VAL;
  });
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::compute(int eflag, int vflag)
{
  PairGranular::compute(eflag, vflag);
  // pair granular sets its contact flags for every pair of the list at every step when
  // it keeps history (and no special bonds skip pairs)
  int **touch = (use_history && fix_history && !atom->molecular) ? fix_history->firstflag : nullptr;
  engine->compute(list, touch);
}

/* ----------------------------------------------------------------------
   single(): contact force of pair granular plus the bridge terms, if a
   bridge links i and j; svector[sv_base + 0..2] = capillary, lubrication,
   volume (sv_base = 12 with the contact models of pair granular that have no
   extra outputs: pair/local p13 p14 p15)
------------------------------------------------------------------------- */

double PairGranularCapillary::single(int i, int j, int itype, int jtype, double rsq,
                                     double factor_coul, double factor_lj, double &fforce)
{
  PairGranular::single(i, j, itype, jtype, rsq, factor_coul, factor_lj, fforce);
  engine->single(i, j, rsq, fforce, &svector[sv_base]);
  return 0.0;
}

/* ---------------------------------------------------------------------- */

// PairGranular::read_restart() of 29Sep2021 restores the coefficients but not its
// history flags nor the global cutoff, so a restarted pair granular loses its
// tangential history.  Instead of its restart data we store our settings and every
// pair_coeff command, and replay them on read_restart(): the restarted pair is
// then set up exactly as the original one was.

void PairGranularCapillary::write_restart_settings(FILE *fp)
{
  engine->write_settings(fp);
  int n = (int) cutoff_arg.size();
  fwrite(&n, sizeof(int), 1, fp);
  if (n) fwrite(cutoff_arg.data(), 1, n, fp);
}

void PairGranularCapillary::read_restart_settings(FILE *fp)
{
  engine->read_settings(fp);
  int n = 0;
  if (comm->me == 0) utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  std::vector<char> s(n + 1, '\0');
  if (comm->me == 0 && n) utils::sfread(FLERR, s.data(), 1, n, fp, nullptr, error);
  MPI_Bcast(s.data(), n + 1, MPI_CHAR, 0, world);
  cutoff_arg = s.data();
  std::vector<char *> pass;
  if (n) pass.push_back(s.data());
  PairGranular::settings((int) pass.size(), pass.data());
}

void PairGranularCapillary::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  engine->write_coeff_history(fp);
}

void PairGranularCapillary::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  engine->replay_coeff_history(fp, [this](int narg, char **arg) { coeff(narg, arg); });
}

/* ---------------------------------------------------------------------- */

double PairGranularCapillary::memory_usage()
{
  return PairGranular::memory_usage() + engine->memory_usage();
}
