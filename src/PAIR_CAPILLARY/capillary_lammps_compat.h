/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The one place where LAMMPS versions differ for this package.  Supported:
   29 Sep 2021 update 2, 4 Feb 2025 and 4 Jul 2026 (doc/versions.md).

   Every difference is detected from the LAMMPS headers themselves (overload
   resolution, __has_include), not from version numbers or CMake definitions,
   so the same files build as a plugin and compiled into a LAMMPS tree.

     forward_comm(comm, fix)    Comm::forward_comm_fix(Fix *) in 2021,
                                Comm::forward_comm(Fix *) since 2022
     reverse_comm(comm, fix)    likewise for reverse_comm
     reverse_comm_variable(...) Comm::reverse_comm_fix_variable(Fix *) in 2021,
                                Comm::reverse_comm_variable(Fix *) since 2022
     minimum_image(domain, d)   Domain::minimum_image(FLERR, ...) since 2025/26
     min_user_multi_cutoff(...) comm_modify cutoff/multi; cutoff/multi/old in 2021 only
     granular_contact(...)      the contact model LAMMPS parsed for a type pair:
                                PairGranular's private arrays in 2021, its
                                public GranularModel objects since 2023
------------------------------------------------------------------------- */

#ifndef CAPILLARY_LAMMPS_COMPAT_H
#define CAPILLARY_LAMMPS_COMPAT_H

#include "comm.h"
#include "domain.h"
#include "pair_granular.h"

#include <cmath>
#include <string>
#include <utility>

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

// overload ranks: the first viable candidate wins
struct Second {};
struct First : Second {};

template <class C, class F>
auto forward_comm_impl(C *c, F *f, First) -> decltype(c->forward_comm(f), void())
{
  c->forward_comm(f);
}
template <class C, class F> void forward_comm_impl(C *c, F *f, Second) { c->forward_comm_fix(f); }
template <class C, class F> void forward_comm(C *c, F *f) { forward_comm_impl(c, f, First()); }

template <class C, class F>
auto reverse_comm_impl(C *c, F *f, First) -> decltype(c->reverse_comm(f), void())
{
  c->reverse_comm(f);
}
template <class C, class F> void reverse_comm_impl(C *c, F *f, Second) { c->reverse_comm_fix(f); }
template <class C, class F> void reverse_comm(C *c, F *f) { reverse_comm_impl(c, f, First()); }

template <class C, class F>
auto reverse_comm_variable_impl(C *c, F *f, First) -> decltype(c->reverse_comm_variable(f), void())
{
  c->reverse_comm_variable(f);
}
template <class C, class F> void reverse_comm_variable_impl(C *c, F *f, Second)
{
  c->reverse_comm_fix_variable(f);
}
template <class C, class F> void reverse_comm_variable(C *c, F *f)
{
  reverse_comm_variable_impl(c, f, First());
}

template <class D>
auto minimum_image_impl(D *d, double *dx, First)
    -> decltype(d->minimum_image(std::string(), 0, dx[0], dx[1], dx[2]), void())
{
  d->minimum_image(__FILE__, __LINE__, dx[0], dx[1], dx[2]);
}
template <class D> void minimum_image_impl(D *d, double *dx, Second)
{
  d->minimum_image(dx[0], dx[1], dx[2]);
}
template <class D> void minimum_image(D *d, double *dx) { minimum_image_impl(d, dx, First()); }

// The smallest user ghost cut-off of comm_modify mode multi (cutoff/multi, per
// collection) or, in 2021 only, mode multi/old (cutoff/multi/old, per type); 0 if the
// user gave none.  Mode numbers as in comm.h: 0 single, 1 multi, 2 multi/old (2021).
template <class C> double multiold_cutoff(C *c, int ntypes, First, decltype(c->cutusermultiold) = nullptr)
{
  if (!c->cutusermultiold) return 0.0;
  double m = HUGE_VAL;
  for (int t = 1; t <= ntypes; t++) m = c->cutusermultiold[t] < m ? c->cutusermultiold[t] : m;
  return m;
}
template <class C> double multiold_cutoff(C *, int, Second) { return 0.0; }

template <class C> double min_user_multi_cutoff(C *c, int ntypes)
{
  if (c->mode == 2) return multiold_cutoff(c, ntypes, First());
  if (!c->cutusermulti || c->ncollections_cutoff < 1) return 0.0;
  double m = HUGE_VAL;
  for (int k = 0; k < c->ncollections_cutoff; k++) m = c->cutusermulti[k] < m ? c->cutusermulti[k] : m;
  return m;
}

// The normal contact model of a type pair, as LAMMPS parsed it.
struct Contact {
  bool hooke = false;         // normal model is hooke (linear spring)
  double kn = 0.0;            // its stiffness
  double damp = 0.0;          // normal damping coefficient as given
  std::string damping;        // damping model: velocity, mass_velocity, viscoelastic, tsuji
};

#ifdef CAPILLARY_GRANULAR_MODEL
inline Contact granular_contact(LAMMPS_NS::PairGranular *p, int i, int j)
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

inline Contact granular_contact(LAMMPS_NS::PairGranular *p, int i, int j)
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

#endif
