/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The bridge engine: liquid bridges between spheres on top of any granular
   pair style.  A pair style owns one engine and calls it from its own
   settings/coeff/init/compute/single/restart; the contact forces stay the
   parent style's.  Used by pair_style granular/capillary and
   gran/hooke/history/capillary.  See doc/design.md ("The bridge engine").

   What it keeps:
     - the liquid coefficients of every type pair (one LiquidCoeff each);
     - the bridge records, in the internal fix CAPILLARY/BRIDGE (they move
       with the atoms and are written to restart files);
     - between re-neighbourings: the ID -> index map of wet atoms and the
       list of bridges this rank evaluates, each with its partner's index and
       its constants (capillary_kernel.h), so a step costs one pass to find
       ruptures and one to apply forces, each bridge evaluated once.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_BRIDGE_ENGINE_H
#define LMP_CAPILLARY_BRIDGE_ENGINE_H

#include "pointers.h"

#include "capillary_coeffs.h"
#include "capillary_events.h"
#include "capillary_kernel.h"
#include "capillary_tag_map.h"
#include "capillary_yl_table.h"

#include <functional>
#include <string>
#include <utility>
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
  const std::string &style() const { return style_name; }

  // ---- input (called by the pair style) ----
  // pair_style keywords at arg[iarg] (maxbridge N, formation contact|none, initial
  // yes|no): consumes one and returns 1, else returns 0.  A keyword not given keeps its
  // value when pair_style is given again.
  int settings_keyword(int narg, char **arg, int &iarg);
  // restart: the engine's pair_style settings (maxbridge, formation, initial)
  void write_settings(FILE *);
  void read_settings(FILE *);
  // pair_coeff: parses and stores the liquid keywords, returns the other words
  // (the two type arguments first) for the parent style's coeff()
  std::vector<char *> coeff(int narg, char **arg);
  // before the parent's init_style(): what the liquid model needs of the atom style
  void check_atom_style();
  // after the parent's init_style(): the per-type largest radii give the reach
  void init_style(const double *maxrad_dynamic, const double *maxrad_frozen);
  // after the parent's init_one(i, j): mixing, and the cut-off check on the last pair
  void init_one(int i, int j, double cutoff, const std::string &cutoff_arg);
  // WARNING if dt exceeds the critical step; contact_step(i, j, meff) is the parent's
  // contact spring-dashpot step for a type pair (HUGE_VAL if unknown)
  void stability_warning(const std::function<double(int, int, double)> &contact_step);
  // restart: the pair_coeff lines, replayed by the pair style on read
  void write_coeff_history(FILE *);
  // reads the lines written by write_coeff_history() and gives each, split into words,
  // to the pair style's coeff()
  void replay_coeff_history(FILE *, const std::function<void(int, char **)> &coeff);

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
  int has_capillary() const;
  void ensure_map();    // collective: the partner map of the current atom indices
  int closest_partner(int i, tagint jtag) const;    // local/ghost index or -1
  // bridge m of local atom i: partner index (-1 if absent), gap, capillary and
  // lubrication force magnitudes
  int bridge_state(int i, int m, double &gap, double &fc, double &fl);
  // drainage: the owned atoms i with drain[i] != 0 lose their bridges and free liquid
  // for good, and their partners the records of those bridges; returns the drained
  // volume (all ranks).  Collective.
  double drain_atoms(const std::vector<char> &drain);
  double memory_usage() const;

 private:
  Pair *owner;
  std::string style_name;
  int ntypes;
  std::vector<Capillary::LiquidCoeff> coeffs;    // (ntypes+1)^2, index i*(ntypes+1)+j
  Capillary::LiquidCoeff &lc(int i, int j) { return coeffs[i * (ntypes + 1) + j]; }
  const Capillary::LiquidCoeff &lc(int i, int j) const { return coeffs[i * (ntypes + 1) + j]; }
  void allocate_coeffs();

  int maxbridge;
  int formation;    // 1: new bridges form on contact (default); 0: only the initial ones
  // the initial distribution: once, at the set-up of the first run (ONCE, the default);
  // at the set-up of the next run, even if made before ('initial yes' given again); never
  enum { INITIAL_ONCE = 0, INITIAL_NEXT = 1, INITIAL_NEVER = 2 };
  int initial_mode;
  std::vector<std::string> coeff_history;
  int liquid_index, liquid_active, need_setup, fix_final;
  int any_wet;    // some atom anywhere was wet or bridged at the last re-neighbouring
  FixCapillaryBridge *fixb;
  double cutmax_seen;
  double rmax_all;                  // largest radius of any type (init)
  std::vector<double> vmin_type;    // smallest new-bridge volume of any wet pair of a type

  // young-laplace tables, built in init_style(), reused while their ranges hold
  struct YLEntry {
    double theta, vmin, vmax, rmax;
    Capillary::YoungLaplace::Table table;
  };
  std::vector<YLEntry> yl_tables;
  void build_yl_tables();

  // ---- between re-neighbourings ----
  Capillary::TagIndexMap<tagint> tagmap;    // wet or bridged local and ghost atoms
  bigint map_stamp;
  // a bridge this rank evaluates: local atom i, the closest image j of its partner
  struct Link {
    int i, j;
    short model;
    short both;    // 1: the force is applied to j too (j owned, or newton on)
    tagint jtag;
    double vb;
    Capillary::BridgeConstants b;
  };
  std::vector<Link> links;
  int links_dirty;
  double links_dt;
  int recompute_constants;    // fix adapt present: radii may change every step
  void rebuild();             // collective: ghost liquid/counts, map, links
  void build_map();
  void build_links();
  Link make_link(int i, int j, double vb) const;
  int keep_link(int i, int j) const;

  // ---- per step ----
  struct Rupture {
    int i, j;    // the link's owned atom (the lower ID) and the partner's index
  };
  struct Candidate {
    int i, j;              // i owned, j owned or ghost
    double v, si, sj;      // volume, shares of i and j
  };
  std::vector<Rupture> rupt;
  std::vector<Candidate> cand;
  std::vector<Capillary::LedgerEntry<tagint>> ledger;    // this step's, of owned atoms
  int initial_pass;      // 1 while the initial distribution is resolved (no round limit)
  int max_rounds;        // the most rounds a step has needed
  int rounds_warned;
  static constexpr int MAX_ROUNDS = 32;
  std::vector<int> ruptured;             // indices of links that ruptured this step
  std::vector<int> deferred;             // links whose force waits for the events
  int missing_partner;                   // 1: a bridge partner is not among the ghosts
  std::pair<tagint, tagint> nonfinite;   // lowest-ID bridge with a non-finite gap or velocity
  void setup_liquid();
  void follow_renumbering();
  void fill_shares();
  void initial_bridges();
  void bridge_pass();
  void find_candidates(NeighList *list, int **touch);
  void resolve_events();
  void apply_link(const Link &l);
  // capillary and lubrication magnitudes of a link at separation (dx, dy, dz), r, with
  // the bridge counts of now (deferred and new links, single(), the bridge compute)
  void link_terms(const Link &l, double dx, double dy, double dz, double r, double &fc,
                  double &fl) const;
  void tally_virial(const Link &l, double dx, double dy, double dz, double fx, double fy,
                    double fz);
  double capillary_magnitude(const Link &l, double gap, int ti, int tj) const;
  void end_bridges_of_removed_atoms();
  void end_bridge_to_removed(int i, int m);
  void check_reach(double reach, int i, int j);
  double strict_number(const char *s, const char *cmd, const char *what);
};

}    // namespace LAMMPS_NS

#endif
