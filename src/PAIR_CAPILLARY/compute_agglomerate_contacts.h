/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   compute agglomerate/contacts: mean normal and tangential contact force
   between dry particles and the wet particles of the agglomerate followed
   by a fix agglomerate, and the number of such contacts.
   See doc/compute_agglomerate_contacts.rst.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(agglomerate/contacts,ComputeAgglomerateContacts);
// clang-format on
#else

#ifndef LMP_COMPUTE_AGGLOMERATE_CONTACTS_H
#define LMP_COMPUTE_AGGLOMERATE_CONTACTS_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeAgglomerateContacts : public Compute {
 public:
  ComputeAgglomerateContacts(class LAMMPS *, int, char **);
  ~ComputeAgglomerateContacts() override;
  void init() override;
  void compute_vector() override;

 private:
  std::string fix_id;
  double scale;    // force scale the means are divided by (1 = raw forces)
  class FixAgglomerate *fixagg;
  class BridgeEngine *engine;
};

}    // namespace LAMMPS_NS

#endif
#endif
