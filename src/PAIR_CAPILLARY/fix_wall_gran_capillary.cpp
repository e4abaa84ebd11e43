/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   fix wall/gran/capillary -- see fix_wall_gran_capillary.h
------------------------------------------------------------------------- */

#include "fix_wall_gran_capillary.h"

#include "capillary_lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

// wallstyle values of FixWallGran (its .cpp enum, the same in 2021 and 2026 for planes)
static constexpr int XPLANE = 0, ZPLANE = 2, ZCYLINDER_2021 = 3;

/* ---------------------------------------------------------------------- */

FixWallGranCapillary::FixWallGranCapillary(LAMMPS *lmp, int narg, char **arg) :
    CapillaryWallGran(lmp, narg, arg), cylinder(0), cylr(0.0), wlo(0.0), whi(0.0),
    vwall{0.0, 0.0, 0.0}
{
  if (!wb->wet()) return;
  cylinder = (wallstyle == ZCYLINDER_2021) && CapillaryCompat::wall_cylinder_radius(this, cylr);
  // FixWallGran counts none of its own exchange values
  maxexchange += (use_history ? size_history : 0) + (peratom_flag ? size_peratom_cols : 0);
}

/* ---------------------------------------------------------------------- */

void FixWallGranCapillary::check_wall()
{
  if (wb->wet() && (wallstyle < XPLANE || (wallstyle > ZPLANE && !cylinder)))
    error->all(FLERR, "fix {}: liquid bridges need a plane wall (xplane, yplane, zplane{}); "
               "use fix wall/gran/region/capillary for region walls", style,
               CapillaryCompat::wall_cylinder_radius(this, cylr) ? ", zcylinder" : "");
}

/* ----------------------------------------------------------------------
   the wall's position and velocity with wiggle or shear as the parent
   moves it
------------------------------------------------------------------------- */

void FixWallGranCapillary::wall_of_step()
{
  wlo = lo;
  whi = hi;
  vwall[0] = vwall[1] = vwall[2] = 0.0;
  if (wiggle) {
    const double arg = omega * (update->ntimestep - time_origin) * dt;
    if (wallstyle == axis) {
      wlo = lo + amplitude - amplitude * cos(arg);
      whi = hi + amplitude - amplitude * cos(arg);
    }
    vwall[axis] = amplitude * omega * sin(arg);
  } else if (wshear) {
    vwall[axis] = vshear;
  }
}

/* ----------------------------------------------------------------------
   per atom: the nearer wall of the pair, as the parent chooses it (2021's
   zcylinder: the cylinder's surface)
------------------------------------------------------------------------- */

bool FixWallGranCapillary::wall_point(int i, double &gap, double *n, double *vw)
{
  const double *xi = atom->x[i];
  const double radius = atom->radius[i];
  vw[0] = vwall[0];
  vw[1] = vwall[1];
  vw[2] = vwall[2];
  if (cylinder) {
    // inside a cylinder of radius cylr about the z axis
    const double rxy = sqrt(xi[0] * xi[0] + xi[1] * xi[1]);
    if (!(rxy > 0.0)) return false;
    gap = cylr - rxy - radius;
    n[0] = -xi[0] / rxy;
    n[1] = -xi[1] / rxy;
    if (wshear && axis != 2) {
      // the rotating cylinder's surface velocity (tangential: no lubrication)
      vw[0] += vshear * xi[1] / rxy;
      vw[1] += -vshear * xi[0] / rxy;
      vw[2] = 0.0;
    }
  } else {
    const int d = wallstyle;
    const double del1 = xi[d] - wlo, del2 = whi - xi[d];
    if (del1 < del2) {
      gap = del1 - radius;
      n[d] = 1.0;
    } else {
      gap = del2 - radius;
      n[d] = -1.0;
    }
  }
  return true;
}

/* ----------------------------------------------------------------------
   global restart (the parent has none): the wall's liquid and counters
------------------------------------------------------------------------- */

void FixWallGranCapillary::write_restart(FILE *fp)
{
  double list[WallBridges::NGLOBAL];
  wb->write_restart_values(list);
  if (comm->me == 0) {
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), WallBridges::NGLOBAL, fp);
  }
}

void FixWallGranCapillary::restart(char *buf)
{
  wb->read_restart_values((const double *) buf);
}
