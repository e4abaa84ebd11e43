/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, unit "reach" -- see capillary_reach.h
------------------------------------------------------------------------- */

#include "capillary_reach.h"

#include "capillary_input.h"
#include "capillary_lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "neighbor.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using Capillary::LiquidCoeff;

/* ---------------------------------------------------------------------- */

BridgeReach::BridgeReach(LAMMPS *lmp, const LiquidInput &in) :
    Pointers(lmp), reach(0.0), input(in), cutmax_seen(0.0)
{
}

/* ----------------------------------------------------------------------
   the reach of the wet type pairs: largest radii of the two types (atoms
   present and those fixes will insert, as the parent style counts them)
   plus the pair's d_rupt
------------------------------------------------------------------------- */

void BridgeReach::init(const double *maxrad_dynamic, const double *maxrad_frozen)
{
  const int ntypes = input.ntypes();
  reach = 0.0;
  int ireach = 0, jreach = 0;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const LiquidCoeff &c = input.lc(i, j);
      if (!c.cap) continue;
      const double ri = MAX(maxrad_dynamic[i], maxrad_frozen[i]);
      const double rj = MAX(maxrad_dynamic[j], maxrad_frozen[j]);
      // the largest bridge the pair can hold (its cap, V_b, or the film bound)
      if (ri + rj + c.dreach > reach) {
        reach = ri + rj + c.dreach;
        ireach = i;
        jreach = j;
      }
    }
  if (ireach == 0) return;
  check_box(ireach, jreach);
  raise_ghost_cutoff();
}

/* ----------------------------------------------------------------------
   the ghost cut-off covers the reach plus the skin: comm_modify cutoff in
   mode single; in mode multi the cut-off of every collection (LAMMPS sizes
   them for contacts only), as comm_modify cutoff/multi would set it
------------------------------------------------------------------------- */

void BridgeReach::raise_ghost_cutoff()
{
  const double need = reach + neighbor->skin;
  if (comm->mode == 0) {
    if (need > comm->cutghostuser) {
      comm->cutghostuser = need;
      if (comm->me == 0)
        utils::logmesg(lmp, "pair {}: ghost cutoff set to {:.8g} (largest bridge reach {:.8g} + "
                       "skin)\n", input.style(), comm->cutghostuser, reach);
    }
    return;
  }
  const int n = CapillaryCompat::raise_multi_cutoff(comm, neighbor, memory, atom->ntypes, need);
  if (n && comm->me == 0)
    utils::logmesg(lmp, "pair {}: ghost cutoff of {} {} set to {:.8g} (largest bridge reach "
                   "{:.8g} + skin)\n", input.style(), n,
                   comm->mode == 2 ? "atom types" : "collections", need, reach);
}

/* ----------------------------------------------------------------------
   geometry the bridge model cannot handle, stopped before LAMMPS builds
   ghosts for it: a bridge longer than half a periodic length would link an
   atom to two images of one partner, and a reach beyond the whole box (an
   absurd bridge volume) would make every wet pair a bridge and the ghost
   region of every rank the whole system or, periodic, many images of it
------------------------------------------------------------------------- */

void BridgeReach::check_box(int i, int j)
{
  const char *dim = "xyz";
  const double *prd = domain->prd;
  const double skin = neighbor->skin;
  const LiquidCoeff &c = input.lc(i, j);
  if (!std::isfinite(reach))
    error->all(FLERR, "pair {}: the bridge reach of types {} {} is not finite (bridge volume "
               "{})", input.style(), i, j, c.vreach);
  // in 2D (dimension 2) the atoms lie in the x-y plane: z takes no part
  const int ndim = domain->dimension;
  for (int d = 0; d < ndim; d++) {
    if (domain->periodicity[d] && 2.0 * (reach + skin) > prd[d])
      error->all(FLERR, "pair {}: the bridge reach {:.6g} (types {} {}: 2 R_max + d_rupt, "
                 "d_rupt = {:.6g} for the largest bridge volume {:.6g}) plus the skin {:.6g} is "
                 "more than half the periodic box length {:.6g} in {}: a bridge could link an "
                 "atom to two images of its partner; use a longer box or a smaller volume",
                 input.style(), reach, i, j, c.dreach, c.vreach, skin, prd[d], dim[d]);
  }
  const double lmax = MAX(prd[0], MAX(prd[1], ndim == 3 ? prd[2] : 0.0));
  if (reach > lmax)
    error->all(FLERR, "pair {}: the bridge reach {:.6g} (types {} {}: d_rupt = {:.6g} for the "
               "largest bridge volume {:.6g}) is longer than the box ({:.6g} x {:.6g} x {:.6g}): "
               "every pair of wet atoms would be bridged; check the bridge volume", input.style(),
               reach, i, j, c.dreach, c.vreach, prd[0], prd[1], prd[2]);
}

/* ----------------------------------------------------------------------
   the contact cut-off must not wrap around a periodic box either: an absurd
   cutoff would make LAMMPS build many images
------------------------------------------------------------------------- */

void BridgeReach::check_cutoff(int i, int j, double cutoff, const std::string &cutoff_arg)
{
  if (i == 1 && j == 1) cutmax_seen = 0.0;
  cutmax_seen = MAX(cutmax_seen, cutoff);
  if (i == atom->ntypes && j == atom->ntypes) {
    const char *dim = "xyz";
    for (int d = 0; d < domain->dimension; d++)
      if (domain->periodicity[d] && 2.0 * (cutmax_seen + neighbor->skin) > domain->prd[d])
        error->all(FLERR, "pair {}: the pair cut-off {:.6g} plus the skin {:.6g} is more than "
                   "half the periodic box length {:.6g} in {}{}", input.style(), cutmax_seen,
                   neighbor->skin, domain->prd[d], dim[d],
                   cutoff_arg.empty() ? " (the cut-off is twice the largest radius)"
                                      : "; check the cutoff argument of pair_style");
  }
}
