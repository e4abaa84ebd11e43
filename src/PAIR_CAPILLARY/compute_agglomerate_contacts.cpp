/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   compute agglomerate/contacts: see compute_agglomerate_contacts.h.
------------------------------------------------------------------------- */

#include "compute_agglomerate_contacts.h"

#include "fix_agglomerate.h"
#include "fix_capillary_bridge.h"
#include "capillary_bridge_engine.h"
#include "pair.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

ComputeAgglomerateContacts::ComputeAgglomerateContacts(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), scale(1.0), fixagg(nullptr), engine(nullptr)
{
  if (narg < 4)
    error->all(FLERR, "Illegal compute agglomerate/contacts command: expected "
                      "'compute ID group agglomerate/contacts fix-ID [scale F]'");
  fix_id = arg[3];
  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "scale") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal compute agglomerate/contacts command: scale needs a value");
      scale = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(scale > 0.0) || !std::isfinite(scale))
        error->all(FLERR, "Illegal compute agglomerate/contacts command: scale {} must be > 0",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal compute agglomerate/contacts command: unknown keyword '{}'",
                 arg[iarg]);
    }
  }
  vector_flag = 1;
  size_vector = 3;
  extvector = 0;
  vector = new double[3];
  vector[0] = vector[1] = vector[2] = 0.0;
}

ComputeAgglomerateContacts::~ComputeAgglomerateContacts()
{
  delete[] vector;
}

/* ---------------------------------------------------------------------- */

void ComputeAgglomerateContacts::init()
{
  const int ifix = modify->find_fix(fix_id);
  if (ifix < 0)
    error->all(FLERR, "compute agglomerate/contacts: fix ID '{}' does not exist", fix_id);
  fixagg = dynamic_cast<FixAgglomerate *>(modify->fix[ifix]);
  if (!fixagg)
    error->all(FLERR, "compute agglomerate/contacts: fix '{}' is a fix {}, not a fix agglomerate",
               fix_id, modify->fix[ifix]->style);
  engine = BridgeEngine::find(lmp);
  if (!engine)
    error->all(FLERR, "compute agglomerate/contacts requires pair_style granular/capillary or gran/hooke/history/capillary");
}

/* ----------------------------------------------------------------------
   walk the pair's neighbour list: each touching pair of group atoms with
   exactly one agglomerate member and a dry partner (no liquid, no bridge)
   contributes the contact force that single() reports.  The list belongs
   to the pair and is current whenever forces are
------------------------------------------------------------------------- */

void ComputeAgglomerateContacts::compute_vector()
{
  invoked_vector = update->ntimestep;
  // the ghosts' membership, from their owners (1 double per ghost)
  fixagg->share_membership();
  Pair *pair = engine->pair();
  NeighList *list = pair->list;
  const FixCapillaryBridge *fixb = engine->store();
  const double *liq = atom->dvector[fixb->liquid_index];
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;

  double one[3] = {0.0, 0.0, 0.0};
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const bool iin = fixagg->is_member(i);
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      // without newton a pair with a ghost is listed on two ranks
      if (j >= nlocal && !newton && tag[i] > tag[j]) continue;
      // the cheap tests first: most listed pairs do not touch
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum) continue;
      const bool jin = fixagg->is_member(j);
      if (iin == jin) continue;
      const int dry = iin ? j : i;
      if (liq[dry] > 0.0 || fixb->nbridge[dry] > 0) continue;
      double fforce = 0.0;
      pair->single(i, j, type[i], type[j], rsq, 1.0, 1.0, fforce);
      one[0] += fforce * sqrt(rsq);    // normal force, positive when repulsive
      one[1] += pair->svector[3];      // magnitude of the tangential force
      one[2] += 1.0;
    }
  }
  double all[3];
  MPI_Allreduce(one, all, 3, MPI_DOUBLE, MPI_SUM, world);
  vector[2] = all[2];
  vector[0] = all[2] > 0.0 ? all[0] / all[2] / scale : 0.0;
  vector[1] = all[2] > 0.0 ? all[1] / all[2] / scale : 0.0;
}
