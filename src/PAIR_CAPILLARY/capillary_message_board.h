/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Bridge engine, the message board: messages posted on ghost copies of
   atoms (a rupture, an offer, a declaration, a migration) and carried to
   the atoms' owners by the bridge store's fixed-size reverse comm, a
   sparse list per swap.  It knows nothing of what the messages mean (the
   event protocol, capillary_protocol.h, posts and reads them) nor of the
   store, which only hands it its comm buffers: the store sits below the
   protocol and includes this header alone.
   Owns the messages of the current delivery.  Calls nothing.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_MESSAGE_BOARD_H
#define LMP_CAPILLARY_MESSAGE_BOARD_H

#include "lmptype.h"

#include <vector>

namespace LAMMPS_NS {

// messages to the owners of ghost atoms, chained per atom, reset in O(messages)
class MessageBoard {
 public:
  // RUPTURE: v = the poster's radius, share = its type; OFFER: volume and share of a
  // candidate; DECLARE: v = can pay; MIGRATE: v = the liquid the poster sends into
  // their bridge, share = the poster's type
  enum { RUPTURE = 1, OFFER = 2, DECLARE = 3, MIGRATE = 4, KINDS = 8 };
  struct Message {
    int atom, kind;
    tagint partner;
    double v, share;
  };
  // doubles per atom of a swap that the store's reverse comm may carry (its
  // comm_reverse): as many as the force reverse comm of atom_style sphere (3 forces and
  // 3 torques), so no communication buffer grows for it; a message takes 4
  static constexpr int SLOT = 6;
  void reset(int nall);
  void post(int atom, int kind, tagint partner, double v, double share);
  const std::vector<Message> &messages() const { return msgs; }
  // the store's reverse comm: the unsent messages of ghosts first..first+n-1 that fit
  // in SLOT * n doubles (count, then 4 doubles each); n = 0 packs nothing
  int pack(int n, int first, double *buf);
  void unpack(int n, const int *list, const double *buf);
  bigint pending(int nlocal) const;    // messages on ghosts not yet sent

 private:
  std::vector<Message> msgs;
  std::vector<char> sent;
  std::vector<int> head, link, touched;
};

}    // namespace LAMMPS_NS

#endif
