/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   pair_style granular/capillary: the contacts of pair_style granular
   (inherited, not copied) plus pendular liquid bridges: the capillary
   force of Richefeu, El Youssoufi and Radjai (2006), rupture at the Lian
   et al. (1993) distance with redistribution of the liquid, and
   lubrication with an asperity cut-off.  See doc/pair_granular_capillary.rst
   and doc/design.md.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/capillary,PairGranularCapillary);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_CAPILLARY_H
#define LMP_PAIR_GRANULAR_CAPILLARY_H

#include "pair_granular.h"

#include "capillary_yl_table.h"

#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class PairGranularCapillary : public PairGranular {
 public:
  PairGranularCapillary(class LAMMPS *);
  ~PairGranularCapillary() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // for fix agglomerate and other clients of the bridge graph
  class FixCapillaryBridge *bridges() const { return fixb; }
  int closest_partner(int i, tagint jtag);    // local/ghost index of partner, -1 if absent
  void refresh_partner_map();
  // remove every bridge of the listed atoms (global IDs, same list on all
  // ranks) without returning their liquid, and zero the atoms' free liquid:
  // drainage of particles that left the agglomerate.  Returns the drained volume.
  double drain_atoms(const std::vector<tagint> &tags);
  // 1 if some type pair has the capillary force (after init: mixed pairs included)
  int has_capillary() const;
  // bridge m of local atom i: its partner's closest image j (-1 if not present),
  // the gap, and the capillary (attractive, >= 0) and lubrication (repulsive when
  // the gap closes) force magnitudes; for per-bridge output
  int bridge_state(int i, int m, double &gap, double &fc, double &fl);
  int liquid_on() const { return liquid_active; }

 protected:
  // per type pair liquid coefficients (index [i][j], 1-based, symmetric)
  int **cap_set;        // 1 if our keywords were given for i,j
  int **cap_on;         // capillary force active
  double **gamma_s, **theta, **vbridge, **cdecay, **kap, **drupt;
  int **lub_on;
  double **eta, **delta0;
  // capillary law per type pair (pair_coeff ... model NAME), looked up per bridge
  enum { MODEL_RICHEFEU = 0, MODEL_WILLETT, MODEL_RABINOVICH, MODEL_YOUNG_LAPLACE };
  int **cap_model;
  int **yl_table;    // index into yl_tables for MODEL_YOUNG_LAPLACE, else -1
  struct YLEntry {
    double theta, vmin, vmax, rmax;
    Capillary::YoungLaplace::Table table;
  };
  std::vector<YLEntry> yl_tables;    // built in init_style(), reused while unchanged
  void build_yl_tables();

  int sv_base;    // index of the first single() output of ours in svector
  int maxbridge;
  std::string cutoff_arg;
  std::vector<std::string> coeff_history;    // every pair_coeff, replayed on restart
  int liquid_index;
  int liquid_active;    // 1 if any atom is wet or bridged and any pair has liquid terms
  int need_setup;
  int fix_final;    // 1 once init_style() has made the bridge store final

  class FixCapillaryBridge *fixb;

  // tag -> local/ghost index of wet or bridged atoms; images chained in next
  std::unordered_map<tagint, int> tagmap;
  std::vector<int> tagnext;
  bigint map_stamp;

  void allocate_liquid();
  void setup_liquid();
  void initial_bridges();
  void bridge_events();
  void resolve_events(std::vector<double> &ruptures, std::vector<double> &candidates,
                      int missing = 0);
  void bridge_forces();
  void bridge_normal_force(int i, int j, double vb, double r, double &fc, double &fl) const;
  void stability_warning();
  void check_reach(double reach, int i, int j);
  void follow_renumbering();
  void fill_shares();
  void end_bridges_of_removed_atoms();
  void end_bridge_to_removed(int i, int m);
  std::vector<tagint> missing_tags;    // this step's bridge partners not found among the ghosts
  double strict_number(const char *s, const char *cmd, const char *what);
  double cutmax_seen = 0.0;
  std::pair<tagint, tagint> nonfinite;    // lowest-ID bridge with a non-finite gap or velocity
};

}    // namespace LAMMPS_NS

#endif
#endif
