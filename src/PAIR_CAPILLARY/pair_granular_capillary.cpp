/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   pair_style granular/capillary -- see doc/pair_granular_capillary.rst
------------------------------------------------------------------------- */

#include "pair_granular_capillary.h"

#include "capillary_lammps_compat.h"
#include "capillary_law.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairGranularCapillary::PairGranularCapillary(LAMMPS *lmp) : PairGranular(lmp)
{
  // three more single() outputs: capillary force, lubrication force, bridge volume,
  // after those of pair granular (their number is final only in init_style())
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];
  engine = new BridgeEngine(lmp, this, "granular/capillary");
  kernel_lammps = 0;
  kernel_dirty = true;
  kernel_loop = nullptr;
  kone = false;
  kdt = 0.0;
  ksize_history = 0;
}

PairGranularCapillary::~PairGranularCapillary()
{
  delete engine;
}

/* ----------------------------------------------------------------------
   pair_style granular/capillary [cutoff] [maxbridge N] [formation contact|none]
   [initial yes|no] [kernel auto|lammps]
------------------------------------------------------------------------- */

void PairGranularCapillary::settings(int narg, char **arg)
{
  std::vector<char *> pass;
  cutoff_arg.clear();
  int iarg = 0;
  kernel_lammps = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "kernel") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Illegal pair_style granular/capillary command: kernel needs auto or "
                   "lammps");
      if (strcmp(arg[iarg + 1], "auto") == 0) kernel_lammps = 0;
      else if (strcmp(arg[iarg + 1], "lammps") == 0) kernel_lammps = 1;
      else
        error->all(FLERR, "Illegal pair_style granular/capillary command: kernel {} (must be "
                   "auto or lammps)", arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    if (engine->settings_keyword(narg, arg, iarg)) continue;
    char *end = nullptr;
    const double c = strtod(arg[iarg], &end);
    if (end == arg[iarg] || *end != '\0')
      error->all(FLERR, "pair_style granular/capillary: cutoff '{}' is not a number, nor a "
                 "keyword of this pair_style (maxbridge N, formation contact|none, initial "
                 "yes|no, tally yes|no); the contact model (hooke, hertz/material, ...) and the "
                 "liquid words (capillary, model, volume, ...) go on pair_coeff", arg[iarg]);
    if (!(c > 0.0) || !std::isfinite(c))
      error->all(FLERR, "Illegal pair_style granular/capillary command: cutoff {} must be "
                 "positive", arg[iarg]);
    if (!pass.empty())
      error->all(FLERR, "Illegal pair_style granular/capillary command: unknown argument {}",
                 arg[iarg]);
    cutoff_arg = arg[iarg];
    pass.push_back(arg[iarg]);
    iarg++;
  }
  PairGranular::settings((int) pass.size(), pass.data());
}

/* ----------------------------------------------------------------------
   pair_coeff I J <pair granular words> <liquid words>: the engine takes the
   liquid words, pair granular the rest
------------------------------------------------------------------------- */

void PairGranularCapillary::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for pair_coeff granular/capillary: too few");
  if (!allocated) allocate();
  std::vector<char *> contact = engine->coeff(narg, arg);
  if (contact.size() < 3)
    error->all(FLERR, "pair_coeff granular/capillary: missing the granular contact model "
               "(e.g. hooke kn damp ...)");
  // LAMMPS's tableting model needs its fix granular/mdr, which accepts pair_style
  // granular itself and no other style: say so here instead of at the fix's set-up
  // (issue 33, defect 5)
  for (size_t k = 2; k < contact.size(); k++)
    if (strcmp(contact[k], "mdr") == 0)
      error->all(FLERR, "pair_coeff granular/capillary: normal model mdr is not supported: "
                 "LAMMPS's mdr model needs fix granular/mdr, which works with pair_style "
                 "granular alone. Use pair_style granular for mdr tableting (dry), or another "
                 "normal model (hertz/material, dmt, jkr) with the liquid");
  PairGranular::coeff((int) contact.size(), contact.data());
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::init_style()
{
  // pair granular may size its own single() outputs here (sub-model extras since
  // 2023): ours follow them
  engine->check_atom_style();
  single_extra = sv_base;
  PairGranular::init_style();
  sv_base = single_extra;
  single_extra = sv_base + 3;
  delete[] svector;
  svector = new double[single_extra];
  engine->init_style(maxrad_dynamic, maxrad_frozen, use_history);
  kernel_dirty = true;    // chosen once every type pair is initialised (init_one)
}

void PairGranularCapillary::reset_dt()
{
  PairGranular::reset_dt();
  kernel_dirty = true;
}

double PairGranularCapillary::init_one(int i, int j)
{
  const double cutoff = PairGranular::init_one(i, j);
  engine->init_one(i, j, cutoff, cutoff_arg);
  return cutoff;
}

/* ----------------------------------------------------------------------
   start of a run, after every type pair (mixed ones too) is initialised:
   the time-step warning reads the contact model as LAMMPS parsed it (hooke
   with velocity-type damping: a linear spring-dashpot, constant coefficient)
------------------------------------------------------------------------- */

void PairGranularCapillary::setup()
{
  PairGranular::setup();
  engine->stability_warning([this](int i, int j, double meff) {
    const CapillaryCompat::Contact c = CapillaryCompat::granular_contact(this, i, j);
    if (!c.hooke) return (double) HUGE_VAL;
    double gamma = -1.0;
    if (c.damping == "velocity") gamma = c.damp;
    else if (c.damping == "mass_velocity") gamma = c.damp * meff;
    else if (c.damping == "none") gamma = 0.0;
    return gamma >= 0.0 ? Capillary::critical_step_contact(c.kn, gamma, meff) : HUGE_VAL;
  });
}

/* ---------------------------------------------------------------------- */

void PairGranularCapillary::compute(int eflag, int vflag)
{
  if (kernel_dirty) choose_kernels();
  if (kernel_loop) (this->*kernel_loop)(eflag, vflag);
  else PairGranular::compute(eflag, vflag);
  // pair granular sets its contact flags for every pair of the list at every step when
  // it keeps history (and no special bonds skip pairs)
  int **touch = (use_history && fix_history && !atom->molecular) ? fix_history->firstflag : nullptr;
  engine->compute(list, touch);
}

/* ----------------------------------------------------------------------
   single(): contact force of pair granular plus the bridge terms, if a
   bridge links i and j; svector[sv_base + 0..2] = capillary, lubrication,
   volume (sv_base = 12 with the contact models of pair granular that have no
   extra outputs: pair/local p13 p14 p15)
------------------------------------------------------------------------- */

double PairGranularCapillary::single(int i, int j, int itype, int jtype, double rsq,
                                     double factor_coul, double factor_lj, double &fforce)
{
  PairGranular::single(i, j, itype, jtype, rsq, factor_coul, factor_lj, fforce);
  engine->single(i, j, rsq, fforce, &svector[sv_base]);
  return 0.0;
}

/* ---------------------------------------------------------------------- */

// PairGranular::read_restart() of 29Sep2021 restores the coefficients but not its
// history flags nor the global cutoff, so a restarted pair granular loses its
// tangential history.  Instead of its restart data we store our settings and every
// pair_coeff command, and replay them on read_restart(): the restarted pair is
// then set up exactly as the original one was.

void PairGranularCapillary::write_restart_settings(FILE *fp)
{
  engine->write_settings(fp);
  int n = (int) cutoff_arg.size();
  fwrite(&n, sizeof(int), 1, fp);
  if (n) fwrite(cutoff_arg.data(), 1, n, fp);
}

void PairGranularCapillary::read_restart_settings(FILE *fp)
{
  engine->read_settings(fp);
  int n = 0;
  if (comm->me == 0) utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  std::vector<char> s(n + 1, '\0');
  if (comm->me == 0 && n) utils::sfread(FLERR, s.data(), 1, n, fp, nullptr, error);
  MPI_Bcast(s.data(), n + 1, MPI_CHAR, 0, world);
  cutoff_arg = s.data();
  std::vector<char *> pass;
  if (n) pass.push_back(s.data());
  PairGranular::settings((int) pass.size(), pass.data());
}

void PairGranularCapillary::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  engine->write_coeff_history(fp);
}

void PairGranularCapillary::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  engine->replay_coeff_history(fp, [this](int narg, char **arg) { coeff(narg, arg); });
}

/* ---------------------------------------------------------------------- */

double PairGranularCapillary::memory_usage()
{
  return PairGranular::memory_usage() + engine->memory_usage();
}

/* ----------------------------------------------------------------------
   the compiled contact kernel (issue 32, doc/speed-accuracy.md)

   Chosen per type pair at the first compute() after each init (every type
   pair, mixed ones too, is then initialised): one templated loop when a
   single kernel covers every type pair; when several kernels do, or some type
   pairs are not covered, one loop that calls each covered type pair's kernel
   through a per-type-pair function pointer and each other type pair's own
   LAMMPS GranularModel (its public per-pair calls), the pairs in LAMMPS's
   order (so the force sums are LAMMPS's); LAMMPS's own compute() when no type
   pair is covered, with 'kernel lammps', with a rigid-body fix (its body
   masses) or a heat model, or on a LAMMPS version the kernel does not follow.
   Cost: that of LAMMPS's loop, O(pairs of the neighbour list), with no
   virtual call per pair of a covered type pair.
------------------------------------------------------------------------- */

using Capillary::Contact::ContactCoeffs;
using Capillary::Contact::PairIn;
using Capillary::Contact::PairOut;

namespace {
using namespace Capillary::Contact;
constexpr int NKERNELS = NNORMAL * NDAMPING * NTANGENTIAL * NROLLING * NTWISTING;
constexpr int kernel_index(int n, int d, int t, int r, int w)
{
  return (((n * NDAMPING + d) * NTANGENTIAL + t) * NROLLING + r) * NTWISTING + w;
}
}    // namespace

template <int K>
std::pair<PairGranularCapillary::KernelLoopFn, PairGranularCapillary::KernelPairFn>
PairGranularCapillary::kernel_at(int k)
{
  using namespace Capillary::Contact;
  constexpr int W = K % NTWISTING, R = (K / NTWISTING) % NROLLING,
                T = (K / (NTWISTING * NROLLING)) % NTANGENTIAL,
                D = (K / (NTWISTING * NROLLING * NTANGENTIAL)) % NDAMPING,
                N = K / (NTWISTING * NROLLING * NTANGENTIAL * NDAMPING);
  static_assert(kernel_index(N, D, T, R, W) == K, "kernel index");
  if (k == K) {
    // compile time and size: a loop of its own for each combination without rolling and
    // twisting, and for those with them and a tangential history; the others (rolling or
    // twisting with linear_nohistory) call their kernel through kernel_mixed's pointer
    KernelLoopFn loop = nullptr;
    if constexpr ((R == ROLL_NONE && W == TWIST_NONE) || T != LINEAR_NOHISTORY)
      loop = &PairGranularCapillary::kernel_uniform<N, D, T, R, W>;
    return {loop, &contact_call<N, D, T, R, W>};
  }
  if constexpr (K + 1 < NKERNELS) return kernel_at<K + 1>(k);
  else return {nullptr, nullptr};
}

void PairGranularCapillary::choose_kernels()
{
  using namespace Capillary::Contact;
  kernel_dirty = false;
  kernel_loop = nullptr;
  const int nt = atom->ntypes, nt1 = nt + 1;
  kcoeffs.assign((size_t) nt1 * nt1, ContactCoeffs());
  kpair.assign((size_t) nt1 * nt1, nullptr);
  kmodel.assign((size_t) nt1 * nt1, nullptr);
  std::string why, table;
  int first = -1, ncovered = 0, nlammps = 0;
  bool uniform = true;
  double dt0 = 0.0;
  for (int i = 1; i <= nt && why.empty(); i++)
    for (int j = i; j <= nt && why.empty(); j++) {
      CapillaryCompat::KernelChoice kc = CapillaryCompat::contact_kernel(this, i, j, lmp->num_ver);
      if (kc.name.empty()) {    // not a sub-model: the LAMMPS version, or no model
        why = kc.why.empty() ? "no contact model read" : kc.why;
        break;
      }
      if (!kc.covered) {
        // this type pair through its own GranularModel
        nlammps++;
        kmodel[(size_t) i * nt1 + j] = kmodel[(size_t) j * nt1 + i] =
            CapillaryCompat::granular_model(this, i, j);
        table += fmt::format("  {} {}: LAMMPS's GranularModel ({}: {} not in the kernel)\n",
                             i, j, kc.name, kc.why);
        continue;
      }
      ncovered++;
      const int k = kernel_index(kc.normal, kc.damping, kc.tangential, kc.rolling, kc.twisting);
      if (first < 0) {
        first = k;
        dt0 = kc.dt;
      }
      if (k != first) uniform = false;
      if (kc.dt != dt0) why = "time steps differ between type pairs";
      kcoeffs[(size_t) i * nt1 + j] = kcoeffs[(size_t) j * nt1 + i] = kc.coeffs;
      kpair[(size_t) i * nt1 + j] = kpair[(size_t) j * nt1 + i] = kernel_at<0>(k).second;
      table += fmt::format("  {} {}: kernel {}\n", i, j, kc.name);
    }
  if (kernel_lammps) why = "kernel lammps";
  else if (fix_rigid) why = "a rigid-body fix (body masses)";
  else if (CapillaryCompat::granular_heat(this)) why = "a heat model";
  else if (why.empty() && ncovered == 0) why = "no type pair in the kernel";
  if (why.empty()) {
    kdt = dt0;
    ksize_history = use_history ? CapillaryCompat::granular_size_history(this) : 0;
    if (nlammps) kernel_loop = &PairGranularCapillary::kernel_mixed<true>;
    else if (uniform && kernel_at<0>(first).first) kernel_loop = kernel_at<0>(first).first;
    else kernel_loop = &PairGranularCapillary::kernel_mixed<false>;
    kone = true;
    for (int i = 1; i <= nt; i++)
      for (int j = 1; j <= nt; j++)
        if (memcmp(&kcoeffs[(size_t) i * nt1 + j], &kcoeffs[nt1 + 1], sizeof(ContactCoeffs)))
          kone = false;
  }
  if (comm->me == 0) {
    if (kernel_loop && nlammps)
      utils::logmesg(lmp, "pair granular/capillary: compiled contact kernel for {} type "
                     "pair(s), LAMMPS's GranularModel for {}, in one pass:\n{}", ncovered,
                     nlammps, table);
    else if (kernel_loop)
      utils::logmesg(lmp, "pair granular/capillary: compiled contact kernel ({}) for every "
                     "type pair:\n{}", uniform ? "one combination" : "several combinations",
                     table);
    else
      utils::logmesg(lmp, "pair granular/capillary: LAMMPS's GranularModel path for every "
                     "type pair ({})\n{}", why, ncovered == 0 ? table : std::string());
  }
}

// one pass over the neighbour list, history kept as PairGranular::compute() keeps it
// (touch flags and values of every listed pair at every step, zeroed when apart);
// eval(itype, jtype, in, history, update, out) is the contact of one touching pair of a
// covered type pair; LMP: some type pairs take their LAMMPS GranularModel (kmodel)
template <bool LMP, class Eval>
void PairGranularCapillary::kernel_pass(int eflag, int vflag, Eval eval)
{
  ev_init(eflag, vflag);
  const bool update_history = update->setupflag == 0;
  if (LMP) CapillaryCompat::granular_history_update(this, update_history);
  const int *const type = atom->type;
  double **const x = atom->x;
  double **const v = atom->v;
  double **const f = atom->f;
  double **const omega = atom->omega;
  double **const torque = atom->torque;
  const double *const radius = atom->radius;
  const double *const rmass = atom->rmass;
  const int *const mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double *const special_lj = force->special_lj;
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  const bool plain = !atom->molecular;
  const bool hist = use_history;    // locals: the force stores cannot change them
  const int frozen_bit = freeze_group_bit;
  int **const firsttouch = hist ? fix_history->firstflag : nullptr;
  double **const firsthistory = hist ? fix_history->firstvalue : nullptr;
  const int nh = ksize_history;
  void *const *const lmodel = LMP ? kmodel.data() : nullptr;
  const int nt1 = atom->ntypes + 1;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *const touch = hist ? firsttouch[i] : nullptr;
    double *const allhistory = hist ? firsthistory[i] : nullptr;
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    // atom i's data in locals, and its force and torque summed here: the same additions
    // in the same order as into f[i] (no other pair of this run of j touches atom i's
    // slot: j != i), without a reload after each store through f
    const double xi[3] = {x[i][0], x[i][1], x[i][2]};
    const double vi[3] = {v[i][0], v[i][1], v[i][2]};
    const double wi[3] = {omega[i][0], omega[i][1], omega[i][2]};
    double fi[3] = {f[i][0], f[i][1], f[i][2]};
    double ti[3] = {torque[i][0], torque[i][1], torque[i][2]};
    const double radi = radius[i];
    const double mi = rmass[i];
    const bool ifrozen = mask[i] & frozen_bit;
    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      // without molecules no neighbour carries special bits: factor 1, the products by it
      // exact, left out
      const double factor_lj = plain ? 1.0 : special_lj[sbmask(j)];
      j &= NEIGHMASK;
      if (factor_lj == 0) continue;
      PairOut o;
      double dx[3];
      if (LMP && lmodel[itype * nt1 + type[j]]) {
        // a type pair the kernel does not cover: LAMMPS's own model, its own contact test
        // (a cohesive model touches beyond overlap)
        const double mj = rmass[j];
        double meff = mi * mj / (mi + mj);
        if (ifrozen) meff = mj;
        if (mask[j] & frozen_bit) meff = mi;
        const CapillaryCompat::ModelPairIn in{x[i], x[j], v[i], v[j], omega[i], omega[j],
                                              radi, radius[j], meff, i, j, itype, type[j]};
        double *const h = hist ? &allhistory[nh * jj] : nullptr;
        if (!CapillaryCompat::granular_model_pair(lmodel[itype * nt1 + type[j]], in,
                                                  hist ? touch[jj] : -1, h, o)) {
          if (hist) {
            touch[jj] = 0;
            for (int k = 0; k < nh; k++) h[k] = 0.0;
          }
          continue;
        }
        if (hist) touch[jj] = 1;
        for (int k = 0; k < 3; k++) dx[k] = x[i][k] - x[j][k];
      } else {
        const double *const xj = x[j];
        for (int k = 0; k < 3; k++) dx[k] = xi[k] - xj[k];
        const double rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
        const double radj = radius[j];
        const double radsum = radi + radj;
        if (!(rsq < radsum * radsum)) {
          if (hist) {
            touch[jj] = 0;
            double *h = &allhistory[nh * jj];
            if (nh == 3) h[0] = h[1] = h[2] = 0.0;    // the tangential history alone
            else
              for (int k = 0; k < nh; k++) h[k] = 0.0;
          }
          continue;
        }
        if (hist) touch[jj] = 1;
        // effective mass; a frozen atom's partner moves alone
        const double mj = rmass[j];
        double meff = mi * mj / (mi + mj);
        if (ifrozen) meff = mj;
        if (mask[j] & frozen_bit) meff = mi;
        const PairIn in{dx, rsq, radi, radj, radsum, meff, vi, v[j], wi, omega[j]};
        double *const h = hist ? &allhistory[nh * jj] : nullptr;
        eval(itype, type[j], in, h, update_history, o);
      }
      if (!plain)
        for (int k = 0; k < 3; k++) {
          o.f[k] *= factor_lj;
          o.ti[k] *= factor_lj;
          o.tj[k] *= factor_lj;
        }
      for (int k = 0; k < 3; k++) {
        fi[k] += o.f[k];
        ti[k] += o.ti[k];
      }
      if (newton_pair || j < nlocal)
        for (int k = 0; k < 3; k++) {
          f[j][k] -= o.f[k];
          torque[j][k] += o.tj[k];
        }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, o.f[0], o.f[1], o.f[2], dx[0], dx[1],
                     dx[2]);
    }
    for (int k = 0; k < 3; k++) {
      f[i][k] = fi[k];
      torque[i][k] = ti[k];
    }
  }
}

// one kernel for every type pair: the contact inlined in the loop; with one set of
// coefficients for all type pairs (pair_coeff * *) the loop reads no types
template <int N, int D, int T, int R, int W>
void PairGranularCapillary::kernel_uniform(int eflag, int vflag)
{
  const ContactCoeffs *const kc = kcoeffs.data();
  const int nt1 = atom->ntypes + 1;
  const double dt = kdt;
  // one set of coefficients for all: a loop of its own, for the combinations without
  // rolling and twisting only (compile time)
  if constexpr (R == Capillary::Contact::ROLL_NONE && W == Capillary::Contact::TWIST_NONE) {
    if (kone) {
      const ContactCoeffs c = kc[nt1 + 1];
      kernel_pass<false>(eflag, vflag,
                         [c, dt](int, int, const PairIn &in, double *h, bool up,
                                 PairOut &o) CAPILLARY_INLINE_LAMBDA {
                           Capillary::Contact::contact<N, D, T, R, W>(c, dt, up, in, h, o);
                         });
      return;
    }
  }
  kernel_pass<false>(eflag, vflag,
                     [kc, nt1, dt](int it, int jt, const PairIn &in, double *h, bool up,
                                   PairOut &o) CAPILLARY_INLINE_LAMBDA {
                       Capillary::Contact::contact<N, D, T, R, W>(kc[it * nt1 + jt], dt, up,
                                                                  in, h, o);
                     });
}

// several kernels, or some type pairs through LAMMPS (LMP): the type pair's kernel
// through its function pointer
template <bool LMP> void PairGranularCapillary::kernel_mixed(int eflag, int vflag)
{
  const ContactCoeffs *const kc = kcoeffs.data();
  const KernelPairFn *const fn = kpair.data();
  const int nt1 = atom->ntypes + 1;
  const double dt = kdt;
  kernel_pass<LMP>(eflag, vflag,
                   [kc, fn, nt1, dt](int it, int jt, const PairIn &in, double *h, bool up,
                                     PairOut &o) CAPILLARY_INLINE_LAMBDA {
                     fn[it * nt1 + jt](kc[it * nt1 + jt], dt, up, in, h, o);
                   });
}
