/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "candidates": where new bridges may form.
     - on contact: touching pairs of the parent style's neighbour list, both
       wet, whose type pair has capillary, not yet bridged, each able to pay
       its share (atoms that cannot pay the smallest share they could owe are
       skipped before their neighbours are looked at).  The owned atoms that
       can pay are a bit set kept between re-neighbourings: made from the
       list at each re-neighbouring and run set-up (O(own atoms)), updated
       for the atoms whose liquid this step's events changed (O(changed)),
       read in O(own atoms / 64 + payers) per step; made again whenever
       another unit changed liquid outside the events (invalidate_payers),
       and scanned afresh at every step where a unit outside the engine
       writes liquid between re-neighbourings (track_payers = 0: wall
       bridges, fix adapt);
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

#include <cstdint>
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
  // the payer set: 0 = scan the list at every step (the facade, at init)
  int track_payers;
  // liquid changed outside the events (removal, drainage): the set is made again
  void invalidate_payers() { pay_valid = 0; }
  // after the events: the owned or ghost atoms whose liquid or bridge count changed
  void liquid_changed(const std::vector<int> &atoms);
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
  // on_contact: atoms that can pay; a batch's touching pairs (payer, neighbour) and
  // which of them are wet
  std::vector<int> payers, touching_i, touching_j, wet_k;
  // the owned atoms of the list (listed) and those of them that can pay (paybits), one
  // bit per local index, valid while pay_valid and the list and indices are those of
  // pay_stamp (the re-neighbouring they were made at)
  std::vector<uint64_t> paybits, listed;
  int pay_valid;
  bigint pay_stamp;
  NeighList *pay_list;
  int pay_nlocal;
  // the payer test: i could pay the smallest share it could owe.  The smallest share i
  // could pay is V_min R_i / (R_i + R_max), less a margin for round-off (1e-12, far
  // above the rounding of the product form used here, which spares a division per
  // atom: the test only skips atoms that cannot pay)
  int can_pay(double li, double ri, int ti) const
  {
    return (li > 0.0) & !(li * (ri + rmax_all) < (1.0 - 1e-12) * vmin_type[ti] * ri);
  }
  int make_payers(NeighList *list);
  Capillary::BridgeShares shares(const Capillary::LiquidCoeff &, int i, int j);
};

}    // namespace LAMMPS_NS

#endif
