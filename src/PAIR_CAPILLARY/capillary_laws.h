/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "laws": the capillary force law of every type pair
   with its own data, made after mixing.  The default law (Richefeu et al.
   2006) runs from constants cached per bridge (capillary_kernel.h, in the
   links' hot loop); Willett et al. (2000) and Rabinovich et al. (2005) from
   their closed forms (capillary_models.h); a young-laplace type pair owns an
   interpolated table of the numerical Young-Laplace force
   (capillary_yl_table.h), built for its own mixed coefficients and for the
   radii of its types present now, and extended when atoms of other sizes
   (or of a type absent until then) arrive.  Also the time-step warning:
   the critical steps of the contact and lubrication dashpots.
   Calls: input (coefficients).  Called by: the facade (init, update at
   re-neighbouring, warning) and links (the force of a non-default law).
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_LAWS_H
#define LMP_CAPILLARY_LAWS_H

#include "pointers.h"

#include "capillary_yl_table.h"

#include <functional>
#include <memory>
#include <vector>

namespace LAMMPS_NS {

class LiquidInput;

class BridgeLaws : protected Pointers {
 public:
  BridgeLaws(LAMMPS *, const LiquidInput &);

  // after mixing (the last init_one) and after every re-neighbouring: every
  // young-laplace type pair has a table that covers the radii of its types present
  // now (collective: one reduction of the per-type radius extremes, and only when
  // some type pair uses young-laplace; a table is built only when none covers)
  void update_tables();
  int any_table_law() const { return has_yl; }

  // the capillary force magnitude (>= 0, attractive) of a non-default law for the
  // bridge of volume vb between atoms i and j (local or ghost) at gap gap
  double closed_form(int model, double gap, int i, int j, double vb, tagint jtag) const;

  // WARNING if dt exceeds the critical step of the stiffest contact spring-dashpot or
  // lubrication dashpot on the lightest pair; contact_step(i, j, meff) is the parent's
  // contact step for a type pair (HUGE_VAL if unknown)
  void stability_warning(const std::function<double(int, int, double)> &contact_step);

 private:
  const LiquidInput &input;
  int has_yl;
  struct Table {
    double theta, vmin, vmax, rmax;    // what it covers
    Capillary::YoungLaplace::Table table;
  };
  std::vector<std::shared_ptr<Table>> tables;    // built so far (type pairs may share one)
  std::vector<std::shared_ptr<Table>> table_of;    // per type pair (ntypes+1)^2, or null
};

}    // namespace LAMMPS_NS

#endif
