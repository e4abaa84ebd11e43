/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "reach": how far a bridge reaches, R_i + R_j + d_rupt
   with the largest radii of the types, and what that asks of the box and of
   the ghost atoms.  A bridge's partner is found among the ghosts, so the
   ghost cut-off (not the pair cut-off) must cover the reach plus the skin:
   it is raised for comm_modify mode single and for every collection of mode
   multi; the neighbour list, its bins and so the contact forces stay the
   parent style's.  Geometry the model cannot handle (a reach beyond half a
   periodic length, beyond the box, not finite) stops before LAMMPS builds
   ghosts for it.  In 2D the atoms lie in the x-y plane and z takes no part.
   Owns the reach and the largest contact cut-off seen in init_one.
   Calls: input (coefficients).  Called by: the facade (init).
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_REACH_H
#define LMP_CAPILLARY_REACH_H

#include "pointers.h"

#include <string>

namespace LAMMPS_NS {

class LiquidInput;

class BridgeReach : protected Pointers {
 public:
  BridgeReach(LAMMPS *, const LiquidInput &);
  // init_style: the reach of the wet type pairs, its checks, the ghost cut-offs
  void init(const double *maxrad_dynamic, const double *maxrad_frozen);
  // init_one: the contact cut-off must not wrap around a periodic box either
  // (checked on the last pair, when all are known)
  void check_cutoff(int i, int j, double cutoff, const std::string &cutoff_arg);
  double reach;    // the largest R_i + R_j + d_rupt of the wet type pairs

 private:
  const LiquidInput &input;
  double cutmax_seen;
  void check_box(int i, int j);
  void raise_ghost_cutoff();
};

}    // namespace LAMMPS_NS

#endif
