// Unit tests of the bridge engine's pure parts: the force kernel against the
// formulas of capillary_law.h it caches, the ID -> index map, and the event
// ledger that decides which bridges form.  No LAMMPS.

#include "capillary_events.h"
#include "capillary_kernel.h"
#include "capillary_law.h"
#include "capillary_tag_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace Capillary;

namespace {
LiquidCoeff water(double theta = 0.0, double eta = 1.0e-3)
{
  LiquidCoeff c;
  c.set = c.cap = 1;
  c.lub = eta > 0.0;
  c.gamma_s = 0.0728;
  c.theta = theta;
  c.vbridge = 2.0e-11;
  c.cdecay = 0.9;
  c.eta = eta;
  c.delta0 = 4.0e-7;
  c.derive();
  return c;
}
}    // namespace

// ---------------------------------------------------------------- kernel

TEST(Kernel, CapillaryForceIsTheLaw)
{
  // the cached kappa R and 1/lambda give Richefeu's law to round-off, over the bridge's life
  for (double th : {0.0, 0.5}) {
    const LiquidCoeff c = water(th);
    for (double ri : {3.0e-4, 4.0e-4}) {
      for (double rj : {4.0e-4, 1.2e-3}) {
        const BridgeConstants b = bridge_constants(c, c.vbridge, ri, rj, 1e-6, 2e-6, 1e-7);
        const double lam = decay_length(c.vbridge, ri, rj, c.cdecay);
        const double dr = rupture_distance(c.vbridge, th);
        for (int k = -2; k <= 20; k++) {
          const double gap = dr * k / 20.0;
          const double law = capillary_force(gap, kappa(c.gamma_s, th), geometric_radius(ri, rj), lam);
          EXPECT_NEAR(richefeu_cached(gap, b), law, 1e-14 * law) << "gap " << gap;
        }
      }
    }
  }
}

TEST(Kernel, InlinedExponentialIsStdExp)
{
  // exp(-y) over the range of gap / lambda and beyond, within a few ulp of libm
  double worst = 0.0;
  for (int k = 0; k <= 200000; k++) {
    const double y = 800.0 * k / 200000.0 * (k % 3 == 0 ? 1e-3 : 1.0);
    const double ref = std::exp(-y), got = exp_neg(y);
    if (ref > 0.0) worst = std::max(worst, std::fabs(got - ref) / ref);
    else EXPECT_EQ(got, 0.0);
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(exp_neg(0.0), 1.0);
  EXPECT_TRUE(std::isnan(exp_neg(NAN)));
}

TEST(Kernel, RuptureAtTheLianDistance)
{
  const LiquidCoeff c = water(0.3);
  const double ri = 4.0e-4, rj = 5.0e-4;
  const BridgeConstants b = bridge_constants(c, c.vbridge, ri, rj, 1e-6, 1e-6, 1e-7);
  const double reach = ri + rj + rupture_distance(c.vbridge, 0.3);
  EXPECT_FALSE(bridge_ruptured(reach * reach, b));
  const double beyond = std::nextafter(reach * reach, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(bridge_ruptured(beyond, b));
  EXPECT_FALSE(bridge_ruptured(0.0, b));    // overlap
}

TEST(Kernel, LubricationIsReynoldsWithTheBound)
{
  const LiquidCoeff c = water(0.0, 1.0e-3);
  const double ri = 4.0e-4, rj = 6.0e-4, mi = 2.0e-7, mj = 5.0e-7, dt = 1.0e-6;
  const BridgeConstants b = bridge_constants(c, c.vbridge, ri, rj, mi, mj, dt);
  const double meff = mi * mj / (mi + mj);
  for (int z : {1, 2, 7})
    for (double gap : {-1e-6, 0.0, 1e-8, 1e-6, 1e-4})
      for (double vn : {0.05, -0.02}) {
        const double coef = std::min(lubrication_coeff(gap, c.eta, geometric_radius(ri, rj), c.delta0),
                                     lubrication_bound(meff, dt, z));
        EXPECT_NEAR(lubrication_cached(gap, vn, z, b), coef * vn, 1e-14 * std::fabs(coef * vn));
      }
  // the bound is active at contact with this time step (stiff lubrication): check it is
  EXPECT_LT(lubrication_bound(meff, dt, 1), lubrication_coeff(0.0, 1.0, geometric_radius(ri, rj), c.delta0));
  // lubrication off: no force
  const BridgeConstants dry = bridge_constants(water(0.0, 0.0), 2e-11, ri, rj, mi, mj, dt);
  EXPECT_EQ(lubrication_cached(0.0, 1.0, 1, dry), 0.0);
}

// ---------------------------------------------------------------- ID map

TEST(TagIndexMap, ImagesChainLowestFirst)
{
  TagIndexMap<long> m;
  // indices 0..9: IDs 5, 7, 5, 9, 7, 5, 11, 13, 9, 2 (ghost images repeat IDs)
  const long ids[10] = {5, 7, 5, 9, 7, 5, 11, 13, 9, 2};
  m.reset(10, 6);
  for (int i = 9; i >= 0; i--) m.insert(ids[i], i);
  EXPECT_EQ(m.size(), 6u);
  std::vector<int> five;
  for (int j = m.first(5); j >= 0; j = m.next_of(j)) five.push_back(j);
  EXPECT_EQ(five, (std::vector<int>{0, 2, 5}));
  EXPECT_EQ(m.first(13), 7);
  EXPECT_EQ(m.next_of(7), -1);
  EXPECT_EQ(m.first(4), -1);
  EXPECT_EQ(m.first(1000000007), -1);
}

TEST(TagIndexMap, ManyIdsAndReuse)
{
  // 200000 distinct IDs, sparse and consecutive, then a smaller reuse of the same table
  TagIndexMap<long> m;
  const int n = 200000;
  m.reset(n, n);
  for (int i = n - 1; i >= 0; i--) m.insert(1 + 37L * i, i);
  for (int i = 0; i < n; i += 997) EXPECT_EQ(m.first(1 + 37L * i), i);
  EXPECT_EQ(m.first(2), -1);
  m.reset(100, 100);
  for (int i = 99; i >= 0; i--) m.insert(i + 1, i);
  EXPECT_EQ(m.first(1 + 37L * 5000), -1);    // the old entries are gone
  EXPECT_EQ(m.first(50), 49);
}

// ---------------------------------------------------------------- event ledger

namespace {
using Ev = Event<long>;
Ev cand(long lo, long hi, double slo, double shi, double llo, double lhi)
{
  return {lo, hi, slo + shi, slo, shi, llo, lhi};
}
std::vector<std::pair<long, long>> pairs(const std::vector<Ev> &ev)
{
  std::vector<std::pair<long, long>> p;
  for (const Ev &e : ev) p.emplace_back(e.lo, e.hi);
  return p;
}
}    // namespace

TEST(EventLedger, GreedyInIdOrder)
{
  // atom 1 has liquid for one share only: (1,2) forms, (1,3) does not; (3,4) forms
  std::vector<Ev> rupt, c = {cand(1, 3, 1.0, 1.0, 1.5, 5.0), cand(3, 4, 1.0, 1.0, 5.0, 1.0),
                             cand(1, 2, 1.0, 1.0, 1.5, 1.0)};
  const auto formed = resolve_formation(rupt, c);
  EXPECT_EQ(pairs(formed), (std::vector<std::pair<long, long>>{{1, 2}, {3, 4}}));
}

TEST(EventLedger, RupturesPayFirstAndDuplicatesCountOnce)
{
  // atom 1 cannot pay (0.5 < 1) until its rupture of (1,9) returns 0.6; (1,2) proposed twice
  std::vector<Ev> rupt = {{1, 9, 1.2, 0.6, 0.6, 0.0, 0.0}};
  std::vector<Ev> c = {cand(1, 2, 1.0, 1.0, 0.5, 3.0), cand(1, 2, 1.0, 1.0, 0.5, 3.0),
                       cand(2, 5, 1.0, 1.0, 3.0, 1.0), cand(2, 6, 1.0, 1.0, 3.0, 1.0),
                       cand(2, 7, 1.0, 1.0, 3.0, 1.0)};
  const auto formed = resolve_formation(rupt, c);
  // atom 2 (liquid 3) pays (1,2), (2,5), (2,6); not (2,7)
  EXPECT_EQ(pairs(formed), (std::vector<std::pair<long, long>>{{1, 2}, {2, 5}, {2, 6}}));
}

TEST(EventLedger, DecisionDoesNotDependOnTheOrderOfArrival)
{
  // the same events in any order (as ranks deliver them): the same bridges form
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<Ev> c, r;
  for (long a = 1; a <= 40; a++)
    for (long b = a + 1; b <= 40; b += 3) c.push_back(cand(a, b, 1.0, 1.0, u(gen), u(gen)));
  // one liquid value per atom (what every rank sees for it)
  std::vector<double> liq(41);
  for (auto &x : liq) x = u(gen);
  for (auto &e : c) {
    e.liq_lo = liq[e.lo];
    e.liq_hi = liq[e.hi];
  }
  for (long a = 1; a <= 40; a += 4) r.push_back({a, a + 50, 1.0, 0.5, 0.5, 0.0, 0.0});
  auto c1 = c, r1 = r;
  const auto ref = pairs(resolve_formation(r1, c1));
  EXPECT_GT(ref.size(), 10u);
  EXPECT_LT(ref.size(), c.size());
  for (int trial = 0; trial < 5; trial++) {
    auto c2 = c, r2 = r;
    std::shuffle(c2.begin(), c2.end(), gen);
    std::shuffle(r2.begin(), r2.end(), gen);
    EXPECT_EQ(pairs(resolve_formation(r2, c2)), ref);
  }
}

TEST(EventLedger, PackedEventsRoundTrip)
{
  std::vector<double> buf;
  const Ev e = {123456789012L, 123456789013L, 2e-11, 1e-11, 1e-11, 3e-10, 4e-10};
  pack_event(buf, e);
  pack_event(buf, e);
  const auto back = unpack_events<long>(buf);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].lo, e.lo);
  EXPECT_EQ(back[1].hi, e.hi);
  EXPECT_EQ(back[1].liq_hi, e.liq_hi);
}
