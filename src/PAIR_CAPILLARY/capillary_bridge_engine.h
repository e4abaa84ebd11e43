/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The bridge engine: liquid bridges between spheres on top of any granular
   pair style.  A pair style owns one engine and calls it from its own
   settings/coeff/init/compute/single/restart; the contact forces stay the
   parent style's.  Used by pair_style granular/capillary and
   gran/hooke/history/capillary.  See doc/design.md for the map of a
   bridge's life through the units.

   This class is the facade: it holds the units and calls them in the order
   of a time step.  Each unit is a file of its own and says in its first
   comment what it owns and which other units it may call:
     capillary_input       the user's settings and liquid coefficients, mixing,
                           the liquids file, the pair_coeff history (restart)
     capillary_laws        the capillary law of each type pair with its data
                           (young-laplace tables), the time-step warning
     capillary_reach       the bridge reach, its checks and the ghost cut-off
     capillary_links       the bridges this rank evaluates and the force pass
     capillary_candidates  where new bridges may form (contact, initial search)
     capillary_protocol    the events: post, deliver, rounds, commit
     capillary_removal     removed and renumbered atoms, drainage
   and the store of bridge records, the internal fix CAPILLARY/BRIDGE
   (fix_capillary_bridge.h), which moves them with their atoms.
   Calls: every unit.  Called by: the pair styles; fix agglomerate and the
   computes (through find()).
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_BRIDGE_ENGINE_H
#define LMP_CAPILLARY_BRIDGE_ENGINE_H

#include "pointers.h"

#include "capillary_candidates.h"
#include "capillary_input.h"
#include "capillary_laws.h"
#include "capillary_links.h"
#include "capillary_protocol.h"
#include "capillary_reach.h"
#include "capillary_removal.h"

#include <functional>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class BridgeEngine;
class FixCapillaryBridge;
class NeighList;
class Pair;

// what a pair style on the bridge engine offers to fixes and computes
class CapillaryPair {
 public:
  virtual BridgeEngine *bridge_engine() = 0;

 protected:
  // not deleted through this interface (the pair is deleted as a Pair)
  ~CapillaryPair() = default;
};

class BridgeEngine : protected Pointers {
 public:
  BridgeEngine(LAMMPS *, Pair *owner, const std::string &style);
  ~BridgeEngine() override;

  // the engine of the pair style in use, nullptr if it has none
  static BridgeEngine *find(LAMMPS *);
  Pair *pair() const { return owner; }
  const std::string &style() const { return input.style(); }

  // ---- input (called by the pair style) ----
  // pair_style keywords (maxbridge N, formation contact|none, initial yes|no): consumes
  // the one at arg[iarg] and returns 1, else returns 0
  int settings_keyword(int narg, char **arg, int &iarg)
  {
    return input.settings_keyword(narg, arg, iarg);
  }
  void write_settings(FILE *fp) { input.write_settings(fp); }
  void read_settings(FILE *fp) { input.read_settings(fp); }
  // pair_coeff: parses and stores the liquid keywords, returns the other words
  // (the two type arguments first) for the parent style's coeff()
  std::vector<char *> coeff(int narg, char **arg) { return input.coeff(narg, arg); }
  void write_coeff_history(FILE *fp) { input.write_coeff_history(fp); }
  void replay_coeff_history(FILE *fp, const std::function<void(int, char **)> &coeff)
  {
    input.replay_coeff_history(fp, coeff);
  }
  // before the parent's init_style(): what the liquid model needs of the atom style
  void check_atom_style();
  // after the parent's init_style(): the per-type largest radii give the reach;
  // history: the parent keeps contact history (fix neigh/history)
  void init_style(const double *maxrad_dynamic, const double *maxrad_frozen, int history);
  // after the parent's init_one(i, j): mixing; on the last pair the cut-off check and
  // the laws of the mixed pairs
  void init_one(int i, int j, double cutoff, const std::string &cutoff_arg);
  void stability_warning(const std::function<double(int, int, double)> &contact_step)
  {
    laws.stability_warning(contact_step);
  }

  // ---- the force call (after the parent's compute) ----
  // touch: the parent's contact flags of list (FixNeighHistory::firstflag, set for every
  // pair at this step's contacts), or nullptr; new bridges need contact, so a pair
  // flagged as not touching is skipped without its distance
  void compute(NeighList *list, int **touch = nullptr);
  // single(): adds the bridge force of i-j (if bridged) to fforce; out[0..2] =
  // capillary (negative: attractive), lubrication, volume
  void single(int i, int j, double rsq, double &fforce, double *out);

  // ---- clients (fix agglomerate, computes) ----
  FixCapillaryBridge *store() const { return fixb; }
  int liquid_on() const { return liquid_active; }
  int has_capillary() const { return input.has_capillary(); }
  void ensure_map();    // collective: the partner map of the current atom indices
  int closest_partner(int i, tagint jtag) const { return links.closest_partner(i, jtag); }
  // bridge m of local atom i: partner index (-1 if absent), gap, capillary and
  // lubrication force magnitudes
  int bridge_state(int i, int m, double &gap, double &fc, double &fl) const
  {
    return links.bridge_state(i, m, gap, fc, fl);
  }
  // the same, and the bridge's viscous dissipation rate f_vis v_n (>= 0)
  int bridge_state(int i, int m, double &gap, double &fc, double &fl, double &diss) const
  {
    return links.bridge_state(i, m, gap, fc, fl, diss);
  }
  // drainage: the owned atoms i with drain[i] != 0 lose their bridges and free liquid
  // for good, and their partners the records of those bridges; returns the drained
  // volume (all ranks).  Collective.
  double drain_atoms(const std::vector<char> &drain);
  double memory_usage() const;

 private:
  Pair *owner;
  LiquidInput input;
  BridgeLaws laws;
  BridgeReach reach;
  BridgeLinks links;
  BridgeCandidates candidates;
  EventProtocol protocol;
  BridgeRemoval removal;

  FixCapillaryBridge *fixb;
  int liquid_index, liquid_active, need_setup, fix_final;
  int migration_on;    // some wet type pair has 'migration bridges'
  int rupture_flag(const std::vector<BridgeLinks::Rupture> &) const;
  void setup_liquid();
  void check_border_group();    // every wet or bridged atom in comm_modify group's group
  void rebuild();    // collective: links (map, ghosts' liquid) and the laws' ranges
  void fill_shares();
  // a d_liquid larger than the atom's own volume (a percentage typed as a volume?):
  // a WARNING once, at the first init that sees one (collective)
  int volume_warned = 0;
  void warn_liquid_volume();
};

}    // namespace LAMMPS_NS

#endif
