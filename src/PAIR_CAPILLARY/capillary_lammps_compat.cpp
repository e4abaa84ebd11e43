/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   The version differences that need a translation unit of their own -- see
   capillary_lammps_compat.h
------------------------------------------------------------------------- */

#include "capillary_lammps_compat.h"

#include "pair_granular.h"

#if defined(__has_include)
#if __has_include("granular_model.h")
#define CAPILLARY_GRANULAR_MODEL 1
#include "granular_model.h"
#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_normal.h"
#endif
#endif

namespace CapillaryCompat {

#ifdef CAPILLARY_GRANULAR_MODEL
Contact granular_contact(LAMMPS_NS::PairGranular *p, int i, int j)
{
  Contact c;
  if (!p->types_indices || !p->models_list) return c;
  const int k = p->types_indices[i][j];
  if (k < 0 || k >= p->nmodels || !p->models_list[k]) return c;
  auto *m = p->models_list[k];
  if (!m->normal_model || !m->normal_model->coeffs) return c;
  c.hooke = m->normal_model->name == "hooke";
  c.kn = m->normal_model->coeffs[0];
  c.damp = m->normal_model->coeffs[1];
  if (m->damping_model) c.damping = m->damping_model->name;
  return c;
}
#else
// 29Sep2021 keeps the parsed model in private members of PairGranular.  An
// explicit template instantiation may name private members ([temp.explicit]),
// which gives read access without copying or changing LAMMPS code.
template <class Tag, typename Tag::type M> struct Expose {
  friend typename Tag::type member(Tag) { return M; }
};
struct NormalModelTag {
  typedef int **LAMMPS_NS::PairGranular::*type;
  friend type member(NormalModelTag);
};
struct DampingModelTag {
  typedef int **LAMMPS_NS::PairGranular::*type;
  friend type member(DampingModelTag);
};
struct NormalCoeffsTag {
  typedef double ***LAMMPS_NS::PairGranular::*type;
  friend type member(NormalCoeffsTag);
};
template struct Expose<NormalModelTag, &LAMMPS_NS::PairGranular::normal_model>;
template struct Expose<DampingModelTag, &LAMMPS_NS::PairGranular::damping_model>;
template struct Expose<NormalCoeffsTag, &LAMMPS_NS::PairGranular::normal_coeffs>;

Contact granular_contact(LAMMPS_NS::PairGranular *p, int i, int j)
{
  // enums of src/GRANULAR/pair_granular.cpp, 29Sep2021
  enum { HOOKE, HERTZ, HERTZ_MATERIAL, DMT, JKR };
  static const char *damping[] = {"velocity", "mass_velocity", "viscoelastic", "tsuji"};
  Contact c;
  int **nm = p->*member(NormalModelTag());
  int **dm = p->*member(DampingModelTag());
  double ***nc = p->*member(NormalCoeffsTag());
  if (!nm || !dm || !nc) return c;
  c.hooke = nm[i][j] == HOOKE;
  c.kn = nc[i][j][0];
  c.damp = nc[i][j][1];
  if (dm[i][j] >= 0 && dm[i][j] < 4) c.damping = damping[dm[i][j]];
  return c;
}
#endif

}    // namespace CapillaryCompat
