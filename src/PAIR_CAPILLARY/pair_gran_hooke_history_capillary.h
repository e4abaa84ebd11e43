/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   pair_style gran/hooke/history/capillary: the contacts of LAMMPS's
   pair_style gran/hooke/history (inherited, not copied) plus the liquid
   bridges of the bridge engine (capillary_bridge_engine.h), the same as
   granular/capillary's.  A deck written for gran/hooke/history swaps the
   style name and adds the liquid words to pair_coeff.
   See doc/pair_gran_hooke_history_capillary.rst.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(gran/hooke/history/capillary,PairGranHookeHistoryCapillary);
// clang-format on
#else

#ifndef LMP_PAIR_GRAN_HOOKE_HISTORY_CAPILLARY_H
#define LMP_PAIR_GRAN_HOOKE_HISTORY_CAPILLARY_H

#include "pair_gran_hooke_history.h"

#include "capillary_bridge_engine.h"

namespace LAMMPS_NS {

class PairGranHookeHistoryCapillary : public PairGranHookeHistory, public CapillaryPair {
 public:
  PairGranHookeHistoryCapillary(class LAMMPS *);
  ~PairGranHookeHistoryCapillary() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  double memory_usage() override;
  BridgeEngine *bridge_engine() override { return engine; }

 protected:
  BridgeEngine *engine;
  int sv_base;    // index of the first single() output of ours in svector
};

}    // namespace LAMMPS_NS

#endif
#endif
