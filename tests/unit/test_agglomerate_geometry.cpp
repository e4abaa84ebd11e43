// Unit tests of agglomerate_geometry.h: components, eigenvalues, the
// equivalent ellipsoid.  Expected values are worked out by hand here.
#include "agglomerate_geometry.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

using namespace Capillary;

TEST(Components, LabelsAreSmallestIndexAndIndependentOfEdgeOrder)
{
  // 0-1-2 chain, 3 alone, 4-5 pair, 6-7-8 triangle given backwards
  std::vector<std::pair<int, int>> e = {{2, 1}, {1, 0}, {5, 4}, {8, 7}, {7, 6}, {6, 8}};
  auto l = components(9, e);
  std::vector<int> want = {0, 0, 0, 3, 4, 4, 6, 6, 6};
  EXPECT_EQ(l, want);
  std::reverse(e.begin(), e.end());
  EXPECT_EQ(components(9, e), want);
}

TEST(Components, NoEdgesAndEmpty)
{
  auto l = components(4, {});
  for (int k = 0; k < 4; k++) EXPECT_EQ(l[k], k);
  EXPECT_TRUE(components(0, {}).empty());
}

TEST(Components, LongChainMergesToOneRoot)
{
  const int n = 100000;
  std::vector<std::pair<int, int>> e;
  for (int k = n - 1; k > 0; k--) e.emplace_back(k, k - 1);
  auto l = components(n, e);
  for (int k = 0; k < n; k++) ASSERT_EQ(l[k], 0);
}

// relax_labels on P simulated ranks: a random forest of nodes 1..n with true lattice
// positions T (the contiguous cluster), each node owned by a random rank and wrapped into
// the box, its partners seen as the image nearest to it (a ghost whenever the partner is
// on another rank or in another image).  Rounds copy owners' labels and shifts to the
// ghosts until nothing changes.  Labels must be the lowest ID of each tree, shifts the
// tree's lattice positions relative to its root, which keeps its own image flags.
TEST(LabelPropagation, MatchesComponentsOnAnyDecomposition)
{
  std::mt19937 gen(11);
  const int n = 400;
  using V3 = std::array<int, 3>;
  std::vector<V3> T(n + 1), Z(n + 1);
  std::uniform_int_distribution<int> img(-3, 3), coin(0, 5);
  for (int v = 1; v <= n; v++) {
    T[v] = {img(gen), img(gen), img(gen)};
    Z[v] = {img(gen), img(gen), img(gen)};
  }
  std::vector<std::pair<int, int>> edges;
  for (int v = 2; v <= n; v++)
    if (coin(gen)) edges.emplace_back(std::uniform_int_distribution<int>(1, v - 1)(gen), v);
  std::vector<std::pair<int, int>> e0;
  for (auto &e : edges) e0.emplace_back(e.first - 1, e.second - 1);
  const std::vector<int> comp = components(n, e0);

  for (int P : {1, 2, 5}) {
    std::vector<int> owner(n + 1);
    for (int v = 1; v <= n; v++) owner[v] = std::uniform_int_distribution<int>(0, P - 1)(gen);
    // per rank: own nodes first, then ghosts keyed by (node, image k = T_b - T_a)
    struct Rank {
      std::vector<int> own;
      std::map<std::tuple<int, int, int, int>, int> ghost;
      std::vector<std::tuple<int, V3>> ghost_of;    // node, image
      std::vector<std::vector<int>> links;
      std::vector<long> label;
      std::vector<int> shift;
    };
    std::vector<Rank> ranks(P);
    std::vector<int> local(n + 1);
    for (int v = 1; v <= n; v++) {
      local[v] = (int) ranks[owner[v]].own.size();
      ranks[owner[v]].own.push_back(v);
    }
    for (auto &r : ranks) r.links.resize(r.own.size());
    auto link = [&](int a, int b) {
      Rank &r = ranks[owner[a]];
      const V3 k = {T[b][0] - T[a][0], T[b][1] - T[a][1], T[b][2] - T[a][2]};
      int idx;
      if (owner[b] == owner[a] && k == V3{0, 0, 0}) {
        idx = local[b];
      } else {
        auto key = std::make_tuple(b, k[0], k[1], k[2]);
        auto it = r.ghost.find(key);
        if (it == r.ghost.end()) {
          idx = (int) (r.own.size() + r.ghost_of.size());
          r.ghost[key] = idx;
          r.ghost_of.emplace_back(b, k);
        } else {
          idx = it->second;
        }
      }
      r.links[local[a]].push_back(idx);
    };
    for (auto &e : edges) {
      link(e.first, e.second);
      link(e.second, e.first);
    }
    for (auto &r : ranks) {
      const size_t nall = r.own.size() + r.ghost_of.size();
      r.label.assign(nall, 0);
      r.shift.assign(3 * nall, 0);
      for (size_t i = 0; i < r.own.size(); i++) {
        r.label[i] = r.own[i];
        for (int d = 0; d < 3; d++) r.shift[3 * i + d] = Z[r.own[i]][d];
      }
    }
    int rounds = 0;
    for (int any = 1; any; rounds++) {
      ASSERT_LT(rounds, 2 * n);
      for (auto &r : ranks)    // the forward comm: owner's values, less the image
        for (size_t g = 0; g < r.ghost_of.size(); g++) {
          const int b = std::get<0>(r.ghost_of[g]);
          const V3 k = std::get<1>(r.ghost_of[g]);
          const Rank &o = ranks[owner[b]];
          const size_t gi = r.own.size() + g;
          r.label[gi] = o.label[local[b]];
          for (int d = 0; d < 3; d++) r.shift[3 * gi + d] = o.shift[3 * local[b] + d] - k[d];
        }
      any = 0;
      for (auto &r : ranks) {
        std::vector<int> first(1, 0), adj;
        for (auto &l : r.links) {
          adj.insert(adj.end(), l.begin(), l.end());
          first.push_back((int) adj.size());
        }
        any |= relax_labels((int) r.own.size(), first, adj, r.label, r.shift);
      }
    }
    for (int v = 1; v <= n; v++) {
      const Rank &r = ranks[owner[v]];
      const int root = comp[v - 1] + 1;
      ASSERT_EQ(r.label[local[v]], root) << "P " << P << " node " << v;
      for (int d = 0; d < 3; d++)
        ASSERT_EQ(r.shift[3 * local[v] + d], T[v][d] - T[root][d] + Z[root][d])
            << "P " << P << " node " << v;
    }
  }
}

TEST(Eigen, DiagonalAndDegenerate)
{
  const double g[9] = {1.0, 0, 0, 0, 3.0, 0, 0, 0, 2.0};
  double ev[3];
  symmetric_eigenvalues(g, ev);
  EXPECT_DOUBLE_EQ(ev[0], 3.0);
  EXPECT_DOUBLE_EQ(ev[1], 2.0);
  EXPECT_DOUBLE_EQ(ev[2], 1.0);
  const double s[9] = {2.0, 0, 0, 0, 2.0, 0, 0, 0, 2.0};
  symmetric_eigenvalues(s, ev);
  for (double v : ev) EXPECT_DOUBLE_EQ(v, 2.0);
}

TEST(Eigen, RotatedTensorKeepsItsEigenvalues)
{
  // R diag(9, 4, 1) R^T with R a rotation by 0.3 about z then 0.7 about x
  const double a = 0.3, b = 0.7;
  const double rz[3][3] = {{cos(a), -sin(a), 0}, {sin(a), cos(a), 0}, {0, 0, 1}};
  const double rx[3][3] = {{1, 0, 0}, {0, cos(b), -sin(b)}, {0, sin(b), cos(b)}};
  double r[3][3] = {{0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) r[i][j] += rx[i][k] * rz[k][j];
  const double d[3] = {9.0, 4.0, 1.0};
  double g[9] = {0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) g[3 * i + j] += r[i][k] * d[k] * r[j][k];
  double ev[3];
  symmetric_eigenvalues(g, ev);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(ev[k], d[k], 1e-12);
  // two equal eigenvalues (a prolate tensor)
  const double p[3] = {5.0, 2.0, 2.0};
  double gp[9] = {0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) gp[3 * i + j] += r[i][k] * p[k] * r[j][k];
  symmetric_eigenvalues(gp, ev);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(ev[k], p[k], 1e-7);
}

TEST(Ellipsoid, UniformEllipsoidAxesAndElongation)
{
  // gyration tensor of a uniform ellipsoid with semi-axes 3, 2, 1: diag(9, 4, 1)/5
  const double g[9] = {9.0 / 5, 0, 0, 0, 4.0 / 5, 0, 0, 0, 1.0 / 5};
  double l, D;
  equivalent_ellipsoid(g, l, D);
  EXPECT_NEAR(l, 6.0, 1e-14);
  EXPECT_NEAR(D, 4.0, 1e-14);
  EXPECT_NEAR(elongation(l, D), std::log(1.5), 1e-14);
  // a solid sphere of radius r: l = D = 2 r, M_g = 0
  const double r = 0.7, s[9] = {r * r / 5, 0, 0, 0, r * r / 5, 0, 0, 0, r * r / 5};
  equivalent_ellipsoid(s, l, D);
  EXPECT_NEAR(l, 2 * r, 1e-14);
  EXPECT_NEAR(D, 2 * r, 1e-14);
  EXPECT_NEAR(elongation(l, D), 0.0, 1e-14);
  EXPECT_EQ(elongation(0.0, 0.0), 0.0);
}

TEST(Ellipse, UniformEllipseAxesFromPointsAndRotation)
{
  // a uniform ellipse of semi-axes 3 and 1, sampled on a fine grid (its gyration tensor
  // from the points, not from the formula the function inverts), rotated by 0.4 rad
  const double a = 3.0, b = 1.0, t = 0.4, ct = std::cos(t), st = std::sin(t);
  double gxx = 0, gxy = 0, gyy = 0;
  long n = 0;
  const int N = 1200;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      const double u = -a + (i + 0.5) * 2 * a / N, v = -b + (j + 0.5) * 2 * b / N;
      if ((u * u) / (a * a) + (v * v) / (b * b) > 1.0) continue;
      const double x = ct * u - st * v, y = st * u + ct * v;
      gxx += x * x;
      gxy += x * y;
      gyy += y * y;
      n++;
    }
  double l, D;
  equivalent_ellipse(gxx / n, gxy / n, gyy / n, l, D);
  EXPECT_NEAR(l, 2 * a, 1e-3);
  EXPECT_NEAR(D, a + b, 1e-3);
  // a disc: l = D
  equivalent_ellipse(0.25, 0.0, 0.25, l, D);
  EXPECT_NEAR(l, 2.0, 1e-14);
  EXPECT_NEAR(D, 2.0, 1e-14);
}

// Bonds A..J at the start (10).  A, B, C, D break (4 losses); A forms again, breaks
// again, forms again (2 formations, 1 loss); a new bond X forms and breaks (1 formation,
// 1 loss).  Losses 6, formations 3, bonds now 10 - 6 + 3 = 7 (A, E..J); initial bonds
// that do not exist now: B, C, D.
TEST(Breakage, ThreeReadingsOfOneHistory)
{
  const long long nbond0 = 10, losses = 6, initial_lost = 3, now = 10 - 6 + 3;
  const Breakage b = breakage(nbond0, losses, initial_lost, now);
  EXPECT_DOUBLE_EQ(b.every, 0.6);
  EXPECT_DOUBLE_EQ(b.initial, 0.3);
  EXPECT_DOUBLE_EQ(b.net, 0.3);
  // more bonds formed than lost: the net loss is negative, the others are not
  const Breakage g = breakage(4LL, 1LL, 1LL, 6LL);
  EXPECT_DOUBLE_EQ(g.net, -0.5);
  EXPECT_DOUBLE_EQ(g.initial, 0.25);
  // without re-formation the three coincide
  const Breakage c = breakage(8LL, 2LL, 2LL, 6LL);
  EXPECT_EQ(c.every, c.initial);
  EXPECT_EQ(c.every, c.net);
  const Breakage z = breakage(0LL, 0LL, 0LL, 3LL);
  EXPECT_EQ(z.every + z.initial + z.net, 0.0);
}

TEST(Breakage, BondsPresent)
{
  const long init[3] = {7, 12, 30};
  const long now[4] = {30, 5, 7, 99};
  EXPECT_EQ(bonds_present(init, 3, now, 4), 2);
  EXPECT_EQ(bonds_present(init, 3, now, 0), 0);
  EXPECT_EQ(bonds_present(init, 0, now, 4), 0);
}
