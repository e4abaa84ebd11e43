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
#include "gran_sub_mod_rolling.h"
#include "gran_sub_mod_tangential.h"
#include "gran_sub_mod_twisting.h"
#include "gran_sub_mod_heat.h"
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

int granular_size_history(LAMMPS_NS::PairGranular *p)
{
  return p->get_size_history();
}

// The kernel's coefficients are read through the sub-models' public virtuals, on the
// model's own scratch geometry (reset for every pair by LAMMPS anyway): with unit
// overlap, contact radius, mass and normal force, a normal model returns its k, a
// damping model its coefficient, exactly (products by 1).  This reads the values
// LAMMPS uses after its mixing and its init() (tsuji's polynomial, coeff_restitution's
// logarithms, mindlin's stiffness from the material), with no copy of that code.
KernelChoice contact_kernel(LAMMPS_NS::PairGranular *p, int i, int j, int num_ver)
{
  using namespace Capillary::Contact;
  using namespace LAMMPS_NS::Granular_NS;
  KernelChoice kc;
  if (num_ver != KERNEL_NUM_VER) {
    kc.why = "LAMMPS version not checked against the kernel";
    return kc;
  }
  if (!p->types_indices || !p->models_list) return kc;
  const int idx = p->types_indices[i][j];
  if (idx < 0 || idx >= p->nmodels || !p->models_list[idx]) return kc;
  GranularModel *m = p->models_list[idx];
  if (!m->normal_model || !m->damping_model || !m->tangential_model) return kc;
  const std::string &nn = m->normal_model->name, &dn = m->damping_model->name,
                    &tn = m->tangential_model->name;
  const std::string rn = m->rolling_model ? m->rolling_model->name : "none",
                    wn = m->twisting_model ? m->twisting_model->name : "none";
  kc.name = nn + "/" + dn + "/" + tn;
  if (rn != "none") kc.name += " rolling " + rn;
  if (wn != "none") kc.name += " twisting " + wn;
  auto none = [](GranSubMod *s) { return !s || s->name == "none"; };
  if (rn == "none") kc.rolling = ROLL_NONE;
  else if (rn == "sds") kc.rolling = ROLL_SDS;
  else kc.why = "rolling " + rn;
  if (wn == "none") kc.twisting = TWIST_NONE;
  else if (wn == "marshall") kc.twisting = TWIST_MARSHALL;
  else if (wn == "sds") kc.twisting = TWIST_SDS;
  else if (kc.why.empty()) kc.why = "twisting " + wn;
  if (!kc.why.empty()) return kc;
  if (!none(m->heat_model)) kc.why = "heat " + m->heat_model->name;
  else if (m->synchronized_verlet) kc.why = "synchronized_verlet";
  else if (m->contact_type != PAIR) kc.why = "not a pair contact";
  if (!kc.why.empty()) return kc;

  if (nn == "hooke") kc.normal = HOOKE;
  else if (nn == "hertz" || nn == "hertz/material") kc.normal = HERTZ;
  else if (nn == "dmt") kc.normal = DMT;
  else kc.why = "normal " + nn;
  if (dn == "velocity") kc.damping = VELOCITY;
  else if (dn == "mass_velocity") kc.damping = MASS_VELOCITY;
  else if (dn == "viscoelastic") kc.damping = VISCOELASTIC;
  else if (dn == "tsuji" || dn == "coeff_restitution") kc.damping = TSUJI;
  else if (kc.why.empty()) kc.why = "damping " + dn;
  if (tn == "linear_nohistory") kc.tangential = LINEAR_NOHISTORY;
  else if (tn == "linear_history") kc.tangential = LINEAR_HISTORY;
  else if (tn == "mindlin") kc.tangential = MINDLIN;
  else if (kc.why.empty()) kc.why = "tangential " + tn;
  if (!kc.why.empty()) return kc;
  if (m->beyond_contact) {
    kc.why = "contact beyond overlap";
    return kc;
  }

  ContactCoeffs &c = kc.coeffs;
  m->delta = 1.0;
  m->contact_radius = 1.0;
  m->Reff = 0.0;
  c.kn = m->normal_model->calculate_forces();
  if (kc.normal == DMT) {
    m->delta = 0.0;
    m->Reff = 1.0;
    c.pulloff = -m->normal_model->calculate_forces();
  }
  m->delta = 1.0;
  m->contact_radius = 1.0;
  m->meff = 1.0;
  m->Fnormal = 1.0;
  m->vnnr = -1.0;
  c.damp = m->damping_model->calculate_forces();
  c.kt = m->tangential_model->get_k();
  if (rn == "sds") {
    // coefficients in the order of the docs (k, gamma, mu), as the model keeps them
    const double *rc = m->rolling_model->coeffs;
    c.kroll = rc[0];
    c.gamroll = rc[1];
    c.muroll = rc[2];
    c.rolling_index = m->rolling_model->history_index;
  }
  if (wn == "sds") {
    const double *wc = m->twisting_model->coeffs;
    c.ktwist = wc[0];
    c.gamtwist = wc[1];
    c.mutwist = wc[2];
  }
  if (wn != "none") c.twisting_index = m->twisting_model->history_index;
  const double *tc = m->tangential_model->coeffs;
  c.xt = kc.tangential == LINEAR_NOHISTORY ? tc[0] : tc[1];    // coefficient order of the docs
  c.mu = m->tangential_model->get_mu();
  c.limit_damping = m->limit_damping;
  c.history_index = m->tangential_model->history_index;
  kc.dt = m->dt;
  kc.covered = true;
  return kc;
}

void *granular_model(LAMMPS_NS::PairGranular *p, int itype, int jtype)
{
  if (!p->types_indices || !p->models_list) return nullptr;
  const int idx = p->types_indices[itype][jtype];
  if (idx < 0 || idx >= p->nmodels) return nullptr;
  return p->models_list[idx];
}

bool granular_heat(LAMMPS_NS::PairGranular *p)
{
  for (int n = 0; n < p->nmodels; n++) {
    auto *h = p->models_list[n]->heat_model;
    if (h && h->name != "none") return true;
  }
  return false;
}

void granular_history_update(LAMMPS_NS::PairGranular *p, int update)
{
  for (int n = 0; n < p->nmodels; n++) p->models_list[n]->history_update = update;
}

bool granular_model_pair(void *model, const ModelPairIn &in, int touch, double *history,
                         Capillary::Contact::PairOut &out)
{
  auto *m = static_cast<LAMMPS_NS::Granular_NS::GranularModel *>(model);
  m->xi = in.xi;
  m->xj = in.xj;
  m->radi = in.radi;
  m->radj = in.radj;
  m->i = in.i;
  m->j = in.j;
  m->itype = in.itype;
  m->jtype = in.jtype;
  if (touch >= 0) m->touch = touch;
  if (!m->check_contact()) return false;
  m->meff = in.meff;
  m->vi = in.vi;
  m->vj = in.vj;
  m->omegai = in.omegai;
  m->omegaj = in.omegaj;
  if (history) m->history = history;
  m->calculate_forces();
  for (int k = 0; k < 3; k++) {
    out.f[k] = m->forces[k];
    out.ti[k] = m->torquesi[k];
    out.tj[k] = m->torquesj[k];
  }
  return true;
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

// 29Sep2021's contacts are one switch in PairGranular::compute(), with an order of
// operations of its own: the kernel does not follow it, LAMMPS's path runs
int granular_size_history(LAMMPS_NS::PairGranular *)
{
  return 0;
}

KernelChoice contact_kernel(LAMMPS_NS::PairGranular *, int, int, int)
{
  KernelChoice kc;
  kc.why = "LAMMPS 29 Sep 2021 (the kernel follows 4 Jul 2026's sub-models)";
  return kc;
}

// no GranularModel in 2021: the kernel's loop never runs there
void *granular_model(LAMMPS_NS::PairGranular *, int, int)
{
  return nullptr;
}

bool granular_heat(LAMMPS_NS::PairGranular *)
{
  return false;
}

void granular_history_update(LAMMPS_NS::PairGranular *, int) {}

bool granular_model_pair(void *, const ModelPairIn &, int, double *,
                         Capillary::Contact::PairOut &)
{
  return false;
}
#endif

}    // namespace CapillaryCompat
