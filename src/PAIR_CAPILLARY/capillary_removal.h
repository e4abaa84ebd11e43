/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "removal": bridges whose partner is gone, and liquid
   that leaves for good.
     - removed atoms (delete_atoms, fix evaporate, lost through a boundary):
       each survivor ends its record and takes back the share it paid; the
       pair of IDs goes to a rank chosen by the IDs (comm->rendezvous) to
       tell a removed partner (reported once) from a short ghost cut-off
       (reported from both atoms: an ERROR);
     - renumbered atoms (delete_atoms compress yes, reset_atom_ids): every
       record follows its partner from the old ID to the new one;
     - drainage (fix agglomerate): the flagged atoms lose their bridges and
       free liquid, and their partners the records of those bridges.
   Owns nothing between calls.
   Calls: the store (records), links (map lookups, links made again).
   Called by: the facade.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_REMOVAL_H
#define LMP_CAPILLARY_REMOVAL_H

#include "pointers.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class BridgeLinks;
class FixCapillaryBridge;

class BridgeRemoval : protected Pointers {
 public:
  BridgeRemoval(LAMMPS *, const std::string &style, BridgeLinks &);
  void attach(FixCapillaryBridge *store, int liquid_index);
  // collective; at the start of a run (one reduction when nothing changed)
  void follow_renumbering();
  // collective; on steps where some bridge partner is not among the ghosts
  void end_bridges_of_removed_atoms();
  // collective; the map must be current.  Returns the drained volume (all ranks).
  double drain_atoms(const std::vector<char> &drain);
  // the IDs of a bridge whose partner is not among the ghosts (rendezvous record)
  struct MissingPair {
    tagint lo, hi;
    bool operator<(const MissingPair &o) const { return lo < o.lo || (lo == o.lo && hi < o.hi); }
  };

 private:
  std::string style_name;
  BridgeLinks &links;
  FixCapillaryBridge *fixb;
  int liquid_index;
  void end_bridge_to_removed(int i, int m);
  tagint reported_twice(std::vector<MissingPair> &pairs);
};

}    // namespace LAMMPS_NS

#endif
