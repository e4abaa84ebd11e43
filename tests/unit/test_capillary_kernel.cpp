// Unit tests of the bridge engine's pure parts: the force kernel against the
// formulas of capillary_law.h it caches, the ID -> index map, and the payment
// rule that decides which bridges form.  No LAMMPS.

#include "capillary_events.h"
#include "capillary_kernel.h"
#include "capillary_law.h"
#include "capillary_tag_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>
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

// the force pass computes two bridges at once with exp_neg_core2 and takes the others
// through exp_neg: both must give the same bits, lane by lane, or a bridge's force would
// depend on its neighbour in the list
#if defined(__SSE2__)
TEST(Kernel, TwoLaneExponentialIsTheScalarOneBitForBit)
{
  int differ = 0;
  for (int k = 0; k < 400000; k++) {
    // the whole range below 700, the table's nodes and the points between them
    const double a = 700.0 * std::nextafter(k / 400000.0, 0.0);
    const double b = (k % 7) * std::log(2.0) / 256.0 + 1e-3 * (k % 1000) / 1000.0;
    alignas(16) double out[2];
    _mm_store_pd(out, exp_neg_core2(_mm_set_pd(b, a)));
    if (out[0] != exp_neg_core(a) || out[1] != exp_neg_core(b)) differ++;
    if (out[0] != exp_neg(a)) differ++;
  }
  EXPECT_EQ(differ, 0);
  alignas(16) double out[2];
  _mm_store_pd(out, exp_neg_core2(_mm_set_pd(0.0, 699.999)));
  EXPECT_EQ(out[1], 1.0);    // exp_neg(0) = 1 exactly: the touching bridges' force
  EXPECT_EQ(out[0], exp_neg(699.999));
}
#endif

// the force pass computes four bridges at once with exp_neg_core4 where the processor has
// AVX2 (chosen at run time): the same bits as the scalar one, lane by lane
#if defined(CAPILLARY_AVX2)
CAPILLARY_TARGET_AVX2 static void exp4(const double *in, double *out)
{
  _mm256_storeu_pd(out, exp_neg_core4(_mm256_loadu_pd(in)));
}

TEST(Kernel, FourLaneExponentialIsTheScalarOneBitForBit)
{
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this processor";
  int differ = 0;
  for (int k = 0; k < 400000; k++) {
    // the whole range below 700, the table's nodes and the points between them, each
    // value in another lane in turn
    const double a = 700.0 * std::nextafter(k / 400000.0, 0.0);
    const double b = (k % 7) * std::log(2.0) / 256.0 + 1e-3 * (k % 1000) / 1000.0;
    const double c = 700.0 * std::nextafter((400000 - k) / 400000.0, 0.0);
    const double d = (k % 256) * std::log(2.0) / 256.0;
    const double in[4] = {a, b, c, d};
    double out[4];
    exp4(in, out);
    for (int l = 0; l < 4; l++)
      if (out[l] != exp_neg_core(in[l])) differ++;
  }
  EXPECT_EQ(differ, 0);
  const double in[4] = {699.999, 0.0, 1e-300, 350.0};
  double out[4];
  exp4(in, out);
  EXPECT_EQ(out[0], exp_neg(699.999));
  EXPECT_EQ(out[1], 1.0);    // exp_neg(0) = 1 exactly: the touching bridges' force
  EXPECT_EQ(out[2], exp_neg(1e-300));
  EXPECT_EQ(out[3], exp_neg(350.0));
}
#endif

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

// ---------------------------------------------------------------- payment rule

namespace {
using En = LedgerEntry<long>;
struct Cand {
  long a, b;    // a < b
  double sa, sb;
};
using Pairs = std::vector<std::pair<long, long>>;

// the sequential rule: pairs in ID order, each formed while both atoms can pay
Pairs sequential(std::vector<Cand> c, std::vector<double> liq)
{
  std::sort(c.begin(), c.end(), [](const Cand &x, const Cand &y) {
    return x.a < y.a || (x.a == y.a && x.b < y.b);
  });
  Pairs out;
  for (const Cand &e : c)
    if (liq[e.a] >= e.sa && liq[e.b] >= e.sb) {
      liq[e.a] -= e.sa;
      liq[e.b] -= e.sb;
      out.emplace_back(e.a, e.b);
    }
  return out;
}

// the rounds as the engine runs them: ledgers, declarations, exchange, decisions.
// Candidates may arrive in any order and twice; liquid after is returned in liq.
Pairs rounds(const std::vector<Cand> &c, std::vector<double> &liq, int &nrounds)
{
  std::vector<En> L;
  for (const Cand &e : c) {
    L.push_back(ledger_entry<long>((int) e.a, (int) e.b, e.b, e.sa, e.sa + e.sb));
    L.push_back(ledger_entry<long>((int) e.b, (int) e.a, e.a, e.sb, e.sa + e.sb));
  }
  sort_ledgers(L);
  auto find = [&](int i, long p) {
    const En key = ledger_entry<long>(i, 0, p, 0.0, 0.0);
    auto it = std::lower_bound(L.begin(), L.end(), key);
    return (it != L.end() && it->same(key)) ? &*it : nullptr;
  };
  Pairs out;
  nrounds = 0;
  for (bool open = !L.empty(); open; nrounds++) {
    for (size_t k = 0; k < L.size();) {
      size_t e = k;
      while (e < L.size() && L[e].i == L[k].i) e++;
      declare(&L[k], (int) (e - k), liq[L[k].i]);
      k = e;
    }
    for (const En &e : L)
      if (e.mine) {
        En *f = find(e.j, e.i);
        f->theirs = 1;
        f->theirs_pays = e.mine_pays;
      }
    open = false;
    for (En &e : L) {
      if (decide(e)) {
        liq[e.i] -= e.share;
        if (e.i < e.partner) out.emplace_back(e.i, e.partner);
      }
      open |= e.open != 0;
    }
    if (nrounds > 1000) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}
}    // namespace

TEST(PaymentRule, SequentialRuleInIdOrder)
{
  // atom 1 has liquid for one share only: (1,2) forms, (1,3) does not; (3,4) forms
  const std::vector<Cand> c = {{1, 3, 1.0, 1.0}, {3, 4, 1.0, 1.0}, {1, 2, 1.0, 1.0}};
  std::vector<double> liq = {0.0, 1.5, 1.0, 5.0, 1.0};
  int n = 0;
  const Pairs want = {{1, 2}, {3, 4}};
  EXPECT_EQ(sequential(c, liq), want);
  EXPECT_EQ(rounds(c, liq, n), want);
  EXPECT_DOUBLE_EQ(liq[1], 0.5);
  EXPECT_DOUBLE_EQ(liq[3], 4.0);    // 3 paid for (3,4) only
}

TEST(PaymentRule, RepeatedCandidatesCountOnce)
{
  // (1,2) proposed from both of its ranks: one bridge, paid once
  const std::vector<Cand> c = {{1, 2, 1.0, 1.0}, {1, 2, 1.0, 1.0}};
  std::vector<double> liq = {0.0, 1.0, 1.0};
  int n = 0;
  EXPECT_EQ(rounds(c, liq, n), (Pairs{{1, 2}}));
  EXPECT_DOUBLE_EQ(liq[1], 0.0);
  EXPECT_DOUBLE_EQ(liq[2], 0.0);
}

TEST(PaymentRule, AtomsThatCanPayAllDecideInOneRound)
{
  // a star around atom 1 with liquid for every share: one round
  std::vector<Cand> c;
  for (long b = 2; b <= 20; b++) c.push_back({1, b, 0.1, 0.1});
  std::vector<double> liq(21, 1.0);
  liq[1] = 2.0;
  int n = 0;
  EXPECT_EQ(rounds(c, liq, n).size(), 19u);
  EXPECT_EQ(n, 1);
}

// ---- the rule on a simulated decomposition
//
// Each atom is owned by one of P ranks, at a local index of its own (the ledgers are
// ordered by local index, not by ID).  A candidate is found by one or both owners of its
// atoms, sometimes twice (two images); each finder enters it directly in the ledger of
// the atom it owns, and sends an offer to the owner of the other.  The offers reach
// their ranks in a shuffled order (the order of the reverse comm's swaps is not the ID
// order), and so do the declarations of every round.  Each rank then sees only its own
// ledgers, its own atoms' liquid and the declarations sent to it.
namespace {
struct Decomp {
  int P;
  std::vector<int> owner, local;       // by atom ID
  std::vector<std::vector<long>> id;    // by rank, local index -> ID
};

Decomp decompose(long n, int P, std::mt19937 &gen)
{
  Decomp d{P, std::vector<int>(n + 1, -1), std::vector<int>(n + 1, -1),
           std::vector<std::vector<long>>(P)};
  std::uniform_int_distribution<int> rank(0, P - 1);
  for (long a = 1; a <= n; a++) d.id[d.owner[a] = rank(gen)].push_back(a);
  for (auto &ids : d.id) {
    std::shuffle(ids.begin(), ids.end(), gen);
    for (size_t k = 0; k < ids.size(); k++) d.local[ids[k]] = (int) k;
  }
  return d;
}

// how a rank arranges its ledgers before the rounds
enum class Arrange {
  SORTED,     // sort_ledgers(): by atom, then partner ID (the engine)
  ARRIVAL,    // broken on purpose: by atom, but each atom's candidates in order of arrival
};

struct Outcome {
  bool finished;      // no candidate left open within the round limit
  Pairs formed;       // as seen from the lower ID's side, sorted
  Pairs formed_hi;    // as seen from the higher ID's side, sorted
  int rounds;
};

// the rounds, at most max_rounds of them
Outcome distributed_rounds(std::vector<Cand> c, std::vector<double> &liq, const Decomp &d,
                           Arrange arrange, std::mt19937 &gen, int max_rounds = 200)
{
  struct Msg {
    int rank;
    En e;
  };
  std::vector<std::vector<En>> L(d.P);
  std::vector<Msg> offers;
  auto enter = [&](int finder, long x, long y, double sx, double v) {
    const En e = ledger_entry<long>(d.local[x], -1, y, sx, v);
    if (d.owner[x] == finder) L[finder].push_back(e);
    else offers.push_back({d.owner[x], e});
  };
  std::shuffle(c.begin(), c.end(), gen);    // each rank finds its candidates in any order
  std::uniform_int_distribution<int> coin(0, 3);
  for (const Cand &e : c) {
    const int ra = d.owner[e.a], rb = d.owner[e.b];
    std::vector<int> finders;
    const int k = coin(gen);
    if (ra == rb || k == 0) finders = {ra};
    else if (k == 1) finders = {rb};
    else finders = {ra, rb};                      // newton off: both owners find it
    if (coin(gen) == 0) finders.push_back(finders[0]);    // and through a second image
    for (int f : finders) {
      enter(f, e.a, e.b, e.sa, e.sa + e.sb);
      enter(f, e.b, e.a, e.sb, e.sa + e.sb);
    }
  }
  std::shuffle(offers.begin(), offers.end(), gen);
  for (const Msg &m : offers) L[m.rank].push_back(m.e);

  std::vector<std::map<std::pair<int, long>, size_t>> where(d.P);
  for (int r = 0; r < d.P; r++) {
    std::vector<En> &l = L[r];
    if (arrange == Arrange::SORTED) {
      sort_ledgers(l);
    } else {
      std::vector<En> kept;
      std::set<std::pair<int, long>> seen;
      for (const En &e : l)
        if (seen.insert({e.i, e.partner}).second) kept.push_back(e);
      std::stable_sort(kept.begin(), kept.end(), [](const En &x, const En &y) { return x.i < y.i; });
      l = kept;
    }
    for (size_t k = 0; k < l.size(); k++) where[r][{l[k].i, l[k].partner}] = k;
  }

  Outcome out{false, {}, {}, 0};
  bool open = false;
  for (int r = 0; r < d.P; r++) open |= !L[r].empty();
  while (open && out.rounds < max_rounds) {
    std::vector<Msg> decl;
    for (int r = 0; r < d.P; r++) {
      std::vector<En> &l = L[r];
      for (size_t k = 0; k < l.size();) {
        size_t e = k;
        while (e < l.size() && l[e].i == l[k].i) e++;
        declare(&l[k], (int) (e - k), liq[d.id[r][l[k].i]]);
        k = e;
      }
      for (const En &e : l)
        if (e.mine) {
          const long me = d.id[r][e.i];
          En m = ledger_entry<long>(d.local[e.partner], -1, me, 0.0, 0.0);
          m.theirs_pays = e.mine_pays;
          decl.push_back({d.owner[e.partner], m});
        }
    }
    std::shuffle(decl.begin(), decl.end(), gen);
    for (const Msg &m : decl) {
      En &f = L[m.rank][where[m.rank].at({m.e.i, m.e.partner})];
      f.theirs = 1;
      f.theirs_pays = m.e.theirs_pays;
    }
    open = false;
    for (int r = 0; r < d.P; r++)
      for (En &e : L[r]) {
        const long me = d.id[r][e.i];
        if (decide(e)) {
          liq[me] -= e.share;
          if (me < e.partner) out.formed.emplace_back(me, e.partner);
          else out.formed_hi.emplace_back(e.partner, me);
        }
        open |= e.open != 0;
      }
    out.rounds++;
  }
  out.finished = !open;
  std::sort(out.formed.begin(), out.formed.end());
  std::sort(out.formed_hi.begin(), out.formed_hi.end());
  return out;
}

// dense random candidate graphs with liquid short (about half the candidates form)
std::vector<Cand> random_graph(long n, int trial, std::mt19937 &gen, std::vector<double> &liq)
{
  std::uniform_real_distribution<double> u(0.0, 3.0), s(0.2, 1.2);
  std::vector<Cand> c;
  for (long a = 1; a <= n; a++)
    for (long b = a + 1; b <= n; b += 1 + (a * b + trial) % 9) c.push_back({a, b, s(gen), s(gen)});
  liq.assign(n + 1, 0.0);
  for (long a = 1; a <= n; a++) liq[a] = u(gen);
  return c;
}
}    // namespace

TEST(PaymentRule, RoundsGiveTheSequentialOutcomeOnAnyDecomposition)
{
  // on 1 to 4 simulated ranks, with the offers and the declarations arriving in shuffled
  // orders: the rounds form exactly the sequential rule's bridges, both atoms of a pair
  // decide it alike, no atom pays more than it has
  std::mt19937 gen(7);
  const long n = 80;
  int max_rounds = 0;
  for (int trial = 0; trial < 20; trial++) {
    std::vector<double> liq;
    const std::vector<Cand> c = random_graph(n, trial, gen, liq);
    const Pairs want = sequential(c, liq);
    ASSERT_GT(want.size(), 20u);
    ASSERT_LT(want.size(), c.size());
    for (int P = 1; P <= 4; P++) {
      const Decomp d = decompose(n, P, gen);
      std::vector<double> after = liq;
      const Outcome got = distributed_rounds(c, after, d, Arrange::SORTED, gen);
      ASSERT_TRUE(got.finished) << "trial " << trial << ", " << P << " ranks";
      max_rounds = std::max(max_rounds, got.rounds);
      ASSERT_EQ(got.formed, want) << "trial " << trial << ", " << P << " ranks";
      ASSERT_EQ(got.formed_hi, want) << "trial " << trial << ", " << P << " ranks";
      for (long a = 1; a <= n; a++) ASSERT_GE(after[a], 0.0);
    }
  }
  std::printf("the most rounds a graph needed: %d\n", max_rounds);
}

TEST(PaymentRule, TheShuffledArrivalsWouldExposeAnOrderDependentRule)
{
  // the same harness with a rule broken on purpose: each atom declares its candidates in
  // their order of arrival instead of partner-ID order.  On the same graphs it must part
  // from the sequential rule (other bridges, or candidates left open in a cycle of
  // declarations), or the test above could not tell a right rule from a wrong one
  std::mt19937 gen(7);
  const long n = 80;
  int other = 0, stuck = 0, trials = 0;
  for (int trial = 0; trial < 20; trial++) {
    std::vector<double> liq;
    const std::vector<Cand> c = random_graph(n, trial, gen, liq);
    const Pairs want = sequential(c, liq);
    for (int P = 1; P <= 4; P++) {
      const Decomp d = decompose(n, P, gen);
      std::vector<double> after = liq;
      const Outcome got = distributed_rounds(c, after, d, Arrange::ARRIVAL, gen);
      stuck += !got.finished;
      other += got.finished && got.formed != want;
      trials++;
    }
  }
  EXPECT_GT(other + stuck, trials / 2) << other << " and " << stuck << " of " << trials;
  EXPECT_GT(other, 0) << "the arrival order changed no outcome, it only stalled rounds";
}
