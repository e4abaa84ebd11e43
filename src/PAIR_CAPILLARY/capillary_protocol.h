/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, unit "event protocol": this step's ruptures and candidate
   bridges decided the same way for any number of ranks and any domain
   decomposition, with neighbour communication only (doc/design.md).
     post     a rupture or a candidate whose other atom is a ghost becomes a
              message on that ghost copy (the message board);
     deliver  the board travels to the owners by the bridge store's
              fixed-size reverse comm: each swap carries what fits in its
              capacity, a sparse list of messages, and the comm is repeated
              while anything is left over.  The same code under comm_style
              brick and tiled (neither needs a variable-size comm);
     rounds   each owned atom's ledger (its candidates in partner-ID order)
              and the payment rule of capillary_events.h, its declarations to
              ghost partners delivered the same way;
     commit   records, liquid and counters, and the ghosts' copies of the
              liquid and bridge counts of the atoms that changed.
   The liquid of ruptures goes to each atom's film (its radius part), atom
   by atom in partner-ID order once every rupture is known, and with
   'migration bridges' partly into the atom's surviving bridges (MIGRATE
   messages, one more delivery; issue 24).
   Owns the message board, the ledgers, the round counters and this step's
   rupture parts and migration flows.
   Owns the board (capillary_message_board.h) that the store's reverse comm
   carries.
   Calls: the store (records), links (map lookups, new links, migrated
   volumes), candidates (the atoms whose liquid changed, for its payer
   set), the payment rule, the liquid rules (capillary_liquid_rules.h).
   Called by: the facade.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_PROTOCOL_H
#define LMP_CAPILLARY_PROTOCOL_H

#include "pointers.h"

#include "capillary_candidates.h"
#include "capillary_message_board.h"
#include "capillary_events.h"
#include "capillary_links.h"
#include "capillary_liquid_rules.h"

#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixCapillaryBridge;
class LiquidInput;

class EventProtocol : protected Pointers {
 public:
  EventProtocol(LAMMPS *, const LiquidInput &, BridgeLinks &, BridgeCandidates &);
  void attach(FixCapillaryBridge *store, int liquid_index);
  MessageBoard board;

  // the per-step reduction: are there ruptures or candidates anywhere, partners missing,
  // non-finite bridges (an ERROR naming the lowest-ID one)?  The flags are 0/1, and 2 for
  // ruptures of a 'migration bridges' pair (migrate: the migration step runs) and for a
  // film bridge of a pair with no cap yet (an ERROR); a fifth flag says that the implicit
  // cap of a film pair cut a candidate (a WARNING, once).  Collective.
  struct Census {
    int events, missing, migrate;
  };
  Census census(int rupt_flag, int cand_flag, int missing,
                const std::pair<tagint, tagint> &nonfinite,
                const BridgeCandidates::Oversize &oversize);
  // decides this step's events (initial: the initial distribution, no round limit;
  // migrate: some rupture anywhere sends liquid to other bridges).  Collective; only on
  // steps with events anywhere.
  void resolve(const std::vector<BridgeLinks::Rupture> &rupt,
               const std::vector<BridgeCandidates::Candidate> &cand, int initial,
               int migrate = 0);
  int max_rounds;    // the most rounds a step has needed
  static constexpr int MAX_ROUNDS = 32;

 private:
  const LiquidInput &input;
  BridgeLinks &links;
  BridgeCandidates &candidates;
  FixCapillaryBridge *fixb;
  int liquid_index;
  int rounds_warned;
  int cap_warned;    // the implicit film cap's WARNING was given
  std::vector<Capillary::LedgerEntry<tagint>> ledger;    // this step's, of owned atoms
  // this step's ruptures of owned atoms, their liquid credited in partner-ID order (the
  // same bits on any decomposition and in any order of arrival)
  using Outflow = Capillary::RupturePart<tagint>;
  std::vector<Outflow> outflow;
  // liquid sent into a surviving bridge of owned atom a: by a (own) and its partner
  struct Inflow {
    int a;
    tagint partner;
    int ptype;
    double own, theirs;
    bool operator<(const Inflow &o) const
    {
      return a < o.a || (a == o.a && partner < o.partner);
    }
  };
  std::vector<Inflow> inflow;
  void credit_outflow(int migrate);
  void migrate_liquid();
  // carries the board to the owners; vals[0..n) are summed over the ranks in the same
  // reduction that says whether everything arrived
  void deliver(bigint *vals, int n);
};

}    // namespace LAMMPS_NS

#endif
