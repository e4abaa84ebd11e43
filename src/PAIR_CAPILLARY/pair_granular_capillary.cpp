/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   pair_style granular/capillary -- see doc/pair_granular_capillary.rst
------------------------------------------------------------------------- */

#include "pair_granular_capillary.h"

#include "capillary_lammps_compat.h"
#include "capillary_law.h"
#include "capillary_models.h"
#include "fix_capillary_bridge.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "math_const.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

using namespace LAMMPS_NS;

static const char FIXID[] = "CAPILLARY_BRIDGES";
static const int DEFAULT_MAXBRIDGE = 24;

namespace {
// one bridge event, ordered by the pair of IDs, so every rank processes the
// same events in the same order whatever the decomposition
struct Event {
  tagint lo, hi;
  double v, share_lo, share_hi, liq_lo, liq_hi;
  bool operator<(const Event &o) const { return lo < o.lo || (lo == o.lo && hi < o.hi); }
};
const int EVSIZE = 7;

void push_event(std::vector<double> &buf, tagint lo, tagint hi, double v, double slo, double shi,
                double llo, double lhi)
{
  buf.push_back((double) lo);
  buf.push_back((double) hi);
  buf.push_back(v);
  buf.push_back(slo);
  buf.push_back(shi);
  buf.push_back(llo);
  buf.push_back(lhi);
}

std::vector<Event> unpack_events(const std::vector<double> &buf)
{
  std::vector<Event> ev(buf.size() / EVSIZE);
  for (size_t k = 0; k < ev.size(); k++) {
    const double *b = &buf[k * EVSIZE];
    ev[k] = {(tagint) b[0], (tagint) b[1], b[2], b[3], b[4], b[5], b[6]};
  }
  return ev;
}

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
}    // namespace

/* ---------------------------------------------------------------------- */

PairGranularCapillary::PairGranularCapillary(LAMMPS *lmp) : PairGranular(lmp)
{
  // three more single() outputs: capillary force, lubrication force, bridge volume,
  // after those of pair granular (their number is final only in init_style())
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];

  cap_set = cap_on = lub_on = cap_model = yl_table = nullptr;
  gamma_s = theta = vbridge = cdecay = kap = drupt = eta = delta0 = nullptr;
  maxbridge = DEFAULT_MAXBRIDGE;
  liquid_index = -1;
  liquid_active = 0;
  need_setup = 1;
  map_stamp = -1;
  fix_final = 0;

  // the bridge store exists from now on, so that thermo_style and dump can name
  // its outputs before the first run; init_style() re-creates it once, which
  // applies maxbridge and picks up its state from a restart file
  modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, maxbridge));
  fixb = dynamic_cast<FixCapillaryBridge *>(modify->fix[modify->find_fix(FIXID)]);
}

/* ---------------------------------------------------------------------- */

PairGranularCapillary::~PairGranularCapillary()
{
  if (fixb && modify->find_fix(FIXID) >= 0) modify->delete_fix(FIXID);
  memory->destroy(cap_set);
  memory->destroy(cap_on);
  memory->destroy(lub_on);
  memory->destroy(cap_model);
  memory->destroy(yl_table);
  memory->destroy(gamma_s);
  memory->destroy(theta);
  memory->destroy(vbridge);
  memory->destroy(cdecay);
  memory->destroy(kap);
  memory->destroy(drupt);
  memory->destroy(eta);
  memory->destroy(delta0);
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::allocate_liquid()
{
  if (cap_set) return;
  const int n = atom->ntypes + 1;
  memory->create(cap_set, n, n, "pair:cap_set");
  memory->create(cap_on, n, n, "pair:cap_on");
  memory->create(lub_on, n, n, "pair:lub_on");
  memory->create(cap_model, n, n, "pair:cap_model");
  memory->create(yl_table, n, n, "pair:yl_table");
  memory->create(gamma_s, n, n, "pair:gamma_s");
  memory->create(theta, n, n, "pair:theta");
  memory->create(vbridge, n, n, "pair:vbridge");
  memory->create(cdecay, n, n, "pair:cdecay");
  memory->create(kap, n, n, "pair:kappa");
  memory->create(drupt, n, n, "pair:drupt");
  memory->create(eta, n, n, "pair:eta");
  memory->create(delta0, n, n, "pair:delta0");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      cap_set[i][j] = cap_on[i][j] = lub_on[i][j] = 0;
      cap_model[i][j] = MODEL_RICHEFEU;
      yl_table[i][j] = -1;
      gamma_s[i][j] = theta[i][j] = vbridge[i][j] = kap[i][j] = drupt[i][j] = 0.0;
      eta[i][j] = delta0[i][j] = 0.0;
      cdecay[i][j] = 0.9;
    }
}

/* ----------------------------------------------------------------------
   a number, the whole word, with the same ERROR on every LAMMPS version
   (utils::numeric of 2021 reads "1e" as 1, later ones word their own
   messages); inf and nan are returned for the caller to judge
------------------------------------------------------------------------- */

double PairGranularCapillary::strict_number(const char *s, const char *cmd, const char *what)
{
  char *end = nullptr;
  const double v = strtod(s, &end);
  if (end == s || *end != '\0')
    error->all(FLERR, "{}: {} '{}' is not a number", cmd, what, s);
  return v;
}

/* ----------------------------------------------------------------------
   pair_style granular/capillary [cutoff] [maxbridge N]
------------------------------------------------------------------------- */

void PairGranularCapillary::settings(int narg, char **arg)
{
  std::vector<char *> pass;
  cutoff_arg.clear();
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "maxbridge") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal pair_style granular/capillary command: maxbridge needs a value");
      maxbridge = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxbridge < 1 || maxbridge > 1000)
        error->all(FLERR, "Illegal pair_style granular/capillary command: maxbridge {} "
                   "must be between 1 and 1000", arg[iarg + 1]);
      iarg += 2;
    } else {
      const double c = strict_number(arg[iarg], "pair_style granular/capillary", "cutoff");
      if (!(c > 0.0) || !std::isfinite(c))
        error->all(FLERR, "Illegal pair_style granular/capillary command: cutoff {} "
                   "must be positive", arg[iarg]);
      if (!pass.empty())
        error->all(FLERR, "Illegal pair_style granular/capillary command: unknown argument {}",
                   arg[iarg]);
      cutoff_arg = arg[iarg];
      pass.push_back(arg[iarg]);
      iarg++;
    }
  }
  PairGranular::settings((int) pass.size(), pass.data());
}

/* ----------------------------------------------------------------------
   split pair_coeff args into the granular part (passed on to
   PairGranular::coeff) and the liquid keywords (parsed here)

   capillary gamma_s theta_deg | capillary liquid NAME [file F]
   volume V_b     decay c      lubrication eta delta0 | lubrication liquid NAME delta0
------------------------------------------------------------------------- */

void PairGranularCapillary::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for pair_coeff granular/capillary: too few");
  if (!allocated) allocate();
  allocate_liquid();

  const char *cmd = "pair_coeff granular/capillary";
  {
    std::string line;
    for (int k = 0; k < narg; k++) line += std::string(k ? " " : "") + arg[k];
    coeff_history.push_back(line);
  }
  std::vector<char *> granular = {arg[0], arg[1]};

  int has_cap = 0, has_lub = 0, has_vol = 0, has_model = 0, model = MODEL_RICHEFEU;
  double g = 0.0, th_deg = 0.0, vb = 0.0, c = 0.9, visc = 0.0, d0 = 0.0;

  // liquid database lookup: name -> (gamma, eta, theta_deg)
  auto lookup_liquid = [&](const std::string &name, const std::string &file, double &lg,
                           double &leta, double &lth) {
    std::string path = utils::get_potential_file_path(file);
    if (path.empty())
      error->all(FLERR, "{}: cannot find liquid file {} (set LAMMPS_POTENTIALS or give "
                 "'file PATH')", cmd, file);
    int found = 0;    // 1 found, -1 found with a malformed number
    std::string badword;
    if (comm->me == 0) {
      FILE *fp = fopen(path.c_str(), "r");
      char line[1024];
      while (fp && fgets(line, sizeof(line), fp)) {
        auto words = utils::split_words(utils::trim_comment(line));
        if (words.size() < 4 || words[0] != name) continue;
        found = 1;
        double *dst[3] = {&lg, &leta, &lth};
        for (int k = 0; k < 3; k++) {
          // strtod, not std::stod: an overflow (1e400) must be an ERROR, not an exception
          const char *w = words[k + 1].c_str();
          char *end = nullptr;
          const double v = strtod(w, &end);
          if (!utils::is_double(words[k + 1]) || end == w || *end != '\0' || !std::isfinite(v)) {
            found = -1;
            badword = words[k + 1];
            break;
          }
          *dst[k] = v;
        }
        break;
      }
      if (fp) fclose(fp);
    }
    MPI_Bcast(&found, 1, MPI_INT, 0, world);
    if (found == 0) error->all(FLERR, "{}: liquid {} not found in {}", cmd, name, path);
    if (found < 0) {
      int n = (int) badword.size();
      MPI_Bcast(&n, 1, MPI_INT, 0, world);
      badword.resize(n);
      MPI_Bcast(&badword[0], n, MPI_CHAR, 0, world);
      error->all(FLERR, "{}: liquid {} in {} has a malformed number '{}'", cmd, name, path,
                 badword);
    }
    MPI_Bcast(&lg, 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&leta, 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&lth, 1, MPI_DOUBLE, 0, world);
  };
  auto need = [&](int iarg, int n, const char *kw) {
    if (iarg + n > narg)
      error->all(FLERR, "{}: keyword {} needs {} value(s)", cmd, kw, n - 1);
  };
  // a number that must be finite: inf, nan and overflow (1e400) get the same ERROR on
  // every LAMMPS version (utils::numeric accepts some of them in 2021, not later)
  auto num = [&](const char *s, const char *what) {
    const double v = strict_number(s, cmd, what);
    if (!std::isfinite(v)) error->all(FLERR, "{}: {} {} must be finite", cmd, what, s);
    return v;
  };

  int iarg = 2;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "capillary") {
      need(iarg, 3, "capillary");
      if (strcmp(arg[iarg + 1], "liquid") == 0) {
        std::string file = "liquids.capillary";
        int n = 3;
        if (iarg + 4 < narg && strcmp(arg[iarg + 3], "file") == 0) {
          file = arg[iarg + 4];
          n = 5;
        }
        double le;
        lookup_liquid(arg[iarg + 2], file, g, le, th_deg);
        iarg += n;
      } else {
        g = num(arg[iarg + 1], "surface tension");
        th_deg = num(arg[iarg + 2], "contact angle");
        iarg += 3;
      }
      if (!finite_nonneg(g))
        error->all(FLERR, "{}: surface tension {} must be finite and >= 0", cmd, g);
      if (!std::isfinite(th_deg) || th_deg < 0.0 || th_deg >= 90.0)
        error->all(FLERR, "{}: contact angle {} deg must be in [0, 90)", cmd, th_deg);
      has_cap = 1;
    } else if (kw == "model") {
      need(iarg, 2, "model");
      const std::string name = arg[iarg + 1];
      if (name == "richefeu") model = MODEL_RICHEFEU;
      else if (name == "willett") model = MODEL_WILLETT;
      else if (name == "rabinovich") model = MODEL_RABINOVICH;
      else if (name == "young-laplace") model = MODEL_YOUNG_LAPLACE;
      else
        error->all(FLERR, "{}: unknown capillary model {} (richefeu, willett, rabinovich, "
                   "young-laplace)", cmd, name);
      has_model = 1;
      iarg += 2;
    } else if (kw == "volume") {
      need(iarg, 2, "volume");
      vb = num(arg[iarg + 1], "bridge volume");
      if (!std::isfinite(vb) || vb <= 0.0)
        error->all(FLERR, "{}: bridge volume {} must be finite and > 0", cmd, arg[iarg + 1]);
      has_vol = 1;
      iarg += 2;
    } else if (kw == "decay") {
      need(iarg, 2, "decay");
      c = num(arg[iarg + 1], "decay prefactor");
      if (!std::isfinite(c) || c <= 0.0)
        error->all(FLERR, "{}: decay prefactor {} must be finite and > 0", cmd, arg[iarg + 1]);
      iarg += 2;
    } else if (kw == "lubrication") {
      need(iarg, 3, "lubrication");
      if (strcmp(arg[iarg + 1], "liquid") == 0) {
        need(iarg, 4, "lubrication liquid");
        std::string file = "liquids.capillary";
        int n = 4;
        if (iarg + 5 < narg && strcmp(arg[iarg + 4], "file") == 0) {
          file = arg[iarg + 5];
          n = 6;
        }
        double lg, lth;
        lookup_liquid(arg[iarg + 2], file, lg, visc, lth);
        d0 = num(arg[iarg + 3], "asperity length delta0");
        iarg += n;
      } else {
        visc = num(arg[iarg + 1], "viscosity");
        d0 = num(arg[iarg + 2], "asperity length delta0");
        iarg += 3;
      }
      if (!finite_nonneg(visc))
        error->all(FLERR, "{}: viscosity {} must be finite and >= 0", cmd, visc);
      if (!std::isfinite(d0) || d0 <= 0.0)
        error->all(FLERR, "{}: asperity length delta0 {} must be finite and > 0", cmd, d0);
      has_lub = 1;
    } else {
      granular.push_back(arg[iarg]);
      iarg++;
    }
  }

  if (has_lub && !has_cap)
    error->all(FLERR, "{}: lubrication acts only through bridges: add 'capillary ...'", cmd);
  if ((has_cap || has_lub) && !has_vol)
    error->all(FLERR, "{}: capillary/lubrication need the bridge volume: add 'volume V_b'", cmd);
  if (has_model && !has_cap)
    error->all(FLERR, "{}: 'model' given without 'capillary gamma_s theta'", cmd);
  if (has_vol && !has_cap)
    error->all(FLERR, "{}: 'volume' given without 'capillary gamma_s theta'", cmd);
  if (granular.size() < 3)
    error->all(FLERR, "{}: missing the granular contact model (e.g. hooke kn damp ...)", cmd);

  PairGranular::coeff((int) granular.size(), granular.data());

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double th = th_deg * MathConst::MY_PI / 180.0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cap_set[i][j] = 1;
      cap_on[i][j] = has_cap;
      cap_model[i][j] = model;
      lub_on[i][j] = has_lub && visc > 0.0;
      gamma_s[i][j] = g;
      theta[i][j] = th;
      vbridge[i][j] = vb;
      cdecay[i][j] = c;
      eta[i][j] = visc;
      delta0[i][j] = d0;
      kap[i][j] = Capillary::kappa(g, th);
      drupt[i][j] = has_cap ? Capillary::rupture_distance(vb, th) : 0.0;
    }
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "pair_style granular/capillary requires atom_style sphere "
               "(per-atom radius and rmass)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair_style granular/capillary requires ghost velocities: "
               "add 'comm_modify vel yes'");

  // pair granular may size its own single() outputs here (sub-model extras since
  // 2023): ours follow them
  single_extra = sv_base;
  PairGranular::init_style();
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];

  int any = 0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) any |= cap_on[i][j];

  int flag, cols;
  liquid_index = atom->find_custom("liquid", flag, cols);
  if (any && (liquid_index < 0 || flag != 1 || cols != 0))
    error->all(FLERR, "pair_style granular/capillary requires the per-atom double "
               "'d_liquid': add 'fix ID all property/atom d_liquid ghost yes'");

  if (!fix_final) {
    modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, maxbridge));
    fix_final = 1;
  }
  const int ifix = modify->find_fix(FIXID);
  fixb = (ifix >= 0) ? dynamic_cast<FixCapillaryBridge *>(modify->fix[ifix]) : nullptr;
  if (!fixb)
    error->all(FLERR, "pair_style granular/capillary: its fix {} was deleted or replaced", FIXID);
  if (fixb->maxbridge != maxbridge)
    error->all(FLERR, "pair_style granular/capillary: maxbridge cannot change after the "
               "first run ({} -> {})", fixb->maxbridge, maxbridge);
  fixb->liquid_index = liquid_index;
  liquid_active = any && liquid_index >= 0;

  // A bridge reaches R_i + R_j + d_rupt, beyond the contact cut-off of the size
  // neighbour list.  Its partner is found among the ghosts, so the ghost cut-off
  // (not the pair cut-off) must cover that reach plus the skin.  The neighbour
  // list, its bins and so the contact forces stay exactly those of pair granular.
  double reach = 0.0;
  int ireach = 0, jreach = 0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (!cap_on[i][j]) continue;
      const double ri = MAX(maxrad_dynamic[i], maxrad_frozen[i]);
      const double rj = MAX(maxrad_dynamic[j], maxrad_frozen[j]);
      if (ri + rj + drupt[i][j] > reach) {
        reach = ri + rj + drupt[i][j];
        ireach = i;
        jreach = j;
      }
    }
  if (liquid_active) check_reach(reach, ireach, jreach);
  if (liquid_active && comm->mode != 0) {
    // comm_modify mode multi: each collection has its own ghost cut-off, which LAMMPS
    // sizes for contacts only.  Bridges need every one to cover their reach.
    const double need = reach + neighbor->skin;
    const double have = CapillaryCompat::min_user_multi_cutoff(comm, atom->ntypes);
    if (have < need)
      error->all(FLERR, "pair granular/capillary: with comm_modify mode {} the ghost cut-off "
                 "of every {} must cover the bridge reach {:.8g} + skin {:.8g}: add "
                 "'comm_modify cutoff/multi{} * {:.8g}' (the smallest given is {:.8g})",
                 comm->mode == 2 ? "multi/old" : "multi",
                 comm->mode == 2 ? "atom type" : "collection", reach, neighbor->skin,
                 comm->mode == 2 ? "/old" : "", need, have);
  }
  if (liquid_active && comm->mode == 0 && reach + neighbor->skin > comm->cutghostuser) {
    comm->cutghostuser = reach + neighbor->skin;
    if (comm->me == 0)
      utils::logmesg(lmp, "pair granular/capillary: ghost cutoff set to {:.8g} "
                     "(largest bridge reach {:.8g} + skin)\n", comm->cutghostuser, reach);
  }
  need_setup = 1;
  map_stamp = -1;

  build_yl_tables();
}

/* ----------------------------------------------------------------------
   start of a run, after every type pair (mixed ones too) is initialised
------------------------------------------------------------------------- */

void PairGranularCapillary::setup()
{
  PairGranular::setup();
  stability_warning();
}

/* ----------------------------------------------------------------------
   geometry the bridge model cannot handle, stopped before LAMMPS builds
   ghosts for it: a bridge longer than half a periodic length would link an
   atom to two images of one partner, and a reach beyond the whole box (an
   absurd bridge volume) would make every wet pair a bridge and the ghost
   region of every rank the whole system or, periodic, many images of it
------------------------------------------------------------------------- */

void PairGranularCapillary::check_reach(double reach, int i, int j)
{
  const char *dim = "xyz";
  const double *prd = domain->prd;
  const double skin = neighbor->skin;
  if (!std::isfinite(reach))
    error->all(FLERR, "pair granular/capillary: the bridge reach of types {} {} is not finite "
               "(bridge volume {})", i, j, vbridge[i][j]);
  for (int d = 0; d < 3; d++) {
    if (domain->periodicity[d] && 2.0 * (reach + skin) > prd[d])
      error->all(FLERR, "pair granular/capillary: the bridge reach {:.6g} (types {} {}: 2 R_max "
                 "+ d_rupt, d_rupt = {:.6g} for bridge volume {:.6g}) plus the skin {:.6g} is "
                 "more than half the periodic box length {:.6g} in {}: a bridge could link an "
                 "atom to two images of its partner; use a longer box or a smaller volume",
                 reach, i, j, drupt[i][j], vbridge[i][j], skin, prd[d], dim[d]);
  }
  const double lmax = MAX(prd[0], MAX(prd[1], prd[2]));
  if (reach > lmax)
    error->all(FLERR, "pair granular/capillary: the bridge reach {:.6g} (types {} {}: d_rupt = "
               "{:.6g} for bridge volume {:.6g}) is longer than the box ({:.6g} x {:.6g} x "
               "{:.6g}): every pair of wet atoms would be bridged; check the bridge volume",
               reach, i, j, drupt[i][j], vbridge[i][j], prd[0], prd[1], prd[2]);
}

/* ----------------------------------------------------------------------
   mix: a type pair not set explicitly inherits the liquid coefficients
   only when i,i and j,j agree; otherwise it stays dry
------------------------------------------------------------------------- */

double PairGranularCapillary::init_one(int i, int j)
{
  double cutoff = PairGranular::init_one(i, j);

  if (!cap_set[i][j]) {
    const bool same = cap_set[i][i] && cap_set[j][j] && cap_on[i][i] == cap_on[j][j] &&
        lub_on[i][i] == lub_on[j][j] && cap_model[i][i] == cap_model[j][j] &&
        gamma_s[i][i] == gamma_s[j][j] &&
        theta[i][i] == theta[j][j] && vbridge[i][i] == vbridge[j][j] &&
        cdecay[i][i] == cdecay[j][j] && eta[i][i] == eta[j][j] && delta0[i][i] == delta0[j][j];
    const int s = same ? i : 0;
    cap_on[i][j] = s ? cap_on[s][s] : 0;
    lub_on[i][j] = s ? lub_on[s][s] : 0;
    cap_model[i][j] = s ? cap_model[s][s] : MODEL_RICHEFEU;
    gamma_s[i][j] = s ? gamma_s[s][s] : 0.0;
    theta[i][j] = s ? theta[s][s] : 0.0;
    vbridge[i][j] = s ? vbridge[s][s] : 0.0;
    cdecay[i][j] = s ? cdecay[s][s] : 0.9;
    eta[i][j] = s ? eta[s][s] : 0.0;
    delta0[i][j] = s ? delta0[s][s] : 0.0;
    kap[i][j] = s ? kap[s][s] : 0.0;
    drupt[i][j] = s ? drupt[s][s] : 0.0;
  }
  cap_on[j][i] = cap_on[i][j];
  lub_on[j][i] = lub_on[i][j];
  cap_model[j][i] = cap_model[i][j];
  gamma_s[j][i] = gamma_s[i][j];
  theta[j][i] = theta[i][j];
  vbridge[j][i] = vbridge[i][j];
  cdecay[j][i] = cdecay[i][j];
  eta[j][i] = eta[i][j];
  delta0[j][i] = delta0[i][j];
  kap[j][i] = kap[i][j];
  drupt[j][i] = drupt[i][j];

  // the contact cut-off, known once the last type pair is initialised: like the
  // bridge reach it must not wrap around a periodic box (an absurd cutoff argument
  // would otherwise make LAMMPS build ghosts of many images)
  if (i == 1 && j == 1) cutmax_seen = 0.0;
  cutmax_seen = MAX(cutmax_seen, cutoff);
  if (i == atom->ntypes && j == atom->ntypes) {
    const char *dim = "xyz";
    for (int d = 0; d < 3; d++)
      if (domain->periodicity[d] && 2.0 * (cutmax_seen + neighbor->skin) > domain->prd[d])
        error->all(FLERR, "pair granular/capillary: the pair cut-off {:.6g} plus the skin {:.6g} "
                   "is more than half the periodic box length {:.6g} in {}{}", cutmax_seen,
                   neighbor->skin, domain->prd[d], dim[d],
                   cutoff_arg.empty() ? " (the cut-off is twice the largest radius)"
                                      : "; check the cutoff argument of pair_style");
  }

  return cutoff;
}

/* ----------------------------------------------------------------------
   young-laplace type pairs: a table over V/R'^3, size ratio and gap for the
   radii present now (per-type extremes, all ranks) and the pair's V_b and
   theta; kept while those ranges do not change
------------------------------------------------------------------------- */

void PairGranularCapillary::build_yl_tables()
{
  const int nt = atom->ntypes;
  int any = 0;
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++) {
      yl_table[i][j] = yl_table[j][i] = -1;
      any |= cap_on[i][j] && cap_model[i][j] == MODEL_YOUNG_LAPLACE;
    }
  if (!any) return;
  std::vector<double> rmin(nt + 1, HUGE_VAL), rmax(nt + 1, 0.0);
  for (int k = 0; k < atom->nlocal; k++) {
    const int t = atom->type[k];
    rmin[t] = MIN(rmin[t], atom->radius[k]);
    rmax[t] = MAX(rmax[t], atom->radius[k]);
  }
  MPI_Allreduce(MPI_IN_PLACE, rmin.data(), nt + 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, rmax.data(), nt + 1, MPI_DOUBLE, MPI_MAX, world);
  const double margin = 1.02;    // so that round-off at the range ends stays inside
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++) {
      if (!cap_on[i][j] || cap_model[i][j] != MODEL_YOUNG_LAPLACE) continue;
      if (!(rmax[i] > 0.0) || !(rmax[j] > 0.0)) continue;    // no atoms of a type
      const double hlo = Capillary::harmonic_radius(rmin[i], rmin[j]);
      const double hhi = Capillary::harmonic_radius(rmax[i], rmax[j]);
      double vmin = vbridge[i][j] / (hhi * hhi * hhi), vmax = vbridge[i][j] / (hlo * hlo * hlo);
      double rat = MAX(rmax[i] / rmin[j], rmax[j] / rmin[i]);
      if (i == j && rmin[i] == rmax[i]) rat = 1.0;
      if (vmax > vmin * (1.0 + 1e-12)) {
        vmin /= margin;
        vmax *= margin;
      } else {
        vmax = vmin;
      }
      if (rat > 1.0 + 1e-12) rat *= margin;
      else rat = 1.0;
      int found = -1;
      for (size_t k = 0; k < yl_tables.size(); k++) {
        const YLEntry &e = yl_tables[k];
        if (e.theta == theta[i][j] && e.vmin <= vmin && e.vmax >= vmax && e.rmax >= rat &&
            (e.vmax > e.vmin) == (vmax > vmin) && (e.rmax > 1.0) == (rat > 1.0))
          found = (int) k;
      }
      if (found < 0) {
        // nodes: 0.25 in ln(V/R'^3), 0.15 in ln(r), 33 gaps
        const int nq = vmax > vmin ? MAX(4, (int) ceil(log(vmax / vmin) / 0.25) + 1) : 1;
        const int nr = rat > 1.0 ? MAX(4, (int) ceil(log(rat) / 0.15) + 1) : 1;
        const int nx = 33;
        Capillary::YoungLaplace::Options opt;
        opt.nsteps = 200;
        YLEntry e{theta[i][j], vmin, vmax, rat, Capillary::YoungLaplace::Table()};
        const double t0 = MPI_Wtime();
        const int bad = e.table.build(theta[i][j], vmin, vmax, rat, nq, nr, nx, opt);
        if (bad)
          error->all(FLERR, "pair granular/capillary: no Young-Laplace bridge at contact for {} "
                     "table node(s) of types {} {} (V/R'^3 in [{:.6g}, {:.6g}], size ratio up "
                     "to {:.6g})", bad, i, j, vmin, vmax, rat);
        if (comm->me == 0)
          utils::logmesg(lmp, "pair granular/capillary: young-laplace table for types {} {}: "
                         "V/R'^3 in [{:.6g}, {:.6g}] ({} nodes), size ratio in [1, {:.6g}] "
                         "({} nodes), {} gaps; smallest stable-gap end {:.4g} d_rupt; "
                         "{:.3g} s\n", i, j, vmin, vmax, nq, rat, nr, nx, e.table.xtop_min(),
                         MPI_Wtime() - t0);
        yl_tables.push_back(e);
        found = (int) yl_tables.size() - 1;
      }
      yl_table[i][j] = yl_table[j][i] = found;
    }
}

/* ----------------------------------------------------------------------
   WARNING if the time step exceeds the critical step of the stiffest
   contact spring-dashpot or lubrication dashpot on the lightest pair
------------------------------------------------------------------------- */

void PairGranularCapillary::stability_warning()
{
  double mmin = HUGE_VAL, rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    mmin = MIN(mmin, atom->rmass[i]);
    rmax = MAX(rmax, atom->radius[i]);
  }
  MPI_Allreduce(MPI_IN_PLACE, &mmin, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!std::isfinite(mmin) || mmin <= 0.0) return;
  const double meff = 0.5 * mmin;
  double dtc = HUGE_VAL, dtl = HUGE_VAL;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      // the contact model as LAMMPS parsed it (hooke with velocity-type damping:
      // a linear spring-dashpot with a constant coefficient)
      const CapillaryCompat::Contact c = CapillaryCompat::granular_contact(this, i, j);
      if (c.hooke) {
        double gamma = -1.0;
        if (c.damping == "velocity") gamma = c.damp;
        else if (c.damping == "mass_velocity") gamma = c.damp * meff;
        else if (c.damping == "none") gamma = 0.0;
        if (gamma >= 0.0) dtc = MIN(dtc, Capillary::critical_step_contact(c.kn, gamma, meff));
      }
      if (lub_on[i][j]) {
        const double cl = Capillary::lubrication_coeff(0.0, eta[i][j], rmax, delta0[i][j]);
        dtl = MIN(dtl, Capillary::critical_step_dashpot(cl, meff));
      }
    }
  if (comm->me == 0) {
    if (update->dt > dtc)
      error->warning(FLERR, "pair granular/capillary: timestep {:.6g} exceeds the critical "
                     "step {:.6g} of the contact spring-dashpot (lightest pair)", update->dt, dtc);
    if (update->dt > dtl)
      error->warning(FLERR, "pair granular/capillary: timestep {:.6g} exceeds the critical "
                     "step {:.6g} of the lubrication dashpot at the asperity cut-off; the "
                     "lubrication force is bounded there (m_eff / (Z dt)), which keeps it "
                     "stable but weaker than Reynolds' law at the smallest gaps",
                     update->dt, dtl);
  }
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::compute(int eflag, int vflag)
{
  PairGranular::compute(eflag, vflag);
  if (!liquid_active) return;
  if (need_setup) setup_liquid();
  if (!liquid_active) return;
  bridge_events();
  bridge_forces();
}

/* ----------------------------------------------------------------------
   first force call of a run: is there liquid at all? initial bridges?
------------------------------------------------------------------------- */

void PairGranularCapillary::setup_liquid()
{
  need_setup = 0;
  const double *liq = atom->dvector[liquid_index];
  const int nlocal = atom->nlocal;
  int wet = 0;
  double sum = 0.0;    // total free liquid, checked below
  tagint bad = MAXTAGINT, badall;
  double badval = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if ((!std::isfinite(liq[i]) || liq[i] < 0.0) && atom->tag[i] < bad) {
      bad = atom->tag[i];
      badval = liq[i];
    }
    if (liq[i] > 0.0 || fixb->nbridge[i] > 0) wet = 1;
    sum += liq[i];
  }
  MPI_Allreduce(&bad, &badall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (badall != MAXTAGINT) {
    // the owner's value, so that every rank prints the same message
    double v = (bad == badall) ? badval : 0.0, vall;
    MPI_Allreduce(&v, &vall, 1, MPI_DOUBLE, MPI_SUM, world);
    error->all(FLERR, "pair granular/capillary: atom {} has invalid d_liquid {} "
               "(must be finite and >= 0)", badall, vall);
  }
  // each value finite is not enough: the outputs sum them (1e308 on a few atoms)
  double sumall;
  MPI_Allreduce(&sum, &sumall, 1, MPI_DOUBLE, MPI_SUM, world);
  if (!std::isfinite(sumall))
    error->all(FLERR, "pair granular/capillary: the sum of d_liquid over all atoms is not "
               "finite ({}); the free liquid of some atoms is far too large", sumall);
  int anywet;
  MPI_Allreduce(&wet, &anywet, 1, MPI_INT, MPI_MAX, world);
  if (!anywet) {
    // dry deck: the liquid model costs nothing for the rest of this run
    liquid_active = 0;
    return;
  }
  follow_renumbering();
  fill_shares();
  if (!fixb->initialised) {
    initial_bridges();
    fixb->initialised = 1;
  }
  fixb->sync_carried();
}

/* ----------------------------------------------------------------------
   atom IDs renumbered since the last run (delete_atoms compress yes,
   reset_atom_ids, ...): each atom remembers its previous ID (selftag), the
   ghosts get theirs by forward comm, and every bridge record is translated
   from the partner's old ID to its new one.  A partner whose old ID is not
   found was removed.  Collective; costs one reduction when nothing changed.
------------------------------------------------------------------------- */

void PairGranularCapillary::follow_renumbering()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  int mine = 0, any;
  for (int i = 0; i < nlocal; i++) {
    if (fixb->selftag[i] == 0) fixb->selftag[i] = tag[i];    // new atom: nothing to follow
    else if (fixb->selftag[i] != tag[i]) mine = 1;
  }
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;

  fixb->comm_selftag = 1;
  CapillaryCompat::forward_comm(comm, fixb);
  fixb->comm_selftag = 0;
  const int nall = nlocal + atom->nghost;
  std::unordered_map<tagint, int> old;
  for (int j = 0; j < nall; j++)
    if (fixb->selftag[j] > 0) old.emplace(fixb->selftag[j], j);
  bigint ended = 0;
  for (int i = 0; i < nlocal; i++) {
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      auto it = old.find(fixb->partner[i][m]);
      if (it != old.end()) {
        fixb->partner[i][m] = tag[it->second];
      } else {
        end_bridge_to_removed(i, m);
        ended++;
      }
    }
  }
  for (int i = 0; i < nlocal; i++) fixb->selftag[i] = tag[i];
  bigint all;
  MPI_Allreduce(&ended, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  fixb->nended += all;
  fixb->update_output();
  map_stamp = -1;
  if (comm->me == 0)
    utils::logmesg(lmp, "pair granular/capillary: atom IDs were renumbered; bridges follow their "
                   "atoms ({} ended with a removed partner)\n", all);
}

/* ----------------------------------------------------------------------
   bridges read from restart files of older versions carry no share: the
   share is what the atom paid at formation, V R_i / (R_i + R_j)
------------------------------------------------------------------------- */

void PairGranularCapillary::fill_shares()
{
  int mine = 0, any;
  for (int i = 0; i < atom->nlocal && !mine; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++)
      if (fixb->share[i][m] < 0.0) mine = 1;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  refresh_partner_map();
  int missing = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      if (fixb->share[i][m] >= 0.0) continue;
      const int j = closest_partner(i, fixb->partner[i][m]);
      if (j < 0) {
        missing = 1;
        continue;
      }
      fixb->share[i][m] = Capillary::liquid_share(fixb->volume[i][m], atom->radius[i],
                                                  atom->radius[j]);
    }
  MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_INT, MPI_MAX, world);
  if (missing)
    error->all(FLERR, "pair granular/capillary: a bridge of the restart file has no partner "
               "among the ghost atoms; increase the ghost cutoff (comm_modify cutoff)");
}

/* ----------------------------------------------------------------------
   (re)build the map tag -> index of wet or bridged local and ghost atoms;
   the ghost liquid and bridge counts are refreshed first
------------------------------------------------------------------------- */

void PairGranularCapillary::refresh_partner_map()
{
  CapillaryCompat::forward_comm(comm, fixb);
  const bigint stamp = neighbor->lastcall;
  if (stamp == map_stamp) return;
  map_stamp = stamp;
  const int nall = atom->nlocal + atom->nghost;
  const double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  tagmap.clear();
  tagnext.assign(nall, -1);
  for (int i = nall - 1; i >= 0; i--) {
    if (!(liq[i] > 0.0) && fixb->nbridge[i] == 0) continue;
    auto it = tagmap.find(tag[i]);
    if (it == tagmap.end()) {
      tagmap.emplace(tag[i], i);
    } else {
      tagnext[i] = it->second;
      it->second = i;
    }
  }
}

int PairGranularCapillary::closest_partner(int i, tagint jtag)
{
  auto it = tagmap.find(jtag);
  if (it == tagmap.end()) return -1;
  double **x = atom->x;
  int best = -1;
  double rbest = HUGE_VAL;
  for (int j = it->second; j >= 0; j = tagnext[j]) {
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq < rbest) {
      rbest = rsq;
      best = j;
    }
  }
  return best;
}

/* ----------------------------------------------------------------------
   the homogeneous initial distribution: a bridge between every pair of
   wet atoms whose gap is at most d_rupt, paid by both in proportion to radius
------------------------------------------------------------------------- */

void PairGranularCapillary::initial_bridges()
{
  refresh_partner_map();
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  double **x = atom->x;
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  std::vector<int> wet;
  for (int j = 0; j < nall; j++)
    if (liq[j] > 0.0) wet.push_back(j);

  std::vector<double> cand, rupt;
  for (int i = 0; i < nlocal; i++) {
    if (!(liq[i] > 0.0)) continue;
    for (int j : wet) {
      if (tag[j] <= tag[i] && j < nlocal) continue;    // local pairs once
      if (tag[j] == tag[i]) continue;
      const int ti = type[i], tj = type[j];
      if (!cap_on[ti][tj]) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double gap = sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j];
      if (gap > drupt[ti][tj]) continue;
      if (fixb->find_bridge(i, tag[j]) >= 0) continue;
      const double v = vbridge[ti][tj];
      const double si = Capillary::liquid_share(v, radius[i], radius[j]);
      const double sj = Capillary::liquid_share(v, radius[j], radius[i]);
      if (tag[i] < tag[j])
        push_event(cand, tag[i], tag[j], v, si, sj, liq[i], liq[j]);
      else
        push_event(cand, tag[j], tag[i], v, sj, si, liq[j], liq[i]);
    }
  }
  resolve_events(rupt, cand);
}

/* ----------------------------------------------------------------------
   ruptures (gap > d_rupt, judged by the owner of the lower ID) and
   candidate new bridges (touching pairs of wet atoms that can pay)
------------------------------------------------------------------------- */

void PairGranularCapillary::bridge_events()
{
  refresh_partner_map();
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  double **vel = atom->v;
  std::vector<double> rupt, cand;
  int missing = 0;
  missing_tags.clear();
  nonfinite = {0, 0};
  for (int i = 0; i < nlocal; i++) {
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      const tagint jt = fixb->partner[i][m];
      const int j = closest_partner(i, jt);
      if (j < 0) {
        missing = 1;
        missing_tags.push_back(jt);
        continue;
      }
      if (jt < tag[i]) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double gap = sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j];
      // a non-finite position or velocity would make the bridge force NaN: stop with
      // the IDs (one sum: NaN and inf propagate through it)
      const double probe = gap + vel[i][0] + vel[i][1] + vel[i][2] + vel[j][0] + vel[j][1] + vel[j][2];
      if (!std::isfinite(probe) && (nonfinite.first == 0 || tag[i] < nonfinite.first))
        nonfinite = {tag[i], jt};
      const double v = fixb->volume[i][m];
      const double dr = Capillary::rupture_distance(v, theta[type[i]][type[j]]);
      if (gap > dr)
        push_event(rupt, tag[i], jt, v, Capillary::liquid_share(v, radius[i], radius[j]),
                   Capillary::liquid_share(v, radius[j], radius[i]), 0.0, 0.0);
    }
  }

  // new bridges form only on contact; dry atoms are skipped before their neighbours
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(liq[i] > 0.0)) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(liq[j] > 0.0)) continue;
      const int ti = type[i], tj = type[j];
      if (!cap_on[ti][tj]) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;
      if (fixb->find_bridge(i, tag[j]) >= 0) continue;
      const double v = vbridge[ti][tj];
      const double si = Capillary::liquid_share(v, radius[i], radius[j]);
      const double sj = Capillary::liquid_share(v, radius[j], radius[i]);
      if (liq[i] < si || liq[j] < sj) continue;
      if (tag[i] < tag[j])
        push_event(cand, tag[i], tag[j], v, si, sj, liq[i], liq[j]);
      else
        push_event(cand, tag[j], tag[i], v, sj, si, liq[j], liq[i]);
    }
  }
  resolve_events(rupt, cand, missing);
}

/* ----------------------------------------------------------------------
   every rank sees every event of the step, sorted by ID pair, and applies
   those of its own atoms: the decisions do not depend on the decomposition.
   Formation is greedy in ID order against a ledger of each atom's free
   liquid (after this step's ruptures): a pair forms if both can pay.
------------------------------------------------------------------------- */

void PairGranularCapillary::resolve_events(std::vector<double> &rupt, std::vector<double> &cand,
                                           int missing)
{
  // one collective per step: how many events are there anywhere?
  int mine[4] = {(int) rupt.size(), (int) cand.size(), missing, nonfinite.first != 0}, tot[4];
  MPI_Allreduce(mine, tot, 4, MPI_INT, MPI_SUM, world);
  if (tot[3]) {
    // the lowest atom ID with a non-finite bridge, and its partner (error path only)
    tagint ids[2] = {nonfinite.first ? nonfinite.first : MAXTAGINT, MAXTAGINT}, all[2];
    MPI_Allreduce(&ids[0], &all[0], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (ids[0] == all[0]) ids[1] = nonfinite.second;
    MPI_Allreduce(&ids[1], &all[1], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    error->all(FLERR, "pair granular/capillary: the bridge between atoms {} and {} has a "
               "non-finite gap or velocity at step {}: the run has gone unstable (time step, "
               "stiffness, or a non-finite value set by the input)", all[0], all[1],
               update->ntimestep);
  }
  if (tot[2]) end_bridges_of_removed_atoms();
  if (tot[0] == 0 && tot[1] == 0) {
    fixb->update_output();
    return;
  }
  const int nprocs = comm->nprocs;
  auto gather = [&](std::vector<double> &buf) {
    if (nprocs == 1) return;
    std::vector<int> counts(nprocs), displs(nprocs, 0);
    int n = (int) buf.size();
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
    std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1]);
    MPI_Allgatherv(buf.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, world);
    buf.swap(all);
  };
  if (tot[0]) gather(rupt);
  if (tot[1]) gather(cand);

  std::vector<Event> rev = unpack_events(rupt), cev = unpack_events(cand);
  std::sort(rev.begin(), rev.end());
  std::sort(cev.begin(), cev.end());
  cev.erase(std::unique(cev.begin(), cev.end(),
                        [](const Event &a, const Event &b) { return a.lo == b.lo && a.hi == b.hi; }),
            cev.end());

  // ledger of free liquid of the atoms that want new bridges
  std::map<tagint, double> ledger;
  for (const Event &e : cev) {
    ledger.emplace(e.lo, e.liq_lo);
    ledger.emplace(e.hi, e.liq_hi);
  }
  for (const Event &e : rev) {
    auto a = ledger.find(e.lo), b = ledger.find(e.hi);
    if (a != ledger.end()) a->second += e.share_lo;
    if (b != ledger.end()) b->second += e.share_hi;
  }
  std::vector<Event> formed;
  for (const Event &e : cev) {
    double &llo = ledger[e.lo], &lhi = ledger[e.hi];
    if (llo >= e.share_lo && lhi >= e.share_hi) {
      llo -= e.share_lo;
      lhi -= e.share_hi;
      formed.push_back(e);
    }
  }

  // apply to owned atoms
  double *liq = atom->dvector[liquid_index];
  const int nlocal = atom->nlocal;
  auto owned = [&](tagint t) {
    auto it = tagmap.find(t);
    if (it == tagmap.end()) return -1;
    for (int j = it->second; j >= 0; j = tagnext[j])
      if (j < nlocal) return j;
    return -1;
  };
  for (const Event &e : rev) {
    double v;
    int i = owned(e.lo);
    if (i >= 0 && fixb->remove_bridge(i, e.hi, v)) liq[i] += e.share_lo;
    i = owned(e.hi);
    if (i >= 0 && fixb->remove_bridge(i, e.lo, v)) liq[i] += e.share_hi;
  }
  // owned atoms of each new bridge, looked up once; check capacity on all ranks
  // before anything is applied, so an overflow stops every rank cleanly
  std::vector<std::pair<int, int>> own(formed.size());
  std::map<int, int> add;
  for (size_t k = 0; k < formed.size(); k++) {
    own[k] = {owned(formed[k].lo), owned(formed[k].hi)};
    if (own[k].first >= 0) add[own[k].first]++;
    if (own[k].second >= 0) add[own[k].second]++;
  }
  tagint over = 0, overall;
  for (const auto &kv : add)
    if (fixb->nbridge[kv.first] + kv.second > maxbridge) over = MAX(over, atom->tag[kv.first]);
  MPI_Allreduce(&over, &overall, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if (overall)
    error->all(FLERR, "pair granular/capillary: atom {} would have more than {} bridges; "
               "raise 'pair_style granular/capillary maxbridge N'", overall, maxbridge);
  for (size_t k = 0; k < formed.size(); k++) {
    const Event &e = formed[k];
    if (own[k].first >= 0) {
      fixb->add_bridge(own[k].first, e.hi, e.v, e.share_lo);
      liq[own[k].first] -= e.share_lo;
    }
    if (own[k].second >= 0) {
      fixb->add_bridge(own[k].second, e.lo, e.v, e.share_hi);
      liq[own[k].second] -= e.share_hi;
    }
  }
  fixb->nruptured += (bigint) rev.size();
  fixb->nformed += (bigint) formed.size();
  fixb->update_output();
  // ghosts must see this step's bridge counts and liquid before the forces: the
  // lubrication bound of a pair uses both atoms' counts, and each side of a bridge
  // evaluates it, so both must read the same numbers (Newton's third law)
  CapillaryCompat::forward_comm(comm, fixb);
}

/* ----------------------------------------------------------------------
   some bridge partners are not among the ghosts.  A partner that no rank owns
   was removed (delete_atoms, fix evaporate, lost through a boundary): its
   bridges end on the survivors' side, each survivor takes back the share it
   paid, and the removed atom's own liquid was counted when it left.  A
   partner that exists but is not a ghost means the ghost cut-off is short.
   Collective; runs only on steps with such bridges.  The missing IDs are
   gathered to every rank: their number is that of the bridges of the atoms
   removed since the last step.
------------------------------------------------------------------------- */

// bridge m of local atom i ends because its partner is gone: the atom takes back the
// share it paid (its carried liquid is unchanged: the share becomes free liquid)
void PairGranularCapillary::end_bridge_to_removed(int i, int m)
{
  atom->dvector[liquid_index][i] += fixb->share[i][m];
  double v;
  fixb->remove_bridge(i, fixb->partner[i][m], v);
}

void PairGranularCapillary::end_bridges_of_removed_atoms()
{
  std::sort(missing_tags.begin(), missing_tags.end());
  missing_tags.erase(std::unique(missing_tags.begin(), missing_tags.end()), missing_tags.end());
  const int nprocs = comm->nprocs;
  int n = (int) missing_tags.size();
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<tagint> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(missing_tags.data(), n, MPI_LMP_TAGINT, all.data(), counts.data(),
                 displs.data(), MPI_LMP_TAGINT, world);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  // does any rank own it?  (a scan of the owned atoms: no atom map needed)
  std::vector<int> owned(all.size(), 0);
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    auto it = std::lower_bound(all.begin(), all.end(), atom->tag[i]);
    if (it != all.end() && *it == atom->tag[i]) owned[it - all.begin()] = 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, owned.data(), (int) owned.size(), MPI_INT, MPI_MAX, world);
  for (size_t k = 0; k < all.size(); k++)
    if (owned[k])
      error->all(FLERR, "pair granular/capillary: atom {}, a bridge partner, is not among the "
                 "ghost atoms of its partner's rank; increase the ghost cutoff (comm_modify "
                 "cutoff)", all[k]);
  bigint ended = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      const tagint jt = fixb->partner[i][m];
      if (!std::binary_search(all.begin(), all.end(), jt)) continue;
      end_bridge_to_removed(i, m);
      ended++;
    }
  MPI_Allreduce(MPI_IN_PLACE, &ended, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  fixb->nended += ended;
  fixb->update_output();
  // the survivors' liquid changed: ghosts and the partner map see it
  map_stamp = -1;
  refresh_partner_map();
}

/* ----------------------------------------------------------------------
   magnitudes of the bridge terms between i and j at distance r: fc the
   capillary attraction, fl the lubrication force (positive = repulsive)
------------------------------------------------------------------------- */

void PairGranularCapillary::bridge_normal_force(int i, int j, double vb, double r, double &fc,
                                                double &fl) const
{
  double **x = atom->x, **v = atom->v;
  const double *radius = atom->radius;
  const int ti = atom->type[i], tj = atom->type[j];
  const double gap = r - radius[i] - radius[j];
  const double rg = Capillary::geometric_radius(radius[i], radius[j]);
  // while the bridge exists the law applies (its rupture is judged in bridge_events)
  switch (cap_model[ti][tj]) {
    case MODEL_RICHEFEU: {
      const double lambda = Capillary::decay_length(vb, radius[i], radius[j], cdecay[ti][tj]);
      fc = Capillary::capillary_force(gap, kap[ti][tj], rg, lambda, HUGE_VAL);
      break;
    }
    case MODEL_WILLETT:
      fc = Capillary::willett_force(gap, kap[ti][tj],
                                    Capillary::harmonic_radius(radius[i], radius[j]), vb);
      break;
    case MODEL_RABINOVICH:
      fc = Capillary::rabinovich_force(gap, gamma_s[ti][tj], theta[ti][tj],
                                       Capillary::harmonic_radius(radius[i], radius[j]), vb);
      break;
    default: {
      const auto &t = yl_tables[yl_table[ti][tj]].table;
      if (t.force(gap, radius[i], radius[j], vb, gamma_s[ti][tj], fc))
        error->one(FLERR, "pair granular/capillary: bridge {}-{} (radii {:.8g} {:.8g}, volume "
                   "{:.8g}) lies outside the young-laplace table of types {} {}; its radii or "
                   "volume were not present at the start of the run", atom->tag[i],
                   atom->tag[j], radius[i], radius[j], vb, ti, tj);
    }
  }
  fl = 0.0;
  if (lub_on[ti][tj]) {
    const double vn = -((v[i][0] - v[j][0]) * (x[i][0] - x[j][0]) +
                        (v[i][1] - v[j][1]) * (x[i][1] - x[j][1]) +
                        (v[i][2] - v[j][2]) * (x[i][2] - x[j][2])) / r;
    // Reynolds' law, bounded so that stiff lubrication (high viscosity, small
    // asperities) stays stable at the run's time step
    const double *rmass = atom->rmass;
    const double meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
    const double cmax = Capillary::lubrication_bound(
        meff, update->dt, MAX(fixb->nbridge[i], fixb->nbridge[j]));
    fl = MIN(Capillary::lubrication_coeff(gap, eta[ti][tj], rg, delta0[ti][tj]), cmax) * vn;
  }
}

/* ----------------------------------------------------------------------
   capillary and lubrication forces of every bridge, applied by each owner
   to its own atom (the pair is evaluated from both sides: no reverse comm)
------------------------------------------------------------------------- */

void PairGranularCapillary::bridge_forces()
{
  const int nlocal = atom->nlocal;
  double **x = atom->x, **f = atom->f;

  for (int i = 0; i < nlocal; i++) {
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      const int j = closest_partner(i, fixb->partner[i][m]);
      if (j < 0) continue;    // impossible: bridge_events() checked every partner
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double r = sqrt(dx * dx + dy * dy + dz * dz);
      double fc, fl;
      bridge_normal_force(i, j, fixb->volume[i][m], r, fc, fl);
      const double fpair = (fl - fc) / r;

      const double fx = fpair * dx, fy = fpair * dy, fz = fpair * dz;
      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      // half of the pair virial from each side
      if (vflag_either) {
        const double vv[6] = {0.5 * dx * fx, 0.5 * dy * fy, 0.5 * dz * fz,
                              0.5 * dx * fy, 0.5 * dx * fz, 0.5 * dy * fz};
        if (vflag_global)
          for (int k = 0; k < 6; k++) virial[k] += vv[k];
        if (vflag_atom)
          for (int k = 0; k < 6; k++) vatom[i][k] += vv[k];
      }
    }
  }
}

/* ----------------------------------------------------------------------
   one bridge's state for output (compute capillary/bridges): the same
   partner lookup and force helper as the force loop
------------------------------------------------------------------------- */

int PairGranularCapillary::bridge_state(int i, int m, double &gap, double &fc, double &fl)
{
  const int j = closest_partner(i, fixb->partner[i][m]);
  gap = fc = fl = 0.0;
  if (j < 0) return -1;
  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double r = sqrt(dx * dx + dy * dy + dz * dz);
  gap = r - atom->radius[i] - atom->radius[j];
  bridge_normal_force(i, j, fixb->volume[i][m], r, fc, fl);
  return j;
}

/* ----------------------------------------------------------------------
   drainage (fix agglomerate): the atoms lose their bridges and free liquid
   for good; partners keep nothing of those bridges either
------------------------------------------------------------------------- */

double PairGranularCapillary::drain_atoms(const std::vector<tagint> &tags)
{
  if (!fixb || liquid_index < 0 || tags.empty()) return 0.0;
  refresh_partner_map();
  double *liq = atom->dvector[liquid_index];
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  std::vector<tagint> sorted(tags);
  std::sort(sorted.begin(), sorted.end());
  auto drained = [&](tagint t) { return std::binary_search(sorted.begin(), sorted.end(), t); };

  double one[2] = {0.0, 0.0};    // liquid removed, bridges removed (counted once)
  for (int i = 0; i < nlocal; i++) {
    const bool self = drained(tag[i]);
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      const tagint jt = fixb->partner[i][m];
      if (!self && !drained(jt)) continue;
      double v;
      fixb->carried[i] -= fixb->share[i][m];    // the partner's share is drained too
      fixb->remove_bridge(i, jt, v);
      // the bridge's liquid is counted once, by its lower-ID atom
      if (tag[i] < jt) {
        one[0] += v;
        one[1] += 1.0;
      }
    }
    if (self) {
      one[0] += liq[i];
      liq[i] = 0.0;
      fixb->carried[i] = 0.0;
    }
  }
  double all[2];
  MPI_Allreduce(one, all, 2, MPI_DOUBLE, MPI_SUM, world);
  fixb->vdrained += all[0];
  fixb->ndrained += (bigint) all[1];
  fixb->update_output();
  return all[0];
}

/* ---------------------------------------------------------------------- */

int PairGranularCapillary::has_capillary() const
{
  if (!cap_on) return 0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (cap_on[i][j]) return 1;
  return 0;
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
  svector[sv_base] = svector[sv_base + 1] = svector[sv_base + 2] = 0.0;
  if (!fixb || !liquid_active) return 0.0;
  const int m = fixb->find_bridge(i, atom->tag[j]);
  if (m < 0) return 0.0;
  const double r = sqrt(rsq);
  const double vb = fixb->volume[i][m];
  double fc, fl;
  bridge_normal_force(i, j, vb, r, fc, fl);
  fforce += (fl - fc) / r;
  svector[sv_base] = -fc;
  svector[sv_base + 1] = fl;
  svector[sv_base + 2] = vb;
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
  int n = (int) cutoff_arg.size();
  fwrite(&maxbridge, sizeof(int), 1, fp);
  fwrite(&n, sizeof(int), 1, fp);
  if (n) fwrite(cutoff_arg.data(), 1, n, fp);
}

void PairGranularCapillary::read_restart_settings(FILE *fp)
{
  int n = 0;
  if (comm->me == 0) {
    utils::sfread(FLERR, &maxbridge, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&maxbridge, 1, MPI_INT, 0, world);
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
  int n = (int) coeff_history.size();
  fwrite(&n, sizeof(int), 1, fp);
  for (const std::string &line : coeff_history) {
    int len = (int) line.size();
    fwrite(&len, sizeof(int), 1, fp);
    fwrite(line.data(), 1, len, fp);
  }
}

void PairGranularCapillary::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  int n = 0;
  if (comm->me == 0) utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  for (int k = 0; k < n; k++) {
    int len = 0;
    if (comm->me == 0) utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&len, 1, MPI_INT, 0, world);
    std::vector<char> buf(len + 1, '\0');
    if (comm->me == 0 && len) utils::sfread(FLERR, buf.data(), 1, len, fp, nullptr, error);
    MPI_Bcast(buf.data(), len + 1, MPI_CHAR, 0, world);
    std::vector<std::string> words = utils::split_words(buf.data());
    std::vector<char *> argv;
    for (std::string &w : words) argv.push_back(&w[0]);
    coeff((int) argv.size(), argv.data());
  }
}

/* ---------------------------------------------------------------------- */

void *PairGranularCapillary::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "vbridge") == 0) return (void *) vbridge;
  if (strcmp(str, "drupt") == 0) return (void *) drupt;
  dim = 0;
  return nullptr;
}

double PairGranularCapillary::memory_usage()
{
  return PairGranular::memory_usage() +
      (double) tagnext.size() * sizeof(int) + (double) tagmap.size() * 2 * sizeof(tagint);
}
