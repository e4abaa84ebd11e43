/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   fix wall/gran/region/capillary: LAMMPS's fix wall/gran/region with liquid
   bridges between the region's surface and wet spheres.  Every argument of
   fix wall/gran/region, then the liquid words (from 'capillary' on).  The
   contact force is the parent's own post_force; the bridges
   (capillary_wall_bridges.h) add theirs, one per atom, to the nearest point
   of the region's surface, taken as flat there.  Without liquid words it is
   fix wall/gran/region, bit for bit.  Doc: doc/fix_wall_gran_capillary.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/gran/region/capillary,FixWallGranRegionCapillary);
// clang-format on
#else

#ifndef LMP_FIX_WALL_GRAN_REGION_CAPILLARY_H
#define LMP_FIX_WALL_GRAN_REGION_CAPILLARY_H

#include "capillary_wall_gran.h"
#include "fix_wall_gran_region.h"

namespace LAMMPS_NS {

// the liquid side, outputs and per-atom data: CapillaryWallGran (capillary_wall_gran.h)
class FixWallGranRegionCapillary : public CapillaryWallGran<FixWallGranRegion> {
 public:
  FixWallGranRegionCapillary(class LAMMPS *, int, char **);

  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  class Region *region_now;    // this step's region
  int moving;                  // ... and whether it moves
  void wall_of_step() override;
  bool wall_point(int, double &, double *, double *) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
