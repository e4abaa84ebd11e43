/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   pair_style gran/hooke/history/capillary -- see
   doc/pair_gran_hooke_history_capillary.rst
------------------------------------------------------------------------- */

#include "pair_gran_hooke_history_capillary.h"

#include "capillary_law.h"

#include "atom.h"
#include "comm.h"
#include "fix_neigh_history.h"
#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

static const char STYLE[] = "gran/hooke/history/capillary";

/* ---------------------------------------------------------------------- */

PairGranHookeHistoryCapillary::PairGranHookeHistoryCapillary(LAMMPS *lmp) :
    PairGranHookeHistory(lmp)
{
  // three more single() outputs after the parent's: capillary force, lubrication
  // force, bridge volume
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];
  engine = new BridgeEngine(lmp, this, STYLE);
}

PairGranHookeHistoryCapillary::~PairGranHookeHistoryCapillary()
{
  delete engine;
}

/* ----------------------------------------------------------------------
   pair_style gran/hooke/history/capillary Kn Kt gamma_n gamma_t xmu dampflag
   [limit_damping] [maxbridge N] [formation contact|none] [initial yes|no]
   [tally yes|no]
------------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::settings(int narg, char **arg)
{
  std::vector<char *> pass;
  int iarg = 0;
  while (iarg < narg) {
    if (engine->settings_keyword(narg, arg, iarg)) continue;
    if (strcmp(arg[iarg], "limit_damping") != 0 && strcmp(arg[iarg], "NULL") != 0 &&
        !utils::is_double(arg[iarg]))
      error->all(FLERR, "Illegal pair_style {} command: '{}' is neither a number (Kn Kt gamma_n "
                 "gamma_t xmu dampflag; Kt and gamma_t may be NULL) nor a keyword "
                 "(limit_damping, maxbridge N, formation contact|none, initial yes|no, tally "
                 "yes|no); the liquid words (capillary, model, volume, ...) go on pair_coeff",
                 STYLE, arg[iarg]);
    pass.push_back(arg[iarg++]);
  }
  if (pass.size() != 6 && pass.size() != 7)
    error->all(FLERR, "Illegal pair_style {} command: expected Kn Kt gamma_n gamma_t xmu "
               "dampflag [limit_damping] [maxbridge N] [formation contact|none] "
               "[initial yes|no] [tally yes|no], got {} value(s)", STYLE, pass.size());
  PairGranHookeHistory::settings((int) pass.size(), pass.data());
}

/* ----------------------------------------------------------------------
   pair_coeff I J <liquid words>: the contact is set by pair_style
------------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::coeff(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "Incorrect args for pair_coeff {}: too few", STYLE);
  if (!allocated) allocate();
  std::vector<char *> contact = engine->coeff(narg, arg);
  if (contact.size() > 2)
    error->all(FLERR, "pair_coeff {}: unknown keyword {} (the contact is set by pair_style; "
               "liquid keywords: capillary, model, volume, migration, decay, lubrication)", STYLE,
               contact[2]);
  PairGranHookeHistory::coeff((int) contact.size(), contact.data());
}

/* ---------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::init_style()
{
  engine->check_atom_style();
  PairGranHookeHistory::init_style();
  engine->init_style(maxrad_dynamic, maxrad_frozen, history);
}

double PairGranHookeHistoryCapillary::init_one(int i, int j)
{
  const double cutoff = PairGranHookeHistory::init_one(i, j);
  engine->init_one(i, j, cutoff, "");
  return cutoff;
}

/* ----------------------------------------------------------------------
   start of a run: the time-step warning.  The contact is a linear spring
   kn with a dashpot m_eff gamma_n (the damping of gran/hooke/history)
------------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::setup()
{
  PairGranHookeHistory::setup();
  engine->stability_warning([this](int, int, double meff) {
    return Capillary::critical_step_contact(kn, gamman * meff, meff);
  });
}

/* ---------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::compute(int eflag, int vflag)
{
  PairGranHookeHistory::compute(eflag, vflag);
  // gran/hooke/history sets its contact flags for every pair of the list at every step
  int **touch = (history && fix_history && !atom->molecular) ? fix_history->firstflag : nullptr;
  engine->compute(list, touch);
}

/* ----------------------------------------------------------------------
   single(): the parent's contact outputs, then svector[sv_base + 0..2] =
   capillary, lubrication, volume (pair/local p11 p12 p13)
------------------------------------------------------------------------- */

double PairGranHookeHistoryCapillary::single(int i, int j, int itype, int jtype, double rsq,
                                             double factor_coul, double factor_lj,
                                             double &fforce)
{
  PairGranHookeHistory::single(i, j, itype, jtype, rsq, factor_coul, factor_lj, fforce);
  engine->single(i, j, rsq, fforce, &svector[sv_base]);
  return 0.0;
}

/* ----------------------------------------------------------------------
   restart: the parent's settings and flags, then ours (maxbridge and every
   pair_coeff line, replayed on read)
------------------------------------------------------------------------- */

void PairGranHookeHistoryCapillary::write_restart(FILE *fp)
{
  PairGranHookeHistory::write_restart(fp);
  engine->write_settings(fp);
  engine->write_coeff_history(fp);
}

void PairGranHookeHistoryCapillary::read_restart(FILE *fp)
{
  PairGranHookeHistory::read_restart(fp);
  engine->read_settings(fp);
  engine->replay_coeff_history(fp, [this](int narg, char **arg) { coeff(narg, arg); });
}

/* ---------------------------------------------------------------------- */

double PairGranHookeHistoryCapillary::memory_usage()
{
  return PairGranHookeHistory::memory_usage() + engine->memory_usage();
}
