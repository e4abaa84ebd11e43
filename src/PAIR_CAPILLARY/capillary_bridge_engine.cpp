/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   The bridge engine -- see capillary_bridge_engine.h and doc/design.md
------------------------------------------------------------------------- */

#include "capillary_bridge_engine.h"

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
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using Capillary::BridgeConstants;
using Capillary::LiquidCoeff;
using Entry = Capillary::LedgerEntry<tagint>;

static const char FIXID[] = "CAPILLARY_BRIDGES";
static const int DEFAULT_MAXBRIDGE = 24;

namespace {
bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
}    // namespace

/* ---------------------------------------------------------------------- */

BridgeEngine::BridgeEngine(LAMMPS *lmp, Pair *p, const std::string &style) :
    Pointers(lmp), owner(p), style_name(style), ntypes(0), maxbridge(DEFAULT_MAXBRIDGE),
    formation(1), initial_mode(INITIAL_ONCE), liquid_index(-1), liquid_active(0),
    need_setup(1), fix_final(0), any_wet(0), fixb(nullptr),
    cutmax_seen(0.0), rmax_all(0.0), map_stamp(-1), links_dirty(1), links_dt(-1.0),
    recompute_constants(0), initial_pass(0), max_rounds(0), rounds_warned(0),
    missing_partner(0), nonfinite({0, 0})
{
  // the bridge store exists from now on, so that thermo_style and dump can name
  // its outputs before the first run; init_style() re-creates it once, which
  // applies maxbridge and picks up its state from a restart file
  modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, maxbridge));
  fixb = dynamic_cast<FixCapillaryBridge *>(modify->fix[modify->find_fix(FIXID)]);
}

BridgeEngine::~BridgeEngine()
{
  if (fixb && modify->find_fix(FIXID) >= 0) modify->delete_fix(FIXID);
}

/* ---------------------------------------------------------------------- */

BridgeEngine *BridgeEngine::find(LAMMPS *lmp)
{
  for (const char *s : {"granular/capillary", "gran/hooke/history/capillary"}) {
    auto *cp = dynamic_cast<CapillaryPair *>(lmp->force->pair_match(s, 1));
    if (cp) return cp->bridge_engine();
  }
  return nullptr;
}

void BridgeEngine::allocate_coeffs()
{
  if (!coeffs.empty()) return;
  ntypes = atom->ntypes;
  coeffs.assign((size_t) (ntypes + 1) * (ntypes + 1), LiquidCoeff());
}

int BridgeEngine::has_capillary() const
{
  for (const LiquidCoeff &c : coeffs)
    if (c.cap) return 1;
  return 0;
}

/* ----------------------------------------------------------------------
   a number, the whole word, with the same ERROR on every LAMMPS version
   (utils::numeric of 2021 reads "1e" as 1, later ones word their own
   messages); inf and nan are returned for the caller to judge
------------------------------------------------------------------------- */

double BridgeEngine::strict_number(const char *s, const char *cmd, const char *what)
{
  char *end = nullptr;
  const double v = strtod(s, &end);
  if (end == s || *end != '\0') error->all(FLERR, "{}: {} '{}' is not a number", cmd, what, s);
  return v;
}

/* ----------------------------------------------------------------------
   pair_style ... [maxbridge N] [formation contact|none] [initial yes|no]
------------------------------------------------------------------------- */

int BridgeEngine::settings_keyword(int narg, char **arg, int &iarg)
{
  const std::string kw = arg[iarg];
  if (kw != "maxbridge" && kw != "formation" && kw != "initial") return 0;
  if (iarg + 2 > narg)
    error->all(FLERR, "Illegal pair_style {} command: {} needs a value", style_name, kw);
  const std::string val = arg[iarg + 1];
  if (kw == "maxbridge") {
    maxbridge = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    if (maxbridge < 1 || maxbridge > 1000)
      error->all(FLERR, "Illegal pair_style {} command: maxbridge {} must be between 1 and 1000",
                 style_name, val);
  } else if (kw == "formation") {
    if (val == "contact") formation = 1;
    else if (val == "none") formation = 0;
    else
      error->all(FLERR, "Illegal pair_style {} command: formation {} is not 'contact' or 'none'",
                 style_name, val);
  } else {
    // given again between runs, 'initial yes' asks for a distribution at the next run
    if (val == "yes") initial_mode = INITIAL_NEXT;
    else if (val == "no") initial_mode = INITIAL_NEVER;
    else
      error->all(FLERR, "Illegal pair_style {} command: initial {} is not 'yes' or 'no'",
                 style_name, val);
  }
  iarg += 2;
  return 1;
}

/* ----------------------------------------------------------------------
   restart: the engine's pair_style settings.  Files before the formation
   and initial keywords hold maxbridge alone (> 0); this layout starts with
   -1, then maxbridge, formation, initial mode.
------------------------------------------------------------------------- */

void BridgeEngine::write_settings(FILE *fp)
{
  const int list[4] = {-1, maxbridge, formation, initial_mode};
  fwrite(list, sizeof(int), 4, fp);
}

void BridgeEngine::read_settings(FILE *fp)
{
  int list[4] = {0, DEFAULT_MAXBRIDGE, 1, INITIAL_ONCE};
  if (comm->me == 0) {
    utils::sfread(FLERR, &list[0], sizeof(int), 1, fp, nullptr, error);
    if (list[0] < 0) utils::sfread(FLERR, &list[1], sizeof(int), 3, fp, nullptr, error);
    else list[1] = list[0];
  }
  MPI_Bcast(list, 4, MPI_INT, 0, world);
  maxbridge = list[1];
  formation = list[2];
  initial_mode = list[3];
}

/* ----------------------------------------------------------------------
   split pair_coeff args into the contact part (returned, for the parent
   style) and the liquid keywords (parsed here)

   capillary gamma_s theta_deg | capillary liquid NAME [file F]
   model NAME   volume V_b   decay c
   lubrication eta delta0 | lubrication liquid NAME delta0 [file F]
------------------------------------------------------------------------- */

std::vector<char *> BridgeEngine::coeff(int narg, char **arg)
{
  const std::string cmdname = "pair_coeff " + style_name;
  const char *cmd = cmdname.c_str();
  if (narg < 2) error->all(FLERR, "Incorrect args for {}: too few", cmd);
  allocate_coeffs();
  {
    std::string line;
    for (int k = 0; k < narg; k++) line += std::string(k ? " " : "") + arg[k];
    coeff_history.push_back(line);
  }
  std::vector<char *> contact = {arg[0], arg[1]};

  int has_cap = 0, has_lub = 0, has_vol = 0, has_model = 0, model = Capillary::RICHEFEU;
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
    if (iarg + n > narg) error->all(FLERR, "{}: keyword {} needs {} value(s)", cmd, kw, n - 1);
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
      if (name == "richefeu") model = Capillary::RICHEFEU;
      else if (name == "willett") model = Capillary::WILLETT;
      else if (name == "rabinovich") model = Capillary::RABINOVICH;
      else if (name == "young-laplace") model = Capillary::YOUNG_LAPLACE;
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
      contact.push_back(arg[iarg]);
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

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  LiquidCoeff lq;
  lq.set = 1;
  lq.cap = has_cap;
  lq.model = model;
  lq.lub = has_lub && visc > 0.0;
  lq.gamma_s = g;
  lq.theta = th_deg * MathConst::MY_PI / 180.0;
  lq.vbridge = vb;
  lq.cdecay = c;
  lq.eta = visc;
  lq.delta0 = d0;
  lq.derive();
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) lc(i, j) = lq;
  return contact;
}

/* ---------------------------------------------------------------------- */

void BridgeEngine::check_atom_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "pair_style {} requires atom_style sphere (per-atom radius and rmass)",
               style_name);
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair_style {} requires ghost velocities: add 'comm_modify vel yes'",
               style_name);
}

void BridgeEngine::init_style(const double *maxrad_dynamic, const double *maxrad_frozen)
{
  allocate_coeffs();
  const int any = has_capillary();

  int flag, cols;
  liquid_index = atom->find_custom("liquid", flag, cols);
  if (any && (liquid_index < 0 || flag != 1 || cols != 0))
    error->all(FLERR, "pair_style {} requires the per-atom double 'd_liquid': add "
               "'fix ID all property/atom d_liquid ghost yes'", style_name);

  if (!fix_final) {
    modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, maxbridge));
    fix_final = 1;
  }
  const int ifix = modify->find_fix(FIXID);
  fixb = (ifix >= 0) ? dynamic_cast<FixCapillaryBridge *>(modify->fix[ifix]) : nullptr;
  if (!fixb)
    error->all(FLERR, "pair_style {}: its fix {} was deleted or replaced", style_name, FIXID);
  if (fixb->maxbridge != maxbridge)
    error->all(FLERR, "pair_style {}: maxbridge cannot change after the first run ({} -> {})",
               style_name, fixb->maxbridge, maxbridge);
  fixb->liquid_index = liquid_index;
  liquid_active = any && liquid_index >= 0;

  // A bridge reaches R_i + R_j + d_rupt, beyond the contact cut-off of the size
  // neighbour list.  Its partner is found among the ghosts, so the ghost cut-off
  // (not the pair cut-off) must cover that reach plus the skin.  The neighbour
  // list, its bins and so the contact forces stay exactly those of the parent style.
  double reach = 0.0;
  int ireach = 0, jreach = 0;
  rmax_all = 0.0;
  vmin_type.assign(ntypes + 1, HUGE_VAL);
  for (int i = 1; i <= ntypes; i++) rmax_all = MAX(rmax_all, MAX(maxrad_dynamic[i], maxrad_frozen[i]));
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const LiquidCoeff &c = lc(i, j);
      if (!c.cap) continue;
      vmin_type[i] = MIN(vmin_type[i], c.vbridge);
      vmin_type[j] = MIN(vmin_type[j], c.vbridge);
      const double ri = MAX(maxrad_dynamic[i], maxrad_frozen[i]);
      const double rj = MAX(maxrad_dynamic[j], maxrad_frozen[j]);
      if (ri + rj + c.drupt > reach) {
        reach = ri + rj + c.drupt;
        ireach = i;
        jreach = j;
      }
    }
  if (liquid_active) check_reach(reach, ireach, jreach);
  if (liquid_active && comm->mode != 0) {
    // comm_modify mode multi: each collection has its own ghost cut-off, which LAMMPS
    // sizes for contacts only.  Bridges need every one to cover their reach.
    const double need = reach + neighbor->skin;
    const double have = CapillaryCompat::min_user_multi_cutoff(comm, ntypes);
    if (have < need)
      error->all(FLERR, "pair {}: with comm_modify mode {} the ghost cut-off of every {} must "
                 "cover the bridge reach {:.8g} + skin {:.8g}: add 'comm_modify cutoff/multi{} "
                 "* {:.8g}' (the smallest given is {:.8g})", style_name,
                 comm->mode == 2 ? "multi/old" : "multi",
                 comm->mode == 2 ? "atom type" : "collection", reach, neighbor->skin,
                 comm->mode == 2 ? "/old" : "", need, have);
  }
  if (liquid_active && comm->mode == 0 && reach + neighbor->skin > comm->cutghostuser) {
    comm->cutghostuser = reach + neighbor->skin;
    if (comm->me == 0)
      utils::logmesg(lmp, "pair {}: ghost cutoff set to {:.8g} (largest bridge reach {:.8g} + "
                     "skin)\n", style_name, comm->cutghostuser, reach);
  }
  // fix adapt may change radii (and masses) at every step: the bridge constants
  // cached per bridge are then recomputed at every step
  recompute_constants = 0;
  for (int k = 0; k < modify->nfix; k++)
    if (utils::strmatch(modify->fix[k]->style, "^adapt")) recompute_constants = 1;
  need_setup = 1;
  map_stamp = -1;
  links_dirty = 1;

  build_yl_tables();
}

/* ----------------------------------------------------------------------
   geometry the bridge model cannot handle, stopped before LAMMPS builds
   ghosts for it: a bridge longer than half a periodic length would link an
   atom to two images of one partner, and a reach beyond the whole box (an
   absurd bridge volume) would make every wet pair a bridge and the ghost
   region of every rank the whole system or, periodic, many images of it
------------------------------------------------------------------------- */

void BridgeEngine::check_reach(double reach, int i, int j)
{
  const char *dim = "xyz";
  const double *prd = domain->prd;
  const double skin = neighbor->skin;
  const LiquidCoeff &c = lc(i, j);
  if (!std::isfinite(reach))
    error->all(FLERR, "pair {}: the bridge reach of types {} {} is not finite (bridge volume "
               "{})", style_name, i, j, c.vbridge);
  // in 2D (dimension 2) the atoms lie in the x-y plane: z takes no part
  const int ndim = domain->dimension;
  for (int d = 0; d < ndim; d++) {
    if (domain->periodicity[d] && 2.0 * (reach + skin) > prd[d])
      error->all(FLERR, "pair {}: the bridge reach {:.6g} (types {} {}: 2 R_max + d_rupt, "
                 "d_rupt = {:.6g} for bridge volume {:.6g}) plus the skin {:.6g} is more than "
                 "half the periodic box length {:.6g} in {}: a bridge could link an atom to two "
                 "images of its partner; use a longer box or a smaller volume", style_name,
                 reach, i, j, c.drupt, c.vbridge, skin, prd[d], dim[d]);
  }
  const double lmax = MAX(prd[0], MAX(prd[1], ndim == 3 ? prd[2] : 0.0));
  if (reach > lmax)
    error->all(FLERR, "pair {}: the bridge reach {:.6g} (types {} {}: d_rupt = {:.6g} for "
               "bridge volume {:.6g}) is longer than the box ({:.6g} x {:.6g} x {:.6g}): every "
               "pair of wet atoms would be bridged; check the bridge volume", style_name, reach,
               i, j, c.drupt, c.vbridge, prd[0], prd[1], prd[2]);
}

/* ----------------------------------------------------------------------
   mix: a type pair not set explicitly inherits the liquid coefficients
   only when i,i and j,j agree; otherwise it stays dry.  On the last pair,
   the contact cut-off: like the bridge reach it must not wrap around a
   periodic box (an absurd cutoff would make LAMMPS build many images)
------------------------------------------------------------------------- */

void BridgeEngine::init_one(int i, int j, double cutoff, const std::string &cutoff_arg)
{
  allocate_coeffs();
  if (!lc(i, j).set) {
    const LiquidCoeff &a = lc(i, i), &b = lc(j, j);
    LiquidCoeff m;    // dry
    if (a.set && b.set && a.same_liquid(b)) {
      m = a;
      m.set = 0;
    }
    lc(i, j) = m;
  }
  lc(j, i) = lc(i, j);

  if (i == 1 && j == 1) cutmax_seen = 0.0;
  cutmax_seen = MAX(cutmax_seen, cutoff);
  if (i == atom->ntypes && j == atom->ntypes) {
    const char *dim = "xyz";
    for (int d = 0; d < domain->dimension; d++)
      if (domain->periodicity[d] && 2.0 * (cutmax_seen + neighbor->skin) > domain->prd[d])
        error->all(FLERR, "pair {}: the pair cut-off {:.6g} plus the skin {:.6g} is more than "
                   "half the periodic box length {:.6g} in {}{}", style_name, cutmax_seen,
                   neighbor->skin, domain->prd[d], dim[d],
                   cutoff_arg.empty() ? " (the cut-off is twice the largest radius)"
                                      : "; check the cutoff argument of pair_style");
  }
}

/* ----------------------------------------------------------------------
   young-laplace type pairs: a table over V/R'^3, size ratio and gap for the
   radii present now (per-type extremes, all ranks) and the pair's V_b and
   theta; kept while those ranges do not change
------------------------------------------------------------------------- */

void BridgeEngine::build_yl_tables()
{
  const int nt = ntypes;
  int any = 0;
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++) {
      lc(i, j).yl = lc(j, i).yl = -1;
      any |= lc(i, j).cap && lc(i, j).model == Capillary::YOUNG_LAPLACE;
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
      const LiquidCoeff &c = lc(i, j);
      if (!c.cap || c.model != Capillary::YOUNG_LAPLACE) continue;
      if (!(rmax[i] > 0.0) || !(rmax[j] > 0.0)) continue;    // no atoms of a type
      const double hlo = Capillary::harmonic_radius(rmin[i], rmin[j]);
      const double hhi = Capillary::harmonic_radius(rmax[i], rmax[j]);
      double vmin = c.vbridge / (hhi * hhi * hhi), vmax = c.vbridge / (hlo * hlo * hlo);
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
        if (e.theta == c.theta && e.vmin <= vmin && e.vmax >= vmax && e.rmax >= rat &&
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
        YLEntry e{c.theta, vmin, vmax, rat, Capillary::YoungLaplace::Table()};
        const double t0 = MPI_Wtime();
        const int bad = e.table.build(c.theta, vmin, vmax, rat, nq, nr, nx, opt);
        if (bad)
          error->all(FLERR, "pair {}: no Young-Laplace bridge at contact for {} table node(s) "
                     "of types {} {} (V/R'^3 in [{:.6g}, {:.6g}], size ratio up to {:.6g})",
                     style_name, bad, i, j, vmin, vmax, rat);
        if (comm->me == 0)
          utils::logmesg(lmp, "pair {}: young-laplace table for types {} {}: V/R'^3 in "
                         "[{:.6g}, {:.6g}] ({} nodes), size ratio in [1, {:.6g}] ({} nodes), "
                         "{} gaps; smallest stable-gap end {:.4g} d_rupt; {:.3g} s\n",
                         style_name, i, j, vmin, vmax, nq, rat, nr, nx, e.table.xtop_min(),
                         MPI_Wtime() - t0);
        yl_tables.push_back(e);
        found = (int) yl_tables.size() - 1;
      }
      lc(i, j).yl = lc(j, i).yl = found;
    }
}

/* ----------------------------------------------------------------------
   WARNING if the time step exceeds the critical step of the stiffest
   contact spring-dashpot or lubrication dashpot on the lightest pair
------------------------------------------------------------------------- */

void BridgeEngine::stability_warning(const std::function<double(int, int, double)> &contact_step)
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
      dtc = MIN(dtc, contact_step(i, j, meff));
      const LiquidCoeff &c = lc(i, j);
      if (c.lub) {
        const double cl = Capillary::lubrication_coeff(0.0, c.eta, rmax, c.delta0);
        dtl = MIN(dtl, Capillary::critical_step_dashpot(cl, meff));
      }
    }
  if (comm->me == 0) {
    if (update->dt > dtc)
      error->warning(FLERR, "pair {}: timestep {:.6g} exceeds the critical step {:.6g} of the "
                     "contact spring-dashpot (lightest pair)", style_name, update->dt, dtc);
    if (update->dt > dtl)
      error->warning(FLERR, "pair {}: timestep {:.6g} exceeds the critical step {:.6g} of the "
                     "lubrication dashpot at the asperity cut-off; the lubrication force is "
                     "bounded there (m_eff / (Z dt)), which keeps it stable but weaker than "
                     "Reynolds' law at the smallest gaps", style_name, update->dt, dtl);
  }
}

/* ----------------------------------------------------------------------
   restart: every pair_coeff line, replayed by the pair style on read
------------------------------------------------------------------------- */

void BridgeEngine::write_coeff_history(FILE *fp)
{
  int n = (int) coeff_history.size();
  fwrite(&n, sizeof(int), 1, fp);
  for (const std::string &line : coeff_history) {
    int len = (int) line.size();
    fwrite(&len, sizeof(int), 1, fp);
    fwrite(line.data(), 1, len, fp);
  }
}

void BridgeEngine::replay_coeff_history(FILE *fp, const std::function<void(int, char **)> &coeff)
{
  std::vector<std::string> lines;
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
    lines.emplace_back(buf.data());
  }
  for (const std::string &line : lines) {
    std::vector<std::string> words = utils::split_words(line);
    std::vector<char *> argv;
    for (std::string &w : words) argv.push_back(&w[0]);
    coeff((int) argv.size(), argv.data());
  }
}

/* ----------------------------------------------------------------------
   the force call: after the parent style's contacts

   cost per step (doc/design.md): one pass over the bridges this rank
   evaluates (ruptures), one over the neighbour pairs of wet atoms
   (candidates), the event resolution when there are events anywhere, one
   pass over the bridges (forces).  Each bridge is evaluated once; with
   newton on, its force on a ghost partner goes home with LAMMPS's own
   reverse communication of forces.
------------------------------------------------------------------------- */

void BridgeEngine::compute(NeighList *list, int **touch)
{
  if (!liquid_active) return;
  if (need_setup) setup_liquid();
  fixb->comm_steps++;
  if (neighbor->lastcall != map_stamp) rebuild();
  else if (links_dirty || recompute_constants || update->dt != links_dt) build_links();
  // nothing wet or bridged anywhere: no event can happen before the next re-neighbouring
  // (atoms inserted wet by fix pour/deposit arrive with one), so a deck whose liquid is
  // still to come costs one reduction per re-neighbouring
  if (!any_wet) return;
  const int nold = (int) links.size();
  bridge_pass();
  if (formation) find_candidates(list, touch);
  else cand.clear();
  resolve_events();
  // after the events: the deferred links and the new bridges, with this step's counts
  for (int k : deferred) {
    const Link &l = links[k];
    // newton off, a ghost partner of lower ID: its owner judged the rupture
    if (atom->tag[l.i] > l.jtag && fixb->find_bridge(l.i, l.jtag) < 0) continue;
    apply_link(l);
  }
  for (int k = nold; k < (int) links.size(); k++) apply_link(links[k]);
  // the links that ruptured go (from the top: the last link fills each hole)
  for (auto k = ruptured.rbegin(); k != ruptured.rend(); ++k) {
    links[*k] = links.back();
    links.pop_back();
  }
  ruptured.clear();
}

/* ----------------------------------------------------------------------
   first force call of a run: is there liquid at all? initial bridges?
------------------------------------------------------------------------- */

void BridgeEngine::setup_liquid()
{
  need_setup = 0;
  fixb->comm_bytes = 0.0;
  fixb->comm_steps = 0;
  const double *liq = atom->dvector[liquid_index];
  const int nlocal = atom->nlocal;
  double sum = 0.0;    // total free liquid, checked below
  tagint bad = MAXTAGINT, badall;
  double badval = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if ((!std::isfinite(liq[i]) || liq[i] < 0.0) && atom->tag[i] < bad) {
      bad = atom->tag[i];
      badval = liq[i];
    }
    sum += liq[i];
  }
  MPI_Allreduce(&bad, &badall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (badall != MAXTAGINT) {
    // the owner's value, so that every rank prints the same message
    double v = (bad == badall) ? badval : 0.0, vall;
    MPI_Allreduce(&v, &vall, 1, MPI_DOUBLE, MPI_SUM, world);
    error->all(FLERR, "pair {}: atom {} has invalid d_liquid {} (must be finite and >= 0)",
               style_name, badall, vall);
  }
  // each value finite is not enough: the outputs sum them (1e308 on a few atoms)
  double sumall;
  MPI_Allreduce(&sum, &sumall, 1, MPI_DOUBLE, MPI_SUM, world);
  if (!std::isfinite(sumall))
    error->all(FLERR, "pair {}: the sum of d_liquid over all atoms is not finite ({}); the "
               "free liquid of some atoms is far too large", style_name, sumall);
  // the model is on from the first step even with no wet atom yet: wet atoms that
  // arrive later (fix pour or deposit with fix capillary/wet) form bridges on contact
  follow_renumbering();
  rebuild();
  fill_shares();
  // the initial distribution: once, at the set-up of the first run (among the atoms wet
  // then, none if none is), or at this run's if 'initial yes' was given again
  const int distribute = (initial_mode == INITIAL_NEXT) ||
      (initial_mode == INITIAL_ONCE && !fixb->initialised);
  if (distribute && any_wet) {
    const double t0 = MPI_Wtime();
    const bigint before = fixb->nformed;
    initial_bridges();
    if (comm->me == 0)
      utils::logmesg(lmp, "pair {}: {} initial bridges between wet atoms, found in {:.3g} s "
                     "({} rounds of the payment rule)\n",
                     style_name, fixb->nformed - before, MPI_Wtime() - t0, max_rounds);
  } else if (distribute && comm->me == 0) {
    utils::logmesg(lmp, "pair {}: no wet atom at the set-up of this run: no initial bridges; "
                   "bridges form on contact\n", style_name);
  }
  fixb->initialised = 1;
  if (initial_mode == INITIAL_NEXT) initial_mode = INITIAL_ONCE;
  fixb->sync_carried();
}

/* ----------------------------------------------------------------------
   after re-neighbouring (collective): the ghosts' free liquid and bridge
   counts, the partner map of the new indices, the links
------------------------------------------------------------------------- */

void BridgeEngine::rebuild()
{
  CapillaryCompat::forward_comm(comm, fixb);
  map_stamp = neighbor->lastcall;
  build_map();
  build_links();
  fixb->update_output();    // atoms were exchanged or sorted: the per-atom counts follow
}

void BridgeEngine::ensure_map()
{
  if (neighbor->lastcall != map_stamp) rebuild();
}

void BridgeEngine::build_map()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  int n = 0, mine = 0;
  for (int i = 0; i < nall; i++)
    if (liq[i] > 0.0 || fixb->nbridge[i] > 0) {
      n++;
      if (i < nlocal) mine = 1;
    }
  MPI_Allreduce(&mine, &any_wet, 1, MPI_INT, MPI_MAX, world);
  fixb->comm_bytes += (double) sizeof(int);
  tagmap.reset(nall, n);
  // from the top, so that each ID's chain starts at its lowest index (the owned atom)
  for (int i = nall - 1; i >= 0; i--)
    if (liq[i] > 0.0 || fixb->nbridge[i] > 0) tagmap.insert(tag[i], i);
}

int BridgeEngine::closest_partner(int i, tagint jtag) const
{
  int j = tagmap.first(jtag);
  if (j < 0) return -1;
  double **x = atom->x;
  int best = -1;
  double rbest = HUGE_VAL;
  for (; j >= 0; j = tagmap.next_of(j)) {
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
   which rank evaluates a bridge: with newton on the owner of the lower ID
   (its force on a ghost partner is reverse-communicated); with newton off
   both owners, each for its own atom, and a pair of owned atoms once
------------------------------------------------------------------------- */

int BridgeEngine::keep_link(int i, int j) const
{
  const tagint *tag = atom->tag;
  if (j < atom->nlocal || force->newton_pair) return tag[i] < tag[j];
  return 1;
}

BridgeEngine::Link BridgeEngine::make_link(int i, int j, double vb) const
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int ti = atom->type[i], tj = atom->type[j];
  Link l;
  l.i = i;
  l.j = j;
  l.model = (short) lc(ti, tj).model;
  l.both = (j < atom->nlocal || force->newton_pair) ? 1 : 0;
  l.jtag = atom->tag[j];
  l.vb = vb;
  l.b = Capillary::bridge_constants(lc(ti, tj), vb, radius[i], radius[j], rmass[i], rmass[j],
                                    update->dt);
  return l;
}

void BridgeEngine::build_links()
{
  links.clear();
  missing_partner = 0;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      const tagint jt = fixb->partner[i][m];
      const int j = closest_partner(i, jt);
      if (j < 0) {
        missing_partner = 1;
        continue;
      }
      if (keep_link(i, j)) links.push_back(make_link(i, j, fixb->volume[i][m]));
    }
  links_dirty = 0;
  links_dt = update->dt;
}

/* ----------------------------------------------------------------------
   atom IDs renumbered since the last run (delete_atoms compress yes,
   reset_atom_ids, ...): each atom remembers its previous ID (selftag), the
   ghosts get theirs by forward comm, and every bridge record is translated
   from the partner's old ID to its new one.  A partner whose old ID is not
   found was removed.  Collective; costs one reduction when nothing changed.
------------------------------------------------------------------------- */

void BridgeEngine::follow_renumbering()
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

  fixb->comm_mode = FixCapillaryBridge::COMM_SELFTAG;
  CapillaryCompat::forward_comm(comm, fixb);
  fixb->comm_mode = FixCapillaryBridge::COMM_LIQUID;
  const int nall = nlocal + atom->nghost;
  Capillary::TagIndexMap<tagint> old;
  old.reset(nall, nall);
  for (int j = nall - 1; j >= 0; j--)
    if (fixb->selftag[j] > 0) old.insert(fixb->selftag[j], j);
  bigint ended = 0;
  for (int i = 0; i < nlocal; i++) {
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      const int j = old.first(fixb->partner[i][m]);
      if (j >= 0) {
        fixb->partner[i][m] = tag[j];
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
    utils::logmesg(lmp, "pair {}: atom IDs were renumbered; bridges follow their atoms ({} "
                   "ended with a removed partner)\n", style_name, all);
}

/* ----------------------------------------------------------------------
   bridges read from restart files of older versions carry no share: the
   share is what the atom paid at formation, V R_i / (R_i + R_j)
------------------------------------------------------------------------- */

void BridgeEngine::fill_shares()
{
  int mine = 0, any;
  for (int i = 0; i < atom->nlocal && !mine; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++)
      if (fixb->share[i][m] < 0.0) mine = 1;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  int missing = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      if (fixb->share[i][m] >= 0.0) continue;
      const int j = closest_partner(i, fixb->partner[i][m]);
      if (j < 0) {
        missing = 1;
        continue;
      }
      fixb->share[i][m] =
          Capillary::liquid_share(fixb->volume[i][m], atom->radius[i], atom->radius[j]);
    }
  MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_INT, MPI_MAX, world);
  if (missing)
    error->all(FLERR, "pair {}: a bridge of the restart file has no partner among the ghost "
               "atoms; increase the ghost cutoff (comm_modify cutoff)", style_name);
}

/* ----------------------------------------------------------------------
   the homogeneous initial distribution: a bridge between every pair of
   wet atoms whose gap is at most d_rupt, paid by both in proportion to
   radius.  The wet local and ghost atoms are binned in cells of the bridge
   reach, so the search is O(wet atoms), never all pairs.
------------------------------------------------------------------------- */

void BridgeEngine::initial_bridges()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  double **x = atom->x;
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  // the largest reach of any pair of wet types
  double reach = 0.0;
  for (int ti = 1; ti <= ntypes; ti++)
    for (int tj = ti; tj <= ntypes; tj++)
      if (lc(ti, tj).cap) reach = MAX(reach, 2.0 * rmax_all + lc(ti, tj).drupt);
  std::vector<int> wet;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int j = 0; j < nall; j++)
    if (liq[j] > 0.0) {
      wet.push_back(j);
      for (int d = 0; d < 3; d++) {
        lo[d] = MIN(lo[d], x[j][d]);
        hi[d] = MAX(hi[d], x[j][d]);
      }
    }
  cand.clear();
  rupt.clear();
  if (!wet.empty() && reach > 0.0) {
    // cells at least one reach wide, and no more cells than a few per wet atom
    double cell = reach;
    long nc[3];
    for (;;) {
      long total = 1;
      for (int d = 0; d < 3; d++) {
        nc[d] = (long) ((hi[d] - lo[d]) / cell) + 1;
        total *= nc[d];
      }
      if (total <= 8 * (long) wet.size() + 64) break;
      cell *= 1.5;
    }
    auto cell_of = [&](int j, long c[3]) {
      for (int d = 0; d < 3; d++) c[d] = MIN(nc[d] - 1, (long) ((x[j][d] - lo[d]) / cell));
    };
    const long ncell = nc[0] * nc[1] * nc[2];
    std::vector<int> head(ncell, -1), next(wet.size(), -1);
    for (int k = (int) wet.size() - 1; k >= 0; k--) {
      long c[3];
      cell_of(wet[k], c);
      const long id = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
      next[k] = head[id];
      head[id] = k;
    }
    for (int i : wet) {
      if (i >= nlocal) continue;
      long c[3];
      cell_of(i, c);
      for (long cz = MAX(0L, c[2] - 1); cz <= MIN(nc[2] - 1, c[2] + 1); cz++)
        for (long cy = MAX(0L, c[1] - 1); cy <= MIN(nc[1] - 1, c[1] + 1); cy++)
          for (long cx = MAX(0L, c[0] - 1); cx <= MIN(nc[0] - 1, c[0] + 1); cx++)
            for (int k = head[(cz * nc[1] + cy) * nc[0] + cx]; k >= 0; k = next[k]) {
              const int j = wet[k];
              if (tag[j] <= tag[i] && j < nlocal) continue;    // local pairs once
              if (tag[j] == tag[i]) continue;
              const int ti = type[i], tj = type[j];
              const LiquidCoeff &lq = lc(ti, tj);
              if (!lq.cap) continue;
              const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1],
                           dz = x[i][2] - x[j][2];
              const double gap = sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j];
              if (gap > lq.drupt) continue;
              if (fixb->find_bridge(i, tag[j]) >= 0) continue;
              const double v = lq.vbridge;
              cand.push_back({i, j, v, Capillary::liquid_share(v, radius[i], radius[j]),
                              Capillary::liquid_share(v, radius[j], radius[i])});
            }
    }
  }
  ruptured.clear();
  nonfinite = {0, 0};
  initial_pass = 1;
  max_rounds = 0;
  resolve_events();
  initial_pass = 0;
}

// the force fpair * (dx, dy, dz) on i, its opposite on j (on the owned atom only for a
// ghost partner with newton off: its owner evaluates the other side)
static inline void push_force(double **f, int i, int j, int both, double fx, double fy,
                              double fz)
{
  f[i][0] += fx;
  f[i][1] += fy;
  f[i][2] += fz;
  if (both) {
    f[j][0] -= fx;
    f[j][1] -= fy;
    f[j][2] -= fz;
  }
}

// the pair virial of a link, half on each atom; half in all for a ghost partner with
// newton off (its owner adds the other half).  Only on steps that need a virial.
void BridgeEngine::tally_virial(const Link &l, double dx, double dy, double dz, double fx,
                                double fy, double fz)
{
  Pair *p = owner;
  const double w = l.both ? 1.0 : 0.5;
  const double vv[6] = {dx * fx, dy * fy, dz * fz, dx * fy, dx * fz, dy * fz};
  if (p->vflag_global)
    for (int c = 0; c < 6; c++) p->virial[c] += w * vv[c];
  if (p->vflag_atom) {
    for (int c = 0; c < 6; c++) p->vatom[l.i][c] += 0.5 * vv[c];
    if (l.both)
      for (int c = 0; c < 6; c++) p->vatom[l.j][c] += 0.5 * vv[c];
  }
}

/* ----------------------------------------------------------------------
   the pass over the links: each bridge once.  Ruptures (gap > d_rupt,
   judged by the owner of the lower ID) and non-finite positions or
   velocities are found; every other bridge gets its force at once, except
   those whose lubrication bound could depend on this step's bridge counts
   (Z changes with the events) and, with newton off, those whose rupture
   the partner's owner judges: they wait until after the events.
------------------------------------------------------------------------- */

void BridgeEngine::bridge_pass()
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const int vflag = owner->vflag_either;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  rupt.clear();
  ruptured.clear();
  deferred.clear();
  nonfinite = {0, 0};
  const double zmax = maxbridge;
  const int n = (int) links.size();
  for (int k = 0; k < n; k++) {
    const Link &l = links[k];
    const int i = l.i, j = l.j;
    if (tag[i] > l.jtag) {    // newton off only
      deferred.push_back(k);
      continue;
    }
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    // a non-finite position (x * 0 == 0 holds for every finite x, fails for inf and
    // NaN) or, below, a non-finite force (a velocity through the lubrication) stops
    // the run at this step's reduction, before anything is applied or printed
    if (!(rsq <= l.b.cutsq)) {
      if (!(rsq * 0.0 == 0.0)) {
        if (nonfinite.first == 0 || tag[i] < nonfinite.first) nonfinite = {tag[i], l.jtag};
        continue;
      }
      rupt.push_back({i, j});
      ruptured.push_back(k);
      continue;
    }
    const double r = sqrt(rsq);
    const double rinv = 1.0 / r;
    const double gap = r - l.b.radsum;
    const double fc = (l.model == Capillary::RICHEFEU) ? Capillary::richefeu_cached(gap, l.b)
                                                       : capillary_magnitude(l, gap, type[i], type[j]);
    double fl = 0.0;
    if (l.b.lubc > 0.0) {
      const double c = l.b.lubc / ((gap > 0.0 ? gap : 0.0) + l.b.delta0);
      if (c * zmax >= l.b.cmax1) {
        deferred.push_back(k);
        continue;
      }
      // the bound m_eff / (Z dt) is above c for any Z <= maxbridge: Reynolds' law
      const double vn = -((v[i][0] - v[j][0]) * dx + (v[i][1] - v[j][1]) * dy +
                          (v[i][2] - v[j][2]) * dz) * rinv;
      fl = c * vn;
    }
    const double fpair = (fl - fc) * rinv;
    if (!(fpair * 0.0 == 0.0)) {
      if (nonfinite.first == 0 || tag[i] < nonfinite.first) nonfinite = {tag[i], l.jtag};
      continue;
    }
    const double fx = fpair * dx, fy = fpair * dy, fz = fpair * dz;
    push_force(f, i, j, l.both, fx, fy, fz);
    if (vflag) tally_virial(l, dx, dy, dz, fx, fy, fz);
  }
}

/* ----------------------------------------------------------------------
   candidate new bridges: touching pairs of wet atoms, not yet bridged,
   that can both pay their share; atoms with less liquid than any share
   they could pay are skipped before their neighbours
------------------------------------------------------------------------- */

void BridgeEngine::find_candidates(NeighList *list, int **touch)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  cand.clear();
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int ti = type[i];
    // the smallest share i could pay: V_min R_i / (R_i + R_max), less a margin for round-off
    if (!(liq[i] > 0.0) ||
        liq[i] < (1.0 - 1e-12) * vmin_type[ti] * radius[i] / (radius[i] + rmax_all))
      continue;
    const int *jlist = firstneigh[i];
    const int *touching = touch ? touch[i] : nullptr;
    for (int jj = 0; jj < numneigh[i]; jj++) {
      if (touching && !touching[jj]) continue;
      const int j = jlist[jj] & NEIGHMASK;
      if (!(liq[j] > 0.0)) continue;
      const int tj = type[j];
      const LiquidCoeff &lq = lc(ti, tj);
      if (!lq.cap) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;
      if (fixb->find_bridge(i, tag[j]) >= 0) continue;
      const double v = lq.vbridge;
      const double si = Capillary::liquid_share(v, radius[i], radius[j]);
      const double sj = Capillary::liquid_share(v, radius[j], radius[i]);
      if (liq[i] < si || liq[j] < sj) continue;
      cand.push_back({i, j, v, si, sj});
    }
  }
}

/* ----------------------------------------------------------------------
   this step's events, resolved with neighbour communication only
   (doc/design.md, "Events"):
     1. ruptures end the records of owned atoms at once; a ghost partner's
        owner gets a message;
     2. each candidate becomes an offer to each of its two atoms, directly
        for an owned atom, by message for a ghost;
     3. one variable-size reverse comm delivers the messages to the owners;
     4. each owned atom's ledger: its candidates in partner-ID order;
     5. rounds (capillary_events.h): each atom declares the candidates it
        is ready to decide and whether it can pay, the declarations to
        ghost partners go to their owners (reverse comm), and a candidate
        both atoms declared is decided on both sides alike, records and
        links made by each owner for its own atom; the outcome is the
        sequential rule's (pairs in ID order, formed while both can pay);
     6. the ghosts get the new liquid and counts (forward comm of the atoms
        that changed: 3 doubles each, and 1 per swap).
   Collectives: one reduction of 4 counters every step; on steps with
   events (anywhere) one of 1 int per round and one of 4 counters.
   Nothing depends on the number of ranks.
------------------------------------------------------------------------- */

void BridgeEngine::resolve_events()
{
  int mine[4] = {(int) rupt.size(), (int) cand.size(), (int) missing_partner,
                 nonfinite.first != 0},
      tot[4];
  MPI_Allreduce(mine, tot, 4, MPI_INT, MPI_SUM, world);
  fixb->comm_bytes += (double) sizeof(mine);
  if (tot[3]) {
    // the lowest atom ID with a non-finite bridge, and its partner (error path only);
    tagint ids[2] = {nonfinite.first ? nonfinite.first : MAXTAGINT, MAXTAGINT}, all[2];
    MPI_Allreduce(&ids[0], &all[0], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (ids[0] == all[0]) ids[1] = nonfinite.second;
    MPI_Allreduce(&ids[1], &all[1], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    error->all(FLERR, "pair {}: the bridge between atoms {} and {} has a non-finite gap or "
               "velocity at step {}: the run has gone unstable (time step, stiffness, or a "
               "non-finite value set by the input)", style_name, all[0], all[1],
               update->ntimestep);
  }
  if (tot[2]) end_bridges_of_removed_atoms();
  missing_partner = 0;
  if (tot[0] == 0 && tot[1] == 0) return;

  double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  fixb->board_reset(nall);
  fixb->clear_changed();

  // an owned atom's record of the bridge to jtag ends: its share becomes free liquid
  auto end_record = [&](int a, tagint jtag) {
    const int m = fixb->find_bridge(a, jtag);
    if (m < 0) return 0;
    fixb->mark_changed(a);
    liq[a] += fixb->share[a][m];
    double v;
    fixb->remove_bridge(a, jtag, v);
    return 1;
  };
  // 1. ruptures, judged by the owner of the lower ID
  for (const Rupture &r : rupt) {
    end_record(r.i, tag[r.j]);
    if (r.j < nlocal) end_record(r.j, tag[r.i]);
    else fixb->board_post(r.j, FixCapillaryBridge::MSG_RUPTURE, tag[r.i], 0.0, 0.0);
  }
  // 2. each candidate goes to the ledgers of its two atoms
  ledger.clear();
  for (const Candidate &c : cand) {
    ledger.push_back(Capillary::ledger_entry(c.i, c.j, tag[c.j], c.si, c.v));
    if (c.j < nlocal) ledger.push_back(Capillary::ledger_entry(c.j, c.i, tag[c.i], c.sj, c.v));
    else fixb->board_post(c.j, FixCapillaryBridge::MSG_OFFER, tag[c.i], c.v, c.sj);
  }
  // 3. to the owners
  CapillaryCompat::reverse_comm_variable(comm, fixb);
  int touched = 0;
  bigint counts[4] = {(bigint) rupt.size(), 0, 0, 0};    // ruptured, formed, full, unmapped
  for (const FixCapillaryBridge::Message &msg : fixb->board) {
    if (msg.atom >= nlocal) continue;    // posted here, or passed on to its owner
    if (msg.kind == FixCapillaryBridge::MSG_RUPTURE) {
      touched |= end_record(msg.atom, msg.partner);
    } else {
      const int j = closest_partner(msg.atom, msg.partner);
      if (j < 0) counts[3]++;
      else ledger.push_back(Capillary::ledger_entry(msg.atom, j, msg.partner, msg.share, msg.v));
    }
  }
  // newton off: the owner of the higher ID has a link of its own to a ghost partner,
  // which the rupture judged by the lower ID's owner ends: the links are made again
  // at the next step (this step skips it, its record being gone)
  if (!force->newton_pair && touched) links_dirty = 1;

  // 4. the ledgers in partner order, one entry per pair; where each atom's starts
  Capillary::sort_ledgers(ledger);
  std::vector<int> seg;
  for (size_t k = 0; k < ledger.size(); k++)
    if (k == 0 || ledger[k].i != ledger[k - 1].i) seg.push_back((int) k);
  seg.push_back((int) ledger.size());
  // the entry of owned atom a for partner jtag, or nullptr
  auto entry = [&](int a, tagint jtag) -> Entry * {
    const Entry key = Capillary::ledger_entry(a, 0, jtag, 0.0, 0.0);
    auto it = std::lower_bound(ledger.begin(), ledger.end(), key);
    return (it != ledger.end() && it->same(key)) ? &*it : nullptr;
  };

  // 5. rounds of declarations (capillary_events.h) until no candidate is open anywhere;
  //    a step stops after MAX_ROUNDS (the initial distribution does not): what is still
  //    open is proposed again at the next step if the atoms still touch
  tagint full_tag = 0;
  int rounds = 0;
  for (;;) {
    fixb->board_reset(nall);
    for (size_t s = 0; s + 1 < seg.size(); s++) {
      const int a = ledger[seg[s]].i;
      Capillary::declare(&ledger[seg[s]], seg[s + 1] - seg[s], liq[a]);
    }
    for (const Entry &e : ledger) {
      if (!e.mine) continue;
      if (e.j < nlocal) {
        if (Entry *f = entry(e.j, tag[e.i])) {
          f->theirs = 1;
          f->theirs_pays = e.mine_pays;
        }
      } else {
        fixb->board_post(e.j, FixCapillaryBridge::MSG_DECLARE, tag[e.i], e.mine_pays, 0.0);
      }
    }
    CapillaryCompat::reverse_comm_variable(comm, fixb);
    for (const FixCapillaryBridge::Message &msg : fixb->board) {
      if (msg.atom >= nlocal) continue;
      if (Entry *f = entry(msg.atom, msg.partner)) {
        f->theirs = 1;
        f->theirs_pays = msg.v > 0.5;
      }
    }
    int open = 0;
    for (Entry &e : ledger) {
      const int a = e.i;
      if (Capillary::decide(e)) {
        if (!fixb->add_bridge(a, e.partner, e.v, e.share)) {
          counts[2]++;
          full_tag = MAX(full_tag, tag[a]);
        } else {
          liq[a] -= e.share;
          fixb->mark_changed(a);
          if (tag[a] < e.partner) counts[1]++;
          // e.j: the partner's image the pair was found with (received offers: the
          // closest, looked up on arrival)
          if (keep_link(a, e.j)) links.push_back(make_link(a, e.j, e.v));
        }
      }
      open += e.open;
    }
    rounds++;
    int anyopen = 0;
    MPI_Allreduce(&open, &anyopen, 1, MPI_INT, MPI_MAX, world);
    fixb->comm_bytes += (double) sizeof(int);
    if (!anyopen) break;
    if (!initial_pass && rounds >= MAX_ROUNDS) {
      if (!rounds_warned && comm->me == 0)
        error->warning(FLERR, "pair {}: the new bridges of step {} were not all decided in {} "
                       "rounds; the rest are proposed again at the next step (reported once)",
                       style_name, update->ntimestep, MAX_ROUNDS);
      rounds_warned = 1;
      break;
    }
  }
  max_rounds = MAX(max_rounds, rounds);
  MPI_Allreduce(MPI_IN_PLACE, counts, 4, MPI_LMP_BIGINT, MPI_SUM, world);
  fixb->comm_bytes += (double) sizeof(counts);
  if (counts[2]) {
    tagint all;
    MPI_Allreduce(&full_tag, &all, 1, MPI_LMP_TAGINT, MPI_MAX, world);
    error->all(FLERR, "pair {}: atom {} would have more than {} bridges; raise 'pair_style {} "
               "... maxbridge N'", style_name, all, maxbridge, style_name);
  }
  if (counts[3])
    error->all(FLERR, "pair {}: {} candidate bridges have a partner that is not among the "
               "wet ghost atoms of its rank at step {}; increase the ghost cutoff "
               "(comm_modify cutoff)", style_name, counts[3], update->ntimestep);
  fixb->nruptured += counts[0];
  fixb->nformed += counts[1];

  // 6. the ghosts see this step's liquid and counts (only the atoms that changed travel)
  fixb->comm_mode = FixCapillaryBridge::COMM_CHANGED;
  CapillaryCompat::forward_comm(comm, fixb);
  fixb->comm_mode = FixCapillaryBridge::COMM_LIQUID;
  fixb->clear_changed();
}

/* ----------------------------------------------------------------------
   some bridge partners are not among the ghosts.  A partner that no rank owns
   was removed (delete_atoms, fix evaporate, lost through a boundary): its
   bridges end on the survivors' side, each survivor takes back the share it
   paid, and the removed atom's own liquid was counted when it left.  A
   partner that exists but is not a ghost means the ghost cut-off is short:
   then the partner misses its survivor too.  Each missing pair goes to a
   rank chosen by its IDs (comm->rendezvous); a pair reported from both of
   its atoms stops the run.  Collective; runs only on steps with such
   bridges, and sends only the pairs of those bridges.
------------------------------------------------------------------------- */

// bridge m of local atom i ends because its partner is gone: the atom takes back the
// share it paid (its carried liquid is unchanged: the share becomes free liquid)
void BridgeEngine::end_bridge_to_removed(int i, int m)
{
  atom->dvector[liquid_index][i] += fixb->share[i][m];
  double v;
  fixb->remove_bridge(i, fixb->partner[i][m], v);
}

namespace {
struct MissingPair {
  tagint lo, hi;
  bool operator<(const MissingPair &o) const { return lo < o.lo || (lo == o.lo && hi < o.hi); }
};

// rendezvous callback: the lowest ID of a pair reported twice, in *ptr (0 if none)
int twice_reported(int n, char *inbuf, int &flag, int *& /*procs*/, char *& /*outbuf*/, void *ptr)
{
  auto *p = reinterpret_cast<MissingPair *>(inbuf);
  std::sort(p, p + n);
  tagint &bad = *static_cast<tagint *>(ptr);
  for (int k = 1; k < n; k++)
    if (!(p[k - 1] < p[k]) && (bad == 0 || p[k].lo < bad)) bad = p[k].lo;
  flag = 0;    // nothing goes back
  return 0;
}
}    // namespace

void BridgeEngine::end_bridges_of_removed_atoms()
{
  const int nlocal = atom->nlocal, nprocs = comm->nprocs;
  const tagint *tag = atom->tag;
  std::vector<MissingPair> pairs;
  std::vector<int> procs;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      const tagint jt = fixb->partner[i][m];
      if (closest_partner(i, jt) >= 0) continue;
      const MissingPair p = {MIN(tag[i], jt), MAX(tag[i], jt)};
      pairs.push_back(p);
      procs.push_back((int) ((p.lo * 2654435761ULL + p.hi) % (unsigned long long) nprocs));
    }
  tagint bad = 0, badall;
  char *none = nullptr;
  comm->rendezvous(0, (int) pairs.size(), reinterpret_cast<char *>(pairs.data()),
                   sizeof(MissingPair), 0, procs.data(), twice_reported, 0, none,
                   sizeof(MissingPair), &bad);
  fixb->comm_bytes += (double) pairs.size() * sizeof(MissingPair);
  if (bad == 0) bad = MAXTAGINT;
  MPI_Allreduce(&bad, &badall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (badall != MAXTAGINT)
    error->all(FLERR, "pair {}: atom {} and a bridge partner are not among each other's ghost "
               "atoms; increase the ghost cutoff (comm_modify cutoff)", style_name, badall);
  bigint ended = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      if (closest_partner(i, fixb->partner[i][m]) >= 0) continue;
      end_bridge_to_removed(i, m);
      ended++;
    }
  MPI_Allreduce(MPI_IN_PLACE, &ended, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  fixb->nended += ended;
  fixb->update_output();
  // the survivors' liquid and counts changed: the ghosts see them
  CapillaryCompat::forward_comm(comm, fixb);
}

/* ----------------------------------------------------------------------
   the capillary force magnitude of a link (>= 0, attractive): the default
   law from the cached constants, the others from their formulas
------------------------------------------------------------------------- */

double BridgeEngine::capillary_magnitude(const Link &l, double gap, int ti, int tj) const
{
  const double *radius = atom->radius;
  const LiquidCoeff &c = lc(ti, tj);
  switch (l.model) {
    case Capillary::RICHEFEU:
      return Capillary::richefeu_cached(gap, l.b);
    case Capillary::WILLETT:
      return Capillary::willett_force(gap, c.kappa,
                                      Capillary::harmonic_radius(radius[l.i], radius[l.j]), l.vb);
    case Capillary::RABINOVICH:
      return Capillary::rabinovich_force(gap, c.gamma_s, c.theta,
                                         Capillary::harmonic_radius(radius[l.i], radius[l.j]),
                                         l.vb);
    default: {
      double fc = 0.0;
      if (yl_tables[c.yl].table.force(gap, radius[l.i], radius[l.j], l.vb, c.gamma_s, fc))
        error->one(FLERR, "pair {}: bridge {}-{} (radii {:.8g} {:.8g}, volume {:.8g}) lies "
                   "outside the young-laplace table of types {} {}; its radii or volume were "
                   "not present at the start of the run", style_name, atom->tag[l.i], l.jtag,
                   radius[l.i], radius[l.j], l.vb, ti, tj);
      return fc;
    }
  }
}

/* ----------------------------------------------------------------------
   one link's force from scratch (deferred and new links), with the bridge
   counts of now, and its application
------------------------------------------------------------------------- */

void BridgeEngine::link_terms(const Link &l, double dx, double dy, double dz, double r,
                              double &fc, double &fl) const
{
  double **v = atom->v;
  const int *nb = fixb->nbridge;
  const int i = l.i, j = l.j;
  const double gap = r - l.b.radsum;
  fc = capillary_magnitude(l, gap, atom->type[i], atom->type[j]);
  fl = 0.0;
  if (l.b.lubc > 0.0) {
    const double vn = -((v[i][0] - v[j][0]) * dx + (v[i][1] - v[j][1]) * dy +
                        (v[i][2] - v[j][2]) * dz) * (1.0 / r);
    fl = Capillary::lubrication_cached(gap, vn, nb[i] > nb[j] ? nb[i] : nb[j], l.b);
  }
}

void BridgeEngine::apply_link(const Link &l)
{
  double **x = atom->x;
  const int i = l.i, j = l.j;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double r = sqrt(dx * dx + dy * dy + dz * dz);
  double fc, fl;
  link_terms(l, dx, dy, dz, r, fc, fl);
  const double fpair = (fl - fc) * (1.0 / r);
  const double fx = fpair * dx, fy = fpair * dy, fz = fpair * dz;
  push_force(atom->f, i, j, l.both, fx, fy, fz);
  if (owner->vflag_either) tally_virial(l, dx, dy, dz, fx, fy, fz);
}

/* ----------------------------------------------------------------------
   single(): the bridge terms of i-j, if a bridge links them, from the
   same constants and kernel as the force pass
------------------------------------------------------------------------- */

void BridgeEngine::single(int i, int j, double rsq, double &fforce, double *out)
{
  out[0] = out[1] = out[2] = 0.0;
  if (!fixb || !liquid_active) return;
  const int m = fixb->find_bridge(i, atom->tag[j]);
  if (m < 0) return;
  double **x = atom->x;
  const Link l = make_link(i, j, fixb->volume[i][m]);
  const double r = sqrt(rsq);
  double fc, fl;
  link_terms(l, x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2], r, fc, fl);
  fforce += (fl - fc) / r;
  out[0] = -fc;
  out[1] = fl;
  out[2] = l.vb;
}

/* ----------------------------------------------------------------------
   one bridge's state for output (compute capillary/bridges): the same
   partner lookup, constants and kernel as the force pass
------------------------------------------------------------------------- */

int BridgeEngine::bridge_state(int i, int m, double &gap, double &fc, double &fl)
{
  const int j = closest_partner(i, fixb->partner[i][m]);
  gap = fc = fl = 0.0;
  if (j < 0) return -1;
  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double r = sqrt(dx * dx + dy * dy + dz * dz);
  const Link l = make_link(i, j, fixb->volume[i][m]);
  link_terms(l, dx, dy, dz, r, fc, fl);
  gap = r - l.b.radsum;
  return j;
}

/* ----------------------------------------------------------------------
   drainage (fix agglomerate): the owned atoms flagged lose their bridges
   and free liquid for good; partners keep nothing of those bridges either.
   The flags reach the partners' ranks by one forward comm (1 double per
   ghost).  Collective.
------------------------------------------------------------------------- */

double BridgeEngine::drain_atoms(const std::vector<char> &drain)
{
  if (!fixb || liquid_index < 0) return 0.0;
  ensure_map();
  double *liq = atom->dvector[liquid_index];
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  std::vector<tagint> &flag = fixb->flag;
  flag.assign(nall, 0);
  for (int i = 0; i < nlocal; i++) flag[i] = drain[i] ? 1 : 0;
  fixb->comm_mode = FixCapillaryBridge::COMM_FLAG;
  CapillaryCompat::forward_comm(comm, fixb);
  fixb->comm_mode = FixCapillaryBridge::COMM_LIQUID;

  double one[2] = {0.0, 0.0};    // liquid removed, bridges removed (counted once)
  for (int i = 0; i < nlocal; i++) {
    const bool self = flag[i] != 0;
    for (int m = fixb->nbridge[i] - 1; m >= 0; m--) {
      const tagint jt = fixb->partner[i][m];
      const int j = closest_partner(i, jt);
      if (!self && !(j >= 0 && flag[j])) continue;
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
  fixb->comm_bytes += (double) sizeof(all);
  fixb->vdrained += all[0];
  fixb->ndrained += (bigint) all[1];
  fixb->update_output();
  // the ghosts see the drained liquid and counts; the links are made again
  CapillaryCompat::forward_comm(comm, fixb);
  links_dirty = 1;
  return all[0];
}

/* ---------------------------------------------------------------------- */

double BridgeEngine::memory_usage() const
{
  return tagmap.bytes() + (double) links.capacity() * sizeof(Link) +
      (double) coeffs.size() * sizeof(LiquidCoeff);
}
