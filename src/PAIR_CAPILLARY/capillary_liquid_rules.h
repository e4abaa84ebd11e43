/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Where the liquid of a bridge comes from and where it goes: the volume
   rules of a new bridge and the migration rules at rupture, as pure
   functions (no LAMMPS, no state), unit-tested in
   tests/unit/test_liquid_rules.cpp.  The engine applies them
   (capillary_candidates: volumes of new bridges; capillary_protocol:
   ruptures and migration) and documents them in
   doc/pair_granular_capillary.rst ("Bridge volume", "Migration at rupture").

   Every function here is symmetric in the two atoms of a bridge where the
   engine needs it to be: called by either atom's owner with the arguments
   in either order it gives the same bits, so that the two records of a
   bridge hold the same volume on any decomposition.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_LIQUID_RULES_H
#define CAPILLARY_LIQUID_RULES_H

#include "capillary_law.h"

#include <algorithm>
#include <vector>

namespace Capillary {

// ---------------------------------------------------------------- volume of a new bridge

// what each atom pays and the bridge's volume
struct BridgeShares {
  double si, sj, v;
};

// volume fixed per type pair (the study's rule): V = V_b, paid in proportion to radii
inline BridgeShares fixed_shares(double vb, double ri, double rj)
{
  return {liquid_share(vb, ri, rj), liquid_share(vb, rj, ri), vb};
}

// volume from the films (LIGGGHTS cohesion washino/capillary/viscous, whose
// lbVolumeFraction is F; 0.05 is its default and what the LIGGGHTS page of
// easo/capillary/viscous states): V = F (L_i + L_j), each atom paying F L of its own
// film L.  With a cap (vmax > 0) a bridge takes at most vmax, still in proportion to the
// films, as MercuryDPM's LiquidMigrationWillet forms one (F = 1 there: the whole films,
// up to the largest bridge volume).  li, lj: the free liquid of the two atoms at the
// start of the step (before its ruptures and formations).  V is the sum of the two
// shares, so that the records hold exactly what was paid.
inline BridgeShares film_shares(double f, double vmax, double li, double lj)
{
  const double total = li + lj;    // a + b == b + a: the same bits from either side
  double c = f;
  if (vmax > 0.0 && f * total > vmax) c = vmax / total;
  const double si = c * li, sj = c * lj;
  return {si, sj, si + sj};
}

// ---------------------------------------------------------------- rupture

// the part of a ruptured bridge of volume v that goes back to atom a (radius ra) and
// not to its partner (rp): in proportion to the radii (SPEC section 2).  For a bridge
// of fixed volume whose radii did not change this is, bit for bit, the share the atom
// paid (liquid_share with the same arguments).  MercuryDPM gives each side half
// (0.5 V), the same for equal spheres.
inline double rupture_part(double v, double ra, double rp)
{
  return liquid_share(v, ra, rp);
}

// migration (MercuryDPM LiquidMigrationWillet / LiquidMigrationLS): of an atom's part h
// of a ruptured bridge, the fraction c (the distribution coefficient) goes to its other
// bridges, the rest to its film
inline double migrating_part(double h, double c) { return c * h; }

// what each of the n recipient bridges of an atom receives of the total m it sends:
// equal parts (MercuryDPM: perContactVolume)
inline double per_recipient(double m, int n) { return n > 0 ? m / n : 0.0; }

// this step's ruptures of the atoms of one rank, credited in a canonical order: each
// atom's parts in partner-ID order, whatever order the ruptures were found or arrived in
// (ranks, comm_style tiled's order of messages), so that the sums have the same bits on
// any decomposition.  Per part: h, the atom's part of the bridge (rupture_part); c, the
// fraction that migrates; dcarried, what the liquid the atom carries changes by (its part
// less the share it paid).  Tag: the partner's ID type.
template <typename Tag> struct RupturePart {
  int a;
  Tag partner;
  double h, c, dcarried;
  bool operator<(const RupturePart &o) const
  {
    return a < o.a || (a == o.a && partner < o.partner);
  }
};

// sorts the parts, then for each atom a: film[a] += h - c h and carried[a] += dcarried,
// part by part in partner order, and calls sent(a, m) with m the sum of what it migrates
// (in the same order) when m > 0
template <typename Tag, typename Sent>
void credit_ruptures(std::vector<RupturePart<Tag>> &parts, double *film, double *carried,
                     Sent sent)
{
  std::sort(parts.begin(), parts.end());
  for (size_t k = 0; k < parts.size();) {
    const int a = parts[k].a;
    double m = 0.0;
    for (; k < parts.size() && parts[k].a == a; k++) {
      const double g = migrating_part(parts[k].h, parts[k].c);
      film[a] += parts[k].h - g;
      m += g;
      if (parts[k].dcarried != 0.0) carried[a] += parts[k].dcarried;
    }
    if (m > 0.0) sent(a, m);
  }
}

// a surviving bridge of volume v, cap vmax, receives g_lo from its lower-ID atom and
// g_hi from the higher one in the same step.  It takes both up to the cap; the excess
// goes back to the two films in proportion to what each sent.  Both records compute
// the same numbers from the same four arguments (the sum of two is order-free).
struct MergedBridge {
  double v;             // the new volume
  double take_lo;       // what the lower-ID atom's share grows by
  double take_hi;       // and the higher one's
  double back_lo;       // what returns to the lower-ID atom's film (the excess)
  double back_hi;
};

inline MergedBridge merge_into_bridge(double v, double vmax, double g_lo, double g_hi)
{
  const double g = g_lo + g_hi;
  if (!(g > 0.0)) return {v, 0.0, 0.0, 0.0, 0.0};
  if (!(v + g > vmax)) return {v + g, g_lo, g_hi, 0.0, 0.0};
  // full already (a bridge formed at its cap may hold it plus an ulp): all goes back
  if (!(v < vmax)) return {v, 0.0, 0.0, g_lo, g_hi};
  const double excess = (v + g) - vmax;    // in (0, g]
  const double back_lo = excess * (g_lo / g), back_hi = excess * (g_hi / g);
  return {vmax, g_lo - back_lo, g_hi - back_hi, back_lo, back_hi};
}

}    // namespace Capillary

#endif
