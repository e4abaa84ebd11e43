/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Internal fix CAPILLARY/BRIDGE: the store of liquid bridges.

   A bridge is a first-class record on BOTH of its atoms (partner tag and
   volume), like a bond with newton_bond off.  The records move with the
   atoms (exchange), survive sorting and restarts, and are independent of
   the neighbour list, so a bridge lives on past the skin until its gap
   exceeds the rupture distance.  Created and owned by pair_style
   granular/capillary; users read its outputs (see doc/design.md).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(CAPILLARY/BRIDGE,FixCapillaryBridge);
// clang-format on
#else

#ifndef LMP_FIX_CAPILLARY_BRIDGE_H
#define LMP_FIX_CAPILLARY_BRIDGE_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixCapillaryBridge : public Fix {
 public:
  FixCapillaryBridge(class LAMMPS *, int, char **);
  ~FixCapillaryBridge() override;
  int setmask() override;

  // per-atom bridge records, sized atom->nmax x maxbridge
  int maxbridge;
  int *nbridge;         // number of bridges of each atom (ghosts: via forward comm)
  tagint **partner;     // partner atom ID of each bridge
  double **volume;      // liquid volume of each bridge
  double **share;       // the part of it this atom paid (returned to it if the partner goes)
  // per-atom liquid bookkeeping (owned atoms; move with the atoms)
  double *carried;      // free liquid + own shares: what leaves with the atom if it is removed
  tagint *selftag;      // the atom's ID when last seen, to follow renumbering (0 = new atom)

  // global state, identical on every rank; written to restart
  bigint nformed, nruptured, ndrained;    // cumulative bridge events
  bigint nended;                          // bridges ended because the partner was removed
  double vdrained;                        // liquid removed from the system by drainage
  int initialised;                        // 1 once the initial distribution was made
  int liquid_index;                       // index of d_liquid in atom->dvector (set by pair)
  double vremoved_local;                  // liquid of atoms removed on this rank (not global)
  // bridge records of atoms removed on this rank (not global): with nended, each bridge
  // ended by a removal counts twice, (records removed + nended) / 2 of them once the
  // survivors have ended theirs (fix agglomerate's bond count)
  double nrec_removed_local;
  // owned slots as this fix last saw them: LAMMPS's copy, exchange and create hooks keep it
  // equal to nlocal; delete_atoms group all and read_dump purge set nlocal = 0 without a
  // hook, and the slots [nlocal, nlocal_seen) then hold atoms that are gone (drop_unseen())
  int nlocal_seen;
  void drop_unseen(int from);
  double vadded_local;                    // liquid given to new atoms on this rank
  // energy tallies (pair_style ... tally yes): the work of the capillary and lubrication
  // forces on this rank's atoms so far (summed for output and restart), this step's
  // bridge forces on each local and ghost atom and the last step's on each owned one
  // (6 doubles each: capillary xyz, lubrication xyz; allocated only when on)
  double wcap_local, wlub_local;
  int tally;
  int tally_warned;    // outputs 14-15 read without 'tally yes' (warned once)
  // the liquid rules acting (outputs 16-18), this rank's part, summed for output and
  // restart: liquid sent by ruptures into other bridges (migration bridges), bridges that
  // took their type pair's cap (formed at it, or filled to it by migration; counted by
  // the owner of the lower ID), liquid the cap kept in the films (out of a new bridge, or
  // the excess of migration sent back)
  double vmigrated_local, ncapped_local, vcapped_local;
  double **ftally, **fprev;
  void enable_tally(int on);
  int tally_asked = 0;    // 'tally yes' was given (the tallies run only with liquid as well)

  int add_bridge(int i, tagint jtag, double v, double s);    // 0 if full
  int remove_bridge(int i, tagint jtag, double &v);          // 0 if absent
  int find_bridge(int i, tagint jtag) const                  // slot or -1
  {
    const tagint *p = partner[i];
    for (int m = 0, n = nbridge[i]; m < n; m++)
      if (p[m] == jtag) return m;
    return -1;
  }
  double removed_liquid();    // liquid removed with atoms, all ranks (collective)
  double added_liquid();      // liquid given to new atoms, all ranks (collective)
  void sync_carried();        // carried = free + own shares (+ wall bridges), every owned atom
  // the wet wall fixes (fix wall/gran/capillary, wall/gran/region/capillary), found
  // through modify: their bridges and wall liquid are part of the balance (output 8)
  std::vector<class WallBridges *> wall_units() const;

  void update_output();    // copy counts into vector_atom

  void grow_arrays(int) override;
  void set_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double compute_vector(int) override;
  // the outputs changed (bridge events, drainage, removal): compute_vector sums again
  void invalidate_output() { vector_stamp = -1; }
  double memory_usage() override;

  // what the forward comm sends: free liquid and bridge count (2 doubles per ghost), the
  // previous IDs (renumbering) or a per-atom flag (drainage), 1 double each; or, after
  // events, liquid and count of the atoms marked changed only (3 doubles each: offset,
  // liquid, count; the dense form when that is no shorter)
  void mark_changed(int i);
  void clear_changed();
  const std::vector<int> &changed_atoms() const { return changed_list; }
  enum { COMM_LIQUID, COMM_SELFTAG, COMM_FLAG, COMM_CHANGED };
  int comm_mode;
  std::vector<tagint> flag;    // per local and ghost atom, for COMM_FLAG

  // the event protocol's message board (capillary_message_board.h), carried from ghost copies
  // to owners by this fix's fixed-size reverse comm (comm_reverse doubles per atom); or,
  // for the energy tallies, the bridge forces on ghost copies (6 doubles per atom)
  class MessageBoard *board;
  enum { REVERSE_BOARD, REVERSE_TALLY };
  int comm_rmode;

  // bytes this rank packed for the liquid model's communication since the run started
  // (neighbour comms, self copies of periodic images included, and the payloads of its
  // collectives), and the force calls they cover; global vector elements 12 and 13
  double comm_bytes;
  bigint comm_steps;
  // deliveries of the message board repeated because a swap had more messages than its
  // capacity (comm_reverse doubles per atom) since the run started: element 19, the same
  // on every rank (the repeat is decided by a reduction)
  bigint board_repeats;

 private:
  double *nbridge_out;    // per-atom output (a double copy of nbridge)
  int *leaving;           // 1 between pack_exchange() and the copy that closes the slot
  int nmax_grown;         // size of the per-atom arrays
  bool outside_box(int i) const;
  // compute_vector: the reduced values of this step, one reduction for all elements
  // during a run (outside a run every call sums again: set may have changed d_liquid)
  double vector_cache[19];
  bigint vector_stamp;
  std::vector<char> changed;
  std::vector<int> changed_list;
};

}    // namespace LAMMPS_NS

#endif
#endif
