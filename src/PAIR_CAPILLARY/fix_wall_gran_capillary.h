/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   fix wall/gran/capillary: LAMMPS's fix wall/gran (plane walls; the
   zcylinder of LAMMPS 2021) with liquid bridges between the wall and wet
   spheres.  Every argument of fix wall/gran, then the liquid words (from
   'capillary' on).  The contact force is the parent's own post_force; the
   bridges (capillary_wall_bridges.h) add theirs.  Without liquid words it is
   fix wall/gran, bit for bit.  Doc: doc/fix_wall_gran_capillary.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/gran/capillary,FixWallGranCapillary);
// clang-format on
#else

#ifndef LMP_FIX_WALL_GRAN_CAPILLARY_H
#define LMP_FIX_WALL_GRAN_CAPILLARY_H

#include "capillary_wall_gran.h"
#include "fix_wall_gran.h"

namespace LAMMPS_NS {

// the liquid side, outputs and per-atom data: CapillaryWallGran (capillary_wall_gran.h)
class FixWallGranCapillary : public CapillaryWallGran<FixWallGran> {
 public:
  FixWallGranCapillary(class LAMMPS *, int, char **);

  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  int cylinder;    // LAMMPS 2021's zcylinder
  double cylr;
  double wlo, whi, vwall[3];    // this step's walls and their velocity
  void wall_of_step() override;
  bool wall_point(int, double &, double *, double *) override;
  void check_wall() override;    // a plane (or 2021's zcylinder)
};

}    // namespace LAMMPS_NS

#endif
#endif
