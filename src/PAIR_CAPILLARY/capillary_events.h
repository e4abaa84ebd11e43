/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The payment rule for new bridges, as each atom applies it.  Pure C++ (no
   LAMMPS, no MPI): the engine gathers each owned atom's candidate bridges
   (its ledger) and carries the declarations between ranks.

   The rule (doc/design.md, "Events"): the candidates of a step are taken in
   the order of their pair of IDs; one forms if both atoms can still pay
   their share, from their free liquid after this step's ruptures.  Seen
   from one atom, that is its candidates in partner-ID order.  It is
   reached in rounds: in each, an atom declares the candidates it is ready
   to decide, with whether it can pay:
     - an atom that can pay all its open candidates declares them all
       (its order cannot matter);
     - any other atom declares only its first open candidate.
   A candidate declared by both of its atoms is decided.  The candidate with
   the smallest pair of IDs still open is always declared by both, so every
   round decides at least one; the outcome is that of the sequential rule,
   whatever the decomposition and whatever the order of arrival.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_EVENTS_H
#define CAPILLARY_EVENTS_H

#include <algorithm>
#include <vector>

namespace Capillary {

// one candidate bridge in the ledger of one of its atoms
template <class Tag> struct LedgerEntry {
  int i, j;        // the atom's and the partner's indices (the engine's business)
  Tag partner;     // the other atom's ID
  double share;    // what this atom pays if the bridge forms
  double v;        // the bridge's volume
  char open;       // not yet decided
  char mine, mine_pays;        // declared by this atom this round, and whether it can pay
  char theirs, theirs_pays;    // declared by the partner this round, and whether it can pay
  double kept = 0.0;           // the engine's: what a cap keeps of the atom's film out of it
  // ledgers of several atoms in one array: by atom, then by partner
  bool operator<(const LedgerEntry &o) const
  {
    return i < o.i || (i == o.i && partner < o.partner);
  }
  bool same(const LedgerEntry &o) const { return i == o.i && partner == o.partner; }
};

template <class Tag> LedgerEntry<Tag> ledger_entry(int i, int j, Tag partner, double share, double v)
{
  return {i, j, partner, share, v, 1, 0, 0, 0, 0};
}

// sorts ledgers (by atom, then partner) and removes repeats: a pair can be proposed from
// both of its ranks, or through two images
template <class Tag> void sort_ledgers(std::vector<LedgerEntry<Tag>> &e)
{
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end(),
                      [](const LedgerEntry<Tag> &a, const LedgerEntry<Tag> &b) { return a.same(b); }),
          e.end());
}

// this round's declarations of an atom with free liquid `liquid` (its n entries, sorted by
// partner): all its open entries if it can pay for all of them, else its first open
// entry.  Returns how many it declared.
template <class Tag> int declare(LedgerEntry<Tag> *e, int n, double liquid)
{
  double need = 0.0;
  int nopen = 0;
  for (int k = 0; k < n; k++)
    if (e[k].open) {
      need += e[k].share;
      nopen++;
    }
  if (nopen == 0) return 0;
  const bool rich = liquid >= need;
  for (int k = 0; k < n; k++) {
    if (!e[k].open) continue;
    e[k].mine = 1;
    e[k].mine_pays = rich || liquid >= e[k].share;
    if (!rich) return 1;
  }
  return nopen;
}

// after the exchange: an entry both atoms declared is decided; returns 1 if it forms.
// The declarations are cleared for the next round.
template <class Tag> int decide(LedgerEntry<Tag> &e)
{
  int forms = 0;
  if (e.open && e.mine && e.theirs) {
    e.open = 0;
    forms = e.mine_pays && e.theirs_pays;
  }
  e.mine = e.theirs = 0;
  return forms;
}

}    // namespace Capillary

#endif
