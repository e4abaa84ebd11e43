/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, unit "candidates" -- see capillary_candidates.h
------------------------------------------------------------------------- */

#include "capillary_candidates.h"

#include "capillary_input.h"
#include "capillary_law.h"
#include "capillary_liquid_rules.h"
#include "fix_capillary_bridge.h"

#include "atom.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using Capillary::LiquidCoeff;

/* ---------------------------------------------------------------------- */

BridgeCandidates::BridgeCandidates(LAMMPS *lmp, const LiquidInput &in) :
    Pointers(lmp), rmax_all(0.0), track_payers(1), oversize({0, 0, 0.0, 0.0, 0, 0}), input(in),
    fixb(nullptr), liquid_index(-1), pay_valid(0), pay_stamp(-1), pay_list(nullptr),
    pay_nlocal(-1)
{
}

/* ----------------------------------------------------------------------
   the largest radius of any type, and for each type the smallest volume of
   a new bridge it could form (its smallest share bounds what it must hold)
------------------------------------------------------------------------- */

void BridgeCandidates::init(const double *maxrad_dynamic, const double *maxrad_frozen,
                            FixCapillaryBridge *store, int index)
{
  fixb = store;
  liquid_index = index;
  pay_valid = 0;
  const int ntypes = input.ntypes();
  rmax_all = 0.0;
  vmin_type.assign(ntypes + 1, HUGE_VAL);
  for (int i = 1; i <= ntypes; i++)
    rmax_all = MAX(rmax_all, MAX(maxrad_dynamic[i], maxrad_frozen[i]));
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const LiquidCoeff &c = input.lc(i, j);
      if (!c.cap) continue;
      // a film bridge is a fraction of what the atom has: any wet atom can pay it
      const double v = (c.vrule == Capillary::VOLUME_FILM) ? 0.0 : c.vbridge;
      vmin_type[i] = MIN(vmin_type[i], v);
      vmin_type[j] = MIN(vmin_type[j], v);
    }
}

/* ----------------------------------------------------------------------
   the volume of a new bridge between i and j and what each pays
   (capillary_liquid_rules.h): V_b of the pair, or the fraction of the two
   films of now, i.e. of the start of the step (this step's ruptures and
   formations are decided later), so that the shares of every candidate are
   fixed when the payment rule starts.  A film bridge takes at most its
   pair's 'max' or implicit cap; the first that the implicit cap cuts is
   noted for the census's one-time WARNING.
------------------------------------------------------------------------- */

Capillary::BridgeShares BridgeCandidates::shares(const LiquidCoeff &lq, int i, int j)
{
  if (lq.vrule != Capillary::VOLUME_FILM)
    return Capillary::fixed_shares(lq.vbridge, atom->radius[i], atom->radius[j]);
  const double *liq = atom->dvector[liquid_index];
  const double cap = lq.film_cap();
  // a pair without 'max' whose uncapped volume F (L_i + L_j) exceeds its implicit cap
  // (or that has none yet: liquid that came after the set-up other than through fix
  // capillary/wet): the lowest-ID such candidate, for the census's WARNING (ERROR)
  if (!(lq.vmax > 0.0) && lq.film * (liq[i] + liq[j]) > cap) {
    const tagint lo = MIN(atom->tag[i], atom->tag[j]);
    if (oversize.lo == 0 || lo < oversize.lo)
      oversize = {lo, MAX(atom->tag[i], atom->tag[j]), lq.film * (liq[i] + liq[j]), cap,
                  atom->type[i], atom->type[j]};
  }
  // with no cap at all the volume is uncapped, and the census stops the run on it
  return Capillary::film_shares(lq.film, cap, liq[i], liq[j]);
}

/* ----------------------------------------------------------------------
   the homogeneous initial distribution: a bridge between every pair of
   wet atoms whose gap is at most d_rupt, paid by both in proportion to
   radius.  The wet local and ghost atoms are binned in cells of the bridge
   reach, so the search is O(wet atoms), never all pairs.
------------------------------------------------------------------------- */

void BridgeCandidates::initial()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  double **x = atom->x;
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  // the largest reach of any pair of wet types
  double reach = 0.0;
  const int ntypes = input.ntypes();
  for (int ti = 1; ti <= ntypes; ti++)
    for (int tj = ti; tj <= ntypes; tj++)
      if (input.lc(ti, tj).cap) {
        const LiquidCoeff &c = input.lc(ti, tj);
        // a film bridge's d_rupt follows its volume, at most that of the bound
        const double d = (c.vrule == Capillary::VOLUME_FILM) ? c.dreach : c.drupt;
        reach = MAX(reach, 2.0 * rmax_all + d);
      }
  std::vector<int> wet;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int j = 0; j < nall; j++)
    if (liq[j] > 0.0) {
      wet.push_back(j);
      for (int d = 0; d < 3; d++) {
        lo[d] = MIN(lo[d], x[j][d]);
        hi[d] = MAX(hi[d], x[j][d]);
      }
    }
  cand.clear();
  oversize.lo = 0;
  if (!wet.empty() && reach > 0.0) {
    // cells at least one reach wide, and no more cells than a few per wet atom
    double cell = reach;
    long nc[3];
    for (;;) {
      long total = 1;
      for (int d = 0; d < 3; d++) {
        nc[d] = (long) ((hi[d] - lo[d]) / cell) + 1;
        total *= nc[d];
      }
      if (total <= 8 * (long) wet.size() + 64) break;
      cell *= 1.5;
    }
    auto cell_of = [&](int j, long c[3]) {
      for (int d = 0; d < 3; d++) c[d] = MIN(nc[d] - 1, (long) ((x[j][d] - lo[d]) / cell));
    };
    const long ncell = nc[0] * nc[1] * nc[2];
    std::vector<int> head(ncell, -1), next(wet.size(), -1);
    for (int k = (int) wet.size() - 1; k >= 0; k--) {
      long c[3];
      cell_of(wet[k], c);
      const long id = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
      next[k] = head[id];
      head[id] = k;
    }
    for (int i : wet) {
      if (i >= nlocal) continue;
      long c[3];
      cell_of(i, c);
      for (long cz = MAX(0L, c[2] - 1); cz <= MIN(nc[2] - 1, c[2] + 1); cz++)
        for (long cy = MAX(0L, c[1] - 1); cy <= MIN(nc[1] - 1, c[1] + 1); cy++)
          for (long cx = MAX(0L, c[0] - 1); cx <= MIN(nc[0] - 1, c[0] + 1); cx++)
            for (int k = head[(cz * nc[1] + cy) * nc[0] + cx]; k >= 0; k = next[k]) {
              const int j = wet[k];
              if (tag[j] <= tag[i] && j < nlocal) continue;    // local pairs once
              if (tag[j] == tag[i]) continue;
              const int ti = type[i], tj = type[j];
              const LiquidCoeff &lq = input.lc(ti, tj);
              if (!lq.cap) continue;
              const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1],
                           dz = x[i][2] - x[j][2];
              const double gap = sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j];
              if (lq.vrule == Capillary::VOLUME_FILM) {
                if (gap > lq.dreach) continue;
                const Capillary::BridgeShares s = shares(lq, i, j);
                if (gap > Capillary::rupture_distance(s.v, lq.theta)) continue;
                if (fixb->find_bridge(i, tag[j]) >= 0) continue;
                cand.push_back({i, j, s.v, s.si, s.sj});
                continue;
              }
              if (gap > lq.drupt) continue;
              if (fixb->find_bridge(i, tag[j]) >= 0) continue;
              const double v = lq.vbridge;
              cand.push_back({i, j, v, Capillary::liquid_share(v, radius[i], radius[j]),
                              Capillary::liquid_share(v, radius[j], radius[i])});
            }
    }
  }
}

/* ----------------------------------------------------------------------
   candidate new bridges: touching pairs of wet atoms, not yet bridged,
   that can both pay their share; atoms with less liquid than any share
   they could pay are skipped before their neighbours
------------------------------------------------------------------------- */

void BridgeCandidates::on_contact(NeighList *list, int **touch)
{
  cand.clear();
  oversize.lo = 0;
  const int inum = list->inum;
  if (inum == 0) return;
  // x is a contiguous n x 3 block (memory->create): one base pointer
  const double *x = atom->x[0];
  const double *radius = atom->radius;
  const double *liq = atom->dvector[liquid_index];
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const int *nbridge = fixb->nbridge;
  if ((int) payers.size() < inum) payers.resize(inum);
  int *pay = payers.data();
  int npay = 0;
  if (make_payers(list)) {
    // the set in ascending index order, which is the list's (make_payers checked it)
    const int nw = (int) paybits.size();
    for (int w = 0; w < nw; w++)
      for (uint64_t bits = paybits[w]; bits; bits &= bits - 1)
        pay[npay++] = 64 * w + __builtin_ctzll(bits);
  } else {
    // the atoms that could pay a share, in the order of the list, without a branch per
    // atom: payers and atoms whose liquid is spent alternate at random along the list
    // (in LAMMPS's chute two thirds have spent it), and a branch on the test was
    // mispredicted for about a third
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      pay[npay] = i;
      npay += can_pay(liq[i], radius[i], type[i]);
    }
  }
  // In batches of payers, three passes, each in the order of the list, so that the
  // candidates come in the order they always did: (1) the touching neighbours of each
  // payer, without a branch per neighbour (touching and open pairs alternate at random
  // along a row: a branch on the flag was mispredicted about every other pair); (2)
  // those that are wet, again without a branch; (3) the other tests.  Each pass asks
  // for what the next one reads of the partners (random atoms: their liquid, position,
  // radius, type, ID, and the row of bridges of the payer) before it is read, so that
  // the cache misses of a batch overlap instead of following each other.
  constexpr int PAYER_BATCH = 32;
  for (int p0 = 0; p0 < npay; p0 += PAYER_BATCH) {
    const int pend = (npay - p0 < PAYER_BATCH) ? npay : p0 + PAYER_BATCH;
    int n = 0;
    for (int p = p0; p < pend; p++) {
      const int i = pay[p];
      if (p + 8 < npay) {
        const int a = pay[p + 8];
        __builtin_prefetch(firstneigh[a]);
        if (touch) __builtin_prefetch(touch[a]);
      }
      const int *jlist = firstneigh[i];
      const int nj = numneigh[i];
      if ((int) touching_j.size() < n + nj) {
        touching_j.resize(2 * (n + nj));
        touching_i.resize(2 * (n + nj));
      }
      int *bj = touching_j.data(), *bi = touching_i.data();
      const int n0 = n;
      if (touch) {
        const int *touching = touch[i];
        for (int jj = 0; jj < nj; jj++) {
          bj[n] = jlist[jj] & NEIGHMASK;
          bi[n] = i;
          n += (touching[jj] != 0);
        }
      } else {
        for (int jj = 0; jj < nj; jj++) {
          bj[n] = jlist[jj] & NEIGHMASK;
          bi[n++] = i;
        }
      }
      for (int k = n0; k < n; k++) __builtin_prefetch(liq + bj[k]);
      if (n > n0 && nbridge[i] > 0) __builtin_prefetch(fixb->partner[i]);
    }
    const int *bj = touching_j.data(), *bi = touching_i.data();
    if ((int) wet_k.size() < n) wet_k.resize(n);
    int *wk = wet_k.data();
    int nw = 0;
    for (int k = 0; k < n; k++) {
      wk[nw] = k;
      nw += (liq[bj[k]] > 0.0);
    }
    for (int w = 0; w < nw; w++) {
      const int j = bj[wk[w]];
      __builtin_prefetch(x + 3 * j);
      __builtin_prefetch(radius + j);
      __builtin_prefetch(type + j);
      __builtin_prefetch(tag + j);
    }
    for (int w = 0; w < nw; w++) {
      const int k = wk[w];
      const int i = bi[k], j = bj[k];
      const int ti = type[i];
      const int tj = type[j];
      const LiquidCoeff &lq = input.lc(ti, tj);
      if (!lq.cap) continue;
      const double *xi = x + 3 * i, *xj = x + 3 * j;
      const double ri = radius[i];
      const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
      const double radsum = ri + radius[j];
      if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;
      // already bridged (the store's find_bridge, on the row of i read once): the whole
      // row without an early exit, whose place along the row is random (its count is the
      // same for every neighbour of i, so the loop's own branch is predicted)
      const tagint *partners = fixb->partner[i];
      const int nbi = nbridge[i];
      const tagint tj_tag = tag[j];
      int bridged = 0;
      for (int m = 0; m < nbi; m++) bridged |= (partners[m] == tj_tag);
      if (bridged) continue;
      if (lq.vrule == Capillary::VOLUME_FILM) {
        const Capillary::BridgeShares s = shares(lq, i, j);
        cand.push_back({i, j, s.v, s.si, s.sj});
        continue;
      }
      const double v = lq.vbridge;
      const double si = Capillary::liquid_share(v, ri, radius[j]);
      const double sj = Capillary::liquid_share(v, radius[j], ri);
      if (liq[i] < si || liq[j] < sj) continue;
      cand.push_back({i, j, v, si, sj});
    }
  }
}

/* ----------------------------------------------------------------------
   the payer set (on_contact): the owned atoms of the list that can pay, a
   bit per local index.  Made from the list (O(own atoms)) after each
   re-neighbouring (the indices are new), at each run's set-up (set may
   have changed d_liquid between runs), after another unit changed liquid
   outside the events (invalidate_payers), and for a new list; between
   those only the events change liquid, and liquid_changed() follows them.
   Returns 0 when the set cannot stand for the list: the list is not in
   ascending index order (the candidates must come in the list's order),
   or a unit outside the engine writes liquid between re-neighbourings
   (track_payers = 0); the caller then scans the list.
------------------------------------------------------------------------- */

int BridgeCandidates::make_payers(NeighList *list)
{
  if (!track_payers) return 0;
  const int nlocal = atom->nlocal;
  if (pay_valid && pay_stamp == neighbor->lastcall && pay_list == list &&
      pay_nlocal == nlocal && !update->setupflag)
    return 1;
  pay_valid = 0;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  for (int ii = 1; ii < inum; ii++)
    if (ilist[ii] <= ilist[ii - 1]) return 0;
  if (inum > 0 && (ilist[0] < 0 || ilist[inum - 1] >= nlocal)) return 0;
  const double *liq = atom->dvector[liquid_index];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const size_t nw = ((size_t) nlocal + 63) / 64;
  paybits.assign(nw, 0);
  listed.assign(nw, 0);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    listed[i >> 6] |= 1ULL << (i & 63);
    paybits[i >> 6] |= (uint64_t) can_pay(liq[i], radius[i], type[i]) << (i & 63);
  }
  pay_valid = 1;
  pay_stamp = neighbor->lastcall;
  pay_list = list;
  pay_nlocal = nlocal;
  return 1;
}

/* ----------------------------------------------------------------------
   after the events: the atoms whose liquid changed (the ones the event
   protocol sends to the ghosts), O(changed).  Ghosts are not in the set
------------------------------------------------------------------------- */

void BridgeCandidates::liquid_changed(const std::vector<int> &atoms)
{
  if (!pay_valid) return;
  const double *liq = atom->dvector[liquid_index];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = pay_nlocal;
  for (int i : atoms) {
    if (i >= nlocal) continue;
    const uint64_t bit = 1ULL << (i & 63);
    if (!(listed[i >> 6] & bit)) continue;
    if (can_pay(liq[i], radius[i], type[i])) paybits[i >> 6] |= bit;
    else paybits[i >> 6] &= ~bit;
  }
}
