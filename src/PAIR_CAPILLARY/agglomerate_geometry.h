/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Pure functions for fix agglomerate, free of LAMMPS so that unit tests
   can call them: connected components of a graph, eigenvalues of a
   symmetric 3x3 tensor, the axes of the uniform ellipsoid that has a
   given gyration tensor, and the three readings of the breakage M_b.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_AGGLOMERATE_GEOMETRY_H
#define CAPILLARY_AGGLOMERATE_GEOMETRY_H

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

namespace Capillary {

// Component label of each of n nodes linked by edges (pairs of node
// indices).  The label of a component is its smallest node index, so the
// labelling does not depend on the order of the edges.
inline std::vector<int> components(int n, const std::vector<std::pair<int, int>> &edges)
{
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];    // path halving
      a = parent[a];
    }
    return a;
  };
  for (const auto &e : edges) {
    int a = find(e.first), b = find(e.second);
    if (a == b) continue;
    if (a < b) std::swap(a, b);
    parent[a] = b;    // the smaller index stays the root
  }
  std::vector<int> label(n);
  for (int k = 0; k < n; k++) label[k] = find(k);
  return label;
}

// One round of label propagation on one rank (fix agglomerate).  Nodes 0..nown-1 are the
// rank's own atoms, the others its ghosts, whose labels stay as given this round; label
// 0 marks an atom that is not a node.  Each own node takes the smallest label it is
// linked to, directly or through own nodes, with the lattice shift of the neighbour it
// took it from (3 ints per node: a ghost's shift already includes its periodic image).
// first/adj: the links of each own node (CSR, indices of own or ghost atoms).  Processed
// in increasing label order, so each own node is settled once: O((n + links) log n).
// Returns 1 if any own label changed.
template <class Tag>
int relax_labels(int nown, const std::vector<int> &first, const std::vector<int> &adj,
                 std::vector<Tag> &label, std::vector<int> &shift)
{
  int changed = 0;
  auto take = [&](int to, int from) {
    label[to] = label[from];
    for (int d = 0; d < 3; d++) shift[3 * to + d] = shift[3 * from + d];
  };
  // the ghosts' labels first
  for (int i = 0; i < nown; i++) {
    if (label[i] == 0) continue;
    for (int a = first[i]; a < first[i + 1]; a++) {
      const int j = adj[a];
      if (j >= nown && label[j] != 0 && label[j] < label[i]) {
        take(i, j);
        changed = 1;
      }
    }
  }
  using Item = std::pair<Tag, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> todo;
  for (int i = 0; i < nown; i++)
    if (label[i] != 0) todo.push({label[i], i});
  while (!todo.empty()) {
    const Item it = todo.top();
    todo.pop();
    const int i = it.second;
    if (it.first != label[i]) continue;    // superseded by a smaller label
    for (int a = first[i]; a < first[i + 1]; a++) {
      const int j = adj[a];
      if (j < nown && label[j] != 0 && label[i] < label[j]) {
        take(j, i);
        changed = 1;
        todo.push({label[j], j});
      }
    }
  }
  return changed;
}

// Eigenvalues of the symmetric tensor g (row-major 3x3), in decreasing
// order: the trigonometric solution of the characteristic cubic (Smith,
// Commun. ACM 4 (1961) 168).
inline void symmetric_eigenvalues(const double g[9], double ev[3])
{
  const double p1 = g[1] * g[1] + g[2] * g[2] + g[5] * g[5];
  const double q = (g[0] + g[4] + g[8]) / 3.0;
  const double scale = std::fabs(g[0]) + std::fabs(g[4]) + std::fabs(g[8]) + p1;
  if (p1 <= 1e-30 * scale * scale || scale == 0.0) {
    ev[0] = g[0];
    ev[1] = g[4];
    ev[2] = g[8];
  } else {
    const double p2 =
        (g[0] - q) * (g[0] - q) + (g[4] - q) * (g[4] - q) + (g[8] - q) * (g[8] - q) + 2.0 * p1;
    const double p = std::sqrt(p2 / 6.0);
    // B = (g - q I) / p, r = det(B) / 2
    const double b0 = (g[0] - q) / p, b4 = (g[4] - q) / p, b8 = (g[8] - q) / p;
    const double b1 = g[1] / p, b2 = g[2] / p, b5 = g[5] / p;
    double r = 0.5 * (b0 * (b4 * b8 - b5 * b5) - b1 * (b1 * b8 - b5 * b2) + b2 * (b1 * b5 - b4 * b2));
    r = std::min(1.0, std::max(-1.0, r));
    const double phi = std::acos(r) / 3.0;
    ev[0] = q + 2.0 * p * std::cos(phi);
    ev[2] = q + 2.0 * p * std::cos(phi + 2.0 * M_PI / 3.0);
    ev[1] = 3.0 * q - ev[0] - ev[2];
  }
  std::sort(ev, ev + 3, [](double a, double b) { return a > b; });
}

// A uniform solid ellipsoid of semi-axes a, b, c has the gyration tensor
// diag(a^2, b^2, c^2) / 5 in its principal frame.  From a gyration tensor
// g, the equivalent ellipsoid's long axis (full length 2 a_max) and mean
// diameter D = 2 (a + b + c) / 3.
inline void equivalent_ellipsoid(const double g[9], double &long_axis, double &mean_diameter)
{
  double ev[3];
  symmetric_eigenvalues(g, ev);
  double semi[3];
  for (int k = 0; k < 3; k++) semi[k] = std::sqrt(5.0 * std::max(0.0, ev[k]));
  long_axis = 2.0 * semi[0];
  mean_diameter = 2.0 * (semi[0] + semi[1] + semi[2]) / 3.0;
}

// 2D (the atoms in the x-y plane): a uniform solid ellipse of semi-axes a, b has the
// gyration tensor diag(a^2, b^2) / 4 in its principal frame.  From the in-plane
// components gxx, gxy, gyy, the equivalent ellipse's long axis (2 a_max) and mean
// diameter D = a + b.
inline void equivalent_ellipse(double gxx, double gxy, double gyy, double &long_axis,
                               double &mean_diameter)
{
  const double mean = 0.5 * (gxx + gyy);
  const double half = std::sqrt(0.25 * (gxx - gyy) * (gxx - gyy) + gxy * gxy);
  const double a = std::sqrt(4.0 * std::max(0.0, mean + half));
  const double b = std::sqrt(4.0 * std::max(0.0, mean - half));
  long_axis = 2.0 * a;
  mean_diameter = a + b;
}

// Elongation M_g = ln(l / D); 0 for a sphere, and 0 for an empty set.
inline double elongation(double long_axis, double mean_diameter)
{
  if (mean_diameter <= 0.0 || long_axis <= 0.0) return 0.0;
  return std::log(long_axis / mean_diameter);
}

// The three readings of the study's breakage (its Eq. 14: "the ratio of the number N_lostc
// of broken capillary contacts to the total number of capillary contacts N_ci at the
// initial state") when bridges may form again; doc/fix_agglomerate.rst.  All over the
// bonds of the first analysis, nbond0:
//   every:   every bond lost since then (rupture or drainage), re-formed ones again;
//   initial: the bonds of the first analysis that do not exist now (one that broke and
//            formed again exists);
//   net:     bonds then less bonds now (bonds formed later make up for lost ones; may be
//            negative).
// Without re-formation all three are equal.  0 when there was no bond at the start.
struct Breakage {
  double every, initial, net;
};

template <class Int>
inline Breakage breakage(Int nbond0, Int nlost_events, Int ninitial_lost, Int nbond_now)
{
  if (nbond0 <= 0) return {0.0, 0.0, 0.0};
  const double n0 = (double) nbond0;
  return {(double) nlost_events / n0, (double) ninitial_lost / n0,
          (double) (nbond0 - nbond_now) / n0};
}

// How many of an atom's initial partners (init, n0 IDs) it still has a bridge to, given
// its partners now (now, n IDs).  O(n0 n): both lists hold at most a few tens of IDs.
template <class Tag> inline int bonds_present(const Tag *init, int n0, const Tag *now, int n)
{
  int found = 0;
  for (int a = 0; a < n0; a++)
    for (int b = 0; b < n; b++)
      if (now[b] == init[a]) {
        found++;
        break;
      }
  return found;
}

}    // namespace Capillary

#endif
