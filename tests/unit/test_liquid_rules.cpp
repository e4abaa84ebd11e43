// Unit tests of the liquid rules (capillary_liquid_rules.h): the volume of a new bridge
// from the films, against the formula of LIGGGHTS's washino/capillary/viscous as that
// code writes it; the radius split at rupture; migration into surviving bridges, capped,
// with the excess to the films.  No LAMMPS.

#include "capillary_law.h"
#include "capillary_liquid_rules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

using namespace Capillary;

// ---------------------------------------------------------------- volume from the films

TEST(FilmVolume, IsLiggghtsWashinoFormula)
{
  // LIGGGHTS keeps the film as a content c (liquid volume / particle volume) and forms
  // volBond = lbVolumeFraction (4/3 pi r_i^3 c_i + 4/3 pi r_j^3 c_j); its code writes the
  // volumes as 1333.333333 pi r^3 c (x 1000), whose 4/3 is rounded to 10 digits.  Here the
  // films are volumes L = 4/3 pi r^3 c.
  for (double F : {0.05, 0.2, 1.0})
    for (double ri : {3e-4, 4e-4})
      for (double rj : {4e-4, 9e-4})
        for (double ci : {1e-4, 3e-3})
          for (double cj : {0.0 + 2e-4, 5e-3}) {
            const double li = 4.0 / 3.0 * PI * ri * ri * ri * ci;
            const double lj = 4.0 / 3.0 * PI * rj * rj * rj * cj;
            const double liggghts =
                (1333.333333 * PI * ri * ri * ri * ci + 1333.333333 * PI * rj * rj * rj * cj) * F /
                1000.0;
            const BridgeShares s = film_shares(F, 0.0, li, lj);
            EXPECT_NEAR(s.v, liggghts, 1e-9 * liggghts);
            // each pays the fraction of its own film, and the volume is F (L_i + L_j)
            // written out (to round-off: the rule adds the two payments)
            EXPECT_DOUBLE_EQ(s.si, F * li);
            EXPECT_DOUBLE_EQ(s.sj, F * lj);
            EXPECT_NEAR(s.v, F * (li + lj), 1e-15 * F * (li + lj));
          }
  // the volume is exactly what was paid: a case worked by hand in binary fractions, where
  // every product and sum is exact (F = 1/4, L_i = 3/8, L_j = 1/8 of 2^-30):
  // s_i = 3/32, s_j = 1/32, V = 1/8 of 2^-30
  const double u = std::ldexp(1.0, -30);
  const BridgeShares h = film_shares(0.25, 0.0, 0.375 * u, 0.125 * u);
  EXPECT_EQ(h.si, 0.09375 * u);
  EXPECT_EQ(h.sj, 0.03125 * u);
  EXPECT_EQ(h.v, 0.125 * u);
  // and on the random cases the records hold what the atoms paid, to the last bit: two
  // atoms' payments sum to the volume both records keep (the liquid balance)
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> l(1e-13, 1e-10), f(0.01, 1.0);
  for (int k = 0; k < 10000; k++) {
    const double F = f(rng), li = l(rng), lj = l(rng);
    const BridgeShares s = film_shares(F, 0.0, li, lj);
    const double paid_i = F * li, paid_j = F * lj;    // the rule written out
    EXPECT_EQ(s.si, paid_i);
    EXPECT_EQ(s.sj, paid_j);
    EXPECT_EQ(s.v, paid_i + paid_j);
  }
}

TEST(FilmVolume, SameBitsFromEitherAtom)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(1e-14, 1e-9);
  for (int k = 0; k < 10000; k++) {
    const double li = u(rng), lj = u(rng), F = 0.01 + 0.99 * (u(rng) / 1e-9);
    const double vmax = (k % 3 == 0) ? 0.0 : u(rng);
    const BridgeShares a = film_shares(F, vmax, li, lj), b = film_shares(F, vmax, lj, li);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.si, b.sj);
    EXPECT_EQ(a.sj, b.si);
  }
}

TEST(FilmVolume, CapTakesInProportionToTheFilms)
{
  // MercuryDPM LiquidMigrationWillet::form: with the films over the largest bridge volume
  // the bridge takes vmax, pFraction = L_i / (L_i + L_j) of it from i
  const double li = 3e-11, lj = 1e-11, vmax = 2e-11;
  const BridgeShares s = film_shares(1.0, vmax, li, lj);
  EXPECT_NEAR(s.v, vmax, 1e-15 * vmax);
  EXPECT_NEAR(s.si, vmax * li / (li + lj), 1e-15 * vmax);
  EXPECT_NEAR(s.sj, vmax * lj / (li + lj), 1e-15 * vmax);
  // below the cap the cap does nothing
  const BridgeShares t = film_shares(0.05, vmax, li, lj);
  EXPECT_EQ(t.v, film_shares(0.05, 0.0, li, lj).v);
}

TEST(FixedVolume, IsTheRadiusShare)
{
  const BridgeShares s = fixed_shares(2e-11, 4e-4, 7e-4);
  EXPECT_EQ(s.si, liquid_share(2e-11, 4e-4, 7e-4));
  EXPECT_EQ(s.sj, liquid_share(2e-11, 7e-4, 4e-4));
  EXPECT_EQ(s.v, 2e-11);
}

// ---------------------------------------------------------------- rupture

TEST(Rupture, PartIsTheShareOfAFixedBridge)
{
  // the radius split at rupture gives back, bit for bit, what each atom paid for a bridge
  // of fixed volume: the study's rule is unchanged by the new code path
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> r(1e-4, 1e-3), v(1e-13, 1e-10);
  for (int k = 0; k < 10000; k++) {
    const double ri = r(rng), rj = r(rng), vb = v(rng);
    const BridgeShares s = fixed_shares(vb, ri, rj);
    // the share SPEC section 2 gives, written out: V r_i / (r_i + r_j), in the same
    // floating-point operations, for the payment and for the part given back
    const double part_i = vb * ri / (ri + rj), part_j = vb * rj / (ri + rj);
    EXPECT_EQ(s.si, part_i);
    EXPECT_EQ(s.sj, part_j);
    EXPECT_EQ(rupture_part(vb, ri, rj), part_i);
    EXPECT_EQ(rupture_part(vb, rj, ri), part_j);
    // the two parts give back the whole bridge (to round-off)
    EXPECT_NEAR(rupture_part(vb, ri, rj) + rupture_part(vb, rj, ri), vb, 4e-16 * vb);
  }
  // by hand: radii 1 and 3, V = 8: parts 2 and 6 (exact in binary)
  EXPECT_EQ(rupture_part(8.0, 1.0, 3.0), 2.0);
  EXPECT_EQ(rupture_part(8.0, 3.0, 1.0), 6.0);
  EXPECT_EQ(fixed_shares(8.0, 1.0, 3.0).si, 2.0);
  EXPECT_EQ(fixed_shares(8.0, 1.0, 3.0).sj, 6.0);
  // and for a film bridge the parts follow the radii, not what was paid
  const BridgeShares f = film_shares(0.5, 0.0, 4e-11, 1e-11);
  EXPECT_NEAR(rupture_part(f.v, 4e-4, 4e-4), 0.5 * f.v, 1e-16 * f.v);
}

TEST(Migration, MergeConservesAndCaps)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 20000; k++) {
    const double vmax = 1e-10, v = vmax * u(rng);
    const double glo = (k % 5 == 0) ? 0.0 : 4e-11 * u(rng);
    const double ghi = (k % 7 == 0) ? 0.0 : 4e-11 * u(rng);
    const MergedBridge m = merge_into_bridge(v, vmax, glo, ghi);
    EXPECT_LE(m.v, vmax);
    EXPECT_GE(m.take_lo, 0.0);
    EXPECT_GE(m.take_hi, 0.0);
    EXPECT_GE(m.back_lo, 0.0);
    EXPECT_GE(m.back_hi, 0.0);
    EXPECT_NEAR(m.take_lo + m.back_lo, glo, 1e-15 * vmax);
    EXPECT_NEAR(m.take_hi + m.back_hi, ghi, 1e-15 * vmax);
    // what the bridge gained is what the atoms' shares grew by
    EXPECT_NEAR(m.v - v, m.take_lo + m.take_hi, 1e-15 * vmax);
    if (v + glo + ghi <= vmax) {
      EXPECT_EQ(m.back_lo + m.back_hi, 0.0);
    } else {
      EXPECT_EQ(m.v, vmax);
      // the excess returns in proportion to what each sent
      if (glo > 0.0 && ghi > 0.0) EXPECT_NEAR(m.back_lo / glo, m.back_hi / ghi, 1e-12);
    }
  }
  // a full bridge takes nothing
  const MergedBridge f = merge_into_bridge(1e-10, 1e-10, 1e-12, 2e-12);
  EXPECT_EQ(f.v, 1e-10);
  EXPECT_EQ(f.back_lo, 1e-12);
  EXPECT_EQ(f.back_hi, 2e-12);
}

// The migration rule on a graph, as the event protocol applies it atom by atom
// (doc/pair_granular_capillary.rst "Migration at rupture"): every atom's ruptures in
// partner order, its migrating part shared equally among its surviving bridges, each
// surviving bridge merging what its two atoms sent.  The order in which the ruptures are
// presented must not change a bit of the outcome, and liquid is conserved.
namespace {
struct Graph {
  int n;
  std::vector<double> film, radius;
  std::map<std::pair<int, int>, double> vol;    // surviving bridges (lo, hi) -> volume
};

void migrate(Graph &g, std::vector<std::pair<int, int>> rupt, double c, double vmax)
{
  // the parts in the order the ruptures are presented: the engine's credit_ruptures
  // must put them in order itself
  std::vector<RupturePart<long>> parts;
  std::vector<double> carried(g.n, 0.0);
  for (auto &b : rupt) {
    const double v = g.vol.at(b);
    g.vol.erase(b);
    parts.push_back({b.first, b.second, rupture_part(v, g.radius[b.first], g.radius[b.second]), c,
                     0.0});
    parts.push_back({b.second, b.first, rupture_part(v, g.radius[b.second], g.radius[b.first]), c,
                     0.0});
  }
  std::map<std::pair<int, int>, std::pair<double, double>> sent;    // bridge -> (g_lo, g_hi)
  credit_ruptures(parts, g.film.data(), carried.data(), [&](int a, double m) {
    std::vector<std::pair<int, int>> mine;
    for (auto &e : g.vol)
      if (e.first.first == a || e.first.second == a) mine.push_back(e.first);
    if (mine.empty()) {
      g.film[a] += m;
      return;
    }
    const double each = per_recipient(m, (int) mine.size());
    for (auto &b : mine) (b.first == a ? sent[b].first : sent[b].second) = each;
  });
  for (auto &e : sent) {
    const MergedBridge r = merge_into_bridge(g.vol[e.first], vmax, e.second.first, e.second.second);
    g.vol[e.first] = r.v;
    g.film[e.first.first] += r.back_lo;
    g.film[e.first.second] += r.back_hi;
  }
}
}    // namespace

TEST(Migration, OrderFreeAndConserving)
{
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; trial++) {
    Graph g;
    g.n = 12;
    for (int a = 0; a < g.n; a++) {
      g.film.push_back(1e-11 * u(rng));
      g.radius.push_back(4e-4 * (0.5 + u(rng)));
    }
    const double vmax = 3e-11;
    for (int a = 0; a < g.n; a++)
      for (int b = a + 1; b < g.n; b++)
        if (u(rng) < 0.35) g.vol[{a, b}] = vmax * (0.2 + 0.8 * u(rng));
    std::vector<std::pair<int, int>> rupt;
    for (auto &e : g.vol)
      if (u(rng) < 0.3) rupt.push_back(e.first);
    double before = 0.0;
    for (double f : g.film) before += f;
    for (auto &e : g.vol) before += e.second;
    Graph a = g, b = g;
    migrate(a, rupt, 0.7, vmax);
    std::shuffle(rupt.begin(), rupt.end(), rng);
    migrate(b, rupt, 0.7, vmax);
    double after = 0.0;
    for (int k = 0; k < g.n; k++) {
      EXPECT_EQ(a.film[k], b.film[k]);
      after += a.film[k];
    }
    for (auto &e : a.vol) {
      EXPECT_EQ(e.second, b.vol.at(e.first));
      EXPECT_LE(e.second, vmax);
      after += e.second;
    }
    EXPECT_NEAR(after, before, 1e-14 * before);
  }
}
