/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Internal fix CAPILLARY/BRIDGE: per-atom storage of liquid bridges.
------------------------------------------------------------------------- */

#include "fix_capillary_bridge.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixCapillaryBridge::FixCapillaryBridge(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nbridge(nullptr), partner(nullptr), volume(nullptr),
    nbridge_out(nullptr), nmax_grown(0)
{
  if (narg != 4) error->all(FLERR, "Illegal fix CAPILLARY/BRIDGE command: expected 'maxbridge'");
  maxbridge = utils::inumeric(FLERR, arg[3], false, lmp);
  if (maxbridge < 1) error->all(FLERR, "Illegal fix CAPILLARY/BRIDGE command: maxbridge < 1");

  restart_global = 1;
  restart_peratom = 1;
  // atoms created during the simulation (create_atoms, fix pour, fix deposit,
  // read_data add) start without bridges: set_arrays() clears their slot
  create_attribute = 1;
  comm_forward = 2;
  maxexchange = 1 + 2 * maxbridge;

  // global vector: see compute_vector()
  vector_flag = 1;
  size_vector = 8;
  global_freq = 1;
  extvector = 0;
  // per-atom vector: number of bridges
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;

  nformed = nruptured = ndrained = 0;
  vdrained = 0.0;
  initialised = 0;
  liquid_index = -1;

  FixCapillaryBridge::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

/* ---------------------------------------------------------------------- */

FixCapillaryBridge::~FixCapillaryBridge()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(nbridge);
  memory->destroy(partner);
  memory->destroy(volume);
  memory->destroy(nbridge_out);
}

/* ---------------------------------------------------------------------- */

int FixCapillaryBridge::setmask()
{
  return 0;
}

/* ---------------------------------------------------------------------- */

int FixCapillaryBridge::find_bridge(int i, tagint jtag) const
{
  for (int m = 0; m < nbridge[i]; m++)
    if (partner[i][m] == jtag) return m;
  return -1;
}

int FixCapillaryBridge::add_bridge(int i, tagint jtag, double v)
{
  if (nbridge[i] >= maxbridge) return 0;
  partner[i][nbridge[i]] = jtag;
  volume[i][nbridge[i]] = v;
  nbridge[i]++;
  return 1;
}

// keeps the remaining records in their order, so that every rank and every
// restart sees the same sequence
int FixCapillaryBridge::remove_bridge(int i, tagint jtag, double &v)
{
  const int m = find_bridge(i, jtag);
  if (m < 0) return 0;
  v = volume[i][m];
  for (int k = m + 1; k < nbridge[i]; k++) {
    partner[i][k - 1] = partner[i][k];
    volume[i][k - 1] = volume[i][k];
  }
  nbridge[i]--;
  return 1;
}

/* ---------------------------------------------------------------------- */

void FixCapillaryBridge::update_output()
{
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) nbridge_out[i] = nbridge[i];
}

/* ----------------------------------------------------------------------
   global vector: 1 bridges, 2 liquid in bridges, 3 free liquid,
   4 formed, 5 ruptured, 6 drained bridges, 7 drained liquid,
   8 total liquid (bridges + free + drained)
------------------------------------------------------------------------- */

double FixCapillaryBridge::compute_vector(int n)
{
  if (n >= 3 && n <= 5) {
    const bigint c[3] = {nformed, nruptured, ndrained};
    return (double) c[n - 3];
  }
  if (n == 6) return vdrained;

  const int nlocal = atom->nlocal;
  const double *liq = (liquid_index >= 0) ? atom->dvector[liquid_index] : nullptr;
  double one[3] = {0.0, 0.0, 0.0}, all[3];
  for (int i = 0; i < nlocal; i++) {
    one[0] += nbridge[i];
    for (int m = 0; m < nbridge[i]; m++) one[1] += volume[i][m];
    if (liq) one[2] += liq[i];
  }
  MPI_Allreduce(one, all, 3, MPI_DOUBLE, MPI_SUM, world);
  // each bridge is stored on both of its atoms
  all[0] *= 0.5;
  all[1] *= 0.5;
  if (n < 3) return all[n];
  return all[1] + all[2] + vdrained;
}

/* ---------------------------------------------------------------------- */

void FixCapillaryBridge::grow_arrays(int nmax)
{
  // new slots hold no bridges, whoever fills them
  const int old = nbridge ? nmax_grown : 0;
  memory->grow(nbridge, nmax, "capillary/bridge:nbridge");
  memory->grow(partner, nmax, maxbridge, "capillary/bridge:partner");
  memory->grow(volume, nmax, maxbridge, "capillary/bridge:volume");
  memory->grow(nbridge_out, nmax, "capillary/bridge:nbridge_out");
  for (int i = old; i < nmax; i++) {
    nbridge[i] = 0;
    nbridge_out[i] = 0.0;
  }
  nmax_grown = nmax;
  vector_atom = nbridge_out;
}

void FixCapillaryBridge::set_arrays(int i)
{
  nbridge[i] = 0;
  nbridge_out[i] = 0.0;
  // and no liquid: fix property/atom of 2021 leaves a new atom the d_liquid of
  // whichever atom held the slot before, which would create liquid from nothing.
  // Liquid given to new atoms afterwards (set, fix capillary/wet) is kept.
  int flag, cols;
  const int k = atom->find_custom("liquid", flag, cols);
  if (k >= 0 && flag == 1 && cols == 0) atom->dvector[k][i] = 0.0;
}

void FixCapillaryBridge::copy_arrays(int i, int j, int /*delflag*/)
{
  nbridge[j] = nbridge[i];
  nbridge_out[j] = nbridge_out[i];
  for (int m = 0; m < nbridge[i]; m++) {
    partner[j][m] = partner[i][m];
    volume[j][m] = volume[i][m];
  }
}

int FixCapillaryBridge::pack_exchange(int i, double *buf)
{
  int n = 0;
  buf[n++] = nbridge[i];
  for (int m = 0; m < nbridge[i]; m++) {
    buf[n++] = ubuf(partner[i][m]).d;
    buf[n++] = volume[i][m];
  }
  return n;
}

int FixCapillaryBridge::unpack_exchange(int nlocal, double *buf)
{
  int n = 0;
  nbridge[nlocal] = static_cast<int>(buf[n++]);
  nbridge_out[nlocal] = nbridge[nlocal];
  for (int m = 0; m < nbridge[nlocal]; m++) {
    partner[nlocal][m] = (tagint) ubuf(buf[n++]).i;
    volume[nlocal][m] = buf[n++];
  }
  return n;
}

/* ---------------------------------------------------------------------- */

void FixCapillaryBridge::write_restart(FILE *fp)
{
  double list[6] = {(double) nformed, (double) nruptured, (double) ndrained,
                    vdrained, (double) initialised, (double) maxbridge};
  if (comm->me == 0) {
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 6, fp);
  }
}

void FixCapillaryBridge::restart(char *buf)
{
  auto list = (double *) buf;
  nformed = (bigint) list[0];
  nruptured = (bigint) list[1];
  ndrained = (bigint) list[2];
  vdrained = list[3];
  initialised = static_cast<int>(list[4]);
  if (static_cast<int>(list[5]) > maxbridge)
    error->all(FLERR, "pair granular/capillary: restart has maxbridge {} > {}; "
               "use pair_style granular/capillary maxbridge {}",
               static_cast<int>(list[5]), maxbridge, static_cast<int>(list[5]));
}

int FixCapillaryBridge::pack_restart(int i, double *buf)
{
  // first value is the count of values including itself (LAMMPS convention)
  int n = 1;
  buf[n++] = nbridge[i];
  for (int m = 0; m < nbridge[i]; m++) {
    buf[n++] = ubuf(partner[i][m]).d;
    buf[n++] = volume[i][m];
  }
  buf[0] = n;
  return n;
}

void FixCapillaryBridge::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int n = 0;
  for (int k = 0; k < nth; k++) n += static_cast<int>(extra[nlocal][n]);
  n++;
  nbridge[nlocal] = static_cast<int>(extra[nlocal][n++]);
  if (nbridge[nlocal] > maxbridge)
    error->one(FLERR, "pair granular/capillary: restart atom has {} bridges > maxbridge {}",
               nbridge[nlocal], maxbridge);
  for (int m = 0; m < nbridge[nlocal]; m++) {
    partner[nlocal][m] = (tagint) ubuf(extra[nlocal][n++]).i;
    volume[nlocal][m] = extra[nlocal][n++];
  }
  nbridge_out[nlocal] = nbridge[nlocal];
}

int FixCapillaryBridge::size_restart(int i)
{
  return 2 + 2 * nbridge[i];
}

int FixCapillaryBridge::maxsize_restart()
{
  return 2 + 2 * maxbridge;
}

/* ----------------------------------------------------------------------
   ghosts get the free liquid and the bridge count of their owner: both
   change during a step (bridge events), and candidates are judged on them
------------------------------------------------------------------------- */

int FixCapillaryBridge::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                          int * /*pbc*/)
{
  const double *liq = atom->dvector[liquid_index];
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    buf[m++] = liq[j];
    buf[m++] = nbridge[j];
  }
  return m;
}

void FixCapillaryBridge::unpack_forward_comm(int n, int first, double *buf)
{
  double *liq = atom->dvector[liquid_index];
  int m = 0;
  for (int i = first; i < first + n; i++) {
    liq[i] = buf[m++];
    nbridge[i] = static_cast<int>(buf[m++]);
  }
}

/* ---------------------------------------------------------------------- */

double FixCapillaryBridge::memory_usage()
{
  const double nmax = atom->nmax;
  return nmax * (sizeof(int) + sizeof(double) + maxbridge * (sizeof(tagint) + sizeof(double)));
}
