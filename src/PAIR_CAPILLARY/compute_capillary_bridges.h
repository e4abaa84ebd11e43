/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   compute capillary/bridges: one row per liquid bridge (local array), for
   dump local and the bridge network in OVITO.  Every bridge is listed once,
   on the rank that owns its lower-ID atom, whether or not the pair is still
   in the neighbour list.  See doc/compute_capillary_bridges.rst.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(capillary/bridges,ComputeCapillaryBridges);
// clang-format on
#else

#ifndef LMP_COMPUTE_CAPILLARY_BRIDGES_H
#define LMP_COMPUTE_CAPILLARY_BRIDGES_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeCapillaryBridges : public Compute {
 public:
  ComputeCapillaryBridges(class LAMMPS *, int, char **);
  ~ComputeCapillaryBridges() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

  enum { ID1, ID2, GAP, VOLUME, FCAP, FLUB, DISS, NCOLS };

 private:
  int nmax;
  double **rows;
  class BridgeEngine *pair;    // the bridge engine of the pair style
};

}    // namespace LAMMPS_NS

#endif
#endif
