/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "links": the bridges this rank evaluates, and the
   force pass over them (the hot loop).
   Owns, between two re-neighbourings, the ID -> index map of wet or bridged
   local and ghost atoms and the links: one per bridge this rank evaluates,
   with its local atom, the closest image of its partner and its constants
   (capillary_kernel.h), made once.  Per step, pass() finds the ruptures and
   the non-finite bridges and applies every other bridge force at once (over
   a 48-byte copy of each link, in blocks whose common bridges are computed
   two at a time, or four with AVX2, before any force is applied:
   doc/design.md, step 4);
   finish() applies the forces that waited for the step's events and drops
   the ruptured links; links whose volume migration changed get new constants
   there.  With 'tally yes' a second instance of the pass keeps each atom's
   capillary and lubrication forces apart, and tally_work() adds the step's
   work.  single() and bridge_state() use the same kernel.
   Calls: input (coefficients), laws (non-default laws), the store (records).
   Called by: the facade (the step), candidates and the event protocol (map
   lookups, new links), removal (map lookups, links made again).
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_LINKS_H
#define LMP_CAPILLARY_LINKS_H

#include "pointers.h"

#include "capillary_kernel.h"
#include "capillary_tag_map.h"

#include <utility>
#include <vector>

namespace LAMMPS_NS {

class BridgeLaws;
class FixCapillaryBridge;
class LiquidInput;
class Pair;

class BridgeLinks : protected Pointers {
 public:
  BridgeLinks(LAMMPS *, Pair *owner, const LiquidInput &, const BridgeLaws &);

  // where the liquid and the bridge records live (set by the facade at init)
  void attach(FixCapillaryBridge *store, int liquid_index);
  void invalidate() { map_stamp = -1; }    // the map is made again before the next use
  void make_again() { dirty = 1; }         // the links are made again at the next step
  int recompute_constants;                 // fix adapt: radii may change every step
  int tally;                               // the energy tallies are on (pair_style tally yes)

  // ---- between re-neighbourings ----
  // collective: after a re-neighbouring the ghosts' free liquid and bridge counts, the
  // map and the links; otherwise the links again if they were invalidated or must
  // follow fix adapt or a new time step
  void refresh();
  int stale() const;
  void rebuild();                                 // collective
  int any_wet;    // some atom anywhere was wet or bridged at the last rebuild
  int closest_partner(int i, tagint jtag) const;  // local/ghost index, or -1

  // ---- per step ----
  struct Rupture {
    int i, j;    // the link's owned atom (the lower ID) and the partner's index
  };
  void pass();
  const std::vector<Rupture> &ruptures() const { return rupt; }
  int missing_partner;                    // 1: a bridge partner is not among the ghosts
  std::pair<tagint, tagint> nonfinite;    // lowest-ID bridge with a non-finite gap or velocity
  // a new bridge of owned atom i to the image j of its partner: a link if this rank
  // evaluates it; its force is applied by finish()
  void add(int i, int j, double vb);
  // the volume of a bridge of owned atom i changed (migration): its link gets new
  // constants in finish(), so that the step's forces all use the volumes of its start
  void volume_changed(int i);
  void finish();
  // energy tallies: this step's bridge forces on each atom (cleared before the pass),
  // and the work they did (after finish; collective with newton on)
  void tally_clear();
  void tally_work(int setup);

  // ---- outputs ----
  void single(int i, int j, double rsq, double &fforce, double *out) const;
  int bridge_state(int i, int m, double &gap, double &fc, double &fl) const;
  // the same, and the viscous dissipation rate fl v_n (>= 0)
  int bridge_state(int i, int m, double &gap, double &fc, double &fl, double &diss) const;
  double memory_usage() const;

 private:
  Pair *owner;
  const LiquidInput &input;
  const BridgeLaws &laws;
  FixCapillaryBridge *fixb;
  int liquid_index;

  Capillary::TagIndexMap<tagint> tagmap;    // wet or bridged local and ghost atoms
  bigint map_stamp;
  // a bridge this rank evaluates: local atom i, the closest image j of its partner
  struct Link {
    int i, j;
    short model;
    char both;     // 1: the force is applied to j too (j owned, or newton on)
    char later;    // 1: j is a ghost of lower ID (newton off): the pass defers the link
    tagint jtag;
    double vb;
    Capillary::BridgeConstants b;
  };
  std::vector<Link> links;
  // what the pass reads of each link, in the same order as links (44 bytes instead of
  // the record's 88: the pass streams these arrays at every step): the atoms and flags,
  // and the four constants of the common bridge one column each, so that the first
  // loop loads them four links at a time (one load, not four and three shuffles); kept
  // by push_link(), set_link() and drop_link() alone
  struct Hot {
    int i, j;
    int flags;    // HOT_* below
  };
  enum { HOT_LATER = 1, HOT_BOTH = 2, HOT_RICHEFEU = 4, HOT_LUB = 8 };
  std::vector<Hot> hot;
  std::vector<double> hot_radsum, hot_cutsq, hot_kr, hot_invlam;
  struct HotCols {
    const Hot *h;
    const double *radsum, *cutsq, *kr, *invlam;
    HotCols from(int k) const { return {h + k, radsum + k, cutsq + k, kr + k, invlam + k}; }
  };
  HotCols hot_cols() const
  {
    return {hot.data(), hot_radsum.data(), hot_cutsq.data(), hot_kr.data(), hot_invlam.data()};
  }
  // the first loop of the pass over a block of links (pass_links): the common bridge of
  // each from arithmetic alone, and what the second loop does with it (BLOCK_*)
  static constexpr int BLOCK = 64;
  enum { BLOCK_FAST = 0, BLOCK_LATER = 1, BLOCK_SLOW = 2 };
  struct Block {
    double dx[BLOCK], dy[BLOCK], dz[BLOCK], fp[BLOCK];
    int kind[BLOCK];
  };
  static int block_kind(int flags, int within, int yok)
  {
    if ((flags & (HOT_RICHEFEU | HOT_LUB)) != HOT_RICHEFEU || !yok) return BLOCK_SLOW;
    if (flags & HOT_LATER) return BLOCK_LATER;
    return within ? BLOCK_FAST : BLOCK_SLOW;
  }
  // one function per instruction set, the same bits (chosen once, at construction)
  using BlockFn = void (*)(const HotCols &, int, const double *, Block &);
  BlockFn block_fn;
  static void block_scalar(const HotCols &, int from, int nb, const double *x, Block &);
  static void block_sse2(const HotCols &, int nb, const double *x, Block &);
#if defined(CAPILLARY_AVX2)
  CAPILLARY_TARGET_AVX2 static void block_avx2(const HotCols &, int nb, const double *x,
                                               Block &);
#endif
  static Hot hot_of(const Link &l);
  void push_link(const Link &l)
  {
    links.push_back(l);
    hot.push_back(hot_of(l));
    hot_radsum.push_back(l.b.radsum);
    hot_cutsq.push_back(l.b.cutsq);
    hot_kr.push_back(l.b.kr);
    hot_invlam.push_back(l.b.invlam);
  }
  void set_link(size_t k, const Link &l)
  {
    links[k] = l;
    hot[k] = hot_of(l);
    hot_radsum[k] = l.b.radsum;
    hot_cutsq[k] = l.b.cutsq;
    hot_kr[k] = l.b.kr;
    hot_invlam[k] = l.b.invlam;
  }
  void drop_link(size_t k)    // the last link fills the hole
  {
    links[k] = links.back();
    links.pop_back();
    hot[k] = hot.back();
    hot.pop_back();
    for (std::vector<double> *c : {&hot_radsum, &hot_cutsq, &hot_kr, &hot_invlam}) {
      (*c)[k] = c->back();
      c->pop_back();
    }
  }
  void clear_links()
  {
    links.clear();
    hot.clear();
    for (std::vector<double> *c : {&hot_radsum, &hot_cutsq, &hot_kr, &hot_invlam}) c->clear();
  }
  // the constants of the last link made, with what they were made from: the links of
  // a rank mostly share a volume and a few radii, and a cube root, two square roots and
  // four divisions per link made the list again at each re-neighbouring.  Cleared
  // before each build of the list (the coefficients change only between runs)
  struct ConstantsMemo {
    const Capillary::LiquidCoeff *c = nullptr;
    double vb, ri, rj, mi, mj, dt;
    Capillary::BridgeConstants b;
  };
  mutable ConstantsMemo memo;
  int dirty;
  double links_dt;
  int nold;                       // links before this step's new ones
  std::vector<Rupture> rupt;
  std::vector<int> ruptured;      // indices of links that ruptured this step
  // links whose force waits for the events; pre = 1: the force is already computed
  // (fpair, dx, dy, dz: a bridge of newton off whose rupture the partner's owner judges,
  // whose force does not depend on the events), only its record is still to be checked
  struct Deferred {
    int k, pre;
    double fpair, dx, dy, dz;
  };
  std::vector<Deferred> deferred;
  std::vector<char> vflag;        // owned atoms whose bridge volumes changed this step
  std::vector<int> vchanged;
  void refresh_volumes();

  void build_map();
  // build_links(): the records of the owned atoms, in order, with their partners' IDs
  struct Rec {
    int i, m;
    tagint jt;
  };
  std::vector<Rec> recs;
  void build_links();
  int keep_link(int i, int j) const;
  int closest_image(int i, tagint jtag) const;    // closest_partner(), inline here
  Link make_link(int i, int j, double vb) const;
  double capillary_magnitude(const Link &l, double gap) const;
  // capillary and lubrication magnitudes of a link at separation (dx, dy, dz), r, with
  // the bridge counts of now (deferred and new links, single(), the bridge compute)
  void link_terms(const Link &l, double dx, double dy, double dz, double r, double &fc,
                  double &fl, double *vn = nullptr) const;
  void apply_link(const Link &l);
  template <bool TALLY> void pass_links();
  static void tally_force(double **ft, const Link &l, double cr, double lr, double dx,
                          double dy, double dz);
  void tally_virial(const Link &l, double dx, double dy, double dz, double fx, double fy,
                    double fz);
};

}    // namespace LAMMPS_NS

#endif
