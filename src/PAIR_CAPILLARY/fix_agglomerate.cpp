/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   fix agglomerate: see fix_agglomerate.h and doc/fix_agglomerate.rst.
------------------------------------------------------------------------- */

#include "fix_agglomerate.h"

#include "agglomerate_geometry.h"
#include "capillary_lammps_compat.h"
#include "fix_capillary_bridge.h"
#include "capillary_bridge_engine.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <queue>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// values gathered per wet particle: ID, wrapped x, unwrapped x, mass, radius
constexpr int NODE_SIZE = 9;

// gather variable-length blocks of doubles from every rank, in rank order
std::vector<double> allgather(const std::vector<double> &mine, MPI_Comm world, int nprocs)
{
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  return all;
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixAgglomerate::FixAgglomerate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pair(nullptr), state(nullptr), inagg(nullptr)
{
  if (narg < 4) error->all(FLERR, "Illegal fix agglomerate command: expected 'fix ID group agglomerate N'");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0)
    error->all(FLERR, "Illegal fix agglomerate command: N = {} must be a positive integer", arg[3]);

  drain = 1;
  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "drain") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal fix agglomerate command: keyword drain needs yes or no");
      if (strcmp(arg[iarg + 1], "yes") == 0) drain = 1;
      else if (strcmp(arg[iarg + 1], "no") == 0) drain = 0;
      else
        error->all(FLERR, "Illegal fix agglomerate command: drain must be yes or no, not '{}'",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix agglomerate command: unknown keyword '{}'", arg[iarg]);
    }
  }

  restart_global = 1;
  restart_peratom = 1;
  maxexchange = 2;

  vector_flag = 1;
  size_vector = NOUT;
  global_freq = 1;    // a state: the values of the last analysis, readable at any step
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;

  initialised = 0;
  nwet0 = nbond0 = nlost = formed0 = lost0 = 0;
  vdrained0 = liquid0 = 0.0;
  have_com = 0;
  com_prev[0] = com_prev[1] = com_prev[2] = 0.0;
  for (double &o : out) o = 0.0;
  last_analysis = -1;

  create_attribute = 1;
  FixAgglomerate::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) state[i] = inagg[i] = 0.0;
}

/* ---------------------------------------------------------------------- */

FixAgglomerate::~FixAgglomerate()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state);
  memory->destroy(inagg);
}

/* ---------------------------------------------------------------------- */

int FixAgglomerate::setmask()
{
  return END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixAgglomerate::init()
{
  // the bridge store may be replaced when the pair initialises, so it is
  // looked up again at every init
  pair = BridgeEngine::find(lmp);
  if (!pair)
    error->all(FLERR, "fix agglomerate requires pair_style granular/capillary or "
               "gran/hooke/history/capillary (found {})",
               force->pair_style ? force->pair_style : "none");
  if (!pair->has_capillary())
    error->all(FLERR, "fix agglomerate: no pair_coeff of pair {} has the "
                      "capillary keyword, so there are no bridges to follow", pair->style());
  if (!pair->store() || pair->store()->liquid_index < 0)
    error->all(FLERR, "fix agglomerate: pair {} has no liquid (define "
                      "'fix property/atom d_liquid ghost yes' and liquid pair_coeff terms)",
               pair->style());
}

/* ---------------------------------------------------------------------- */

void FixAgglomerate::setup(int /*vflag*/)
{
  analyse();
}

void FixAgglomerate::end_of_step()
{
  analyse();
}

/* ----------------------------------------------------------------------
   the analysis, every N steps.  Every rank gathers the wet particles of
   the group and every bridge, and runs the same deterministic search, so
   membership and geometry are identical on all ranks and do not depend on
   the number of ranks.  Cost: O(wet particles + bridges) of communication.
------------------------------------------------------------------------- */

void FixAgglomerate::analyse()
{
  FixCapillaryBridge *fixb = pair->store();
  const double *liq = atom->dvector[fixb->liquid_index];
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  const imageint *image = atom->image;
  const double *rmass = atom->rmass;
  const double *radius = atom->radius;

  // 1. gather nodes (wet particles of the group) and edges (each bridge once,
  //    from its lower-ID atom)
  std::vector<double> mynodes, myedges;
  for (int i = 0; i < nlocal; i++) {
    for (int m = 0; m < fixb->nbridge[i]; m++) {
      if (fixb->partner[i][m] > tag[i]) {
        myedges.push_back((double) tag[i]);
        myedges.push_back((double) fixb->partner[i][m]);
      }
    }
    if (!(mask[i] & groupbit)) continue;
    if (liq[i] <= 0.0 && fixb->nbridge[i] == 0) continue;
    if (initialised && state[i] == NEW_ATOM) continue;    // never a member: not a node
    double xu[3];
    domain->unmap(x[i], image[i], xu);
    const double rec[NODE_SIZE] = {(double) tag[i], x[i][0], x[i][1], x[i][2], xu[0], xu[1],
                                   xu[2], rmass[i], radius[i]};
    mynodes.insert(mynodes.end(), rec, rec + NODE_SIZE);
  }
  std::vector<double> nodebuf = allgather(mynodes, world, comm->nprocs);
  std::vector<double> edgebuf = allgather(myedges, world, comm->nprocs);

  const int n = static_cast<int>(nodebuf.size() / NODE_SIZE);
  if (!initialised && n == 0)
    error->all(FLERR, "fix agglomerate: group {} has no wet particle (no atom with d_liquid > 0 "
               "or a bridge)", group->names[igroup]);

  // nodes in ID order, so that the result is the same for any decomposition
  std::vector<int> order(n);
  for (int k = 0; k < n; k++) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return nodebuf[a * NODE_SIZE] < nodebuf[b * NODE_SIZE]; });
  std::vector<tagint> ids(n);
  for (int k = 0; k < n; k++) ids[k] = (tagint) nodebuf[order[k] * NODE_SIZE];
  auto node = [&](int k) { return &nodebuf[order[k] * NODE_SIZE]; };
  auto index_of = [&](tagint t) {
    auto it = std::lower_bound(ids.begin(), ids.end(), t);
    return (it != ids.end() && *it == t) ? static_cast<int>(it - ids.begin()) : -1;
  };

  const bigint nedge_all = (bigint) (edgebuf.size() / 2);
  std::vector<std::pair<int, int>> edges;
  for (bigint e = 0; e < nedge_all; e++) {
    const int a = index_of((tagint) edgebuf[2 * e]);
    const int b = index_of((tagint) edgebuf[2 * e + 1]);
    if (a >= 0 && b >= 0) edges.emplace_back(a, b);
  }
  std::sort(edges.begin(), edges.end());

  // 2. connected components; the agglomerate is the largest (ties: the one
  //    with the smallest atom ID)
  std::vector<int> label = Capillary::components(n, edges);
  std::vector<int> size(n, 0);
  for (int k = 0; k < n; k++) size[label[k]]++;
  int best = -1, ncluster = 0;
  for (int k = 0; k < n; k++) {
    if (label[k] != k) continue;
    if (size[k] >= 2) ncluster++;
    if (best < 0 || size[k] > size[best]) best = k;
  }
  members.clear();
  std::vector<tagint> outside;
  for (int k = 0; k < n; k++) {
    if (best >= 0 && label[k] == best) members.push_back(ids[k]);
    else outside.push_back(ids[k]);
  }
  auto is_in = [](const std::vector<tagint> &v, tagint t) {
    return std::binary_search(v.begin(), v.end(), t);
  };

  // 3. bookkeeping: initial sets, particles that left, drainage
  if (!initialised) {
    liquid0 = fixb->compute_vector(1) + fixb->compute_vector(2);
    vdrained0 = fixb->vdrained;
    nwet0 = (bigint) members.size();
    for (int i = 0; i < nlocal; i++) state[i] = is_in(members, tag[i]) ? 1.0 : 0.0;
    if (!outside.empty() && comm->me == 0)
      error->warning(FLERR, "fix agglomerate: {} wet particles are not linked to the agglomerate "
                     "at the start; {}", outside.size(),
                     drain ? "their liquid is drained" : "they are not counted as its members");
  } else {
    bigint one = 0;
    for (int i = 0; i < nlocal; i++) {
      if (state[i] == 1.0 && !is_in(members, tag[i])) {
        state[i] = 2.0;
        one++;
      }
    }
    bigint all = 0;
    MPI_Allreduce(&one, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    nlost += all;
  }
  if (drain && !outside.empty()) pair->drain_atoms(outside);

  // bridges now: every bridge in the system, minus those just drained
  bigint nbond = 0;
  for (bigint e = 0; e < nedge_all; e++) {
    if (drain && (is_in(outside, (tagint) edgebuf[2 * e]) ||
                  is_in(outside, (tagint) edgebuf[2 * e + 1])))
      continue;
    nbond++;
  }
  const bigint lost_now = fixb->nruptured + fixb->ndrained;
  if (!initialised) {
    nbond0 = nbond;
    formed0 = fixb->nformed;
    lost0 = lost_now;
    initialised = 1;
  }

  // 4. geometry of the agglomerate: positions made contiguous across
  //    periodic boundaries by walking the bridges with the minimum image
  //    convention, starting from the unwrapped position of its lowest ID
  const int nm = static_cast<int>(members.size());
  double com[3] = {com_prev[0], com_prev[1], com_prev[2]};
  double long_axis = 0.0, mean_diam = 0.0;
  if (nm > 0) {
    std::vector<int> first(n + 1, 0), adj;
    for (const auto &e : edges)
      if (label[e.first] == best) {
        first[e.first + 1]++;
        first[e.second + 1]++;
      }
    for (int k = 0; k < n; k++) first[k + 1] += first[k];
    adj.resize(first[n]);
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (const auto &e : edges)
      if (label[e.first] == best) {
        adj[fill[e.first]++] = e.second;
        adj[fill[e.second]++] = e.first;
      }

    std::vector<double> pos(3 * n, 0.0);
    std::vector<char> seen(n, 0);
    std::queue<int> todo;
    const double *r0 = node(best);
    for (int d = 0; d < 3; d++) pos[3 * best + d] = r0[4 + d];
    seen[best] = 1;
    todo.push(best);
    while (!todo.empty()) {
      const int u = todo.front();
      todo.pop();
      for (int a = first[u]; a < first[u + 1]; a++) {
        const int v = adj[a];
        if (seen[v]) continue;
        double dx[3];
        for (int d = 0; d < 3; d++) dx[d] = node(v)[1 + d] - node(u)[1 + d];
        CapillaryCompat::minimum_image(domain, dx);
        for (int d = 0; d < 3; d++) pos[3 * v + d] = pos[3 * u + d] + dx[d];
        seen[v] = 1;
        todo.push(v);
      }
    }

    double mtot = 0.0, c[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < n; k++) {
      if (label[k] != best) continue;
      const double m = node(k)[7];
      mtot += m;
      for (int d = 0; d < 3; d++) c[d] += m * pos[3 * k + d];
    }
    for (int d = 0; d < 3; d++) c[d] /= mtot;

    // keep the centre of mass continuous in time: a change of the starting
    // atom may shift the whole cluster by a box vector
    double shift[3] = {0.0, 0.0, 0.0};
    if (have_com) {
      double delta[3] = {c[0] - com_prev[0], c[1] - com_prev[1], c[2] - com_prev[2]};
      double lamda[3];
      const double *hi = domain->h_inv, *h = domain->h;
      lamda[0] = hi[0] * delta[0] + hi[5] * delta[1] + hi[4] * delta[2];
      lamda[1] = hi[1] * delta[1] + hi[3] * delta[2];
      lamda[2] = hi[2] * delta[2];
      const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
      double nl[3];
      for (int d = 0; d < 3; d++) nl[d] = per[d] ? std::round(lamda[d]) : 0.0;
      shift[0] = -(h[0] * nl[0] + h[5] * nl[1] + h[4] * nl[2]);
      shift[1] = -(h[1] * nl[1] + h[3] * nl[2]);
      shift[2] = -h[2] * nl[2];
    }
    for (int d = 0; d < 3; d++) com[d] = c[d] + shift[d];

    // gyration tensor of the union of the member spheres: centres plus each
    // sphere's own r^2/5 (mass-weighted)
    double g[9] = {0.0};
    for (int k = 0; k < n; k++) {
      if (label[k] != best) continue;
      const double m = node(k)[7], r = node(k)[8];
      double dr[3];
      for (int d = 0; d < 3; d++) dr[d] = pos[3 * k + d] - c[d];
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) g[3 * a + b] += m * dr[a] * dr[b];
      for (int a = 0; a < 3; a++) g[4 * a] += m * 0.2 * r * r;
    }
    for (double &v : g) v /= mtot;
    Capillary::equivalent_ellipsoid(g, long_axis, mean_diam);
    for (int d = 0; d < 3; d++) com_prev[d] = com[d];
    have_com = 1;
  }

  // 5. per-atom membership and the outputs
  for (int i = 0; i < nlocal; i++) inagg[i] = is_in(members, tag[i]) ? 1.0 : 0.0;

  const bigint formed = fixb->nformed - formed0;
  const bigint lostb = lost_now - lost0;
  out[NAGG] = nm;
  out[NWET0] = nwet0;
  out[NBOND] = nbond;
  out[NBOND0] = nbond0;
  out[NBOND_LOST] = lostb;
  out[NBOND_FORMED] = formed;
  out[NLOST] = nlost;
  out[MB] = nbond0 > 0 ? (double) lostb / nbond0 : 0.0;
  out[ME] = nwet0 > 0 ? (double) nlost / nwet0 : 0.0;
  out[MG] = Capillary::elongation(long_axis, mean_diam);
  out[LONG_AXIS] = long_axis;
  out[MEAN_DIAM] = mean_diam;
  out[VDRAINED] = fixb->vdrained - vdrained0;
  out[COMX] = com[0];
  out[COMY] = com[1];
  out[COMZ] = com[2];
  out[NCLUSTER] = ncluster;
  out[LIQUID0] = liquid0;
  last_analysis = update->ntimestep;
}

/* ---------------------------------------------------------------------- */

double FixAgglomerate::compute_vector(int n)
{
  return out[n];
}

bool FixAgglomerate::is_member(tagint t) const
{
  return std::binary_search(members.begin(), members.end(), t);
}

/* ----------------------------------------------------------------------
   per-atom state moves with the atoms and goes to restart files
------------------------------------------------------------------------- */

void FixAgglomerate::grow_arrays(int nmax)
{
  memory->grow(state, nmax, "agglomerate:state");
  memory->grow(inagg, nmax, "agglomerate:inagg");
  vector_atom = inagg;
}

// an atom created after the start (create_atoms, fix pour, ...) is neither an initial
// member nor ever in the agglomerate, wet or not (state 3); before the first analysis
// it is an atom like any other
void FixAgglomerate::set_arrays(int i)
{
  state[i] = NEW_ATOM;
  inagg[i] = 0.0;
}

void FixAgglomerate::copy_arrays(int i, int j, int /*delflag*/)
{
  state[j] = state[i];
  inagg[j] = inagg[i];
}

int FixAgglomerate::pack_exchange(int i, double *buf)
{
  buf[0] = state[i];
  buf[1] = inagg[i];
  return 2;
}

int FixAgglomerate::unpack_exchange(int nlocal, double *buf)
{
  state[nlocal] = buf[0];
  inagg[nlocal] = buf[1];
  return 2;
}

void FixAgglomerate::write_restart(FILE *fp)
{
  const double list[12] = {(double) initialised, (double) nwet0, (double) nbond0,
                           (double) nlost,       (double) formed0, (double) lost0,
                           vdrained0,            liquid0,          (double) have_com,
                           com_prev[0],          com_prev[1],      com_prev[2]};
  if (comm->me == 0) {
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 12, fp);
  }
}

void FixAgglomerate::restart(char *buf)
{
  auto list = (double *) buf;
  initialised = static_cast<int>(list[0]);
  nwet0 = (bigint) list[1];
  nbond0 = (bigint) list[2];
  nlost = (bigint) list[3];
  formed0 = (bigint) list[4];
  lost0 = (bigint) list[5];
  vdrained0 = list[6];
  liquid0 = list[7];
  have_com = static_cast<int>(list[8]);
  for (int d = 0; d < 3; d++) com_prev[d] = list[9 + d];
}

int FixAgglomerate::pack_restart(int i, double *buf)
{
  buf[0] = 2;    // count of values including itself (LAMMPS convention)
  buf[1] = state[i];
  return 2;
}

void FixAgglomerate::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  state[nlocal] = extra[nlocal][m + 1];
}

int FixAgglomerate::size_restart(int /*i*/)
{
  return 2;
}

int FixAgglomerate::maxsize_restart()
{
  return 2;
}

double FixAgglomerate::memory_usage()
{
  return 2.0 * atom->nmax * sizeof(double) + members.capacity() * sizeof(tagint);
}
