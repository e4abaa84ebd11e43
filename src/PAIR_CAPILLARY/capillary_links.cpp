/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, unit "links" -- see capillary_links.h
------------------------------------------------------------------------- */

#include "capillary_links.h"

#include "capillary_input.h"
#include "capillary_lammps_compat.h"
#include "capillary_laws.h"
#include "fix_capillary_bridge.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

BridgeLinks::BridgeLinks(LAMMPS *lmp, Pair *p, const LiquidInput &in, const BridgeLaws &lw) :
    Pointers(lmp), recompute_constants(0), tally(0), any_wet(0), missing_partner(0), nonfinite({0, 0}),
    owner(p), input(in), laws(lw), fixb(nullptr), liquid_index(-1), map_stamp(-1), dirty(1),
    links_dt(-1.0), nold(0)
{
  block_fn = &BridgeLinks::block_sse2;
#if defined(CAPILLARY_AVX2)
  if (__builtin_cpu_supports("avx2")) block_fn = &BridgeLinks::block_avx2;
#endif
}

void BridgeLinks::attach(FixCapillaryBridge *store, int index)
{
  fixb = store;
  liquid_index = index;
  memo.c = nullptr;
  map_stamp = -1;
  dirty = 1;
}

/* ----------------------------------------------------------------------
after re-neighbouring (collective): the ghosts' free liquid and bridge
   counts, the partner map of the new indices, the links
------------------------------------------------------------------------- */

void BridgeLinks::rebuild()
{
  CapillaryCompat::forward_comm(comm, fixb);
  map_stamp = neighbor->lastcall;
  build_map();
  build_links();
  fixb->update_output();    // atoms were exchanged or sorted: the per-atom counts follow
}

int BridgeLinks::stale() const
{
  return neighbor->lastcall != map_stamp;
}

void BridgeLinks::refresh()
{
  if (stale()) rebuild();
  else if (dirty || recompute_constants || update->dt != links_dt) build_links();
}

void BridgeLinks::build_map()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  int n = 0, mine = 0;
  for (int i = 0; i < nall; i++)
    if (liq[i] > 0.0 || fixb->nbridge[i] > 0) {
      n++;
      if (i < nlocal) mine = 1;
    }
  MPI_Allreduce(&mine, &any_wet, 1, MPI_INT, MPI_MAX, world);
  fixb->comm_bytes += (double) sizeof(int);
  tagmap.reset(nall, n);
  // from the top, so that each ID's chain starts at its lowest index (the owned atom)
  for (int i = nall - 1; i >= 0; i--)
    if (liq[i] > 0.0 || fixb->nbridge[i] > 0) tagmap.insert(tag[i], i);
}

// (inline, with the helpers below that only this file calls: build_links() calls them
// per record, and a call through the plugin's PLT each was a third of its instructions)
inline int BridgeLinks::closest_image(int i, tagint jtag) const
{
  int j = tagmap.first(jtag);
  if (j < 0) return -1;
  const double *x = atom->x[0];
  const double *xi = x + 3 * i;
  int best = -1;
  double rbest = HUGE_VAL;
  for (; j >= 0; j = tagmap.next_of(j)) {
    const double *xj = x + 3 * j;
    const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq < rbest) {
      rbest = rsq;
      best = j;
    }
  }
  return best;
}

int BridgeLinks::closest_partner(int i, tagint jtag) const
{
  return closest_image(i, jtag);
}

/* ----------------------------------------------------------------------
   which rank evaluates a bridge: with newton on the owner of the lower ID
   (its force on a ghost partner is reverse-communicated); with newton off
   both owners, each for its own atom, and a pair of owned atoms once
------------------------------------------------------------------------- */

inline int BridgeLinks::keep_link(int i, int j) const
{
  const tagint *tag = atom->tag;
  if (j < atom->nlocal || force->newton_pair) return tag[i] < tag[j];
  return 1;
}

inline BridgeLinks::Link BridgeLinks::make_link(int i, int j, double vb) const
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int ti = atom->type[i], tj = atom->type[j];
  Link l;
  l.i = i;
  l.j = j;
  l.model = (short) input.lc(ti, tj).model;
  l.both = (j < atom->nlocal || force->newton_pair) ? 1 : 0;
  l.jtag = atom->tag[j];
  // fixed while the indices are: set only for a ghost partner of lower ID (newton off)
  l.later = atom->tag[i] > l.jtag ? 1 : 0;
  l.vb = vb;
  const Capillary::LiquidCoeff &c = input.lc(ti, tj);
  const double ri = radius[i], rj = radius[j], mi = rmass[i], mj = rmass[j], dt = update->dt;
  ConstantsMemo &mo = memo;
  if (mo.c == &c && mo.vb == vb && mo.ri == ri && mo.rj == rj && mo.mi == mi && mo.mj == mj &&
      mo.dt == dt) {
    l.b = mo.b;    // the same inputs: the same bits
  } else {
    l.b = Capillary::bridge_constants(c, vb, ri, rj, mi, mj, dt);
    mo = {&c, vb, ri, rj, mi, mj, dt, l.b};
  }
  return l;
}

inline BridgeLinks::Hot BridgeLinks::hot_of(const Link &l)
{
  Hot h;
  h.i = l.i;
  h.j = l.j;
  h.flags = (l.later ? HOT_LATER : 0) | (l.both ? HOT_BOTH : 0) |
      (l.model == Capillary::RICHEFEU ? HOT_RICHEFEU : 0) | (l.b.lubc > 0.0 ? HOT_LUB : 0);
  return h;
}

void BridgeLinks::build_links()
{
  memo.c = nullptr;
  clear_links();
  missing_partner = 0;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  const tagint *tag = atom->tag;
  const double *x = atom->nmax > 0 ? atom->x[0] : nullptr;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  // the records in their order (owned atom, record), each with its partner's ID
  // (the store's rows of partners and volumes are maxbridge wide, a few entries used:
  // rows of later atoms are asked for ahead too)
  recs.clear();
  constexpr int AHEAD_ROW = 8;
  for (int i = 0; i < nlocal; i++) {
    if (i + AHEAD_ROW < nlocal) {
      __builtin_prefetch(fixb->partner[i + AHEAD_ROW]);
      __builtin_prefetch(fixb->volume[i + AHEAD_ROW]);
    }
    for (int m = 0; m < fixb->nbridge[i]; m++) recs.push_back({i, m, fixb->partner[i][m]});
  }
  const int nrec = (int) recs.size();
  // Each record's partner is a random atom: its map slot, its chain, position, radius,
  // mass, type and ID are cache misses one after the other.  The loop asks for them
  // ahead, in two stages (the slot AHEAD_SLOT records ahead, then, once the slot is
  // there, the partner's data AHEAD_DATA records ahead), and does the same work in the
  // same order as before, so the same links in the same order.
  constexpr int AHEAD_SLOT = 16, AHEAD_DATA = 8;
  for (int k = 0; k < nrec && k < AHEAD_SLOT; k++) tagmap.prefetch(recs[k].jt);
  for (int k = 0; k < nrec; k++) {
    if (k + AHEAD_SLOT < nrec) tagmap.prefetch(recs[k + AHEAD_SLOT].jt);
    if (k + AHEAD_DATA < nrec) {
      const Rec &r = recs[k + AHEAD_DATA];
      if (!(newton && tag[r.i] > r.jt)) {
        const int j = tagmap.first(r.jt);
        if (j >= 0) {
          __builtin_prefetch(x + 3 * j);
          __builtin_prefetch(radius + j);
          __builtin_prefetch(rmass + j);
          __builtin_prefetch(type + j);
          __builtin_prefetch(tag + j);
          tagmap.prefetch_next(j);
        }
      }
    }
    const int i = recs[k].i;
    const tagint jt = recs[k].jt;
    // newton on: the owner of the lower ID keeps the link (keep_link), whichever image
    // is closest; the other side only checks that its partner is still here
    if (newton && tag[i] > jt) {
      if (tagmap.first(jt) < 0) missing_partner = 1;
      continue;
    }
    const int j = closest_image(i, jt);
    if (j < 0) {
      missing_partner = 1;
      continue;
    }
    if (keep_link(i, j)) push_link(make_link(i, j, fixb->volume[i][recs[k].m]));
  }
  dirty = 0;
  links_dt = update->dt;
}

// the force fpair * (dx, dy, dz) on i, its opposite on j (on the owned atom only for a
// ghost partner with newton off: its owner evaluates the other side)
static inline void push_force(double **f, int i, int j, int both, double fx, double fy,
                              double fz)
{
  f[i][0] += fx;
  f[i][1] += fy;
  f[i][2] += fz;
  if (both) {
    f[j][0] -= fx;
    f[j][1] -= fy;
    f[j][2] -= fz;
  }
}

// the pair virial of a link, half on each atom; half in all for a ghost partner with
// newton off (its owner adds the other half).  Only on steps that need a virial.
void BridgeLinks::tally_virial(const Link &l, double dx, double dy, double dz, double fx,
                                double fy, double fz)
{
  Pair *p = owner;
  const double w = l.both ? 1.0 : 0.5;
  const double vv[6] = {dx * fx, dy * fy, dz * fz, dx * fy, dx * fz, dy * fz};
  if (p->vflag_global)
    for (int c = 0; c < 6; c++) p->virial[c] += w * vv[c];
  if (p->vflag_atom) {
    for (int c = 0; c < 6; c++) p->vatom[l.i][c] += 0.5 * vv[c];
    if (l.both)
      for (int c = 0; c < 6; c++) p->vatom[l.j][c] += 0.5 * vv[c];
  }
}

/* ----------------------------------------------------------------------
   energy tallies (pair_style ... tally yes): this step's capillary and
   lubrication forces on each atom, kept apart from the total force (6
   doubles per local and ghost atom: capillary xyz, lubrication xyz)
------------------------------------------------------------------------- */

void BridgeLinks::tally_force(double **ft, const Link &l, double cr, double lr, double dx,
                              double dy, double dz)
{
  const double c[3] = {cr * dx, cr * dy, cr * dz}, u[3] = {lr * dx, lr * dy, lr * dz};
  for (int k = 0; k < 3; k++) {
    ft[l.i][k] += c[k];
    ft[l.i][k + 3] += u[k];
  }
  if (l.both)
    for (int k = 0; k < 3; k++) {
      ft[l.j][k] -= c[k];
      ft[l.j][k + 3] -= u[k];
    }
}

void BridgeLinks::tally_clear()
{
  if (!tally) return;
  double **ft = fixb->ftally;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 6; k++) ft[i][k] = 0.0;
}

/* ----------------------------------------------------------------------
   the work of this step: velocity Verlet moves atom i by dt v_i (v the
   half-step velocity during the force call), and the work of a force over
   that move is the trapezoid 1/2 (F_prev + F_now) . dt v_i: the discrete
   work-energy identity of velocity Verlet, so that the kinetic energy
   changes by exactly the sum of all such terms plus (dt^2 / 8m) (|F_end|^2 -
   |F_start|^2) of the total force.  The forces on ghost copies go home
   first (newton on: one reverse comm of 6 doubles per ghost).  At a run's
   set-up the forces are only remembered.
------------------------------------------------------------------------- */

void BridgeLinks::tally_work(int setup)
{
  if (!tally) return;
  if (force->newton_pair) {
    fixb->comm_rmode = FixCapillaryBridge::REVERSE_TALLY;
    CapillaryCompat::reverse_comm(comm, fixb);
    fixb->comm_rmode = FixCapillaryBridge::REVERSE_BOARD;
  }
  double **ft = fixb->ftally, **fp = fixb->fprev, **v = atom->v;
  const double dt = update->dt;
  double wc = 0.0, wl = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < 3; k++) {
      const double d = dt * v[i][k];
      wc += 0.5 * (fp[i][k] + ft[i][k]) * d;
      wl += 0.5 * (fp[i][k + 3] + ft[i][k + 3]) * d;
    }
    for (int k = 0; k < 6; k++) fp[i][k] = ft[i][k];
  }
  if (!setup) {
    fixb->wcap_local += wc;
    fixb->wlub_local += wl;
  }
}

/* ----------------------------------------------------------------------
   the pass over the links: each bridge once.  Ruptures (gap > d_rupt,
   judged by the owner of the lower ID) and non-finite positions or
   velocities are found; every other bridge gets its force at once, except
   those whose lubrication bound could depend on this step's bridge counts
   (Z changes with the events) and, with newton off, those whose rupture
   the partner's owner judges: they wait until after the events.
------------------------------------------------------------------------- */

void BridgeLinks::pass()
{
  // the tallies are a second instance of the same loop: off, the loop is the one it was
  if (tally) pass_links<true>();
  else pass_links<false>();
}

template <bool TALLY> void BridgeLinks::pass_links()
{
  rupt.clear();
  ruptured.clear();
  deferred.clear();
  nonfinite = {0, 0};
  nold = (int) links.size();
  const int n = (int) links.size();
  if (n == 0) return;
  // x, v, f are contiguous n x 3 blocks (memory->create): one pointer each, not a row
  // pointer per atom and link
  const double *x = atom->x[0], *v = atom->v[0];
  double *f = atom->f[0];
  double **ft = TALLY ? fixb->ftally : nullptr;
  const int vflag = owner->vflag_either;
  const tagint *tag = atom->tag;
  const double zmax = input.maxbridge;
  const Hot *hl = hot.data();
  const HotCols cols = hot_cols();

  auto apply = [&](int k, int i, int j, int both, double dx, double dy, double dz,
                   double fpair, double fc, double fl, double rinv) {
    const double fx = fpair * dx, fy = fpair * dy, fz = fpair * dz;
    double *fi = f + 3 * i;
    fi[0] += fx;
    fi[1] += fy;
    fi[2] += fz;
    if (both) {
      double *fj = f + 3 * j;
      fj[0] -= fx;
      fj[1] -= fy;
      fj[2] -= fz;
    }
    if (vflag) tally_virial(links[k], dx, dy, dz, fx, fy, fz);
    if (TALLY) tally_force(ft, links[k], -fc * rinv, fl * rinv, dx, dy, dz);
  };
  // one link, any kind: deferred, ruptured, non-finite, another law, lubrication
  auto one = [&](int k) {
    const Hot &h = hl[k];
    const int i = h.i, j = h.j;
    if (h.flags & HOT_LATER) {    // newton off only: the partner's owner judges the rupture
      deferred.push_back({k, 0, 0.0, 0.0, 0.0, 0.0});
      return;
    }
    const double *xi = x + 3 * i, *xj = x + 3 * j;
    const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    // a non-finite position (x * 0 == 0 holds for every finite x, fails for inf and
    // NaN) or, below, a non-finite force (a velocity through the lubrication) stops
    // the run at this step's reduction, before anything is applied or printed
    if (!(rsq <= cols.cutsq[k])) {
      if (!(rsq * 0.0 == 0.0)) {
        if (nonfinite.first == 0 || tag[i] < nonfinite.first) nonfinite = {tag[i], links[k].jtag};
        return;
      }
      rupt.push_back({i, j});
      ruptured.push_back(k);
      return;
    }
    const double r = sqrt(rsq);
    const double rinv = 1.0 / r;
    const double gap = r - cols.radsum[k];
    const double fc = (h.flags & HOT_RICHEFEU)
        ? cols.kr[k] * Capillary::exp_neg((gap > 0.0 ? gap : 0.0) * cols.invlam[k])
        : capillary_magnitude(links[k], gap);
    double fl = 0.0;
    if (h.flags & HOT_LUB) {
      const Capillary::BridgeConstants &b = links[k].b;
      const double c = b.lubc / ((gap > 0.0 ? gap : 0.0) + b.delta0);
      if (c * zmax >= b.cmax1) {
        deferred.push_back({k, 0, 0.0, 0.0, 0.0, 0.0});
        return;
      }
      // the bound m_eff / (Z dt) is above c for any Z <= maxbridge: Reynolds' law
      const double *vi = v + 3 * i, *vj = v + 3 * j;
      const double vn = -((vi[0] - vj[0]) * dx + (vi[1] - vj[1]) * dy +
                          (vi[2] - vj[2]) * dz) * rinv;
      fl = c * vn;
    }
    const double fpair = (fl - fc) * rinv;
    if (!(fpair * 0.0 == 0.0)) {
      if (nonfinite.first == 0 || tag[i] < nonfinite.first) nonfinite = {tag[i], links[k].jtag};
      return;
    }
    apply(k, i, j, h.flags & HOT_BOTH, dx, dy, dz, fpair, fc, fl, rinv);
  };
  if (TALLY) {
    for (int k = 0; k < n; k++) one(k);
    return;
  }

  // Blocks of links in two loops.  The first (block_fn) computes the common bridge
  // (Richefeu's law, no lubrication, evaluated here, within reach) from arithmetic alone:
  // sqrt, division and the exponential are one long chain per bridge, and without
  // branches or stores to f the processor overlaps the chains of several bridges.  The
  // second applies the forces in the order of the list (so f sums in the order it always
  // did) and takes every other link through one(), which gives the same bits as before
  // for those too.  What the second loop does with a link: apply the force computed by
  // the first (FAST), keep it for finish() (LATER: newton off, the partner's owner judges
  // the rupture; the first loop computed it whether within reach or not, as finish()
  // would), or one() (SLOW)
  Block blk;
  const BlockFn first = block_fn;
  for (int k0 = 0; k0 < n; k0 += BLOCK) {
    const int nb = (n - k0 < BLOCK) ? n - k0 : BLOCK;
    const Hot *hb = hl + k0;
    first(cols.from(k0), nb, x, blk);
    const int *slow = blk.kind;
    const double *bfp = blk.fp, *bdx = blk.dx, *bdy = blk.dy, *bdz = blk.dz;
    int b;
    for (b = 0; b < nb; b++) {
      const int k = k0 + b;
      if (slow[b] == BLOCK_SLOW) {
        one(k);
        continue;
      }
      if (slow[b] == BLOCK_LATER) {
        deferred.push_back({k, 1, bfp[b], bdx[b], bdy[b], bdz[b]});
        continue;
      }
      const double fpair = bfp[b];
      const Hot &h = hb[b];
      if (!(fpair * 0.0 == 0.0)) {
        if (nonfinite.first == 0 || tag[h.i] < nonfinite.first)
          nonfinite = {tag[h.i], links[k].jtag};
        continue;
      }
      apply(k, h.i, h.j, h.flags & HOT_BOTH, bdx[b], bdy[b], bdz[b], fpair, 0.0, 0.0, 0.0);
    }
  }
}

/* ----------------------------------------------------------------------
   the first loop of a block of the pass: for each link its separation, the
   force factor of the common bridge and its kind.  The SIMD versions do the
   operations of the scalar one in the same order on each lane (packed
   IEEE double arithmetic rounds as the scalar one does, and no FMA), so all
   give the same bits; sqrt and division, the slowest, go two or four at a time
------------------------------------------------------------------------- */

void BridgeLinks::block_scalar(const HotCols &c, int from, int nb, const double *x, Block &o)
{
  for (int b = from; b < nb; b++) {
    const Hot &h = c.h[b];
    const double *xi = x + 3 * h.i, *xj = x + 3 * h.j;
    const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double r = sqrt(rsq);
    const double rinv = 1.0 / r;
    const double gap = r - c.radsum[b];
    // exp_neg(0) is 1 exactly: kappa R * 1 under overlap, without a branch on the sign
    // of the gap (touching and open bridges alternate at random along the list)
    const double y = (gap > 0.0 ? gap : 0.0) * c.invlam[b];
    const double fc = c.kr[b] * Capillary::exp_neg_core(y < 700.0 ? y : 0.0);
    o.fp[b] = (0.0 - fc) * rinv;
    o.dx[b] = dx;
    o.dy[b] = dy;
    o.dz[b] = dz;
    o.kind[b] = block_kind(h.flags, rsq <= c.cutsq[b], y < 700.0);
  }
}

void BridgeLinks::block_sse2(const HotCols &c, int nb, const double *x, Block &o)
{
  int b = 0;
  // (-DCAPILLARY_NO_SIMD leaves the scalar loop alone: the same bits, for checking that)
#if defined(__SSE2__) && !defined(CAPILLARY_NO_SIMD)
  const __m128d zero = _mm_setzero_pd(), ylim = _mm_set1_pd(700.0);
  for (; b + 1 < nb; b += 2) {
    const Hot &h0 = c.h[b], &h1 = c.h[b + 1];
    const double *xi0 = x + 3 * h0.i, *xj0 = x + 3 * h0.j;
    const double *xi1 = x + 3 * h1.i, *xj1 = x + 3 * h1.j;
    const __m128d dx = _mm_sub_pd(_mm_set_pd(xi1[0], xi0[0]), _mm_set_pd(xj1[0], xj0[0]));
    const __m128d dy = _mm_sub_pd(_mm_set_pd(xi1[1], xi0[1]), _mm_set_pd(xj1[1], xj0[1]));
    const __m128d dz = _mm_sub_pd(_mm_set_pd(xi1[2], xi0[2]), _mm_set_pd(xj1[2], xj0[2]));
    const __m128d rsq =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
    const __m128d r = _mm_sqrt_pd(rsq);
    const __m128d rinv = _mm_div_pd(_mm_set1_pd(1.0), r);
    const __m128d gap = _mm_sub_pd(r, _mm_loadu_pd(c.radsum + b));
    // max(gap, 0) returns its second operand for NaN and +-0: gap > 0 ? gap : 0.0
    const __m128d y = _mm_mul_pd(_mm_max_pd(gap, zero), _mm_loadu_pd(c.invlam + b));
    const __m128d inrange = _mm_cmplt_pd(y, ylim);
    const __m128d fc =
        _mm_mul_pd(_mm_loadu_pd(c.kr + b), Capillary::exp_neg_core2(_mm_and_pd(inrange, y)));
    _mm_storeu_pd(o.fp + b, _mm_mul_pd(_mm_sub_pd(zero, fc), rinv));
    _mm_storeu_pd(o.dx + b, dx);
    _mm_storeu_pd(o.dy + b, dy);
    _mm_storeu_pd(o.dz + b, dz);
    const int ok =
        _mm_movemask_pd(_mm_and_pd(inrange, _mm_cmple_pd(rsq, _mm_loadu_pd(c.cutsq + b))));
    const int yok = _mm_movemask_pd(inrange);
    o.kind[b] = block_kind(h0.flags, ok & 1, yok & 1);
    o.kind[b + 1] = block_kind(h1.flags, ok & 2, yok & 2);
  }
#endif
  block_scalar(c, b, nb, x, o);
}

#if defined(CAPILLARY_AVX2)
void BridgeLinks::block_avx2(const HotCols &c, int nb, const double *x, Block &o)
{
  int b = 0;
  const __m256d zero = _mm256_setzero_pd(), ylim = _mm256_set1_pd(700.0);
  for (; b + 3 < nb; b += 4) {
    const Hot &h0 = c.h[b], &h1 = c.h[b + 1], &h2 = c.h[b + 2], &h3 = c.h[b + 3];
    const double *xi0 = x + 3 * h0.i, *xj0 = x + 3 * h0.j;
    const double *xi1 = x + 3 * h1.i, *xj1 = x + 3 * h1.j;
    const double *xi2 = x + 3 * h2.i, *xj2 = x + 3 * h2.j;
    const double *xi3 = x + 3 * h3.i, *xj3 = x + 3 * h3.j;
    const __m256d dx = _mm256_sub_pd(_mm256_set_pd(xi3[0], xi2[0], xi1[0], xi0[0]),
                                     _mm256_set_pd(xj3[0], xj2[0], xj1[0], xj0[0]));
    const __m256d dy = _mm256_sub_pd(_mm256_set_pd(xi3[1], xi2[1], xi1[1], xi0[1]),
                                     _mm256_set_pd(xj3[1], xj2[1], xj1[1], xj0[1]));
    const __m256d dz = _mm256_sub_pd(_mm256_set_pd(xi3[2], xi2[2], xi1[2], xi0[2]),
                                     _mm256_set_pd(xj3[2], xj2[2], xj1[2], xj0[2]));
    const __m256d rsq = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                      _mm256_mul_pd(dz, dz));
    const __m256d r = _mm256_sqrt_pd(rsq);
    const __m256d rinv = _mm256_div_pd(_mm256_set1_pd(1.0), r);
    const __m256d gap =
        _mm256_sub_pd(r, _mm256_loadu_pd(c.radsum + b));
    // max(gap, 0) returns its second operand for NaN and +-0: gap > 0 ? gap : 0.0
    const __m256d y = _mm256_mul_pd(_mm256_max_pd(gap, zero),
                                    _mm256_loadu_pd(c.invlam + b));
    const __m256d inrange = _mm256_cmp_pd(y, ylim, _CMP_LT_OQ);
    const __m256d fc = _mm256_mul_pd(_mm256_loadu_pd(c.kr + b),
                                     Capillary::exp_neg_core4(_mm256_and_pd(inrange, y)));
    _mm256_storeu_pd(o.fp + b, _mm256_mul_pd(_mm256_sub_pd(zero, fc), rinv));
    _mm256_storeu_pd(o.dx + b, dx);
    _mm256_storeu_pd(o.dy + b, dy);
    _mm256_storeu_pd(o.dz + b, dz);
    const __m256d cut = _mm256_loadu_pd(c.cutsq + b);
    const int ok = _mm256_movemask_pd(_mm256_and_pd(inrange, _mm256_cmp_pd(rsq, cut, _CMP_LE_OQ)));
    const int yok = _mm256_movemask_pd(inrange);
    o.kind[b] = block_kind(h0.flags, ok & 1, yok & 1);
    o.kind[b + 1] = block_kind(h1.flags, ok & 2, yok & 2);
    o.kind[b + 2] = block_kind(h2.flags, ok & 4, yok & 4);
    o.kind[b + 3] = block_kind(h3.flags, ok & 8, yok & 8);
  }
  block_scalar(c, b, nb, x, o);
}
#endif

/* ----------------------------------------------------------------------
   the capillary force magnitude of a link (>= 0, attractive): the default
   law from the cached constants, the others from their formulas
------------------------------------------------------------------------- */

double BridgeLinks::capillary_magnitude(const Link &l, double gap) const
{
  if (l.model == Capillary::RICHEFEU) return Capillary::richefeu_cached(gap, l.b);
  return laws.closed_form(l.model, gap, l.i, l.j, l.vb, l.jtag);
}

/* ----------------------------------------------------------------------
   one link's force from scratch (deferred and new links), with the bridge
   counts of now, and its application
------------------------------------------------------------------------- */

void BridgeLinks::link_terms(const Link &l, double dx, double dy, double dz, double r,
                              double &fc, double &fl, double *vnout) const
{
  double **v = atom->v;
  const int *nb = fixb->nbridge;
  const int i = l.i, j = l.j;
  const double gap = r - l.b.radsum;
  fc = capillary_magnitude(l, gap);
  fl = 0.0;
  if (l.b.lubc > 0.0) {
    const double vn = -((v[i][0] - v[j][0]) * dx + (v[i][1] - v[j][1]) * dy +
                        (v[i][2] - v[j][2]) * dz) * (1.0 / r);
    fl = Capillary::lubrication_cached(gap, vn, nb[i] > nb[j] ? nb[i] : nb[j], l.b);
    if (vnout) *vnout = vn;
  }
}

void BridgeLinks::apply_link(const Link &l)
{
  double **x = atom->x;
  const int i = l.i, j = l.j;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double r = sqrt(dx * dx + dy * dy + dz * dz);
  double fc, fl;
  link_terms(l, dx, dy, dz, r, fc, fl);
  const double fpair = (fl - fc) * (1.0 / r);
  const double fx = fpair * dx, fy = fpair * dy, fz = fpair * dz;
  push_force(atom->f, i, j, l.both, fx, fy, fz);
  if (owner->vflag_either) tally_virial(l, dx, dy, dz, fx, fy, fz);
  if (tally) tally_force(fixb->ftally, l, -fc * (1.0 / r), fl * (1.0 / r), dx, dy, dz);
}

/* ----------------------------------------------------------------------
   single(): the bridge terms of i-j, if a bridge links them, from the
   same constants and kernel as the force pass
------------------------------------------------------------------------- */

void BridgeLinks::single(int i, int j, double rsq, double &fforce, double *out) const
{
  out[0] = out[1] = out[2] = 0.0;
  const int m = fixb->find_bridge(i, atom->tag[j]);
  if (m < 0) return;
  double **x = atom->x;
  const Link l = make_link(i, j, fixb->volume[i][m]);
  const double r = sqrt(rsq);
  double fc, fl;
  link_terms(l, x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2], r, fc, fl);
  fforce += (fl - fc) / r;
  out[0] = -fc;
  out[1] = fl;
  out[2] = l.vb;
}

/* ----------------------------------------------------------------------
   one bridge's state for output (compute capillary/bridges): the same
   partner lookup, constants and kernel as the force pass
------------------------------------------------------------------------- */

int BridgeLinks::bridge_state(int i, int m, double &gap, double &fc, double &fl) const
{
  double diss;
  return bridge_state(i, m, gap, fc, fl, diss);
}

// diss: the power the lubrication force takes from the pair, f_vis v_n = c_eff v_n^2
int BridgeLinks::bridge_state(int i, int m, double &gap, double &fc, double &fl,
                              double &diss) const
{
  const int j = closest_partner(i, fixb->partner[i][m]);
  gap = fc = fl = diss = 0.0;
  if (j < 0) return -1;
  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double r = sqrt(dx * dx + dy * dy + dz * dz);
  const Link l = make_link(i, j, fixb->volume[i][m]);
  double vn = 0.0;
  link_terms(l, dx, dy, dz, r, fc, fl, &vn);
  diss = fl * vn;
  gap = r - l.b.radsum;
  return j;
}

/* ----------------------------------------------------------------------
   this step's new bridges (the event protocol) and, after the events, the
   forces that waited for them: the deferred links and the new ones, with
   this step's bridge counts; then the ruptured links go
------------------------------------------------------------------------- */

void BridgeLinks::add(int i, int j, double vb)
{
  if (keep_link(i, j)) push_link(make_link(i, j, vb));
}

void BridgeLinks::volume_changed(int i)
{
  if ((int) vflag.size() <= i) vflag.resize(atom->nlocal > i ? atom->nlocal : i + 1, 0);
  if (!vflag[i]) {
    vflag[i] = 1;
    vchanged.push_back(i);
  }
}

// the links of atoms whose bridge volumes changed: constants for the volume now (one
// pass over the links, a record lookup only for those atoms' links)
void BridgeLinks::refresh_volumes()
{
  for (size_t k = 0; k < links.size(); k++) {
    const Link &l = links[k];
    if (l.i >= (int) vflag.size() || !vflag[l.i]) continue;
    const int m = fixb->find_bridge(l.i, l.jtag);
    if (m >= 0 && fixb->volume[l.i][m] != l.vb) set_link(k, make_link(l.i, l.j, fixb->volume[l.i][m]));
  }
  for (int i : vchanged) vflag[i] = 0;
  vchanged.clear();
}

void BridgeLinks::finish()
{
  const size_t nrupt = ruptured.size();
  double *f = atom->nmax > 0 ? atom->f[0] : nullptr;
  for (const Deferred &d : deferred) {
    const Link &l = links[d.k];
    // newton off, a ghost partner of lower ID: its owner judged the rupture, and the
    // event protocol ended the record; the link goes with this step's ruptures (one
    // link, not the whole list made again)
    if (l.later && fixb->find_bridge(l.i, l.jtag) < 0) {
      ruptured.push_back(d.k);
      continue;
    }
    if (!d.pre) {
      apply_link(l);
      continue;
    }
    // what apply_link() would compute from the same positions, in the same order
    const double fx = d.fpair * d.dx, fy = d.fpair * d.dy, fz = d.fpair * d.dz;
    double *fi = f + 3 * l.i;
    fi[0] += fx;
    fi[1] += fy;
    fi[2] += fz;
    if (l.both) {
      double *fj = f + 3 * l.j;
      fj[0] -= fx;
      fj[1] -= fy;
      fj[2] -= fz;
    }
    if (owner->vflag_either) tally_virial(l, d.dx, d.dy, d.dz, fx, fy, fz);
  }
  for (int k = nold; k < (int) links.size(); k++) apply_link(links[k]);
  // both lists are ascending: one ascending list, so that the holes fill from the top
  if (nrupt > 0 && ruptured.size() > nrupt)
    std::inplace_merge(ruptured.begin(), ruptured.begin() + nrupt, ruptured.end());
  // from the top: the last link fills each hole
  for (auto k = ruptured.rbegin(); k != ruptured.rend(); ++k) {
    drop_link(*k);
  }
  ruptured.clear();
  deferred.clear();
  nold = (int) links.size();
  if (!vchanged.empty()) refresh_volumes();
}

/* ---------------------------------------------------------------------- */

double BridgeLinks::memory_usage() const
{
  return tagmap.bytes() + (double) links.capacity() * sizeof(Link) +
      (double) hot.capacity() * sizeof(Hot) + 4.0 * (double) hot_radsum.capacity() * sizeof(double);
}
