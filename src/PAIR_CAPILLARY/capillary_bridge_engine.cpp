/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   The bridge engine's facade -- see capillary_bridge_engine.h and doc/design.md
------------------------------------------------------------------------- */

#include "capillary_bridge_engine.h"

#include "capillary_lammps_compat.h"
#include "capillary_law.h"
#include "fix_capillary_bridge.h"
#include "fix_capillary_wet.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static const char FIXID[] = "CAPILLARY_BRIDGES";

/* ---------------------------------------------------------------------- */

BridgeEngine::BridgeEngine(LAMMPS *lmp, Pair *p, const std::string &style) :
    Pointers(lmp), owner(p), input(lmp, style), laws(lmp, input), reach(lmp, input),
    links(lmp, p, input, laws), candidates(lmp, input), protocol(lmp, input, links, candidates),
    removal(lmp, style, links), fixb(nullptr), liquid_index(-1), liquid_active(0),
    need_setup(1), fix_final(0), migration_on(0)
{
  // the bridge store exists from now on, so that thermo_style and dump can name
  // its outputs before the first run; init_style() re-creates it once, which
  // applies maxbridge and picks up its state from a restart file
  modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, input.maxbridge));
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

/* ---------------------------------------------------------------------- */

void BridgeEngine::check_atom_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "pair_style {} requires atom_style sphere (per-atom radius and rmass)",
               style());
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair_style {} requires ghost velocities: add 'comm_modify vel yes'",
               style());
}

/* ----------------------------------------------------------------------
   init_style: where the liquid is, the store with its final maxbridge, the
   units told where both are, the reach and the ghost cut-off
------------------------------------------------------------------------- */

void BridgeEngine::init_style(const double *maxrad_dynamic, const double *maxrad_frozen,
                              int history)
{
  // the bridges run under comm_style tiled with newton on or off (their messages take
  // the fixed-size reverse comm, which CommTiled has); the parent's contact history does
  // not: with newton on, fix neigh/history needs the variable-size reverse comm that
  // CommTiled lacks, and would stop at the first re-neighbouring
  if (comm->style == 1 && force->newton_pair && history)
    error->all(FLERR, "pair_style {} with contact history under comm_style tiled needs "
               "'newton off' (LAMMPS's fix neigh/history has no reverse comm for newton on "
               "under comm_style tiled); the bridges work with either", style());
  input.allocate();
  const int any = input.has_capillary();

  int flag, cols;
  liquid_index = atom->find_custom("liquid", flag, cols);
  if (any && (liquid_index < 0 || flag != 1 || cols != 0))
    error->all(FLERR, "pair_style {} requires the per-atom double 'd_liquid': add "
               "'fix ID all property/atom d_liquid ghost yes'", style());

  if (!fix_final) {
    modify->add_fix(fmt::format("{} all CAPILLARY/BRIDGE {}", FIXID, input.maxbridge));
    fix_final = 1;
  }
  const int ifix = modify->find_fix(FIXID);
  fixb = (ifix >= 0) ? dynamic_cast<FixCapillaryBridge *>(modify->fix[ifix]) : nullptr;
  if (!fixb)
    error->all(FLERR, "pair_style {}: its fix {} was deleted or replaced", style(), FIXID);
  if (fixb->maxbridge != input.maxbridge)
    error->all(FLERR, "pair_style {}: maxbridge cannot change after the first run ({} -> {})",
               style(), fixb->maxbridge, input.maxbridge);
  fixb->liquid_index = liquid_index;
  fixb->board = &protocol.board;
  liquid_active = any && liquid_index >= 0;
  fixb->enable_tally(liquid_active && input.tally);
  fixb->tally_asked = input.tally;
  links.tally = fixb->tally;
  // film volumes without 'max': the implicit cap 2 F x L_max, L_max the largest film
  // present at the first set-up with liquid or given to new atoms (fix capillary/wet),
  // then fixed for the simulation, so that a run split in two gives the bridges of one
  // run.  Every film bridge is capped there (film_shares), so the reach sized for it is
  // a true bound (issue 33, defect 1)
  if (liquid_active && input.any_film()) {
    double lmax = 0.0;
    const double *liq = atom->dvector[liquid_index];
    for (int i = 0; i < atom->nlocal; i++) lmax = MAX(lmax, liq[i]);
    MPI_Allreduce(MPI_IN_PLACE, &lmax, 1, MPI_DOUBLE, MPI_MAX, world);
    for (int k = 0; k < modify->nfix; k++) {
      auto *wet = dynamic_cast<FixCapillaryWet *>(modify->fix[k]);
      if (wet) lmax = MAX(lmax, wet->vliquid);
    }
    const int status = input.set_film_bounds(lmax);
    if (comm->me == 0 && status == 1)
      utils::logmesg(lmp, "pair {}: film bridges without 'max' are capped at 2 F x {:.6g}, "
                     "the largest free film now; fixed for the rest of the simulation\n",
                     style(), input.film_lmax());
    if (comm->me == 0 && status == -1)
      error->warning(FLERR, "pair {}: the largest free film ({:.6g}) exceeds the {:.6g} the "
                     "implicit cap of film bridges was fixed with at an earlier set-up; film "
                     "bridges stay capped at 2 F x {:.6g}: give 'max Vmax' to 'volume film F' to "
                     "choose the cap", style(), lmax, input.film_lmax(), input.film_lmax());
  }
  migration_on = input.any_migration();
  links.attach(fixb, liquid_index);
  candidates.init(maxrad_dynamic, maxrad_frozen, fixb, liquid_index);
  protocol.attach(fixb, liquid_index);
  removal.attach(fixb, liquid_index);
  if (liquid_active) warn_liquid_volume();
  if (liquid_active) reach.init(maxrad_dynamic, maxrad_frozen);

  // fix adapt may change radii (and masses) at every step: the bridge constants
  // cached per bridge are then recomputed at every step
  links.recompute_constants = 0;
  for (int k = 0; k < modify->nfix; k++)
    if (utils::strmatch(modify->fix[k]->style, "^adapt")) links.recompute_constants = 1;
  // the candidates keep the set of owned atoms that can pay between re-neighbourings,
  // following the events; radii that change at any step (fix adapt) and the liquid
  // that wall bridges take and give back at any step outside the events make it scan
  // the list at every step instead
  candidates.track_payers = !links.recompute_constants;
  for (int k = 0; k < modify->nfix; k++)
    if (utils::strmatch(modify->fix[k]->style, "^wall/gran.*capillary"))
      candidates.track_payers = 0;
  need_setup = 1;
}

/* ----------------------------------------------------------------------
   after the parent's init_one(i, j): the liquid of a mixed pair; once the
   last pair is mixed, the cut-off check and the laws of every pair
------------------------------------------------------------------------- */

void BridgeEngine::init_one(int i, int j, double cutoff, const std::string &cutoff_arg)
{
  input.mix(i, j);
  reach.check_cutoff(i, j, cutoff, cutoff_arg);
  if (i == atom->ntypes && j == atom->ntypes) laws.update_tables();
}

/* ----------------------------------------------------------------------
   the force call: after the parent style's contacts.  The order of a step:
   links (made again after a re-neighbouring), the pass over them
   (ruptures, forces), candidates, the census of events, removed partners,
   the events, the forces that waited for them.

   cost per step (doc/design.md): one pass over the bridges this rank
   evaluates, one over the neighbour pairs of wet atoms, one reduction, and
   the event protocol when there are events anywhere.  Each bridge is
   evaluated once; with newton on, its force on a ghost partner goes home
   with LAMMPS's own reverse communication of forces.
------------------------------------------------------------------------- */

void BridgeEngine::compute(NeighList *list, int **touch)
{
  if (!liquid_active) return;
  if (need_setup) setup_liquid();
  fixb->comm_steps++;
  if (links.stale()) rebuild();
  else {
    links.refresh();
    // fix adapt: radii may leave a young-laplace table at any step
    if (links.recompute_constants && laws.any_table_law()) laws.update_tables();
  }
  links.tally_clear();
  // nothing wet or bridged anywhere: no event can happen before the next re-neighbouring
  // (atoms inserted wet by fix pour/deposit arrive with one), so a deck whose liquid is
  // still to come costs one reduction per re-neighbouring
  if (!links.any_wet) {
    links.tally_work(update->setupflag);
    return;
  }
  links.pass();
  if (input.formation) candidates.on_contact(list, touch);
  else candidates.clear();
  const std::vector<BridgeLinks::Rupture> &rupt = links.ruptures();
  const EventProtocol::Census c =
      protocol.census(rupture_flag(rupt), (int) !candidates.list().empty(),
                      links.missing_partner, links.nonfinite, candidates.oversize);
  if (c.missing) {
    removal.end_bridges_of_removed_atoms();
    candidates.invalidate_payers();    // the partners of removed atoms got liquid back
  }
  links.missing_partner = 0;
  if (c.events) protocol.resolve(rupt, candidates.list(), 0, c.migrate);
  links.finish();
  links.tally_work(update->setupflag);
  fixb->invalidate_output();
}

/* ----------------------------------------------------------------------
   the census flag of this rank's ruptures: 0 none, 1 some, 2 some of a
   'migration bridges' pair (the event protocol then runs its migration step)
------------------------------------------------------------------------- */

int BridgeEngine::rupture_flag(const std::vector<BridgeLinks::Rupture> &rupt) const
{
  if (rupt.empty()) return 0;
  if (!migration_on) return 1;
  const int *type = atom->type;
  for (const BridgeLinks::Rupture &r : rupt)
    if (input.lc(type[r.i], type[r.j]).migration == Capillary::MIGRATE_BRIDGES) return 2;
  return 1;
}

/* ----------------------------------------------------------------------
   after a re-neighbouring (collective): the links with the ghosts' liquid
   and counts and the new map; the young-laplace tables follow the radii
------------------------------------------------------------------------- */

void BridgeEngine::rebuild()
{
  check_border_group();
  links.rebuild();
  laws.update_tables();
}

/* ----------------------------------------------------------------------
   comm_modify group G: atoms outside G have no ghost copies, so a bridge of
   such an atom would be seen from one side only (its partner's rank would
   take it for removed, and the two records would part).  Every wet or
   bridged atom must be in G: checked at each re-neighbouring, O(own atoms),
   one reduction, only while comm_modify group is in use (issue 33, defect 2)
------------------------------------------------------------------------- */

void BridgeEngine::check_border_group()
{
  const int border = CapillaryCompat::border_group(comm);
  if (border == 0) return;
  const int bit = group->bitmask[border];
  const double *liq = atom->dvector[liquid_index];
  const int *mask = atom->mask;
  tagint bad = MAXTAGINT, badall;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(mask[i] & bit) && (liq[i] > 0.0 || fixb->nbridge[i] > 0))
      bad = MIN(bad, atom->tag[i]);
  MPI_Allreduce(&bad, &badall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (badall != MAXTAGINT)
    error->all(FLERR, "pair {}: atom {} is wet or bridged but not in group {} of 'comm_modify "
               "group', so it has no ghost copies and its bridges cannot be seen from its "
               "partners' ranks: put every wet atom in that group (with the group's atoms "
               "first: atom_modify first), or use 'comm_modify group all'",
               style(), badall, group->names[border]);
}

void BridgeEngine::ensure_map()
{
  if (links.stale()) rebuild();
}

/* ----------------------------------------------------------------------
   first force call of a run: is there liquid at all? initial bridges?
------------------------------------------------------------------------- */

void BridgeEngine::setup_liquid()
{
  need_setup = 0;
  fixb->comm_bytes = 0.0;
  fixb->comm_steps = 0;
  fixb->board_repeats = 0;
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
               style(), badall, vall);
  }
  // each value finite is not enough: the outputs sum them (1e308 on a few atoms)
  double sumall;
  MPI_Allreduce(&sum, &sumall, 1, MPI_DOUBLE, MPI_SUM, world);
  if (!std::isfinite(sumall))
    error->all(FLERR, "pair {}: the sum of d_liquid over all atoms is not finite ({}); the "
               "free liquid of some atoms is far too large", style(), sumall);
  // the model is on from the first step even with no wet atom yet: wet atoms that
  // arrive later (fix pour or deposit with fix capillary/wet) form bridges on contact
  // before the renumbering is followed: a one-sided bridge would pass for a removed atom
  check_border_group();
  removal.follow_renumbering();
  candidates.invalidate_payers();
  rebuild();
  fill_shares();
  // the initial distribution: once, at the set-up of the first run (among the atoms wet
  // then, none if none is), or at this run's if 'initial yes' was given again
  const int mode = input.initial_mode;
  const int distribute = (mode == LiquidInput::INITIAL_NEXT) ||
      (mode == LiquidInput::INITIAL_ONCE && !fixb->initialised);
  if (distribute && links.any_wet) {
    const double t0 = MPI_Wtime();
    const bigint before = fixb->nformed;
    candidates.initial();
    const EventProtocol::Census c =
        protocol.census(0, (int) !candidates.list().empty(), links.missing_partner, {0, 0},
                        candidates.oversize);
    if (c.missing) removal.end_bridges_of_removed_atoms();
    candidates.invalidate_payers();
    links.missing_partner = 0;
    protocol.max_rounds = 0;
    if (c.events) protocol.resolve({}, candidates.list(), 1);
    if (comm->me == 0)
      utils::logmesg(lmp, "pair {}: {} initial bridges between wet atoms, found in {:.3g} s "
                     "({} rounds of the payment rule)\n",
                     style(), fixb->nformed - before, MPI_Wtime() - t0, protocol.max_rounds);
  } else if (distribute && comm->me == 0) {
    utils::logmesg(lmp, "pair {}: no wet atom at the set-up of this run: no initial bridges; "
                   "bridges form on contact\n", style());
  }
  fixb->initialised = 1;
  if (mode == LiquidInput::INITIAL_NEXT) input.initial_mode = LiquidInput::INITIAL_ONCE;
  fixb->sync_carried();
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
      const int j = links.closest_partner(i, fixb->partner[i][m]);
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
               "atoms; increase the ghost cutoff (comm_modify cutoff) or, with comm_modify "
               "group, put every wet atom in that group", style());
}

/* ----------------------------------------------------------------------
   single(): the bridge terms of i-j, if a bridge links them
------------------------------------------------------------------------- */

void BridgeEngine::single(int i, int j, double rsq, double &fforce, double *out)
{
  out[0] = out[1] = out[2] = 0.0;
  if (!fixb || !liquid_active) return;
  links.single(i, j, rsq, fforce, out);
}

/* ---------------------------------------------------------------------- */

double BridgeEngine::drain_atoms(const std::vector<char> &drain)
{
  if (!fixb || liquid_index < 0) return 0.0;
  ensure_map();
  const double v = removal.drain_atoms(drain);
  candidates.invalidate_payers();
  fixb->invalidate_output();
  return v;
}

double BridgeEngine::memory_usage() const
{
  return links.memory_usage() + input.memory_usage();
}

/* ----------------------------------------------------------------------
   d_liquid is an absolute volume per atom; a LIGGGHTS deck gives the liquid
   as a percentage of the particle volume (surfaceLiquidContentInitial), and
   that number typed into d_liquid is most often larger than the particle
   itself.  Said once, before the reach (sized from the films) can stop the
   run on a bridge longer than the box.
------------------------------------------------------------------------- */

void BridgeEngine::warn_liquid_volume()
{
  if (volume_warned) return;
  const double *liq = atom->dvector[liquid_index];
  const double *radius = atom->radius;
  tagint bad = MAXTAGINT, badall;
  double val[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    const double vp = 4.0 * Capillary::PI / 3.0 * radius[i] * radius[i] * radius[i];
    if (liq[i] > vp && atom->tag[i] < bad) {
      bad = atom->tag[i];
      val[0] = liq[i];
      val[1] = vp;
    }
  }
  MPI_Allreduce(&bad, &badall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (badall == MAXTAGINT) return;
  volume_warned = 1;
  double all[2];
  if (bad != badall) val[0] = val[1] = 0.0;
  MPI_Allreduce(val, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0)
    error->warning(FLERR, "pair {}: atom {} has d_liquid {:.6g}, more than its own volume "
                   "4/3 pi r^3 = {:.6g}: d_liquid is an absolute volume per atom (distance^3 "
                   "units), not a percentage; LIGGGHTS's surfaceLiquidContent c (per cent of "
                   "the solid volume) is d_liquid = c/100 x 4/3 pi r^3 (reported once)",
                   style(), badall, all[0], all[1]);
}
