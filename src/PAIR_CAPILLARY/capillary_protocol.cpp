/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, unit "event protocol" -- see capillary_protocol.h
------------------------------------------------------------------------- */

#include "capillary_protocol.h"

#include "capillary_input.h"
#include "capillary_lammps_compat.h"
#include "capillary_liquid_rules.h"
#include "fix_capillary_bridge.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <algorithm>

using namespace LAMMPS_NS;
using Entry = Capillary::LedgerEntry<tagint>;

/* ---------------------------------------------------------------------- */

EventProtocol::EventProtocol(LAMMPS *lmp, const LiquidInput &in, BridgeLinks &l,
                             BridgeCandidates &c) :
    Pointers(lmp), max_rounds(0), input(in), links(l), candidates(c), fixb(nullptr),
    liquid_index(-1),
    rounds_warned(0), cap_warned(0)
{
}

void EventProtocol::attach(FixCapillaryBridge *store, int index)
{
  fixb = store;
  liquid_index = index;
}

/* ----------------------------------------------------------------------
   the reduction of every step: flags only (MPI_MAX), so that no count can
   overflow an int however many candidates the initial pass has
------------------------------------------------------------------------- */

EventProtocol::Census EventProtocol::census(int rupt_flag, int cand_flag, int missing,
                                            const std::pair<tagint, tagint> &nonfinite,
                                            const BridgeCandidates::Oversize &oversize)
{
  // a candidate beyond its implicit cap: flag 2 with no cap fixed (ERROR), else a flag
  // of its own for the one-time WARNING (only until it was given)
  const int uncapped = oversize.lo && !(oversize.bound > 0.0);
  if (uncapped) cand_flag = 2;
  const int capped = oversize.lo && !uncapped && !cap_warned;
  int mine[5] = {rupt_flag, cand_flag, missing != 0, nonfinite.first != 0, capped}, tot[5];
  MPI_Allreduce(mine, tot, 5, MPI_INT, MPI_MAX, world);
  fixb->comm_bytes += (double) sizeof(mine);
  if (tot[3]) {
    // the lowest atom ID with a non-finite bridge, and its partner (error path only)
    tagint ids[2] = {nonfinite.first ? nonfinite.first : MAXTAGINT, MAXTAGINT}, all[2];
    MPI_Allreduce(&ids[0], &all[0], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (ids[0] == all[0]) ids[1] = nonfinite.second;
    MPI_Allreduce(&ids[1], &all[1], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    error->all(FLERR, "pair {}: the bridge between atoms {} and {} has a non-finite gap or "
               "velocity at step {}: the run has gone unstable (time step, stiffness, or a "
               "non-finite value set by the input)", input.style(), all[0], all[1],
               update->ntimestep);
  }
  if (tot[1] >= 2 || tot[4]) {
    // the lowest-ID candidate the implicit cap cut, on every rank (rare paths only)
    const int mine_noted = tot[1] >= 2 ? uncapped : capped;
    tagint lo = mine_noted ? oversize.lo : MAXTAGINT, loall;
    MPI_Allreduce(&lo, &loall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
    double d[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, dall[5];
    if (mine_noted && lo == loall)
      d[0] = (double) oversize.hi, d[1] = oversize.v, d[2] = oversize.bound,
      d[3] = MIN(oversize.ti, oversize.tj), d[4] = MAX(oversize.ti, oversize.tj);
    MPI_Allreduce(d, dall, 5, MPI_DOUBLE, MPI_MAX, world);
    const int ti = (int) dall[3], tj = (int) dall[4];
    const std::string line = input.coeff_line(ti, tj);
    if (tot[1] >= 2)
      error->all(FLERR, "pair {}: the film bridge of atoms {} and {} would hold {:.6g} at step "
                 "{}, and type pair {} {} has no cap: no atom had liquid at the set-up, and "
                 "liquid came later other than through fix capillary/wet. Add 'max Vmax' to "
                 "'volume film F' of 'pair_coeff {}' (for example 2 F x the largest film "
                 "you give), or set the liquid before the run",
                 input.style(), loall, (tagint) dall[0], dall[1], update->ntimestep, ti, tj,
                 line);
    if (comm->me == 0)
      error->warning(FLERR, "pair {}: the film bridge of atoms {} and {} (type pair {} {}) took "
                     "the implicit cap {:.6g} = 2 F x the largest film at the set-up, at step "
                     "{}, where F (L_i + L_j) = {:.6g}; the rest stays in the films. To choose "
                     "the cap, add 'max Vmax' to 'volume film F' of 'pair_coeff {}' (for "
                     "example 2 F x the largest film you expect, or a fraction of a particle's "
                     "volume); reported once", input.style(), loall, (tagint) dall[0], ti, tj,
                     dall[2], update->ntimestep, dall[1], line);
    cap_warned = 1;
  }
  return {tot[0] || tot[1], tot[2], tot[0] >= 2};
}

/* ----------------------------------------------------------------------
   deliver: the fixed-size reverse comm of the store carries the board from
   the ghost copies to their owners, through the intermediate ghosts of
   multi-hop swaps, repeated while a swap had more than it could carry
------------------------------------------------------------------------- */

void EventProtocol::deliver(bigint *vals, int n)
{
  bigint mine[8], all[8];
  for (;;) {
    CapillaryCompat::reverse_comm(comm, fixb);
    mine[0] = board.pending(atom->nlocal);
    for (int k = 0; k < n; k++) mine[k + 1] = vals[k];
    MPI_Allreduce(mine, all, n + 1, MPI_LMP_BIGINT, MPI_SUM, world);
    fixb->comm_bytes += (double) (n + 1) * sizeof(bigint);
    if (all[0] == 0) break;
    fixb->board_repeats++;
  }
  for (int k = 0; k < n; k++) vals[k] = all[k + 1];
}

/* ----------------------------------------------------------------------
   this step's events (doc/design.md, "Events"):
     1. ruptures end the records of owned atoms at once; a ghost partner's
        owner gets a message;
     2. each candidate becomes an offer to each of its two atoms, directly
        for an owned atom, by message for a ghost;
     3. delivery of the messages to the owners;
     4. each owned atom's ledger: its candidates in partner-ID order;
     5. rounds (capillary_events.h): each atom declares the candidates it
        is ready to decide and whether it can pay, the declarations to
        ghost partners go to their owners, and a candidate both atoms
        declared is decided on both sides alike, records and links made by
        each owner for its own atom; the outcome is the sequential rule's
        (pairs in ID order, formed while both can pay).  A round's
        reduction also carries the event counters and the errors (a full
        atom, an offer whose partner is not among the owner's ghosts), so
        no round waits for an answer that cannot come;
     6. the ghosts get the new liquid and counts (forward comm of the atoms
        that changed: 3 doubles each, and 1 per swap).
   Collectives: a reduction per delivery (1 + rounds + 1), nothing that
   depends on the number of ranks.
------------------------------------------------------------------------- */

void EventProtocol::resolve(const std::vector<BridgeLinks::Rupture> &rupt,
                            const std::vector<BridgeCandidates::Candidate> &cand, int initial,
                            int migrate)
{
  double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  board.reset(nall);
  fixb->clear_changed();
  outflow.clear();

  // an owned atom's record of the bridge to jtag (radius rj, type tj) ends: its part of
  // the bridge, in proportion to the radii (capillary_liquid_rules.h rupture_part; for
  // a fixed volume, bit for bit the share it paid), becomes free liquid once all
  // ruptures are known, in partner-ID order (credit_outflow): the ruptures judged on
  // other ranks arrive in an order that comm_style tiled does not fix (issue 33, defect 4)
  auto end_record = [&](int a, tagint jtag, double rj, int tj) {
    const int m = fixb->find_bridge(a, jtag);
    if (m < 0) return 0;
    fixb->mark_changed(a);
    const double s = fixb->share[a][m];
    const double h = Capillary::rupture_part(fixb->volume[a][m], radius[a], rj);
    const Capillary::LiquidCoeff &lq = input.lc(type[a], tj);
    const double c = lq.migration == Capillary::MIGRATE_BRIDGES ? lq.cdist : 0.0;
    outflow.push_back({a, jtag, h, c, h - s});
    double v;
    fixb->remove_bridge(a, jtag, v);
    return 1;
  };
  // 1. ruptures, judged by the owner of the lower ID
  for (const BridgeLinks::Rupture &r : rupt) {
    end_record(r.i, tag[r.j], radius[r.j], type[r.j]);
    if (r.j < nlocal) end_record(r.j, tag[r.i], radius[r.i], type[r.i]);
    else board.post(r.j, MessageBoard::RUPTURE, tag[r.i], radius[r.i], (double) type[r.i]);
  }
  // 2. each candidate goes to the ledgers of its two atoms
  ledger.clear();
  for (const BridgeCandidates::Candidate &c : cand) {
    ledger.push_back(Capillary::ledger_entry(c.i, c.j, tag[c.j], c.si, c.v));
    if (c.j < nlocal) ledger.push_back(Capillary::ledger_entry(c.j, c.i, tag[c.i], c.sj, c.v));
    else board.post(c.j, MessageBoard::OFFER, tag[c.i], c.v, c.sj);
  }
  // 3. to the owners
  deliver(nullptr, 0);
  bigint counts[4] = {(bigint) rupt.size(), 0, 0, 0};    // ruptured, formed, full, unmapped
  for (const MessageBoard::Message &msg : board.messages()) {
    if (msg.atom >= nlocal) continue;    // posted here, or passed on to its owner
    if (msg.kind == MessageBoard::RUPTURE) {
      end_record(msg.atom, msg.partner, msg.v, static_cast<int>(msg.share));
    } else {
      const int j = links.closest_partner(msg.atom, msg.partner);
      if (j < 0) counts[3]++;
      else ledger.push_back(Capillary::ledger_entry(msg.atom, j, msg.partner, msg.share, msg.v));
    }
  }
  // newton off: the owner of the higher ID has a link of its own to a ghost partner,
  // which the rupture judged by the lower ID's owner ends: BridgeLinks::finish() finds
  // its record gone and drops that link
  // what a cap keeps out of each film bridge, atom by atom: F L - the share (0 uncapped),
  // from the films of the start of the step, which the ruptures have not yet credited
  for (Entry &e : ledger) {
    const Capillary::LiquidCoeff &lq = input.lc(type[e.i], type[e.j]);
    if (lq.vrule == Capillary::VOLUME_FILM) e.kept = MAX(0.0, lq.film * liq[e.i] - e.share);
  }
  // every rupture of an owned atom is known: their liquid goes to the films and, with
  // migration bridges, to the atoms' surviving bridges (one more delivery)
  credit_outflow(migrate);

  // 4. the ledgers in partner order, one entry per pair; where each atom's starts
  Capillary::sort_ledgers(ledger);
  std::vector<int> seg;
  for (size_t k = 0; k < ledger.size(); k++)
    if (k == 0 || ledger[k].i != ledger[k - 1].i) seg.push_back((int) k);
  seg.push_back((int) ledger.size());
  // the entry of owned atom a for partner jtag, or nullptr
  auto entry = [&](int a, tagint jtag) -> Entry * {
    const Entry key = Capillary::ledger_entry(a, 0, jtag, 0.0, 0.0);
    auto it = std::lower_bound(ledger.begin(), ledger.end(), key);
    return (it != ledger.end() && it->same(key)) ? &*it : nullptr;
  };

  // 5. rounds of declarations until no candidate is open anywhere; a step stops after
  //    MAX_ROUNDS (the initial distribution does not): what is still open is proposed
  //    again at the next step if the atoms still touch
  tagint full_tag = 0;
  int rounds = 0;
  bigint open = (bigint) ledger.size();
  bigint tot[5];
  for (;;) {
    board.reset(nall);
    const int capped = !initial && rounds >= MAX_ROUNDS;
    if (!capped) {
      for (size_t s = 0; s + 1 < seg.size(); s++) {
        const int a = ledger[seg[s]].i;
        Capillary::declare(&ledger[seg[s]], seg[s + 1] - seg[s], liq[a]);
      }
      for (const Entry &e : ledger) {
        if (!e.mine) continue;
        if (e.j < nlocal) {
          if (Entry *f = entry(e.j, tag[e.i])) {
            f->theirs = 1;
            f->theirs_pays = e.mine_pays;
          }
        } else {
          board.post(e.j, MessageBoard::DECLARE, tag[e.i], e.mine_pays, 0.0);
        }
      }
    }
    tot[0] = open;
    for (int k = 0; k < 4; k++) tot[k + 1] = counts[k];
    deliver(tot, 5);
    if (tot[3]) {
      tagint all;
      MPI_Allreduce(&full_tag, &all, 1, MPI_LMP_TAGINT, MPI_MAX, world);
      error->all(FLERR, "pair {}: atom {} would have more than {} bridges; raise 'pair_style {} "
                 "... maxbridge N'", input.style(), all, input.maxbridge, input.style());
    }
    if (tot[4])
      error->all(FLERR, "pair {}: {} candidate bridges have a partner that is not among the "
                 "wet ghost atoms of its rank at step {}; increase the ghost cutoff "
                 "(comm_modify cutoff) or, with comm_modify group, put every wet atom in that "
                 "group", input.style(), tot[4], update->ntimestep);
    if (tot[0] == 0) break;
    if (capped) {
      if (!rounds_warned && comm->me == 0)
        error->warning(FLERR, "pair {}: the new bridges of step {} were not all decided in {} "
                       "rounds; the rest are proposed again at the next step (reported once)",
                       input.style(), update->ntimestep, MAX_ROUNDS);
      rounds_warned = 1;
      break;
    }
    for (const MessageBoard::Message &msg : board.messages()) {
      if (msg.atom >= nlocal) continue;
      if (Entry *f = entry(msg.atom, msg.partner)) {
        f->theirs = 1;
        f->theirs_pays = msg.v > 0.5;
      }
    }
    open = 0;
    for (Entry &e : ledger) {
      const int a = e.i;
      if (Capillary::decide(e)) {
        if (!fixb->add_bridge(a, e.partner, e.v, e.share)) {
          counts[2]++;
          full_tag = MAX(full_tag, tag[a]);
        } else {
          // an atom that paid all it had (shares summing to its liquid) may be left a
          // few ulp below zero by the order of the subtractions: that is nothing
          liq[a] -= e.share;
          if (liq[a] < 0.0) liq[a] = 0.0;
          fixb->mark_changed(a);
          if (tag[a] < e.partner) counts[1]++;
          fixb->vcapped_local += e.kept;
          if (e.kept > 0.0 && tag[a] < e.partner) fixb->ncapped_local += 1.0;
          // e.j: the partner's image the pair was found with (received offers: the
          // closest, looked up on arrival)
          links.add(a, e.j, e.v);
        }
      }
      open += e.open;
    }
    rounds++;
  }
  max_rounds = MAX(max_rounds, rounds);
  fixb->nruptured += tot[1];
  fixb->nformed += tot[2];

  // 6. the ghosts see this step's liquid and counts (only the atoms that changed travel),
  //    and so does the candidates' set of the owned atoms that can pay
  fixb->comm_mode = FixCapillaryBridge::COMM_CHANGED;
  CapillaryCompat::forward_comm(comm, fixb);
  fixb->comm_mode = FixCapillaryBridge::COMM_LIQUID;
  candidates.liquid_changed(fixb->changed_atoms());
  fixb->clear_changed();
}

/* ----------------------------------------------------------------------
   the liquid of this step's ruptures, once every rupture of every owned
   atom is known, atom by atom in partner-ID order, so that the sums have
   the same bits on any decomposition, with either comm_style, and whatever
   the order the ruptures were found or arrived in:
     - its part h of each ruptured bridge, less what migrates, goes to the
       film (all of h for a 'migration radii' pair);
     - what migrates (the fraction c of h, MercuryDPM's distribution
       coefficient) is shared equally among the atom's bridges that survive
       the step (its records now: this step's ruptures are gone and its
       formations come later) whose type pair has a cap; with none, it goes
       to the film too.  The parts for bridges to ghost partners travel as
       MIGRATE messages (migrate_liquid).
------------------------------------------------------------------------- */

void EventProtocol::credit_outflow(int migrate)
{
  double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  inflow.clear();
  if (migrate) board.reset(nlocal + atom->nghost);
  Capillary::credit_ruptures(outflow, liq, fixb->carried, [&](int a, double sent) {
    int n = 0;
    for (int m = 0; m < fixb->nbridge[a]; m++) {
      const int j = links.closest_partner(a, fixb->partner[a][m]);
      if (j >= 0 && input.lc(type[a], type[j]).vmax > 0.0) n++;
    }
    if (n == 0) {
      liq[a] += sent;
      return;
    }
    fixb->vmigrated_local += sent;
    const double g = Capillary::per_recipient(sent, n);
    for (int m = 0; m < fixb->nbridge[a]; m++) {
      const tagint q = fixb->partner[a][m];
      const int j = links.closest_partner(a, q);
      if (j < 0 || !(input.lc(type[a], type[j]).vmax > 0.0)) continue;
      inflow.push_back({a, q, type[j], g, 0.0});
      if (j < nlocal) inflow.push_back({j, tag[a], type[a], 0.0, g});
      else board.post(j, MessageBoard::MIGRATE, tag[a], g, (double) type[a]);
    }
  });
  if (migrate) migrate_liquid();
}

/* ----------------------------------------------------------------------
   migration, second half: the MIGRATE messages reach the owners (one more
   delivery, only on steps with ruptures of a 'migration bridges' pair
   anywhere); each owner then has, for every surviving bridge of its atoms,
   what both atoms sent into it, and merges them in the same way on both
   records (capillary_liquid_rules.h merge_into_bridge: up to the cap, the
   excess back to the two films in proportion to what each sent), so both
   hold the same volume.  The links of changed bridges get constants for
   their new volume at the end of the step (BridgeLinks::finish).
------------------------------------------------------------------------- */

void EventProtocol::migrate_liquid()
{
  deliver(nullptr, 0);
  double *liq = atom->dvector[liquid_index];
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  for (const MessageBoard::Message &msg : board.messages())
    if (msg.atom < nlocal && msg.kind == MessageBoard::MIGRATE)
      inflow.push_back({msg.atom, msg.partner, static_cast<int>(msg.share), 0.0, msg.v});
  std::sort(inflow.begin(), inflow.end());
  for (size_t k = 0; k < inflow.size();) {
    Inflow e = inflow[k++];
    // at most one entry from each side: adding the other's 0 is exact
    for (; k < inflow.size() && inflow[k].a == e.a && inflow[k].partner == e.partner; k++) {
      e.own += inflow[k].own;
      e.theirs += inflow[k].theirs;
    }
    const int a = e.a;
    const int m = fixb->find_bridge(a, e.partner);
    if (m < 0) continue;
    const bool lo = tag[a] < e.partner;
    const double vold = fixb->volume[a][m];
    const Capillary::MergedBridge r =
        Capillary::merge_into_bridge(vold, input.lc(type[a], e.ptype).vmax,
                                     lo ? e.own : e.theirs, lo ? e.theirs : e.own);
    fixb->volume[a][m] = r.v;
    fixb->share[a][m] += lo ? r.take_lo : r.take_hi;
    liq[a] += lo ? r.back_lo : r.back_hi;
    fixb->vcapped_local += lo ? r.back_lo : r.back_hi;
    if (lo && r.back_lo + r.back_hi > 0.0) fixb->ncapped_local += 1.0;
    fixb->mark_changed(a);
    if (r.v != vold) links.volume_changed(a);
  }
}
