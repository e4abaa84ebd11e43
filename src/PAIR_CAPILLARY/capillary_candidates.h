/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "candidates": where new bridges may form.
     - on contact: touching pairs of the parent style's neighbour list, both
       wet, whose type pair has capillary, not yet bridged, each able to pay
       its share (atoms that cannot pay the smallest share they could owe are
       skipped before their neighbours are looked at);
     - the initial distribution: every pair of wet atoms whose gap is at most
       d_rupt, found in cells of the bridge reach among the wet local and
       ghost atoms: O(wet atoms), never all pairs.
   The volume and shares of each candidate follow its type pair's rule
   (fixed V_b, or a fraction of the two films at the start of the step;
   capillary_liquid_rules.h), capped at 'max' or, for film pairs without
   it, at the implicit cap the reach is sized for; the first candidate the
   implicit cap cuts is noted for the census's one-time WARNING.
   Owns the largest radius and the smallest new-bridge volume of each type
   (from init), this step's candidates and the lowest-ID capped one.
   Calls: input (coefficients), the store (existing bridges), the liquid
   rules.  Called by:
   the facade; the event protocol reads the candidates.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_CANDIDATES_H
#define LMP_CAPILLARY_CANDIDATES_H

#include "pointers.h"

#include "capillary_coeffs.h"
#include "capillary_liquid_rules.h"

#include <vector>

namespace LAMMPS_NS {

class FixCapillaryBridge;
class LiquidInput;
class NeighList;

class BridgeCandidates : protected Pointers {
 public:
  BridgeCandidates(LAMMPS *, const LiquidInput &);
  struct Candidate {
    int i, j;            // i owned, j owned or ghost
    double v, si, sj;    // volume, shares of i and j
  };
  // the per-type extremes the search needs (init: the parent's largest radii per type)
  void init(const double *maxrad_dynamic, const double *maxrad_frozen,
            FixCapillaryBridge *store, int liquid_index);
  double rmax_all;    // the largest radius of any type

  // touch: the parent's contact flags of list (FixNeighHistory::firstflag), or nullptr
  void on_contact(NeighList *list, int **touch);
  void initial();
  void clear()
  {
    cand.clear();
    oversize.lo = 0;
  }
  const std::vector<Candidate> &list() const { return cand; }

  // the lowest-ID film candidate of this step whose volume F (L_i + L_j) the implicit
  // cap cut (v: uncapped, bound: the cap; lo = 0: none): the census warns once; with
  // bound 0 (no cap fixed: liquid came from outside the model) it stops the run
  struct Oversize {
    tagint lo, hi;
    double v, bound;
    int ti, tj;
  };
  Oversize oversize;

 private:
  const LiquidInput &input;
  FixCapillaryBridge *fixb;
  int liquid_index;
  std::vector<double> vmin_type;    // smallest new-bridge volume of any wet pair of a type
  std::vector<Candidate> cand;
  std::vector<int> payers, touching_j;    // on_contact: atoms that can pay, touching neighbours
  Capillary::BridgeShares shares(const Capillary::LiquidCoeff &, int i, int j);
};

}    // namespace LAMMPS_NS

#endif
