/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   pair_style granular/capillary: the contacts of pair_style granular
   (inherited, not copied) plus pendular liquid bridges from the bridge
   engine (capillary_bridge_engine.h): the capillary force of Richefeu,
   El Youssoufi and Radjai (2006), rupture at the Lian et al. (1993)
   distance with redistribution of the liquid, and lubrication with an
   asperity cut-off.  See doc/pair_granular_capillary.rst and doc/design.md.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/capillary,PairGranularCapillary);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_CAPILLARY_H
#define LMP_PAIR_GRANULAR_CAPILLARY_H

#include "pair_granular.h"

#include "capillary_bridge_engine.h"
#include "capillary_contact.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class PairGranularCapillary : public PairGranular, public CapillaryPair {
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
  void reset_dt() override;
  double single(int, int, int, int, double, double, double, double &) override;
  double memory_usage() override;
  BridgeEngine *bridge_engine() override { return engine; }

 protected:
  BridgeEngine *engine;
  int sv_base;    // index of the first single() output of ours in svector
  std::string cutoff_arg;

  // the compiled contact kernel (capillary_contact.h), chosen per type pair
  using KernelPairFn = void (*)(const Capillary::Contact::ContactCoeffs &, double, bool,
                                const Capillary::Contact::PairIn &, double *,
                                Capillary::Contact::PairOut &);
  using KernelLoopFn = void (PairGranularCapillary::*)(int, int);
  int kernel_lammps;       // 1: 'kernel lammps', every pair through LAMMPS's GranularModel
  bool kernel_dirty;       // the choice is made again at the next compute()
  KernelLoopFn kernel_loop;                               // null: LAMMPS's path
  std::vector<Capillary::Contact::ContactCoeffs> kcoeffs;    // [itype * (ntypes+1) + jtype]
  std::vector<KernelPairFn> kpair;                        // likewise, for mixed kernels
  std::vector<void *> kmodel;      // likewise: LAMMPS's model where the kernel is null
  bool kone;               // one set of coefficients for every type pair
  double kdt;
  int ksize_history;
  void choose_kernels();
  template <bool LMP, class Eval> void kernel_pass(int, int, Eval);
  template <int N, int D, int T, int R, int W> void kernel_uniform(int, int);
  template <bool LMP> void kernel_mixed(int, int);
  template <int K> static std::pair<KernelLoopFn, KernelPairFn> kernel_at(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
