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
     raise_multi_cutoff(...)    comm_modify cutoff/multi set for the user;
                                cutoff/multi/old in 2021 only
     wall_cylinder_radius(...)  fix wall/gran zcylinder: 2021 only (its protected
                                cylradius); 2026 moved cylinders to wall/gran/region
     find_region(domain, id)    Domain::find_region() index in 2021,
                                Domain::get_region_by_id() since 2022
     granular_contact(...)      the contact model LAMMPS parsed for a type pair:
                                PairGranular's private arrays in 2021, its
                                public GranularModel objects since 2023
                                (capillary_lammps_compat.cpp)
     contact_kernel(...)        the compiled contact kernel of a type pair
                                (capillary_contact.h) and its coefficients,
                                read from the GranularModel objects of 2026;
                                none in 2021 (LAMMPS's path)
     granular_model_pair(...)   one neighbour pair through LAMMPS's own
                                GranularModel, for the type pairs the kernel
                                does not cover, in the kernel's loop (2023 on;
                                never called on 2021, where the kernel is off)
------------------------------------------------------------------------- */

#ifndef CAPILLARY_LAMMPS_COMPAT_H
#define CAPILLARY_LAMMPS_COMPAT_H

#include "comm.h"
#include "domain.h"
#include "fix_wall_gran.h"
#include "region.h"
#include "memory.h"
#include "neighbor.h"

#include "capillary_contact.h"

#include <cmath>
#include <string>
#include <utility>

namespace LAMMPS_NS {
class PairGranular;
}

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

// comm_modify mode multi: every collection's user ghost cut-off (what cutoff/multi sets)
// raised to at least need, as the command would set it (it also raises cutghostuser);
// 2021's mode multi/old: every type's (cutoff/multi/old).  Mode numbers as in comm.h:
// 0 single, 1 multi, 2 multi/old (2021).  Returns how many cut-offs were raised.
template <class C>
int raise_multiold(C *c, LAMMPS_NS::Memory *mem, int ntypes, double need, First,
                   decltype(c->cutusermultiold) = nullptr)
{
  if (!c->cutusermultiold) {
    mem->create(c->cutusermultiold, ntypes + 1, "comm:cutusermultiold");
    for (int t = 0; t <= ntypes; t++) c->cutusermultiold[t] = c->cutghostuser;
  }
  int n = 0;
  for (int t = 1; t <= ntypes; t++)
    if (c->cutusermultiold[t] < need) {
      c->cutusermultiold[t] = need;
      n++;
    }
  if (c->cutghostuser < need) c->cutghostuser = need;
  return n;
}
template <class C> int raise_multiold(C *, LAMMPS_NS::Memory *, int, double, Second) { return 0; }

template <class C, class N>
int raise_multi_cutoff(C *c, N *neighbor, LAMMPS_NS::Memory *mem, int ntypes, double need)
{
  if (c->mode == 2) return raise_multiold(c, mem, ntypes, need, First());
  const int ncol = neighbor->ncollections;
  if (!c->cutusermulti || c->ncollections_cutoff != ncol) {
    mem->destroy(c->cutusermulti);
    mem->create(c->cutusermulti, ncol, "comm:cutusermulti");
    for (int k = 0; k < ncol; k++) c->cutusermulti[k] = -1.0;
    c->ncollections_cutoff = ncol;
  }
  int n = 0;
  for (int k = 0; k < ncol; k++)
    if (c->cutusermulti[k] < need) {
      c->cutusermulti[k] = need;
      n++;
    }
  if (c->cutghostuser < need) c->cutghostuser = need;
  return n;
}

// The normal contact model of a type pair, as LAMMPS parsed it.
struct Contact {
  bool hooke = false;         // normal model is hooke (linear spring)
  double kn = 0.0;            // its stiffness
  double damp = 0.0;          // normal damping coefficient as given
  std::string damping;        // damping model: velocity, mass_velocity, viscoelastic, tsuji
};
Contact granular_contact(LAMMPS_NS::PairGranular *p, int i, int j);

// The compiled contact kernel for a type pair (capillary_contact.h), when it covers the
// pair's sub-models on this LAMMPS version: the LAMMPS versions whose sub-model code was
// checked operation by operation against the kernel are listed in doc/speed-accuracy.md.
struct KernelChoice {
  bool covered = false;
  // sub-models, as Capillary::Contact enums
  int normal = 0, damping = 0, tangential = 0, rolling = 0, twisting = 0;
  Capillary::Contact::ContactCoeffs coeffs;
  double dt = 0.0;            // the time step the model holds
  std::string name;           // sub-model names, e.g. hooke/mass_velocity/linear_history
  std::string why;            // if not covered: the sub-model the kernel lacks
};
// num_ver: the running LAMMPS's numeric version (LAMMPS::num_ver)
KernelChoice contact_kernel(LAMMPS_NS::PairGranular *p, int i, int j, int num_ver);
// the number of history values per neighbour pair (0 without history)
int granular_size_history(LAMMPS_NS::PairGranular *p);
// the LAMMPS version whose sub-models the kernel follows, as LAMMPS::num_ver
constexpr int KERNEL_NUM_VER = 20260704;

// LAMMPS's contact of one neighbour pair, for a type pair the kernel does not cover:
// the calls PairGranular::compute() makes on the type pair's GranularModel (its public
// members and check_contact(), calculate_forces()), so the same sub-model code runs on
// the same data.  model: granular_model(p, itype, jtype), an opaque GranularModel.
struct ModelPairIn {
  double *xi, *xj, *vi, *vj, *omegai, *omegaj;
  double radi, radj, meff;
  int i, j, itype, jtype;
};
void *granular_model(LAMMPS_NS::PairGranular *p, int itype, int jtype);
// some type pair has a heat model (2021: no heat models)
bool granular_heat(LAMMPS_NS::PairGranular *p);
// every model advances its history, or not (a run's set-up), as PairGranular::compute()
void granular_history_update(LAMMPS_NS::PairGranular *p, int update);
// touch: the pair's touch flag, -1 without history; history: the pair's values.
// false: not in contact (nothing computed); true: forces and torques in out
bool granular_model_pair(void *model, const ModelPairIn &in, int touch, double *history,
                         Capillary::Contact::PairOut &out);

// the group of 'comm_modify group' (0: all), which Comm keeps protected in every
// version: read through a member pointer taken in a derived class (never made), the
// one access the language allows without a change to LAMMPS
struct BorderGroupReader : public LAMMPS_NS::Comm {
  static int of(const LAMMPS_NS::Comm *c) { return c->*(&BorderGroupReader::bordergroup); }
};
inline int border_group(const LAMMPS_NS::Comm *c)
{
  return BorderGroupReader::of(c);
}

// fix wall/gran zcylinder (2021): its radius, read through a member pointer taken in a
// derived class (never made), as border_group below; false when the parent has no
// cylinder (2026: wallstyle 3 is its region wall there)
struct WallGranReader : public LAMMPS_NS::FixWallGran {
  template <class R = WallGranReader>
  static auto cyl(const LAMMPS_NS::FixWallGran *f, double &r, First)
      -> decltype(f->*(&R::cylradius), bool())
  {
    r = f->*(&R::cylradius);
    return true;
  }
  template <class R = WallGranReader>
  static bool cyl(const LAMMPS_NS::FixWallGran *, double &r, Second)
  {
    r = 0.0;
    return false;
  }
};
inline bool wall_cylinder_radius(const LAMMPS_NS::FixWallGran *f, double &r)
{
  return WallGranReader::cyl(f, r, First());
}

template <class D>
auto find_region_impl(D *d, const char *id, First) -> decltype(d->get_region_by_id(id))
{
  return d->get_region_by_id(id);
}
template <class D> LAMMPS_NS::Region *find_region_impl(D *d, const char *id, Second)
{
  const int k = d->find_region(id);
  return k < 0 ? nullptr : d->regions[k];
}
template <class D> LAMMPS_NS::Region *find_region(D *d, const char *id)
{
  return find_region_impl(d, id, First());
}

}    // namespace CapillaryCompat

#endif
