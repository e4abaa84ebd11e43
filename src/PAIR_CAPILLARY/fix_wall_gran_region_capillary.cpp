/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   fix wall/gran/region/capillary -- see fix_wall_gran_region_capillary.h
------------------------------------------------------------------------- */

#include "fix_wall_gran_region_capillary.h"

#include "capillary_lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "region.h"
#include "update.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

FixWallGranRegionCapillary::FixWallGranRegionCapillary(LAMMPS *lmp, int narg, char **arg) :
    CapillaryWallGran(lmp, narg, arg), region_now(nullptr), moving(0)
{
}

/* ----------------------------------------------------------------------
   the region of this step (the parent's post_force has moved a dynamic one)
------------------------------------------------------------------------- */

void FixWallGranRegionCapillary::wall_of_step()
{
  region_now = CapillaryCompat::find_region(domain, idregion);
  if (!region_now) error->all(FLERR, "fix {}: region {} does not exist", style, idregion);
  moving = region_now->dynamic_check();
}

/* ----------------------------------------------------------------------
   per atom: the nearest point of the region's surface within the atom's
   reach (contact for a wet atom, R + d_rupt for a bridged one), taken as a
   plane there; the surface's velocity at that point for a moving region
------------------------------------------------------------------------- */

bool FixWallGranRegionCapillary::wall_point(int i, double &gap, double *n, double *vw)
{
  double *xi = atom->x[i];
  const double radius = atom->radius[i];
  const int nc = region_now->surface(xi[0], xi[1], xi[2], radius + wb->reach(i));
  int ic = -1;
  for (int k = 0; k < nc; k++)
    if (ic < 0 || region_now->contact[k].r < region_now->contact[ic].r) ic = k;
  if (ic < 0 || !(region_now->contact[ic].r > 0.0)) return false;
  const double r = region_now->contact[ic].r;
  n[0] = region_now->contact[ic].delx / r;
  n[1] = region_now->contact[ic].dely / r;
  n[2] = region_now->contact[ic].delz / r;
  if (moving) region_now->velocity_contact(vw, xi, ic);
  gap = r - radius;
  return true;
}

/* ----------------------------------------------------------------------
   global restart: wet, [size][the parent's size][the parent's bytes (the
   region's motion)][the wall's liquid and counters]; dry, the parent's own
------------------------------------------------------------------------- */

void FixWallGranRegionCapillary::write_restart(FILE *fp)
{
  if (!wb->wet()) {
    FixWallGranRegion::write_restart(fp);
    return;
  }
  double list[WallBridges::NGLOBAL];
  wb->write_restart_values(list);
  if (comm->me != 0) return;
  // the parent writes [int len][len bytes] to a file: take them from a memory stream
  char *mem = nullptr;
  size_t memlen = 0;
  FILE *ms = open_memstream(&mem, &memlen);
  if (!ms) error->one(FLERR, "fix {}: cannot write the restart data", style);
  FixWallGranRegion::write_restart(ms);
  fclose(ms);
  int plen = 0;
  if (memlen >= sizeof(int)) memcpy(&plen, mem, sizeof(int));
  const int size = (int) (sizeof(int) + plen + sizeof(list));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&plen, sizeof(int), 1, fp);
  if (plen > 0) fwrite(mem + sizeof(int), 1, plen, fp);
  fwrite(list, sizeof(double), WallBridges::NGLOBAL, fp);
  free(mem);
}

void FixWallGranRegionCapillary::restart(char *buf)
{
  if (!wb->wet()) {
    FixWallGranRegion::restart(buf);
    return;
  }
  int plen = 0;
  memcpy(&plen, buf, sizeof(int));
  // the parent reads its bytes in place: copy them to aligned memory first
  std::vector<double> parent((plen + sizeof(double) - 1) / sizeof(double) + 1);
  memcpy(parent.data(), buf + sizeof(int), plen);
  FixWallGranRegion::restart((char *) parent.data());
  double list[WallBridges::NGLOBAL];
  memcpy(list, buf + sizeof(int) + plen, sizeof(list));
  wb->read_restart_values(list);
}
