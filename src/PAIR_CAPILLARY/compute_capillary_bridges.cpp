/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   compute capillary/bridges: see compute_capillary_bridges.h.
------------------------------------------------------------------------- */

#include "compute_capillary_bridges.h"

#include "fix_capillary_bridge.h"
#include "capillary_bridge_engine.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

ComputeCapillaryBridges::ComputeCapillaryBridges(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), rows(nullptr), pair(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "Illegal compute capillary/bridges command: expected "
                      "'compute ID group capillary/bridges' (no arguments), got {} more",
               narg - 3);
  local_flag = 1;
  size_local_rows = 0;
  size_local_cols = NCOLS;
  array_local = nullptr;
}

ComputeCapillaryBridges::~ComputeCapillaryBridges()
{
  memory->destroy(rows);
}

/* ---------------------------------------------------------------------- */

void ComputeCapillaryBridges::init()
{
  pair = BridgeEngine::find(lmp);
  if (!pair)
    error->all(FLERR, "compute capillary/bridges requires pair_style granular/capillary or gran/hooke/history/capillary");
}

/* ----------------------------------------------------------------------
   rows: both IDs (lower first), gap, volume, capillary force magnitude
   (attractive), lubrication force (positive when repulsive), viscous
   dissipation rate f_vis v_n (>= 0, energy/time).  A bridge is
   listed when both of its atoms are in the group.
   Cost: O(bridges of the rank's atoms), no communication.
------------------------------------------------------------------------- */

void ComputeCapillaryBridges::compute_local()
{
  invoked_local = update->ntimestep;
  const FixCapillaryBridge *fixb = pair->store();
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  const int *mask = atom->mask;

  int n = 0;
  if (fixb && pair->liquid_on()) {
    pair->ensure_map();
    for (int pass = 0; pass < 2; pass++) {
      n = 0;
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & groupbit)) continue;
        for (int m = 0; m < fixb->nbridge[i]; m++) {
          const tagint jt = fixb->partner[i][m];
          if (jt < tag[i]) continue;    // listed by the lower ID
          if (pass == 0) {
            n++;
            continue;
          }
          double gap, fc, fl, diss;
          const int j = pair->bridge_state(i, m, gap, fc, fl, diss);
          if (j < 0)
            error->one(FLERR, "compute capillary/bridges: the partner {} of atom {} is not "
                       "among this rank's ghost atoms", jt, tag[i]);
          if (!(mask[j] & groupbit)) continue;
          double *row = rows[n++];
          row[ID1] = (double) tag[i];
          row[ID2] = (double) jt;
          row[GAP] = gap;
          row[VOLUME] = fixb->volume[i][m];
          row[FCAP] = fc;
          row[FLUB] = fl;
          row[DISS] = diss;
        }
      }
      if (pass == 0 && n > nmax) {
        nmax = n;
        memory->destroy(rows);
        memory->create(rows, nmax, (int) NCOLS, "capillary/bridges:rows");
      }
    }
  }
  size_local_rows = n;
  array_local = rows;
}

/* ---------------------------------------------------------------------- */

double ComputeCapillaryBridges::memory_usage()
{
  return (double) nmax * NCOLS * sizeof(double);
}
