/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   fix agglomerate: follows the wet agglomerate, the largest set of
   particles linked by capillary bridges of pair_style granular/capillary.
   Every N steps it finds the connected components of the bridge graph,
   counts lost and formed bonds and particles that left (breakage M_b in
   three readings: every loss, initial bonds lost, net loss; erosion M_e),
   measures the elongation M_g = ln(l/D) and ln(l/D0) from the gyration
   tensor, and (drain yes) removes the liquid of wet particles that left.
   See doc/fix_agglomerate.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(agglomerate,FixAgglomerate);
// clang-format on
#else

#ifndef LMP_FIX_AGGLOMERATE_H
#define LMP_FIX_AGGLOMERATE_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixAgglomerate : public Fix {
 public:
  FixAgglomerate(class LAMMPS *, int, char **);
  ~FixAgglomerate() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;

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
  double memory_usage() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // for compute agglomerate/contacts: membership of owned and ghost atoms at the last
  // analysis; share_membership() (collective) gives the ghosts their owners' flags
  void share_membership();
  bool is_member(int i) const { return inagg[i] > 0.5; }

  // indices of the global vector (0-based here, 1-based in f_ID[k]); users' decks name
  // them, so new elements go at the end
  enum {
    NAGG, NWET0, NBOND, NBOND0, NBOND_LOST, NBOND_FORMED, NLOST, MB, ME, MG, LONG_AXIS,
    MEAN_DIAM, VDRAINED, COMX, COMY, COMZ, NCLUSTER, LIQUID0, ROUNDS, BYTES,
    MB_EVERY, MB_INITIAL, MB_NET, NBOND0_LOST, MG0, MEAN_DIAM0, NOUT
  };
  // which reading of M_b element MB (f_ID[8]) gives (keyword breakage)
  enum { BREAK_INITIAL, BREAK_EVERY, BREAK_NET };

 private:
  int drain;                     // 1: wet particles that leave lose their liquid
  int breakage;                  // BREAK_*: the reading of M_b in f_ID[8]
  class BridgeEngine *pair;    // the bridge engine of the pair style
  double *state;                 // per atom: 0 not wet at start, 1 initial member, 2 left,
                                 // 3 created after the start (NEW_ATOM)
  static constexpr double NEW_ATOM = 3.0;
  double *inagg;                 // per atom output: 1 in the agglomerate, else 0

  // per atom, for the reading "initial bonds lost": the partners of the bonds of the
  // first analysis, each bond kept once, on its lower-ID atom (nbond0_atom[i] of them in
  // bond0[i][0..]); bond0 has ncol0 columns (the largest count of any atom, >= 1), the
  // same on every rank.  aggtag: the atom's ID when last seen (0: not yet), so that the
  // partners follow a renumbering of the atom IDs
  int *nbond0_atom;
  tagint **bond0;
  tagint *aggtag;
  int ncol0;
  int have_bond0;                // 0: the initial bonds are unknown (restart of an older
                                 // version): their reading is output as -1

  // the analysis' per-atom scratch, owned and ghost atoms: component label (the lowest
  // ID of the component, 0 for atoms that are not nodes) and the lattice shift that
  // makes the component contiguous (position x + shift . box vectors)
  std::vector<tagint> label;
  std::vector<int> shift;
  enum { COMM_LABEL, COMM_MEMBER, COMM_AGGTAG };
  int comm_mode;
  double bytes;                  // packed by this rank in the current analysis

  // global state, identical on every rank, written to restart
  int initialised;
  bigint nwet0, nbond0, nlost;
  bigint formed0, lost0;         // bridge-store counters when tracking began
  double vdrained0, liquid0;
  double diam0;                  // mean diameter D0 of the agglomerate at the first analysis
  int have_com;
  double com_prev[3];

  double out[NOUT];
  bigint last_analysis;

  void analyse(bool at_setup);
  void record_bond0(int nlocal);
  void follow_renumbering();
  bigint count_bond0_present();
  void resize_bond0(int ncol);
};

}    // namespace LAMMPS_NS

#endif
#endif
