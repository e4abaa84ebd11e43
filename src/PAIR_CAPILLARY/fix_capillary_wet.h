/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   fix capillary/wet: atoms of the group created while the fix exists
   (fix pour, fix deposit, create_atoms, ...) start with free liquid V, which
   is counted as liquid added.  See doc/fix_capillary_wet.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(capillary/wet,FixCapillaryWet);
// clang-format on
#else

#ifndef LMP_FIX_CAPILLARY_WET_H
#define LMP_FIX_CAPILLARY_WET_H

#include "fix.h"

namespace LAMMPS_NS {

class FixCapillaryWet : public Fix {
 public:
  FixCapillaryWet(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;

  double vliquid;    // free liquid given to each new atom of the group
};

}    // namespace LAMMPS_NS

#endif
#endif
