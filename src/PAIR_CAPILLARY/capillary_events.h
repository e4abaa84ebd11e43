/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The event ledger: one step's bridge ruptures and candidate bridges, from
   every rank, resolved into the bridges that form.  Pure C++ (no LAMMPS,
   no MPI): the engine gathers the events, this decides.

   The rule (doc/design.md, "Events"): events are ordered by their pair of
   IDs, so the decision does not depend on the decomposition.  Ruptures
   return each atom's share to its free liquid first; then candidates form
   greedily in ID order while both atoms can pay their share.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_EVENTS_H
#define CAPILLARY_EVENTS_H

#include <algorithm>
#include <utility>
#include <vector>

namespace Capillary {

template <class Tag> struct Event {
  Tag lo, hi;                  // the two atom IDs, lo < hi
  double v;                    // bridge volume
  double share_lo, share_hi;   // what each atom pays (candidate) or gets back (rupture)
  double liq_lo, liq_hi;       // free liquid of each atom before this step (candidates)
  bool operator<(const Event &o) const { return lo < o.lo || (lo == o.lo && hi < o.hi); }
  bool same_pair(const Event &o) const { return lo == o.lo && hi == o.hi; }
};

// packed as doubles for the MPI gather (IDs below 2^53 are exact)
constexpr int EVENT_DOUBLES = 7;

template <class Tag> void pack_event(std::vector<double> &buf, const Event<Tag> &e)
{
  const double d[EVENT_DOUBLES] = {(double) e.lo, (double) e.hi, e.v, e.share_lo, e.share_hi,
                                   e.liq_lo, e.liq_hi};
  buf.insert(buf.end(), d, d + EVENT_DOUBLES);
}

template <class Tag> std::vector<Event<Tag>> unpack_events(const std::vector<double> &buf)
{
  std::vector<Event<Tag>> ev(buf.size() / EVENT_DOUBLES);
  for (size_t k = 0; k < ev.size(); k++) {
    const double *b = &buf[k * EVENT_DOUBLES];
    ev[k] = {(Tag) b[0], (Tag) b[1], b[2], b[3], b[4], b[5], b[6]};
  }
  return ev;
}

// Sorts both lists (ruptures by pair; candidates by pair, duplicates removed: a pair
// can be proposed from both sides) and returns the candidates that form, in order.
template <class Tag>
std::vector<Event<Tag>> resolve_formation(std::vector<Event<Tag>> &rupt,
                                          std::vector<Event<Tag>> &cand)
{
  std::sort(rupt.begin(), rupt.end());
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end(),
                         [](const Event<Tag> &a, const Event<Tag> &b) { return a.same_pair(b); }),
             cand.end());
  // the ledger: free liquid of every atom that wants a new bridge, sorted by ID
  std::vector<std::pair<Tag, double>> ledger;
  ledger.reserve(2 * cand.size());
  for (const auto &e : cand) {
    ledger.emplace_back(e.lo, e.liq_lo);
    ledger.emplace_back(e.hi, e.liq_hi);
  }
  auto by_id = [](const std::pair<Tag, double> &a, const std::pair<Tag, double> &b) {
    return a.first < b.first;
  };
  std::stable_sort(ledger.begin(), ledger.end(), by_id);
  ledger.erase(std::unique(ledger.begin(), ledger.end(),
                           [](const std::pair<Tag, double> &a, const std::pair<Tag, double> &b) {
                             return a.first == b.first;
                           }),
               ledger.end());
  auto account = [&](Tag t) -> double * {
    auto it = std::lower_bound(ledger.begin(), ledger.end(), std::make_pair(t, 0.0), by_id);
    return (it != ledger.end() && it->first == t) ? &it->second : nullptr;
  };
  for (const auto &e : rupt) {
    if (double *a = account(e.lo)) *a += e.share_lo;
    if (double *b = account(e.hi)) *b += e.share_hi;
  }
  std::vector<Event<Tag>> formed;
  for (const auto &e : cand) {
    double &llo = *account(e.lo), &lhi = *account(e.hi);
    if (llo >= e.share_lo && lhi >= e.share_hi) {
      llo -= e.share_lo;
      lhi -= e.share_hi;
      formed.push_back(e);
    }
  }
  return formed;
}

}    // namespace Capillary

#endif
